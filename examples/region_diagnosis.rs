//! The region detector on image files: every counted component (area,
//! bounding box, mean colour) and a PNG of the labels, for both renderers'
//! views (issue #14: why ⟨r⟩ over- or under-counts).
//!
//! `cargo run --release --example region_diagnosis -- IMG... [--png OUT_DIR]`
//! (`DIAG_CONFIG` takes an `ExtractorConfig` as JSON.)

use aag::features::{edges, regions, scene, ExtractorConfig, Feature};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let png = args
        .iter()
        .position(|a| a == "--png")
        .and_then(|i| args.get(i + 1).cloned());
    let cfg: ExtractorConfig = match std::env::var("DIAG_CONFIG") {
        Ok(j) => serde_json::from_str(&j).expect("DIAG_CONFIG: JSON of ExtractorConfig"),
        Err(_) => ExtractorConfig::default(),
    };
    let t = &cfg.tuning;
    for path in args.iter().take_while(|a| *a != "--png") {
        let img = image::open(path).expect("an image").to_rgb8();
        let planes = scene::view_planes(&img, t.colour);
        let grad = edges::smoothed_gradient(&planes, t.smoothing_sigma, t.colour_gradient_weight);
        let edge = edges::canny_planes(&planes, t);
        let edge = Some(&edge).filter(|_| t.region_edges);
        let (labels, n) = regions::label_view(&grad, edge, &planes, None, t);
        let r = aag::features::detect_rust(&img, &[Feature::R], &cfg).r;
        let counted = regions::counted_regions(
            &labels,
            n,
            img.dimensions(),
            &planes,
            None,
            &cfg.detector,
            t,
        );
        println!("{path}: r = {r}, {n} components");
        for c in &counted {
            println!(
                "  counted #{}: area {}, mean {:?}, {} components",
                c.label,
                c.area,
                c.mean.map(|x| x.round()),
                c.labels.len()
            );
        }
        let counted_label: std::collections::HashMap<u32, u32> = counted
            .iter()
            .flat_map(|c| c.labels.iter().map(move |&l| (l, c.label)))
            .collect();
        let (w, h) = img.dimensions();
        let mut stats = vec![(0u32, [0u64; 3], [u32::MAX, u32::MAX, 0, 0], false); n as usize + 1];
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                let l = labels[i] as usize;
                if l == 0 {
                    continue;
                }
                let s = &mut stats[l];
                s.0 += 1;
                let p = img.get_pixel(x, y).0;
                for (acc, v) in s.1.iter_mut().zip(p) {
                    *acc += v as u64;
                }
                s.2 = [s.2[0].min(x), s.2[1].min(y), s.2[2].max(x), s.2[3].max(y)];
                s.3 |= x == 0 || y == 0 || x + 1 == w || y + 1 == h;
            }
        }
        for (l, (a, sum, bb, border)) in stats.iter().enumerate().skip(1) {
            if std::env::var("DIAG_VERBOSE").is_ok()
                && (*a >= cfg.detector.min_region_area_px || *border)
            {
                let m = sum.map(|s| s / (*a).max(1) as u64);
                println!(
                    "  #{l}: area {a}, box {bb:?}, mean {m:?}{}",
                    if *border { " (border)" } else { "" }
                );
            }
        }
        if let Some(dir) = &png {
            let out = image::RgbImage::from_fn(w, h, |x, y| {
                let l = labels[(y * w + x) as usize];
                if l == 0 {
                    image::Rgb([0, 0, 0])
                } else if let Some(&c) = counted_label.get(&l) {
                    let k = c.wrapping_mul(2654435761);
                    image::Rgb([
                        (k >> 8) as u8 | 128,
                        (k >> 16) as u8 | 128,
                        (k >> 24) as u8 | 128,
                    ])
                } else if std::env::var("DIAG_VERBOSE").is_err() {
                    image::Rgb([40, 40, 40])
                } else {
                    let k = l.wrapping_mul(2654435761);
                    image::Rgb([
                        (k >> 8) as u8 | 64,
                        (k >> 16) as u8 | 64,
                        (k >> 24) as u8 | 64,
                    ])
                }
            });
            let name = std::path::Path::new(path)
                .file_stem()
                .unwrap()
                .to_string_lossy();
            out.save(format!("{dir}/{name}-labels.png")).unwrap();
        }
    }
}
