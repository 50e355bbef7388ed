//! The region detector on image files: every counted component (area,
//! bounding box, mean colour) and a PNG of the labels, for both renderers'
//! views (issue #14: why ⟨r⟩ over- or under-counts).
//!
//! `cargo run --release --example region_diagnosis -- IMG... [--png OUT_DIR]`
//! (`DIAG_CONFIG` takes an `ExtractorConfig` as JSON.)
//!
//! `region_diagnosis --set DIR [--shades SHADES_DIR]`: every view of every
//! object of a set (`aag synth`'s or `scripts/mitsuba/render.sh`'s layout:
//! DIR/manifest.json, DIR/<object>/img_*), its detected regions matched
//! pixel by pixel against the truth's regions (`synth::region_map`, with
//! Mitsuba's measured shades from SHADES_DIR/<object>/shades.json), and
//! every wrong r explained by one cause per region too many or too few:
//!
//! - `floor`: a counted region lying mostly on the truth's background
//!   (floor texture; `shadow` when it is darker floor of the floor's
//!   chromaticity, a cast shadow);
//! - `split`: a second counted region inside one truth face;
//! - `sliver`: a counted region on a truth face below the truth's min area;
//! - `merged`: a truth face whose pixels mostly went to a region counted for
//!   another face (the truth's colour distance between the two given);
//! - `floor-joined`: a truth face the detector made background (its colour
//!   distance to the floor given);
//! - `small`: a truth face whose pixels went to components the detector did
//!   not count (below the min area after its boundary pixels are taken).
//!
//! With `--own-lights` (a set of `aag synth`, whose manifest gives the
//! noise and the seed): the truth's regions are also read under each
//! view's own lights (`synth::ViewJitter`: the key light's jitter the view
//! was rendered with; and, as a second reading, with the turntable's error
//! too), and the summary says how many views' r would differ from the
//! truth's (nominal lights) and how many of the detector's wrong views
//! those explain: the part of the r miss no detector can fix.

use std::collections::HashMap;
use std::path::Path;

use aag::features::{edges, regions, scene, ExtractorConfig, Feature};
use aag::synth::{self, colour_distance, FaceShades, TurntableCamera};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cfg: ExtractorConfig = match std::env::var("DIAG_CONFIG") {
        Ok(j) => serde_json::from_str(&j).expect("DIAG_CONFIG: JSON of ExtractorConfig"),
        Err(_) => ExtractorConfig::default(),
    };
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    if let Some(set) = flag("--set") {
        let own = args.iter().any(|a| a == "--own-lights");
        diagnose_set(Path::new(&set), flag("--shades").as_deref(), own, &cfg);
        return;
    }
    let png = flag("--png");
    for path in args.iter().take_while(|a| *a != "--png") {
        one_image(path, png.as_deref(), &cfg);
    }
}

/// The detected regions of one view: the counted regions and, per pixel,
/// the index of the counted region (u32::MAX: boundary, background or an
/// uncounted component; `uncounted` tells which).
struct Detected {
    counted: Vec<regions::CountedRegion>,
    at: Vec<u32>,
    /// Per pixel: a labelled component that is not counted and not
    /// background (below the min area).
    small: Vec<bool>,
    /// Per pixel: the component label (0: boundary).
    labels: Vec<u32>,
    /// `at` with no joining by mean colour or boundary step.
    at_unjoined: Vec<u32>,
    /// `at` with the joining by mean colour only.
    at_means: Vec<u32>,
}

/// The view's colour planes, its labelling (labels, count) and the regions
/// `count_labelled` counts, as the Rust detector makes them.
fn labelled(
    img: &image::RgbImage,
    cfg: &ExtractorConfig,
) -> (
    Vec<image::GrayImage>,
    Vec<u32>,
    u32,
    Vec<regions::CountedRegion>,
) {
    let t = &cfg.tuning;
    let planes = scene::view_planes(img, t.colour);
    let grad = edges::smoothed_gradient(&planes, t.smoothing_sigma, t.colour_gradient_weight);
    let edge = edges::canny_planes(&planes, t);
    let edge = Some(&edge).filter(|_| t.region_edges);
    let (labels, n) = regions::label_view(&grad, edge, &planes, None, t);
    let counted = regions::counted_regions(
        &labels,
        n,
        img.dimensions(),
        &planes,
        None,
        &cfg.detector,
        t,
    );
    (planes, labels, n, counted)
}

