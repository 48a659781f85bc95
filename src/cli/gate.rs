//! `sweep`, `check` and `merge`: runs across the instances of a family, whole or in shards.

use super::args::{CheckArgs, MergeArgs, SweepArgs};
use super::progress::Progress;
use super::{
    certify_spec, check_writable, fail, input_error, load_spec_and_source, stdout, write_atomic,
    EXIT_FAIL, EXIT_OK,
};
use anyhow::Result;
use scalecert::gate::{self, Header, Merged, Shard};
use scalecert::sim::{self, SimOptions};
use serde_json::{json, Value};
use std::path::Path;

fn header(
    command: &str,
    shard: Shard,
    scope: &gate::Scope,
    source: &str,
    sets: &[String],
) -> Header {
    Header {
        command: command.into(),
        shard,
        scope: scope.clone(),
        spec: gate::digest(source, sets),
        version: env!("CARGO_PKG_VERSION").into(),
    }
}

fn sweep_code(s: &sim::Sweep) -> u8 {
    if s.amplified || !s.bound_holds || !s.growth_failed.is_empty() {
        EXIT_FAIL
    } else {
        EXIT_OK
    }
}

pub(super) fn run_sweep(a: SweepArgs) -> Result<u8> {
    let (spec, source) = load_spec_and_source(&a.input.spec, &a.input.overrides())?;
    let (sizing, all) = a
        .sizes
        .requested()
        .expect("internal: clap requires one of --circles, --agents, --side");
    let scope = gate::Scope::of(&spec, sizing, all).map_err(fail)?;
    let all = &scope.sizes;
    let (_net, cert) = certify_spec(&spec)?;
    let opts = SimOptions::from_spec(&spec);
    let ks = a.shard.map_or_else(|| all.clone(), |s| s.select(all));
    let bar = Progress::new(a.json, ks.len(), "simulations");
    let runs = sim::simulate_instances(&spec, &cert, &ks, &opts, &|| bar.tick()).map_err(fail)?;
    bar.finish();
    if let Some(shard) = a.shard {
        let bound_holds = runs.iter().all(|r| r.bound_holds);
        let growth_fails = runs.iter().any(|r| r.growth.fails(r.bound_holds));
        if a.json {
            let body =
                json!({ "runs": runs.iter().map(sim::SweepRun::to_json).collect::<Vec<_>>() });
            stdout::json(&gate::partial(
                &header("sweep", shard, &scope, &source, &a.input.written()),
                body,
            ))?;
        } else {
            let mut text = format!(
                "{}\n  shard {}/{}: {} of {} simulations ({} {})\n",
                spec.name,
                shard.index,
                shard.count,
                runs.len(),
                all.len(),
                sizing.name(),
                ks.iter()
                    .map(|k| k.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            );
            text += "  amplification is decided by `scalecert merge` on the --json parts\n";
            if !bound_holds {
                text += "BOUND (5) did not hold (or does not apply) in at least one simulation\n";
            }
            if growth_fails {
                text += "GROWTH fails at least one simulation\n";
            }
            stdout::write(&text)?;
        }
        return Ok(if bound_holds && !growth_fails {
            EXIT_OK
        } else {
            EXIT_FAIL
        });
    }
    let result = sim::conclude(Some(sizing), runs);
    if a.json {
        stdout::json(&result.to_json())?;
    } else {
        stdout::write(&format!("{}\n{}", spec.name, result.render()))?;
    }
    Ok(sweep_code(&result))
}

pub(super) fn run_check(a: CheckArgs) -> Result<u8> {
    if let Some(j) = &a.junit {
        check_writable(j, "--junit")?;
    }
    let (spec, source) = load_spec_and_source(&a.input.spec, &a.input.overrides())?;
    let scope = gate::instances(&spec, a.sizes.requested()).map_err(fail)?;
    let (net, cert) = certify_spec(&spec)?;
    let opts = SimOptions::from_spec(&spec);
    let ks = a
        .shard
        .map_or_else(|| scope.sizes.clone(), |s| s.select(&scope.sizes));
    let bar = Progress::new(a.json, ks.len(), "instances");
    let instances = gate::check_instances(&spec, &net, &cert, (scope.sizing, &ks), &opts, &|| {
        bar.tick()
    })
    .map_err(fail)?;
    bar.finish();
    let report = match a.shard {
        // A shard reports its own instances; the family is concluded by `merge`.
        Some(_) => gate::CheckRun {
            name: spec.name.clone(),
            certificate: cert.to_json(),
            sizing: scope.sizing,
            instances,
            family: None,
        },
        None => gate::conclude_check(spec.name.clone(), cert.to_json(), scope.sizing, instances),
    };
    if let Some(j) = &a.junit {
        write_atomic(j, report.junit().as_bytes())?;
    }
    match (a.shard, a.json) {
        (Some(shard), true) => {
            let body = json!({
                "name": report.name,
                "certificate": report.certificate,
                "instances": report.instances.iter().map(gate::Instance::to_json).collect::<Vec<_>>(),
            });
            stdout::json(&gate::partial(
                &header("check", shard, &scope, &source, &a.input.written()),
                body,
            ))?;
        }
        (Some(shard), false) => {
            stdout::write(&format!(
                "shard {}/{}\n{}  the family's non-amplification is decided by `scalecert merge` on the --json parts\n",
                shard.index,
                shard.count,
                report.render()
            ))?;
        }
        (None, true) => stdout::json(&report.to_json())?,
        (None, false) => stdout::write(&report.render())?,
    }
    Ok(if report.passed() { EXIT_OK } else { EXIT_FAIL })
}

fn read_part(path: &Path) -> Result<(String, Value)> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| input_error(format!("cannot read part `{name}`: {e}")))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| {
        input_error(format!(
            "{name}:{}:{}: not a JSON partial result: {e}",
            e.line(),
            e.column().max(1)
        ))
    })?;
    Ok((name, v))
}

pub(super) fn run_merge(a: MergeArgs) -> Result<u8> {
    check_writable(&a.out, "--out")?;
    if let Some(j) = &a.junit {
        check_writable(j, "--junit")?;
    }
    let parts = a
        .parts
        .iter()
        .map(|p| read_part(p))
        .collect::<Result<Vec<_>>>()?;
    let merged = gate::merge(&parts).map_err(|e| input_error(format!("merge: {e}")))?;
    match merged {
        Merged::Sweep(s) => {
            if a.junit.is_some() {
                return Err(input_error(
                    "merge: --junit needs `check` parts; these are `sweep` parts",
                ));
            }
            write_atomic(&a.out, stdout::json_text(&s.to_json())?.as_bytes())?;
            stdout::write(&s.render())?;
            Ok(sweep_code(&s))
        }
        Merged::Check(r) => {
            write_atomic(&a.out, stdout::json_text(&r.to_json())?.as_bytes())?;
            if let Some(j) = &a.junit {
                // Both files or neither.
                if let Err(e) = write_atomic(j, r.junit().as_bytes()) {
                    let _ = std::fs::remove_file(&a.out);
                    return Err(e);
                }
            }
            stdout::write(&r.render())?;
            Ok(if r.passed() { EXIT_OK } else { EXIT_FAIL })
        }
    }
}
