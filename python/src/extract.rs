//! Feature extraction (paper IV-A) from NumPy images: one view → its
//! feature vector ⟨h v c r⟩, and a turntable sequence of views → raw
//! aspect data. The per-view work is the library's
//! `features::feature_vector_in_scene`.

use std::path::PathBuf;

use aag::features::scene::{Roi, SceneConfig};
use aag::features::{self, folder, Backend, ExtractorConfig, Feature};
use aag::labels::{FeatureVector, RawAspectData, Topology};
use image::{GrayImage, RgbImage};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::convert::{bad, config_from, image_array, Image8};
use crate::errors::{lift, Failure};
use crate::progress::PyProgress;
use crate::raw::{vectors, PyRaw};

/// A view as the detectors take it, owned.
pub enum View {
    /// Grey.
    Grey(GrayImage),
    /// Colour, RGB order.
    Rgb(RgbImage),
}

impl View {
    fn dimensions(&self) -> (u32, u32) {
        match self {
            View::Grey(g) => g.dimensions(),
            View::Rgb(c) => c.dimensions(),
        }
    }
}

/// `rgb` or `bgr` (OpenCV's order).
fn channel_order(py: Python<'_>, s: &str) -> PyResult<bool> {
    match s.to_ascii_lowercase().as_str() {
        "rgb" => Ok(false),
        "bgr" => Ok(true),
        _ => Err(bad(
            py,
            "channel_order",
            format!("`{s}` is not rgb or bgr (cv2.imread returns bgr)"),
        )),
    }
}

fn to_view(img: Image8, bgr: bool, field: &str) -> Result<View, Failure> {
    let Image8 {
        width,
        height,
        channels,
        mut pixels,
    } = img;
    let too_big = || Failure::bad(field, "image buffer does not match its shape");
    if channels == 1 {
        GrayImage::from_raw(width, height, pixels)
            .map(View::Grey)
            .ok_or_else(too_big)
    } else {
        if bgr {
            for p in pixels.chunks_exact_mut(3) {
                p.swap(0, 2);
            }
        }
        RgbImage::from_raw(width, height, pixels)
            .map(View::Rgb)
            .ok_or_else(too_big)
    }
}

/// Everything extraction needs besides the views, checked.
pub struct Prepared {
    features: Vec<Feature>,
    config: ExtractorConfig,
    scene: SceneConfig,
    backend: Backend,
}

#[allow(clippy::too_many_arguments)]
fn prepare(
    py: Python<'_>,
    features_s: &str,
    config: Option<&Bound<'_, PyAny>>,
    backend: &str,
    roi: Option<(u32, u32, u32, u32)>,
    mask: Option<&Bound<'_, PyAny>>,
    background: Option<&Bound<'_, PyAny>>,
    bgr: bool,
) -> PyResult<Prepared> {
    let features = lift(
        py,
        features::parse_features(features_s).map_err(|e| rename(e, "features")),
    )?;
    let backend: Backend = lift(
        py,
        backend.parse::<Backend>().map_err(|e| rename(e, "backend")),
    )?;
    if !backend.available() {
        return Err(bad(
            py,
            "backend",
            "this build has no OpenCV backend (the Python package is built with the pure-Rust one)",
        ));
    }
    let config: ExtractorConfig = config_from(py, config, "config", &[])?;
    lift(py, config.validate().map_err(Failure::from))?;
    let mut scene = SceneConfig {
        roi: roi.map(|(x, y, width, height)| Roi {
            x,
            y,
            width,
            height,
        }),
        ..SceneConfig::default()
    };
    if let Some(m) = mask.filter(|m| !m.is_none()) {
        let img = image_array(py, m, "mask")?;
        if img.channels != 1 {
            return Err(bad(
                py,
                "mask",
                "must be grey (H, W): zero pixels are background",
            ));
        }
        match lift(py, to_view(img, false, "mask"))? {
            View::Grey(g) => scene.mask = Some(g),
            View::Rgb(_) => return Err(bad(py, "mask", "must be grey (H, W)")),
        }
    }
    if let Some(b) = background.filter(|b| !b.is_none()) {
        let img = image_array(py, b, "background")?;
        scene.background = Some(match lift(py, to_view(img, bgr, "background"))? {
            View::Rgb(c) => c,
            View::Grey(g) => image::DynamicImage::ImageLuma8(g).to_rgb8(),
        });
    }
    Ok(Prepared {
        features,
        config,
        scene,
        backend,
    })
}

/// A library `Config` error renamed to the Python argument.
fn rename(e: aag::Error, name: &'static str) -> Failure {
    match e {
        aag::Error::Config { reason, .. } => Failure::bad(name, reason),
        other => Failure::from(other),
    }
}

fn detect(prep: &Prepared, view: &View, field: &str) -> Result<FeatureVector, Failure> {
    let (w, h) = view.dimensions();
    if !prep.scene.is_empty() {
        prep.scene.check(w, h).map_err(|e| match e {
            aag::Error::Config { name, reason } => {
                Failure::bad(format!("{name} (for {field})"), reason)
            }
            other => other.into(),
        })?;
    }
    let (f, c, s, b) = (&prep.features, &prep.config, &prep.scene, prep.backend);
    let v = match view {
        View::Grey(g) => features::feature_vector_in_scene(g, f, c, s, b),
        View::Rgb(rgb) => features::feature_vector_in_scene(rgb, f, c, s, b),
    };
    v.map_err(Failure::from)
}

