//! Rendering speed of the synthetic turntable: one view, and one 200-view
//! object at 320×240 (the target: under 1 s on this 2-core
//! machine), with and without the default (medium) sensor noise; and the
//! ground truth of one view.

use aag::features::config::DetectorConfig;
use aag::synth::{self, NoiseLevel, SensorNoise, TurntableCamera};
use criterion::{criterion_group, criterion_main, Criterion};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let cam = TurntableCamera::default();
    let model = synth::model_by_name("plane_2").expect("built-in model");
    let medium = SensorNoise::level(NoiseLevel::Medium);
    let none = SensorNoise::none();
    let cfg = DetectorConfig::default();

    c.bench_function("render_view plane_2 320x240 medium", |b| {
        b.iter(|| synth::render_view(&model, &cam, 17, &medium, 1).expect("render"))
    });
    c.bench_function("ground_truth plane_2 320x240", |b| {
        b.iter(|| synth::ground_truth(&model, &cam, 17, &cfg))
    });
    let mut g = c.benchmark_group("object_200_views");
    g.sample_size(10);
    for (name, noise) in [("none", &none), ("medium", &medium)] {
        g.bench_function(format!("plane_2 320x240 noise {name}"), |b| {
            b.iter(|| {
                (0..cam.steps)
                    .into_par_iter()
                    .map(|s| synth::render_view(&model, &cam, s, noise, 1).map(|i| i.len()))
                    .collect::<Result<Vec<_>, _>>()
                    .expect("render")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
