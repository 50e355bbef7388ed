//! The paper's measures of an AAG (Sections III and IV) and, where the
//! truth is known, measures against it.
//!
//! With M objects, G sites, c the labels judged and D the raw data:
//! S = (1/M) Σ_i Σ_j d(c_ij, c_i,j+1); E = (1/M) Σ_i Σ_j d(c_ij, D_ij);
//! η = μ Σ_j (1−ρ_ij) d(c_ij, c_i,j+1) + ν Σ_j d(c_ij, D_ij) + σ Σ_j ρ_ij
//! with ρ_ij = 1 where d(c_ij, c_i,j+1) > τ. Missing raw sites contribute
//! nothing to terms that need D.
//!
//! Err. redn. is reported three ways (docs/algorithm.md, "Err. redn.:
//! three readings"): with DESIGN.md's E ([`error_to_raw`]), with E counted
//! as the ASSOC_TABLE explains it ([`error_to_raw_assoc`]: a site whose
//! raw class o is an association pair of its label x, P(x | o) ≥ T1, costs
//! (1 − P(x | o))·d(x, o) instead of d), and, where the truth is known, as
//! the reduction of the sites that disagree with the truth.

use serde::{Deserialize, Serialize};

use crate::aag::{assoc, BuildOutput, ClassId, ErrorType, ObjectAag, SiteLabel};
use crate::labels::{ClassCandidate, ModelBase, Topology};
use crate::viewspace::{Circle, GeodesicSphere, ViewSpace};

/// Constants of the Demerit Coefficient η (Section III-A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DemeritConfig {
    /// τ: a step d(c_j, c_j+1) > τ is a prominent discontinuity (ρ = 1).
    pub tau: f64,
    /// μ: weight of the small steps (piecewise smoothness).
    pub mu: f64,
    /// ν: weight of the distance to the raw data (fidelity).
    pub nu: f64,
    /// σ: weight of the number of prominent discontinuities.
    pub sigma: f64,
}

impl Default for DemeritConfig {
    /// Chosen so the three terms have the same order on the demo model
    /// base (docs/algorithm.md, `aag demo --show-eta-terms`).
    fn default() -> Self {
        DemeritConfig {
            tau: DEFAULT_TAU,
            mu: 10.0,
            nu: 0.5,
            sigma: 1.0,
        }
    }
}

/// Default τ: just above the step of one count in one feature whose range
/// is 4 (d = 0.25), so single-count flickers are "small" steps.
pub const DEFAULT_TAU: f64 = 0.3;

/// Tolerance (sites) within which a boundary matches a true one (F1).
pub const BOUNDARY_TOLERANCE: usize = 2;

/// The three terms of η, and η.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Demerit {
    /// Σ (1−ρ) d(c_j, c_j+1).
    pub smooth: f64,
    /// Σ d(c_j, D_j).
    pub fidelity: f64,
    /// Σ ρ_j.
    pub jumps: f64,
    /// μ·smooth + ν·fidelity + σ·jumps.
    pub eta: f64,
}

/// Measures against the true labels.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TruthScores {
    /// Percentage of sites whose raw label is the true one.
    pub accuracy_raw: f64,
    /// Percentage of sites whose cleaned label is the true one.
    pub accuracy_out: f64,
    /// Number of true aspects.
    pub aspects_truth: usize,
    /// |aspects(raw) − aspects(truth)|.
    pub aspect_error_raw: usize,
    /// |aspects(AAG) − aspects(truth)|.
    pub aspect_error_out: usize,
    /// Boundary F1 (±2 sites) of the raw data.
    pub boundary_f1_raw: f64,
    /// Boundary F1 (±2 sites) of the AAG.
    pub boundary_f1_out: f64,
    /// Percentage of sites whose label from the pass without ASSOC_TABLE
    /// estimates (the plain build, `ObjectAag::labels_without_assoc`) is
    /// the true one: the base of Err. redn. against the truth.
    #[serde(default)]
    pub accuracy_out_without_assoc: f64,
}

