//! `aag run`: images → features → AAGs, for one object (a folder of
//! images) or a model base (a folder of object folders). Extraction is
//! `aag extract` per object; the build and its outputs are `aag build`'s.

use std::path::{Path, PathBuf};

use aag::features::folder;
use aag::labels::ModelBase;
use aag::report::model::{ViewThumbnails, THUMBNAIL_WIDTH};
use aag::{io, Error};
use anyhow::Context;

use super::args::BuilderArgs;
use super::build::{self, BuildArgs};
use super::extract::{self, ExtractOptions};
use super::GlobalArgs;

/// Name of the ground-truth labels file looked for in each object folder
/// (what `aag synth` writes).
pub const TRUTH_FILE: &str = "truth.json";
/// Name of a model base's manifest (what `aag synth` writes); its
/// `features` are used when `--features` is not given.
pub const MODEL_BASE_MANIFEST: &str = "manifest.json";

/// Run the whole path on captured images: extract features from every
/// view, build the AAG of every object, write the summary.
///
/// FOLDER is one object (it holds images) or a model base (it holds one
/// folder of images per object). Writes OUT/labels/<object>.json (the raw
/// aspect data) and what `aag build` writes: OUT/<object>.aag.json,
/// OUT/summary.json, OUT/summary.md. When an object folder holds
/// `truth.json` (from `aag synth`), its exact truth goes into the labels
/// and the summary reports accuracy against it.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  aag synth polyhedra --out synth/mb2 && aag run synth/mb2 --out out/mb2\n  aag run photos/plane_2 --features hvc --out out/plane_2"
)]
pub struct RunArgs {
    /// An object folder (images) or a model-base folder (object folders).
    #[arg(value_name = "FOLDER")]
    pub folder: PathBuf,
    /// Output folder.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub opts: ExtractOptions,
    /// Do not draw the HTML report (OUT/report/).
    #[arg(long)]
    pub no_report: bool,
    #[command(flatten)]
    pub params: BuilderArgs,
}

/// The object folders of FOLDER: itself when it holds images, else its
/// sub-folders that hold images (natural order).
pub fn object_folders(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let meta = std::fs::metadata(dir).map_err(|e| Error::io(dir, e))?;
    if !meta.is_dir() {
        return Err(Error::bad_file(dir, "not a folder").into());
    }
    let entries = io::list_folder(dir)?;
    if entries.is_empty() {
        return Err(Error::bad_file(dir, "the folder is empty").into());
    }
    let files: Vec<PathBuf> = entries.iter().filter(|p| p.is_file()).cloned().collect();
    let has_manifest = folder::MANIFEST_NAMES.iter().any(|n| dir.join(n).is_file());
    if has_manifest || !folder::image_files(&files).is_empty() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let mut subs: Vec<PathBuf> = entries
        .into_iter()
        .filter(|p| p.is_dir())
        .filter(|p| {
            io::list_folder(p)
                .map(|e| !folder::image_files(&e).is_empty())
                .unwrap_or(false)
        })
        .collect();
    subs.sort_by(|a, b| folder::natural_cmp(&folder::file_name(a), &folder::file_name(b)));
    if subs.is_empty() {
        return Err(Error::bad_file(
            dir,
            "holds neither images nor folders of images (PNG, JPEG, BMP, TIFF, GIF, PNM)",
        )
        .into());
    }
    Ok(subs)
}

/// The `features` of a model base manifest, when there is one; a
/// manifest that is there but unreadable, not JSON (e.g. truncated) or
/// without a list of feature names is an error naming it.
fn manifest_features(dir: &Path) -> anyhow::Result<Option<String>> {
    let path = dir.join(MODEL_BASE_MANIFEST);
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    let text = io::read_text(&path)?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::bad_file(&path, format!("not a model-base manifest: {e}")))?;
    let f: Option<Vec<String>> = v.get("features").and_then(|f| {
        f.as_array()?
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect()
    });
    let f = f.ok_or_else(|| Error::bad_file(&path, "`features` is not a list of feature names"))?;
    Ok(Some(f.join(",")))
}

/// Runs `aag run`.
pub fn run(args: RunArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    io::check_output_folder(&args.out, std::slice::from_ref(&args.folder))?;
    let objects = object_folders(&args.folder)?;
    let mut opts = args.opts.clone();
    // A bad manifest is an error only when its features are needed.
    let from_manifest = match &opts.features {
        None => manifest_features(&args.folder)?,
        Some(_) => manifest_features(&args.folder).ok().flatten(),
    };
    let source = match (&opts.features, &from_manifest) {
        (Some(_), _) => "--features",
        (None, Some(_)) => "the folder's manifest.json",
        (None, None) => "the default",
    };
    if opts.features.is_none() {
        opts.features = from_manifest.clone();
    }
    let prep = opts.prepare()?;
    let used: String = prep.features.iter().map(|f| f.name()).collect();
    if let (Some(given), Some(m)) = (&args.opts.features, &from_manifest) {
        let m = aag::features::parse_features(m).ok();
        let given = aag::features::parse_features(given).ok();
        if m.is_some() && given != m {
            let names =
                |v: &[aag::features::Feature]| v.iter().map(|f| f.name()).collect::<String>();
            eprintln!(
                "warning: --features {used} differs from the features {} of {}; using {used}",
                names(m.as_deref().unwrap_or_default()),
                args.folder.join(MODEL_BASE_MANIFEST).display()
            );
        }
    }
    if !global.quiet {
        eprintln!("features: {used} (from {source})");
    }
    args.params.builder()?;
    if objects.len() > 1
        && (opts.object.is_some() || opts.truth.is_some() || opts.manifest.is_some())
    {
        return Err(Error::Config {
            name: "--object/--truth/--manifest",
            reason: "apply to one object folder; a model base takes them from each object folder"
                .into(),
        }
        .into());
    }
    let mut all = Vec::new();
    let mut views = Vec::new();
    for dir in &objects {
        let mut o = opts.clone();
        if o.truth.is_none() && dir.join(TRUTH_FILE).is_file() {
            o.truth = Some(dir.join(TRUTH_FILE));
        }
        let mut cfg = prep.clone();
        cfg.truth = o.truth.clone();
        cfg.thumbnail_width = (!args.no_report).then_some(THUMBNAIL_WIDTH);
        let report = extract::extract_object(dir, &o, &cfg, global.quiet)
            .with_context(|| format!("extracting features from {}", dir.display()))?;
        extract::tell(&report, global.quiet);
        if let Some(t) = report.thumbnails {
            views.push((report.labels.object.clone(), ViewThumbnails::from_png(t)));
        }
        all.push(report.labels);
    }
    let mb = ModelBase::new(all).map_err(Error::InvalidData)?;
    let build = BuildArgs {
        labels: Vec::new(),
        out: args.out.clone(),
        no_report: args.no_report,
        params: args.params.clone(),
        views,
    };
    build::build_and_write(&mb, &build, true, global)
}
