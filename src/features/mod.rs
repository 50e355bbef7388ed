//! Image → feature vector (paper, Section IV-A): the number of horizontal
//! lines ⟨h⟩, vertical lines ⟨v⟩, circles ⟨c⟩ and non-background segmented
//! regions ⟨r⟩ of one view, by Hough-transform line and circle detectors and
//! sequential labelling of a thresholded gradient image.
//!
//! - [`config`]: the tolerances shared with the renderer's ground truth
//!   (owned by the synth stage; what is counted).
//! - [`tuning`]: the detectors' own thresholds (how it is found).
//! - [`edges`]: grey conversion, smoothing, Sobel gradients, Canny.
//! - [`lines`], [`circles`], [`regions`]: the three detectors of the
//!   pure-Rust backend.
//! - `opencv` (cargo feature `opencv`): the same detectors on OpenCV.
//! - [`scene`]: what is known of the scene (ROI, mask, empty turntable).
//! - [`folder`]: image-folder helpers (natural order, manifests, decoding
//!   with limits) as pure functions; the file reads are in [`crate::io`].
//!
//! Everything here is a plain, deterministic function of the image and the
//! configuration; no file system access.

pub mod circles;
pub mod config;
pub mod edges;
pub mod folder;
pub mod graph;
pub mod lines;
#[cfg(feature = "opencv")]
pub mod opencv;
pub mod regions;
pub mod rendered;
pub mod scene;
pub mod tuning;

use image::{GrayImage, RgbImage};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::labels::FeatureVector;
use config::DetectorConfig;
use scene::SceneConfig;
use tuning::DetectorTuning;

/// One feature of a class-candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Feature {
    /// ⟨h⟩: number of horizontal lines.
    H,
    /// ⟨v⟩: number of vertical lines.
    V,
    /// ⟨c⟩: number of circles.
    C,
    /// ⟨r⟩: number of non-background segmented regions.
    R,
}

impl Feature {
    /// The feature's name in labels files (`h`, `v`, `c`, `r`).
    pub fn name(&self) -> &'static str {
        match self {
            Feature::H => "h",
            Feature::V => "v",
            Feature::C => "c",
            Feature::R => "r",
        }
    }
}

/// Parses a feature list: `hvc`, `hvr`, `h,v,c,r` (letters, optionally
/// separated by commas or spaces). Each feature at most once, at least one.
pub fn parse_features(s: &str) -> Result<Vec<Feature>> {
    let bad = |reason: String| Error::Config {
        name: "features",
        reason,
    };
    let mut out = Vec::new();
    for ch in s.chars().filter(|c| !matches!(c, ',' | ' ')) {
        let f = match ch.to_ascii_lowercase() {
            'h' => Feature::H,
            'v' => Feature::V,
            'c' => Feature::C,
            'r' => Feature::R,
            other => return Err(bad(format!("`{other}` in `{s}` is not one of h, v, c, r"))),
        };
        if out.contains(&f) {
            return Err(bad(format!("`{}` appears twice in `{s}`", f.name())));
        }
        out.push(f);
    }
    if out.is_empty() {
        return Err(bad("no feature given (e.g. hvc, hvr, h,v,c,r)".into()));
    }
    Ok(out)
}

/// Which implementation of the detectors runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// image + imageproc + our own circle Hough transform (always built).
    #[default]
    Rust,
    /// OpenCV's imgproc (cargo feature `opencv`).
    OpenCv,
}

impl std::str::FromStr for Backend {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "rust" => Ok(Backend::Rust),
            "opencv" => Ok(Backend::OpenCv),
            _ => Err(Error::Config {
                name: "backend",
                reason: format!("`{s}` is not one of rust, opencv"),
            }),
        }
    }
}

impl Backend {
    /// `rust` or `opencv`.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Rust => "rust",
            Backend::OpenCv => "opencv",
        }
    }

    /// True when this build can run the backend.
    pub fn available(&self) -> bool {
        match self {
            Backend::Rust => true,
            Backend::OpenCv => cfg!(feature = "opencv"),
        }
    }
}

/// The whole configuration of feature extraction: what counts (shared
/// with the ground truth) and how it is found.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExtractorConfig {
    /// Tolerances shared with the renderer's ground truth.
    pub detector: DetectorConfig,
    /// The detectors' own thresholds.
    pub tuning: DetectorTuning,
}

