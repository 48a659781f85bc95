//! The seed formation's circles: the neighbour rule of DESIGN.md "The seed formation",
//! checked against hand-derived lists and against geometry.

use scalecert::network::{Family, Network};
use scalecert::spec::{LeaderLinks, Topology, TopologyKind};

fn circles(k: usize) -> Network {
    let t = Topology {
        kind: TopologyKind::Circles { circles: k },
        spacing: 0.4,
        leader: LeaderLinks::All,
        weights: None,
        delays: None,
    };
    Network::build(&t).expect("circles build")
}

fn rows(n: &Network) -> Vec<Vec<u32>> {
    (0..n.agents())
        .map(|i| n.graph().neighbours(i).to_vec())
        .collect()
}

/// Circle 1 only: 4 robots (agents 0..3), robot j hears (j +- 1) mod 4, no inner circle.
/// Agent 0 hears 1 and 3; agent 1 hears 0 and 2; agent 2 hears 1 and 3; agent 3 hears 2, 0.
#[test]
fn one_circle_neighbours_by_hand() {
    let expected: Vec<Vec<u32>> = vec![vec![1, 3], vec![0, 2], vec![1, 3], vec![0, 2]];
    assert_eq!(rows(&circles(1)), expected);
}

/// Circles 1-3 (4 + 8 + 12 = 24 robots).
///
/// Circle 2 (agents 4..11, robot j is agent 4 + j): k = 2, j = 2Q + r. 2(r+1) <= k+1 = 3
/// holds for r = 0 (s = 0) and fails for r = 1 (s = r - 1 = 0), so robot j hears inner robot
/// Q*(k-1) + 0 = Q = j / 2, i.e. agent j / 2. Its ring neighbours are 4 + (j +- 1) mod 8.
///
/// Circle 3 (agents 12..23, robot j is agent 12 + j): k = 3, j = 3Q + r, 2(r+1) <= 4 holds
/// for r = 0 (s = 0), r = 1 (s = 1), fails for r = 2 (s = 1). Inner robot 2Q + s on circle 2,
/// i.e. agent 4 + 2Q + s: r = 0, 1, 2 -> agents 4 + 2Q, 5 + 2Q, 5 + 2Q. Ring neighbours
/// 12 + (j +- 1) mod 12.
#[test]
fn three_circles_neighbours_by_hand() {
    let expected: Vec<Vec<u32>> = vec![
        // circle 1
        vec![1, 3],
        vec![0, 2],
        vec![1, 3],
        vec![0, 2],
        // circle 2: j = 0..7, inner = j / 2, ring 4 + (j +- 1) mod 8
        vec![0, 5, 11], // j = 0: ring 5, 11
        vec![0, 4, 6],  // j = 1
        vec![1, 5, 7],  // j = 2: Q = 1
        vec![1, 6, 8],  // j = 3
        vec![2, 7, 9],  // j = 4: Q = 2
        vec![2, 8, 10], // j = 5
        vec![3, 9, 11], // j = 6: Q = 3
        vec![3, 4, 10], // j = 7: ring 4 (j + 1 = 8 = 0 mod 8), 10
        // circle 3: j = 0..11
        vec![4, 13, 23],  // j = 0: Q0 r0 -> inner 0 = agent 4; ring 13, 23
        vec![5, 12, 14],  // j = 1: Q0 r1 -> inner 1 = agent 5
        vec![5, 13, 15],  // j = 2: Q0 r2 -> inner 1 = agent 5
        vec![6, 14, 16],  // j = 3: Q1 r0 -> inner 2 = agent 6
        vec![7, 15, 17],  // j = 4: Q1 r1 -> inner 3 = agent 7
        vec![7, 16, 18],  // j = 5: Q1 r2 -> inner 3 = agent 7
        vec![8, 17, 19],  // j = 6: Q2 r0 -> inner 4 = agent 8
        vec![9, 18, 20],  // j = 7: Q2 r1 -> inner 5 = agent 9
        vec![9, 19, 21],  // j = 8: Q2 r2 -> inner 5 = agent 9
        vec![10, 20, 22], // j = 9: Q3 r0 -> inner 6 = agent 10
        vec![11, 21, 23], // j = 10: Q3 r1 -> inner 7 = agent 11
        vec![11, 12, 22], // j = 11: Q3 r2 -> inner 7 = agent 11; ring 12 (wraps), 22
    ];
    let n = circles(3);
    assert_eq!(rows(&n), expected);
    // Two circles are the first 12 agents of three, with the same lists.
    assert_eq!(rows(&circles(2)), expected[..12].to_vec());
}

#[test]
fn counts_are_2k_k_plus_1() {
    for k in 1..=30 {
        let n = circles(k);
        assert_eq!(n.agents(), 2 * k * (k + 1), "K = {k}");
        assert_eq!(n.family(), Some(Family::Circles { circles: k }));
        let circle = n.circle_indices().expect("circle indices");
        for c in 1..=k {
            let on_c = circle.iter().filter(|&&x| x as usize == c).count();
            assert_eq!(on_c, 4 * c, "K = {k}, circle {c}");
        }
    }
    assert_eq!(circles(10).agents(), 220);
}

