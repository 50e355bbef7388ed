//! Grey conversion, smoothing, gradients and Canny edges.
//!
//! The smoothing, Sobel and Canny here are imageproc's algorithms written
//! again as tight loops over plain buffers, because they dominated the
//! pure-Rust backend's time (imageproc's generic filters and its Canny's
//! per-pixel `atan2` took ~10 of the ~16 ms per 320×240 view; OpenCV's
//! whole pipeline takes ~2 ms). [`gaussian`] reproduces
//! `imageproc::filter::gaussian_blur_f32` (same kernel, same per-pass
//! rounding; a test checks equality), [`sobel`] imageproc's 3×3 Sobel with
//! clamped borders, and [`canny`] imageproc's Canny (σ = 1.4 blur, Sobel,
//! 4-direction non-maximum suppression, hysteresis) except that the
//! hysteresis follows all 8 neighbours (imageproc's follows 6 of them and
//! can break an edge that runs up and to the right).

use image::{DynamicImage, GrayImage, RgbImage};

use super::tuning::DetectorTuning;

/// The grey image of any decoded image (colour or grey, any depth).
pub fn grey(img: &DynamicImage) -> GrayImage {
    img.to_luma8()
}

/// The grey of a colour image, exactly as [`grey`] of the decoded image
/// (`imageops::grayscale` rounds differently).
pub fn grey_of_rgb(img: &RgbImage) -> GrayImage {
    DynamicImage::ImageRgb8(img.clone()).to_luma8()
}

/// The planes the detectors read: the three colour channels of a colour
/// image, or one plane when every pixel is grey (R = G = B, or a grey
/// image). A grey-valued colour image thus gives exactly the grey image's
/// results (the Rec. 709 luma of (g, g, g) is g).
pub fn planes_of_rgb(img: &RgbImage) -> Vec<GrayImage> {
    let (w, h) = img.dimensions();
    if img.pixels().all(|p| p[0] == p[1] && p[1] == p[2]) {
        let raw = img.pixels().map(|p| p[0]).collect();
        return vec![GrayImage::from_raw(w, h, raw).unwrap_or_else(|| GrayImage::new(w, h))];
    }
    (0..3)
        .map(|c| {
            let raw = img.pixels().map(|p| p[c]).collect();
            GrayImage::from_raw(w, h, raw).unwrap_or_else(|| GrayImage::new(w, h))
        })
        .collect()
}

/// [`planes_of_rgb`] of any decoded image (grey images give one plane).
pub fn planes(img: &DynamicImage) -> Vec<GrayImage> {
    if img.color().has_color() {
        planes_of_rgb(&img.to_rgb8())
    } else {
        vec![img.to_luma8()]
    }
}

/// Of per-plane gradients (x, y responses, row-major), the one with the
/// largest magnitude at each pixel (the first on ties): the colour
/// gradient that OpenCV's Canny uses for a multi-channel image, so an edge
/// between two faces of equal grey but different hue is an edge.
pub fn strongest(per_plane: &[(Vec<f32>, Vec<f32>)]) -> (Vec<f32>, Vec<f32>) {
    let Some(((gx0, gy0), rest)) = per_plane.split_first() else {
        return (Vec::new(), Vec::new());
    };
    let (mut gx, mut gy) = (gx0.clone(), gy0.clone());
    if rest.is_empty() {
        return (gx, gy);
    }
    let mut best: Vec<f32> = gx.iter().zip(&gy).map(|(&a, &b)| a * a + b * b).collect();
    for (px, py) in rest {
        for (i, (&a, &b)) in px.iter().zip(py).enumerate().take(best.len()) {
            let m = a * a + b * b;
            if m > best[i] {
                best[i] = m;
                gx[i] = a;
                gy[i] = b;
            }
        }
    }
    (gx, gy)
}

