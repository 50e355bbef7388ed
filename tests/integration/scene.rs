//! Colour views, cast shadows, and what `aag extract` is told about the
//! scene (`--roi`, `--mask`, `--background`), on drawn images.

use std::path::Path;

use aag::features::scene::{Roi, SceneConfig};
use aag::features::{self, Backend, ExtractorConfig, Feature};
use assert_cmd::Command;

use crate::helpers::fails_with;
use image::{Rgb, RgbImage};
use imageproc::drawing::draw_filled_rect_mut;
use imageproc::rect::Rect;
use predicates::prelude::PredicateBooleanExt;

const HVR: [Feature; 3] = [Feature::H, Feature::V, Feature::R];

/// Red and blue of the same Rec. 709 grey (109: 0.2126 r + 0.7152 g +
/// 0.0722 b, truncated, is 109.1 and 109.4).
const RED: Rgb<u8> = Rgb([180, 90, 90]);
const BLUE: Rgb<u8> = Rgb([60, 115, 200]);
/// A warm turntable cloth, its cast shadow (0.6 of its brightness, same
/// chromaticity), and a green object.
const FLOOR: Rgb<u8> = Rgb([170, 150, 120]);
const SHADOW: Rgb<u8> = Rgb([102, 90, 72]);
const GREEN: Rgb<u8> = Rgb([60, 150, 70]);

fn rect(img: &mut RgbImage, x: i32, y: i32, w: u32, h: u32, c: Rgb<u8>) {
    draw_filled_rect_mut(img, Rect::at(x, y).of_size(w, h), c);
}

/// Two 60×70 faces side by side, red and blue of equal grey, on a grey
/// floor.
fn two_hues() -> RgbImage {
    let mut img = RgbImage::from_pixel(200, 150, Rgb([50, 50, 50]));
    rect(&mut img, 40, 40, 60, 70, RED);
    rect(&mut img, 100, 40, 60, 70, BLUE);
    img
}

#[test]
fn two_faces_of_equal_grey_and_different_hue_are_two_regions() {
    let img = two_hues();
    let grey = image::DynamicImage::ImageRgb8(img.clone()).to_luma8();
    assert_eq!(grey.get_pixel(60, 60), grey.get_pixel(130, 60));
    let cfg = ExtractorConfig::default();
    let c = features::detect_rust(&img, &HVR, &cfg);
    // Two regions, and the shared side is a third vertical line.
    assert_eq!((c.h, c.v, c.r), (2, 3, 2), "{c:?}");
    // Read as grey, the two faces are one.
    let g = features::detect_rust(&grey, &HVR, &cfg);
    assert_eq!((g.h, g.v, g.r), (2, 2, 1), "{g:?}");
    let mut off = cfg.clone();
    off.tuning.colour = false;
    assert_eq!(features::detect_rust(&img, &HVR, &off), g);
}

#[test]
fn a_grey_valued_colour_image_reads_as_its_grey() {
    let mut img = RgbImage::from_pixel(200, 150, Rgb([40, 40, 40]));
    rect(&mut img, 40, 35, 120, 80, Rgb([200, 200, 200]));
    rect(&mut img, 70, 60, 30, 30, Rgb([120, 120, 120]));
    let grey = image::DynamicImage::ImageRgb8(img.clone()).to_luma8();
    let all = [Feature::H, Feature::V, Feature::C, Feature::R];
    let cfg = ExtractorConfig::default();
    assert_eq!(
        features::detect_rust(&img, &all, &cfg),
        features::detect_rust(&grey, &all, &cfg)
    );
}

/// A green box on the floor with its cast shadow beside it (the shadow
/// does not touch the border; a hard and a softened version).
fn shadowed(soft: bool) -> RgbImage {
    let mut img = RgbImage::from_pixel(200, 150, FLOOR);
    rect(&mut img, 95, 45, 50, 40, SHADOW);
    rect(&mut img, 60, 50, 50, 60, GREEN);
    if soft {
        imageproc::filter::gaussian_blur_f32(&img, 2.0)
    } else {
        img
    }
}

