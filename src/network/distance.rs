//! Graph distance from the disturbance along the direction information flows.
//!
//! Agent i hearing agent j (j in N_i) means j's state reaches i, so information flows from j
//! to i. The distance of agent i from a set of sources (the disturbed agents) is the least
//! number of such hops from a source to i: breadth-first search on who hears whom, reversed.
//! Non-amplification along the graph compares agents by this distance (DESIGN.md, "Families
//! of every kind").

use super::Csr;
use std::collections::VecDeque;

/// The number of hops from the nearest of `sources` to each agent along the flow of
/// information (j -> i when i hears j); `None` for an agent no source reaches. Sources are at
/// distance 0; an index outside the graph is ignored.
///
/// O(N + E): the reversed adjacency is built once, then one breadth-first search from all
/// sources together.
pub fn distances_from(graph: &Csr, sources: &[usize]) -> Vec<Option<usize>> {
    let n = graph.agents();
    // Reversed adjacency in CSR form: listeners[start[j]..start[j + 1]] hear j.
    let mut start = vec![0usize; n + 1];
    for i in 0..n {
        for &j in graph.neighbours(i) {
            start[j as usize + 1] += 1;
        }
    }
    for j in 0..n {
        start[j + 1] += start[j];
    }
    let mut fill = start.clone();
    let mut listeners = vec![0u32; start[n]];
    for i in 0..n {
        for &j in graph.neighbours(i) {
            listeners[fill[j as usize]] = i as u32;
            fill[j as usize] += 1;
        }
    }
    let mut dist = vec![None; n];
    let mut queue = VecDeque::new();
    for &s in sources {
        if s < n && dist[s].is_none() {
            dist[s] = Some(0);
            queue.push_back(s);
        }
    }
    while let Some(j) = queue.pop_front() {
        let d = dist[j].expect("queued agents have a distance") + 1;
        for &i in &listeners[start[j]..start[j + 1]] {
            let i = i as usize;
            if dist[i].is_none() {
                dist[i] = Some(d);
                queue.push_back(i);
            }
        }
    }
    dist
}

/// The largest of `values[i]` over the agents at each distance 0, 1, ..., up to the
/// farthest reached; agents no source reaches are left out. A NaN value counts as +inf (a
/// diverged run dominates every maximum).
pub fn max_per_distance(distances: &[Option<usize>], values: &[f64]) -> Vec<f64> {
    let far = distances.iter().flatten().max().map_or(0, |&d| d + 1);
    let mut out = vec![f64::NEG_INFINITY; far];
    for (d, &v) in distances.iter().zip(values) {
        if let Some(d) = *d {
            let v = if v.is_nan() { f64::INFINITY } else { v };
            out[d] = out[d].max(v);
        }
    }
    out
}
