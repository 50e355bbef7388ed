//! Image-folder helpers as pure functions: which names are images, their
//! natural order (img_2 before img_10), manifests, decoding with size
//! limits, and the folder → raw-aspect-data pipeline ([`extract_images`]).
//! The file reads themselves are in [`crate::io`] ([`crate::io::extract_folder`]
//! lists a folder and passes its reader in).

use std::cmp::Ordering;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageReader, Limits};
use rayon::prelude::*;

use super::scene::SceneConfig;
use super::{Backend, ExtractorConfig, Feature};
use crate::error::{Error, Result};
use crate::labels::{FeatureVector, RawAspectData, Topology};
use crate::progress::Progress;

/// Largest accepted image side, pixels (a 50000×50000 header is refused
/// before any pixel memory is allocated).
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest decoder allocation, bytes.
pub const MAX_DECODE_BYTES: u64 = 1 << 30;
/// Default long side of the working image, pixels ([`FolderConfig::work_size`],
/// `aag extract/run --work-size`): twice the detectors' reference width
/// ([`crate::experiment::images::DETECTOR_REFERENCE_WIDTH`]), so 640×480
/// views and anything smaller are detected at their own size, as before,
/// and a 12-megapixel photo at 640×480.
pub const DEFAULT_WORK_SIZE: u32 = 640;
/// Names of the manifest files looked for in an image folder, in order.
pub const MANIFEST_NAMES: [&str; 2] = ["manifest.txt", "images.txt"];

/// Natural order of two names: runs of digits compare as numbers, the
/// rest as text (case-insensitively, then exactly).
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    fn chunks(s: &str) -> Vec<(bool, &str)> {
        let mut out = Vec::new();
        let mut start = 0;
        let bytes = s.as_bytes();
        for i in 1..=bytes.len() {
            if i == bytes.len() || bytes[i].is_ascii_digit() != bytes[start].is_ascii_digit() {
                out.push((bytes[start].is_ascii_digit(), &s[start..i]));
                start = i;
            }
        }
        out
    }
    if a.is_empty() || b.is_empty() {
        return a.cmp(b);
    }
    let (ca, cb) = (chunks(a), chunks(b));
    for ((da, sa), (db, sb)) in ca.iter().zip(&cb) {
        let o = if *da && *db {
            let ta = sa.trim_start_matches('0');
            let tb = sb.trim_start_matches('0');
            ta.len().cmp(&tb.len()).then_with(|| ta.cmp(tb))
        } else {
            sa.to_lowercase().cmp(&sb.to_lowercase())
        };
        if o != Ordering::Equal {
            return o;
        }
    }
    ca.len().cmp(&cb.len()).then_with(|| a.cmp(b))
}

/// True when the file name has an extension of a format the `image` crate
/// of this build reads.
pub fn is_image_name(path: &Path) -> bool {
    image::ImageFormat::from_path(path)
        .map(|f| f.reading_enabled())
        .unwrap_or(false)
}

/// The image files among `entries`, in natural order of their file names.
pub fn image_files(entries: &[PathBuf]) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = entries
        .iter()
        .filter(|p| is_image_name(p))
        .cloned()
        .collect();
    v.sort_by(|a, b| natural_cmp(&file_name(a), &file_name(b)));
    v
}

/// The file name of a path as text.
pub fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Parses a manifest: either a JSON array of file names, a JSON object with
/// an `images` array, or plain text with one name per line (blank lines
/// and lines starting with `#` are skipped). Names are relative to the
/// manifest's folder. `path` is only for the error message.
pub fn parse_manifest(path: &Path, text: &str) -> Result<Vec<String>> {
    let bad = |reason: String| Error::bad_file(path, reason);
    let trimmed = text.trim_start();
    let names: Vec<String> = if trimmed.starts_with('[') || trimmed.starts_with('{') {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
        let arr = match &v {
            serde_json::Value::Array(a) => a,
            serde_json::Value::Object(o) => o
                .get("images")
                .and_then(|x| x.as_array())
                .ok_or_else(|| bad("a JSON manifest needs an `images` array".into()))?,
            _ => return Err(bad("a JSON manifest is an array of names".into())),
        };
        arr.iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_str()
                    .map(str::to_string)
                    .ok_or_else(|| bad(format!("images[{i}] is not a file name")))
            })
            .collect::<Result<_>>()?
    } else {
        text.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(str::to_string)
            .collect()
    };
    if names.is_empty() {
        return Err(bad("the manifest lists no images".into()));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(bad(format!(
                "`{n}` is listed twice (each image is one turntable step)"
            )));
        }
        let p = Path::new(n);
        if p.is_absolute()
            || p.components()
                .any(|c| matches!(c, std::path::Component::ParentDir))
        {
            return Err(bad(format!("`{n}` must be a name inside the folder")));
        }
    }
    Ok(names)
}

