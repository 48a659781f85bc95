//! The network of an explicit graph as its matrix: the N x N weights w_ij (row i, the
//! listening agent; column j, the agent it hears) as a heat map, zero entries blank.

use super::{draw_err, render, stroke, tick_label, Figure, FigureError, Width};
use crate::network::Network;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Layout in points: outer margin, legend strip, the gap above the matrix that holds the
/// disturbed columns' marks, the label areas left and below, and the colour bar's width with
/// its labels.
const MARGIN: f64 = 5.0;
const LEGEND: f64 = 12.0;
const MARKS: f64 = 6.0;
const LEFT: f64 = 32.0;
const BOTTOM: f64 = 22.0;
const BAR: f64 = 8.0;
const BAR_AREA: f64 = 46.0;
/// Colour levels of the bar.
const LEVELS: usize = 64;
/// Up to this many agents the cells are separated by a light grid.
const GRID_UP_TO: usize = 40;

const FRAME: RGBColor = RGBColor(0, 0, 0);
const DIAGONAL: RGBColor = RGBColor(175, 175, 175);
const GRID: RGBColor = RGBColor(228, 228, 228);
/// ColorBrewer's Blues and Reds, from their light to their dark end.
const BLUES: [(u8, u8, u8); 2] = [(198, 219, 239), (8, 48, 107)];
const REDS: [(u8, u8, u8); 2] = [(252, 187, 161), (103, 0, 13)];

/// The colour of a weight `w` on a scale of `|w| <= top`: blue for w > 0, red for w < 0,
/// from light (|w| near 0, still clearly apart from the white of no link) to dark (|w| = top).
fn weight_colour(w: f64, top: f64) -> RGBColor {
    let t = if top > 0.0 {
        (w.abs() / top).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let f = 0.2 + 0.8 * t;
    let [a, b] = if w < 0.0 { REDS } else { BLUES };
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The matrix side in points at `width`, with or without the colour bar: the column figure
/// at most square, the wide one at most half as tall as wide.
fn side(width: Width, bar: bool) -> f64 {
    let (w, h) = width.points(width.max_aspect());
    let (w, h) = (f64::from(w), f64::from(h));
    let across = w - 2.0 * MARGIN - LEFT - if bar { BAR_AREA } else { 0.0 } - 8.0;
    let down = h - 2.0 * MARGIN - LEGEND - MARKS - BOTTOM;
    across.min(down).floor()
}

/// The step between labelled agent indices on both axes: the smallest of 1, 2, 5, 10, 20,
/// 50, ... whose labels (about 5 pt per digit at 8 pt, 3 pt apart) fit the cells of the
/// column figure (the smaller one), so that both widths label the same agents.
fn label_step(agents: usize) -> usize {
    let cell = side(Width::Column, true) / agents.max(1) as f64;
    let digits = (agents.max(2) - 1).to_string().len() as f64;
    let need = 5.0 * digits + 3.0;
    let mut step = 1;
    for k in 0.. {
        for m in [1, 2, 5] {
            step = m * 10usize.pow(k);
            if step as f64 * cell >= need {
                return step;
            }
        }
        if step >= agents {
            return step;
        }
    }
    step
}

/// Every how many agents the figure labels a row and a column (1: every one).
pub fn adjacency_label_step(agents: usize) -> usize {
    label_step(agents)
}

/// About four round values over [lo, hi] (steps of 1, 2, 2.5 or 5 times a power of ten).
fn bar_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        return vec![lo];
    }
    let raw = span / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// What the figure draws, computed once for both renderings.
struct Scene<'a> {
    agents: usize,
    /// (i, j, w_ij) of every link.
    cells: Vec<(usize, usize, f64)>,
    disturbed: &'a [usize],
    /// The colour bar's range, `None` when every link has the same weight.
    bar: Option<(f64, f64)>,
    /// The largest |w_ij|, which the darkest colour stands for.
    top: f64,
    /// The one weight of every link, when they are all equal.
    single: Option<f64>,
    step: usize,
    side: f64,
    size: (u32, u32),
    /// The matrix's left edge in points from the figure's left edge.
    x0: f64,
}

