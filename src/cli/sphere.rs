//! `aag sphere`: the 3-DOF experiment of Section IV-B (Table III) on a CAD
//! polyhedron — features on the geodesic sphere, noisy data sets, AAGs and
//! the table side by side with the paper's.

use std::path::PathBuf;

use aag::aag::sphere::{
    build_sphere_with, sphere_defaults, sphere_metrics, SphereMetrics, SphereReading,
};
use aag::cad::builtin::{builtin, BUILTIN_NAMES};
use aag::cad::polyhedron::GENERIC_POSE;
use aag::cad::{inject_noise, sphere_labels, FeatureConfig};
use aag::metrics::DemeritConfig;
use aag::report::adapter::sphere_object_view;
use aag::report::{ModelBaseView, ReportConfig};
use aag::viewspace::GeodesicSphere;
use aag::{io, Error};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::table::{markdown, num};
use super::GlobalArgs;

/// The paper's Table III (3-DOF, 1962 sites), columns 0 … 30 % noise:
/// S(I), S(O), E(A), # aspects, η(I), η(O), O.D.B. %, Correctness %,
/// Err. redn. %.
pub const PAPER_TABLE_III: [[f64; 8]; 9] = [
    [
        1405.71, 1578.89, 2281.07, 2945.86, 3338.91, 3629.05, 4347.85, 4344.85,
    ],
    [
        1183.51, 1203.18, 1208.42, 1306.09, 1238.04, 1605.85, 1619.39, 1817.89,
    ],
    [
        329.31, 411.99, 851.48, 1370.09, 1661.98, 1893.88, 2385.50, 2204.72,
    ],
    [59.0, 59.0, 57.0, 56.0, 57.0, 61.0, 63.0, 60.0],
    [
        2762.44, 2979.42, 3857.72, 4621.23, 5090.32, 5419.53, 6212.21, 6239.06,
    ],
    [
        2427.16, 2469.35, 2457.10, 2553.13, 2504.53, 2846.96, 2962.20, 3214.79,
    ],
    [4.08, 5.05, 4.18, 5.86, 5.40, 3.36, 5.81, 5.35],
    [97.78, 88.68, 90.79, 88.31, 87.84, 86.25, 95.00, 86.42],
    [0.00, 0.18, 0.00, 0.01, 0.70, 0.25, 0.00, 0.60],
];

/// The paper's noise levels (%).
pub const PAPER_NOISE: [f64; 8] = [0.0, 1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0];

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
    /// Ω_min: minimum extent (sites) of a valid aspect-candidate; 1..=10^6.
    #[arg(long, value_parser = super::args::count::<1, { super::args::MAX_SITES }>)]
    pub omega_min: Option<usize>,
    /// Ω_p: minimum extent of a prominent aspect-candidate; 1..=10^6.
    #[arg(long, value_parser = super::args::count::<1, { super::args::MAX_SITES }>)]
    pub omega_p: Option<usize>,
    /// N_min: minimum total extent of a valid class-candidate; 0..=10^6.
    #[arg(long, value_parser = super::args::count::<0, { super::args::MAX_SITES }>)]
    pub n_min: Option<usize>,
    /// Treat every candidate smaller than Ω_min as an error, even when its
    /// class-candidate is valid (the other reading; see docs/sphere.md).
    #[arg(long)]
    pub strict_extent: bool,
    /// Object pose: `generic` turns the object by the fixed rotation
    /// roll 17°, pitch 23°, yaw 31° so that no site sees a face exactly
    /// edge-on; `as-is` keeps the mesh's coordinates.
    #[arg(long, default_value = "generic", value_parser = ["generic", "as-is"])]
    pub pose: String,
}

/// One column of Table III.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Column {
    /// Noise level (%).
    pub noise: f64,
    /// Seed used for it.
    pub seed: u64,
    /// Sites redrawn.
    pub chosen: usize,
    /// The measures.
    pub metrics: SphereMetrics,
}

