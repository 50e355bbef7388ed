//! `aag extract`: a folder of turntable images of one object → a labels
//! file (raw aspect data), one site per image.

use std::path::{Path, PathBuf};

use aag::features::folder::{self, FolderConfig, FolderExtraction, SceneFiles};
use aag::features::scene::{Roi, SceneConfig};
use aag::features::{self, ExtractorConfig};
use aag::synth::{Projection, TurntableCamera};
use aag::{io, Error};
use anyhow::Context;

use super::args::BackendArg;
use super::args::{config_error, flag_error};
use super::progress::Bar;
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
    /// Long side of the working image, pixels: larger views (full-size
    /// photos) are decoded downscaled to it (JPEG in the DCT domain) and
    /// detected there, the detector's pixel lengths scaled by the long
    /// side / 320 as `aag tables --size` scales them (--roi, --mask and
    /// --background are then in working pixels); views at or below it are
    /// detected as they are. 0 = always full size; else 16..=16384.
    #[arg(long, value_name = "PX", default_value_t = folder::DEFAULT_WORK_SIZE, value_parser = work_size)]
    pub work_size: u32,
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

impl ExtractOptions {
    /// Parses features, backend, config and the scene into the library's
    /// [`FolderConfig`]; all bad values are rejected before any image of
    /// the folder is read.
    pub fn prepare(&self) -> anyhow::Result<FolderConfig> {
        let features = features::parse_features(self.features.as_deref().unwrap_or("hvc"))
            .map_err(|e| flag_error(e, &[("features", "--features")]))?;
        let backend = self.backend.backend()?;
        let extractor: ExtractorConfig = match &self.config {
            Some(p) => {
                let text = io::read_text(p)?;
                serde_json::from_str(&text)
                    .map_err(|e| Error::bad_file(p, format!("not a detector configuration: {e}")))?
            }
            None => ExtractorConfig::default(),
        };
        extractor.validate()?;
        let roi = match &self.roi {
            Some(r) => Some(
                r.parse::<Roi>()
                    .map_err(|e| config_error("--roi", scene_reason(e)))?,
            ),
            None => None,
        };
        let scene = SceneConfig {
            roi,
            mask: match &self.mask {
                Some(p) => Some(io::read_image(p).context("--mask")?.to_luma8()),
                None => None,
            },
            background: match &self.background {
                Some(p) => Some(io::read_image(p).context("--background")?.to_rgb8()),
                None => None,
            },
            camera: self.given_camera()?,
        };
        Ok(FolderConfig {
            features,
            backend,
            extractor,
            scene,
            scene_files: SceneFiles {
                mask: self.mask.clone(),
                background: self.background.clone(),
            },
            manifest: self.manifest.clone(),
            object: self.object.clone(),
            truth: self.truth.clone(),
            skip_unreadable: self.skip_unreadable,
            resize: self.resize,
            thumbnail_width: None,
            work_size: (self.work_size > 0).then_some(self.work_size),
        })
    }

    /// The library's error with the flag the user typed: a scene that does
    /// not fit the views names `--roi`/`--mask`/`--background` (and the
    /// file), mixed sizes name `--resize`.
    fn flag_error(&self, e: Error) -> anyhow::Error {
        match e {
            Error::Config { name, .. } if ["roi", "mask", "background"].contains(&name) => {
                let (flag, file) = match name {
                    "mask" => ("--mask", self.mask.as_deref()),
                    "background" => ("--background", self.background.as_deref()),
                    _ => ("--roi", None),
                };
                match file {
                    Some(f) => Error::bad_file(f, format!("{flag}: {}", scene_reason(e))).into(),
                    None => config_error(flag, scene_reason(e)),
                }
            }
            Error::BadFile { path, reason } if reason.contains(folder::RESIZE_HINT) => {
                let hint = "use --resize to scale all images to the first one's size";
                Error::bad_file(path, reason.replace(folder::RESIZE_HINT, hint)).into()
            }
            Error::InvalidData(e) => anyhow::Error::new(Error::InvalidData(e))
                .context("the extracted raw aspect data is not valid"),
            other => other.into(),
        }
    }
}

impl ExtractOptions {
    /// The camera of `--fov` and `--elevation` (a pinhole; its size is
    /// scaled to the views'), checked.
    fn given_camera(&self) -> anyhow::Result<Option<TurntableCamera>> {
        let (Some(fov), Some(elevation)) = (self.fov, self.elevation) else {
            return Ok(None);
        };
        let cam = TurntableCamera {
            projection: Projection::Perspective,
            fov_deg: fov,
            elevation_deg: elevation,
            ..Default::default()
        };
        cam.validate()?;
        Ok(Some(cam))
    }
}

/// The reason of a scene error without its field name.
/// The value parser of `--work-size`: 0 (off) or a side within 16..=16384.
fn work_size(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(0) => Ok(0),
        Ok(n) if (16..=folder::MAX_IMAGE_SIDE).contains(&n) => Ok(n),
        _ => Err(format!(
            "must be 0 (full size) or a whole number of pixels within 16..={}",
            folder::MAX_IMAGE_SIDE
        )),
    }
}

fn scene_reason(e: Error) -> String {
    match e {
        Error::Config { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// Extracts the raw aspect data of one object folder with `cfg` (from
/// [`ExtractOptions::prepare`]), drawing the bar, errors naming the flags.
pub fn extract_object(
    dir: &Path,
    opts: &ExtractOptions,
    cfg: &FolderConfig,
    quiet: bool,
) -> anyhow::Result<FolderExtraction> {
    let bar = Bar::new(quiet, "", 0, "images");
    let r = io::extract_folder(dir, cfg, &bar);
    bar.finish();
    r.map_err(|e| opts.flag_error(e))
}

/// Tells the user about a view count other than 200 and about skipped
/// files.
pub fn tell(report: &FolderExtraction, quiet: bool) {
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
    let mut inputs = io::list_images(&args.folder, args.opts.manifest.as_deref())?;
    inputs.extend(
        args.opts
            .manifest
            .iter()
            .chain(&args.opts.truth)
            .chain(&args.opts.config)
            .cloned(),
    );
    io::check_output_file(&args.out, &inputs)?;
    let cfg = args.opts.prepare()?;
    let report = extract_object(&args.folder, &args.opts, &cfg, global.quiet)?;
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