impl ExtractorConfig {
    /// Checks both parts.
    pub fn validate(&self) -> Result<()> {
        self.detector.validate()?;
        self.tuning.validate()
    }
}

/// All four counts of one view (each detector run only when asked for).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct FeatureCounts {
    /// ⟨h⟩.
    pub h: u32,
    /// ⟨v⟩.
    pub v: u32,
    /// ⟨c⟩.
    pub c: u32,
    /// ⟨r⟩.
    pub r: u32,
}

impl FeatureCounts {
    /// The feature vector in the order of `features`.
    pub fn vector(&self, features: &[Feature]) -> FeatureVector {
        FeatureVector(
            features
                .iter()
                .map(|f| match f {
                    Feature::H => self.h,
                    Feature::V => self.v,
                    Feature::C => self.c,
                    Feature::R => self.r,
                })
                .collect(),
        )
    }
}

/// Smallest image side the detectors analyse; smaller images have no
/// features (every count 0).
pub const MIN_IMAGE_SIDE: u32 = 8;

/// One view as the detectors take it: grey, or colour (8 bits a channel).
#[derive(Debug, Clone, Copy)]
pub enum ViewImage<'a> {
    /// A grey view.
    Grey(&'a GrayImage),
    /// A colour view.
    Rgb(&'a RgbImage),
}

impl<'a> From<&'a GrayImage> for ViewImage<'a> {
    fn from(g: &'a GrayImage) -> Self {
        ViewImage::Grey(g)
    }
}

impl<'a> From<&'a RgbImage> for ViewImage<'a> {
    fn from(c: &'a RgbImage) -> Self {
        ViewImage::Rgb(c)
    }
}

impl ViewImage<'_> {
    /// Width and height.
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            ViewImage::Grey(g) => g.dimensions(),
            ViewImage::Rgb(c) => c.dimensions(),
        }
    }

    /// The planes the detectors read ([`scene::view_planes`]).
    pub fn planes(&self, t: &DetectorTuning) -> Vec<GrayImage> {
        match self {
            ViewImage::Grey(g) => vec![(*g).clone()],
            ViewImage::Rgb(c) => scene::view_planes(c, t.colour),
        }
    }
}

/// Runs the detectors asked for on one view with the pure-Rust backend
/// (the whole view, nothing known of the scene).
pub fn detect_rust<'a>(
    img: impl Into<ViewImage<'a>>,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> FeatureCounts {
    let planes = img.into().planes(&cfg.tuning);
    detect_planes_rust(&planes, None, &lines::Vertical::image(), features, cfg)
}

