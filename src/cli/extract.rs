//! `aag extract`: a folder of turntable images of one object → a labels
//! file (raw aspect data), one site per image.

use std::path::{Path, PathBuf};

use aag::features::lines::Vertical;
use aag::features::scene::{self, Roi, SceneConfig};
use aag::features::{self, folder, Backend, ExtractorConfig, Feature};
use aag::labels::{FeatureVector, RawAspectData, Topology};
use aag::report::model::ViewThumbnails;
use aag::synth::{Projection, TurntableCamera};
use aag::{io, Error};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::json;

use super::args::config_error;
use super::args::BackendArg;
use super::GlobalArgs;

/// Views per turn of the paper's turntable (Section IV-A).
pub const EXPECTED_VIEWS: usize = 200;

/// Extract ⟨h v c⟩ / ⟨h v r⟩ feature vectors from a folder of turntable
/// images (one object, one image per turntable step).
///
/// Images are taken in natural order of their names (img_2 before img_10),
/// or in the order of a manifest (`--manifest`, or `manifest.txt` /
/// `images.txt` in the folder). Every format the `image` crate reads is
/// accepted, colour or grey.
#[derive(Debug, Clone, clap::Args)]
#[command(
    after_help = "Examples:\n  aag extract synth/plane_2 --features hvc --out plane_2.json\n  aag extract photos/cube --features hvr --backend opencv --skip-unreadable --out cube.json"
)]
pub struct ExtractArgs {
    /// Folder of images of one object.
    #[arg(value_name = "FOLDER")]
    pub folder: PathBuf,
    /// Output labels file.
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
    #[command(flatten)]
    pub opts: ExtractOptions,
}

/// The options of extraction shared by `aag extract` and `aag run`.
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Feature extraction")]
pub struct ExtractOptions {
    /// Features, in order: hvc, hvr or a list like h,v,c,r [default: hvc;
    /// `aag run` takes the `features` of a model base's manifest.json].
    #[arg(long)]
    pub features: Option<String>,
    /// Detector implementation: rust, or opencv (needs a build with
    /// `--features opencv`).
    #[arg(long, value_enum, default_value_t = BackendArg::Rust)]
    pub backend: BackendArg,
    /// File listing the images in order (one name a line, or a JSON array).
    #[arg(long, value_name = "FILE")]
    pub manifest: Option<PathBuf>,
    /// Record an unreadable or corrupt image as a missing (null) site and
    /// list it in the output, instead of failing.
    #[arg(long)]
    pub skip_unreadable: bool,
    /// Resize every image to the size of the first one (otherwise mixed
    /// sizes are an error).
    #[arg(long)]
    pub resize: bool,
    /// Detector configuration (JSON of `ExtractorConfig`: `detector` and
    /// `tuning`; missing fields take their defaults).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Object name [default: the folder's name].
    #[arg(long)]
    pub object: Option<String>,
    /// A labels file whose `truth` (exact feature vectors, e.g. from `aag
    /// synth`) is copied into the output.
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// Analyse only this rectangle of every view: left,top,width,height in
    /// pixels (what touches its border is background).
    #[arg(long, value_name = "X,Y,W,H")]
    pub roi: Option<String>,
    /// A mask image of the views' size: black pixels are background (no
    /// line, circle or region there), the rest is analysed.
    #[arg(long, value_name = "FILE")]
    pub mask: Option<PathBuf>,
    /// An image of the empty turntable (same size and pose as the views):
    /// pixels that match it, or are a shadow on it, are background.
    #[arg(long, value_name = "FILE")]
    pub background: Option<PathBuf>,
    /// The camera's vertical field of view, degrees (with --elevation): a
    /// pinhole camera, principal point at the centre; v then counts
    /// world-vertical edges about the local vertical (towards the vertical
    /// vanishing point) [default: the `camera` of the folder's or its
    /// parent's manifest.json, as `aag synth` and scripts/mitsuba write;
    /// without one, the image vertical].
    #[arg(long, value_name = "DEG", requires = "elevation")]
    pub fov: Option<f64>,
    /// The camera's elevation above the turntable plane, degrees (with
    /// --fov).
    #[arg(long, value_name = "DEG", requires = "fov")]
    pub elevation: Option<f64>,
}

/// What an extraction produced, besides the labels.
#[derive(Debug, Clone)]
pub struct ExtractReport {
    /// The raw aspect data.
    pub labels: RawAspectData,
    /// Files recorded as null sites.
    pub skipped: Vec<String>,
    /// A PNG thumbnail per site, when asked for.
    pub thumbnails: Option<Vec<Option<Vec<u8>>>>,
}