/// The Rec. 709 grey of three colour planes (the `image` crate's
/// conversion, so it equals the grey of the decoded colour image).
pub fn luma_of(planes: &[GrayImage]) -> GrayImage {
    let [r, g, b] = planes else {
        return planes.first().cloned().unwrap_or_default();
    };
    let (w, h) = r.dimensions();
    let mut rgb = Vec::with_capacity(r.len() * 3);
    for ((&r, &g), &b) in r.iter().zip(g.iter()).zip(b.iter()) {
        rgb.extend_from_slice(&[r, g, b]);
    }
    RgbImage::from_raw(w, h, rgb)
        .map(|c| grey_of_rgb(&c))
        .unwrap_or_else(|| GrayImage::new(w, h))
}

/// Added to r + g + b (0–765) before dividing by it in [`chromaticity`],
/// so that the chromaticity of dark pixels, where it is mostly sensor
/// noise, fades to 0 instead of being amplified.
pub const CHROMA_DARK_OFFSET: f32 = 96.0;

/// The chromaticity planes of a colour view: 255 · r / (r + g + b +
/// [`CHROMA_DARK_OFFSET`]) and the same for g. Shading and shadows scale
/// r, g and b together and hardly change them; a change of hue does.
pub fn chromaticity(planes: &[GrayImage]) -> Vec<GrayImage> {
    let [r, g, b] = planes else {
        return Vec::new();
    };
    let (w, h) = r.dimensions();
    let mut cr = Vec::with_capacity(r.len());
    let mut cg = Vec::with_capacity(r.len());
    for ((&r, &g), &b) in r.iter().zip(g.iter()).zip(b.iter()) {
        let s = r as f32 + g as f32 + b as f32 + CHROMA_DARK_OFFSET;
        cr.push((255.0 * r as f32 / s).round() as u8);
        cg.push((255.0 * g as f32 / s).round() as u8);
    }
    [cr, cg]
        .into_iter()
        .map(|v| GrayImage::from_raw(w, h, v).unwrap_or_else(|| GrayImage::new(w, h)))
        .collect()
}

/// The planes whose gradients a view's gradient is the strongest of, with
/// their weights: a grey view is its one plane; a colour view (three
/// planes) is its grey (weight 1) and, when `colour_weight` > 0, its two
/// [`chromaticity`] planes scaled by `colour_weight`, so that two faces of
/// equal grey and different hue are separated while the shading steps
/// between faces of one colour stay what the grey says.
pub fn gradient_planes(planes: &[GrayImage], colour_weight: f32) -> Vec<(GrayImage, f32)> {
    if planes.len() != 3 {
        return planes.iter().take(1).map(|p| (p.clone(), 1.0)).collect();
    }
    let mut out = vec![(luma_of(planes), 1.0)];
    if colour_weight > 0.0 {
        out.extend(chromaticity(planes).into_iter().map(|p| (p, colour_weight)));
    }
    out
}

/// [`strongest`] of gradients each scaled by its plane's weight.
pub fn strongest_weighted(
    per_plane: Vec<(Vec<f32>, Vec<f32>)>,
    weights: &[f32],
) -> (Vec<f32>, Vec<f32>) {
    let scaled: Vec<(Vec<f32>, Vec<f32>)> = per_plane
        .into_iter()
        .zip(weights)
        .map(|((mut gx, mut gy), &w)| {
            if w != 1.0 {
                gx.iter_mut().for_each(|v| *v *= w);
                gy.iter_mut().for_each(|v| *v *= w);
            }
            (gx, gy)
        })
        .collect();
    strongest(&scaled)
}

/// Gaussian smoothing with standard deviation `sigma` (pixels).
pub fn smooth(img: &GrayImage, sigma: f32) -> GrayImage {
    // The tuning is validated; this guard keeps a direct caller safe too.
    if sigma > 0.0 && sigma.is_finite() {
        gaussian(img, sigma)
    } else {
        img.clone()
    }
}

/// Standard deviation of the Gaussian inside Canny (imageproc's value).
pub const CANNY_SIGMA: f32 = 1.4;

/// Radius of imageproc's Gaussian kernel for `sigma`: ⌈2σ⌉ (the OpenCV
/// backend asks for the same kernel size).
pub fn gaussian_radius(sigma: f64) -> usize {
    (2.0 * sigma).ceil() as usize
}

