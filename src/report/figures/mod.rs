//! Figures for papers, drawn with plotters into SVG and into 300 dpi PNG, with DejaVu Sans
//! embedded in the binary (registered once), so no system font is needed. Sizes: one IEEE
//! column (3.5 in) or the double-column width (7.16 in); type at 8 pt. The same drawing
//! code renders both outputs; the PNG is the SVG's geometry scaled by 300/72. Output bytes
//! depend only on the data (no timestamps).

mod adjacency;
mod bound;
mod delay;
mod deviations;
mod formation;
mod landscape;
mod link_delays;
mod per_circle;
mod per_distance;
mod string;

pub use adjacency::{adjacency_figure, adjacency_label_step};
pub use bound::bound_figure;
pub use delay::{delay_figure, delay_figure_of};
pub use deviations::{deviations_coloured, deviations_figure, Colouring};
pub use formation::{formation_figure, layout_figure};
pub use landscape::landscape_figure;
pub use link_delays::link_delays_figure;
pub use per_circle::{per_circle_figure, per_circle_figure_in};
pub use per_distance::{per_distance_figure, per_distance_figure_in, shown_runs, MAX_LINES};
pub use string::{shows_every_agent, string_figure};

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::{Once, OnceLock};

/// The embedded sans font (the figures' default) and its family name.
pub(crate) static DEJAVU: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
pub const FONT_FAMILY: &str = "DejaVu Sans";
/// The serif family (`[report] font = "serif"`): Typst's own Libertinus Serif, the body font
/// of report.pdf, embedded with Typst's fonts.
pub const SERIF_FAMILY: &str = "Libertinus Serif";

pub use crate::spec::FigureFont;

/// The family name a figure's SVG names and plotters draws with.
pub fn family(font: FigureFont) -> &'static str {
    match font {
        FigureFont::Sans => FONT_FAMILY,
        FigureFont::Serif => SERIF_FAMILY,
    }
}

/// The regular Libertinus Serif among Typst's embedded fonts.
pub fn libertinus() -> &'static [u8] {
    static BYTES: OnceLock<&'static [u8]> = OnceLock::new();
    BYTES.get_or_init(|| {
        typst_assets::fonts()
            .find(|data| {
                typst::text::Font::new(typst::foundations::Bytes::new(*data), 0).is_some_and(|f| {
                    let info = f.info();
                    info.family == SERIF_FAMILY
                        && info.variant.style == typst::text::FontStyle::Normal
                        && info.variant.weight == typst::text::FontWeight::REGULAR
                })
            })
            .unwrap_or_else(|| panic!("internal: Typst's fonts hold no regular {SERIF_FAMILY}"))
    })
}

/// (ascent - descent) / em from a font's `hhea` and `head` tables: how ab_glyph (the bitmap
/// backend) sizes its text. Read from the OpenType table directory (big-endian: the table
/// count at byte 4, 16-byte records from byte 12; hhea's ascender and descender at bytes 4
/// and 6, head's unitsPerEm at byte 18).
fn line_height_per_em(data: &[u8]) -> f64 {
    let u16_at = |i: usize| u16::from_be_bytes([data[i], data[i + 1]]);
    let u32_at = |i: usize| u32::from_be_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
    let table = |tag: &[u8; 4]| {
        (0..usize::from(u16_at(4)))
            .map(|k| 12 + 16 * k)
            .find(|&r| &data[r..r + 4] == tag)
            .map(|r| u32_at(r + 8) as usize)
            .unwrap_or_else(|| panic!("internal: an embedded font has no {tag:?} table"))
    };
    let (hhea, head) = (table(b"hhea"), table(b"head"));
    let ascender = f64::from(u16_at(hhea + 4) as i16);
    let descender = f64::from(u16_at(hhea + 6) as i16);
    (ascender - descender) / f64::from(u16_at(head + 18))
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, DEJAVU)
            .unwrap_or_else(|_| panic!("internal: the embedded DejaVu Sans font does not load"));
        plotters::style::register_font(SERIF_FAMILY, FontStyle::Normal, libertinus())
            .unwrap_or_else(|_| panic!("internal: the embedded {SERIF_FAMILY} does not load"));
    });
}