/// The measures of one object's AAG.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectMetrics {
    /// S(I): smoothness of the raw data.
    pub s_in: f64,
    /// S(O): smoothness of the AAG.
    pub s_out: f64,
    /// E: distance of the AAG to the raw data.
    pub e: f64,
    /// E when decision boundaries ignore the ASSOC_TABLE.
    pub e_without_assoc: f64,
    /// E counted with the ASSOC_TABLE estimates ([`error_to_raw_assoc`]).
    #[serde(default)]
    pub e_assoc: f64,
    /// The same for the pass without ASSOC_TABLE estimates.
    #[serde(default)]
    pub e_assoc_without_assoc: f64,
    /// Aspect-candidates in the raw data.
    pub aspects_in: usize,
    /// Aspects of the AAG.
    pub aspects: usize,
    /// η(I) with its terms.
    pub eta_in: Demerit,
    /// η(O) with its terms.
    pub eta_out: Demerit,
    /// O.D.B.: percentage of sites where a single decision boundary was
    /// taken.
    pub odb: f64,
    /// Error census: percentage of sites of Type I … V.
    pub census: [f64; 5],
    /// Against the truth, when known.
    pub truth: Option<TruthScores>,
    /// Correctness of the Phase II ASSOC_TABLE estimates (%), where the
    /// object is a model base of its own (Table III, [`sphere_metrics`]);
    /// a model base's objects share it ([`ModelBaseMetrics::correctness`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correctness: Option<f64>,
    /// Err. redn. (%): the reduction of E due to the ASSOC_TABLE, where the
    /// object is a model base of its own (Table III).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub err_redn: Option<f64>,
    /// Err. redn. with E counted by the ASSOC_TABLE (%), likewise
    /// ([`ModelBaseMetrics::err_redn_assoc`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub err_redn_assoc: Option<f64>,
    /// Err. redn. against the truth (%), likewise
    /// ([`ModelBaseMetrics::err_redn_truth`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub err_redn_truth: Option<f64>,
    /// Site accuracy of the raw data against the truth (%), where the
    /// truth is known and [`TruthScores`] (circular) does not apply: the
    /// sphere (Table III).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accuracy_raw: Option<f64>,
    /// Site accuracy of the AAG against the truth (%), likewise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accuracy_out: Option<f64>,
}

/// The measures of a model base (one data set): Table I's rows.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelBaseMetrics {
    /// S(I) = (1/M) Σ_i S_i(I).
    pub s_in: f64,
    /// S(O).
    pub s_out: f64,
    /// E(A).
    pub e: f64,
    /// Total number of aspects over the model base.
    pub aspects: usize,
    /// η(I) of the model base (mean over objects).
    pub eta_in: f64,
    /// η(O).
    pub eta_out: f64,
    /// Mean over objects of the terms of η(I).
    pub eta_terms_in: Demerit,
    /// Mean over objects of the terms of η(O).
    pub eta_terms_out: Demerit,
    /// O.D.B. over all sites of the model base (%).
    pub odb: f64,
    /// Correctness of Phase II ASSOC_TABLE estimates (%).
    pub correctness: f64,
    /// Err. redn.: reduction of E(A) when decision boundaries use the
    /// ASSOC_TABLE (%; negative when E grows). DESIGN.md's reading: E is
    /// the plain distance to the raw data.
    pub err_redn: f64,
    /// Err. redn. with E counted as the ASSOC_TABLE explains it
    /// ([`error_to_raw_assoc`], both passes with the same final table): the
    /// reduction from the pass without ASSOC to the ASSOC pass (%; may be
    /// negative).
    #[serde(default)]
    pub err_redn_assoc: f64,
    /// Err. redn. against the truth, where every object has one: the
    /// percentage reduction of the sites whose label is not the true one,
    /// from the pass without ASSOC to the ASSOC pass (%; negative where the
    /// table hurts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub err_redn_truth: Option<f64>,
    /// Table II: percentage of all sites of Type I … V.
    pub census: [f64; 5],
    /// Mean over objects of the truth scores, when every object has truth.
    pub truth: Option<TruthScores>,
}

/// S of labels (class indices) over the edges of `space`: pairs with a
/// missing site are skipped.
pub fn smoothness<V: ViewSpace, L: SiteLabel>(
    space: &V,
    labels: &[L],
    d: impl Fn(ClassId, ClassId) -> f64,
) -> f64 {
    space
        .edges()
        .filter_map(|(a, b)| Some((labels[a].class()?, labels[b].class()?)))
        .map(|(a, b)| d(a, b))
        .sum()
}

