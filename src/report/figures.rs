//! Figures for papers, drawn with plotters into SVG and into 300 dpi PNG, with DejaVu Sans
//! embedded in the binary (registered once), so no system font is needed. Sizes: one IEEE
//! column (3.5 in) or the double-column width (7.16 in); type at 8 pt. The same drawing
//! code renders both outputs; the PNG is the SVG's geometry scaled by 300/72. Output bytes
//! depend only on the data (no timestamps).

use crate::sim::{Simulation, Sweep};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

/// The embedded font and the family name figures use.
static DEJAVU: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
pub const FONT_FAMILY: &str = "DejaVu Sans";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, DEJAVU)
            .unwrap_or_else(|_| panic!("internal: the embedded DejaVu Sans font does not load"));
    });
}

/// Figure width.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Width {
    /// 3.5 in, one IEEE column.
    Column,
    /// 7.16 in, the full page width of a two-column paper.
    Double,
}

impl Width {
    /// (width, height) in points (1/72 in).
    fn points(self, aspect: f64) -> (u32, u32) {
        let w = match self {
            Width::Column => 252.0,
            Width::Double => 515.5,
        };
        (w as u32, (w * aspect) as u32)
    }
}

/// One figure in both formats.
#[derive(Clone, Debug)]
pub struct Figure {
    pub svg: String,
    pub png: Vec<u8>,
    /// Size in points.
    pub size: (u32, u32),
}

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("drawing failed: {0}")]
    Draw(String),
    #[error("{0}")]
    Data(String),
}

fn draw_err<E: std::fmt::Debug>(e: E) -> FigureError {
    FigureError::Draw(format!("{e:?}"))
}

/// Circle colours: a fixed qualitative palette (Tableau 10), repeated.
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

fn colour(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Render `draw` (which works in points, scaled by `s`) to SVG and PNG.
// The closures must be higher-ranked over the backends' buffer lifetimes, which a type
// alias cannot express without naming them; hence the long types.
#[allow(clippy::type_complexity)]
fn render(
    size: (u32, u32),
    draw: &dyn Fn(&DrawingArea<SVGBackend<'_>, Shift>, f64) -> Result<(), FigureError>,
    draw_png: &dyn Fn(&DrawingArea<BitMapBackend<'_>, Shift>, f64) -> Result<(), FigureError>,
) -> Result<Figure, FigureError> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root, 1.0)?;
        root.present().map_err(draw_err)?;
    }
    let s = 300.0 / 72.0;
    let px = ((size.0 as f64 * s) as u32, (size.1 as f64 * s) as u32);
    let mut buf = vec![0u8; (px.0 * px.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, px).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw_png(&root, s)?;
        root.present().map_err(draw_err)?;
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&buf, px.0, px.1, image::ColorType::Rgb8)
        .map_err(draw_err)?;
    Ok(Figure { svg, png, size })
}

use image::ImageEncoder;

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
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), style))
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
