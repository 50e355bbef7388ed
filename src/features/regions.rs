//! Regions (⟨r⟩): sequential labelling (connected components, imageproc)
//! of a thresholded gradient image. Pixels whose gradient magnitude is
//! below the threshold are region interior; components that touch the
//! image border are background; the others of at least
//! `min_region_area_px` pixels are counted.

use image::GrayImage;
#[cfg(test)]
use image::Luma;
#[cfg(test)]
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

/// Areas of the non-background components of a binary mask (non-zero =
/// interior, 4-connected), largest first: components touching the border
/// are background. A two-pass union-find labelling written here (the
/// same components as imageproc's `connected_components`, checked by a
/// proptest) because the general one was the slowest stage of ⟨h v r⟩
/// (~1.4 ms of ~3 ms per 320×240 view) and only areas are needed.
pub fn component_areas(mask: &GrayImage) -> Vec<u32> {
    let (w, h) = (mask.width() as usize, mask.height() as usize);
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let m = mask.as_raw();
    const NO: u32 = u32::MAX;
    let mut label = vec![NO; w * h];
    let mut parent: Vec<u32> = Vec::new();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let p = parent[parent[x as usize] as usize];
            parent[x as usize] = p;
            x = p;
        }
        x
    }
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if m[i] == 0 {
                continue;
            }
            let left = if x > 0 { label[i - 1] } else { NO };
            let up = if y > 0 { label[i - w] } else { NO };
            label[i] = match (left, up) {
                (NO, NO) => {
                    parent.push(parent.len() as u32);
                    parent.len() as u32 - 1
                }
                (l, NO) => l,
                (NO, u) => u,
                (l, u) => {
                    let (rl, ru) = (find(&mut parent, l), find(&mut parent, u));
                    if rl != ru {
                        parent[rl.max(ru) as usize] = rl.min(ru);
                    }
                    rl.min(ru)
                }
            };
        }
    }
    let mut area = vec![0u32; parent.len()];
    let mut border = vec![false; parent.len()];
    for y in 0..h {
        for x in 0..w {
            let l = label[y * w + x];
            if l == NO {
                continue;
            }
            let r = find(&mut parent, l) as usize;
            area[r] += 1;
            if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
                border[r] = true;
            }
        }
    }
    let mut out: Vec<u32> = area
        .iter()
        .zip(&border)
        .filter(|(&a, &b)| a > 0 && !b)
        .map(|(&a, _)| a)
        .collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out
}

/// The same areas by imageproc's labelling (the reference of the test).
#[cfg(test)]
fn component_areas_imageproc(mask: &GrayImage) -> Vec<u32> {
    let (w, h) = mask.dimensions();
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
        assert_eq!(component_areas_imageproc(&m), vec![16]);
        // A 1×1 interior pixel touches the border: background.
        assert!(component_areas(&GrayImage::from_pixel(1, 1, Luma([255]))).is_empty());
    }

    proptest::proptest! {
        /// Our labelling gives imageproc's component areas on random
        /// masks (sparse to dense). Sides from 2: imageproc's labelling
        /// panics on a 1×1 foreground image (an assertion in its
        /// union-find); ours gives no region there (see below).
        #[test]
        fn labelling_matches_imageproc(w in 2u32..30, h in 2u32..30, seed in 0u64..10_000, density in 1u64..8) {
            let mut s = seed;
            let m = GrayImage::from_fn(w, h, |_, _| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                Luma([if (s >> 61) < density { 255 } else { 0 }])
            });
            proptest::prop_assert_eq!(component_areas(&m), component_areas_imageproc(&m));
        }
    }
}
