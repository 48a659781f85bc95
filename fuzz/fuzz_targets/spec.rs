//! The spec parser: any text, with any `--set` override, parses to a spec or to diagnostics
//! that render with line and column; never a panic. A spec that parses builds its network
//! or reports why not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scalecert::network::Network;
use scalecert::spec::{self, Override, TopologyKind};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // An optional first line `#set KEY=VALUE` is an override, the rest is the spec.
    let (overrides, source) = match text.strip_prefix("#set ").and_then(|r| r.split_once('\n')) {
        Some((set, rest)) => match set.parse::<Override>() {
            Ok(o) => (vec![o], rest),
            Err(e) => {
                assert!(!e.to_string().is_empty());
                return;
            }
        },
        None => (Vec::new(), text),
    };
    match spec::parse(source, "fuzz.toml", &overrides) {
        Ok(s) => {
            // The spec's limits allow 5 * 10^7 agents; build only small networks, so each
            // execution stays fast.
            let agents = match &s.topology.kind {
                TopologyKind::Circles { circles } => 2 * circles * (circles + 1),
                TopologyKind::Ring { agents } | TopologyKind::Path { agents } => *agents,
                TopologyKind::Grid { rows, cols } => rows * cols,
                TopologyKind::Edges { agents, .. } => *agents,
            };
            if agents <= 10_000 {
                if let Ok(n) = Network::build(&s.topology) {
                    assert_eq!(n.agents(), agents);
                }
            }
        }
        Err(d) => {
            let msg = d.render("fuzz.toml", source);
            assert!(
                msg.contains("fuzz.toml") || msg.contains("--set"),
                "diagnostic without its place: {msg}"
            );
        }
    }
});
