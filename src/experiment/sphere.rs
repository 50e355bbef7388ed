//! The 3-DOF experiment (Table III): the clean CAD aspect data on the
//! geodesic sphere, perturbed at each noise level k (k% of the sites
//! redrawn, [`crate::cad::inject_noise`]), the 3-DOF AAG of each, and the
//! sphere Potts baselines (by ICM, [`crate::baseline::sphere::potts_graph_icm`],
//! and by alpha-expansion, [`crate::baseline::sphere::potts_graph_expansion`])
//! on the same labels, all scored against the clean data.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aag::sphere::{build_sphere, components};
use crate::aag::{BuildOutput, BuilderConfig, ClassId};
use crate::baseline::sphere::{potts_graph_expansion, potts_graph_icm};
use crate::cad::{inject_noise, sphere_labels, FeatureConfig, Polyhedron};
use crate::error::{Error, LabelsError, Result};
use crate::labels::{FeatureVector, RawAspectData};
use crate::metrics::{site_accuracy, sphere_metrics, DemeritConfig, ObjectMetrics};
use crate::viewspace::GeodesicSphere;

/// Settings of the 3-DOF experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereExperiment {
    /// Noise levels k (%).
    pub noise: Vec<f64>,
    /// Seed of the first level; level i uses seed + i.
    pub seed: u64,
    /// The 3-DOF builder's parameters (Ω_min, Ω_p, N_min as Θ's).
    pub builder: BuilderConfig,
    /// η constants.
    pub demerit: DemeritConfig,
    /// λ of the sphere Potts baseline.
    pub potts_lambda: f64,
    /// λ of the same Potts energy minimised by alpha-expansion
    /// ([`crate::baseline::sphere::potts_graph_expansion`]).
    #[serde(default = "default_expansion_lambda")]
    pub expansion_lambda: f64,
}

fn default_expansion_lambda() -> f64 {
    crate::baseline::sphere::DEFAULT_SPHERE_POTTS_LAMBDA
}

/// One column of Table III with the truth rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereColumn {
    /// Noise level (%).
    pub noise: f64,
    /// Seed of its injection.
    pub seed: u64,
    /// Sites redrawn.
    pub chosen: usize,
    /// Table III's measures (with raw and AAG site accuracy).
    pub metrics: ObjectMetrics,
    /// Site accuracy of the sphere Potts baseline against the clean data
    /// (%).
    pub potts_accuracy: f64,
    /// Site accuracy of the alpha-expansion Potts baseline (%).
    pub expansion_accuracy: f64,
    /// |regions(alpha-expansion Potts) − aspects(truth)|.
    pub aspect_error_expansion: usize,
    /// Connected regions of equal label in the clean data (true aspects).
    pub aspects_truth: usize,
    /// |aspect-candidates(raw) − aspects(truth)|.
    pub aspect_error_raw: usize,
    /// |aspects(AAG) − aspects(truth)|.
    pub aspect_error_aag: usize,
    /// |regions(Potts) − aspects(truth)|.
    pub aspect_error_potts: usize,
    /// The AAG with the untuned defaults beside the tuned one (`aag
    /// tables`, issue #15); absent where the run has one builder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub untuned: Option<UntunedAag>,
}

/// The AAG of a Table III column built with the untuned defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UntunedAag {
    /// Site accuracy against the clean data (%).
    pub accuracy: f64,
    /// |aspects(AAG) − aspects(truth)|.
    pub aspect_error: usize,
}

/// Indices of feature vectors (first seen first).
fn index_labels(
    sites: &[Option<FeatureVector>],
    classes: &mut BTreeMap<FeatureVector, ClassId>,
) -> Vec<Option<ClassId>> {
    sites
        .iter()
        .map(|s| {
            let v = s.as_ref()?;
            let n = ClassId::new(classes.len() as u32);
            Some(*classes.entry(v.clone()).or_insert(n))
        })
        .collect()
}

