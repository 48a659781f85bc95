//! The weights eta of the composite norm max_i |T x_i|_p / eta_i (`certificate.weights`)
//! against values computed here without the library: the closed forms of C2_i and C3_i of a
//! three-agent network with n = 1 and psi = k x (q = 0 and q = 1), a brute-force search over
//! log eta for `"auto"`, the Hopfield chain's row sums weighed by the certificate's own eta,
//! and dense nalgebra blocks at sampled slopes for random graphs and random eta; bad input and
//! the other commands in [`inputs`].
//!
//! Tolerances, argued once here and referred to below:
//! - `SAFE` = 1e-13 relative (to 1 + |value|): the references are f64 evaluations of closed
//!   forms (a handful of roundings, ~1e-16 each) with the eta as doubles, while the
//!   certificate encloses the eta as written (1.3 lies between two doubles: its ratio bounds
//!   differ by ~2e-16) and rounds outwards; a bound on the wrong side by more than a thousand
//!   times that is a bug, not rounding.
//! - `TIGHT` = 1e-11 relative: the verified eigenvalue bounds of mu_2 shift by ~1e-14 of the
//!   matrix norm; the rigorous bounds must be within that of the exact values.
//! - The brute-force optimum over log eta is found by a grid refined around its best point
//!   down to a spacing of 1e-14: the margin is concave in log eta with gradient O(10) here,
//!   so the refined grid is within ~1e-12 of the supremum; auto's exact method stops its
//!   bisections at 1e-10 relative: `BRUTE` = 1e-7 absolute.

use crate::util::check_cases;
use nalgebra::{DMatrix, SymmetricEigen};
use proptest::prelude::*;
use scalecert::certify::{certify, Certificate, CertifyOptions};
use scalecert::network::Network;
use scalecert::spec::{self, Override, Spec, TransformChoice};

mod inputs;

const SAFE: f64 = 1e-13;
const TIGHT: f64 = 1e-11;
const BRUTE: f64 = 1e-7;

// ---------------------------------------------------------------------------------------
// The three-agent network and its closed forms
// ---------------------------------------------------------------------------------------

/// Agent 0 hears 2, agent 1 hears 0, agent 2 hears 1 and 0 (strongly connected), with the
/// weights w; only agent 0 hears the leader.
const EDGES: [(usize, usize, f64); 4] = [(1, 0, 2.0), (2, 1, 0.5), (0, 2, 1.0), (2, 0, 1.25)];
const LEADER: [bool; 3] = [true, false, false];
/// psi(x) = K x.
const K: f64 = 0.5;
const A: [f64; 2] = [2.0, 0.5];
const B: [f64; 2] = [1.0, 0.25];
const C: [f64; 2] = [0.125, 0.03125];

