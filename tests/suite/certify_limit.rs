//! The transform search near the certifiability limit: with the seed's delayed gains scaled
//! by s, sigma_under scales by s while sigma_bar does not, so transforms certify iff
//! s < s*(alpha) = sigma_bar(alpha) / sigma_under_1(alpha), and the formation is certifiable
//! iff s < s* = max_alpha s*(alpha). s* comes from the independent reference's brute force.
//! At 0.1% below s* the set of certifying transforms is a small island (its margin is about
//! 1e-3 sigma_under); the search must find it. At 0.1% above, it must prove that none exists.

use crate::util::reference::{seed_scale_limit, SEED_DELAYED as C};
use scalecert::certify::{certify, CertifyOptions, Verdict};
use scalecert::network::Network;
use scalecert::spec::{self, Override};

fn certify_scaled(s: f64) -> scalecert::certify::Certificate {
    let src = std::fs::read_to_string("examples/seed.toml").unwrap();
    let gains = format!(
        "protocol.delayed_gains=[{}, {}, {}]",
        s * C[0],
        s * C[1],
        s * C[2]
    );
    let ov: Vec<Override> = [gains.as_str(), "certificate.objective=\"margin\""]
        .iter()
        .map(|x| x.parse().unwrap())
        .collect();
    let spec = spec::parse(&src, "seed.toml", &ov).unwrap();
    let net = Network::build(&spec.topology).unwrap();
    certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap()
}

#[test]
fn a_formation_within_a_tenth_of_a_percent_of_its_limit_is_found_both_ways() {
    let s_star = seed_scale_limit();
    assert!(s_star > 1.5 && s_star < 3.0, "s* = {s_star}");

    let below = certify_scaled(s_star * (1.0 - 1e-3));
    assert!(
        below.certified(),
        "0.1% below the limit: {:?}",
        below.verdict
    );
    assert!(below.margin > 0.0 && below.margin < 2e-3 * below.sigma_under);

    let above = certify_scaled(s_star * (1.0 + 1e-3));
    assert!(
        matches!(above.verdict, Verdict::NotCertified { .. }),
        "{:?}",
        above.verdict
    );
    let s = above.search.as_ref().unwrap();
    assert!(s.complete && s.gap.is_none(), "not proven: {s:?}");
}
