//! The command-line arguments, parsed once by clap into domain types: a range of circles, a
//! transform, spec overrides, a positive horizon. A bad value is refused while parsing, with
//! the `error: --FLAG VALUE: why` line of any other bad input.

use clap::builder::{StringValueParser, TypedValueParser};
use clap::{Parser, Subcommand, ValueEnum};
use scalecert::gate::Shard;
use scalecert::network::Sizing;
use scalecert::spec::{Norm, Override, TransformChoice};
use std::path::PathBuf;
use std::str::FromStr;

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

/// The spec a command reads and its overrides (every command but `merge`).
#[derive(Debug, clap::Args)]
pub struct SpecArgs {
    /// The formation spec (TOML).
    pub spec: PathBuf,
    /// Override one spec field: `--set protocol.delay=0.5` (dotted path, TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = text::<Set>())]
    pub set: Vec<Set>,
}

impl SpecArgs {
    /// The overrides, in order.
    pub fn overrides(&self) -> Vec<Override> {
        self.set.iter().map(|s| s.parsed.clone()).collect()
    }

    /// The overrides as the user wrote them.
    pub fn written(&self) -> Vec<String> {
        self.set.iter().map(|s| s.written.clone()).collect()
    }
}

/// One `--set KEY=VALUE`: the override, and its text as written, which the commands that
/// hints and reports print and the digest that ties shards to one run repeat verbatim.
#[derive(Clone, Debug)]
pub struct Set {
    pub written: String,
    pub parsed: Override,
}

impl FromStr for Set {
    type Err = String;

    fn from_str(s: &str) -> Result<Set, String> {
        let parsed = s
            .parse()
            .map_err(|e| format!("{}: {e}", scalecert::spec::shorten(s)))?;
        Ok(Set {
            written: s.to_string(),
            parsed,
        })
    }
}

#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("sizes").args(["circles", "agents", "side"])))]
pub struct CheckArgs {
    #[command(flatten)]
    pub sizes: SizeArgs,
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
    #[command(flatten)]
    pub input: SpecArgs,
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
#[command(mut_arg("spec", |a| a.help(
    "The formation spec (TOML); its optional [design] table configures the design"
)))]
pub struct DesignArgs {
    /// What to optimise (overrides design.objective).
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the spec with the designed gains and transform (it certifies as is).
    #[arg(long, value_name = "OUT.toml")]
    pub write: Option<PathBuf>,
    #[command(flatten)]
    pub input: SpecArgs,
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
    /// The report directory (created; an earlier report there is replaced atomically).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub input: SpecArgs,
}

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Simulated time in seconds (overrides simulation.horizon).
    #[arg(long, value_parser = horizon())]
    pub horizon: Option<f64>,
    /// Number of circles (overrides topology.circles).
    #[arg(long)]
    pub circles: Option<usize>,
    /// Write `deviations.csv` (|x_i - x_i*|_2 per agent every 0.05 s) into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub input: SpecArgs,
}

#[derive(Debug, clap::Args)]
#[command(mut_arg("spec", |a| a.help("The formation spec (TOML): circles, ring, path or a square grid")))]
#[command(group(clap::ArgGroup::new("sizes").required(true).args(["circles", "agents", "side"])))]
pub struct SweepArgs {
    #[command(flatten)]
    pub sizes: SizeArgs,
    /// Print exactly one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// Run only the I-th of N shares of the sizes; with --json print a partial result for
    /// `scalecert merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub input: SpecArgs,
}

#[derive(Debug, clap::Args)]
pub struct CertifyArgs {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// The p of the p-norms (overrides certificate.norm).
    #[arg(long, value_enum)]
    pub norm: Option<NormArg>,
    /// `auto` or the alphas `A1,A2,...` (overrides certificate.transform).
    #[arg(long, allow_hyphen_values = true, value_parser = transform())]
    pub transform: Option<TransformChoice>,
    #[command(flatten)]
    pub input: SpecArgs,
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

/// The sizes of a family that `sweep` and `check` run (at most one of the three; `check`
/// without one checks its default instances).
#[derive(Debug, clap::Args)]
#[group(skip)]
pub struct SizeArgs {
    /// The numbers of circles (topology.kind = "circles"): `1..=K`, `A..=B` or `K`
    /// (check's default: 1..=topology.circles).
    #[arg(long, value_name = "RANGE", value_parser = sizes_of(Sizing::Circles))]
    pub circles: Option<SizeRange>,
    /// The numbers of agents (topology.kind = "ring" or "path"): `2..=200`, `A..B` or `N`.
    #[arg(long, value_name = "RANGE", value_parser = sizes_of(Sizing::Agents))]
    pub agents: Option<SizeRange>,
    /// The sides of a square grid (topology.kind = "grid", rows = cols): `1..=10` or `S`.
    #[arg(long, value_name = "RANGE", value_parser = sizes_of(Sizing::Side))]
    pub side: Option<SizeRange>,
}

impl SizeArgs {
    /// The flag given, as its sizing and every size in order.
    pub fn requested(&self) -> Option<(Sizing, Vec<usize>)> {
        [self.circles, self.agents, self.side]
            .into_iter()
            .flatten()
            .next()
            .map(|r| (r.sizing, (r.first..=r.last).collect()))
    }
}

/// A range of sizes of a family (`--circles`, `--agents`, `--side`): non-empty, from 1, at
/// most the sizing's largest; written `A..=B`, `A..B` or a single `K`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeRange {
    sizing: Sizing,
    first: usize,
    last: usize,
}