/// The feature vector of one view: a uint8 NumPy image, grey `(H, W)` or
/// colour `(H, W, 3)` (`channel_order="bgr"` for `cv2.imread`'s order).
/// `features` is e.g. `"hvc"` (⟨h v c⟩) or `"hvr"`; `config` a dict of
/// `ExtractorConfig` (`detector`, `tuning`); `roi` `(x, y, w, h)`;
/// `mask` a grey image (zero = background); `background` an image of the
/// empty turntable. Returns an int64 array of the counts, in `features`
/// order.
#[pyfunction]
#[pyo3(signature = (image, features="hvc", *, channel_order="rgb", config=None, backend="rust", roi=None, mask=None, background=None))]
#[allow(clippy::too_many_arguments)]
pub fn extract_image<'py>(
    py: Python<'py>,
    image: &Bound<'py, PyAny>,
    features: &str,
    channel_order: &str,
    config: Option<&Bound<'py, PyAny>>,
    backend: &str,
    roi: Option<(i64, i64, i64, i64)>,
    mask: Option<&Bound<'py, PyAny>>,
    background: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let bgr = self::channel_order(py, channel_order)?;
    let roi = crate::convert::roi_arg(py, roi)?;
    let prep = prepare(py, features, config, backend, roi, mask, background, bgr)?;
    let img = image_array(py, image, "image")?;
    let view = lift(py, to_view(img, bgr, "image"))?;
    let v = lift(py, py.detach(|| detect(&prep, &view, "image")))?;
    Ok(PyArray1::from_vec(
        py,
        v.0.iter().map(|&x| x as i64).collect(),
    ))
}

/// The raw aspect data of one object from its turntable views in order
/// (one site per view): a sequence of uint8 images or one array
/// `(views, H, W)` / `(views, H, W, 3)`; all views of one size. Views are
/// analysed in parallel with the GIL released; `progress(done, total)` is
/// called after each view (from worker threads, holding the GIL).
/// `truth` is an optional `(views, features)` array of true vectors.
#[pyfunction]
#[pyo3(signature = (images, features="hvc", *, object="object", channel_order="rgb", config=None, backend="rust", roi=None, mask=None, background=None, truth=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn extract_images(
    py: Python<'_>,
    images: &Bound<'_, PyAny>,
    features: &str,
    object: &str,
    channel_order: &str,
    config: Option<&Bound<'_, PyAny>>,
    backend: &str,
    roi: Option<(i64, i64, i64, i64)>,
    mask: Option<&Bound<'_, PyAny>>,
    background: Option<&Bound<'_, PyAny>>,
    truth: Option<&Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRaw> {
    let bgr = self::channel_order(py, channel_order)?;
    let roi = crate::convert::roi_arg(py, roi)?;
    let prep = prepare(py, features, config, backend, roi, mask, background, bgr)?;
    let mut views = Vec::new();
    for (k, item) in images
        .try_iter()
        .map_err(|_| {
            bad(
                py,
                "images",
                "must be a sequence of images or an array of views",
            )
        })?
        .enumerate()
    {
        let field = format!("images[{k}]");
        let img = image_array(py, &item?, &field)?;
        views.push(lift(py, to_view(img, bgr, &field))?);
    }
    let Some(first) = views.first().map(View::dimensions) else {
        return Err(bad(py, "images", "no view given"));
    };
    for (k, v) in views.iter().enumerate() {
        if v.dimensions() != first {
            let d = v.dimensions();
            return Err(bad(
                py,
                &format!("images[{k}]"),
                format!(
                    "is {}×{} but images[0] is {}×{}: one turntable sequence has one size",
                    d.0, d.1, first.0, first.1
                ),
            ));
        }
    }
    let names: Vec<String> = prep.features.iter().map(|f| f.name().to_string()).collect();
    let truth = match truth.filter(|t| !t.is_none()) {
        Some(t) => {
            let t = vectors(py, t, "truth", names.len())?;
            if t.len() != views.len() {
                return Err(bad(
                    py,
                    "truth",
                    format!("has {} sites but there are {} views", t.len(), views.len()),
                ));
            }
            Some(t)
        }
        None => None,
    };
    let tick = PyProgress::new(progress.as_ref(), views.len() as u64);
    let sites = py.detach(|| {
        views
            .par_iter()
            .enumerate()
            .map(|(k, v)| {
                let r = detect(&prep, v, &format!("images[{k}]"));
                aag::progress::Progress::tick(&tick);
                r
            })
            .collect::<Result<Vec<_>, Failure>>()
    });
    if let Some(e) = tick.into_error() {
        return Err(e);
    }
    let sites = lift(py, sites)?;
    let raw = RawAspectData {
        object: object.to_string(),
        features: names,
        topology: Topology::Circle { sites: sites.len() },
        sites: sites.into_iter().map(Some).collect(),
        truth,
        directions: None,
        source: Some(serde_json::json!({
            "generator": "aag (Python) extract_images",
            "size": [first.0, first.1],
            "extractor": {
                "backend": prep.backend.name(),
                "config": prep.config,
                "roi": prep.scene.roi.map(|r| [r.x, r.y, r.width, r.height]),
            },
        })),
    };
    lift(py, PyRaw::new_checked(raw))
}

