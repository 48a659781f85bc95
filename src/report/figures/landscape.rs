//! The certificate landscape: the margin sigma_bar - sigma_under over the transform.

use super::{
    colour, draw_err, draw_mark, draw_rich, legend_row, render, stroke, tick_label, viridis,
    Figure, FigureError, Mark, Width,
};
use crate::report::landscape::{Landscape, LandscapeKind};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour levels of the map (and its colour bar) over (0, max margin].
const LEVELS: usize = 64;
const UNCERTIFIED: RGBColor = RGBColor(222, 222, 222);
const CONTOUR: RGBColor = RGBColor(0, 0, 0);
/// The margin written as the paper writes it (drawn by `draw_rich`).
const MARGIN_SYMBOL: &str = "σ\u{304} − σ\u{332}";

/// q = 2: heat map of the margin over (alpha_1, alpha_2) in viridis where it is positive,
/// light grey where it is not, the boundary margin = 0 as a black contour (marching
/// squares), the certificate's transform as a labelled cross, and a colour bar. Otherwise:
/// margin against each alpha_k with the others at the optimum, a line at 0 and the
/// optimum marked.
///
/// # Errors
/// [`FigureError::Data`] when the landscape holds no finite margin.
pub fn landscape_figure(l: &Landscape, width: Width) -> Result<Figure, FigureError> {
    match &l.kind {
        LandscapeKind::Map {
            alpha1,
            alpha2,
            margin,
        } => {
            let map = Map::new(alpha1, alpha2, margin)?;
            let size = width.points(0.78);
            render(size, &|r, s| plot_map(r, s, l, &map), &|r, s| {
                plot_map(r, s, l, &map)
            })
        }
        LandscapeKind::Slices(slices) => {
            let all = slices.iter().flat_map(|c| c.margin.iter().copied());
            let (lo, hi) = all
                .filter(|m| m.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), m| {
                    (a.min(m), b.max(m))
                });
            if !lo.is_finite() {
                return Err(FigureError::Data(
                    "the landscape holds no finite margin".into(),
                ));
            }
            let size = width.points(0.62);
            let y = (lo.min(0.0), hi.max(0.0));
            render(size, &|r, s| plot_slices(r, s, l, y), &|r, s| {
                plot_slices(r, s, l, y)
            })
        }
    }
}

/// The map's cells, colours and contour, computed once for both renderings. A cell spans
/// four neighbouring samples; its colour is the level of their mean. The certified part of
/// a cell the contour crosses and the contour itself come from the same marching squares
/// ([`certified_part`]), so no colour pokes past the contour.
struct Map {
    /// The data extent (alpha_1 range, alpha_2 range), grey where not certified.
    extent: [(f64, f64); 2],
    /// Cells whose four corners certify, as runs of equal colour per row: (x0, x1, y0, y1,
    /// colour), each run widened into the certified cells after it and above it so that
    /// abutting edges leave no anti-aliasing seam.
    runs: Vec<(f64, f64, f64, f64, RGBColor)>,
    /// The certified part of each cell the contour crosses, with its colour.
    cut: Vec<(Vec<(f64, f64)>, RGBColor)>,
    /// Segments of margin = 0.
    contour: Vec<[(f64, f64); 2]>,
    max: f64,
}

/// A sample's margin, NaN counted as not certified.
fn signed(x: f64) -> f64 {
    if x.is_nan() {
        -1.0
    } else {
        x
    }
}

