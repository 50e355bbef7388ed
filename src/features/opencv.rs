//! The OpenCV backend (cargo feature `opencv`): Canny, HoughLines,
//! HoughCircles (HOUGH_GRADIENT), Sobel, threshold and
//! connectedComponentsWithStats from OpenCV's imgproc, with the same
//! configuration meaning as the pure-Rust backend where the two allow:
//! - edges: Gaussian σ = 1.4 then Canny with the L2 gradient (what
//!   imageproc's Canny does), same thresholds;
//! - lines: HoughLines (1 px, 1°) proposes lines; the segment walk,
//!   clustering and merging are the shared code of [`super::lines`];
//! - circles: HoughCircles proposes centres; acceptance by rim coverage
//!   and duplicate suppression are the shared [`super::circles::verify`];
//! - regions: the shared interior mask of the (colour) Sobel gradient
//!   minus the Canny edges, OpenCV's connectedComponents (4-connected),
//!   then the shared classification of [`super::regions::count_labelled`]
//!   (border, known background, cast shadows).
//!
//! Colour views: see [`detect_planes`].

use image::GrayImage;
use opencv::core::{Mat, Size, Vec2f, Vec3f, Vector, BORDER_REPLICATE, CV_16S, CV_32F, CV_32S};
use opencv::imgproc;
use opencv::prelude::*;

use super::config::DetectorConfig;
use super::edges::{self, Gradient};
use super::lines::HoughLine;
use super::tuning::DetectorTuning;
use super::{
    circles, lines, regions, scene, ExtractorConfig, Feature, FeatureCounts, MIN_IMAGE_SIDE,
};
use crate::error::{Error, Result};

fn cv(e: opencv::Error) -> Error {
    Error::Config {
        name: "backend",
        reason: format!("OpenCV failed: {e}"),
    }
}

fn to_mat(img: &GrayImage) -> Result<Mat> {
    let m = Mat::new_rows_cols_with_data(img.height() as i32, img.width() as i32, img.as_raw())
        .map_err(cv)?;
    m.try_clone().map_err(cv)
}

/// Gaussian blur with the Rust backend's kernel size (radius ⌈2σ⌉, as
/// imageproc's) and its clamp-to-edge border, so that both backends blur
/// alike (OpenCV's own choice for 8-bit images is radius ⌈3σ⌉ with a
/// reflected border).
fn blur(src: &Mat, sigma: f64) -> Result<Mat> {
    let mut dst = Mat::default();
    let k = 2 * edges::gaussian_radius(sigma) as i32 + 1;
    imgproc::gaussian_blur(
        src,
        &mut dst,
        Size::new(k, k),
        sigma,
        sigma,
        BORDER_REPLICATE,
    )
    .map_err(cv)?;
    Ok(dst)
}

fn to_grey(m: &Mat) -> Result<GrayImage> {
    let (w, h) = (m.cols() as u32, m.rows() as u32);
    let data = m.data_bytes().map_err(cv)?.to_vec();
    GrayImage::from_raw(w, h, data).ok_or_else(|| Error::Config {
        name: "backend",
        reason: "OpenCV returned an image of an unexpected size".into(),
    })
}

