//! The report's files: figures at both widths in SVG, PNG and PDF, the HTML page, the PDF
//! report, the LaTeX tables and the JSON results, all as bytes in memory (the caller writes
//! them atomically).

use super::analysis::Analysis;
use super::context::{self, FigureEntry};
use super::figures::{self, Figure, FigureError, Width};
use super::typeset;
use rayon::prelude::*;

/// One output file, its path relative to the report directory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFile {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// Where the report came from, printed in it so a reader can regenerate it.
#[derive(Clone, Debug)]
pub struct Provenance {
    /// The spec file's text as given.
    pub spec_source: String,
    /// The spec path as given on the command line.
    pub spec_path: String,
    /// The exact command that regenerates the report.
    pub command: String,
}

/// Why the documents could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("figure `{0}`: {1}")]
    Figure(&'static str, FigureError),
    #[error("template: {0}")]
    Template(String),
    #[error("{0}")]
    Typeset(#[from] typeset::TypesetError),
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// A figure drawn at both widths.
pub struct Drawn {
    pub id: &'static str,
    pub column: Figure,
    pub wide: Figure,
}

/// A figure that could not be drawn for this spec (e.g. no landscape when q = 0) and why.
pub struct Skipped {
    pub id: &'static str,
    pub reason: String,
}

type Draw<'a> = Box<dyn Fn(Width) -> Result<Figure, FigureError> + Sync + 'a>;

/// The id of the report's first figure, the picture of the network: `formation` for the
/// seed's circles (the seed's Fig. 2), `string` for a path (a string diagram: in a row the
/// positions say nothing a diagram of who hears whom does not), `adjacency` for an explicit
/// graph whose agents have no positions to show (custom states, or n != 2: a drawing of
/// agents placed on a circle with chords between them says less than the matrix), `layout`
/// for every other topology.
pub fn network_figure_id(a: &Analysis) -> &'static str {
    use crate::spec::TopologyKind as K;
    match a.spec.topology.kind {
        K::Circles { .. } => "formation",
        K::Path { .. } => "string",
        K::Edges { .. } if reference(a).is_none() => "adjacency",
        _ => "layout",
    }
}

/// The leader's velocity and the horizon when the agents' states are positions in the plane
/// (hand-position and unicycle formations of dimension 2), for the layout's trajectory.
fn reference(a: &Analysis) -> Option<(&[f64], f64)> {
    let v = a.spec.simulation.leader_velocity.as_slice();
    (a.spec.agent.custom().is_none() && v.len() == 2).then_some((v, a.spec.simulation.horizon))
}

/// Draw every figure the analysis supports, in report order.
pub fn draw_figures(a: &Analysis) -> Result<(Vec<Drawn>, Vec<Skipped>), RenderError> {
    let disturbed: Vec<usize> = a.spec.disturbances.iter().map(|d| d.agent).collect();
    let distance = crate::network::distances_from(a.net.graph(), &disturbed);
    let mut jobs: Vec<(&'static str, Option<Draw<'_>>, String)> = Vec::new();
    let noun = context::noun(a).one;
    let disturbed_ref = &disturbed;
    let reference = reference(a);
    let unit = super::general::units(&a.spec).length;
    // Without planar positions the layout draws the graph alone (no leader, trajectory or
    // axes): custom states are not positions.
    let layout = (
        "layout",
        Some(
            Box::new(move |w| figures::layout_figure(&a.net, reference, disturbed_ref, w))
                as Draw<'_>,
        ),
        String::new(),
    );
    let adjacency = (
        "adjacency",
        Some(Box::new(move |w| figures::adjacency_figure(&a.net, disturbed_ref, w)) as Draw<'_>),
        String::new(),
    );
    match network_figure_id(a) {
        "string" => jobs.push((
            "string",
            Some(Box::new(move |w| {
                figures::string_figure(&a.net, disturbed_ref, noun, w)
            })),
            String::new(),
        )),
        "adjacency" => jobs.push(adjacency),
        "formation" => jobs.push((
            "formation",
            Some(Box::new(move |w| {
                figures::layout_figure(&a.net, reference, disturbed_ref, w)
            })),
            String::new(),
        )),
        _ => {
            jobs.push(layout);
            // The positions of an explicit formation, and its links as a matrix.
            if matches!(
                a.spec.topology.kind,
                crate::spec::TopologyKind::Edges { .. }
            ) {
                jobs.push(adjacency);
            }
        }
    }
    // The links' own delays, next to the picture of the network; a report without them has
    // no such figure (not even a skipped one), so it stays as it was.
    if let Some(links) = &a.link_delays {
        jobs.push((
            "link-delays",
            Some(Box::new(move |w| figures::link_delays_figure(links, w))),
            String::new(),
        ));
    }
    match &a.sweep {
        Some(sw) if sw.circle_verdict.is_some() => jobs.push((
            "per-circle",
            Some(Box::new(move |w| {
                figures::per_circle_figure_in(sw, unit, w)
            })),
            String::new(),
        )),
        _ => jobs.push((
            "per-circle",
            None,
            "the topology is not a family of circles".into(),
        )),
    }
    let along = a.sweep.as_ref().unwrap_or(&a.single);
    let key_title = match along.sizing {
        Some(crate::network::Sizing::Circles) => "circles",
        Some(crate::network::Sizing::Side) => "side",
        _ => context::noun(a).many,
    };
    if disturbed.is_empty() {
        jobs.push((
            "per-distance",
            None,
            "no agent is disturbed, so no agent has a distance from a disturbance".into(),
        ));
    } else {
        jobs.push((
            "per-distance",
            Some(Box::new(move |w| {
                figures::per_distance_figure_in(along, key_title, unit, w)
            })),
            String::new(),
        ));
    }
    let distance_ref = &distance;
    jobs.push((
        "deviations",
        Some(Box::new(move |w| {
            let colouring = match a.net.circle_indices() {
                Some(c) => figures::Colouring::Circles(c),
                None => figures::Colouring::Distance(distance_ref),
            };
            figures::deviations_coloured(&a.sim, colouring, disturbed_ref, w)
        })),
        String::new(),
    ));
    jobs.push((
        "bound",
        Some(Box::new(|w| figures::bound_figure(&a.sim, w))),
        String::new(),
    ));
    match &a.landscape {
        Some(l) => jobs.push((
            "landscape",
            Some(Box::new(move |w| figures::landscape_figure(l, w))),
            String::new(),
        )),
        None => jobs.push((
            "landscape",
            None,
            "the protocol has no integral layers, so there is no transform to vary".into(),
        )),
    }
    match &a.delay {
        Some(d) => jobs.push((
            "delay",
            Some(Box::new(move |w| {
                figures::delay_figure_of(d, a.spec_delay(), w)
            })),
            String::new(),
        )),
        None => jobs.push((
            "delay",
            None,
            "C1–C3 are not certified, so there is no convergence rate to trade against the delay"
                .into(),
        )),
    }
    let results: Vec<Result<Result<Drawn, Skipped>, RenderError>> = jobs
        .par_iter()
        .map(|(id, draw, why)| {
            let Some(draw) = draw else {
                return Ok(Err(Skipped {
                    id,
                    reason: why.clone(),
                }));
            };
            let pair = figures::with_font(a.spec.report.font, || {
                draw(Width::Column).and_then(|c| Ok((c, draw(Width::Double)?)))
            });
            match pair {
                Ok((column, wide)) => Ok(Ok(Drawn { id, column, wide })),
                Err(FigureError::Data(reason)) => Ok(Err(Skipped { id, reason })),
                Err(e) => Err(RenderError::Figure(id, e)),
            }
        })
        .collect();
    let mut drawn = Vec::new();
    let mut skipped = Vec::new();
    for r in results {
        match r? {
            Ok(d) => drawn.push(d),
            Err(s) => skipped.push(s),
        }
    }
    Ok((drawn, skipped))
}

/// Every file of the report directory, in a fixed order.
pub fn render(a: &Analysis, prov: &Provenance) -> Result<Vec<OutputFile>, RenderError> {
    let (drawn, skipped) = draw_figures(a)?;
    let entries: Vec<FigureEntry> = context::figure_entries(a, &drawn, &skipped);
    let mut files: Vec<OutputFile> = Vec::new();
    // Figures: SVG and PNG at both widths, and one PDF page each, typeset in parallel.
    let pdfs: Vec<Result<(String, Vec<u8>), RenderError>> = drawn
        .par_iter()
        .flat_map_iter(|d| {
            [("", &d.column), ("-wide", &d.wide)]
                .into_iter()
                .map(move |(suffix, f)| {
                    let name = format!("{}{suffix}", d.id);
                    let pdf =
                        typeset::figure_pdf(&f.svg, f.size, &format!("scalecert figure {name}"))?;
                    Ok((name, pdf))
                })
        })
        .collect();
    let pdfs = pdfs.into_iter().collect::<Result<Vec<_>, _>>()?;
    for (d, pair) in drawn.iter().zip(pdfs.chunks(2)) {
        for ((suffix, f), (_, pdf)) in [("", &d.column), ("-wide", &d.wide)].iter().zip(pair) {
            let stem = format!("figures/{}{suffix}", d.id);
            files.push(OutputFile {
                path: format!("{stem}.svg"),
                bytes: f.svg.clone().into_bytes(),
            });
            files.push(OutputFile {
                path: format!("{stem}.png"),
                bytes: f.png.clone(),
            });
            files.push(OutputFile {
                path: format!("{stem}.pdf"),
                bytes: pdf.clone(),
            });
        }
    }
    let ctx = context::build(a, prov, &entries);
    files.push(OutputFile {
        path: "index.html".into(),
        bytes: super::html::render(&ctx, &drawn)?.into_bytes(),
    });
    files.push(OutputFile {
        path: "report.pdf".into(),
        bytes: super::pdf::render(&ctx, &drawn, prov)?,
    });
    files.push(OutputFile {
        path: "certificate.tex".into(),
        bytes: super::latex::certificate_table(&a.cert).into_bytes(),
    });
    if let Some(l) = a.link_delays.as_ref().filter(|l| l.few()) {
        files.push(OutputFile {
            path: "link-delays.tex".into(),
            bytes: super::latex::link_delays_table(&a.spec.name, l).into_bytes(),
        });
    }
    let mut json = serde_json::to_string_pretty(&a.cert.to_json())?;
    json.push('\n');
    files.push(OutputFile {
        path: "certificate.json".into(),
        bytes: json.into_bytes(),
    });
    let mut json = serde_json::to_string_pretty(&a.sim.to_json())?;
    json.push('\n');
    files.push(OutputFile {
        path: "simulation.json".into(),
        bytes: json.into_bytes(),
    });
    if let Some(sw) = &a.sweep {
        let mut json = serde_json::to_string_pretty(&sw.to_json())?;
        json.push('\n');
        files.push(OutputFile {
            path: "sweep.json".into(),
            bytes: json.into_bytes(),
        });
    }
    Ok(files)
}