/// Where margin = 0 between the samples p (value fp) and q (value fq), linearly.
fn crossing(p: (f64, f64), fp: f64, q: (f64, f64), fq: f64) -> (f64, f64) {
    let t = (fp / (fp - fq)).clamp(0.0, 1.0);
    (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
}

/// A vertex of a cell's certified part, and whether it lies on the contour (a crossing) or
/// is a certified sample.
type Vertex = ((f64, f64), bool);

/// Marching squares on one cell with corners `p` (counter-clockwise from bottom left) and
/// values `f` (NaN counted as not certified, see [`signed`]): the certified polygons, each
/// the corners with f > 0 and the crossings between, in order around the cell. A saddle (the
/// diagonal corners share a sign, the neighbours not) is resolved by the cell mean: when the
/// centre does not certify it splits into a triangle per certified corner. The contour is
/// the polygons' edges between two crossings.
fn certified_part(p: &[(f64, f64); 4], f: &[f64; 4]) -> Vec<Vec<Vertex>> {
    let pos = f.map(|v| v > 0.0);
    let saddle = pos[0] == pos[2] && pos[1] == pos[3] && pos[0] != pos[1];
    let centre = f.iter().sum::<f64>() / 4.0;
    if saddle && centre <= 0.0 {
        return (0..4)
            .filter(|&i| pos[i])
            .map(|i| {
                let (before, after) = ((i + 3) % 4, (i + 1) % 4);
                vec![
                    (crossing(p[before], f[before], p[i], f[i]), true),
                    (p[i], false),
                    (crossing(p[i], f[i], p[after], f[after]), true),
                ]
            })
            .collect();
    }
    let mut poly = Vec::with_capacity(6);
    for i in 0..4 {
        let j = (i + 1) % 4;
        if pos[i] {
            poly.push((p[i], false));
        }
        if pos[i] != pos[j] {
            poly.push((crossing(p[i], f[i], p[j], f[j]), true));
        }
    }
    if poly.len() < 3 {
        Vec::new()
    } else {
        vec![poly]
    }
}

impl Map {
    fn new(a1: &[f64], a2: &[f64], m: &[f64]) -> Result<Map, FigureError> {
        let (n1, n2) = (a1.len(), a2.len());
        if n1 < 2 || n2 < 2 || m.len() != n1 * n2 {
            return Err(FigureError::Data(
                "the landscape map needs at least 2 x 2 samples".into(),
            ));
        }
        let max = m
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        let colour = |v: f64| -> RGBColor {
            let k = if max > 0.0 {
                ((v / max * LEVELS as f64).ceil() as usize).clamp(1, LEVELS)
            } else {
                1
            };
            viridis((k as f64 - 0.5) / LEVELS as f64)
        };
        let v = |r: usize, c: usize| signed(m[r * n1 + c]);
        let corners = |r: usize, c: usize| {
            (
                [
                    (a1[c], a2[r]),
                    (a1[c + 1], a2[r]),
                    (a1[c + 1], a2[r + 1]),
                    (a1[c], a2[r + 1]),
                ],
                [v(r, c), v(r, c + 1), v(r + 1, c + 1), v(r + 1, c)],
            )
        };
        let interior = |r: usize, c: usize| corners(r, c).1.iter().all(|&x| x > 0.0);
        // A cell's colour: the level of its corners' mean, at least the first level.
        let level = |f: &[f64; 4]| colour(f.iter().map(|x| x.max(0.0)).sum::<f64>() / 4.0);
        let (cells1, cells2) = (n1 - 1, n2 - 1);
        let (mut runs, mut cut, mut contour) = (Vec::new(), Vec::new(), Vec::new());
        for r in 0..cells2 {
            let mut c = 0;
            while c < cells1 {
                let (p, f) = corners(r, c);
                if !interior(r, c) {
                    let col = level(&f);
                    for poly in certified_part(&p, &f) {
                        for (k, &(u, on_u)) in poly.iter().enumerate() {
                            let (v, on_v) = poly[(k + 1) % poly.len()];
                            if on_u && on_v {
                                contour.push([u, v]);
                            }
                        }
                        cut.push((poly.into_iter().map(|(at, _)| at).collect(), col));
                    }
                    c += 1;
                    continue;
                }
                let col = level(&f);
                let mut e = c + 1;
                while e < cells1 && interior(r, e) && level(&corners(r, e).1) == col {
                    e += 1;
                }
                // Widen into the next cell when it is certified (it is drawn later and covers
                // the overlap) and into the row above when all of it is.
                let wide = e < cells1 && interior(r, e);
                let x1 = if wide {
                    0.5 * (a1[e] + a1[e + 1])
                } else {
                    a1[e]
                };
                // The row above under the whole widened run, its corner cell included.
                let last = if wide { e } else { e - 1 };
                let y1 = if r + 1 < cells2 && (c..=last).all(|k| interior(r + 1, k)) {
                    0.5 * (a2[r + 1] + a2[r + 2])
                } else {
                    a2[r + 1]
                };
                runs.push((a1[c], x1, a2[r], y1, col));
                c = e;
            }
        }
        Ok(Map {
            extent: [(a1[0], a1[n1 - 1]), (a2[0], a2[n2 - 1])],
            runs,
            cut,
            contour,
            max,
        })
    }
}

fn alpha_name(k: usize) -> String {
    let sub = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    let digits: String = (k + 1)
        .to_string()
        .chars()
        .map(|d| sub[d.to_digit(10).unwrap_or(0) as usize])
        .collect();
    format!("α{digits}")
}

fn plot_map<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    l: &Landscape,
    map: &Map,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let m = (5.0 * s) as u32;
    let inner = root.margin(m, m, m, m);
    let (top, body) = inner.split_vertically((12.0 * s) as u32);
    let (w, _) = body.dim_in_pixel();
    let bar_w = (48.0 * s) as u32;
    let (left, right) = body.split_horizontally(w - bar_w);
    legend_row(
        &top,
        s,
        0.0,
        &[
            (Mark::Line(CONTOUR, 0.7), "margin = 0".into()),
            (Mark::Swatch(UNCERTIFIED), "not certified".into()),
            (Mark::Cross(BLACK), "chosen α".into()),
        ],
    )?;
    let (x, y) = (l.axes[0], l.axes[1]);
    let mut chart = ChartBuilder::on(&left)
        .margin_right((6.0 * s) as u32)
        .x_label_area_size((22.0 * s) as u32)
        .y_label_area_size((34.0 * s) as u32)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(draw_err)?;
    let [ex, ey] = map.extent;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(ex.0, ey.0), (ex.1, ey.1)],
            UNCERTIFIED.filled(),
        )))
        .map_err(draw_err)?;
    chart
        .draw_series(
            map.runs
                .iter()
                .map(|&(x0, x1, y0, y1, c)| Rectangle::new([(x0, y0), (x1, y1)], c.filled())),
        )
        .map_err(draw_err)?;
    // The cut cells, filled and outlined in their own colour (the outline closes the seams
    // between abutting polygons; it spills 0.25 pt past the contour, whose 0.7 pt line covers it).
    for (poly, c) in &map.cut {
        chart
            .draw_series(std::iter::once(Polygon::new(poly.clone(), c.filled())))
            .map_err(draw_err)?;
        let mut ring = poly.clone();
        ring.push(poly[0]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                ring,
                ShapeStyle::from(c).stroke_width(stroke(0.5, s)),
            )))
            .map_err(draw_err)?;
    }
    super::print_lines(&mut chart.configure_mesh(), s)
        .x_desc(alpha_name(0))
        .y_desc(alpha_name(1))
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .disable_mesh()
        .x_labels(8)
        .y_labels(10)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(draw_err)?;
    let line = ShapeStyle::from(&CONTOUR).stroke_width(stroke(0.7, s));
    chart
        .draw_series(
            map.contour
                .iter()
                .map(|seg| PathElement::new(vec![seg[0], seg[1]], line)),
        )
        .map_err(draw_err)?;
    let at = chart.backend_coord(&(l.optimum[0], l.optimum[1]));
    draw_mark(root, Mark::Cross(WHITE), (at.0 + 1, at.1 + 1), 6.0, s)?;
    draw_mark(root, Mark::Cross(BLACK), at, 6.0, s)?;
    colour_bar(&right, s, map.max)
}

