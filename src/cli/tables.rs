//! `aag tables`: the paper's experiments end to end — Model Bases I and II
//! through render → extract → build for many data sets, the 3-DOF object at
//! the eight noise levels, Tables I–III and Figs. 12–14 beside the paper's
//! numbers, with ground-truth rows and the baselines.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::progress::Bar;
use aag::aag::build_model_base;
use aag::aag::document::documents;
use aag::aag::sphere::sphere_defaults;
use aag::aag::{AssocPrior, BuilderConfig};
use aag::baseline::sphere::DEFAULT_SPHERE_POTTS_LAMBDA;
use aag::baseline::BaselineConfig;
use aag::cad::builtin::builtin;
use aag::cad::polyhedron::GENERIC_POSE;
use aag::cad::{sphere_labels, FeatureConfig};
use aag::experiment::images::{
    calibrate, calibrate_census, raw_model_bases, raw_model_bases_range, scaled_detector,
    scaled_noise, CalibrationPoint, CensusPoint, ImageExperiment, DEFAULT_SHADING_VARIANTS,
    DEFAULT_TABLE_HEIGHT, DEFAULT_TABLE_WIDTH, DETECTOR_REFERENCE_WIDTH, NOISE_SCALE_I,
    NOISE_SCALE_II,
};
use aag::experiment::shard::Shard;
use aag::experiment::sphere::{
    run_sphere, run_sphere_aag, sphere_builder_grid, sphere_potts_expansion, tune_sphere_builder,
    tune_sphere_lambda, tune_sphere_lambda_with, SphereColumn, SphereExperiment, SphereRun,
};
use aag::experiment::{
    baseline_rows, builder_grid, census_rows, describe_builder, left_out_prior_scores,
    run_model_bases, table_rows, tune_builder_with_frontier, tune_circle_baselines,
    BuilderCriterion, BuilderPoint, BuilderTuning, DataSetResult, TableRow, Targets, TuningPoint,
};
use aag::features::config::DetectorConfig;
use aag::labels::{ModelBase, RawAspectData};
use aag::metrics::{DemeritConfig, ModelBaseMetrics};
use aag::paper;
use aag::report::adapter::{model_base_view, sphere_object_view};
use aag::report::{ModelBaseView, ReportConfig};
use aag::synth::{ModelBaseKind, TurntableCamera};
use aag::viewspace::GeodesicSphere;
use aag::{io, Error};
use anyhow::Context;
use serde_json::json;

use super::args::{parse_size, BackendArg};
use super::merge::{shard_files, LoadedShard, PartRecord};
use super::table::{csv, markdown, num};
use super::GlobalArgs;

/// A part of `aag tables` (`--skip`): Model Base I, Model Base II, the
/// 3-DOF run.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
pub enum Part {
    // Model Base I (aircraft), Tables I and II.
    I,
    // Model Base II (polyhedra), Tables I and II.
    Ii,
    // The 3-DOF run, Table III.
    Iii,
}

/// Seed of the first baseline-tuning data set (distinct from the reported
/// seeds 1.., so parameters are chosen on one set and reported on another).
pub const DEFAULT_TUNING_SEED: u64 = 1_000_001;
/// Seed of the first calibration data set.
pub const DEFAULT_CALIBRATION_SEED: u64 = 2_000_001;
pub use aag::experiment::{TUNING_LAMBDAS, TUNING_WINDOWS};
/// Builder tuning points printed (best first); `tuning.json` has all.
pub const BUILDER_TUNING_SHOWN: usize = 12;
/// Sphere Potts λ values tried on the tuning seeds.
pub const TUNING_SPHERE_LAMBDAS: [f64; 9] = [0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0];
/// The sphere decoders' λ_d values tried on the tuning seeds (issue #15
/// item 3; −ln units per cut edge).
pub const TUNING_SPHERE_PENALTIES: [f64; 8] = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0];
/// Noise scales of the calibration grid (× medium).
pub const CALIBRATION_GRID: [f64; 6] = [0.0, 0.5, 1.0, 2.0, 4.0, 8.0];

