//! The builder's parameters tuned like the baselines' (issue #15), on raw
//! model bases rendered once and cached as JSON (rendering dominates the
//! cost; building is milliseconds).
//!
//! [STEPS=200] cargo run --release --example tune_builder -- render aircraft|polyhedra NOISE SEED N OUT.json [WxH]
//! cargo run --release --example tune_builder -- tune TUNING.json [REPORT.json]
//! cargo run --release --example tune_builder -- loo TUNING.json REPORT.json
//! cargo run --release --example tune_builder -- scale TUNING.json:REPORT.json|simG...
//! cargo run --release --example tune_builder -- short TUNING.json:REPORT.json|simG|simlowG...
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

fn load(path: &str) -> Vec<ModelBase> {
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