/// Width and height from an image's header (no pixel decoding), with the
/// size limits checked. `path` names the file in errors.
pub fn image_dimensions(path: &Path, bytes: &[u8]) -> Result<(u32, u32)> {
    let reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::bad_file(path, format!("cannot read: {e}")))?;
    if reader.format().is_none() {
        return Err(Error::bad_file(path, "not an image in a known format"));
    }
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| Error::bad_file(path, format!("corrupt image header: {e}")))?;
    check_size(path, w, h)?;
    Ok((w, h))
}

fn check_size(path: &Path, w: u32, h: u32) -> Result<()> {
    if w == 0 || h == 0 {
        return Err(Error::bad_file(path, format!("empty image ({w}×{h})")));
    }
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(Error::bad_file(
            path,
            format!("image of {w}×{h} exceeds the limit of {MAX_IMAGE_SIDE} pixels a side"),
        ));
    }
    Ok(())
}

/// Decodes an image from its bytes (format from the content), refusing
/// empty, oversized or corrupt images. `path` names the file in errors.
pub fn decode_image(path: &Path, bytes: &[u8]) -> Result<DynamicImage> {
    let (w, h) = image_dimensions(path, bytes)?;
    let mut reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::bad_file(path, format!("cannot read: {e}")))?;
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| Error::bad_file(path, format!("corrupt image: {e}")))?;
    if (img.width(), img.height()) != (w, h) {
        return Err(Error::bad_file(
            path,
            "decoded size differs from the header",
        ));
    }
    Ok(img)
}

/// The working size of a view of `size` for the long-side limit `work`:
/// `size` itself when its long side is at most `work` (or without a
/// limit; views are never enlarged), else scaled so that its long side is
/// `work` (each side rounded, at least 1).
pub fn work_dimensions(size: (u32, u32), work: Option<u32>) -> (u32, u32) {
    let (w, h) = size;
    let long = w.max(h);
    match work {
        Some(n) if n >= 1 && long > n => {
            let side = |x: u32| ((x as f64 * n as f64 / long as f64).round() as u32).clamp(1, n);
            (side(w), side(h))
        }
        _ => size,
    }
}

/// Decodes an image straight to `target` (smaller than the image): a JPEG
/// by DCT-domain downscaled decoding (jpeg-decoder's `scale`: the smallest
/// of 1/8, 1/4, 1/2, 1 of the coded size that is at least `target`, so only
/// that many pixels are ever reconstructed), other formats whole; then
/// resized to exactly `target` with a triangle (bilinear, widened to the
/// scale: every source pixel counts) filter. Limits and errors as
/// [`decode_image`].
pub fn decode_image_at(path: &Path, bytes: &[u8], target: (u32, u32)) -> Result<DynamicImage> {
    let (w, h) = image_dimensions(path, bytes)?;
    let img = if image::guess_format(bytes).ok() == Some(image::ImageFormat::Jpeg) {
        match decode_jpeg_scaled(bytes, target) {
            Some(Ok(img)) => img,
            Some(Err(reason)) => {
                return Err(Error::bad_file(path, format!("corrupt image: {reason}")))
            }
            // A pixel format the scaled decoder does not convert (CMYK):
            // the full decode.
            None => decode_image(path, bytes)?,
        }
    } else {
        decode_image(path, bytes)?
    };
    if img.width() > w || img.height() > h {
        return Err(Error::bad_file(
            path,
            "decoded size differs from the header",
        ));
    }
    Ok(if (img.width(), img.height()) != target {
        img.resize_exact(target.0, target.1, image::imageops::FilterType::Triangle)
    } else {
        img
    })
}

