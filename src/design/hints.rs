//! What would help when a spec does not certify: the hints `certify` prints under a failed
//! verdict, each a claim the computation supports and, where a command helps, a command the
//! user can paste.

use super::obstruction;
use crate::certify::headroom::Headroom;
use crate::certify::{certify, problem, Certificate, CertifyOptions, Condition, Verdict};
use crate::network::Network;
use crate::numfmt::{format, Rounding};
use crate::spec::{GainKind, Spec};

/// How the user ran `certify`, to print commands that reproduce it: the spec argument and
/// the `--set` overrides (with `--norm` and `--transform` already written as overrides).
#[derive(Clone, Debug)]
pub struct Invocation<'a> {
    pub spec_arg: &'a str,
    pub sets: &'a [String],
}

/// `s` quoted for a POSIX shell when it holds anything but plain path characters.
fn shell(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./=:,+".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

fn command(sub: &str, inv: &Invocation<'_>, extra: &[String], sets: &[String]) -> String {
    let mut parts = vec![
        "scalecert".to_string(),
        sub.to_string(),
        shell(inv.spec_arg),
    ];
    parts.extend(extra.iter().cloned());
    // A hint's own override replaces the user's override of the same key.
    let key = |s: &str| s.split('=').next().unwrap_or_default().trim().to_string();
    let replaced: Vec<String> = sets.iter().map(|s| key(s)).collect();
    let kept = inv.sets.iter().filter(|s| !replaced.contains(&key(s)));
    for s in kept.chain(sets) {
        parts.push("--set".into());
        parts.push(shell(s));
    }
    parts.join(" ")
}

/// design.free as `design` would read it, with `need` added when missing; `Some(override)`
/// when the spec's list lacks something.
fn free_with(spec: &Spec, need: &[GainKind]) -> Option<String> {
    let free = super::settings(spec).free;
    if need.iter().all(|k| free.contains(k)) {
        return None;
    }
    let mut all = free.clone();
    for k in need {
        if !all.contains(k) {
            all.push(*k);
        }
    }
    let names: Vec<String> = all
        .iter()
        .map(|k| format!("\"{}\"", super::output::gain_name(*k)))
        .collect();
    Some(format!("design.free=[{}]", names.join(", ")))
}

fn design_command(spec: &Spec, inv: &Invocation<'_>, objective: &str, need: &[GainKind]) -> String {
    let sets: Vec<String> = free_with(spec, need).into_iter().collect();
    command(
        "design",
        inv,
        &["--objective".into(), objective.into()],
        &sets,
    )
}

/// A gain as a short decimal moved towards 0 (4 significant digits).
fn short_towards_zero(g: f64) -> String {
    match g {
        g if g > 0.0 => format(g, 4, Rounding::Down),
        g if g < 0.0 => format(g, 4, Rounding::Up),
        _ => "0.0".into(),
    }
}

/// Delayed gains a little inside the headroom, as decimals, when the spec with them certifies
/// (checked by running the certifier on exactly those decimals).
fn scaled_gains(spec: &Spec, net: &Network, opts: &CertifyOptions, scale: f64) -> Option<String> {
    let text: Vec<String> = spec
        .protocol
        .delayed_gains
        .iter()
        .map(|&c| short_towards_zero(c * scale * (1.0 - 1e-3)))
        .collect();
    let mut s = spec.clone();
    s.protocol.delayed_gains = text
        .iter()
        .map(|t| t.parse::<f64>().ok())
        .collect::<Option<_>>()?;
    let cert = certify(&s, net, opts).ok()?;
    cert.certified()
        .then(|| format!("protocol.delayed_gains=[{}]", text.join(", ")))
}

/// The hints for a certificate that does not certify (empty when it does, or when nothing
/// the computation supports can be said).
pub fn certify_hints(
    spec: &Spec,
    net: &Network,
    opts: &CertifyOptions,
    cert: &Certificate,
    headroom: Option<&Headroom>,
    inv: &Invocation<'_>,
) -> Vec<String> {
    let Verdict::NotCertified { failing } = &cert.verdict else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let designable = super::outside(spec, net).is_none();
    match failing.condition {
        Condition::C1 => out.push(
            "C1 involves no gain, so no gains can help: choose a coupling with psi(0) = 0 (protocol.coupling)".into(),
        ),
        Condition::C2 if !designable => out.push(
            "C2 fails: the agents' own dynamics, the leader gains and the instant gains make C2; the delayed gains do not enter it".into(),
        ),
        Condition::C2 => {
            let free = super::settings(spec).free;
            let obstructed = problem(spec, net, opts.norm)
                .ok()
                .and_then(|(p, _)| obstruction::find(&p, net, &free));
            match obstructed {
                Some(o) if o.no_gains_help() => out.push(o.message()),
                Some(o) => {
                    out.push(o.message());
                    out.push(format!(
                        "to try instant gains: {}",
                        design_command(spec, inv, "margin", &[GainKind::Instant])
                    ));
                }
                None => out.push(format!(
                    "the delayed gains do not enter C2; the leader (and instant) gains do: design them with {}",
                    design_command(spec, inv, "margin", &[GainKind::Leader])
                )),
            }
        }
        Condition::C3 => {
            if let Some(s) = headroom.and_then(|h| h.scale).filter(|&s| s < 1.0) {
                let tried = scaled_gains(spec, net, opts, s)
                    .map(|g| {
                        format!(
                            "; e.g. {} certifies (checked)",
                            command("certify", inv, &[], &[g])
                        )
                    })
                    .unwrap_or_default();
                out.push(format!(
                    "the delayed gains are too large for C3: scaled by {} they certify (delayed_scale){tried}",
                    format(s, 7, Rounding::Down)
                ));
            }
            if designable {
                out.push(format!(
                    "to design the largest delayed gains that certify: {}",
                    design_command(spec, inv, "coupling", &[GainKind::Delayed])
                ));
            }
        }
    }
    out
}
