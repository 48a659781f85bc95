//! The paper figures: deterministic bytes, the embedded font named in the SVG, the PNG at
//! 300 dpi of the requested width, and ink where the data are. Set SCALECERT_FIGURE_DIR to
//! keep the PNGs for looking at them.

use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::report::{deviations_figure, per_circle_figure, Figure, Width};
use scalecert::sim::{simulate, sweep, SimOptions};
use scalecert::spec::{self, Override};

fn load(sets: &[&str]) -> spec::Spec {
    let src = std::fs::read_to_string("examples/seed.toml").unwrap();
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    spec::parse(&src, "seed.toml", &ov).unwrap()
}

fn check(fig: &Figure, width_px: u32, name: &str) {
    assert!(
        fig.svg.contains("DejaVu Sans"),
        "the SVG names the embedded font family"
    );
    let img = image::load_from_memory(&fig.png)
        .expect("valid PNG")
        .to_rgb8();
    assert_eq!(img.width(), width_px);
    let inked = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    let total = (img.width() * img.height()) as usize;
    assert!(
        inked > total / 200 && inked < total / 2,
        "{name}: {inked} of {total} pixels inked"
    );
    if let Ok(dir) = std::env::var("SCALECERT_FIGURE_DIR") {
        std::fs::write(format!("{dir}/{name}.png"), &fig.png).unwrap();
        std::fs::write(format!("{dir}/{name}.svg"), &fig.svg).unwrap();
    }
}

#[test]
fn per_circle_and_deviation_figures_render_deterministically() {
    let spec = load(&["topology.circles=3", "simulation.horizon=40"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let mut opts = SimOptions::from_spec(&spec);
    let ks: Vec<usize> = (1..=6).collect();
    let sw = sweep(&spec, &cert, &ks, &opts, &|| {}).unwrap();
    let f3 = per_circle_figure(&sw, Width::Column).unwrap();
    check(&f3, 1050, "fig3-per-circle");
    assert_eq!(
        f3.png,
        per_circle_figure(&sw, Width::Column).unwrap().png,
        "deterministic"
    );
    let f3d = per_circle_figure(&sw, Width::Double).unwrap();
    check(&f3d, 2145, "fig3-per-circle-double");

    opts.record_every = Some(0.05);
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let circles = net.circle_indices().unwrap();
    let f4 = deviations_figure(&sim, circles, &[0], Width::Column).unwrap();
    check(&f4, 1050, "fig4-deviations");
    assert_eq!(
        f4.svg,
        deviations_figure(&sim, circles, &[0], Width::Column)
            .unwrap()
            .svg
    );
}