/// E of labels against raw data.
pub fn error_to_raw<L: SiteLabel>(
    labels: &[L],
    raw: &[Option<ClassId>],
    d: impl Fn(ClassId, ClassId) -> f64,
) -> f64 {
    labels
        .iter()
        .zip(raw)
        .filter_map(|(&c, &o)| Some((c.class()?, o?)))
        .map(|(c, o)| d(c, o))
        .sum()
}

/// E of labels against raw data counted with the ASSOC_TABLE estimates
/// (the reading of "the error considering the ASSOC_TABLE estimates",
/// Section III-B.4; docs/algorithm.md): a site of label x observed as o
/// costs (1 − P(x | o))·d(x, o) when the association is established —
/// P(x | o) ≥ `t1` (T1) in `assoc`, its row resting on at least
/// `min_support` sites (`assoc_min_support`, as the decision boundaries
/// use it) — and d(x, o) otherwise: the lower of the two errors, since
/// (1 − P)·d ≤ d.
pub fn error_to_raw_assoc<L: SiteLabel>(
    labels: &[L],
    raw: &[Option<ClassId>],
    d: impl Fn(ClassId, ClassId) -> f64,
    assoc: &assoc::AssocTable,
    t1: f64,
    min_support: u64,
) -> f64 {
    labels
        .iter()
        .zip(raw)
        .filter_map(|(&c, &o)| Some((c.class()?, o?)))
        .map(|(x, o)| {
            let p = if x != o && o.index() < assoc.len() && assoc.support(o) >= min_support {
                assoc.p(x, o)
            } else {
                0.0
            };
            if p >= t1 {
                (1.0 - p) * d(x, o)
            } else {
                d(x, o)
            }
        })
        .sum()
}

/// η of labels against raw data, the steps summed over the edges of
/// `space` (the circle's consecutive sites, the sphere's site graph).
pub fn demerit<V: ViewSpace, L: SiteLabel>(
    space: &V,
    labels: &[L],
    raw: &[Option<ClassId>],
    cfg: &DemeritConfig,
    d: impl Fn(ClassId, ClassId) -> f64,
) -> Demerit {
    let (mut smooth, mut jumps) = (0.0, 0.0);
    for (a, b) in space.edges() {
        let (Some(x), Some(y)) = (labels[a].class(), labels[b].class()) else {
            continue;
        };
        let step = d(x, y);
        if step > cfg.tau {
            jumps += 1.0;
        } else {
            smooth += step;
        }
    }
    let fidelity = error_to_raw(labels, raw, &d);
    Demerit {
        smooth,
        fidelity,
        jumps,
        eta: cfg.mu * smooth + cfg.nu * fidelity + cfg.sigma * jumps,
    }
}

/// Boundary positions j (between site j and j+1) of a circular sequence.
fn boundaries<T: PartialEq>(labels: &[T]) -> Vec<usize> {
    let g = labels.len();
    (0..g)
        .filter(|&j| g > 1 && labels[j] != labels[(j + 1) % g])
        .collect()
}

/// F1 of predicted boundaries against true ones, a prediction matching a
/// true boundary within `tol` sites (circularly), each used once.
pub fn boundary_f1<T: PartialEq>(pred: &[T], truth: &[T], tol: usize) -> f64 {
    let g = truth.len();
    let p = boundaries(pred);
    let t = boundaries(truth);
    if p.is_empty() && t.is_empty() {
        return 1.0;
    }
    if p.is_empty() || t.is_empty() {
        return 0.0;
    }
    let mut is_true = vec![false; g];
    for &j in &t {
        is_true[j] = true;
    }
    let mut used = vec![false; g];
    let mut pred_used = vec![false; p.len()];
    let mut matched = 0usize;
    // Nearest first: offsets 0, -1, +1, -2, +2, ...
    let mut offsets: Vec<isize> = vec![0];
    for k in 1..=tol as isize {
        offsets.push(-k);
        offsets.push(k);
    }
    for &off in &offsets {
        for (pi, &j) in p.iter().enumerate() {
            let q = (j as isize + off).rem_euclid(g as isize) as usize;
            if !pred_used[pi] && is_true[q] && !used[q] {
                used[q] = true;
                pred_used[pi] = true;
                matched += 1;
            }
        }
    }
    let precision = matched as f64 / p.len() as f64;
    let recall = matched as f64 / t.len() as f64;
    if matched == 0 {
        0.0
    } else {
        2.0 * precision * recall / (precision + recall)
    }
}