/// Site accuracy (%) of class indices `labels` (into `classes`) against
/// `truth` vectors.
fn accuracy(labels: &[Option<ClassId>], classes: &[FeatureVector], truth: &[FeatureVector]) -> f64 {
    let vectors: Vec<Option<&FeatureVector>> = labels
        .iter()
        .map(|&c| c.and_then(|c| classes.get(c.index())))
        .collect();
    let truth: Vec<Option<&FeatureVector>> = truth.iter().map(Some).collect();
    site_accuracy(&vectors, &truth)
}

/// Connected regions of equal label (missing views one label of their
/// own, as in Phase I).
fn regions(labels: &[Option<ClassId>], sphere: &GeodesicSphere) -> usize {
    let dense: Vec<ClassId> = labels.iter().map(|&c| ClassId::or_missing(c)).collect();
    components(&dense, sphere).1.len()
}

/// The sphere Potts baseline on an AAG's raw labels (its class indices).
pub fn sphere_potts(
    raw: &[Option<ClassId>],
    sphere: &GeodesicSphere,
    lambda: f64,
) -> Vec<Option<ClassId>> {
    let nb: Vec<&[u32]> = (0..sphere.len()).map(|s| sphere.neighbours(s)).collect();
    potts_graph_icm(raw, &nb, lambda)
}

/// The sphere Potts baseline minimised by alpha-expansion with graph cuts.
pub fn sphere_potts_expansion(
    raw: &[Option<ClassId>],
    sphere: &GeodesicSphere,
    lambda: f64,
) -> Vec<Option<ClassId>> {
    let nb: Vec<&[u32]> = (0..sphere.len()).map(|s| sphere.neighbours(s)).collect();
    potts_graph_expansion(raw, &nb, lambda)
}

/// One noise level of Table III: its column, the noisy data it was built
/// from and its AAG (a model base of that one object).
#[derive(Debug, Clone)]
pub struct SphereRun {
    /// The column of Table III.
    pub column: SphereColumn,
    /// The noisy raw aspect data (truth = the clean data).
    pub data: RawAspectData,
    /// The 3-DOF AAG of `data`.
    pub aag: BuildOutput,
}

