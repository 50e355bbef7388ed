//! Diagnosis of the ⟨h v⟩ line detector against the exact ground truth on
//! rendered views: which truth lines are missed and which detections are
//! spurious, by length, orientation and contrast. Writes overlay images
//! (truth green, detections red) for the first views.
//!
//! cargo run --release --example line_diagnosis -- [aircraft|polyhedra] [STEPS] [SEED] [NOISE] [OUTDIR]
//!
//! `DIAG_CAMERA=perspective` renders our views with the perspective camera
//! (the default camera's field of view and distance). `DIAG_MITS=DIR`
//! reads another renderer's views instead of rendering: DIR is one noise
//! level of a set of scripts/mitsuba/render.sh (DIR/manifest.json gives
//! the camera, DIR/<object>/img_NNN.png the views, DIR/../shades/<object>/
//! shades.json the measured face shades the truth's contrast rule reads);
//! STEPS, SEED and NOISE are then ignored. `DIAG_OBJECTS=a,b` keeps
//! those objects only; `DIAG_VERBOSE=N` lists every line of the first N
//! views of each object (2 when set to anything else).
use aag::features::{self, edges, lines, ExtractorConfig};
use aag::synth::{self, ModelBaseKind, NoiseLevel, Segment, SensorNoise, TurntableCamera};
use image::{DynamicImage, Rgb};

fn mid(s: &Segment) -> [f64; 2] {
    [(s.a[0] + s.b[0]) / 2.0, (s.a[1] + s.b[1]) / 2.0]
}

/// Two segments of the same orientation class are the same line when each
/// one's midpoint lies within 4 px of the other's line and they overlap.
fn matches(t: &Segment, d: &Segment) -> bool {
    let dist = |p: [f64; 2], s: &Segment| {
        let dx = s.b[0] - s.a[0];
        let dy = s.b[1] - s.a[1];
        let l2 = dx * dx + dy * dy;
        let k = (((p[0] - s.a[0]) * dx + (p[1] - s.a[1]) * dy) / l2).clamp(0.0, 1.0);
        (p[0] - s.a[0] - k * dx).hypot(p[1] - s.a[1] - k * dy)
    };
    dist(mid(t), d) < 4.0 || dist(mid(d), t) < 4.0
}

/// How the truth's pieces along a detection of the same direction that
/// matches no counted truth line lie.
const SPLITS: [&str; 3] = [
    "pieces within 2° of it, split by gaps (contrast dips, occlusion)",
    "pieces at other angles (a curved or faceted outline)",
    "its pieces cover under half of it (the detection joins other edges)",
];

/// Index into [`SPLITS`] for a detection `d` and the truth's lines.
fn split_kind(d: &Segment, truth: &[Segment]) -> usize {
    let len = d.length();
    let u = [(d.b[0] - d.a[0]) / len, (d.b[1] - d.a[1]) / len];
    let along = |p: [f64; 2]| (p[0] - d.a[0]) * u[0] + (p[1] - d.a[1]) * u[1];
    let across = |p: [f64; 2]| ((p[0] - d.a[0]) * u[1] - (p[1] - d.a[1]) * u[0]).abs();
    let pieces: Vec<&Segment> = truth
        .iter()
        .filter(|t| across(t.a) <= 4.0 && across(t.b) <= 4.0)
        .filter(|t| {
            let (p, q) = (along(t.a), along(t.b));
            p.max(q) > 0.0 && p.min(q) < len
        })
        .collect();
    let covered: f64 = pieces
        .iter()
        .map(|t| {
            let (p, q) = (along(t.a), along(t.b));
            p.max(q).min(len) - p.min(q).max(0.0)
        })
        .sum();
    if covered < 0.5 * len {
        return 2;
    }
    let spread = pieces
        .iter()
        .filter(|t| t.length() >= 3.0)
        .map(|t| {
            let g = (t.angle_deg() - d.angle_deg()).rem_euclid(180.0);
            g.min(180.0 - g)
        })
        .fold(0.0, f64::max);
    if spread <= 2.0 {
        0
    } else {
        1
    }
}

