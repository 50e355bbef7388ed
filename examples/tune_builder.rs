//! The builder's parameters tuned like the baselines' (issue #15), on raw
//! model bases rendered once and cached as JSON (rendering dominates the
//! cost; building is milliseconds).
//!
//! [STEPS=200] cargo run --release --example tune_builder -- render aircraft|polyhedra NOISE SEED N OUT.json [WxH]
//! cargo run --release --example tune_builder -- tune TUNING.json [REPORT.json]
//!   (a file argument may also be a folder of labels files, `aag run`'s OUT/labels)
//! cargo run --release --example tune_builder -- loo TUNING.json REPORT.json
//! cargo run --release --example tune_builder -- scale TUNING.json:REPORT.json|simG...
//! cargo run --release --example tune_builder -- short TUNING.json:REPORT.json|simG|simlowG...
//! cargo run --release --example tune_builder -- aspects FILE.json W LAMBDA [CONFIG.json]
//! cargo run --release --example tune_builder -- hmm TUNING.json REPORT.json
//! cargo run --release --example tune_builder -- criteria TUNING.json REPORT.json ETA_TARGET
//! cargo run --release --example tune_builder -- frontier TUNING.json REPORT.json
//!
//! `frontier` prints what `aag tables` chooses the builder by (issue #15):
//! the tuned baselines' targets on the tuning file, the choice by the
//! targets criterion and by site accuracy, and the frontier of site
//! accuracy, F1 and aspect count on the tuning file with each point's
//! report-file scores (not used for the choice).
//!
//! `criteria` asks what the builder's decisions can do for the targets
//! that site accuracy does not measure (issue #15): every grid point's
//! mean site accuracy, boundary F1 ±2, η(O)/η(I) (mean η(O) over the data
//! sets over mean η(I)), aspect-count error and the three Err. redn.
//! figures on the tuning file; the points that hold both η(O)/η(I) ≤
//! ETA_TARGET and F1 ≥ the tuned baselines' best F1 there; the tuned point
//! (site accuracy) and the most accurate such point scored on the report
//! file beside the baselines. Nothing is chosen on the report file.
//!
//! `hmm` bounds what an observation model can do (issue #15): a circular
//! HMM over the classes seen in the tuning files' truth, its emissions
//! P(observed | true) and class frequencies counted from the tuning files'
//! truth (the object's own views included, or left out), its change rate
//! the truth's, decoded per site by the posterior marginal (the maximiser
//! of expected site accuracy under the model), scored on the report file.
//!
//! `scale` chooses the defaults that scale with the sampling: Θmin, Θp and
//! N_min as fractions of the sites, one choice for every (model base, step
//! count) pair given, by the mean AAG site accuracy on the tuning files
//! among the choices never below the raw data there; then prints the
//! report files' scores (`simG`: the label simulator at G sites, tuning
//! seeds 1000001..1000010, report seeds 1001..1020) for the choice, the former absolute defaults
//! (4, 8, 8) and `BuilderConfig::default()`.
use aag::experiment::images::{raw_model_bases, ImageExperiment};
use aag::experiment::{builder_grid, score_cleaners, tune_builder, tune_circle_baselines};
use aag::experiment::{TUNING_LAMBDAS, TUNING_WINDOWS};
use aag::labels::{ModelBase, RawAspectData};
use aag::synth::ModelBaseKind;