/// The spec of the network with q layers, the norm, the transform and `weights`.
fn three_text(q: usize, norm: &str, transform: &str, weights: &str) -> String {
    let edges: Vec<String> = EDGES
        .iter()
        .map(|e| format!("[{}, {}]", e.0, e.1))
        .collect();
    let w: Vec<String> = EDGES.iter().map(|e| format!("{:?}", e.2)).collect();
    let gains = |g: [f64; 2]| {
        format!(
            "[{}]",
            g[..=q]
                .iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    format!(
        "name = \"three\"\ndimension = 1\n\n[topology]\nkind = \"edges\"\nagents = 3\nedges = [{}]\nweights = [{}]\nleader = [0]\n\n[protocol]\nlayers = {q}\ndelay = 0.1\nleader_gains = {}\ninstant_gains = {}\ndelayed_gains = {}\ncoupling = \"{K:?}*x\"\n\n[certificate]\nnorm = {norm}\ntransform = {transform}\nweights = {weights}\n",
        edges.join(", "),
        w.join(", "),
        gains(A),
        gains(B),
        gains(C),
    )
}

/// The spec text parsed (origin `three.toml`), its network and its certificate.
fn certify_src(src: &str, sets: &[&str]) -> (Spec, Network, Certificate) {
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    let spec = spec::parse(src, "three.toml", &ov)
        .unwrap_or_else(|d| panic!("{}", d.render("three.toml", src)));
    let net = Network::build(&spec.topology).expect("network builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify");
    (spec, net, cert)
}

/// (C2_i, C3_i) of every agent of the three-agent network at transform alpha (q = 1) or
/// T = 1 (q = 0), eta as doubles, p = 2 (q = 1; for q = 0 every p gives the same 1 x 1
/// blocks). With S_i = K sum_j w_ij and T = [[1, alpha], [0, 1]]:
/// A_ii = [[-(a_0 l_i + b_0 S_i), 1], [-(a_1 l_i + b_1 S_i), 0]], mu_2 of T A_ii T^-1 is the
/// larger eigenvalue of its symmetric part (closed form for 2 x 2), and the link blocks are
/// rank one: ||T b e_0^T T^-1||_2 = |T b|_2 |e_0^T T^-1|_2 = |(b_0 + alpha b_1, b_1)| |(1, -alpha)|.
fn closed_form(q: usize, alpha: f64, eta: &[f64]) -> Vec<(f64, f64)> {
    let s_sum = |i: usize| K * EDGES.iter().filter(|e| e.0 == i).map(|e| e.2).sum::<f64>();
    let ratio_sum = |i: usize| {
        EDGES
            .iter()
            .filter(|e| e.0 == i)
            .map(|e| eta[e.1] / eta[i] * (K * e.2).abs())
            .sum::<f64>()
    };
    (0..3)
        .map(|i| {
            let l = if LEADER[i] { 1.0 } else { 0.0 };
            let s = s_sum(i);
            if q == 0 {
                let c2 = -(A[0] * l + B[0] * s) + B[0] * ratio_sum(i);
                let c3 = C[0] * (s.abs() + ratio_sum(i));
                return (c2, c3);
            }
            let (a11, a12) = (-(A[0] * l + B[0] * s), 1.0);
            let (a21, a22) = (-(A[1] * l + B[1] * s), 0.0);
            // P = T A T^-1 with T = [[1, alpha], [0, 1]], T^-1 = [[1, -alpha], [0, 1]].
            let (m11, m12) = (a11 + alpha * a21, a12 + alpha * a22);
            let (m21, m22) = (a21, a22);
            let p11 = m11;
            let p12 = -alpha * m11 + m12;
            let p21 = m21;
            let p22 = -alpha * m21 + m22;
            let off = 0.5 * (p12 + p21);
            let mu = 0.5 * (p11 + p22) + ((0.5 * (p11 - p22)).powi(2) + off * off).sqrt();
            let row = (1.0 + alpha * alpha).sqrt();
            let beta = (B[0] + alpha * B[1]).hypot(B[1]) * row;
            let gamma = (C[0] + alpha * C[1]).hypot(C[1]) * row;
            (mu + beta * ratio_sum(i), gamma * (s.abs() + ratio_sum(i)))
        })
        .collect()
}

/// ||T||_2 ||T^-1||_2 for T = [[1, alpha], [0, 1]]: both have the singular value
/// (|alpha| + sqrt(alpha^2 + 4)) / 2 as their largest.
fn kappa_t(alpha: f64) -> f64 {
    let s = 0.5 * (alpha.abs() + (alpha * alpha + 4.0).sqrt());
    s * s
}

#[track_caller]
fn assert_upper(what: &str, got: f64, exact: f64) {
    let scale = 1.0 + exact.abs();
    assert!(
        got >= exact - SAFE * scale,
        "{what}: bound {got} below the exact {exact}"
    );
    assert!(
        got <= exact + TIGHT * scale,
        "{what}: bound {got} not within {TIGHT:e} of {exact}"
    );
}

/// The margin -(max_i C2_i + max(max_i C3_i, 0)) of the closed forms at eta.
fn margin_of(rows: &[(f64, f64)]) -> f64 {
    let c2 = rows.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let c3 = rows.iter().map(|r| r.1).fold(0.0, f64::max);
    -(c2 + c3)
}

// ---------------------------------------------------------------------------------------
// 1. A given eta: closed forms
// ---------------------------------------------------------------------------------------

fn check_given(q: usize, norm: &str, alpha: f64) {
    let transform = if q == 0 {
        "\"auto\"".to_string()
    } else {
        format!("[{alpha:?}]")
    };
    let eta = [1.0, 1.3, 2.7];
    let src = three_text(q, norm, &transform, "[1.0, 1.3, 2.7]");
    let (_, _, cert) = certify_src(&src, &[]);
    let rows = closed_form(q, alpha, &eta);
    // Every agent has its own row here (distinct S_i): each class is one agent.
    assert_eq!(cert.classes.len(), 3, "{:?}", cert.classes);
    for c in &cert.classes {
        let i = c.first_agent.expect("an agent");
        assert_upper(&format!("C2_{i}"), c.c2, rows[i].0);
        assert_upper(&format!("C3_{i}"), c.c3, rows[i].1);
    }
    let c2 = rows.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let c3 = rows.iter().map(|r| r.1).fold(0.0, f64::max);
    assert_upper("-sigma_bar", -cert.sigma_bar, c2);
    assert_upper("sigma_under", cert.sigma_under, c3);
    assert!(cert.margin <= -(c2 + c3) + SAFE * (1.0 + c2.abs() + c3.abs()));
    // kappa = ||T|| ||T^-1|| (max eta / min eta), the spread 2.7 rounded up.
    let kappa = if q == 0 { 1.0 } else { kappa_t(alpha) } * 2.7;
    assert_upper("kappa", cert.kappa, kappa);
    let e = cert.eta.as_ref().expect("the certificate says which eta");
    assert_eq!(e.kind, "given");
    assert!(!e.uniform);
    assert!(e.spread >= 2.7 && e.spread <= 2.7 * (1.0 + 4.0 * f64::EPSILON));
    assert!(!cert.uniform_in_n);
}

#[test]
fn given_eta_matches_the_closed_form_without_layers() {
    check_given(0, "1", 0.0);
}

#[test]
fn given_eta_matches_the_closed_form_with_one_layer() {
    check_given(1, "2", 0.75);
}

// ---------------------------------------------------------------------------------------
// 2. "auto" against a brute-force search over log eta
// ---------------------------------------------------------------------------------------

/// The largest margin over eta = (1, e^u1, e^u2): a 41 x 41 grid on [-4, 4]^2, refined 45
/// times around its best point (each time the spacing halves, over +-20 spacings). The margin
/// is concave in u (each C2_i, C3_i is convex in u) and piecewise smooth: its maximum may be
/// a corner where several C2_i meet, and on a narrow ridge the best grid point can lie a few
/// spacings from it, which a window of +-10 old spacings still holds.
fn brute_force(q: usize, alpha: f64) -> f64 {
    let f = |u: [f64; 2]| margin_of(&closed_form(q, alpha, &[1.0, u[0].exp(), u[1].exp()]));
    let (mut centre, mut h) = ([0.0, 0.0], 0.2);
    let mut best = f64::NEG_INFINITY;
    for _ in 0..45 {
        let mut arg = centre;
        for a in -20..=20 {
            for b in -20..=20 {
                let u = [centre[0] + a as f64 * h, centre[1] + b as f64 * h];
                let v = f(u);
                if v > best {
                    best = v;
                    arg = u;
                }
            }
        }
        centre = arg;
        h /= 2.0;
    }
    best
}

#[test]
fn auto_reaches_the_brute_force_optimum_at_its_transform() {
    for (q, norm, transform, alpha) in [(0, "\"inf\"", "\"auto\"", 0.0), (1, "2", "[0.75]", 0.75)] {
        let src = three_text(q, norm, transform, "\"auto\"");
        let (_, _, cert) = certify_src(&src, &["certificate.objective=\"margin\""]);
        let e = cert.eta.as_ref().expect("auto says what it did");
        let auto = e.auto.as_ref().expect("auto on an explicit network");
        let eta = e.eta.as_ref().expect("the eta it chose").values.clone();
        let at = auto
            .optimised_at
            .clone()
            .expect("eta optimised at a transform");
        assert_eq!(at, cert.transform, "a fixed transform: eta optimised at it");
        let best = brute_force(q, alpha);
        let uniform = margin_of(&closed_form(q, alpha, &[1.0; 3]));
        assert!(best > uniform + 0.01, "eta helps here: {best} vs {uniform}");
        let sup = auto.margin_sup.expect("the step's supremum");
        assert!(
            (sup - best).abs() <= BRUTE,
            "q = {q}: auto's sup {sup} vs brute force {best}"
        );
        // The certified margin is rigorous, so never above the optimum; the margin
        // objective keeps the first back-off (1e-3 of the gain over eta = 1).
        assert!(
            cert.margin <= best + SAFE * (1.0 + best.abs()),
            "{} above {best}",
            cert.margin
        );
        let floor = best - 1e-3 * (best - uniform) - BRUTE;
        assert!(
            cert.margin >= floor,
            "q = {q}: margin {} below {floor}",
            cert.margin
        );
        // And it is the closed form's margin at the eta it reports, rounded down.
        let at_eta = margin_of(&closed_form(q, alpha, &eta));
        assert!(cert.margin <= at_eta + SAFE * (1.0 + at_eta.abs()));
        assert!(cert.margin >= at_eta - TIGHT * (1.0 + at_eta.abs()));
        // Without layers eta turns a failing margin (-1/4) into a certificate; with the
        // layer at this transform C2 stays positive, and the comparison above is what counts.
        assert_eq!(cert.certified(), q == 0, "q = {q}: {:?}", cert.verdict);
        assert_eq!(auto.rounds, 1);
        assert!((auto.uniform_margin - uniform).abs() <= TIGHT * (1.0 + uniform.abs()));
    }
}

// ---------------------------------------------------------------------------------------
// 3. Where eta = 1 fails and "auto" certifies
// ---------------------------------------------------------------------------------------

/// A directed chain 0 <- 1 <- 2 <- 3 with only agent 0 hearing the leader: with eta = 1 an
/// agent's instant link cancels the damping it brings (C2_i >= 0 at every transform);
/// eta growing down the chain certifies it.
const CHAIN: &str = "name = \"chain\"\ndimension = 1\n\n[topology]\nkind = \"edges\"\nagents = 4\nedges = [[1, 0], [2, 1], [3, 2]]\nweights = [2.0, 2.0, 2.0]\nleader = [0]\n\n[protocol]\nlayers = 1\ndelay = 0.1\nleader_gains = [2.0, 0.5]\ninstant_gains = [1.0, 0.25]\ndelayed_gains = [0.125, 0.0625]\ncoupling = \"0.5*x\"\n\n[certificate]\nnorm = 2\n";

#[test]
fn a_chain_uniform_eta_cannot_certify_is_certified_by_auto_with_kappa_times_the_spread() {
    let (spec, net, uniform) = certify_src(CHAIN, &[]);
    assert!(!uniform.certified(), "eta = 1: {:?}", uniform.verdict);
    assert!(uniform.eta.is_none());
    let (_, _, auto) = certify_src(CHAIN, &["certificate.weights=\"auto\""]);
    assert!(auto.certified(), "{:?}", auto.verdict);
    let e = auto.eta.as_ref().expect("auto");
    assert!(!e.uniform && e.spread > 1.0);
    // kappa at the certificate's transform with eta = 1, from a certificate with that
    // transform fixed: kappa_eta = kappa_T * spread, rounded up once.
    let mut opts = CertifyOptions::from_spec(&spec);
    opts.transform = TransformChoice::Fixed(auto.transform.clone());
    let at_t = certify(&spec, &net, &opts).expect("certify");
    let product = at_t.kappa * e.spread;
    assert!(auto.kappa >= product, "{} below {product}", auto.kappa);
    assert!(auto.kappa <= product * (1.0 + 2.0 * f64::EPSILON));
    // And kappa_T is the closed form's.
    assert_upper("kappa_T", at_t.kappa, kappa_t(auto.transform[0]));
    let gamma = auto.gamma.expect("certified");
    assert!(gamma >= auto.kappa / auto.margin);
    // The human output says what the weighted norm means.
    let text = auto.render(&TransformChoice::Auto);
    assert!(
        text.contains("this is NOT non-amplification in the plain norm"),
        "{text}"
    );
    assert!(text.contains("max eta / min eta"), "{text}");
}

/// examples/hopfield-chain-growing.toml (c = 25 below the row sums 30, eta = 1 fails C3)
/// with "auto": C2_i = -25 and C3_i = 15 (eta_{i-1} + eta_{i-2}) / eta_i (q = 0, p = inf,
/// tanh' <= 1, neighbour form), computed here from the eta the certificate reports.
#[test]
fn the_growing_hopfield_chain_certifies_with_auto_eta_and_its_row_sums() {
    let (_, _, cert) = crate::util::certified(
        "examples/hopfield-chain-growing.toml",
        &["certificate.weights=\"auto\""],
    );
    assert!(cert.certified(), "{:?}", cert.verdict);
    let eta = cert
        .eta
        .as_ref()
        .and_then(|e| e.eta.as_ref())
        .expect("an eta")
        .values
        .clone();
    assert_eq!(eta.len(), 50);
    let mut c3 = 15.0 * eta[0] / eta[1];
    for i in 2..50 {
        c3 = c3.max(15.0 * (eta[i - 1] + eta[i - 2]) / eta[i]);
    }
    assert_upper("sigma_under", cert.sigma_under, c3);
    assert_upper("-sigma_bar", -cert.sigma_bar, -25.0);
    let max = eta.iter().copied().fold(0.0, f64::max);
    let min = eta.iter().copied().fold(f64::INFINITY, f64::min);
    assert_upper("kappa", cert.kappa, max / min);
}

// ---------------------------------------------------------------------------------------
// 4. Random graphs and random eta: sampled conditions below the certified bounds
// ---------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
struct Case {
    agents: usize,
    /// (i, j, w_ij), i hears j.
    edges: Vec<(usize, usize, f64)>,
    leader: Vec<bool>,
    /// eta_i with three decimals, as the spec writes them.
    eta: Vec<f64>,
    alpha: f64,
    /// Slopes in [0, 1] (tanh') per edge, per sample.
    samples: Vec<Vec<f64>>,
}

fn case() -> impl Strategy<Value = Case> {
    (2usize..=4)
        .prop_flat_map(|n| {
            let pairs: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .collect();
            let m = pairs.len();
            (
                Just(n),
                Just(pairs),
                prop::collection::vec((any::<bool>(), -2.0f64..2.0), m),
                prop::collection::vec(any::<bool>(), n),
                prop::collection::vec(0.2f64..5.0, n),
                -2.0f64..2.0,
                prop::collection::vec(prop::collection::vec(0.0f64..1.0, m), 6),
            )
        })
        .prop_map(|(agents, pairs, picks, leader, eta, alpha, raw)| {
            let kept: Vec<usize> = (0..pairs.len())
                .filter(|&k| picks[k].0 && picks[k].1.abs() > 0.05)
                .collect();
            let edges: Vec<(usize, usize, f64)> = kept
                .iter()
                .map(|&k| (pairs[k].0, pairs[k].1, (picks[k].1 * 100.0).round() / 100.0))
                .collect();
            // The corners (every slope 0 or 1) and the random slopes, per kept edge.
            let mut samples: Vec<Vec<f64>> = vec![vec![0.0; kept.len()], vec![1.0; kept.len()]];
            samples.extend(raw.iter().map(|s| kept.iter().map(|&k| s[k]).collect()));
            Case {
                agents,
                edges,
                leader,
                eta: eta.iter().map(|e| (e * 1000.0).round() / 1000.0).collect(),
                alpha: (alpha * 100.0).round() / 100.0,
                samples,
            }
        })
}

fn case_text(c: &Case) -> String {
    let list = |v: Vec<String>| v.join(", ");
    let leaders: Vec<String> = (0..c.agents)
        .filter(|&i| c.leader[i])
        .map(|i| i.to_string())
        .collect();
    format!(
        "name = \"random\"\ndimension = 1\n\n[topology]\nkind = \"edges\"\nagents = {}\nedges = [{}]\nweights = [{}]\nleader = [{}]\n\n[protocol]\nlayers = 1\ndelay = 0.1\nleader_gains = [2.0, 0.5]\ninstant_gains = [1.0, 0.25]\ndelayed_gains = [0.3, 0.1]\ncoupling = \"tanh(x)\"\n\n[certificate]\nnorm = 2\ntransform = [{:?}]\nweights = [{}]\n",
        c.agents,
        list(c.edges.iter().map(|e| format!("[{}, {}]", e.0, e.1)).collect()),
        list(c.edges.iter().map(|e| format!("{:?}", e.2)).collect()),
        list(leaders),
        c.alpha,
        list(c.eta.iter().map(|e| format!("{e:?}")).collect()),
    )
}

/// mu_2 and ||.||_2 by nalgebra (eigenvalues of the symmetric part, singular values).
fn mu2(m: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new((m + m.transpose()) * 0.5)
        .eigenvalues
        .max()
}
fn norm2(m: &DMatrix<f64>) -> f64 {
    m.clone().svd(false, false).singular_values.max()
}

/// max_i C2_i and max_i C3_i at the slopes `s` (one per edge), from the dense blocks of the
/// model with q = 1, n = 1: A_ii = J + (-a l_i - b S_i) e_0^T, A_ij = b w_ij s_ij e_0^T,
/// B_ii = -c S_i e_0^T, B_ij = c w_ij s_ij e_0^T, S_i = sum_j w_ij s_ij, each off-diagonal
/// norm weighed by eta_j / eta_i.
fn sampled(c: &Case, s: &[f64]) -> (f64, f64) {
    let t = DMatrix::from_row_slice(2, 2, &[1.0, c.alpha, 0.0, 1.0]);
    let ti = t.clone().try_inverse().expect("T invertible");
    let col = |g: [f64; 2], x: f64| DMatrix::from_row_slice(2, 2, &[g[0] * x, 0.0, g[1] * x, 0.0]);
    let (a, b, d) = ([2.0, 0.5], [1.0, 0.25], [0.3, 0.1]);
    let (mut c2, mut c3) = (f64::NEG_INFINITY, 0.0f64);
    for i in 0..c.agents {
        let links: Vec<(usize, f64)> = c
            .edges
            .iter()
            .zip(s)
            .filter(|(e, _)| e.0 == i)
            .map(|(e, &sl)| (e.1, e.2 * sl))
            .collect();
        let big_s: f64 = links.iter().map(|l| l.1).sum();
        let l = if c.leader[i] { 1.0 } else { 0.0 };
        let mut aii = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        aii -= col(a, l) + col(b, big_s);
        let mut row2 = mu2(&(&t * &aii * &ti));
        let mut row3 = norm2(&(&t * col(d, big_s) * &ti));
        for &(j, ws) in &links {
            let r = c.eta[j] / c.eta[i];
            row2 += r * norm2(&(&t * col(b, ws) * &ti));
            row3 += r * norm2(&(&t * col(d, ws) * &ti));
        }
        c2 = c2.max(row2);
        c3 = c3.max(row3);
    }
    (c2, c3)
}

#[test]
fn sampled_weighted_conditions_never_exceed_the_certified_bounds() {
    check_cases(
        "sampled_weighted_conditions_never_exceed_the_certified_bounds",
        48,
        &[("sampled C2, C3 <= certified", 40)],
        case(),
        |tally, c| {
            if c.edges.is_empty() {
                tally.outside("sampled C2, C3 <= certified");
                return Ok(());
            }
            let src = case_text(&c);
            let Ok(spec) = spec::parse(&src, "random.toml", &[]) else {
                tally.outside("sampled C2, C3 <= certified");
                return Ok(());
            };
            let net = Network::build(&spec.topology).expect("network builds");
            let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify");
            for s in &c.samples {
                let (c2, c3) = sampled(&c, s);
                let scale = 1.0 + c2.abs() + c3.abs();
                prop_assert!(
                    c2 <= -cert.sigma_bar + SAFE * scale,
                    "C2 {c2} above {} at {s:?}",
                    -cert.sigma_bar
                );
                prop_assert!(
                    c3 <= cert.sigma_under + SAFE * scale,
                    "C3 {c3} above {} at {s:?}",
                    cert.sigma_under
                );
            }
            tally.checked("sampled C2, C3 <= certified");
            Ok(())
        },
    );
}
