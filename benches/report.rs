//! `report` for the seed formation: everything the command computes and writes (certificate,
//! recorded simulation, sweep 1..=10, landscape, six figures at two widths in SVG/PNG/PDF,
//! HTML, the Typst PDF report), in memory; and the whole command including the atomic write.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::report::{analyse, render, Provenance};
use scalecert::spec;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = std::fs::read_to_string("examples/seed.toml").expect("example exists");
    let prov = Provenance {
        spec_source: src.clone(),
        spec_path: "examples/seed.toml".into(),
        command: "scalecert report examples/seed.toml --out reports/seed".into(),
    };
    let mut g = c.benchmark_group("report");
    g.sample_size(10);
    g.bench_function("seed, analyse + render (in memory)", |b| {
        b.iter(|| {
            let spec = spec::parse(black_box(&src), "seed.toml", &[]).expect("parses");
            let a = analyse(spec, &|_| {}).expect("analyses");
            render(&a, &prov).expect("renders")
        })
    });
    let out = tempfile::tempdir().expect("temp dir");
    let dir = out.path().join("seed");
    g.bench_function("seed, the report command (writes DIR)", |b| {
        b.iter(|| {
            // The binary itself: the command line is not part of the library.
            std::process::Command::new(env!("CARGO_BIN_EXE_scalecert"))
                .args(["report", "examples/seed.toml", "--out"])
                .arg(&dir)
                .status()
                .expect("runs")
        })
    });
    g.finish();
}

criterion_group!(report, benches);
criterion_main!(report);
