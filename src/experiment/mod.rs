//! Experiments over many data sets: simulate (or take) a model base per
//! data set, build its AAGs, measure, and aggregate Table I's rows as mean
//! and variance over the data sets.
//!
//! * [`images`]: Model Bases I and II through render → extract (raw aspect
//!   data with exact truth, one model base per data set).
//! * [`shard`]: `--shard I/N`, a run split into disjoint slices by index.
//! * [`sphere`]: the 3-DOF columns of Table III with the sphere Potts
//!   baseline.
//! * here: Table I/II rows, the circle baselines' scores and their tuning.

pub mod images;
pub mod shard;
pub mod sphere;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aag::{build_model_base, BuildOutput, BuilderConfig, ClassId, ErrorType, Extent};
use crate::baseline::{mode_filter, potts_circle, BaselineConfig};
use crate::error::Result;
use crate::labels::{ClassCandidate, ModelBase};
use crate::metrics::{
    boundary_f1, evaluate, mean_var, site_accuracy, DemeritConfig, ModelBaseMetrics,
    BOUNDARY_TOLERANCE,
};
use crate::sim::{simulate, SimConfig};

/// One row of a summary table: mean and variance over data sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRow {
    /// Row name as in the paper.
    pub name: String,
    /// Mean over data sets.
    pub mean: f64,
    /// Sample variance over data sets.
    pub var: f64,
    /// The paper's (mean, variance), where it has the row.
    pub paper: Option<(f64, f64)>,
}

/// The rows of Table I (and the truth rows beyond it) from per-data-set
/// metrics.
pub fn table_rows(sets: &[ModelBaseMetrics], paper: &[Option<(f64, f64)>]) -> Vec<TableRow> {
    type Getter = fn(&ModelBaseMetrics) -> Option<f64>;
    let rows: Vec<(&str, Getter)> = vec![
        ("S(I)", |m| Some(m.s_in)),
        ("S(O)", |m| Some(m.s_out)),
        ("E(A)", |m| Some(m.e)),
        ("# aspects", |m| Some(m.aspects as f64)),
        ("η (input data)", |m| Some(m.eta_in)),
        ("η (output data)", |m| Some(m.eta_out)),
        ("O. D. B. (%)", |m| Some(m.odb)),
        ("Correctness (%)", |m| Some(m.correctness)),
        ("Err. redn. (%)", |m| Some(m.err_redn)),
        ("Err. redn., E counted with ASSOC (%)", |m| {
            Some(m.err_redn_assoc)
        }),
        ("Err. redn. against the truth (%)", |m| m.err_redn_truth),
        ("Site accuracy, raw (%)", |m| {
            m.truth.as_ref().map(|t| t.accuracy_raw)
        }),
        ("Site accuracy, AAG (%)", |m| {
            m.truth.as_ref().map(|t| t.accuracy_out)
        }),
        ("Aspect-count error, raw", |m| {
            m.truth.as_ref().map(|t| t.aspect_error_raw as f64)
        }),
        ("Aspect-count error, AAG", |m| {
            m.truth.as_ref().map(|t| t.aspect_error_out as f64)
        }),
        ("Boundary F1 ±2, raw", |m| {
            m.truth.as_ref().map(|t| t.boundary_f1_raw)
        }),
        ("Boundary F1 ±2, AAG", |m| {
            m.truth.as_ref().map(|t| t.boundary_f1_out)
        }),
    ];
    rows.iter()
        .enumerate()
        .filter_map(|(i, (name, f))| {
            let xs: Option<Vec<f64>> = sets.iter().map(f).collect();
            let xs = xs?;
            let (mean, var) = mean_var(&xs);
            Some(TableRow {
                name: name.to_string(),
                mean,
                var,
                paper: paper.get(i).copied().flatten(),
            })
        })
        .collect()
}

/// Table II's rows: mean and variance of the percentage of sites of each
/// error type.
pub fn census_rows(sets: &[ModelBaseMetrics], paper: Option<&[(f64, f64); 5]>) -> Vec<TableRow> {
    ErrorType::ALL
        .iter()
        .map(|&t| {
            let xs: Vec<f64> = sets.iter().map(|m| m.census[t as usize]).collect();
            let (mean, var) = mean_var(&xs);
            TableRow {
                name: format!("Type {}", t.roman()),
                mean,
                var,
                paper: paper.map(|p| p[t as usize]),
            }
        })
        .collect()
}

/// Scores of the baselines against the truth (means over objects).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BaselineScores {
    /// Site accuracy of the mode filter (%).
    pub mode_accuracy: f64,
    /// Boundary F1 of the mode filter.
    pub mode_f1: f64,
    /// Site accuracy of the Potts model (%).
    pub potts_accuracy: f64,
    /// Boundary F1 of the Potts model.
    pub potts_f1: f64,
    /// |aspects(mode filter) − aspects(truth)|, summed over objects (as
    /// the AAG's aspect-count error).
    pub mode_aspect_error: f64,
    /// |aspects(Potts) − aspects(truth)|, summed over objects.
    pub potts_aspect_error: f64,
}

/// Number of runs of a circular sequence (1 when it is constant), the
/// aspect count used by the truth scores.
fn circular_runs<T: PartialEq + Copy>(x: &[T]) -> usize {
    crate::aag::candidates::circular_runs(x).len().max(1)
}