/// Sobel (3×3, clamped border, `depth` CV_32F or CV_16S) of a
/// one-channel image: the x and y responses as f32, row-major.
fn sobel_xy(src: &Mat, depth: i32) -> Result<(Vec<f32>, Vec<f32>)> {
    let (mut gx, mut gy) = (Mat::default(), Mat::default());
    imgproc::sobel(src, &mut gx, depth, 1, 0, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    imgproc::sobel(src, &mut gy, depth, 0, 1, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    let flat = |m: &Mat| -> Result<Vec<f32>> {
        if depth == CV_16S {
            Ok(m.data_typed::<i16>()
                .map_err(cv)?
                .iter()
                .map(|&v| v as f32)
                .collect())
        } else {
            Ok(m.data_typed::<f32>().map_err(cv)?.to_vec())
        }
    };
    Ok((flat(&gx)?, flat(&gy)?))
}

/// The weighted strongest gradient of the [`edges::gradient_planes`], each
/// blurred with `sigma` and differentiated by OpenCV (the Rust backend's
/// [`edges::smoothed_gradient`]).
fn planes_gradient(gp: &[(Mat, f32)], sigma: f64, depth: i32) -> Result<(Vec<f32>, Vec<f32>)> {
    let per = gp
        .iter()
        .map(|(m, _)| sobel_xy(&blur(m, sigma)?, depth))
        .collect::<Result<Vec<_>>>()?;
    let weights: Vec<f32> = gp.iter().map(|(_, w)| *w).collect();
    Ok(edges::strongest_weighted(per, &weights))
}

/// Runs the detectors asked for on one grey image with OpenCV.
pub fn detect(
    img: &GrayImage,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> Result<FeatureCounts> {
    detect_planes(
        std::slice::from_ref(img),
        None,
        &lines::Vertical::image(),
        features,
        cfg,
    )
}

/// Runs the detectors asked for on the planes of a view (one: grey;
/// three: colour) with OpenCV, with the pixels known to be background and
/// what is vertical at each pixel.
/// Colour views: the gradients of the grey and the weighted channels
/// ([`edges::gradient_planes`]) by OpenCV's blur and Sobel, the strongest
/// at each pixel (shared code), Canny on that derivative; HoughCircles
/// proposes centres on the grey (it reads one channel) and the shared
/// coverage check reads the colour edges.
pub fn detect_planes(
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    vertical: &lines::Vertical,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> Result<FeatureCounts> {
    let mut out = FeatureCounts::default();
    let Some(img) = planes.first() else {
        return Ok(out);
    };
    if img.width() < MIN_IMAGE_SIDE || img.height() < MIN_IMAGE_SIDE {
        return Ok(out);
    }
    let (d, t) = (&cfg.detector, &cfg.tuning);
    let want = |f: Feature| features.contains(&f);
    let gp = edges::gradient_planes(planes, t.colour_gradient_weight)
        .iter()
        .map(|(p, w)| Ok((to_mat(p)?, *w)))
        .collect::<Result<Vec<(Mat, f32)>>>()?;
    let (gx, gy) = planes_gradient(&gp, t.smoothing_sigma as f64, CV_32F)?;
    let grad = Gradient {
        width: img.width(),
        height: img.height(),
        gx,
        gy,
    };
    let region_edges = want(Feature::R) && t.region_edges;
    let mut edges = Mat::default();
    if want(Feature::H) || want(Feature::V) || want(Feature::C) || region_edges {
        edges = canny_edges(&gp, img.dimensions(), known_background, t)?;
    }
    if want(Feature::H) || want(Feature::V) || want(Feature::C) {
        let edge = to_grey(&edges)?;
        let lines_wanted = want(Feature::H) || want(Feature::V);
        let colour = planes.len() == 3;
        // The floor's edges (the shared classification), for the circles
        // and the lines that ignore them, as the Rust backend.
        let floor = |t: &DetectorTuning| -> Result<(GrayImage, Mat)> {
            let e = super::floor_free_edges(&edge, &grad, planes, known_background, t);
            let m = to_mat(&e)?;
            Ok((e, m))
        };
        let circle_floor = if colour && want(Feature::C) && t.circle_ignore_floor_edges {
            Some(floor(t)?)
        } else {
            None
        };
        if lines_wanted {
            let line_floor = if colour && t.line_ignore_floor_edges {
                Some(floor(&super::line_floor_tuning(t))?)
            } else {
                None
            };
            let (e, m) = line_floor.as_ref().map_or((&edge, &edges), |(e, m)| (e, m));
            (out.h, out.v) = count_lines(m, e, &grad, planes, vertical, d, t)?;
        }
        if want(Feature::C) {
            let e = circle_floor.as_ref().map_or(&edge, |(e, _)| e);
            out.c = count_circles(&gp[0].0, e, &grad, d, t)?;
        }
    }
    if want(Feature::R) {
        out.r = count_regions(planes, &edges, &grad, region_edges, known_background, d, t)?;
    }
    Ok(out)
}

/// The Canny edge map of a view's gradient planes: OpenCV's Canny on the
/// blurred grey, or (colour) on the weighted strongest derivative; the
/// known background's edges cleared.
fn canny_edges(
    gp: &[(Mat, f32)],
    (w, h): (u32, u32),
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> Result<Mat> {
    let mut edges = Mat::default();
    if gp.len() == 1 {
        imgproc::canny(
            &blur(&gp[0].0, edges::CANNY_SIGMA as f64)?,
            &mut edges,
            t.canny_low as f64,
            t.canny_high as f64,
            3,
            true,
        )
        .map_err(cv)?;
    } else {
        // Colour: OpenCV's Canny on the weighted strongest derivative
        // (rounded to its 16-bit input).
        let (dx, dy) = planes_gradient(gp, edges::CANNY_SIGMA as f64, CV_16S)?;
        let to16 = |v: &[f32]| -> Result<Mat> {
            let v: Vec<i16> = v.iter().map(|&x| x.round() as i16).collect();
            let m = Mat::new_rows_cols_with_data(h as i32, w as i32, &v).map_err(cv)?;
            m.try_clone().map_err(cv)
        };
        imgproc::canny_derivative(
            &to16(&dx)?,
            &to16(&dy)?,
            &mut edges,
            t.canny_low as f64,
            t.canny_high as f64,
            true,
        )
        .map_err(cv)?;
    }
    if let Some(k) = known_background {
        let mut e = to_grey(&edges)?;
        scene::clear_background_edges(&mut e, k);
        edges = to_mat(&e)?;
    }
    Ok(edges)
}

/// h and v: OpenCV's HoughLines on the edge map proposes lines (strongest
/// first), the shared clustering, segment walk and count decide.
fn count_lines(
    edges: &Mat,
    edge: &GrayImage,
    grad: &Gradient,
    planes: &[GrayImage],
    vertical: &lines::Vertical,
    d: &DetectorConfig,
    t: &DetectorTuning,
) -> Result<(u32, u32)> {
    let votes = (d.min_line_length_px * t.line_vote_fraction)
        .ceil()
        .max(2.0) as i32;
    let mut found: Vector<Vec2f> = Vector::new();
    imgproc::hough_lines(
        edges,
        &mut found,
        1.0,
        std::f64::consts::PI / 180.0,
        votes,
        0.0,
        0.0,
        0.0,
        std::f64::consts::PI,
    )
    .map_err(cv)?;
    // OpenCV returns lines strongest first; keep that order.
    let n = found.len() as u32;
    let cands: Vec<HoughLine> = found
        .iter()
        .enumerate()
        .map(|(i, l)| HoughLine {
            angle_deg: (l[1] as f64).to_degrees().round(),
            r: l[0] as f64,
            votes: n - i as u32,
        })
        .collect();
    let cands = lines::cluster(cands, edge.dimensions(), vertical, d, t);
    let segs = lines::detect_segments_from(edge, grad, &cands, vertical, d, t);
    let segs = lines::keep_contrasted(segs, planes, d, t);
    Ok(lines::count_segments(&segs, vertical, d))
}

/// c: OpenCV's HoughCircles on the smoothed grey proposes centres, the
/// shared coverage check and suppression decide.
fn count_circles(
    grey: &Mat,
    edge: &GrayImage,
    grad: &Gradient,
    d: &DetectorConfig,
    t: &DetectorTuning,
) -> Result<u32> {
    let (rmin, rmax) = circles::radius_range(edge.width(), edge.height(), d, t);
    let mut found: Vector<Vec3f> = Vector::new();
    if rmax >= rmin {
        let acc = (t.circle_centre_votes_per_px * std::f64::consts::TAU * rmin).max(1.0);
        let grey_smooth = blur(grey, t.smoothing_sigma as f64)?;
        imgproc::hough_circles(
            &grey_smooth,
            &mut found,
            imgproc::HOUGH_GRADIENT,
            1.0,
            circles::centre_min_distance(rmin),
            t.canny_high as f64,
            acc,
            rmin.floor() as i32,
            rmax.ceil() as i32,
        )
        .map_err(cv)?;
    }
    let centres: Vec<(f64, f64)> = found.iter().map(|c| (c[0] as f64, c[1] as f64)).collect();
    let pts = circles::edge_points(edge, grad);
    Ok(circles::verify(&pts, &centres, rmin, rmax, t).len() as u32)
}

/// r: the shared graph segmentation, or the interior mask from the shared
/// colour gradient (minus the Canny edges), OpenCV's labelling, and the
/// shared classification (border, known background, shadows).
fn count_regions(
    planes: &[GrayImage],
    edges: &Mat,
    grad: &Gradient,
    region_edges: bool,
    known_background: Option<&[bool]>,
    d: &DetectorConfig,
    t: &DetectorTuning,
) -> Result<u32> {
    let dims = (grad.width, grad.height);
    if t.region_segmentation == super::tuning::RegionSegmentation::Graph {
        // The graph segmentation is the shared (pure-Rust) one.
        let (labels, n) = super::graph::segment(planes, t);
        return Ok(regions::count_labelled(
            &labels,
            n,
            dims,
            planes,
            known_background,
            d,
            t,
        ));
    }
    let mut mask = regions::interior_mask(grad, t);
    if region_edges {
        let e = to_grey(edges)?;
        for (p, &q) in mask.iter_mut().zip(e.iter()) {
            if q != 0 {
                *p = 0;
            }
        }
    }
    regions::open_known_background(&mut mask, known_background);
    let mut labels = Mat::default();
    let n = imgproc::connected_components(&to_mat(&mask)?, &mut labels, 4, CV_32S).map_err(cv)?;
    let labels: Vec<u32> = labels
        .data_typed::<i32>()
        .map_err(cv)?
        .iter()
        .map(|&l| l.max(0) as u32)
        .collect();
    Ok(regions::count_labelled(
        &labels,
        (n - 1).max(0) as u32,
        dims,
        planes,
        known_background,
        d,
        t,
    ))
}