/// A cache file (a JSON list of model bases, each a list of objects), or
/// a folder of labels files (`aag run`'s `OUT/labels/`: one object a file)
/// read as one model base.
fn load(path: &str) -> Vec<ModelBase> {
    if std::path::Path::new(path).is_dir() {
        let mut files: Vec<_> = std::fs::read_dir(path)
            .expect("read folder")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        files.sort();
        let objects: Vec<RawAspectData> = files
            .iter()
            .map(|f| {
                serde_json::from_str(&std::fs::read_to_string(f).expect("read labels"))
                    .expect("labels json")
            })
            .collect();
        return vec![ModelBase::new(objects).expect("valid model base")];
    }
    let text = std::fs::read_to_string(path).expect("read cache");
    let sets: Vec<Vec<RawAspectData>> = serde_json::from_str(&text).expect("parse cache");
    sets.into_iter()
        .map(|o| ModelBase::new(o).expect("valid model base"))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("render") => {
            let base = match args[2].as_str() {
                "aircraft" => ModelBaseKind::Aircraft,
                _ => ModelBaseKind::Polyhedra,
            };
            let noise: f64 = args[3].parse().expect("noise");
            let seed: u64 = args[4].parse().expect("seed");
            let n: usize = args[5].parse().expect("n");
            let mut exp = ImageExperiment::new(base, noise, seed, n);
            if let Some(steps) = std::env::var("STEPS").ok().and_then(|v| v.parse().ok()) {
                exp.camera.steps = steps;
            }
            if let Some(size) = args.get(7) {
                let (w, h) = size.split_once('x').expect("WxH");
                exp.camera.width = w.parse().expect("width");
                exp.camera.height = h.parse().expect("height");
                exp.detector = aag::experiment::images::scaled_detector(
                    &aag::features::config::DetectorConfig::default(),
                    exp.camera.width as f64
                        / aag::experiment::images::DETECTOR_REFERENCE_WIDTH as f64,
                );
            }
            let sets = raw_model_bases(&exp, &|| {}).expect("render");
            let objs: Vec<&Vec<RawAspectData>> = sets.iter().map(|m| &m.objects).collect();
            std::fs::write(&args[6], serde_json::to_vec(&objs).expect("json")).expect("write");
        }
        Some("tune") => {
            let tsets = load(&args[2]);
            let prior = aag::aag::AssocPrior::learn(tsets.iter().flat_map(|m| &m.objects));
            let grid = builder_grid(Some(&prior));
            let (best, pts) = tune_builder(&tsets, &grid).expect("tune");
            let mut sorted = pts.clone();
            sorted.sort_by(|a, b| b.accuracy.total_cmp(&a.accuracy));
            for p in sorted.iter().take(
                std::env::var("TOP")
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(15),
            ) {
                println!("{:7.2} {:5.2} {}", p.accuracy, p.f1, p.label);
            }
            let def = aag::aag::BuilderConfig::default();
            let (bl, _, _) =
                tune_circle_baselines(&tsets, &def, &TUNING_WINDOWS, &TUNING_LAMBDAS).expect("bl");
            println!(
                "baselines tuned: w = {}, λ = {}",
                bl.mode_window, bl.potts_lambda
            );
            for (name, sets) in [("tuning", tsets.clone())]
                .into_iter()
                .chain(args.get(3).map(|p| ("report", load(p))))
            {
                for (what, cfg) in [("defaults", &def), ("tuned", &best)] {
                    let s = score_cleaners(&sets, cfg, &bl).expect("score");
                    println!(
                        "{name} {what}: raw {:.2} AAG {:.2} (no ASSOC {:.2}) F1 {:.2} aspects err {:.1} | mode {:.2} F1 {:.2} | Potts {:.2} F1 {:.2}",
                        s.raw, s.aag, s.aag_without_assoc, s.aag_f1, s.aag_aspect_error, s.mode, s.mode_f1, s.potts, s.potts_f1
                    );
                }
            }
        }
        Some("loo") => {
            // The tuned builder with its prior learned from the tuning
            // seeds' *other* objects only: each object's site accuracy when
            // its own views never entered the prior.
            let tsets = load(&args[2]);
            let rsets = load(&args[3]);
            let prior = aag::aag::AssocPrior::learn(tsets.iter().flat_map(|m| &m.objects));
            let (best, _) = tune_builder(&tsets, &builder_grid(Some(&prior))).expect("tune");
            let names: Vec<String> = rsets[0].objects.iter().map(|o| o.object.clone()).collect();
            let (mut with, mut without) = (0.0, 0.0);
            for (i, name) in names.iter().enumerate() {
                let p = aag::aag::AssocPrior::learn(
                    tsets
                        .iter()
                        .flat_map(|m| m.objects.iter().filter(|o| &o.object != name)),
                );
                let mut acc = [0.0; 2];
                for (k, cfg) in [
                    best.clone(),
                    aag::aag::BuilderConfig {
                        assoc_prior: best.assoc_prior.as_ref().map(|_| p.clone()),
                        ..best.clone()
                    },
                ]
                .iter()
                .enumerate()
                {
                    for mb in &rsets {
                        let out = aag::aag::build_model_base(mb, cfg).expect("build");
                        let truth = mb.objects[i].truth.as_ref().expect("truth");
                        let l = &out.objects[i].labels;
                        let hit = l
                            .iter()
                            .zip(truth)
                            .filter(|(&c, t)| out.class(c) == *t)
                            .count();
                        acc[k] += 100.0 * hit as f64 / truth.len() as f64 / rsets.len() as f64;
                    }
                }
                println!("{name}: own prior {:.2}, left out {:.2}", acc[0], acc[1]);
                with += acc[0] / names.len() as f64;
                without += acc[1] / names.len() as f64;
            }
            println!("mean: prior with the object {with:.2}, object left out {without:.2}");
        }
        Some("scale") => scale(&args[2..]),
        Some("short") => short(&args[2..]),
        Some("dump") => dump(&args[2], &args[3]),
        Some("aspects") => aspects(&args[2..]),
        Some("hmm") => hmm(&args[2], &args[3]),
        Some("frontier") => frontier(&args[2], &args[3]),
        Some("criteria") => criteria(&args[2], &args[3], args[4].parse().expect("ETA_TARGET")),
        _ => eprintln!("usage: see the file's doc comment"),
    }
}

