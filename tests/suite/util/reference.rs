//! An independent reference for the certificate, written from the paper's definitions
//! without any of the library's shortcuts: the full (q+1)n x (q+1)n blocks of eq. (4) with
//! every component's slope free, T_i^-1 by numerical LU inversion, mu_2 by a dense symmetric
//! eigen-decomposition, ||.||_2 by SVD, and the sup over states by enumerating every vertex
//! of the slope box (all 2^(d n) sign patterns): C2 and C3 are convex in the slopes, so their
//! sups are attained at vertices. Values are f64 (eigen/SVD backward error ~ eps ||A||, so
//! agreement to 1e-9 relative is the expected accuracy for these well-scaled blocks).

use nalgebra::DMatrix;

pub struct Model {
    pub leader: Vec<f64>,
    pub instant: Vec<f64>,
    pub delayed: Vec<f64>,
    pub n: usize,
    pub s_lo: f64,
    pub s_hi: f64,
    pub p: P,
}

#[derive(Clone, Copy, PartialEq)]
pub enum P {
    One,
    Two,
    Inf,
}

pub fn mu(m: &DMatrix<f64>, p: P) -> f64 {
    match p {
        P::Two => {
            let s = (m + m.transpose()) * 0.5;
            s.symmetric_eigenvalues().max()
        }
        P::Inf => (0..m.nrows())
            .map(|i| {
                m[(i, i)]
                    + (0..m.ncols())
                        .filter(|&j| j != i)
                        .map(|j| m[(i, j)].abs())
                        .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max),
        P::One => mu(&m.transpose(), P::Inf),
    }
}

pub fn norm(m: &DMatrix<f64>, p: P) -> f64 {
    match p {
        P::Two => m.clone().svd(false, false).singular_values.max(),
        P::Inf => (0..m.nrows())
            .map(|i| m.row(i).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max),
        P::One => norm(&m.transpose(), P::Inf),
    }
}

impl Model {
    fn q(&self) -> usize {
        self.leader.len() - 1
    }

    /// T_i = [[I, a1 I, 0..], [0, I, a2 I, ..], ...] of size (q+1) n.
    pub fn t(&self, alpha: &[f64]) -> DMatrix<f64> {
        let (q, n) = (self.q(), self.n);
        let mut t = DMatrix::identity((q + 1) * n, (q + 1) * n);
        for k in 0..q {
            for c in 0..n {
                t[(k * n + c, (k + 1) * n + c)] = alpha[k];
            }
        }
        t
    }

    /// A_bar_ii with leader flag and per-neighbour, per-component slopes s[j][c].
    fn a_ii(&self, leader: bool, s: &[Vec<f64>]) -> DMatrix<f64> {
        let (q, n) = (self.q(), self.n);
        let mut a = DMatrix::zeros((q + 1) * n, (q + 1) * n);
        for k in 0..=q {
            for c in 0..n {
                let sum: f64 = s.iter().map(|sj| sj[c]).sum();
                let l = if leader { self.leader[k] } else { 0.0 };
                a[(k * n + c, c)] = -l - self.instant[k] * sum;
                if k < q {
                    a[(k * n + c, (k + 1) * n + c)] = 1.0;
                }
            }
        }
        a
    }

    /// First block column g_k diag(s) of A_bar_ij (g = b) or B_bar_ij (g = c).
    fn col(&self, g: &[f64], s: &[f64]) -> DMatrix<f64> {
        let (q, n) = (self.q(), self.n);
        let mut a = DMatrix::zeros((q + 1) * n, (q + 1) * n);
        for k in 0..=q {
            for c in 0..n {
                a[(k * n + c, c)] = g[k] * s[c];
            }
        }
        a
    }

    /// (sup over states of C2_i, sup of C3_i) for a class, by vertex enumeration.
    pub fn class(&self, alpha: &[f64], leader: bool, d: usize) -> (f64, f64) {
        let t = self.t(alpha);
        let ti = t.clone().try_inverse().expect("T invertible");
        let n = self.n;
        let bits = d * n;
        let (mut c2, mut c3) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for mask in 0u64..(1u64 << bits) {
            let s: Vec<Vec<f64>> = (0..d)
                .map(|j| {
                    (0..n)
                        .map(|c| {
                            if mask >> (j * n + c) & 1 == 1 {
                                self.s_hi
                            } else {
                                self.s_lo
                            }
                        })
                        .collect()
                })
                .collect();
            let mut v2 = mu(&(&t * self.a_ii(leader, &s) * &ti), self.p);
            for sj in &s {
                v2 += norm(&(&t * self.col(&self.instant, sj) * &ti), self.p);
            }
            let sum: Vec<f64> = (0..n)
                .map(|c| -s.iter().map(|sj| sj[c]).sum::<f64>())
                .collect();
            let mut v3 = norm(&(&t * self.col(&self.delayed, &sum) * &ti), self.p);
            for sj in &s {
                v3 += norm(&(&t * self.col(&self.delayed, sj) * &ti), self.p);
            }
            c2 = c2.max(v2);
            c3 = c3.max(v3);
        }
        (c2, c3)
    }

    /// The same sups without enumeration, valid when every instant gain is zero: then
    /// A_bar_ii does not depend on the state, and each term of C3 is a norm of
    /// T (c e_0^T (x) diag(s)) T^-1, which grows with every |s_c|, so all terms peak together
    /// at the slope of largest magnitude.
    pub fn class_fast(&self, alpha: &[f64], leader: bool, d: usize) -> (f64, f64) {
        assert!(self.instant.iter().all(|&b| b == 0.0));
        let t = self.t(alpha);
        let ti = t.clone().try_inverse().expect("T invertible");
        let n = self.n;
        let zero = vec![vec![0.0; n]; d];
        let c2 = mu(&(&t * self.a_ii(leader, &zero) * &ti), self.p);
        let m = self.s_lo.abs().max(self.s_hi.abs());
        let one = norm(&(&t * self.col(&self.delayed, &vec![m; n]) * &ti), self.p);
        let diag = norm(
            &(&t * self.col(&self.delayed, &vec![d as f64 * m; n]) * &ti),
            self.p,
        );
        (c2, diag + d as f64 * one)
    }

    /// (sigma_bar, sigma_under, kappa) over the given classes (leader flag, in-degree).
    pub fn constants(&self, alpha: &[f64], classes: &[(bool, usize)]) -> (f64, f64, f64) {
        self.constants_with(alpha, classes, false)
    }

    /// [`Model::constants`], by vertex enumeration when `enumerate` (always when an instant
    /// gain is nonzero: the shortcut [`Model::class_fast`] assumes none is).
    pub fn constants_with(
        &self,
        alpha: &[f64],
        classes: &[(bool, usize)],
        enumerate: bool,
    ) -> (f64, f64, f64) {
        let fast = !enumerate && self.instant.iter().all(|&b| b == 0.0);
        let (mut c2, mut c3) = (f64::NEG_INFINITY, 0.0_f64);
        for &(l, d) in classes {
            let (a, b) = if fast {
                self.class_fast(alpha, l, d)
            } else {
                self.class(alpha, l, d)
            };
            c2 = c2.max(a);
            c3 = c3.max(b);
        }
        let t = self.t(alpha);
        let ti = t.clone().try_inverse().expect("T invertible");
        (-c2, c3, norm(&t, self.p) * norm(&ti, self.p))
    }
}

/// The positive root of lambda - sb + su e^{lambda tau} = 0 by plain bisection.
pub fn lambda_hat(sb: f64, su: f64, tau: f64) -> f64 {
    let g = |l: f64| l - sb + su * (l * tau).exp();
    let (mut lo, mut hi) = (0.0, sb - su);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if g(m) < 0.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// Brute-force maximisation of `f` over [-b, b]^q: a grid, then successively finer grids
/// around the best point (each level shrinks the window by `levels` factor).
pub fn grid_max(
    q: usize,
    b: f64,
    f: &dyn Fn(&[f64]) -> f64,
    per_dim: usize,
    levels: usize,
) -> (Vec<f64>, f64) {
    let mut center = vec![0.0; q];
    let mut half = b;
    let mut best = (center.clone(), f64::NEG_INFINITY);
    for _ in 0..levels {
        let step = 2.0 * half / (per_dim - 1) as f64;
        let total = per_dim.pow(q as u32);
        for idx in 0..total {
            let mut k = idx;
            let a: Vec<f64> = (0..q)
                .map(|dim| {
                    let i = k % per_dim;
                    k /= per_dim;
                    (center[dim] - half + step * i as f64).clamp(-b, b)
                })
                .collect();
            let v = f(&a);
            if v > best.1 {
                best = (a, v);
            }
        }
        center = best.0.clone();
        half = 2.0 * step;
    }
    // Polish with a compass search (axis and diagonal moves, halving the step): slow but
    // sure on the narrow ridges a grid can straddle.
    let mut step = half;
    let mut dirs: Vec<Vec<f64>> = (0..3usize.pow(q as u32))
        .map(|mut k| {
            (0..q)
                .map(|_| {
                    let d = (k % 3) as f64 - 1.0;
                    k /= 3;
                    d
                })
                .collect()
        })
        .filter(|d: &Vec<f64>| d.iter().any(|&x| x != 0.0))
        .collect();
    // Plus fixed pseudo-random directions (a seeded LCG), which find the way along ridges
    // where the maximum eigenvalue is not smooth.
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    for _ in 0..64 {
        let d: Vec<f64> = (0..q)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect();
        dirs.push(d);
    }
    while step > 1e-10 {
        let mut moved = false;
        for d in &dirs {
            let a: Vec<f64> = best
                .0
                .iter()
                .zip(d)
                .map(|(x, u)| (x + step * u).clamp(-b, b))
                .collect();
            let v = f(&a);
            if v > best.1 {
                best = (a, v);
                moved = true;
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    best
}

/// The seed's delayed gains c_0..c_2.
pub const SEED_DELAYED: [f64; 3] = [0.321, 0.436, 0.213];

/// s* for the seed formation (2-norm): with the delayed gains scaled by s, sigma_under scales
/// by s while sigma_bar does not, so the formation certifies iff s < s* =
/// max_alpha sigma_bar(alpha) / sigma_under_1(alpha), found here by brute force over the
/// circle classes (in-degree 2 and 3, both hearing the leader).
/// Computed once per test binary (several modules compare with it).
pub fn seed_scale_limit() -> f64 {
    static LIMIT: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *LIMIT.get_or_init(seed_scale_limit_by_brute_force)
}

fn seed_scale_limit_by_brute_force() -> f64 {
    let m = Model {
        leader: vec![1.4342, 1.536, 0.4937],
        instant: vec![0.0; 3],
        delayed: SEED_DELAYED.to_vec(),
        n: 2,
        s_lo: 0.0,
        s_hi: 0.1,
        p: P::Two,
    };
    let classes = [(true, 2), (true, 3)];
    let ratio = |a: &[f64]| {
        let (sb, su, _) = m.constants(a, &classes);
        sb / su
    };
    grid_max(2, 10.0, &ratio, 61, 6).1
}