/// Runs the baselines on a model base's raw data and scores them against
/// its truth; `None` when an object has no truth.
pub fn baseline_scores(
    mb: &ModelBase,
    out: &BuildOutput,
    cfg: &BaselineConfig,
) -> Option<BaselineScores> {
    let m = mb.objects.len().max(1) as f64;
    let mut s = BaselineScores::default();
    for (raw, o) in mb.objects.iter().zip(&out.objects) {
        let truth: &[ClassCandidate] = raw.truth.as_deref()?;
        let t: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
        let as_vec = |labels: Vec<Option<ClassId>>| -> Vec<Option<&ClassCandidate>> {
            labels
                .into_iter()
                .map(|c| c.map(|c| out.class(c)))
                .collect()
        };
        let mode = as_vec(mode_filter(&o.raw, cfg.mode_window));
        let potts = as_vec(potts_circle(&o.raw, cfg.potts_lambda));
        s.mode_accuracy += site_accuracy(&mode, &t) / m;
        s.mode_f1 += boundary_f1(&mode, &t, BOUNDARY_TOLERANCE) / m;
        s.potts_accuracy += site_accuracy(&potts, &t) / m;
        s.potts_f1 += boundary_f1(&potts, &t, BOUNDARY_TOLERANCE) / m;
        let n_true = circular_runs(&t);
        s.mode_aspect_error += circular_runs(&mode).abs_diff(n_true) as f64;
        s.potts_aspect_error += circular_runs(&potts).abs_diff(n_true) as f64;
    }
    Some(s)
}

/// One data set's results: the paper's metrics and the baselines' scores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataSetResult {
    /// Table I's rows and more.
    pub metrics: ModelBaseMetrics,
    /// Baselines against the truth.
    pub baselines: Option<BaselineScores>,
}

/// Rows for the baselines: mean and variance over data sets.
pub fn baseline_rows(sets: &[DataSetResult]) -> Vec<TableRow> {
    type Getter = fn(&BaselineScores) -> f64;
    let rows: [(&str, Getter); 6] = [
        ("Site accuracy, mode filter (%)", |b| b.mode_accuracy),
        ("Site accuracy, Potts (%)", |b| b.potts_accuracy),
        ("Boundary F1 ±2, mode filter", |b| b.mode_f1),
        ("Boundary F1 ±2, Potts", |b| b.potts_f1),
        ("Aspect-count error, mode filter", |b| b.mode_aspect_error),
        ("Aspect-count error, Potts", |b| b.potts_aspect_error),
    ];
    rows.iter()
        .filter_map(|(name, f)| {
            let xs: Option<Vec<f64>> = sets.iter().map(|d| d.baselines.as_ref().map(f)).collect();
            let (mean, var) = mean_var(&xs?);
            Some(TableRow {
                name: name.to_string(),
                mean,
                var,
                paper: None,
            })
        })
        .collect()
}

/// Settings of a simulated experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimExperiment {
    /// The simulated model base (its seed is the first data set's).
    pub sim: SimConfig,
    /// Number of data sets (seeds sim.seed, sim.seed+1, …).
    pub datasets: usize,
    /// Builder parameters.
    pub builder: BuilderConfig,
    /// η constants.
    pub demerit: DemeritConfig,
    /// Baseline parameters.
    pub baselines: BaselineConfig,
}

/// Runs a simulated experiment, data sets in parallel; `progress` is called
/// once per finished data set. Results are in data-set order.
pub fn run_simulated(
    exp: &SimExperiment,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<DataSetResult>> {
    exp.builder.validate()?;
    (0..exp.datasets)
        .into_par_iter()
        .map(|k| {
            let sim = SimConfig {
                seed: exp.sim.seed.wrapping_add(k as u64),
                ..exp.sim.clone()
            };
            let data = simulate(&sim);
            let out = build_model_base(&data.model_base, &exp.builder)?;
            let (_, metrics) = evaluate(&data.model_base, &out, &exp.demerit);
            let baselines = baseline_scores(&data.model_base, &out, &exp.baselines);
            progress.tick();
            Ok(DataSetResult { metrics, baselines })
        })
        .collect()
}

/// Builds, measures and scores the baselines of each model base (one per
/// data set), in parallel; results in data-set order.
pub fn run_model_bases(
    sets: &[ModelBase],
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
    baselines: &BaselineConfig,
) -> Result<Vec<DataSetResult>> {
    builder.validate()?;
    sets.par_iter()
        .map(|mb| {
            let out = build_model_base(mb, builder)?;
            let (_, metrics) = evaluate(mb, &out, demerit);
            let baselines = baseline_scores(mb, &out, baselines);
            Ok(DataSetResult { metrics, baselines })
        })
        .collect()
}

/// One candidate parameter of a baseline and its mean score on the tuning
/// data sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuningPoint {
    /// The parameter (w or λ).
    pub value: f64,
    /// Mean site accuracy against the truth (%).
    pub accuracy: f64,
    /// Mean boundary F1 ±2.
    pub f1: f64,
}