/// imageproc's Gaussian kernel: radius [`gaussian_radius`], normalised to
/// sum 1.
fn gaussian_kernel(sigma: f32) -> Vec<f32> {
    let r = gaussian_radius(sigma as f64);
    let pdf = |x: f32| {
        let s2 = 2.0 * sigma * sigma;
        (-x * x / s2).exp() / (std::f32::consts::PI * s2).sqrt()
    };
    let mut k = vec![0.0f32; 2 * r + 1];
    for i in 0..=r {
        let v = pdf(i as f32);
        k[r + i] = v;
        k[r - i] = v;
    }
    let sum: f32 = k.iter().sum();
    k.iter_mut().for_each(|x| *x /= sum);
    k
}

/// Clamp to [0, 255] and truncate, as imageproc's `Clamp<f32> for u8`.
fn to_u8(x: f32) -> u8 {
    if x < 255.0 {
        if x > 0.0 {
            x as u8
        } else {
            0
        }
    } else {
        255
    }
}

/// Separable Gaussian blur (σ > 0), clamp-to-edge borders, each pass
/// rounded to 8 bits: the same output as
/// `imageproc::filter::gaussian_blur_f32`.
pub fn gaussian(img: &GrayImage, sigma: f32) -> GrayImage {
    let (w, h) = (img.width() as usize, img.height() as usize);
    if w == 0 || h == 0 || !(sigma > 0.0 && sigma.is_finite()) {
        return img.clone();
    }
    let k = gaussian_kernel(sigma);
    let r = k.len() / 2;
    let src = img.as_raw();
    let mut tmp = vec![0u8; w * h];
    // Horizontal pass, tap by tap over a whole row (the same sum in the
    // same order per pixel as a pixel-by-pixel loop, but the inner loop
    // vectorises); the border pixels clamp to the edge.
    let mut hacc = vec![0.0f32; w];
    for y in 0..h {
        let row = &src[y * w..(y + 1) * w];
        let out = &mut tmp[y * w..(y + 1) * w];
        if w > 2 * r {
            let inner = &mut hacc[r..w - r];
            inner.iter_mut().for_each(|a| *a = 0.0);
            for (i, &kv) in k.iter().enumerate() {
                let shifted = &row[i..i + inner.len()];
                for (a, &p) in inner.iter_mut().zip(shifted) {
                    *a += p as f32 * kv;
                }
            }
            for (o, &a) in out[r..w - r].iter_mut().zip(inner.iter()) {
                *o = to_u8(a);
            }
        }
        // The border columns: 0..r and w−r..w (all of them when w ≤ 2r).
        let lo = r.min(w);
        let hi = w.saturating_sub(r).max(lo);
        for x in (0..lo).chain(hi..w) {
            let mut acc = 0.0f32;
            for (i, kv) in k.iter().enumerate() {
                let xx = (x + i).saturating_sub(r).min(w - 1);
                acc += row[xx] as f32 * kv;
            }
            out[x] = to_u8(acc);
        }
    }
    let mut out = vec![0u8; w * h];
    let mut acc = vec![0.0f32; w];
    for y in 0..h {
        acc.iter_mut().for_each(|a| *a = 0.0);
        for (i, kv) in k.iter().enumerate() {
            let yy = (y + i).saturating_sub(r).min(h - 1);
            let row = &tmp[yy * w..(yy + 1) * w];
            for (a, &p) in acc.iter_mut().zip(row) {
                *a += p as f32 * kv;
            }
        }
        for (o, &a) in out[y * w..(y + 1) * w].iter_mut().zip(&acc) {
            *o = to_u8(a);
        }
    }
    GrayImage::from_raw(w as u32, h as u32, out).unwrap_or_else(|| img.clone())
}