/// A JPEG decoded at the smallest DCT scale at least `target`; `None` for
/// a pixel format other than grey or RGB.
fn decode_jpeg_scaled(
    bytes: &[u8],
    target: (u32, u32),
) -> Option<std::result::Result<DynamicImage, String>> {
    let mut dec = jpeg_decoder::Decoder::new(Cursor::new(bytes));
    dec.set_max_decoding_buffer_size(MAX_DECODE_BYTES as usize);
    let side = |x: u32| x.clamp(1, u16::MAX as u32) as u16;
    let (w, h) = match dec.scale(side(target.0), side(target.1)) {
        Ok(d) => d,
        Err(e) => return Some(Err(e.to_string())),
    };
    let format = dec.info().map(|i| i.pixel_format);
    if !matches!(
        format,
        Some(jpeg_decoder::PixelFormat::L8 | jpeg_decoder::PixelFormat::RGB24)
    ) {
        return None;
    }
    let pixels = match dec.decode() {
        Ok(p) => p,
        Err(e) => return Some(Err(e.to_string())),
    };
    let (w, h) = (u32::from(w), u32::from(h));
    let img = match format {
        Some(jpeg_decoder::PixelFormat::L8) => {
            image::GrayImage::from_raw(w, h, pixels).map(DynamicImage::ImageLuma8)
        }
        _ => image::RgbImage::from_raw(w, h, pixels).map(DynamicImage::ImageRgb8),
    };
    Some(img.ok_or_else(|| "decoded data shorter than the image".to_string()))
}

/// Everything extraction of one image folder needs besides the images:
/// the options of `aag extract`, as plain data.
#[derive(Debug, Clone)]
pub struct FolderConfig {
    /// The features, in order.
    pub features: Vec<Feature>,
    /// Detector implementation.
    pub backend: Backend,
    /// Detector configuration.
    pub extractor: ExtractorConfig,
    /// ROI, mask and empty-turntable image, applied before either backend.
    pub scene: SceneConfig,
    /// The files `scene.mask` and `scene.background` were read from, as
    /// recorded in the labels' `source` (no file is read from them here).
    pub scene_files: SceneFiles,
    /// The image list (one name a line, or a JSON array); else
    /// `manifest.txt` / `images.txt` in the folder, else the folder's
    /// images in natural order.
    pub manifest: Option<PathBuf>,
    /// Object name; else the folder's name.
    pub object: Option<String>,
    /// A labels file whose `truth` is copied into the output.
    pub truth: Option<PathBuf>,
    /// Record an unreadable or corrupt image as a missing site instead of
    /// failing.
    pub skip_unreadable: bool,
    /// Resize every image to the first one's size (else mixed sizes are an
    /// error).
    pub resize: bool,
    /// Also make a PNG thumbnail this many pixels wide of every view.
    pub thumbnail_width: Option<u32>,
    /// Long side of the working image, pixels: views whose long side is
    /// larger are decoded downscaled ([`decode_image_at`]) and detected at
    /// [`work_dimensions`], with the detector's pixel lengths scaled by
    /// (working long side) / [`crate::experiment::images::DETECTOR_REFERENCE_WIDTH`]
    /// as `aag tables --size` scales them (`scaled_detector`), and the
    /// scene's ROI, mask and background are in working pixels. Views at or
    /// below it are detected at their own size with the configuration as
    /// given. `None`: always the full size.
    pub work_size: Option<u32>,
}

impl FolderConfig {
    /// The defaults of `aag extract` for `features`: the pure-Rust
    /// backend, default detectors, no scene, no manifest or truth.
    pub fn new(features: Vec<Feature>) -> Self {
        FolderConfig {
            features,
            backend: Backend::Rust,
            extractor: ExtractorConfig::default(),
            scene: SceneConfig::default(),
            scene_files: SceneFiles::default(),
            manifest: None,
            object: None,
            truth: None,
            skip_unreadable: false,
            resize: false,
            thumbnail_width: None,
            work_size: Some(DEFAULT_WORK_SIZE),
        }
    }

    /// The working size of views of `size` and the configuration they are
    /// detected with there (`self` unchanged at full size; the detector's
    /// pixel lengths scaled when downscaled, see [`FolderConfig::work_size`]).
    pub fn at_work_size(&self, size: (u32, u32)) -> ((u32, u32), FolderConfig) {
        let work = work_dimensions(size, self.work_size);
        let mut cfg = self.clone();
        if work != size {
            let long = work.0.max(work.1) as f64;
            cfg.extractor.detector = crate::experiment::images::scaled_detector(
                &self.extractor.detector,
                long / crate::experiment::images::DETECTOR_REFERENCE_WIDTH as f64,
            );
        }
        (work, cfg)
    }
}