/// Percentage of sites where `labels` equals `truth`.
pub fn site_accuracy<T: PartialEq>(labels: &[T], truth: &[T]) -> f64 {
    if truth.is_empty() {
        return 100.0;
    }
    let ok = labels.iter().zip(truth).filter(|(a, b)| a == b).count();
    100.0 * ok as f64 / truth.len() as f64
}

/// Scores of a label sequence against the truth.
pub fn truth_scores(
    raw: &[Option<ClassCandidate>],
    out: &[ClassCandidate],
    truth: &[ClassCandidate],
) -> TruthScores {
    truth_scores_with_plain(raw, out, out, truth)
}

/// [`truth_scores`] with the labels of the pass without ASSOC_TABLE
/// estimates (`plain`) scored beside.
pub fn truth_scores_with_plain(
    raw: &[Option<ClassCandidate>],
    out: &[ClassCandidate],
    plain: &[ClassCandidate],
    truth: &[ClassCandidate],
) -> TruthScores {
    let raw_opt: Vec<Option<&ClassCandidate>> = raw.iter().map(|x| x.as_ref()).collect();
    let truth_opt: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
    let out_opt: Vec<Option<&ClassCandidate>> = out.iter().map(Some).collect();
    let plain_opt: Vec<Option<&ClassCandidate>> = plain.iter().map(Some).collect();
    let aspects_truth = runs_of(&truth_opt);
    TruthScores {
        accuracy_out_without_assoc: site_accuracy(&plain_opt, &truth_opt),
        accuracy_raw: site_accuracy(&raw_opt, &truth_opt),
        accuracy_out: site_accuracy(&out_opt, &truth_opt),
        aspects_truth,
        aspect_error_raw: runs_of(&raw_opt).abs_diff(aspects_truth),
        aspect_error_out: runs_of(&out_opt).abs_diff(aspects_truth),
        boundary_f1_raw: boundary_f1(&raw_opt, &truth_opt, BOUNDARY_TOLERANCE),
        boundary_f1_out: boundary_f1(&out_opt, &truth_opt, BOUNDARY_TOLERANCE),
    }
}

fn runs_of<T: PartialEq>(labels: &[T]) -> usize {
    let b = boundaries(labels).len();
    if b == 0 {
        1
    } else {
        b
    }
}

/// Measures one object's AAG on its viewing space. The truth scores
/// (aspect counts and boundary F1 are circular) are computed on the
/// circle only.
pub fn object_metrics<V: ViewSpace>(
    space: &V,
    out: &BuildOutput,
    o: &ObjectAag,
    truth: Option<&[ClassCandidate]>,
    raw: &[Option<ClassCandidate>],
    cfg: &DemeritConfig,
) -> ObjectMetrics {
    let d = |a: ClassId, b: ClassId| out.distance(a, b);
    let g = o.raw.len().max(1);
    let circle = matches!(o.topology, Topology::Circle { .. });
    let cleaned: Vec<ClassCandidate> = o.labels.iter().map(|&c| out.class(c).clone()).collect();
    let plain: Vec<ClassCandidate> = o
        .labels_without_assoc
        .iter()
        .map(|&c| out.class(c).clone())
        .collect();
    let support = out.config.assoc_min_support() as u64;
    let e_assoc = |labels: &[ClassId]| {
        error_to_raw_assoc(labels, &o.raw, d, &out.assoc, out.config.t1, support)
    };
    ObjectMetrics {
        s_in: smoothness(space, &o.raw, d),
        s_out: smoothness(space, &o.labels, d),
        e: error_to_raw(&o.labels, &o.raw, d),
        e_without_assoc: error_to_raw(&o.labels_without_assoc, &o.raw, d),
        e_assoc: e_assoc(&o.labels),
        e_assoc_without_assoc: e_assoc(&o.labels_without_assoc),
        aspects_in: o.stats.candidates,
        aspects: o.aspects.len(),
        eta_in: demerit(space, &o.raw, &o.raw, cfg, d),
        eta_out: demerit(space, &o.labels, &o.raw, cfg, d),
        odb: 100.0 * o.stats.odb_sites as f64 / g as f64,
        census: ErrorType::ALL.map(|t| o.census.percent(t)),
        truth: truth
            .filter(|_| circle)
            .map(|t| truth_scores_with_plain(raw, &cleaned, &plain, t)),
        ..ObjectMetrics::default()
    }
}

