//! Where a table-run view's time goes (issue #7): shading, sensor noise
//! (blur + Gaussian + JPEG), grey conversion and each detector, per view,
//! single thread, at 160×120 and 320×240 and several noise scales.
//! Not a criterion bench: it prints one table side by side (docs/tables.md
//! quotes it). Run: `cargo bench --bench tables` (optionally `-- STEPS`).

use std::time::Instant;

use aag::experiment::images::{scaled_detector, scaled_noise, DETECTOR_REFERENCE_WIDTH};
use aag::features::config::DetectorConfig;
use aag::features::tuning::DetectorTuning;
use aag::features::{feature_vector, Backend, ExtractorConfig, Feature};
use aag::synth::noise::apply_sensor;
use aag::synth::render::{shade_view, Lighting};
use aag::synth::{ModelBaseKind, TurntableCamera};
use image::DynamicImage;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn ms(t: Instant, n: usize) -> f64 {
    t.elapsed().as_secs_f64() * 1e3 / n as f64
}

fn main() {
    let steps: u32 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(24);
    println!("ms per view, single thread, {steps} views per object (first model of each base)");
    println!("| base | size | scale | shade | sensor | grey | h | v | c/r |");
    println!("|:--|:--|--:|--:|--:|--:|--:|--:|--:|");
    for (w, h) in [(160u32, 120u32), (320, 240)] {
        let cam = TurntableCamera {
            width: w,
            height: h,
            steps,
            ..TurntableCamera::default()
        };
        let ext = ExtractorConfig {
            detector: scaled_detector(
                &DetectorConfig::default(),
                w as f64 / DETECTOR_REFERENCE_WIDTH as f64,
            ),
            tuning: DetectorTuning::default(),
        };
        for base in [ModelBaseKind::Aircraft, ModelBaseKind::Polyhedra] {
            let model = &base.models()[0];
            let third = match base {
                ModelBaseKind::Aircraft => Feature::C,
                ModelBaseKind::Polyhedra => Feature::R,
            };
            let t = Instant::now();
            let shaded: Vec<_> = (0..steps)
                .map(|s| shade_view(model, &cam, cam.angle(s), &Lighting::studio(0.0, 0.0, 1.0)))
                .collect();
            let shade = ms(t, steps as usize);
            for scale in [1.0, 2.0, 4.0, 8.0] {
                let noise = scaled_noise(scale);
                let mut rng = ChaCha8Rng::seed_from_u64(1);
                let t = Instant::now();
                let noisy: Vec<_> = shaded
                    .iter()
                    .map(|img| apply_sensor(img.clone(), &noise, &mut rng).expect("sensor"))
                    .collect();
                let sensor = ms(t, noisy.len());
                let t = Instant::now();
                let grey: Vec<_> = noisy
                    .into_iter()
                    .map(|i| DynamicImage::ImageRgb8(i).to_luma8())
                    .collect();
                let g = ms(t, grey.len());
                let mut per = Vec::new();
                for f in [Feature::H, Feature::V, third] {
                    let t = Instant::now();
                    for img in &grey {
                        feature_vector(img, &[f], &ext, Backend::Rust).expect("extract");
                    }
                    per.push(ms(t, grey.len()));
                }
                println!(
                    "| {} | {w}×{h} | {scale} | {shade:.2} | {sensor:.2} | {g:.2} | {:.2} | {:.2} | {:.2} |",
                    base.name(),
                    per[0],
                    per[1],
                    per[2]
                );
            }
        }
    }
}