/// Where a [`SceneConfig`]'s images came from (recorded, never read here).
#[derive(Debug, Clone, Default)]
pub struct SceneFiles {
    /// The mask image's file.
    pub mask: Option<PathBuf>,
    /// The empty-turntable image's file.
    pub background: Option<PathBuf>,
}

/// What extracting a folder produced.
#[derive(Debug, Clone)]
pub struct FolderExtraction {
    /// The raw aspect data, one site per image.
    pub labels: RawAspectData,
    /// File names recorded as missing sites (with `skip_unreadable`).
    pub skipped: Vec<String>,
    /// A PNG thumbnail per site, when `thumbnail_width` was given.
    pub thumbnails: Option<Vec<Option<Vec<u8>>>>,
}

/// The images of one object, read by the caller's loader: the pipeline's
/// input without any file-system access ([`crate::io::extract_folder`]
/// fills it from a folder).
pub struct FolderImages<'a> {
    /// The folder, as recorded in the labels' `source` and named in errors.
    pub folder: &'a Path,
    /// The object's name.
    pub object: String,
    /// The image files, in turntable order.
    pub images: &'a [PathBuf],
    /// The bytes of one image file.
    pub read: &'a (dyn Fn(&Path) -> Result<Vec<u8>> + Sync),
    /// The truth file and its feature vectors, when given.
    pub truth: Option<(&'a Path, Vec<FeatureVector>)>,
}

/// The folder → raw-aspect-data pipeline: headers (sizes) of every image,
/// then decode, resize, detect, in parallel; one [`Progress::tick`] per
/// image after a [`Progress::start`] named by the object. Errors name the
/// file; a scene that does not fit the views is the [`Error::Config`] of
/// [`SceneConfig::check`] (`roi`, `mask` or `background`).
pub fn extract_images(
    input: FolderImages<'_>,
    cfg: &FolderConfig,
    progress: &dyn Progress,
) -> Result<FolderExtraction> {
    let FolderImages {
        folder,
        object,
        images,
        read,
        truth,
    } = input;
    let skip = cfg.skip_unreadable;
    let headers: Vec<Result<(u32, u32)>> = images
        .par_iter()
        .map(|p| read(p).and_then(|b| image_dimensions(p, &b)))
        .collect();
    let full = common_size(folder, images, &headers, cfg)?;
    // Views are detected at the working size, with the configuration for
    // it; decoded one per worker at a time (rayon's map streams: each
    // worker holds one image's bytes and pixels, only the feature vectors
    // are collected), so memory does not grow with the folder.
    let (size, work_cfg) = cfg.at_work_size(full);
    let cfg = &work_cfg;
    cfg.scene.check(size.0, size.1)?;

    progress.start(&object, images.len() as u64);
    let sites: Vec<Result<Site>> = images
        .par_iter()
        .zip(&headers)
        .map(|(p, h)| {
            let r = if h.is_err() {
                Ok((None, None))
            } else {
                read(p)
                    .and_then(|b| extract_one(p, &b, full, size, cfg))
                    .or_else(|e| {
                        if skip && matches!(e, Error::BadFile { .. }) {
                            Ok((None, None))
                        } else {
                            Err(e)
                        }
                    })
            };
            progress.tick();
            r
        })
        .collect();
    let mut out_sites = Vec::with_capacity(sites.len());
    let mut thumbs = Vec::with_capacity(sites.len());
    for s in sites {
        let (v, t) = s?;
        out_sites.push(v);
        thumbs.push(t);
    }
    let thumbnails = cfg.thumbnail_width.map(|_| thumbs);
    let skipped: Vec<String> = images
        .iter()
        .zip(&out_sites)
        .filter(|(_, s)| s.is_none())
        .map(|(p, _)| file_name(p))
        .collect();
    if out_sites.iter().all(|s| s.is_none()) {
        return Err(Error::bad_file(
            folder,
            "no image of the folder could be read",
        ));
    }
    let truth = match truth {
        Some((path, t)) if t.len() != out_sites.len() => {
            return Err(Error::bad_file(
                path,
                format!(
                    "has {} truth sites but the folder has {} images",
                    t.len(),
                    out_sites.len()
                ),
            ))
        }
        Some((_, t)) => Some(t),
        None => None,
    };
    let labels = RawAspectData {
        object,
        features: cfg.features.iter().map(|f| f.name().to_string()).collect(),
        topology: Topology::Circle {
            sites: out_sites.len(),
        },
        sites: out_sites,
        truth,
        directions: None,
        source: Some(source_record(folder, images, &skipped, full, size, cfg)),
    };
    labels.validate().map_err(Error::InvalidData)?;
    Ok(FolderExtraction {
        labels,
        skipped,
        thumbnails,
    })
}

