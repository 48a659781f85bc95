//! Hostile input through the real binary, for every command: NaN and infinite numbers,
//! nesting a million deep, a billion agents, and output that cannot be written. Each gets a
//! clear message, exit code 2, no panic, nothing on stdout and nothing written.

use crate::util::scalecert;
use std::path::{Path, PathBuf};

const SEED: &str = "examples/seed.toml";

/// Run scalecert in `cwd`; assert exit 2, empty stdout, no panic; return stderr.
fn refused_in(cwd: &Path, args: &[&str]) -> String {
    let out = scalecert().current_dir(cwd).args(args).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: stdout on bad input");
    assert!(
        !err.contains("panicked") && !err.contains("internal error"),
        "{args:?}: {err}"
    );
    err
}

/// A scratch directory holding `spec.toml` with `text`; returns (dir, spec path).
fn scratch(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("spec.toml");
    std::fs::write(&spec, text).unwrap();
    (dir, spec)
}

/// The files in `dir` besides `spec.toml`.
fn written(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n != "spec.toml")
        .collect();
    v.sort();
    v
}

/// Every command on the spec in `dir`, each asked to write into `dir`; each must refuse with
/// a message containing `expect` and leave `dir` as it was.
fn every_command_refuses(text: &str, expect: &str) {
    let (dir, _) = scratch(text);
    let commands: [&[&str]; 7] = [
        &["certify", "spec.toml"],
        &["simulate", "spec.toml", "--out", "sim"],
        &["sweep", "spec.toml", "--circles", "1..=2"],
        &[
            "check",
            "spec.toml",
            "--circles",
            "1..=2",
            "--junit",
            "check.xml",
        ],
        &["check", "spec.toml", "--shard", "1/2", "--json"],
        &["report", "spec.toml", "--out", "report"],
        &["design", "spec.toml", "--write", "designed.toml"],
    ];
    for args in commands {
        let err = refused_in(dir.path(), args);
        assert!(
            err.contains(expect),
            "{args:?}: expected `{expect}` in\n{err}"
        );
        assert_eq!(written(dir.path()), Vec::<String>::new(), "{args:?} wrote");
    }
}

fn seed() -> String {
    std::fs::read_to_string(SEED).unwrap()
}

#[test]
fn nan_and_infinite_numbers_are_refused_by_every_command() {
    let nan = seed().replace("delay = 0.33 ", "delay = nan ");
    every_command_refuses(
        &nan,
        "error: protocol.delay is NaN; numbers in a spec must be finite\n  --> spec.toml:19:9 (protocol.delay)",
    );
    let inf = seed().replace(
        "leader_gains  = [1.4342, 1.536, 0.4937]",
        "leader_gains  = [inf, 1.536, -inf]",
    );
    let (dir, _) = scratch(&inf);
    let err = refused_in(dir.path(), &["certify", "spec.toml"]);
    assert!(err.contains("protocol.leader_gains[0] is inf; numbers in a spec must be finite\n  --> spec.toml:20:18"), "{err}");
    assert!(err.contains("protocol.leader_gains[2] is -inf"), "{err}");
    every_command_refuses(&inf, "is inf; numbers in a spec must be finite");
    // Through --set, and in a flag.
    let err = refused_in(
        Path::new("."),
        &["certify", SEED, "--set", "simulation.horizon=+inf"],
    );
    assert!(
        err.contains("simulation.horizon is inf; numbers in a spec must be finite"),
        "{err}"
    );
    let err = refused_in(Path::new("."), &["simulate", SEED, "--horizon", "NaN"]);
    assert!(
        err.contains("--horizon NaN: the horizon must be a positive number of seconds"),
        "{err}"
    );
    let err = refused_in(Path::new("."), &["certify", SEED, "--transform", "inf,0"]);
    assert!(err.contains("alphas must be finite numbers"), "{err}");
}