/// Measures every object and the model base (one data set).
pub fn evaluate(
    mb: &ModelBase,
    out: &BuildOutput,
    cfg: &DemeritConfig,
) -> (Vec<ObjectMetrics>, ModelBaseMetrics) {
    let mut spheres: Vec<GeodesicSphere> = Vec::new();
    let per: Vec<ObjectMetrics> = mb
        .objects
        .iter()
        .zip(&out.objects)
        .map(|(raw, o)| {
            let truth = raw.truth.as_deref();
            match o.topology {
                Topology::Geodesic { frequency } => {
                    if !spheres.iter().any(|s| s.frequency() == frequency) {
                        // The builder accepted this frequency, so it is valid.
                        if let Ok(s) = GeodesicSphere::new(frequency) {
                            spheres.push(s);
                        }
                    }
                    match spheres.iter().find(|s| s.frequency() == frequency) {
                        Some(s) => object_metrics(s, out, o, truth, &raw.sites, cfg),
                        None => ObjectMetrics::default(),
                    }
                }
                Topology::Circle { sites } => {
                    object_metrics(&Circle { sites }, out, o, truth, &raw.sites, cfg)
                }
            }
        })
        .collect();
    let m = per.len().max(1) as f64;
    let mean = |f: &dyn Fn(&ObjectMetrics) -> f64| per.iter().map(f).sum::<f64>() / m;
    let total_sites: usize = out.objects.iter().map(|o| o.raw.len()).sum();
    let odb_sites: usize = out.objects.iter().map(|o| o.stats.odb_sites).sum();
    let e = mean(&|x| x.e);
    let e0 = mean(&|x| x.e_without_assoc);
    let ea = mean(&|x| x.e_assoc);
    let ea0 = mean(&|x| x.e_assoc_without_assoc);
    let mut census = [0.0; 5];
    for t in ErrorType::ALL {
        let n: usize = out.objects.iter().map(|o| o.census.count(t)).sum();
        census[t as usize] = 100.0 * n as f64 / total_sites.max(1) as f64;
    }
    let truth = if per.iter().all(|x| x.truth.is_some()) && !per.is_empty() {
        let ts: Vec<&TruthScores> = per.iter().filter_map(|x| x.truth.as_ref()).collect();
        let mf = |f: &dyn Fn(&TruthScores) -> f64| ts.iter().map(|t| f(t)).sum::<f64>() / m;
        Some(TruthScores {
            accuracy_raw: mf(&|t| t.accuracy_raw),
            accuracy_out: mf(&|t| t.accuracy_out),
            accuracy_out_without_assoc: mf(&|t| t.accuracy_out_without_assoc),
            aspects_truth: ts.iter().map(|t| t.aspects_truth).sum(),
            aspect_error_raw: ts.iter().map(|t| t.aspect_error_raw).sum(),
            aspect_error_out: ts.iter().map(|t| t.aspect_error_out).sum(),
            boundary_f1_raw: mf(&|t| t.boundary_f1_raw),
            boundary_f1_out: mf(&|t| t.boundary_f1_out),
        })
    } else {
        None
    };
    let mbm = ModelBaseMetrics {
        s_in: mean(&|x| x.s_in),
        s_out: mean(&|x| x.s_out),
        e,
        aspects: per.iter().map(|x| x.aspects).sum(),
        eta_in: mean(&|x| x.eta_in.eta),
        eta_out: mean(&|x| x.eta_out.eta),
        eta_terms_in: mean_demerit(per.iter().map(|x| &x.eta_in), m),
        eta_terms_out: mean_demerit(per.iter().map(|x| &x.eta_out), m),
        odb: 100.0 * odb_sites as f64 / total_sites.max(1) as f64,
        correctness: assoc::correctness(&out.assoc_phase2, &out.assoc, out.config.t1),
        err_redn: err_redn(e, e0),
        err_redn_assoc: err_redn(ea, ea0),
        err_redn_truth: truth
            .as_ref()
            .map(|t| err_redn(100.0 - t.accuracy_out, 100.0 - t.accuracy_out_without_assoc)),
        census,
        truth,
    };
    (per, mbm)
}

