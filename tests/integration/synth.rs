//! Synthetic model bases: determinism, hand-checked ground truth, noise
//! independence of the truth, and the `aag synth` command line.

use aag::features::config::DetectorConfig;
use aag::labels::FeatureVector;
use aag::synth::mesh::{cuboid, prism, Material, Mesh, Place};
use aag::synth::{self, Model, ModelBaseKind, NoiseLevel, SensorNoise, TurntableCamera};
use assert_cmd::Command;

fn fv(v: &[u32]) -> FeatureVector {
    FeatureVector(v.to_vec())
}

fn single(part: aag::synth::mesh::Part, place: Place) -> Model {
    let mut m = Mesh::default();
    let mat = m.material(Material::rgb(200, 80, 60));
    m.add(part, place, mat);
    Model::new("test", ModelBaseKind::Polyhedra, m)
}

fn small_camera(steps: u32) -> TurntableCamera {
    TurntableCamera {
        width: 64,
        height: 48,
        steps,
        ..TurntableCamera::default()
    }
}

/// A unit cube, default camera (320×240, 200 steps, elevation 30°),
/// default tolerances (5°, 30 px, 60 px²) but no contrast criterion
/// (`min_contrast_grey` 0: every visible crease and face counts, which is
/// what the geometry below works out; the contrast criterion can only
/// remove lines and join regions, checked at the end). Bounding sphere radius √3/2, so
/// the scale is 0.92·240/√3 ≈ 127 px per unit: every cube edge is far above
/// 30 px and every visible face far above 60 px².
#[test]
fn cube_ground_truth_by_hand() {
    let cube = single(cuboid(1.0, 1.0, 1.0, false), Place::at(0.0, 0.0, 0.5));
    let cam = TurntableCamera::default();
    let cfg = geometric();
    // Step 0 (0°): the front face squarely and the top face from above;
    // the side faces are edge-on. h: bottom-front, top-front and top-back
    // edges. v: on each side the front vertical edge and the top face's
    // side edge (along y, which projects vertical) are collinear and merge
    // into one line: 2. r: front and top.
    assert_eq!(synth::ground_truth(&cube, &cam, 0, &cfg), fv(&[3, 2, 2]));
    // Step 50 (90°) is the same view of the cube.
    assert_eq!(synth::ground_truth(&cube, &cam, 50, &cfg), fv(&[3, 2, 2]));
    // Step 25 (45°): along the edge bisector, two side faces and the top.
    // An x- or y-edge turned by 45° projects at atan(0.5·tan 45°) = 26.6°
    // from horizontal (the plan is foreshortened by sin 30° = 0.5): no h.
    // v: the front corner edge and the two silhouette corner edges. r: 3.
    assert_eq!(synth::ground_truth(&cube, &cam, 25, &cfg), fv(&[0, 3, 3]));
    // Step 5 (9°): an x-edge projects at atan(0.5·tan 9°) = 4.5° (< 5°):
    // the three edges of step 0 are still horizontal; the y-edges project
    // at 72°. v: both silhouette edges and the front corner edge. r: the
    // side face is now 127·sin 9° ≈ 20 px wide and 110 px tall: 3.
    assert_eq!(synth::ground_truth(&cube, &cam, 5, &cfg), fv(&[3, 3, 3]));
    // Step 10 (18°): x-edges at atan(0.5·tan 18°) = 9.2° (> 5°): no h.
    assert_eq!(synth::ground_truth(&cube, &cam, 10, &cfg), fv(&[0, 3, 3]));
    contrast_only_removes(&cube, &cam);
}

/// The default tolerances without the contrast criterion.
fn geometric() -> DetectorConfig {
    DetectorConfig {
        min_contrast_grey: 0.0,
        ..DetectorConfig::default()
    }
}

/// With the default contrast threshold every count is at most the
/// geometric one, at every step (the criterion hides low-contrast edges and
/// joins low-contrast neighbours; it never adds), and the threshold
/// changes something somewhere (else it would be dead).
fn contrast_only_removes(m: &Model, cam: &TurntableCamera) {
    let (geo, def) = (geometric(), DetectorConfig::default());
    let mut fewer = 0;
    for s in (0..cam.steps).step_by(5) {
        let (g, d) = (
            synth::ground_truth(m, cam, s, &geo),
            synth::ground_truth(m, cam, s, &def),
        );
        assert!(
            g.0.iter().zip(&d.0).all(|(a, b)| b <= a),
            "step {s}: {g:?} vs {d:?}"
        );
        fewer += (g != d) as u32;
    }
    assert!(fewer > 0, "the contrast criterion changed no view");
}

