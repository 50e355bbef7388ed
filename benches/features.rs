//! Cost of feature extraction per image (320×240 rendered views, medium
//! noise), per backend, and of each stage of the pure-Rust backend.
//! Both backends run on the same images in one run when built with
//! `--features opencv`; criterion reports the median per image.
//!
//! Run: `cargo bench --bench features [--features opencv]`, or
//! `scripts/bench-features.sh` for both side by side.

use aag::features::{self, edges, lines, Backend, ExtractorConfig, Feature};
use aag::synth::{self, NoiseLevel, SensorNoise, TurntableCamera};
use criterion::{criterion_group, criterion_main, Criterion};
use image::GrayImage;

fn views() -> Vec<(String, GrayImage, Vec<Feature>)> {
    let cam = TurntableCamera::default();
    let noise = SensorNoise::level(NoiseLevel::Medium);
    let mut out = Vec::new();
    for (name, feats) in [
        ("plane_2", vec![Feature::H, Feature::V, Feature::C]),
        ("O6", vec![Feature::H, Feature::V, Feature::R]),
    ] {
        let m = synth::model_by_name(name).expect("built-in model");
        let img = synth::render_view(&m, &cam, 37, &noise, 1).expect("render");
        out.push((
            name.to_string(),
            image::DynamicImage::ImageRgb8(img).to_luma8(),
            feats,
        ));
    }
    out
}

fn bench(c: &mut Criterion) {
    let cfg = ExtractorConfig::default();
    let views = views();
    let mut g = c.benchmark_group("extract_view");
    let mut backends = vec![Backend::Rust];
    if Backend::OpenCv.available() {
        backends.push(Backend::OpenCv);
    }
    for (name, img, feats) in &views {
        for &b in &backends {
            g.bench_function(format!("{}/{name}", b.name()), |bch| {
                bch.iter(|| features::detect(img, feats, &cfg, b).expect("detect"))
            });
        }
    }
    g.finish();
    let (_, img, _) = &views[0];
    let mut g = c.benchmark_group("rust_stages");
    g.bench_function("canny", |b| b.iter(|| edges::canny(img, &cfg.tuning)));
    let edge = edges::canny(img, &cfg.tuning);
    let grad = edges::sobel(&edges::smooth(img, cfg.tuning.smoothing_sigma));
    g.bench_function("smooth+sobel", |b| {
        b.iter(|| edges::sobel(&edges::smooth(img, cfg.tuning.smoothing_sigma)))
    });
    g.bench_function("hough_lines+segments", |b| {
        b.iter(|| lines::count_hv(&edge, &grad, &cfg.detector, &cfg.tuning))
    });
    g.bench_function("circles", |b| {
        b.iter(|| features::circles::detect(&edge, &grad, &cfg.detector, &cfg.tuning))
    });
    g.bench_function("regions", |b| {
        b.iter(|| features::regions::count(&grad, &cfg.detector, &cfg.tuning))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
