//! The command line: parse arguments, read files, call the library, print, map outcomes to
//! exit codes (0 certified / holds, 1 does not hold, 2 bad input or usage, 3 internal error).
//! This is the only module that touches the file system and the terminal.

mod args;

use crate::certify::{certify, CertifyOptions};
use crate::network;
use crate::spec::{self, Override};
use anyhow::Result;
use args::{CertifyArgs, Cli, Command};
use clap::Parser;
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

/// A bad-input error already rendered for the user.
#[derive(Debug)]
struct InputError(String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for InputError {}

fn input_error(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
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
        Ok(Err(e)) => {
            if let Some(InputError(msg)) = e.downcast_ref::<InputError>() {
                eprintln!("{msg}");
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
    }
}

/// Read and parse a spec file with overrides; errors are rendered with file, line, column.
fn load_spec(path: &Path, sets: &[String]) -> Result<spec::Spec> {
    let source = std::fs::read_to_string(path).map_err(|e| {
        input_error(format!(
            "error: cannot read spec file `{}`: {e}",
            path.display()
        ))
    })?;
    let mut overrides = Vec::with_capacity(sets.len());
    for s in sets {
        let o: Override = s
            .parse()
            .map_err(|e| input_error(format!("error: --set {s}: {e}")))?;
        overrides.push(o);
    }
    let origin = path.display().to_string();
    spec::parse(&source, &origin, &overrides).map_err(|d| input_error(d.render(&origin, &source)))
}

fn run_certify(a: CertifyArgs) -> Result<u8> {
    let spec = load_spec(&a.spec, &a.set)?;
    let net =
        network::Network::build(&spec.topology).map_err(|e| input_error(format!("error: {e}")))?;
    let mut opts = CertifyOptions::from_spec(&spec);
    if let Some(n) = a.norm {
        opts.norm = n.into();
    }
    if let Some(t) = &a.transform {
        opts.transform = args::parse_transform(t)
            .map_err(|e| input_error(format!("error: --transform {t}: {e}")))?;
    }
    let cert = certify(&spec, &net, &opts).map_err(|e| input_error(format!("error: {e}")))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&cert.to_json())?);
    } else {
        print!("{}", cert.render(&opts.transform));
    }
    Ok(if cert.certified() { EXIT_OK } else { EXIT_FAIL })
}