/// The parsed, checked options.
pub struct Prepared {
    /// The features, in order.
    pub features: Vec<Feature>,
    backend: Backend,
    config: ExtractorConfig,
    scene: SceneConfig,
}

impl ExtractOptions {
    /// Parses features, backend and config; all bad values are rejected
    /// before any image is read.
    pub fn prepare(&self) -> anyhow::Result<Prepared> {
        let features = features::parse_features(self.features.as_deref().unwrap_or("hvc"))?;
        let backend = self.backend.backend()?;
        let config: ExtractorConfig = match &self.config {
            Some(p) => {
                let text = io::read_text(p)?;
                serde_json::from_str(&text)
                    .map_err(|e| Error::bad_file(p, format!("not a detector configuration: {e}")))?
            }
            None => ExtractorConfig::default(),
        };
        config.validate()?;
        let roi = match &self.roi {
            Some(r) => Some(
                r.parse::<Roi>()
                    .map_err(|e| config_error("--roi", scene_reason(e)))?,
            ),
            None => None,
        };
        let read = |p: &Path| io::read_bytes(p).and_then(|b| folder::decode_image(p, &b));
        let scene = SceneConfig {
            roi,
            vertical: Vertical::image(),
            mask: match &self.mask {
                Some(p) => Some(read(p).context("--mask")?.to_luma8()),
                None => None,
            },
            background: match &self.background {
                Some(p) => Some(read(p).context("--background")?.to_rgb8()),
                None => None,
            },
        };
        Ok(Prepared {
            features,
            backend,
            config,
            scene,
        })
    }

    /// Checks the scene options against the views' size, naming the flag
    /// and file.
    fn check_scene(&self, scene: &SceneConfig, size: (u32, u32)) -> anyhow::Result<()> {
        scene.check(size.0, size.1).map_err(|e| {
            let (flag, file) = match &e {
                Error::Config { name: "mask", .. } => ("--mask", self.mask.as_deref()),
                Error::Config {
                    name: "background", ..
                } => ("--background", self.background.as_deref()),
                _ => ("--roi", None),
            };
            match file {
                Some(f) => Error::bad_file(f, format!("{flag}: {}", scene_reason(e))).into(),
                None => config_error(flag, scene_reason(e)),
            }
        })
    }
}

/// What is vertical in the views of `dir` (`size`): from `--fov` and
/// `--elevation`, else from the `camera` of `dir`'s or its parent's
/// `manifest.json`, else the image vertical. Also says where from.
fn vertical_of(
    dir: &Path,
    opts: &ExtractOptions,
    size: (u32, u32),
) -> anyhow::Result<(Vertical, Option<String>)> {
    if let (Some(fov), Some(elevation)) = (opts.fov, opts.elevation) {
        let cam = TurntableCamera {
            width: size.0,
            height: size.1,
            projection: Projection::Perspective,
            fov_deg: fov,
            elevation_deg: elevation,
            ..Default::default()
        };
        cam.validate()?;
        return Ok((
            Vertical::from_camera(&cam, size.0, size.1),
            Some("--fov/--elevation".into()),
        ));
    }
    let abs = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    for d in [Some(abs.as_path()), abs.parent()].into_iter().flatten() {
        let m = d.join("manifest.json");
        if !m.is_file() {
            continue;
        }
        if let Some(cam) = scene::camera_of_manifest(&m, &io::read_text(&m)?)? {
            return Ok((
                Vertical::from_camera(&cam, size.0, size.1),
                Some(m.display().to_string()),
            ));
        }
    }
    Ok((Vertical::image(), None))
}