/// `edge` without the edges that the region classification puts wholly in
/// the background (`regions::background_pixels`: the floor's grain, the
/// edges of cast shadows on it; a silhouette keeps its edges). What the
/// lines and circles read when `line_ignore_floor_edges` /
/// `circle_ignore_floor_edges` are on (colour views), in both backends.
pub fn floor_free_edges(
    edge: &GrayImage,
    grad: &edges::Gradient,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> GrayImage {
    let mut e = floor_free_edges_each(edge, grad, planes, known_background, &[t]);
    e.pop().unwrap_or_else(|| edge.clone())
}

/// [`floor_free_edges`] with each of `tunings`; the region classification
/// is shared where they differ only in the cast-shadow rule
/// (`regions::background_pixels_each`), so the circles' and the lines'
/// floors of a colour view cost about one classification.
pub fn floor_free_edges_each(
    edge: &GrayImage,
    grad: &edges::Gradient,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    tunings: &[&DetectorTuning],
) -> Vec<GrayImage> {
    let Some(first) = tunings.first() else {
        return Vec::new();
    };
    let edges_of = |t: &DetectorTuning| Some(edge).filter(|_| t.region_edges);
    let masks = if tunings.iter().all(|t| t.region_edges == first.region_edges) {
        regions::background_pixels_each(grad, edges_of(first), planes, known_background, tunings)
    } else {
        tunings
            .iter()
            .map(|&t| regions::background_pixels(grad, edges_of(t), planes, known_background, t))
            .collect()
    };
    masks
        .iter()
        .map(|bg| {
            let mut e = edge.clone();
            scene::clear_background_edges(&mut e, bg);
            e
        })
        .collect()
}

/// The tuning whose region classification gives the floor the lines
/// ignore: `t` itself with `line_floor_shadows`, else `t` without the
/// cast-shadow rule (`shadow_min_ratio` 1).
pub fn line_floor_tuning(t: &DetectorTuning) -> DetectorTuning {
    let mut lt = t.clone();
    if !t.line_floor_shadows {
        lt.shadow_min_ratio = 1.0;
    }
    lt
}

/// The pure-Rust detectors on the planes of a view (one: grey; three:
/// colour), with the pixels known to be background (row-major, or none)
/// and what is vertical at each pixel (v is counted about it).
pub fn detect_planes_rust(
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    vertical: &lines::Vertical,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> FeatureCounts {
    let mut out = FeatureCounts::default();
    let Some((w, h)) = planes.first().map(|p| p.dimensions()) else {
        return out;
    };
    if w < MIN_IMAGE_SIDE || h < MIN_IMAGE_SIDE {
        return out;
    }
    let want = |f: Feature| features.contains(&f);
    let region_edges = want(Feature::R) && cfg.tuning.region_edges;
    let needs_edges = want(Feature::H) || want(Feature::V) || want(Feature::C) || region_edges;
    let t = &cfg.tuning;
    // The grey and chromaticity planes, made once for both gradients (a
    // blank plane when the planes disagree in size: no gradient, no edge).
    let gp = if planes.iter().all(|p| p.dimensions() == (w, h)) {
        edges::gradient_planes(planes, t.colour_gradient_weight)
    } else {
        vec![(GrayImage::new(w, h), 1.0)]
    };
    let grad = edges::smoothed_gradient_of(&gp, t.smoothing_sigma);
    let mut canny = None;
    if needs_edges {
        let edge = canny.insert(edges::canny_reusing(&gp, &grad, t.smoothing_sigma, t));
        if let Some(k) = known_background {
            scene::clear_background_edges(edge, k);
        }
        let lines_wanted = want(Feature::H) || want(Feature::V);
        let colour = planes.len() == 3;
        // The edges the region classification puts wholly in the
        // background (the floor's grain, shadow edges), for the circles
        // and (with or without the shadows) the lines that ignore them.
        // Both floors from one classification where both are wanted.
        let circle_wants = colour && want(Feature::C) && t.circle_ignore_floor_edges;
        let line_wants = lines_wanted
            && colour
            && t.line_ignore_floor_edges
            && !(t.line_floor_shadows && circle_wants);
        let lt = line_floor_tuning(t);
        let wanted: Vec<&DetectorTuning> = [(circle_wants, t), (line_wants, &lt)]
            .into_iter()
            .filter_map(|(w, t)| w.then_some(t))
            .collect();
        let mut floors =
            floor_free_edges_each(edge, &grad, planes, known_background, &wanted).into_iter();
        let circle_floor = circle_wants.then(|| floors.next()).flatten();
        let own_line_floor = line_wants.then(|| floors.next()).flatten();
        if lines_wanted {
            let line_floor = if !(colour && t.line_ignore_floor_edges) {
                None
            } else if t.line_floor_shadows && circle_floor.is_some() {
                circle_floor.clone()
            } else {
                own_line_floor
            };
            let line_edges = line_floor.as_ref().unwrap_or(edge);
            let (h, v) = lines::count_hv_in(line_edges, &grad, planes, vertical, &cfg.detector, t);
            out.h = h;
            out.v = v;
        }
        if want(Feature::C) {
            let circle_edges = circle_floor.as_ref().unwrap_or(edge);
            out.c = circles::detect(circle_edges, &grad, &cfg.detector, &cfg.tuning).len() as u32;
        }
    }
    if want(Feature::R) {
        let edge = canny.as_ref().filter(|_| region_edges);
        out.r = regions::count_view(
            &grad,
            edge,
            planes,
            known_background,
            &cfg.detector,
            &cfg.tuning,
        );
    }
    out
}

/// Runs the detectors with the chosen backend on the whole view. An error
/// only when the backend is not built in (or OpenCV itself fails).
pub fn detect<'a>(
    img: impl Into<ViewImage<'a>>,
    features: &[Feature],
    cfg: &ExtractorConfig,
    backend: Backend,
) -> Result<FeatureCounts> {
    detect_in_scene(img, features, cfg, &SceneConfig::default(), backend)
}

/// Runs the detectors with the chosen backend on a view of a known scene:
/// the ROI cut, the mask and the empty turntable applied
/// ([`SceneConfig::apply`]; a scene that does not fit the view is an
/// error naming its field).
pub fn detect_in_scene<'a>(
    img: impl Into<ViewImage<'a>>,
    features: &[Feature],
    cfg: &ExtractorConfig,
    scene: &SceneConfig,
    backend: Backend,
) -> Result<FeatureCounts> {
    let img = img.into();
    let (w, h) = img.dimensions();
    if !scene.is_empty() {
        scene.check(w, h)?;
    }
    let (planes, known) = scene.apply(img.planes(&cfg.tuning), &cfg.tuning);
    let known = known.as_deref();
    let vertical = scene.vertical_in_cut(w, h);
    match backend {
        Backend::Rust => Ok(detect_planes_rust(&planes, known, &vertical, features, cfg)),
        #[cfg(feature = "opencv")]
        Backend::OpenCv => opencv::detect_planes(&planes, known, &vertical, features, cfg),
        #[cfg(not(feature = "opencv"))]
        Backend::OpenCv => Err(Error::Config {
            name: "backend",
            reason: "this build has no OpenCV backend (rebuild with `--features opencv`)".into(),
        }),
    }
}