/// Regenerate the paper's tables end to end: Model Base I (7 aircraft,
/// ⟨h v c⟩) and Model Base II (8 polyhedra, ⟨h v r⟩) rendered, extracted and
/// built for many data sets, and the 3-DOF L-block at the paper's eight
/// noise levels; Tables I–III and Figs. 12–14 beside the paper's numbers,
/// with site accuracy, aspect-count error and boundary F1 against the exact
/// truth for the raw data, the AAG and the baselines (circle mode filter,
/// circle Potts/Viterbi, sphere Potts/ICM; their parameters chosen on the
/// tuning seeds, reported on the data-set seeds).
///
/// Writes OUT/tables.md (everything printed, without timings), OUT/table1.
/// {csv,json}, OUT/table2.{csv,json}, OUT/table3.{csv,json}, OUT/tuning.json,
/// OUT/mb1/ and OUT/mb2/ (first data set's labels and AAGs, the HTML report
/// with Figs. 12–14 from one point per data set), OUT/sphere/ (report).
/// The same seed gives byte-identical files at any thread count.
///
/// With --calibrate, only measures the raw S(I) of each model base over a
/// grid of noise scales (plus bisection) on the calibration seeds, and
/// prints the scale nearest the paper's S(I).
///
/// With --shard I/N, renders and extracts only shard I's slice of each
/// model base's data sets (data set k is seeded by its global index, so it
/// is the same in any shard) and writes them to OUT as a shard folder
/// (format aag-shard/1, see `aag merge`); `aag merge` of shards 1..N
/// writes what the unsharded run writes, byte for byte (the tuning, the
/// 3-DOF part and the reports are computed once, in the merge).
#[derive(Debug, clap::Args, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[command(
    after_help = "Examples:\n  aag tables --out out/tables                      full run (100 + 4 data sets, ~10 min)\n  aag tables --out out/small --datasets-i 2 --datasets-ii 1 --steps 50\n  aag tables --out out/cal --calibrate              choose the noise scales\n  aag tables --out out/t --noise-i 1.5 --noise-ii 0.5 --seed 7"
)]
pub struct TablesArgs {
    /// Output folder.
    #[arg(long, short, value_name = "DIR")]
    #[serde(skip)]
    pub out: PathBuf,
    /// Run shard I of N only (1 ≤ I ≤ N): its slice of the data sets, to
    /// OUT as a shard folder for `aag merge` (the 3-DOF part and the
    /// tuning are left to the merge).
    #[arg(long, value_name = "I/N", value_parser = super::merge::parse_shard, conflicts_with = "calibrate")]
    #[serde(skip)]
    pub shard: Option<Shard>,
    /// Data sets of Model Base I (seeds SEED, SEED+1, …); 0..=1000.
    #[arg(long, default_value_t = 100, value_parser = super::args::count::<0, 1000>)]
    pub datasets_i: usize,
    /// Data sets of Model Base II; 0..=1000.
    #[arg(long, default_value_t = 4, value_parser = super::args::count::<0, 1000>)]
    pub datasets_ii: usize,
    /// Seed of the first reported data set (and of the 3-DOF noise).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sensor noise of Model Base I, as a scale over the `medium` level
    /// (0 = noise-free, 1 = medium; see --calibrate); 0..=64.
    #[arg(long, default_value_t = NOISE_SCALE_I, value_parser = super::args::scale)]
    pub noise_i: f64,
    /// Sensor noise of Model Base II (scale over `medium`); 0..=64.
    #[arg(long, default_value_t = NOISE_SCALE_II, value_parser = super::args::scale)]
    pub noise_ii: f64,
    /// Turntable steps (sites per object); 1..=100000.
    #[arg(long, default_value_t = 200, value_parser = super::args::count_u32::<1, 100_000>)]
    pub steps: u32,
    /// Image size WxH; the detectors' pixel lengths scale with the width; each side 16..=8192.
    #[arg(long, default_value_t = format!("{DEFAULT_TABLE_WIDTH}x{DEFAULT_TABLE_HEIGHT}"), value_parser = super::args::size, allow_hyphen_values = true)]
    pub size: String,
    /// Shadings per (object, step) shared by the data sets, each with its
    /// own turntable and lighting jitter; 0 re-shades every view; 0..=64.
    #[arg(long, default_value_t = DEFAULT_SHADING_VARIANTS, value_parser = super::args::count::<0, 64>)]
    pub shading_variants: usize,
    /// Feature-detector backend: rust or opencv.
    #[arg(long, value_enum, default_value_t = BackendArg::Rust)]
    pub backend: BackendArg,
    /// Seed of the first baseline-tuning data set.
    #[arg(long, default_value_t = DEFAULT_TUNING_SEED)]
    pub tuning_seed: u64,
    /// Tuning data sets per model base; 1..=100.
    #[arg(long, default_value_t = 2, value_parser = super::args::count::<1, 100>)]
    pub tuning_datasets: usize,
    /// Geodesic frequency Q of the 3-DOF run (10Q²+2 sites); 1..=200.
    #[arg(long, default_value_t = 14, value_parser = super::args::count::<1, 200>)]
    pub frequency: usize,
    /// Skip parts: any of i, ii, iii (comma-separated).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub skip: Vec<Part>,
    /// Do not draw the HTML reports.
    #[arg(long)]
    pub no_report: bool,
    /// Only calibrate the noise scales (prints S(I) per level).
    #[arg(long)]
    pub calibrate: bool,
    /// Calibration data sets per point; 1..=100.
    #[arg(long, default_value_t = 2, value_parser = super::args::count::<1, 100>)]
    pub calibration_datasets: usize,
    /// Seed of the first calibration data set.
    #[arg(long, default_value_t = DEFAULT_CALIBRATION_SEED)]
    pub calibration_seed: u64,
    /// Calibration grid of noise scales (ascending); each 0..=64.
    #[arg(long, value_delimiter = ',', default_values_t = CALIBRATION_GRID, value_parser = super::args::scale, allow_hyphen_values = true)]
    pub calibration_grid: Vec<f64>,
    /// Bisection steps after the grid; 0..=20.
    #[arg(long, default_value_t = 3, value_parser = super::args::count::<0, 20>)]
    pub calibration_refine: usize,
    /// What --calibrate matches to the paper: the raw data's S(I), or its
    /// total error census (% of sites in Types I–V, Table II: 35.07 for
    /// Model Base I, 7.21 for II).
    #[arg(long, value_enum, default_value_t = CalibrationTarget::SIn)]
    #[serde(skip)]
    pub calibration_target: CalibrationTarget,
    /// Which short aspect-candidates anchor in the 1-DOF builder, its
    /// untuned defaults and every tuning point (as `aag build
    /// --short-anchors`; the sphere keeps `sphere_defaults`) [default: the
    /// library's, `object-valid-class` where Θmin's floor binds].
    #[arg(long, value_enum, value_name = "RULE")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub short_anchors: Option<super::args::ShortAnchorsArg>,
    /// How the 1-DOF builder is chosen on the tuning seeds: the most of
    /// issue #15's three targets met there (site accuracy ≥ the best tuned
    /// baseline + 2, boundary F1 ≥ the tuned baselines', aspect count
    /// within ±25 % of the truth's), then site accuracy; or site accuracy
    /// alone (the baselines' criterion).
    #[arg(long, value_enum, default_value_t = CriterionArg::Targets)]
    #[serde(default)]
    pub builder_criterion: CriterionArg,
}

/// `aag tables --builder-criterion`.
#[derive(
    Debug,
    Clone,
    Copy,
    Default,
    PartialEq,
    Eq,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum CriterionArg {
    /// The most targets met on the tuning seeds, then site accuracy.
    #[default]
    Targets,
    /// Site accuracy alone.
    Accuracy,
}

/// `cfg` with `aag tables --short-anchors` applied (unchanged without it).
fn with_short_anchors(cfg: BuilderConfig, args: &TablesArgs) -> BuilderConfig {
    match args.short_anchors {
        Some(a) => BuilderConfig {
            short_anchors: a.rule(),
            ..cfg
        },
        None => cfg,
    }
}

/// The quantity `aag tables --calibrate` matches to the paper's.
#[derive(
    Debug,
    Clone,
    Copy,
    Default,
    PartialEq,
    Eq,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum CalibrationTarget {
    /// The raw data's S(I) (Table I).
    #[default]
    SIn,
    /// The raw data's total error census (Table II, Types I–V summed).
    Census,
}

/// The image experiment of one model base from the flags.
fn experiment(
    args: &TablesArgs,
    base: ModelBaseKind,
    scale: f64,
    seed: u64,
    datasets: usize,
) -> anyhow::Result<ImageExperiment> {
    let (width, height) = parse_size(&args.size, "160x120")?;
    let backend = args.backend.backend()?;
    let camera = TurntableCamera {
        width,
        height,
        steps: args.steps,
        ..TurntableCamera::default()
    };
    let exp = ImageExperiment {
        base,
        detector: scaled_detector(
            &DetectorConfig::default(),
            width as f64 / DETECTOR_REFERENCE_WIDTH as f64,
        ),
        camera,
        noise_scale: scale,
        backend,
        shading_variants: args.shading_variants,
        seed,
        datasets,
        ..ImageExperiment::new(base, scale, seed, datasets)
    };
    exp.validate()?;
    Ok(exp)
}

/// Results of one model base.
struct BaseRun {
    label: &'static str,
    exp: ImageExperiment,
    results: Vec<DataSetResult>,
    rows: Vec<TableRow>,
    census: Vec<TableRow>,
    baselines: BaselineConfig,
    windows: Vec<TuningPoint>,
    lambdas: Vec<TuningPoint>,
    /// The builder tuned on the tuning seeds (issue #15) and every point.
    builder: BuilderConfig,
    builder_points: Vec<BuilderPoint>,
    /// The criterion it was chosen by.
    criterion: BuilderCriterion,
    /// The frontier of the points (indices into `builder_points`) with
    /// each one's scores on the reported seeds (not used for the choice).
    frontier: Vec<(usize, BuilderPoint)>,
    first: aag::labels::ModelBase,
    seconds_views: f64,
    seconds_build: f64,
}