/// The circle baselines' parameters chosen on `sets` (the tuning data
/// sets, never the reported ones): the window w and the λ with the highest
/// mean site accuracy against the truth (ties: the smaller value). Returns
/// the choice and every point tried.
pub fn tune_circle_baselines(
    sets: &[ModelBase],
    builder: &BuilderConfig,
    windows: &[usize],
    lambdas: &[f64],
) -> Result<(BaselineConfig, Vec<TuningPoint>, Vec<TuningPoint>)> {
    builder.validate()?;
    let outs: Vec<BuildOutput> = sets
        .par_iter()
        .map(|mb| build_model_base(mb, builder))
        .collect::<Result<_>>()?;
    let score = |cfg: &BaselineConfig, potts: bool| -> TuningPoint {
        let n = sets.len().max(1) as f64;
        let (mut acc, mut f1) = (0.0, 0.0);
        for (mb, out) in sets.iter().zip(&outs) {
            if let Some(b) = baseline_scores(mb, out, cfg) {
                if potts {
                    acc += b.potts_accuracy / n;
                    f1 += b.potts_f1 / n;
                } else {
                    acc += b.mode_accuracy / n;
                    f1 += b.mode_f1 / n;
                }
            }
        }
        TuningPoint {
            value: if potts {
                cfg.potts_lambda
            } else {
                cfg.mode_window as f64
            },
            accuracy: acc,
            f1,
        }
    };
    let base = BaselineConfig::default();
    let wpts: Vec<TuningPoint> = windows
        .par_iter()
        .map(|&w| {
            score(
                &BaselineConfig {
                    mode_window: w,
                    ..base.clone()
                },
                false,
            )
        })
        .collect();
    let lpts: Vec<TuningPoint> = lambdas
        .par_iter()
        .map(|&l| {
            score(
                &BaselineConfig {
                    potts_lambda: l,
                    ..base.clone()
                },
                true,
            )
        })
        .collect();
    let best = |pts: &[TuningPoint]| {
        pts.iter()
            .fold(None::<&TuningPoint>, |b, p| match b {
                Some(q) if q.accuracy >= p.accuracy => Some(q),
                _ => Some(p),
            })
            .map(|p| p.value)
    };
    let cfg = BaselineConfig {
        mode_window: best(&wpts).map_or(base.mode_window, |v| v as usize),
        potts_lambda: best(&lpts).unwrap_or(base.potts_lambda),
    };
    Ok((cfg, wpts, lpts))
}

/// Mode-filter windows tried on the tuning seeds (the largest tried
/// before issue #15, 15, was the chosen one on both model bases, so the
/// grid now reaches well past it).
pub const TUNING_WINDOWS: [usize; 11] = [3, 5, 7, 9, 11, 13, 15, 19, 23, 31, 41];
/// Potts λ values tried on the tuning seeds (circle); like the windows,
/// extended past the former edge (6, chosen on Model Base I).
pub const TUNING_LAMBDAS: [f64; 13] = [
    1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 16.0, 24.0,
];

/// Θmin fractions of the turn the builder is tuned over (2, 3, 4, 6, 8 and
/// 12 sites at 200 steps); Θp = N_min = 2Θmin.
pub const BUILDER_THETA_GRID: [f64; 6] = [0.01, 0.015, 0.02, 0.03, 0.04, 0.06];

/// One builder configuration tried on the tuning data sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuilderPoint {
    /// Short description (the parameters that differ from the defaults).
    pub label: String,
    /// The configuration.
    pub config: BuilderConfig,
    /// Mean site accuracy of the AAG against the truth (%).
    pub accuracy: f64,
    /// Mean boundary F1 ±2 of the AAG.
    pub f1: f64,
    /// Mean number of aspects per data set (summed over its objects).
    pub aspects: f64,
    /// The truth's mean number of aspects per data set.
    pub truth_aspects: f64,
}

impl BuilderPoint {
    /// |aspects − the truth's| / the truth's: the relative aspect-count
    /// error of issue #15's third target.
    pub fn aspect_deviation(&self) -> f64 {
        (self.aspects - self.truth_aspects).abs() / self.truth_aspects.max(1.0)
    }
}

/// Site-accuracy margin (points) over the best tuned baseline that issue
/// #15's first 1-DOF target asks of the AAG ("at least 2 points above";
/// not a paper symbol).
pub const TARGET_ACCURACY_MARGIN: f64 = 2.0;

/// Relative tolerance of the AAG's aspect count around the truth's, issue
/// #15's third 1-DOF target ("within ±25 %"; not a paper symbol).
pub const TARGET_ASPECT_TOLERANCE: f64 = 0.25;

/// Issue #15's three 1-DOF targets on some data sets, from the tuned
/// baselines' scores there: site accuracy ≥ the best tuned baseline's +
/// [`TARGET_ACCURACY_MARGIN`], boundary F1 ±2 ≥ the better tuned
/// baseline's, the aspect count within [`TARGET_ASPECT_TOLERANCE`] of the
/// truth's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Targets {
    /// The best tuned baseline's mean site accuracy (%).
    pub baseline_accuracy: f64,
    /// The better of the tuned baselines' mean boundary F1 ±2.
    pub baseline_f1: f64,
}