/// The N x N matrix of `net`'s links as a heat map: row i is the listening agent, column j
/// the agent it hears, each link a filled cell coloured by its weight w_ij (1 without
/// weights) on the scale of a colour bar (blue positive, red negative, darker for larger
/// |w_ij|), no link blank, the empty diagonal as a grey line, and a triangle above each
/// disturbed agent's column (the agents that hear the disturbance first). When every link has
/// the same weight the legend names it instead of a bar. The cells are filled rectangles at
/// any N; the axes label every agent while the labels fit the cells, else every
/// `label_step`-th; up to 40 agents a light grid separates the cells.
///
/// # Errors
/// [`FigureError::Data`] for a network without agents.
pub fn adjacency_figure(
    net: &Network,
    disturbed: &[usize],
    width: Width,
) -> Result<Figure, FigureError> {
    let agents = net.agents();
    if agents == 0 {
        return Err(FigureError::Data("the network has no agents".into()));
    }
    let g = net.graph();
    let weights = net.weights().map(|w| w.values.as_slice());
    let (offsets, cols) = g.raw_parts();
    let mut cells = Vec::with_capacity(cols.len());
    for i in 0..agents {
        for s in offsets[i]..offsets[i + 1] {
            let w = weights.map_or(1.0, |v| v[s]);
            cells.push((i, cols[s] as usize, w));
        }
    }
    let (lo, hi) = cells
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
            (l.min(c.2), h.max(c.2))
        });
    let top = lo.abs().max(hi.abs());
    let (bar, single) = if cells.is_empty() || hi <= lo {
        (None, cells.first().map(|c| c.2))
    } else if lo < 0.0 && hi > 0.0 {
        (Some((-top, top)), None)
    } else if hi <= 0.0 {
        (Some((-top, 0.0)), None)
    } else {
        (Some((0.0, top)), None)
    };
    let side = side(width, bar.is_some());
    let (w, _) = width.points(1.0);
    let height = 2.0 * MARGIN + LEGEND + MARKS + side + BOTTOM;
    let block = LEFT + side + if bar.is_some() { BAR_AREA } else { 0.0 };
    let x0 = ((f64::from(w) - block) / 2.0).max(MARGIN) + LEFT;
    let scene = Scene {
        agents,
        cells,
        disturbed,
        bar,
        top,
        single,
        step: label_step(agents),
        side,
        size: (w, height.round() as u32),
        x0,
    };
    render(scene.size, &|r, s| plot(r, s, &scene), &|r, s| {
        plot(r, s, &scene)
    })
}

fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    sc: &Scene<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let px = |pt: f64| (pt * s).round() as i32;
    let font = TextStyle::from(super::font::<DB>(super::TEXT_PT, s));
    let n = sc.agents as f64;
    let (x0, y0) = (sc.x0, MARGIN + LEGEND + MARKS);
    let cell = sc.side / n;
    // Cell (i, j) spans [x0 + j c, x0 + (j + 1) c] x [y0 + i c, y0 + (i + 1) c], in points.
    let at = |i: f64, j: f64| (px(x0 + j * cell), px(y0 + i * cell));
    legend(root, s, sc, &font)?;
    if sc.agents <= GRID_UP_TO {
        let grid = ShapeStyle::from(&GRID).stroke_width(stroke(0.5, s));
        for k in 1..sc.agents {
            let k = k as f64;
            root.draw(&PathElement::new(vec![at(k, 0.0), at(k, n)], grid))
                .map_err(draw_err)?;
            root.draw(&PathElement::new(vec![at(0.0, k), at(n, k)], grid))
                .map_err(draw_err)?;
        }
    }
    root.draw(&PathElement::new(
        vec![at(0.0, 0.0), at(n, n)],
        ShapeStyle::from(&DIAGONAL).stroke_width(stroke(0.5, s)),
    ))
    .map_err(draw_err)?;
    for &(i, j, w) in &sc.cells {
        let (a, b) = (at(i as f64, j as f64), at(i as f64 + 1.0, j as f64 + 1.0));
        // At least one backend unit across, so that a cell of a large network stays visible.
        let b = (b.0.max(a.0 + 1), b.1.max(a.1 + 1));
        root.draw(&Rectangle::new([a, b], weight_colour(w, sc.top).filled()))
            .map_err(draw_err)?;
    }
    root.draw(&Rectangle::new(
        [at(0.0, 0.0), at(n, n)],
        ShapeStyle::from(&FRAME).stroke_width(stroke(0.6, s)),
    ))
    .map_err(draw_err)?;
    // Ticks and labels at the cells' centres: columns below, rows on the left.
    let tick = ShapeStyle::from(&FRAME).stroke_width(stroke(0.6, s));
    let below = font.pos(Pos::new(HPos::Center, VPos::Top));
    let left = font.pos(Pos::new(HPos::Right, VPos::Center));
    for k in (0..sc.agents).step_by(sc.step) {
        let c = k as f64 + 0.5;
        let (x, y) = at(n, c);
        root.draw(&PathElement::new(vec![(x, y), (x, y + px(3.0))], tick))
            .map_err(draw_err)?;
        root.draw(&Text::new(k.to_string(), (x, y + px(4.5)), below.clone()))
            .map_err(draw_err)?;
        let (x, y) = at(c, 0.0);
        root.draw(&PathElement::new(vec![(x - px(3.0), y), (x, y)], tick))
            .map_err(draw_err)?;
        root.draw(&Text::new(k.to_string(), (x - px(4.5), y), left.clone()))
            .map_err(draw_err)?;
    }
    let (mid_x, bottom) = at(n, n / 2.0);
    root.draw(&Text::new(
        "j, the agent heard",
        (mid_x, bottom + px(13.5)),
        below.clone(),
    ))
    .map_err(draw_err)?;
    let (left_edge, mid_y) = at(n / 2.0, 0.0);
    let digits = (sc.agents.max(2) - 1).to_string().len() as f64;
    let title_x = left_edge - px(4.5 + 5.2 * digits + 3.0);
    let rotated = font
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    root.draw(&Text::new(
        "i, the listening agent",
        (title_x, mid_y),
        rotated,
    ))
    .map_err(draw_err)?;
    // The disturbed agents' columns, marked above the matrix.
    for &d in sc.disturbed.iter().filter(|&&d| d < sc.agents) {
        let (x, y) = at(0.0, d as f64 + 0.5);
        down_triangle(root, (x, y - px(1.0)), s)?;
    }
    if let Some((lo, hi)) = sc.bar {
        colour_bar(root, s, sc, (lo, hi), &font)?;
    }
    Ok(())
}

/// A filled triangle 4 pt wide pointing down at (x, y), its tip there.
fn down_triangle<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let h = (2.0 * s).round() as i32;
    root.draw(&Polygon::new(
        vec![(x, y), (x - h, y - 2 * h), (x + h, y - 2 * h)],
        FRAME.filled(),
    ))
    .map_err(draw_err)
}