#[test]
fn nesting_a_million_deep_is_refused_with_a_short_message() {
    let deep = 1_000_000;
    let expr = format!("{}x{}", "(".repeat(deep), ")".repeat(deep));
    let text = seed().replace(
        "coupling = \"tanh(0.1*x)\"",
        &format!("coupling = \"{expr}\""),
    );
    let (dir, _) = scratch(&text);
    let err = refused_in(dir.path(), &["certify", "spec.toml"]);
    assert!(
        err.contains("expression nested too deeply (more than 200 levels)"),
        "{err}"
    );
    assert!(
        err.contains("spec.toml:23:213 (protocol.coupling)"),
        "{err}"
    );
    // The source line is megabytes long: the message shows a window of it.
    assert!(err.len() < 1000, "{} bytes of message", err.len());
    every_command_refuses(&text, "expression nested too deeply");
    // TOML arrays and inline tables nested a million deep.
    for (open, close) in [("[", "]"), ("{a=", "}")] {
        let text = format!(
            "name = \"x\"\nz = {}1{}\n",
            open.repeat(deep),
            close.repeat(deep)
        );
        let (dir, _) = scratch(&text);
        let err = refused_in(dir.path(), &["certify", "spec.toml"]);
        assert!(
            err.contains("error: arrays or inline tables are nested too deeply\n --> spec.toml:2:"),
            "{err}"
        );
        assert!(err.len() < 1000, "{} bytes of message", err.len());
    }
    // An expression nested deeply through --set (an argument is at most 128 KiB).
    let deep_set = format!(
        "protocol.coupling=\"{}x{}\"",
        "(".repeat(60_000),
        ")".repeat(60_000)
    );
    let err = refused_in(Path::new("."), &["certify", SEED, "--set", &deep_set]);
    assert!(err.contains("expression nested too deeply"), "{err}");
    assert!(err.len() < 1000, "{} bytes of message", err.len());
}

#[test]
fn a_billion_agents_is_refused_before_anything_is_built() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["certify", SEED, "--set", "topology.circles=22361"],
            "22361 circles hold 2K(K+1) = 1000073364 agents, more than the limit of 50000000",
        ),
        (
            &["simulate", SEED, "--circles", "22361"],
            "22361 circles hold 2K(K+1) = 1000073364 agents",
        ),
        (
            &[
                "certify",
                "examples/ring.toml",
                "--set",
                "topology.agents=1000000000",
            ],
            "1000000000 agents, more than the limit of 50000000",
        ),
        (
            &[
                "certify",
                "examples/grid.toml",
                "--set",
                "topology.rows=31623",
                "--set",
                "topology.cols=31623",
            ],
            "a 31623 x 31623 grid holds 1000014129 agents",
        ),
        (
            &["sweep", SEED, "--circles", "1..=1000000000"],
            "--circles `1..=1000000000`: at most 1000 circles",
        ),
        (
            &["check", SEED, "--circles", "22361"],
            "--circles `22361`: at most 1000 circles",
        ),
        (
            &["check", SEED, "--set", "topology.circles=4999"],
            "topology.circles = 4999: check covers at most 1000 circles; give --circles A..=B",
        ),
    ];
    for (args, expect) in cases {
        let err = refused_in(Path::new("."), args);
        assert!(
            err.contains(expect),
            "{args:?}: expected `{expect}` in\n{err}"
        );
    }
    let edges = "name = \"x\"\ndimension = 1\n[topology]\nkind = \"edges\"\nedges = [[0, 999999999]]\n\
                 [protocol]\nlayers = 0\ndelay = 0.1\nleader_gains = [1.0]\ndelayed_gains = [0.1]\n";
    every_command_refuses(
        edges,
        "agent index 999999999 implies 1000000000 agents, more than the limit of 50000000\n --> spec.toml:5:10 (topology.edges)",
    );
}

