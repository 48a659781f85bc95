//! The string diagram of a path (a platoon): the agents as boxes in a row, the leader, who
//! hears whom and the disturbed agents.

use super::{colour, draw_err, draw_mark, legend_row, render, stroke, Figure, FigureError, Mark};
use super::{Typeface, Width, TEXT_PT};
use crate::network::Network;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Layout in points: outer margin, legend strip, the narrowest and widest slot one agent
/// takes, the space from the legend to the leader's line, the leader's arrows down to the
/// boxes, and the space from the boxes to their index labels.
const MARGIN: f64 = 5.0;
const LEGEND: f64 = 12.0;
const MIN_SLOT: f64 = 16.0;
const MAX_SLOT: f64 = 40.0;
const ABOVE: f64 = 7.0;
const DROP: f64 = 9.0;
const BELOW: f64 = 2.5;

const LINK: RGBColor = RGBColor(60, 60, 60);
const DISTURBED: RGBColor = RGBColor(0, 0, 0);

/// What one slot of the row holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    Leader,
    Agent(usize),
    /// Agents left out between two shown ones.
    Gap,
}

/// The slots of the row: the leader, then every agent when `capacity` slots hold them all;
/// else the first agents, the last two and each disturbed agent with its neighbours, as many
/// of the first as fit, with a gap slot wherever agents are left out.
fn slots(agents: usize, disturbed: &[usize], capacity: usize) -> Vec<Slot> {
    let row = |shown: &[usize]| {
        let mut out = vec![Slot::Leader];
        for (k, &i) in shown.iter().enumerate() {
            if k > 0 && shown[k - 1] + 1 != i {
                out.push(Slot::Gap);
            }
            out.push(Slot::Agent(i));
        }
        if shown.last().is_some_and(|&i| i + 1 < agents) {
            out.push(Slot::Gap);
        }
        out
    };
    let all: Vec<usize> = (0..agents).collect();
    if agents < capacity {
        return row(&all);
    }
    let mut must: Vec<usize> = vec![agents.saturating_sub(2), agents - 1];
    for &d in disturbed.iter().filter(|&&d| d < agents) {
        must.extend([d.saturating_sub(1), d, (d + 1).min(agents - 1)]);
    }
    let with_front = |f: usize| {
        let mut v: Vec<usize> = must.iter().copied().chain(0..f).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let mut best = with_front(1);
    for f in 2..agents {
        let v = with_front(f);
        if row(&v).len() > capacity {
            break;
        }
        best = v;
    }
    row(&best)
}

/// Whether the string diagram of a path of `agents` at `width` shows every one of them (else
/// "…" stands for those left out).
pub fn shows_every_agent(agents: usize, width: Width) -> bool {
    agents < capacity(width)
}

/// How many slots (the leader, agents and gaps) a row at `width` holds.
fn capacity(width: Width) -> usize {
    ((f64::from(width.points(1.0).0) - 2.0 * MARGIN) / MIN_SLOT).floor() as usize
}

struct Scene {
    slots: Vec<Slot>,
    /// Per agent: does it hear the leader?
    leader: Vec<bool>,
    /// (i, j) with i hearing j, for adjacent agents only (a path has no other links).
    hears: Vec<(usize, usize)>,
    disturbed: Vec<usize>,
    noun: &'static str,
    slot: f64,
    left: f64,
}

/// The string diagram of a path: the leader (a triangle) and the agents as boxes in the
/// order of their desired positions (agent i at i times the spacing from the leader's
/// reference), the disturbed agents in black, each link an arrow from the agent heard to
/// the agent that hears it (double-headed where two agents hear each other) and the
/// leader's line with an arrow down to every agent that hears it; indices below the boxes.
/// A long path is shown by its first agents, its last two and the disturbed agents with
/// their neighbours, "…" where agents are left out; its indices are labelled as far as they
/// keep apart, the disturbed, the first, the last and the ends of each run first. `noun`
/// names the agents in the legend
/// ("vehicle" for a platoon).
///
/// # Errors
/// [`FigureError::Data`] unless `net` is a path (each agent hears at most its neighbours in
/// index order).
pub fn string_figure(
    net: &Network,
    disturbed: &[usize],
    noun: &'static str,
    width: Width,
) -> Result<Figure, FigureError> {
    let n = net.agents();
    let g = net.graph();
    let mut hears = Vec::new();
    for i in 0..n {
        for &j in g.neighbours(i) {
            let j = j as usize;
            if i.abs_diff(j) != 1 {
                return Err(FigureError::Data(format!(
                    "a string diagram links neighbours in index order only; agent {i} hears agent {j}"
                )));
            }
            hears.push((i, j));
        }
    }
    let w = f64::from(width.points(1.0).0);
    let usable = w - 2.0 * MARGIN;
    let slots = slots(n, disturbed, capacity(width));
    let slot = (usable / slots.len() as f64).min(MAX_SLOT);
    let left = MARGIN + 0.5 * (usable - slot * slots.len() as f64);
    let height = 2.0 * MARGIN + LEGEND + ABOVE + DROP + box_size(slot).1 + BELOW + 1.2 * TEXT_PT;
    let scene = Scene {
        slots,
        leader: (0..n).map(|i| net.hears_leader(i)).collect(),
        hears,
        disturbed: disturbed.to_vec(),
        noun,
        slot,
        left,
    };
    let size = (w as u32, height.ceil() as u32);
    render(size, &|r, s| plot(r, s, &scene), &|r, s| plot(r, s, &scene))
}

/// (width, height) of an agent's box in a slot of `slot` points.
fn box_size(slot: f64) -> (f64, f64) {
    let w = (0.5 * slot).clamp(6.0, 16.0);
    (w, (0.8 * w).clamp(6.0, 10.0))
}

/// A line from `a` to `b` (backend units) with a filled head `head` points long at `b`,
/// and at `a` too when `both`.
fn arrow<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (a, b): ((f64, f64), (f64, f64)),
    both: bool,
    head: f64,
    s: f64,
    c: RGBColor,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let px = |p: (f64, f64)| ((p.0 * s).round() as i32, (p.1 * s).round() as i32);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy).max(1e-9);
    let (ux, uy) = (dx / len, dy / len);
    let tip = |p: (f64, f64), sign: f64| -> (Vec<(i32, i32)>, (f64, f64)) {
        let base = (p.0 - sign * head * ux, p.1 - sign * head * uy);
        let half = 0.45 * head;
        (
            vec![
                px(p),
                px((base.0 - half * uy, base.1 + half * ux)),
                px((base.0 + half * uy, base.1 - half * ux)),
            ],
            base,
        )
    };
    let (end_head, end) = tip(b, 1.0);
    let (start_head, start) = if both { tip(a, -1.0) } else { (Vec::new(), a) };
    area.draw(&PathElement::new(
        vec![px(start), px(end)],
        ShapeStyle::from(&c).stroke_width(stroke(0.6, s)),
    ))
    .map_err(draw_err)?;
    area.draw(&Polygon::new(end_head, c.filled()))
        .map_err(draw_err)?;
    if both {
        area.draw(&Polygon::new(start_head, c.filled()))
            .map_err(draw_err)?;
    }
    Ok(())
}