/// A triangular prism: the isosceles triangle (−1, 0), (1, 0), (0, 1) in
/// the xz plane, extruded along y from −1 to 1. Bounding sphere radius 1.5,
/// scale 0.92·240/3 ≈ 74 px per unit.
#[test]
fn triangular_prism_ground_truth_by_hand() {
    let tri = [(-1.0, 0.0), (1.0, 0.0), (0.0, 1.0)];
    let p = single(
        prism(&tri, -1.0, 1.0),
        Place::at(0.0, 0.0, 0.0).rot(90.0, 0.0, 0.0),
    );
    let cam = TurntableCamera::default();
    let cfg = geometric();
    // Step 0: looking at the triangular end face; both slopes (normals
    // (±1, 0, 1)/√2, n·view = 0.35) are seen from above. h: the end face's
    // base edge (147 px). Its sloped edges project at 41°: not counted.
    // v: the ridge and the two bottom edges of the slopes run along y and
    // project vertical (74 px each): 3. The back end face and the bottom
    // face are back-facing. r: end face and two slopes.
    assert_eq!(synth::ground_truth(&p, &cam, 0, &cfg), fv(&[1, 3, 3]));
    // Step 50 (90°): side on. The near slope (n·view = 0.97) is the only
    // face seen; the far slope is back-facing and the ends are edge-on.
    // h: its bottom edge and the ridge. v: its two end edges have no
    // image-x extent: vertical (100 px). r: 1.
    assert_eq!(synth::ground_truth(&p, &cam, 50, &cfg), fv(&[2, 2, 1]));
    // Step 150 (270°): the same from the other side.
    assert_eq!(synth::ground_truth(&p, &cam, 150, &cfg), fv(&[2, 2, 1]));
    contrast_only_removes(&p, &cam);
}

#[test]
fn rendering_is_deterministic_and_seeded() {
    let m = synth::model_by_name("plane_1").unwrap();
    let cam = small_camera(10);
    let noise = SensorNoise::level(NoiseLevel::High);
    let a = synth::render_view(&m, &cam, 3, &noise, 7).unwrap();
    let b = synth::render_view(&m, &cam, 3, &noise, 7).unwrap();
    assert_eq!(a.as_raw(), b.as_raw(), "same seed, same bytes");
    let c = synth::render_view(&m, &cam, 3, &noise, 8).unwrap();
    assert_ne!(a.as_raw(), c.as_raw(), "another seed, other noise");
    let cfg = DetectorConfig::default();
    assert_eq!(
        synth::truth_sequence(&m, &cam, &cfg),
        synth::truth_sequence(&m, &cam, &cfg)
    );
}

#[test]
fn every_noise_knob_changes_pixels_and_never_truth() {
    let m = synth::model_by_name("O6").unwrap();
    let cam = small_camera(10);
    let clean = synth::render_view(&m, &cam, 2, &SensorNoise::none(), 1).unwrap();
    let knobs: Vec<(&str, SensorNoise)> = vec![
        (
            "gaussian",
            SensorNoise {
                gaussian_sigma: 5.0,
                ..SensorNoise::none()
            },
        ),
        (
            "blur",
            SensorNoise {
                blur_sigma: 1.0,
                ..SensorNoise::none()
            },
        ),
        (
            "light",
            SensorNoise {
                light_intensity_jitter: 0.2,
                ..SensorNoise::none()
            },
        ),
        (
            "light dir",
            SensorNoise {
                light_direction_jitter_deg: 10.0,
                ..SensorNoise::none()
            },
        ),
        (
            "table",
            SensorNoise {
                turntable_jitter_deg: 2.0,
                ..SensorNoise::none()
            },
        ),
        (
            "jpeg",
            SensorNoise {
                jpeg_quality: Some(50),
                ..SensorNoise::none()
            },
        ),
    ];
    for (name, n) in knobs {
        let img = synth::render_view(&m, &cam, 2, &n, 1).unwrap();
        assert_ne!(img.as_raw(), clean.as_raw(), "{name} changes the image");
    }
    // The truth API takes no noise at all; the CLI test below checks that
    // truth.json does not move with --noise either.
}

