//! The CI gate through the real binary: `check` with JUnit, shards of `sweep` and `check`
//! merged into exactly the unsharded output, and every way a merge is refused.

use crate::util::reference::{seed_scale_limit, SEED_DELAYED as C};
use crate::util::scalecert;
use std::path::Path;

const SEED: &str = "examples/seed.toml";

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

/// The binary on `args`, its exit code and output; a panic or internal error fails the test.
fn gate(args: &[&str]) -> Run {
    let out = scalecert().args(args).output().unwrap();
    let run = Run {
        code: out.status.code().expect("exited"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    };
    assert!(
        !run.stderr.contains("panicked") && !run.stderr.contains("internal error"),
        "{}",
        run.stderr
    );
    run
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The JUnit file parsed, checked for the structure CI systems read: `testsuites` holding
/// `testsuite`s whose counts match their `testcase`s, each testcase named, with at most one
/// `failure` or `skipped`. Returns (suite name, [(testcase, failure type or "" or "skipped")]).
fn junit(text: &str) -> Vec<(String, Vec<(String, String)>)> {
    let doc = roxmltree::Document::parse(text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let attr = |n: roxmltree::Node, k: &str| -> usize {
        n.attribute(k)
            .unwrap_or_else(|| panic!("{} without {k}", n.tag_name().name()))
            .parse()
            .unwrap()
    };
    let mut suites = Vec::new();
    let (mut tests, mut failures, mut skipped) = (0, 0, 0);
    for s in root.children().filter(|n| n.is_element()) {
        assert_eq!(s.tag_name().name(), "testsuite");
        let mut cases = Vec::new();
        for c in s.children().filter(|n| n.is_element()) {
            assert_eq!(c.tag_name().name(), "testcase");
            assert!(!c.attribute("classname").unwrap_or("").is_empty());
            let inner: Vec<_> = c
                .children()
                .filter(|n| n.is_element() && n.tag_name().name() != "system-out")
                .collect();
            assert!(inner.len() <= 1, "a testcase with several outcomes");
            let outcome = match inner.first() {
                None => String::new(),
                Some(n) if n.tag_name().name() == "failure" => {
                    assert!(!n.attribute("message").unwrap_or("").is_empty());
                    n.attribute("type").expect("failure type").to_string()
                }
                Some(n) => {
                    assert_eq!(n.tag_name().name(), "skipped");
                    "skipped".to_string()
                }
            };
            cases.push((
                c.attribute("name").expect("testcase name").to_string(),
                outcome,
            ));
        }
        let f = cases
            .iter()
            .filter(|c| !c.1.is_empty() && c.1 != "skipped")
            .count();
        let sk = cases.iter().filter(|c| c.1 == "skipped").count();
        assert_eq!(attr(s, "tests"), cases.len());
        assert_eq!(attr(s, "failures"), f);
        assert_eq!(attr(s, "skipped"), sk);
        assert_eq!(attr(s, "errors"), 0);
        tests += cases.len();
        failures += f;
        skipped += sk;
        suites.push((s.attribute("name").unwrap().to_string(), cases));
    }
    assert_eq!(attr(root, "tests"), tests);
    assert_eq!(attr(root, "failures"), failures);
    assert_eq!(attr(root, "skipped"), skipped);
    suites
}

#[test]
fn check_of_the_seed_over_ten_circles_passes_with_valid_junit() {
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("out.xml");
    let r = gate(&["check", SEED, "--circles", "1..=10", "--junit", path(&xml)]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout
            .contains("CHECK PASSED: 51 checks, 0 failed, 0 skipped"),
        "{}",
        r.stdout
    );
    let suites = junit(&std::fs::read_to_string(&xml).unwrap());
    assert_eq!(suites.len(), 11, "ten instances and the family");
    for (k, (name, cases)) in suites[..10].iter().enumerate() {
        assert!(name.contains(&format!("{} circle", k + 1)), "{name}");
        let names: Vec<&str> = cases.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(
            names,
            ["certificate", "uniform", "bound", "amplification", "growth"]
        );
        assert!(cases.iter().all(|c| c.1.is_empty()), "{name}: {cases:?}");
    }
    assert_eq!(
        suites[10].1,
        [("non-amplification".to_string(), String::new())]
    );
}

#[test]
fn check_json_agrees_with_certify_and_sweep() {
    let r = gate(&["check", SEED, "--circles", "1..=10", "--json"]);
    assert_eq!(r.code, 0);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    // The uniform certificate is `certify --json` of the spec, and the explicit check of the
    // spec's own instance (10 circles) is the one `certify` runs.
    // `certify` adds what the gate does not compute: the headroom and the hints.
    let mut cert: serde_json::Value =
        serde_json::from_str(&gate(&["certify", SEED, "--json"]).stdout).unwrap();
    for key in ["delayed_scale", "delayed_scale_tight", "hints"] {
        assert!(cert.as_object_mut().unwrap().remove(key).is_some(), "{key}");
    }
    assert_eq!(v["certificate"], cert);
    let inst = v["instances"].as_array().unwrap();
    assert_eq!(inst.len(), 10);
    assert_eq!(inst[9]["evidence"]["explicit"], cert["explicit"]);
    // Circle 1 alone lacks the in-degree-3 agents that make C3 worst: its maxima are within
    // the uniform certificate; every larger instance has them, and equals it.
    let msg = |k: usize, check: usize| {
        inst[k]["checks"][check]["message"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert!(
        msg(0, 1).contains("within the uniform certificate"),
        "{}",
        msg(0, 1)
    );
    for k in 1..10 {
        assert!(
            msg(k, 1).contains("equal the uniform certificate"),
            "{}",
            msg(k, 1)
        );
    }
    // The family check is the sweep's conclusion over the same simulations.
    let sweep: serde_json::Value =
        serde_json::from_str(&gate(&["sweep", SEED, "--circles", "1..=10", "--json"]).stdout)
            .unwrap();
    assert_eq!(v["family"]["per_circle_max"], sweep["per_circle_max"]);
    for (i, run) in inst.iter().zip(sweep["runs"].as_array().unwrap()) {
        assert_eq!(&i["run"], run);
    }
}

fn scaled(s: f64) -> String {
    format!(
        "protocol.delayed_gains=[{}, {}, {}]",
        s * C[0],
        s * C[1],
        s * C[2]
    )
}

#[test]
fn delayed_gains_past_the_limit_fail_the_check_naming_c3() {
    let s = seed_scale_limit();
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("past.xml");
    // check at the seed's delayed gains scaled by `factor` (transform maximising the margin).
    let scaled_check = |factor: f64, circles: &str, extra: &[&str]| {
        let gains = scaled(s * factor);
        let mut args = vec!["check", SEED, "--circles", circles, "--set", &gains];
        args.extend(["--set", "certificate.objective=\"margin\""]);
        args.extend_from_slice(extra);
        gate(&args)
    };
    let below = scaled_check(0.99, "1..=4", &[]);
    assert_eq!(below.code, 0, "1% inside the limit: {}", below.stdout);
    let past = scaled_check(1.01, "1..=4", &["--junit", path(&xml)]);
    assert_eq!(past.code, 1, "1% past the limit: {}", past.stdout);
    // The instances with the in-degree-3 agents fail C3, and say where and by how much.
    for k in 2..=4 {
        let line = past
            .stdout
            .lines()
            .find(|l| l.starts_with(&format!("FAIL {k} circles")))
            .unwrap_or_else(|| panic!("no failure line for {k} circles:\n{}", past.stdout));
        assert!(line.contains("certificate: C3 fails at agent"), "{line}");
        assert!(line.contains("is not below sigma_bar >="), "{line}");
    }
    assert!(past.stdout.contains("CHECK FAILED"));
    let suites = junit(&std::fs::read_to_string(&xml).unwrap());
    let c3 = suites
        .iter()
        .flat_map(|s| &s.1)
        .filter(|c| c.0 == "certificate" && c.1 == "C3")
        .count();
    assert_eq!(c3, 3, "{suites:?}");
    // Without a certificate the bound (5) does not apply: a failure in every instance.
    assert!(suites
        .iter()
        .all(|s| s.1.iter().all(|c| c.0 != "bound" || c.1 == "not certified")));
    // Even where no instance fails C2 or C3 (one circle has no in-degree-3 agent), a spec
    // that does not certify for every N does not pass.
    let one = scaled_check(1.01, "1", &[]);
    assert_eq!(one.code, 1, "{}", one.stdout);
    assert!(
        one.stdout.contains("certificate: NOT CERTIFIED: C3 fails"),
        "{}",
        one.stdout
    );
    assert!(
        one.stdout
            .contains("FAIL 1 circle (4 agents): bound: the bound (5) does not apply"),
        "{}",
        one.stdout
    );
}

/// Run `cmd` in `n` shards, merge the parts (given in reverse order), and return the merged
/// file, the merged JUnit (for check) and merge's exit code.
fn sharded(
    cmd: &str,
    spec: &str,
    extra: &[&str],
    n: usize,
    dir: &Path,
) -> (String, Option<String>, i32) {
    let mut parts = Vec::new();
    for i in (1..=n).rev() {
        let shard = format!("{i}/{n}");
        let mut args = vec![cmd, spec, "--shard", &shard, "--json"];
        args.extend_from_slice(extra);
        let r = gate(&args);
        assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
        let p = dir.join(format!("{cmd}-{n}-{i}.json"));
        std::fs::write(&p, r.stdout).unwrap();
        parts.push(p);
    }
    let out = dir.join(format!("{cmd}-{n}-merged.json"));
    let xml = dir.join(format!("{cmd}-{n}-merged.xml"));
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(parts.iter().map(|p| path(p)));
    args.extend(["--out", path(&out)]);
    if cmd == "check" {
        args.extend(["--junit", path(&xml)]);
    }
    let r = gate(&args);
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    (
        std::fs::read_to_string(&out).unwrap(),
        (cmd == "check").then(|| std::fs::read_to_string(&xml).unwrap()),
        r.code,
    )
}

#[test]
fn merged_shards_equal_the_unsharded_result_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let past = scaled(3.0);
    const PATH: &str = "examples/path-one-layer.toml";
    const GRID: &str = "examples/grid.toml";
    let grid_disturbed =
        "disturbance=[{agent = 0, residual = [\"0.05*sin(t)*exp(-0.3*t)\", \"0.0\"]}]";
    let short = "simulation.horizon=20";
    let cases: [(&str, &str, Vec<&str>); 7] = [
        ("sweep", SEED, vec!["--circles", "1..=6"]),
        ("check", SEED, vec!["--circles", "1..=6"]),
        // A failing check: the failures merge too.
        ("check", SEED, vec!["--circles", "2..=5", "--set", &past]),
        // The other families: paths over their number of agents, square grids over their
        // side.
        ("sweep", PATH, vec!["--agents", "2..=7", "--set", short]),
        ("check", PATH, vec!["--agents", "2..=7", "--set", short]),
        (
            "sweep",
            GRID,
            vec!["--side", "2..=5", "--set", short, "--set", grid_disturbed],
        ),
        (
            "check",
            GRID,
            vec!["--side", "2..=5", "--set", short, "--set", grid_disturbed],
        ),
    ];
    for (cmd, spec, extra) in &cases {
        let xml = dir.path().join("whole.xml");
        let mut args = vec![*cmd, *spec, "--json"];
        args.extend_from_slice(extra);
        if *cmd == "check" {
            args.extend(["--junit", path(&xml)]);
        }
        let whole = gate(&args);
        assert!(whole.code == 0 || whole.code == 1, "{}", whole.stderr);
        // 1 shard, uneven shards, and more shards than instances (some parts are empty).
        for n in [1, 4, 9] {
            let (merged, merged_xml, code) = sharded(cmd, spec, extra, n, dir.path());
            assert!(
                merged == whole.stdout,
                "{cmd} {extra:?} in {n} shards differs"
            );
            assert_eq!(code, whole.code, "{cmd} {extra:?} in {n} shards: exit code");
            if let Some(m) = merged_xml {
                assert!(
                    m == std::fs::read_to_string(&xml).unwrap(),
                    "JUnit in {n} shards"
                );
            }
        }
    }
}

/// A `merge` that must be refused: exit 2, the message, and no output file.
fn refused(parts: &[&Path], extra: &[&str], expect: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("merged.json");
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(parts.iter().map(|p| path(p)));
    args.extend(["--out", path(&out)]);
    args.extend_from_slice(extra);
    let r = gate(&args);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains(expect),
        "expected `{expect}` in: {}",
        r.stderr
    );
    assert!(r.stdout.is_empty());
    assert!(!out.exists(), "a refused merge wrote its output");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "left files behind"
    );
}

#[test]
fn merge_refuses_parts_that_are_not_one_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let part = |cmd: &str, shard: &str, extra: &[&str]| {
        let mut args = vec![cmd, SEED, "--circles", "1..=3", "--shard", shard, "--json"];
        args.extend_from_slice(extra);
        let p = dir.path().join(format!(
            "{cmd}-{}-{}.json",
            shard.replace('/', "of"),
            extra.len()
        ));
        std::fs::write(&p, gate(&args).stdout).unwrap();
        p
    };
    let s1 = part("sweep", "1/2", &[]);
    let s2 = part("sweep", "2/2", &[]);
    let c2 = part("check", "2/2", &[]);
    let other = part("sweep", "2/2", &["--set", "protocol.delay=0.5"]);
    let third = part("sweep", "1/3", &[]);
    refused(&[&s1], &[], "missing shard(s) 2/2");
    refused(&[&s1, &s1], &[], "are both shard 1/2");
    refused(&[&s1, &c2], &[], "is a `check` part, not `sweep`");
    refused(
        &[&s1, &other],
        &[],
        "comes from a different spec or --set overrides",
    );
    refused(&[&s1, &third], &[], "is one of 3 shards, not 2");
    refused(
        &[&s1, &s2],
        &["--junit", "x.xml"],
        "--junit needs `check` parts",
    );
    // A whole (unsharded) result, a file that is not JSON, and one that does not exist.
    let whole = dir.path().join("whole.json");
    std::fs::write(
        &whole,
        gate(&["sweep", SEED, "--circles", "1..=2", "--json"]).stdout,
    )
    .unwrap();
    refused(&[&whole], &[], "not a partial result (no `partial` header)");
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, "{\n  \"partial\": [1, 2,\n").unwrap();
    refused(
        &[&broken],
        &[],
        "broken.json:3:1: not a JSON partial result",
    );
    refused(&[&dir.path().join("absent.json")], &[], "cannot read part");
    // A part edited to hold a run twice.
    let text = std::fs::read_to_string(&s1).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let run = v["runs"][0].clone();
    v["runs"].as_array_mut().unwrap().push(run.clone());
    let twice = dir.path().join("twice.json");
    std::fs::write(&twice, v.to_string()).unwrap();
    refused(
        &[&twice, &s2],
        &[],
        "twice.json: circles 1 appears twice in it",
    );
    // A header claiming more shards than exist.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["partial"]["of"] = serde_json::json!(u64::MAX);
    let huge = dir.path().join("huge.json");
    std::fs::write(&huge, v.to_string()).unwrap();
    refused(&[&huge], &[], "shards, more than 100000");
    // Circles of one run split over two parts that both claim them.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&s2).unwrap()).unwrap();
    v["runs"] = serde_json::json!([run]);
    let stolen = dir.path().join("stolen.json");
    std::fs::write(&stolen, v.to_string()).unwrap();
    refused(&[&s1, &stolen], &[], "appears in both");
}

