//! Independent references for the measure tests: double-double arithmetic (about 106 bits) and
//! a cyclic Jacobi eigenvalue algorithm run in it. Nothing here calls scalecert's code, so the
//! library is checked against a second algorithm at about 1e-30 relative accuracy.

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// hi + lo with |lo| <= ulp(hi) / 2.
#[derive(Clone, Copy, Debug)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bp = s - a;
    (s, (a - (s - bp)) + (b - bp))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
    fn norm(hi: f64, lo: f64) -> Dd {
        let (h, l) = quick_two_sum(hi, lo);
        Dd { hi: h, lo: l }
    }
    pub fn abs(self) -> Dd {
        if self.hi < 0.0 {
            -self
        } else {
            self
        }
    }
    /// Newton correction of the f64 square root: s + (a - s^2) / (2 s).
    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let s = self.hi.sqrt();
        let r = self - Dd::from(s) * Dd::from(s);
        Dd::norm(s, r.hi / (2.0 * s))
    }
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    pub fn max(self, o: Dd) -> Dd {
        if self.cmp_dd(o) == Ordering::Less {
            o
        } else {
            self
        }
    }
    pub fn cmp_dd(self, o: Dd) -> Ordering {
        let d = self - o;
        d.hi.partial_cmp(&0.0).expect("no NaN in references")
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        Dd::norm(s, e + f)
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = self.hi * b.hi;
        let e = self.hi.mul_add(b.hi, -p) + (self.hi * b.lo + self.lo * b.hi);
        Dd::norm(p, e)
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - Dd::from(q1) * b;
        let q2 = r.hi / b.hi;
        let r = r - Dd::from(q2) * b;
        let q3 = r.hi / b.hi;
        Dd::norm(q1, q2) + Dd::from(q3)
    }
}

/// All eigenvalues of the symmetric n x n matrix `a` (row-major, full storage) by cyclic
/// Jacobi in double-double, iterated until the off-diagonal mass is below 1e-64 of the total.
pub fn jacobi_eigenvalues(mut a: Vec<Dd>, n: usize) -> Vec<Dd> {
    let frob2 = a.iter().fold(Dd::ZERO, |s, &x| s + x * x);
    for _ in 0..100 {
        let mut off = Dd::ZERO;
        for p in 0..n {
            for q in p + 1..n {
                off = off + a[p * n + q] * a[p * n + q];
            }
        }
        if off.hi <= 1e-64 * frob2.hi {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq.hi == 0.0 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (Dd::from(2.0) * apq);
                let one = Dd::from(1.0);
                let t = if theta.hi.abs() > 1e100 {
                    Dd::from(0.5) / theta
                } else {
                    let sgn = if theta.hi < 0.0 { -1.0 } else { 1.0 };
                    Dd::from(sgn) / (theta.abs() + (theta * theta + one).sqrt())
                };
                let c = one / (t * t + one).sqrt();
                let s = t * c;
                // Full rotation A <- J^T A J on rows/columns p, q (exact orthogonality is not
                // needed beyond dd accuracy: c^2 + s^2 = 1 to about 1e-32).
                for k in 0..n {
                    let akp = a[k * n + p];
                    let akq = a[k * n + q];
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let apk = a[p * n + k];
                    let aqk = a[q * n + k];
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[i * n + i]).collect()
}

pub fn dd_max(v: &[Dd]) -> Dd {
    v.iter().copied().reduce(Dd::max).expect("non-empty")
}

/// mu_2(M) = lambda_max((M + M^T) / 2) in double-double (M square, row-major).
pub fn ref_mu2(m: &[f64], n: usize) -> Dd {
    let s: Vec<Dd> = (0..n * n)
        .map(|t| {
            let (i, j) = (t / n, t % n);
            (Dd::from(m[i * n + j]) + Dd::from(m[j * n + i])) * Dd::from(0.5)
        })
        .collect();
    dd_max(&jacobi_eigenvalues(s, n))
}

/// ||M||_2 = sqrt(lambda_max(M^T M)) in double-double (M is r x c, row-major).
pub fn ref_norm2(m: &[f64], r: usize, c: usize) -> Dd {
    let g: Vec<Dd> = (0..c * c)
        .map(|t| {
            let (a, b) = (t / c, t % c);
            (0..r).fold(Dd::ZERO, |s, k| {
                s + Dd::from(m[k * c + a]) * Dd::from(m[k * c + b])
            })
        })
        .collect();
    let lam = dd_max(&jacobi_eigenvalues(g, c));
    if lam.hi <= 0.0 {
        Dd::ZERO
    } else {
        lam.sqrt()
    }
}

/// mu_inf(M) (or mu_1 with `transpose`) in double-double from the closed form.
pub fn ref_mu_row(m: &[f64], n: usize, transpose: bool) -> Dd {
    let get = |i: usize, j: usize| {
        if transpose {
            m[j * n + i]
        } else {
            m[i * n + j]
        }
    };
    let rows: Vec<Dd> = (0..n)
        .map(|i| {
            (0..n).fold(Dd::from(get(i, i)), |s, j| {
                if j == i {
                    s
                } else {
                    s + Dd::from(get(i, j).abs())
                }
            })
        })
        .collect();
    dd_max(&rows)
}

/// ||M||_inf (or ||M||_1 with `transpose`) in double-double (M is r x c).
pub fn ref_norm_row(m: &[f64], r: usize, c: usize, transpose: bool) -> Dd {
    let sums: Vec<Dd> = if transpose {
        (0..c)
            .map(|j| (0..r).fold(Dd::ZERO, |s, i| s + Dd::from(m[i * c + j].abs())))
            .collect()
    } else {
        (0..r)
            .map(|i| (0..c).fold(Dd::ZERO, |s, j| s + Dd::from(m[i * c + j].abs())))
            .collect()
    };
    dd_max(&sums)
}

/// Whether the f64 `x` is >= the double-double `r` (to within `slack` >= 0).
pub fn ge(x: f64, r: Dd, slack: f64) -> bool {
    (Dd::from(x) - r).hi >= -slack
}

/// x - r as an f64.
pub fn diff(x: f64, r: Dd) -> f64 {
    (Dd::from(x) - r).to_f64()
}