/// The `scale` mode (see the file's doc comment).
fn scale(pairs: &[String]) {
    use aag::aag::{BuilderConfig, DecisionRule, Extent};
    let data: Vec<(String, Vec<ModelBase>, Vec<ModelBase>)> = pairs
        .iter()
        .map(|p| match p.strip_prefix("sim") {
            // simG: the label simulator at G sites, its aspects and error
            // runs scaled from its 200-site defaults.
            Some(g) => {
                let g: usize = g.parse().expect("simG");
                let sim = |seed: u64, n: usize| -> Vec<ModelBase> {
                    (0..n as u64)
                        .map(|k| {
                            let c = aag::sim::SimConfig {
                                sites: g,
                                min_extent: (8 * g).div_ceil(200).max(2),
                                theta_min: (4 * g).div_ceil(200).max(2),
                                seed: seed + k,
                                ..aag::sim::SimConfig::default()
                            };
                            aag::sim::simulate(&c).model_base
                        })
                        .collect()
                };
                (p.clone(), sim(1_000_001, 10), sim(1001, 20))
            }
            None => {
                let (t, r) = p.split_once(':').expect("TUNING:REPORT");
                (r.to_string(), load(t), load(r))
            }
        })
        .collect();
    let def = BuilderConfig::default();
    let mut grid = Vec::new();
    for theta in [0.01, 0.015, 0.02, 0.03, 0.04, 0.06, 0.08] {
        for least in [1, 2, 3, 4] {
            for p in [1.0, 2.0, 3.0] {
                for n in [1.0, 2.0, 4.0] {
                    for rule in [DecisionRule::Mismatch, DecisionRule::Decode] {
                        grid.push(BuilderConfig {
                            theta_min: Extent::fraction_at_least(theta, least),
                            theta_p: Extent::fraction_at_least(theta * p, least),
                            n_min: Extent::fraction_at_least(theta * n, least),
                            decision_rule: rule,
                            ..def.clone()
                        });
                    }
                }
            }
        }
    }
    let baselines: Vec<_> = data
        .iter()
        .map(|(_, t, _)| {
            tune_circle_baselines(t, &def, &TUNING_WINDOWS, &TUNING_LAMBDAS)
                .expect("baselines")
                .0
        })
        .collect();
    let mut best: Option<(f64, BuilderConfig)> = None;
    for cfg in &grid {
        let mut mean = 0.0;
        let mut worst = f64::INFINITY;
        for ((_, t, _), bl) in data.iter().zip(&baselines) {
            let s = score_cleaners(t, cfg, bl).expect("score");
            mean += s.aag / data.len() as f64;
            worst = worst.min(s.aag - s.raw);
        }
        println!(
            "tuning {:>40} mean AAG {mean:6.2} worst AAG − raw {worst:+6.2}",
            aag::experiment::describe_builder(cfg)
        );
        if worst >= 0.0 && best.as_ref().is_none_or(|(m, _)| mean > *m) {
            best = Some((mean, cfg.clone()));
        }
    }
    let chosen = best.map_or_else(|| def.clone(), |(_, c)| c);
    println!("chosen: {}", aag::experiment::describe_builder(&chosen));
    let old = BuilderConfig {
        theta_min: Extent::Sites(4),
        theta_p: Extent::Sites(8),
        n_min: Extent::Sites(8),
        ..def.clone()
    };
    for ((name, _, r), bl) in data.iter().zip(&baselines) {
        for (what, cfg) in [
            ("absolute 4/8/8", &old),
            ("default", &def),
            ("chosen", &chosen),
        ] {
            let s = score_cleaners(r, cfg, bl).expect("score");
            println!(
                "report {name} {what}: raw {:.2} AAG {:.2} F1 {:.2} aspects err {:.1} | mode (w {}) {:.2} | Potts (λ {}) {:.2}",
                s.raw, s.aag, s.aag_f1, s.aag_aspect_error, bl.mode_window, s.mode, bl.potts_lambda, s.potts
            );
        }
    }
}

/// The label simulator at `g` sites (its aspects' least extent and error
/// runs scaled from its 200-site defaults), error rates × `rate`, data sets
/// `seed`.. (`n` of them).
fn sim_sets(g: usize, rate: f64, seed: u64, n: usize) -> Vec<ModelBase> {
    sim_sets_extent(g, (8 * g).div_ceil(200).max(2), rate, seed, n)
}

/// [`sim_sets`] with true aspects of at least `min_extent` sites.
fn sim_sets_extent(g: usize, min_extent: usize, rate: f64, seed: u64, n: usize) -> Vec<ModelBase> {
    let d = aag::sim::SimConfig::default();
    (0..n as u64)
        .map(|k| {
            let c = aag::sim::SimConfig {
                sites: g,
                min_extent,
                theta_min: (4 * g).div_ceil(200).max(2),
                seed: seed + k,
                rates: aag::sim::ErrorRates {
                    type_i: d.rates.type_i * rate,
                    type_ii: d.rates.type_ii * rate,
                    type_iii: d.rates.type_iii * rate,
                    fragmented: d.rates.fragmented * rate,
                    ..d.rates.clone()
                },
                ..d.clone()
            };
            aag::sim::simulate(&c).model_base
        })
        .collect()
}

