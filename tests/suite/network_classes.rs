//! Local neighbourhood classes: per instance, and the family sets that make a certificate
//! uniform in N.

use crate::util::{check_cases, proptest_config};
use proptest::prelude::*;
use scalecert::network::{family_classes, AgentClass, Network};
use scalecert::spec::{LeaderLinks, Topology, TopologyKind};
use std::collections::BTreeSet;

fn topo(kind: TopologyKind, leader: LeaderLinks) -> Topology {
    Topology {
        kind,
        spacing: 1.0,
        leader,
        weights: None,
        delays: None,
    }
}

fn class(hears_leader: bool, in_degree: usize) -> AgentClass {
    AgentClass {
        hears_leader,
        in_degree,
    }
}

/// Path of 5, agents 1 and 4 hear the leader: degrees 1 2 2 2 1, so classes
/// (false,1) {0}, (true,2) {1}, (false,2) {2,3}, (true,1) {4}.
#[test]
fn classes_of_a_path_by_hand() {
    let t = topo(
        TopologyKind::Path { agents: 5 },
        LeaderLinks::Agents(vec![1, 4]),
    );
    let c = Network::build(&t).expect("path").classes();
    let got: Vec<_> = c
        .iter()
        .map(|(k, v)| (*k, v.count, v.first_agent))
        .collect();
    assert_eq!(
        got,
        [
            (class(false, 1), 1, 0),
            (class(false, 2), 2, 2),
            (class(true, 1), 1, 4),
            (class(true, 2), 1, 1),
        ]
    );
    // Family: (false, d) for d in {1, 2}, plus (true, |N_i|) of listed agents 1 and 4.
    let fam = family_classes(&t).expect("path is a family");
    let want: BTreeSet<_> = got.iter().map(|x| x.0).collect();
    assert_eq!(fam, want);
}

#[test]
fn family_sets_by_hand() {
    let all = |kind| family_classes(&topo(kind, LeaderLinks::All)).expect("family");
    let set = |v: &[(bool, usize)]| v.iter().map(|&(l, d)| class(l, d)).collect::<BTreeSet<_>>();
    // One circle only has degree 2, but larger instances have 3.
    assert_eq!(
        all(TopologyKind::Circles { circles: 1 }),
        set(&[(true, 2), (true, 3)])
    );
    assert_eq!(all(TopologyKind::Ring { agents: 9 }), set(&[(true, 2)]));
    assert_eq!(
        all(TopologyKind::Path { agents: 1 }),
        set(&[(true, 0), (true, 1), (true, 2)])
    );
    assert_eq!(
        all(TopologyKind::Grid { rows: 2, cols: 2 }),
        set(&[(true, 2), (true, 3), (true, 4)])
    );
    // A 1 x 5 grid is a path: degrees 1 and 2 join the family's 2, 3, 4.
    assert_eq!(
        all(TopologyKind::Grid { rows: 1, cols: 5 }),
        set(&[(true, 1), (true, 2), (true, 3), (true, 4)])
    );
    let none = family_classes(&topo(TopologyKind::Ring { agents: 9 }, LeaderLinks::None));
    assert_eq!(none, Some(set(&[(false, 2)])));
    // Circles with only agent 5 (circle 2, degree 3) hearing the leader: a listed agent may
    // have any of the family's degrees in some instance, so both flags cover every degree.
    let listed = topo(
        TopologyKind::Circles { circles: 3 },
        LeaderLinks::Agents(vec![5]),
    );
    assert_eq!(
        family_classes(&listed),
        Some(set(&[(false, 2), (false, 3), (true, 2), (true, 3)]))
    );
    let edges = topo(
        TopologyKind::Edges {
            agents: 2,
            edges: vec![(0, 1)],
        },
        LeaderLinks::All,
    );
    assert_eq!(family_classes(&edges), None);
}

