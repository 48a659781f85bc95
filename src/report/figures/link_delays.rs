//! The links' own delays tau_ij, with tau_max, the largest, marked: the rate lambda_hat of the
//! bound (5) is computed with tau_max, so the figure shows which link sets it. Few links
//! ([`crate::report::link_delays::FEW_LINKS`]) are one horizontal bar each, labelled `i ← j`
//! and sorted from the largest down; more are drawn as their cumulative count (how many links
//! have tau_ij <= tau), which reads the same at 50 links and at 2,000. A time-varying delay is
//! drawn at its bound, as an open bar or an open circle.

use super::{
    colour, draw_err, draw_mark, draw_rich, legend_row, render, stroke, tick_label, Figure,
    FigureError, Mark, Width, HIGHLIGHT, TEXT_PT,
};
use crate::report::link_delays::{LinkDelay, LinkDelayFacts};
use crate::report::numbers::Quantity;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The height of one bar's row, in points (its label is 8 pt).
const ROW: f64 = 11.0;
/// Points of the figure outside the bars' rows: margins, legend strip, x axis.
const FRAME: f64 = 5.0 + 12.0 + 6.0 + 24.0 + 5.0;
/// The value labels at the bars' ends.
const VALUE: RGBColor = RGBColor(70, 70, 70);

/// tau_max in a legend: `τ_{max} = 0.275 s` (a subscript, [`super::draw_rich`]).
fn tau_max_label(f: &LinkDelayFacts) -> String {
    format!("τ_{{max}} = {} s", Quantity::LinkDelay.text(f.largest))
}

/// The link that attains tau_max, for the mark at it: `1 ← 2`, or `1 ← 2 and 3 more`.
fn attaining_label(f: &LinkDelayFacts) -> String {
    let first = f.attaining.first().map(|&k| f.links[k].name());
    match (first, f.attaining.len()) {
        (Some(name), 1) => name,
        (Some(name), k) => format!("{name} and {} more", k - 1),
        (None, _) => String::new(),
    }
}

/// The links' delays with tau_max marked: bars for few links, the cumulative count for many.
///
/// # Errors
/// [`FigureError::Data`] when there are no links.
pub fn link_delays_figure(f: &LinkDelayFacts, width: Width) -> Result<Figure, FigureError> {
    if f.links.is_empty() {
        return Err(FigureError::Data("the network has no links".into()));
    }
    // Bars: as tall as their rows need; the count: the proportions of the other plots.
    let aspect = if f.few() {
        let (w, _) = width.points(1.0);
        (FRAME + ROW * f.links.len() as f64) / f64::from(w)
    } else {
        0.62
    };
    render(width.points(aspect), &|r, s| plot(r, s, f), &|r, s| {
        plot(r, s, f)
    })
}

/// A bar's value: `0.043`, or `≤ 0.15` for the bound of a time-varying delay.
fn value_label(link: &LinkDelay) -> String {
    match link.expr {
        Some(_) => format!("≤ {}", Quantity::LinkDelay.text(link.bound)),
        None => Quantity::LinkDelay.text(link.bound),
    }
}

/// The legend strip and, below it, the bars (few links) or the cumulative count.
fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    f: &LinkDelayFacts,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let (top, body) = super::legend_and_body(root, s);
    legend_row(&top, s, 0.0, &legend_items(f, f.few()))?;
    let on = Canvas {
        root,
        body: &body,
        s,
    };
    if f.few() {
        bars(on, f)
    } else {
        cumulative(on, f)
    }
}

/// Where a form draws: the whole figure, its plot area below the legend, the scale.
struct Canvas<'a, DB: DrawingBackend> {
    root: &'a DrawingArea<DB, Shift>,
    body: &'a DrawingArea<DB, Shift>,
    s: f64,
}

type Drawn = Result<(), FigureError>;

/// The legend: the bars' kinds (constant, time-varying) or, for the cumulative count, the
/// time-varying links' circles when there are any; then tau_max.
fn legend_items(f: &LinkDelayFacts, bars: bool) -> Vec<(Mark, String)> {
    let mut items = Vec::new();
    if bars && f.varying < f.links.len() {
        items.push((Mark::Swatch(colour(0)), "constant".to_string()));
    }
    if f.varying > 0 {
        let open = if bars {
            Mark::Outline(colour(0))
        } else {
            Mark::Ring(colour(0))
        };
        items.push((open, "time-varying: bound".to_string()));
    }
    let at = if bars {
        Mark::Dashed(HIGHLIGHT, 0.8)
    } else {
        Mark::Dot(HIGHLIGHT)
    };
    items.push((at, tau_max_label(f)));
    items
}

