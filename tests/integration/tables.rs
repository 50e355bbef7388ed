//! `aag tables` and the experiment stages behind it: the image pipeline's
//! shading cache against the renderer, the baselines' tuning, the sphere
//! Potts baseline, a reduced end-to-end run and its byte-for-byte
//! reproducibility, bad input.

use aag::aag::BuilderConfig;
use aag::aag::ClassId;
use aag::baseline::sphere::{potts_energy, potts_graph_icm};
use aag::experiment::images::{raw_model_bases, ImageExperiment};
use aag::experiment::tune_circle_baselines;
use aag::labels::FeatureVector;
use aag::synth::{truth_sequence, ModelBaseKind, TurntableCamera};
use aag::viewspace::GeodesicSphere;

use crate::helpers::{aag, fails_with, model_base, object, seq, stdout_of};

/// A tiny image experiment: 8 steps of 64×48 views.
fn tiny(base: ModelBaseKind, scale: f64, variants: usize, datasets: usize) -> ImageExperiment {
    let mut e = ImageExperiment::new(base, scale, 3, datasets);
    e.camera = TurntableCamera {
        width: 64,
        height: 48,
        steps: 8,
        ..TurntableCamera::default()
    };
    e.detector = aag::experiment::images::scaled_detector(&Default::default(), 0.2);
    e.shading_variants = variants;
    e
}

#[test]
fn noise_free_shading_cache_gives_the_renderers_labels() {
    // With noise scale 0 there is no jitter and no pixel noise, so a cached
    // shading is exactly what render_view draws: both paths must extract
    // the same feature vectors, and the truth is the renderer's.
    let cached = raw_model_bases(&tiny(ModelBaseKind::Polyhedra, 0.0, 2, 2), &|| {}).unwrap();
    let direct = raw_model_bases(&tiny(ModelBaseKind::Polyhedra, 0.0, 0, 2), &|| {}).unwrap();
    assert_eq!(cached.len(), 2);
    for (c, d) in cached.iter().zip(&direct) {
        for (a, b) in c.objects.iter().zip(&d.objects) {
            // Everything but the recorded settings (`source`) is equal.
            assert_eq!(
                (&a.object, &a.sites, &a.truth),
                (&b.object, &b.sites, &b.truth)
            );
        }
    }
    let e = tiny(ModelBaseKind::Polyhedra, 0.0, 2, 2);
    let models = ModelBaseKind::Polyhedra.models();
    assert_eq!(cached[0].objects.len(), models.len());
    let t: Vec<FeatureVector> = truth_sequence(&models[0], &e.camera, &e.detector);
    assert_eq!(cached[0].objects[0].truth.as_deref(), Some(t.as_slice()));
    // Noise-free data sets differ only in their seed: identical sites.
    assert_eq!(cached[0].objects[0].sites, cached[1].objects[0].sites);
}

#[test]
fn noisy_data_sets_are_reproducible_and_differ_by_seed() {
    let e = tiny(ModelBaseKind::Aircraft, 2.0, 2, 2);
    let a = raw_model_bases(&e, &|| {}).unwrap();
    let b = raw_model_bases(&e, &|| {}).unwrap();
    assert_eq!(a, b);
    // Data set k records seed + k; at twice the medium noise the two data
    // sets' detections differ somewhere (7 objects × 8 views).
    assert_eq!(a[0].objects[0].source.as_ref().unwrap()["seed"], 3);
    assert_eq!(a[1].objects[0].source.as_ref().unwrap()["seed"], 4);
    assert_ne!(a[0], a[1]);
    // The truth does not depend on the noise.
    assert_eq!(a[0].objects[2].truth, a[1].objects[2].truth);
}

#[test]
fn bad_image_experiments_are_config_errors() {
    let mut e = tiny(ModelBaseKind::Aircraft, 1.0, 1, 1);
    e.noise_scale = -1.0;
    assert!(raw_model_bases(&e, &|| {}).unwrap_err().is_bad_input());
    let mut e = tiny(ModelBaseKind::Aircraft, 1.0, 1, 0);
    assert!(raw_model_bases(&e, &|| {}).unwrap_err().is_bad_input());
    e.datasets = 1;
    e.camera.width = 4;
    assert!(raw_model_bases(&e, &|| {}).unwrap_err().is_bad_input());
}

