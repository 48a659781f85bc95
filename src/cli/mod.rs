//! The command line: parse arguments, read files, call the library, print, map outcomes to
//! exit codes (0 certified / holds, 1 does not hold, 2 bad input or usage, 3 internal error).
//! A standard output closed by its reader (`scalecert certify SPEC | head -1`) ends a command
//! with exit code 0 and no message. This is the only module that touches the file system and
//! the terminal; it belongs to the binary, not to the library.

mod args;
mod gate;
mod progress;
#[cfg(feature = "report")]
mod report;
mod stdout;

use anyhow::Result;
use args::{CertifyArgs, Cli, Command, SimulateArgs};
use clap::Parser;
use scalecert::certify::{certify, CertifyOptions};
use scalecert::error::{Classify, Fault};
use scalecert::network;
use scalecert::spec::{self, Override};
use std::path::Path;
use std::process::ExitCode;

/// Exit code: the property holds / certified.
pub const EXIT_OK: u8 = 0;
/// Exit code: the property does not hold (not certified, inconclusive).
pub const EXIT_FAIL: u8 = 1;
/// Exit code: bad input or usage.
pub const EXIT_INPUT: u8 = 2;
/// Exit code: internal error.
pub const EXIT_INTERNAL: u8 = 3;

/// Bad input: printed on stderr, exit code [`EXIT_INPUT`].
#[derive(Debug)]
enum InputError {
    /// What is wrong, in one sentence; printed after `error: `.
    Message(String),
    /// A spec's diagnostics, rendered with their own `error:` headers and source lines.
    Diagnostics(String),
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputError::Message(m) => write!(f, "error: {m}"),
            InputError::Diagnostics(d) => f.write_str(d),
        }
    }
}
impl std::error::Error for InputError {}

/// Bad input the command line itself finds (a file it cannot read or write, say).
fn input_error(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError::Message(msg.into()))
}

/// A library error, classified by [`Classify`]: bad input, or an internal error.
fn fail<E: Classify>(e: E) -> anyhow::Error {
    match e.fault() {
        Fault::Input => input_error(e.to_string()),
        Fault::Internal => anyhow::anyhow!("{e}"),
    }
}

/// Entry point used by `main`: never panics outward; a panic becomes exit code 3.
pub fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let loc = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        eprintln!("scalecert: internal error{loc}: {msg}\nThis is a bug; please report it with the spec file and command.");
    }));
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    match std::panic::catch_unwind(|| run(args)) {
        Ok(Ok(code)) => ExitCode::from(code),
        Ok(Err(e)) if e.is::<stdout::Closed>() => ExitCode::from(EXIT_OK),
        Ok(Err(e)) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                eprintln!("{input}");
                ExitCode::from(EXIT_INPUT)
            } else {
                eprintln!("scalecert: internal error: {e:#}");
                ExitCode::from(EXIT_INTERNAL)
            }
        }
        Err(_) => ExitCode::from(EXIT_INTERNAL),
    }
}

/// Parse `args` (program name first) and run the command; returns the exit code.
pub fn run(args: Vec<std::ffi::OsString>) -> Result<u8> {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::*;
            let code = match e.kind() {
                DisplayHelp | DisplayVersion | DisplayHelpOnMissingArgumentOrSubcommand => EXIT_OK,
                _ => EXIT_INPUT,
            };
            let _ = e.print();
            return Ok(code);
        }
    };
    match cli.command {
        Command::Certify(a) => run_certify(a),
        Command::Simulate(a) => run_simulate(a),
        Command::Sweep(a) => gate::run_sweep(a),
        #[cfg(feature = "report")]
        Command::Report(a) => report::run(a),
        Command::Design(a) => run_design(a),
        Command::Check(a) => gate::run_check(a),
        Command::Merge(a) => gate::run_merge(a),
    }
}

/// Read and parse a spec file with overrides; errors are rendered with file, line, column.
fn load_spec(path: &Path, overrides: &[Override]) -> Result<spec::Spec> {
    load_spec_and_source(path, overrides).map(|(spec, _)| spec)
}

