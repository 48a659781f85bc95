//! Records the versions of the libraries a report names (from Cargo.lock), so reports say
//! exactly what produced them.

use std::fmt::Write as _;

const NAMED: [&str; 7] = [
    "typst",
    "typst-pdf",
    "tera",
    "plotters",
    "faer",
    "nalgebra",
    "core-math",
];

fn main() {
    println!("cargo:rerun-if-changed=Cargo.lock");
    let lock = std::fs::read_to_string("Cargo.lock").unwrap_or_default();
    let mut found: Vec<(String, String)> = Vec::new();
    let mut name: Option<String> = None;
    for line in lock.lines() {
        if let Some(n) = line.strip_prefix("name = ") {
            name = Some(n.trim_matches('"').to_string());
        } else if let Some(v) = line.strip_prefix("version = ") {
            if let Some(n) = name.take() {
                if NAMED.contains(&n.as_str()) && !found.iter().any(|(m, _)| *m == n) {
                    found.push((n, v.trim_matches('"').to_string()));
                }
            }
        }
    }
    found.sort_by_key(|(n, _)| NAMED.iter().position(|m| m == n));
    let mut out = String::from("/// (crate, version) of the libraries reports name.\npub const DEPENDENCIES: &[(&str, &str)] = &[\n");
    for (n, v) in &found {
        let _ = writeln!(out, "    ({n:?}, {v:?}),");
    }
    out.push_str("];\n");
    let dir = std::env::var("OUT_DIR").unwrap_or_else(|_| ".".into());
    let _ = std::fs::write(std::path::Path::new(&dir).join("versions.rs"), out);
}
