//! `aag report RUN_DIR`: (re)draws the report of a run from its
//! `report-input.json` into `RUN_DIR/report/`.

use std::path::{Path, PathBuf};

use anyhow::Context;

use aag::report::{self, ModelBaseView, ReportConfig};

use super::GlobalArgs;

/// The file of a run folder the report is drawn from.
pub const REPORT_INPUT: &str = "report-input.json";

/// Frequency Q of the sample sphere object (Fig. 16: Q = 14, 1962 sites).
const SAMPLE_Q: usize = 14;
/// Fraction of relabelled raw sites of the sample sphere (Fig. 16: 30%).
const SAMPLE_NOISE: f64 = 0.3;

/// Draw the HTML report (plots, tables, DOT graphs) of a run folder.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Run folder holding `report-input.json`.
    pub run_dir: PathBuf,
    /// Output folder [default: RUN_DIR/report].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Do not write PNG copies of the figures (HTML pages keep inline SVG).
    #[arg(long)]
    pub no_png: bool,
    /// First write a synthetic sample input to RUN_DIR/report-input.json (to
    /// try the report without a build): N objects, N−1 of 200 sites on the
    /// circle and (for N ≥ 2) one spherical array with Q = 14; 1..=100.
    #[arg(long, value_name = "N", value_parser = super::args::count::<1, 100>)]
    pub sample: Option<usize>,
}

/// Runs `aag report`.
pub fn run(args: ReportArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    let input = args.run_dir.join(REPORT_INPUT);
    let out = args.out.unwrap_or_else(|| args.run_dir.join("report"));
    aag::io::check_output_folder(&out, std::slice::from_ref(&input))?;
    if let Some(n) = args.sample {
        let mut v = report::sample::sample_model_base(n.saturating_sub(1).max(1), 200, 100, 1);
        if n >= 2 {
            v.objects.push(report::sample::sample_sphere_object(
                "sphere",
                SAMPLE_Q,
                SAMPLE_NOISE,
                1,
            ));
        }
        aag::io::write_atomic(&input, v.to_json().as_bytes())?;
    }
    let text = aag::io::read_text(&input)?;
    let view = ModelBaseView::from_json(&text).map_err(|e| aag::Error::BadFile {
        path: input.clone(),
        reason: e.to_string(),
    })?;
    let cfg = ReportConfig {
        png: !args.no_png,
        ..ReportConfig::default()
    };
    let n = write_report(&view, &out, &cfg)?;
    if !global.quiet {
        eprintln!(
            "report: {} objects, {n} files in {}",
            view.objects.len(),
            out.display()
        );
    }
    println!("{}", out.join("index.html").display());
    Ok(())
}

/// Renders `view` and writes the report into `out` (all files or none).
/// For `aag run` / `aag demo` too. Returns the number of files written.
pub fn write_report(view: &ModelBaseView, out: &Path, cfg: &ReportConfig) -> anyhow::Result<usize> {
    let files = report::render(view, cfg).context("drawing the report")?;
    let files: Vec<(PathBuf, Vec<u8>)> = files
        .into_iter()
        .map(|f| (out.join(f.path), f.bytes))
        .collect();
    aag::io::write_folder_atomic(out, &files)?;
    Ok(files.len())
}

/// Writes the run folder `out` (all files or none): `files`, and with
/// `view` its report ([`run_report_files`]). Returns the number of files
/// written. The one tail of `aag build`, `aag sphere` and `aag demo`.
pub fn write_run(
    out: &Path,
    mut files: Vec<(PathBuf, Vec<u8>)>,
    view: Option<&ModelBaseView>,
) -> anyhow::Result<usize> {
    if let Some(view) = view {
        files.extend(run_report_files(view, out, &ReportConfig::default())?);
    }
    aag::io::write_folder_atomic(out, &files)?;
    Ok(files.len())
}

/// The files of a run folder's report: `RUN_DIR/report-input.json` and the
/// drawn report under `RUN_DIR/report/`, for the caller to write together
/// with its other outputs.
pub fn run_report_files(
    view: &ModelBaseView,
    run_dir: &Path,
    cfg: &ReportConfig,
) -> anyhow::Result<Vec<(PathBuf, Vec<u8>)>> {
    let mut files: Vec<(PathBuf, Vec<u8>)> = report::render(view, cfg)
        .context("drawing the report")?
        .into_iter()
        .map(|f| (run_dir.join("report").join(f.path), f.bytes))
        .collect();
    // The report folder is replaced whole by `aag report RUN_DIR`.
    files.push((
        run_dir.join("report").join(aag::io::OUTPUT_MARKER),
        aag::io::OUTPUT_MARKER_TEXT.to_vec(),
    ));
    files.push((run_dir.join(REPORT_INPUT), view.to_json().into_bytes()));
    Ok(files)
}
