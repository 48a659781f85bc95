//! Ring, path, grid and explicit edges: degrees, symmetry, geometry, leader links, errors.

use scalecert::network::{Family, Network, NetworkError, MAX_AGENTS};
use scalecert::spec::{LeaderLinks, Topology, TopologyKind};

fn topo(kind: TopologyKind) -> Topology {
    Topology {
        kind,
        spacing: 0.5,
        leader: LeaderLinks::All,
        weights: None,
        delays: None,
    }
}

fn build(kind: TopologyKind) -> Network {
    Network::build(&topo(kind)).expect("valid topology")
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// j in N_i iff i in N_j, for every pair listed.
fn assert_symmetric(n: &Network) {
    for i in 0..n.agents() {
        for &j in n.graph().neighbours(i) {
            assert!(n.graph().hears(j as usize, i), "{i} hears {j} but not back");
        }
    }
}

#[test]
fn ring_hears_both_sides() {
    for agents in [3, 4, 7, 100] {
        let n = build(TopologyKind::Ring { agents });
        assert_eq!(n.family(), Some(Family::Ring { agents }));
        assert_eq!(n.graph().edges(), 2 * agents);
        for i in 0..agents {
            let mut want = [
                ((i + 1) % agents) as u32,
                ((i + agents - 1) % agents) as u32,
            ];
            want.sort_unstable();
            assert_eq!(
                n.graph().neighbours(i),
                &want[..],
                "N = {agents}, agent {i}"
            );
        }
        assert_symmetric(&n);
        // Neighbouring points are `spacing` apart; the error of R = s / (2 sin(pi/N)) and of
        // sin/cos is a few ulps of R, R <= 100 * 0.5 / pi here.
        let p = n.positions();
        for i in 0..agents {
            let d = dist(p[i], p[(i + 1) % agents]);
            assert!((d - 0.5).abs() < 1e-12, "N = {agents}, gap {i}: {d}");
        }
    }
}

#[test]
fn path_degrees_and_positions() {
    let n = build(TopologyKind::Path { agents: 6 });
    let deg: Vec<usize> = (0..6).map(|i| n.graph().in_degree(i)).collect();
    assert_eq!(deg, [1, 2, 2, 2, 2, 1]);
    assert_eq!(n.graph().neighbours(0), &[1]);
    assert_eq!(n.graph().neighbours(3), &[2, 4]);
    assert_eq!(n.graph().neighbours(5), &[4]);
    assert_symmetric(&n);
    assert!(dist(n.positions()[3], [1.5, 0.0]) < 1e-15);
    // A single agent hears nobody.
    let one = build(TopologyKind::Path { agents: 1 });
    assert_eq!(one.graph().edges(), 0);
}

/// 3 x 4 grid: agent r*4 + c. Corner 0 hears right 1 and below 4; border agent 1 hears 0, 2,
/// 5; interior agent 5 (r1 c1) hears 1, 4, 6, 9; corner 11 (r2 c3) hears 7 and 10.
#[test]
fn grid_neighbours_by_hand() {
    let n = build(TopologyKind::Grid { rows: 3, cols: 4 });
    assert_eq!(n.agents(), 12);
    assert_eq!(n.graph().neighbours(0), &[1, 4]);
    assert_eq!(n.graph().neighbours(1), &[0, 2, 5]);
    assert_eq!(n.graph().neighbours(5), &[1, 4, 6, 9]);
    assert_eq!(n.graph().neighbours(11), &[7, 10]);
    assert_symmetric(&n);
    // Degrees: 4 corners of 2, border 2*(4-2) + 2*(3-2) = 6 of 3, interior 2 of 4.
    let h = n.graph().degree_stats().histogram;
    assert_eq!(h.into_iter().collect::<Vec<_>>(), [(2, 4), (3, 6), (4, 2)]);
    assert!(dist(n.positions()[7], [1.5, 0.5]) < 1e-15); // r1 c3
                                                         // E = 2 * (horizontal + vertical links) = 2 * (3*3 + 2*4) = 34.
    assert_eq!(n.graph().edges(), 34);
}

#[test]
fn large_grid_and_ring_build() {
    let g = build(TopologyKind::Grid {
        rows: 300,
        cols: 200,
    });
    let s = g.graph().degree_stats();
    assert_eq!((s.min, s.max), (2, 4));
    // E = 2 * (300*199 + 299*200); mean = E / N.
    let e = 2 * (300 * 199 + 299 * 200);
    assert_eq!(g.graph().edges(), e);
    assert!((s.mean - e as f64 / 60_000.0).abs() < 1e-12);
    let r = build(TopologyKind::Ring { agents: 100_000 });
    assert_eq!(r.graph().degree_stats().histogram.len(), 1);
}

#[test]
fn explicit_edges_kept_sorted() {
    let edges = vec![(0, 2), (0, 1), (2, 0), (1, 3), (3, 0), (0, 3)];
    let n = build(TopologyKind::Edges { agents: 4, edges });
    assert_eq!(n.family(), None);
    assert!(n.circle_indices().is_none());
    assert_eq!(n.graph().neighbours(0), &[1, 2, 3]);
    assert_eq!(n.graph().neighbours(1), &[3]);
    assert_eq!(n.graph().neighbours(2), &[0]);
    assert_eq!(n.graph().neighbours(3), &[0]);
    // Drawn on a circle, consecutive indices spacing apart.
    let p = n.positions();
    assert!((dist(p[1], p[2]) - 0.5).abs() < 1e-12);
    assert!(dist(p[0], [0.0, 0.0]) > 0.1); // not on top of the leader
}

#[test]
fn leader_links() {
    let mut t = topo(TopologyKind::Ring { agents: 130 });
    let all = Network::build(&t).expect("ring");
    assert_eq!(all.leader_count(), 130);
    assert!((0..130).all(|i| all.hears_leader(i)));

    t.leader = LeaderLinks::None;
    let none = Network::build(&t).expect("ring");
    assert_eq!(none.leader_count(), 0);
    assert!((0..130).all(|i| !none.hears_leader(i)));

    // Indices straddling the 64-bit words of the bitset.
    let list = vec![0, 63, 64, 127, 129];
    t.leader = LeaderLinks::Agents(list.clone());
    let some = Network::build(&t).expect("ring");
    assert_eq!(some.leader_count(), 5);
    for i in 0..130 {
        assert_eq!(some.hears_leader(i), list.contains(&i), "agent {i}");
    }
}

#[test]
fn errors_carry_clear_messages() {
    let err = |kind| Network::build(&topo(kind)).expect_err("must fail");

    let e = err(TopologyKind::Grid {
        rows: 10_000,
        cols: 10_000,
    });
    assert_eq!(
        e,
        NetworkError::TooManyAgents {
            topology: "grid 10000 x 10000".into(),
            agents: 100_000_000,
            max: MAX_AGENTS
        }
    );
    assert!(e
        .to_string()
        .starts_with("topology `grid 10000 x 10000` has 100000000 agents, more than the 50000000"));
    // 2K(K+1) = 50_010_000 for K = 5000, just over the cap; K = 4999 is 49_990_000.
    assert!(matches!(
        err(TopologyKind::Circles { circles: 5000 }),
        NetworkError::TooManyAgents {
            agents: 50_010_000,
            ..
        }
    ));
    // Sizes whose agent count overflows usize do not wrap around.
    assert!(matches!(
        err(TopologyKind::Circles {
            circles: usize::MAX
        }),
        NetworkError::TooManyAgents { .. }
    ));

    assert_eq!(
        err(TopologyKind::Ring { agents: 2 }).to_string(),
        "a ring needs at least 3 agents, got 2: with fewer, agent i's neighbours i-1 and i+1 \
         coincide or are i itself; use kind = \"path\" instead"
    );
    assert_eq!(
        err(TopologyKind::Circles { circles: 0 }).to_string(),
        "topology `circles 0` has no agents; it needs at least one"
    );
    let edges = |edges| TopologyKind::Edges { agents: 3, edges };
    assert_eq!(
        err(edges(vec![(0, 1), (1, 3)])).to_string(),
        "edge [1, 3] names an agent outside 0..3"
    );
    assert_eq!(
        err(edges(vec![(2, 2)])).to_string(),
        "edge [2, 2] is a self-loop; an agent does not hear itself"
    );
    assert_eq!(
        err(edges(vec![(0, 1), (2, 1), (0, 1)])).to_string(),
        "edge [0, 1] is listed more than once"
    );

    let mut t = topo(TopologyKind::Path { agents: 4 });
    t.leader = LeaderLinks::Agents(vec![1, 4]);
    assert_eq!(
        Network::build(&t).expect_err("leader").to_string(),
        "leader link to agent 4, outside 0..4"
    );
    t.leader = LeaderLinks::All;
    t.spacing = -1.0;
    assert_eq!(
        Network::build(&t).expect_err("spacing").to_string(),
        "topology spacing must be a finite number > 0, got -1"
    );
}
