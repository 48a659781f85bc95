//! Which delayed components a system reads at each delay: [`DelayedReads`].

use std::ops::Range;

use super::SimError;

/// For each delay tau_k, the positions (into [`DdeSystem::delayed_components`]) of the
/// components the system reads at t - tau_k(t), stored as compressed rows over the delays:
/// the reads of tau_k are `positions[offsets[k]..offsets[k + 1]]`, ascending and distinct.
/// z is then the concatenation over k of those values, `len()` of them in all.
///
/// A network with a delay per link lists, for the link i <- j, the components of x_j and
/// x_i: the per-stage cost is then O(m log S + len()) (S steps held in the history), not
/// O(m n_d).
///
/// [`DdeSystem::delayed_components`]: super::DdeSystem::delayed_components
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DelayedReads {
    components: usize,
    offsets: Vec<usize>,
    positions: Vec<u32>,
}

impl DelayedReads {
    /// The read lists of `offsets.len() - 1` delays over `components` delayed components:
    /// delay k reads `positions[offsets[k]..offsets[k + 1]]`. Checks that the offsets start
    /// at 0, do not decrease and end at `positions.len()`, and that each delay's positions
    /// are ascending, distinct and below `components`.
    pub fn new(
        components: usize,
        offsets: Vec<usize>,
        positions: Vec<u32>,
    ) -> Result<Self, SimError> {
        let bad = |msg: String| Err(SimError::Settings(format!("delayed_reads: {msg}")));
        if offsets.first() != Some(&0) {
            return bad("the offsets must start at 0 (one per delay, and one more)".to_string());
        }
        if offsets.windows(2).any(|w| w[0] > w[1]) || offsets.last() != Some(&positions.len()) {
            return bad(format!(
                "the offsets must not decrease and must end at the number of reads, {}",
                positions.len()
            ));
        }
        for (k, w) in offsets.windows(2).enumerate() {
            let list = &positions[w[0]..w[1]];
            if let Some(&p) = list.iter().find(|&&p| p as usize >= components) {
                return bad(format!(
                    "tau_{} reads position {p}, not below the {components} delayed components",
                    k + 1
                ));
            }
            if let Some(pair) = list.windows(2).find(|pair| pair[0] >= pair[1]) {
                return bad(format!(
                    "the positions tau_{} reads must be ascending and distinct, found {} then {}",
                    k + 1,
                    pair[0],
                    pair[1]
                ));
            }
        }
        Ok(DelayedReads {
            components,
            offsets,
            positions,
        })
    }

    /// The read lists given one list per delay (checked as in [`DelayedReads::new`]).
    pub fn from_lists<L: AsRef<[u32]>>(components: usize, lists: &[L]) -> Result<Self, SimError> {
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        offsets.push(0);
        let mut positions = Vec::new();
        for list in lists {
            positions.extend_from_slice(list.as_ref());
            offsets.push(positions.len());
        }
        DelayedReads::new(components, offsets, positions)
    }

    /// Every one of `delays` delays reads all `components` delayed components: z is
    /// `delays` blocks of `components` values, the layout of a system without read lists.
    ///
    /// # Panics
    /// If `components` does not fit in a `u32`.
    pub fn all(components: usize, delays: usize) -> Self {
        let last = u32::try_from(components).expect("at most 2^32 delayed components");
        DelayedReads {
            components,
            offsets: (0..=delays).map(|k| k * components).collect(),
            positions: (0..delays).flat_map(|_| 0..last).collect(),
        }
    }

    /// The number m of delays.
    pub fn delay_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The number of delayed components the positions index.
    pub fn components(&self) -> usize {
        self.components
    }

    /// The number of reads over all delays: the length of z.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether no delay reads anything.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The positions delay k (from 0) reads.
    ///
    /// # Panics
    /// If k is not below `delay_count()`.
    pub fn reads(&self, k: usize) -> &[u32] {
        &self.positions[self.range(k)]
    }

    /// The delays whose values in z overlap `range` (a part of z), each with the part of
    /// `range` it owns, in order: a part of z read by one thread.
    pub fn delays_in(
        &self,
        range: Range<usize>,
    ) -> impl Iterator<Item = (usize, Range<usize>)> + '_ {
        // The first delay whose values end after range.start.
        let first = self.offsets[1..].partition_point(|&end| end <= range.start);
        (first..self.delay_count())
            .take_while(move |&k| self.offsets[k] < range.end)
            .map(move |k| {
                (
                    k,
                    self.offsets[k].max(range.start)..self.offsets[k + 1].min(range.end),
                )
            })
    }

    /// The positions read into the values `range` of z.
    ///
    /// # Panics
    /// If `range` is not within `0..len()`.
    pub fn positions(&self, range: Range<usize>) -> &[u32] {
        &self.positions[range]
    }

    /// Where the values read at delay k (from 0) sit in z.
    ///
    /// # Panics
    /// If k is not below `delay_count()`.
    pub fn range(&self, k: usize) -> Range<usize> {
        self.offsets[k]..self.offsets[k + 1]
    }
}
