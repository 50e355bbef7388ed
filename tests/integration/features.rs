//! Feature extraction: the detectors on tiny literal images and on
//! rendered views with known truth, the backends' parity, and the `aag
//! extract` / `aag run` command lines including bad input.

use std::path::Path;

use aag::features::{self, Backend, ExtractorConfig, Feature};
use aag::synth::{self, SensorNoise, TurntableCamera};
use aag::FeatureVector;
use assert_cmd::Command;

use crate::helpers::fails_with;
use image::{GrayImage, Luma, Rgb, RgbImage};
use imageproc::drawing::{draw_filled_circle_mut, draw_filled_rect_mut};
use imageproc::rect::Rect;

const ALL: [Feature; 4] = [Feature::H, Feature::V, Feature::C, Feature::R];

fn canvas(w: u32, h: u32) -> GrayImage {
    GrayImage::from_pixel(w, h, Luma([40]))
}

/// A filled 120×80 rectangle (grey 200 on 40) in a 200×150 image: its
/// four sides are two horizontal lines of 120 px and two vertical lines
/// of 80 px (all ≥ 30 px), no circle, and one non-background region (the
/// inside; the outside touches the border).
fn rectangle() -> GrayImage {
    let mut img = canvas(200, 150);
    draw_filled_rect_mut(&mut img, Rect::at(40, 35).of_size(120, 80), Luma([200]));
    img
}

#[test]
fn a_drawn_rectangle_gives_2_h_and_2_v() {
    let c = features::detect_rust(&rectangle(), &ALL, &ExtractorConfig::default());
    assert_eq!((c.h, c.v, c.c, c.r), (2, 2, 0, 1), "{c:?}");
}

/// A filled disc of radius 30 (≥ r_min 4, ≤ r_max 0.5·150/2 = 37.5): one
/// circle with its whole rim visible; no straight line of 30 px.
#[test]
fn a_drawn_circle_gives_1_c() {
    let mut img = canvas(200, 150);
    draw_filled_circle_mut(&mut img, (100, 75), 30, Luma([210]));
    let c = features::detect_rust(&img, &ALL, &ExtractorConfig::default());
    assert_eq!(c.c, 1, "{c:?}");
    assert_eq!((c.h, c.v), (0, 0), "{c:?}");
}

/// Three separated 30×30 squares (900 px ≥ 60 px each, minus the few
/// boundary pixels of the thresholded gradient): three regions.
#[test]
fn three_separated_blobs_give_3_regions() {
    let mut img = canvas(200, 100);
    for x in [20, 85, 150] {
        draw_filled_rect_mut(&mut img, Rect::at(x, 35).of_size(30, 30), Luma([220]));
    }
    let c = features::detect_rust(&img, &[Feature::R], &ExtractorConfig::default());
    assert_eq!(c.r, 3, "{c:?}");
}

/// An empty (uniform) image has no features at all.
#[test]
fn a_blank_image_has_no_features() {
    let c = features::detect_rust(&canvas(64, 48), &ALL, &ExtractorConfig::default());
    assert_eq!(c, features::FeatureCounts::default());
}

/// The grey image of view `step` of `m` under `noise` (data-set seed 1).
fn rendered_grey(
    m: &synth::Model,
    cam: &TurntableCamera,
    step: u32,
    noise: &SensorNoise,
) -> GrayImage {
    let img = synth::render_view(m, cam, step, noise, 1).unwrap();
    image::DynamicImage::ImageRgb8(img).to_luma8()
}

/// The Rust backend's vector of that view and the exact truth.
fn detected_and_truth(
    m: &synth::Model,
    cam: &TurntableCamera,
    step: u32,
    noise: &SensorNoise,
    feats: &[Feature],
) -> (FeatureVector, FeatureVector) {
    let cfg = ExtractorConfig::default();
    let g = rendered_grey(m, cam, step, noise);
    let got = features::feature_vector(&g, feats, &cfg, Backend::Rust).unwrap();
    (got, synth::ground_truth(m, cam, step, &cfg.detector))
}