/// The reason of a scene error without its field name.
fn scene_reason(e: Error) -> String {
    match e {
        Error::Config { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// The images of an object folder, in order: from the manifest when given
/// (or found in the folder), else the image files in natural order.
pub fn list_images(dir: &Path, manifest: Option<&Path>) -> anyhow::Result<Vec<PathBuf>> {
    let meta = std::fs::metadata(dir).map_err(|e| Error::io(dir, e))?;
    if !meta.is_dir() {
        return Err(Error::bad_file(dir, "not a folder").into());
    }
    let found = folder::MANIFEST_NAMES
        .iter()
        .map(|n| dir.join(n))
        .find(|p| p.is_file());
    if let Some(m) = manifest.map(Path::to_path_buf).or(found) {
        let names = folder::parse_manifest(&m, &io::read_text(&m)?)?;
        let base = m
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| dir.to_path_buf());
        return Ok(names.iter().map(|n| base.join(n)).collect());
    }
    let entries = io::list_folder(dir)?;
    if entries.is_empty() {
        return Err(Error::bad_file(dir, "the folder is empty").into());
    }
    let files = io::list_files(dir)?;
    let images = folder::image_files(&files);
    if images.is_empty() {
        return Err(Error::bad_file(
            dir,
            "the folder holds no images (PNG, JPEG, BMP, TIFF, GIF, PNM)",
        )
        .into());
    }
    Ok(images)
}

fn progress(quiet: bool, total: u64, msg: String) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total);
    if let Ok(style) =
        ProgressStyle::with_template("{msg:>10} [{bar:40}] {pos}/{len} images ({eta})")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(msg);
    pb
}

/// Extracts the raw aspect data of one object folder.
pub fn extract_object(
    dir: &Path,
    opts: &ExtractOptions,
    quiet: bool,
) -> anyhow::Result<ExtractReport> {
    extract_object_with(dir, opts, quiet, None)
}

/// [`extract_object`], also making a PNG thumbnail `thumbnail_width`
/// pixels wide of every view when given (for the report).
pub fn extract_object_with(
    dir: &Path,
    opts: &ExtractOptions,
    quiet: bool,
    thumbnail_width: Option<u32>,
) -> anyhow::Result<ExtractReport> {
    let mut prep = opts.prepare()?;
    let images = list_images(dir, opts.manifest.as_deref())?;
    let object = match &opts.object {
        Some(o) => o.clone(),
        None => {
            folder::file_name(&std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf()))
        }
    };
    let object = if object.is_empty() {
        "object".to_string()
    } else {
        object
    };
    let skip = opts.skip_unreadable;

    // Pass 1: headers (sizes), in parallel; unreadable files fail or skip.
    let headers: Vec<Result<(u32, u32), Error>> = images
        .par_iter()
        .map(|p| io::read_bytes(p).and_then(|b| folder::image_dimensions(p, &b)))
        .collect();
    let mut size: Option<(u32, u32)> = None;
    for (p, h) in images.iter().zip(&headers) {
        match h {
            Ok(d) => match size {
                None => size = Some(*d),
                Some(s) if s != *d && !opts.resize => {
                    return Err(Error::bad_file(
                        p,
                        format!(
                            "image is {}×{} but the first image is {}×{} (use --resize to scale all images to the first one's size)",
                            d.0, d.1, s.0, s.1
                        ),
                    )
                    .into())
                }
                Some(_) => {}
            },
            Err(e) if !skip => return Err(clone_err(e).into()),
            Err(_) => {}
        }
    }
    let Some(size) = size else {
        return Err(Error::bad_file(dir, "no readable image in the folder").into());
    };
    opts.check_scene(&prep.scene, size)?;
    let (vertical, vertical_from) = vertical_of(dir, opts, size)?;
    prep.scene.vertical = vertical;

    // Pass 2: decode, resize, detect, in parallel.
    let pb = progress(quiet, images.len() as u64, object.clone());
    type Site = (Option<FeatureVector>, Option<Vec<u8>>);
    let sites: Vec<Result<Site, Error>> = images
        .par_iter()
        .zip(&headers)
        .map(|(p, h)| {
            let r = if h.is_err() {
                Ok((None, None))
            } else {
                io::read_bytes(p)
                    .and_then(|b| folder::decode_image(p, &b))
                    .and_then(|img| {
                        let img = if (img.width(), img.height()) != size {
                            img.resize_exact(size.0, size.1, image::imageops::FilterType::Triangle)
                        } else {
                            img
                        };
                        let (f, c, sc, b) =
                            (&prep.features, &prep.config, &prep.scene, prep.backend);
                        let v = if img.color().has_color() {
                            features::feature_vector_in_scene(&img.to_rgb8(), f, c, sc, b)
                        } else {
                            features::feature_vector_in_scene(&img.to_luma8(), f, c, sc, b)
                        }?;
                        let thumb = thumbnail_width.map(|w| ViewThumbnails::png_of(&img, w));
                        Ok((Some(v), thumb))
                    })
                    .or_else(|e| {
                        if skip && matches!(e, Error::BadFile { .. }) {
                            Ok((None, None))
                        } else {
                            Err(e)
                        }
                    })
            };
            pb.inc(1);
            r
        })
        .collect();
    pb.finish_and_clear();
    let mut out_sites = Vec::with_capacity(sites.len());
    let mut thumbs = Vec::with_capacity(sites.len());
    for s in sites {
        let (v, t) = s?;
        out_sites.push(v);
        thumbs.push(t);
    }
    let thumbnails = thumbnail_width.map(|_| thumbs);
    let skipped: Vec<String> = images
        .iter()
        .zip(&out_sites)
        .filter(|(_, s)| s.is_none())
        .map(|(p, _)| folder::file_name(p))
        .collect();
    if out_sites.iter().all(|s| s.is_none()) {
        return Err(Error::bad_file(dir, "no image of the folder could be read").into());
    }

    let truth = match &opts.truth {
        Some(t) => Some(load_truth(t, out_sites.len())?),
        None => None,
    };
    let names: Vec<String> = prep.features.iter().map(|f| f.name().to_string()).collect();
    let labels = RawAspectData {
        object,
        features: names,
        topology: Topology::Circle {
            sites: out_sites.len(),
        },
        sites: out_sites,
        truth,
        directions: None,
        source: Some(json!({
            "folder": dir.display().to_string(),
            "images": images.iter().map(|p| folder::file_name(p)).collect::<Vec<_>>(),
            "skipped": skipped,
            "size": [size.0, size.1],
            "extractor": {
                "backend": prep.backend.name(),
                "config": prep.config,
                "roi": prep.scene.roi.map(|r| [r.x, r.y, r.width, r.height]),
                "mask": opts.mask.as_ref().map(|p| p.display().to_string()),
                "background": opts.background.as_ref().map(|p| p.display().to_string()),
                "vertical_vanishing_point": vertical.vanishing_point,
                "camera_from": vertical_from,
            },
        })),
    };
    labels
        .validate()
        .map_err(Error::InvalidData)
        .context("the extracted raw aspect data is not valid")?;
    Ok(ExtractReport {
        labels,
        skipped,
        thumbnails,
    })
}