impl Targets {
    /// The targets of the baselines tuned to `cfg` whose tuning points are
    /// `windows` (mode filter) and `lambdas` (Potts), as
    /// [`tune_circle_baselines`] returns them; `None` when `cfg`'s values
    /// are not among the points.
    pub fn of_baselines(
        cfg: &BaselineConfig,
        windows: &[TuningPoint],
        lambdas: &[TuningPoint],
    ) -> Option<Self> {
        let w = windows.iter().find(|p| p.value == cfg.mode_window as f64)?;
        let l = lambdas.iter().find(|p| p.value == cfg.potts_lambda)?;
        Some(Targets {
            baseline_accuracy: w.accuracy.max(l.accuracy),
            baseline_f1: w.f1.max(l.f1),
        })
    }

    /// Which of the three targets `p` meets: [accuracy, F1, aspect count].
    pub fn met(&self, p: &BuilderPoint) -> [bool; 3] {
        [
            p.accuracy >= self.baseline_accuracy + TARGET_ACCURACY_MARGIN,
            p.f1 >= self.baseline_f1,
            p.aspect_deviation() <= TARGET_ASPECT_TOLERANCE,
        ]
    }

    /// How many of the three targets `p` meets.
    pub fn count(&self, p: &BuilderPoint) -> usize {
        self.met(p).iter().filter(|&&m| m).count()
    }
}

/// How [`tune_builder_by`] chooses among the builder points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BuilderCriterion {
    /// The baselines' own criterion: the highest mean site accuracy.
    Accuracy,
    /// Issue #15's targets: the most of the three 1-DOF targets met
    /// ([`Targets::count`]), then the highest mean site accuracy.
    Targets(Targets),
}

impl BuilderCriterion {
    /// True when `p` is strictly preferred to `q`.
    fn prefers(&self, p: &BuilderPoint, q: &BuilderPoint) -> bool {
        match self {
            BuilderCriterion::Accuracy => p.accuracy > q.accuracy,
            BuilderCriterion::Targets(t) => (t.count(p), p.accuracy) > (t.count(q), q.accuracy),
        }
    }
}

/// The points of `pts` on the frontier of site accuracy (higher), boundary
/// F1 (higher) and relative aspect-count error (lower): no other point is
/// at least as good on all three and better on one. Indices into `pts`,
/// by descending accuracy (ties: grid order).
pub fn builder_frontier(pts: &[BuilderPoint]) -> Vec<usize> {
    let key = |p: &BuilderPoint| [p.accuracy, p.f1, -p.aspect_deviation()];
    let dominates = |a: [f64; 3], b: [f64; 3]| {
        a.iter().zip(&b).all(|(x, y)| x >= y) && a.iter().zip(&b).any(|(x, y)| x > y)
    };
    let mut out: Vec<usize> = (0..pts.len())
        .filter(|&i| {
            let ki = key(&pts[i]);
            !pts.iter().any(|q| dominates(key(q), ki))
        })
        .collect();
    out.sort_by(|&a, &b| pts[b].accuracy.total_cmp(&pts[a].accuracy));
    out
}

/// The grid the builder is tuned over (issue #15, one protocol for every
/// cleaner): the decision rule (the paper's readings and the decoders),
/// Θmin (with Θp = 2Θmin, N_min = 2Θmin as in the defaults), T2–T4 for
/// Fig. 7's rules, and λ_d for the decoders; with `prior` (learned on the
/// tuning seeds' truth) also the ASSOC decoder with that prior.
pub fn builder_grid(prior: Option<&crate::aag::AssocPrior>) -> Vec<BuilderConfig> {
    use crate::aag::DecisionRule as R;
    let base = BuilderConfig::default();
    let mut out = Vec::new();
    for theta in BUILDER_THETA_GRID {
        let at = BuilderConfig {
            theta_min: Extent::fraction(theta),
            theta_p: Extent::fraction(2.0 * theta),
            n_min: Extent::fraction(2.0 * theta),
            ..base.clone()
        };
        for rule in [R::Mismatch, R::AssocMismatch, R::SquareError] {
            for (t2, t3, t4) in [(0.6, 0.3, 0.2), (0.5, 0.2, 0.15), (0.7, 0.4, 0.3)] {
                out.push(BuilderConfig {
                    decision_rule: rule,
                    t2,
                    t3,
                    t4,
                    ..at.clone()
                });
            }
        }
        let mut decoders = vec![
            (R::AssocDecode, false, None),
            (R::AssocDecode, true, None),
            (R::Decode, false, None),
        ];
        if let Some(p) = prior {
            decoders.push((R::AssocDecode, false, Some(p.clone())));
            decoders.push((R::AssocDecode, true, Some(p.clone())));
        }
        let short: Vec<(R, bool, Option<crate::aag::AssocPrior>)> = decoders
            .iter()
            .filter(|(rule, fact, _)| *rule == R::AssocDecode && !fact)
            .cloned()
            .collect();
        for (rule, fact, prior) in decoders {
            for pen in BUILDER_PENALTY_GRID {
                out.push(BuilderConfig {
                    decision_rule: rule,
                    decode_penalty: pen,
                    decode_factorised: fact,
                    assoc_prior: prior.clone(),
                    ..at.clone()
                });
            }
        }
        // Long anchors, shorter decoded aspects between them.
        for (rule, _, prior) in short {
            for m in BUILDER_DECODER_EXTENTS {
                for pen in BUILDER_PENALTY_GRID {
                    out.push(BuilderConfig {
                        decision_rule: rule,
                        decode_penalty: pen,
                        decode_min_extent: Some(m),
                        assoc_prior: prior.clone(),
                        ..at.clone()
                    });
                }
            }
        }
    }
    out
}

