//! A label-level simulator: piecewise-constant true sequences of
//! class-candidates on the viewing circle, with errors of each of the five
//! types of Section II-A (Fig. 4) injected, from a seed.
//!
//! It is the oracle for the census tests (every injected site is recorded
//! with the type it was injected as), feeds the property tests, and drives
//! `aag demo`.

use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::aag::ErrorType;
use crate::labels::{Feature, FeatureVector, ModelBase, RawAspectData, Topology};

/// How often each error type is injected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorRates {
    /// Probability that a true aspect boundary gets a Type I transition
    /// zone (1 to Θmin−1 sites of an in-between vector).
    pub type_i: f64,
    /// Type II blips (1–2 sites of the aspect's associated class) per 100
    /// sites.
    pub type_ii: f64,
    /// Type III blips (1–3 sites of a random class) per 100 sites.
    pub type_iii: f64,
    /// Fragmented regions (Types IV and V) per 100 sites.
    pub fragmented: f64,
    /// Fraction of sites whose view is missing (`null`).
    pub missing: f64,
    /// Probability that a Type II blip touches an end of its aspect (an
    /// association error is a property of the class, not of the position;
    /// next to an aspect boundary the census sees it as part of a Type I
    /// region, and only the ASSOC_TABLE can tell which side it belongs to).
    pub edge_blips: f64,
}

impl ErrorRates {
    /// No errors.
    pub fn none() -> Self {
        ErrorRates {
            type_i: 0.0,
            type_ii: 0.0,
            type_iii: 0.0,
            fragmented: 0.0,
            missing: 0.0,
            edge_blips: 0.0,
        }
    }

    /// Rates scaled by one error level (0 = clean, 1 = the demo's default,
    /// 2 = very noisy).
    pub fn level(x: f64) -> Self {
        let x = x.max(0.0);
        ErrorRates {
            type_i: (0.5 * x).min(1.0),
            type_ii: 1.0 * x,
            type_iii: 1.5 * x,
            fragmented: 0.5 * x,
            missing: 0.0,
            edge_blips: 0.3,
        }
    }
}

/// Parameters of a simulated model base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Number of objects M.
    pub objects: usize,
    /// Sites per object G.
    pub sites: usize,
    /// Feature names.
    pub features: Vec<String>,
    /// Largest value of each feature.
    pub feature_max: Vec<Feature>,
    /// Size of the pool of true classes shared by the model base.
    pub classes: usize,
    /// Fewest true aspects per object.
    pub min_aspects: usize,
    /// Most true aspects per object.
    pub max_aspects: usize,
    /// Smallest true aspect extent (sites).
    pub min_extent: usize,
    /// Θmin assumed when sizing the injected errors.
    pub theta_min: usize,
    /// Error rates.
    pub rates: ErrorRates,
    /// Seed.
    pub seed: u64,
}

impl Default for SimConfig {
    /// Seven objects of 200 sites with ⟨h v c⟩, like Model Base I.
    fn default() -> Self {
        SimConfig {
            objects: 7,
            sites: 200,
            features: vec!["h".into(), "v".into(), "c".into()],
            feature_max: vec![8, 6, 3],
            classes: 24,
            min_aspects: 8,
            max_aspects: 14,
            min_extent: 8,
            theta_min: 4,
            rates: ErrorRates::level(1.0),
            seed: 1,
        }
    }
}

/// A simulated model base with the type injected at each site.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// The raw aspect data, with `truth`.
    pub model_base: ModelBase,
    /// Per object and site, the error type injected there (`None`: the
    /// raw label is the true one, or a missing view).
    pub injected: Vec<Vec<Option<ErrorType>>>,
}