/// Why a truth line was missed, in the order tested.
const CAUSES: [&str; 8] = [
    "dropped by the contrast test",
    "no Canny edge along it",
    "its edges dropped as floor",
    "no Hough candidate on it",
    "a candidate, but no segment (walk, merge, length)",
    "a segment, other direction or length",
    "its Hough peak clustered into another's",
    "its pieces dropped as duplicates",
];

/// The fraction of 1-px samples along `t` with an edge pixel of `e`
/// within 2 px.
fn coverage(t: &Segment, e: &image::GrayImage) -> f64 {
    let n = t.length().ceil().max(1.0) as usize;
    let hit = (0..=n)
        .filter(|&i| {
            let f = i as f64 / n as f64;
            let p = [
                t.a[0] + f * (t.b[0] - t.a[0]),
                t.a[1] + f * (t.b[1] - t.a[1]),
            ];
            (-2i64..=2).any(|dy| {
                (-2i64..=2).any(|dx| {
                    let (x, y) = (p[0].round() as i64 + dx, p[1].round() as i64 + dy);
                    x >= 0
                        && y >= 0
                        && x < e.width() as i64
                        && y < e.height() as i64
                        && e.get_pixel(x as u32, y as u32)[0] > 0
                })
            })
        })
        .count();
    hit as f64 / (n + 1) as f64
}