/// The decoders' λ_d values the builder is tuned over (−ln units per
/// aspect change).
pub const BUILDER_PENALTY_GRID: [f64; 7] = [1.0, 2.0, 4.0, 6.0, 8.0, 12.0, 16.0];

/// The decoder's own minimum extents (sites, `decode_min_extent`) tried
/// with each Θmin of [`BUILDER_THETA_GRID`] by the whole-column ASSOC
/// decoder (with and without the prior): anchors of Θmin, shorter decoded
/// aspects between them (issue #15: the truth's aspects are mostly
/// shorter than any Θmin that finds anchors).
pub const BUILDER_DECODER_EXTENTS: [usize; 2] = [1, 2];

/// The tuned parameters of `c`, for tables.
pub fn describe_builder(c: &BuilderConfig) -> String {
    let rule = serde_json::to_value(c.decision_rule)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    let mut s = format!(
        "{rule}, Θmin {}, Θp {}, N_min {}",
        c.theta_min, c.theta_p, c.n_min
    );
    if c.decision_rule.decodes() {
        s.push_str(&format!(", λ_d {}", c.decode_penalty));
        if c.decode_factorised {
            s.push_str(", factorised");
        }
        if let Some(m) = c.decode_min_extent {
            s.push_str(&format!(", decoder Θmin {m}"));
        }
        if c.assoc_prior.is_some() {
            s.push_str(", prior");
        }
    } else {
        s.push_str(&format!(", T2 {} T3 {} T4 {}", c.t2, c.t3, c.t4));
    }
    s
}

/// The AAG labels of `out` against `mb`'s truth: mean site accuracy (%),
/// boundary F1, the pass without ASSOC's site accuracy, and, summed over
/// the objects, the aspect-count error, the aspects and the truth's
/// aspects; `None` without a truth.
fn aag_scores(mb: &ModelBase, out: &BuildOutput) -> Option<[f64; 6]> {
    let m = mb.objects.len().max(1) as f64;
    let mut s = [0.0; 6];
    for (raw, o) in mb.objects.iter().zip(&out.objects) {
        let truth: &[ClassCandidate] = raw.truth.as_deref()?;
        let t: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
        let as_vec = |labels: &[ClassId]| -> Vec<Option<&ClassCandidate>> {
            labels.iter().map(|&c| Some(out.class(c))).collect()
        };
        let l = as_vec(&o.labels);
        s[0] += site_accuracy(&l, &t) / m;
        s[1] += boundary_f1(&l, &t, BOUNDARY_TOLERANCE) / m;
        s[2] += site_accuracy(&as_vec(&o.labels_without_assoc), &t) / m;
        let (a, b) = (circular_runs(&l), circular_runs(&t));
        s[3] += a.abs_diff(b) as f64;
        s[4] += a as f64;
        s[5] += b as f64;
    }
    Some(s)
}

/// The builder's parameters chosen on `sets` (the tuning data sets, never
/// the reported ones) by the baselines' criterion, the highest mean site
/// accuracy against the truth: [`tune_builder_by`] with
/// [`BuilderCriterion::Accuracy`].
pub fn tune_builder(
    sets: &[ModelBase],
    grid: &[BuilderConfig],
) -> Result<(BuilderConfig, Vec<BuilderPoint>)> {
    tune_builder_by(sets, grid, &BuilderCriterion::Accuracy)
}

/// The builder's parameters chosen on `sets` (the tuning data sets, never
/// the reported ones) by `criterion` (ties: the earlier grid point).
/// Returns the choice and every point tried.
///
/// A point with a prior ASSOC (learned from these sets' truth) is scored
/// on each set with the prior learned again from the *other* sets
/// ([`cross_fitted_priors`]), so that its score, like the report seeds',
/// is on noise the prior never saw; the choice keeps the prior of all the
/// sets. With one set the prior is scored in-sample.
pub fn tune_builder_by(
    sets: &[ModelBase],
    grid: &[BuilderConfig],
    criterion: &BuilderCriterion,
) -> Result<(BuilderConfig, Vec<BuilderPoint>)> {
    for c in grid {
        c.validate()?;
    }
    let priors = cross_fitted_priors(sets);
    let pts: Vec<BuilderPoint> = grid
        .par_iter()
        .map(|cfg| builder_point(sets, cfg, &priors))
        .collect::<Result<_>>()?;
    let best = choose_builder(&pts, criterion)
        .map_or_else(BuilderConfig::default, |i| pts[i].config.clone());
    Ok((best, pts))
}

/// The builder's tuning on some data sets and its frontier scored on
/// others ([`tune_builder_with_frontier`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BuilderTuning {
    /// The chosen configuration.
    pub chosen: BuilderConfig,
    /// Every point on the tuning sets.
    pub points: Vec<BuilderPoint>,
    /// The criterion of the choice.
    pub criterion: BuilderCriterion,
    /// The frontier ([`builder_frontier`], indices into `points`), each
    /// point scored on the reported sets (not used for the choice).
    pub frontier: Vec<(usize, BuilderPoint)>,
}

