//! `aag sphere`: the 3-DOF experiment of Section IV-B (Table III) on a CAD
//! polyhedron — features on the geodesic sphere, noisy data sets, AAGs and
//! the table side by side with the paper's.

use std::path::{Path, PathBuf};

use aag::aag::document::documents;
use aag::aag::sphere::sphere_defaults;
use aag::aag::BuilderConfig;
use aag::baseline::sphere::DEFAULT_SPHERE_POTTS_LAMBDA;
use aag::experiment::sphere::{
    clean_sphere_labels, level_tag, run_sphere, SphereColumn, SphereExperiment, SphereRun,
    Table3Document,
};
use aag::labels::{ModelBase, RawAspectData};
use aag::metrics::DemeritConfig;
use aag::progress::Progress;
use aag::report::adapter::sphere_object_view;
use aag::report::model::ObjectView;
use aag::report::{dot, ModelBaseView};
use aag::viewspace::GeodesicSphere;
use aag::{io, Error};
use anyhow::Context;

use super::args::DecisionRuleArg;
use super::progress::Bar;

use super::GlobalArgs;

/// The 3-DOF case: a polyhedron on the geodesic viewing sphere (Table III).
///
/// MESH is an .obj, .stl or .off file, or `builtin` (the non-convex
/// L-block), `builtin:lblock`, `builtin:lprism`, `builtin:cube`. Writes
/// OUT/features.json (clean raw aspect data with each site's unit view
/// direction), OUT/noise_K.json (noisy data sets, truth = clean),
/// OUT/aag_K.json and OUT/aag_K.dot (3-DOF AAGs), OUT/array_K.png (the
/// spherical array of the raw data above the AAG's, Fig. 16), OUT/table3.md,
/// OUT/table3.json (Table III, with the paper's values and the site
/// accuracy of raw and cleaned data against the 0 % data).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  aag sphere builtin --out out/sphere\n  aag sphere part.stl --frequency 14 --noise 0,10,30 --seed 7 --out out/part"
)]
pub struct SphereArgs {
    /// Mesh file (.obj, .stl, .off) or `builtin[:NAME]`.
    #[arg(default_value = "builtin", value_name = "MESH")]
    pub mesh: String,
    /// Frequency of geodesic division Q (10Q²+2 sites); 1..=200.
    #[arg(long, default_value_t = 14, value_parser = super::args::count::<1, 200>)]
    pub frequency: usize,
    /// Noise levels k (% of sites redrawn), comma-separated; each 0..=100, all different.
    #[arg(long, value_delimiter = ',', default_value = "0,1,5,10,15,20,25,30", value_parser = super::args::percent, allow_hyphen_values = true)]
    pub noise: Vec<f64>,
    /// Seed of the noise injection (level k uses seed + its position).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Ω_min: minimum extent (sites) of a valid aspect-candidate; 1..=10^6
    /// [default: 2 at every Q].
    #[arg(long, value_parser = super::args::count::<1, { super::args::MAX_SITES }>)]
    pub omega_min: Option<usize>,
    /// Ω_p: minimum extent of a prominent aspect-candidate; 1..=10^6
    /// [default: 6 at every Q].
    #[arg(long, value_parser = super::args::count::<1, { super::args::MAX_SITES }>)]
    pub omega_p: Option<usize>,
    /// N_min: minimum total extent of a valid class-candidate; 0..=10^6
    /// [default: 6 at every Q].
    #[arg(long, value_parser = super::args::count::<0, { super::args::MAX_SITES }>)]
    pub n_min: Option<usize>,
    /// Treat every candidate smaller than Ω_min as an error, even when its
    /// class-candidate is valid (the other reading; see docs/sphere.md).
    #[arg(long)]
    pub strict_extent: bool,
    /// Object pose.
    #[arg(long, value_enum, default_value_t = Pose::Generic)]
    pub pose: Pose,
    /// Phase III's rule on the sphere: Fig. 7's histogram rules with
    /// single decision boundaries (`mismatch`, the default,
    /// `sphere_defaults`), or the decoder on the site graph (`decode`, the
    /// rule `aag tables` chooses on its tuning seeds; `assoc-decode` with
    /// the ASSOC_TABLE's emissions); docs/sphere.md.
    #[arg(long, value_enum, default_value_t = DecisionRuleArg::of(sphere_defaults().decision_rule))]
    pub decision_rule: DecisionRuleArg,
    /// λ_d: the decoder's penalty per cut edge (decode rules only; −ln
    /// units; `aag tables` chooses 0.25 on its tuning seeds); 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = sphere_defaults().decode_penalty, value_parser = super::args::weight)]
    pub decode_penalty: f64,
}