thread_local! {
    /// The typeface of the figure being drawn on this thread ([`with_font`]).
    static FONT: std::cell::Cell<FigureFont> = const { std::cell::Cell::new(FigureFont::Sans) };
}

/// Runs `draw` with every text of the figures it draws in `font`, then restores the
/// previous typeface. A figure is drawn on one thread from start to end, so the choice
/// cannot leak into another figure.
pub fn with_font<R>(font: FigureFont, draw: impl FnOnce() -> R) -> R {
    let before = FONT.with(|f| f.replace(font));
    let out = draw();
    FONT.with(|f| f.set(before));
    out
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
    /// The tallest a figure of this width is drawn, as a fraction of its width: a column
    /// figure may be square, a page-wide one at most half as tall as wide (it shares the page
    /// with text; the limit for a wide figure is 0.75).
    pub(crate) fn max_aspect(self) -> f64 {
        match self {
            Width::Column => 1.0,
            Width::Double => 0.5,
        }
    }

    /// (width, height) in points (1/72 in), the height `aspect` times the width (at most
    /// [`Width::max_aspect`]): 252 pt = 3.5 in, or 515 pt = 7.153 in, within the 7.16 in page
    /// text width.
    pub(crate) fn points(self, aspect: f64) -> (u32, u32) {
        let w = match self {
            Width::Column => 252.0,
            Width::Double => 515.0,
        };
        (w as u32, (w * aspect.min(self.max_aspect())) as u32)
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

pub(crate) fn draw_err<E: std::fmt::Debug>(e: E) -> FigureError {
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

/// The red of what the reader should find first: the spec's delay on the trade-off, the
/// link delay that sets tau_max.
pub(crate) const HIGHLIGHT: RGBColor = RGBColor(214, 39, 40);

pub(crate) fn colour(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Every text of a figure, in points at print size (SciencePlots' `ieee` style and IEEE's
/// 8-10 pt rule).
pub(crate) const TEXT_PT: f64 = 8.0;

/// The SVG is drawn with `s` = this many units per point, so that the backend's whole-unit
/// coordinates are 1/20 pt apart (curves are smooth at any zoom); its `width` and `height`
/// say the physical size in inches and its `viewBox` maps the units onto it.
pub(crate) const SVG_UNITS_PER_PT: f64 = 20.0;

/// How a backend turns a plotters font size into the em of the text it draws: the SVG
/// backend writes `font-size` = size / 1.24, ab_glyph (the bitmap backend) scales the font's
/// line height, ascent - descent (1.164 em for DejaVu Sans), to the size.
pub(crate) trait Typeface {
    fn size_per_em(font: FigureFont) -> f64;
}

impl Typeface for SVGBackend<'_> {
    fn size_per_em(_: FigureFont) -> f64 {
        1.24
    }
}

impl Typeface for BitMapBackend<'_> {
    fn size_per_em(font: FigureFont) -> f64 {
        match font {
            FigureFont::Sans => line_height_per_em(DEJAVU),
            FigureFont::Serif => line_height_per_em(libertinus()),
        }
    }
}

/// The figure font at `pt` points (em) at print size, on a canvas of `s` units per point, in
/// the typeface of [`with_font`].
pub(crate) fn font<DB: Typeface>(pt: f64, s: f64) -> FontDesc<'static> {
    let face = FONT.with(|f| f.get());
    (family(face), pt * s * DB::size_per_em(face)).into_font()
}

/// The grid and axis lines of every figure on its mesh: no minor grid, a light major grid at
/// 0.5 pt (lighter lines form grey bands in print), black axes at 0.6 pt, 3 pt tick marks.
pub(crate) fn print_lines<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    s: f64,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB> {
    mesh.light_line_style(ShapeStyle::from(&TRANSPARENT))
        .bold_line_style(ShapeStyle::from(&RGBColor(228, 228, 228)).stroke_width(stroke(0.5, s)))
        .axis_style(ShapeStyle::from(&BLACK).stroke_width(stroke(0.6, s)))
        .set_all_tick_mark_size((3.0 * s) as i32)
}

/// The decades 10^k to label on a log axis over [lo, hi] (both > 0): every decade when there
/// are at most six, else every second one (those with an even k).
pub(crate) fn decades(lo: f64, hi: f64) -> Vec<i32> {
    let (a, b) = (lo.log10().ceil() as i32, hi.log10().floor() as i32);
    let all: Vec<i32> = (a..=b).collect();
    if all.len() <= 6 {
        all
    } else {
        all.into_iter().filter(|k| k % 2 == 0).collect()
    }
}

/// Labels 10^k of a log y axis, typeset as "10" with a raised exponent (U+2212 for minus),
/// right-aligned 3 pt left of the axis point `at(10^k)` (backend units), both at 8 pt.
pub(crate) fn draw_decade_labels<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    ks: &[i32],
    at: &dyn Fn(f64) -> (i32, i32),
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let style = TextStyle::from(font::<DB>(TEXT_PT, s)).pos(Pos::new(HPos::Right, VPos::Center));
    for &k in ks {
        let (x, y) = at(10f64.powi(k));
        let exp = k.to_string().replace('-', "\u{2212}");
        let (w, _) = area.estimate_text_size(&exp, &style).map_err(draw_err)?;
        let right = x - (3.0 * s) as i32;
        let raise = (0.38 * TEXT_PT * s) as i32;
        area.draw(&Text::new(exp, (right, y - raise), style.clone()))
            .map_err(draw_err)?;
        area.draw(&Text::new(
            "10".to_string(),
            (right - w as i32, y),
            style.clone(),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Labels of a log y axis over [lo, hi] (both > 0) at the axis points `at(v)`: the decades
/// of [`decades`] when two or more fall in the range; else (one decade label is no scale to
/// read a value against) 1, 2 and 5 times each power of ten in it, as decimals ("0.02",
/// "0.5") from 10^-3 up and as "2×10⁻⁴" below, right-aligned 3 pt left of the axis at 8 pt.
pub(crate) fn draw_log_labels<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    at: &dyn Fn(f64) -> (i32, i32),
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let ks = decades(lo, hi);
    if ks.len() >= 2 {
        return draw_decade_labels(area, &ks, at, s);
    }
    let style = TextStyle::from(font::<DB>(TEXT_PT, s)).pos(Pos::new(HPos::Right, VPos::Center));
    for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        for m in [1u8, 2, 5] {
            let v = f64::from(m) * 10f64.powi(k);
            if !(lo..=hi).contains(&v) {
                continue;
            }
            let (x, y) = at(v);
            let right = x - (3.0 * s) as i32;
            if k >= -3 {
                let text = format!("{v:.*}", (-k).max(0) as usize);
                area.draw(&Text::new(text, (right, y), style.clone()))
                    .map_err(draw_err)?;
                continue;
            }
            let exp = k.to_string().replace('-', "\u{2212}");
            let (w, _) = area.estimate_text_size(&exp, &style).map_err(draw_err)?;
            let raise = (0.38 * TEXT_PT * s) as i32;
            area.draw(&Text::new(exp, (right, y - raise), style.clone()))
                .map_err(draw_err)?;
            let base = if m == 1 {
                "10".to_string()
            } else {
                format!("{m}×10")
            };
            area.draw(&Text::new(base, (right - w as i32, y), style.clone()))
                .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// A length unit for values up to `max` metres that keeps tick labels plain decimals:
/// (metres per unit, name).
pub(crate) fn length_unit(max: f64) -> (f64, &'static str) {
    if max >= 0.1 || max.is_nan() || max <= 0.0 {
        (1.0, "m")
    } else if max >= 1e-4 {
        (1e-3, "mm")
    } else {
        (1e-6, "µm")
    }
}

/// The scale of a linear deviation axis for values up to `max` in `unit` that keeps tick
/// labels plain decimals: (value per tick unit, its name). In metres [`length_unit`]; for a
/// state without a unit a power of ten named `×10⁻³` (or none at 1).
pub(crate) fn deviation_scale(max: f64, unit: &str) -> (f64, String) {
    if unit == "m" {
        let (scale, name) = length_unit(max);
        return (scale, name.to_string());
    }
    let (scale, power) = if max >= 0.1 || max.is_nan() || max <= 0.0 {
        (1.0, "")
    } else if max >= 1e-4 {
        (1e-3, "×10⁻³")
    } else {
        (1e-6, "×10⁻⁶")
    };
    let name = match (unit, power) {
        (u, "") => u.to_string(),
        ("", p) => p.to_string(),
        (u, p) => format!("{p} {u}"),
    };
    (scale, name)
}

/// An axis title with its unit in parentheses, `deviation (m)`, or alone without a unit.
pub(crate) fn with_axis_unit(title: &str, unit: &str) -> String {
    if unit.is_empty() {
        title.to_string()
    } else {
        format!("{title} ({unit})")
    }
}

/// The root element of plotters' SVG with its size in inches: `<svg width="W" height="H"
/// viewBox="0 0 W H"` (units) becomes `<svg width="w in" height="h in" viewBox="0 0 W H"`.
fn physical_size(svg: String, units: (u32, u32), points: (u32, u32)) -> String {
    let old = format!("<svg width=\"{}\" height=\"{}\" ", units.0, units.1);
    let inches = |p: u32| {
        let t = format!("{:.6}", p as f64 / 72.0);
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    let new = format!(
        "<svg width=\"{}in\" height=\"{}in\" ",
        inches(points.0),
        inches(points.1)
    );
    svg.replacen(&old, &new, 1)
}

/// Render `draw` (which works in points, scaled by `s`) to SVG and PNG.
// The closures must be higher-ranked over the backends' buffer lifetimes, which a type
// alias cannot express without naming them; hence the long types.
#[allow(clippy::type_complexity)]
pub(crate) fn render(
    size: (u32, u32),
    draw: &dyn Fn(&DrawingArea<SVGBackend<'_>, Shift>, f64) -> Result<(), FigureError>,
    draw_png: &dyn Fn(&DrawingArea<BitMapBackend<'_>, Shift>, f64) -> Result<(), FigureError>,
) -> Result<Figure, FigureError> {
    register_font();
    let mut svg = String::new();
    let units = (
        (size.0 as f64 * SVG_UNITS_PER_PT) as u32,
        (size.1 as f64 * SVG_UNITS_PER_PT) as u32,
    );
    {
        let root = SVGBackend::with_string(&mut svg, units).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root, SVG_UNITS_PER_PT)?;
        root.present().map_err(draw_err)?;
    }
    let svg = physical_size(svg, units, size);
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

/// Stroke width in backend pixels for a line of `pt` points at scale `s` (at least 1 px).
pub(crate) fn stroke(pt: f64, s: f64) -> u32 {
    (pt * s).round().max(1.0) as u32
}

/// Viridis, the perceptually uniform sequential colour map of matplotlib (van der Walt and
/// Smith), at v in [0, 1]: the entries 0, 32, ..., 224 and 255 of its 256-entry table,
/// interpolated linearly in sRGB (the table is smooth; the interpolant stays within a few
/// units of 255 of it).
pub(crate) fn viridis(v: f64) -> RGBColor {
    const V: [(f64, (u8, u8, u8)); 9] = [
        (0.0, (68, 1, 84)),
        (32.0, (72, 36, 117)),
        (64.0, (59, 82, 139)),
        (96.0, (44, 114, 142)),
        (128.0, (33, 145, 140)),
        (160.0, (40, 174, 128)),
        (192.0, (94, 201, 98)),
        (224.0, (173, 220, 48)),
        (255.0, (253, 231, 37)),
    ];
    let x = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) } * 255.0;
    let k = V
        .iter()
        .rposition(|e| e.0 <= x)
        .unwrap_or(0)
        .min(V.len() - 2);
    let ((x0, a), (x1, b)) = (V[k], V[k + 1]);
    let f = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// How one legend entry is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Mark {
    /// A solid line of this colour and width (points).
    Line(RGBColor, f64),
    /// A dashed line.
    Dashed(RGBColor, f64),
    /// A filled dot of this colour.
    Dot(RGBColor),
    /// A filled upward triangle.
    Triangle(RGBColor),
    /// A cross (x).
    Cross(RGBColor),
    /// An open circle.
    Ring(RGBColor),
    /// A filled square with a thin grey border (an area colour, visible even when light).
    Swatch(RGBColor),
    /// An open square, white inside, with a border of this colour (an open bar).
    Outline(RGBColor),
    /// A thin line with a filled head on the right (a link, pointing at the listener).
    Arrow(RGBColor),
}

/// Draw `mark` centred at (x, y) in backend pixels, `r` points across, scale `s`.
pub(crate) fn draw_mark<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    mark: Mark,
    (x, y): (i32, i32),
    r: f64,
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let h = (r * s / 2.0).round() as i32;
    match mark {
        Mark::Line(c, w) => area
            .draw(&PathElement::new(
                vec![(x - 2 * h, y), (x + 2 * h, y)],
                ShapeStyle::from(&c).stroke_width(stroke(w, s)),
            ))
            .map_err(draw_err),
        Mark::Dashed(c, w) => {
            let style = ShapeStyle::from(&c).stroke_width(stroke(w, s));
            let seg = (h as f64 * 0.9).round() as i32;
            for k in 0..2 {
                let x0 = x - 2 * h + k * (2 * h + seg / 2);
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + seg + h / 2, y)],
                    style,
                ))
                .map_err(draw_err)?;
            }
            Ok(())
        }
        // As large as a ring of the same size: in a legend a dot keys the plotted dots
        // (1.7 to 2 pt), which the former 0.7 h (1.2 pt) understated.
        Mark::Dot(c) => area
            .draw(&Circle::new((x, y), h, c.filled()))
            .map_err(draw_err),
        Mark::Triangle(c) => area
            .draw(&Polygon::new(
                vec![(x - h, y + h), (x + h, y + h), (x, y - h)],
                c.filled(),
            ))
            .map_err(draw_err),
        Mark::Cross(c) => {
            let style = ShapeStyle::from(&c).stroke_width(stroke(1.0, s));
            area.draw(&PathElement::new(
                vec![(x - h, y - h), (x + h, y + h)],
                style,
            ))
            .map_err(draw_err)?;
            area.draw(&PathElement::new(
                vec![(x - h, y + h), (x + h, y - h)],
                style,
            ))
            .map_err(draw_err)
        }
        Mark::Swatch(c) => {
            area.draw(&Rectangle::new(
                [(x - h, y - h), (x + h, y + h)],
                c.filled(),
            ))
            .map_err(draw_err)?;
            area.draw(&Rectangle::new(
                [(x - h, y - h), (x + h, y + h)],
                ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(stroke(0.5, s)),
            ))
            .map_err(draw_err)
        }
        Mark::Outline(c) => draw_open_box(area, [(x - h, y - h), (x + h, y + h)], c, s),
        Mark::Arrow(c) => {
            let head = ((1.2 * f64::from(h)).round() as i32).max(1);
            area.draw(&PathElement::new(
                vec![(x - 2 * h, y), (x + 2 * h - head, y)],
                ShapeStyle::from(&c).stroke_width(stroke(0.6, s)),
            ))
            .map_err(draw_err)?;
            let half = (0.45 * f64::from(head)).round() as i32;
            area.draw(&Polygon::new(
                vec![
                    (x + 2 * h, y),
                    (x + 2 * h - head, y - half),
                    (x + 2 * h - head, y + half),
                ],
                c.filled(),
            ))
            .map_err(draw_err)
        }
        Mark::Ring(c) => area
            .draw(&Circle::new(
                (x, y),
                h,
                ShapeStyle::from(&c).stroke_width(stroke(0.9, s)),
            ))
            .map_err(draw_err),
    }
}

/// A white box with corners `a` and `b` (backend units) and a 0.8 pt border of `colour`
/// inside it (an open bar). The border is four filled strips: plotters' SVG backend writes a
/// rectangle's outline without its stroke width (a hairline in print), and its bitmap backend
/// erases a path's segment drawn twice.
pub(crate) fn draw_open_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    [a, b]: [(i32, i32); 2],
    colour: RGBColor,
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let (l, r) = (a.0.min(b.0), a.0.max(b.0));
    let (t, u) = (a.1.min(b.1), a.1.max(b.1));
    area.draw(&Rectangle::new([(l, t), (r, u)], WHITE.filled()))
        .map_err(draw_err)?;
    let w = (stroke(0.8, s) as i32)
        .min((r - l) / 2)
        .min((u - t) / 2)
        .max(1);
    for strip in [
        [(l, t), (r, t + w)],
        [(l, u - w), (r, u)],
        [(l, t), (l + w, u)],
        [(r - w, t), (r, u)],
    ] {
        area.draw(&Rectangle::new(strip, colour.filled()))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// A one-line legend across the top strip `area`: mark, label, mark, label, ... at 8 pt,
/// starting at `left` points from the strip's left edge.
pub(crate) fn legend_row<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    s: f64,
    left: f64,
    items: &[(Mark, String)],
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    legend_items(area, s, (left * s) as i32, items).map(|_| ())
}

/// Draws `items` (mark, label) from x = `x` along the middle of the strip `area` at 8 pt and
/// returns the x where the next item would start.
fn legend_items<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    s: f64,
    mut x: i32,
    items: &[(Mark, String)],
) -> Result<i32, FigureError>
where
    DB::ErrorType: 'static,
{
    let font = TextStyle::from(font::<DB>(TEXT_PT, s));
    let y = area.dim_in_pixel().1 as i32 / 2;
    for (mark, text) in items {
        draw_mark(area, *mark, (x + (4.0 * s) as i32, y), 3.5, s)?;
        x += (10.0 * s) as i32;
        x += draw_rich(area, text, (x, y), &font, s)? + (6.0 * s) as i32;
    }
    Ok(x)
}

/// A legend across the strip `area` at 8 pt: the `lead` items as in [`legend_row`], then
/// `title` and the `key` items as a compact run of marks with their labels (the circles'
/// colours).
pub(crate) fn legend_key<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    s: f64,
    lead: &[(Mark, String)],
    title: &str,
    key: &[(Mark, String)],
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = TextStyle::from(font::<DB>(TEXT_PT, s));
    let y = area.dim_in_pixel().1 as i32 / 2;
    let mut x = legend_items(area, s, 0, lead)?;
    x += draw_rich(area, title, (x, y), &font, s)? + (3.0 * s) as i32;
    for (mark, text) in key {
        draw_mark(area, *mark, (x + (3.0 * s) as i32, y), 3.0, s)?;
        x += (7.5 * s) as i32;
        x += draw_rich(area, text, (x, y), &font, s)? + (3.0 * s) as i32;
    }
    Ok(())
}

