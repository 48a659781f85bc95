//! The seed's Fig. 4: every robot's deviation over time.

use super::{colour, draw_err, render, Figure, FigureError, Width, FONT_FAMILY};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The seed's Fig. 4: |x_i - x_i*|_2 of every robot over time, coloured by circle (top), and
/// of the undisturbed robots only (bottom). Needs a simulation recorded with `record_every`.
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
    let bottom_max = series
        .iter()
        .filter(|s| !disturbed.contains(&s.0))
        .flat_map(|s| s.1.iter())
        .fold(0.0_f64, |m, p| m.max(p.1));
    fn plot<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        s: f64,
        series: &[(usize, Vec<(f64, f64)>)],
        circle_of: &[u32],
        disturbed: &[usize],
        (t_end, top_max, bottom_max): (f64, f64, f64),
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let font = |pt: f64| (FONT_FAMILY, pt * s).into_font();
        let panels = root.split_evenly((2, 1));
        for (k, panel) in panels.iter().enumerate() {
            let ymax = if k == 0 { top_max } else { bottom_max }.max(1e-12) * 1.08;
            let mut chart = ChartBuilder::on(panel)
                .margin((5.0 * s) as u32)
                .margin_right((12.0 * s) as u32)
                .x_label_area_size((20.0 * s) as u32)
                .y_label_area_size((40.0 * s) as u32)
                .build_cartesian_2d(0.0..t_end, 0.0..ymax)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .x_desc(if k == 1 { "t (s)" } else { "" })
                .y_desc("deviation (m)")
                .label_style(font(7.0))
                .axis_desc_style(font(8.0))
                .y_labels(4)
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.1e}"))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(draw_err)?;
            // Outer circles first, so the inner, larger deviations stay visible on top.
            let mut order: Vec<&(usize, Vec<(f64, f64)>)> = series.iter().collect();
            order.sort_by_key(|s| std::cmp::Reverse(circle_of.get(s.0).copied().unwrap_or(0)));
            for (i, pts) in order {
                let hit = disturbed.contains(i);
                if k == 1 && hit {
                    continue;
                }
                let c = if hit {
                    BLACK
                } else {
                    colour(circle_of.get(*i).copied().unwrap_or(1) as usize - 1)
                };
                let style = ShapeStyle::from(&c).stroke_width((0.8 * s).max(1.0) as u32);
                // Drop points that move the drawn line by less than 0.2 pt: invisible at any
                // zoom a paper is read at, and it keeps the SVG of 220 robots small.
                let px: Vec<(f64, f64)> = pts
                    .iter()
                    .map(|p| {
                        let (x, y) = chart.backend_coord(p);
                        (f64::from(x), f64::from(y))
                    })
                    .collect();
                let keep = super::simplify(&px, 0.2 * s);
                chart
                    .draw_series(LineSeries::new(keep.iter().map(|&k| pts[k]), style))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }
    let size = width.points(0.9);
    let ranges = (t_end, top_max, bottom_max);
    render(
        size,
        &|r, s| plot(r, s, &series, circle_of, disturbed, ranges),
        &|r, s| plot(r, s, &series, circle_of, disturbed, ranges),
    )
}
