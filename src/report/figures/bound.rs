//! The bound (5) against the simulated deviation, over time.

use super::{
    colour, draw_err, draw_mark, legend_row, render, stroke, Figure, FigureError, Mark, Width,
};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

const BOUND: RGBColor = RGBColor(20, 20, 20);
const WORST: RGBColor = RGBColor(214, 39, 40);

const RESOLUTION: RGBColor = RGBColor(150, 150, 150);

struct Data {
    bound: Vec<(f64, f64)>,
    /// The resolved deviation (above its integration allowance), as runs of samples.
    sim: Vec<Vec<(f64, f64)>>,
    /// The integration allowance, where the run claims one and it is on the axis.
    resolution: Vec<(f64, f64)>,
    worst: (f64, f64, f64),
    norm: &'static str,
    /// The deviations' unit (`m`, or empty for custom states).
    unit: &'static str,
    t_end: f64,
    y: (f64, f64),
}

/// The right-hand side of (5), bound(t), and the simulated max_i |x_i(t) - x_i*(t)|_p in the
/// certificate's norm, log scale, with the sample where deviation / bound is largest marked
/// (the caption gives that ratio). Needs a trajectory (`record_every`).
///
/// # Errors
/// [`FigureError::Data`] when the bound does not apply (with the reason) or nothing was
/// recorded.
pub fn bound_figure(sim: &Simulation, width: Width) -> Result<Figure, FigureError> {
    let check = sim
        .eq5
        .as_ref()
        .map_err(|why| FigureError::Data(format!("no bound to draw: {why}")))?;
    let tr = sim
        .trajectory
        .as_ref()
        .ok_or_else(|| FigureError::Data("the simulation recorded no trajectory".into()))?;
    let b = &check.terms;
    let bound: Vec<(f64, f64)> = tr.times.iter().map(|&t| (t, b.at(t))).collect();
    // A deviation within its integration allowance is not drawn: the run does not resolve
    // it (and a zero deviation has no place on a log scale). The curve breaks there, and
    // the allowance is drawn as the resolution floor.
    let claimed = sim.max_allowance.is_some();
    let allowance = |k: usize| {
        if claimed {
            tr.allowance.get(k).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    };
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (k, (&t, &d)) in tr.times.iter().zip(&tr.max_norm).enumerate() {
        if d > allowance(k) && d > 0.0 && d.is_finite() {
            runs.last_mut().expect("a run").push((t, d));
        } else if !runs.last().expect("a run").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    if runs.is_empty() || bound.is_empty() {
        return Err(FigureError::Data(
            "the recorded deviation is within its integration allowance throughout; nothing to plot on a log scale".into(),
        ));
    }
    let lo = runs.iter().flatten().fold(f64::INFINITY, |m, p| m.min(p.1));
    let hi = bound
        .iter()
        .chain(runs.iter().flatten())
        .fold(0.0_f64, |m, p| m.max(p.1));
    // Some room above the top; at most 8 decades below it.
    let lo = lo.max(hi * 1e-8);
    let y = (
        10f64.powf(lo.log10().floor()),
        10f64.powf((hi.log10() + 0.15).ceil()),
    );
    let resolution: Vec<(f64, f64)> = tr
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| (t, allowance(k)))
        .filter(|&(_, a)| a >= y.0 && a <= y.1)
        .collect();
    let data = Data {
        bound,
        sim: runs,
        resolution,
        worst: check.worst,
        norm: b.norm.as_str(),
        unit: sim.unit.trim(),
        t_end: tr.times.last().copied().unwrap_or(1.0),
        y,
    };
    let size = width.points(0.62);
    render(size, &|r, s| plot(r, s, &data), &|r, s| plot(r, s, &data))
}

fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    d: &Data,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let (top, body) = super::legend_and_body(root, s);
    let norm = match d.norm {
        "inf" => "∞".to_string(),
        p => p.to_string(),
    };
    let mut items = vec![
        (Mark::Line(BOUND, 1.0), "bound (5)".to_string()),
        (Mark::Line(colour(0), 1.0), "deviation".to_string()),
    ];
    if !d.resolution.is_empty() {
        items.push((Mark::Line(RESOLUTION, 0.6), "resolution".into()));
    }
    // The ratio's value is in the caption: the legend names the mark.
    items.push((Mark::Ring(WORST), "largest ratio".into()));
    legend_row(&top, s, 0.0, &items)?;
    let mut chart = ChartBuilder::on(&body)
        .margin_top((6.0 * s) as u32)
        .x_label_area_size((26.0 * s) as u32)
        .y_label_area_size((38.0 * s) as u32)
        .build_cartesian_2d(0.0..d.t_end, (d.y.0..d.y.1).log_scale())
        .map_err(draw_err)?;
    super::print_lines(&mut chart.configure_mesh(), s)
        .x_desc("t (s)")
        .y_desc(super::with_axis_unit(
            &format!("max\u{1d62} |x\u{1d62} − x\u{1d62}*|{}", subscript(&norm)),
            d.unit,
        ))
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .x_labels(6)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|_| String::new())
        .draw()
        .map_err(draw_err)?;
    let ks = super::decades(d.y.0, d.y.1);
    super::draw_decade_labels(root, &ks, &|v| chart.backend_coord(&(0.0, v)), s)?;
    let style = |c: RGBColor, w: f64| ShapeStyle::from(&c).stroke_width(stroke(w, s));
    chart
        .draw_series(LineSeries::new(
            d.resolution.iter().copied(),
            style(RESOLUTION, 0.6),
        ))
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(d.bound.iter().copied(), style(BOUND, 1.0)))
        .map_err(draw_err)?;
    for run in &d.sim {
        chart
            .draw_series(LineSeries::new(run.iter().copied(), style(colour(0), 1.0)))
            .map_err(draw_err)?;
    }
    let (t, dev, _) = d.worst;
    if dev > 0.0 && dev.is_finite() {
        let at = chart.backend_coord(&(t, dev));
        draw_mark(root, Mark::Ring(WORST), at, 5.0, s)?;
    }
    Ok(())
}

/// Unicode subscript digits for a norm name ("∞" stays as it is, lowered by the font).
fn subscript(p: &str) -> String {
    p.chars()
        .map(|c| match c {
            '1' => '₁',
            '2' => '₂',
            other => other,
        })
        .collect()
}
