//! One 320×240 view of each model base (plane_2, ⟨h v c⟩; O6, ⟨h v r⟩;
//! step 37, medium sensor model, seed 1) through every stage of the view
//! pipeline, each timed alone on one thread: shading (z-buffer, shadow
//! map, ground plane), the sensor model's blur, noise and JPEG round trip,
//! the colour planes (grey conversion) and the pure-Rust extraction; then
//! the whole view (`render_view` + `detect`). The detectors' own stages
//! (smoothing + Sobel, Canny, lines, circles, regions) are in
//! `benches/features.rs`'s `rust_stages` group. Issue #16's target: the
//! whole view in ≤ 4 ms on one core.
//!
//! Run: `cargo bench --bench view_stages`

use aag::features::{self, edges, Backend, ExtractorConfig, Feature};
use aag::synth::{self, noise, render, NoiseLevel, SensorNoise, TurntableCamera};
use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn bench(c: &mut Criterion) {
    let cam = TurntableCamera::default();
    let sensor = SensorNoise::level(NoiseLevel::Medium);
    let cfg = ExtractorConfig::default();
    let step = 37;
    let light = render::Lighting::studio(0.0, 0.0, 1.0);
    let mut g = c.benchmark_group("view_stages");
    for (name, feats) in [
        ("plane_2", vec![Feature::H, Feature::V, Feature::C]),
        ("O6", vec![Feature::H, Feature::V, Feature::R]),
    ] {
        let model = synth::model_by_name(name).expect("built-in model");
        let theta = cam.angle(step);
        let shaded = render::shade_view(&model, &cam, theta, &light);
        let blurred = noise::blur(shaded.clone(), sensor.blur_sigma);
        let mut noisy = blurred.clone();
        noise::add_noise(
            &mut noisy,
            sensor.gaussian_sigma,
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        let q = sensor
            .jpeg_quality
            .expect("the medium sensor model has a JPEG stage");
        let view = synth::render_view(&model, &cam, step, &sensor, 1).expect("render");
        g.bench_function(format!("shade/{name}"), |b| {
            b.iter(|| render::shade_view(&model, &cam, theta, &light))
        });
        g.bench_function(format!("blur/{name}"), |b| {
            b.iter(|| noise::blur(shaded.clone(), sensor.blur_sigma))
        });
        g.bench_function(format!("noise/{name}"), |b| {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            b.iter(|| {
                let mut img = blurred.clone();
                noise::add_noise(&mut img, sensor.gaussian_sigma, &mut rng);
                img
            })
        });
        g.bench_function(format!("jpeg/{name}"), |b| {
            b.iter(|| noise::jpeg_round_trip(&noisy, q).expect("jpeg"))
        });
        g.bench_function(format!("planes/{name}"), |b| {
            b.iter(|| edges::planes_of_rgb(&view))
        });
        g.bench_function(format!("extract/{name}"), |b| {
            b.iter(|| features::detect(&view, &feats, &cfg, Backend::Rust).expect("detect"))
        });
        g.bench_function(format!("whole_view/{name}"), |b| {
            b.iter(|| {
                let img = synth::render_view(&model, &cam, step, &sensor, 1).expect("render");
                features::detect(&img, &feats, &cfg, Backend::Rust).expect("detect")
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench
}
criterion_main!(benches);