/// 3×3 Sobel responses (x, y) with clamp-to-edge borders, row-major, each
/// converted by `f` as it is written.
fn sobel_as<T: Copy + Default>(img: &GrayImage, f: impl Fn(i32) -> T) -> (Vec<T>, Vec<T>) {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let p = img.as_raw();
    let mut gx = vec![T::default(); w * h];
    let mut gy = vec![T::default(); w * h];
    if w == 0 || h == 0 {
        return (gx, gy);
    }
    for y in 0..h {
        let (ym, yp) = (y.saturating_sub(1), (y + 1).min(h - 1));
        let (a, b, c) = (&p[ym * w..][..w], &p[y * w..][..w], &p[yp * w..][..w]);
        let (ox, oy) = (&mut gx[y * w..][..w], &mut gy[y * w..][..w]);
        let v = |r: &[u8], i: usize| r[i] as i32;
        let mut at = |x: usize, xm: usize, xp: usize| {
            ox[x] = f((v(a, xp) - v(a, xm)) + 2 * (v(b, xp) - v(b, xm)) + (v(c, xp) - v(c, xm)));
            oy[x] = f((v(c, xm) - v(a, xm)) + 2 * (v(c, x) - v(a, x)) + (v(c, xp) - v(a, xp)));
        };
        // Borders clamp; the interior needs no clamping and is written as
        // zipped slices so that it vectorises.
        at(0, 0, 1.min(w - 1));
        if w > 1 {
            at(w - 1, w - 2, w - 1);
        }
        if w > 2 {
            let n = w - 2;
            let (a0, a1, a2) = (&a[..n], &a[1..n + 1], &a[2..]);
            let (b0, b2) = (&b[..n], &b[2..]);
            let (c0, c1, c2) = (&c[..n], &c[1..n + 1], &c[2..]);
            let i = |x: u8| x as i32;
            for (k, o) in ox[1..w - 1].iter_mut().enumerate() {
                *o = f((i(a2[k]) - i(a0[k])) + 2 * (i(b2[k]) - i(b0[k])) + (i(c2[k]) - i(c0[k])));
            }
            for (k, o) in oy[1..w - 1].iter_mut().enumerate() {
                *o = f((i(c0[k]) - i(a0[k])) + 2 * (i(c1[k]) - i(a1[k])) + (i(c2[k]) - i(a2[k])));
            }
        }
    }
    (gx, gy)
}

/// Canny edges (Gaussian σ = [`CANNY_SIGMA`], Sobel, non-maximum
/// suppression, hysteresis between `canny_low` and `canny_high` on the
/// gradient magnitude): 255 on an edge pixel, 0 elsewhere.
pub fn canny(img: &GrayImage, t: &DetectorTuning) -> GrayImage {
    canny_planes(std::slice::from_ref(img), t)
}

/// [`canny`] of a colour view: each of its [`gradient_planes`] blurred
/// and differentiated, the strongest weighted gradient at each pixel
/// ([`strongest_weighted`]), then the same suppression and hysteresis.
/// One plane gives [`canny`] exactly.
pub fn canny_planes(planes: &[GrayImage], t: &DetectorTuning) -> GrayImage {
    let (w, h) = planes
        .first()
        .map(|p| (p.width() as usize, p.height() as usize))
        .unwrap_or((0, 0));
    if w < 3
        || h < 3
        || planes
            .iter()
            .any(|p| p.dimensions() != planes[0].dimensions())
    {
        return GrayImage::from_raw(w as u32, h as u32, vec![0u8; w * h]).unwrap_or_default();
    }
    let gp = gradient_planes(planes, t.colour_gradient_weight);
    let weights: Vec<f32> = gp.iter().map(|(_, w)| *w).collect();
    let per: Vec<(Vec<f32>, Vec<f32>)> = gp
        .iter()
        .map(|(p, _)| sobel_as(&gaussian(p, CANNY_SIGMA), |v| v as f32))
        .collect();
    let (gx, gy) = strongest_weighted(per, &weights);
    canny_from_gradient(&gx, &gy, w, h, t)
}

