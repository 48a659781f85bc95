//! How a family is sized for the runs across N (`sweep`, `check`): the seed's circles by
//! their number (`--circles`), rings and paths by their number of agents (`--agents`), square
//! grids by their side (`--side`). DESIGN.md, "Families of every kind".

use super::Family;
use crate::spec::TopologyKind;
use serde::{Deserialize, Serialize};

/// The most circles one sweep or check runs (as `--circles` allows).
pub const MAX_CIRCLES: usize = 1000;

/// The most agents of a ring or path in one sweep or check (as `--agents` allows).
pub const MAX_FAMILY_AGENTS: usize = 1_000_000;

/// The largest side of a square grid in one sweep or check (as `--side` allows).
pub const MAX_SIDE: usize = 1000;

/// The parameter a family is swept over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sizing {
    /// The number of circles K of the seed formation.
    Circles,
    /// The number of agents of a ring or a path.
    Agents,
    /// The side of a square grid (side x side agents).
    Side,
}

impl Sizing {
    /// The name in JSON and in the flag: `circles`, `agents`, `side`.
    pub fn name(self) -> &'static str {
        match self {
            Sizing::Circles => "circles",
            Sizing::Agents => "agents",
            Sizing::Side => "side",
        }
    }

    /// The command-line flag that gives the sizes.
    pub fn flag(self) -> &'static str {
        match self {
            Sizing::Circles => "--circles",
            Sizing::Agents => "--agents",
            Sizing::Side => "--side",
        }
    }

    /// The topologies it sizes, as a spec writes them (for messages).
    pub fn topologies(self) -> &'static str {
        match self {
            Sizing::Circles => "topology.kind = \"circles\"",
            Sizing::Agents => "topology.kind = \"ring\" or \"path\"",
            Sizing::Side => "a square grid (topology.kind = \"grid\" with rows = cols)",
        }
    }

    /// The largest size a run accepts.
    pub fn largest(self) -> usize {
        match self {
            Sizing::Circles => MAX_CIRCLES,
            Sizing::Agents => MAX_FAMILY_AGENTS,
            Sizing::Side => MAX_SIDE,
        }
    }

    /// One instance for headings and messages: `3 circles (24 agents)`, `50 agents`,
    /// `side 4 (16 agents)`.
    pub fn label(self, size: usize, agents: usize) -> String {
        let plural = |n: usize| if n == 1 { "" } else { "s" };
        let all = format!("{agents} agent{}", plural(agents));
        match self {
            Sizing::Circles => format!("{size} circle{} ({all})", plural(size)),
            Sizing::Agents => all,
            Sizing::Side => format!("side {size} ({all})"),
        }
    }
}

impl Family {
    /// The family of a topology, `None` for explicit edges.
    pub fn of(kind: &TopologyKind) -> Option<Family> {
        match *kind {
            TopologyKind::Circles { circles } => Some(Family::Circles { circles }),
            TopologyKind::Ring { agents } => Some(Family::Ring { agents }),
            TopologyKind::Path { agents } => Some(Family::Path { agents }),
            TopologyKind::Grid { rows, cols } => Some(Family::Grid { rows, cols }),
            TopologyKind::Edges { .. } => None,
        }
    }

    /// How runs across N size this family; `None` for a grid that is not square (its sizes
    /// have two parameters).
    pub fn sizing(self) -> Option<Sizing> {
        match self {
            Family::Circles { .. } => Some(Sizing::Circles),
            Family::Ring { .. } | Family::Path { .. } => Some(Sizing::Agents),
            Family::Grid { rows, cols } if rows == cols => Some(Sizing::Side),
            Family::Grid { .. } => None,
        }
    }

    /// This instance's size in its [`Sizing`] (a grid's rows).
    pub fn size(self) -> usize {
        match self {
            Family::Circles { circles } => circles,
            Family::Ring { agents } | Family::Path { agents } => agents,
            Family::Grid { rows, .. } => rows,
        }
    }

    /// The smallest size the family has, as the spec's validation allows: a network has at
    /// least 2 agents (a path of 2, a grid of side 2), a ring 3 (agent i hears i - 1 and
    /// i + 1, which must be two different agents); one circle holds 4 robots.
    pub fn smallest(self) -> usize {
        match self {
            Family::Circles { .. } => 1,
            Family::Ring { .. } => 3,
            Family::Path { .. } | Family::Grid { .. } => 2,
        }
    }

    /// The family's name as a spec writes it.
    pub fn kind(self) -> &'static str {
        match self {
            Family::Circles { .. } => "circles",
            Family::Ring { .. } => "ring",
            Family::Path { .. } => "path",
            Family::Grid { .. } => "grid",
        }
    }

    /// The topology of the instance of this family with `size` (a grid: size x size).
    pub fn resized(self, size: usize) -> TopologyKind {
        match self {
            Family::Circles { .. } => TopologyKind::Circles { circles: size },
            Family::Ring { .. } => TopologyKind::Ring { agents: size },
            Family::Path { .. } => TopologyKind::Path { agents: size },
            Family::Grid { .. } => TopologyKind::Grid {
                rows: size,
                cols: size,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resizing_keeps_the_family_and_sets_the_size() {
        let families = [
            Family::Circles { circles: 4 },
            Family::Ring { agents: 50 },
            Family::Path { agents: 20 },
            Family::Grid { rows: 10, cols: 10 },
        ];
        for f in families {
            let g = Family::of(&f.resized(7)).unwrap();
            assert_eq!(g.size(), 7);
            assert_eq!(g.sizing(), f.sizing());
            assert_eq!(std::mem::discriminant(&g), std::mem::discriminant(&f));
        }
        assert_eq!(Family::Grid { rows: 3, cols: 4 }.sizing(), None);
        assert_eq!(Family::Ring { agents: 9 }.smallest(), 3);
        assert_eq!(Family::Path { agents: 9 }.smallest(), 2);
        assert_eq!(Family::Grid { rows: 3, cols: 3 }.smallest(), 2);
        assert_eq!(Sizing::Side.label(4, 16), "side 4 (16 agents)");
        assert_eq!(Sizing::Circles.label(1, 4), "1 circle (4 agents)");
        assert_eq!(Sizing::Side.label(1, 1), "side 1 (1 agent)");
    }
}
