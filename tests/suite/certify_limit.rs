//! The transform search near the certifiability limit: with the seed's delayed gains scaled
//! by s, sigma_under scales by s while sigma_bar does not, so transforms certify iff
//! s < s*(alpha) = sigma_bar(alpha) / sigma_under_1(alpha), and the formation is certifiable
//! iff s < s* = max_alpha s*(alpha). s* comes from the independent reference's brute force.
//! At 0.1% below s* the set of certifying transforms is a small island (its margin is about
//! 1e-3 sigma_under); the search must find it. At 0.1% above, it must prove that none exists.

use crate::util::certified;
use crate::util::reference::{seed_scale_limit, SEED_DELAYED as C};
use scalecert::certify::{certify, CertifyOptions, Verdict};

fn certify_scaled(s: f64) -> scalecert::certify::Certificate {
    let gains = format!(
        "protocol.delayed_gains=[{}, {}, {}]",
        s * C[0],
        s * C[1],
        s * C[2]
    );
    certified(
        "examples/seed.toml",
        &[&gains, "certificate.objective=\"margin\""],
    )
    .2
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

/// The box budget running out (README: "when the box budget (20,000) runs out first ..., the
/// gap that remains open"): the default is 20,000 boxes; with a budget of 3 the seed's search
/// stops with a certifying transform and its gap open, and says so in those words; 0.1% past
/// the limit with the same budget it has proven nothing either way and says the budget ran
/// out, where with the full budget it proves that no transform certifies.
#[test]
fn a_search_that_runs_out_of_boxes_says_so() {
    use scalecert::certify::SearchClaim;
    let (spec, net, _) = certified("examples/seed.toml", &[]);
    assert_eq!(CertifyOptions::from_spec(&spec).search.max_boxes, 20_000);
    let mut opts = CertifyOptions::from_spec(&spec);
    opts.search.max_boxes = 3;
    let cert = certify(&spec, &net, &opts).unwrap();
    assert!(cert.certified(), "{:?}", cert.verdict);
    let s = cert.search.as_ref().unwrap();
    assert!(!s.complete, "{s:?}");
    let SearchClaim::GapOpen { gap } = s.claim() else {
        panic!("{:?}", s.claim())
    };
    assert!(gap > 0.0);
    let text = cert.render(&spec.certificate.transform);
    assert!(
        text.contains(&format!("not closed within {} boxes", s.boxes)),
        "{text}"
    );
    assert!(text.contains("best found; optimality gap "), "{text}");

    let s_star = seed_scale_limit() * (1.0 + 1e-3);
    let gains = format!(
        "protocol.delayed_gains=[{}, {}, {}]",
        s_star * C[0],
        s_star * C[1],
        s_star * C[2]
    );
    let (spec, net, full) = certified(
        "examples/seed.toml",
        &[&gains, "certificate.objective=\"margin\""],
    );
    assert_eq!(
        full.search.as_ref().unwrap().claim(),
        SearchClaim::ProvenNone
    );
    let mut opts = CertifyOptions::from_spec(&spec);
    opts.search.max_boxes = 3;
    let cert = certify(&spec, &net, &opts).unwrap();
    let s = cert.search.as_ref().unwrap();
    assert_eq!(
        s.claim(),
        SearchClaim::NotFound { exhausted: true },
        "{s:?}"
    );
    let text = cert.render(&spec.certificate.transform);
    assert!(
        text.contains(&format!(
            "no transform proven to certify; search budget ({} boxes) exhausted",
            s.boxes
        )),
        "{text}"
    );
    assert!(
        !text.contains("proven: no transform in the box certifies"),
        "{text}"
    );
}