/// The reported data sets `range` of one model base, rendered and
/// extracted, with the seconds it took.
fn render_sets(
    global: &GlobalArgs,
    label: &str,
    exp: &ImageExperiment,
    range: std::ops::Range<usize>,
) -> anyhow::Result<(Vec<ModelBase>, f64)> {
    let views = range.len() as u64 * exp.base.models().len() as u64 * exp.camera.steps as u64;
    let pb = Bar::new(global.quiet, label, views, "views");
    let t0 = Instant::now();
    let sets = raw_model_bases_range(exp, range, &pb)?;
    pb.finish();
    Ok((sets, t0.elapsed().as_secs_f64()))
}

/// One model base: tuning, then the reported data sets — `given` (a
/// merge's, from the shards) or rendered here — built, scored and
/// summarised.
#[allow(clippy::too_many_arguments)]
fn run_base(
    args: &TablesArgs,
    global: &GlobalArgs,
    label: &'static str,
    base: ModelBaseKind,
    scale: f64,
    datasets: usize,
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
    paper: &[Option<(f64, f64)>],
    paper_census: &[(f64, f64); 5],
    given: Option<Vec<ModelBase>>,
) -> anyhow::Result<BaseRun> {
    // Tuning seeds: the baselines' parameters.
    let tune = experiment(args, base, scale, args.tuning_seed, args.tuning_datasets)?;
    let pb = Bar::new(
        global.quiet,
        &format!("{label} tuning"),
        tune.views(),
        "views",
    );
    let tsets = raw_model_bases(&tune, &pb)?;
    pb.finish();
    let (baselines, windows, lambdas) =
        tune_circle_baselines(&tsets, builder, &TUNING_WINDOWS, &TUNING_LAMBDAS)?;
    // The builder, by the same criterion on the same seeds; the prior
    // ASSOC is learned from the tuning seeds' truth only.
    let prior = AssocPrior::learn(tsets.iter().flat_map(|m| &m.objects));
    let grid: Vec<BuilderConfig> = builder_grid(Some(&prior))
        .into_iter()
        .map(|c| with_short_anchors(c, args))
        .collect();
    let criterion = match (
        args.builder_criterion,
        Targets::of_baselines(&baselines, &windows, &lambdas),
    ) {
        (CriterionArg::Targets, Some(t)) => BuilderCriterion::Targets(t),
        _ => BuilderCriterion::Accuracy,
    };
    // Reported seeds.
    let exp = experiment(args, base, scale, args.seed, datasets)?;
    let (sets, seconds_views) = match given {
        Some(sets) => (sets, 0.0),
        None => render_sets(global, label, &exp, 0..datasets)?,
    };
    let t1 = Instant::now();
    let BuilderTuning {
        chosen: tuned,
        points: builder_points,
        criterion,
        frontier,
    } = tune_builder_with_frontier(&tsets, &sets, &grid, criterion)?;
    let results = run_model_bases(&sets, &tuned, demerit, &baselines)?;
    let untuned = run_model_bases(&sets, builder, demerit, &baselines)?;
    let left_out = left_out_prior_scores(&tsets, &sets, &tuned)?;
    let seconds_build = t1.elapsed().as_secs_f64();
    let metrics: Vec<ModelBaseMetrics> = results.iter().map(|r| r.metrics.clone()).collect();
    let mut rows = table_rows(&metrics, paper);
    if let Some(lo) = left_out {
        for (k, name) in [
            "Site accuracy, AAG, prior without the object (%)",
            "Boundary F1 ±2, AAG, prior without the object",
        ]
        .into_iter()
        .enumerate()
        {
            let xs: Vec<f64> = lo.iter().map(|s| s[k]).collect();
            let (mean, var) = aag::metrics::mean_var(&xs);
            rows.push(TableRow {
                name: name.to_string(),
                mean,
                var,
                paper: None,
            });
        }
    }
    rows.extend(untuned_rows(&untuned));
    rows.extend(baseline_rows(&results));
    let census = census_rows(&metrics, Some(paper_census));
    let first = sets.into_iter().next().context("no data set")?;
    Ok(BaseRun {
        label,
        exp,
        results,
        rows,
        census,
        baselines,
        windows,
        lambdas,
        builder: tuned,
        builder_points,
        criterion,
        frontier,
        first,
        seconds_views,
        seconds_build,
    })
}

/// Table I or II of both model bases side by side with the paper.
fn side_by_side(a: Option<&[TableRow]>, b: Option<&[TableRow]>, names: (&str, &str)) -> String {
    let rows_of = |x: Option<&[TableRow]>| x.map(|r| r.to_vec()).unwrap_or_default();
    let (ra, rb) = (rows_of(a), rows_of(b));
    let mut names_all: Vec<String> = ra.iter().map(|r| r.name.clone()).collect();
    for r in &rb {
        if !names_all.contains(&r.name) {
            names_all.push(r.name.clone());
        }
    }
    let cell = |rows: &[TableRow], n: &str| -> [String; 4] {
        match rows.iter().find(|r| r.name == n) {
            Some(r) => {
                let (pm, pv) = r
                    .paper
                    .map_or(("–".into(), "–".into()), |(m, v)| (num(m), num(v)));
                [num(r.mean), num(r.var), pm, pv]
            }
            None => ["–".into(), "–".into(), "–".into(), "–".into()],
        }
    };
    let body: Vec<Vec<String>> = names_all
        .iter()
        .map(|n| {
            let mut v = vec![n.clone()];
            v.extend(cell(&ra, n));
            v.extend(cell(&rb, n));
            v
        })
        .collect();
    let h = [
        "Parameter".to_string(),
        format!("{} mean", names.0),
        format!("{} var.", names.0),
        "paper mean".into(),
        "paper var.".into(),
        format!("{} mean", names.1),
        format!("{} var.", names.1),
        "paper mean".into(),
        "paper var.".into(),
    ];
    let h: Vec<&str> = h.iter().map(|s| s.as_str()).collect();
    markdown(&h, &body)
}

fn table_csv(runs: &[&BaseRun], pick: fn(&BaseRun) -> &Vec<TableRow>) -> String {
    let mut rows = Vec::new();
    for r in runs {
        for t in pick(r) {
            rows.push(vec![
                r.label.to_string(),
                t.name.clone(),
                format!("{}", t.mean),
                format!("{}", t.var),
                t.paper.map_or(String::new(), |p| format!("{}", p.0)),
                t.paper.map_or(String::new(), |p| format!("{}", p.1)),
            ]);
        }
    }
    csv(
        &[
            "model_base",
            "parameter",
            "mean",
            "var",
            "paper_mean",
            "paper_var",
        ],
        &rows,
    )
}

/// Format tag of `aag tables`' `table3.json` (its run, tuning and
/// columns). Version 2 (issue #13): the columns' metrics are
/// `ObjectMetrics` (version 1 had no tag and `SphereMetrics`' order).
const TABLES_TABLE3_FORMAT: &str = "aag-tables-table3/2";

type SphereMeasure = fn(&SphereColumn) -> f64;

