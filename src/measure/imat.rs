//! Small dense matrices: [`IMat`] of intervals (rigorous) and [`Mat`] of f64 (approximate).
//! Both are row-major; they are meant for the n x n blocks A_bar_ii, A_bar_ij, B_bar_ij
//! (n up to a few dozen), not for whole networks.

use super::MeasureError;
use crate::interval::Interval;
use std::ops::{Add, Mul, Sub};

/// A dense rows x cols interval matrix `[M]`; it stands for the set of real matrices M with
/// m_ij in `[m_ij]` for every i, j.
#[derive(Clone, Debug, PartialEq)]
pub struct IMat {
    rows: usize,
    cols: usize,
    data: Vec<Interval>,
}

impl IMat {
    /// The rows x cols zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> IMat {
        IMat {
            rows,
            cols,
            data: vec![Interval::ZERO; rows * cols],
        }
    }

    /// The n x n identity I_n.
    pub fn identity(n: usize) -> IMat {
        let mut m = IMat::zeros(n, n);
        for i in 0..n {
            m.set(i, i, Interval::ONE);
        }
        m
    }

    /// From row-major entries.
    ///
    /// # Panics
    /// If `data.len() != rows * cols`.
    pub fn from_vec(rows: usize, cols: usize, data: Vec<Interval>) -> IMat {
        assert_eq!(data.len(), rows * cols, "IMat::from_vec: wrong length");
        IMat { rows, cols, data }
    }

    /// The point matrix with the given rows of f64.
    ///
    /// # Panics
    /// If the rows have different lengths or an entry is NaN.
    pub fn from_f64_rows<R: AsRef<[f64]>>(rows: &[R]) -> IMat {
        let cols = rows.first().map_or(0, |r| r.as_ref().len());
        let mut data = Vec::with_capacity(rows.len() * cols);
        for r in rows {
            let r = r.as_ref();
            assert_eq!(r.len(), cols, "IMat::from_f64_rows: ragged rows");
            data.extend(r.iter().map(|&x| Interval::point(x)));
        }
        IMat {
            rows: rows.len(),
            cols,
            data,
        }
    }

    /// The point matrix of a float matrix.
    ///
    /// # Panics
    /// If an entry is NaN.
    pub fn from_mat(m: &Mat) -> IMat {
        IMat::from_fn(m.rows(), m.cols(), |i, j| Interval::point(m.get(i, j)))
    }

    /// Entry (i, j) = f(i, j).
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> Interval) -> IMat {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        IMat { rows, cols, data }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The entries, row-major.
    pub fn as_slice(&self) -> &[Interval] {
        &self.data
    }

    /// Entry (i, j).
    ///
    /// # Panics
    /// If (i, j) is out of range.
    pub fn get(&self, i: usize, j: usize) -> Interval {
        assert!(i < self.rows && j < self.cols, "IMat::get out of range");
        self.data[i * self.cols + j]
    }

    /// Set entry (i, j).
    ///
    /// # Panics
    /// If (i, j) is out of range.
    pub fn set(&mut self, i: usize, j: usize, x: Interval) {
        assert!(i < self.rows && j < self.cols, "IMat::set out of range");
        self.data[i * self.cols + j] = x;
    }

    /// Row i.
    pub fn row(&self, i: usize) -> &[Interval] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// `[M]^T`.
    pub fn transpose(&self) -> IMat {
        IMat::from_fn(self.cols, self.rows, |i, j| self.get(j, i))
    }

    /// s `[M]`, every entry multiplied by the interval s.
    pub fn scale(&self, s: Interval) -> IMat {
        IMat {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|&x| x * s).collect(),
        }
    }

    /// The interval symmetric part (`[M]` + `[M]`^T) / 2: entry (i, j) encloses (m_ij + m_ji) / 2
    /// for every member M, and the result is symmetric entry by entry.
    ///
    /// # Panics
    /// If the matrix is not square.
    pub fn symmetric_part(&self) -> IMat {
        assert_eq!(self.rows, self.cols, "symmetric_part needs a square matrix");
        let half = Interval::point(0.5);
        let mut s = IMat::zeros(self.rows, self.cols);
        for i in 0..self.rows {
            for j in 0..=i {
                // (m_ii + m_ii) / 2 = m_ii exactly; rounding it could only widen.
                let v = if i == j {
                    self.get(i, i)
                } else {
                    (self.get(i, j) + self.get(j, i)) * half
                };
                s.set(i, j, v);
                s.set(j, i, v);
            }
        }
        s
    }

    /// The midpoint matrix (entry-wise `Interval::mid`).
    pub fn mid(&self) -> Mat {
        Mat::from_fn(self.rows, self.cols, |i, j| self.get(i, j).mid())
    }

    /// An entry-wise upper bound R of the radius: |m_ij - mid_ij| <= r_ij for every member.
    pub fn rad(&self) -> Mat {
        Mat::from_fn(self.rows, self.cols, |i, j| self.get(i, j).rad())
    }

    /// Whether every entry is a point interval.
    pub fn is_point(&self) -> bool {
        self.data.iter().all(|x| x.is_point())
    }

    /// `Err(NonFinite)` naming the first entry with an infinite endpoint.
    pub fn check_finite(&self) -> Result<(), MeasureError> {
        match self.data.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => Err(MeasureError::NonFinite {
                row: k / self.cols,
                col: k % self.cols,
                value: self.data[k].to_string(),
            }),
        }
    }

    /// The largest magnitude of an entry, max_ij mag(m_ij) (0 for an empty matrix).
    pub fn max_mag(&self) -> f64 {
        self.data.iter().fold(0.0, |a, x| a.max(x.mag()))
    }
}

