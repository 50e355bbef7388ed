//! Probabilities of recognition (Section V): the observed features of a
//! view → class probabilities (ASSOC_TABLE estimates) → probabilities of
//! hypotheses and of objects, updated by Bayes' rule over the views taken.
//!
//! A **hypothesis** is (object, start step): the object stands on the
//! turntable so that the first view was its step `start`. With the moves
//! made so far summing to δ, the hypothesis predicts the class at step
//! `start + δ`, i.e. an aspect of the object and an offset within it — the
//! paper's (object, aspect, offset) triple in turntable coordinates.
//!
//! Reading: the ASSOC_TABLE counts how often each class was observed as
//! each other one; normalised over the actual class (column) it gives
//! P(observed | actual), "the probability with which a feature appears as
//! another", which is the likelihood of a view under every hypothesis
//! predicting `actual` (normalised over the observed class, row, it gives
//! the paper's P(actual | observed), the class probabilities of a view;
//! using those as the likelihood would multiply in the prior of the class
//! again at every view). The likelihoods are smoothed with a floor ε so
//! that no hypothesis is ever excluded by one view (a detection error can
//! be recovered from): L(c) = (1 − ε)·P(obs | c) + ε / N_C.
//! An observed vector that is no class of the knowledge base (or that was
//! never observed) is mapped by nearness instead:
//! P(obs | c) ∝ exp(−|obs − c|₁ / τ), the L1 distance of the counts.

use serde::{Deserialize, Serialize};

use super::knowledge::{KnowledgeBase, KnowledgeKind};
use crate::error::{Error, Result};
use crate::labels::FeatureVector;

/// Parameters of the class and hypothesis probabilities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ProbabilityConfig {
    /// ε: the smoothing floor — share of a view's class probability spread
    /// evenly over all N_C classes (0 < ε < 1).
    pub floor: f64,
    /// τ: decay, in feature counts, of the nearness mapping of an observed
    /// vector that has no ASSOC_TABLE row.
    pub nearness_decay: f64,
    /// λ: with an AAG knowledge base, the weight of the aspect's own
    /// observation frequencies P(observed | aspect) against the model
    /// base's P(observed | class) from the ASSOC_TABLE (0 = ASSOC only).
    pub aspect_weight: f64,
    /// μ: with an AAG knowledge base, the weight of the model base's raw
    /// label at the predicted step — what the same detector observed there
    /// when the model base was built — against the AAG's class and aspect
    /// terms (0 = the AAG alone). Detection errors are largely systematic
    /// (the same view is misread the same way), so the raw datum is a
    /// strong predictor; the AAG terms recover the views that differ.
    pub raw_weight: f64,
}

impl Default for ProbabilityConfig {
    fn default() -> Self {
        ProbabilityConfig {
            floor: 0.05,
            nearness_decay: 1.0,
            aspect_weight: 0.5,
            raw_weight: 0.95,
        }
    }
}

impl ProbabilityConfig {
    /// Rejects values outside their meaning.
    pub fn validate(&self) -> Result<()> {
        if !(self.floor > 0.0 && self.floor < 1.0) {
            return Err(Error::Config {
                name: "floor",
                reason: format!("ε = {} is outside 0 < ε < 1", self.floor),
            });
        }
        if !(self.nearness_decay > 0.0 && self.nearness_decay.is_finite()) {
            return Err(Error::Config {
                name: "nearness_decay",
                reason: format!("τ = {} must be positive", self.nearness_decay),
            });
        }
        if !(0.0..=1.0).contains(&self.aspect_weight) {
            return Err(Error::Config {
                name: "aspect_weight",
                reason: format!("λ = {} is outside 0 ≤ λ ≤ 1", self.aspect_weight),
            });
        }
        if !(0.0..=1.0).contains(&self.raw_weight) {
            return Err(Error::Config {
                name: "raw_weight",
                reason: format!("μ = {} is outside 0 ≤ μ ≤ 1", self.raw_weight),
            });
        }
        Ok(())
    }
}

/// What one view tells every hypothesis: the smoothed likelihood of each
/// class and, for the aspect term, the observed class index.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    /// L(c) for every class c ([`class_likelihoods`]).
    pub by_class: Vec<f64>,
    /// R(c) = (1 − ε)·[obs = c] + ε / N_C (nearness for a vector that is
    /// no class): the likelihood when the predicted raw label is c. Empty
    /// when μ = 0 or the knowledge base is raw.
    pub by_raw: Vec<f64>,
    /// The observed vector's class index, when it is a class.
    pub observed: Option<u32>,
    /// ε.
    pub floor: f64,
    /// λ.
    pub aspect_weight: f64,
    /// μ (0 for a raw knowledge base).
    pub raw_weight: f64,
}

