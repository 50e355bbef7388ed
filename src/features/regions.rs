//! Regions (⟨r⟩): sequential labelling (connected components, imageproc)
//! of a thresholded gradient image. Pixels whose gradient magnitude is
//! below the threshold are region interior; components that touch the
//! image border are background; the others of at least
//! `min_region_area_px` pixels are counted.

use image::{GrayImage, Luma};
use imageproc::region_labelling::{connected_components, Connectivity};

use super::config::DetectorConfig;
use super::edges::Gradient;
use super::tuning::DetectorTuning;

/// The interior mask: 255 where the gradient magnitude is below the
/// threshold, 0 on boundaries.
pub fn interior_mask(grad: &Gradient, t: &DetectorTuning) -> GrayImage {
    // Compared squared (no square root per pixel).
    let thr = t.region_gradient_threshold.max(0.0);
    let thr2 = thr * thr;
    let raw: Vec<u8> = grad
        .gx
        .iter()
        .zip(&grad.gy)
        .map(|(&a, &b)| if a * a + b * b < thr2 { 255 } else { 0 })
        .collect();
    GrayImage::from_raw(grad.width, grad.height, raw)
        .unwrap_or_else(|| GrayImage::new(grad.width, grad.height))
}

/// The interior mask with the Canny edge pixels (255 in `edge`, same size)
/// also made boundary: a faint boundary between two surfaces of similar
/// shade, partly below the gradient threshold, leaks one region into the
/// other through its gaps; Canny's hysteresis keeps such a boundary
/// connected, and its 8-connected edge curves block the 4-connected
/// labelling of the interior.
pub fn interior_mask_with_edges(
    grad: &Gradient,
    edge: &GrayImage,
    t: &DetectorTuning,
) -> GrayImage {
    let mut m = interior_mask(grad, t);
    if edge.dimensions() == m.dimensions() {
        for (p, e) in m.iter_mut().zip(edge.iter()) {
            if *e != 0 {
                *p = 0;
            }
        }
    }
    m
}

/// Areas of the non-background components of a binary mask (255 =
/// interior), largest first: components touching the border are
/// background.
pub fn component_areas(mask: &GrayImage) -> Vec<u32> {
    let (w, h) = mask.dimensions();
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let labels = connected_components(mask, Connectivity::Four, Luma([0u8]));
    let mut area: Vec<u32> = Vec::new();
    let mut border: Vec<bool> = Vec::new();
    for (x, y, p) in labels.enumerate_pixels() {
        let l = p[0] as usize;
        if l == 0 {
            continue;
        }
        if area.len() <= l {
            area.resize(l + 1, 0);
            border.resize(l + 1, false);
        }
        area[l] += 1;
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
            border[l] = true;
        }
    }
    let mut out: Vec<u32> = area
        .iter()
        .zip(&border)
        .skip(1)
        .filter(|(&a, &b)| a > 0 && !b)
        .map(|(&a, _)| a)
        .collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out
}

/// ⟨r⟩ from the Sobel gradients of the smoothed image.
pub fn count(grad: &Gradient, cfg: &DetectorConfig, t: &DetectorTuning) -> u32 {
    count_areas(&component_areas(&interior_mask(grad, t)), cfg)
}

/// ⟨r⟩ from the Sobel gradients and the Canny edges
/// ([`interior_mask_with_edges`]).
pub fn count_with_edges(
    grad: &Gradient,
    edge: &GrayImage,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> u32 {
    count_areas(
        &component_areas(&interior_mask_with_edges(grad, edge, t)),
        cfg,
    )
}

/// The number of areas of at least `min_region_area_px`.
pub fn count_areas(areas: &[u32], cfg: &DetectorConfig) -> u32 {
    areas
        .iter()
        .filter(|&&a| a >= cfg.min_region_area_px)
        .count() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn border_components_are_background() {
        // A 10×10 mask, interior everywhere except a ring at rows/cols 2
        // and 7: the inside of the ring (4×4 = 16 px) is one region; the
        // outside touches the border.
        let m = GrayImage::from_fn(10, 10, |x, y| {
            let ring = ((x == 2 || x == 7) && (2..=7).contains(&y))
                || ((y == 2 || y == 7) && (2..=7).contains(&x));
            Luma([if ring { 0 } else { 255 }])
        });
        assert_eq!(component_areas(&m), vec![16]);
    }
}
