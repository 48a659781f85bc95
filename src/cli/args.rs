//! Raw command-line arguments (clap), converted once into typed settings.

use clap::{Parser, Subcommand, ValueEnum};
use scalecert::gate::Shard;
use scalecert::spec::{Norm, TransformChoice};
use std::path::PathBuf;

/// Rigorous scalability certificates for delayed multiplex networks.
#[derive(Debug, Parser)]
#[command(name = "scalecert", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Certify conditions C1-C3 and compute the constants of the bound (5).
    Certify(CertifyArgs),
    /// Simulate the delayed closed loop and check the bound (5) along the trajectory.
    Simulate(SimulateArgs),
    /// Simulate the circles family for every number of circles and flag amplification.
    Sweep(SweepArgs),
    /// Write the full report: HTML, PDF, paper figures, LaTeX table and JSON results.
    #[cfg(feature = "report")]
    Report(ReportArgs),
    /// Design gains and transform that certify, optimising an objective.
    Design(DesignArgs),
    /// The CI gate: check every instance of the family (certificate per agent, uniformity,
    /// bound (5), amplification); exit 1 naming the instance, the check and the numbers.
    Check(CheckArgs),
    /// Join the `--shard I/N --json` parts of a sweep or a check into the unsharded result.
    Merge(MergeArgs),
}

#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The formation spec (TOML).
    pub spec: PathBuf,
    /// The numbers of circles to check: `1..=K`, `A..=B` or `K` (default 1..=topology.circles).
    #[arg(long)]
    pub circles: Option<String>,
    /// Write JUnit XML here: one testsuite per instance, one testcase per check.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Print exactly one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// Run only the I-th of N shares of the instances; with --json print a partial result
    /// for `scalecert merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The partial results (`sweep` or `check` with `--shard I/N --json`), every shard once.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// Write the merged result (exactly what the unsharded `--json` run prints) here.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// For check parts: also write the merged JUnit XML here.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
}

#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// The formation spec (TOML); its optional [design] table configures the design.
    pub spec: PathBuf,
    /// What to optimise (overrides design.objective).
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the spec with the designed gains and transform (it certifies as is).
    #[arg(long, value_name = "OUT.toml")]
    pub write: Option<PathBuf>,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ObjectiveArg {
    /// Maximise the sum of the delayed gains c_k (the authors' objective).
    Coupling,
    /// Maximise sigma_bar - sigma_under.
    Margin,
    /// Minimise gamma.
    Gain,
}

impl From<ObjectiveArg> for scalecert::spec::DesignObjective {
    fn from(o: ObjectiveArg) -> Self {
        match o {
            ObjectiveArg::Coupling => Self::Coupling,
            ObjectiveArg::Margin => Self::Margin,
            ObjectiveArg::Gain => Self::Gain,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The formation spec (TOML).
    pub spec: PathBuf,
    /// The report directory (created; an earlier report there is replaced atomically).
    #[arg(long)]
    pub out: PathBuf,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// The formation spec (TOML).
    pub spec: PathBuf,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Simulated time in seconds (overrides simulation.horizon).
    #[arg(long)]
    pub horizon: Option<f64>,
    /// Number of circles (overrides topology.circles).
    #[arg(long)]
    pub circles: Option<usize>,
    /// Write `deviations.csv` (|x_i - x_i*|_2 per agent every 0.05 s) into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The formation spec (TOML), topology.kind = "circles".
    pub spec: PathBuf,
    /// The numbers of circles: `1..=K`, `A..=B` or `K`.
    #[arg(long)]
    pub circles: String,
    /// Print exactly one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// Run only the I-th of N shares of the circles; with --json print a partial result for
    /// `scalecert merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// `A..=B`, `A..B` or a single `K`.
pub fn parse_range(s: &str) -> Result<Vec<usize>, String> {
    let bad = || format!("`{s}` is not a range of circles; expected e.g. `1..=10`");
    let num = |t: &str| t.trim().parse::<usize>().map_err(|_| bad());
    let (a, b) = if let Some((a, b)) = s.split_once("..=") {
        (num(a)?, num(b)?)
    } else if let Some((a, b)) = s.split_once("..") {
        (num(a)?, num(b)?.checked_sub(1).ok_or_else(bad)?)
    } else {
        let k = num(s)?;
        (k, k)
    };
    if a == 0 || a > b {
        return Err(format!(
            "`{s}`: the range must be non-empty and start at 1 or more"
        ));
    }
    if b > 1000 {
        return Err(format!("`{s}`: at most 1000 circles"));
    }
    Ok((a..=b).collect())
}

#[derive(Debug, clap::Args)]
pub struct CertifyArgs {
    /// The formation spec (TOML).
    pub spec: PathBuf,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// The p of the p-norms (overrides certificate.norm).
    #[arg(long, value_enum)]
    pub norm: Option<NormArg>,
    /// `auto` or the alphas `A1,A2,...` (overrides certificate.transform).
    #[arg(long, allow_hyphen_values = true)]
    pub transform: Option<String>,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum NormArg {
    #[value(name = "1")]
    One,
    #[value(name = "2")]
    Two,
    #[value(name = "inf")]
    Inf,
}

impl From<NormArg> for Norm {
    fn from(n: NormArg) -> Norm {
        match n {
            NormArg::One => Norm::One,
            NormArg::Two => Norm::Two,
            NormArg::Inf => Norm::Inf,
        }
    }
}

/// `auto` or comma-separated finite numbers.
pub fn parse_transform(s: &str) -> Result<TransformChoice, String> {
    if s.trim() == "auto" {
        return Ok(TransformChoice::Auto);
    }
    let mut v = Vec::new();
    for part in s.split(',') {
        let x: f64 = part.trim().parse().map_err(|_| {
            format!(
                "`{}` is not a number; expected `auto` or alphas like `-0.6,-1.5`",
                part.trim()
            )
        })?;
        if !x.is_finite() {
            return Err(format!(
                "`{}` is not finite; alphas must be finite numbers",
                part.trim()
            ));
        }
        v.push(x);
    }
    Ok(TransformChoice::Fixed(v))
}