/// A tick label: at most 3 decimals, trailing zeros dropped ("0.5", "1", "-1.25", "0").
pub(crate) fn tick_label(v: f64) -> String {
    let t = format!("{v:.3}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    match t {
        "-0" | "" => "0".to_string(),
        // The typographic minus, as the paper sets it.
        other => other.replace('-', "\u{2212}"),
    }
}

/// Draw `text` with its left edge at x and vertically centred on y, returning its width in
/// pixels. The renderer places glyphs by advance only, so combining marks would float: a
/// base letter followed by U+0304 (macron) gets a line above it, by U+0332 (low line) a line
/// below it, by U+0302 (circumflex) a hat, all drawn as strokes (sigma_bar, sigma_under and
/// lambda_hat as the paper writes them). `_{max}` is a subscript, at 70% of the size and
/// lowered (`τ_{max}`): the fonts' own subscript letters are too small to read at 8 pt.
pub(crate) fn draw_rich<DB: DrawingBackend + Typeface>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (x, y): (i32, i32),
    style: &TextStyle<'_>,
    s: f64,
) -> Result<i32, FigureError>
where
    DB::ErrorType: 'static,
{
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let anchored = style.pos(Pos::new(HPos::Left, VPos::Center));
    let chars: Vec<char> = text.chars().collect();
    let mut x = x;
    let x_start = x;
    let mut run = String::new();
    // Leading and trailing spaces of a run: neither SVG (which collapses them) nor the width
    // estimate keeps them, so they advance x by the width of a space each.
    let space = {
        let (a, _) = area.estimate_text_size("a a", style).map_err(draw_err)?;
        let (b, _) = area.estimate_text_size("aa", style).map_err(draw_err)?;
        a as i32 - b as i32
    };
    let flush = |run: &mut String, x: &mut i32| -> Result<(), FigureError> {
        let body = run.trim_matches(' ');
        if !body.is_empty() {
            let lead = run.len() - run.trim_start_matches(' ').len();
            *x += lead as i32 * space;
            let (w, _) = area.estimate_text_size(body, style).map_err(draw_err)?;
            area.draw(&Text::new(body.to_string(), (*x, y), anchored.clone()))
                .map_err(draw_err)?;
            *x += w as i32;
        }
        let trail = if body.is_empty() {
            run.len()
        } else {
            run.len() - run.trim_end_matches(' ').len()
        };
        *x += trail as i32 * space;
        run.clear();
        Ok(())
    };
    let (_, em) = area.estimate_text_size("σ", style).map_err(draw_err)?;
    let (r, g, b) = style.color.rgb;
    let line = ShapeStyle::from(&RGBColor(r, g, b)).stroke_width(stroke(0.5, s));
    let mut k = 0;
    while k < chars.len() {
        let c = chars[k];
        let mark = chars.get(k + 1).copied();
        let close = (c == '_' && mark == Some('{'))
            .then(|| chars[k..].iter().position(|&c| c == '}'))
            .flatten();
        if let Some(close) = close {
            flush(&mut run, &mut x)?;
            let sub: String = chars[k + 2..k + close].iter().collect();
            let small = TextStyle {
                font: anchored.font.resize(0.7 * anchored.font.get_size()),
                ..anchored.clone()
            };
            let (w, _) = area.estimate_text_size(&sub, &small).map_err(draw_err)?;
            let drop = (0.3 * f64::from(em)) as i32;
            area.draw(&Text::new(sub, (x, y + drop), small))
                .map_err(draw_err)?;
            x += w as i32;
            k += close + 1;
        } else if matches!(mark, Some('\u{304}' | '\u{332}' | '\u{302}')) {
            flush(&mut run, &mut x)?;
            let base = c.to_string();
            let (w, _) = area.estimate_text_size(&base, style).map_err(draw_err)?;
            area.draw(&Text::new(base, (x, y), anchored.clone()))
                .map_err(draw_err)?;
            let (l, r) = (x + (w as f64 * 0.12) as i32, x + (w as f64 * 0.88) as i32);
            let half = em as i32 / 2;
            let deco = match mark {
                Some('\u{304}') => vec![(l, y - half - 1), (r, y - half - 1)],
                Some('\u{332}') => vec![(l, y + half + 1), (r, y + half + 1)],
                _ => {
                    let m = (l + r) / 2;
                    let base = y - half - (0.2 * s) as i32;
                    vec![(l, base), (m, base - (1.4 * s) as i32), (r, base)]
                }
            };
            area.draw(&PathElement::new(deco, line)).map_err(draw_err)?;
            x += w as i32;
            k += 2;
        } else {
            run.push(c);
            k += 1;
        }
    }
    flush(&mut run, &mut x)?;
    Ok(x - x_start)
}

