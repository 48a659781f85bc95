//! CSR invariants on random edge lists, against a naive adjacency built independently.

use crate::util::proptest_config;
use proptest::prelude::*;
use scalecert::network::Csr;
use std::collections::BTreeMap;

/// (agents, edges) with agents in 1..60 and up to 300 edges, duplicates and self-loops
/// allowed: `Csr` stores exactly what it is given.
fn graph() -> impl Strategy<Value = (usize, Vec<(usize, usize)>)> {
    (1usize..60).prop_flat_map(|n| (Just(n), prop::collection::vec((0..n, 0..n), 0..300)))
}

proptest! {
    #![proptest_config(proptest_config(256))]

    #[test]
    fn from_edges_matches_naive_adjacency((n, edges) in graph()) {
        let g = Csr::from_edges(n, &edges);
        prop_assert_eq!(g.agents(), n);
        prop_assert_eq!(g.edges(), edges.len());
        prop_assert_eq!(g.in_degrees().sum::<usize>(), edges.len());
        // Naive reference: row i collects every j of an edge (i, j), then sorted.
        let mut naive = vec![Vec::new(); n];
        for &(i, j) in &edges {
            naive[i].push(j as u32);
        }
        for (i, row) in naive.iter_mut().enumerate() {
            row.sort_unstable();
            prop_assert!(g.neighbours(i).windows(2).all(|w| w[0] <= w[1]));
            prop_assert_eq!(g.neighbours(i), &row[..]);
            prop_assert_eq!(g.in_degree(i), row.len());
        }
        for &(i, j) in &edges {
            prop_assert!(g.hears(i, j));
        }
        // from_rows on the same lists, pushed in reverse, gives the same graph.
        let rows = Csr::from_rows(n, 0, |i, buf| buf.extend(naive[i].iter().rev()));
        prop_assert_eq!(&rows, &g);
    }

    #[test]
    fn degree_stats_match_direct_count((n, edges) in graph()) {
        let g = Csr::from_edges(n, &edges);
        let mut deg = vec![0usize; n];
        for &(i, _) in &edges {
            deg[i] += 1;
        }
        let mut hist = BTreeMap::new();
        for &d in &deg {
            *hist.entry(d).or_insert(0usize) += 1;
        }
        let s = g.degree_stats();
        prop_assert_eq!(s.min, *deg.iter().min().unwrap());
        prop_assert_eq!(s.max, *deg.iter().max().unwrap());
        prop_assert_eq!(s.histogram, hist);
        // mean = E / N: one rounded division on both sides, so equal to the last bit.
        prop_assert!((s.mean - edges.len() as f64 / n as f64).abs() <= f64::EPSILON * s.mean);
    }
}

#[test]
fn empty_graph() {
    let g = Csr::from_edges(0, &[]);
    assert_eq!((g.agents(), g.edges()), (0, 0));
    let s = g.degree_stats();
    assert_eq!((s.min, s.max, s.histogram.len()), (0, 0, 0));
    assert_eq!(s.mean, 0.0);
}

#[test]
#[should_panic(expected = "Csr::from_edges: edge (0, 3) out of range for 3 agents")]
fn out_of_range_edge_panics() {
    Csr::from_edges(3, &[(0, 3)]);
}
