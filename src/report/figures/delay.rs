//! The delay trade-off of Remark 5: lambda_hat against tau_max.

use super::{
    colour, draw_err, draw_mark, draw_rich, legend_row, render, stroke, tick_label, Figure,
    FigureError, Mark, Width, HIGHLIGHT as SPEC,
};
use crate::report::delay::{DelayTradeoff, NotCertified, SpecDelay};
use plotters::coord::Shift;
use plotters::prelude::*;

const GUIDE: RGBColor = RGBColor(130, 130, 130);

impl From<NotCertified> for FigureError {
    fn from(e: NotCertified) -> FigureError {
        FigureError::Data(e.to_string())
    }
}

/// lambda_hat against tau_max (log x), the dashed delay-free limit sigma_bar - sigma_under,
/// the spec's delay marked with its lambda_hat, and gamma (independent of the delay) as a
/// note in the plot.
///
/// # Errors
/// [`FigureError::Data`] when the trade-off holds no positive delays.
pub fn delay_figure(d: &DelayTradeoff, width: Width) -> Result<Figure, FigureError> {
    delay_figure_of(d, SpecDelay::Single, width)
}

/// [`delay_figure`] with the spec's delay named as `spec` is: `τ` for one delay on every
/// link; for links with delays of their own, the largest, tau_max, on the axis and in the
/// legend.
///
/// # Errors
/// As [`delay_figure`].
pub fn delay_figure_of(
    d: &DelayTradeoff,
    spec: SpecDelay,
    width: Width,
) -> Result<Figure, FigureError> {
    if d.taus.is_empty() || d.taus.len() != d.lambda_hat.len() || d.taus[0] <= 0.0 {
        return Err(FigureError::Data(
            "the delay trade-off needs positive delays and one lambda_hat per delay".into(),
        ));
    }
    let size = width.points(0.62);
    render(size, &|r, s| plot(r, s, d, spec), &|r, s| {
        plot(r, s, d, spec)
    })
}

fn plot<DB: DrawingBackend + super::Typeface>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    d: &DelayTradeoff,
    spec: SpecDelay,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let font = |pt: f64| super::font::<DB>(pt, s);
    let (symbol, axis) = match spec {
        SpecDelay::Single => ("τ", "delay τ (s)"),
        SpecDelay::LargestLink => ("τ_{max}", "largest link delay (s)"),
    };
    let (top, body) = super::legend_and_body(root, s);
    let mut items = vec![
        (Mark::Line(colour(0), 1.0), format!("λ\u{302}({symbol})")),
        (Mark::Dashed(GUIDE, 0.8), "σ\u{304} − σ\u{332}".to_string()),
        (
            Mark::Dot(SPEC),
            format!(
                "{symbol} = {} s",
                crate::report::numbers::Quantity::Input.text(d.tau_spec)
            ),
        ),
    ];
    if d.tau_half.is_some() {
        items.push((Mark::Ring(GUIDE), "λ\u{302} / 2".to_string()));
    }
    legend_row(&top, s, 0.0, &items)?;
    let tau = (d.taus[0], d.taus[d.taus.len() - 1]);
    let ymax = d.lambda_zero * 1.12;
    let mut chart = ChartBuilder::on(&body)
        .x_label_area_size((22.0 * s) as u32)
        .y_label_area_size((36.0 * s) as u32)
        .build_cartesian_2d((tau.0..tau.1).log_scale(), 0.0..ymax)
        .map_err(draw_err)?;
    super::print_lines(&mut chart.configure_mesh(), s)
        .x_desc(axis)
        .y_desc("convergence rate (1/s)")
        .label_style(font(super::TEXT_PT))
        .axis_desc_style(font(super::TEXT_PT))
        .x_label_formatter(&|x| format_tau(*x))
        .y_labels(7)
        .y_label_formatter(&|y| tick_label(*y))
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(tau.0, d.lambda_zero), (tau.1, d.lambda_zero)],
            (3.0 * s) as u32,
            (2.0 * s) as u32,
            ShapeStyle::from(&GUIDE).stroke_width(stroke(0.8, s)),
        ))
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(
            d.taus.iter().copied().zip(d.lambda_hat.iter().copied()),
            ShapeStyle::from(&colour(0)).stroke_width(stroke(1.0, s)),
        ))
        .map_err(draw_err)?;
    if let Some(th) = d.tau_half.filter(|t| *t > tau.0 && *t < tau.1) {
        let at = chart.backend_coord(&(th, 0.5 * d.lambda_zero));
        draw_mark(root, Mark::Ring(GUIDE), at, 4.5, s)?;
    }
    if d.tau_spec > tau.0 {
        let at = chart.backend_coord(&(d.tau_spec, d.lambda_spec));
        draw_mark(root, Mark::Dot(SPEC), at, 6.0, s)?;
        // Below and to the left of the dot, where the curve is flat near sigma_bar -
        // sigma_under: a lower bound, rounded down.
        let label = format!(
            "λ\u{302} = {} 1/s",
            crate::report::numbers::Quantity::Lower.text(d.lambda_spec)
        );
        let f8 = TextStyle::from(font(super::TEXT_PT)).color(&SPEC);
        let (tw, _) = root.estimate_text_size(&label, &f8).map_err(draw_err)?;
        draw_rich(
            root,
            &label,
            (at.0 - tw as i32 - (4.0 * s) as i32, at.1 + (9.0 * s) as i32),
            &f8,
            s,
        )
        .map(|_| ())?;
    }
    // gamma does not depend on the delay: one note, bottom left of the plot.
    let corner = chart.backend_coord(&(tau.0, 0.0));
    let note = format!(
        "γ = {} for every delay",
        crate::report::numbers::Quantity::Upper.text(d.gamma)
    );
    root.draw(&Text::new(
        note,
        (corner.0 + (5.0 * s) as i32, corner.1 - (5.0 * s) as i32),
        TextStyle::from(font(super::TEXT_PT)).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Bottom,
        )),
    ))
    .map_err(draw_err)?;
    Ok(())
}

/// Decade labels: 0.001, 0.01, 0.1, 1, 10, ... (plain numbers read better than 1e-3 here).
fn format_tau(x: f64) -> String {
    let e = x.log10().round();
    if (x.log10() - e).abs() > 1e-6 {
        return String::new();
    }
    if e >= 0.0 {
        format!("{:.0}", 10f64.powf(e))
    } else {
        format!("{:.*}", (-e) as usize, 10f64.powf(e))
    }
}
