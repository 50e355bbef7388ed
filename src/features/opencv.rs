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
//! Colour views (three planes) go to OpenCV as one 3-channel image.

use image::GrayImage;
use opencv::core::{Mat, Size, Vec2f, Vec3f, Vector, BORDER_REPLICATE, CV_32F, CV_32S};
use opencv::imgproc;
use opencv::prelude::*;

use super::edges::{self, Gradient};
use super::lines::HoughLine;
use super::{circles, lines, regions, scene, ExtractorConfig, Feature, FeatureCounts, MIN_IMAGE_SIDE};
use crate::error::{Error, Result};

fn cv(e: opencv::Error) -> Error {
    Error::Config {
        name: "--backend",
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
        name: "--backend",
        reason: "OpenCV returned an image of an unexpected size".into(),
    })
}

/// The planes of a view as one OpenCV image (8-bit, one or three
/// channels, interleaved).
fn planes_to_mat(planes: &[GrayImage]) -> Result<Mat> {
    if planes.len() != 3 {
        return to_mat(&planes[0]);
    }
    let (r, g, b) = (planes[0].as_raw(), planes[1].as_raw(), planes[2].as_raw());
    let mut data = Vec::with_capacity(r.len() * 3);
    for ((&r, &g), &b) in r.iter().zip(g).zip(b) {
        data.extend_from_slice(&[r, g, b]);
    }
    let (w, h) = planes[0].dimensions();
    let m = Mat::new_rows_cols_with_data(h as i32, (w * 3) as i32, &data).map_err(cv)?;
    m.reshape(3, h as i32).map_err(cv)?.try_clone().map_err(cv)
}

/// Sobel of an image of `cn` channels, the strongest channel's response at
/// each pixel (as the Rust backend's [`edges::strongest`]).
fn colour_sobel(src: &Mat, cn: usize) -> Result<Gradient> {
    let (mut gx, mut gy) = (Mat::default(), Mat::default());
    imgproc::sobel(src, &mut gx, CV_32F, 1, 0, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    imgproc::sobel(src, &mut gy, CV_32F, 0, 1, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    let (w, h) = (src.cols() as u32, src.rows() as u32);
    let flat = |m: &Mat| -> Result<Vec<f32>> {
        let m = m.reshape(1, 0).map_err(cv)?;
        Ok(m.data_typed::<f32>().map_err(cv)?.to_vec())
    };
    let (ax, ay) = (flat(&gx)?, flat(&gy)?);
    let per: Vec<(Vec<f32>, Vec<f32>)> = (0..cn)
        .map(|c| {
            (
                ax.iter().skip(c).step_by(cn).copied().collect(),
                ay.iter().skip(c).step_by(cn).copied().collect(),
            )
        })
        .collect();
    let (gx, gy) = edges::strongest(&per);
    Ok(Gradient {
        width: w,
        height: h,
        gx,
        gy,
    })
}

/// Runs the detectors asked for on one grey image with OpenCV.
pub fn detect(
    img: &GrayImage,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> Result<FeatureCounts> {
    detect_planes(std::slice::from_ref(img), None, features, cfg)
}

/// Runs the detectors asked for on the planes of a view (one: grey;
/// three: colour) with OpenCV, with the pixels known to be background.
/// Canny reads a colour image as colour itself (the strongest channel's
/// gradient); the Sobel gradient of lines and regions takes the strongest
/// channel as the Rust backend does; HoughCircles proposes centres on the
/// grey (it reads one channel) and the shared coverage check reads the
/// colour edges.
pub fn detect_planes(
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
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
    let cn = if planes.len() == 3 { 3 } else { 1 };
    let src = planes_to_mat(planes)?;
    let smooth = blur(&src, t.smoothing_sigma as f64)?;
    let grad = colour_sobel(&smooth, cn)?;
    let region_edges = want(Feature::R) && t.region_edges;
    let mut edges = Mat::default();
    if want(Feature::H) || want(Feature::V) || want(Feature::C) || region_edges {
        imgproc::canny(
            &blur(&src, edges::CANNY_SIGMA as f64)?,
            &mut edges,
            t.canny_low as f64,
            t.canny_high as f64,
            3,
            true,
        )
        .map_err(cv)?;
        if let Some(k) = known_background {
            let mut e = to_grey(&edges)?;
            scene::clear_background_edges(&mut e, k);
            edges = to_mat(&e)?;
        }
    }
    if want(Feature::H) || want(Feature::V) || want(Feature::C) {
        let edge = to_grey(&edges)?;
        if want(Feature::H) || want(Feature::V) {
            let votes = (d.min_line_length_px * t.line_vote_fraction)
                .ceil()
                .max(2.0) as i32;
            let mut found: Vector<Vec2f> = Vector::new();
            imgproc::hough_lines(
                &edges,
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
            let cands: Vec<HoughLine> = found
                .iter()
                .map(|l| HoughLine {
                    angle_deg: (l[1] as f64).to_degrees().round(),
                    r: l[0] as f64,
                    votes: 0,
                })
                .collect();
            // OpenCV returns lines strongest first; keep that order.
            let n = cands.len() as u32;
            let cands: Vec<HoughLine> = cands
                .into_iter()
                .enumerate()
                .map(|(i, l)| HoughLine {
                    votes: n - i as u32,
                    ..l
                })
                .collect();
            let cands = lines::cluster(cands, d);
            let segs = lines::detect_segments_from(&edge, &grad, &cands, d, t);
            let (h, v) = lines::count_segments(&segs, d);
            out.h = h;
            out.v = v;
        }
        if want(Feature::C) {
            let (rmin, rmax) = circles::radius_range(img.width(), img.height(), d, t);
            let mut found: Vector<Vec3f> = Vector::new();
            if rmax >= rmin {
                let acc = (t.circle_centre_votes_per_px * std::f64::consts::TAU * rmin).max(1.0);
                let grey_smooth = if cn == 3 {
                    let mut g = Mat::default();
                    imgproc::cvt_color_def(&smooth, &mut g, imgproc::COLOR_RGB2GRAY)
                        .map_err(cv)?;
                    g
                } else {
                    smooth.try_clone().map_err(cv)?
                };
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
            let centres: Vec<(f64, f64)> =
                found.iter().map(|c| (c[0] as f64, c[1] as f64)).collect();
            let pts = circles::edge_points(&edge, &grad);
            out.c = circles::verify(&pts, &centres, rmin, rmax, t).len() as u32;
        }
    }
    if want(Feature::R) {
        // The interior mask from the shared colour gradient, OpenCV's
        // labelling, the shared classification (border, known background,
        // shadows).
        let mut mask = regions::interior_mask(&grad, t);
        if region_edges {
            let e = to_grey(&edges)?;
            for (p, &q) in mask.iter_mut().zip(e.iter()) {
                if q != 0 {
                    *p = 0;
                }
            }
        }
        regions::open_known_background(&mut mask, known_background);
        let mut labels = Mat::default();
        let n = imgproc::connected_components(&to_mat(&mask)?, &mut labels, 4, CV_32S)
            .map_err(cv)?;
        let labels: Vec<u32> = labels
            .data_typed::<i32>()
            .map_err(cv)?
            .iter()
            .map(|&l| l.max(0) as u32)
            .collect();
        out.r = regions::count_labelled(
            &labels,
            (n - 1).max(0) as u32,
            img.dimensions(),
            planes,
            known_background,
            d,
            t,
        );
    }
    Ok(out)
}