#[test]
fn tuning_picks_the_window_that_removes_blips() {
    // Truth: 0×14, 1×6 on a 20-site circle; the raw data has two one-site
    // blips (site 4 → 5, site 17 → 6). A window of 1 keeps them (90%
    // accuracy); a window of 3 removes both (100%); a window of 15 is
    // dominated by the zeros (site 14's window holds 9 zeros and 6 ones)
    // and erodes the short run. The tuning picks w = 3.
    let truth = seq(&[(0, 14), (1, 6)]);
    let mut raw = truth.clone();
    raw[4] = 5;
    raw[17] = 6;
    let mut o = object("a", &raw);
    o.truth = Some(truth.iter().map(|&x| FeatureVector(vec![x])).collect());
    let mb = model_base(vec![o]);
    let (cfg, w, l) =
        tune_circle_baselines(&[mb], &BuilderConfig::default(), &[1, 3, 15], &[0.3, 2.0]).unwrap();
    assert_eq!(cfg.mode_window, 3);
    assert_eq!(w[0].accuracy, 90.0);
    assert_eq!(w[1].accuracy, 100.0);
    assert!(w[2].accuracy < 100.0);
    // Potts: removing a blip costs 1 and saves two boundaries, 2λ. λ = 0.3
    // keeps both (energy 6·0.3 = 1.8 against 2 + 2·0.3 = 2.6: 90%); λ = 2
    // removes both (2 + 2·2 = 6 against 12 kept, and 7 for all zeros:
    // 100%). (λ = 3 would swallow the 6-site run: 7 < 2 + 2·3.)
    assert_eq!(cfg.potts_lambda, 2.0);
    assert_eq!(l[0].accuracy, 90.0);
    assert_eq!(l[1].accuracy, 100.0);
}

#[test]
fn sphere_potts_smooths_isolated_sites_on_the_geodesic_sphere() {
    // Q = 2: 42 sites, every site has 5 or 6 neighbours. One class
    // everywhere except three isolated sites: each costs λ·deg ≥ 5λ to keep
    // and 1 to flip, so with λ = 0.5 ICM flips all three.
    let sphere = GeodesicSphere::new(2).unwrap();
    let nb: Vec<&[u32]> = (0..sphere.len()).map(|s| sphere.neighbours(s)).collect();
    let class = |i| Some(ClassId::new(i));
    let mut raw = vec![class(0); sphere.len()];
    raw[0] = class(3);
    raw[20] = class(4);
    raw[41] = class(5);
    let out = potts_graph_icm(&raw, &nb, 0.5);
    assert_eq!(out, vec![class(0); sphere.len()]);
    assert!(potts_energy(&out, &raw, &nb, 0.5) < potts_energy(&raw, &raw, &nb, 0.5));
    // With λ = 0.1 keeping costs ≤ 0.6 < 1: nothing changes.
    assert_eq!(potts_graph_icm(&raw, &nb, 0.1), raw);
}

fn files_of(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for name in [
        "tables.md",
        "table1.csv",
        "table1.json",
        "table2.csv",
        "table2.json",
        "table3.csv",
        "table3.json",
        "tuning.json",
    ] {
        out.push((name.to_string(), std::fs::read(dir.join(name)).unwrap()));
    }
    out
}

