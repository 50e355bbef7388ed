//! `aag demo`: the whole path on built-in data: simulated labels (the
//! default, fast) or a synthetic model base rendered on the fly and put
//! through the feature detectors (`--source images`).

use std::path::{Path, PathBuf};

use aag::aag::document::documents;
use aag::aag::{build_model_base, BuilderConfig};
use aag::baseline::BaselineConfig;
use aag::experiment::{baseline_rows, census_rows, run_simulated, table_rows, SimExperiment};
use aag::io;
use aag::paper;
use aag::report::adapter::model_base_view;
use aag::sim::{simulate, ErrorRates, SimConfig};
use aag::synth::ModelBaseKind;

use super::args::{BackendArg, BuilderArgs, NoiseArg};
use super::build::run_folder_files;
use super::progress::Bar;
use super::table::summary_table;
use super::GlobalArgs;

/// Run the whole path on built-in simulated data and print a Table-I-style
/// summary (mean and variance over data sets, beside the paper's Model Base
/// I values), the error census (Table II) and scores against the truth.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  aag demo\n  aag demo --datasets 100 --level 1.5 --out out/demo\n  aag demo --decision-rule square-error --seed 7\n  aag demo --source images --datasets 1 --out out/demo-images\n  aag demo --source images --model-base polyhedra --noise high --sites 100"
)]
pub struct DemoArgs {
    /// Where the raw aspect data come from: `simulated` (the label
    /// simulator; default, a second for 20 data sets) or `images` (a
    /// built-in synthetic model base rendered on the fly and put through
    /// the feature detectors, the whole path of `aag run`; about 10–20 s
    /// per data set of 200 sites on two cores).
    #[arg(long, value_enum, default_value_t = Source::Simulated)]
    pub source: Source,
    /// With `--source images`: which model base is rendered.
    #[arg(long, value_enum, default_value_t = Base::Aircraft)]
    pub model_base: Base,
    /// With `--source images`: the sensor noise level (none, low, medium,
    /// high; as `aag synth --noise`).
    #[arg(long, value_enum, default_value_t = NoiseArg::Medium)]
    pub noise: NoiseArg,
    /// With `--source images`: the feature backend (rust, opencv).
    #[arg(long, value_enum, default_value_t = BackendArg::Rust)]
    pub backend: BackendArg,
    /// Number of data sets (seeds SEED, SEED+1, …); 1..=10000.
    #[arg(long, default_value_t = 20, value_parser = super::args::count::<1, 10_000>)]
    pub datasets: usize,
    /// Seed of the first data set.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Error level of the simulator (0 = clean, 1 = default, 2 = very noisy); 0..=64.
    #[arg(long, default_value_t = 1.0, value_parser = super::args::scale)]
    pub level: f64,
    /// Fraction of missing views (null sites) to simulate; 0..=1.
    #[arg(long, default_value_t = 0.0, value_parser = super::args::unit)]
    pub missing: f64,
    /// Objects in the simulated model base (ignored with `--source images`:
    /// the model base has its own); 1..=100.
    #[arg(long, default_value_t = 7, value_parser = super::args::count::<1, 100>)]
    pub objects: usize,
    /// Sites per object (turntable steps with `--source images`); 2..=20000.
    #[arg(long, default_value_t = 200, value_parser = super::args::count::<2, 20_000>)]
    pub sites: usize,
    /// Window of the mode-filter baseline (sites); 1..=1001.
    #[arg(long, default_value_t = BaselineConfig::default().mode_window, value_parser = super::args::count::<1, 1001>)]
    pub mode_window: usize,
    /// λ of the Potts baseline; 0..=10^6.
    #[arg(long, default_value_t = BaselineConfig::default().potts_lambda, value_parser = super::args::weight)]
    pub potts_lambda: f64,
    /// Also write the first data set (labels, AAGs, summary) and the
    /// tables to this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub params: BuilderArgs,
}

/// Where `aag demo` takes its raw aspect data from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Source {
    /// The label simulator.
    Simulated,
    /// Rendered images through the feature detectors.
    Images,
}

/// A built-in synthetic model base.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Base {
    /// Model Base I, seven aircraft, ⟨h v c⟩.
    Aircraft,
    /// Model Base II, eight polyhedra, ⟨h v r⟩.
    Polyhedra,
}