/// [`tune_builder_by`] on `tuning`, then the frontier of the points
/// scored on `report` with their own priors.
pub fn tune_builder_with_frontier(
    tuning: &[ModelBase],
    report: &[ModelBase],
    grid: &[BuilderConfig],
    criterion: BuilderCriterion,
) -> Result<BuilderTuning> {
    let (chosen, points) = tune_builder_by(tuning, grid, &criterion)?;
    let frontier = builder_frontier(&points)
        .into_par_iter()
        .map(|i| Ok((i, builder_point(report, &points[i].config, &[])?)))
        .collect::<Result<Vec<_>>>()?;
    Ok(BuilderTuning {
        chosen,
        points,
        criterion,
        frontier,
    })
}

/// The index of the point of `pts` that `criterion` chooses (ties: the
/// earlier point); `None` for no points.
pub fn choose_builder(pts: &[BuilderPoint], criterion: &BuilderCriterion) -> Option<usize> {
    (0..pts.len()).fold(None, |b, i| match b {
        Some(q) if !criterion.prefers(&pts[i], &pts[q]) => Some(q),
        _ => Some(i),
    })
}

/// The scores of the builder `cfg` on `sets` (means over the sets); a
/// point with a prior is scored on set k with `priors[k]` when given
/// (cross-fitting, [`tune_builder_by`]), with its own prior otherwise.
pub fn builder_point(
    sets: &[ModelBase],
    cfg: &BuilderConfig,
    priors: &[crate::aag::AssocPrior],
) -> Result<BuilderPoint> {
    let n = sets.len().max(1) as f64;
    let mut sum = [0.0; 6];
    for (k, mb) in sets.iter().enumerate() {
        let refit;
        let cfg = match (&cfg.assoc_prior, priors.get(k)) {
            (Some(_), Some(p)) => {
                refit = BuilderConfig {
                    assoc_prior: Some(p.clone()),
                    ..cfg.clone()
                };
                &refit
            }
            _ => cfg,
        };
        let out = build_model_base(mb, cfg)?;
        if let Some(s) = aag_scores(mb, &out) {
            for (a, b) in sum.iter_mut().zip(s) {
                *a += b / n;
            }
        }
    }
    Ok(BuilderPoint {
        label: describe_builder(cfg),
        config: cfg.clone(),
        accuracy: sum[0],
        f1: sum[1],
        aspects: sum[4],
        truth_aspects: sum[5],
    })
}

/// For each of `sets`, the prior ASSOC learned from the truth of the
/// others (cross-fitting, so no set is scored with a prior that saw its
/// own noise); empty for fewer than two sets.
pub fn cross_fitted_priors(sets: &[ModelBase]) -> Vec<crate::aag::AssocPrior> {
    if sets.len() < 2 {
        return Vec::new();
    }
    (0..sets.len())
        .map(|k| {
            crate::aag::AssocPrior::learn(
                sets.iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .flat_map(|(_, m)| &m.objects),
            )
        })
        .collect()
}

