//! Orders of the agents that put neighbours near each other: reverse Cuthill-McKee.
//!
//! A simulation reads, for every agent, the states of the agents it hears. When neighbours sit
//! far apart in memory every read is a cache miss; the circles and the other families are
//! numbered so that they are near already, an explicit graph may be numbered in any way.
//! The reverse Cuthill-McKee order (E. Cuthill and J. McKee, 1969; reversed as A. George
//! proposed, 1971) numbers the agents breadth first from a pseudo-peripheral agent, each
//! level's agents in the order of their discovery and by ascending degree, so that the
//! largest distance |p(i) - p(j)| between the positions of two linked agents, the bandwidth,
//! is small.

use super::Csr;
use std::collections::VecDeque;

/// A numbering of the agents: `agent[p]` is the agent at position p, `position[i]` the
/// position of agent i (the inverse permutation).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Order {
    pub agent: Vec<u32>,
    pub position: Vec<u32>,
}

impl Order {
    /// The order of `agent` (a permutation of 0..N).
    ///
    /// # Panics
    /// If `agent` is not a permutation of 0..N.
    pub fn from_agents(agent: Vec<u32>) -> Order {
        let mut position = vec![u32::MAX; agent.len()];
        for (p, &i) in agent.iter().enumerate() {
            assert!(
                (i as usize) < agent.len() && position[i as usize] == u32::MAX,
                "Order::from_agents: not a permutation"
            );
            position[i as usize] = p as u32;
        }
        Order { agent, position }
    }

    /// The number of agents.
    pub fn len(&self) -> usize {
        self.agent.len()
    }

    /// Whether there are no agents.
    pub fn is_empty(&self) -> bool {
        self.agent.is_empty()
    }

    /// `values` (`width` per agent, in the agents' numbering) in this order.
    pub fn gather<T: Copy>(&self, values: &[T], width: usize) -> Vec<T> {
        self.agent
            .iter()
            .flat_map(|&i| {
                values[i as usize * width..(i as usize + 1) * width]
                    .iter()
                    .copied()
            })
            .collect()
    }

    /// `values` (`width` per position, in this order) back in the agents' numbering.
    pub fn scatter<T: Copy + Default>(&self, values: &[T], width: usize) -> Vec<T> {
        let mut out = vec![T::default(); values.len()];
        for (p, &i) in self.agent.iter().enumerate() {
            out[i as usize * width..(i as usize + 1) * width]
                .copy_from_slice(&values[p * width..(p + 1) * width]);
        }
        out
    }
}

/// max over links i <- j of |p(i) - p(j)|, with p the positions of `order` (the identity
/// when `None`).
pub fn bandwidth(graph: &Csr, order: Option<&Order>) -> usize {
    let p = |i: usize| order.map_or(i, |o| o.position[i] as usize);
    (0..graph.agents())
        .flat_map(|i| graph.neighbours(i).iter().map(move |&j| (i, j as usize)))
        .map(|(i, j)| p(i).abs_diff(p(j)))
        .max()
        .unwrap_or(0)
}

/// The reverse Cuthill-McKee order of the graph taken undirected (i and j are neighbours when
/// either hears the other), each connected component from a pseudo-peripheral agent (the
/// George-Liu search: from an agent of least degree, repeatedly the agent of least degree
/// in the last breadth-first level, while the levels deepen). O((N + E) log E) time.
pub fn reverse_cuthill_mckee(graph: &Csr) -> Order {
    let n = graph.agents();
    let undirected = symmetric(graph);
    let degree = |i: usize| undirected.in_degree(i);
    let mut placed = vec![false; n];
    let mut order: Vec<u32> = Vec::with_capacity(n);
    let mut levels = Levels::new(n);
    // Components in the order of their agent of least degree (ties: lowest index).
    let mut by_degree: Vec<u32> = (0..n as u32).collect();
    by_degree.sort_by_key(|&i| (degree(i as usize), i));
    for &seed in &by_degree {
        if placed[seed as usize] {
            continue;
        }
        let root = levels.peripheral(&undirected, seed as usize);
        // Breadth first from the root, each agent's new neighbours by ascending degree.
        let start = order.len();
        order.push(root as u32);
        placed[root] = true;
        let mut next = start;
        let mut fresh: Vec<u32> = Vec::new();
        while next < order.len() {
            let i = order[next] as usize;
            next += 1;
            fresh.clear();
            fresh.extend(
                undirected
                    .neighbours(i)
                    .iter()
                    .copied()
                    .filter(|&j| !placed[j as usize]),
            );
            fresh.sort_by_key(|&j| (degree(j as usize), j));
            for &j in &fresh {
                placed[j as usize] = true;
                order.push(j);
            }
        }
    }
    order.reverse();
    Order::from_agents(order)
}

/// Breadth-first levels from one agent, with the buffers reused across searches.
struct Levels {
    depth: Vec<u32>,
    queue: VecDeque<u32>,
    seen: Vec<u32>,
}

impl Levels {
    fn new(n: usize) -> Levels {
        Levels {
            depth: vec![u32::MAX; n],
            queue: VecDeque::new(),
            seen: Vec::new(),
        }
    }

