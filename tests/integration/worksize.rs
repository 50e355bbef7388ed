//! Full-size photos (issue #16): a folder of large JPEGs extracted at the
//! working size (`--work-size`, DCT-domain downscaled decoding) gives the
//! labels of the same views extracted at that size directly.

use std::path::Path;

use aag::experiment::images::scaled_detector;
use aag::features::ExtractorConfig;
use aag::labels::parse_labels;
use aag::synth::{render_view, ModelBaseKind, SensorNoise, TurntableCamera};
use image::imageops::FilterType;

use crate::helpers::{aag, fails_with};

/// Renders `steps` views of Model Base I's first aircraft at 640×480 into
/// `small/` (PNG) and, upscaled to 2000×1500, into `big/` (JPEG, quality
/// 95).
fn folders(dir: &Path, steps: u32) -> (std::path::PathBuf, std::path::PathBuf) {
    let model = ModelBaseKind::Aircraft.models().remove(0);
    let cam = TurntableCamera {
        width: 640,
        height: 480,
        steps,
        ..TurntableCamera::default()
    };
    let (small, big) = (dir.join("small"), dir.join("big"));
    std::fs::create_dir_all(&small).unwrap();
    std::fs::create_dir_all(&big).unwrap();
    for s in 0..steps {
        let img = render_view(&model, &cam, s, &SensorNoise::none(), 1).unwrap();
        img.save(small.join(format!("view_{s}.png"))).unwrap();
        let up = image::imageops::resize(&img, 2000, 1500, FilterType::Lanczos3);
        let mut f = std::io::BufWriter::new(
            std::fs::File::create(big.join(format!("view_{s}.jpg"))).unwrap(),
        );
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut f, 95)
            .encode_image(&up)
            .unwrap();
    }
    (small, big)
}

fn extract(folder: &Path, out: &Path, extra: &[&str]) -> aag::labels::RawAspectData {
    aag()
        .arg("extract")
        .arg(folder)
        .args(["--features", "hvc", "--object", "plane", "-q"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
    parse_labels(&std::fs::read_to_string(out).unwrap())
        .unwrap()
        .remove(0)
}

#[test]
fn large_jpegs_at_the_work_size_match_the_views_extracted_at_that_size() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 3;
    let (small, big) = folders(tmp.path(), steps);
    // The same views at 640×480, detected with the pixel lengths scaled
    // to 640 (×2), as the work size scales them.
    let mut cfg = ExtractorConfig::default();
    cfg.detector = scaled_detector(&cfg.detector, 2.0);
    let cfg_file = tmp.path().join("detector.json");
    std::fs::write(&cfg_file, serde_json::to_string(&cfg).unwrap()).unwrap();
    let direct = extract(
        &small,
        &tmp.path().join("small.json"),
        &["--config", cfg_file.to_str().unwrap()],
    );
    // Default work size 640: 2000×1500 → 640×480.
    let worked = extract(&big, &tmp.path().join("big.json"), &[]);
    let src = worked.source.as_ref().unwrap();
    assert_eq!(src["size"], serde_json::json!([2000, 1500]));
    assert_eq!(src["work_size"], serde_json::json!([640, 480]));
    assert_eq!(
        src["extractor"]["config"]["detector"],
        serde_json::to_value(&cfg.detector).unwrap()
    );
    // Equal feature vectors at most views; elsewhere within one of each
    // feature (the JPEG round trip and two resamplings move edges by a
    // fraction of a pixel).
    let (a, b) = (&direct.sites, &worked.sites);
    assert_eq!(a.len(), steps as usize);
    let equal = a.iter().zip(b).filter(|(x, y)| x == y).count();
    assert!(equal * 3 >= 2 * a.len(), "{a:?} against {b:?}");
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (x.as_ref().unwrap(), y.as_ref().unwrap());
        for (p, q) in x.0.iter().zip(&y.0) {
            assert!(p.abs_diff(*q) <= 1, "{x:?} against {y:?}");
        }
    }
    // --work-size 0 detects the full 2000×1500 images (nothing recorded).
    let full = extract(&big, &tmp.path().join("full.json"), &["--work-size", "0"]);
    assert!(full.source.as_ref().unwrap().get("work_size").is_none());
    // Views at or below the work size are untouched: the 640×480 folder
    // at the default equals --work-size 0.
    let a = extract(&small, &tmp.path().join("a.json"), &[]);
    let b = extract(&small, &tmp.path().join("b.json"), &["--work-size", "0"]);
    assert_eq!(a, b);
    for bad in ["5", "-1", "20000", "big"] {
        fails_with(
            aag()
                .arg("extract")
                .arg(&big)
                .args(["--work-size", bad, "--out"])
                .arg(tmp.path().join("x.json")),
            &["--work-size"],
        );
    }
}

#[test]
fn scaled_jpeg_decoding_is_close_to_decoding_whole_and_resizing() {
    // A smooth gradient with a dark square: the DCT-scaled decode then
    // resize differs from full decode then resize by a few grey levels.
    let img = image::RgbImage::from_fn(1600, 1200, |x, y| {
        let inside = (400..1200).contains(&x) && (300..900).contains(&y);
        let g = if inside {
            40
        } else {
            (100 + (x + y) / 20) as u8
        };
        image::Rgb([g, g, g])
    });
    let mut bytes = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, 90)
        .encode_image(&img)
        .unwrap();
    let p = Path::new("g.jpg");
    let fast = aag::features::folder::decode_image_at(p, &bytes, (320, 240)).unwrap();
    let slow = aag::features::folder::decode_image(p, &bytes)
        .unwrap()
        .resize_exact(320, 240, FilterType::Triangle);
    assert_eq!((fast.width(), fast.height()), (320, 240));
    let (f, s) = (fast.to_luma8(), slow.to_luma8());
    let worst = f
        .pixels()
        .zip(s.pixels())
        .map(|(a, b)| a[0].abs_diff(b[0]))
        .max()
        .unwrap();
    let mean = f
        .pixels()
        .zip(s.pixels())
        .map(|(a, b)| a[0].abs_diff(b[0]) as f64)
        .sum::<f64>()
        / (320.0 * 240.0);
    assert!(mean < 1.5 && worst < 40, "mean {mean}, worst {worst}");
    // A corrupt JPEG is a clear error naming the file.
    let e = aag::features::folder::decode_image_at(p, &bytes[..bytes.len() / 3], (320, 240));
    assert!(e.unwrap_err().to_string().contains("g.jpg"));
}
