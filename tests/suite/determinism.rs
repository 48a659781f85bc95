//! Same inputs, same bytes: every output of every command (JSON, CSV, JUnit, TOML, and the
//! report's HTML, PDF, SVG, PNG, LaTeX and JSON) is identical across runs and across thread
//! counts (RAYON_NUM_THREADS=1 and 2), the parallel sweeps, searches and figures included.

use crate::util::scalecert;
use std::collections::BTreeMap;
use std::path::Path;

/// Every command, with relative paths, run in `dir` (which holds `seed.toml`); a command
/// with a file name has its stdout saved there (the shard parts `merge` joins).
const COMMANDS: [(&[&str], Option<&str>); 11] = [
    (&["certify", "seed.toml", "--json"], None),
    (
        &[
            "simulate",
            "seed.toml",
            "--json",
            "--horizon",
            "20",
            "--out",
            "sim",
        ],
        None,
    ),
    (
        &["sweep", "seed.toml", "--circles", "1..=4", "--json"],
        None,
    ),
    (
        &[
            "sweep",
            "seed.toml",
            "--circles",
            "1..=4",
            "--shard",
            "2/3",
            "--json",
        ],
        None,
    ),
    (
        &[
            "check",
            "seed.toml",
            "--circles",
            "1..=4",
            "--json",
            "--junit",
            "check.xml",
        ],
        None,
    ),
    (
        &[
            "check",
            "seed.toml",
            "--circles",
            "1..=4",
            "--shard",
            "1/2",
            "--json",
        ],
        Some("part1.json"),
    ),
    (
        &[
            "check",
            "seed.toml",
            "--circles",
            "1..=4",
            "--shard",
            "2/2",
            "--json",
        ],
        Some("part2.json"),
    ),
    (
        &[
            "merge",
            "part2.json",
            "part1.json",
            "--out",
            "merged.json",
            "--junit",
            "merged.xml",
        ],
        None,
    ),
    (
        &["design", "seed.toml", "--json", "--write", "designed.toml"],
        None,
    ),
    (&["report", "seed.toml", "--out", "report"], None),
    (&["certify", "designed.toml", "--json"], None),
];

/// Every file under `dir` (relative path -> bytes) and every command's stdout.
fn outputs(threads: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy("examples/seed.toml", dir.path().join("seed.toml")).unwrap();
    let mut all = BTreeMap::new();
    for (i, (args, save)) in COMMANDS.iter().enumerate() {
        let out = scalecert()
            .current_dir(dir.path())
            .env("RAYON_NUM_THREADS", threads)
            .args(*args)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if let Some(name) = save {
            std::fs::write(dir.path().join(name), &out.stdout).unwrap();
        }
        all.insert(format!("stdout of command {i}: {args:?}"), out.stdout);
    }
    collect(dir.path(), dir.path(), &mut all);
    all
}

fn collect(root: &Path, dir: &Path, all: &mut BTreeMap<String, Vec<u8>>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            collect(root, &p, all);
        } else {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().to_string();
            all.insert(rel, std::fs::read(&p).unwrap());
        }
    }
}

#[test]
fn every_output_is_byte_identical_across_runs_and_thread_counts() {
    let one = outputs("1");
    let two = outputs("2");
    let again = outputs("2");
    // Every kind of output the issue names is among the compared files.
    for ext in [
        ".json", ".csv", ".svg", ".png", ".pdf", ".html", ".xml", ".tex", ".toml",
    ] {
        assert!(
            one.keys().any(|k| k.ends_with(ext)),
            "no {ext} output compared"
        );
    }
    assert!(one.len() > 50, "{} outputs", one.len());
    for (name, other) in [("RAYON_NUM_THREADS=2", &two), ("a second run", &again)] {
        assert_eq!(
            one.keys().collect::<Vec<_>>(),
            other.keys().collect::<Vec<_>>(),
            "{name}: different files"
        );
        let differ: Vec<&String> = one
            .iter()
            .filter(|(k, v)| other.get(*k) != Some(*v))
            .map(|(k, _)| k)
            .collect();
        assert!(
            differ.is_empty(),
            "{name}: these outputs differ from RAYON_NUM_THREADS=1: {differ:?}"
        );
    }
}