/// Rendered views of the polyhedron O1 (noise none), against the exact
/// ground truth. The floors are below what was measured (per feature on
/// these 8 views; see docs/features.md for the full table) so that they
/// catch a broken detector, not a small change.
#[test]
fn rendered_views_agree_with_the_ground_truth() {
    let m = synth::model_by_name("O1").unwrap();
    let cam = TurntableCamera {
        steps: 8,
        ..TurntableCamera::default()
    };
    let mut ok = [0; 3];
    let mut exact = 0;
    for s in 0..cam.steps {
        let (got, truth) = detected_and_truth(
            &m,
            &cam,
            s,
            &SensorNoise::none(),
            &[Feature::H, Feature::V, Feature::R],
        );
        exact += (got == truth) as u32;
        for (n, (g, t)) in ok.iter_mut().zip(got.0.iter().zip(&truth.0)) {
            // Counts within one of the truth.
            *n += ((*g as i64 - *t as i64).abs() <= 1) as u32;
        }
    }
    eprintln!("views within ±1 of truth per feature (h, v, r): {ok:?} of 8; whole vector exact: {exact} of 8");
    // Measured (issue #4 detectors and truth): [8, 8, 8] within ±1 and
    // 4 of 8 exact whole vectors; floors one view below.
    assert!(exact >= 3, "whole vector exact on {exact} of 8 views");
    assert!(
        ok.iter().all(|&n| n >= 7),
        "views within ±1 of truth per feature: {ok:?} of 8"
    );
}

/// Model Base I: rendered aircraft views at `medium` noise against the
/// exact truth, per feature exact (h, v, c) and the whole ⟨h v c⟩.
#[test]
fn rendered_aircraft_views_agree_with_the_ground_truth() {
    let cam = TurntableCamera {
        steps: 10,
        ..TurntableCamera::default()
    };
    let noise = SensorNoise::level(synth::NoiseLevel::Medium);
    let (mut ok, mut exact, mut n) = ([0; 3], 0, 0);
    for name in ["heli_1", "plane_2", "biplane"] {
        let m = synth::model_by_name(name).unwrap();
        for s in 0..cam.steps {
            let (got, truth) =
                detected_and_truth(&m, &cam, s, &noise, &[Feature::H, Feature::V, Feature::C]);
            n += 1;
            exact += (got == truth) as u32;
            for (k, (g, t)) in ok.iter_mut().zip(got.0.iter().zip(&truth.0)) {
                *k += (g == t) as u32;
            }
        }
    }
    eprintln!("aircraft views exact per feature (h, v, c): {ok:?} of {n}; whole vector: {exact}");
    // Measured: [22, 22, 28] of 30 per feature and 15 of 30 whole vectors
    // (with the session-2 lines — 18 px, holes of 4 px bridged by the
    // walk, no end extension — the whole vector was right on about 1 view
    // in 10); floors a few views below.
    assert!(exact >= 12, "whole vector exact on {exact} of {n} views");
    assert!(
        ok[0] >= 19 && ok[1] >= 19 && ok[2] >= 25,
        "exact per feature (h, v, c): {ok:?} of {n}"
    );
}

