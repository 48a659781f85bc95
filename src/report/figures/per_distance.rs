//! The deviation along the graph: the largest deviation at each graph distance from the
//! disturbance, for every family (the per-circle figure's rule along the graph).

use super::{colour, draw_err, render, viridis, Figure, FigureError, Mark, Width};
use crate::sim::Sweep;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The most sizes drawn as lines; a sweep of more is drawn at this many ([`shown_runs`]).
pub const MAX_LINES: usize = 6;

/// The runs of `sweep` drawn as lines, as indices into `sweep.runs`: none for a single
/// simulation; else the runs that reach at least one hop from the disturbance, every one
/// when there are at most [`MAX_LINES`], otherwise that many evenly spread over them (the
/// smallest and the largest included).
pub fn shown_runs(sweep: &Sweep) -> Vec<usize> {
    if sweep.runs.len() < 2 {
        return Vec::new();
    }
    let reach: Vec<usize> = (0..sweep.runs.len())
        .filter(|&r| sweep.runs[r].max_deviation_per_distance.len() >= 2)
        .collect();
    if reach.len() <= MAX_LINES {
        return reach;
    }
    let last = reach.len() - 1;
    (0..MAX_LINES)
        .map(|k| reach[((k * last) as f64 / (MAX_LINES - 1) as f64).round() as usize])
        .collect()
}

/// A maximum `v` is resolved when its integration allowance `a` is within 1% of it (as the
/// per-circle figure and the captions judge it).
fn resolved(v: f64, a: f64) -> bool {
    a <= 0.01 * v
}

/// One size's line: its label and its runs of resolved points.
struct Line {
    label: String,
    pieces: Vec<Vec<(f64, f64)>>,
}

struct Data<'a> {
    /// The largest deviation over the runs at each distance, where resolved.
    dots: Vec<(f64, f64)>,
    /// The upper end v + a of what the runs can say where they do not resolve it.
    above: Vec<(f64, f64)>,
    /// One polyline per shown run, broken where the run stops resolving it.
    lines: Vec<Line>,
    /// The legend's title for the lines: what the family's size counts.
    key_title: &'a str,
    /// The deviations' unit (`m`, or empty for custom states).
    unit: &'a str,
    far: usize,
    y: (f64, f64),
}

/// The largest deviation max_t |x_i(t) - x_i*(t)|_2 over the agents at each graph distance
/// d = 0, 1, ... from the disturbed agents along the flow of information (one hop: i hears j),
/// log scale: for a sweep, the largest over all its runs as dots, and one thin line per size
/// of [`shown_runs`] coloured from dark (smallest) to light (largest) with a key; for a single
/// simulation, its own maxima joined by a line. A maximum within 1% of its integration
/// allowance is not resolved: drawn as an open marker at the upper end v + a of what the run
/// can say, and a size's line ends where its run stops resolving it. `key_title` heads the
/// lines' key: what the sizes count (`circles`, `side`, `agents`, `vehicles`).
///
/// # Errors
/// [`FigureError::Data`] when no distance has a positive maximum to plot (no agent is
/// disturbed, or nothing deviates).
pub fn per_distance_figure(
    sweep: &Sweep,
    key_title: &str,
    width: Width,
) -> Result<Figure, FigureError> {
    per_distance_figure_in(sweep, key_title, "m", width)
}

/// [`per_distance_figure`] with the deviations in `unit` (`m`, or empty for states without a
/// unit, as custom agents have).
///
/// # Errors
/// As [`per_distance_figure`].
pub fn per_distance_figure_in(
    sweep: &Sweep,
    key_title: &str,
    unit: &str,
    width: Width,
) -> Result<Figure, FigureError> {
    let per = &sweep.per_distance_max;
    let res = |d: usize| sweep.per_distance_resolution.get(d).copied().unwrap_or(0.0);
    let dots: Vec<(f64, f64)> = per
        .iter()
        .enumerate()
        .filter(|(d, v)| **v > 0.0 && v.is_finite() && resolved(**v, res(*d)))
        .map(|(d, v)| (d as f64, *v))
        .collect();
    let above: Vec<(f64, f64)> = per
        .iter()
        .enumerate()
        .filter(|(d, v)| v.is_finite() && !resolved(**v, res(*d)) && **v + res(*d) > 0.0)
        .map(|(d, v)| (d as f64, v + res(d)))
        .collect();
    if dots.is_empty() && above.is_empty() {
        return Err(FigureError::Data(
            "no distance from the disturbance has a positive maximum deviation to plot".into(),
        ));
    }
    let lines: Vec<Line> = shown_runs(sweep)
        .into_iter()
        .map(|r| {
            let run = &sweep.runs[r];
            let a = run.resolution.unwrap_or(0.0);
            let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for (d, &v) in run.max_deviation_per_distance.iter().enumerate() {
                if v > 0.0 && v.is_finite() && resolved(v, a) {
                    pieces.last_mut().expect("a piece").push((d as f64, v));
                } else if !pieces.last().expect("a piece").is_empty() {
                    pieces.push(Vec::new());
                }
            }
            pieces.retain(|p| !p.is_empty());
            Line {
                label: run.size.to_string(),
                pieces,
            }
        })
        .collect();
    let all = || {
        dots.iter()
            .chain(&above)
            .chain(lines.iter().flat_map(|l| l.pieces.iter().flatten()))
    };
    let lo = all().fold(f64::INFINITY, |m, p| m.min(p.1));
    let hi = all().fold(0.0_f64, |m, p| m.max(p.1));
    let data = Data {
        dots,
        above,
        lines,
        key_title,
        unit,
        far: per.len().saturating_sub(1),
        y: (lo / 2.0, hi * 2.0),
    };
    let size = width.points(0.7);
    render(size, &|r, s| plot(r, s, &data), &|r, s| plot(r, s, &data))
}