fn detect(img: &image::RgbImage, cfg: &ExtractorConfig) -> Detected {
    let t = &cfg.tuning;
    let (planes, labels, n, counted) = labelled(img, cfg);
    // The same classification without the min area: what is not
    // background.
    let mut det0 = cfg.detector.clone();
    det0.min_region_area_px = 0;
    let all = regions::counted_regions(&labels, n, img.dimensions(), &planes, None, &det0, t);
    let mut index = vec![u32::MAX; n as usize + 1];
    let mut small_l = vec![false; n as usize + 1];
    for (k, c) in counted.iter().enumerate() {
        for &l in &c.labels {
            index[l as usize] = k as u32;
        }
    }
    for c in &all {
        if index[c.label as usize] == u32::MAX {
            for &l in &c.labels {
                small_l[l as usize] = true;
            }
        }
    }
    let at = labels.iter().map(|&l| index[l as usize]).collect();
    let small = labels.iter().map(|&l| small_l[l as usize]).collect();
    let at_with = |t: &aag::features::tuning::DetectorTuning| -> Vec<u32> {
        let c = regions::counted_regions(&labels, n, img.dimensions(), &planes, None, &det0, t);
        let mut index = vec![u32::MAX; n as usize + 1];
        for (k, c) in c.iter().enumerate() {
            for &l in &c.labels {
                index[l as usize] = k as u32;
            }
        }
        labels.iter().map(|&l| index[l as usize]).collect()
    };
    let mut t_means = t.clone();
    t_means.region_boundary_min_px = 0;
    let mut t_none = t_means.clone();
    t_none.region_merge_contrast = 0.0;
    let at_means = at_with(&t_means);
    let at_unjoined = at_with(&t_none);
    Detected {
        counted,
        at,
        small,
        labels,
        at_unjoined,
        at_means,
    }
}

/// The most common value of `v` over the pixels where `on` holds
/// (u32::MAX values ignored).
fn mode(v: &[u32], on: impl Fn(usize) -> bool) -> Option<u32> {
    let mut n: HashMap<u32, u32> = HashMap::new();
    for (i, &x) in v.iter().enumerate() {
        if x != u32::MAX && on(i) {
            *n.entry(x).or_default() += 1;
        }
    }
    n.into_iter()
        .max_by_key(|&(x, c)| (c, std::cmp::Reverse(x)))
        .map(|(x, _)| x)
}

/// The truth's r under each view's own lights against the nominal truth's
/// and the detector's (`--own-lights`): counts of views.
#[derive(Default)]
struct OwnLights {
    /// Views whose r under their own lights (alone; with the turntable's
    /// error too) differs from the truth's.
    differ: [u32; 2],
    /// ... of them, with more regions than the truth's.
    more: [u32; 2],
    /// Views with too many regions whose own-lights r is the detector's
    /// (alone; with the turntable's error).
    over_explained: [u32; 2],
    /// Views with too few regions whose own-lights r is the detector's.
    under_explained: [u32; 2],
    /// Views the detector counts right that the own-lights r makes wrong.
    right_made_wrong: [u32; 2],
    /// Views whose detected r is the own-lights r.
    agree: [u32; 2],
}

/// The r of a region map (its labels of at least the min area).
fn map_r(m: &synth::RegionMap, min_area: u32) -> i64 {
    m.areas.iter().skip(1).filter(|&&a| a >= min_area).count() as i64
}