/// Measured: 36 of 36 per-feature counts within ±1 (noise-free views;
/// 34 of 36 between the session-3 line changes and the OpenCV blur taking
/// the Rust kernel size); the floor is 90 %.
#[cfg(feature = "opencv")]
#[test]
fn the_backends_agree_on_rendered_views() {
    let cfg = ExtractorConfig::default();
    let mut agree = 0;
    let mut n = 0;
    for name in ["O1", "plane_2"] {
        let m = synth::model_by_name(name).unwrap();
        let cam = TurntableCamera {
            steps: 6,
            ..TurntableCamera::default()
        };
        let feats = if name == "O1" {
            [Feature::H, Feature::V, Feature::R]
        } else {
            [Feature::H, Feature::V, Feature::C]
        };
        for s in 0..cam.steps {
            let g = rendered_grey(&m, &cam, s, &SensorNoise::none());
            let a = features::feature_vector(&g, &feats, &cfg, Backend::Rust).unwrap();
            let b = features::feature_vector(&g, &feats, &cfg, Backend::OpenCv).unwrap();
            for k in 0..3 {
                agree += ((a.0[k] as i64 - b.0[k] as i64).abs() <= 1) as u32;
                n += 1;
            }
        }
    }
    eprintln!("backend agreement (per feature, within ±1): {agree} of {n}");
    assert!(
        agree * 10 >= n * 9,
        "per-feature agreement within ±1: {agree} of {n}"
    );
}

// ---- command line ----

fn aag() -> Command {
    Command::cargo_bin("aag").unwrap()
}

fn save(dir: &Path, name: &str, img: &GrayImage) {
    img.save(dir.join(name)).unwrap();
}

/// A folder of `n` views: even views a rectangle, odd views blank.
fn views(dir: &Path, n: usize) {
    for i in 0..n {
        let img = if i % 2 == 0 {
            rectangle()
        } else {
            canvas(200, 150)
        };
        save(dir, &format!("img_{i}.png"), &img);
    }
}

fn sites(out: &Path) -> Vec<serde_json::Value> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    v["sites"].as_array().unwrap().clone()
}