fn plot<DB: DrawingBackend + Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    sc: &Scene,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let legend_area = root.margin(
        (MARGIN * s) as u32,
        0,
        (MARGIN * s) as u32,
        (MARGIN * s) as u32,
    );
    let (strip, _) = legend_area.split_vertically((LEGEND * s) as u32);
    legend_row(
        &strip,
        s,
        0.0,
        &[
            (Mark::Triangle(BLACK), "leader".to_string()),
            (Mark::Swatch(colour(0)), sc.noun.to_string()),
            (Mark::Swatch(DISTURBED), "disturbed".to_string()),
            (Mark::Arrow(LINK), "heard by".to_string()),
        ],
    )?;
    let (bw, bh) = box_size(sc.slot);
    let bus = MARGIN + LEGEND + ABOVE;
    let top = bus + DROP;
    let mid = top + 0.5 * bh;
    let centre = |k: usize| sc.left + (k as f64 + 0.5) * sc.slot;
    let px = |x: f64, y: f64| ((x * s).round() as i32, (y * s).round() as i32);
    // The leader's line: up from the leader, along the row to the last agent shown that
    // hears it, an arrow down to each.
    let hearing: Vec<usize> = sc
        .slots
        .iter()
        .enumerate()
        .filter_map(|(k, sl)| match sl {
            Slot::Agent(i) if sc.leader[*i] => Some(k),
            _ => None,
        })
        .collect();
    let line = ShapeStyle::from(&LINK).stroke_width(stroke(0.6, s));
    if let Some(&last) = hearing.last() {
        let x0 = centre(0);
        root.draw(&PathElement::new(
            vec![px(x0, mid - 3.0), px(x0, bus), px(centre(last), bus)],
            line,
        ))
        .map_err(draw_err)?;
        for &k in &hearing {
            arrow(
                root,
                ((centre(k), bus), (centre(k), top - 0.4)),
                false,
                2.6,
                s,
                LINK,
            )?;
        }
    }
    // Links between neighbours shown side by side.
    for k in 1..sc.slots.len() {
        let (Slot::Agent(a), Slot::Agent(b)) = (sc.slots[k - 1], sc.slots[k]) else {
            continue;
        };
        let b_hears_a = sc.hears.contains(&(b, a));
        let a_hears_b = sc.hears.contains(&(a, b));
        let (from, to) = (centre(k - 1) + 0.5 * bw + 0.8, centre(k) - 0.5 * bw - 0.8);
        match (b_hears_a, a_hears_b) {
            (true, true) => arrow(root, ((from, mid), (to, mid)), true, 2.2, s, LINK)?,
            (true, false) => arrow(root, ((from, mid), (to, mid)), false, 2.2, s, LINK)?,
            (false, true) => arrow(root, ((to, mid), (from, mid)), false, 2.2, s, LINK)?,
            (false, false) => {}
        }
    }
    let text = TextStyle::from(super::font::<DB>(TEXT_PT, s));
    let below = text.pos(Pos::new(HPos::Center, VPos::Top));
    let centred = text.pos(Pos::new(HPos::Center, VPos::Center));
    // Index labels, as many as keep 2 pt apart, placed in order of what a reader needs: the
    // disturbed agents, the first and the last, the ends of each run of agents shown, every
    // fifth, then the rest.
    let shown: Vec<(usize, usize)> = sc
        .slots
        .iter()
        .enumerate()
        .filter_map(|(k, sl)| match sl {
            Slot::Agent(i) => Some((k, *i)),
            _ => None,
        })
        .collect();
    let run_end = |n: usize| {
        let k = shown[n].0;
        !matches!(sc.slots.get(k - 1), Some(Slot::Agent(_)))
            || !matches!(sc.slots.get(k + 1), Some(Slot::Agent(_)))
    };
    let last = sc.leader.len().saturating_sub(1);
    let rank = |n: usize| {
        let i = shown[n].1;
        if sc.disturbed.contains(&i) {
            0
        } else if i == 0 || i == last {
            1
        } else if run_end(n) {
            2
        } else if i.is_multiple_of(5) {
            3
        } else {
            4
        }
    };
    let mut order: Vec<usize> = (0..shown.len()).collect();
    order.sort_by_key(|&n| (rank(n), n));
    // Placed labels as (left, right) in points.
    let mut placed: Vec<(f64, f64)> = Vec::new();
    let mut labelled = vec![false; shown.len()];
    for n in order {
        let (w, _) = root
            .estimate_text_size(&shown[n].1.to_string(), &text)
            .map_err(draw_err)?;
        let (x, half) = (centre(shown[n].0), 0.5 * f64::from(w) / s);
        let (l, r) = (x - half, x + half);
        if placed.iter().all(|&(a, b)| l >= b + 2.0 || r + 2.0 <= a) {
            placed.push((l, r));
            labelled[n] = true;
        }
    }
    let labelled: Vec<usize> = shown
        .iter()
        .zip(&labelled)
        .filter(|(_, &y)| y)
        .map(|((_, i), _)| *i)
        .collect();
    for (k, sl) in sc.slots.iter().enumerate() {
        let x = centre(k);
        match *sl {
            Slot::Leader => draw_mark(root, Mark::Triangle(BLACK), px(x, mid), 7.0, s)?,
            Slot::Gap => root
                .draw(&Text::new("…".to_string(), px(x, mid), centred.clone()))
                .map_err(draw_err)?,
            Slot::Agent(i) => {
                let fill = if sc.disturbed.contains(&i) {
                    DISTURBED
                } else {
                    colour(0)
                };
                let corners = [px(x - 0.5 * bw, top), px(x + 0.5 * bw, top + bh)];
                root.draw(&Rectangle::new(corners, fill.filled()))
                    .map_err(draw_err)?;
                if labelled.contains(&i) {
                    root.draw(&Text::new(
                        i.to_string(),
                        px(x, top + bh + BELOW),
                        below.clone(),
                    ))
                    .map_err(draw_err)?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{slots, Slot};

    fn agents(row: &[Slot]) -> Vec<usize> {
        row.iter()
            .filter_map(|s| match s {
                Slot::Agent(i) => Some(*i),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn a_short_path_shows_every_agent() {
        let row = slots(20, &[0], 31);
        assert_eq!(row.len(), 21);
        assert_eq!(agents(&row), (0..20).collect::<Vec<_>>());
    }

    #[test]
    fn a_long_path_keeps_the_front_the_tail_and_the_disturbed() {
        let row = slots(20, &[0], 15);
        assert_eq!(row.len(), 15);
        assert_eq!(agents(&row), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 19]);
        assert_eq!(row[12], Slot::Gap);
        let row = slots(1000, &[500], 15);
        assert!(row.len() <= 15, "{row:?}");
        let shown = agents(&row);
        for i in [0, 499, 500, 501, 998, 999] {
            assert!(shown.contains(&i), "{i}: {shown:?}");
        }
        assert_eq!(row.iter().filter(|s| **s == Slot::Gap).count(), 2);
    }
}
