//! The CI gate: `check` of the seed over 1..=10 and 1..=30 circles (certificate, explicit
//! per-agent checks, simulations, amplification), and merging its shards.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::gate::{check_instances, conclude_check, merge, partial, Header, Scope, Shard};
use scalecert::network::{Network, Sizing};
use scalecert::sim::SimOptions;
use scalecert::spec;
use serde_json::json;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = std::fs::read_to_string("examples/seed.toml").expect("example exists");
    let spec = spec::parse(&src, "seed.toml", &[]).expect("example parses");
    let opts = SimOptions::from_spec(&spec);
    let mut g = c.benchmark_group("check");
    g.sample_size(10);
    for k in [10usize, 30] {
        let ks: Vec<usize> = (1..=k).collect();
        g.bench_function(
            format!("seed, circles 1..={k}, certificate included"),
            |b| {
                b.iter(|| {
                    let net = Network::build(&spec.topology).expect("builds");
                    let cert = certify(black_box(&spec), &net, &CertifyOptions::from_spec(&spec))
                        .expect("certifies");
                    let sizing = Some(Sizing::Circles);
                    let inst = check_instances(&spec, &net, &cert, (sizing, &ks), &opts, &|| {})
                        .expect("runs");
                    conclude_check(spec.name.clone(), cert.to_json(), sizing, inst)
                })
            },
        );
    }
    // Merging 8 parts of 1..=30 (parsing the JSON text, as `merge` does).
    let net = Network::build(&spec.topology).expect("builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    let all: Vec<usize> = (1..=30).collect();
    let parts: Vec<(String, String)> = (1..=8)
        .map(|i| {
            let shard = Shard { index: i, count: 8 };
            let sizes = shard.select(&all);
            let sizing = Some(Sizing::Circles);
            let inst =
                check_instances(&spec, &net, &cert, (sizing, &sizes), &opts, &|| {}).expect("runs");
            let header = Header {
                command: "check".into(),
                shard,
                scope: Scope {
                    sizing: Some(Sizing::Circles),
                    sizes: all.clone(),
                },
                spec: "bench".into(),
                version: "bench".into(),
            };
            let body = json!({
                "name": spec.name,
                "certificate": cert.to_json(),
                "instances": inst.iter().map(|i| i.to_json()).collect::<Vec<_>>(),
            });
            (format!("part {i}"), partial(&header, body).to_string())
        })
        .collect();
    g.bench_function("merge 8 check parts of 1..=30", |b| {
        b.iter(|| {
            let parsed: Vec<(String, serde_json::Value)> = parts
                .iter()
                .map(|(n, t)| (n.clone(), serde_json::from_str(t).expect("json")))
                .collect();
            merge(black_box(&parsed)).expect("merges")
        })
    });
    g.finish();
}

criterion_group!(check_benches, benches);
criterion_main!(check_benches);
