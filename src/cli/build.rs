//! `aag build`: labels files → one AAG file per object + a summary.

use std::path::{Path, PathBuf};

use aag::aag::document::{documents, file_stem, AagDocument, SummaryDocument};
use aag::aag::{build_model_base, ErrorType};
use aag::io;
use aag::report::adapter::model_base_view;
use aag::ModelBase;
use anyhow::Context;

use super::args::BuilderArgs;
use super::table::{markdown, num};
use super::GlobalArgs;

/// Build the approximate aspect graph of each object from raw aspect data.
///
/// All LABELS files together form one model base (one shared feature list;
/// a file may hold one object or a model base `{"objects": [...]}`). Writes
/// OUT/<object>.aag.json for each object, OUT/summary.json,
/// OUT/summary.md and the HTML report OUT/report/index.html. Nothing is
/// written when any input is invalid.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  aag build fixtures/labels/plane_2.json --out out/plane\n  aag build data/*.json --out out/mb1 --theta-min 5 --decision-rule square-error"
)]
pub struct BuildArgs {
    /// Labels files (raw aspect data, JSON).
    #[arg(required = true, value_name = "LABELS")]
    pub labels: Vec<PathBuf>,
    /// Output folder.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Do not draw the HTML report (OUT/report/) and its input.
    #[arg(long)]
    pub no_report: bool,
    /// View thumbnails per object (set by `aag run`, not a flag).
    #[arg(skip)]
    pub views: Vec<(String, aag::report::model::ViewThumbnails)>,
    #[command(flatten)]
    pub params: BuilderArgs,
}

/// The files of a run folder, as `aag build` writes them:
/// DIR/<object>.aag.json, DIR/summary.json, DIR/summary.md, and, when
/// `labels` is given (the raw aspect data the AAGs came from),
/// DIR/labels/<object>.json. Shared by `build`, `demo --out` and `tables`.
pub fn run_folder_files(
    dir: &Path,
    labels: Option<&ModelBase>,
    docs: &[AagDocument],
    summary: &SummaryDocument,
) -> anyhow::Result<Vec<(PathBuf, Vec<u8>)>> {
    let names: Vec<(&str, String)> = docs
        .iter()
        .map(|d| (d.object.as_str(), file_stem(&d.object)))
        .collect();
    io::check_file_names(&names)?;
    let mut files = Vec::new();
    for o in labels.iter().flat_map(|mb| &mb.objects) {
        files.push((
            dir.join("labels")
                .join(format!("{}.json", file_stem(&o.object))),
            o.to_json().into_bytes(),
        ));
    }
    for d in docs {
        files.push((
            dir.join(format!("{}.aag.json", file_stem(&d.object))),
            serde_json::to_vec_pretty(d).context("serialising an AAG")?,
        ));
    }
    files.push((
        dir.join("summary.json"),
        serde_json::to_vec_pretty(summary).context("serialising the summary")?,
    ));
    files.push((
        dir.join("summary.md"),
        summary_markdown(summary).into_bytes(),
    ));
    Ok(files)
}

/// Runs `aag build`.
pub fn run(args: BuildArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    io::check_output_folder(&args.out, &args.labels)?;
    let mb = io::load_model_base(&args.labels)?;
    build_and_write(&mb, &args, false, global)
}

/// Builds the AAGs of `mb` and writes the run folder `args.out` in one
/// step (with the labels under OUT/labels/ when `with_labels`, as `aag
/// run` writes them). Shared by `build` and `run`.
pub fn build_and_write(
    mb: &ModelBase,
    args: &BuildArgs,
    with_labels: bool,
    global: &GlobalArgs,
) -> anyhow::Result<()> {
    let cfg = args.params.builder()?;
    let out = build_model_base(mb, &cfg)?;
    let (docs, summary) = documents(mb, &out, &args.params.demerit());
    let files = run_folder_files(&args.out, with_labels.then_some(mb), &docs, &summary)?;
    let md = summary_markdown(&summary);
    let view = (!args.no_report).then(|| {
        let mut view = model_base_view("Model base", &summary, &docs, None);
        for o in &mut view.objects {
            o.views = args
                .views
                .iter()
                .find(|(name, _)| *name == o.name)
                .map(|(_, v)| v.clone());
        }
        view
    });
    super::report::write_run(&args.out, files, view.as_ref())?;
    if !global.quiet {
        print!("{md}");
        println!(
            "\nWrote {} AAG file(s) and the summary to {}",
            docs.len(),
            args.out.display()
        );
    }
    Ok(())
}

