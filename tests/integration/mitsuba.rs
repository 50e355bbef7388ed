//! The committed Mitsuba 3 fixtures (fixtures/mitsuba/: views rendered by
//! scripts/mitsuba/render.sh, low noise, stored as JPEG): their truth
//! follows from the committed face shades, and today's detectors meet
//! accuracy floors on them. CI needs no Mitsuba.

use std::path::{Path, PathBuf};

use aag::features::config::DetectorConfig;
use aag::features::{self, Backend, ExtractorConfig, Feature};
use aag::labels::FeatureVector;
use aag::synth::{self, FaceShades, TurntableCamera};

/// Every `VIEW_STRIDE`-th view is extracted (10 of 50 per object), to keep
/// the test fast.
const VIEW_STRIDE: usize = 5;

fn base_dir(base: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/mitsuba")
        .join(base)
}

fn manifest(base: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(base_dir(base).join("manifest.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn objects(base: &str) -> Vec<String> {
    manifest(base)["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["object"].as_str().unwrap().to_string())
        .collect()
}

fn camera(base: &str) -> TurntableCamera {
    serde_json::from_value(manifest(base)["camera"].clone()).unwrap()
}

fn truth(base: &str, object: &str) -> (Vec<FeatureVector>, Vec<String>) {
    let labels = aag::io::load_labels(&base_dir(base).join(object).join("truth.json")).unwrap();
    let l = &labels[0];
    let images = l.source.as_ref().unwrap()["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    (l.truth.clone().unwrap(), images)
}

/// The truth of every fixture is what `aag synth --face-shades` computes
/// today from the committed shades with the default tolerances. When the
/// truth's rules or `DetectorConfig`'s defaults change, regenerate it
/// (no Mitsuba needed): `aag synth OBJECTS --camera perspective --steps 50
/// --no-images --face-shades fixtures/mitsuba/BASE --out T` and copy
/// `T/<object>/truth.json`'s `truth` and `sites` into the fixture.
#[test]
fn fixture_truth_follows_from_the_committed_shades() {
    let cfg = DetectorConfig::default();
    let mut views = 0;
    for base in ["polyhedra", "aircraft"] {
        let cam = camera(base);
        assert_eq!(cam.projection, synth::Projection::Perspective);
        for o in objects(base) {
            let model = synth::model_by_name(&o).unwrap();
            let text =
                std::fs::read_to_string(base_dir(base).join(&o).join("shades.json")).unwrap();
            let shades = FaceShades::parse(&text, &model, cam.steps).unwrap();
            let (want, images) = truth(base, &o);
            assert_eq!(images.len(), cam.steps as usize);
            let got = synth::truth_sequence_with(&model, &cam, &cfg, Some(&shades));
            assert_eq!(got, want, "{base}/{o}: the committed truth is stale");
            // The measured shades matter: our own shading model's truth
            // differs somewhere.
            assert_ne!(got, synth::truth_sequence(&model, &cam, &cfg), "{o}");
            views += got.len();
        }
    }
    assert_eq!(views, 6 * 50);
}

/// What the pure-Rust detectors do on every `VIEW_STRIDE`-th view of a
/// model base's fixtures: per-feature and whole-vector accuracy (%), and the
/// mean absolute count error per feature.
struct Measured {
    per: [f64; 3],
    whole: f64,
    mean_abs_error: [f64; 3],
    views: usize,
}

fn measure(base: &str, feats: &[Feature]) -> Measured {
    let cfg = ExtractorConfig::default();
    // As `aag extract` reads them: colour, v about the manifest camera's
    // local vertical.
    let scene = aag::features::scene::SceneConfig {
        camera: Some(camera(base)),
        ..Default::default()
    };
    let (mut ok, mut err, mut whole, mut n) = ([0usize; 3], [0u64; 3], 0usize, 0usize);
    for o in objects(base) {
        let (truth, images) = truth(base, &o);
        for k in (0..images.len()).step_by(VIEW_STRIDE) {
            let path = base_dir(base).join(&o).join(&images[k]);
            let rgb = image::open(&path).unwrap().to_rgb8();
            let got = features::feature_vector_in_scene(&rgb, feats, &cfg, &scene, Backend::Rust)
                .unwrap();
            for f in 0..3 {
                ok[f] += (got.0[f] == truth[k].0[f]) as usize;
                err[f] += got.0[f].abs_diff(truth[k].0[f]) as u64;
            }
            whole += (got == truth[k]) as usize;
            n += 1;
        }
    }
    let pc = |x: usize| 100.0 * x as f64 / n as f64;
    let m = Measured {
        per: ok.map(pc),
        whole: pc(whole),
        mean_abs_error: err.map(|e| e as f64 / n as f64),
        views: n,
    };
    eprintln!(
        "{base}: per feature {:?} %, whole {:.1} %, mean |error| {:?}, {n} views",
        m.per, m.whole, m.mean_abs_error
    );
    m
}

fn check_floors(m: &Measured, floors: [f64; 3]) {
    for (f, (&got, &floor)) in m.per.iter().zip(&floors).enumerate() {
        assert!(got >= floor, "feature {f}: {got:.1} % < {floor} %");
    }
}

/// Floors a little below today's detectors on these views, so that they
/// catch a broken detector, not a small change. Measured on the 40 views
/// (`cargo test --release --test integration mitsuba:: -- --nocapture`),
/// issue #14 session 5 (read as colour, v about the manifest camera's local
/// vertical, low-contrast neighbours joined, the floor model): h 82.5 %,
/// v 60.0 %, r 20.0 % (mean |r error| 1.85; before: r 0.0 %, mean |r error|
/// 50.2 read as grey), whole 10.0 %. Session 6 (the boundary-step merge):
/// h 82.5 %, v 60.0 %, r 17.5 %, mean |r error| 1.1, whole 7.5 % (r and
/// whole one site lower on these 40 views, the r error 40 % smaller; the
/// 200 views of `scripts/accuracy-renderers.sh`: r 25.5 → 30.5 %).
/// Session 8 (the truth's colour rule and re-rendered fixtures; before the
/// detector change h 82.5 %, v 57.5 %, r 7.5 %, whole 5.0 %, mean |r
/// error| 1.32): the detectors' colour rule and chromaticity weight 2.5
/// give h 85.0 %, v 77.5 %, r 85.0 %, whole 57.5 %, mean |error| h 0.17,
/// v 0.25, r 0.15. Session 9 (lines ignore the floor's edges and need the
/// truth's contrast across them): h 85.0 %, v 70.0 % (3 of 40 views
/// fewer; not diagnosed), r 85.0 %, whole 57.5 %, mean |error| h 0.15,
/// v 0.33, r 0.15. Session 10 (thin faces count by their share of the
/// boundary band, shadows are darker floor): the same on these 40 views
/// (r 85.0 %, mean |r error| 0.15); the r floor 77.5 → 80.0 (two views
/// below today's).
#[test]
fn detectors_meet_the_floors_on_the_mitsuba_polyhedra() {
    let m = measure("polyhedra", &[Feature::H, Feature::V, Feature::R]);
    assert_eq!(m.views, 4 * 10);
    check_floors(&m, [80.0, 65.0, 80.0]);
    assert!(m.whole >= 50.0, "whole {:.1} %", m.whole);
    assert!(m.mean_abs_error[2] <= 0.4, "{:?}", m.mean_abs_error);
    assert!(m.mean_abs_error[1] <= 0.5, "{:?}", m.mean_abs_error);
}

/// Measured on the 20 views (session 5): h 75.0 %, v 90.0 %, c 90.0 %
/// (before: 25.0 %, the floor's grain voting for circles), whole 60.0 %
/// (before: 10.0 %). Session 8 (re-rendered fixtures, chromaticity weight
/// 2.5): h 70.0 %, v 95.0 %, c 90.0 %, whole 70.0 %; session 9 the same.
#[test]
fn detectors_meet_the_floors_on_the_mitsuba_aircraft() {
    let m = measure("aircraft", &[Feature::H, Feature::V, Feature::C]);
    assert_eq!(m.views, 2 * 10);
    check_floors(&m, [65.0, 90.0, 85.0]);
    assert!(m.whole >= 60.0, "whole {:.1} %", m.whole);
}