/// Table III's record of a 3-DOF AAG (a model base of one object on the
/// sphere): the first object's [`ObjectMetrics`] with the model base's
/// Correctness and Err. redn. and, from `truth` (per site), the site
/// accuracies.
pub fn sphere_metrics(
    out: &BuildOutput,
    sphere: &GeodesicSphere,
    demerit: &DemeritConfig,
    truth: Option<&[ClassCandidate]>,
) -> ObjectMetrics {
    let Some(o) = out.objects.first() else {
        return ObjectMetrics::default();
    };
    let m = object_metrics(sphere, out, o, None, &[], demerit);
    let acc = |labels: Vec<Option<ClassId>>| {
        truth.map(|t| {
            let seen: Vec<Option<&ClassCandidate>> =
                labels.iter().map(|c| c.map(|c| out.class(c))).collect();
            let t: Vec<Option<&ClassCandidate>> = t.iter().map(Some).collect();
            site_accuracy(&seen, &t)
        })
    };
    ObjectMetrics {
        correctness: Some(assoc::correctness(
            &out.assoc_phase2,
            &out.assoc,
            out.config.t1,
        )),
        err_redn: Some(err_redn(m.e, m.e_without_assoc)),
        err_redn_assoc: Some(err_redn(m.e_assoc, m.e_assoc_without_assoc)),
        err_redn_truth: acc(o.labels.iter().copied().map(Some).collect()).and_then(|a| {
            let plain = acc(o.labels_without_assoc.iter().copied().map(Some).collect())?;
            Some(err_redn(100.0 - a, 100.0 - plain))
        }),
        accuracy_raw: acc(o.raw.clone()),
        accuracy_out: acc(o.labels.iter().copied().map(Some).collect()),
        ..m
    }
}

/// Err. redn. (%): the reduction of E from `e_without_assoc` to `e` (any
/// error measure: E, E counted with ASSOC, the sites against the truth).
fn err_redn(e: f64, e_without_assoc: f64) -> f64 {
    if e_without_assoc > 0.0 {
        100.0 * (e_without_assoc - e) / e_without_assoc
    } else {
        0.0
    }
}

fn mean_demerit<'a>(xs: impl Iterator<Item = &'a Demerit>, m: f64) -> Demerit {
    let mut t = Demerit::default();
    for x in xs {
        t.smooth += x.smooth / m;
        t.fidelity += x.fidelity / m;
        t.jumps += x.jumps / m;
        t.eta += x.eta / m;
    }
    t
}

