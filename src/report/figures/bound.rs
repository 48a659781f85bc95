//! The bound (5) against the simulated deviation, over time.

use super::{
    colour, draw_err, draw_mark, legend_row, render, stroke, Figure, FigureError, Mark, Width,
    FONT_FAMILY,
};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

const BOUND: RGBColor = RGBColor(20, 20, 20);
const WORST: RGBColor = RGBColor(214, 39, 40);

struct Data {
    bound: Vec<(f64, f64)>,
    sim: Vec<(f64, f64)>,
    worst: (f64, f64, f64),
    tightness: f64,
    norm: &'static str,
    t_end: f64,
    y: (f64, f64),
}

/// The right-hand side of (5), bound(t), and the simulated max_i |x_i(t) - x_i*(t)|_p in the
/// certificate's norm, log scale, with the sample where deviation / bound is largest marked
/// and the tightness (that ratio) in the legend. Needs a trajectory (`record_every`).
///
/// # Errors
/// [`FigureError::Data`] when the bound does not apply (with the reason) or nothing was
/// recorded.
pub fn bound_figure(sim: &Simulation, width: Width) -> Result<Figure, FigureError> {
    let check = sim
        .bound
        .as_ref()
        .map_err(|why| FigureError::Data(format!("no bound to draw: {why}")))?;
    let tr = sim
        .trajectory
        .as_ref()
        .ok_or_else(|| FigureError::Data("the simulation recorded no trajectory".into()))?;
    let b = &check.terms;
    let bound: Vec<(f64, f64)> = tr.times.iter().map(|&t| (t, b.at(t))).collect();
    // Log scale: a zero deviation (the history starts at the desired positions) has no place.
    let simd: Vec<(f64, f64)> = tr
        .times
        .iter()
        .zip(&tr.max_norm)
        .filter(|(_, &d)| d > 0.0 && d.is_finite())
        .map(|(&t, &d)| (t, d))
        .collect();
    if simd.is_empty() || bound.is_empty() {
        return Err(FigureError::Data(
            "the recorded deviation is zero throughout; nothing to plot on a log scale".into(),
        ));
    }
    let lo = simd.iter().fold(f64::INFINITY, |m, p| m.min(p.1));
    let hi = bound.iter().chain(&simd).fold(0.0_f64, |m, p| m.max(p.1));
    // Some room above the top; at most 8 decades below it.
    let lo = lo.max(hi * 1e-8);
    let y = (
        10f64.powf(lo.log10().floor()),
        10f64.powf((hi.log10() + 0.15).ceil()),
    );
    let data = Data {
        bound,
        sim: simd,
        worst: check.worst,
        tightness: check.tightness,
        norm: b.norm.as_str(),
        t_end: tr.times.last().copied().unwrap_or(1.0),
        y,
    };
    let size = width.points(0.62);
    render(size, &|r, s| plot(r, s, &data), &|r, s| plot(r, s, &data))
}

fn plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    d: &Data,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| (FONT_FAMILY, pt * s).into_font();
    let (top, body) = super::legend_and_body(root, s);
    let norm = match d.norm {
        "inf" => "∞".to_string(),
        p => p.to_string(),
    };
    legend_row(
        &top,
        s,
        36.0,
        &[
            (Mark::Line(BOUND, 1.0), "bound (5)".into()),
            (
                Mark::Line(colour(0), 1.0),
                format!("max\u{1d62} |x\u{1d62} − x\u{1d62}*|{}", subscript(&norm)),
            ),
            (Mark::Ring(WORST), format!("worst ratio {:.3}", d.tightness)),
        ],
    )?;
    let mut chart = ChartBuilder::on(&body)
        .x_label_area_size((22.0 * s) as u32)
        .y_label_area_size((36.0 * s) as u32)
        .build_cartesian_2d(0.0..d.t_end, (d.y.0..d.y.1).log_scale())
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("deviation (m)")
        .label_style(font(7.0))
        .axis_desc_style(font(8.0))
        .x_labels(6)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()
        .map_err(draw_err)?;
    let style = |c: RGBColor| ShapeStyle::from(&c).stroke_width(stroke(1.0, s));
    chart
        .draw_series(LineSeries::new(d.bound.iter().copied(), style(BOUND)))
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(d.sim.iter().copied(), style(colour(0))))
        .map_err(draw_err)?;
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