/// Non-maximum suppression and hysteresis of Canny on given Sobel
/// responses (`w`×`h`, row-major); 255 on an edge pixel.
pub fn canny_from_gradient(
    gx: &[f32],
    gy: &[f32],
    w: usize,
    h: usize,
    t: &DetectorTuning,
) -> GrayImage {
    let low = t.canny_low.max(0.0);
    let high = t.canny_high.max(low);
    let mut out = vec![0u8; w * h];
    if w < 3 || h < 3 || gx.len() != w * h || gy.len() != w * h {
        return GrayImage::from_raw(w as u32, h as u32, out).unwrap_or_default();
    }
    let mag: Vec<f32> = gx
        .iter()
        .zip(gy)
        .map(|(&a, &b)| (a * a + b * b).sqrt())
        .collect();
    // Non-maximum suppression along the gradient, quantised to 0°, 45°,
    // 90°, 135° as imageproc does with atan2 (here by comparing |gy| with
    // tan 22.5° and tan 67.5° times |gx|).
    let (t1, t2) = (22.5f32.to_radians().tan(), 67.5f32.to_radians().tan());
    let mut thin = vec![0.0f32; w * h];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let m = mag[i];
            if m < low {
                continue;
            }
            let (ax, ay) = (gx[i], gy[i]);
            let (fx, fy) = (ax.abs(), ay.abs());
            let (j, k) = if fy < t1 * fx {
                (i - 1, i + 1)
            } else if fy >= t2 * fx {
                (i - w, i + w)
            } else if (ax > 0.0) == (ay > 0.0) {
                // 45°: along (+1, +1).
                (i + w + 1, i - w - 1)
            } else {
                (i + w - 1, i - w + 1)
            };
            if m >= mag[j] && m >= mag[k] {
                thin[i] = m;
            }
        }
    }
    // Hysteresis: grow from every pixel ≥ high through 8-neighbours ≥ low.
    let mut stack = Vec::new();
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            if thin[i] < high || out[i] != 0 {
                continue;
            }
            out[i] = 255;
            stack.push(i);
            while let Some(q) = stack.pop() {
                for n in [
                    q - w - 1,
                    q - w,
                    q - w + 1,
                    q - 1,
                    q + 1,
                    q + w - 1,
                    q + w,
                    q + w + 1,
                ] {
                    if out[n] == 0 && thin[n] >= low && thin[n] > 0.0 {
                        out[n] = 255;
                        stack.push(n);
                    }
                }
            }
        }
    }
    GrayImage::from_raw(w as u32, h as u32, out).unwrap_or_default()
}

/// Sobel gradients of an image, row-major.
#[derive(Debug, Clone)]
pub struct Gradient {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// ∂I/∂x per pixel (Sobel, unnormalised).
    pub gx: Vec<f32>,
    /// ∂I/∂y per pixel.
    pub gy: Vec<f32>,
}

impl Gradient {
    /// Gradient magnitude at pixel index `i`.
    pub fn magnitude(&self, i: usize) -> f32 {
        // √(gx² + gy²) rather than `hypot`: the Sobel values are small
        // (|g| < 2^12), so nothing overflows, and `hypot` is several times
        // slower in this per-pixel loop.
        (self.gx[i] * self.gx[i] + self.gy[i] * self.gy[i]).sqrt()
    }
}

/// 3×3 Sobel gradients (clamp-to-edge borders, as imageproc's).
pub fn sobel(img: &GrayImage) -> Gradient {
    let (gx, gy) = sobel_as(img, |v| v as f32);
    Gradient {
        width: img.width(),
        height: img.height(),
        gx,
        gy,
    }
}