/// Runs every noise level of `exp` on `clean` (whose sites are the truth),
/// in parallel; runs in the order of `exp.noise`. `progress` is called once
/// per finished level (from any thread).
pub fn run_sphere(
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    exp: &SphereExperiment,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<SphereRun>> {
    exp.builder.validate()?;
    let (truth, aspects_truth) = sphere_truth(clean, sphere);
    exp.noise
        .par_iter()
        .enumerate()
        .map(|(i, &k)| {
            let seed = exp.seed.wrapping_add(i as u64);
            let noisy = inject_noise(clean, k, seed)?;
            let aag = build_sphere(&noisy.data, sphere, &exp.builder)?;
            let metrics = sphere_metrics(&aag, sphere, &exp.demerit, Some(&truth));
            let o = &aag.objects[0];
            let potts = sphere_potts(&o.raw, sphere, exp.potts_lambda);
            let expansion = sphere_potts_expansion(&o.raw, sphere, exp.expansion_lambda);
            let col = SphereColumn {
                expansion_accuracy: accuracy(&expansion, &aag.classes, &truth),
                aspect_error_expansion: regions(&expansion, sphere).abs_diff(aspects_truth),
                noise: k,
                seed,
                chosen: noisy.chosen.len(),
                potts_accuracy: accuracy(&potts, &aag.classes, &truth),
                aspects_truth,
                aspect_error_raw: metrics.aspects_in.abs_diff(aspects_truth),
                aspect_error_aag: o.aspects.len().abs_diff(aspects_truth),
                aspect_error_potts: regions(&potts, sphere).abs_diff(aspects_truth),
                untuned: None,
                metrics,
            };
            progress.tick();
            Ok(SphereRun {
                column: col,
                data: noisy.data,
                aag,
            })
        })
        .collect()
}

/// λ of the sphere Potts baseline chosen on the tuning seeds: the value in
/// `lambdas` (ascending) with the highest site accuracy averaged over the
/// noise levels of `exp` injected with `tuning_seed` (ties: the smaller).
/// Returns the choice and (λ, mean accuracy) for each.
pub fn tune_sphere_lambda(
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    exp: &SphereExperiment,
    tuning_seed: u64,
    lambdas: &[f64],
) -> Result<(f64, Vec<(f64, f64)>)> {
    tune_sphere_lambda_with(clean, sphere, exp, tuning_seed, lambdas, sphere_potts)
}

/// A sphere Potts solver ([`sphere_potts`], [`sphere_potts_expansion`]):
/// raw labels, the sphere and λ to a labelling.
pub type PottsSolver = fn(&[Option<ClassId>], &GeodesicSphere, f64) -> Vec<Option<ClassId>>;

/// The tuning data of a sphere experiment: `clean` with each noise level
/// of `exp` injected, level i with seed `tuning_seed + i` (the same sets
/// for the Potts λ and the builder grid).
fn tuning_sets(
    clean: &RawAspectData,
    exp: &SphereExperiment,
    tuning_seed: u64,
) -> Result<Vec<RawAspectData>> {
    exp.noise
        .iter()
        .enumerate()
        .map(|(i, &k)| Ok(inject_noise(clean, k, tuning_seed.wrapping_add(i as u64))?.data))
        .collect()
}

/// [`tune_sphere_lambda`] for any Potts solver (ICM or alpha-expansion).
pub fn tune_sphere_lambda_with(
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    exp: &SphereExperiment,
    tuning_seed: u64,
    lambdas: &[f64],
    solver: PottsSolver,
) -> Result<(f64, Vec<(f64, f64)>)> {
    let truth: Vec<FeatureVector> = clean.sites.iter().flatten().cloned().collect();
    let noisy = tuning_sets(clean, exp, tuning_seed)?;
    let n = noisy.len().max(1) as f64;
    let pts: Vec<(f64, f64)> = lambdas
        .par_iter()
        .map(|&l| {
            let acc: f64 = noisy
                .iter()
                .map(|d| {
                    let mut classes = BTreeMap::new();
                    let raw = index_labels(&d.sites, &mut classes);
                    let mut by_index = vec![FeatureVector(Vec::new()); classes.len()];
                    for (v, i) in classes {
                        by_index[i.index()] = v;
                    }
                    accuracy(&solver(&raw, sphere, l), &by_index, &truth)
                })
                .sum::<f64>()
                / n;
            (l, acc)
        })
        .collect();
    let best = pts
        .iter()
        .fold(None::<(f64, f64)>, |b, &p| match b {
            Some(q) if q.1 >= p.1 => Some(q),
            _ => Some(p),
        })
        .map_or(exp.potts_lambda, |p| p.0);
    Ok((best, pts))
}

/// The truth of a sphere experiment: `clean`'s feature vectors site by
/// site and its number of aspects (connected regions of one class).
fn sphere_truth(clean: &RawAspectData, sphere: &GeodesicSphere) -> (Vec<FeatureVector>, usize) {
    let truth: Vec<FeatureVector> = clean.sites.iter().flatten().cloned().collect();
    let mut tclasses = BTreeMap::new();
    let aspects_truth = regions(&index_labels(&clean.sites, &mut tclasses), sphere);
    (truth, aspects_truth)
}

/// Site accuracy of a one-object 3-DOF AAG's labels against `truth` (%).
fn aag_accuracy(aag: &BuildOutput, truth: &[FeatureVector]) -> f64 {
    let out: Vec<Option<ClassId>> = aag.objects[0].labels.iter().map(|&c| Some(c)).collect();
    accuracy(&out, &aag.classes, truth)
}

/// The AAG alone built with `cfg` on the noisy data of each run of
/// [`run_sphere`] (the same data the runs' AAGs were built from): site
/// accuracy against `clean` and aspect-count error, in the runs' order
/// (the untuned defaults beside a tuned builder).
pub fn run_sphere_aag(
    runs: &[SphereRun],
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    cfg: &BuilderConfig,
) -> Result<Vec<UntunedAag>> {
    let (truth, aspects_truth) = sphere_truth(clean, sphere);
    runs.par_iter()
        .map(|run| {
            let aag = build_sphere(&run.data, sphere, cfg)?;
            Ok(UntunedAag {
                accuracy: aag_accuracy(&aag, &truth),
                aspect_error: aag.objects[0].aspects.len().abs_diff(aspects_truth),
            })
        })
        .collect()
}

/// The 3-DOF builder's tuning grid (issue #15 item 3): `base` (the
/// paper's Fig. 7 rules) first, then the decoders on the site graph
/// ([`crate::aag::DecisionRule::Decode`] and
/// [`crate::aag::DecisionRule::AssocDecode`]) at each λ_d of `penalties`.
pub fn sphere_builder_grid(base: &BuilderConfig, penalties: &[f64]) -> Vec<BuilderConfig> {
    let mut grid = vec![base.clone()];
    for rule in [
        crate::aag::DecisionRule::Decode,
        crate::aag::DecisionRule::AssocDecode,
    ] {
        for &p in penalties {
            grid.push(BuilderConfig {
                decision_rule: rule,
                decode_penalty: p,
                ..base.clone()
            });
        }
    }
    grid
}

/// The 3-DOF builder chosen on the tuning seeds: the point of `grid` with
/// the highest AAG site accuracy against the clean data averaged over the
/// noise levels of `exp` injected with `tuning_seed` (ties: the earlier
/// point, so the defaults win a tie). Returns its index and each point's
/// mean accuracy, in `grid`'s order.
pub fn tune_sphere_builder(
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    exp: &SphereExperiment,
    tuning_seed: u64,
    grid: &[BuilderConfig],
) -> Result<(usize, Vec<f64>)> {
    let truth: Vec<FeatureVector> = clean.sites.iter().flatten().cloned().collect();
    let noisy = tuning_sets(clean, exp, tuning_seed)?;
    let n = noisy.len().max(1) as f64;
    let accs: Vec<f64> = grid
        .par_iter()
        .map(|cfg| {
            let mut sum = 0.0;
            for d in &noisy {
                sum += aag_accuracy(&build_sphere(d, sphere, cfg)?, &truth);
            }
            Ok(sum / n)
        })
        .collect::<Result<_>>()?;
    let best = accs
        .iter()
        .enumerate()
        .fold(0, |b, (i, &a)| if a > accs[b] { i } else { b });
    Ok((best, accs))
}

/// How the object is turned before its features are computed (`aag
/// sphere --pose`, the Python `pose`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Pose {
    /// Turned by [`crate::cad::polyhedron::GENERIC_POSE`] (roll 17°,
    /// pitch 23°, yaw 31°), so that no site sees a face exactly edge-on.
    #[default]
    Generic,
    /// The mesh's own coordinates.
    AsIs,
}