fn table3_rows() -> Vec<(&'static str, SphereMeasure, Option<usize>)> {
    vec![
        ("S(I)", |c| c.metrics.s_in, Some(0)),
        ("S(O)", |c| c.metrics.s_out, Some(1)),
        ("E(A)", |c| c.metrics.e, Some(2)),
        ("# aspects", |c| c.metrics.aspects as f64, Some(3)),
        ("η(I)", |c| c.metrics.eta_in.eta, Some(4)),
        ("η(O)", |c| c.metrics.eta_out.eta, Some(5)),
        ("O.D.B. %", |c| c.metrics.odb, Some(6)),
        (
            "Correctness %",
            |c| c.metrics.correctness.unwrap_or(f64::NAN),
            Some(7),
        ),
        (
            "Err. redn. %",
            |c| c.metrics.err_redn.unwrap_or(f64::NAN),
            Some(8),
        ),
        (
            "Err. redn., E counted with ASSOC %",
            |c| c.metrics.err_redn_assoc.unwrap_or(f64::NAN),
            None,
        ),
        (
            "Err. redn. against the truth %",
            |c| c.metrics.err_redn_truth.unwrap_or(f64::NAN),
            None,
        ),
        (
            "Site accuracy, raw %",
            |c| c.metrics.accuracy_raw.unwrap_or(f64::NAN),
            None,
        ),
        (
            "Site accuracy, AAG %",
            |c| c.metrics.accuracy_out.unwrap_or(f64::NAN),
            None,
        ),
        (
            "Site accuracy, AAG untuned defaults %",
            |c| c.untuned.map_or(f64::NAN, |u| u.accuracy),
            None,
        ),
        ("Site accuracy, sphere Potts %", |c| c.potts_accuracy, None),
        (
            "Site accuracy, Potts α-expansion %",
            |c| c.expansion_accuracy,
            None,
        ),
        (
            "Aspect-count error, raw",
            |c| c.aspect_error_raw as f64,
            None,
        ),
        (
            "Aspect-count error, AAG",
            |c| c.aspect_error_aag as f64,
            None,
        ),
        (
            "Aspect-count error, AAG untuned defaults",
            |c| c.untuned.map_or(f64::NAN, |u| u.aspect_error as f64),
            None,
        ),
        (
            "Aspect-count error, sphere Potts",
            |c| c.aspect_error_potts as f64,
            None,
        ),
        (
            "Aspect-count error, Potts α-expansion",
            |c| c.aspect_error_expansion as f64,
            None,
        ),
        ("Type I %", |c| c.metrics.census[0], None),
        ("Type II %", |c| c.metrics.census[1], None),
        ("Type III %", |c| c.metrics.census[2], None),
        ("Type IV %", |c| c.metrics.census[3], None),
        ("Type V %", |c| c.metrics.census[4], None),
    ]
}

/// Table III's rows for `cols`: the untuned-defaults rows only where a
/// column has them (`aag tables`; `aag sphere` builds one AAG).
fn table3_rows_for(cols: &[SphereColumn]) -> Vec<(&'static str, SphereMeasure, Option<usize>)> {
    let untuned = cols.iter().any(|c| c.untuned.is_some());
    table3_rows()
        .into_iter()
        .filter(|(name, _, _)| untuned || !name.contains("untuned"))
        .collect()
}

fn paper_col(k: f64) -> Option<usize> {
    paper::table_iii_column(k)
}