fn colour_bar<DB: DrawingBackend + super::Typeface>(
    area: &DrawingArea<DB, Shift>,
    s: f64,
    max: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let top = if max > 0.0 { max } else { 1.0 };
    let f8 = TextStyle::from(font(super::TEXT_PT));
    draw_rich(area, MARGIN_SYMBOL, (0, (5.0 * s) as i32), &f8, s)?;
    let mut bar = ChartBuilder::on(area)
        .margin_top((13.0 * s) as u32)
        .margin_right((2.0 * s) as u32)
        .x_label_area_size((22.0 * s) as u32)
        .right_y_label_area_size((34.0 * s) as u32)
        .build_cartesian_2d(0.0..1.0, 0.0..top)
        .map_err(draw_err)?;
    bar.draw_series((0..LEVELS).map(|k| {
        let (a, b) = (
            top * k as f64 / LEVELS as f64,
            top * (k + 1) as f64 / LEVELS as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((k as f64 + 0.5) / LEVELS as f64).filled(),
        )
    }))
    .map_err(draw_err)?;
    super::print_lines(&mut bar.configure_mesh(), s)
        .disable_mesh()
        .disable_x_axis()
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .y_labels(7)
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

fn plot_slices<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    l: &Landscape,
    y: (f64, f64),
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let LandscapeKind::Slices(slices) = &l.kind else {
        return Ok(());
    };
    let font = |pt: f64| super::font::<DB>(pt, s);
    let (top, body) = super::legend_and_body(root, s);
    let mut items: Vec<(Mark, String)> = slices
        .iter()
        .map(|c| (Mark::Line(colour(c.k), 1.0), alpha_name(c.k)))
        .collect();
    items.push((Mark::Cross(BLACK), format!("T ({})", l.objective_label)));
    legend_row(&top, s, 40.0, &items)?;
    let x = l
        .axes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, w| {
            (a.0.min(w.0), a.1.max(w.1))
        });
    let pad = 0.06 * (y.1 - y.0).max(1e-12);
    let mut chart = ChartBuilder::on(&body)
        .x_label_area_size((22.0 * s) as u32)
        .y_label_area_size((40.0 * s) as u32)
        .build_cartesian_2d(x.0..x.1, y.0 - pad..y.1 + pad)
        .map_err(draw_err)?;
    super::print_lines(&mut chart.configure_mesh(), s)
        .x_desc(if slices.len() == 1 {
            alpha_name(0)
        } else {
            "αₖ (others at T)".to_string()
        })
        .y_desc("certificate margin")
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .x_labels(8)
        .y_labels(7)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x.0, 0.0), (x.1, 0.0)],
            ShapeStyle::from(&BLACK).stroke_width(stroke(0.6, s)),
        )))
        .map_err(draw_err)?;
    for c in slices {
        // Break the curve where the evaluation failed.
        let style = ShapeStyle::from(&colour(c.k)).stroke_width(stroke(1.0, s));
        let mut run: Vec<(f64, f64)> = Vec::new();
        for (&a, &v) in c.alpha.iter().zip(&c.margin) {
            if v.is_finite() {
                run.push((a, v));
            } else if !run.is_empty() {
                chart
                    .draw_series(LineSeries::new(std::mem::take(&mut run), style))
                    .map_err(draw_err)?;
            }
        }
        chart
            .draw_series(LineSeries::new(run, style))
            .map_err(draw_err)?;
        let at = chart.backend_coord(&(l.optimum[c.k], l.optimum_margin));
        draw_mark(root, Mark::Cross(BLACK), at, 6.0, s)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of margin 1 - x^2 - y^2 on a coarse grid, NaN in one corner: every coloured
    /// run covers only cells whose four samples certify, every vertex of a cut polygon is a
    /// certified sample or a point of the contour (where the linear interpolation along its
    /// cell edge is 0), and the contour drawn from the same crossings is a closed curve on
    /// those zeros. The first check found a run widened both sideways and upwards whose
    /// corner reached a cell the contour crosses.
    #[test]
    fn colour_stays_inside_the_contour() {
        let a: Vec<f64> = (0..13).map(|k| -1.2 + 0.2 * f64::from(k)).collect();
        let mut m = Vec::new();
        for y in &a {
            for x in &a {
                m.push(1.0 - x * x - y * y);
            }
        }
        m[0] = f64::NAN;
        let map = Map::new(&a, &a, &m).expect("a map");
        let index = |v: f64| ((v - a[0]) / 0.2).round() as usize;
        let sample = |x: f64, y: f64| 1.0 - x * x - y * y;
        assert!(!map.runs.is_empty() && !map.cut.is_empty());
        for &(x0, x1, y0, y1, _) in &map.runs {
            // The run's cells, including the half cell it overlaps into its neighbours.
            let (c0, c1) = (index(x0), (x1 - a[0]) / 0.2);
            let (r0, r1) = (index(y0), (y1 - a[0]) / 0.2);
            for r in r0..=(r1.ceil() as usize) {
                for c in c0..=(c1.ceil() as usize) {
                    assert!(
                        sample(a[c], a[r]) > 0.0,
                        "run ({x0}, {x1}, {y0}, {y1}) covers ({c}, {r})"
                    );
                }
            }
        }
        let on_grid = |v: f64| ((v - a[0]) / 0.2 - ((v - a[0]) / 0.2).round()).abs() < 1e-9;
        // The linear interpolation of the margin at a point on a cell edge.
        let on_edge = |x: f64, y: f64| {
            let (p, q) = if on_grid(x) {
                let r = ((y - a[0]) / 0.2).floor() as usize;
                ((x, a[r]), (x, a[r + 1]))
            } else {
                let c = ((x - a[0]) / 0.2).floor() as usize;
                ((a[c], y), (a[c + 1], y))
            };
            let (fp, fq) = (sample(p.0, p.1), sample(q.0, q.1));
            let t = if on_grid(x) {
                (y - p.1) / 0.2
            } else {
                (x - p.0) / 0.2
            };
            fp + t * (fq - fp)
        };
        for (poly, _) in &map.cut {
            assert!(poly.len() >= 3);
            for &(x, y) in poly {
                if on_grid(x) && on_grid(y) {
                    // A certified sample, or one exactly on the contour (margin 0).
                    assert!(sample(x, y) > -1e-12, "uncertified corner ({x}, {y})");
                } else {
                    let f = on_edge(x, y);
                    assert!(f.abs() < 1e-9, "({x}, {y}) is not on the contour: {f}");
                }
            }
        }
        // The contour is drawn from the same crossings: every end on a cell edge where the
        // interpolated margin is 0, and every end shared by the segment of the next cell
        // (a closed curve around the disc).
        assert!(map.contour.len() > 20, "{}", map.contour.len());
        for seg in &map.contour {
            for &(x, y) in seg {
                let f = if on_grid(x) && on_grid(y) {
                    sample(x, y)
                } else {
                    on_edge(x, y)
                };
                assert!(f.abs() < 1e-9, "contour end ({x}, {y}): {f}");
                let shared = map
                    .contour
                    .iter()
                    .flatten()
                    .filter(|e| (e.0 - x).abs() < 1e-12 && (e.1 - y).abs() < 1e-12)
                    .count();
                // Two ends meet at each point; four where the curve passes through a sample
                // of margin exactly 0, which four cells share.
                assert!(
                    shared == 2 || (shared == 4 && on_grid(x) && on_grid(y)),
                    "contour end ({x}, {y}) meets {shared} ends"
                );
            }
        }
    }
}