/// In-degree 2 on circle 1, 3 elsewhere; an edge i hears j never has j on an outer circle,
/// and besides the two same-circle neighbours exactly one neighbour is on circle k - 1.
#[test]
fn inner_robots_never_hear_outer_ones() {
    let n = circles(12);
    let circle = n.circle_indices().expect("circle indices");
    for i in 0..n.agents() {
        let k = circle[i];
        let nb = n.graph().neighbours(i);
        assert_eq!(nb.len(), if k == 1 { 2 } else { 3 }, "agent {i}");
        assert!(nb.iter().all(|&j| circle[j as usize] <= k), "agent {i}");
        let same = nb.iter().filter(|&&j| circle[j as usize] == k).count();
        let inner = nb.iter().filter(|&&j| circle[j as usize] + 1 == k).count();
        assert_eq!((same, inner), (2, usize::from(k > 1)), "agent {i}");
    }
    assert_eq!(n.graph().degree_stats().max, 3);
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The geometry of DESIGN.md: circle k at radius spacing*k, robot j at 90 + j*90/k deg,
/// recomputed here independently of the builder.
#[test]
fn positions_match_polar_formula() {
    let n = circles(5);
    let mut i = 0;
    for k in 1..=5usize {
        for j in 0..4 * k {
            let angle = (90.0 + j as f64 * 90.0 / k as f64).to_radians();
            let r = 0.4 * k as f64;
            let p = n.positions()[i];
            assert!(
                dist(p, [r * angle.cos(), r * angle.sin()]) < 1e-12,
                "agent {i}"
            );
            i += 1;
        }
    }
    // Agent 0 is circle 1's robot at 90 deg: straight above the leader.
    assert!(dist(n.positions()[0], [0.0, 0.4]) < 1e-15);
}

/// For every robot of circles 2..10 the inner robot it hears is at minimal Euclidean distance
/// among the robots of circle k - 1 (ties allowed). Distances are O(1) metres computed in
/// f64 with relative error ~1e-15, and distinct candidate distances differ by far more than
/// 1e-9, so a 1e-9 slack only admits genuine ties.
#[test]
fn inner_neighbour_is_nearest_on_inner_circle() {
    let n = circles(10);
    let circle = n.circle_indices().expect("circle indices");
    let pos = n.positions();
    let mut checked = 0;
    for i in 0..n.agents() {
        let k = circle[i];
        if k < 2 {
            continue;
        }
        checked += 1;
        let nb = n.graph().neighbours(i);
        let chosen = *nb
            .iter()
            .find(|&&j| circle[j as usize] + 1 == k)
            .expect("one inner neighbour");
        let best = (0..n.agents())
            .filter(|&m| circle[m] + 1 == k)
            .map(|m| dist(pos[i], pos[m]))
            .fold(f64::INFINITY, f64::min);
        let d = dist(pos[i], pos[chosen as usize]);
        assert!(
            d <= best + 1e-9,
            "agent {i} hears {chosen} at {d}, nearest at {best}"
        );
    }
    // Every robot of circles 2..=10: 4 (2 + ... + 10) = 216.
    assert_eq!(checked, 216);
}

/// The tie-break the report states: a robot with two equally near robots on the inner circle
/// (within the 1e-9 slack argued above) hears the one at the smaller angle, and the ties
/// number `circles_ties(K)`, 20 of the 216 inner links for the seed's 10 circles, counted
/// here from the geometry alone.
#[test]
fn ties_for_the_nearest_inner_robot_go_to_the_smaller_angle() {
    for k_max in [2usize, 3, 7, 10] {
        let n = circles(k_max);
        let circle = n.circle_indices().expect("circle indices");
        let pos = n.positions();
        // Angle from the +y axis counter-clockwise, in [0, 2 pi): the layout's own order.
        let angle = |p: [f64; 2]| {
            let a = p[1].atan2(p[0]) - std::f64::consts::FRAC_PI_2;
            a.rem_euclid(std::f64::consts::TAU)
        };
        let mut ties = 0;
        for i in 0..n.agents() {
            let k = circle[i];
            if k < 2 {
                continue;
            }
            let inner: Vec<usize> = (0..n.agents()).filter(|&m| circle[m] + 1 == k).collect();
            let best = inner
                .iter()
                .map(|&m| dist(pos[i], pos[m]))
                .fold(f64::INFINITY, f64::min);
            let nearest: Vec<usize> = inner
                .iter()
                .copied()
                .filter(|&m| dist(pos[i], pos[m]) <= best + 1e-9)
                .collect();
            if nearest.len() < 2 {
                continue;
            }
            assert_eq!(nearest.len(), 2, "agent {i}: {nearest:?}");
            ties += 1;
            let chosen = *n
                .graph()
                .neighbours(i)
                .iter()
                .find(|&&j| circle[j as usize] + 1 == k)
                .expect("one inner neighbour") as usize;
            // The smaller angle, measured relative to the robot (the pair never straddles
            // the robot's own angle by more than half a turn).
            let rel = |m: usize| {
                (angle(pos[m]) - angle(pos[i]) + std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
            };
            let smaller = *nearest
                .iter()
                .min_by(|&&a, &&b| rel(a).total_cmp(&rel(b)))
                .expect("two");
            assert_eq!(chosen, smaller, "agent {i} of circle {k}: {nearest:?}");
        }
        assert_eq!(
            ties,
            scalecert::network::circles_ties(k_max),
            "{k_max} circles"
        );
    }
    assert_eq!(scalecert::network::circles_ties(10), 20);
}