#[test]
fn output_that_cannot_be_written_is_an_input_error_and_leaves_nothing() {
    // /proc takes no new files, even for root; a path below a regular file has no directory.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    let below = file.join("out");
    let below = below.to_str().unwrap();
    let p1 = dir.path().join("p1.json");
    let p2 = dir.path().join("p2.json");
    for (i, p) in [&p1, &p2].iter().enumerate() {
        let shard = format!("{}/2", i + 1);
        let out = scalecert()
            .args([
                "sweep",
                SEED,
                "--circles",
                "1..=2",
                "--shard",
                &shard,
                "--json",
            ])
            .output()
            .unwrap();
        std::fs::write(p, out.stdout).unwrap();
    }
    let c1 = dir.path().join("c1.json");
    let out = scalecert()
        .args(["check", SEED, "--circles", "1", "--shard", "1/1", "--json"])
        .output()
        .unwrap();
    std::fs::write(&c1, out.stdout).unwrap();
    // merge writes its JSON and its JUnit, or neither.
    let junit = dir.path().join("merged.xml");
    let err = refused_in(
        Path::new("."),
        &[
            "merge",
            c1.to_str().unwrap(),
            "--out",
            "/proc/scalecert-test.json",
            "--junit",
            junit.to_str().unwrap(),
        ],
    );
    assert!(
        err.contains("cannot write `/proc/scalecert-test.json`"),
        "{err}"
    );
    assert!(!junit.exists(), "merge left its JUnit file behind");
    let (p1, p2) = (p1.to_str().unwrap(), p2.to_str().unwrap());
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "simulate",
                SEED,
                "--horizon",
                "1",
                "--out",
                "/proc/scalecert-test",
            ],
            "cannot create output directory `/proc/scalecert-test`",
        ),
        (
            vec!["report", SEED, "--out", "/proc/scalecert-test"],
            "cannot write the report to `/proc/scalecert-test`",
        ),
        (
            vec![
                "check",
                SEED,
                "--circles",
                "1",
                "--junit",
                "/proc/scalecert-test.xml",
            ],
            "cannot write `/proc/scalecert-test.xml`",
        ),
        (
            vec!["design", SEED, "--write", "/proc/scalecert-test.toml"],
            "cannot write `/proc/scalecert-test.toml`",
        ),
        (
            vec!["merge", p1, p2, "--out", "/proc/scalecert-test.json"],
            "cannot write `/proc/scalecert-test.json`",
        ),
        (
            vec!["check", SEED, "--circles", "1", "--junit", below],
            "does not exist",
        ),
        (vec!["merge", p1, p2, "--out", below], "does not exist"),
        (
            vec!["simulate", SEED, "--horizon", "1", "--out", below],
            "cannot create output directory",
        ),
        (
            vec!["report", SEED, "--out", below],
            "cannot write the report to",
        ),
    ];
    for (args, expect) in cases {
        let err = refused_in(Path::new("."), &args);
        assert!(
            err.contains(expect),
            "{args:?}: expected `{expect}` in\n{err}"
        );
        // The temporary file's name is not what the user asked for.
        assert!(!err.contains(".tmp-"), "{args:?}: {err}");
    }
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    left.sort();
    assert_eq!(left, ["c1.json", "p1.json", "p2.json", "plain"]);
}

/// The seed with `coupling` in place of tanh(0.1*x), in a scratch directory.
fn seed_with_coupling(coupling: &str) -> (tempfile::TempDir, PathBuf) {
    let text = seed().replace(
        "coupling = \"tanh(0.1*x)\"",
        &format!("coupling = \"{coupling}\""),
    );
    scratch(&text)
}