/// Index into [`CAUSES`] for a missed truth line `t`.
fn miss_cause(
    t: &Segment,
    raw: &[Segment],
    canny: &image::GrayImage,
    edge: &image::GrayImage,
    cands: &[lines::HoughLine],
    grad: &edges::Gradient,
    cfg: &ExtractorConfig,
) -> usize {
    if raw.iter().any(|d| matches(t, d)) {
        return 0;
    }
    if coverage(t, canny) < 0.5 {
        return 1;
    }
    if coverage(t, edge) < 0.5 {
        return 2;
    }
    // A candidate whose line passes within 2 px of both of t's ends.
    let on = cands.iter().any(|c| {
        let (s, co) = c.angle_deg.to_radians().sin_cos();
        let d = |p: [f64; 2]| (p[0] * co + p[1] * s - c.r).abs();
        d(t.a) <= 2.0 && d(t.b) <= 2.0
    });
    let on_t = |c: &lines::HoughLine| {
        let (s, co) = c.angle_deg.to_radians().sin_cos();
        let d = |p: [f64; 2]| (p[0] * co + p[1] * s - c.r).abs();
        d(t.a) <= 2.0 && d(t.b) <= 2.0
    };
    if !on {
        let (d, tu) = (&cfg.detector, &cfg.tuning);
        let votes = (d.min_line_length_px * tu.line_vote_fraction)
            .ceil()
            .max(2.0) as u32;
        let tol = d.line_angle_tolerance_deg + 1.0;
        let peaks = lines::hough_hv(edge, votes, tol, tol + 12.0);
        return if peaks.iter().any(on_t) { 6 } else { 3 };
    }
    // The pieces of its candidates, extended and merged without the
    // duplicate test.
    let pieces: Vec<Segment> = cands
        .iter()
        .filter(|c| on_t(c))
        .flat_map(|c| lines::segments_on(edge, grad, c, &cfg.detector, &cfg.tuning))
        .collect();
    let merged = lines::detect_segments_from(
        edge,
        grad,
        &cands
            .iter()
            .copied()
            .filter(|c| on_t(c))
            .collect::<Vec<_>>(),
        &lines::Vertical::image(),
        &cfg.detector,
        &cfg.tuning,
    );
    if merged.iter().any(|d| matches(t, d)) && !pieces.is_empty() {
        return 7;
    }
    if std::env::var("DIAG_PIECES").is_ok() {
        for (what, p) in pieces
            .iter()
            .map(|p| ("piece", p))
            .chain(merged.iter().map(|p| ("merged", p)))
        {
            println!(
                "    {what} ({:.1},{:.1})-({:.1},{:.1}) len {:.1} ang {:.1}",
                p.a[0],
                p.a[1],
                p.b[0],
                p.b[1],
                p.length(),
                p.angle_deg()
            );
        }
    }
    let near_any = raw.iter().any(|d| {
        let m = mid(d);
        let mt = mid(t);
        (m[0] - mt[0]).hypot(m[1] - mt[1]) < t.length() / 2.0 + 4.0
            && (d.angle_deg() - t.angle_deg()).abs() < 10.0
    });
    if near_any {
        5
    } else {
        4
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let base = match args.get(1).map(String::as_str).unwrap_or("aircraft") {
        "polyhedra" => ModelBaseKind::Polyhedra,
        _ => ModelBaseKind::Aircraft,
    };
    let steps: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let noise: NoiseLevel = args
        .get(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(NoiseLevel::Medium);
    let out = args.get(5).cloned();
    let mits = std::env::var("DIAG_MITS")
        .ok()
        .map(std::path::PathBuf::from);
    let cam = match &mits {
        Some(dir) => {
            let text =
                std::fs::read_to_string(dir.join("manifest.json")).expect("DIR/manifest.json");
            let m: serde_json::Value = serde_json::from_str(&text).expect("manifest JSON");
            serde_json::from_value(m["camera"].clone()).expect("manifest camera")
        }
        None => TurntableCamera {
            steps,
            projection: match std::env::var("DIAG_CAMERA").as_deref() {
                Ok("perspective") => synth::Projection::Perspective,
                _ => synth::Projection::Orthographic,
            },
            ..Default::default()
        },
    };
    let steps = cam.steps;
    let cfg: ExtractorConfig = match std::env::var("DIAG_CONFIG") {
        Ok(j) => serde_json::from_str(&j).expect("DIAG_CONFIG: JSON of ExtractorConfig"),
        Err(_) => ExtractorConfig::default(),
    };
    let tol = cfg.detector.line_angle_tolerance_deg;
    let noise = SensorNoise::level(noise);
    let (mut tot_t, mut tot_d, mut miss, mut spur) = ([0; 2], [0; 2], [0; 2], [0; 2]);
    let mut miss_len = Vec::new();
    let mut spur_len = Vec::new();
    let mut len_diff: Vec<f64> = Vec::new();
    let mut spur_cat = [[0u32; 3]; 2];
    let mut causes = [[0u32; 8]; 2];
    let mut splits = [0u32; 3];
    let (mut sum_ideal, mut sum_det) = ([0u32; 2], [0u32; 2]);
    let (mut hv_ok, mut n) = ([0; 2], 0);
    let only: Option<Vec<String>> = std::env::var("DIAG_OBJECTS")
        .ok()
        .map(|v| v.split(',').map(str::to_string).collect());
    let verbose: Option<u32> = std::env::var("DIAG_VERBOSE")
        .ok()
        .map(|v| v.parse().unwrap_or(2));
    for model in base.models() {
        if only.as_ref().is_some_and(|o| !o.contains(&model.name)) {
            continue;
        }
        let shades = match &mits {
            Some(dir) => {
                if !dir.join(&model.name).is_dir() {
                    continue;
                }
                let p = dir.join("../shades").join(&model.name).join("shades.json");
                let text = std::fs::read_to_string(&p).expect("shades.json");
                Some(synth::FaceShades::parse(&text, &model, steps).expect("shades"))
            }
            None => None,
        };
        let (mut mt, mut md) = ([0; 2], [0; 2]);
        for s in 0..steps {
            let img = match &mits {
                Some(dir) => image::open(dir.join(&model.name).join(format!("img_{s:03}.png")))
                    .expect("view image")
                    .to_rgb8(),
                None => synth::render_view(&model, &cam, s, &noise, seed).unwrap(),
            };
            let view_shades = shades.as_ref().map(|f| &f.views[s as usize]);
            let truth = synth::truth_detail_with(&model, &cam, s, &cfg.detector, view_shades);
            // Vertical as the truth counts it: about the local vertical
            // under perspective.
            let vertical = lines::Vertical::from_camera(&cam, img.width(), img.height());
            let tl: Vec<(usize, Segment)> = truth
                .lines
                .iter()
                .filter(|l| l.length() >= cfg.detector.min_line_length_px)
                .filter_map(|l| {
                    if l.is_horizontal(tol) {
                        Some((0, *l))
                    } else if vertical.is_vertical(l, tol) {
                        Some((1, *l))
                    } else {
                        None
                    }
                })
                .collect();
            // The planes the detectors read (colour unless the config
            // says otherwise), as `aag extract` reads the PNG.
            let planes = features::scene::view_planes(&img, cfg.tuning.colour);
            let t = &cfg.tuning;
            let mut edge = edges::canny_planes(&planes, t);
            let canny = edge.clone();
            let grad =
                edges::smoothed_gradient(&planes, t.smoothing_sigma, t.colour_gradient_weight);
            if planes.len() == 3 && t.line_ignore_floor_edges {
                // What `aag extract` reads: the floor's edges dropped.
                let lt = features::line_floor_tuning(t);
                edge = features::floor_free_edges(&edge, &grad, &planes, None, &lt);
            }
            let raw = lines::segments(&edge, &grad, &vertical, &cfg.detector, &cfg.tuning);
            let cands = lines::hough_candidates(&edge, &vertical, &cfg.detector, &cfg.tuning);
            let det = lines::keep_contrasted(raw.clone(), &planes, &cfg.detector, &cfg.tuning);
            let dl: Vec<(usize, Segment)> = det
                .iter()
                .map(|l| (if l.is_horizontal(tol) { 0 } else { 1 }, *l))
                .collect();
            let (th, tv) = (truth.horizontal, truth.vertical);
            let (dh, dv) = lines::count_segments(&det, &vertical, &cfg.detector);
            n += 1;
            sum_ideal[0] += th;
            sum_ideal[1] += tv;
            sum_det[0] += dh;
            sum_det[1] += dv;
            hv_ok[0] += (th == dh) as u32;
            hv_ok[1] += (tv == dv) as u32;
            for &(k, t) in &tl {
                tot_t[k] += 1;
                if let Some(&(_, d)) = dl.iter().find(|&&(kk, d)| kk == k && matches(&t, &d)) {
                    len_diff.push(d.length() - t.length());
                }
                if !dl.iter().any(|&(kk, d)| kk == k && matches(&t, &d)) {
                    miss[k] += 1;
                    mt[k] += 1;
                    let cause = miss_cause(&t, &raw, &canny, &edge, &cands, &grad, &cfg);
                    causes[k][cause] += 1;
                    if verbose.is_some_and(|n| s < n) {
                        println!("  cause of miss: {}", CAUSES[cause]);
                    }
                    miss_len.push((k, t.length().round() as i64));
                }
            }
            // Spurious: near no truth line of any length/orientation of the same class.
            for &(k, d) in &dl {
                tot_d[k] += 1;
                if !tl.iter().any(|&(kk, t)| kk == k && matches(&t, &d)) {
                    spur[k] += 1;
                    md[k] += 1;
                    let near: Vec<&Segment> =
                        truth.lines.iter().filter(|t| matches(t, &d)).collect();
                    let same_dir = near.iter().any(|t| {
                        let g = (t.angle_deg() - d.angle_deg()).rem_euclid(180.0);
                        g.min(180.0 - g) <= tol
                    });
                    let cat = if near.is_empty() {
                        0
                    } else if same_dir {
                        1
                    } else {
                        2
                    };
                    spur_cat[k][cat] += 1;
                    if cat == 1 {
                        let why = split_kind(&d, &truth.lines);
                        splits[why] += 1;
                        if verbose.is_some_and(|n| s < n) {
                            println!("  truth split: {}", SPLITS[why]);
                        }
                    }
                    spur_len.push((k, d.length().round() as i64, !near.is_empty()));
                }
            }
            if verbose.is_some_and(|n| s < n) {
                println!(
                    "== {} step {s}: truth h {th} v {tv}, detected h {dh} v {dv}",
                    model.name
                );
                let f = |l: &Segment| {
                    format!(
                        "({:.0},{:.0})-({:.0},{:.0}) len {:.0} ang {:.1}",
                        l.a[0],
                        l.a[1],
                        l.b[0],
                        l.b[1],
                        l.length(),
                        l.angle_deg()
                    )
                };
                for (k, t) in &tl {
                    let m = dl.iter().any(|&(kk, d)| kk == *k && matches(t, &d));
                    println!(
                        "  T{} {} {}",
                        ["h", "v"][*k],
                        f(t),
                        if m { "" } else { "MISSED" }
                    );
                }
                for (k, d) in &dl {
                    let m = tl.iter().any(|&(kk, t)| kk == *k && matches(&t, d));
                    let near: Vec<String> = truth
                        .lines
                        .iter()
                        .filter(|t| matches(t, d))
                        .map(&f)
                        .collect();
                    println!(
                        "  D{} {} {}",
                        ["h", "v"][*k],
                        f(d),
                        if m {
                            String::new()
                        } else {
                            format!("SPURIOUS near {:?}", near)
                        }
                    );
                }
            }
            if let Some(dir) = &out {
                if s < verbose.unwrap_or(0).max(4) {
                    let mut o = img.clone();
                    let draw = |o: &mut image::RgbImage, l: &Segment, c: Rgb<u8>, off: f32| {
                        imageproc::drawing::draw_line_segment_mut(
                            o,
                            (l.a[0] as f32 + off, l.a[1] as f32 + off),
                            (l.b[0] as f32 + off, l.b[1] as f32 + off),
                            c,
                        );
                    };
                    for (_, l) in &tl {
                        draw(&mut o, l, Rgb([0, 255, 0]), 0.0);
                    }
                    for (_, l) in &dl {
                        draw(&mut o, l, Rgb([255, 0, 0]), 1.0);
                    }
                    std::fs::create_dir_all(dir).unwrap();
                    o.save(format!("{dir}/{}_{s}.png", model.name)).unwrap();
                    let e = DynamicImage::ImageLuma8(edge.clone());
                    e.save(format!("{dir}/{}_{s}_edge.png", model.name))
                        .unwrap();
                }
            }
        }
        println!(
            "{:10} missed h {:3} v {:3}   spurious h {:3} v {:3}",
            model.name, mt[0], mt[1], md[0], md[1]
        );
    }
    println!(
        "sites {n}: h exact {:.1}%  v exact {:.1}%",
        100.0 * hv_ok[0] as f64 / n as f64,
        100.0 * hv_ok[1] as f64 / n as f64
    );
    println!(
        "truth lines h {} v {}; detected h {} v {}; missed h {} v {}; spurious h {} v {}",
        tot_t[0], tot_t[1], tot_d[0], tot_d[1], miss[0], miss[1], spur[0], spur[1]
    );
    println!(
        "sum of truth counts h {} v {}; of detected h {} v {}",
        sum_ideal[0], sum_ideal[1], sum_det[0], sum_det[1]
    );
    println!(
        "spurious [no edge, same-direction shorter/pieces, other direction]: h {:?} v {:?}",
        spur_cat[0], spur_cat[1]
    );
    for k in 0..2 {
        println!(
            "{} missed by cause: {}",
            ["h", "v"][k],
            CAUSES
                .iter()
                .zip(causes[k])
                .map(|(c, n)| format!("{c} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    println!(
        "spurious same-direction (truth pieces along it): {}",
        SPLITS
            .iter()
            .zip(splits)
            .map(|(c, n)| format!("{c} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    len_diff.sort_by(f64::total_cmp);
    if !len_diff.is_empty() {
        let q = |f: f64| len_diff[((len_diff.len() - 1) as f64 * f) as usize];
        println!(
            "matched lines: detected minus truth length, quartiles {:.1} {:.1} {:.1}",
            q(0.25),
            q(0.5),
            q(0.75)
        );
    }
    let hist = |v: Vec<i64>| {
        let mut b = [0; 6];
        for l in v {
            let i = match l {
                0..=24 => 0,
                25..=34 => 1,
                35..=49 => 2,
                50..=79 => 3,
                80..=119 => 4,
                _ => 5,
            };
            b[i] += 1;
        }
        b
    };
    for k in 0..2 {
        let name = ["h", "v"][k];
        println!(
            "{name} missed by length [18-24,25-34,35-49,50-79,80-119,120+]: {:?}",
            hist(miss_len.iter().filter(|x| x.0 == k).map(|x| x.1).collect())
        );
        println!(
            "{name} spurious by length: {:?}  (near some truth line of other class/shorter: {})",
            hist(spur_len.iter().filter(|x| x.0 == k).map(|x| x.1).collect()),
            spur_len.iter().filter(|x| x.0 == k && x.2).count()
        );
    }
}