fn diagnose_set(dir: &Path, shades_dir: Option<&str>, own_lights: bool, cfg: &ExtractorConfig) {
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let cam: TurntableCamera = serde_json::from_value(manifest["camera"].clone()).unwrap();
    let det = &cfg.detector;
    let own = own_lights.then(|| {
        let noise: synth::SensorNoise = serde_json::from_value(manifest["noise"].clone())
            .expect("--own-lights: the manifest's noise (a set of `aag synth`)");
        let seed = manifest["seed"]
            .as_u64()
            .expect("--own-lights: the manifest's seed");
        (noise, seed)
    });
    let mut lights = OwnLights::default();
    let mut causes: HashMap<&'static str, u32> = HashMap::new();
    let (mut views, mut wrong, mut over, mut under) = (0, 0, 0, 0);
    let mut errs: HashMap<i64, u32> = HashMap::new();
    for o in manifest["objects"].as_array().unwrap() {
        let name = o["object"].as_str().unwrap();
        let folder = dir.join(o["folder"].as_str().unwrap());
        let model = synth::model_by_name(name).unwrap();
        let shades = shades_dir.map(|s| {
            let p = Path::new(s).join(name).join("shades.json");
            FaceShades::parse(&std::fs::read_to_string(&p).unwrap(), &model, cam.steps).unwrap()
        });
        let truth_doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(folder.join("truth.json")).unwrap())
                .unwrap();
        for (step, img_name) in o["images"].as_array().unwrap().iter().enumerate() {
            let step = step as u32;
            let img = image::open(folder.join(img_name.as_str().unwrap()))
                .unwrap()
                .to_rgb8();
            let view_shades = shades.as_ref().and_then(|s| s.views.get(step as usize));
            let tm = synth::region_map(&model, &cam, step, det, view_shades);
            let truth_r = tm
                .areas
                .iter()
                .skip(1)
                .filter(|&&a| a >= det.min_region_area_px)
                .count() as i64;
            let doc_r = truth_doc["truth"][step as usize][2].as_i64().unwrap();
            assert_eq!(
                truth_r, doc_r,
                "{name} step {step}: truth map and truth.json differ"
            );
            let d = detect(&img, cfg);
            let r = d.counted.len() as i64;
            views += 1;
            *errs.entry(r - truth_r).or_default() += 1;
            if let Some((noise, seed)) = &own {
                let as_rendered = synth::ViewJitter::of_view(noise, *seed, name, step);
                let lights_only = synth::ViewJitter {
                    turntable_deg: 0.0,
                    ..as_rendered
                };
                for (k, j) in [lights_only, as_rendered].iter().enumerate() {
                    let m = synth::region_map_as_rendered(&model, &cam, step, det, j);
                    let own_r = map_r(&m, det.min_region_area_px);
                    if own_r != truth_r {
                        lights.differ[k] += 1;
                        lights.more[k] += u32::from(own_r > truth_r);
                        if k == 0 {
                            println!(
                                "{name} step {step}: own lights r = {own_r}, truth {truth_r}, detector {r}"
                            );
                        }
                    }
                    let explained = own_r == r && r != truth_r;
                    lights.over_explained[k] += u32::from(explained && r > truth_r);
                    lights.under_explained[k] += u32::from(explained && r < truth_r);
                    lights.right_made_wrong[k] += u32::from(r == truth_r && own_r != r);
                    lights.agree[k] += u32::from(own_r == r);
                }
            }
            if r == truth_r {
                continue;
            }
            wrong += 1;
            if r > truth_r {
                over += 1
            } else {
                under += 1
            }
            println!("{name} step {step}: r = {r}, truth {truth_r}");
            for (cause, text) in explain(&tm, &d, &img, det.min_region_area_px) {
                *causes.entry(cause).or_default() += 1;
                println!("  {cause}: {text}");
            }
        }
    }
    let mut errs: Vec<_> = errs.into_iter().collect();
    errs.sort();
    println!(
        "{views} views, {wrong} wrong ({over} too many, {under} too few); r − truth: {}",
        errs.iter()
            .map(|(e, n)| format!("{e:+}:{n}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    if own.is_some() {
        let l = &lights;
        for (k, what) in ["own lights", "own lights and turntable error"]
            .iter()
            .enumerate()
        {
            println!(
                "{what}: {} views' truth r differs ({} more regions); of the {over} views with too many, {} have the own-lights r, of the {under} with too few, {}; {} views counted right would be wrong; r right against it in {} of {views} views ({:.1} %, against the truth {:.1} %)",
                l.differ[k], l.more[k], l.over_explained[k], l.under_explained[k], l.right_made_wrong[k],
                l.agree[k],
                100.0 * l.agree[k] as f64 / views.max(1) as f64,
                100.0 * (views - wrong) as f64 / views.max(1) as f64
            );
        }
    }
    let mut causes: Vec<_> = causes.into_iter().collect();
    causes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    for (c, n) in causes {
        println!("  {c}: {n}");
    }
}

/// One line per region too many or too few.
fn explain(
    tm: &synth::RegionMap,
    d: &Detected,
    img: &image::RgbImage,
    min_area: u32,
) -> Vec<(&'static str, String)> {
    let nt = tm.areas.len();
    let nd = d.counted.len();
    // overlap[d][t]: pixels of counted region d on truth label t.
    let mut overlap = vec![vec![0u32; nt]; nd];
    // Per truth label: pixels the detector made background / small.
    let mut bg = vec![0u32; nt];
    let mut small = vec![0u32; nt];
    let mut boundary = vec![0u32; nt];
    let mut count = vec![0u32; nt];
    let mut measured = vec![[0f64; 3]; nt];
    let p = img.as_raw();
    for (i, (&t, &k)) in tm.labels.iter().zip(&d.at).enumerate() {
        let t = t as usize;
        count[t] += 1;
        for c in 0..3 {
            measured[t][c] += p[3 * i + c] as f64;
        }
        if k != u32::MAX {
            overlap[k as usize][t] += 1;
        } else if d.labels[i] == 0 {
            boundary[t] += 1;
        } else if d.small[i] {
            small[t] += 1;
        } else {
            bg[t] += 1;
        }
    }
    let measured: Vec<[f32; 3]> = measured
        .iter()
        .zip(&count)
        .map(|(s, &a)| s.map(|v| (v / a.max(1) as f64) as f32))
        .collect();
    // The measured mean colour of a mesh patch.
    let patch_measured = |q: u32| {
        let (mut s, mut n) = ([0f64; 3], 0u32);
        for (i, &pp) in tm.patch_of_pixel.iter().enumerate() {
            if pp == q {
                n += 1;
                for c in 0..3 {
                    s[c] += p[3 * i + c] as f64;
                }
            }
        }
        s.map(|v| (v / n.max(1) as f64) as f32)
    };
    let majority = |k: usize| {
        (0..nt)
            .max_by_key(|&t| (overlap[k][t], std::cmp::Reverse(t)))
            .unwrap_or(0)
    };
    let owner: Vec<usize> = (0..nd).map(majority).collect();
    let mut out = Vec::new();
    let dist = |a: [f32; 3], b: [f32; 3]| colour_distance(a, b);
    let luma = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    // Regions too many.
    for k in 0..nd {
        let t = owner[k];
        let c = &d.counted[k];
        let first = (0..nd).find(|&j| owner[j] == t).unwrap();
        if t == 0 {
            let floor = measured[0];
            let (sc, sf) = (c.mean.iter().sum::<f32>(), floor.iter().sum::<f32>());
            let chroma = (0..2)
                .map(|i| (c.mean[i] / sc - floor[i] / sf).abs())
                .fold(0.0, f32::max);
            let ratio = sc / sf;
            let cause = if ratio < 0.95 && chroma < 0.03 {
                "floor: shadow"
            } else {
                "floor: texture"
            };
            out.push((
                cause,
                format!(
                    "area {}, mean {:?}, brightness {:.2} of the floor's, chroma off {:.3}",
                    c.area,
                    c.mean.map(|x| x.round()),
                    ratio,
                    chroma
                ),
            ));
        } else if tm.areas[t] < min_area {
            out.push((
                "sliver",
                format!(
                    "area {} on a truth region of {} px (patches {:?})",
                    c.area, tm.areas[t], tm.patches[t]
                ),
            ));
        } else if first != k {
            let other = &d.counted[first];
            let pk = mode(&tm.patch_of_pixel, |i| d.at[i] == k as u32);
            let pf = mode(&tm.patch_of_pixel, |i| d.at[i] == first as u32);
            let (cause, why) = match (pk, pf) {
                (Some(a), Some(b)) if a != b => (
                    "split: truth joins two faces",
                    format!(
                        "patches {a} / {b}: truth distance {:.1}, measured {:.1}",
                        dist(tm.patch_colours[a as usize], tm.patch_colours[b as usize]),
                        dist(patch_measured(a), patch_measured(b))
                    ),
                ),
                _ => ("split: one face cut", format!("patch {pk:?}")),
            };
            out.push((
                cause,
                format!(
                    "{why}; area {} beside {} on truth region {} ({} px, patches {:?}); means {:?} / {:?}, distance {:.1}",
                    c.area,
                    other.area,
                    t,
                    tm.areas[t],
                    tm.patches[t],
                    c.mean.map(|x| x.round()),
                    other.mean.map(|x| x.round()),
                    dist(c.mean, other.mean)
                ),
            ));
        }
    }
    // Regions too few.
    for t in 1..nt {
        if tm.areas[t] < min_area || owner.contains(&t) {
            continue;
        }
        let on: u32 = (0..nd).map(|k| overlap[k][t]).sum();
        let best = (0..nd).max_by_key(|&k| overlap[k][t]);
        if on >= bg[t] && on >= small[t] && on >= boundary[t] {
            let k = best.unwrap();
            let u = owner[k];
            let on_t = |i: usize| tm.labels[i] as usize == t;
            let on_u = |i: usize| tm.labels[i] as usize == u;
            let how = if mode(&d.at_unjoined, on_t) == mode(&d.at_unjoined, on_u) {
                "merged: one component (a gap in the crease)"
            } else if mode(&d.at_means, on_t) == mode(&d.at_means, on_u) {
                "merged: by mean colours"
            } else {
                "merged: by the boundary step"
            };
            out.push((
                how,
                format!(
                    "truth region {t} ({} px, patches {:?}) into the one of region {u} ({} px, patches {:?}): truth distance {:.1}, measured {:.1} (grey {:.1})",
                    tm.areas[t],
                    tm.patches[t],
                    tm.areas[u],
                    tm.patches[u],
                    dist(tm.colours[t], tm.colours[u]),
                    dist(measured[t], measured[u]),
                    (luma(measured[t]) - luma(measured[u])).abs()
                ),
            ));
        } else if boundary[t] >= bg[t] && boundary[t] >= small[t] {
            out.push((
                "thin: mostly boundary pixels",
                format!(
                    "truth region {t} ({} px, patches {:?}): {} boundary, {} in uncounted, {} background pixels; distance to the floor {:.1}",
                    tm.areas[t],
                    tm.patches[t],
                    boundary[t],
                    small[t],
                    bg[t],
                    dist(tm.colours[t], tm.ground),
                ),
            ));
        } else if bg[t] >= small[t] {
            out.push((
                "floor-joined",
                format!(
                    "truth region {t} ({} px, patches {:?}): truth distance to the floor {:.1}, measured {:.1}",
                    tm.areas[t],
                    tm.patches[t],
                    dist(tm.colours[t], tm.ground),
                    dist(measured[t], measured[0])
                ),
            ));
        } else {
            out.push((
                "small",
                format!(
                    "truth region {t} ({} px, patches {:?}): {} px in uncounted components",
                    tm.areas[t], tm.patches[t], small[t]
                ),
            ));
        }
    }
    out
}

fn one_image(path: &str, png: Option<&str>, cfg: &ExtractorConfig) {
    let img = image::open(path).expect("an image").to_rgb8();
    let r = aag::features::detect_rust(&img, &[Feature::R], cfg).r;
    let (_, labels, n, counted) = labelled(&img, cfg);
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
    let counted_label: HashMap<u32, u32> = counted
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
    if let Some(dir) = png {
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
        let name = Path::new(path).file_stem().unwrap().to_string_lossy();
        out.save(format!("{dir}/{name}-labels.png")).unwrap();
    }
}