#[test]
fn extract_takes_images_in_natural_order_and_states_the_count() {
    let d = tempfile::tempdir().unwrap();
    // img_0 … img_11: natural order puts img_2 before img_10, so the
    // rectangles (even indices) alternate with blanks.
    views(d.path(), 12);
    std::fs::write(d.path().join("notes.txt"), "not an image").unwrap();
    let out = d.path().join("out/labels.json");
    aag()
        .args([
            "extract",
            d.path().to_str().unwrap(),
            "--features",
            "hvr",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success()
        .stderr(predicates::str::contains("12 views"));
    let s = sites(&out);
    assert_eq!(s.len(), 12);
    for (i, v) in s.iter().enumerate() {
        let want = if i % 2 == 0 {
            serde_json::json!([2, 2, 1])
        } else {
            serde_json::json!([0, 0, 0])
        };
        assert_eq!(v, &want, "site {i}");
    }
}

#[test]
fn a_manifest_sets_the_order() {
    let d = tempfile::tempdir().unwrap();
    save(d.path(), "a.png", &rectangle());
    save(d.path(), "b.bmp", &canvas(200, 150));
    std::fs::write(d.path().join("manifest.txt"), "# order\nb.bmp\na.png\n").unwrap();
    let out = d.path().join("l.json");
    aag()
        .args([
            "-q",
            "extract",
            d.path().to_str().unwrap(),
            "--features",
            "h,v",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(
        sites(&out),
        vec![serde_json::json!([0, 0]), serde_json::json!([2, 2])]
    );
}

#[test]
fn colour_and_other_formats_are_read() {
    let d = tempfile::tempdir().unwrap();
    let rgb = RgbImage::from_fn(200, 150, |x, y| {
        if (40..160).contains(&x) && (35..115).contains(&y) {
            Rgb([220, 200, 180])
        } else {
            Rgb([30, 40, 50])
        }
    });
    rgb.save(d.path().join("v_1.jpg")).unwrap();
    rgb.save(d.path().join("v_2.tiff")).unwrap();
    let out = d.path().join("l.json");
    aag()
        .args([
            "-q",
            "extract",
            d.path().to_str().unwrap(),
            "--features",
            "hv",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(sites(&out), vec![serde_json::json!([2, 2]); 2]);
}

#[test]
fn empty_folder_and_folder_without_images_are_bad_input() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("l.json");
    fails_with(
        aag()
            .args(["extract", d.path().to_str().unwrap(), "--out"])
            .arg(&out),
        &["empty"],
    );
    std::fs::write(d.path().join("readme.txt"), "hello").unwrap();
    fails_with(
        aag()
            .args(["extract", d.path().to_str().unwrap(), "--out"])
            .arg(&out),
        &["no images"],
    );
    assert!(!out.exists());
}

/// CRC-32 (IEEE) of PNG chunks, to write PNG headers by hand.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A PNG that is only a signature and an IHDR chunk of the given size.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut chunk = b"IHDR".to_vec();
    chunk.extend(w.to_be_bytes());
    chunk.extend(h.to_be_bytes());
    chunk.extend([8, 0, 0, 0, 0]); // 8-bit grey, no interlace
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    out.extend(13u32.to_be_bytes());
    out.extend(&chunk);
    out.extend(crc32(&chunk).to_be_bytes());
    out
}

#[test]
fn corrupt_images_fail_or_become_null_sites() {
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("truncated", {
            let mut b = Vec::new();
            rectangle()
                .write_to(&mut std::io::Cursor::new(&mut b), image::ImageFormat::Png)
                .unwrap();
            b.truncate(b.len() / 2);
            b
        }),
        ("text", b"this is not a PNG at all".to_vec()),
        ("zero", png_header(0, 0)),
        ("huge", png_header(50_000, 50_000)),
    ];
    for (what, bytes) in cases {
        let d = tempfile::tempdir().unwrap();
        views(d.path(), 3);
        std::fs::write(d.path().join("img_1.png"), &bytes).unwrap();
        let out = d.path().join("l.json");
        fails_with(&mut extract_hv(d.path(), &out, &[]), &["img_1.png"]);
        assert!(!out.exists(), "{what}");
        extract_hv(d.path(), &out, &["--skip-unreadable"])
            .assert()
            .success()
            .stderr(predicates::str::contains("img_1.png"));
        let s = sites(&out);
        assert!(s[1].is_null(), "{what}: {s:?}");
        assert_eq!(s[0], serde_json::json!([2, 2]), "{what}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(
            v["source"]["skipped"],
            serde_json::json!(["img_1.png"]),
            "{what}"
        );
    }
}

/// `aag extract DIR --features hv EXTRA --out OUT`.
fn extract_hv(dir: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut cmd = aag();
    cmd.args(["extract", dir.to_str().unwrap(), "--features", "hv"])
        .args(extra)
        .arg("--out")
        .arg(out);
    cmd
}

#[test]
fn mixed_sizes_need_resize() {
    let d = tempfile::tempdir().unwrap();
    save(d.path(), "img_0.png", &rectangle());
    // Half size: the rectangle scales to 60×40, still 2 h and 2 v after
    // resizing back to 200×150.
    let small =
        image::imageops::resize(&rectangle(), 100, 75, image::imageops::FilterType::Triangle);
    save(d.path(), "img_1.png", &small);
    let out = d.path().join("l.json");
    fails_with(&mut extract_hv(d.path(), &out, &[]), &["--resize"]);
    aag()
        .args([
            "-q",
            "extract",
            d.path().to_str().unwrap(),
            "--features",
            "hv",
            "--resize",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(sites(&out).len(), 2);
}

#[test]
fn bad_options_are_rejected_before_reading() {
    let d = tempfile::tempdir().unwrap();
    views(d.path(), 2);
    let out = d.path().join("l.json");
    for args in [["--features", "hvx"], ["--backend", "matlab"]] {
        fails_with(
            aag()
                .args(["extract", d.path().to_str().unwrap()])
                .args(args)
                .arg("--out")
                .arg(&out),
            &[],
        );
    }
    #[cfg(not(feature = "opencv"))]
    fails_with(
        aag()
            .args([
                "extract",
                d.path().to_str().unwrap(),
                "--backend",
                "opencv",
                "--out",
            ])
            .arg(&out),
        &["--features opencv"],
    );
}

#[test]
fn run_extracts_and_builds_a_model_base() {
    let d = tempfile::tempdir().unwrap();
    let base = d.path().join("mb");
    for o in ["box_a", "box_b"] {
        let dir = base.join(o);
        std::fs::create_dir_all(&dir).unwrap();
        views(&dir, 20);
    }
    let out = d.path().join("out");
    aag()
        .args([
            "-q",
            "run",
            base.to_str().unwrap(),
            "--features",
            "hvr",
            "--theta-min",
            "1",
            "--theta-p",
            "1",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    for f in [
        "labels/box_a.json",
        "labels/box_b.json",
        "box_a.aag.json",
        "box_b.aag.json",
        "summary.json",
        "summary.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    assert_eq!(sites(&out.join("labels/box_a.json")).len(), 20);
}

/// `aag demo --source images` renders a built-in model base on the fly,
/// extracts, builds and writes the same files as the simulated demo (3
/// sites per object keep it small); an unknown backend is bad input (2).
#[test]
fn demo_runs_on_rendered_images() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("demo");
    let o = aag()
        .args([
            "-q",
            "demo",
            "--source",
            "images",
            "--model-base",
            "polyhedra",
            "--datasets",
            "1",
            "--sites",
            "3",
            "--noise",
            "low",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let text = String::from_utf8_lossy(&o.get_output().stdout).to_string();
    assert!(text.contains("8 objects × 3 rendered views"), "{text}");
    assert!(text.contains("Table I"), "{text}");
    // Polyhedra are set beside the paper's Model Base II column (43.99 is
    // its S(I)), not Model Base I's (138.85).
    assert!(text.contains("paper: Model Base II"), "{text}");
    assert!(text.contains("43.99") && !text.contains("138.85"), "{text}");
    for f in [
        "labels/O1.json",
        "O8.aag.json",
        "summary.json",
        "demo-tables.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    assert_eq!(sites(&out.join("labels/O1.json")).len(), 3);
    let bad = d.path().join("bad");
    fails_with(
        aag()
            .args([
                "-q",
                "demo",
                "--source",
                "images",
                "--backend",
                "matlab",
                "--out",
            ])
            .arg(&bad),
        &[],
    );
    assert!(!bad.exists());
}

/// The library's folder pipeline (`aag::io::extract_folder`, what `aag
/// extract` calls) gives the CLI's labels byte for byte, and reports one
/// start and one tick per image.
#[test]
fn the_library_folder_pipeline_is_what_extract_writes() {
    use std::sync::atomic::{AtomicU64, Ordering};
    struct Count(AtomicU64, AtomicU64);
    impl aag::progress::Progress for Count {
        fn start(&self, what: &str, total: u64) {
            assert_eq!((what, total), ("cube", 5));
            self.0.fetch_add(1, Ordering::Relaxed);
        }
        fn tick(&self) {
            self.1.fetch_add(1, Ordering::Relaxed);
        }
    }
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("cube");
    std::fs::create_dir(&dir).unwrap();
    views(&dir, 5);
    let out = d.path().join("l.json");
    aag()
        .args([
            "-q",
            "extract",
            dir.to_str().unwrap(),
            "--features",
            "hv",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let mut cfg = aag::features::folder::FolderConfig::new(vec![Feature::H, Feature::V]);
    cfg.thumbnail_width = Some(8);
    let count = Count(AtomicU64::new(0), AtomicU64::new(0));
    let got = aag::io::extract_folder(&dir, &cfg, &count).unwrap();
    assert_eq!(got.labels.to_json(), std::fs::read_to_string(&out).unwrap());
    assert_eq!(count.0.load(Ordering::Relaxed), 1);
    assert_eq!(count.1.load(Ordering::Relaxed), 5);
    assert!(got.skipped.is_empty());
    assert_eq!(got.thumbnails.map(|t| t.iter().flatten().count()), Some(5));
}