#[test]
fn built_in_model_bases_are_complete_and_distinct() {
    let cam = TurntableCamera {
        steps: 40,
        ..TurntableCamera::default()
    };
    let cfg = DetectorConfig::default();
    for (kind, n) in [(ModelBaseKind::Aircraft, 7), (ModelBaseKind::Polyhedra, 8)] {
        let models = kind.models();
        assert_eq!(models.len(), n);
        let seqs: Vec<Vec<FeatureVector>> = models
            .iter()
            .map(|m| synth::truth_sequence(m, &cam, &cfg))
            .collect();
        for (m, s) in models.iter().zip(&seqs) {
            let (aspects, classes) = synth::aspect_census(s);
            assert!(
                classes >= 2 && aspects >= 2,
                "{}: {aspects} aspects, {classes} classes",
                m.name
            );
        }
        for i in 0..n {
            for j in i + 1..n {
                assert_ne!(
                    seqs[i], seqs[j],
                    "{} and {}",
                    models[i].name, models[j].name
                );
            }
        }
        if kind == ModelBaseKind::Aircraft {
            for (m, s) in models.iter().zip(&seqs) {
                assert!(
                    s.iter().any(|v| v.0[2] > 0),
                    "{} shows a circle somewhere",
                    m.name
                );
            }
        }
    }
}

fn aag() -> Command {
    Command::cargo_bin("aag").unwrap()
}

#[test]
fn cli_writes_the_documented_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("data");
    aag()
        .args([
            "synth", "O1", "O5", "--steps", "4", "--size", "48x32", "--seed", "3", "--quiet",
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    for o in ["O1", "O5"] {
        for k in 0..4 {
            let p = out.join(o).join(format!("img_{k:03}.png"));
            let img = image::open(&p).unwrap();
            assert_eq!((img.width(), img.height()), (48, 32));
        }
        let labels = aag::io::load_labels(&out.join(o).join("truth.json")).unwrap();
        assert_eq!(labels.len(), 1);
        let l = &labels[0];
        assert_eq!(l.object, o);
        assert_eq!(l.features, ["h", "v", "r"]);
        assert_eq!(l.topology, aag::Topology::Circle { sites: 4 });
        let truth = l.truth.clone().unwrap();
        assert_eq!(truth.len(), 4);
        assert!(l
            .sites
            .iter()
            .zip(&truth)
            .all(|(s, t)| s.as_ref() == Some(t)));
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["model_base"], "polyhedra");
    assert_eq!(manifest["seed"], 3);
    assert_eq!(manifest["objects"][1]["object"], "O5");
    assert_eq!(manifest["objects"][1]["images"][3], "img_003.png");
    assert!(manifest["noise"]["gaussian_sigma"].is_number());
    // Nothing else is left behind (no staging folder).
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["O1", "O5", "manifest.json"]);
}

#[test]
fn cli_truth_does_not_depend_on_noise_and_images_do_on_seed() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, noise: &str, seed: &str| {
        let out = dir.path().join(name);
        aag()
            .args([
                "synth", "heli_2", "--steps", "6", "--size", "64x48", "--quiet",
            ])
            .args(["--noise", noise, "--seed", seed])
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        out
    };
    let a = run("a", "none", "1");
    let b = run("b", "high", "1");
    let c = run("c", "high", "1");
    let d = run("d", "high", "2");
    let truth = |p: &std::path::Path| {
        aag::io::load_labels(&p.join("heli_2/truth.json")).unwrap()[0]
            .truth
            .clone()
    };
    assert_eq!(truth(&a), truth(&b));
    let img = |p: &std::path::Path| std::fs::read(p.join("heli_2/img_004.png")).unwrap();
    assert_ne!(img(&a), img(&b));
    assert_eq!(img(&b), img(&c), "same seed, byte-identical files");
    assert_ne!(img(&c), img(&d));
}

#[test]
fn cli_rejects_bad_arguments_with_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let bad: &[&[&str]] = &[
        &["synth", "O1", "--size", "10x10"],
        &["synth", "O1", "--size", "big"],
        &["synth", "O1", "--steps", "0"],
        &["synth", "O1", "--elevation", "100"],
        &["synth", "O1", "--noise", "loud"],
        &["synth", "O1", "--jpeg", "101"],
        &["synth", "O1", "--blur", "-1"],
        &["synth", "no_such_plane"],
        &["synth", "O1", "heli_1"],
        &["synth", "O1", "--sheet", "0"],
    ];
    let bad_detector = dir.path().join("detector.json");
    std::fs::write(&bad_detector, r#"{"min_line_length_px": -3}"#).unwrap();
    let not_json = dir.path().join("not.json");
    std::fs::write(&not_json, "min_line_length_px = 3").unwrap();
    let d1 = ["synth", "O1", "--detector", bad_detector.to_str().unwrap()];
    let d2 = ["synth", "O1", "--detector", not_json.to_str().unwrap()];
    let d3 = ["synth", "O1", "--detector", "/no/such/detector.json"];
    let bad: Vec<&[&str]> = bad
        .iter()
        .copied()
        .chain([&d1[..], &d2[..], &d3[..]])
        .collect();
    for args in bad {
        crate::helpers::refused_leaving_nothing(args, &out);
    }
}