/// The colour of line k of n: viridis from its dark end to 0.8 (its last fifth is too light
/// to read as a thin line on white).
fn line_colour(k: usize, n: usize) -> RGBColor {
    viridis(if n < 2 {
        0.0
    } else {
        0.8 * k as f64 / (n - 1) as f64
    })
}

fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    data: &Data<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let sweep = !data.lines.is_empty();
    // The dots: black over the coloured lines of a sweep, the first colour on their own.
    let ink = if sweep { BLACK } else { colour(0) };
    let m = (5.0 * s) as u32;
    let inner = root.margin(m, m, m, (10.0 * s) as u32);
    let rows = if sweep { 2.0 } else { 1.0 };
    let (top, body) = inner.split_vertically((rows * 12.0 * s) as u32);
    let mut lead = vec![(
        Mark::Dot(ink),
        if sweep {
            "largest over the runs"
        } else {
            "this simulation"
        }
        .to_string(),
    )];
    if !data.above.is_empty() {
        lead.push((Mark::Ring(ink), "below resolution (upper end)".to_string()));
    }
    if sweep {
        let (a, b) = top.split_vertically((12.0 * s) as u32);
        super::legend_row(&a, s, 0.0, &lead)?;
        let n = data.lines.len();
        let key: Vec<(Mark, String)> = data
            .lines
            .iter()
            .enumerate()
            .map(|(k, l)| (Mark::Line(line_colour(k, n), 1.0), l.label.clone()))
            .collect();
        super::legend_key(&b, s, &[], data.key_title, &key)?;
    } else {
        super::legend_row(&top, s, 0.0, &lead)?;
    }
    let far = data.far as f64;
    let mut chart = ChartBuilder::on(&body)
        .margin_top((6.0 * s) as u32)
        .x_label_area_size((24.0 * s) as u32)
        .y_label_area_size((40.0 * s) as u32)
        .build_cartesian_2d(-0.5..far + 0.5, (data.y.0..data.y.1).log_scale())
        .map_err(draw_err)?;
    // Whole hops only: every distance up to 12, else a round step plotters picks.
    let ticks = if data.far <= 12 { data.far + 1 } else { 8 };
    super::print_lines(&mut chart.configure_mesh(), s)
        .x_desc("distance from the disturbance (hops)")
        .y_desc(super::with_axis_unit("max deviation", data.unit))
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .x_labels(ticks)
        .x_label_formatter(&|x| {
            if (x - x.round()).abs() < 1e-9 && *x >= 0.0 {
                format!("{x:.0}")
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|_| String::new())
        .draw()
        .map_err(draw_err)?;
    super::draw_log_labels(root, data.y, &|v| chart.backend_coord(&(-0.5, v)), s)?;
    let n = data.lines.len();
    for (k, line) in data.lines.iter().enumerate() {
        let style = ShapeStyle::from(&line_colour(k, n)).stroke_width(super::stroke(1.0, s));
        for piece in &line.pieces {
            chart
                .draw_series(LineSeries::new(piece.iter().copied(), style))
                .map_err(draw_err)?;
        }
    }
    if !sweep {
        let line = ShapeStyle::from(&ink).stroke_width(super::stroke(1.2, s));
        chart
            .draw_series(LineSeries::new(data.dots.iter().copied(), line))
            .map_err(draw_err)?;
    }
    chart
        .draw_series(
            data.dots
                .iter()
                .map(|&p| Circle::new(p, (2.0 * s) as i32, ink.filled())),
        )
        .map_err(draw_err)?;
    let ring = ShapeStyle::from(&ink).stroke_width(super::stroke(0.8, s));
    chart
        .draw_series(
            data.above
                .iter()
                .map(|&p| Circle::new(p, (2.2 * s) as i32, ring)),
        )
        .map_err(draw_err)?;
    Ok(())
}
