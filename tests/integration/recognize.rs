//! Active recognition (Section V): exact views are always recognised, the
//! CLI's trials are deterministic and correct on noise-free renderings,
//! images and `--interactive`, bad input.

use aag::aag::document::{documents, file_stem};
use aag::aag::{build_model_base, BuilderConfig};
use aag::labels::{FeatureVector, ModelBase, RawAspectData, Topology};
use aag::metrics::DemeritConfig;
use aag::recognize::trials::{recognise, View};
use aag::recognize::{KnowledgeBase, RecognizeConfig};
use aag::synth::{self, TurntableCamera};

use super::helpers::{aag, fails_with, stdout_of};

fn raw(name: &str, features: &[&str], sites: Vec<FeatureVector>) -> RawAspectData {
    RawAspectData {
        object: name.into(),
        features: features.iter().map(|s| s.to_string()).collect(),
        topology: Topology::Circle { sites: sites.len() },
        sites: sites.iter().cloned().map(Some).collect(),
        truth: Some(sites),
        directions: None,
        source: None,
    }
}

/// True when `a` is a rotation of `b` (then no view sequence tells them
/// apart).
fn rotation_of(a: &[FeatureVector], b: &[FeatureVector]) -> bool {
    a.len() == b.len() && (0..a.len()).any(|r| (0..a.len()).all(|j| a[(j + r) % a.len()] == b[j]))
}

/// With an ideal detector (views = the exact truth, and the model base
/// built from the same truth), every (object, start step) of Model Base II
/// on a 40-step turntable is recognised, with both knowledge bases (the
/// AAG's with the ASSOC_TABLE alone).
#[test]
fn exact_views_are_always_recognised() {
    let cam = TurntableCamera {
        width: 80,
        height: 60,
        steps: 40,
        ..TurntableCamera::default()
    };
    let cfg = aag::features::config::DetectorConfig::default();
    let models = synth::model_base_ii();
    let truth: Vec<Vec<FeatureVector>> = models
        .iter()
        .map(|m| synth::truth_sequence(m, &cam, &cfg))
        .collect();
    for i in 0..truth.len() {
        for j in 0..i {
            assert!(
                !rotation_of(&truth[i], &truth[j]),
                "{} and {} look alike from every side",
                models[i].name,
                models[j].name
            );
        }
    }
    let mb = ModelBase::new(
        models
            .iter()
            .zip(&truth)
            .map(|(m, t)| raw(&m.name, &["h", "v", "r"], t.clone()))
            .collect(),
    )
    .unwrap();
    let out = build_model_base(&mb, &BuilderConfig::default()).unwrap();
    let (docs, _) = documents(&mb, &out, &DemeritConfig::default());
    // The default likelihood (λ = 0.5, μ = 0.95), planning by the raw
    // labels (for a raw knowledge base that is its own labels). Planning by
    // the AAG's cleaned labels (the default) leaves O5 and O8 undecided
    // from some starts, because the builder merged away the short aspect
    // that tells them apart and the planner never visits it; the first
    // pass, with λ = 0.5, μ = 0, decided O2 from step 21 as O6
    // (docs/recognition.md).
    {
        let probability = aag::recognize::ProbabilityConfig::default();
        let rc = RecognizeConfig {
            planner: aag::recognize::PlannerConfig {
                max_views: 12,
                predict_raw: true,
                ..Default::default()
            },
            probability,
        };
        for kb in [
            KnowledgeBase::from_raw(&docs).unwrap(),
            KnowledgeBase::from_aag(&docs).unwrap(),
        ] {
            let mut views = 0;
            for (o, t) in truth.iter().enumerate() {
                for start in 0..t.len() {
                    let r = recognise(&kb, &rc, |d| {
                        Ok(View {
                            observed: t[(start + d) % t.len()].clone(),
                            truth: Some(t[(start + d) % t.len()].clone()),
                        })
                    })
                    .unwrap();
                    assert!(
                        r.decided && r.answer == o,
                        "{:?} {:?}: {} at {start} → {} after {} views (p {}, moves {:?})",
                        kb.kind,
                        rc.probability,
                        models[o].name,
                        kb.objects[r.answer].name,
                        r.views,
                        r.p,
                        r.moves
                    );
                    assert_eq!(r.detection_errors, 0);
                    views += r.views;
                }
            }
            // Every recognition needs at least one view; a shared first view
            // needs a planned move.
            assert!(views >= 320, "{views}");
        }
    }
}