#[test]
fn check_input_errors_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // --circles on a topology that is not a family of circles.
    let r = gate(&["check", "examples/ring.toml", "--circles", "1..=3"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .contains("--circles needs topology.kind = \"circles\""),
        "{}",
        r.stderr
    );
    // --junit into a directory that does not exist: refused before any work.
    let xml = dir.path().join("missing").join("out.xml");
    let r = gate(&["check", SEED, "--circles", "1", "--junit", path(&xml)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("does not exist"), "{}", r.stderr);
    assert!(r.stdout.is_empty());
    // A bad shard.
    let r = gate(&["check", SEED, "--shard", "5/4"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("expected I/N with 1 <= I <= N"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn check_of_a_ring_without_a_range_checks_its_own_size_along_the_graph() {
    // Without --agents a ring is checked at its own size: the certificate, uniformity, the
    // bound (5) and amplification along the graph, and the family's non-amplification over
    // that one size.
    let r = gate(&["check", "examples/ring.toml", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["sizing"], "agents");
    assert_eq!(v["agents"], serde_json::json!([50]));
    assert_eq!(v["instances"].as_array().unwrap().len(), 1);
    let amp = &v["instances"][0]["checks"][3];
    assert_eq!(amp["check"], "amplification");
    assert_eq!(amp["status"], "passed");
    let message = amp["message"].as_str().unwrap();
    // Far round the ring the deviations are below the integrator's resolution, which the
    // message must say rather than claim a decay.
    assert!(
        message.contains("along the graph no distance exceeds a nearer one")
            && message.contains("below the integrator's resolution"),
        "{message}"
    );
    // The ring of 50 disturbed at agent 0: distances 0..=25 (both ways round).
    let per = v["family"]["per_distance_max"].as_array().unwrap();
    assert_eq!(per.len(), 26);
    assert_eq!(v["family"]["checks"][0]["check"], "non-amplification");
    assert_eq!(
        (
            v["tests"].as_u64(),
            v["failures"].as_u64(),
            v["skipped"].as_u64()
        ),
        (Some(6), Some(0), Some(0))
    );
    // The growth check: the ring's deviation decays over the horizon.
    let growth = &v["instances"][0]["checks"][4];
    assert_eq!(growth["check"], "growth");
    assert_eq!(growth["status"], "passed");
    assert!(
        growth["message"]
            .as_str()
            .unwrap()
            .starts_with("no growth: the deviation decays"),
        "{growth}"
    );
}

/// The failure types `check --junit` promises (README: `failure type` is `C1`, `C2`, `C3`,
/// `bound (5)`, `not certified`, `amplification`), each from a real failing run of the seed
/// over 1..=2 circles and 20 s: psi(0) = 0.1 breaks C1 (and, pushing every agent the same
/// way, makes the agents farther along the graph, and the outer circle, deviate more:
/// amplification, which both rules word as "X reaches/reach ..., more than ..."); zero leader gains leave every
/// A_bar_ii nilpotent, so mu_2 >= 0 and C2 fails; a quadratic disturbance is beyond what two
/// layers reject, so the bound (5) cannot be checked although C1-C3 hold. Every failed
/// testcase's `type=` attribute and message are checked, and the exit code.
/// A failed testcase expected in a JUnit file: (testcase name, failure type, message part).
type Expected<'a> = (&'a str, &'a str, &'a str);

#[test]
fn junit_failure_types_come_from_real_failing_runs() {
    let dir = tempfile::tempdir().unwrap();
    let quadratic =
        "disturbance=[{agent = 0, polynomial = [[0.07, 0.06], [0.02, -0.04], [0.001, 0.002]]}]";
    let cases: [(&str, &[Expected]); 3] = [
        (
            "protocol.coupling=\"x + 0.1\"",
            &[
                ("certificate", "C1", "C1 fails: psi(0) != 0"),
                ("bound", "not certified", "the bound (5) does not apply"),
                ("amplification", "amplification", ", more than "),
            ],
        ),
        (
            "protocol.leader_gains=[0.0, 0.0, 0.0]",
            &[
                ("certificate", "C2", "C2 fails at agent 0"),
                ("bound", "not certified", "the bound (5) does not apply"),
            ],
        ),
        (
            quadratic,
            &[(
                "bound",
                "bound (5)",
                "the bound (5) could not be checked: the disturbance on agent 0 is polynomial of degree 2, but 2 layers reject degrees < 2 only",
            )],
        ),
    ];
    let mut seen = Vec::new();
    for (k, (set, want)) in cases.iter().enumerate() {
        let xml = dir.path().join(format!("{k}.xml"));
        let r = gate(&[
            "check",
            SEED,
            "--circles",
            "1..=2",
            "--set",
            set,
            "--set",
            "simulation.horizon=20",
            "--junit",
            path(&xml),
        ]);
        assert_eq!(r.code, 1, "{set}: {}", r.stdout);
        assert!(r.stdout.contains("CHECK FAILED"), "{set}: {}", r.stdout);
        let text = std::fs::read_to_string(&xml).unwrap();
        // Structure and counts by `junit`; the messages by a second look at the XML.
        let suites = junit(&text);
        let doc = roxmltree::Document::parse(&text).unwrap();
        for &(check, kind, message) in *want {
            let failures: Vec<roxmltree::Node> = doc
                .descendants()
                .filter(|n| n.has_tag_name("testcase") && n.attribute("name") == Some(check))
                .filter_map(|c| c.children().find(|n| n.has_tag_name("failure")))
                .filter(|f| f.attribute("type") == Some(kind))
                .collect();
            assert!(
                !failures.is_empty(),
                "{set}: no `{check}` failure of type `{kind}`: {suites:?}"
            );
            for f in &failures {
                let m = f.attribute("message").unwrap_or("");
                assert!(m.contains(message), "{set}: `{kind}` says `{m}`");
            }
            seen.push(kind);
        }
    }
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(
        seen,
        ["C1", "C2", "amplification", "bound (5)", "not certified"],
        "every promised type produced"
    );
}

/// Amplification is found by `sweep` and by `check` on a run that amplifies: with
/// psi(0) = 0.1 the outer circle of two peaks higher than the inner one. The per-circle maxima
/// are first confirmed by the library's simulation at rtol 1e-12 (10^4 tighter; uncertified,
/// so no allowance: the two agree to 1e-5, far inside the 30% gap), then the README's rule
/// M_far - a_far > (M_near + a_near)(1 + 1e-3) + 1e-9 is evaluated here on those values.
#[test]
fn amplification_is_detected_by_sweep_and_check() {
    let c1 = "protocol.coupling=\"x + 0.1\"";
    let sets = [c1, "topology.circles=2", "simulation.horizon=20"];
    let (spec, net, cert) = crate::util::certified(SEED, &sets);
    let mut opts = scalecert::sim::SimOptions::from_spec(&spec);
    opts.rtol = 1e-12;
    opts.atol = 1e-15;
    let reference = scalecert::sim::simulate(&spec, &net, &cert, &opts, None).unwrap();
    let m = reference.max_deviation_per_circle.unwrap();
    assert!(
        m[1] > m[0] * (1.0 + 1e-3) + 1e-9,
        "the reference does not amplify: {m:?}"
    );
    let common = [
        SEED,
        "--circles",
        "1..=2",
        "--set",
        c1,
        "--set",
        "simulation.horizon=20",
        "--json",
    ];
    let sweep = gate(&[&["sweep"][..], &common].concat());
    assert_eq!(sweep.code, 1, "amplification found: exit 1");
    let v: serde_json::Value = serde_json::from_str(&sweep.stdout).unwrap();
    let numbers = |key: &str| -> Vec<f64> {
        let a = v[key].as_array().unwrap_or_else(|| panic!("{key}: {v}"));
        a.iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let (got, a) = (numbers("per_circle_max"), numbers("per_circle_resolution"));
    for c in 0..2 {
        assert!(
            (got[c] - m[c]).abs() <= 1e-5 * m[c],
            "circle {}: {got:?} vs {m:?}",
            c + 1
        );
    }
    assert!(got[1] - a[1] > (got[0] + a[0]) * (1.0 + 1e-3) + 1e-9);
    assert_eq!(v["amplified"], true);
    assert_eq!(v["amplification_verdict"], "amplified");
    assert_eq!(v["amplification"]["nearer_circle"], 1);
    assert_eq!(v["amplification"]["farther_circle"], 2);
    let check = gate(&[&["check"][..], &common].concat());
    assert_eq!(check.code, 1);
    let v: serde_json::Value = serde_json::from_str(&check.stdout).unwrap();
    let two = &v["instances"][1]["checks"][3];
    assert_eq!(two["check"], "amplification");
    assert_eq!(two["type"], "amplification");
    // "circle 2 reaches M2 (no allowance), more than the nearer circle 1 (M1, no allowance),
    // ...": not certified, so no allowance is claimed; the two maxima printed are the
    // reference's to the 1e-5 argued above.
    let message = two["message"].as_str().unwrap();
    let rest = message
        .strip_prefix("circle 2 reaches ")
        .unwrap_or_else(|| panic!("{message}"));
    let (m2, rest) = rest.split_once(" (no allowance").unwrap();
    let (_, rest) = rest
        .split_once("), more than the nearer circle 1 (")
        .unwrap_or_else(|| panic!("{message}"));
    let (m1, _) = rest.split_once(", no allowance").unwrap();
    for (printed, want) in [(m2, m[1]), (m1, m[0])] {
        let x: f64 = printed.parse().unwrap();
        assert!(
            (x - want).abs() <= 1e-5 * want,
            "{printed} vs {want}: {message}"
        );
    }
    assert_eq!(
        v["family"]["checks"][0]["status"], "failed",
        "{}",
        v["family"]
    );
}

/// `merge` refuses a part of another range of circles and one written by another version
/// of scalecert (README: "another spec, overrides, range, shard count or version").
#[test]
fn merge_refuses_parts_of_another_range_or_version() {
    let dir = tempfile::tempdir().unwrap();
    let part = |name: &str, circles: &str, shard: &str| {
        let r = gate(&[
            "sweep",
            SEED,
            "--circles",
            circles,
            "--shard",
            shard,
            "--json",
        ]);
        let p = dir.path().join(name);
        std::fs::write(&p, r.stdout).unwrap();
        p
    };
    let first = part("a.json", "1..=3", "1/2");
    let wider = part("b.json", "1..=4", "2/2");
    refused(
        &[&first, &wider],
        &[],
        &format!(
            "{} covers a different range of sizes (compared with {})",
            path(&wider),
            path(&first)
        ),
    );
    // The same shard 2/2 of 1..=3, as if an older scalecert had written it.
    let second = part("c.json", "1..=3", "2/2");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&second).unwrap()).unwrap();
    assert_eq!(v["partial"]["scalecert"], env!("CARGO_PKG_VERSION"));
    v["partial"]["scalecert"] = serde_json::json!("0.0.1");
    let old = dir.path().join("old.json");
    std::fs::write(&old, v.to_string()).unwrap();
    refused(
        &[&first, &old],
        &[],
        &format!(
            "{} was written by scalecert 0.0.1, not {} (compared with {})",
            path(&old),
            env!("CARGO_PKG_VERSION"),
            path(&first)
        ),
    );
    // Unedited, the two parts merge: the refusals were for the range and the version.
    let out = dir.path().join("merged.json");
    let r = gate(&["merge", path(&first), path(&second), "--out", path(&out)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}