/// The frame of a figure with a legend strip above the plot: margins of 5 pt (10 pt on the
/// right, where the last tick label overhangs), a 12 pt strip on top; returns (strip, plot).
pub(crate) fn legend_and_body<DB: DrawingBackend + Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let m = (5.0 * s) as u32;
    let inner = root.margin(m, m, m, (10.0 * s) as u32);
    inner.split_vertically((12.0 * s) as u32)
}

/// The points of the polyline `pts` (data coordinates, `to_px` maps them to backend units)
/// that move the drawn line by at least 0.2 pt: the others are invisible at any zoom a paper
/// is read at, and dropping them keeps the SVG of hundreds of robots small.
pub(crate) fn visible_points(
    pts: &[(f64, f64)],
    to_px: impl Fn(&(f64, f64)) -> (i32, i32),
    s: f64,
) -> Vec<(f64, f64)> {
    let px: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let (x, y) = to_px(p);
            (f64::from(x), f64::from(y))
        })
        .collect();
    simplify(&px, 0.2 * s).into_iter().map(|k| pts[k]).collect()
}

/// Ramer-Douglas-Peucker: the indices of the points of the polyline `pts` to keep so that no
/// dropped point lies farther than `eps` from the simplified line (both in drawing units).
/// The first and last points are always kept; the result is in order.
pub(crate) fn simplify(pts: &[(f64, f64)], eps: f64) -> Vec<usize> {
    let n = pts.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((a, b)) = stack.pop() {
        let (ax, ay) = pts[a];
        let (bx, by) = pts[b];
        let (dx, dy) = (bx - ax, by - ay);
        let len = (dx * dx + dy * dy).sqrt();
        let mut worst = (0.0_f64, a);
        for (k, &(x, y)) in pts.iter().enumerate().take(b).skip(a + 1) {
            let d = if len > 0.0 {
                ((x - ax) * dy - (y - ay) * dx).abs() / len
            } else {
                ((x - ax).powi(2) + (y - ay).powi(2)).sqrt()
            };
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > eps {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    (0..n).filter(|&k| keep[k]).collect()
}

#[cfg(test)]
mod tests {
    use super::{libertinus, line_height_per_em, simplify, DEJAVU};

    /// DejaVu Sans: hhea ascender 1901, descender -483, 2048 units per em.
    #[test]
    fn line_heights_are_read_from_the_fonts() {
        assert_eq!(line_height_per_em(DEJAVU), (1901.0 + 483.0) / 2048.0);
        let serif = line_height_per_em(libertinus());
        assert!((1.0..1.6).contains(&serif), "{serif}");
    }

    #[test]
    fn simplify_keeps_every_point_farther_than_eps_and_drops_collinear_ones() {
        // A straight line with one spike: only the ends and the spike (and its neighbours
        // where the line bends) survive.
        let mut pts: Vec<(f64, f64)> = (0..101).map(|k| (f64::from(k), 0.0)).collect();
        pts[50].1 = 5.0;
        let keep = simplify(&pts, 0.1);
        assert_eq!(keep, vec![0, 49, 50, 51, 100]);
        // Every dropped point is within eps of the kept polyline (checked independently
        // against the segment between its kept neighbours).
        let wave: Vec<(f64, f64)> = (0..400)
            .map(|k| (f64::from(k) * 0.5, (f64::from(k) * 0.05).sin() * 20.0))
            .collect();
        let keep = simplify(&wave, 0.2);
        assert!(
            keep.len() < wave.len() / 2,
            "{} of {}",
            keep.len(),
            wave.len()
        );
        for w in keep.windows(2) {
            let ((ax, ay), (bx, by)) = (wave[w[0]], wave[w[1]]);
            for &(x, y) in &wave[w[0] + 1..w[1]] {
                let t = (x - ax) / (bx - ax);
                let on = ay + t * (by - ay);
                // Perpendicular distance <= vertical distance; the vertical one bounds it.
                let dist =
                    ((y - on) * (bx - ax)).abs() / ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
                assert!(dist <= 0.2 + 1e-12, "{dist}");
            }
        }
    }
}