/// The pose of the object on the sphere (`--pose`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Pose {
    /// Turned by the fixed rotation roll 17°, pitch 23°, yaw 31°, so that
    /// no site sees a face exactly edge-on.
    Generic,
    /// The mesh's own coordinates.
    AsIs,
}

/// Runs `aag sphere`.
pub fn run(args: SphereArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    super::args::distinct("--noise", &args.noise)?;
    io::check_output_folder(&args.out, &[PathBuf::from(&args.mesh)])?;
    let (name, poly) = io::load_sphere_object(&args.mesh)?;
    if !global.quiet {
        eprintln!("{name}: {}", poly.summary());
    }
    let pose = match args.pose {
        Pose::Generic => aag::experiment::sphere::Pose::Generic,
        Pose::AsIs => aag::experiment::sphere::Pose::AsIs,
    };
    let poly = pose.apply(poly);
    let sphere = GeodesicSphere::new(args.frequency)?;
    let cfg = builder_config(&args)?;
    let demerit = DemeritConfig::default();
    let bar = Bar::new(
        global.quiet,
        "sphere features",
        args.noise.len() as u64 + 1,
        "steps",
    );
    let clean = clean_sphere_labels(&name, pose, &poly, &sphere);
    bar.tick();
    let exp = SphereExperiment {
        noise: args.noise.clone(),
        seed: args.seed,
        builder: cfg.clone(),
        demerit: demerit.clone(),
        potts_lambda: DEFAULT_SPHERE_POTTS_LAMBDA,
        expansion_lambda: DEFAULT_SPHERE_POTTS_LAMBDA,
    };
    bar.label("noise levels");
    let runs = run_sphere(&clean, &sphere, &exp, &bar)?;
    let mut files: Vec<OutFile> =
        vec![(args.out.join("features.json"), clean.to_json().into_bytes())];
    let mut views = Vec::new();
    for run in &runs {
        let (f, view) = level_files(&args.out, &name, &clean, &sphere, run, &demerit)?;
        files.extend(f);
        views.push(view);
    }
    let columns: Vec<SphereColumn> = runs.into_iter().map(|r| r.column).collect();
    bar.finish();
    let md = table3_markdown(&name, &args, &columns, &cfg);
    files.push((args.out.join("table3.md"), md.clone().into_bytes()));
    let doc = Table3Document::new(&name, &poly, &sphere, &clean, &exp, columns);
    files.push((
        args.out.join("table3.json"),
        serde_json::to_vec_pretty(&doc).context("serialising Table III")?,
    ));
    let view = ModelBaseView {
        title: format!(
            "aag sphere: {name}, Q = {} ({} sites)",
            args.frequency,
            sphere.len()
        ),
        objects: views,
        summary_rows: Vec::new(),
        census_rows: Vec::new(),
        datasets: Vec::new(),
        parameters: vec![
            ("Ω_min".into(), cfg.theta_min.to_string()),
            ("Ω_p".into(), cfg.theta_p.to_string()),
            ("N_min".into(), cfg.n_min.to_string()),
            ("seed".into(), args.seed.to_string()),
        ],
    };
    let written = super::report::write_run(&args.out, files, Some(&view))?;
    if !global.quiet {
        print!("{md}");
        println!(
            "\nWrote {} file(s) to {}; report: {}",
            written,
            args.out.display(),
            args.out.join("report").join("index.html").display()
        );
    }
    Ok(())
}