#[test]
fn a_coupling_undefined_on_part_of_r_is_refused_before_any_simulation() {
    // 0*sqrt(x) disappears when psi' is simplified; psi itself is undefined for x < 0.
    let (dir, _) = seed_with_coupling("0.1*tanh(x) + 0*sqrt(x)");
    for args in [
        &["certify", "spec.toml"][..],
        &["simulate", "spec.toml", "--out", "sim"],
    ] {
        let err = refused_in(dir.path(), args);
        assert!(
            err.contains("protocol.coupling `0.1*tanh(x) + 0*sqrt(x)` is undefined at x = -1 (sqrt of an argument that may be < 0); it must be defined over all of R"),
            "{args:?}: {err}"
        );
        assert!(
            err.contains("--> spec.toml:23:12 (protocol.coupling)"),
            "{err}"
        );
        assert!(err.contains("set certificate.coupling_box"), "{err}");
    }
    assert_eq!(written(dir.path()), Vec::<String>::new());
    let (dir, _) = seed_with_coupling("x + 0*log(x+1)");
    let err = refused_in(dir.path(), &["certify", "spec.toml"]);
    assert!(
        err.contains("is undefined at x = -1 (log of an argument that may be <= 0)"),
        "{err}"
    );
    // ... but on a coupling box where it is defined it is accepted.
    let text = seed()
        .replace(
            "coupling = \"tanh(0.1*x)\"",
            "coupling = \"0.1*x + 0*log(x+1)\"",
        )
        .replace("# coupling_box = 5.0", "coupling_box = 0.5");
    let (dir, _) = scratch(&text);
    let out = scalecert()
        .current_dir(dir.path())
        .args(["certify", "spec.toml"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_residual_dividing_by_zero_is_refused_at_validation() {
    let text = seed().replace(
        "residual = [\"0.05*sin(t)*exp(-0.3*t)\", \"0.06*sin(t)*exp(-0.3*t)\"]",
        "residual = [\"1/0*sin(t)\", \"0.06*sin(t)*exp(-0.3*t)\"]",
    );
    let expect = "disturbance[0].residual[0] `1/0*sin(t)` is undefined at t = 1 (division by an argument that may be 0); it must be defined for every t >= 0";
    let (dir, _) = scratch(&text);
    let err = refused_in(dir.path(), &["simulate", "spec.toml", "--out", "sim"]);
    assert!(err.contains(expect), "{err}");
    assert!(
        err.contains("--> spec.toml:28:13 (disturbance[0].residual[0])"),
        "{err}"
    );
    every_command_refuses(&text, expect);
}

#[test]
fn a_coupling_with_unbounded_slope_is_an_input_error_not_an_internal_one() {
    // x^100: 100 x^99 grows without bound; the tail evaluation proves it. (Needs the interval
    // overflow fix of src/interval/ for the boxes where x^99 overflows.)
    let (dir, _) = seed_with_coupling("x^100");
    let err = refused_in(dir.path(), &["certify", "spec.toml"]);
    assert!(
        err.contains("coupling `x^100` has unbounded slope over all of R"),
        "{err}"
    );
    assert!(err.contains("(protocol.coupling)"), "{err}");
}

#[test]
fn a_horizon_the_integrator_cannot_resolve_is_refused_up_front() {
    // Today's main: `--horizon 1e20` starts integrating and stops with "step size ... is below
    // the floating-point resolution of t", exit 3. The delay 0.33 s must span 1024 units of
    // the time resolution 16 eps T: T <= 0.33 / (1024 * 16 eps) = 9.07e10 s.
    let err = refused_in(Path::new("."), &["simulate", SEED, "--horizon", "1e20"]);
    assert!(
        err.contains("simulation.horizon = 1e20 s is beyond what the integrator resolves"),
        "{err}"
    );
    assert!(err.contains("use a horizon of at most 9.07e10 s"), "{err}");
    // The same in the spec, for every command, with the line of the field.
    let text = seed().replace("horizon = 80.0", "horizon = 1e20");
    every_command_refuses(&text, "simulation.horizon = 1e20 s is beyond");
    let (dir, _) = scratch(&text);
    let err = refused_in(dir.path(), &["certify", "spec.toml"]);
    let line = text
        .lines()
        .position(|l| l.starts_with("horizon = 1e20"))
        .unwrap()
        + 1;
    assert!(err.contains(&format!("spec.toml:{line}:")), "{err}");
    // A delay too short for any horizon is refused at the delay.
    let text = seed().replace("delay = 0.33 ", "delay = 1e-300 ");
    let (dir, _) = scratch(&text);
    let err = refused_in(dir.path(), &["simulate", "spec.toml"]);
    assert!(
        err.contains("protocol.delay = 1e-300 s is too short"),
        "{err}"
    );
    assert!(
        err.contains("no horizon works with a delay this short"),
        "{err}"
    );
}
