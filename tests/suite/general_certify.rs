//! Certificates of general networks (custom dynamics, weights, the neighbour form; DESIGN.md,
//! "General networks: spec version 2 additions") against values computed here without the
//! library: closed forms (the Hopfield chain's row sums, the FHN equilibrium's cubic by
//! Cardano), independent algorithms (a fixed-point iteration for the Hopfield equilibrium,
//! dense Jacobian blocks of Proposition 1 written from the model's equations with nalgebra's
//! eigenvalues and singular values, vertex enumeration, dense sampling), and the seed path
//! (an unweighted edge list) against a weight matrix of ones.
//!
//! Tolerances, argued once here and referred to below:
//! - Exact inputs (integer weights and gains, tanh' <= 1): the rigorous bounds are the exact
//!   values rounded outwards, so within a few ulps: `ULPS` = 8 eps relative.
//! - Dense f64 references (eigenvalues, SVD of 6 x 6 blocks of entries <= 10): backward stable
//!   to ~1e-15 of the norm; the library's verified bounds add a shift of about 1e-14 of the
//!   norm and the decimal inputs' enclosures ~1e-16. Safe side checked to 1e-13 relative
//!   (the reference's own error, a hundred times over), agreement to 1e-11 relative.
//! - lambda_hat is the root of g(lambda) = lambda - sigma_bar + sigma_under e^{tau lambda},
//!   whose slope is at least 1, so an error of g of size e moves the root by at most e:
//!   with sigma_bar, sigma_under exact to ulps, the reported lower bound must lie within
//!   1e-9 relative (the certifier's lower root is a bracketing bound, not a last-ulp root).

use crate::util::{certified, load};
use nalgebra::{DMatrix, SymmetricEigen};
use scalecert::certify::{certify, Certificate, CertifyOptions, Condition, Verdict};
use scalecert::network::Network;
use scalecert::spec::{self, LeaderLinks, Override, Spec};

const ULPS: f64 = 8.0 * f64::EPSILON;

// ---------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------

/// `src` written as `spec.toml` (with `files` beside it) in a temporary directory, parsed
/// with `sets`, its network and its certificate with the spec's own options.
fn certify_text(src: &str, files: &[(&str, &str)], sets: &[&str]) -> (Spec, Network, Certificate) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("spec.toml");
    std::fs::write(&path, src).expect("write spec");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    let origin = path.to_str().expect("utf-8 path");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    let spec =
        spec::parse(src, origin, &ov).unwrap_or_else(|d| panic!("{}", d.render(origin, src)));
    let net = Network::build(&spec.topology).expect("network builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify");
    (spec, net, cert)
}

fn example_text(name: &str) -> String {
    std::fs::read_to_string(crate::util::repo().join("examples").join(name)).expect("example")
}