/// The smoothed colour gradient of a view: each of its
/// [`gradient_planes`] smoothed with `sigma` ([`smooth`]) and
/// differentiated ([`sobel`]), the strongest weighted response at each
/// pixel ([`strongest_weighted`]). One plane gives
/// `sobel(&smooth(plane, sigma))` exactly.
pub fn smoothed_gradient(planes: &[GrayImage], sigma: f32, colour_weight: f32) -> Gradient {
    let (w, h) = planes.first().map(|p| p.dimensions()).unwrap_or((0, 0));
    if planes.iter().any(|p| p.dimensions() != (w, h)) {
        return sobel(&GrayImage::new(w, h));
    }
    let gp = gradient_planes(planes, colour_weight);
    let weights: Vec<f32> = gp.iter().map(|(_, w)| *w).collect();
    let per: Vec<(Vec<f32>, Vec<f32>)> = gp
        .iter()
        .map(|(p, _)| {
            let g = sobel(&smooth(p, sigma));
            (g.gx, g.gy)
        })
        .collect();
    let (gx, gy) = strongest_weighted(per, &weights);
    Gradient {
        width: w,
        height: h,
        gx,
        gy,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    #[test]
    fn a_step_has_a_horizontal_gradient_and_an_edge() {
        // Left half 0, right half 200: the Sobel x-response at the step is
        // 4 × 200 = 800 (kernel weights 1 2 1), y-response 0.
        let img = GrayImage::from_fn(20, 20, |x, _| Luma([if x < 10 { 0 } else { 200 }]));
        let g = sobel(&img);
        let i = (10 * 20 + 10) as usize;
        assert_eq!(g.gx[i], 800.0);
        assert_eq!(g.gy[i], 0.0);
        let e = canny(&img, &DetectorTuning::default());
        assert!((0..20).any(|x| e.get_pixel(x, 10)[0] == 255));
        assert_eq!(e.get_pixel(2, 10)[0], 0);
    }

    #[test]
    fn the_colour_gradient_takes_the_strongest_channel() {
        let per = vec![
            (vec![1.0, 0.0], vec![0.0, 2.0]),
            (vec![0.0, -3.0], vec![-2.0, 0.0]),
        ];
        assert_eq!(strongest(&per), (vec![0.0, -3.0], vec![-2.0, 0.0]));
        // Equal grey, different hue: a step in red only and an opposite
        // step in blue is an edge in colour and none in grey.
        let img = RgbImage::from_fn(20, 20, |x, _| {
            image::Rgb(if x < 10 {
                [180, 90, 90]
            } else {
                [60, 115, 200]
            })
        });
        let t = DetectorTuning::default();
        let planes = planes_of_rgb(&img);
        assert_eq!(planes.len(), 3);
        assert!(canny_planes(&planes, &t).contains(&255));
        let no_colour = DetectorTuning {
            colour_gradient_weight: 0.0,
            ..t.clone()
        };
        assert!(canny_planes(&planes, &no_colour).iter().all(|&p| p == 0));
        let grey = grey(&DynamicImage::ImageRgb8(img));
        assert!(canny(&grey, &t).iter().all(|&p| p == 0));
        // One plane (or a grey-valued colour image) is the grey path.
        let g = GrayImage::from_fn(20, 20, |x, y| Luma([((x * 7 + y * 3) % 200) as u8]));
        let rgb = RgbImage::from_fn(20, 20, |x, y| {
            let v = g.get_pixel(x, y)[0];
            image::Rgb([v, v, v])
        });
        assert_eq!(planes_of_rgb(&rgb), vec![g.clone()]);
        assert_eq!(canny_planes(std::slice::from_ref(&g), &t), canny(&g, &t));
        let a = smoothed_gradient(std::slice::from_ref(&g), 1.0, 0.5);
        let b = sobel(&smooth(&g, 1.0));
        assert_eq!((a.gx, a.gy), (b.gx, b.gy));
    }

    proptest::proptest! {
        /// The hand-written blur gives imageproc's output within one grey
        /// level (the kernels' f32 rounding differs in the last bit, which
        /// can flip a truncation), and the Sobel exactly (random images,
        /// the Gaussian widths in use).
        #[test]
        fn blur_and_sobel_match_imageproc(
            w in 1u32..24, h in 1u32..24, seed in 0u64..1000, sigma in proptest::sample::select(vec![1.0f32, 1.4, 2.3]),
        ) {
            let mut s = seed;
            let img = GrayImage::from_fn(w, h, |_, _| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                Luma([(s >> 56) as u8])
            });
            let ours = gaussian(&img, sigma);
            let theirs = imageproc::filter::gaussian_blur_f32(&img, sigma);
            for (a, b) in ours.as_raw().iter().zip(theirs.as_raw()) {
                proptest::prop_assert!((*a as i32 - *b as i32).abs() <= 1, "{} vs {}", a, b);
            }
            let g = sobel(&img);
            let gx = imageproc::gradients::horizontal_sobel(&img);
            let gy = imageproc::gradients::vertical_sobel(&img);
            let gx: Vec<f32> = gx.as_raw().iter().map(|&v| v as f32).collect();
            let gy: Vec<f32> = gy.as_raw().iter().map(|&v| v as f32).collect();
            proptest::prop_assert_eq!(&g.gx, &gx);
            proptest::prop_assert_eq!(&g.gy, &gy);
        }
    }
}
