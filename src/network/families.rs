//! The graph and the desired positions of each topology family.
//!
//! Each builder assumes its size was checked (at least one agent, at most
//! [`super::MAX_AGENTS`]); the row closures push at most four neighbours, so every family is
//! built in O(N) with one shared buffer.

use super::Csr;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Graph, desired positions x_i* (leader at the origin) and, for circles, circle indices.
pub(super) struct Layout {
    pub graph: Csr,
    pub positions: Vec<[f64; 2]>,
    pub circle: Option<Vec<u32>>,
}

/// Number of robots on circles 1..k-1, i.e. the index of circle k's robot 0:
/// sum_{m < k} 4m = 2k(k - 1).
pub(super) fn circle_offset(k: usize) -> usize {
    2 * k * (k - 1)
}

/// Index on circle k-1 of the robot that robot j of circle k hears (k > 1).
///
/// With j = Q*k + r (quadrant Q, r = 0..k-1) it is Q*(k-1) + s, s = r if r + 1 <= (k+1)/2
/// else r - 1; the comparison is done as 2(r + 1) <= k + 1 in integers.
pub(super) fn inner_robot(k: usize, j: usize) -> usize {
    debug_assert!(k > 1 && j < 4 * k);
    let (q, r) = (j / k, j % k);
    let s = if 2 * (r + 1) <= k + 1 { r } else { r - 1 };
    q * (k - 1) + s
}

/// Robots of circles 1..=K with two equally near robots on the circle inside: robot r = k/2
/// of each quadrant of an even circle k (at angle r/k of the quadrant, midway between inner
/// robots r - 1 and r). `inner_robot` gives them inner robot r - 1, the one at the smaller
/// angle.
pub fn circles_ties(circles: usize) -> usize {
    4 * (circles / 2)
}

/// The seed formation (DESIGN.md, "The seed formation"): circle k = 1..K holds 4k robots at
/// radius spacing*k, robot j at angle 90 deg + j*90/k deg. Robot j hears robots (j+1) mod 4k
/// and (j-1) mod 4k of its own circle and, for k > 1, [`inner_robot`] of circle k-1.
pub(super) fn circles(circles: usize, spacing: f64) -> Layout {
    let agents = circle_offset(circles + 1);
    // Circle of each agent, 1-based as the paper counts circles.
    let mut circle = Vec::with_capacity(agents);
    for k in 1..=circles {
        circle.extend(std::iter::repeat_n(k as u32, 4 * k));
    }
    let local = |i: usize| {
        let k = circle[i] as usize;
        (k, i - circle_offset(k))
    };
    let graph = Csr::from_rows(agents, 3 * agents, |i, row| {
        let (k, j) = local(i);
        let (base, m) = (circle_offset(k), 4 * k);
        row.push(u32_of(base + (j + 1) % m));
        row.push(u32_of(base + (j + m - 1) % m));
        if k > 1 {
            row.push(u32_of(circle_offset(k - 1) + inner_robot(k, j)));
        }
    });
    let positions = (0..agents)
        .map(|i| {
            let (k, j) = local(i);
            let angle = FRAC_PI_2 * (1.0 + j as f64 / k as f64);
            polar(spacing * k as f64, angle)
        })
        .collect();
    Layout {
        graph,
        positions,
        circle: Some(circle),
    }
}

/// Agent i hears i-1 and i+1 mod N (N >= 3, checked by the caller); agents on a circle with
/// neighbouring points `spacing` apart, agent 0 at 90 deg.
pub(super) fn ring(agents: usize, spacing: f64) -> Layout {
    let graph = Csr::from_rows(agents, 2 * agents, |i, row| {
        row.push(u32_of((i + 1) % agents));
        row.push(u32_of((i + agents - 1) % agents));
    });
    Layout {
        graph,
        positions: on_circle(agents, spacing),
        circle: None,
    }
}

/// Agent i hears i-1 and i+1 when they exist; agent i at (i*spacing, 0).
pub(super) fn path(agents: usize, spacing: f64) -> Layout {
    let graph = Csr::from_rows(agents, 2 * agents, |i, row| {
        if i > 0 {
            row.push(u32_of(i - 1));
        }
        if i + 1 < agents {
            row.push(u32_of(i + 1));
        }
    });
    let positions = (0..agents).map(|i| [i as f64 * spacing, 0.0]).collect();
    Layout {
        graph,
        positions,
        circle: None,
    }
}

/// rows x cols lattice: agent r*cols + c at (c*spacing, r*spacing) hears its 4-neighbours.
pub(super) fn grid(rows: usize, cols: usize, spacing: f64) -> Layout {
    let agents = rows * cols;
    let graph = Csr::from_rows(agents, 4 * agents, |i, row| {
        let (r, c) = (i / cols, i % cols);
        if r > 0 {
            row.push(u32_of(i - cols));
        }
        if c > 0 {
            row.push(u32_of(i - 1));
        }
        if c + 1 < cols {
            row.push(u32_of(i + 1));
        }
        if r + 1 < rows {
            row.push(u32_of(i + cols));
        }
    });
    let positions = (0..agents)
        .map(|i| [(i % cols) as f64 * spacing, (i / cols) as f64 * spacing])
        .collect();
    Layout {
        graph,
        positions,
        circle: None,
    }
}

/// Explicit edges (validated by the caller); agents drawn on a circle with consecutive
/// indices `spacing` apart.
pub(super) fn edges(agents: usize, edges: &[(usize, usize)], spacing: f64) -> Layout {
    Layout {
        graph: Csr::from_edges(agents, edges),
        positions: on_circle(agents, spacing),
        circle: None,
    }
}

/// N points on a circle around the leader, point i at angle 90 deg + 360 deg * i/N, radius
/// chosen so that the chord between consecutive points, 2R sin(pi/N), equals `spacing`.
/// A single point sits at distance `spacing` above the leader.
fn on_circle(agents: usize, spacing: f64) -> Vec<[f64; 2]> {
    let radius = if agents < 2 {
        spacing
    } else {
        spacing / (2.0 * (PI / agents as f64).sin())
    };
    (0..agents)
        .map(|i| polar(radius, FRAC_PI_2 + TAU * i as f64 / agents as f64))
        .collect()
}

fn polar(radius: f64, angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [radius * c, radius * s]
}

fn u32_of(i: usize) -> u32 {
    u32::try_from(i).expect("internal: agent count capped below u32::MAX")
}