/// Simulates a model base. Deterministic in `cfg` (including the seed).
pub fn simulate(cfg: &SimConfig) -> Simulated {
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let nf = cfg.features.len().min(cfg.feature_max.len()).max(1);
    let fmax: Vec<Feature> = (0..nf)
        .map(|k| cfg.feature_max.get(k).copied().unwrap_or(1).max(1))
        .collect();
    let pool = class_pool(&mut rng, &fmax, cfg.classes.max(2));
    // The associated (Type II) error class of each pool class: one feature
    // off by one.
    let assoc: Vec<FeatureVector> = pool.iter().map(|c| nudge(&mut rng, c, &fmax)).collect();
    let mut objects = Vec::with_capacity(cfg.objects);
    let mut injected = Vec::with_capacity(cfg.objects);
    for i in 0..cfg.objects.max(1) {
        let (truth_idx, extents) = true_aspects(&mut rng, cfg, pool.len());
        let g = cfg.sites;
        let mut truth: Vec<usize> = Vec::with_capacity(g);
        for (&c, &e) in truth_idx.iter().zip(&extents) {
            truth.extend(std::iter::repeat_n(c, e));
        }
        // Rotate so aspects do not all start at site 0.
        let shift = rng.random_range(0..g);
        truth.rotate_right(shift);
        let truth_v: Vec<FeatureVector> = truth.iter().map(|&c| pool[c].clone()).collect();
        let mut raw: Vec<Option<FeatureVector>> = truth_v.iter().cloned().map(Some).collect();
        let mut kind: Vec<Option<ErrorType>> = vec![None; g];
        inject(
            &mut rng, cfg, &fmax, &truth, &pool, &assoc, &mut raw, &mut kind,
        );
        objects.push(RawAspectData {
            object: format!("sim_{i}"),
            features: cfg.features[..nf].to_vec(),
            topology: Topology::Circle { sites: g },
            sites: raw,
            truth: Some(truth_v),
            directions: None,
            source: Some(serde_json::json!({"simulator": {"seed": cfg.seed, "object": i}})),
        });
        injected.push(kind);
    }
    let model_base = ModelBase {
        features: cfg.features[..nf].to_vec(),
        objects,
    };
    Simulated {
        model_base,
        injected,
    }
}

fn random_vector(rng: &mut ChaCha8Rng, fmax: &[Feature]) -> FeatureVector {
    FeatureVector(fmax.iter().map(|&m| rng.random_range(0..=m)).collect())
}

/// A random vector different from `not`.
fn random_other(rng: &mut ChaCha8Rng, fmax: &[Feature], not: &FeatureVector) -> FeatureVector {
    loop {
        let v = random_vector(rng, fmax);
        if &v != not {
            return v;
        }
    }
}

fn class_pool(rng: &mut ChaCha8Rng, fmax: &[Feature], n: usize) -> Vec<FeatureVector> {
    let space: u64 = fmax.iter().map(|&m| m as u64 + 1).product();
    let n = (n as u64).min(space) as usize;
    let mut pool: Vec<FeatureVector> = Vec::with_capacity(n);
    while pool.len() < n {
        let v = random_vector(rng, fmax);
        if !pool.contains(&v) {
            pool.push(v);
        }
    }
    pool
}

/// `c` with one feature moved by one (within range).
fn nudge(rng: &mut ChaCha8Rng, c: &FeatureVector, fmax: &[Feature]) -> FeatureVector {
    let mut v = c.clone();
    let k = rng.random_range(0..v.0.len());
    v.0[k] = if v.0[k] == 0 || (v.0[k] < fmax[k] && rng.random_bool(0.5)) {
        v.0[k] + 1
    } else {
        v.0[k] - 1
    };
    v
}

/// Classes and extents of the true aspects of one object (consecutive
/// aspects differ, also across the wrap).
fn true_aspects(rng: &mut ChaCha8Rng, cfg: &SimConfig, n_pool: usize) -> (Vec<usize>, Vec<usize>) {
    let g = cfg.sites.max(1);
    let max_k = (g / cfg.min_extent.max(1)).max(1);
    let lo = cfg.min_aspects.clamp(1, max_k);
    let hi = cfg.max_aspects.clamp(lo, max_k);
    let k = rng.random_range(lo..=hi);
    // Extents: min_extent each, the rest spread at random cut points.
    let spare = g - k * cfg.min_extent.min(g / k);
    let mut cuts: Vec<usize> = (0..k - 1).map(|_| rng.random_range(0..=spare)).collect();
    cuts.sort_unstable();
    let mut extents = Vec::with_capacity(k);
    let mut prev = 0;
    for &c in cuts.iter().chain(std::iter::once(&spare)) {
        extents.push(cfg.min_extent.min(g / k) + c - prev);
        prev = c;
    }
    let mut classes: Vec<usize> = Vec::with_capacity(k);
    for j in 0..k {
        loop {
            let c = rng.random_range(0..n_pool);
            let clash_prev = j > 0 && classes[j - 1] == c;
            let clash_first = j == k - 1 && k > 1 && classes[0] == c;
            if (!clash_prev && !clash_first) || n_pool < 3 {
                classes.push(c);
                break;
            }
        }
    }
    (classes, extents)
}