impl Evidence {
    /// The evidence of an observed vector.
    pub fn new(kb: &KnowledgeBase, observed: &FeatureVector, cfg: &ProbabilityConfig) -> Self {
        let raw_weight = match kb.kind {
            KnowledgeKind::Aag => cfg.raw_weight,
            KnowledgeKind::Raw => 0.0,
        };
        Evidence {
            by_class: class_likelihoods(kb, observed, cfg),
            by_raw: if raw_weight > 0.0 {
                raw_likelihoods(kb, observed, cfg)
            } else {
                Vec::new()
            },
            observed: kb.class_index(observed),
            floor: cfg.floor,
            aspect_weight: cfg.aspect_weight,
            raw_weight,
        }
    }

    /// The likelihood of the view under object `o` seen at `step`:
    /// μ·R(r) + (1 − μ)·A with r the raw label there and A the AAG term
    /// (an unknown raw label leaves A alone).
    pub fn likelihood(&self, kb: &KnowledgeBase, o: usize, step: usize) -> f64 {
        let a = self.aag_likelihood(kb, o, step);
        if self.raw_weight == 0.0 {
            return a;
        }
        match kb.objects[o].raw[step % kb.steps] {
            Some(r) => self.raw_weight * self.by_raw[r as usize] + (1.0 - self.raw_weight) * a,
            None => a,
        }
    }

    /// The AAG term: (1 − λ)·L(c) + λ·((1 − ε)·P(obs | aspect) + ε / N_C)
    /// with an AAG's aspect data, L(c) alone without (c the object's class
    /// there; an unknown class — a missing raw view — gives 1/N_C).
    fn aag_likelihood(&self, kb: &KnowledgeBase, o: usize, step: usize) -> f64 {
        let nc = self.by_class.len().max(1) as f64;
        let obj = &kb.objects[o];
        let base = match obj.labels[step % kb.steps] {
            Some(c) => self.by_class[c as usize],
            None => return 1.0 / nc,
        };
        if self.aspect_weight == 0.0 {
            return base;
        }
        let f = match self.observed {
            Some(k) => obj.aspect_frequency(step, k),
            None => obj.aspect_frequency(step, u32::MAX),
        };
        match f {
            Some(f) => {
                (1.0 - self.aspect_weight) * base
                    + self.aspect_weight * ((1.0 - self.floor) * f + self.floor / nc)
            }
            None => base,
        }
    }
}

/// P(actual | observed) over the knowledge base's classes (the view's
/// class probabilities, ASSOC rows; nearness for an unknown vector),
/// smoothed by the floor; sums to 1.
pub fn class_probabilities(
    kb: &KnowledgeBase,
    observed: &FeatureVector,
    cfg: &ProbabilityConfig,
) -> Vec<f64> {
    smoothed(kb, observed, cfg, &kb.assoc)
}

/// L(c) = (1 − ε)·P(observed | c) + ε / N_C for every class c: the
/// likelihood of the view under a hypothesis predicting c.
pub fn class_likelihoods(
    kb: &KnowledgeBase,
    observed: &FeatureVector,
    cfg: &ProbabilityConfig,
) -> Vec<f64> {
    smoothed(kb, observed, cfg, &kb.likelihood)
}

/// R(c) = (1 − ε)·[observed = c] + ε / N_C, the raw knowledge base's
/// likelihood (identity ASSOC), with nearness for a vector that is no class.
pub fn raw_likelihoods(
    kb: &KnowledgeBase,
    observed: &FeatureVector,
    cfg: &ProbabilityConfig,
) -> Vec<f64> {
    let nc = kb.classes.len();
    let identity = |o: Option<u32>| -> Vec<f64> {
        (0..nc)
            .map(|a| if Some(a as u32) == o { 1.0 } else { 0.0 })
            .collect()
    };
    match kb.class_index(observed) {
        Some(o) => identity(Some(o))
            .iter()
            .map(|&a| (1.0 - cfg.floor) * a + cfg.floor / nc as f64)
            .collect(),
        None => smoothed(kb, observed, cfg, &[]),
    }
}

fn smoothed(
    kb: &KnowledgeBase,
    observed: &FeatureVector,
    cfg: &ProbabilityConfig,
    table: &[Vec<f64>],
) -> Vec<f64> {
    let nc = kb.classes.len();
    if nc == 0 {
        return Vec::new();
    }
    let row: Option<&Vec<f64>> = kb
        .class_index(observed)
        .and_then(|o| table.get(o as usize))
        .filter(|r| r.iter().sum::<f64>() > 0.0);
    let base: Vec<f64> = match row {
        Some(r) => r.clone(),
        None => {
            let w: Vec<f64> = kb
                .classes
                .iter()
                .map(|c| {
                    let l1: f64 =
                        c.0.iter()
                            .zip(&observed.0)
                            .map(|(&a, &b)| (a as f64 - b as f64).abs())
                            .sum::<f64>()
                            + (c.len() as f64 - observed.len() as f64).abs();
                    (-l1 / cfg.nearness_decay).exp()
                })
                .collect();
            let t: f64 = w.iter().sum();
            if t > 0.0 {
                w.iter().map(|x| x / t).collect()
            } else {
                vec![1.0 / nc as f64; nc]
            }
        }
    };
    base.iter()
        .map(|&a| (1.0 - cfg.floor) * a + cfg.floor / nc as f64)
        .collect()
}