/// One bar per link, the largest on top, labelled `i ← j` on the left and with its delay at
/// its end; the links at tau_max in red, time-varying ones open.
fn bars<DB: DrawingBackend + super::Typeface>(on: Canvas<'_, DB>, f: &LinkDelayFacts) -> Drawn
where
    DB::ErrorType: 'static,
{
    let Canvas { root, body, s } = on;
    let font = TextStyle::from(super::font::<DB>(TEXT_PT, s));
    // Largest first, ties in the spec's order.
    let mut order: Vec<usize> = (0..f.links.len()).collect();
    order.sort_by(|&a, &b| {
        f.links[b]
            .bound
            .total_cmp(&f.links[a].bound)
            .then(a.cmp(&b))
    });
    let names: Vec<String> = order.iter().map(|&k| f.links[k].name()).collect();
    let widest = names
        .iter()
        .map(|n| root.estimate_text_size(n, &font).map(|(w, _)| w))
        .collect::<Result<Vec<u32>, _>>()
        .map_err(draw_err)?
        .into_iter()
        .max()
        .unwrap_or(0);
    let rows = f.links.len() as f64;
    let value = TextStyle::from(super::font::<DB>(TEXT_PT, s)).color(&VALUE);
    let values: Vec<String> = order.iter().map(|&k| value_label(&f.links[k])).collect();
    // The axis reaches far enough right for every bar's value label after its end: a bar of
    // b with a label w wide (backend units) on a plot `across` wide needs b across /
    // (across - w - gap).
    let across = f64::from(body.dim_in_pixel().0) - f64::from(widest) - 18.0 * s;
    let mut xmax = f.largest * 1.05;
    for (&k, text) in order.iter().zip(&values) {
        let (w, _) = root.estimate_text_size(text, &value).map_err(draw_err)?;
        let room = across - f64::from(w) - 6.0 * s;
        if room > 0.0 {
            xmax = xmax.max(f.links[k].bound * across / room);
        }
    }
    let chart = axes(
        body,
        s,
        &font,
        xmax,
        -0.5..rows - 0.5,
        Rows::Bars {
            label_area: widest + (8.0 * s) as u32,
        },
    )?;
    let left = font.pos(Pos::new(HPos::Right, VPos::Center));
    for (row, &k) in order.iter().enumerate() {
        let link = &f.links[k];
        let y = rows - 1.0 - row as f64;
        let c = if f.attains(k) { HIGHLIGHT } else { colour(0) };
        let (a, b) = (
            chart.backend_coord(&(0.0, y + 0.32)),
            chart.backend_coord(&(link.bound, y - 0.32)),
        );
        let b = (b.0.max(a.0 + 1), b.1);
        if link.expr.is_some() {
            super::draw_open_box(root, [a, b], c, s)?;
        } else {
            root.draw(&Rectangle::new([a, b], c.filled()))
                .map_err(draw_err)?;
        }
        let (x0, yc) = chart.backend_coord(&(0.0, y));
        root.draw(&Text::new(
            names[row].clone(),
            (x0 - (4.0 * s) as i32, yc),
            left.clone(),
        ))
        .map_err(draw_err)?;
        draw_rich(root, &values[row], (b.0 + (4.0 * s) as i32, yc), &value, s)?;
    }
    tau_max_line(root, s, &chart, f.largest, (-0.5, rows - 0.5))
}

/// The vertical axis of a form: the bars' rows (no labels or grid: each bar carries its
/// link's label, in `label_area` backend units left of the axis) or the count of links.
enum Rows {
    Bars { label_area: u32 },
    Count,
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart of either form on `body`: the delay in seconds from 0 to `xmax` across, `y`
/// up as `rows` says, with the figures' grid and axis lines at 8 pt.
fn axes<'a, DB: DrawingBackend + 'a>(
    body: &'a DrawingArea<DB, Shift>,
    s: f64,
    font: &TextStyle<'_>,
    xmax: f64,
    y: std::ops::Range<f64>,
    rows: Rows,
) -> Result<Chart<'a, DB>, FigureError>
where
    DB::ErrorType: 'static,
{
    let (area, x_desc) = match rows {
        Rows::Bars { label_area } => (label_area, "link delay (s)"),
        Rows::Count => ((40.0 * s) as u32, "delay τ (s)"),
    };
    let mut chart = ChartBuilder::on(body)
        .margin_top((6.0 * s) as u32)
        .x_label_area_size((24.0 * s) as u32)
        .y_label_area_size(area)
        .build_cartesian_2d(0.0..xmax, y)
        .map_err(draw_err)?;
    let x_label = |x: &f64| tick_label(*x);
    let count = |y: &f64| format!("{y:.0}");
    let mut mesh = chart.configure_mesh();
    super::print_lines(&mut mesh, s)
        .x_desc(x_desc)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_labels(6)
        .x_label_formatter(&x_label);
    match rows {
        Rows::Bars { .. } => mesh.disable_y_mesh().y_labels(0),
        Rows::Count => mesh
            .y_desc("links with delay ≤ τ")
            .y_labels(5)
            .y_label_formatter(&count),
    };
    mesh.draw().map_err(draw_err)?;
    Ok(chart)
}

/// The dashed red line at tau_max across the plot, from `y.0` to `y.1` (data).
fn tau_max_line<DB: DrawingBackend, X, Y>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    tau_max: f64,
    y: (f64, f64),
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    let (x, y0) = chart.backend_coord(&(tau_max, y.0));
    let (_, y1) = chart.backend_coord(&(tau_max, y.1));
    let style = ShapeStyle::from(&HIGHLIGHT).stroke_width(stroke(0.8, s));
    let (dash, gap) = ((3.0 * s) as i32, (2.0 * s) as i32);
    let (lo, hi) = (y0.min(y1), y0.max(y1));
    let mut at = lo;
    while at < hi {
        let end = (at + dash).min(hi);
        root.draw(&PathElement::new(vec![(x, at), (x, end)], style))
            .map_err(draw_err)?;
        at = end + gap;
    }
    Ok(())
}

/// The number of links with tau_ij <= tau against tau, a step for each link, tau_max marked
/// by the dashed line and a dot with the link that attains it; time-varying links as open
/// circles at their bound.
fn cumulative<DB: DrawingBackend + super::Typeface>(on: Canvas<'_, DB>, f: &LinkDelayFacts) -> Drawn
where
    DB::ErrorType: 'static,
{
    let Canvas { root, body, s } = on;
    let font = TextStyle::from(super::font::<DB>(TEXT_PT, s));
    let mut sorted: Vec<(f64, bool)> = f
        .links
        .iter()
        .map(|l| (l.bound, l.expr.is_some()))
        .collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = sorted.len() as f64;
    let xmax = f.largest * 1.08;
    let mut chart = axes(body, s, &font, xmax, 0.0..n * 1.08, Rows::Count)?;
    let mut steps = Vec::with_capacity(2 * sorted.len() + 2);
    steps.push((0.0, 0.0));
    for (k, &(b, _)) in sorted.iter().enumerate() {
        steps.push((b, k as f64));
        steps.push((b, (k + 1) as f64));
    }
    steps.push((xmax, n));
    let steps = super::visible_points(&steps, |p| chart.backend_coord(p), s);
    chart
        .draw_series(LineSeries::new(
            steps,
            ShapeStyle::from(&colour(0)).stroke_width(stroke(1.0, s)),
        ))
        .map_err(draw_err)?;
    tau_max_line(root, s, &chart, f.largest, (0.0, n * 1.08))?;
    let at = chart.backend_coord(&(f.largest, n));
    draw_mark(root, Mark::Dot(HIGHLIGHT), at, 4.5, s)?;
    // Over the dot: a time-varying link at tau_max shows as such.
    for (k, _) in sorted.iter().enumerate().filter(|(_, l)| l.1) {
        let at = chart.backend_coord(&(sorted[k].0, (k + 1) as f64));
        draw_mark(root, Mark::Ring(colour(0)), at, 4.0, s)?;
    }
    // Left of the dot, above the curve, which reaches n only at tau_max.
    let label = format!("link {}", attaining_label(f));
    let red = TextStyle::from(super::font::<DB>(TEXT_PT, s)).color(&HIGHLIGHT);
    let (tw, _) = root.estimate_text_size(&label, &red).map_err(draw_err)?;
    draw_rich(
        root,
        &label,
        (at.0 - tw as i32 - (5.0 * s) as i32, at.1 - (5.0 * s) as i32),
        &red,
        s,
    )
    .map(|_| ())
}
