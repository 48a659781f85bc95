//! The seed's Fig. 2: the desired formation at t = 0 and the leader's reference trajectory;
//! for other families and dimensions, the layout of the network.

use super::{
    colour, draw_err, draw_mark, legend_row, render, stroke, tick_label, Figure, FigureError, Mark,
    Width,
};
use crate::network::Network;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Layout in points: outer margin, legend strip, y label area, x label area.
const MARGIN: f64 = 5.0;
const LEGEND: f64 = 12.0;
const LEFT: f64 = 30.0;
const BOTTOM: f64 = 22.0;
const RIGHT: f64 = 8.0;

const LINK: RGBColor = RGBColor(175, 175, 175);
const REFERENCE: RGBColor = RGBColor(40, 40, 40);
const DISTURBED: RGBColor = RGBColor(0, 0, 0);

struct Scene<'a> {
    positions: &'a [[f64; 2]],
    links: Vec<(usize, usize)>,
    circle: Option<&'a [u32]>,
    disturbed: &'a [usize],
    /// The end of the leader's reference trajectory and the horizon, for a planar formation;
    /// `None` draws the graph alone (no axes, leader or trajectory).
    reference: Option<([f64; 2], f64)>,
    /// (left, bottom) label areas in points: the axes' when there is a reference.
    labels: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
}

/// The desired formation (agents coloured by circle with a key, the disturbed agents ringed,
/// links of N_i as thin grey segments, the leader at the origin) and the leader's reference trajectory over [0, horizon] with
/// constant `leader_velocity`, in metres with equal aspect. Links are directed (i hears j)
/// but drawn as plain segments: on the seed formation and the families every link but the
/// inner-circle ones is mutual, and an arrow per link would clutter the figure. Leader links
/// are not drawn (the caption should say which agents hear the leader).
///
/// # Errors
/// [`FigureError::Data`] unless the formation is planar (`leader_velocity` has 2 entries).
pub fn formation_figure(
    net: &Network,
    leader_velocity: &[f64],
    horizon: f64,
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    let &[vx, vy] = leader_velocity else {
        return Err(FigureError::Data(format!(
            "the formation figure is drawn for planar formations only (dimension 2), this one has dimension {}",
            leader_velocity.len()
        )));
    };
    if !(horizon.is_finite() && horizon >= 0.0 && vx.is_finite() && vy.is_finite()) {
        return Err(FigureError::Data(
            "the reference trajectory needs a finite horizon >= 0 and a finite leader velocity"
                .into(),
        ));
    }
    draw(
        net,
        Some(([vx * horizon, vy * horizon], horizon)),
        disturbed,
        width,
    )
}

/// The layout of a network: as [`formation_figure`] when `reference` (the leader's velocity
/// and the horizon) is planar; otherwise the graph alone as its family lays it out in the
/// plane (agents, links, the disturbed agents ringed and, for circles, the circles' colours),
/// without axes, leader or trajectory: in dimension n != 2 the drawing shows who hears whom,
/// not where the agents are.
///
/// # Errors
/// [`FigureError::Data`] for a planar reference that is not finite.
pub fn layout_figure(
    net: &Network,
    reference: Option<(&[f64], f64)>,
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    match reference {
        Some((v, horizon)) if v.len() == 2 => formation_figure(net, v, horizon, disturbed, width),
        _ => draw(net, None, disturbed, width),
    }
}

fn draw(
    net: &Network,
    reference: Option<([f64; 2], f64)>,
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    let positions = net.positions();
    let g = net.graph();
    let links: Vec<(usize, usize)> = (0..net.agents())
        .flat_map(|i| g.neighbours(i).iter().map(move |&j| (i, j as usize)))
        .filter(|&(i, j)| i < j || !g.hears(j, i))
        .collect();
    // Data extent: agents and, with a reference, the leader and the trajectory's end.
    let (mut x0, mut x1, mut y0, mut y1) = match reference {
        Some((end, _)) => (
            end[0].min(0.0),
            end[0].max(0.0),
            end[1].min(0.0),
            end[1].max(0.0),
        ),
        None => (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
    };
    for p in positions {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-3);
    let pad = 0.06 * span;
    let (mut x, mut y) = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));
    let labels = if reference.is_some() {
        (LEFT, BOTTOM)
    } else {
        (0.0, 0.0)
    };
    // Equal aspect: metres per point the same on both axes; the height follows the data
    // within [0.45, 1.0] of the width, and the shorter axis range grows to fill.
    let w = width.points(1.0).0 as f64;
    let pw = w - 2.0 * MARGIN - labels.0 - RIGHT;
    let ph = (pw * (y.1 - y.0) / (x.1 - x.0))
        .clamp(0.45 * w * width.max_aspect(), width.max_aspect() * w);
    let want_dy = (x.1 - x.0) * ph / pw;
    if want_dy > y.1 - y.0 {
        let grow = 0.5 * (want_dy - (y.1 - y.0));
        y = (y.0 - grow, y.1 + grow);
    } else {
        let want_dx = (y.1 - y.0) * pw / ph;
        let grow = 0.5 * (want_dx - (x.1 - x.0));
        x = (x.0 - grow, x.1 + grow);
    }
    let rows = if net.circle_indices().is_some() {
        2.0
    } else {
        1.0
    };
    let height = ph + 2.0 * MARGIN + rows * LEGEND + labels.1;
    let size = (w as u32, height.round() as u32);
    let scene = Scene {
        positions,
        links,
        circle: net.circle_indices(),
        disturbed,
        reference,
        labels,
        x,
        y,
    };
    render(size, &|r, s| plot(r, s, &scene), &|r, s| plot(r, s, &scene))
}

fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    sc: &Scene<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let inner = root.margin(
        (MARGIN * s) as u32,
        (MARGIN * s) as u32,
        (MARGIN * s) as u32,
        (MARGIN * s) as u32,
    );
    let rows = if sc.circle.is_some() { 2.0 } else { 1.0 };
    let (top, body) = inner.split_vertically((rows * LEGEND * s) as u32);
    let mut lead = match sc.reference {
        Some((_, horizon)) => vec![
            (Mark::Triangle(BLACK), "leader".to_string()),
            (
                Mark::Line(REFERENCE, 1.0),
                format!("reference ({horizon:.0} s)"),
            ),
        ],
        None => Vec::new(),
    };
    if !sc.disturbed.is_empty() {
        lead.push((Mark::Ring(DISTURBED), "disturbed".to_string()));
    }
    let circles = sc
        .circle
        .map_or(0, |c| c.iter().copied().max().unwrap_or(0) as usize);
    let key: Vec<(Mark, String)> = (0..circles.min(12))
        .map(|k| (Mark::Dot(colour(k)), (k + 1).to_string()))
        .collect();
    if key.is_empty() {
        legend_row(&top, s, 0.0, &lead)?;
    } else {
        // Two rows: the marks, then the circles' colours.
        let (a, b) = top.split_vertically((LEGEND * s) as u32);
        legend_row(&a, s, 0.0, &lead)?;
        super::legend_key(&b, s, &[], "circle", &key)?;
    }
    let mut chart = ChartBuilder::on(&body)
        .margin_right((RIGHT * s) as u32)
        .x_label_area_size((sc.labels.1 * s) as u32)
        .y_label_area_size((sc.labels.0 * s) as u32)
        .build_cartesian_2d(sc.x.0..sc.x.1, sc.y.0..sc.y.1)
        .map_err(draw_err)?;
    let p = sc.positions;
    let thin = ShapeStyle::from(&LINK).stroke_width(stroke(0.5, s));
    // Axes only for positions in the plane (with a reference trajectory).
    if sc.reference.is_some() {
        super::print_lines(&mut chart.configure_mesh(), s)
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(font(super::TEXT_PT))
            .axis_desc_style(font(super::TEXT_PT))
            .disable_mesh()
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()
            .map_err(draw_err)?;
    }
    chart
        .draw_series(
            sc.links
                .iter()
                .map(|&(i, j)| PathElement::new(vec![tuple(p[i]), tuple(p[j])], thin)),
        )
        .map_err(draw_err)?;
    let Some((end, _)) = sc.reference else {
        return agents_and_marks(root, &chart, s, sc);
    };
    // Reference trajectory with an arrow head at its end.
    let line = ShapeStyle::from(&REFERENCE).stroke_width(stroke(1.0, s));
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), tuple(end)],
            line,
        )))
        .map_err(draw_err)?;
    let len = (end[0].hypot(end[1])).max(f64::MIN_POSITIVE);
    let plot_w = chart.plotting_area().dim_in_pixel().0 as f64 / s;
    let metres_per_pt = (sc.x.1 - sc.x.0) / plot_w;
    if len > 6.0 * metres_per_pt {
        let (ux, uy) = (end[0] / len, end[1] / len);
        let (a, b) = (6.0 * metres_per_pt, 2.6 * metres_per_pt);
        let base = (end[0] - a * ux, end[1] - a * uy);
        chart
            .draw_series(std::iter::once(Polygon::new(
                vec![
                    tuple(end),
                    (base.0 - b * uy, base.1 + b * ux),
                    (base.0 + b * uy, base.1 - b * ux),
                ],
                REFERENCE.filled(),
            )))
            .map_err(draw_err)?;
    }
    agents_and_marks(root, &chart, s, sc)?;
    let origin = chart.backend_coord(&(0.0, 0.0));
    draw_mark(root, Mark::Triangle(BLACK), origin, 5.0, s)
}

/// The agents as dots (coloured by circle) and a ring around each disturbed one.
fn agents_and_marks<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    s: f64,
    sc: &Scene<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let p = sc.positions;
    let r = (1.7 * s).round() as i32;
    let area = chart.plotting_area();
    for (i, &q) in p.iter().enumerate() {
        let c = match sc.circle {
            Some(ci) => colour(ci[i] as usize - 1),
            None => colour(0),
        };
        area.draw(&Circle::new(tuple(q), r, c.filled()))
            .map_err(draw_err)?;
    }
    for &i in sc.disturbed.iter().filter(|&&i| i < p.len()) {
        let at = chart.backend_coord(&tuple(p[i]));
        draw_mark(root, Mark::Ring(DISTURBED), at, 6.0, s)?;
    }
    Ok(())
}

fn tuple(p: [f64; 2]) -> (f64, f64) {
    (p[0], p[1])
}