#[test]
fn a_cast_shadow_adds_no_region() {
    let cfg = ExtractorConfig::default();
    for soft in [false, true] {
        let img = shadowed(soft);
        let c = features::detect_rust(&img, &[Feature::R], &cfg);
        assert_eq!(c.r, 1, "soft {soft}: {c:?}");
        // Without the shadow rule the shadow is a second region.
        let mut off = cfg.clone();
        off.tuning.shadow_min_ratio = 1.0;
        let c = features::detect_rust(&img, &[Feature::R], &off);
        assert_eq!(c.r, 2, "soft {soft}: {c:?}");
    }
    // A region of another colour in the same place is no shadow.
    let mut img = shadowed(false);
    rect(&mut img, 111, 45, 34, 40, Rgb([150, 60, 60]));
    let c = features::detect_rust(&img, &[Feature::R], &cfg);
    assert_eq!(c.r, 2, "{c:?}");
}

#[cfg(feature = "opencv")]
#[test]
fn the_opencv_backend_reads_colour_and_shadows_alike() {
    let cfg = ExtractorConfig::default();
    for img in [two_hues(), shadowed(false), shadowed(true)] {
        let a = features::detect(&img, &HVR, &cfg, Backend::Rust).unwrap();
        let b = features::detect(&img, &HVR, &cfg, Backend::OpenCv).unwrap();
        assert_eq!(a, b);
    }
}

/// The view of the scene tests: the shadowed box, and a clutter of two
/// red and blue squares at the left edge (inside the frame, not touching
/// its border) that is in the empty turntable image too.
fn cluttered(with_object: bool) -> RgbImage {
    let mut img = if with_object {
        shadowed(false)
    } else {
        RgbImage::from_pixel(200, 150, FLOOR)
    };
    rect(&mut img, 8, 20, 25, 25, RED);
    rect(&mut img, 8, 90, 25, 25, BLUE);
    img
}

#[test]
fn roi_mask_and_background_remove_the_clutter() {
    let cfg = ExtractorConfig::default();
    let view = cluttered(true);
    let r = |scene: &SceneConfig| {
        features::detect_in_scene(&view, &[Feature::R], &cfg, scene, Backend::Rust)
            .unwrap()
            .r
    };
    // The box and the two clutter squares.
    assert_eq!(r(&SceneConfig::default()), 3);
    let roi = SceneConfig {
        roi: Some(Roi {
            x: 45,
            y: 0,
            width: 155,
            height: 150,
        }),
        ..Default::default()
    };
    assert_eq!(r(&roi), 1);
    let mask = SceneConfig {
        mask: Some(image::GrayImage::from_fn(200, 150, |x, _| {
            image::Luma([if x < 40 { 0 } else { 255 }])
        })),
        ..Default::default()
    };
    assert_eq!(r(&mask), 1);
    let bg = SceneConfig {
        background: Some(cluttered(false)),
        ..Default::default()
    };
    assert_eq!(r(&bg), 1);
    // A scene that does not fit the view is an error naming its field.
    let small = SceneConfig {
        background: Some(RgbImage::new(20, 20)),
        ..Default::default()
    };
    let e =
        features::detect_in_scene(&view, &[Feature::R], &cfg, &small, Backend::Rust).unwrap_err();
    assert!(e.to_string().contains("background"), "{e}");
}

// ---- command line ----

fn aag() -> Command {
    Command::cargo_bin("aag").unwrap()
}

fn folder(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    for i in 0..3 {
        cluttered(true)
            .save(dir.join(format!("img_{i}.png")))
            .unwrap();
    }
}

fn r_counts(out: &Path) -> Vec<u64> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    v["sites"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s[0].as_u64().unwrap())
        .collect()
}