/// [`load_spec`], also returning the text that was parsed (reports print it, `design
/// --write` edits it), so the file is read once.
fn load_spec_and_source(path: &Path, overrides: &[Override]) -> Result<(spec::Spec, String)> {
    let source = std::fs::read_to_string(path)
        .map_err(|e| input_error(format!("cannot read spec file `{}`: {e}", path.display())))?;
    let origin = path.display().to_string();
    let spec = spec::parse(&source, &origin, overrides)
        .map_err(|d| anyhow::Error::new(InputError::Diagnostics(d.render(&origin, &source))))?;
    Ok((spec, source))
}

fn run_certify(a: CertifyArgs) -> Result<u8> {
    let spec = load_spec(&a.input.spec, &a.input.overrides())?;
    let net = network::Network::build(&spec.topology).map_err(fail)?;
    let mut opts = CertifyOptions::from_spec(&spec);
    if let Some(n) = a.norm {
        opts.norm = n.into();
    }
    if let Some(t) = &a.transform {
        opts.transform = t.clone();
    }
    let mut cert = certify(&spec, &net, &opts).map_err(fail)?;
    cert.headroom =
        Some(scalecert::certify::headroom::headroom(&spec, &net, &opts, &cert).map_err(fail)?);
    // The commands the hints print reproduce this run: --norm and --transform as overrides.
    let mut sets = a.input.written();
    if let Some(n) = a.norm {
        sets.push(match scalecert::spec::Norm::from(n) {
            scalecert::spec::Norm::Inf => "certificate.norm=\"inf\"".to_string(),
            other => format!("certificate.norm={}", other.as_str()),
        });
    }
    if a.transform.is_some() {
        sets.push(match &opts.transform {
            scalecert::spec::TransformChoice::Auto => "certificate.transform=\"auto\"".to_string(),
            scalecert::spec::TransformChoice::Fixed(v) => format!(
                "certificate.transform=[{}]",
                v.iter()
                    .map(|x| format!("{x:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
    }
    let spec_arg = a.input.spec.display().to_string();
    let inv = scalecert::design::hints::Invocation {
        spec_arg: &spec_arg,
        sets: &sets,
    };
    let hints = scalecert::design::hints::certify_hints(
        &spec,
        &net,
        &opts,
        &cert,
        cert.headroom.as_ref(),
        &inv,
    );
    if a.json {
        let mut v = cert.to_json();
        v["hints"] = serde_json::json!(hints);
        stdout::json(&v)?;
    } else {
        let mut text = cert.render(&opts.transform);
        for h in &hints {
            text += &format!("  what would help: {h}\n");
        }
        stdout::write(&text)?;
    }
    Ok(if cert.certified() { EXIT_OK } else { EXIT_FAIL })
}

fn run_design(a: args::DesignArgs) -> Result<u8> {
    let (spec, source) = load_spec_and_source(&a.input.spec, &a.input.overrides())?;
    let net = network::Network::build(&spec.topology).map_err(fail)?;
    let d = match scalecert::design::design(&spec, &net, a.objective.map(Into::into)) {
        Ok(d) => d,
        Err(
            e @ (scalecert::design::DesignError::Infeasible { .. }
            | scalecert::design::DesignError::Obstructed(_)),
        ) => {
            if a.json {
                let mut v = serde_json::json!({
                    "feasible": false, "message": e.to_string(),
                });
                if let scalecert::design::DesignError::Obstructed(o) = &e {
                    v["obstruction"] = o.to_json();
                }
                stdout::json(&v)?;
            }
            eprintln!("{spec_name}: INFEASIBLE: {e}", spec_name = spec.name);
            return Ok(EXIT_FAIL);
        }
        Err(e) => return Err(fail(e)),
    };
    if let Some(out) = &a.write {
        let text = d
            .spec_toml(&source, &a.input.spec.display().to_string())
            .map_err(|e| anyhow::anyhow!("writing the designed spec: {e}"))?;
        write_atomic(out, text.as_bytes())?;
    }
    if a.json {
        let mut v = d.to_json();
        v["feasible"] = serde_json::Value::Bool(true);
        stdout::json(&v)?;
    } else {
        stdout::write(&d.render())?;
    }
    Ok(EXIT_OK)
}

/// The directory `path` is in (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// `.NAME.TAG-PID` beside `path`: a temporary name in the same directory, so that a rename
/// onto `path` is atomic.
fn sibling(path: &Path, tag: &str) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".into());
    parent_dir(path).join(format!(".{name}.{tag}-{}", std::process::id()))
}

/// Write `bytes` to `path` atomically: a temporary file in the same directory, then rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = sibling(path, "tmp");
    // Errors name the file the user asked for; the temporary name means nothing to them.
    std::fs::write(&tmp, bytes).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        input_error(format!("cannot write `{}`: {e}", path.display()))
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        input_error(format!("cannot write `{}`: {e}", path.display()))
    })
}

/// Spec + network + certificate (the spec's own settings) for simulate, sweep and check.
fn load_certified(
    path: &Path,
    overrides: &[Override],
) -> Result<(
    spec::Spec,
    network::Network,
    scalecert::certify::Certificate,
)> {
    let spec = load_spec(path, overrides)?;
    let (net, cert) = certify_spec(&spec)?;
    Ok((spec, net, cert))
}

/// The spec's network and its certificate with the spec's own settings.
fn certify_spec(spec: &spec::Spec) -> Result<(network::Network, scalecert::certify::Certificate)> {
    let net = network::Network::build(&spec.topology).map_err(fail)?;
    let cert = certify(spec, &net, &CertifyOptions::from_spec(spec)).map_err(fail)?;
    Ok((net, cert))
}

/// Fail early, before a long computation, when `path` cannot be written because its
/// directory does not exist (a write that fails later is still reported, and leaves nothing).
fn check_writable(path: &Path, what: &str) -> Result<()> {
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(input_error(format!(
            "{what} `{}`: the directory `{}` does not exist",
            path.display(),
            dir.display()
        )));
    }
    if path.is_dir() {
        return Err(input_error(format!(
            "{what} `{}` is a directory; give a file name",
            path.display()
        )));
    }
    Ok(())
}

