//! The library without the command line: parse a spec, build its network, certify it, and
//! print the verdict with the constants of the bound (5).
//!
//! ```text
//! cargo run --example certify -- examples/seed.toml
//! ```
//!
//! Exit code 0 when the spec certifies, 1 when it does not, 2 on bad input.

use scalecert::certify::{certify, CertifyOptions, Verdict};
use scalecert::network::Network;
use scalecert::numfmt::{lower, upper};
use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: cargo run --example certify -- SPEC.toml");
        return ExitCode::from(2);
    };
    match run(&path) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            eprintln!("{message}");
            ExitCode::from(2)
        }
    }
}

/// Certify the spec at `path`; whether it certifies, or why it could not be read.
fn run(path: &str) -> Result<bool, String> {
    let source = std::fs::read_to_string(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
    // Every error in the file at once, rendered with line, column and a hint.
    let spec = scalecert::spec::parse(&source, path, &[]).map_err(|d| d.render(path, &source))?;
    let net = Network::build(&spec.topology).map_err(|e| e.to_string())?;
    let opts = CertifyOptions::from_spec(&spec);
    let cert = certify(&spec, &net, &opts).map_err(|e| e.to_string())?;

    match &cert.verdict {
        Verdict::Certified => println!("{}: certified", cert.name),
        Verdict::NotCertified { failing } => {
            println!("{}: not certified: {}", cert.name, failing.message)
        }
        Verdict::Inconclusive { reason } => println!("{}: inconclusive: {reason}", cert.name),
    }
    println!(
        "  {} agents, {} layers, p-norm {}, transform alphas {:?}",
        cert.agents,
        cert.layers,
        cert.norm.as_str(),
        cert.transform
    );
    // Bounds are printed on their safe side: a lower bound rounded down, an upper bound up.
    println!(
        "  sigma_bar >= {}, sigma_under <= {} (C2, C3: sigma_bar > sigma_under)",
        lower(cert.sigma_bar),
        upper(cert.sigma_under)
    );
    // The constants of the bound (5): kappa e^(-lambda_hat t) on the initial deviations, and
    // gamma = kappa / (sigma_bar - sigma_under) on the residual disturbance.
    let none = || "none".to_string();
    println!(
        "  bound (5): kappa <= {}, lambda_hat >= {}, gamma <= {}",
        upper(cert.kappa),
        cert.lambda_hat.map_or_else(none, lower),
        cert.gamma.map_or_else(none, upper)
    );
    Ok(cert.certified())
}
