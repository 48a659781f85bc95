//! The seed's Fig. 3: the largest deviation per circle over a sweep.

use super::{colour, draw_err, render, Figure, FigureError, Width, FONT_FAMILY};
use crate::sim::Sweep;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The seed's Fig. 3: the largest deviation on each circle over all simulations of a sweep,
/// log scale.
pub fn per_circle_figure(sweep: &Sweep, width: Width) -> Result<Figure, FigureError> {
    let ys: Vec<(f64, f64)> = sweep
        .per_circle_max
        .iter()
        .enumerate()
        .filter(|(_, v)| **v > 0.0 && v.is_finite())
        .map(|(c, v)| ((c + 1) as f64, *v))
        .collect();
    if ys.is_empty() {
        return Err(FigureError::Data(
            "no positive per-circle maxima to plot".into(),
        ));
    }
    let lo = ys.iter().fold(f64::INFINITY, |m, p| m.min(p.1));
    let hi = ys.iter().fold(0.0_f64, |m, p| m.max(p.1));
    let kmax = sweep.per_circle_max.len() as f64;
    fn plot<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        s: f64,
        ys: &[(f64, f64)],
        range: (f64, f64, f64),
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let font = |pt: f64| (FONT_FAMILY, pt * s).into_font();
        let mut chart = ChartBuilder::on(root)
            .margin((6.0 * s) as u32)
            .x_label_area_size((24.0 * s) as u32)
            .y_label_area_size((40.0 * s) as u32)
            .build_cartesian_2d(
                0.5..range.2 + 0.5,
                (range.0 / 2.0..range.1 * 2.0).log_scale(),
            )
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("circle")
            .y_desc("max deviation (m)")
            .label_style(font(7.0))
            .axis_desc_style(font(8.0))
            .x_labels(range.2 as usize)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(draw_err)?;
        let line = ShapeStyle::from(&colour(0)).stroke_width((1.2 * s).max(1.0) as u32);
        chart
            .draw_series(LineSeries::new(ys.iter().copied(), line))
            .map_err(draw_err)?;
        chart
            .draw_series(
                ys.iter()
                    .map(|&p| Circle::new(p, (2.0 * s) as i32, colour(0).filled())),
            )
            .map_err(draw_err)?;
        Ok(())
    }
    let size = width.points(0.7);
    let range = (lo, hi, kmax);
    render(size, &|r, s| plot(r, s, &ys, range), &|r, s| {
        plot(r, s, &ys, range)
    })
}