/// The `short` mode: every [`aag::aag::ShortAnchors`] rule (× the
/// `mismatch` and `decode` rules) on each (tuning, report) pair; `simG` is
/// the simulator at G sites, `simlowG` the same at a quarter of its error
/// rates.
fn short(pairs: &[String]) {
    use aag::aag::{BuilderConfig, DecisionRule, Extent, ShortAnchors};
    let def = BuilderConfig::default();
    let mut grid = Vec::new();
    for rule in [DecisionRule::Mismatch, DecisionRule::Decode] {
        for theta in [0.02, 0.03, 0.04] {
            for sa in [
                ShortAnchors::Off,
                ShortAnchors::EstablishedClass,
                ShortAnchors::SameObject,
                ShortAnchors::ObjectValidClass,
                ShortAnchors::ValidClass,
            ] {
                grid.push((
                    format!("{rule:?}/{sa:?}/Θmin {}%", theta * 100.0),
                    BuilderConfig {
                        decision_rule: rule,
                        short_anchors: sa,
                        theta_min: Extent::fraction_at_least(theta, 2),
                        theta_p: Extent::fraction_at_least(2.0 * theta, 2),
                        n_min: Extent::fraction_at_least(2.0 * theta, 2),
                        ..def.clone()
                    },
                ));
            }
        }
    }
    let mut mean = vec![[0.0f64; 2]; grid.len()];
    let mut worst = vec![[f64::INFINITY; 2]; grid.len()];
    for p in pairs {
        let (name, t, r) = if let Some(g) = p.strip_prefix("simone") {
            // True aspects down to one site, a quarter of the error rates.
            let g: usize = g.parse().expect("simoneG");
            (
                p.clone(),
                sim_sets_extent(g, 1, 0.25, 1_000_001, 10),
                sim_sets_extent(g, 1, 0.25, 1001, 20),
            )
        } else if let Some(g) = p.strip_prefix("simlow") {
            let g: usize = g.parse().expect("simlowG");
            (
                p.clone(),
                sim_sets(g, 0.25, 1_000_001, 10),
                sim_sets(g, 0.25, 1001, 20),
            )
        } else if let Some(g) = p.strip_prefix("sim") {
            let g: usize = g.parse().expect("simG");
            (
                p.clone(),
                sim_sets(g, 1.0, 1_000_001, 10),
                sim_sets(g, 1.0, 1001, 20),
            )
        } else {
            let (t, r) = p.split_once(':').expect("TUNING:REPORT");
            (r.to_string(), load(t), load(r))
        };
        let bl = tune_circle_baselines(&t, &def, &TUNING_WINDOWS, &TUNING_LAMBDAS)
            .expect("baselines")
            .0;
        for (k, (label, cfg)) in grid.iter().enumerate() {
            for (j, (what, sets)) in [("tuning", &t), ("report", &r)].into_iter().enumerate() {
                let s = score_cleaners(sets, cfg, &bl).expect("score");
                mean[k][j] += s.aag / pairs.len() as f64;
                worst[k][j] = worst[k][j].min(s.aag - s.raw);
                println!(
                    "{what} {name} {label}: raw {:.2} AAG {:.2} ({:+.2}) F1 {:.2} aspects err {:.1} | mode (w {}) {:.2} | Potts (λ {}) {:.2}",
                    s.raw, s.aag, s.aag - s.raw, s.aag_f1, s.aag_aspect_error, bl.mode_window, s.mode, bl.potts_lambda, s.potts
                );
            }
        }
    }
    for (k, (label, _)) in grid.iter().enumerate() {
        println!(
            "summary {label:>28}: tuning mean {:6.2} worst AAG − raw {:+6.2} | report mean {:6.2} worst {:+6.2}",
            mean[k][0], worst[k][0], mean[k][1], worst[k][1]
        );
    }
}

/// The `dump` mode: truth (T), raw (R) and AAG (A) of every object of one
/// file with `short_anchors` = ANCHORS (kebab-case), where the AAG loses a
/// site the raw data had right (`+`) or wins one (`-`).
fn dump(path: &str, anchors: &str) {
    use aag::aag::{BuilderConfig, ShortAnchors};
    let sa: ShortAnchors = serde_json::from_str(&format!("\"{anchors}\"")).expect("anchors");
    let cfg = BuilderConfig {
        short_anchors: sa,
        ..BuilderConfig::default()
    };
    for mb in load(path).iter().take(1) {
        let out = aag::aag::build_model_base(mb, &cfg).expect("build");
        for (r, o) in mb.objects.iter().zip(&out.objects) {
            let truth = r.truth.as_ref().expect("truth");
            let mut ids: Vec<aag::labels::ClassCandidate> = Vec::new();
            let mut id = |v: Option<&aag::labels::ClassCandidate>| match v {
                None => " ..".to_string(),
                Some(v) => {
                    let k = ids.iter().position(|x| x == v).unwrap_or_else(|| {
                        ids.push(v.clone());
                        ids.len() - 1
                    });
                    format!("{k:3}")
                }
            };
            let t: String = truth.iter().map(|v| id(Some(v))).collect();
            let raw: String = o.raw.iter().map(|c| id(c.map(|c| out.class(c)))).collect();
            let a: String = o.labels.iter().map(|&c| id(Some(out.class(c)))).collect();
            let x: String = (0..truth.len())
                .map(|s| {
                    let rr = o.raw[s].map(|c| out.class(c)) == Some(&truth[s]);
                    let aa = out.class(o.labels[s]) == &truth[s];
                    match (rr, aa) {
                        (true, false) => "  +",
                        (false, true) => "  -",
                        _ => "   ",
                    }
                })
                .collect();
            println!("{}\nT {t}\nR {raw}\nA {a}\nx {x}", o.object);
        }
    }
}