/// The same trials twice — once on one thread — give byte-identical
/// records; on noise-free renderings the raw knowledge base (whose data are
/// exactly what the detector sees again) is always right.
#[test]
fn cli_trials_are_deterministic_and_right_without_noise() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, threads: &str| {
        let out = dir.path().join(name);
        aag()
            .args([
                "recognize",
                "--model-base",
                "builtin:polyhedra",
                "--steps",
                "24",
                "--size",
                "80x60",
                "--noise",
                "none",
                "--trials",
                "8",
                "--seed",
                "5",
                "--knowledge",
                "raw",
                "--quiet",
                "--threads",
                threads,
                "--out",
            ])
            .arg(&out)
            .assert()
            .success()
            .stdout(predicates::str::contains("| raw"));
        std::fs::read(out).unwrap()
    };
    let a = run("a.jsonl", "2");
    let b = run("b.jsonl", "1");
    assert_eq!(a, b, "same seed → same trials");
    let text = String::from_utf8(a).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 9, "8 trials and the totals");
    for l in &lines[..8] {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        assert_eq!(v["correct"], true, "{l}");
        assert!(v["views"].as_u64().unwrap() >= 1);
    }
    let totals: serde_json::Value = serde_json::from_str(lines[8]).unwrap();
    assert_eq!(totals["totals"][0]["correct"], 8);
}

/// A folder model base of two literal objects over 20 steps, whose class
/// `blank` (what the detector reports on a plain image) covers all of A and
/// half of B; the other half of B is ⟨9 9 9⟩.
fn literal_model_base(dir: &std::path::Path) -> std::path::PathBuf {
    let img = image::GrayImage::from_pixel(64, 48, image::Luma([128]));
    let feats = aag::features::parse_features("hvr").unwrap();
    let blank =
        aag::features::feature_vector(&img, &feats, &Default::default(), Default::default())
            .unwrap();
    let other = FeatureVector(vec![9, 9, 9]);
    let a = vec![blank.clone(); 20];
    let b: Vec<FeatureVector> = (0..20)
        .map(|j| if j < 10 { blank.clone() } else { other.clone() })
        .collect();
    let mb = ModelBase::new(vec![
        raw("A", &["h", "v", "r"], a),
        raw("B", &["h", "v", "r"], b),
    ])
    .unwrap();
    let out = build_model_base(&mb, &BuilderConfig::default()).unwrap();
    let (docs, _) = documents(&mb, &out, &DemeritConfig::default());
    let mbdir = dir.join("mb");
    std::fs::create_dir_all(&mbdir).unwrap();
    for d in &docs {
        std::fs::write(
            mbdir.join(format!("{}.aag.json", file_stem(&d.object))),
            serde_json::to_string(d).unwrap(),
        )
        .unwrap();
    }
    img.save(dir.join("blank.png")).unwrap();
    mbdir
}

