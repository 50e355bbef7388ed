//! Cost of the 1-DOF AAG builder against the number of sites: 200 (one
//! turntable object) up to 10^6. Linear growth shows as a constant time per
//! site (criterion's throughput, elements/s).
//!
//! Run: `cargo bench --bench builder`

use aag::aag::build_model_base;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

#[path = "common/builder_input.rs"]
mod input;
use input::{config, data};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("build_1dof");
    let cfg = config();
    for sites in [200usize, 1_000, 10_000, 100_000, 1_000_000] {
        let mb = data(sites);
        if sites >= 100_000 {
            g.sample_size(10);
        }
        g.throughput(Throughput::Elements(sites as u64));
        g.bench_with_input(BenchmarkId::from_parameter(sites), &mb, |b, mb| {
            b.iter(|| build_model_base(mb, &cfg).expect("builds"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