/// The posterior over hypotheses (object, start step), as log weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Posterior {
    /// Turntable steps per turn.
    pub steps: usize,
    /// log w(o, s) at index `o · steps + s`.
    pub log_w: Vec<f64>,
}

/// One ranked hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hypothesis {
    /// Object index.
    pub object: usize,
    /// Object name.
    pub name: String,
    /// Step of the first view.
    pub start: usize,
    /// Step seen now (start + moves made).
    pub step: usize,
    /// Aspect of the object at the current step.
    pub aspect: usize,
    /// Offset of the current step within that aspect.
    pub offset: usize,
    /// Posterior probability.
    pub p: f64,
}

impl Posterior {
    /// The uniform prior over every (object, start step).
    pub fn uniform(kb: &KnowledgeBase) -> Self {
        Posterior {
            steps: kb.steps,
            log_w: vec![0.0; kb.objects.len() * kb.steps],
        }
    }

    /// Bayes' rule for one view taken after moves summing to `delta`, with
    /// the view's evidence.
    pub fn update(&mut self, kb: &KnowledgeBase, delta: usize, e: &Evidence) {
        let n = self.steps;
        for o in 0..kb.objects.len() {
            for s in 0..n {
                self.log_w[o * n + s] += e.likelihood(kb, o, s + delta).ln();
            }
        }
    }

    /// Normalised probabilities of the hypotheses (log-sum-exp).
    pub fn probabilities(&self) -> Vec<f64> {
        let m = self.log_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !m.is_finite() {
            let k = self.log_w.len().max(1) as f64;
            return vec![1.0 / k; self.log_w.len()];
        }
        let w: Vec<f64> = self.log_w.iter().map(|&l| (l - m).exp()).collect();
        let t: f64 = w.iter().sum();
        w.iter().map(|x| x / t).collect()
    }

    /// P(object) = Σ over its start steps.
    pub fn object_probabilities(&self, objects: usize) -> Vec<f64> {
        let p = self.probabilities();
        (0..objects)
            .map(|o| p[o * self.steps..(o + 1) * self.steps].iter().sum())
            .collect()
    }

