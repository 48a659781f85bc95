//! The seed's Fig. 4: every agent's deviation over time.

use super::{colour, draw_err, render, viridis, Figure, FigureError, Width};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

/// How the deviation figure colours its agents.
#[derive(Clone, Copy, Debug)]
pub enum Colouring<'a> {
    /// By circle (1-based, as the paper counts), one colour per circle with a key.
    Circles(&'a [u32]),
    /// By graph distance from the disturbance along the flow of information, from dark
    /// (the disturbed agents) to light (the farthest), with a key of a few distances; agents
    /// no disturbance reaches in grey.
    Distance(&'a [Option<usize>]),
}

const UNREACHED: RGBColor = RGBColor(160, 160, 160);

impl Colouring<'_> {
    /// The colour of agent i; `far` is the farthest group coloured apart (circles: the
    /// last; distances: the farthest the log panel shows, farther ones share its colour).
    fn of(self, i: usize, far: usize) -> RGBColor {
        match self {
            Colouring::Circles(c) => colour(c.get(i).copied().unwrap_or(1) as usize - 1),
            Colouring::Distance(d) => match d.get(i).copied().flatten() {
                Some(k) => distance_colour(k, far),
                None => UNREACHED,
            },
        }
    }

    /// Agents in drawing order: the far ones first, so the near, larger deviations stay
    /// visible on top (unreached agents first of all).
    fn rank(self, i: usize) -> std::cmp::Reverse<usize> {
        std::cmp::Reverse(match self {
            Colouring::Circles(c) => c.get(i).copied().unwrap_or(0) as usize,
            Colouring::Distance(d) => d.get(i).copied().flatten().unwrap_or(usize::MAX),
        })
    }

    /// The legend's title and its items, up to the group `far`; `beyond` when agents farther
    /// share its colour (its label reads `far+`).
    fn key(self, far: usize, beyond: bool) -> (&'static str, Vec<(super::Mark, String)>) {
        match self {
            Colouring::Circles(_) => (
                "circle",
                (0..far)
                    .map(|k| (super::Mark::Line(colour(k), 1.0), format!("{}", k + 1)))
                    .collect(),
            ),
            Colouring::Distance(_) => {
                // Distance 0 is the disturbed agents, in black. Every distance from 1 up to
                // 8; beyond, five evenly spread from 1 to the farthest.
                let shown: Vec<usize> = if far <= 8 {
                    (1..=far).collect()
                } else {
                    (0..5)
                        .map(|k| 1 + ((k * (far - 1)) as f64 / 4.0).round() as usize)
                        .collect()
                };
                (
                    "distance",
                    shown
                        .into_iter()
                        .map(|d| {
                            let label = if d == far && beyond {
                                format!("{d}+")
                            } else {
                                d.to_string()
                            };
                            (super::Mark::Line(distance_colour(d, far), 1.0), label)
                        })
                        .collect(),
                )
            }
        }
    }
}

/// Viridis from its dark end (distance 1) to 0.85 at `far` and beyond; its lightest yellow
/// is too faint for a thin line on white.
fn distance_colour(d: usize, far: usize) -> RGBColor {
    let d = d.clamp(1, far.max(1));
    viridis(if far <= 1 {
        0.0
    } else {
        0.85 * (d - 1) as f64 / (far - 1) as f64
    })
}

/// The seed's Fig. 4: |x_i - x_i*|_2 of every robot over time, coloured by circle with a
/// key, the disturbed robot in black: on a linear axis (top) and on a log axis down to the
/// integrator's resolution (bottom), where the far circles are visible. Needs a simulation recorded with `record_every`.
///
/// # Errors
/// [`FigureError::Data`] without a trajectory, or when no deviation exceeds the integrator's
/// resolution (nothing to draw on a log axis).
pub fn deviations_figure(
    sim: &Simulation,
    circle_of: &[u32],
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    deviations_coloured(sim, Colouring::Circles(circle_of), disturbed, width)
}