/// Runs `aag demo`.
pub fn run(args: DemoArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.out {
        io::check_output_folder(dir, &[])?;
    }
    if args.source == Source::Images {
        return run_images(args, global);
    }
    if args.datasets == 0 || args.objects == 0 || args.sites < 2 {
        return Err(aag::Error::Config {
            name: "--datasets/--objects/--sites",
            reason: "need at least one data set, one object and two sites".into(),
        }
        .into());
    }
    if !(0.0..=1.0).contains(&args.missing) || !args.level.is_finite() || args.level < 0.0 {
        return Err(aag::Error::Config {
            name: "--level/--missing",
            reason: "the level must be ≥ 0 and the missing fraction within [0, 1]".into(),
        }
        .into());
    }
    let sim = SimConfig {
        objects: args.objects,
        sites: args.sites,
        seed: args.seed,
        theta_min: args
            .params
            .theta_min
            .unwrap_or_else(|| BuilderConfig::default().theta_min.at(args.sites, 1)),
        rates: ErrorRates {
            missing: args.missing,
            ..ErrorRates::level(args.level)
        },
        ..SimConfig::default()
    };
    let exp = SimExperiment {
        sim: sim.clone(),
        datasets: args.datasets,
        builder: args.params.builder()?,
        demerit: args.params.demerit(),
        baselines: BaselineConfig {
            mode_window: args.mode_window,
            potts_lambda: args.potts_lambda,
        },
    };
    let bar = Bar::new(global.quiet, "demo", args.datasets as u64, "data sets");
    let start = std::time::Instant::now();
    let results = run_simulated(&exp, &bar)?;
    bar.finish();
    let tables = DemoTables::new(&results, ModelBaseKind::Aircraft);
    let sets = &tables.sets;
    let mut text = format!(
        "aag demo: {} simulated data sets of {} objects × {} sites (error level {}, seeds {}..{}), built in {:.2} s\n\n",
        args.datasets,
        args.objects,
        args.sites,
        args.level,
        args.seed,
        args.seed + args.datasets as u64 - 1,
        start.elapsed().as_secs_f64()
    );
    text.push_str(&tables.text());
    let d = &exp.demerit;
    let n = sets.len() as f64;
    let term =
        |f: &dyn Fn(&aag::metrics::ModelBaseMetrics) -> f64| sets.iter().map(f).sum::<f64>() / n;
    text.push_str(&format!(
        "\nη = μ·Σ(1−ρ)d + ν·Σd(c,D) + σ·Σρ with τ {} μ {} ν {} σ {}; mean terms (unweighted):\n  input:  smooth {:.2}  fidelity {:.2}  jumps {:.2}\n  output: smooth {:.2}  fidelity {:.2}  jumps {:.2}\n",
        d.tau,
        d.mu,
        d.nu,
        d.sigma,
        term(&|m| m.eta_terms_in.smooth),
        term(&|m| m.eta_terms_in.fidelity),
        term(&|m| m.eta_terms_in.jumps),
        term(&|m| m.eta_terms_out.smooth),
        term(&|m| m.eta_terms_out.fidelity),
        term(&|m| m.eta_terms_out.jumps),
    ));
    print!("{text}");
    if let Some(dir) = &args.out {
        let first = simulate(&sim);
        let out = build_model_base(&first.model_base, &exp.builder)?;
        let first = FirstDataSet {
            title: "aag demo: simulated model base",
            model_base: &first.model_base,
            output: &out,
            demerit: &exp.demerit,
        };
        write_first_data_set(dir, &first, &tables, text, global)?;
    }
    Ok(())
}

/// Table I and II rows of a demo's data sets beside the paper's column
/// for the same model base, shared by both sources.
struct DemoTables {
    sets: Vec<aag::metrics::ModelBaseMetrics>,
    rows: Vec<aag::experiment::TableRow>,
    census: Vec<aag::experiment::TableRow>,
    /// "Model Base I" or "Model Base II": the paper column shown.
    paper: &'static str,
}

impl DemoTables {
    /// `base`: which paper column the rows are set beside (the simulated
    /// demo mimics Model Base I).
    fn new(results: &[aag::experiment::DataSetResult], base: ModelBaseKind) -> Self {
        let sets: Vec<aag::metrics::ModelBaseMetrics> =
            results.iter().map(|r| r.metrics.clone()).collect();
        let (table_i, table_ii, paper) = match base {
            ModelBaseKind::Aircraft => (&paper::TABLE_I_MB1, &paper::TABLE_II_MB1, "Model Base I"),
            ModelBaseKind::Polyhedra => {
                (&paper::TABLE_I_MB2, &paper::TABLE_II_MB2, "Model Base II")
            }
        };
        let mut rows = table_rows(&sets, table_i);
        rows.extend(baseline_rows(results));
        let census = census_rows(&sets, Some(table_ii));
        DemoTables {
            sets,
            rows,
            census,
            paper,
        }
    }

