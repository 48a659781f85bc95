//! The seed's Fig. 3: the largest deviation per circle over a sweep.

use super::{colour, draw_err, render, Figure, FigureError, Width};
use crate::sim::Sweep;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The seed's Fig. 3: the largest deviation on each circle over all simulations of a sweep,
/// log scale.
pub fn per_circle_figure(sweep: &Sweep, width: Width) -> Result<Figure, FigureError> {
    per_circle_figure_in(sweep, "m", width)
}

/// [`per_circle_figure`] with the deviations in `unit` (`m`, or empty for custom states).
///
/// # Errors
/// As [`per_circle_figure`].
pub fn per_circle_figure_in(
    sweep: &Sweep,
    unit: &str,
    width: Width,
) -> Result<Figure, FigureError> {
    // A maximum within 1% of its integration allowance is not resolved: it is drawn as an
    // open marker at the upper end v + a of what the run can say, joined to the resolved
    // ones by no line.
    let res = |c: usize| sweep.per_circle_resolution.get(c).copied().unwrap_or(0.0);
    let resolved = |c: usize, v: f64| res(c) <= 0.01 * v;
    let ys: Vec<(f64, f64)> = sweep
        .per_circle_max
        .iter()
        .enumerate()
        .filter(|(c, v)| **v > 0.0 && v.is_finite() && resolved(*c, **v))
        .map(|(c, v)| ((c + 1) as f64, *v))
        .collect();
    let above: Vec<(f64, f64)> = sweep
        .per_circle_max
        .iter()
        .enumerate()
        .filter(|(c, v)| v.is_finite() && !resolved(*c, **v))
        .map(|(c, v)| ((c + 1) as f64, v + res(c)))
        .collect();
    if ys.is_empty() {
        return Err(FigureError::Data(
            "no positive per-circle maxima to plot".into(),
        ));
    }
    let lo = ys
        .iter()
        .chain(&above)
        .fold(f64::INFINITY, |m, p| m.min(p.1));
    let hi = ys.iter().chain(&above).fold(0.0_f64, |m, p| m.max(p.1));
    let kmax = sweep.per_circle_max.len() as f64;
    fn plot<DB: DrawingBackend + super::Typeface>(
        root: &DrawingArea<DB, Shift>,
        s: f64,
        ys: &[(f64, f64)],
        above: &[(f64, f64)],
        (range, unit): ((f64, f64, f64), &str),
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let font = |pt: f64| super::font::<DB>(pt, s);
        let (top, body) = super::legend_and_body(root, s);
        let mut items = vec![(super::Mark::Dot(colour(0)), "resolved maximum".to_string())];
        if !above.is_empty() {
            items.push((
                super::Mark::Ring(colour(0)),
                "below resolution (upper end)".to_string(),
            ));
        }
        super::legend_row(&top, s, 0.0, &items)?;
        let mut chart = ChartBuilder::on(&body)
            .margin_top((6.0 * s) as u32)
            .x_label_area_size((24.0 * s) as u32)
            .y_label_area_size((40.0 * s) as u32)
            .build_cartesian_2d(
                0.5..range.2 + 0.5,
                (range.0 / 2.0..range.1 * 2.0).log_scale(),
            )
            .map_err(draw_err)?;
        super::print_lines(&mut chart.configure_mesh(), s)
            .x_desc("circle")
            .y_desc(super::with_axis_unit("max deviation", unit))
            .label_style(font(super::TEXT_PT))
            .axis_desc_style(font(super::TEXT_PT))
            .x_labels(range.2 as usize)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|_| String::new())
            .draw()
            .map_err(draw_err)?;
        let y = (range.0 / 2.0, range.1 * 2.0);
        super::draw_log_labels(root, y, &|v| chart.backend_coord(&(0.5, v)), s)?;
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
        let ring = ShapeStyle::from(&colour(0)).stroke_width(super::stroke(0.8, s));
        chart
            .draw_series(
                above
                    .iter()
                    .map(|&p| Circle::new(p, (2.2 * s) as i32, ring)),
            )
            .map_err(draw_err)?;
        Ok(())
    }
    let size = width.points(0.7);
    let range = (lo, hi, kmax);
    render(
        size,
        &|r, s| plot(r, s, &ys, &above, (range, unit)),
        &|r, s| plot(r, s, &ys, &above, (range, unit)),
    )
}