#[test]
fn extract_takes_roi_mask_and_background() {
    let d = tempfile::tempdir().unwrap();
    let views = d.path().join("views");
    folder(&views);
    let mask = d.path().join("mask.png");
    image::GrayImage::from_fn(200, 150, |x, _| image::Luma([if x < 40 { 0 } else { 255 }]))
        .save(&mask)
        .unwrap();
    let empty = d.path().join("empty.png");
    cluttered(false).save(&empty).unwrap();
    let out = d.path().join("l.json");
    let run = |extra: &[&str]| {
        aag()
            .arg("extract")
            .arg(&views)
            .args(["--features", "r", "--out"])
            .arg(&out)
            .args(extra)
            .assert()
            .success();
        r_counts(&out)
    };
    assert_eq!(run(&[]), [3, 3, 3]);
    assert_eq!(run(&["--roi", "45,0,155,150"]), [1, 1, 1]);
    assert_eq!(run(&["--mask", mask.to_str().unwrap()]), [1, 1, 1]);
    assert_eq!(run(&["--background", empty.to_str().unwrap()]), [1, 1, 1]);
}

#[test]
fn bad_scene_options_exit_2_and_write_nothing() {
    let d = tempfile::tempdir().unwrap();
    let views = d.path().join("views");
    folder(&views);
    let small = d.path().join("small.png");
    RgbImage::new(20, 10).save(&small).unwrap();
    let missing = d.path().join("missing.png");
    let small_s = small.to_str().unwrap();
    let missing_s = missing.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["--roi", "10,10,0,20"], "--roi"),
        (&["--roi", "10,10,20"], "--roi"),
        (&["--roi", "150,10,60,20"], "--roi"),
        (&["--mask", missing_s], "missing.png"),
        (&["--mask", small_s], "--mask"),
        (&["--background", small_s], "small.png"),
        (&["--background", missing_s], "missing.png"),
    ];
    for (args, named) in cases {
        for cmd in ["extract", "run"] {
            let out = d.path().join(format!("out-{cmd}"));
            let target = if cmd == "extract" {
                out.join("l.json")
            } else {
                out.clone()
            };
            fails_with(
                aag()
                    .arg(cmd)
                    .arg(&views)
                    .args(["--features", "hvr", "--out"])
                    .arg(&target)
                    .args(args),
                &[named],
            );
            assert!(!out.exists(), "{cmd} {args:?} wrote {}", out.display());
        }
    }
}

#[test]
fn run_names_its_features_and_warns_when_the_manifest_disagrees() {
    let d = tempfile::tempdir().unwrap();
    let s = d.path().join("s");
    aag()
        .args([
            "-q", "synth", "O1", "--steps", "4", "--size", "80x60", "--out",
        ])
        .arg(&s)
        .assert()
        .success();
    let o = d.path().join("o");
    aag()
        .arg("run")
        .arg(&s)
        .arg("--out")
        .arg(&o)
        .args(["--theta-min", "1", "--theta-p", "1", "--n-min", "1"])
        .assert()
        .success()
        .stderr(predicates::str::contains(
            "features: hvr (from the folder's manifest.json)",
        ))
        .stderr(predicates::str::contains("warning").not());
    // The object page shows the four views and one view per aspect, as
    // embedded PNGs.
    let page = std::fs::read_to_string(o.join("report/objects/O1.html")).unwrap();
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(o.join("O1.aag.json")).unwrap()).unwrap();
    let aspects = doc["aspects"].as_array().unwrap().len();
    assert!(aspects >= 1);
    assert_eq!(page.matches("<figure>").count(), aspects);
    assert_eq!(page.matches("data:image/png;base64,").count(), 4 + aspects);
    assert!(!page.contains("src=\"http"));
    aag()
        .arg("run")
        .arg(&s)
        .arg("--out")
        .arg(d.path().join("o2"))
        .args(["--features", "hvc"])
        .args([
            "--theta-min",
            "1",
            "--theta-p",
            "1",
            "--n-min",
            "1",
            "--no-report",
        ])
        .assert()
        .success()
        .stderr(predicates::str::contains(
            "warning: --features hvc differs from the features hvr",
        ));
}