/// Runs `aag sphere`.
pub fn run(args: SphereArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    super::args::distinct("--noise", &args.noise)?;
    io::check_output_folder(&args.out, &[PathBuf::from(&args.mesh)])?;
    let (name, poly) = if let Some(rest) = args.mesh.strip_prefix("builtin") {
        let which = rest
            .strip_prefix(':')
            .unwrap_or(if rest.is_empty() { "lblock" } else { rest });
        let poly = builtin(which).ok_or_else(|| Error::Config {
            name: "MESH",
            reason: format!(
                "unknown built-in object `{which}`; known: {}",
                BUILTIN_NAMES.join(", ")
            ),
        })?;
        (which.to_string(), poly)
    } else {
        let path = PathBuf::from(&args.mesh);
        let poly = io::load_mesh(&path)?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "mesh".into());
        (stem, poly)
    };
    if !global.quiet {
        eprintln!("{name}: {}", poly.summary());
    }
    let pose = if args.pose == "generic" {
        GENERIC_POSE
    } else {
        [0.0; 3]
    };
    let poly = if args.pose == "generic" {
        poly.rotated(pose)
    } else {
        poly
    };
    let sphere = GeodesicSphere::new(args.frequency)?;
    let mut cfg = sphere_defaults();
    if let Some(v) = args.omega_min {
        cfg.theta_min = v;
    }
    if let Some(v) = args.omega_p {
        cfg.theta_p = v;
    }
    if let Some(v) = args.n_min {
        cfg.n_min = v;
    }
    cfg.validate()?;
    let demerit = DemeritConfig::default();
    let reading = SphereReading {
        anchor_valid_classes: !args.strict_extent,
    };

    let bar = if global.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::with_draw_target(
            Some(args.noise.len() as u64 + 1),
            ProgressDrawTarget::stderr(),
        )
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message("sphere features");
    let mut clean = sphere_labels(&name, &poly, &sphere, &FeatureConfig::default());
    if let Some(serde_json::Value::Object(m)) = clean.source.as_mut() {
        m.insert("pose_roll_pitch_yaw_deg".into(), serde_json::json!(pose));
    }
    bar.inc(1);
    let truth = clean.truth.clone().unwrap_or_default();
    let mut files: Vec<(PathBuf, Vec<u8>)> =
        vec![(args.out.join("features.json"), clean.to_json().into_bytes())];
    let mut columns = Vec::new();
    let mut views = Vec::new();
    for (i, &k) in args.noise.iter().enumerate() {
        bar.set_message(format!("noise {k}%"));
        let seed = args.seed.wrapping_add(i as u64);
        let noisy = inject_noise(&clean, k, seed)?;
        let aag = build_sphere_with(&noisy.data, &sphere, &cfg, reading)?;
        let m = sphere_metrics(&aag, &sphere, &demerit, Some(&truth));
        let tag = level_tag(k);
        files.push((
            args.out.join(format!("noise_{tag}.json")),
            noisy.data.to_json().into_bytes(),
        ));
        let doc = aag.document(&clean.features, &m);
        files.push((
            args.out.join(format!("aag_{tag}.json")),
            serde_json::to_vec_pretty(&doc).context("serialising an AAG")?,
        ));
        files.push((
            args.out.join(format!("aag_{tag}.dot")),
            aag.to_dot().into_bytes(),
        ));
        let mut shown = vec![
            ("noise (%)".to_string(), k),
            ("S(I)".into(), m.s_in),
            ("S(O)".into(), m.s_out),
            ("E".into(), m.e),
            ("aspects".into(), m.aspects as f64),
            ("η(I)".into(), m.eta_in.eta),
            ("η(O)".into(), m.eta_out.eta),
            ("O.D.B. (%)".into(), m.odb),
            ("Correctness (%)".into(), m.correctness),
        ];
        if let (Some(a), Some(b)) = (m.accuracy_raw, m.accuracy_out) {
            shown.push(("site accuracy vs 0% data, raw (%)".into(), a));
            shown.push(("site accuracy vs 0% data, AAG (%)".into(), b));
        }
        let mut view = sphere_object_view(
            &format!("{name}_{tag}"),
            &clean.features,
            &aag,
            &sphere,
            shown,
            m.census,
        );
        view.json = Some(format!("aag_{tag}.json"));
        views.push(view);
        columns.push(Column {
            noise: k,
            seed,
            chosen: noisy.chosen.len(),
            metrics: m,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n_classes = {
        let mut c: Vec<_> = clean.sites.iter().flatten().collect();
        c.sort();
        c.dedup();
        c.len()
    };
    let md = table3_markdown(&name, &args, &columns, &cfg);
    files.push((args.out.join("table3.md"), md.clone().into_bytes()));
    files.push((
        args.out.join("table3.json"),
        serde_json::to_vec_pretty(&serde_json::json!({
            "object": name,
            "frequency": args.frequency,
            "sites": sphere.len(),
            "faces": poly.faces.len(),
            "corners": poly.corners.len(),
            "classes_clean": n_classes,
            "parameters": cfg,
            "demerit": demerit,
            "columns": columns,
        }))
        .context("serialising Table III")?,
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
    files.extend(super::report::run_report_files(
        &view,
        &args.out,
        &ReportConfig::default(),
    )?);
    io::write_folder_atomic(&args.out, &files)?;
    if !global.quiet {
        print!("{md}");
        println!(
            "\nWrote {} file(s) to {}; report: {}",
            files.len(),
            args.out.display(),
            args.out.join("report").join("index.html").display()
        );
    }
    Ok(())
}

fn level_tag(k: f64) -> String {
    if k.fract() == 0.0 {
        format!("{}", k as u64)
    } else {
        format!("{k}").replace('.', "p")
    }
}

fn table3_markdown(
    name: &str,
    args: &SphereArgs,
    cols: &[Column],
    cfg: &aag::aag::BuilderConfig,
) -> String {
    let mut header: Vec<String> = vec!["".into()];
    for c in cols {
        header.push(format!("{}%", c.noise));
        if let Some(_p) = paper_column(c.noise) {
            header.push("paper".into());
        }
    }
    let rows_def: [(&str, Measure, usize); 9] = [
        ("S(I)", |m| m.s_in, 0),
        ("S(O)", |m| m.s_out, 1),
        ("E(A)", |m| m.e, 2),
        ("# aspects", |m| m.aspects as f64, 3),
        ("η(I)", |m| m.eta_in.eta, 4),
        ("η(O)", |m| m.eta_out.eta, 5),
        ("O.D.B. %", |m| m.odb, 6),
        ("Correctness %", |m| m.correctness, 7),
        ("Err. redn. %", |m| m.err_redn, 8),
    ];
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (label, f, pi) in rows_def {
        let mut r = vec![label.to_string()];
        for c in cols {
            r.push(num(f(&c.metrics)));
            if let Some(p) = paper_column(c.noise) {
                r.push(num(PAPER_TABLE_III[pi][p]));
            }
        }
        rows.push(r);
    }
    for (label, f) in [
        (
            "accuracy raw %",
            (|m: &SphereMetrics| m.accuracy_raw.unwrap_or(f64::NAN)) as Measure,
        ),
        ("accuracy AAG %", |m: &SphereMetrics| {
            m.accuracy_out.unwrap_or(f64::NAN)
        }),
        ("aspect-candidates (raw)", |m: &SphereMetrics| {
            m.aspects_in as f64
        }),
        ("Type I % (census)", |m: &SphereMetrics| m.census[0]),
        ("Type II %", |m: &SphereMetrics| m.census[1]),
        ("Type III %", |m: &SphereMetrics| m.census[2]),
        ("Type IV %", |m: &SphereMetrics| m.census[3]),
        ("Type V %", |m: &SphereMetrics| m.census[4]),
    ] {
        let mut r = vec![label.to_string()];
        for c in cols {
            r.push(num(f(&c.metrics)));
            if paper_column(c.noise).is_some() {
                r.push("–".into());
            }
        }
        rows.push(r);
    }
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    format!(
        "Table III (3-DOF) — object `{name}`, Q = {} ({} sites), seed {}, Ω_min {}, Ω_p {}, N_min {}\n\n{}",
        args.frequency,
        10 * args.frequency * args.frequency + 2,
        args.seed,
        cfg.theta_min,
        cfg.theta_p,
        cfg.n_min,
        markdown(&h, &rows)
    )
}

/// A measure read from a column's metrics.
type Measure = fn(&SphereMetrics) -> f64;

fn paper_column(k: f64) -> Option<usize> {
    PAPER_NOISE.iter().position(|&p| p == k)
}
