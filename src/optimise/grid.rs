//! A regular grid over the box [-h, h]^q.

use super::Value;
use rayon::prelude::*;

/// `points_per_axis` equally spaced points on each of `dimension` axes of [-h, h], h =
/// `half_width`; point i has coordinate k = (i / g^j) mod g on axis j (the first axis varies
/// fastest), so enumeration order, and with it every tie-break by index, is fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub points_per_axis: usize,
    pub dimension: usize,
    pub half_width: f64,
}

impl Grid {
    /// g points per axis on each of q axes of [-h, h].
    pub fn new(points_per_axis: usize, dimension: usize, half_width: f64) -> Grid {
        Grid {
            points_per_axis,
            dimension,
            half_width,
        }
    }

    /// The number of points, g^q (1 for q = 0: the empty point).
    pub fn len(&self) -> usize {
        self.points_per_axis.pow(self.dimension as u32)
    }

    /// Whether the grid has no points (never: q = 0 has the empty point).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The distance of neighbouring points on an axis (h for a one-point axis).
    pub fn spacing(&self) -> f64 {
        match self.points_per_axis {
            0 | 1 => self.half_width,
            g => 2.0 * self.half_width / (g - 1) as f64,
        }
    }

    /// Point `index` of the enumeration.
    pub fn point(&self, mut index: usize) -> Vec<f64> {
        let g = self.points_per_axis;
        let step = self.spacing();
        (0..self.dimension)
            .map(|_| {
                let k = index % g;
                index /= g;
                if g == 1 {
                    0.0
                } else {
                    -self.half_width + step * k as f64
                }
            })
            .collect()
    }

    /// `f` at every point, in enumeration order (evaluated in parallel; the order, and so
    /// the result, does not depend on the number of threads).
    pub fn evaluate<V: Value + Send>(&self, f: impl Fn(&[f64]) -> V + Sync) -> Vec<V> {
        (0..self.len())
            .into_par_iter()
            .map(|i| f(&self.point(i)))
            .collect()
    }
}

/// The indices of `values`, best first; ties keep index order.
pub fn best_first<V: Value>(values: &[V]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[j].compare(&values[i]).then(i.cmp(&j)));
    order
}