/// The seed formation: 10 circles, all hear the leader, 4 robots of degree 2, 216 of 3.
#[test]
fn seed_formation_classes() {
    let t = topo(TopologyKind::Circles { circles: 10 }, LeaderLinks::All);
    let c = Network::build(&t).expect("circles").classes();
    assert_eq!(c.len(), 2);
    assert_eq!(
        (c[&class(true, 2)].count, c[&class(true, 2)].first_agent),
        (4, 0)
    );
    assert_eq!(
        (c[&class(true, 3)].count, c[&class(true, 3)].first_agent),
        (216, 4)
    );
}

fn family_kind() -> impl Strategy<Value = TopologyKind> {
    prop_oneof![
        (1usize..25).prop_map(|circles| TopologyKind::Circles { circles }),
        (3usize..200).prop_map(|agents| TopologyKind::Ring { agents }),
        (1usize..200).prop_map(|agents| TopologyKind::Path { agents }),
        (1usize..20, 1usize..20).prop_map(|(rows, cols)| TopologyKind::Grid { rows, cols }),
    ]
}

fn agents_of(kind: &TopologyKind) -> usize {
    match kind {
        TopologyKind::Circles { circles } => 2 * circles * (circles + 1),
        TopologyKind::Ring { agents } | TopologyKind::Path { agents } => *agents,
        TopologyKind::Grid { rows, cols } => rows * cols,
        TopologyKind::Edges { agents, .. } => *agents,
    }
}

fn leader(agents: usize) -> impl Strategy<Value = LeaderLinks> {
    prop_oneof![
        Just(LeaderLinks::All),
        Just(LeaderLinks::None),
        prop::collection::btree_set(0..agents, 0..8)
            .prop_map(|s| LeaderLinks::Agents(s.into_iter().collect())),
    ]
}

proptest! {
    #![proptest_config(proptest_config(256))]

    /// A larger instance of the same family (same leader rule All/None) has no class outside
    /// the smaller instance's family set: the set really is size-independent.
    #[test]
    fn family_set_covers_larger_instances(k in family_kind(), grow in 1usize..6, all in any::<bool>()) {
        let leader = if all { LeaderLinks::All } else { LeaderLinks::None };
        let bigger = match &k {
            TopologyKind::Circles { circles } => TopologyKind::Circles { circles: circles + grow },
            TopologyKind::Ring { agents } => TopologyKind::Ring { agents: agents + grow },
            TopologyKind::Path { agents } => TopologyKind::Path { agents: agents + grow },
            TopologyKind::Grid { rows, cols } => {
                TopologyKind::Grid { rows: rows + grow, cols: cols + grow }
            }
            e => e.clone(),
        };
        let fam = family_classes(&topo(k, leader.clone())).expect("family");
        let big = Network::build(&topo(bigger, leader)).expect("bigger instance");
        for c in big.classes().keys() {
            prop_assert!(fam.contains(c), "{:?} not in {:?}", c, fam);
        }
    }
}

/// The instance's classes (counted on the built graph) lie in the family set (computed in
/// closed form), and the counts add up to N; with no leader links (a third of the cases,
/// counted) no class of the family hears the leader.
#[test]
fn instance_classes_within_family() {
    let strategy = family_kind()
        .prop_flat_map(|k| {
            let n = agents_of(&k);
            (Just(k), leader(n))
        })
        .prop_map(|(kind, leader)| topo(kind, leader));
    check_cases(
        "instance_classes_within_family",
        256,
        &[("classes", 256), ("no leader class", 40)],
        strategy,
        |tally, t| {
            let n = Network::build(&t).expect("family instance");
            let classes = n.classes();
            let fam = family_classes(&t).expect("family");
            for (c, info) in &classes {
                prop_assert!(fam.contains(c), "{:?} not in {:?}", c, fam);
                prop_assert_eq!(n.class_of(info.first_agent), *c);
                prop_assert!((0..info.first_agent).all(|i| n.class_of(i) != *c));
            }
            prop_assert_eq!(classes.values().map(|v| v.count).sum::<usize>(), n.agents());
            tally.checked("classes");
            if let LeaderLinks::None = t.leader {
                prop_assert!(fam.iter().all(|c| !c.hears_leader));
                tally.checked("no leader class");
            } else {
                tally.outside("no leader class");
            }
            Ok(())
        },
    );
}