fn assert_same_shape(a: &IMat, b: &IMat, op: &str) {
    assert!(
        a.rows == b.rows && a.cols == b.cols,
        "IMat {op}: shapes {}x{} and {}x{} differ",
        a.rows,
        a.cols,
        b.rows,
        b.cols
    );
}

impl Add for &IMat {
    type Output = IMat;
    /// Entry-wise `[A]` + `[B]`.
    ///
    /// # Panics
    /// If the shapes differ.
    fn add(self, o: &IMat) -> IMat {
        assert_same_shape(self, o, "add");
        IMat {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&o.data)
                .map(|(&a, &b)| a + b)
                .collect(),
        }
    }
}

impl Sub for &IMat {
    type Output = IMat;
    /// Entry-wise `[A]` - `[B]`.
    ///
    /// # Panics
    /// If the shapes differ.
    fn sub(self, o: &IMat) -> IMat {
        assert_same_shape(self, o, "sub");
        IMat {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&o.data)
                .map(|(&a, &b)| a - b)
                .collect(),
        }
    }
}

impl Mul for &IMat {
    type Output = IMat;
    /// The interval product `[A][B]`: entry (i, j) encloses sum_k a_ik b_kj for every pair of
    /// members A, B.
    ///
    /// # Panics
    /// If `self.cols() != o.rows()`.
    fn mul(self, o: &IMat) -> IMat {
        assert_eq!(self.cols, o.rows, "IMat mul: inner dimensions differ");
        IMat::from_fn(self.rows, o.cols, |i, j| {
            (0..self.cols).map(|k| self.get(i, k) * o.get(k, j)).sum()
        })
    }
}

/// A dense rows x cols f64 matrix, row-major, for approximate values.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Mat {
    /// The rows x cols zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Mat {
        Mat {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The n x n identity.
    pub fn identity(n: usize) -> Mat {
        Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 })
    }

    /// From row-major entries.
    ///
    /// # Panics
    /// If `data.len() != rows * cols`.
    pub fn from_vec(rows: usize, cols: usize, data: Vec<f64>) -> Mat {
        assert_eq!(data.len(), rows * cols, "Mat::from_vec: wrong length");
        Mat { rows, cols, data }
    }

    /// From rows.
    ///
    /// # Panics
    /// If the rows have different lengths.
    pub fn from_rows<R: AsRef<[f64]>>(rows: &[R]) -> Mat {
        let cols = rows.first().map_or(0, |r| r.as_ref().len());
        let mut data = Vec::with_capacity(rows.len() * cols);
        for r in rows {
            assert_eq!(r.as_ref().len(), cols, "Mat::from_rows: ragged rows");
            data.extend_from_slice(r.as_ref());
        }
        Mat {
            rows: rows.len(),
            cols,
            data,
        }
    }

    /// Entry (i, j) = f(i, j).
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> f64) -> Mat {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Mat { rows, cols, data }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The entries, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Entry (i, j).
    ///
    /// # Panics
    /// If (i, j) is out of range.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(i < self.rows && j < self.cols, "Mat::get out of range");
        self.data[i * self.cols + j]
    }

    /// Set entry (i, j).
    ///
    /// # Panics
    /// If (i, j) is out of range.
    pub fn set(&mut self, i: usize, j: usize, x: f64) {
        assert!(i < self.rows && j < self.cols, "Mat::set out of range");
        self.data[i * self.cols + j] = x;
    }

    /// M^T.
    pub fn transpose(&self) -> Mat {
        Mat::from_fn(self.cols, self.rows, |i, j| self.get(j, i))
    }

    /// The product A B in floating point.
    ///
    /// # Panics
    /// If `self.cols() != o.rows()`.
    pub fn matmul(&self, o: &Mat) -> Mat {
        assert_eq!(self.cols, o.rows, "Mat matmul: inner dimensions differ");
        Mat::from_fn(self.rows, o.cols, |i, j| {
            (0..self.cols).map(|k| self.get(i, k) * o.get(k, j)).sum()
        })
    }
}