/// The summary as Markdown: per-object metrics, the model base's Table I
/// rows and Table II census.
pub fn summary_markdown(s: &SummaryDocument) -> String {
    let mut out = String::from("# AAG build summary\n\n## Objects\n\n");
    let rows: Vec<Vec<String>> = s
        .objects
        .iter()
        .map(|r| {
            let m = &r.metrics;
            let mut v = vec![
                r.object.clone(),
                num(m.s_in),
                num(m.s_out),
                num(m.e),
                m.aspects_in.to_string(),
                m.aspects.to_string(),
                num(m.eta_in.eta),
                num(m.eta_out.eta),
                num(m.odb),
            ];
            match &m.truth {
                Some(t) => {
                    v.push(num(t.accuracy_raw));
                    v.push(num(t.accuracy_out));
                }
                None => v.extend(["–".to_string(), "–".to_string()]),
            }
            v
        })
        .collect();
    out.push_str(&markdown(
        &[
            "Object",
            "S(I)",
            "S(O)",
            "E",
            "cands",
            "aspects",
            "η(I)",
            "η(O)",
            "O.D.B. %",
            "acc raw %",
            "acc AAG %",
        ],
        &rows,
    ));
    let m = &s.model_base;
    out.push_str("\n## Model base (Table I rows)\n\n");
    let mut rows = vec![
        vec!["S(I)".to_string(), num(m.s_in)],
        vec!["S(O)".into(), num(m.s_out)],
        vec!["E(A)".into(), num(m.e)],
        vec!["# aspects".into(), m.aspects.to_string()],
        vec!["η (input data)".into(), num(m.eta_in)],
        vec!["η (output data)".into(), num(m.eta_out)],
        vec!["O. D. B. (%)".into(), num(m.odb)],
        vec!["Correctness (%)".into(), num(m.correctness)],
        vec!["Err. redn. (%)".into(), num(m.err_redn)],
    ];
    if let Some(t) = &m.truth {
        rows.push(vec!["Site accuracy, raw (%)".into(), num(t.accuracy_raw)]);
        rows.push(vec!["Site accuracy, AAG (%)".into(), num(t.accuracy_out)]);
        rows.push(vec!["Boundary F1 ±2, raw".into(), num(t.boundary_f1_raw)]);
        rows.push(vec!["Boundary F1 ±2, AAG".into(), num(t.boundary_f1_out)]);
    }
    out.push_str(&markdown(&["Parameter", "Value"], &rows));
    out.push_str("\n## Error census (Table II, % of sites)\n\n");
    let rows: Vec<Vec<String>> = ErrorType::ALL
        .iter()
        .map(|&t| vec![format!("Type {}", t.roman()), num(m.census[t as usize])])
        .collect();
    out.push_str(&markdown(&["Type", "% of sites"], &rows));
    let p = &s.parameters;
    out.push_str(&format!(
        "\nParameters: Θmin {} Θp {} N_min {} T1 {} T2 {} T3 {} T4 {} decision rule {:?}; τ {} μ {} ν {} σ {}\n",
        p.builder.theta_min,
        p.builder.theta_p,
        p.builder.n_min,
        p.builder.t1,
        p.builder.t2,
        p.builder.t3,
        p.builder.t4,
        p.builder.decision_rule,
        p.demerit.tau,
        p.demerit.mu,
        p.demerit.nu,
        p.demerit.sigma
    ));
    out
}