#[test]
fn image_prints_hypotheses_and_the_next_move_and_interactive_reads_paths() {
    let dir = tempfile::tempdir().unwrap();
    let mb = literal_model_base(dir.path());
    let blank = dir.path().join("blank.png");
    // `aag recognize --model-base MB --image blank.png`.
    let on_blank = || {
        let mut c = aag();
        c.args(["recognize", "--model-base"])
            .arg(&mb)
            .arg("--image")
            .arg(&blank);
        c
    };
    // One blank view: A's 20 hypotheses against B's 10 → P(A) = 2/3, no
    // decision; a move is proposed.
    let text = stdout_of(&mut on_blank());
    assert!(text.contains("hypotheses"), "{text}");
    assert!(text.contains("objects: A 0.6"), "{text}");
    assert!(
        text.contains("next move: turn the turntable forward by"),
        "{text}"
    );
    // Interactive: blank again and again; every blank view keeps A's
    // hypotheses and removes B's consistent ones until A passes 0.9.
    let paths = format!("{0}\n{0}\n{0}\n{0}\n{0}\n", blank.display());
    let text = stdout_of(on_blank().arg("--interactive").write_stdin(paths));
    assert!(text.contains("decided: A"), "{text}");
    assert!(text.contains("view 2:"), "{text}");
    // An unreadable path on standard input is bad input, named.
    let bad = dir.path().join("nope.png");
    fails_with(
        on_blank()
            .arg("--interactive")
            .write_stdin(format!("{}\n", bad.display())),
        &["nope.png"],
    );
}

#[test]
fn bad_inputs_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing");
    fails_with(
        aag().args(["recognize", "--model-base"]).arg(&missing),
        &["missing"],
    );
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    fails_with(
        aag().args(["recognize", "--model-base"]).arg(&empty),
        &["not a model base"],
    );
    let broken = dir.path().join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    std::fs::write(broken.join("X.aag.json"), "{\"format\": \"aag/1\"").unwrap();
    fails_with(
        aag().args(["recognize", "--model-base"]).arg(&broken),
        &["X.aag.json", "not an AAG document"],
    );
    fails_with(
        aag().args(["recognize", "--model-base", "builtin:cars"]),
        &["builtin:cars"],
    );
    // A literal model base has no synth folder: trials cannot render it.
    let mb = literal_model_base(dir.path());
    fails_with(
        aag().args(["recognize", "--model-base"]).arg(&mb),
        &["--synth"],
    );
    // Unreadable and corrupt images.
    fails_with(
        aag()
            .args(["recognize", "--model-base"])
            .arg(&mb)
            .arg("--image")
            .arg(dir.path().join("none.png")),
        &["none.png"],
    );
    let corrupt = dir.path().join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
    fails_with(
        aag()
            .args(["recognize", "--model-base"])
            .arg(&mb)
            .arg("--image")
            .arg(&corrupt),
        &["corrupt.png"],
    );
    // Nonsense parameters.
    fails_with(
        aag()
            .args(["recognize", "--model-base"])
            .arg(&mb)
            .args(["--threshold", "1.5"]),
        &["--threshold"],
    );
}

/// The documented path: `aag synth` → `aag run` → `aag recognize DIR`; the
/// synth folder is found through labels/<object>.json, or given.
#[test]
fn trials_on_a_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("s");
    let r = dir.path().join("r");
    aag()
        .args([
            "synth",
            "polyhedra",
            "--steps",
            "16",
            "--size",
            "64x48",
            "--noise",
            "none",
            "-q",
            "--out",
        ])
        .arg(&s)
        .assert()
        .success();
    aag()
        .arg("run")
        .arg(&s)
        .arg("--out")
        .arg(&r)
        .args(["--no-report", "-q"])
        .assert()
        .success();
    let out = dir.path().join("t.jsonl");
    aag()
        .args(["recognize", "--model-base"])
        .arg(&r)
        .args(["--trials", "3", "--knowledge", "both", "-q", "--out"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicates::str::contains("| aag"));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text.lines().count(),
        7,
        "3 raw + 3 AAG trials and the totals"
    );
    // The same trials with the synth folder given explicitly.
    let out2 = dir.path().join("t2.jsonl");
    aag()
        .args(["recognize", "--model-base"])
        .arg(&r)
        .arg("--synth")
        .arg(&s)
        .args(["--trials", "3", "--knowledge", "both", "-q", "--out"])
        .arg(&out2)
        .assert()
        .success();
    assert_eq!(text, std::fs::read_to_string(&out2).unwrap());
}
