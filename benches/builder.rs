//! Cost of the 1-DOF AAG builder against the number of sites: 200 (one
//! turntable object) up to 10^6. Linear growth shows as a constant time per
//! site (criterion's throughput, elements/s).
//!
//! Run: `cargo bench --bench builder`

use aag::aag::{build_model_base, BuilderConfig, Extent};
use aag::sim::{simulate, ErrorRates, SimConfig};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn data(sites: usize) -> aag::ModelBase {
    simulate(&SimConfig {
        objects: 1,
        sites,
        // About one true aspect per 14 sites, as at 200 sites.
        min_aspects: (sites / 20).max(8),
        max_aspects: (sites / 12).max(14),
        rates: ErrorRates::level(1.0),
        seed: 7,
        ..SimConfig::default()
    })
    .model_base
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("build_1dof");
    // Absolute Θmin/Θp/N_min (the pre-#15 defaults 4/8/8), not the scaled
    // defaults: those grow with the sites (Θmin 20 000 at 10⁶ sites), so
    // the per-site cost would mix sampling with speed, and
    // scripts/bench-builders.sh compares against commits whose defaults
    // were these absolute values (issue #13).
    let cfg = BuilderConfig {
        theta_min: Extent::Sites(4),
        theta_p: Extent::Sites(8),
        n_min: Extent::Sites(8),
        ..BuilderConfig::default()
    };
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