/// One site's feature vector (None: skipped) and thumbnail.
type Site = (Option<FeatureVector>, Option<Vec<u8>>);

/// The views' common size: the first readable image's; another size is an
/// error unless `resize`; an unreadable file is an error unless
/// `skip_unreadable`.
fn common_size(
    folder: &Path,
    images: &[PathBuf],
    headers: &[Result<(u32, u32)>],
    cfg: &FolderConfig,
) -> Result<(u32, u32)> {
    let mut size: Option<(u32, u32)> = None;
    for (p, h) in images.iter().zip(headers) {
        match h {
            Ok(d) => match size {
                None => size = Some(*d),
                Some(s) if s != *d && !cfg.resize => {
                    return Err(Error::bad_file(
                        p,
                        format!(
                            "image is {}×{} but the first image is {}×{} ({RESIZE_HINT})",
                            d.0, d.1, s.0, s.1
                        ),
                    ))
                }
                Some(_) => {}
            },
            Err(e) if !cfg.skip_unreadable => return Err(clone_err(e)),
            Err(_) => {}
        }
    }
    size.ok_or_else(|| Error::bad_file(folder, "no readable image in the folder"))
}

/// The end of the mixed-sizes error, naming the `resize` field (the CLI
/// names its flag instead).
pub const RESIZE_HINT: &str = "set `resize` to scale all images to the first one's size";

/// Decodes, resizes and detects one image: the folder's views are `full`,
/// detected at `size` (downscaled on decoding when smaller).
fn extract_one(
    p: &Path,
    bytes: &[u8],
    full: (u32, u32),
    size: (u32, u32),
    cfg: &FolderConfig,
) -> Result<Site> {
    let img = if size != full {
        decode_image_at(p, bytes, size)?
    } else {
        decode_image(p, bytes)?
    };
    let img = if (img.width(), img.height()) != size {
        img.resize_exact(size.0, size.1, image::imageops::FilterType::Triangle)
    } else {
        img
    };
    let (f, c, sc, b) = (&cfg.features, &cfg.extractor, &cfg.scene, cfg.backend);
    let v = if img.color().has_color() {
        super::feature_vector_in_scene(&img.to_rgb8(), f, c, sc, b)
    } else {
        super::feature_vector_in_scene(&img.to_luma8(), f, c, sc, b)
    }?;
    let thumb = cfg
        .thumbnail_width
        .map(|w| crate::report::model::ViewThumbnails::png_of(&img, w));
    Ok((Some(v), thumb))
}

/// The labels' `source`: where the data came from and how it was extracted.
fn source_record(
    folder: &Path,
    images: &[PathBuf],
    skipped: &[String],
    size: (u32, u32),
    work: (u32, u32),
    cfg: &FolderConfig,
) -> serde_json::Value {
    let mut v = serde_json::json!({
        "folder": folder.display().to_string(),
        "images": images.iter().map(|p| file_name(p)).collect::<Vec<_>>(),
        "skipped": skipped,
        "size": [size.0, size.1],
        "extractor": {
            "backend": cfg.backend.name(),
            "config": cfg.extractor,
            "roi": cfg.scene.roi.map(|r| [r.x, r.y, r.width, r.height]),
            "camera": cfg.scene.camera,
            "mask": cfg.scene_files.mask.as_ref().map(|p| p.display().to_string()),
            "background": cfg.scene_files.background.as_ref().map(|p| p.display().to_string()),
        },
    });
    // Recorded only when the views were downscaled (the extractor's
    // `config` above is then the scaled one they were detected with).
    if work != size {
        v["work_size"] = serde_json::json!([work.0, work.1]);
    }
    v
}