impl Pose {
    /// The roll, pitch and yaw (degrees) of the pose.
    pub fn angles(self) -> [f64; 3] {
        match self {
            Pose::Generic => crate::cad::polyhedron::GENERIC_POSE,
            Pose::AsIs => [0.0; 3],
        }
    }

    /// `poly` in this pose.
    pub fn apply(self, poly: Polyhedron) -> Polyhedron {
        match self {
            Pose::Generic => poly.rotated(crate::cad::polyhedron::GENERIC_POSE),
            Pose::AsIs => poly,
        }
    }
}

/// The clean CAD features of `poly` (already in `pose`) on `sphere`: the
/// truth of Table III, with the pose's angles recorded in `source`.
pub fn clean_sphere_labels(
    name: &str,
    pose: Pose,
    poly: &Polyhedron,
    sphere: &GeodesicSphere,
) -> RawAspectData {
    let mut clean = sphere_labels(name, poly, sphere, &FeatureConfig::default());
    if let Some(serde_json::Value::Object(m)) = clean.source.as_mut() {
        m.insert(
            "pose_roll_pitch_yaw_deg".into(),
            serde_json::json!(pose.angles()),
        );
    }
    clean
}

/// The tag of noise level `k` in file names: `noise_5.json`,
/// `noise_0p5.json`.
pub fn level_tag(k: f64) -> String {
    if k.fract() == 0.0 {
        format!("{}", k as u64)
    } else {
        format!("{k}").replace('.', "p")
    }
}