impl SizeRange {
    fn parse(s: &str, sizing: Sizing) -> Result<SizeRange, String> {
        let name = sizing.name();
        let bad = || format!("`{s}` is not a range of {name}; expected e.g. `1..=10`");
        let num = |t: &str| t.trim().parse::<usize>().map_err(|_| bad());
        let (first, last) = if let Some((a, b)) = s.split_once("..=") {
            (num(a)?, num(b)?)
        } else if let Some((a, b)) = s.split_once("..") {
            (num(a)?, num(b)?.checked_sub(1).ok_or_else(bad)?)
        } else {
            let k = num(s)?;
            (k, k)
        };
        if first == 0 || first > last {
            return Err(format!(
                "`{s}`: the range must be non-empty and start at 1 or more"
            ));
        }
        if last > sizing.largest() {
            let most = sizing.largest();
            return Err(format!(
                "`{s}`: at most {most} {}",
                match sizing {
                    Sizing::Side => "on a side",
                    _ => name,
                }
            ));
        }
        Ok(SizeRange {
            sizing,
            first,
            last,
        })
    }
}

/// The value parser of one sizing's flag.
fn sizes_of(sizing: Sizing) -> Checked<StringValueParser, SizeRange> {
    Checked {
        read: StringValueParser::new(),
        check: match sizing {
            Sizing::Circles => |s| SizeRange::parse(&s, Sizing::Circles),
            Sizing::Agents => |s| SizeRange::parse(&s, Sizing::Agents),
            Sizing::Side => |s| SizeRange::parse(&s, Sizing::Side),
        },
    }
}

/// `auto` or comma-separated finite numbers; a refusal repeats the value.
fn parse_transform(s: String) -> Result<TransformChoice, String> {
    if s.trim() == "auto" {
        return Ok(TransformChoice::Auto);
    }
    let mut v = Vec::new();
    for part in s.split(',') {
        let x: f64 = part.trim().parse().map_err(|_| {
            format!(
                "{s}: `{}` is not a number; expected `auto` or alphas like `-0.6,-1.5`",
                part.trim()
            )
        })?;
        if !x.is_finite() {
            return Err(format!(
                "{s}: `{}` is not finite; alphas must be finite numbers",
                part.trim()
            ));
        }
        v.push(x);
    }
    Ok(TransformChoice::Fixed(v))
}

/// A positive, finite number of seconds.
fn positive_seconds(h: f64) -> Result<f64, String> {
    if h.is_finite() && h > 0.0 {
        Ok(h)
    } else {
        Err(format!(
            "{h}: the horizon must be a positive number of seconds"
        ))
    }
}

/// A clap value parser: `read` turns the text into a value (refusing it with clap's own
/// message), `check` the value into the domain type; `check`'s refusal `why` is printed as
/// `error: --FLAG why`, the line any other bad input gets.
#[derive(Clone)]
pub struct Checked<P: TypedValueParser, T> {
    read: P,
    check: fn(P::Value) -> Result<T, String>,
}

impl<P, T> TypedValueParser for Checked<P, T>
where
    P: TypedValueParser,
    T: Clone + Send + Sync + 'static,
{
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let read = self.read.parse_ref(cmd, arg, value)?;
        (self.check)(read).map_err(|why| {
            let flag = arg
                .and_then(clap::Arg::get_long)
                .map_or_else(String::new, |long| format!("--{long} "));
            let kind = clap::error::ErrorKind::ValueValidation;
            clap::Error::raw(kind, format!("{flag}{why}\n")).with_cmd(cmd)
        })
    }
}

/// A value of a type that reads itself from text ([`FromStr`]).
fn text<T>() -> Checked<StringValueParser, T>
where
    T: FromStr<Err = String> + Clone + Send + Sync + 'static,
{
    Checked {
        read: StringValueParser::new(),
        check: |s| s.parse(),
    }
}

/// `--transform`: `auto` or the alphas.
fn transform() -> Checked<StringValueParser, TransformChoice> {
    Checked {
        read: StringValueParser::new(),
        check: parse_transform,
    }
}

/// A number read as clap reads one, with clap's refusal of what is not one.
type Number = fn(&str) -> Result<f64, std::num::ParseFloatError>;

/// `--horizon`: a number, positive and finite.
fn horizon() -> Checked<Number, f64> {
    Checked {
        read: f64::from_str,
        check: positive_seconds,
    }
}
