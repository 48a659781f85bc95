//! Compressed sparse row storage of in-neighbour lists.

use std::collections::BTreeMap;

/// In-neighbour lists in compressed sparse row form.
///
/// Row i lists the agents j that agent i hears (j in N_i), sorted ascending. Row i occupies
/// `cols[offsets[i]..offsets[i + 1]]`; column indices are `u32` (the network caps the number of
/// agents far below `u32::MAX`), offsets are `usize` so the edge count is not limited to 2^32.
/// The storage is two flat vectors: no allocation per agent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Csr {
    offsets: Vec<usize>,
    cols: Vec<u32>,
}

/// In-degree statistics |N_i| over all agents of a graph.
#[derive(Clone, Debug, PartialEq)]
pub struct DegreeStats {
    /// min_i |N_i| (0 for a graph without agents).
    pub min: usize,
    /// max_i |N_i| (0 for a graph without agents).
    pub max: usize,
    /// (1/N) sum_i |N_i| (0 for a graph without agents).
    pub mean: f64,
    /// in-degree -> number of agents with that in-degree; only degrees that occur.
    pub histogram: BTreeMap<usize, usize>,
}

impl Csr {
    /// Builds the graph from edges `(i, j)`, meaning agent i hears agent j.
    ///
    /// Two counting sorts, O(N + E) time and memory: the edges are first bucketed by j (the
    /// transpose), then the transpose is walked in ascending j and each j appended to row i,
    /// so every row comes out sorted without a comparison sort. Every given edge is kept, so
    /// a repeated edge appears twice; callers that need a simple graph check beforehand.
    ///
    /// # Panics
    /// If an index is `>= agents` or `agents > u32::MAX`.
    pub fn from_edges(agents: usize, edges: &[(usize, usize)]) -> Csr {
        assert!(
            u32::try_from(agents).is_ok(),
            "Csr::from_edges: {agents} agents do not fit u32 indices"
        );
        for &(i, j) in edges {
            assert!(
                i < agents && j < agents,
                "Csr::from_edges: edge ({i}, {j}) out of range for {agents} agents"
            );
        }
        // Transpose: row j of `t_cols` lists the i that hear j, in input order.
        let t_offsets = prefix_counts(agents, edges.iter().map(|&(_, j)| j));
        let mut next = t_offsets.clone();
        let mut t_cols = vec![0u32; edges.len()];
        for &(i, j) in edges {
            t_cols[next[j]] = index_u32(i);
            next[j] += 1;
        }
        // Walk the transpose in ascending j: each row i receives its j in ascending order.
        let offsets = prefix_counts(agents, edges.iter().map(|&(i, _)| i));
        let mut next = offsets.clone();
        let mut cols = vec![0u32; edges.len()];
        for j in 0..agents {
            for &i in &t_cols[t_offsets[j]..t_offsets[j + 1]] {
                let i = i as usize;
                cols[next[i]] = index_u32(j);
                next[i] += 1;
            }
        }
        Csr { offsets, cols }
    }

    /// Builds the graph row by row: `row(i, buf)` pushes the in-neighbours of agent i onto
    /// `buf` (in any order); they are sorted here. One shared buffer, O(N + E) for rows of
    /// bounded length. `edges_hint` pre-sizes the column array (0 if unknown).
    ///
    /// # Panics
    /// If a pushed index is `>= agents` or `agents > u32::MAX`.
    pub fn from_rows(
        agents: usize,
        edges_hint: usize,
        mut row: impl FnMut(usize, &mut Vec<u32>),
    ) -> Csr {
        assert!(
            u32::try_from(agents).is_ok(),
            "Csr::from_rows: {agents} agents do not fit u32 indices"
        );
        let mut offsets = Vec::with_capacity(agents + 1);
        offsets.push(0);
        let mut cols = Vec::with_capacity(edges_hint);
        for i in 0..agents {
            let start = cols.len();
            row(i, &mut cols);
            let new = &mut cols[start..];
            new.sort_unstable();
            if let Some(&last) = new.last() {
                assert!(
                    (last as usize) < agents,
                    "Csr::from_rows: row {i} names agent {last}, out of range for {agents} agents"
                );
            }
            offsets.push(cols.len());
        }
        Csr { offsets, cols }
    }

    /// N, the number of agents (rows).
    pub fn agents(&self) -> usize {
        self.offsets.len() - 1
    }

    /// E, the number of edges (sum_i |N_i|).
    pub fn edges(&self) -> usize {
        self.cols.len()
    }

    /// N_i, the agents that agent i hears, sorted ascending.
    ///
    /// # Panics
    /// If `i >= agents()`.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.cols[self.offsets[i]..self.offsets[i + 1]]
    }

    /// |N_i|, the in-degree of agent i.
    ///
    /// # Panics
    /// If `i >= agents()`.
    pub fn in_degree(&self, i: usize) -> usize {
        self.offsets[i + 1] - self.offsets[i]
    }

    /// Iterator over the in-degrees |N_0|, |N_1|, ...
    pub fn in_degrees(&self) -> impl Iterator<Item = usize> + '_ {
        self.offsets.windows(2).map(|w| w[1] - w[0])
    }

    /// Does agent i hear agent j (j in N_i)? Binary search in row i.
    ///
    /// # Panics
    /// If `i >= agents()`.
    pub fn hears(&self, i: usize, j: usize) -> bool {
        u32::try_from(j).is_ok_and(|j| self.neighbours(i).binary_search(&j).is_ok())
    }

    /// Min, max, mean and histogram of the in-degrees, in one pass.
    pub fn degree_stats(&self) -> DegreeStats {
        let mut histogram = BTreeMap::new();
        for d in self.in_degrees() {
            *histogram.entry(d).or_insert(0) += 1;
        }
        let n = self.agents();
        DegreeStats {
            min: histogram.keys().next().copied().unwrap_or(0),
            max: histogram.keys().next_back().copied().unwrap_or(0),
            mean: if n == 0 {
                0.0
            } else {
                self.edges() as f64 / n as f64
            },
            histogram,
        }
    }

    /// The graph of row offsets (length N + 1, from 0, non-decreasing) and column indices
    /// (length E, each row sorted ascending), as [`Csr::raw_parts`] gives them.
    pub(super) fn from_raw_parts(offsets: Vec<usize>, cols: Vec<u32>) -> Csr {
        debug_assert!(offsets.first() == Some(&0) && offsets.last() == Some(&cols.len()));
        Csr { offsets, cols }
    }

    /// Row offsets (length N + 1) and column indices (length E), for sparse matrix assembly.
    pub fn raw_parts(&self) -> (&[usize], &[u32]) {
        (&self.offsets, &self.cols)
    }
}

/// Offsets of a counting sort: `offsets[k]` = number of keys < k, length `buckets + 1`.
fn prefix_counts(buckets: usize, keys: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut offsets = vec![0usize; buckets + 1];
    for k in keys {
        offsets[k + 1] += 1;
    }
    for k in 0..buckets {
        offsets[k + 1] += offsets[k];
    }
    offsets
}

fn index_u32(i: usize) -> u32 {
    u32::try_from(i).expect("internal: agent index checked against u32 range")
}