/// Runs (circular) of a labelling, at least 1.
fn runs_of<T: PartialEq>(x: &[T]) -> usize {
    let g = x.len();
    (0..g).filter(|&j| x[j] != x[(j + 1) % g]).count().max(1)
}

/// Boundary precision and recall (±2 sites, each true boundary used once,
/// nearest first as `metrics::boundary_f1`).
fn boundary_pr<T: PartialEq>(pred: &[T], truth: &[T]) -> (f64, f64) {
    let g = truth.len();
    let b = |x: &[T]| -> Vec<usize> { (0..g).filter(|&j| x[j] != x[(j + 1) % g]).collect() };
    let (p, t) = (b(pred), b(truth));
    let mut used = vec![false; g];
    let mut is_t = vec![false; g];
    for &j in &t {
        is_t[j] = true;
    }
    let mut pu = vec![false; p.len()];
    let mut m = 0;
    for off in [0isize, -1, 1, -2, 2] {
        for (i, &j) in p.iter().enumerate() {
            let q = (j as isize + off).rem_euclid(g as isize) as usize;
            if !pu[i] && is_t[q] && !used[q] {
                used[q] = true;
                pu[i] = true;
                m += 1;
            }
        }
    }
    (
        m as f64 / p.len().max(1) as f64,
        m as f64 / t.len().max(1) as f64,
    )
}

/// The `aspects` mode: per object of every data set of FILE, the truth's
/// aspect count and run lengths, and for the raw data, the AAG (builder
/// defaults, or CONFIG.json), the mode filter (w = W) and Potts (λ):
/// runs, site accuracy, boundary precision / recall / F1.
fn aspects(args: &[String]) {
    use aag::aag::{BuilderConfig, ClassId};
    use aag::labels::ClassCandidate;
    let sets = load(&args[0]);
    let w: usize = args[1].parse().expect("W");
    let lambda: f64 = args[2].parse().expect("LAMBDA");
    let cfg: BuilderConfig = args.get(3).map_or_else(BuilderConfig::default, |p| {
        serde_json::from_str(&std::fs::read_to_string(p).expect("config")).expect("config json")
    });
    let mut tot = std::collections::BTreeMap::<&str, [f64; 5]>::new();
    for mb in &sets {
        let out = aag::aag::build_model_base(mb, &cfg).expect("build");
        for (r, o) in mb.objects.iter().zip(&out.objects) {
            let truth = r.truth.as_ref().expect("truth");
            let t: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
            let v = |l: &[Option<ClassId>]| -> Vec<Option<&ClassCandidate>> {
                l.iter().map(|c| c.map(|c| out.class(c))).collect()
            };
            let aag_l: Vec<Option<ClassId>> = o.labels.iter().map(|&c| Some(c)).collect();
            let rows = [
                ("raw", v(&o.raw)),
                ("aag", v(&aag_l)),
                ("mode", v(&aag::baseline::mode_filter(&o.raw, w))),
                ("potts", v(&aag::baseline::potts_circle(&o.raw, lambda))),
            ];
            let mut lens = std::collections::BTreeMap::<usize, usize>::new();
            for run in runs_lengths(&t) {
                *lens.entry(run.min(10)).or_default() += 1;
                let e = tot.entry("truth").or_default();
                // [_, 1-site aspects, shorter than 4 sites, at least 4]
                e[1] += f64::from(u8::from(run == 1));
                e[2] += f64::from(u8::from(run < 4));
                e[3] += f64::from(u8::from(run >= 4));
            }
            print!("{:8} truth {:3} runs {lens:?}", o.object, runs_of(&t));
            let e = tot.entry("truth").or_default();
            e[0] += runs_of(&t) as f64;
            for (name, l) in &rows {
                if std::env::var("OFFSETS").is_ok() {
                    let g = t.len() as isize;
                    let tb: Vec<isize> = (0..g)
                        .filter(|&j| t[j as usize] != t[((j + 1) % g) as usize])
                        .collect();
                    for j in (0..g).filter(|&j| l[j as usize] != l[((j + 1) % g) as usize]) {
                        let off = tb
                            .iter()
                            .map(|&b| {
                                let d = (j - b).rem_euclid(g);
                                if d > g / 2 {
                                    d - g
                                } else {
                                    d
                                }
                            })
                            .min_by_key(|d| d.abs())
                            .unwrap_or(99);
                        eprintln!("offset {name} {}", off.clamp(-9, 9));
                    }
                }
                let (p, rc) = boundary_pr(l, &t);
                let f1 = aag::metrics::boundary_f1(l, &t, 2);
                let acc = aag::metrics::site_accuracy(l, &t);
                print!(
                    " | {name} {:3} acc {acc:5.1} P {p:.2} R {rc:.2} F1 {f1:.2}",
                    runs_of(l)
                );
                let e = tot.entry(name).or_default();
                e[0] += runs_of(l) as f64;
                e[1] += acc;
                e[2] += p;
                e[3] += rc;
                e[4] += f1;
            }
            println!();
        }
    }
    let n = sets.iter().map(|m| m.objects.len()).sum::<usize>() as f64;
    if let Some(e) = tot.remove("truth") {
        println!(
            "truth: {:.2} aspects/object, {:.1} % of them 1 site, {:.1} % shorter than 4 sites; {:.2}/object of ≥ 4 sites",
            e[0] / n,
            100.0 * e[1] / e[0],
            100.0 * e[2] / e[0],
            e[3] / n
        );
    }
    for (name, e) in &tot {
        println!(
            "mean {name:6}: runs {:6.2} acc {:6.2} P {:.3} R {:.3} F1 {:.3}",
            e[0] / n,
            e[1] / n,
            e[2] / n,
            e[3] / n,
            e[4] / n
        );
    }
}