/// Sites of the true sequence as (start, len, class) runs, non-circular
/// (the simulator keeps away from the wrap when placing errors).
fn runs(truth: &[usize]) -> Vec<(usize, usize, usize)> {
    crate::aag::candidates::linear_runs(truth)
        .iter()
        .map(|r| (r.start, r.len, r.class))
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn inject(
    rng: &mut ChaCha8Rng,
    cfg: &SimConfig,
    fmax: &[Feature],
    truth: &[usize],
    pool: &[FeatureVector],
    assoc: &[FeatureVector],
    raw: &mut [Option<FeatureVector>],
    kind: &mut [Option<ErrorType>],
) {
    let g = truth.len();
    let tm = cfg.theta_min.max(2);
    let mut touched = vec![false; g];
    let free = |touched: &[bool], s: usize, n: usize| (s..s + n).all(|j| j < g && !touched[j]);
    let rs = runs(truth);
    inject_type_i(rng, cfg, fmax, pool, &rs, raw, kind, &mut touched);
    // Isolated blips (Types II and III) and fragmented regions (IV, V):
    // placed inside a true aspect, at least Θmin sites from its ends.
    let place = |rng: &mut ChaCha8Rng, touched: &[bool], n: usize| -> Option<(usize, usize)> {
        for _ in 0..20 {
            let &(s, len, c) = rs.choose(rng)?;
            if len < n + 2 * tm {
                continue;
            }
            let at = s + tm + rng.random_range(0..=len - n - 2 * tm);
            if free(touched, at.saturating_sub(tm), n + 2 * tm) {
                return Some((at, c));
            }
        }
        None
    };
    let per100 = |rate: f64, rng: &mut ChaCha8Rng| -> usize {
        let x = rate * g as f64 / 100.0;
        let base = x.floor();
        base as usize + usize::from(rng.random_bool((x - base).clamp(0.0, 1.0)))
    };
    let place_at_edge =
        |rng: &mut ChaCha8Rng, touched: &[bool], n: usize| -> Option<(usize, usize)> {
            for _ in 0..20 {
                let &(s, len, c) = rs.choose(rng)?;
                if len < n + 2 * tm {
                    continue;
                }
                let at = if rng.random_bool(0.5) { s } else { s + len - n };
                if free(touched, at.saturating_sub(1), n + 2) {
                    return Some((at, c));
                }
            }
            None
        };
    for _ in 0..per100(cfg.rates.type_ii, rng) {
        let n = rng.random_range(1..=2.min(tm - 1));
        let spot = if rng.random_bool(cfg.rates.edge_blips.clamp(0.0, 1.0)) {
            place_at_edge(rng, &touched, n)
        } else {
            place(rng, &touched, n)
        };
        if let Some((at, c)) = spot {
            for j in at..at + n {
                raw[j] = Some(assoc[c].clone());
                kind[j] = Some(ErrorType::TypeII);
                touched[j] = true;
            }
        }
    }
    for _ in 0..per100(cfg.rates.type_iii, rng) {
        let n = rng.random_range(1..=3.min(tm - 1));
        if let Some((at, c)) = place(rng, &touched, n) {
            let v = random_other(rng, fmax, &pool[c]);
            for j in at..at + n {
                raw[j] = Some(v.clone());
                kind[j] = Some(ErrorType::TypeIII);
                touched[j] = true;
            }
        }
    }
    for _ in 0..per100(cfg.rates.fragmented, rng) {
        let n = rng.random_range(tm + 1..=3 * tm);
        if let Some((at, c)) = place(rng, &touched, n) {
            fragment(rng, fmax, &pool[c], at, n, tm, raw, kind, &mut touched);
        }
    }
    // Missing views.
    for j in 0..g {
        if cfg.rates.missing > 0.0 && rng.random_bool(cfg.rates.missing.clamp(0.0, 1.0)) {
            raw[j] = None;
            kind[j] = None;
        }
    }
}

/// Type I: transition zones at true boundaries (interior ones), each a
/// feature vector between the two aspects' over 1..Θmin sites.
#[allow(clippy::too_many_arguments)]
fn inject_type_i(
    rng: &mut ChaCha8Rng,
    cfg: &SimConfig,
    fmax: &[Feature],
    pool: &[FeatureVector],
    rs: &[(usize, usize, usize)],
    raw: &mut [Option<FeatureVector>],
    kind: &mut [Option<ErrorType>],
    touched: &mut [bool],
) {
    let g = touched.len();
    let tm = cfg.theta_min.max(2);
    let free = |touched: &[bool], s: usize, n: usize| (s..s + n).all(|j| j < g && !touched[j]);
    for w in rs.windows(2) {
        if !rng.random_bool(cfg.rates.type_i.clamp(0.0, 1.0)) {
            continue;
        }
        let b = w[1].0; // first site of the right aspect
        let width = rng.random_range(1..tm);
        let left_part = rng.random_range(0..=width);
        if b < left_part {
            continue;
        }
        let s = b - left_part;
        if !free(touched, s.saturating_sub(tm), width + 2 * tm)
            || w[0].1 < left_part + tm
            || w[1].1 < width - left_part + tm
        {
            continue;
        }
        let (x, y) = (&pool[w[0].2], &pool[w[1].2]);
        let mut mid = FeatureVector(x.0.iter().zip(&y.0).map(|(&a, &b)| a.max(b)).collect());
        if &mid == x || &mid == y {
            mid = nudge(rng, &mid, fmax);
            if &mid == x || &mid == y {
                continue;
            }
        }
        for j in s..s + width {
            raw[j] = Some(mid.clone());
            kind[j] = Some(ErrorType::TypeI);
            touched[j] = true;
        }
    }
}

/// A fragmented region (Types IV and V) of `n` sites from `at` inside an
/// aspect of true vector `truth`: true fragments (< Θmin) alternating with
/// noise (1–2 sites), starting and ending with noise.
#[allow(clippy::too_many_arguments)]
fn fragment(
    rng: &mut ChaCha8Rng,
    fmax: &[Feature],
    truth: &FeatureVector,
    at: usize,
    n: usize,
    tm: usize,
    raw: &mut [Option<FeatureVector>],
    kind: &mut [Option<ErrorType>],
    touched: &mut [bool],
) {
    // Alternate true fragments (< Θmin) with noise (1–2 sites);
    // start and end with noise so the enclosing pieces stay valid.
    let mut j = at;
    let mut noisy = true;
    while j < at + n {
        let len = if noisy {
            rng.random_range(1..=2)
        } else {
            rng.random_range(1..tm)
        };
        let len = len.min(at + n - j);
        let v = if noisy {
            let v = random_other(rng, fmax, truth);
            Some(v)
        } else {
            None
        };
        for s in j..j + len {
            touched[s] = true;
            if let Some(v) = &v {
                raw[s] = Some(v.clone());
                kind[s] = Some(ErrorType::TypeV);
            } else {
                kind[s] = Some(ErrorType::TypeIV);
            }
        }
        j += len;
        noisy = !noisy;
    }
    // The region must end with noise (else its last fragment would
    // join the enclosing aspect): a trailing fragment becomes noise.
    let mut s = at + n;
    while s > at && kind[s - 1] == Some(ErrorType::TypeIV) {
        s -= 1;
    }
    if s < at + n {
        let v = random_other(rng, fmax, truth);
        for j in s..at + n {
            raw[j] = Some(v.clone());
            kind[j] = Some(ErrorType::TypeV);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_data() {
        let a = simulate(&SimConfig::default());
        let b = simulate(&SimConfig::default());
        assert_eq!(a.model_base, b.model_base);
        let c = simulate(&SimConfig {
            seed: 2,
            ..SimConfig::default()
        });
        assert_ne!(a.model_base, c.model_base);
    }

    #[test]
    fn clean_data_equals_truth_and_injected_sites_differ() {
        let clean = simulate(&SimConfig {
            rates: ErrorRates::none(),
            ..SimConfig::default()
        });
        for o in &clean.model_base.objects {
            let t = o.truth.as_ref().unwrap();
            assert!(o.sites.iter().zip(t).all(|(s, t)| s.as_ref() == Some(t)));
        }
        let noisy = simulate(&SimConfig::default());
        for (o, kinds) in noisy.model_base.objects.iter().zip(&noisy.injected) {
            let t = o.truth.as_ref().unwrap();
            for (j, k) in kinds.iter().enumerate() {
                let differs = o.sites[j].as_ref() != Some(&t[j]);
                match k {
                    Some(ErrorType::TypeIV) | None => assert!(!differs, "site {j}"),
                    Some(_) => assert!(differs, "site {j} of {}", o.object),
                }
            }
        }
    }

    #[test]
    fn true_aspects_respect_the_minimum_extent() {
        let s = simulate(&SimConfig::default());
        for o in &s.model_base.objects {
            let t = o.truth.as_ref().unwrap();
            let idx: Vec<u32> = {
                let mut cls: Vec<&FeatureVector> = t.iter().collect();
                cls.sort();
                cls.dedup();
                t.iter()
                    .map(|v| cls.binary_search(&v).unwrap() as u32)
                    .collect()
            };
            for r in crate::aag::candidates::circular_runs(&idx) {
                assert!(r.len >= 8, "{} has a true aspect of {}", o.object, r.len);
            }
        }
    }
}
