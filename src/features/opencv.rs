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
//! - regions: Sobel magnitude, inverse threshold, connected components
//!   (4-connected) with their bounding boxes; border-touching components
//!   are background.

use image::GrayImage;
use opencv::core::{
    self, Mat, Size, Vec2f, Vec3f, Vector, BORDER_REPLICATE, CV_32F, CV_32S, CV_8U,
};
use opencv::imgproc;
use opencv::prelude::*;

use super::edges::{self, Gradient};
use super::lines::HoughLine;
use super::{circles, lines, ExtractorConfig, Feature, FeatureCounts, MIN_IMAGE_SIDE};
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

fn sobel(src: &Mat) -> Result<(Mat, Mat, Gradient)> {
    let (mut gx, mut gy) = (Mat::default(), Mat::default());
    imgproc::sobel(src, &mut gx, CV_32F, 1, 0, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    imgproc::sobel(src, &mut gy, CV_32F, 0, 1, 3, 1.0, 0.0, BORDER_REPLICATE).map_err(cv)?;
    let g = Gradient {
        width: src.cols() as u32,
        height: src.rows() as u32,
        gx: gx.data_typed::<f32>().map_err(cv)?.to_vec(),
        gy: gy.data_typed::<f32>().map_err(cv)?.to_vec(),
    };
    Ok((gx, gy, g))
}

/// Runs the detectors asked for on one grey image with OpenCV.
pub fn detect(
    img: &GrayImage,
    features: &[Feature],
    cfg: &ExtractorConfig,
) -> Result<FeatureCounts> {
    let mut out = FeatureCounts::default();
    if img.width() < MIN_IMAGE_SIDE || img.height() < MIN_IMAGE_SIDE {
        return Ok(out);
    }
    let (d, t) = (&cfg.detector, &cfg.tuning);
    let want = |f: Feature| features.contains(&f);
    let src = to_mat(img)?;
    let smooth = blur(&src, t.smoothing_sigma as f64)?;
    let (gx, gy, grad) = sobel(&smooth)?;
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
                imgproc::hough_circles(
                    &smooth,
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
        let mut mag = Mat::default();
        core::magnitude(&gx, &gy, &mut mag).map_err(cv)?;
        let mut bin = Mat::default();
        imgproc::threshold(
            &mag,
            &mut bin,
            t.region_gradient_threshold as f64,
            255.0,
            imgproc::THRESH_BINARY_INV,
        )
        .map_err(cv)?;
        let mut bin8 = Mat::default();
        bin.convert_to(&mut bin8, CV_8U, 1.0, 0.0).map_err(cv)?;
        if region_edges {
            // Canny edge pixels are boundary too (as in the Rust backend):
            // 255 − 255 saturates to 0, 255 − 0 stays interior.
            let mut closed = Mat::default();
            core::subtract(&bin8, &edges, &mut closed, &core::no_array(), -1).map_err(cv)?;
            bin8 = closed;
        }
        let (mut labels, mut stats, mut centroids) =
            (Mat::default(), Mat::default(), Mat::default());
        let n = imgproc::connected_components_with_stats(
            &bin8,
            &mut labels,
            &mut stats,
            &mut centroids,
            4,
            CV_32S,
        )
        .map_err(cv)?;
        let (w, h) = (img.width() as i32, img.height() as i32);
        let mut r = 0;
        for l in 1..n {
            let s = |c: i32| stats.at_2d::<i32>(l, c).copied().map_err(cv);
            let (x0, y0) = (s(imgproc::CC_STAT_LEFT)?, s(imgproc::CC_STAT_TOP)?);
            let (bw, bh) = (s(imgproc::CC_STAT_WIDTH)?, s(imgproc::CC_STAT_HEIGHT)?);
            let area = s(imgproc::CC_STAT_AREA)?;
            let border = x0 == 0 || y0 == 0 || x0 + bw == w || y0 + bh == h;
            if !border && area as u32 >= d.min_region_area_px {
                r += 1;
            }
        }
        out.r = r;
    }
    Ok(out)
}
