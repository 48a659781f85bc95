//! Sparse matrices stored row by row, for the Jacobians of a [`super::System`].

/// A sparse `nrows x ncols` matrix in compressed sparse row form.
///
/// Row i occupies `cols[offsets[i]..offsets[i + 1]]` with the values at the same positions;
/// columns are strictly increasing within a row and `< ncols`. Entries not stored are zero.
/// Construction checks this, so a `SparseRows` is always well formed.
#[derive(Clone, Debug, PartialEq)]
pub struct SparseRows<T> {
    ncols: usize,
    offsets: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<T>,
}

impl<T> SparseRows<T> {
    /// An empty matrix with `ncols` columns and no rows; add rows with [`SparseRows::push_row`].
    pub fn new(ncols: usize) -> SparseRows<T> {
        SparseRows::with_capacity(ncols, 0, 0)
    }

    /// As [`SparseRows::new`], with room for `rows` rows and `nnz` entries.
    pub fn with_capacity(ncols: usize, rows: usize, nnz: usize) -> SparseRows<T> {
        let mut offsets = Vec::with_capacity(rows + 1);
        offsets.push(0);
        SparseRows {
            ncols,
            offsets,
            cols: Vec::with_capacity(nnz),
            vals: Vec::with_capacity(nnz),
        }
    }

    /// Appends a row from `(column, value)` pairs sorted by column.
    ///
    /// # Panics
    /// If a column is `>= ncols` or the columns are not strictly increasing (a programming
    /// error of the [`super::System`] implementation).
    pub fn push_row(&mut self, entries: impl IntoIterator<Item = (usize, T)>) {
        let start = self.cols.len();
        for (j, v) in entries {
            assert!(
                j < self.ncols,
                "SparseRows::push_row: column {j} out of range ({} columns), row {}",
                self.ncols,
                self.nrows()
            );
            if self.cols.len() > start {
                let prev = self.cols[self.cols.len() - 1];
                assert!(
                    j > prev,
                    "SparseRows::push_row: columns not strictly increasing ({prev} then {j}), row {}",
                    self.nrows()
                );
            }
            self.cols.push(j);
            self.vals.push(v);
        }
        self.offsets.push(self.cols.len());
    }

    pub fn nrows(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.cols.len()
    }

    /// Row i as (columns, values).
    ///
    /// # Panics
    /// If `i >= nrows`.
    pub fn row(&self, i: usize) -> (&[usize], &[T]) {
        let range = self.offsets[i]..self.offsets[i + 1];
        (&self.cols[range.clone()], &self.vals[range])
    }

    /// The stored value at (i, j), if any.
    pub fn get(&self, i: usize, j: usize) -> Option<&T> {
        let (cols, vals) = self.row(i);
        cols.binary_search(&j).ok().map(|k| &vals[k])
    }

    /// The row offsets (length nrows + 1) and the column indices, for sparse solvers.
    pub(super) fn pattern(&self) -> (&[usize], &[usize]) {
        (&self.offsets, &self.cols)
    }

    /// All stored values in row order.
    pub(super) fn values(&self) -> &[T] {
        &self.vals
    }
}