/// Reads an image file as the CLI's extraction reads it: a uint8 array,
/// `(H, W)` for a grey file and `(H, W, 3)` RGB for a colour one (any
/// format the `image` crate reads; size limits as `aag extract`).
#[pyfunction]
pub fn read_image<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let r = py.detach(|| {
        let bytes = aag::io::read_bytes(&path)?;
        let img = folder::decode_image(&path, &bytes)?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        Ok::<_, aag::Error>(if img.color().has_color() {
            (vec![h, w, 3], img.to_rgb8().into_raw())
        } else {
            (vec![h, w], img.to_luma8().into_raw())
        })
    });
    let (shape, data) = lift(py, r.map_err(Failure::from))?;
    Ok(PyArray1::from_vec(py, data).reshape(shape)?.into_any())
}

/// A mask or background argument: an array, or an image file (recorded in
/// the labels' `source`).
fn scene_image(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
    bgr: bool,
) -> PyResult<(View, Option<PathBuf>)> {
    if let Ok(path) = x.extract::<PathBuf>() {
        let r = aag::io::read_bytes(&path).and_then(|b| folder::decode_image(&path, &b));
        let img = lift(py, r.map_err(Failure::from))?;
        let view = if field == "mask" {
            View::Grey(img.to_luma8())
        } else {
            View::Rgb(img.to_rgb8())
        };
        return Ok((view, Some(path)));
    }
    let img = image_array(py, x, field)?;
    Ok((lift(py, to_view(img, bgr, field))?, None))
}

/// The raw aspect data of one object folder, as `aag extract FOLDER` makes
/// it (the library's `io::extract_folder`): the images of a manifest
/// (`manifest`, or `manifest.txt` / `images.txt` in the folder) or else
/// the folder's images in natural order (img_2 before img_10), decoded,
/// resized to the first one's size when `resize`, unreadable ones recorded
/// as missing views when `skip_unreadable`, and put through the detectors
/// in parallel with the GIL released. `truth` is a labels file whose
/// `truth` is copied in; `mask` and `background` are images (arrays, or
/// files). `progress(done, total)` is called after each image.
#[pyfunction]
#[pyo3(signature = (folder, features="hvc", *, object=None, manifest=None, truth=None, skip_unreadable=false, resize=false, config=None, backend="rust", roi=None, mask=None, background=None, channel_order="rgb", progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn extract_folder(
    py: Python<'_>,
    folder: PathBuf,
    features: &str,
    object: Option<String>,
    manifest: Option<PathBuf>,
    truth: Option<PathBuf>,
    skip_unreadable: bool,
    resize: bool,
    config: Option<&Bound<'_, PyAny>>,
    backend: &str,
    roi: Option<(i64, i64, i64, i64)>,
    mask: Option<&Bound<'_, PyAny>>,
    background: Option<&Bound<'_, PyAny>>,
    channel_order: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRaw> {
    let bgr = self::channel_order(py, channel_order)?;
    let roi = crate::convert::roi_arg(py, roi)?;
    let prep = prepare(py, features, config, backend, roi, None, None, bgr)?;
    let mut cfg = folder::FolderConfig::new(prep.features);
    cfg.backend = prep.backend;
    cfg.extractor = prep.config;
    cfg.scene = prep.scene;
    if let Some(m) = mask.filter(|m| !m.is_none()) {
        let (view, file) = scene_image(py, m, "mask", false)?;
        match view {
            View::Grey(g) => cfg.scene.mask = Some(g),
            View::Rgb(_) => {
                return Err(bad(
                    py,
                    "mask",
                    "must be grey (H, W): zero pixels are background",
                ))
            }
        }
        cfg.scene_files.mask = file;
    }
    if let Some(b) = background.filter(|b| !b.is_none()) {
        let (view, file) = scene_image(py, b, "background", bgr)?;
        cfg.scene.background = Some(match view {
            View::Rgb(c) => c,
            View::Grey(g) => image::DynamicImage::ImageLuma8(g).to_rgb8(),
        });
        cfg.scene_files.background = file;
    }
    cfg.manifest = manifest;
    cfg.object = object;
    cfg.truth = truth;
    cfg.skip_unreadable = skip_unreadable;
    cfg.resize = resize;
    let tick = PyProgress::new(progress.as_ref(), 0);
    let r = py.detach(|| aag::io::extract_folder(&folder, &cfg, &tick));
    if let Some(e) = tick.into_error() {
        return Err(e);
    }
    let out = lift(py, r.map_err(Failure::from))?;
    Ok(PyRaw { inner: out.labels })
}