    /// The `k` most probable hypotheses at the current offset `delta`,
    /// ties broken by (object, start).
    pub fn ranked(&self, kb: &KnowledgeBase, delta: usize, k: usize) -> Vec<Hypothesis> {
        let p = self.probabilities();
        let mut idx: Vec<usize> = (0..p.len()).collect();
        idx.sort_by(|&a, &b| p[b].total_cmp(&p[a]).then(a.cmp(&b)));
        idx.into_iter()
            .take(k)
            .map(|i| {
                let (o, s) = (i / self.steps, i % self.steps);
                let step = (s + delta) % self.steps;
                let (aspect, offset) = kb.objects[o].locate(step);
                Hypothesis {
                    object: o,
                    name: kb.objects[o].name.clone(),
                    start: s,
                    step,
                    aspect,
                    offset,
                    p: p[i],
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recognize::knowledge::KnowledgeKind;

    fn v(x: u32) -> FeatureVector {
        FeatureVector(vec![x])
    }

    fn kb() -> KnowledgeBase {
        // Classes ⟨0⟩ ⟨1⟩; ASSOC: ⟨1⟩ observed is ⟨0⟩ actual 3 times in 4.
        KnowledgeBase::from_labels(
            KnowledgeKind::Aag,
            vec![v(0), v(1)],
            &[("A", vec![0, 0]), ("B", vec![1, 1])],
            &[vec![4, 0], vec![3, 1]],
        )
        .unwrap()
    }

    #[test]
    fn class_probabilities_follow_assoc_with_the_floor() {
        let cfg = ProbabilityConfig {
            floor: 0.1,
            nearness_decay: 1.0,
            aspect_weight: 0.0,
            raw_weight: 0.0,
        };
        // Observed ⟨1⟩: ASSOC row (0.75, 0.25) → 0.9·0.75 + 0.05 = 0.725,
        // 0.9·0.25 + 0.05 = 0.275.
        let p = class_probabilities(&kb(), &v(1), &cfg);
        assert!((p[0] - 0.725).abs() < 1e-12 && (p[1] - 0.275).abs() < 1e-12);
        // Observed ⟨3⟩ is no class: nearness e^-3 : e^-2 → ⟨1⟩ gets e/(1+e).
        let p = class_probabilities(&kb(), &v(3), &cfg);
        let e = std::f64::consts::E;
        assert!((p[1] - (0.9 * e / (1.0 + e) + 0.05)).abs() < 1e-12);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn likelihoods_are_assoc_columns_and_views_multiply() {
        // ASSOC counts [observed][actual]: actual ⟨0⟩ was seen as ⟨0⟩ 4
        // times and as ⟨1⟩ 3 times; actual ⟨1⟩ as ⟨1⟩ once. So P(⟨1⟩ | 0) =
        // 3/7, P(⟨1⟩ | 1) = 1, P(⟨0⟩ | 0) = 4/7, P(⟨0⟩ | 1) = 0; with ε = 0.1
        // (N_C = 2) L = 0.9·P + 0.05.
        let cfg = ProbabilityConfig {
            floor: 0.1,
            nearness_decay: 1.0,
            aspect_weight: 0.0,
            raw_weight: 0.0,
        };
        let kb = kb();
        let l1 = class_likelihoods(&kb, &v(1), &cfg);
        assert!((l1[0] - (0.9 * 3.0 / 7.0 + 0.05)).abs() < 1e-12);
        assert!((l1[1] - 0.95).abs() < 1e-12);
        // Two views ⟨1⟩ favour B (A = 0 0, B = 1 1): P(A) = a² / (a² + b²).
        let mut post = Posterior::uniform(&kb);
        let e1 = Evidence::new(&kb, &v(1), &cfg);
        assert_eq!(e1.by_class, l1);
        post.update(&kb, 0, &e1);
        post.update(&kb, 1, &e1);
        let (a, b) = (l1[0], l1[1]);
        let po = post.object_probabilities(2);
        assert!((po[0] - a * a / (a * a + b * b)).abs() < 1e-12, "{po:?}");
        assert!(po[0] < 0.2);
        // A view ⟨0⟩, which class ⟨1⟩ never produced, turns it round:
        // a²·(0.9·4/7 + 0.05) against b²·0.05 → P(A) ≈ 0.70. The floor is
        // what keeps A alive through the two misleading views.
        post.update(&kb, 0, &Evidence::new(&kb, &v(0), &cfg));
        let po = post.object_probabilities(2);
        let num = a * a * (0.9 * 4.0 / 7.0 + 0.05);
        assert!((po[0] - num / (num + b * b * 0.05)).abs() < 1e-12, "{po:?}");
        assert!(po[0] > 0.7);
    }

    #[test]
    fn the_raw_label_term_blends_in_with_an_aag_only() {
        // kb(): A = ⟨0⟩ ⟨0⟩, B = ⟨1⟩ ⟨1⟩; say A's step 0 was observed as ⟨1⟩
        // when the model base was built (its raw label there). Observed
        // ⟨1⟩, ε = 0.1, λ = 0, μ = 0.5: under (A, 0) the AAG term is
        // L(⟨0⟩) = 0.9·3/7 + 0.05 and the raw term R(⟨1⟩) = 0.9 + 0.05, so
        // the likelihood is ½·0.95 + ½·(0.9·3/7 + 0.05); under (A, 1) the
        // raw label is ⟨0⟩, R = 0.05: ½·0.05 + ½·(0.9·3/7 + 0.05); under
        // (B, 0) both terms are 0.95.
        let cfg = ProbabilityConfig {
            floor: 0.1,
            nearness_decay: 1.0,
            aspect_weight: 0.0,
            raw_weight: 0.5,
        };
        let mut kb = kb();
        kb.objects[0].raw = vec![Some(1), Some(0)];
        let e = Evidence::new(&kb, &v(1), &cfg);
        let aag = 0.9 * 3.0 / 7.0 + 0.05;
        assert!((e.likelihood(&kb, 0, 0) - (0.5 * 0.95 + 0.5 * aag)).abs() < 1e-12);
        assert!((e.likelihood(&kb, 0, 1) - (0.5 * 0.05 + 0.5 * aag)).abs() < 1e-12);
        assert!((e.likelihood(&kb, 1, 0) - 0.95).abs() < 1e-12);
        // A raw knowledge base has no AAG term to blend: μ is ignored and
        // its likelihood is R alone (identity ASSOC).
        let mut raw = kb.clone();
        raw.kind = KnowledgeKind::Raw;
        let e = Evidence::new(&raw, &v(1), &cfg);
        assert_eq!(e.raw_weight, 0.0);
        assert!((e.likelihood(&raw, 1, 0) - 0.95).abs() < 1e-12);
    }
}