/// The legend strip: the disturbed mark and, when every link has one weight, a swatch of it.
fn legend<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    sc: &Scene<'_>,
    font: &TextStyle<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let px = |pt: f64| (pt * s).round() as i32;
    let y = px(MARGIN + LEGEND / 2.0);
    let mut x = px(sc.x0 - LEFT + 2.0);
    if !sc.disturbed.is_empty() {
        down_triangle(root, (x + px(2.0), y + px(2.0)), s)?;
        x += px(7.0);
        x += super::draw_rich(root, "disturbed agent's column", (x, y), font, s)? + px(8.0);
    }
    if let Some(w) = sc.single {
        let text = if sc.bar.is_none() && (w - 1.0).abs() == 0.0 {
            "link".to_string()
        } else {
            format!("link of weight {}", tick_label(w))
        };
        super::draw_mark(
            root,
            super::Mark::Swatch(weight_colour(w, sc.top)),
            (x + px(2.5), y),
            4.0,
            s,
        )?;
        x += px(7.0);
        super::draw_rich(root, &text, (x, y), font, s)?;
    }
    Ok(())
}

/// The weight scale, right of the matrix and as tall as it: the colours from `lo` to `hi`
/// (bottom to top) with round values labelled on its right and "weight" above it.
fn colour_bar<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    sc: &Scene<'_>,
    (lo, hi): (f64, f64),
    font: &TextStyle<'_>,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let px = |pt: f64| (pt * s).round() as i32;
    let left = sc.x0 + sc.side + 8.0;
    let (top, bottom) = (MARGIN + LEGEND + MARKS, MARGIN + LEGEND + MARKS + sc.side);
    let y_of = |v: f64| bottom - (v - lo) / (hi - lo) * sc.side;
    for k in 0..LEVELS {
        let (a, b) = (
            lo + (hi - lo) * k as f64 / LEVELS as f64,
            lo + (hi - lo) * (k + 1) as f64 / LEVELS as f64,
        );
        root.draw(&Rectangle::new(
            [(px(left), px(y_of(b))), (px(left + BAR), px(y_of(a)))],
            weight_colour(0.5 * (a + b), sc.top).filled(),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&Rectangle::new(
        [(px(left), px(top)), (px(left + BAR), px(bottom))],
        ShapeStyle::from(&FRAME).stroke_width(stroke(0.5, s)),
    ))
    .map_err(draw_err)?;
    let tick = ShapeStyle::from(&FRAME).stroke_width(stroke(0.6, s));
    let right = font.pos(Pos::new(HPos::Left, VPos::Center));
    for v in bar_ticks(lo, hi) {
        let y = px(y_of(v));
        root.draw(&PathElement::new(
            vec![(px(left + BAR), y), (px(left + BAR + 3.0), y)],
            tick,
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            tick_label(v),
            (px(left + BAR + 4.5), y),
            right.clone(),
        ))
        .map_err(draw_err)?;
    }
    let above = font.pos(Pos::new(HPos::Left, VPos::Bottom));
    root.draw(&Text::new("weight", (px(left), px(top - 2.0)), above))
        .map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_told_apart_by_sign_and_size() {
        let (light, dark) = (weight_colour(0.1, 1.0), weight_colour(1.0, 1.0));
        // Darker (a smaller sum of channels) for a larger weight, and never white.
        let sum = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        assert!(sum(dark) < sum(light) && sum(light) < 3 * 240);
        // Negative weights are red (red channel above blue), positive ones blue.
        let neg = weight_colour(-0.5, 1.0);
        let pos = weight_colour(0.5, 1.0);
        assert!(neg.0 > neg.2 && pos.2 > pos.0, "{neg:?} {pos:?}");
    }

    #[test]
    fn labels_thin_out_as_the_network_grows() {
        assert_eq!(label_step(5), 1);
        assert_eq!(adjacency_label_step(10), 1);
        assert!(adjacency_label_step(50) > 1);
        for n in [50, 100, 300, 1000] {
            let step = label_step(n);
            let cell = side(Width::Column, true) / n as f64;
            let digits = (n - 1).to_string().len() as f64;
            assert!(step as f64 * cell >= 5.0 * digits + 3.0, "{n}: {step}");
        }
        assert_eq!(bar_ticks(0.0, 1.0), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(bar_ticks(-2.0, 2.0), vec![-2.0, -1.0, 0.0, 1.0, 2.0]);
    }
}
