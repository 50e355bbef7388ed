//! Cost of feature extraction per image (320×240 rendered views, medium
//! noise), per backend, and of each stage of the pure-Rust backend.
//! Both backends run on the same images in one run when built with
//! `--features opencv`; criterion reports the median per image.
//!
//! Run: `cargo bench --bench features [--features opencv]`, or
//! `scripts/bench-features.sh` for both side by side.
//!
//! `cargo bench --bench features --features opencv -- --side-by-side`
//! instead times both backends on the same 200 rendered views per object
//! (plane_2 ⟨h v c⟩ and O6 ⟨h v r⟩, medium noise, seed 1; each image the
//! best of 3 runs, one thread) and prints the median per image, the ratio,
//! and each backend's accuracy against the exact truth on those views.
//! The views are the renderer's colour images, read as colour (what `aag
//! extract` does with the PNGs).

use aag::features::{self, edges, lines, Backend, ExtractorConfig, Feature};
use aag::synth::{self, NoiseLevel, SensorNoise, TurntableCamera};
use criterion::{criterion_group, Criterion};
use image::RgbImage;

fn views() -> Vec<(String, RgbImage, Vec<Feature>)> {
    let cam = TurntableCamera::default();
    let noise = SensorNoise::level(NoiseLevel::Medium);
    let mut out = Vec::new();
    for (name, feats) in [
        ("plane_2", vec![Feature::H, Feature::V, Feature::C]),
        ("O6", vec![Feature::H, Feature::V, Feature::R]),
    ] {
        let m = synth::model_by_name(name).expect("built-in model");
        let img = synth::render_view(&m, &cam, 37, &noise, 1).expect("render");
        out.push((name.to_string(), img, feats));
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
    let mut g = c.benchmark_group("rust_stages");
    for (name, img, _) in &views {
        let t = &cfg.tuning;
        let planes = edges::planes_of_rgb(img);
        g.bench_function(format!("canny/{name}"), |b| {
            b.iter(|| edges::canny_planes(&planes, t))
        });
        let edge = edges::canny_planes(&planes, t);
        let grad = edges::smoothed_gradient(&planes, t.smoothing_sigma, t.colour_gradient_weight);
        g.bench_function(format!("smooth+sobel/{name}"), |b| {
            b.iter(|| {
                edges::smoothed_gradient(&planes, t.smoothing_sigma, t.colour_gradient_weight)
            })
        });
        g.bench_function(format!("hough_lines+segments/{name}"), |b| {
            b.iter(|| {
                lines::count_hv(
                    &edge,
                    &grad,
                    &lines::Vertical::image(),
                    &cfg.detector,
                    &cfg.tuning,
                )
            })
        });
        g.bench_function(format!("circles/{name}"), |b| {
            b.iter(|| features::circles::detect(&edge, &grad, &cfg.detector, &cfg.tuning))
        });
        g.bench_function(format!("regions/{name}"), |b| {
            b.iter(|| {
                features::regions::count_view(&grad, Some(&edge), &planes, None, &cfg.detector, t)
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Both backends on the same 200 views: median ms per image and ratio,
/// at 320×240 and at 640×480 (the detector's pixel lengths ×2, as `aag
/// tables --size` and `aag extract --work-size` scale them).
fn side_by_side() {
    let noise = SensorNoise::level(NoiseLevel::Medium);
    let mut backends = vec![Backend::Rust];
    if Backend::OpenCv.available() {
        backends.push(Backend::OpenCv);
    } else {
        eprintln!("(built without --features opencv: Rust backend only)");
    }
    println!("| view set | size | backend | median ms / image | rust / opencv | per-feature accuracy % | whole % |");
    println!("|---|---|---|---|---|---|---|");
    for (size, (name, feats)) in [(320u32, 240u32), (640, 480)].into_iter().flat_map(|s| {
        [
            ("plane_2", vec![Feature::H, Feature::V, Feature::C]),
            ("O6", vec![Feature::H, Feature::V, Feature::R]),
        ]
        .map(|f| (s, f))
    }) {
        let cam = TurntableCamera {
            width: size.0,
            height: size.1,
            ..TurntableCamera::default()
        };
        let mut cfg = ExtractorConfig::default();
        cfg.detector =
            aag::experiment::images::scaled_detector(&cfg.detector, size.0 as f64 / 320.0);
        let m = synth::model_by_name(name).expect("built-in model");
        let imgs: Vec<RgbImage> = (0..cam.steps)
            .map(|s| synth::render_view(&m, &cam, s, &noise, 1).expect("render"))
            .collect();
        let truth = synth::truth_sequence(&m, &cam, &cfg.detector);
        let mut rust_median = None;
        for &b in &backends {
            let mut times = Vec::new();
            let mut ok = vec![0usize; feats.len()];
            let mut whole = 0;
            for (img, t) in imgs.iter().zip(&truth) {
                let mut best = f64::INFINITY;
                let mut got = None;
                for _ in 0..3 {
                    let start = std::time::Instant::now();
                    let v = features::feature_vector(img, &feats, &cfg, b).expect("detect");
                    best = best.min(start.elapsed().as_secs_f64() * 1e3);
                    got = Some(v);
                }
                times.push(best);
                let got = got.expect("three runs");
                for (k, n) in ok.iter_mut().enumerate() {
                    *n += (got.0[k] == t.0[k]) as usize;
                }
                whole += (got == *t) as usize;
            }
            let med = median(times);
            let ratio = match (b, rust_median) {
                (Backend::Rust, _) => {
                    rust_median = Some(med);
                    "".to_string()
                }
                (_, Some(r)) => format!("{:.2}×", r / med),
                _ => "".to_string(),
            };
            let n = imgs.len() as f64;
            let acc: Vec<String> = ok
                .iter()
                .zip(&feats)
                .map(|(&k, f)| format!("{} {:.1}", f.name(), 100.0 * k as f64 / n))
                .collect();
            println!(
                "| {name} ({} views) | {}×{} | {} | {med:.2} | {ratio} | {} | {:.1} |",
                imgs.len(),
                size.0,
                size.1,
                b.name(),
                acc.join(", "),
                100.0 * whole as f64 / n
            );
        }
    }
}

fn main() {
    if std::env::args().any(|a| a == "--side-by-side") {
        side_by_side();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