/// [`deviations_figure`] with the agents coloured by `colouring`.
///
/// # Errors
/// As [`deviations_figure`].
pub fn deviations_coloured(
    sim: &Simulation,
    colouring: Colouring<'_>,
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
    if !(top_max > 0.0 && top_max.is_finite() && resolved_min.is_finite()) {
        return Err(FigureError::Data(
            "no deviation exceeds the integrator's resolution, so there is nothing to draw".into(),
        ));
    }
    // The groups coloured apart: every circle; the distances up to the farthest with a
    // deviation on the log panel (resolved, and above its lowest decade), at least 1.
    let hi = top_max * 2.0;
    let log_floor = 10f64.powf(resolved_min.max(hi * 1e-9).log10().floor());
    let (far, beyond) = match colouring {
        Colouring::Circles(c) => (c.iter().copied().max().unwrap_or(1) as usize, false),
        Colouring::Distance(d) => {
            let seen = series
                .iter()
                .filter(|(_, pts)| {
                    pts.iter()
                        .enumerate()
                        .any(|(r, p)| p.1 > floor[r] && p.1 >= log_floor)
                })
                .filter_map(|(i, _)| d.get(*i).copied().flatten())
                .max()
                .unwrap_or(1)
                .max(1);
            let farthest = d.iter().flatten().copied().max().unwrap_or(0);
            (seen, farthest > seen)
        }
    };
    fn plot<DB: DrawingBackend + super::Typeface>(
        root: &DrawingArea<DB, Shift>,
        s: f64,
        series: &[(usize, Vec<(f64, f64)>)],
        (colouring, far, beyond): (Colouring<'_>, usize, bool),
        (disturbed, unit): (&[usize], &str),
        floor: &[f64],
        (t_end, t_linear, top_max, log_min): (f64, f64, f64, f64),
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let font = |pt: f64| super::font::<DB>(pt, s);
        let (top, body) = super::legend_and_body(root, s);
        let lead = [(super::Mark::Line(BLACK, 1.0), "disturbed".to_string())];
        let (title, key) = colouring.key(far, beyond);
        super::legend_key(&top, s, &lead, title, &key)?;
        let (scale, scale_name) = super::deviation_scale(top_max, unit);
        let panels = body.split_evenly((2, 1));
        // Outer circles (far agents) first, so the inner, larger deviations stay visible on
        // top.
        let mut order: Vec<&(usize, Vec<(f64, f64)>)> = series.iter().collect();
        order.sort_by_key(|s| colouring.rank(s.0));
        let colour_of = |i: usize| {
            if disturbed.contains(&i) {
                BLACK
            } else {
                colouring.of(i, far)
            }
        };
        let line = |i: usize| ShapeStyle::from(&colour_of(i)).stroke_width(super::stroke(0.6, s));
        // Top: linear, every agent, in a unit that keeps the ticks plain decimals.
        {
            let ymax = top_max.max(1e-12) / scale * 1.08;
            let mut chart = ChartBuilder::on(&panels[0])
                .margin_top((4.0 * s) as u32)
                .margin_bottom((4.0 * s) as u32)
                .x_label_area_size((14.0 * s) as u32)
                .y_label_area_size((38.0 * s) as u32)
                .build_cartesian_2d(0.0..t_linear, 0.0..ymax)
                .map_err(draw_err)?;
            super::print_lines(&mut chart.configure_mesh(), s)
                .y_desc(super::with_axis_unit("deviation", &scale_name))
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
                    .map(|&(t, d)| (t, d / scale))
                    .collect();
                let kept = super::visible_points(&scaled, |p| chart.backend_coord(p), s);
                chart
                    .draw_series(LineSeries::new(kept, line(*i)))
                    .map_err(draw_err)?;
            }
        }
        // Bottom: log, every agent down to the integrator's resolution.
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
            .y_desc(super::with_axis_unit("deviation", unit))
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
    // Metres for the formations, no unit for custom states.
    let unit = sim.unit.trim();
    let ranges = (t_end, t_linear, top_max, resolved_min);
    let paint = (colouring, far, beyond);
    render(
        size,
        &|r, s| plot(r, s, &series, paint, (disturbed, unit), &floor, ranges),
        &|r, s| plot(r, s, &series, paint, (disturbed, unit), &floor, ranges),
    )
}