/// `aag::Error` is not `Clone`; rebuild the user-facing variants.
fn clone_err(e: &Error) -> Error {
    match e {
        Error::BadFile { path, reason } => Error::bad_file(path.clone(), reason.clone()),
        Error::Io { path, source } => Error::io(
            path.clone(),
            std::io::Error::new(source.kind(), source.to_string()),
        ),
        other => Error::bad_file(PathBuf::new(), other.to_string()),
    }
}

/// The `truth` of a labels file, checked against the number of views.
pub fn load_truth(path: &Path, n: usize) -> anyhow::Result<Vec<FeatureVector>> {
    let objs = io::load_labels(path)?;
    let t = objs
        .into_iter()
        .next()
        .and_then(|o| o.truth)
        .ok_or_else(|| Error::bad_file(path, "has no `truth`"))?;
    if t.len() != n {
        return Err(Error::bad_file(
            path,
            format!("has {} truth sites but the folder has {n} images", t.len()),
        )
        .into());
    }
    Ok(t)
}

/// Tells the user about a view count other than 200 and about skipped
/// files.
pub fn tell(report: &ExtractReport, quiet: bool) {
    if quiet {
        return;
    }
    let n = report.labels.sites.len();
    if n != EXPECTED_VIEWS {
        eprintln!(
            "note: {}: {n} views (a 200-step turntable gives {EXPECTED_VIEWS}); the sites are {n} equal steps of one turn",
            report.labels.object
        );
    }
    if !report.skipped.is_empty() {
        eprintln!(
            "note: {}: {} unreadable image(s) recorded as missing sites: {}",
            report.labels.object,
            report.skipped.len(),
            report.skipped.join(", ")
        );
    }
}

/// Runs `aag extract`.
pub fn run(args: ExtractArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    let mut inputs = list_images(&args.folder, args.opts.manifest.as_deref())?;
    inputs.extend(
        args.opts
            .manifest
            .iter()
            .chain(&args.opts.truth)
            .chain(&args.opts.config)
            .cloned(),
    );
    io::check_output_file(&args.out, &inputs)?;
    let report = extract_object(&args.folder, &args.opts, global.quiet)?;
    tell(&report, global.quiet);
    io::write_atomic(&args.out, report.labels.to_json().as_bytes())?;
    if !global.quiet {
        println!(
            "{}: {} sites ({} missing), features {} → {}",
            report.labels.object,
            report.labels.sites.len(),
            report.labels.missing(),
            report.labels.features.join(""),
            args.out.display()
        );
    }
    Ok(())
}