/// The lengths of the circular runs of `x` (the run through site 0 joined
/// with the last one).
fn runs_lengths<T: PartialEq>(x: &[T]) -> Vec<usize> {
    let g = x.len();
    let Some(start) = (0..g).find(|&j| x[j] != x[(j + g - 1) % g]) else {
        return vec![g];
    };
    let mut out = Vec::new();
    let mut len = 0;
    for k in 0..g {
        let j = (start + k) % g;
        if k > 0 && x[j] != x[(j + g - 1) % g] {
            out.push(len);
            len = 0;
        }
        len += 1;
    }
    out.push(len);
    out
}

/// The `hmm` mode (see the file's doc comment).
fn hmm(tuning: &str, report: &str) {
    use aag::labels::ClassCandidate;
    use std::collections::BTreeMap;
    type Key = Option<ClassCandidate>;
    let (tsets, rsets) = (load(tuning), load(report));
    // Emission counts [true][observed], true-class counts, change rate,
    // from the tuning truth without object `skip`.
    let learn = |skip: Option<&str>| {
        let mut conf: BTreeMap<ClassCandidate, BTreeMap<Key, f64>> = BTreeMap::new();
        let mut prior: BTreeMap<ClassCandidate, f64> = BTreeMap::new();
        let (mut changes, mut sites) = (0usize, 0usize);
        for o in tsets.iter().flat_map(|m| &m.objects) {
            if Some(o.object.as_str()) == skip {
                continue;
            }
            let t = o.truth.as_ref().expect("truth");
            for (a, b) in t.iter().zip(&o.sites) {
                *conf
                    .entry(a.clone())
                    .or_default()
                    .entry(b.clone())
                    .or_default() += 1.0;
                *prior.entry(a.clone()).or_default() += 1.0;
            }
            changes += runs_of(t);
            sites += t.len();
        }
        (conf, prior, changes as f64 / sites.max(1) as f64)
    };
    for loo in [false, true] {
        for scale in [1.0, 0.5, 0.25] {
            let (mut acc, mut f1, mut runs, mut truth_runs, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for o in rsets.iter().flat_map(|m| &m.objects) {
                let (conf, prior, rate) = learn(loo.then_some(o.object.as_str()));
                let states: Vec<&ClassCandidate> = prior.keys().collect();
                let k = states.len();
                let n_obs = conf
                    .values()
                    .flat_map(|r| r.keys())
                    .collect::<std::collections::BTreeSet<_>>()
                    .len()
                    + 1;
                let total: f64 = prior.values().sum();
                let pi: Vec<f64> = states.iter().map(|s| prior[*s] / total).collect();
                let emit = |obs: &Key, j: usize| -> f64 {
                    if obs.is_none() {
                        return 1.0;
                    }
                    let row = &conf[states[j]];
                    let tot: f64 = row.values().sum();
                    (row.get(obs).copied().unwrap_or(0.0) + 0.5) / (tot + 0.5 * n_obs as f64)
                };
                let pc = rate * scale;
                // Transition: stay 1 − pc, else a class drawn by frequency.
                let step = |v: &[f64], fwd: bool| -> Vec<f64> {
                    let _ = fwd;
                    let mass: f64 = v.iter().zip(&pi).map(|(a, p)| a * p).sum::<f64>();
                    (0..k)
                        .map(|i| {
                            let others = (mass - v[i] * pi[i]) / (1.0 - pi[i]).max(1e-12);
                            (1.0 - pc) * v[i] + pc * others
                        })
                        .collect()
                };
                // Forward: α_j ∝ (α_{j−1} A) ∘ e_j; A symmetric in the
                // sense used here (changes by frequency), so the same step
                // serves backward with π-weighting swapped: exact for the
                // forward pass; the backward uses β_j = A (e_{j+1} ∘ β_{j+1}).
                let g = o.sites.len();
                let obs: Vec<&Key> = (0..3 * g).map(|j| &o.sites[j % g]).collect();
                let e: Vec<Vec<f64>> = obs
                    .iter()
                    .map(|ob| (0..k).map(|j| emit(ob, j)).collect())
                    .collect();
                let norm = |v: Vec<f64>| -> Vec<f64> {
                    let s: f64 = v.iter().sum();
                    v.into_iter().map(|x| x / s.max(1e-300)).collect()
                };
                let mut alpha = vec![norm((0..k).map(|j| pi[j] * e[0][j]).collect())];
                for j in 1..3 * g {
                    // (α A)_i = Σ_h α_h A[h][i]: A[h][i] = pc π_i/(1−π_h) for h ≠ i.
                    let a = &alpha[j - 1];
                    let w: f64 = (0..k).map(|h| a[h] / (1.0 - pi[h]).max(1e-12)).sum();
                    let next: Vec<f64> = (0..k)
                        .map(|i| {
                            let off = pc * pi[i] * (w - a[i] / (1.0 - pi[i]).max(1e-12));
                            ((1.0 - pc) * a[i] + off) * e[j][i]
                        })
                        .collect();
                    alpha.push(norm(next));
                }
                let mut beta = vec![vec![1.0; k]; 3 * g];
                for j in (0..3 * g - 1).rev() {
                    let v: Vec<f64> = (0..k).map(|i| e[j + 1][i] * beta[j + 1][i]).collect();
                    beta[j] = norm(step(&v, false));
                }
                let t = o.truth.as_ref().expect("truth");
                let x: Vec<Option<&ClassCandidate>> = (g..2 * g)
                    .map(|j| {
                        let best = (0..k)
                            .max_by(|&a, &b| {
                                (alpha[j][a] * beta[j][a]).total_cmp(&(alpha[j][b] * beta[j][b]))
                            })
                            .expect("a state");
                        Some(states[best])
                    })
                    .collect();
                let tt: Vec<Option<&ClassCandidate>> = t.iter().map(Some).collect();
                acc += aag::metrics::site_accuracy(&x, &tt);
                f1 += aag::metrics::boundary_f1(&x, &tt, 2);
                runs += runs_of(&x) as f64;
                truth_runs += runs_of(&tt) as f64;
                n += 1.0;
            }
            println!(
                "own views {}, change rate × {scale}: site accuracy {:.2} F1 {:.3} aspects/object {:.1} (truth {:.1})",
                if loo { "left out" } else { "included" },
                acc / n,
                f1 / n,
                runs / n,
                truth_runs / n
            );
        }
    }
}

/// A builder point's scores on some model bases: site accuracy, boundary
/// F1, η(O)/η(I), aspect-count error, Err. redn. (E, E with ASSOC, truth).
/// On the tuning file a point's prior is cross-fitted as `tune_builder`
/// scores it (`priors`, one per set); on the report file it is the
/// point's own (`priors` empty).
fn point_scores(
    sets: &[ModelBase],
    cfg: &aag::aag::BuilderConfig,
    priors: &[aag::aag::AssocPrior],
) -> [f64; 7] {
    let n = sets.len().max(1) as f64;
    let (mut s, mut eta_in, mut eta_out) = ([0.0; 7], 0.0, 0.0);
    for (k, mb) in sets.iter().enumerate() {
        let cfg = match (&cfg.assoc_prior, priors.get(k)) {
            (Some(_), Some(p)) => aag::aag::BuilderConfig {
                assoc_prior: Some(p.clone()),
                ..cfg.clone()
            },
            _ => cfg.clone(),
        };
        let out = aag::aag::build_model_base(mb, &cfg).expect("build");
        let (_, m) = aag::metrics::evaluate(mb, &out, &aag::metrics::DemeritConfig::default());
        let t = m.truth.as_ref().expect("truth");
        s[0] += t.accuracy_out / n;
        s[1] += t.boundary_f1_out / n;
        s[3] += t.aspect_error_out as f64 / n;
        s[4] += m.err_redn / n;
        s[5] += m.err_redn_assoc / n;
        s[6] += m.err_redn_truth.unwrap_or(0.0) / n;
        eta_in += m.eta_in / n;
        eta_out += m.eta_out / n;
    }
    s[2] = eta_out / eta_in.max(1e-12);
    s
}

/// The `criteria` mode (see the file's doc comment).
fn criteria(tuning: &str, report: &str, eta_target: f64) {
    use rayon::prelude::*;
    let (tsets, rsets) = (load(tuning), load(report));
    let prior = aag::aag::AssocPrior::learn(tsets.iter().flat_map(|m| &m.objects));
    let grid = builder_grid(Some(&prior));
    let cross = aag::experiment::cross_fitted_priors(&tsets);
    let def = aag::aag::BuilderConfig::default();
    let (bl, _, _) =
        tune_circle_baselines(&tsets, &def, &TUNING_WINDOWS, &TUNING_LAMBDAS).expect("bl");
    let base_t = score_cleaners(&tsets, &def, &bl).expect("score");
    let base_r = score_cleaners(&rsets, &def, &bl).expect("score");
    let f1_t = base_t.mode_f1.max(base_t.potts_f1);
    let f1_r = base_r.mode_f1.max(base_r.potts_f1);
    println!(
        "baselines w {} λ {}: tuning mode {:.2} F1 {:.3}, Potts {:.2} F1 {:.3}; report mode {:.2} F1 {:.3}, Potts {:.2} F1 {:.3}",
        bl.mode_window, bl.potts_lambda, base_t.mode, base_t.mode_f1, base_t.potts, base_t.potts_f1,
        base_r.mode, base_r.mode_f1, base_r.potts, base_r.potts_f1
    );
    let pts: Vec<(String, [f64; 7], usize)> = grid
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            (
                aag::experiment::describe_builder(c),
                point_scores(&tsets, c, &cross),
                i,
            )
        })
        .collect();
    let show = |what: &str, s: &[f64; 7], label: &str| {
        println!(
            "{what}: acc {:.2} F1 {:.3} η ratio {:.3} aspect err {:.1} Err.redn. E {:.2} E_A {:.2} truth {:.2} | {label}",
            s[0], s[1], s[2], s[3], s[4], s[5], s[6]
        );
    };
    let best = pts
        .iter()
        .fold(None::<&(String, [f64; 7], usize)>, |b, p| match b {
            Some(q) if q.1[0] >= p.1[0] => Some(q),
            _ => Some(p),
        })
        .expect("a point");
    show("tuning, tuned (site accuracy)", &best.1, &best.0);
    let mut ok: Vec<&(String, [f64; 7], usize)> = pts
        .iter()
        .filter(|p| p.1[2] <= eta_target && p.1[1] >= f1_t)
        .collect();
    ok.sort_by(|a, b| b.1[0].total_cmp(&a.1[0]));
    println!(
        "{} of {} points hold η ratio ≤ {eta_target} and F1 ≥ {f1_t:.3} on the tuning file",
        ok.len(),
        pts.len()
    );
    for p in ok.iter().take(8) {
        show("  tuning", &p.1, &p.0);
    }
    for (what, k, limit) in [("η", 2usize, eta_target), ("F1", 1, f1_t)] {
        let mut one: Vec<&(String, [f64; 7], usize)> = pts
            .iter()
            .filter(|p| {
                if k == 2 {
                    p.1[2] <= limit
                } else {
                    p.1[1] >= limit
                }
            })
            .collect();
        one.sort_by(|a, b| b.1[0].total_cmp(&a.1[0]));
        println!("  {what} alone: {} points; the most accurate:", one.len());
        for p in one.iter().take(4) {
            show("    tuning", &p.1, &p.0);
        }
        if let Some(p) = one.first() {
            show("    report", &point_scores(&rsets, &grid[p.2], &[]), &p.0);
        }
    }
    show(
        "report, tuned",
        &point_scores(&rsets, &grid[best.2], &[]),
        &best.0,
    );
    if let Some(p) = ok.first() {
        show(
            "report, most accurate point holding both on tuning",
            &point_scores(&rsets, &grid[p.2], &[]),
            &p.0,
        );
    }
    show(
        "report, untuned defaults",
        &point_scores(&rsets, &def, &[]),
        "defaults",
    );
    println!("report best baseline F1 {f1_r:.3}");
}