/// Table III (Markdown) beside the paper's columns: the one set of rows
/// that `aag tables` and `aag sphere` print.
pub(super) fn table3_markdown(cols: &[SphereColumn]) -> String {
    let mut header = vec![String::new()];
    for c in cols {
        header.push(format!("{}%", c.noise));
        if paper_col(c.noise).is_some() {
            header.push("paper".into());
        }
    }
    let body: Vec<Vec<String>> = table3_rows_for(cols)
        .into_iter()
        .map(|(name, f, pi)| {
            let mut r = vec![name.to_string()];
            for c in cols {
                r.push(num(f(c)));
                if let Some(p) = paper_col(c.noise) {
                    r.push(pi.map_or("–".into(), |i| num(paper::TABLE_III[i][p])));
                }
            }
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    markdown(&h, &body)
}

fn table3_csv(cols: &[SphereColumn]) -> String {
    let mut rows = Vec::new();
    for (name, f, pi) in table3_rows_for(cols) {
        for c in cols {
            let paper = match (pi, paper_col(c.noise)) {
                (Some(i), Some(p)) => format!("{}", paper::TABLE_III[i][p]),
                _ => String::new(),
            };
            rows.push(vec![
                name.to_string(),
                format!("{}", c.noise),
                format!("{}", f(c)),
                paper,
            ]);
        }
    }
    csv(&["parameter", "noise_percent", "value", "paper"], &rows)
}

fn tuning_md(run: &BaseRun, seeds: (u64, u64)) -> String {
    let w: Vec<Vec<String>> = run
        .windows
        .iter()
        .map(|p| vec![format!("{}", p.value), num(p.accuracy), num(p.f1)])
        .collect();
    let l: Vec<Vec<String>> = run
        .lambdas
        .iter()
        .map(|p| vec![format!("{}", p.value), num(p.accuracy), num(p.f1)])
        .collect();
    format!(
        "{} baselines, tuning seeds {}..{} (chosen: w = {}, λ = {}):\n\n{}\n{}",
        run.label,
        seeds.0,
        seeds.1,
        run.baselines.mode_window,
        run.baselines.potts_lambda,
        markdown(&["w", "site acc. mode filter %", "boundary F1"], &w),
        markdown(&["λ", "site acc. Potts %", "boundary F1"], &l),
    )
}

/// The truth rows of the AAG built with the untuned defaults.
fn untuned_rows(sets: &[DataSetResult]) -> Vec<TableRow> {
    let metrics: Vec<ModelBaseMetrics> = sets.iter().map(|r| r.metrics.clone()).collect();
    table_rows(&metrics, &[])
        .into_iter()
        .filter(|r| r.name.contains("AAG") || r.name.starts_with("Err. redn."))
        .map(|r| TableRow {
            name: format!("{} [untuned defaults]", r.name),
            ..r
        })
        .collect()
}

/// The builder's tuning: the criterion, the best `BUILDER_TUNING_SHOWN`
/// points by site accuracy, and the frontier of site accuracy, boundary F1
/// and aspect count with each frontier point's report-seed scores.
fn builder_tuning_md(run: &BaseRun, seeds: (u64, u64)) -> String {
    let mut pts = run.builder_points.clone();
    pts.sort_by(|a, b| b.accuracy.total_cmp(&a.accuracy));
    let targets = match run.criterion {
        BuilderCriterion::Targets(t) => Some(t),
        BuilderCriterion::Accuracy => None,
    };
    let met = |p: &BuilderPoint| targets.map_or("–".to_string(), |t| t.count(p).to_string());
    let rows: Vec<Vec<String>> = pts
        .iter()
        .take(BUILDER_TUNING_SHOWN)
        .map(|p| {
            vec![
                p.label.clone(),
                num(p.accuracy),
                num(p.f1),
                num(p.aspects),
                met(p),
            ]
        })
        .collect();
    let criterion = match targets {
        Some(t) => format!(
            "the most of issue #15's three targets met on the tuning seeds (site accuracy ≥ {} = best tuned baseline + 2, boundary F1 ≥ {}, aspects within ±25 % of the truth's {}), then site accuracy",
            num(t.baseline_accuracy + aag::experiment::TARGET_ACCURACY_MARGIN),
            num(t.baseline_f1),
            num(pts.first().map_or(0.0, |p| p.truth_aspects)),
        ),
        None => "site accuracy".to_string(),
    };
    let front: Vec<Vec<String>> = run
        .frontier
        .iter()
        .map(|(i, r)| {
            let p = &run.builder_points[*i];
            vec![
                p.label.clone(),
                num(p.accuracy),
                num(p.f1),
                num(p.aspects),
                met(p),
                num(r.accuracy),
                num(r.f1),
                num(r.aspects),
                num(r.truth_aspects),
            ]
        })
        .collect();
    format!(
        "{} builder, tuning seeds {}..{} ({} points; best {} by site accuracy shown; criterion: {}; chosen: {}):\n\n{}\n{} builder frontier on the tuning seeds (no point has higher site accuracy, higher F1 and a smaller aspect-count error at once; {} points), with the report seeds' scores (not used for the choice):\n\n{}",
        run.label,
        seeds.0,
        seeds.1,
        pts.len(),
        BUILDER_TUNING_SHOWN,
        criterion,
        describe_builder(&run.builder),
        markdown(
            &["builder", "site acc. AAG %", "boundary F1", "aspects", "targets met"],
            &rows
        ),
        run.label,
        front.len(),
        markdown(
            &[
                "builder",
                "tuning site acc. %",
                "tuning F1",
                "tuning aspects",
                "targets met",
                "report site acc. %",
                "report F1",
                "report aspects",
                "report truth aspects",
            ],
            &front
        ),
    )
}

fn run_seed_range(seed: u64, n: usize) -> (u64, u64) {
    (seed, seed + n.max(1) as u64 - 1)
}

fn describe(run: &BaseRun, tuning_seed: u64, tuning_sets: usize) -> String {
    let e = &run.exp;
    let n = scaled_noise(e.noise_scale);
    let (a, b) = run_seed_range(e.seed, e.datasets);
    let (ta, tb) = run_seed_range(tuning_seed, tuning_sets);
    format!(
        "{}: {} ({} objects), {} data sets (seeds {a}..{b}), {} steps, {}x{} images, noise scale {} × medium (Gaussian σ {:.2}, blur σ {:.2}, light ±{:.3}/{:.2}°, turntable {:.2}°, JPEG {:?}), {} shading variants per view, backend {}; baselines tuned on seeds {ta}..{tb}: w = {}, λ = {}; builder tuned on the same seeds: {}\n",
        run.label,
        e.base.name(),
        e.base.models().len(),
        e.datasets,
        e.camera.steps,
        e.camera.width,
        e.camera.height,
        e.noise_scale,
        n.gaussian_sigma,
        n.blur_sigma,
        n.light_intensity_jitter,
        n.light_direction_jitter_deg,
        n.turntable_jitter_deg,
        n.jpeg_quality,
        e.shading_variants,
        e.backend.name(),
        run.baselines.mode_window,
        run.baselines.potts_lambda,
        describe_builder(&run.builder),
    )
}

/// Files of one model base's first data set and its report.
fn base_files(
    run: &BaseRun,
    dir: &Path,
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
    report: bool,
) -> anyhow::Result<Vec<(PathBuf, Vec<u8>)>> {
    let out = build_model_base(&run.first, builder)?;
    let (docs, summary) = documents(&run.first, &out, demerit);
    let mut files = super::build::run_folder_files(dir, Some(&run.first), &docs, &summary)?;
    if report {
        let metrics: Vec<ModelBaseMetrics> =
            run.results.iter().map(|r| r.metrics.clone()).collect();
        let view = model_base_view(
            &format!(
                "aag tables: {} ({}), {} data sets",
                run.label,
                run.exp.base.name(),
                run.results.len()
            ),
            &summary,
            &docs,
            Some((&metrics, &run.rows, &run.census)),
        );
        files.extend(super::report::run_report_files(
            &view,
            dir,
            &ReportConfig::default(),
        )?);
    }
    Ok(files)
}

fn run_calibration(
    args: &TablesArgs,
    global: &GlobalArgs,
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
) -> anyhow::Result<()> {
    if args.calibration_target == CalibrationTarget::Census {
        return run_census_calibration(args, global, builder, demerit);
    }
    let mut text = String::from("Calibration: raw S(I) per noise scale (× medium)\n");
    let mut record = Vec::new();
    for (part, label, base, target) in [
        (
            Part::I,
            "Model Base I",
            ModelBaseKind::Aircraft,
            paper::S_IN_I,
        ),
        (
            Part::Ii,
            "Model Base II",
            ModelBaseKind::Polyhedra,
            paper::S_IN_II,
        ),
    ] {
        if args.skip.contains(&part) {
            continue;
        }
        let exp = experiment(
            args,
            base,
            0.0,
            args.calibration_seed,
            args.calibration_datasets,
        )?;
        let quiet = global.quiet;
        let (pts, best) = calibrate(
            &exp,
            builder,
            demerit,
            &args.calibration_grid,
            args.calibration_refine,
            target,
            &|p: CalibrationPoint| {
                if !quiet {
                    eprintln!("  {label}: scale {:.4} → S(I) {:.2}", p.scale, p.s_in);
                }
            },
        )?;
        let (a, b) = run_seed_range(args.calibration_seed, args.calibration_datasets);
        text.push_str(&format!(
            "\n{label} ({}; target S(I) = {target}, calibration seeds {a}..{b}, {} steps, {}):\n\n",
            base.name(),
            args.steps,
            args.size
        ));
        let mut sorted = pts.clone();
        sorted.sort_by(|x, y| x.scale.total_cmp(&y.scale));
        let rows: Vec<Vec<String>> = sorted
            .iter()
            .map(|p| vec![format!("{:.4}", p.scale), num(p.s_in)])
            .collect();
        text.push_str(&markdown(&["noise scale", "S(I)"], &rows));
        let reached = pts
            .iter()
            .find(|p| p.scale == best)
            .map_or(f64::NAN, |p| p.s_in);
        text.push_str(&format!(
            "chosen scale {best:.4} (S(I) {reached:.2}){}\n",
            if sorted.first().is_some_and(|p| p.s_in > target) {
                " — even the least noise gives S(I) above the paper's: the detectors alone are rougher"
            } else {
                ""
            }
        ));
        record.push(json!({"model_base": label, "target": target, "points": pts, "chosen": best, "s_in": reached}));
    }
    let files = vec![
        (args.out.join("calibration.md"), text.clone().into_bytes()),
        (
            args.out.join("calibration.json"),
            serde_json::to_vec_pretty(&record).context("serialising the calibration")?,
        ),
    ];
    io::write_folder_atomic(&args.out, &files)?;
    print!("{text}");
    Ok(())
}

/// `--calibrate --calibration-target census`: the noise scale of each model
/// base whose raw data's total error census is nearest the paper's
/// (Table II), with S(I) beside it; writes `calibration.md` and
/// `calibration.json` as the S(I) calibration does.
fn run_census_calibration(
    args: &TablesArgs,
    global: &GlobalArgs,
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
) -> anyhow::Result<()> {
    let mut text = String::from(
        "Calibration: raw error census (% of sites in Types I–V) per noise scale (× medium)\n",
    );
    let mut record = Vec::new();
    for (part, label, base, table, s_paper) in [
        (
            Part::I,
            "Model Base I",
            ModelBaseKind::Aircraft,
            &paper::TABLE_II_MB1,
            paper::S_IN_I,
        ),
        (
            Part::Ii,
            "Model Base II",
            ModelBaseKind::Polyhedra,
            &paper::TABLE_II_MB2,
            paper::S_IN_II,
        ),
    ] {
        if args.skip.contains(&part) {
            continue;
        }
        let target = paper::census_total(table);
        let exp = experiment(
            args,
            base,
            0.0,
            args.calibration_seed,
            args.calibration_datasets,
        )?;
        let quiet = global.quiet;
        let (pts, best) = calibrate_census(
            &exp,
            builder,
            demerit,
            &args.calibration_grid,
            args.calibration_refine,
            target,
            &|p: CensusPoint| {
                if !quiet {
                    eprintln!(
                        "  {label}: scale {:.4} → census {:.2} %, S(I) {:.2}",
                        p.scale, p.census, p.s_in
                    );
                }
            },
        )?;
        let (a, b) = run_seed_range(args.calibration_seed, args.calibration_datasets);
        text.push_str(&format!(
            "\n{label} ({}; target census = {target:.2} % (paper's S(I) {s_paper}), calibration seeds {a}..{b}, {} steps, {}):\n\n",
            base.name(),
            args.steps,
            args.size
        ));
        let mut sorted = pts.clone();
        sorted.sort_by(|x, y| x.scale.total_cmp(&y.scale));
        let rows: Vec<Vec<String>> = sorted
            .iter()
            .map(|p| vec![format!("{:.4}", p.scale), num(p.census), num(p.s_in)])
            .collect();
        text.push_str(&markdown(&["noise scale", "census %", "S(I)"], &rows));
        let reached = pts.iter().find(|p| p.scale == best);
        text.push_str(&format!(
            "chosen scale {best:.4} (census {:.2} %, S(I) {:.2}){}\n",
            reached.map_or(f64::NAN, |p| p.census),
            reached.map_or(f64::NAN, |p| p.s_in),
            if sorted.first().is_some_and(|p| p.census > target) {
                " — even the least noise gives a census above the paper's: the detectors alone err more"
            } else {
                ""
            }
        ));
        record.push(json!({"model_base": label, "target": "census", "census_target": target, "points": pts, "chosen": best}));
    }
    let files = vec![
        (args.out.join("calibration.md"), text.clone().into_bytes()),
        (
            args.out.join("calibration.json"),
            serde_json::to_vec_pretty(&record).context("serialising the calibration")?,
        ),
    ];
    io::write_folder_atomic(&args.out, &files)?;
    print!("{text}");
    Ok(())
}

/// The model bases of `aag tables`: part, label, shard part name, kind,
/// noise scale, data sets, the paper's Table I and II columns.
type BaseSpec = (
    Part,
    &'static str,
    &'static str,
    ModelBaseKind,
    f64,
    usize,
    &'static [Option<(f64, f64)>],
    &'static [(f64, f64); 5],
);

fn base_specs(args: &TablesArgs) -> [BaseSpec; 2] {
    [
        (
            Part::I,
            "Model Base I",
            "mb1",
            ModelBaseKind::Aircraft,
            args.noise_i,
            args.datasets_i,
            &paper::TABLE_I_MB1,
            &paper::TABLE_II_MB1,
        ),
        (
            Part::Ii,
            "Model Base II",
            "mb2",
            ModelBaseKind::Polyhedra,
            args.noise_ii,
            args.datasets_ii,
            &paper::TABLE_I_MB2,
            &paper::TABLE_II_MB2,
        ),
    ]
}

/// Runs `aag tables`.
pub fn run(args: TablesArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    run_with(args, global, None)
}

/// `--shard I/N`: shard I's slice of each model base's data sets, rendered
/// and extracted, written as a shard folder (one data set's objects a
/// line).
fn run_shard(args: &TablesArgs, global: &GlobalArgs, shard: Shard) -> anyhow::Result<()> {
    let start = Instant::now();
    let mut parts = Vec::new();
    for (part, label, name, base, scale, n, _, _) in base_specs(args) {
        let n = if args.skip.contains(&part) { 0 } else { n };
        let rec = PartRecord::new(name, shard, n);
        let mut lines = String::new();
        if rec.start < rec.end {
            let exp = experiment(args, base, scale, args.seed, n)?;
            let (sets, _) = render_sets(
                global,
                &format!("{label} shard {shard}"),
                &exp,
                rec.start..rec.end,
            )?;
            for mb in &sets {
                lines.push_str(&serde_json::to_string(&mb.objects)?);
                lines.push('\n');
            }
        }
        parts.push((rec, lines));
    }
    let settings = serde_json::to_value(args)?;
    let files = shard_files(&args.out, "tables", shard, settings, parts)?;
    io::write_folder_atomic(&args.out, &files)?;
    println!(
        "shard {shard}: wall time {:.1} s",
        start.elapsed().as_secs_f64()
    );
    if !global.quiet {
        eprintln!("Wrote shard {shard} to {}", args.out.display());
    }
    Ok(())
}

/// `aag merge` of `aag tables` shards: the settings recorded in the shards
/// with OUT, the data sets read back in order, then the unsharded run.
pub fn merge(
    settings: &serde_json::Value,
    shards: &[LoadedShard],
    out: &Path,
    global: &GlobalArgs,
) -> anyhow::Result<()> {
    let first = shards.first().context("no shard")?;
    let mut args: TablesArgs = serde_json::from_value(settings.clone()).map_err(|e| {
        Error::bad_file(
            first.dir.join(super::merge::SHARD_RECORD),
            format!("settings are not those of this aag tables: {e}"),
        )
    })?;
    args.out = out.to_path_buf();
    let mut given: [Option<Vec<ModelBase>>; 2] = [None, None];
    for (slot, (part, _, name, _, _, n, _, _)) in given.iter_mut().zip(base_specs(&args)) {
        if args.skip.contains(&part) || n == 0 {
            continue;
        }
        let mut sets = Vec::with_capacity(n);
        for s in shards {
            for (i, line) in s.lines(name)?.iter().enumerate() {
                let bad = |reason: String| {
                    Error::bad_file(
                        s.dir.join(format!("{name}.jsonl")),
                        format!("line {}: {reason}", i + 1),
                    )
                };
                let objects: Vec<RawAspectData> =
                    serde_json::from_str(line).map_err(|e| bad(e.to_string()))?;
                sets.push(ModelBase::new(objects).map_err(|e| bad(e.to_string()))?);
            }
        }
        *slot = Some(sets);
    }
    run_with(args, global, Some(given))
}

/// Refuses settings `aag tables` cannot run with, before any work: no
/// tuning or calibration data set, or either model base's experiment
/// settings.
fn check_args(args: &TablesArgs) -> anyhow::Result<()> {
    if args.tuning_datasets == 0 || args.calibration_datasets == 0 {
        return Err(Error::Config {
            name: "--tuning-datasets/--calibration-datasets",
            reason: "need at least one data set".into(),
        }
        .into());
    }
    // Validate both model bases' settings before any work.
    experiment(
        args,
        ModelBaseKind::Aircraft,
        args.noise_i,
        args.seed,
        args.datasets_i.max(1),
    )?;
    experiment(
        args,
        ModelBaseKind::Polyhedra,
        args.noise_ii,
        args.seed,
        args.datasets_ii.max(1),
    )?;
    Ok(())
}

/// The model-base runs not skipped (Model Base I, then II), on `given`'s
/// data sets where a merge gives them; their timings appended to
/// `timings`.
fn run_bases(
    args: &TablesArgs,
    global: &GlobalArgs,
    mut given: Option<[Option<Vec<ModelBase>>; 2]>,
    builder: &BuilderConfig,
    demerit: &DemeritConfig,
    timings: &mut String,
) -> anyhow::Result<Vec<BaseRun>> {
    let skip = |p: Part| args.skip.contains(&p);
    let mut runs: Vec<BaseRun> = Vec::new();
    for (k, (part, label, _, base, scale, n, paper, pc)) in base_specs(args).into_iter().enumerate()
    {
        if skip(part) || n == 0 {
            continue;
        }
        let t = Instant::now();
        let sets = given.as_mut().and_then(|g| g[k].take());
        let merged = sets.is_some();
        let r = run_base(
            args, global, label, base, scale, n, builder, demerit, paper, pc, sets,
        )?;
        if merged {
            timings.push_str(&format!(
                "{label}: {} views merged from the shards, built and scored in {:.2} s; with tuning {:.1} s\n",
                r.exp.views(),
                r.seconds_build,
                t.elapsed().as_secs_f64()
            ));
        } else {
            timings.push_str(&format!(
            "{label}: {} views rendered and extracted in {:.1} s ({:.2} ms/view wall), built and scored in {:.2} s; with tuning {:.1} s\n",
            r.exp.views(),
            r.seconds_views,
            1000.0 * r.seconds_views / r.exp.views().max(1) as f64,
            r.seconds_build,
            t.elapsed().as_secs_f64()
        ));
        }
        runs.push(r);
    }
    Ok(runs)
}

/// Tables I and II of the model-base runs: the text of `tables.md` so far
/// and the files (CSV, JSON, each model base's folder).
fn tables_1_2(
    args: &TablesArgs,
    runs: &[BaseRun],
    demerit: &DemeritConfig,
) -> anyhow::Result<(String, Files)> {
    let mut text = String::new();
    let mut files: Files = Vec::new();
    for r in runs {
        text.push_str(&describe(r, args.tuning_seed, args.tuning_datasets));
    }
    let mb1 = runs.iter().find(|r| r.exp.base == ModelBaseKind::Aircraft);
    let mb2 = runs.iter().find(|r| r.exp.base == ModelBaseKind::Polyhedra);
    if !runs.is_empty() {
        text.push_str(&format!(
            "\nTable I (1-DOF; mean and variance over data sets, beside the paper's; rows from 'Err. redn. against the truth' on are against the exact truth)\n\n{}",
            side_by_side(mb1.map(|r| r.rows.as_slice()), mb2.map(|r| r.rows.as_slice()), ("MB I", "MB II"))
        ));
        text.push_str(&format!(
            "\nTable II (error census, % of sites)\n\n{}",
            side_by_side(
                mb1.map(|r| r.census.as_slice()),
                mb2.map(|r| r.census.as_slice()),
                ("MB I", "MB II")
            )
        ));
        for r in runs {
            text.push('\n');
            text.push_str(&tuning_md(
                r,
                run_seed_range(args.tuning_seed, args.tuning_datasets),
            ));
            text.push('\n');
            text.push_str(&builder_tuning_md(
                r,
                run_seed_range(args.tuning_seed, args.tuning_datasets),
            ));
        }
        let refs: Vec<&BaseRun> = runs.iter().collect();
        files.push((
            args.out.join("table1.csv"),
            table_csv(&refs, |r| &r.rows).into_bytes(),
        ));
        files.push((
            args.out.join("table2.csv"),
            table_csv(&refs, |r| &r.census).into_bytes(),
        ));
        let j1: Vec<_> = runs
            .iter()
            .map(|r| json!({"model_base": r.label, "experiment": r.exp, "baselines": r.baselines, "rows": r.rows, "datasets": r.results}))
            .collect();
        let j2: Vec<_> = runs
            .iter()
            .map(|r| json!({"model_base": r.label, "rows": r.census}))
            .collect();
        files.push((
            args.out.join("table1.json"),
            serde_json::to_vec_pretty(&j1)?,
        ));
        files.push((
            args.out.join("table2.json"),
            serde_json::to_vec_pretty(&j2)?,
        ));
        let jt: Vec<_> = runs
            .iter()
            .map(|r| json!({"model_base": r.label, "tuning_seed": args.tuning_seed, "tuning_datasets": args.tuning_datasets, "chosen": r.baselines, "windows": r.windows, "lambdas": r.lambdas,
                "builder_chosen": describe_builder(&r.builder),
                "builder_criterion": r.criterion,
                "builder": r.builder_points.iter().map(|p| json!({"builder": p.label, "accuracy": p.accuracy, "f1": p.f1, "aspects": p.aspects, "truth_aspects": p.truth_aspects})).collect::<Vec<_>>(),
                "builder_frontier": r.frontier.iter().map(|(i, rep)| json!({"builder": r.builder_points[*i].label, "report_accuracy": rep.accuracy, "report_f1": rep.f1, "report_aspects": rep.aspects, "report_truth_aspects": rep.truth_aspects})).collect::<Vec<_>>()}))
            .collect();
        files.push((
            args.out.join("tuning.json"),
            serde_json::to_vec_pretty(&jt)?,
        ));
        for r in runs {
            let dir = args.out.join(match r.exp.base {
                ModelBaseKind::Aircraft => "mb1",
                ModelBaseKind::Polyhedra => "mb2",
            });
            files.extend(base_files(r, &dir, &r.builder, demerit, !args.no_report)?);
        }
    }
    Ok((text, files))
}

/// Runs `aag tables`, or with `given` (a merge's data sets per model base)
/// the unsharded run on those.
fn run_with(
    args: TablesArgs,
    global: &GlobalArgs,
    given: Option<[Option<Vec<ModelBase>>; 2]>,
) -> anyhow::Result<()> {
    let start = Instant::now();
    io::check_output_folder(&args.out, &[])?;
    check_args(&args)?;
    let builder = with_short_anchors(BuilderConfig::default(), &args);
    let demerit = DemeritConfig::default();
    if let Some(shard) = args.shard {
        return run_shard(&args, global, shard);
    }
    if args.calibrate {
        run_calibration(&args, global, &builder, &demerit)?;
        println!("wall time {:.1} s", start.elapsed().as_secs_f64());
        return Ok(());
    }
    let skip = |p: Part| args.skip.contains(&p);
    let mut timings = String::new();
    let runs = run_bases(&args, global, given, &builder, &demerit, &mut timings)?;
    let (mut text, mut files) = tables_1_2(&args, &runs, &demerit)?;
    if !skip(Part::Iii) {
        let t = Instant::now();
        let (col_text, col_files) = run_table3(&args)?;
        text.push_str(&col_text);
        files.extend(col_files);
        timings.push_str(&format!("Table III: {:.2} s\n", t.elapsed().as_secs_f64()));
    }
    files.push((args.out.join("tables.md"), text.clone().into_bytes()));
    io::write_folder_atomic(&args.out, &files)?;
    print!("{text}");
    println!(
        "\n{timings}wall time {:.1} s",
        start.elapsed().as_secs_f64()
    );
    if !global.quiet {
        eprintln!("Wrote {} file(s) to {}", files.len(), args.out.display());
    }
    Ok(())
}

/// The 3-DOF part: Table III with the truth rows and the sphere Potts
/// baseline (λ tuned on the tuning seed).
/// Files to write: (path, bytes).
type Files = Vec<(PathBuf, Vec<u8>)>;

fn run_table3(args: &TablesArgs) -> anyhow::Result<(String, Files)> {
    let name = "lblock";
    let poly = builtin(name)
        .context("the built-in L-block")?
        .rotated(GENERIC_POSE);
    let sphere = GeodesicSphere::new(args.frequency)?;
    let clean = sphere_labels(name, &poly, &sphere, &FeatureConfig::default());
    let mut exp = SphereExperiment {
        noise: paper::TABLE_III_NOISE.to_vec(),
        seed: args.seed,
        // Resolved at this Q, so the tables print the counts in force.
        builder: sphere_defaults().at_sites(sphere.len())?,
        demerit: DemeritConfig::default(),
        potts_lambda: DEFAULT_SPHERE_POTTS_LAMBDA,
        expansion_lambda: DEFAULT_SPHERE_POTTS_LAMBDA,
    };
    let (lambda, pts) = tune_sphere_lambda(
        &clean,
        &sphere,
        &exp,
        args.tuning_seed,
        &TUNING_SPHERE_LAMBDAS,
    )?;
    let (exp_lambda, exp_pts) = tune_sphere_lambda_with(
        &clean,
        &sphere,
        &exp,
        args.tuning_seed,
        &TUNING_SPHERE_LAMBDAS,
        sphere_potts_expansion,
    )?;
    exp.potts_lambda = lambda;
    exp.expansion_lambda = exp_lambda;
    // The builder on the same tuning seeds, by the same criterion: Fig. 7
    // (the defaults) or a decoder on the site graph (issue #15 item 3).
    let untuned = exp.builder.clone();
    let grid = sphere_builder_grid(&untuned, &TUNING_SPHERE_PENALTIES);
    let (chosen, builder_accs) =
        tune_sphere_builder(&clean, &sphere, &exp, args.tuning_seed, &grid)?;
    exp.builder = grid[chosen].clone();
    let cols = run_sphere(&clean, &sphere, &exp, &|| {})?;
    let defaults = run_sphere_aag(&cols, &clean, &sphere, &untuned)?;
    let columns: Vec<SphereColumn> = cols
        .iter()
        .zip(&defaults)
        .map(|(r, d)| SphereColumn {
            untuned: Some(*d),
            ..r.column.clone()
        })
        .collect();
    let builder_tuning: Vec<Vec<String>> = grid
        .iter()
        .zip(&builder_accs)
        .enumerate()
        .map(|(i, (c, a))| {
            let rule = if c.decision_rule.decodes() {
                format!("{:?}, λ_d {}", c.decision_rule, c.decode_penalty)
            } else {
                format!("{:?} (untuned defaults)", c.decision_rule)
            };
            let mark = if i == chosen { " ← chosen" } else { "" };
            vec![format!("{rule}{mark}"), num(*a)]
        })
        .collect();
    let tuning: Vec<Vec<String>> = pts
        .iter()
        .zip(&exp_pts)
        .map(|((l, a), (_, e))| vec![format!("{l}"), num(*a), num(*e)])
        .collect();
    let text = format!(
        "\nTable III (3-DOF) — built-in L-block (generic pose), Q = {} ({} sites), noise seeds {}..{}, Ω_min {}, Ω_p {}, N_min {}, builder {}; truth = the 0% (CAD) data; sphere Potts (ICM) λ = {}, Potts by α-expansion λ = {} and the builder chosen on noise seeds {}..{}\n\n{}\nSphere Potts tuning (mean site accuracy over the eight levels, tuning seeds):\n\n{}\nSphere builder tuning (mean AAG site accuracy over the eight levels, tuning seeds):\n\n{}",
        args.frequency,
        sphere.len(),
        args.seed,
        args.seed + paper::TABLE_III_NOISE.len() as u64 - 1,
        exp.builder.theta_min,
        exp.builder.theta_p,
        exp.builder.n_min,
        builder_tuning[chosen][0].trim_end_matches(" ← chosen"),
        lambda,
        exp_lambda,
        args.tuning_seed,
        args.tuning_seed + paper::TABLE_III_NOISE.len() as u64 - 1,
        table3_markdown(&columns),
        markdown(
            &["λ", "site acc. sphere Potts (ICM) %", "site acc. Potts α-expansion %"],
            &tuning
        ),
        markdown(&["builder", "site acc. AAG %"], &builder_tuning),
    );
    let mut files = vec![
        (
            args.out.join("table3.csv"),
            table3_csv(&columns).into_bytes(),
        ),
        (
            args.out.join("table3.json"),
            serde_json::to_vec_pretty(&json!({
                "format": TABLES_TABLE3_FORMAT,
                "object": name,
                "frequency": args.frequency,
                "sites": sphere.len(),
                "experiment": exp,
                "tuning": pts,
                "tuning_expansion": exp_pts,
                "tuning_builder": grid.iter().zip(&builder_accs).collect::<Vec<_>>(),
                "untuned_builder": untuned,
                "columns": columns,
            }))?,
        ),
    ];
    if !args.no_report {
        files.extend(table3_report(
            args, name, &clean, &sphere, &cols, &exp, lambda,
        )?);
    }
    Ok((text, files))
}

/// The HTML report of Table III's run: one object page per noise level.
fn table3_report(
    args: &TablesArgs,
    name: &str,
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    cols: &[SphereRun],
    exp: &SphereExperiment,
    lambda: f64,
) -> anyhow::Result<Files> {
    let views = cols
        .iter()
        .map(|run| {
            let (c, aag) = (&run.column, &run.aag);
            let m = &c.metrics;
            let shown = vec![
                ("noise (%)".to_string(), c.noise),
                ("S(I)".into(), m.s_in),
                ("S(O)".into(), m.s_out),
                ("η(I)".into(), m.eta_in.eta),
                ("η(O)".into(), m.eta_out.eta),
                (
                    "site accuracy raw (%)".into(),
                    m.accuracy_raw.unwrap_or(f64::NAN),
                ),
                (
                    "site accuracy AAG (%)".into(),
                    m.accuracy_out.unwrap_or(f64::NAN),
                ),
                ("site accuracy sphere Potts (%)".into(), c.potts_accuracy),
            ];
            sphere_object_view(
                &format!("{name}_{}", c.noise),
                &clean.features,
                aag,
                sphere,
                shown,
                m.census,
            )
        })
        .collect();
    let view = ModelBaseView {
        title: format!("aag tables: Table III, {name}, Q = {}", args.frequency),
        objects: views,
        summary_rows: Vec::new(),
        census_rows: Vec::new(),
        datasets: Vec::new(),
        parameters: vec![
            ("Ω_min".into(), exp.builder.theta_min.to_string()),
            ("Ω_p".into(), exp.builder.theta_p.to_string()),
            ("N_min".into(), exp.builder.n_min.to_string()),
            ("seed".into(), args.seed.to_string()),
            ("sphere Potts λ".into(), lambda.to_string()),
        ],
    };
    super::report::run_report_files(&view, &args.out.join("sphere"), &ReportConfig::default())
}