/// `src` with its line starting with `prefix` replaced by `line` (exactly one such line).
fn replace_line(src: &str, prefix: &str, line: &str) -> String {
    assert_eq!(
        src.lines().filter(|l| l.starts_with(prefix)).count(),
        1,
        "one line starting with {prefix}"
    );
    src.lines()
        .map(|l| {
            if l.starts_with(prefix) {
                format!("{line}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

/// The positive root of g(lambda) = lambda - sb + su e^{tau lambda} = 0 (sb > su >= 0) by
/// bisection to adjacent doubles: g rises strictly, g(0) = su - sb < 0 and
/// g(sb) = su e^{tau sb} >= 0.
fn lambda_root(sb: f64, su: f64, tau: f64) -> f64 {
    let g = |l: f64| l - sb + su * (tau * l).exp();
    let (mut lo, mut hi) = (0.0, sb);
    assert!(g(lo) < 0.0 && g(hi) >= 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// mu_p of a square matrix: p = 1 column-wise, p = inf row-wise, p = 2 the largest
/// eigenvalue of the symmetric part.
fn mu(a: &DMatrix<f64>, p: u8) -> f64 {
    let n = a.nrows();
    match p {
        1 => (0..n)
            .map(|j| {
                a[(j, j)]
                    + (0..n)
                        .filter(|&i| i != j)
                        .map(|i| a[(i, j)].abs())
                        .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max),
        2 => {
            let s = (a + a.transpose()) * 0.5;
            SymmetricEigen::new(s).eigenvalues.max()
        }
        _ => (0..n)
            .map(|i| {
                a[(i, i)]
                    + (0..n)
                        .filter(|&j| j != i)
                        .map(|j| a[(i, j)].abs())
                        .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// ||A||_p: p = 1 the largest column sum, p = inf the largest row sum, p = 2 the largest
/// singular value.
fn norm(a: &DMatrix<f64>, p: u8) -> f64 {
    let (r, c) = a.shape();
    match p {
        1 => (0..c)
            .map(|j| (0..r).map(|i| a[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max),
        2 => a.clone().svd(false, false).singular_values.max(),
        _ => (0..r)
            .map(|i| (0..c).map(|j| a[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max),
    }
}

/// T_i = upper bidiagonal, ones on the diagonal, alpha above, Kronecker I_n; and its inverse
/// by nalgebra's LU (not the library's closed form).
fn transform(alpha: &[f64], n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let q1 = alpha.len() + 1;
    let mut t = DMatrix::<f64>::identity(q1 * n, q1 * n);
    for (k, &a) in alpha.iter().enumerate() {
        for c in 0..n {
            t[(k * n + c, (k + 1) * n + c)] = a;
        }
    }
    let ti = t.clone().try_inverse().expect("T invertible");
    (t, ti)
}

#[track_caller]
fn assert_rel(what: &str, got: f64, want: f64, rel: f64) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: {got} vs {want} (relative {:e} > {rel:e})",
        (got - want).abs() / want.abs()
    );
}

// ---------------------------------------------------------------------------------------
// 1. The Hopfield chain: closed forms
// ---------------------------------------------------------------------------------------

/// Neuron i hears i-1 and i-2 (neuron 1 only 0), in the example's order.
fn chain_edges(agents: usize) -> Vec<(usize, usize)> {
    let mut e = vec![(1, 0)];
    for i in 2..agents {
        e.push((i, i - 1));
        e.push((i, i - 2));
    }
    e
}

/// examples/hopfield-chain.toml with the weights `w` (one per edge of [`chain_edges`]),
/// the parameter line `params` and the norm `norm`.
fn chain_text(w: &[f64], params: &str, norm: &str) -> String {
    let src = example_text("hopfield-chain.toml");
    let edges = chain_edges(50);
    assert_eq!(w.len(), edges.len());
    let edge_list: Vec<String> = edges.iter().map(|(i, j)| format!("[{i}, {j}]")).collect();
    let weights: Vec<String> = w.iter().map(|x| format!("{x:?}")).collect();
    let src = replace_line(
        &src,
        "edges = ",
        &format!("edges = [{}]", edge_list.join(", ")),
    );
    let src = replace_line(
        &src,
        "weights = ",
        &format!("weights = [{}]", weights.join(", ")),
    );
    let src = replace_line(&src, "parameters = ", &format!("parameters = {params}"));
    replace_line(&src, "norm = ", &format!("norm = \"{norm}\""))
}

/// max_i sum_j |w_ij| (rows) of the chain, with tanh' <= 1: the exact C3 of a q = 0
/// neighbour-form network with delayed gain 1 (every p: the blocks are 1 x 1).
fn chain_row_sums(w: &[f64]) -> Vec<f64> {
    let mut rows = vec![0.0; 50];
    for (&(i, _), &x) in chain_edges(50).iter().zip(w) {
        rows[i] += x.abs();
    }
    rows
}

/// sigma_bar, sigma_under, margin, kappa, gamma and lambda_hat of a certified q = 0
/// chain against sb = min c_i and su = max row sum (exact), tau = 0.2.
fn check_chain(cert: &Certificate, sb: f64, su: f64) {
    assert!(cert.certified(), "{:?}", cert.verdict);
    assert!(cert.transform.is_empty(), "q = 0 has no transform");
    // Safe side, then within a few ulps.
    assert!(
        cert.sigma_bar <= sb,
        "sigma_bar {} above {sb}",
        cert.sigma_bar
    );
    assert!(
        cert.sigma_under >= su,
        "sigma_under {} below {su}",
        cert.sigma_under
    );
    assert_rel("sigma_bar", cert.sigma_bar, sb, ULPS);
    assert_rel("sigma_under", cert.sigma_under, su, ULPS);
    assert!(cert.margin <= sb - su);
    assert_rel("margin", cert.margin, sb - su, ULPS * (sb + su) / (sb - su));
    // T = 1: kappa = 1 exactly.
    assert_rel("kappa", cert.kappa, 1.0, ULPS);
    let gamma = cert.gamma.expect("gamma of a certificate");
    assert!(gamma >= 1.0 / (sb - su));
    assert_rel(
        "gamma",
        gamma,
        1.0 / (sb - su),
        ULPS * (sb + su) / (sb - su),
    );
    let want = lambda_root(sb, su, 0.2);
    let got = cert.lambda_hat.expect("lambda_hat of a certificate");
    // A lower bound (to the bisection's last ulp), within 1e-9 relative.
    assert!(
        got <= want * (1.0 + 4.0 * f64::EPSILON),
        "lambda_hat {got} above {want}"
    );
    assert_rel("lambda_hat", got, want, 1e-9);
}

#[test]
fn hopfield_chain_sigma_bar_is_c_and_sigma_under_the_row_sum() {
    let (spec, _, cert) = certified("examples/hopfield-chain.toml", &[]);
    // The file is what the closed forms assume: the chain, 15 on every edge, c = 32, u = 0.5.
    let want = chain_text(&[15.0; 97], "{ c = 32.0, u = 0.5 }", "inf");
    let mine = spec::parse(&want, "examples/hopfield-chain.toml", &[]).expect("parses");
    assert_eq!(
        mine.topology, spec.topology,
        "the example is the chain written here"
    );
    assert_eq!(mine.agent, spec.agent);
    assert_eq!(mine.protocol.leader_gains, spec.protocol.leader_gains);
    assert_eq!(mine.protocol.delayed_gains, spec.protocol.delayed_gains);
    assert_eq!(mine.protocol.instant_gains, spec.protocol.instant_gains);
    assert_eq!(mine.protocol.layers, 0);
    assert_eq!(mine.protocol.delayed_gains, vec![1.0]);
    assert!((spec.tau_max_upper() - 0.2).abs() < 1e-15);
    // C2_i = -c (no instant gains, the neighbour form has no S_i): sigma_bar = 32;
    // C3_i = 1 * sum_j 15 * sup tanh' = 30 for every neuron from 2 on.
    check_chain(&cert, 32.0, 30.0);
    assert_eq!(cert.c3.worst_agent, Some(2), "the first neuron hearing two");
}

#[test]
fn hopfield_chain_with_c_below_the_row_sum_fails_c3() {
    let (_, _, cert) = certified("examples/hopfield-chain-growing.toml", &[]);
    match &cert.verdict {
        Verdict::NotCertified { failing } => {
            assert_eq!(failing.condition, Condition::C3);
            assert_eq!(failing.agent, Some(2));
            assert_rel("amount", failing.amount, 5.0, ULPS);
        }
        v => panic!("not certified on C3 expected, got {v:?}"),
    }
    assert!(cert.sigma_bar <= 25.0);
    assert_rel("sigma_bar", cert.sigma_bar, 25.0, ULPS);
    assert!(cert.sigma_under >= 30.0);
    assert_rel("sigma_under", cert.sigma_under, 30.0, ULPS);
    assert!(cert.c2.holds && !cert.c3.holds);
    assert!(cert.gamma.is_none() && cert.lambda_hat.is_none());
}

#[test]
fn hopfield_chain_per_agent_c_gives_the_smallest_c() {
    // c_i between 34 and 37, except neuron 37 at 31.5: sigma_bar = 31.5 there.
    let mut c: Vec<f64> = (0..50)
        .map(|i| 34.0 + 0.25 * ((i * 7) % 13) as f64)
        .collect();
    c[37] = 31.5;
    let list: Vec<String> = c.iter().map(|x| format!("{x:?}")).collect();
    let src = chain_text(
        &[15.0; 97],
        &format!("{{ c = [{}], u = 0.5 }}", list.join(", ")),
        "inf",
    );
    let (_, _, cert) = certify_text(&src, &[], &[]);
    let min_c = c.iter().copied().fold(f64::INFINITY, f64::min);
    assert_rel("min c", min_c, 31.5, 0.0);
    check_chain(&cert, min_c, 30.0);
    assert_eq!(
        cert.c2.worst_agent,
        Some(37),
        "the neuron with the smallest c"
    );
}

#[test]
fn hopfield_chain_negative_weights_count_by_magnitude() {
    // Neuron 1 hears 0 with -14; from neuron 2 on, +15 from i-1 and -14 from i-2: the
    // absolute row sum is 29 (a signed sum would give 1).
    let w: Vec<f64> = (0..97)
        .map(|e| if e % 2 == 1 { 15.0 } else { -14.0 })
        .collect();
    let rows = chain_row_sums(&w);
    assert_rel("row sum", rows[2], 29.0, 0.0);
    let src = chain_text(&w, "{ c = 32.0, u = 0.5 }", "inf");
    let (_, _, cert) = certify_text(&src, &[], &[]);
    check_chain(&cert, 32.0, 29.0);
    let eq = equilibrium_of(&cert);
    assert!(eq.verified);
}

#[test]
fn hopfield_chain_norm_one_still_takes_row_sums() {
    // With n = 1 and q = 0 every block is 1 x 1, so ||T_i B_ij T_j^-1||_p = |w_ij| s for
    // every p: C3_i = sum_j |w_ij| for p = 1 as for p = inf, the row sums (agent i's own
    // links), not the column sums. Weights 10 + i/4 on neuron i's links make the two differ:
    // the largest row sum is 2 (10 + 49/4) = 44.5 (neuron 49), the largest column sum
    // 10 + 48/4 + 10 + 49/4 = 44.25 (neuron 47, heard by 48 and 49).
    let w: Vec<f64> = chain_edges(50)
        .iter()
        .map(|&(i, _)| 10.0 + i as f64 / 4.0)
        .collect();
    let rows = chain_row_sums(&w);
    let row_max = rows.iter().copied().fold(0.0, f64::max);
    let mut cols = vec![0.0f64; 50];
    for (&(_, j), &x) in chain_edges(50).iter().zip(&w) {
        cols[j] += x.abs();
    }
    let col_max = cols.iter().copied().fold(0.0, f64::max);
    assert_rel("row max", row_max, 44.5, 0.0);
    assert_rel("column max", col_max, 44.25, 0.0);
    for norm in ["1", "inf", "2"] {
        let src = chain_text(&w, "{ c = 46.0, u = 0.5 }", norm);
        let (_, _, cert) = certify_text(&src, &[], &[]);
        check_chain(&cert, 46.0, row_max);
        assert_eq!(cert.c3.worst_agent, Some(49), "norm {norm}");
    }
}

// ---------------------------------------------------------------------------------------
// 2. Equilibria
// ---------------------------------------------------------------------------------------

fn equilibrium_of(cert: &Certificate) -> scalecert::equilibrium::Equilibrium {
    cert.general
        .as_ref()
        .and_then(|g| g.equilibrium.clone())
        .expect("a general certificate with an equilibrium")
}

#[test]
fn hopfield_equilibrium_matches_a_fixed_point_iteration() {
    let (_, _, cert) = certified("examples/hopfield-chain.toml", &[]);
    let eq = equilibrium_of(&cert);
    assert!(eq.verified, "{:?}", eq.failure);
    assert!(eq.error.is_finite() && eq.error < eq.radius);
    // x = (W tanh(x) + u) / c, Jacobi iteration from 0: W is strictly lower triangular, so
    // the iteration is exact after 50 sweeps (nilpotent); 200 sweeps leave it at its f64
    // fixed point. Its own error: each x_i carries ~3 eps |W tanh(x) + u| <= 3 eps 30.5
    // of rounding, propagated down the chain with factor sum_j |w_ij| / c = 30/32 < 1, so
    // at most 3 eps 30.5 / 32 / (1 - 30/32) ~ 2e-14 absolute. The certifier's x lies within
    // `error` of the true equilibrium.
    let edges = chain_edges(50);
    let mut x = vec![0.0f64; 50];
    for _ in 0..200 {
        let mut next = vec![0.5; 50];
        for &(i, j) in &edges {
            next[i] += 15.0 * x[j].tanh();
        }
        for v in &mut next {
            *v /= 32.0;
        }
        x = next;
    }
    assert_eq!(eq.x.len(), 50);
    let tol = eq.error + 2e-14;
    for (i, (&got, &want)) in eq.x.iter().zip(&x).enumerate() {
        assert!(
            (got - want).abs() <= tol,
            "x_{i}: {got} vs {want} (tol {tol:e})"
        );
    }
    // Not a trivial agreement: the equilibrium grows down the chain.
    assert!(
        (x[0] - 0.5 / 32.0).abs() < 1e-17 && x[49] > 10.0 * x[0],
        "{x:?}"
    );
}

#[test]
fn fhn_equilibrium_is_the_root_of_the_cubic() {
    let (spec, _, cert) = certified("examples/fhn-ring.toml", &[]);
    let (i_ext, a, b) = (0.5, 0.7, 0.8);
    let c = spec.agent.custom().expect("custom agents");
    let value = |name: &str| {
        c.parameters
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.values.of(0))
            .expect("parameter")
    };
    assert_rel("I", value("I"), i_ext, 0.0);
    assert_rel("a", value("a"), a, 0.0);
    assert_rel("b", value("b"), b, 0.0);
    // The couplings tanh(x_j - x_i) vanish when all agents agree and the leader term pulls
    // to the resting state, so every agent sits at f's own zero: w = (v + a) / b and
    // v - v^3/3 - (v + a)/b + I = 0, i.e. v^3 + p v + q = 0 with p = 3 (1/b - 1) > 0 (one
    // real root) and q = 3 (a/b - I). Cardano: v = cbrt(-q/2 + sqrt(D)) + cbrt(-q/2 - sqrt(D)),
    // D = q^2/4 + p^3/27. Its rounding: the cancellation in -q/2 + sqrt(D) (0.58 - 0.56)
    // costs ~40 eps relative of a term 0.014, a third of that after cbrt: < 1e-15 absolute.
    let p = 3.0 * (1.0 / b - 1.0);
    let q = 3.0 * (a / b - i_ext);
    let d = q * q / 4.0 + p * p * p / 27.0;
    let v: f64 = (-q / 2.0 + d.sqrt()).cbrt() + (-q / 2.0 - d.sqrt()).cbrt();
    let w = (v + a) / b;
    assert!(
        (v - v.powi(3) / 3.0 - w + i_ext).abs() < 1e-14,
        "the cubic's root"
    );
    let eq = equilibrium_of(&cert);
    assert!(eq.verified, "{:?}", eq.failure);
    assert_eq!(eq.x.len(), 40);
    let tol = eq.error + 1e-14;
    for agent in 0..20 {
        let (gv, gw) = (eq.x[2 * agent], eq.x[2 * agent + 1]);
        assert!((gv - v).abs() <= tol, "v of agent {agent}: {gv} vs {v}");
        assert!((gw - w).abs() <= tol, "w of agent {agent}: {gw} vs {w}");
    }
}

// ---------------------------------------------------------------------------------------
// 3. The FHN ring: sampled C2, closed-form C3
// ---------------------------------------------------------------------------------------

#[test]
fn fhn_ring_c2_is_the_sampled_sup_over_the_state_box_and_c3_the_slope_sums() {
    let (spec, net, cert) = certified("examples/fhn-ring.toml", &[]);
    assert!(cert.certified() && cert.local);
    let (b, eps, a0, c0, boxr) = (0.8, 0.08, 3.0, 0.2, 1.0);
    assert_eq!(spec.protocol.leader_gains, vec![a0]);
    assert_eq!(spec.protocol.delayed_gains, vec![c0]);
    assert_eq!(spec.agent.custom().and_then(|c| c.state_box), Some(boxr));
    assert!(spec.protocol.instant_gains.iter().all(|&g| g == 0.0));
    assert!((0..20).all(|i| net.hears_leader(i)));
    let v_star = equilibrium_of(&cert).x[0];
    assert!(
        v_star - boxr < 0.0 && 0.0 < v_star + boxr,
        "the sup of 1 - v^2 is inside"
    );
    // q = 0, T = 1, no instant gains: C2_i = sup mu_2(D(v) - a0 I) over the box, with
    // D(v) = [[1 - v^2, -1], [eps, -eps b]], the Jacobian of f; for a symmetric 2 x 2
    // [[p, r], [r, s]] the largest eigenvalue is (p + s)/2 + sqrt(((p - s)/2)^2 + r^2).
    // Sampling gives a lower bound of the sup. 200001 samples over [v* - 1, v* + 1],
    // step h = 1e-5: the sup of 1 - v^2 (at v = 0, inside) is missed by at most (h/2)^2
    // = 2.5e-11, and the eigenvalue is 1-Lipschitz in that entry, so the certifier's
    // -sigma_bar, an upper bound of the true sup, lies within 2.5e-11 + its own rounding
    // (~1e-15) above the sampled value: 1e-10.
    let lmax = |v: f64| {
        let (p, s, r) = (1.0 - v * v - a0, -eps * b - a0, (eps - 1.0) / 2.0);
        (p + s) / 2.0 + (((p - s) / 2.0).powi(2) + r * r).sqrt()
    };
    let samples = 200_000;
    let sampled = (0..=samples)
        .map(|k| v_star - boxr + 2.0 * boxr * k as f64 / samples as f64)
        .map(lmax)
        .fold(f64::NEG_INFINITY, f64::max);
    let c2 = -cert.sigma_bar;
    assert!(c2 >= sampled - 1e-12, "C2 {c2} below the sampled {sampled}");
    assert!(c2 <= sampled + 1e-10, "C2 {c2} vs sampled {sampled}");
    // C3_i = c0 (|S_i| + sum_j |s_j|): the argument x_j - x_i of each link ranges over
    // [-2 box, 2 box] = [-2, 2] in each component, where tanh' = sech^2 takes [sech^2 2, 1]
    // (even, decreasing in |x|); two links of weight 1: C3 = 0.2 (2 + 2) = 0.8.
    let s_max = (0..=4000)
        .map(|k| -2.0 + 4.0 * k as f64 / 4000.0)
        .map(|x: f64| 1.0 / x.cosh().powi(2))
        .fold(0.0, f64::max);
    let c3 = c0 * (2.0 * s_max + 2.0 * s_max);
    assert!(
        cert.sigma_under >= c3,
        "sigma_under {} below {c3}",
        cert.sigma_under
    );
    assert_rel("sigma_under", cert.sigma_under, c3, ULPS);
}

// ---------------------------------------------------------------------------------------
// 4. The weighted formation: per-agent dense blocks at the certificate's transform
// ---------------------------------------------------------------------------------------

/// The weight matrix of examples/weighted-w.csv, read here with `split(',')`.
fn weight_csv() -> Vec<Vec<f64>> {
    example_text("weighted-w.csv")
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|f| f.trim().parse().expect("number"))
                .collect()
        })
        .collect()
}

/// max_i C2_i and max_i C3_i of hand-position agents (f_i = v_l drops out), every agent
/// hearing the leader, difference form, slopes s in [0, s_hi], at the transform `alpha`,
/// from the model's equations: in z_i = (e_i, r_{i,1}, .., r_{i,q}), each block n x n,
/// block row k of z_i' holds h_k + h_k^tau + r_{i,k+1}, whose Jacobian in e_i is
/// -a_k I - b_k S_i (S_i = sum_j w_ij diag(s_ij)), in e_j is b_k w_ij diag(s_ij), and the
/// delayed parts -c_k S_i, c_k w_ij diag(s_ij). The sup over slopes: mu_p is convex and
/// the matrix affine in S_i, so over the box of S_i it is attained at one of its 2^n
/// vertices (enumerated); the norms of the off-diagonal blocks grow with |s|, so they
/// take s = s_hi; like the certifier, the diagonal and off-diagonal slopes are taken at
/// their worst separately.
fn formation_reference(
    w: &[Vec<f64>],
    gains: (&[f64], &[f64], &[f64]),
    n: usize,
    s_hi: f64,
    alpha: &[f64],
    p: u8,
) -> (f64, f64) {
    let (lead, inst, del) = gains;
    let q1 = lead.len();
    let (t, ti) = transform(alpha, n);
    let dim = q1 * n;
    // Block (k, 0) of a (q+1)n x (q+1)n matrix set to g_k M.
    let column = |g: &[f64], m: &DMatrix<f64>| {
        let mut out = DMatrix::<f64>::zeros(dim, dim);
        for k in 0..q1 {
            for r in 0..n {
                for c in 0..n {
                    out[(k * n + r, c)] += g[k] * m[(r, c)];
                }
            }
        }
        out
    };
    let eye = DMatrix::<f64>::identity(n, n);
    let mut c2_max = f64::NEG_INFINITY;
    let mut c3_max = f64::NEG_INFINITY;
    for row in w {
        let w_sum: f64 = row.iter().map(|x| x.abs()).sum();
        let mut shift = DMatrix::<f64>::zeros(dim, dim);
        for k in 0..q1 - 1 {
            for c in 0..n {
                shift[(k * n + c, (k + 1) * n + c)] = 1.0;
            }
        }
        let neg_lead: Vec<f64> = lead.iter().map(|g| -g).collect();
        let neg_inst: Vec<f64> = inst.iter().map(|g| -g).collect();
        let neg_del: Vec<f64> = del.iter().map(|g| -g).collect();
        let mut mu_sup = f64::NEG_INFINITY;
        let mut delayed_self = 0.0f64;
        for mask in 0..(1usize << n) {
            let s_i = DMatrix::<f64>::from_fn(n, n, |r, c| {
                if r == c && mask >> r & 1 == 1 {
                    s_hi * w_sum
                } else {
                    0.0
                }
            });
            let a_ii = &shift + column(&neg_lead, &eye) + column(&neg_inst, &s_i);
            mu_sup = mu_sup.max(mu(&(&t * a_ii * &ti), p));
            let b_ii = column(&neg_del, &s_i);
            delayed_self = delayed_self.max(norm(&(&t * b_ii * &ti), p));
        }
        let mut off = 0.0;
        let mut delayed_off = 0.0;
        for &wij in row.iter().filter(|&&x| x != 0.0) {
            let s = &eye * (wij * s_hi);
            off += norm(&(&t * column(inst, &s) * &ti), p);
            delayed_off += norm(&(&t * column(del, &s) * &ti), p);
        }
        c2_max = c2_max.max(mu_sup + off);
        c3_max = c3_max.max(delayed_self + delayed_off);
    }
    (c2_max, c3_max)
}

const SEED_LEADER: [f64; 3] = [1.4342, 1.536, 0.4937];
const SEED_DELAYED: [f64; 3] = [0.321, 0.436, 0.213];

/// Safe side to 1e-13 and agreement to 1e-11 relative (argued at the top).
#[track_caller]
fn check_against(cert: &Certificate, c2: f64, c3: f64) {
    assert!(
        cert.sigma_bar <= -c2 + 1e-13 * c2.abs(),
        "sigma_bar {} above {}",
        cert.sigma_bar,
        -c2
    );
    assert!(
        cert.sigma_under >= c3 - 1e-13 * c3,
        "sigma_under {} below {c3}",
        cert.sigma_under
    );
    assert_rel("sigma_bar", cert.sigma_bar, -c2, 1e-11);
    assert_rel("sigma_under", cert.sigma_under, c3, 1e-11);
}

#[test]
fn weighted_formation_matches_dense_blocks_at_its_transform() {
    let (spec, net, cert) = certified("examples/weighted.toml", &[]);
    assert!(cert.certified(), "{:?}", cert.verdict);
    assert_eq!(spec.topology.leader, LeaderLinks::All);
    assert_eq!(spec.protocol.leader_gains, SEED_LEADER.to_vec());
    assert_eq!(spec.protocol.delayed_gains, SEED_DELAYED.to_vec());
    assert!(spec.protocol.instant_gains.iter().all(|&g| g == 0.0));
    assert_eq!(cert.slopes, (0.0, 0.1), "tanh(0.1 x)");
    let w = weight_csv();
    assert_eq!((w.len(), net.agents()), (30, 30));
    assert_eq!(cert.transform.len(), 2);
    let (c2, c3) = formation_reference(
        &w,
        (&SEED_LEADER, &[0.0; 3], &SEED_DELAYED),
        2,
        0.1,
        &cert.transform,
        2,
    );
    check_against(&cert, c2, c3);
}

#[test]
fn weighted_formation_with_instant_gains_and_every_norm_matches_dense_blocks() {
    // Instant gains make A_bar_ii depend on S_i (vertex enumeration) and add the off-diagonal
    // blocks to C2; the transform is fixed so all three norms are compared at one point.
    let inst = [0.05, 0.02, 0.01];
    let alpha = [-0.6, -1.5];
    let w = weight_csv();
    for (p, name) in [(1u8, "1"), (2, "2"), (0, "inf")] {
        let (_, _, cert) = certified(
            "examples/weighted.toml",
            &[
                "protocol.instant_gains=[0.05, 0.02, 0.01]",
                "certificate.transform=[-0.6, -1.5]",
                &format!("certificate.norm=\"{name}\""),
            ],
        );
        assert_eq!(cert.transform, alpha.to_vec());
        let (c2, c3) =
            formation_reference(&w, (&SEED_LEADER, &inst, &SEED_DELAYED), 2, 0.1, &alpha, p);
        check_against(&cert, c2, c3);
    }
}

#[test]
fn a_weight_matrix_of_ones_certifies_as_the_unweighted_edge_list() {
    // Two algorithms: the general per-agent rows (weights present) and the seed's classes
    // (an unweighted edge list of hand-position agents), at one fixed transform. Both are
    // rigorous bounds of the same exact numbers, so they agree to their rounding: 1e-12.
    let w = weight_csv();
    let ones: String = w
        .iter()
        .map(|row| {
            let f: Vec<&str> = row
                .iter()
                .map(|&x| if x != 0.0 { "1" } else { "0" })
                .collect();
            f.join(",") + "\n"
        })
        .collect();
    let mut edges = Vec::new();
    for (i, row) in w.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            if x != 0.0 {
                edges.push(format!("[{i}, {j}]"));
            }
        }
    }
    let src = example_text("weighted.toml");
    let sets = ["certificate.transform=[-0.6, -1.5]"];
    let (_, _, by_matrix) = certify_text(&src, &[("weighted-w.csv", &ones)], &sets);
    let list = replace_line(
        &src,
        "weights = ",
        &format!("edges = [{}]", edges.join(", ")),
    );
    let (spec, net, by_list) = certify_text(&list, &[], &sets);
    assert!(
        !scalecert::certify::is_general(&spec, &net),
        "the seed path"
    );
    assert!(by_matrix.general.is_some(), "the general path");
    assert_rel("sigma_bar", by_matrix.sigma_bar, by_list.sigma_bar, 1e-12);
    assert_rel(
        "sigma_under",
        by_matrix.sigma_under,
        by_list.sigma_under,
        1e-12,
    );
    assert_rel("kappa", by_matrix.kappa, by_list.kappa, 1e-12);
    // And both against the dense reference with unit weights.
    let unit: Vec<Vec<f64>> = w
        .iter()
        .map(|r| {
            r.iter()
                .map(|&x| if x != 0.0 { 1.0 } else { 0.0 })
                .collect()
        })
        .collect();
    let (c2, c3) = formation_reference(
        &unit,
        (&SEED_LEADER, &[0.0; 3], &SEED_DELAYED),
        2,
        0.1,
        &[-0.6, -1.5],
        2,
    );
    check_against(&by_list, c2, c3);
    check_against(&by_matrix, c2, c3);
}

#[test]
fn the_weighted_example_loads_as_the_binary_loads_it() {
    // `load` resolves the CSV relative to the spec, as the CLI does.
    let spec = load("examples/weighted.toml", &[]);
    assert!(spec.topology.weights.is_some());
}

// ---------------------------------------------------------------------------------------
// 5. Brute force: sampled C2_i(s), C3_i(s) never above the certified sup
// ---------------------------------------------------------------------------------------

use proptest::prelude::*;

/// A small weighted network of custom scalar agents f(x) = -c x + 0.5 sin x (D in
/// [-c - 0.5, -c + 0.5]), q = 1, psi = tanh(k x), a fixed transform alpha.
#[derive(Clone, Debug)]
struct Small {
    agents: usize,
    /// (i, j, w_ij), i hears j.
    edges: Vec<(usize, usize, f64)>,
    leaders: Vec<bool>,
    c: f64,
    lead: [f64; 2],
    inst: [f64; 2],
    del: [f64; 2],
    k: f64,
    alpha: f64,
    neighbour: bool,
    /// The norm: 1, 2, or 0 for inf (as [`mu`] and [`norm`] take it).
    p: u8,
}

fn small() -> impl Strategy<Value = Small> {
    let quarter = |lo: i32, hi: i32| (lo..=hi).prop_map(|v| v as f64 / 4.0);
    (2usize..=5)
        .prop_flat_map(move |n| {
            (
                Just(n),
                proptest::collection::vec(
                    (0..n, 0..n, prop_oneof![quarter(-8, -1), quarter(1, 8)]),
                    1..=2 * n,
                ),
                proptest::collection::vec(any::<bool>(), n),
                quarter(2, 16),
                [quarter(0, 8), quarter(0, 8)],
                [quarter(-2, 2), quarter(-2, 2)],
                [quarter(-4, 4), quarter(-4, 4)],
                quarter(1, 6),
                quarter(-6, 6),
                any::<bool>(),
                prop_oneof![Just(1u8), Just(2u8), Just(0u8)],
            )
        })
        .prop_map(
            |(agents, raw, leaders, c, lead, inst, del, k, alpha, neighbour, p)| {
                let mut edges: Vec<(usize, usize, f64)> = Vec::new();
                for (i, j, w) in raw {
                    if i != j && !edges.iter().any(|e| (e.0, e.1) == (i, j)) {
                        edges.push((i, j, w));
                    }
                }
                if edges.is_empty() {
                    edges.push((1, 0, 1.0));
                }
                Small {
                    agents,
                    edges,
                    leaders,
                    c,
                    lead,
                    inst,
                    del,
                    k,
                    alpha,
                    neighbour,
                    p,
                }
            },
        )
}

impl Small {
    fn text(&self) -> String {
        let edges: Vec<String> = self
            .edges
            .iter()
            .map(|e| format!("[{}, {}]", e.0, e.1))
            .collect();
        let weights: Vec<String> = self.edges.iter().map(|e| format!("{:?}", e.2)).collect();
        let leaders: Vec<String> = (0..self.agents)
            .filter(|&i| self.leaders[i])
            .map(|i| i.to_string())
            .collect();
        let leader = if leaders.is_empty() {
            "\"none\"".to_string()
        } else {
            format!("[{}]", leaders.join(", "))
        };
        let norm = match self.p {
            1 => "1",
            2 => "2",
            _ => "inf",
        };
        format!(
            r#"name = "small"
dimension = 1

[topology]
kind = "edges"
agents = {agents}
edges = [{edges}]
weights = [{weights}]
leader = {leader}

[agent]
model = "custom"
dynamics = ["-c*x1 + 0.5*sin(x1)"]
parameters = {{ c = {c:?} }}
desired = "zero"

[protocol]
layers = 1
delay = 0.1
leader_gains = [{l0:?}, {l1:?}]
instant_gains = [{b0:?}, {b1:?}]
delayed_gains = [{c0:?}, {c1:?}]
coupling = "tanh({k:?}*x)"
coupling_form = "{form}"

[certificate]
norm = "{norm}"
transform = [{alpha:?}]
"#,
            agents = self.agents,
            edges = edges.join(", "),
            weights = weights.join(", "),
            c = self.c,
            l0 = self.lead[0],
            l1 = self.lead[1],
            b0 = self.inst[0],
            b1 = self.inst[1],
            c0 = self.del[0],
            c1 = self.del[1],
            k = self.k,
            alpha = self.alpha,
            form = if self.neighbour {
                "neighbour"
            } else {
                "difference"
            },
        )
    }

    /// C2_i and C3_i at one point: f'(x_i) = d, slopes s (instant) and sd (delayed) per
    /// edge, as dense 2 x 2 blocks written from the model's equations (z_i = (x_i, r_i)):
    /// h_k = a_k l_i (..- x_i) + b_k sum_j w_ij psi(arg_ij), arg_ij = x_j - x_i or x_j.
    fn at(&self, i: usize, d: f64, s: &[f64], sd: &[f64]) -> (f64, f64) {
        let (t, ti) = transform(&[self.alpha], 1);
        let l = if self.leaders[i] { 1.0 } else { 0.0 };
        let diff = if self.neighbour { 0.0 } else { 1.0 };
        let mut a_ii = DMatrix::<f64>::zeros(2, 2);
        a_ii[(0, 0)] = d - self.lead[0] * l;
        a_ii[(0, 1)] = 1.0;
        a_ii[(1, 0)] = -self.lead[1] * l;
        let mut b_ii = DMatrix::<f64>::zeros(2, 2);
        let mut off = 0.0;
        let mut delayed = 0.0;
        for (e, &(ii, _, w)) in self.edges.iter().enumerate() {
            if ii != i {
                continue;
            }
            for k in 0..2 {
                a_ii[(k, 0)] -= diff * self.inst[k] * w * s[e];
                b_ii[(k, 0)] -= diff * self.del[k] * w * sd[e];
            }
            let mut a_ij = DMatrix::<f64>::zeros(2, 2);
            let mut b_ij = DMatrix::<f64>::zeros(2, 2);
            for k in 0..2 {
                a_ij[(k, 0)] = self.inst[k] * w * s[e];
                b_ij[(k, 0)] = self.del[k] * w * sd[e];
            }
            off += norm(&(&t * a_ij * &ti), self.p);
            delayed += norm(&(&t * b_ij * &ti), self.p);
        }
        (
            mu(&(&t * a_ii * &ti), self.p) + off,
            norm(&(&t * b_ii * &ti), self.p) + delayed,
        )
    }
}

#[test]
fn sampled_rows_never_exceed_the_certified_sup() {
    // For each network: 200 random points (f'(x) at a random x, independent random slopes
    // for the instant and the delayed couplings in [0, k]) for every agent; C2_i and C3_i
    // there are values the certified sup bounds from above, to the f64 rounding of these
    // 2 x 2 products (entries <= 20, ~1e-14): 1e-12.
    use rand_like::Lcg;
    crate::util::check_cases(
        "sampled_rows_never_exceed_the_certified_sup",
        24,
        &[("c2 and c3 bound every sample", 20)],
        small(),
        |tally, case| {
            let (_, _, cert) = certify_text(&case.text(), &[], &[]);
            prop_assert_eq!(&cert.transform, &vec![case.alpha]);
            let (c2, c3) = (cert.c2.value, cert.c3.value);
            let mut rng = Lcg(case.edges.len() as u64 * 7919 + case.agents as u64);
            for _ in 0..200 {
                let s: Vec<f64> = case.edges.iter().map(|_| case.k * rng.unit()).collect();
                let sd: Vec<f64> = case.edges.iter().map(|_| case.k * rng.unit()).collect();
                for i in 0..case.agents {
                    let x = 20.0 * rng.unit() - 10.0;
                    let d = -case.c + 0.5 * x.cos();
                    let (a, b) = case.at(i, d, &s, &sd);
                    prop_assert!(
                        a <= c2 + 1e-12,
                        "C2_{} = {} above {} ({:?})",
                        i,
                        a,
                        c2,
                        case
                    );
                    prop_assert!(
                        b <= c3 + 1e-12,
                        "C3_{} = {} above {} ({:?})",
                        i,
                        b,
                        c3,
                        case
                    );
                }
            }
            // The extreme slopes (0 and k everywhere) are samples too.
            for &v in &[0.0, case.k] {
                let s = vec![v; case.edges.len()];
                for i in 0..case.agents {
                    let (a, b) = case.at(i, -case.c + 0.5, &s, &s);
                    prop_assert!(a <= c2 + 1e-12 && b <= c3 + 1e-12);
                }
            }
            tally.checked("c2 and c3 bound every sample");
            Ok(())
        },
    );
}

/// A seeded linear congruential generator for the samples inside one proptest case (the
/// case itself comes from proptest's fixed seed).
mod rand_like {
    pub struct Lcg(pub u64);
    impl Lcg {
        /// Uniform in [0, 1].
        pub fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}