    /// The depth of the search from `root` and its last level's agent of least degree.
    fn search(&mut self, g: &Csr, root: usize) -> (u32, usize) {
        for &i in &self.seen {
            self.depth[i as usize] = u32::MAX;
        }
        self.seen.clear();
        self.depth[root] = 0;
        self.seen.push(root as u32);
        self.queue.push_back(root as u32);
        let mut last = (0, root);
        while let Some(i) = self.queue.pop_front() {
            let d = self.depth[i as usize];
            let i = i as usize;
            if d > last.0 || (d == last.0 && (g.in_degree(i), i) < (g.in_degree(last.1), last.1)) {
                last = (d, i);
            }
            for &j in g.neighbours(i) {
                if self.depth[j as usize] == u32::MAX {
                    self.depth[j as usize] = d + 1;
                    self.seen.push(j);
                    self.queue.push_back(j);
                }
            }
        }
        last
    }

    /// A pseudo-peripheral agent of the component of `seed`.
    fn peripheral(&mut self, g: &Csr, seed: usize) -> usize {
        let (mut depth, mut root) = (0, seed);
        let (mut d, mut far) = self.search(g, root);
        while d > depth {
            (depth, root) = (d, far);
            (d, far) = self.search(g, root);
        }
        root
    }
}

/// The graph with i and j neighbours whenever one hears the other.
fn symmetric(graph: &Csr) -> Csr {
    let n = graph.agents();
    let mut edges = Vec::with_capacity(2 * graph.edges());
    for i in 0..n {
        for &j in graph.neighbours(i) {
            edges.push((i, j as usize));
            edges.push((j as usize, i));
        }
    }
    edges.sort_unstable();
    edges.dedup();
    Csr::from_edges(n, &edges)
}

impl Csr {
    /// The graph in the numbering of `order`: row p is the row of agent `order.agent[p]`,
    /// its neighbours renamed to their positions and sorted; with, for each stored edge, the
    /// index of the same edge in `self`'s storage (to carry per-edge data over).
    pub fn renumbered(&self, order: &Order) -> (Csr, Vec<usize>) {
        let (offsets, cols) = self.raw_parts();
        let mut new_offsets = Vec::with_capacity(self.agents() + 1);
        new_offsets.push(0);
        let mut new_cols = Vec::with_capacity(cols.len());
        let mut slot = Vec::with_capacity(cols.len());
        let mut row: Vec<(u32, usize)> = Vec::new();
        for &i in &order.agent {
            let i = i as usize;
            row.clear();
            row.extend((offsets[i]..offsets[i + 1]).map(|s| (order.position[cols[s] as usize], s)));
            row.sort_unstable();
            new_cols.extend(row.iter().map(|&(j, _)| j));
            slot.extend(row.iter().map(|&(_, s)| s));
            new_offsets.push(new_cols.len());
        }
        (Csr::from_raw_parts(new_offsets, new_cols), slot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of n agents (each hears both neighbours) numbered by `label`.
    fn ring(n: usize, label: impl Fn(usize) -> usize) -> Csr {
        let mut edges = Vec::new();
        for k in 0..n {
            for m in [(k + 1) % n, (k + n - 1) % n] {
                edges.push((label(k), label(m)));
            }
        }
        Csr::from_edges(n, &edges)
    }

    #[test]
    fn a_scrambled_ring_gets_bandwidth_two() {
        // Labels k -> 37 k mod 101 scatter the ring's neighbours over the whole range.
        let n = 101;
        let g = ring(n, |k| 37 * k % n);
        assert!(bandwidth(&g, None) > 50);
        let order = reverse_cuthill_mckee(&g);
        // A cycle numbered breadth first from any agent: both directions interleave, so
        // linked agents sit at most 2 apart (the ring in natural order has bandwidth n - 1).
        assert_eq!(bandwidth(&g, Some(&order)), 2);
        let mut sorted = order.agent.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..n as u32).collect::<Vec<_>>());
    }

    #[test]
    fn a_path_is_numbered_end_to_end_and_components_stay_together() {
        // Two paths 0-1-...-4 scrambled, and a separate pair.
        let label = [3usize, 0, 4, 1, 2];
        let mut edges = Vec::new();
        for k in 0..4 {
            edges.push((label[k], label[k + 1]));
            edges.push((label[k + 1], label[k]));
        }
        edges.push((5, 6));
        let g = Csr::from_edges(7, &edges);
        let order = reverse_cuthill_mckee(&g);
        assert_eq!(bandwidth(&g, Some(&order)), 1);
        // Each component occupies consecutive positions.
        let (a, b) = (order.position[5], order.position[6]);
        assert_eq!(a.abs_diff(b), 1);
    }

    #[test]
    fn renumbering_keeps_every_edge_and_its_data() {
        let g = ring(9, |k| 4 * k % 9);
        let order = reverse_cuthill_mckee(&g);
        let (h, slot) = g.renumbered(&order);
        let (offsets, cols) = g.raw_parts();
        assert_eq!(h.edges(), g.edges());
        for p in 0..9 {
            let i = order.agent[p] as usize;
            let row = h.neighbours(p);
            assert!(row.windows(2).all(|w| w[0] < w[1]), "rows stay sorted");
            for (k, &q) in row.iter().enumerate() {
                let s = slot[h.raw_parts().0[p] + k];
                // Slot s of the old graph is the edge i <- agent[q].
                assert!((offsets[i]..offsets[i + 1]).contains(&s));
                assert_eq!(cols[s], order.agent[q as usize]);
            }
        }
        let values: Vec<u32> = (0..18).collect();
        assert_eq!(order.scatter(&order.gather(&values, 2), 2), values);
    }
}
