//! Explicit edge lists: the same certificate as the family when the graph is a family
//! instance, heterogeneous in-degrees, and the failing agent of C2.

use scalecert::certify::{certify, Certificate, CertifyOptions, Verdict};
use scalecert::network::Network;
use scalecert::spec::{self, TopologyKind};

const PROTOCOL: &str = r#"
[protocol]
layers = 2
delay = 0.33
leader_gains = [1.4342, 1.536, 0.4937]
delayed_gains = [0.321, 0.436, 0.213]
coupling = "tanh(0.1*x)"
"#;

fn certify_src(src: &str) -> Certificate {
    let spec = spec::parse(src, "test.toml", &[])
        .unwrap_or_else(|d| panic!("{}", d.render("test.toml", src)));
    let net = Network::build(&spec.topology).expect("network");
    certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify")
}

fn edges_toml(net: &Network) -> String {
    let g = net.graph();
    let list: Vec<String> = (0..net.agents())
        .flat_map(|i| g.neighbours(i).iter().map(move |&j| format!("[{i}, {j}]")))
        .collect();
    format!("agents = {}\nedges = [{}]", net.agents(), list.join(", "))
}

#[test]
fn circles_as_an_edge_list_give_the_family_numbers() {
    let family_src = format!(
        "[topology]\nkind = \"circles\"\ncircles = 10\n{PROTOCOL}\n[certificate]\ntransform = [-0.6, -1.5]\n"
    );
    let family = certify_src(&family_src);
    let spec = spec::parse(&family_src, "f.toml", &[]).unwrap();
    assert!(matches!(
        spec.topology.kind,
        TopologyKind::Circles { circles: 10 }
    ));
    let net = Network::build(&spec.topology).unwrap();
    let edges_src = format!(
        "[topology]\nkind = \"edges\"\n{}\n{PROTOCOL}\n[certificate]\ntransform = [-0.6, -1.5]\n",
        edges_toml(&net)
    );
    let explicit = certify_src(&edges_src);
    assert!(family.certified() && explicit.certified());
    assert!(family.uniform_in_n && !explicit.uniform_in_n);
    assert_eq!(explicit.agents, 220);
    // Bit-for-bit: the same classes give the same bounds.
    assert_eq!(family.sigma_bar.to_bits(), explicit.sigma_bar.to_bits());
    assert_eq!(family.sigma_under.to_bits(), explicit.sigma_under.to_bits());
    assert_eq!(family.kappa.to_bits(), explicit.kappa.to_bits());
    assert_eq!(
        family.gamma.map(f64::to_bits),
        explicit.gamma.map(f64::to_bits)
    );
    assert_eq!(family.c3.worst_agent, explicit.c3.worst_agent);
    // The explicit per-agent check agrees with the per-class values.
    let e = explicit.explicit.as_ref().expect("explicit check ran");
    assert!(e.consistent && e.certified);
    assert_eq!(e.agents, 220);
}

#[test]
fn heterogeneous_in_degrees_make_the_busiest_agent_worst_for_c3() {
    // In-degrees: agent 0 hears 1..=4 (4), agent 1 hears 0 (1), 2 hears 0 and 1 (2), 3 and 4
    // hear nobody (0). C3_i = 2 d_i gamma_c max|psi'| grows with d_i, so agent 0 is worst.
    let src = format!(
        "[topology]\nkind = \"edges\"\nedges = [[0, 1], [0, 2], [0, 3], [0, 4], [1, 0], [2, 0], [2, 1]]\n{PROTOCOL}\n[certificate]\ntransform = [-0.6, -1.5]\n"
    );
    let c = certify_src(&src);
    assert_eq!(c.agents, 5);
    assert_eq!(c.max_in_degree, 4);
    assert_eq!(c.c3.worst_agent, Some(0));
    let degrees: Vec<usize> = c.classes.iter().map(|k| k.class.in_degree).collect();
    assert_eq!(degrees, vec![0, 1, 2, 4]);
    // C3 is linear in the in-degree: C3(4) = 4 C3(1), C3(2) = 2 C3(1), C3(0) = 0.
    let c3: Vec<f64> = c.classes.iter().map(|k| k.c3).collect();
    assert!(c3[0].abs() < 1e-300);
    assert!((c3[3] / c3[1] - 4.0).abs() < 1e-12 && (c3[2] / c3[1] - 2.0).abs() < 1e-12);
    let e = c.explicit.as_ref().unwrap();
    assert!(e.consistent);
    assert_eq!(e.c3_worst_agent, 0);
}

#[test]
fn an_agent_without_leader_or_instant_coupling_fails_c2_and_is_named() {
    // Agent 2 does not hear the leader and has no delay-free coupling (instant gains are
    // zero): its A_bar_22 is the nilpotent shift J, and mu_2(T J T^-1) > 0 for every T
    // (the symmetric part has trace 0 and is not zero), so C2 fails at agent 2.
    let src = format!(
        "[topology]\nkind = \"edges\"\nedges = [[0, 1], [1, 0], [2, 1], [3, 2]]\nleader = [0, 1, 3]\n{PROTOCOL}"
    );
    let c = certify_src(&src);
    match &c.verdict {
        Verdict::NotCertified { failing } => {
            assert_eq!(failing.condition.name(), "C2");
            assert_eq!(failing.agent, Some(2));
            assert!(failing.amount > 0.0);
            assert!(
                failing.message.contains("C2 fails at agent 2"),
                "{}",
                failing.message
            );
        }
        v => panic!("expected C2 to fail, got {v:?}"),
    }
    assert_eq!(c.c2.worst_agent, Some(2));
    let s = c.search.as_ref().unwrap();
    assert!(
        s.complete && s.gap.is_none(),
        "the search must prove no transform certifies: {s:?}"
    );
}