/// Mean and sample variance (n − 1; 0 for one value).
pub fn mean_var(xs: &[f64]) -> (f64, f64) {
    let n = xs.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return (mean, 0.0);
    }
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64;
    (mean, var)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::class_id::ids;

    fn raw(xs: &[u32]) -> Vec<Option<ClassId>> {
        ids(xs).into_iter().map(Some).collect()
    }

    fn unit(a: ClassId, b: ClassId) -> f64 {
        (a.get() as f64 - b.get() as f64).abs()
    }

    #[test]
    fn smoothness_is_circular() {
        // 0 0 1 1: steps 0,1,0,1 (the last wraps to the first).
        assert_eq!(
            smoothness(&Circle { sites: 4 }, &ids(&[0, 0, 1, 1]), unit),
            2.0
        );
    }

    #[test]
    fn demerit_splits_small_and_prominent_steps() {
        let cfg = DemeritConfig {
            tau: 1.5,
            mu: 1.0,
            nu: 10.0,
            sigma: 100.0,
        };
        // labels 0 1 3 3 vs raw 0 1 3 2: steps 1 (small), 2 (jump), 0, 3 (jump).
        let d = demerit(
            &Circle { sites: 4 },
            &ids(&[0, 1, 3, 3]),
            &raw(&[0, 1, 3, 2]),
            &cfg,
            unit,
        );
        assert_eq!((d.smooth, d.jumps, d.fidelity), (1.0, 2.0, 1.0));
        assert_eq!(d.eta, 1.0 + 10.0 + 200.0);
    }

    #[test]
    fn boundary_f1_tolerates_two_sites() {
        let truth = [0, 0, 0, 0, 1, 1, 1, 1, 1, 1];
        // Boundaries of truth at 3 (0→1) and 9 (1→0, wrap).
        let near = [0, 0, 0, 0, 0, 0, 1, 1, 1, 1]; // at 5 and 9: both within 2
        assert_eq!(boundary_f1(&near, &truth, 2), 1.0);
        let far = [0, 0, 0, 0, 0, 0, 0, 1, 1, 1]; // at 6 (3 away) and 9
        assert!((boundary_f1(&far, &truth, 2) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn assoc_counted_error_discounts_established_associations_only() {
        // Site 1 is labelled 0 but observed as 1; the table says class 1
        // is observed for an actual 0 three times in four.
        let labels = ids(&[0, 0, 1]);
        let observed = raw(&[0, 1, 1]);
        let mut t = assoc::AssocTable::new(2);
        t.add(ClassId::new(1), ClassId::new(0), 3);
        t.add(ClassId::new(1), ClassId::new(1), 1);
        let e = |t1, support| error_to_raw_assoc(&labels, &observed, unit, &t, t1, support);
        assert!((e(0.5, 4) - 0.25).abs() < 1e-12);
        // Below T1, or a row resting on too few sites: plain d.
        assert_eq!(e(0.8, 4), 1.0);
        assert_eq!(e(0.5, 5), 1.0);
        assert_eq!(e(0.5, 5), error_to_raw(&labels, &observed, unit));
        // A label equal to the raw class costs nothing either way.
        assert_eq!(
            error_to_raw_assoc(&observed, &observed, unit, &t, 0.5, 1),
            0.0
        );
    }

    #[test]
    fn err_redn_against_the_truth_is_the_reduction_of_wrong_sites() {
        use crate::aag::{build_model_base, BuilderConfig, DecisionRule};
        use crate::sim::{simulate, SimConfig};
        let mb = simulate(&SimConfig {
            seed: 3,
            ..SimConfig::default()
        })
        .model_base;
        let cfg = BuilderConfig {
            decision_rule: DecisionRule::AssocDecode,
            ..BuilderConfig::default()
        };
        let out = build_model_base(&mb, &cfg).unwrap();
        let (per, m) = evaluate(&mb, &out, &DemeritConfig::default());
        // By hand: wrong sites of each pass over all objects (every object
        // has the same number of sites).
        let wrong = |f: fn(&ObjectAag) -> &Vec<ClassId>| -> f64 {
            mb.objects
                .iter()
                .zip(&out.objects)
                .map(|(r, o)| {
                    let t = r.truth.as_ref().unwrap();
                    f(o).iter()
                        .zip(t)
                        .filter(|(&c, t)| out.class(c) != *t)
                        .count() as f64
                })
                .sum()
        };
        let (a, p) = (wrong(|o| &o.labels), wrong(|o| &o.labels_without_assoc));
        assert!(p > 0.0);
        let want = 100.0 * (p - a) / p;
        let got = m.err_redn_truth.expect("truth known");
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        // The ASSOC-counted reading compares the two passes under one
        // measure, and never counts more than E.
        for o in &per {
            assert!(o.e_assoc <= o.e + 1e-12);
            assert!(o.e_assoc_without_assoc <= o.e_without_assoc + 1e-12);
        }
        let ea: f64 = per.iter().map(|o| o.e_assoc).sum();
        let ea0: f64 = per.iter().map(|o| o.e_assoc_without_assoc).sum();
        assert!((m.err_redn_assoc - 100.0 * (ea0 - ea) / ea0).abs() < 1e-9);
    }

    #[test]
    fn mean_and_sample_variance() {
        assert_eq!(mean_var(&[1.0, 3.0]), (2.0, 2.0));
        assert_eq!(mean_var(&[5.0]), (5.0, 0.0));
    }
}