/// `Error` is not `Clone`; rebuild the user-facing variants.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order_puts_img_2_before_img_10() {
        let mut v = vec![
            "img_10.png",
            "img_2.png",
            "img_1.png",
            "IMG_3.png",
            "img_010.png",
        ];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(
            v,
            [
                "img_1.png",
                "img_2.png",
                "IMG_3.png",
                "img_010.png",
                "img_10.png"
            ]
        );
    }

    #[test]
    fn only_image_names_are_kept() {
        let e: Vec<PathBuf> = ["b_10.jpg", "b_9.PNG", "truth.json", "notes.txt", "c.tiff"]
            .iter()
            .map(PathBuf::from)
            .collect();
        let got: Vec<String> = image_files(&e).iter().map(|p| file_name(p)).collect();
        assert_eq!(got, ["b_9.PNG", "b_10.jpg", "c.tiff"]);
    }

    #[test]
    fn manifests_parse_in_three_forms() {
        let p = Path::new("m");
        assert_eq!(
            parse_manifest(p, "# views\na.png\n\nb.png\n").unwrap(),
            ["a.png", "b.png"]
        );
        assert_eq!(
            parse_manifest(p, r#"["x.png","y.png"]"#).unwrap(),
            ["x.png", "y.png"]
        );
        assert_eq!(
            parse_manifest(p, r#"{"images":["z.png"]}"#).unwrap(),
            ["z.png"]
        );
        assert!(parse_manifest(p, "").is_err());
        assert!(parse_manifest(p, "../escape.png").is_err());
        assert!(parse_manifest(p, r#"{"images":[3]}"#).is_err());
        let dup = parse_manifest(p, "a.png\nb.png\na.png\n").unwrap_err();
        assert!(dup.to_string().contains("`a.png` is listed twice"), "{dup}");
    }

    #[test]
    fn text_named_png_is_refused() {
        let e = decode_image(Path::new("t.png"), b"hello, I am text").unwrap_err();
        assert!(e.to_string().contains("t.png"), "{e}");
    }

    fn png(w: u32, h: u32) -> Vec<u8> {
        let img = image::GrayImage::from_fn(w, h, |x, y| {
            let inside = x > w / 4 && x < 3 * w / 4 && y > h / 4 && y < 3 * h / 4;
            image::Luma([if inside { 40 } else { 220 }])
        });
        let mut out = Vec::new();
        DynamicImage::ImageLuma8(img)
            .write_to(&mut Cursor::new(&mut out), image::ImageFormat::Png)
            .unwrap();
        out
    }

    fn run(
        files: &[(&str, Vec<u8>)],
        cfg: &FolderConfig,
        ticks: &std::sync::atomic::AtomicU64,
    ) -> Result<FolderExtraction> {
        let images: Vec<PathBuf> = files.iter().map(|(n, _)| PathBuf::from(n)).collect();
        let read = |p: &Path| {
            files
                .iter()
                .find(|(n, _)| Path::new(n) == p)
                .map(|(_, b)| b.clone())
                .ok_or_else(|| Error::bad_file(p, "absent"))
        };
        let tick = || {
            ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        let input = FolderImages {
            folder: Path::new("obj"),
            object: "obj".into(),
            images: &images,
            read: &read,
            truth: None,
        };
        extract_images(input, cfg, &tick)
    }

    #[test]
    fn extract_images_reads_through_the_loader_and_ticks_once_per_image() {
        let ticks = std::sync::atomic::AtomicU64::new(0);
        let cfg = FolderConfig::new(vec![Feature::H, Feature::V]);
        let files = [
            ("a.png", png(80, 60)),
            ("b.png", png(80, 60)),
            ("c.png", b"not an image".to_vec()),
        ];
        let e = run(&files, &cfg, &ticks).unwrap_err();
        assert!(e.to_string().contains("c.png"), "{e}");
        let skip = FolderConfig {
            skip_unreadable: true,
            ..cfg.clone()
        };
        let out = run(&files, &skip, &ticks).unwrap();
        assert_eq!(ticks.load(std::sync::atomic::Ordering::Relaxed), 3);
        assert_eq!(out.labels.sites.len(), 3);
        assert_eq!(out.labels.sites[0], out.labels.sites[1]);
        assert!(out.labels.sites[0].is_some() && out.labels.sites[2].is_none());
        assert_eq!(out.skipped, ["c.png"]);
        assert!(out.thumbnails.is_none());

        let mixed = [("a.png", png(80, 60)), ("b.png", png(40, 30))];
        let e = run(&mixed, &cfg, &ticks).unwrap_err().to_string();
        assert!(e.contains("b.png") && e.contains(RESIZE_HINT), "{e}");
        let resize = FolderConfig {
            resize: true,
            thumbnail_width: Some(16),
            ..cfg
        };
        let out = run(&mixed, &resize, &ticks).unwrap();
        assert_eq!(out.thumbnails.map(|t| t.iter().flatten().count()), Some(2));
    }
}