/// The feature vector of one view (the whole view).
pub fn feature_vector<'a>(
    img: impl Into<ViewImage<'a>>,
    features: &[Feature],
    cfg: &ExtractorConfig,
    backend: Backend,
) -> Result<FeatureVector> {
    Ok(detect(img, features, cfg, backend)?.vector(features))
}

/// The feature vector of one view of a known scene ([`detect_in_scene`]).
pub fn feature_vector_in_scene<'a>(
    img: impl Into<ViewImage<'a>>,
    features: &[Feature],
    cfg: &ExtractorConfig,
    scene: &SceneConfig,
    backend: Backend,
) -> Result<FeatureVector> {
    Ok(detect_in_scene(img, features, cfg, scene, backend)?.vector(features))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feature_lists_parse() {
        use Feature::*;
        assert_eq!(parse_features("hvc").unwrap(), vec![H, V, C]);
        assert_eq!(parse_features("h,v,c,r").unwrap(), vec![H, V, C, R]);
        assert_eq!(parse_features("HVR").unwrap(), vec![H, V, R]);
        assert!(parse_features("hvx").is_err());
        assert!(parse_features("hh").is_err());
        assert!(parse_features(",").is_err());
    }

    #[test]
    fn counts_follow_the_feature_order() {
        let c = FeatureCounts {
            h: 1,
            v: 2,
            c: 3,
            r: 4,
        };
        use Feature::*;
        assert_eq!(c.vector(&[R, H]).0, vec![4, 1]);
    }

    #[test]
    fn tiny_images_have_no_features() {
        let img = GrayImage::new(3, 3);
        let c = detect_rust(
            &img,
            &[Feature::H, Feature::C, Feature::R],
            &Default::default(),
        );
        assert_eq!(c, FeatureCounts::default());
    }

    /// A floor of two grey mats (a seam along a row: a step of 30 grey
    /// levels) and a red box on it, as a colour view.
    fn box_on_a_seamed_floor() -> RgbImage {
        RgbImage::from_fn(160, 120, |x, y| {
            if (50..110).contains(&x) && (40..80).contains(&y) {
                image::Rgb([200, 60, 50])
            } else if y >= 100 {
                image::Rgb([180, 180, 180])
            } else {
                image::Rgb([150, 150, 150])
            }
        })
    }

    #[test]
    fn a_seam_in_the_floor_is_no_line_and_the_object_keeps_its_lines() {
        let img = box_on_a_seamed_floor();
        let hv = [Feature::H, Feature::V];
        let mut cfg = ExtractorConfig::default();
        // The floor rule alone.
        cfg.tuning.line_min_contrast = 0.0;
        cfg.tuning.line_ignore_floor_edges = true;
        let on = detect_rust(&img, &hv, &cfg);
        assert_eq!((on.h, on.v), (2, 2), "the box's four sides only");
        cfg.tuning.line_ignore_floor_edges = false;
        let off = detect_rust(&img, &hv, &cfg);
        assert_eq!(
            (off.h, off.v),
            (3, 2),
            "the seam counts without the floor rule"
        );
    }
}
