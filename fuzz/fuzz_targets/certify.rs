//! The certifier on small random specs: every spec either certifies with consistent numbers or
//! is refused for a stated reason; never a panic. Laws checked on every input:
//! - certified means sigma_bar > sigma_under >= 0, with gamma >= kappa / margin and
//!   0 < lambda_hat <= margin, and the explicit per-agent check on the instance certifies too;
//! - the rigorous C2 and C3 are upper bounds of their floating-point approximations.
#![no_main]

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use scalecert::certify::{certify, evaluate, problem, CertifyOptions, Mode};
use scalecert::interval::Interval;
use scalecert::network::Network;
use scalecert::spec::{self, TransformChoice};

const COUPLINGS: [&str; 8] = [
    "x",
    "tanh(0.1*x)",
    "sin(x)",
    "atan(2*x)",
    "x/(1+abs(x))",
    "0.5*x + 0.1*tanh(x)",
    "x^3",
    "exp(x) - 1",
];

#[derive(Arbitrary, Debug)]
struct Small {
    topology: u8,
    size: u8,
    layers: u8,
    leader: [u8; 4],
    instant: [i8; 4],
    delayed: [u8; 4],
    coupling: u8,
    delay: u8,
    norm: u8,
    alphas: [i8; 3],
    coupling_box: u8,
    dimension: bool,
}

/// `[f(v_0), ..., f(v_q)]`.
fn gains<T: Copy>(v: &[T; 4], q: usize, f: impl Fn(T) -> f64) -> String {
    let g: Vec<String> = v[..=q].iter().map(|&x| format!("{}", f(x))).collect();
    format!("[{}]", g.join(", "))
}

fn toml(s: &Small) -> String {
    let q = usize::from(s.layers % 3);
    let n = usize::from(s.size % 6) + 1;
    let topology = match s.topology % 4 {
        0 => format!("kind = \"circles\"\ncircles = {}", n.min(3)),
        1 => format!("kind = \"ring\"\nagents = {}", n + 2),
        2 => format!("kind = \"path\"\nagents = {}", n + 1),
        _ => format!("kind = \"grid\"\nrows = {}\ncols = 2", n.min(3)),
    };
    let norm = ["1", "2", "\"inf\""][usize::from(s.norm % 3)];
    let boxed = if s.coupling_box % 4 == 0 {
        format!(
            "coupling_box = {}\n",
            f64::from(s.coupling_box) / 16.0 + 0.5
        )
    } else {
        String::new()
    };
    let alphas: Vec<String> = s.alphas[..q]
        .iter()
        .map(|&a| format!("{}", f64::from(a) / 16.0))
        .collect();
    format!(
        "name = \"fuzz\"\ndimension = {dim}\n\n[topology]\n{topology}\n\n[protocol]\nlayers = {q}\n\
         delay = {delay}\nleader_gains = {lg}\ninstant_gains = {ig}\ndelayed_gains = {dg}\n\
         coupling = \"{coupling}\"\n\n[certificate]\nnorm = {norm}\ntransform = [{alphas}]\n{boxed}",
        dim = if s.dimension { 2 } else { 1 },
        delay = f64::from(s.delay) / 64.0,
        // Leader gains in [0.25, 8.2), instant in [-2, 2), delayed in [0, 0.5): about one
        // spec in eight certifies, the rest fail C2 or C3 or are refused.
        lg = gains(&s.leader, q, |x| 0.25 + f64::from(x) / 32.0),
        ig = gains(&s.instant, q, |x| f64::from(x) / 64.0),
        dg = gains(&s.delayed, q, |x| f64::from(x) / 512.0),
        coupling = COUPLINGS[usize::from(s.coupling) % COUPLINGS.len()],
        alphas = alphas.join(", "),
    )
}

fuzz_target!(|s: Small| {
    let text = toml(&s);
    let spec = match spec::parse(&text, "fuzz.toml", &[]) {
        Ok(spec) => spec,
        // Refused (e.g. negative gains where they must not be): the message renders.
        Err(d) => {
            let _ = d.render("fuzz.toml", &text);
            return;
        }
    };
    let Ok(net) = Network::build(&spec.topology) else {
        return;
    };
    let opts = CertifyOptions::from_spec(&spec);
    let Ok(cert) = certify(&spec, &net, &opts) else {
        return;
    };
    if cert.certified() {
        assert!(
            cert.sigma_bar > cert.sigma_under && cert.sigma_under >= 0.0,
            "{text}"
        );
        assert!(cert.margin > 0.0, "{text}");
        let gamma = cert.gamma.expect("a certified spec has gamma");
        assert!(
            gamma.is_finite() && gamma * cert.margin >= cert.kappa * (1.0 - 1e-15),
            "{text}"
        );
        let lambda = cert.lambda_hat.expect("a certified spec has lambda_hat");
        assert!(
            lambda > 0.0 && lambda <= cert.margin * (1.0 + 1e-12),
            "{text}"
        );
        let e = cert.explicit.as_ref().expect("the explicit check ran");
        assert!(e.certified, "family certified but instance not: {text}");
    }
    if let (Ok((p, _)), TransformChoice::Fixed(a)) =
        (problem(&spec, &net, opts.norm), &opts.transform)
    {
        let alpha: Vec<Interval> = a.iter().map(|&x| Interval::point(x)).collect();
        if let (Ok(up), Ok(ap)) = (
            evaluate(&p, &alpha, Mode::Upper),
            evaluate(&p, &alpha, Mode::Approx),
        ) {
            let slack = |x: f64| 1e-9 * x.abs().max(1.0);
            assert!(
                up.c2_max() >= ap.c2_max() - slack(ap.c2_max()),
                "C2 below its approximation: {text}"
            );
            assert!(
                up.c3_max() >= ap.c3_max() - slack(ap.c3_max()),
                "C3 below its approximation: {text}"
            );
        }
    }
});