/// The `frontier` mode (see the file's doc comment).
fn frontier(tuning: &str, report: &str) {
    use aag::experiment::{choose_builder, BuilderCriterion, Targets};
    let (tsets, rsets) = (load(tuning), load(report));
    let prior = aag::aag::AssocPrior::learn(tsets.iter().flat_map(|m| &m.objects));
    let grid = builder_grid(Some(&prior));
    let def = aag::aag::BuilderConfig::default();
    let (bl, w, l) =
        tune_circle_baselines(&tsets, &def, &TUNING_WINDOWS, &TUNING_LAMBDAS).expect("bl");
    let t = Targets::of_baselines(&bl, &w, &l).expect("targets");
    let base_r = score_cleaners(&rsets, &def, &bl).expect("score");
    println!(
        "baselines w {} λ {}: tuning best acc {:.2} F1 {:.3}; report mode {:.2} F1 {:.3}, Potts {:.2} F1 {:.3}",
        bl.mode_window, bl.potts_lambda, t.baseline_accuracy, t.baseline_f1,
        base_r.mode, base_r.mode_f1, base_r.potts, base_r.potts_f1
    );
    let r = aag::experiment::tune_builder_with_frontier(
        &tsets,
        &rsets,
        &grid,
        BuilderCriterion::Targets(t),
    )
    .expect("tune");
    let show = |what: &str, i: usize| {
        let p = &r.points[i];
        let rep = aag::experiment::builder_point(&rsets, &p.config, &[]).expect("score");
        println!(
            "{what}: tuning acc {:.2} F1 {:.3} aspects {:.1}/{:.1} met {} | report acc {:.2} F1 {:.3} aspects {:.1}/{:.1} | {}",
            p.accuracy, p.f1, p.aspects, p.truth_aspects, t.count(p),
            rep.accuracy, rep.f1, rep.aspects, rep.truth_aspects, p.label
        );
    };
    for (what, c) in [
        ("targets", BuilderCriterion::Targets(t)),
        ("accuracy", BuilderCriterion::Accuracy),
    ] {
        show(what, choose_builder(&r.points, &c).expect("a point"));
    }
    println!("frontier ({} points):", r.frontier.len());
    for (i, rep) in &r.frontier {
        let p = &r.points[*i];
        println!(
            "  {:6.2} {:.3} {:6.1} met {} | report {:6.2} {:.3} {:6.1} | {}",
            p.accuracy,
            p.f1,
            p.aspects,
            t.count(p),
            rep.accuracy,
            rep.f1,
            rep.aspects,
            p.label
        );
    }
}
