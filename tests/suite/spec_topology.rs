//! Bad `[topology]` tables: graph families below their minimum size, fields of another kind,
//! bad edges and leader links, the agent limit. Exact messages and hand-counted positions.

use crate::util::spec_cases::*;
use scalecert::spec::parse;

#[test]
fn empty_graph() {
    let src = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"edges\"\nedges = []",
    );
    let d = only(&src);
    check(
        &d,
        "topology.edges",
        3,
        9,
        "topology.edges is empty; a network needs at least one edge",
    );
}

#[test]
fn bad_edges_are_each_reported_at_the_edge() {
    let d = errors(include_str!("../fixtures/spec/bad_edges.toml"));
    assert_eq!(d.len(), 3, "{d:#?}");
    // Line 4: `edges = [[0, 1], [3, 7], [2, 2], [0, 1]]`, the edges start at columns
    // 10, 18, 26 and 34.
    check(
        &d[0],
        "topology.edges[1]",
        4,
        18,
        "edge [3, 7]: agent 7 does not exist; agents are 0..=4",
    );
    check(
        &d[1],
        "topology.edges[2]",
        4,
        26,
        "edge [2, 2] is a self-loop; an agent does not hear itself",
    );
    check(
        &d[2],
        "topology.edges[3]",
        4,
        34,
        "edge [0, 1] is listed twice (first as topology.edges[0])",
    );
    // The span covers the whole edge `[3, 7]`.
    assert_eq!(d[0].span.end - d[0].span.start, "[3, 7]".len());
}

#[test]
fn edge_that_is_not_a_pair() {
    let src = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"edges\"\nedges = [[0, 1, 2]]",
    );
    let d = only(&src);
    check(
        &d,
        "topology.edges[0]",
        3,
        10,
        "topology.edges[0] must be a pair [i, j] of agent indices, found 3 entries",
    );
}

#[test]
fn field_of_another_topology_kind() {
    let src = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"ring\"\nagents = 6\nrows = 3",
    );
    let d = only(&src);
    check(
        &d,
        "topology.rows",
        4,
        1,
        "field `rows` does not apply to kind = \"ring\"",
    );
    assert_eq!(
        d.hint.as_deref(),
        Some("kind = \"ring\" takes: kind, agents, spacing, leader, delays")
    );
}

#[test]
fn topology_sizes_below_their_minimum() {
    let ring = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"ring\"\nagents = 2",
    );
    check(
        &only(&ring),
        "topology.agents",
        3,
        10,
        "topology.agents must be >= 3, found 2",
    );
    let path = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"path\"\nagents = 1",
    );
    check(
        &only(&path),
        "topology.agents",
        3,
        10,
        "topology.agents must be >= 2, found 1",
    );
    let circles = with_line("circles", "circles = 0");
    check(
        &only(&circles),
        "topology.circles",
        3,
        11,
        "topology.circles must be >= 1, found 0",
    );
    let grid = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"grid\"\nrows = 1\ncols = 1",
    );
    check(
        &only(&grid),
        "topology.rows",
        3,
        8,
        "a 1 x 1 grid has a single agent; a network needs at least 2 (rows * cols >= 2)",
    );
}

#[test]
fn unknown_topology_kind_suggests_one() {
    let d = only(&with_line("kind", "kind = \"circle\""));
    check(
        &d,
        "topology.kind",
        2,
        8,
        "topology.kind must be one of \"circles\", \"ring\", \"path\", \"grid\", \"edges\", found \"circle\"",
    );
    assert_eq!(d.hint.as_deref(), Some("did you mean \"circles\"?"));
}

#[test]
fn agent_count_limit() {
    // 2K(K+1) with K = 4999 is 49,990,000 <= 50,000,000; K = 5000 gives 50,010,000.
    assert!(parse(&with_line("circles", "circles = 4999"), "t", &[]).is_ok());
    let d = only(&with_line("circles", "circles = 5000"));
    check(
        &d,
        "topology.circles",
        3,
        11,
        "5000 circles hold 2K(K+1) = 50010000 agents, more than the limit of 50000000",
    );
    let grid = base().replace(
        "kind = \"circles\"\ncircles = 2",
        "kind = \"grid\"\nrows = 100000\ncols = 100000",
    );
    check(
        &only(&grid),
        "topology.cols",
        4,
        8,
        "a 100000 x 100000 grid holds 10000000000 agents, more than the limit of 50000000",
    );
}

#[test]
fn leader_index_out_of_range_and_repeated() {
    // Two circles hold 2*2*3 = 12 agents, 0..=11.
    let src = base().replace("circles = 2", "circles = 2\nleader = [0, 12, 0]");
    let d = errors(&src);
    assert_eq!(d.len(), 2, "{d:#?}");
    // `leader = [0, 12, 0]`: 12 at column 14, the second 0 at column 18.
    check(
        &d[0],
        "topology.leader[1]",
        4,
        14,
        "agent 12 does not exist; agents are 0..=11",
    );
    check(
        &d[1],
        "topology.leader[2]",
        4,
        18,
        "topology.leader lists agent 0 twice",
    );
}

#[test]
fn very_many_errors_are_counted_not_listed() {
    // 300 self-loops [i, i] among 301 agents: 300 errors, of which 100 are listed.
    let edges: Vec<String> = (0..300).map(|i| format!("[{i}, {i}]")).collect();
    let topology = format!(
        "kind = \"edges\"\nagents = 301\nedges = [{}]",
        edges.join(", ")
    );
    let src = base().replace("kind = \"circles\"\ncircles = 2", &topology);
    let d = errors(&src);
    assert_eq!(d.len(), 101);
    assert_eq!(
        d[0].message,
        "edge [0, 0] is a self-loop; an agent does not hear itself"
    );
    assert_eq!(
        d[100].message,
        "200 more errors not shown; fix the ones above and run again"
    );
}