/// The 3-DOF defaults with the flags, validated; errors name the flag.
fn builder_config(args: &SphereArgs) -> anyhow::Result<BuilderConfig> {
    let mut cfg = sphere_defaults();
    if let Some(v) = args.omega_min {
        cfg.theta_min = v.into();
    }
    if let Some(v) = args.omega_p {
        cfg.theta_p = v.into();
    }
    if let Some(v) = args.n_min {
        cfg.n_min = v.into();
    }
    cfg.anchor_valid_classes = !args.strict_extent;
    cfg.decision_rule = args.decision_rule.rule();
    cfg.decode_penalty = args.decode_penalty;
    // Resolved at this Q (a fraction set through the library would be a
    // share of the sites), so the table prints the counts in force.
    let sites = 10 * args.frequency * args.frequency + 2;
    let cfg = cfg
        .validate()
        .and_then(|()| cfg.at_sites(sites))
        .map_err(|e| {
            super::args::flag_error(
                e,
                &[
                    ("theta_min", "--omega-min"),
                    ("theta_p", "--omega-p"),
                    ("n_min", "--n-min"),
                ],
            )
        })?;
    Ok(cfg)
}

/// One output file: its path and bytes.
type OutFile = (PathBuf, Vec<u8>);

/// The files of one noise level (its labels, AAG and DOT) and its report
/// view.
fn level_files(
    out: &Path,
    name: &str,
    clean: &RawAspectData,
    sphere: &GeodesicSphere,
    run: &SphereRun,
    demerit: &DemeritConfig,
) -> anyhow::Result<(Vec<OutFile>, ObjectView)> {
    let mut files = Vec::new();
    let (c, m) = (&run.column, &run.column.metrics);
    let tag = level_tag(c.noise);
    files.push((
        out.join(format!("noise_{tag}.json")),
        run.data.to_json().into_bytes(),
    ));
    let mb = ModelBase::new(vec![run.data.clone()]).map_err(Error::from)?;
    let (docs, _) = documents(&mb, &run.aag, demerit);
    files.push((
        out.join(format!("aag_{tag}.json")),
        serde_json::to_vec_pretty(&docs[0]).context("serialising an AAG")?,
    ));
    let mut shown = vec![
        ("noise (%)".to_string(), c.noise),
        ("S(I)".into(), m.s_in),
        ("S(O)".into(), m.s_out),
        ("E".into(), m.e),
        ("aspects".into(), m.aspects as f64),
        ("η(I)".into(), m.eta_in.eta),
        ("η(O)".into(), m.eta_out.eta),
        ("O.D.B. (%)".into(), m.odb),
        ("Correctness (%)".into(), m.correctness.unwrap_or(f64::NAN)),
    ];
    if let (Some(a), Some(b)) = (m.accuracy_raw, m.accuracy_out) {
        shown.push(("site accuracy vs 0% data, raw (%)".into(), a));
        shown.push(("site accuracy vs 0% data, AAG (%)".into(), b));
    }
    let mut view = sphere_object_view(
        &format!("{name}_{tag}"),
        &clean.features,
        &run.aag,
        sphere,
        shown,
        m.census,
    );
    view.json = Some(format!("aag_{tag}.json"));
    files.push((
        out.join(format!("aag_{tag}.dot")),
        dot::to_dot(&view).into_bytes(),
    ));
    Ok((files, view))
}

fn table3_markdown(
    name: &str,
    args: &SphereArgs,
    cols: &[SphereColumn],
    cfg: &aag::aag::BuilderConfig,
) -> String {
    let rule = if cfg.decision_rule.decodes() {
        format!("{:?}, λ_d {}", cfg.decision_rule, cfg.decode_penalty)
    } else {
        format!("{:?}", cfg.decision_rule)
    };
    format!(
        "Table III (3-DOF) — object `{name}`, Q = {} ({} sites), seed {}, Ω_min {}, Ω_p {}, N_min {}, builder {rule}\n\n{}",
        args.frequency,
        10 * args.frequency * args.frequency + 2,
        args.seed,
        cfg.theta_min,
        cfg.theta_p,
        cfg.n_min,
        super::tables::table3_markdown(cols)
    )
}
