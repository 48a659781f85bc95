//! Reading a weight matrix from CSV: N = 10^4 agents, a dense file as MATLAB's writematrix
//! writes it (10^8 fields, about 200 MB), mostly `0` with four nonzero weights per row
//! printed to MATLAB's five significant digits (none of them a double, so each is enclosed
//! through the exact decimal comparison). The target: under 1 s on two cores.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::spec;
use std::hint::black_box;
use std::io::Write;

const N: usize = 10_000;
const PER_ROW: usize = 4;

/// Writes the matrix; returns its number of nonzeros. A fixed LCG picks columns and weights.
fn write_matrix(path: &std::path::Path) -> usize {
    let mut state: u64 = 0x5ca1_ec27;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        state >> 33
    };
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).expect("creates"));
    let mut nonzeros = 0;
    let mut row = vec![0u32; N];
    for i in 0..N {
        row.fill(0);
        for _ in 0..PER_ROW {
            let j = (next() as usize) % N;
            if j != i {
                // 10000..=99999: the weight 0.dddd d, five significant digits.
                row[j] = 10_000 + (next() % 90_000) as u32;
            }
        }
        let mut line = String::with_capacity(2 * N + 8 * PER_ROW);
        for (j, &w) in row.iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            if w == 0 {
                line.push('0');
            } else {
                nonzeros += 1;
                line.push_str(&format!("0.{w}"));
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes()).expect("writes");
    }
    out.flush().expect("writes");
    nonzeros
}

fn benches(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("w.csv");
    let nonzeros = write_matrix(&path);
    let size = std::fs::metadata(&path).expect("written").len();
    let mut g = c.benchmark_group("csv");
    g.sample_size(10);
    g.bench_function(
        format!(
            "read_matrix, N = 10^4, {} MB, {nonzeros} nonzeros",
            size / 1_000_000
        ),
        |b| {
            b.iter(|| {
                let m = spec::read_matrix(black_box(&path), "w.csv", N).expect("reads");
                assert_eq!(m.entries.len(), nonzeros);
                m
            })
        },
    );
    // The same without the file system: the scanner alone.
    let bytes = std::fs::read(&path).expect("reads");
    g.bench_function("parse_matrix, the same bytes in memory", |b| {
        b.iter(|| spec::parse_matrix(black_box(&bytes), "w.csv", N).expect("parses"))
    });
    g.bench_function("std::fs::read of the file", |b| {
        b.iter(|| std::fs::read(black_box(&path)).expect("reads"))
    });
    g.finish();
}

criterion_group!(csv_benches, benches);
criterion_main!(csv_benches);