    /// Tables I and II as printed.
    fn text(&self) -> String {
        let mut text = String::new();
        text.push_str(&format!(
            "Table I (AAG construction performance; paper: {}, real images)\n\n",
            self.paper
        ));
        text.push_str(&summary_table(&self.rows, true));
        text.push_str(&format!(
            "\nTable II (error census, % of sites; paper: {})\n\n",
            self.paper
        ));
        text.push_str(&summary_table(&self.census, true));
        text
    }
}

/// The first data set of a demo, as `--out` writes it.
struct FirstDataSet<'a> {
    title: &'a str,
    model_base: &'a aag::ModelBase,
    output: &'a aag::aag::BuildOutput,
    demerit: &'a aag::metrics::DemeritConfig,
}

/// Writes DIR as `aag build` would for the first data set, plus
/// demo-tables.md (the printed `text`) and the report, all or nothing.
fn write_first_data_set(
    dir: &Path,
    first: &FirstDataSet<'_>,
    tables: &DemoTables,
    text: String,
    global: &GlobalArgs,
) -> anyhow::Result<()> {
    let (docs, summary) = documents(first.model_base, first.output, first.demerit);
    let mut files = run_folder_files(dir, Some(first.model_base), &docs, &summary)?;
    files.push((dir.join("demo-tables.md"), text.into_bytes()));
    let view = model_base_view(
        first.title,
        &summary,
        &docs,
        Some((&tables.sets, &tables.rows, &tables.census)),
    );
    super::report::write_run(dir, files, Some(&view))?;
    if !global.quiet {
        eprintln!(
            "Wrote the first data set and the tables to {}",
            dir.display()
        );
    }
    Ok(())
}

/// `aag demo --source images`: render, extract, build, evaluate; the same
/// tables as the simulated demo, the first data set written with `--out`.
fn run_images(args: DemoArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    use aag::features::rendered::{rendered_model_base, RenderedConfig};
    use aag::synth::{SensorNoise, TurntableCamera};

    if args.datasets == 0 || args.sites < 2 || args.sites > u32::MAX as usize {
        return Err(aag::Error::Config {
            name: "--datasets/--sites",
            reason: "need at least one data set and two sites".into(),
        }
        .into());
    }
    let level = args.noise.level();
    let backend = args.backend.backend()?;
    let base = match args.model_base {
        Base::Aircraft => ModelBaseKind::Aircraft,
        Base::Polyhedra => ModelBaseKind::Polyhedra,
    };
    let builder = args.params.builder()?;
    let demerit = args.params.demerit();
    let baselines = BaselineConfig {
        mode_window: args.mode_window,
        potts_lambda: args.potts_lambda,
    };
    let n_obj = base.models().len() as u64;
    let bar = Bar::new(
        global.quiet,
        "demo (images)",
        args.datasets as u64 * n_obj,
        "objects rendered",
    );
    let start = std::time::Instant::now();
    let mut results = Vec::new();
    let mut first = None;
    for k in 0..args.datasets {
        let cfg = RenderedConfig {
            base,
            camera: TurntableCamera {
                steps: args.sites as u32,
                ..TurntableCamera::default()
            },
            noise: SensorNoise::level(level),
            seed: args.seed.wrapping_add(k as u64),
            extractor: Default::default(),
            backend,
        };
        let mb = rendered_model_base(&cfg, &bar)?;
        let out = build_model_base(&mb, &builder)?;
        let (_, metrics) = aag::metrics::evaluate(&mb, &out, &demerit);
        let scores = aag::experiment::baseline_scores(&mb, &out, &baselines);
        results.push(aag::experiment::DataSetResult {
            metrics,
            baselines: scores,
        });
        if k == 0 {
            first = Some((mb, out));
        }
    }
    bar.finish();
    let tables = DemoTables::new(&results, base);
    let mut text = format!(
        "aag demo --source images: {} data sets of {} ({} objects × {} rendered views, {} noise, {} backend, seeds {}..{}), rendered, extracted and built in {:.2} s\n\n",
        args.datasets,
        base.name(),
        n_obj,
        args.sites,
        args.noise,
        backend.name(),
        args.seed,
        args.seed + args.datasets as u64 - 1,
        start.elapsed().as_secs_f64()
    );
    text.push_str(&tables.text());
    print!("{text}");
    if let (Some(dir), Some((mb, out))) = (&args.out, first) {
        let title = format!("aag demo: {} rendered on the fly", base.name());
        let first = FirstDataSet {
            title: &title,
            model_base: &mb,
            output: &out,
            demerit: &demerit,
        };
        write_first_data_set(dir, &first, &tables, text, global)?;
    }
    Ok(())
}
