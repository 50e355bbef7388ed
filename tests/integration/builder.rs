//! Property tests of the 1-DOF builder, and its behaviour on the
//! simulator's data.

use aag::aag::{build_model_base, BuilderConfig};
use aag::labels::FeatureVector;
use aag::metrics::{evaluate, DemeritConfig};
use aag::sim::{simulate, ErrorRates, SimConfig};
use proptest::prelude::*;

use crate::helpers::{aag, fails_with, model_base, object, seq};

/// A circular sequence: runs of (class, length), cut to at most 150 sites.
fn sequence() -> impl Strategy<Value = Vec<u32>> {
    prop::collection::vec((0u32..6, 1usize..14), 1..30).prop_map(|runs| {
        let mut v: Vec<u32> = runs
            .iter()
            .flat_map(|&(c, k)| std::iter::repeat_n(c, k))
            .collect();
        v.truncate(150);
        v
    })
}

fn cleaned(sites: &[u32], cfg: &BuilderConfig) -> Vec<FeatureVector> {
    let mb = model_base(vec![object("p", sites)]);
    let out = build_model_base(&mb, cfg).expect("builds");
    out.objects[0]
        .labels
        .iter()
        .map(|&c| out.class(c).clone())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn rotating_the_input_rotates_the_output(sites in sequence(), r in 0usize..150) {
        let cfg = BuilderConfig::default();
        let r = r % sites.len();
        let mut rotated = sites.clone();
        rotated.rotate_left(r);
        let mut expect = cleaned(&sites, &cfg);
        expect.rotate_left(r);
        prop_assert_eq!(cleaned(&rotated, &cfg), expect);
    }

    #[test]
    fn runs_at_least_theta_p_come_out_unchanged(runs in prop::collection::vec((0u32..5, 8usize..20), 1..10)) {
        // Adjacent runs of one class would join: make them differ.
        let mut sites = Vec::new();
        let mut prev = None;
        for (c, k) in runs {
            let c = if Some(c) == prev { (c + 1) % 5 } else { c };
            sites.extend(std::iter::repeat_n(c, k));
            prev = Some(c);
        }
        let expect: Vec<FeatureVector> = sites.iter().map(|&x| FeatureVector(vec![x])).collect();
        prop_assert_eq!(cleaned(&sites, &BuilderConfig::default()), expect);
    }

    #[test]
    fn output_labels_are_input_class_candidates_and_aspects_partition(sites in sequence()) {
        let cfg = BuilderConfig::default();
        let mb = model_base(vec![object("p", &sites)]);
        let out = build_model_base(&mb, &cfg).expect("builds");
        let o = &out.objects[0];
        let g = sites.len();
        for &c in &o.labels {
            prop_assert!(sites.contains(&out.class(c).0[0]), "label {:?} not in the input", out.class(c));
        }
        // Aspects tile the circle in order, adjacent aspects differ, and
        // each has extent ≥ Θmin unless no candidate was valid.
        let total: usize = o.aspects.iter().map(|a| a.extent as usize).sum();
        prop_assert_eq!(total, g);
        let n = o.aspects.len();
        for (k, a) in o.aspects.iter().enumerate() {
            let (start, extent) = (a.start as usize, a.extent as usize);
            let next = &o.aspects[(k + 1) % n];
            if n > 1 {
                prop_assert_eq!((start + extent) % g, next.start as usize);
                prop_assert_ne!(a.class_index, next.class_index);
            }
            for s in 0..extent {
                prop_assert_eq!(o.labels[(start + s) % g], a.class_index);
            }
            // Linked to the aspects before and after it (W = 1), or to the
            // other one with W = 2; no sites listed on the circle.
            let links: Vec<(usize, f64)> = o.neighbours(k).map(|l| (l.aspect, l.weight)).collect();
            let expected = match n {
                1 => vec![],
                2 => vec![(1 - k, 2.0)],
                _ => vec![((k + n - 1) % n, 1.0), ((k + 1) % n, 1.0)],
            };
            prop_assert_eq!(links, expected);
            prop_assert!(o.aspect_sites(k).is_none());
            if !o.stats.fallback_anchor && n > 1 && extent < out.config.theta_min() {
                // Shorter than Θmin only as a short anchor: its class is
                // valid in the object (a run ≥ Θmin, or ≥ N_min sites).
                prop_assert_ne!(out.config.short_anchors, aag::aag::ShortAnchors::Off);
                let x = out.class(a.class_index).0[0];
                let n = sites.iter().filter(|&&s| s == x).count();
                let mut run = 0;
                let mut longest = 0;
                for k in 0..2 * g {
                    run = if sites[k % g] == x { run + 1 } else { 0 };
                    longest = longest.max(run.min(g));
                }
                prop_assert!(
                    n >= out.config.n_min() || longest >= out.config.theta_min(),
                    "aspect {} has extent {} and its class is not valid in the object", k, extent
                );
            }
        }
    }

    #[test]
    fn same_input_same_output(sites in sequence()) {
        let cfg = BuilderConfig::default();
        let mb = model_base(vec![object("p", &sites)]);
        prop_assert_eq!(build_model_base(&mb, &cfg).unwrap(), build_model_base(&mb, &cfg).unwrap());
    }
}