#[test]
fn reduced_tables_run_is_byte_identical_for_the_same_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let common = [
        "--datasets-i",
        "2",
        "--datasets-ii",
        "2",
        "--steps",
        "10",
        "--size",
        "64x48",
        "--tuning-datasets",
        "1",
        "--frequency",
        "3",
        "--seed",
        "5",
        "-q",
    ];
    let text = stdout_of(
        aag()
            .arg("tables")
            .arg("--out")
            .arg(&a)
            .args(common)
            .args(["--threads", "1"]),
    );
    assert!(text.contains("Table I"), "{text}");
    assert!(text.contains("Table III"), "{text}");
    assert!(text.contains("wall time"), "{text}");
    aag()
        .arg("tables")
        .arg("--out")
        .arg(&b)
        .args(common)
        .args(["--threads", "2", "--no-report"])
        .assert()
        .success();
    assert_eq!(files_of(&a), files_of(&b));
    // The reports exist (Figs. 12–14 from one point per data set).
    assert!(a.join("mb1/report/index.html").is_file());
    assert!(a.join("mb2/report/datasets.csv").is_file());
    assert!(a.join("sphere/report/index.html").is_file());
    let md = std::fs::read_to_string(a.join("tables.md")).unwrap();
    for row in [
        "S(I)",
        "Site accuracy, raw (%)",
        "Site accuracy, AAG (%)",
        "Site accuracy, mode filter (%)",
        "Site accuracy, Potts (%)",
        "Boundary F1 ±2, AAG",
        "Aspect-count error, AAG",
        "Type V",
        "Site accuracy, sphere Potts %",
        "Site accuracy, Potts α-expansion %",
        "Site accuracy, AAG (%) [untuned defaults]",
        "Site accuracy, AAG untuned defaults %",
        "Aspect-count error, AAG untuned defaults",
        "Sphere builder tuning",
    ] {
        assert!(md.contains(row), "missing row {row}");
    }
    // Table I: both model bases with 2 data sets each.
    let t1: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("table1.json")).unwrap()).unwrap();
    assert_eq!(t1[0]["datasets"].as_array().unwrap().len(), 2);
    assert_eq!(t1[1]["datasets"].as_array().unwrap().len(), 2);
    // A different seed gives different tables.
    let c = tmp.path().join("c");
    let mut other = common.to_vec();
    let at = other.len() - 2;
    other[at] = "6";
    aag()
        .arg("tables")
        .arg("--out")
        .arg(&c)
        .args(other)
        .args(["--no-report", "--skip", "iii"])
        .assert()
        .success();
    assert_ne!(
        std::fs::read(a.join("table1.csv")).unwrap(),
        std::fs::read(c.join("table1.csv")).unwrap()
    );
}

#[test]
fn bad_tables_flags_exit_2_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    for bad in [
        vec!["--size", "10x10"],
        vec!["--size", "big"],
        vec!["--skip", "iv"],
        vec!["--noise-i", "-1"],
        vec!["--backend", "cuda"],
        vec!["--tuning-datasets", "0"],
    ] {
        fails_with(
            aag()
                .arg("tables")
                .arg("--out")
                .arg(&out)
                .args(&bad)
                .arg("-q"),
            &[],
        );
        assert!(!out.exists(), "{bad:?} wrote output");
    }
}

/// `--calibrate --calibration-target census` (issue #15, item 4): the
/// census per noise scale beside S(I), the chosen scale one of the points,
/// the target the paper's Table II column sum.
#[test]
fn census_calibration_records_every_point_and_picks_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cal");
    aag()
        .arg("tables")
        .arg("--out")
        .arg(&out)
        .args([
            "--calibrate",
            "--calibration-target",
            "census",
            "--calibration-datasets",
            "1",
            "--calibration-grid",
            "0,2",
            "--calibration-refine",
            "1",
            "--skip",
            "i",
            "--steps",
            "12",
            "--size",
            "64x48",
            "-q",
        ])
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("calibration.md")).unwrap();
    assert!(
        md.contains("census %") && md.contains("target census = 7.21"),
        "{md}"
    );
    let rec: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("calibration.json")).unwrap()).unwrap();
    let mb = &rec[0];
    assert_eq!(mb["model_base"], "Model Base II");
    let pts = mb["points"].as_array().unwrap();
    // Two grid points and, when they bracket the target, one bisection.
    assert!(pts.len() == 2 || pts.len() == 3, "{pts:?}");
    for p in pts {
        let c = p["census"].as_f64().unwrap();
        assert!((0.0..=100.0).contains(&c), "{p}");
    }
    let chosen = mb["chosen"].as_f64().unwrap();
    assert!(pts.iter().any(|p| p["scale"].as_f64() == Some(chosen)));
}