/// Format tag of `table3.json`. Version 2 (issue #13): the columns'
/// `metrics` are [`ObjectMetrics`], the one metrics type (Table III's
/// Correctness, Err. redn. and site accuracies are its optional fields,
/// after the census and `truth`), and the document names its format.
pub const TABLE3_FORMAT: &str = "aag-table3/2";

/// The `table3.json` formats this version reads: version 1 (no `format`
/// field; the metrics in the order of the former `SphereMetrics`) and
/// [`TABLE3_FORMAT`].
pub const TABLE3_FORMATS_READ: [&str; 2] = ["aag-table3/1", TABLE3_FORMAT];

fn table3_v1() -> String {
    TABLE3_FORMATS_READ[0].to_string()
}

/// Table III of one object as `aag sphere` writes it (`table3.json`, also
/// the Python `sphere(...).to_json()`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table3Document {
    /// [`TABLE3_FORMAT`] when written; a version-1 document has none.
    #[serde(default = "table3_v1")]
    pub format: String,
    /// Object name.
    pub object: String,
    /// The frequency Q of the sphere.
    pub frequency: usize,
    /// Its sites, 10·Q²+2.
    pub sites: usize,
    /// Faces of the polyhedron.
    pub faces: usize,
    /// Corners of the polyhedron.
    pub corners: usize,
    /// Distinct class-candidates of the clean data.
    pub classes_clean: usize,
    /// The builder's parameters.
    pub parameters: BuilderConfig,
    /// η constants.
    pub demerit: DemeritConfig,
    /// One column per noise level, in the order run.
    pub columns: Vec<SphereColumn>,
}

impl Table3Document {
    /// The document of the runs of `exp` on `clean` (the features of
    /// `poly` on `sphere`).
    pub fn new(
        name: &str,
        poly: &Polyhedron,
        sphere: &GeodesicSphere,
        clean: &RawAspectData,
        exp: &SphereExperiment,
        columns: Vec<SphereColumn>,
    ) -> Self {
        let mut classes: Vec<&FeatureVector> = clean.sites.iter().flatten().collect();
        classes.sort();
        classes.dedup();
        Table3Document {
            format: TABLE3_FORMAT.to_string(),
            object: name.to_string(),
            frequency: sphere.frequency(),
            sites: sphere.len(),
            faces: poly.faces.len(),
            corners: poly.corners.len(),
            classes_clean: classes.len(),
            parameters: exp.builder.clone(),
            demerit: exp.demerit.clone(),
            columns,
        }
    }

    /// Reads a `table3.json` of any format in [`TABLE3_FORMATS_READ`];
    /// errors name the field.
    pub fn from_json(text: &str) -> Result<Self> {
        let doc: Table3Document = serde_json::from_str(text).map_err(|e| {
            Error::InvalidData(LabelsError::new(
                "table3.json",
                format!("not a Table III document: {e}"),
            ))
        })?;
        if !TABLE3_FORMATS_READ.contains(&doc.format.as_str()) {
            return Err(Error::InvalidData(LabelsError::new(
                "format",
                format!(
                    "`{}` is not one of {}",
                    doc.format,
                    TABLE3_FORMATS_READ.join(", ")
                ),
            )));
        }
        Ok(doc)
    }
}
