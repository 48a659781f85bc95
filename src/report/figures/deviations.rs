//! The seed's Fig. 4: every robot's deviation over time.

use super::{colour, draw_err, render, Figure, FigureError, Width};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The seed's Fig. 4: |x_i - x_i*|_2 of every robot over time, coloured by circle with a
/// key, the disturbed robot in black: on a linear axis (top) and on a log axis down to the
/// integrator's resolution (bottom), where the far circles are visible. Needs a simulation recorded with `record_every`.
pub fn deviations_figure(
    sim: &Simulation,
    circle_of: &[u32],
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    let tr = sim
        .trajectory
        .as_ref()
        .ok_or_else(|| FigureError::Data("the simulation recorded no trajectory".into()))?;
    let agents = sim.agents;
    let rows = tr.times.len();
    let t_end = tr.times.last().copied().unwrap_or(1.0);
    let series: Vec<(usize, Vec<(f64, f64)>)> = (0..agents)
        .map(|i| {
            (
                i,
                (0..rows)
                    .map(|r| (tr.times[r], tr.deviations[r * agents + i]))
                    .collect(),
            )
        })
        .collect();
    let top_max = series
        .iter()
        .flat_map(|s| s.1.iter())
        .fold(0.0_f64, |m, p| m.max(p.1));
    let circles = circle_of.iter().copied().max().unwrap_or(1) as usize;
    // The linear panel ends once every deviation stays below 1% of the peak (rounded up to
    // a multiple of 10 s): beyond, it would only draw zero.
    let quiet = (0..rows)
        .rev()
        .find(|&r| (0..agents).any(|i| tr.deviations[r * agents + i] > 0.01 * top_max))
        .map_or(t_end, |r| tr.times[(r + 1).min(rows - 1)]);
    let t_linear = ((quiet / 10.0).ceil() * 10.0).clamp(10.0_f64.min(t_end), t_end);
    // Below its integration allowance a deviation is not resolved: the log panel ends there.
    let floor: Vec<f64> = if sim.max_allowance.is_some() {
        tr.allowance.clone()
    } else {
        vec![0.0; rows]
    };
    let resolved_min = series
        .iter()
        .flat_map(|s| s.1.iter().enumerate())
        .filter(|(r, p)| p.1 > floor[*r] && p.1 > 0.0)
        .fold(f64::INFINITY, |m, (_, p)| m.min(p.1));
    fn plot<DB: DrawingBackend + super::Typeface>(
        root: &DrawingArea<DB, Shift>,
        s: f64,
        series: &[(usize, Vec<(f64, f64)>)],
        circle_of: &[u32],
        disturbed: &[usize],
        floor: &[f64],
        (t_end, t_linear, top_max, log_min, circles): (f64, f64, f64, f64, usize),
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let font = |pt: f64| super::font::<DB>(pt, s);
        let (top, body) = super::legend_and_body(root, s);
        let lead = [(super::Mark::Line(BLACK, 1.0), "disturbed".to_string())];
        let key: Vec<(super::Mark, String)> = (0..circles)
            .map(|k| (super::Mark::Line(colour(k), 1.0), format!("{}", k + 1)))
            .collect();
        super::legend_key(&top, s, &lead, "circle", &key)?;
        let (unit, unit_name) = super::length_unit(top_max);
        let panels = body.split_evenly((2, 1));
        // Outer circles first, so the inner, larger deviations stay visible on top.
        let mut order: Vec<&(usize, Vec<(f64, f64)>)> = series.iter().collect();
        order.sort_by_key(|s| std::cmp::Reverse(circle_of.get(s.0).copied().unwrap_or(0)));
        let colour_of = |i: usize| {
            if disturbed.contains(&i) {
                BLACK
            } else {
                colour(circle_of.get(i).copied().unwrap_or(1) as usize - 1)
            }
        };
        let line = |i: usize| ShapeStyle::from(&colour_of(i)).stroke_width(super::stroke(0.6, s));
        // Top: linear, every robot, in a unit that keeps the ticks plain decimals.
        {
            let ymax = top_max.max(1e-12) / unit * 1.08;
            let mut chart = ChartBuilder::on(&panels[0])
                .margin_top((4.0 * s) as u32)
                .margin_bottom((4.0 * s) as u32)
                .x_label_area_size((14.0 * s) as u32)
                .y_label_area_size((38.0 * s) as u32)
                .build_cartesian_2d(0.0..t_linear, 0.0..ymax)
                .map_err(draw_err)?;
            super::print_lines(&mut chart.configure_mesh(), s)
                .y_desc(format!("deviation ({unit_name})"))
                .label_style(font(super::TEXT_PT))
                .axis_desc_style(font(super::TEXT_PT))
                .y_labels(4)
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| super::tick_label(*y))
                .draw()
                .map_err(draw_err)?;
            for (i, pts) in &order {
                let scaled: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.0 <= t_linear)
                    .map(|&(t, d)| (t, d / unit))
                    .collect();
                let kept = super::visible_points(&scaled, |p| chart.backend_coord(p), s);
                chart
                    .draw_series(LineSeries::new(kept, line(*i)))
                    .map_err(draw_err)?;
            }
        }
        // Bottom: log, every robot down to the integrator's resolution.
        let hi = top_max.max(1e-300) * 2.0;
        let lo = log_min.max(hi * 1e-9);
        let y = (
            10f64.powf(lo.log10().floor()),
            10f64.powf(hi.log10().ceil()),
        );
        let mut chart = ChartBuilder::on(&panels[1])
            .margin_top((6.0 * s) as u32)
            .x_label_area_size((26.0 * s) as u32)
            .y_label_area_size((38.0 * s) as u32)
            .build_cartesian_2d(0.0..t_end, (y.0..y.1).log_scale())
            .map_err(draw_err)?;
        super::print_lines(&mut chart.configure_mesh(), s)
            .x_desc("t (s)")
            .y_desc("deviation (m)")
            .label_style(font(super::TEXT_PT))
            .axis_desc_style(font(super::TEXT_PT))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|_| String::new())
            .draw()
            .map_err(draw_err)?;
        let ks = super::decades(y.0, y.1);
        super::draw_decade_labels(root, &ks, &|v| chart.backend_coord(&(0.0, v)), s)?;
        for (i, pts) in &order {
            // Runs of resolved samples; the curve ends where the run stops resolving it.
            let mut run: Vec<(f64, f64)> = Vec::new();
            let mut flush = |run: &mut Vec<(f64, f64)>| -> Result<(), FigureError> {
                if run.len() > 1 {
                    let kept = super::visible_points(run, |p| chart.backend_coord(p), s);
                    chart
                        .draw_series(LineSeries::new(kept, line(*i)))
                        .map_err(draw_err)?;
                }
                run.clear();
                Ok(())
            };
            for (r, &p) in pts.iter().enumerate() {
                if p.1 > floor[r] && p.1 >= y.0 {
                    run.push(p);
                } else {
                    flush(&mut run)?;
                }
            }
            flush(&mut run)?;
        }
        Ok(())
    }
    let size = width.points(0.9);
    let ranges = (t_end, t_linear, top_max, resolved_min, circles);
    render(
        size,
        &|r, s| plot(r, s, &series, circle_of, disturbed, &floor, ranges),
        &|r, s| plot(r, s, &series, circle_of, disturbed, &floor, ranges),
    )
}
