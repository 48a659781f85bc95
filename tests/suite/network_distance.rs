//! Distance from the disturbance along the flow of information (i hears j: j -> i), against
//! closed forms on the families and against an independent algorithm (Bellman-Ford
//! relaxation over the edge list until nothing changes) on the seed's circles.

use scalecert::network::{distances_from, max_per_distance, Network};
use scalecert::spec::{LeaderLinks, Topology, TopologyKind};

fn build(kind: TopologyKind) -> Network {
    Network::build(&Topology {
        kind,
        spacing: 1.0,
        leader: LeaderLinks::All,
        weights: None,
        delays: None,
    })
    .expect("valid topology")
}

/// Bellman-Ford with unit weights: relax every edge j -> i (i hears j) until no distance
/// changes. Shares nothing with the breadth-first search but the graph.
fn relaxed(net: &Network, sources: &[usize]) -> Vec<Option<usize>> {
    let g = net.graph();
    let mut d: Vec<Option<usize>> = vec![None; g.agents()];
    for &s in sources {
        d[s] = Some(0);
    }
    loop {
        let mut changed = false;
        for i in 0..g.agents() {
            for &j in g.neighbours(i) {
                if let Some(dj) = d[j as usize] {
                    if d[i].is_none_or(|di| dj + 1 < di) {
                        d[i] = Some(dj + 1);
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return d;
        }
    }
}

#[test]
fn path_distance_is_the_index_difference() {
    let n = build(TopologyKind::Path { agents: 9 });
    for src in [0usize, 4, 8] {
        let d = distances_from(n.graph(), &[src]);
        let want: Vec<Option<usize>> = (0..9usize).map(|i| Some(i.abs_diff(src))).collect();
        assert_eq!(d, want, "source {src}");
    }
}

#[test]
fn ring_distance_goes_the_shorter_way_round() {
    for agents in [3usize, 8, 11] {
        let n = build(TopologyKind::Ring { agents });
        let d = distances_from(n.graph(), &[2]);
        for (i, di) in d.iter().enumerate() {
            let k = i.abs_diff(2);
            assert_eq!(*di, Some(k.min(agents - k)), "ring of {agents}, agent {i}");
        }
    }
}

#[test]
fn grid_distance_is_manhattan_and_several_sources_take_the_nearest() {
    let (rows, cols) = (5usize, 7usize);
    let n = build(TopologyKind::Grid { rows, cols });
    let sources = [0usize, 4 * cols + 6];
    let d = distances_from(n.graph(), &sources);
    for r in 0..rows {
        for c in 0..cols {
            let to_first = r + c;
            let to_last = (rows - 1 - r) + (cols - 1 - c);
            assert_eq!(d[r * cols + c], Some(to_first.min(to_last)), "({r}, {c})");
        }
    }
}

/// A one-way chain: 0 -> 1 -> 2 -> 3 (agent i hears i - 1). Upstream agents are not reached.
#[test]
fn directed_edges_are_followed_one_way_only() {
    let n = build(TopologyKind::Edges {
        agents: 4,
        edges: vec![(1, 0), (2, 1), (3, 2)],
    });
    assert_eq!(
        distances_from(n.graph(), &[1]),
        vec![None, Some(0), Some(1), Some(2)]
    );
    assert_eq!(
        distances_from(n.graph(), &[0]),
        vec![Some(0), Some(1), Some(2), Some(3)]
    );
}

#[test]
fn circles_agree_with_relaxation() {
    let mut checked = 0;
    for circles in [1usize, 2, 5, 10] {
        let n = build(TopologyKind::Circles { circles });
        for sources in [vec![0usize], vec![0, n.agents() - 1], vec![n.agents() / 2]] {
            assert_eq!(
                distances_from(n.graph(), &sources),
                relaxed(&n, &sources),
                "{circles} circles from {sources:?}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 12);
}

#[test]
fn maxima_per_distance_skip_the_unreached_and_count_nan_as_infinite() {
    let d = [Some(0), Some(1), None, Some(1), Some(2)];
    let v = [0.5, 0.25, 9.0, f64::NAN, 0.125];
    assert_eq!(max_per_distance(&d, &v), vec![0.5, f64::INFINITY, 0.125]);
    assert_eq!(
        max_per_distance(&[None, None], &[1.0, 2.0]),
        Vec::<f64>::new()
    );
}

/// A sweep run's maxima per distance are the per-agent maxima of its simulation grouped by
/// the relaxation's distances from the disturbed agent (the grouping done here, by hand).
#[test]
fn sweep_runs_group_deviations_by_distance_from_the_disturbance() {
    use crate::util::examples::certified;
    use scalecert::sim::{simulate, SimOptions, SweepRun};
    let (spec, net, cert) = certified(
        "examples/seed.toml",
        &["topology.circles=3", "simulation.horizon=10"],
    );
    let sim = simulate(&spec, &net, &cert, &SimOptions::from_spec(&spec), None).expect("simulates");
    let run = SweepRun::new(&spec, &net, &sim);
    let sources: Vec<usize> = spec.disturbances.iter().map(|d| d.agent).collect();
    let d = relaxed(&net, &sources);
    let far = d.iter().flatten().max().copied().expect("reached") + 1;
    let mut want = vec![f64::NEG_INFINITY; far];
    for (i, di) in d.iter().enumerate() {
        let k = di.expect("the circles are strongly connected");
        want[k] = want[k].max(sim.max_deviation[i]);
    }
    assert_eq!(run.max_deviation_per_distance, want);
    assert!(far >= 3, "distances reach {far}");
}