/// The AAG of `cfg` on each of `sets` with its prior ASSOC learned again,
/// for each object, from the `tuning` data sets' objects of *other* names
/// only (leave one object out, issue #15): the tuned builder's mean site
/// accuracy (%) and boundary F1 ±2 on objects whose own views never
/// entered the prior, one `[accuracy, F1]` per data set. `None` when `cfg`
/// has no prior; an object without truth scores nothing.
pub fn left_out_prior_scores(
    tuning: &[ModelBase],
    sets: &[ModelBase],
    cfg: &BuilderConfig,
) -> Result<Option<Vec<[f64; 2]>>> {
    if cfg.assoc_prior.is_none() {
        return Ok(None);
    }
    cfg.validate()?;
    let mut names: Vec<&str> = sets
        .iter()
        .flat_map(|m| m.objects.iter().map(|o| o.object.as_str()))
        .collect();
    names.sort_unstable();
    names.dedup();
    let priors: Vec<(&str, BuilderConfig)> = names
        .iter()
        .map(|&name| {
            let p = crate::aag::AssocPrior::learn(
                tuning
                    .iter()
                    .flat_map(|m| m.objects.iter().filter(|o| o.object != name)),
            );
            (
                name,
                BuilderConfig {
                    assoc_prior: Some(p),
                    ..cfg.clone()
                },
            )
        })
        .collect();
    sets.par_iter()
        .map(|mb| {
            let m = mb.objects.len().max(1) as f64;
            let mut s = [0.0; 2];
            for (i, raw) in mb.objects.iter().enumerate() {
                let Some(truth) = raw.truth.as_deref() else {
                    continue;
                };
                let Some((_, c)) = priors.iter().find(|(n, _)| *n == raw.object) else {
                    continue;
                };
                let out = build_model_base(mb, c)?;
                let t: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
                let l: Vec<Option<&ClassCandidate>> = out.objects[i]
                    .labels
                    .iter()
                    .map(|&c| Some(out.class(c)))
                    .collect();
                s[0] += site_accuracy(&l, &t) / m;
                s[1] += boundary_f1(&l, &t, BOUNDARY_TOLERANCE) / m;
            }
            Ok(s)
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// Every cleaner's mean scores over data sets (site accuracy %, boundary
/// F1, aspect-count error summed over objects).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CleanerScores {
    /// Raw data's site accuracy.
    pub raw: f64,
    /// The AAG's.
    pub aag: f64,
    /// The AAG's pass without ASSOC.
    pub aag_without_assoc: f64,
    /// The AAG's boundary F1.
    pub aag_f1: f64,
    /// The AAG's aspect-count error.
    pub aag_aspect_error: f64,
    /// The mode filter's site accuracy.
    pub mode: f64,
    /// The mode filter's boundary F1.
    pub mode_f1: f64,
    /// The Potts model's site accuracy.
    pub potts: f64,
    /// The Potts model's boundary F1.
    pub potts_f1: f64,
}

/// [`CleanerScores`] of the builder `cfg` and the baselines `bl` on `sets`.
pub fn score_cleaners(
    sets: &[ModelBase],
    cfg: &BuilderConfig,
    bl: &BaselineConfig,
) -> Result<CleanerScores> {
    let n = sets.len().max(1) as f64;
    let mut s = CleanerScores::default();
    for mb in sets {
        let out = build_model_base(mb, cfg)?;
        if let (Some(a), Some(b)) = (aag_scores(mb, &out), baseline_scores(mb, &out, bl)) {
            let m = mb.objects.len().max(1) as f64;
            let mut raw = 0.0;
            for (r, o) in mb.objects.iter().zip(&out.objects) {
                if let Some(truth) = r.truth.as_deref() {
                    let t: Vec<Option<&ClassCandidate>> = truth.iter().map(Some).collect();
                    let l: Vec<Option<&ClassCandidate>> =
                        o.raw.iter().map(|&c| c.map(|c| out.class(c))).collect();
                    raw += site_accuracy(&l, &t) / m;
                }
            }
            s.raw += raw / n;
            s.aag += a[0] / n;
            s.aag_f1 += a[1] / n;
            s.aag_without_assoc += a[2] / n;
            s.aag_aspect_error += a[3] / n;
            s.mode += b.mode_accuracy / n;
            s.mode_f1 += b.mode_f1 / n;
            s.potts += b.potts_accuracy / n;
            s.potts_f1 += b.potts_f1 / n;
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{simulate, SimConfig};

    #[test]
    fn left_out_prior_excludes_the_objects_own_views() {
        let sim = |seed| {
            simulate(&SimConfig {
                seed,
                ..SimConfig::default()
            })
            .model_base
        };
        let tuning = vec![sim(700), sim(701)];
        let report = vec![sim(9)];
        let prior = crate::aag::AssocPrior::learn(tuning.iter().flat_map(|m| &m.objects));
        let cfg = BuilderConfig {
            decision_rule: crate::aag::DecisionRule::AssocDecode,
            assoc_prior: Some(prior),
            ..BuilderConfig::default()
        };
        assert_eq!(
            left_out_prior_scores(&tuning, &report, &BuilderConfig::default()).unwrap(),
            None
        );
        let got = left_out_prior_scores(&tuning, &report, &cfg)
            .unwrap()
            .expect("a prior");
        assert_eq!(got.len(), 1);
        // By hand: each object built with the prior of the others only.
        let mb = &report[0];
        let m = mb.objects.len() as f64;
        let mut acc = 0.0;
        for (i, o) in mb.objects.iter().enumerate() {
            let p = crate::aag::AssocPrior::learn(
                tuning
                    .iter()
                    .flat_map(|t| t.objects.iter().filter(|x| x.object != o.object)),
            );
            let out = build_model_base(
                mb,
                &BuilderConfig {
                    assoc_prior: Some(p),
                    ..cfg.clone()
                },
            )
            .unwrap();
            let truth = o.truth.as_ref().unwrap();
            let hit = out.objects[i]
                .labels
                .iter()
                .zip(truth)
                .filter(|(&c, t)| out.class(c) == *t)
                .count();
            acc += 100.0 * hit as f64 / truth.len() as f64 / m;
        }
        assert!((got[0][0] - acc).abs() < 1e-9, "{} vs {acc}", got[0][0]);
        assert!(got[0][0] > 0.0 && got[0][1] >= 0.0);
    }

    #[test]
    fn a_prior_point_is_scored_with_the_prior_of_the_other_tuning_sets() {
        let sets: Vec<ModelBase> = (0..2)
            .map(|k| {
                simulate(&SimConfig {
                    seed: 600 + k,
                    ..SimConfig::default()
                })
                .model_base
            })
            .collect();
        let full = crate::aag::AssocPrior::learn(sets.iter().flat_map(|m| &m.objects));
        let cfg = BuilderConfig {
            decision_rule: crate::aag::DecisionRule::AssocDecode,
            assoc_prior: Some(full.clone()),
            ..BuilderConfig::default()
        };
        let (best, pts) = tune_builder(&sets, std::slice::from_ref(&cfg)).unwrap();
        // The choice keeps the prior of every set ...
        assert_eq!(best.assoc_prior.as_ref(), Some(&full));
        // ... and its score is each set's with the other set's prior.
        let mut acc = 0.0;
        for k in 0..2 {
            let other = crate::aag::AssocPrior::learn(&sets[1 - k].objects);
            assert_ne!(other, full);
            let c = BuilderConfig {
                assoc_prior: Some(other),
                ..cfg.clone()
            };
            let out = build_model_base(&sets[k], &c).unwrap();
            acc += aag_scores(&sets[k], &out).unwrap()[0] / 2.0;
        }
        assert!(
            (pts[0].accuracy - acc).abs() < 1e-9,
            "{} vs {acc}",
            pts[0].accuracy
        );
        // One set: nothing to cross-fit, the prior is scored in-sample.
        assert!(cross_fitted_priors(&sets[..1]).is_empty());
    }

    /// A literal point: site accuracy, F1, aspects (the truth has 100).
    fn point(accuracy: f64, f1: f64, aspects: f64) -> BuilderPoint {
        BuilderPoint {
            label: String::new(),
            config: BuilderConfig::default(),
            accuracy,
            f1,
            aspects,
            truth_aspects: 100.0,
        }
    }

    #[test]
    fn the_frontier_keeps_the_points_no_other_beats_on_all_three() {
        let pts = [
            point(50.0, 0.1, 10.0),   // the most accurate
            point(40.0, 0.5, 90.0),   // the best F1
            point(39.0, 0.4, 80.0),   // worse than the one before on all three
            point(50.0, 0.1, 5.0),    // as the first, with a worse count
            point(45.0, 0.05, 100.0), // the exact count
        ];
        assert_eq!(builder_frontier(&pts), vec![0, 4, 1]);
        assert!(builder_frontier(&[]).is_empty());
    }

    #[test]
    fn the_targets_criterion_prefers_more_targets_met_then_accuracy() {
        // The best baseline: 48 % site accuracy, F1 0.3 (so the accuracy
        // target is 50 %); the truth has 100 aspects (75..=125 meet it).
        let t = Targets {
            baseline_accuracy: 48.0,
            baseline_f1: 0.3,
        };
        let pts = [
            point(50.0, 0.1, 10.0),   // accuracy only
            point(40.0, 0.5, 90.0),   // F1 and count
            point(45.0, 0.05, 100.0), // count only
            point(41.0, 0.5, 125.0),  // F1 and count (on the edge), more accurate
        ];
        assert_eq!(t.met(&pts[0]), [true, false, false]);
        assert_eq!(t.met(&pts[1]), [false, true, true]);
        assert_eq!(t.met(&pts[3]), [false, true, true]);
        assert_eq!(t.met(&point(49.99, 0.29, 74.0)), [false, false, false]);
        assert_eq!(choose_builder(&pts, &BuilderCriterion::Accuracy), Some(0));
        assert_eq!(choose_builder(&pts, &BuilderCriterion::Targets(t)), Some(3));
        // Equal on both: the earlier point.
        let tie = [point(40.0, 0.5, 90.0), point(40.0, 0.6, 100.0)];
        assert_eq!(choose_builder(&tie, &BuilderCriterion::Targets(t)), Some(0));
        assert_eq!(choose_builder(&[], &BuilderCriterion::Accuracy), None);
    }

    #[test]
    fn the_targets_come_from_the_tuned_baselines_points() {
        let tp = |value, accuracy, f1| TuningPoint {
            value,
            accuracy,
            f1,
        };
        let windows = [tp(3.0, 40.0, 0.5), tp(9.0, 45.0, 0.3)];
        let lambdas = [tp(1.0, 44.0, 0.2), tp(8.0, 47.0, 0.0)];
        let cfg = BaselineConfig {
            mode_window: 9,
            potts_lambda: 8.0,
        };
        // Accuracy: the better of the chosen two (Potts λ 8); F1: the
        // better of theirs (the mode filter at w 9), not the best window's.
        assert_eq!(
            Targets::of_baselines(&cfg, &windows, &lambdas),
            Some(Targets {
                baseline_accuracy: 47.0,
                baseline_f1: 0.3,
            })
        );
        let other = BaselineConfig {
            mode_window: 5,
            ..cfg
        };
        assert_eq!(Targets::of_baselines(&other, &windows, &lambdas), None);
    }

    #[test]
    fn builder_tuning_takes_the_most_accurate_point_and_beats_the_defaults() {
        let sets: Vec<ModelBase> = (0..2)
            .map(|k| {
                simulate(&SimConfig {
                    seed: 500 + k,
                    ..SimConfig::default()
                })
                .model_base
            })
            .collect();
        let prior = crate::aag::AssocPrior::learn(sets.iter().flat_map(|m| &m.objects));
        let grid = builder_grid(Some(&prior));
        let (best, pts) = tune_builder(&sets, &grid).expect("tuning runs");
        assert_eq!(pts.len(), grid.len());
        let max = pts.iter().map(|p| p.accuracy).fold(f64::MIN, f64::max);
        let chosen = pts
            .iter()
            .find(|p| p.config == best)
            .expect("chosen is a point");
        assert_eq!(chosen.accuracy, max);
        // The points differ (the grid is not degenerate), and the chosen
        // builder is at least as accurate as the defaults on these sets.
        assert!(pts.iter().any(|p| p.accuracy < max));
        let bl = BaselineConfig::default();
        let tuned = score_cleaners(&sets, &best, &bl).expect("score");
        let def = score_cleaners(&sets, &BuilderConfig::default(), &bl).expect("score");
        assert!(tuned.aag >= def.aag, "{} < {}", tuned.aag, def.aag);
        assert!(tuned.raw > 0.0 && tuned.raw == def.raw);
    }
}