fn run_simulate(a: SimulateArgs) -> Result<u8> {
    // --circles and --horizon are overrides after the user's own, so the spec validates
    // them (and its diagnostics point at them) like any other.
    let mut overrides = a.input.overrides();
    let typed = |key: &str, value: String| Override {
        key: key.into(),
        value,
    };
    overrides.extend(a.circles.map(|k| typed("topology.circles", k.to_string())));
    overrides.extend(
        a.horizon
            .map(|h| typed("simulation.horizon", format!("{h:?}"))),
    );
    let (spec, net, cert) = load_certified(&a.input.spec, &overrides)?;
    // Created only once the spec is known to be good, so bad input leaves nothing behind.
    if let Some(dir) = &a.out {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir).map_err(|e| {
                input_error(format!(
                    "cannot create output directory `{}`: {e}",
                    dir.display()
                ))
            })?;
        }
    }
    let mut opts = scalecert::sim::SimOptions::from_spec(&spec);
    if a.out.is_some() {
        opts.record_every = Some(0.05);
    }
    let bar = progress::Progress::over_time(a.json, opts.horizon);
    let reached = |t: f64| bar.reached(t, opts.horizon);
    let watch = scalecert::sim::Watch {
        progress: Some(&reached),
        ..Default::default()
    };
    let sim = scalecert::sim::simulate(&spec, &net, &cert, &opts, Some(&watch));
    bar.finish();
    let sim = sim.map_err(fail)?;
    if let (Some(dir), Some(csv)) = (&a.out, sim.trajectory_csv()) {
        write_atomic(&dir.join("deviations.csv"), csv.as_bytes())?;
    }
    if a.json {
        stdout::json(&sim.to_json())?;
    } else {
        stdout::write(&format!("{}\n{}", spec.name, sim.render()))?;
    }
    // Growth that fails the run (above b(0), growing, or not decaying without a bound that
    // holds) is a failure as a violated bound is.
    let ok = cert.certified() && sim.bound_holds() && !sim.growth_fails();
    Ok(if ok { EXIT_OK } else { EXIT_FAIL })
}