#[test]
fn aag_beats_raw_data_on_the_simulator_at_several_error_rates() {
    let cfg = BuilderConfig::default();
    let demerit = DemeritConfig::default();
    for level in [0.5, 1.0, 2.0, 3.0] {
        for seed in 1..=3 {
            let sim = simulate(&SimConfig {
                seed,
                rates: ErrorRates::level(level),
                ..SimConfig::default()
            });
            let out = build_model_base(&sim.model_base, &cfg).unwrap();
            let (_, m) = evaluate(&sim.model_base, &out, &demerit);
            let t = m.truth.expect("the simulator gives truth");
            assert!(
                m.eta_out < 0.85 * m.eta_in,
                "level {level} seed {seed}: η(O) {} vs η(I) {}",
                m.eta_out,
                m.eta_in
            );
            assert!(
                m.s_out < m.s_in,
                "level {level} seed {seed}: S(O) {} vs S(I) {}",
                m.s_out,
                m.s_in
            );
            assert!(
                t.accuracy_out > t.accuracy_raw + 5.0 * level,
                "level {level} seed {seed}: accuracy {} vs raw {}",
                t.accuracy_out,
                t.accuracy_raw
            );
            assert!(t.boundary_f1_out > t.boundary_f1_raw);
        }
    }
}

#[test]
fn clean_data_is_left_alone() {
    let sim = simulate(&SimConfig {
        rates: ErrorRates::none(),
        ..SimConfig::default()
    });
    let out = build_model_base(&sim.model_base, &BuilderConfig::default()).unwrap();
    let (_, m) = evaluate(&sim.model_base, &out, &DemeritConfig::default());
    let t = m.truth.unwrap();
    assert_eq!(t.accuracy_raw, 100.0);
    assert_eq!(t.accuracy_out, 100.0);
    assert_eq!(m.e, 0.0);
    assert_eq!(m.census, [0.0; 5]);
}

#[test]
fn an_object_with_every_view_missing_is_a_clear_error() {
    // Issue #17 case 2: it used to panic (index u32::MAX) in the builder.
    // `ModelBase::new` rejects such an object; the builder must too when
    // handed one directly (as the simulator does).
    let mut o = object("blind", &[0; 12]);
    o.sites = vec![None; 12];
    let mb = aag::labels::ModelBase {
        features: o.features.clone(),
        objects: vec![object("seen", &seq(&[(0, 6), (1, 6)])), o],
    };
    let err = build_model_base(&mb, &BuilderConfig::default()).unwrap_err();
    assert!(err.is_bad_input());
    let msg = err.to_string();
    assert!(
        msg.contains("objects[1].sites")
            && msg.contains("`blind`")
            && msg.contains("no observed view"),
        "{msg}"
    );
    // The CLI path of the issue: exit 2, nothing panics, the object named.
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("d");
    let demo = ["demo", "--datasets", "2", "--sites", "40", "--missing", "1"];
    fails_with(
        aag().args(demo).arg("-q").arg("--out").arg(&d),
        &["no observed view"],
    );
    assert!(!d.exists());
}

/// Issue #15: on clean labels the AAG must not be worse than the raw data.
/// The renderer's exact truth of both model bases at 36 and 50 steps, used
/// as raw data (an ideal detector): a fifth of its aspects are one view,
/// shorter than Θmin's floor of 2. Every site whose class is seen at two or
/// more sites of its object keeps its label (`ShortAnchors`); the paper's
/// rule (only extent anchors) merged such views away.
#[test]
fn clean_labels_at_coarse_sampling_keep_their_short_aspects() {
    use aag::aag::ShortAnchors;
    use aag::features::config::DetectorConfig;
    use aag::labels::ModelBase;
    use aag::synth::{truth_labels, truth_sequence, ModelBaseKind, TurntableCamera};
    let cfg = DetectorConfig::default();
    for kind in [ModelBaseKind::Aircraft, ModelBaseKind::Polyhedra] {
        for steps in [36, 50] {
            let cam = TurntableCamera {
                steps,
                ..TurntableCamera::default()
            };
            let objects = kind
                .models()
                .iter()
                .map(|m| {
                    truth_labels(
                        m,
                        &cam,
                        truth_sequence(m, &cam, &cfg),
                        serde_json::json!({}),
                    )
                })
                .collect();
            let mb = ModelBase::new(objects).unwrap();
            let accuracy = |cfg: &BuilderConfig| {
                let out = build_model_base(&mb, cfg).unwrap();
                let (mut kept, mut repeated, mut right, mut sites) = (0, 0, 0, 0);
                for (o, a) in mb.objects.iter().zip(&out.objects) {
                    let truth = o.truth.as_ref().unwrap();
                    for (s, t) in truth.iter().enumerate() {
                        let ok = out.class(a.labels[s]) == t;
                        sites += 1;
                        right += usize::from(ok);
                        if truth.iter().filter(|x| *x == t).count() >= 2 {
                            repeated += 1;
                            kept += usize::from(ok);
                        }
                    }
                }
                (kept, repeated, 100.0 * right as f64 / sites as f64)
            };
            // The raw data is right everywhere; the AAG loses only views
            // whose class its object shows once.
            let (kept, repeated, acc) = accuracy(&BuilderConfig::default());
            assert_eq!(kept, repeated, "{kind:?} at {steps} steps");
            let (kept_paper, _, acc_paper) = accuracy(&BuilderConfig {
                short_anchors: ShortAnchors::Off,
                ..BuilderConfig::default()
            });
            assert!(
                kept_paper < repeated && acc > acc_paper,
                "{kind:?} at {steps} steps: {acc} vs the paper's rule {acc_paper}"
            );
        }
    }
}
