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
    match img {
        DynamicImage::ImageRgb8(c) => grey_of_rgb(c),
        _ => img.to_luma8(),
    }
}

/// The grey of a colour image, exactly as [`grey`] of the decoded image
/// (`imageops::grayscale` rounds differently).
pub fn grey_of_rgb(img: &RgbImage) -> GrayImage {
    let (w, h) = img.dimensions();
    let k = image_luma();
    let grey = img
        .as_raw()
        .chunks_exact(3)
        .map(|p| luma_u8(p[0], p[1], p[2], k))
        .collect();
    GrayImage::from_raw(w, h, grey).unwrap_or_else(|| GrayImage::new(w, h))
}

/// The luminance weights `image` 0.25's `to_luma8` applies to an sRGB
/// colour image, bit for bit: derived by moxcms from the BT.709 primaries
/// and the D65 white (`Cicp::derived_luminance`), so not exactly 0.2126,
/// 0.7152 and 0.0722. Read once from `image` itself: its unrounded grey
/// (`to_luma32f`) of each primary, whose channel value 255 times the f32
/// nearest 1/255 is exactly 1.0, is the weight (0 + 1 · k = k).
fn image_luma() -> [f32; 3] {
    static WEIGHTS: std::sync::OnceLock<[f32; 3]> = std::sync::OnceLock::new();
    *WEIGHTS.get_or_init(|| {
        let img = RgbImage::from_fn(3, 1, |x, _| {
            let mut p = [0u8; 3];
            p[x as usize] = 255;
            image::Rgb(p)
        });
        let l = DynamicImage::ImageRgb8(img).to_luma32f();
        let l = l.as_raw();
        [l[0], l[1], l[2]]
    })
}

/// `image`'s grey of one sRGB pixel (its `to_luma8` of an RGB8 image)
/// with the weights `k` ([`image_luma`]):
/// each channel times the f32 nearest 1/255, the weighted sum
/// accumulated from 0 in channel order with a separate multiply and add
/// (`image` fuses them only when built for a target with FMA, which the
/// baseline x86-64 target is not), times 255, rounded half away from zero
/// and saturated to 8 bits — without `f32::round`, a libm call on the
/// baseline target, so that the loops calling it vectorise.
#[inline(always)]
fn luma_u8(r: u8, g: u8, b: u8, k: [f32; 3]) -> u8 {
    const INV: f32 = 1.0 / 255.0;
    let l = (r as f32 * INV) * k[0];
    let l = l + (g as f32 * INV) * k[1];
    let l = l + (b as f32 * INV) * k[2];
    round_saturate_u8(l * 255.0)
}

/// `x.round() as u8` (round half away from zero, then the saturating
/// conversion: 0 below, 255 above, 0 for NaN) without a libm call or a
/// scalar conversion: the value clamped to [0, 255] first (`max` gives 0
/// for NaN, as the cast does), its truncation t, plus one when the exact
/// fraction reaches ½. Clamping before rounding changes nothing: every x
/// ≥ 254.5 rounds to at least 255 and every x < 0.5 to at most 0.
#[inline(always)]
#[allow(clippy::manual_clamp)]
fn round_saturate_u8(x: f32) -> u8 {
    let c = x.max(0.0).min(255.0);
    // SAFETY: `c` is a number in [0, 255], so its truncation fits an i32.
    let t = unsafe { c.to_int_unchecked::<i32>() };
    (t + i32::from(c - t as f32 >= 0.5)) as u8
}

/// The planes the detectors read: the three colour channels of a colour
/// image, or one plane when every pixel is grey (R = G = B, or a grey
/// image). A grey-valued colour image thus gives exactly the grey image's
/// results (the Rec. 709 luma of (g, g, g) is g).
pub fn planes_of_rgb(img: &RgbImage) -> Vec<GrayImage> {
    let (w, h) = img.dimensions();
    let raw = img.as_raw();
    if raw.chunks_exact(3).all(|p| p[0] == p[1] && p[1] == p[2]) {
        let grey = raw.chunks_exact(3).map(|p| p[0]).collect();
        return vec![GrayImage::from_raw(w, h, grey).unwrap_or_else(|| GrayImage::new(w, h))];
    }
    // One pass over the interleaved pixels into three planes (written
    // through zipped slices, not pushed: no capacity test per byte).
    let n = raw.len() / 3;
    let (mut r, mut g, mut b) = (vec![0u8; n], vec![0u8; n], vec![0u8; n]);
    for (((p, r), g), b) in raw
        .chunks_exact(3)
        .zip(r.iter_mut())
        .zip(g.iter_mut())
        .zip(b.iter_mut())
    {
        *r = p[0];
        *g = p[1];
        *b = p[2];
    }
    [r, g, b]
        .into_iter()
        .map(|c| GrayImage::from_raw(w, h, c).unwrap_or_else(|| GrayImage::new(w, h)))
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
/// conversion, so it equals the grey of the decoded colour image): one
/// pass over the planes ([`luma_u8`]; `tests::luma_is_images_to_luma8_for_every_colour`
/// checks all 2²⁴ colours against `to_luma8`).
pub fn luma_of(planes: &[GrayImage]) -> GrayImage {
    let [r, g, b] = planes else {
        return planes.first().cloned().unwrap_or_default();
    };
    let (w, h) = r.dimensions();
    if g.dimensions() != (w, h) || b.dimensions() != (w, h) {
        return GrayImage::new(w, h);
    }
    let mut out = vec![0u8; r.len()];
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        unsafe { luma_planes_avx2(&mut out, r, g, b) };
        return GrayImage::from_raw(w, h, out).unwrap_or_else(|| GrayImage::new(w, h));
    }
    luma_planes(&mut out, r, g, b);
    GrayImage::from_raw(w, h, out).unwrap_or_else(|| GrayImage::new(w, h))
}

/// [`luma_u8`] of each pixel of three planes.
#[inline(always)]
fn luma_planes(out: &mut [u8], r: &[u8], g: &[u8], b: &[u8]) {
    let k = image_luma();
    for (o, ((&r, &g), &b)) in out.iter_mut().zip(r.iter().zip(g.iter()).zip(b.iter())) {
        *o = luma_u8(r, g, b, k);
    }
}

/// [`luma_planes`] compiled with AVX2 ([`has_avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn luma_planes_avx2(out: &mut [u8], r: &[u8], g: &[u8], b: &[u8]) {
    luma_planes(out, r, g, b)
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
    let mut cr = vec![0u8; r.len()];
    let mut cg = vec![0u8; r.len()];
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        unsafe { chromaticity_planes_avx2([&mut cr, &mut cg], [r, g, b]) };
    } else {
        chromaticity_planes([&mut cr, &mut cg], [r, g, b]);
    }
    #[cfg(not(target_arch = "x86_64"))]
    chromaticity_planes([&mut cr, &mut cg], [r, g, b]);
    [cr, cg]
        .into_iter()
        .map(|v| GrayImage::from_raw(w, h, v).unwrap_or_else(|| GrayImage::new(w, h)))
        .collect()
}

/// The two [`chromaticity`] planes of three colour planes.
#[inline(always)]
fn chromaticity_planes([cr, cg]: [&mut [u8]; 2], [r, g, b]: [&[u8]; 3]) {
    for ((or, og), ((&r, &g), &b)) in cr
        .iter_mut()
        .zip(cg.iter_mut())
        .zip(r.iter().zip(g.iter()).zip(b.iter()))
    {
        let s = r as f32 + g as f32 + b as f32 + CHROMA_DARK_OFFSET;
        // 255 · r / s is in [0, 255) (s > r), where the clamp of
        // `round_saturate_u8` changes nothing.
        *or = round_saturate_u8(255.0 * r as f32 / s);
        *og = round_saturate_u8(255.0 * g as f32 / s);
    }
}

/// [`chromaticity_planes`] compiled with AVX2 ([`has_avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn chromaticity_planes_avx2(out: [&mut [u8]; 2], planes: [&[u8]; 3]) {
    chromaticity_planes(out, planes)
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

/// Clamp to [0, 255] and truncate, as imageproc's `Clamp<f32> for u8`
/// (255 for NaN, as there: `min` returns the number), without branches so
/// that the loops calling it vectorise.
#[inline(always)]
fn to_u8(x: f32) -> u8 {
    clamp_truncate(x) as u8
}

/// [`to_u8`] as an f32 (the intermediate image of [`separable_blur_u8`]).
#[inline(always)]
fn to_u8_f32(x: f32) -> f32 {
    clamp_truncate(x) as f32
}

/// `x` clamped to [0, 255] (255 for NaN) and truncated towards zero.
#[inline(always)]
// Not `f32::clamp`: it returns NaN for NaN, and the unchecked conversion
// below needs a number.
#[allow(clippy::manual_clamp)]
fn clamp_truncate(x: f32) -> i32 {
    let c = x.min(255.0).max(0.0);
    // SAFETY: `c` is a number in [0, 255] (`min` and `max` return the
    // number when one side is NaN), so it is finite and its truncation
    // fits an i32. A checked `as` cast is a saturating conversion that
    // the compiler does not vectorise (four scalar conversions per four
    // lanes); this one is one `cvttps2dq` per four lanes.
    unsafe { c.to_int_unchecked::<i32>() }
}

/// Separable Gaussian blur (σ > 0), clamp-to-edge borders, each pass
/// rounded to 8 bits: imageproc's algorithm (`gaussian_blur_f32`) with
/// this module's kernel ([`gaussian_kernel`], which differs from
/// imageproc's in the last bit, so the two agree within one grey level).
pub fn gaussian(img: &GrayImage, sigma: f32) -> GrayImage {
    let (w, h) = (img.width() as usize, img.height() as usize);
    if w == 0 || h == 0 || !(sigma > 0.0 && sigma.is_finite()) {
        return img.clone();
    }
    let out = separable_blur_u8(img.as_raw(), w, h, 1, &gaussian_kernel(sigma));
    GrayImage::from_raw(w as u32, h as u32, out).unwrap_or_else(|| img.clone())
}

/// imageproc's separable filter (`separable_filter_equal` with an f32
/// kernel) of an 8-bit image of `w` × `h` pixels with `ch` interleaved
/// channels: per channel, a horizontal then a vertical pass, each sum
/// started at 0 and accumulated tap by tap in kernel order
/// (`acc + p · k`), clamp-to-edge borders, each pass truncated and clamped
/// to 8 bits. The same sums in the same order as imageproc's per-pixel
/// loops, so the same bytes; written over whole padded rows (each pixel
/// converted to f32 once, the intermediate image kept as f32) so that the
/// inner loops vectorise. Hand-written: imageproc's generic filter is
/// several times slower and no maintained crate has this exact rounding.
pub fn separable_blur_u8(src: &[u8], w: usize, h: usize, ch: usize, kernel: &[f32]) -> Vec<u8> {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        return unsafe { separable_blur_u8_avx2(src, w, h, ch, kernel) };
    }
    separable_blur_u8_plain(src, w, h, ch, kernel)
}

/// True when the CPU running this has AVX2 (x86-64 only; detected once
/// and cached by the standard library). The hot loops of the view
/// pipeline are compiled twice, for the baseline target and with AVX2,
/// and run the second where it can: the same operations in the same
/// order on wider vectors (integer arithmetic and separate IEEE multiplies
/// and adds — no FMA is enabled, so nothing is fused), hence the same
/// bits; each pair has a test comparing them.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

/// [`separable_blur_u8_plain`] compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn separable_blur_u8_avx2(src: &[u8], w: usize, h: usize, ch: usize, kernel: &[f32]) -> Vec<u8> {
    separable_blur_u8_plain(src, w, h, ch, kernel)
}

/// [`separable_blur_u8`] for any x86-64 (or other) CPU.
#[inline(always)]
fn separable_blur_u8_plain(src: &[u8], w: usize, h: usize, ch: usize, kernel: &[f32]) -> Vec<u8> {
    let n = w * ch;
    if n == 0 || h == 0 || src.len() != n * h || kernel.is_empty() {
        return src.to_vec();
    }
    let r = kernel.len() / 2;
    // One row padded by r clamped pixels on each side, as f32.
    let mut pad = vec![0.0f32; (w + 2 * r) * ch];
    let mut acc = vec![0.0f32; n];
    let mut tmp = vec![0.0f32; n * h];
    // Where each tap's source row starts, reused across rows.
    let mut starts: Vec<usize> = Vec::with_capacity(kernel.len());
    for (row, t) in src.chunks_exact(n).zip(tmp.chunks_exact_mut(n)) {
        let (left, rest) = pad.split_at_mut(r * ch);
        let (mid, right) = rest.split_at_mut(n);
        for (p, &v) in mid.iter_mut().zip(row) {
            *p = v as f32;
        }
        for px in left.chunks_exact_mut(ch) {
            px.copy_from_slice(&mid[..ch]);
        }
        for px in right.chunks_exact_mut(ch) {
            px.copy_from_slice(&mid[n - ch..]);
        }
        starts.clear();
        starts.extend((0..kernel.len()).map(|i| i * ch));
        weighted_sum(t, &pad, &starts, kernel);
        for t in t.iter_mut() {
            *t = to_u8_f32(*t);
        }
    }
    let mut out = vec![0u8; n * h];
    for (y, o) in out.chunks_exact_mut(n).enumerate() {
        starts.clear();
        starts.extend((0..kernel.len()).map(|i| (y + i).saturating_sub(r).min(h - 1) * n));
        weighted_sum(&mut acc, &tmp, &starts, kernel);
        for (o, &a) in o.iter_mut().zip(&acc) {
            *o = to_u8(a);
        }
    }
    out
}

/// Lanes of one block of [`weighted_sum`]: its accumulators stay in
/// registers across the taps.
const BLOCK_LANES: usize = 16;

/// The most taps [`weighted_sum`] blocks (radius 16, σ ≤ 8 px; wider
/// kernels are summed tap by tap, the same sums).
const MAX_TAPS: usize = 33;

/// `out[j] = Σ_i src[starts[i] + j] · kernel[i]`, summed from 0 in the kernel's
/// order with a separate multiply and add (the same sums as one
/// `acc[j] += src[starts[i] + j] · kernel[i]` pass per tap, so the same bits), a
/// block of [`BLOCK_LANES`] outputs at a time with the block's sums kept
/// in registers over all taps, so that it vectorises without storing and
/// reloading the accumulators once per tap.
#[inline(always)]
fn weighted_sum(out: &mut [f32], src: &[f32], starts: &[usize], kernel: &[f32]) {
    let n = out.len();
    let mut taps = [&src[..0]; MAX_TAPS];
    if kernel.len() > MAX_TAPS {
        // A wide kernel (σ > 8 px): tap by tap.
        out.iter_mut().for_each(|a| *a = 0.0);
        for (&s0, &kv) in starts.iter().zip(kernel) {
            for (a, &s) in out.iter_mut().zip(&src[s0..s0 + n]) {
                *a += s * kv;
            }
        }
        return;
    }
    for (t, &s0) in taps.iter_mut().zip(starts) {
        *t = &src[s0..s0 + n];
    }
    let taps = &taps[..kernel.len()];
    let blocks = n / BLOCK_LANES;
    for (b, o) in out.chunks_exact_mut(BLOCK_LANES).enumerate() {
        let mut a = [0.0f32; BLOCK_LANES];
        for (t, &kv) in taps.iter().zip(kernel) {
            let s: &[f32; BLOCK_LANES] = t[b * BLOCK_LANES..][..BLOCK_LANES]
                .try_into()
                .expect("block of BLOCK_LANES");
            for j in 0..BLOCK_LANES {
                a[j] += s[j] * kv;
            }
        }
        o.copy_from_slice(&a);
    }
    for j in blocks * BLOCK_LANES..n {
        let mut a = 0.0f32;
        for (t, &kv) in taps.iter().zip(kernel) {
            a += t[j] * kv;
        }
        out[j] = a;
    }
}

/// 3×3 Sobel responses (x, y) with clamp-to-edge borders, row-major, each
/// converted by `f` as it is written.
fn sobel_as<T: Copy + Default>(img: &GrayImage, f: impl Fn(i32) -> T) -> (Vec<T>, Vec<T>) {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut gx = vec![T::default(); w * h];
    let mut gy = vec![T::default(); w * h];
    if w == 0 || h == 0 {
        return (gx, gy);
    }
    for (y, (ox, oy)) in gx
        .chunks_exact_mut(w)
        .zip(gy.chunks_exact_mut(w))
        .enumerate()
    {
        sobel_row(img, y, ox, oy, &f);
    }
    (gx, gy)
}

/// Row `y` of [`sobel_as`] (`ox`, `oy`: that row, `w` long).
#[inline(always)]
fn sobel_row<T>(img: &GrayImage, y: usize, ox: &mut [T], oy: &mut [T], f: &impl Fn(i32) -> T) {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let p = img.as_raw();
    let (ym, yp) = (y.saturating_sub(1), (y + 1).min(h - 1));
    let (a, b, c) = (&p[ym * w..][..w], &p[y * w..][..w], &p[yp * w..][..w]);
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

/// [`strongest_weighted`] of the [`sobel`] gradients of `planes` (equal
/// sizes), one row at a time: the same values (each response converted
/// to f32, scaled by its weight when that is not 1, the first plane of
/// largest squared magnitude), without a full-size gradient per plane.
fn strongest_sobel(planes: &[GrayImage], weights: &[f32]) -> Gradient {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        return unsafe { strongest_sobel_avx2(planes, weights) };
    }
    strongest_sobel_plain(planes, weights)
}

/// [`strongest_sobel_plain`] compiled with AVX2 ([`has_avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn strongest_sobel_avx2(planes: &[GrayImage], weights: &[f32]) -> Gradient {
    strongest_sobel_plain(planes, weights)
}

/// [`strongest_sobel`] for any CPU.
#[inline(always)]
fn strongest_sobel_plain(planes: &[GrayImage], weights: &[f32]) -> Gradient {
    let (w, h) = planes.first().map(|p| p.dimensions()).unwrap_or((0, 0));
    let (wu, hu) = (w as usize, h as usize);
    let mut gx = vec![0.0f32; wu * hu];
    let mut gy = vec![0.0f32; wu * hu];
    if wu > 0 && hu > 0 {
        let (mut rx, mut ry, mut best) = (vec![0.0f32; wu], vec![0.0f32; wu], vec![0.0f32; wu]);
        let scale = |rx: &mut [f32], ry: &mut [f32], wt: f32| {
            if wt != 1.0 {
                rx.iter_mut().for_each(|v| *v *= wt);
                ry.iter_mut().for_each(|v| *v *= wt);
            }
        };
        for (y, (ox, oy)) in gx
            .chunks_exact_mut(wu)
            .zip(gy.chunks_exact_mut(wu))
            .enumerate()
        {
            let mut pw = planes.iter().zip(weights);
            let Some((p0, &w0)) = pw.next() else {
                break;
            };
            sobel_row(p0, y, ox, oy, &|v| v as f32);
            scale(ox, oy, w0);
            for ((m, &a), &b) in best.iter_mut().zip(ox.iter()).zip(oy.iter()) {
                *m = a * a + b * b;
            }
            for (p, &wt) in pw {
                sobel_row(p, y, &mut rx, &mut ry, &|v| v as f32);
                scale(&mut rx, &mut ry, wt);
                for (((m, (gx, gy)), &a), &b) in best
                    .iter_mut()
                    .zip(ox.iter_mut().zip(oy.iter_mut()))
                    .zip(rx.iter())
                    .zip(ry.iter())
                {
                    let q = a * a + b * b;
                    if q > *m {
                        *m = q;
                        *gx = a;
                        *gy = b;
                    }
                }
            }
        }
    }
    Gradient {
        width: w,
        height: h,
        gx,
        gy,
    }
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
    canny_of_gradient_planes(&gradient_planes(planes, t.colour_gradient_weight), t)
}

/// [`canny_planes`] from the view's [`gradient_planes`] already made (the
/// extraction makes them once for Canny and [`smoothed_gradient`]).
pub fn canny_of_gradient_planes(gp: &[(GrayImage, f32)], t: &DetectorTuning) -> GrayImage {
    let (w, h) = gp
        .first()
        .map(|(p, _)| (p.width() as usize, p.height() as usize))
        .unwrap_or((0, 0));
    if w < 3
        || h < 3
        || gp
            .iter()
            .any(|(p, _)| p.dimensions() != gp[0].0.dimensions())
    {
        return GrayImage::from_raw(w as u32, h as u32, vec![0u8; w * h]).unwrap_or_default();
    }
    let weights: Vec<f32> = gp.iter().map(|(_, w)| *w).collect();
    let blurred: Vec<GrayImage> = gp.iter().map(|(p, _)| gaussian(p, CANNY_SIGMA)).collect();
    let g = strongest_sobel(&blurred, &weights);
    canny_from_gradient(&g.gx, &g.gy, w, h, t)
}

/// [`canny_of_gradient_planes`] for a view whose [`smoothed_gradient_of`]
/// the same planes, `grad`, was made with smoothing `grad_sigma`: when
/// that is Canny's own σ ([`CANNY_SIGMA`], the default smoothing) the
/// per-plane blur, Sobel and strongest response are the same computation,
/// so `grad` is reused (the same edges, half the work); otherwise Canny
/// blurs the planes itself.
pub fn canny_reusing(
    gp: &[(GrayImage, f32)],
    grad: &Gradient,
    grad_sigma: f32,
    t: &DetectorTuning,
) -> GrayImage {
    let same_size = gp
        .first()
        .is_some_and(|(p, _)| p.dimensions() == (grad.width, grad.height));
    if grad_sigma == CANNY_SIGMA && same_size {
        canny_from_gradient(
            &grad.gx,
            &grad.gy,
            grad.width as usize,
            grad.height as usize,
            t,
        )
    } else {
        canny_of_gradient_planes(gp, t)
    }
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
    smoothed_gradient_of(&gradient_planes(planes, colour_weight), sigma)
}

/// [`smoothed_gradient`] from the view's [`gradient_planes`] already made.
pub fn smoothed_gradient_of(gp: &[(GrayImage, f32)], sigma: f32) -> Gradient {
    let (w, h) = gp.first().map(|(p, _)| p.dimensions()).unwrap_or((0, 0));
    if gp.iter().any(|(p, _)| p.dimensions() != (w, h)) {
        return sobel(&GrayImage::new(w, h));
    }
    let weights: Vec<f32> = gp.iter().map(|(_, w)| *w).collect();
    let blurred: Vec<GrayImage> = gp.iter().map(|(p, _)| smooth(p, sigma)).collect();
    strongest_sobel(&blurred, &weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_planes_of_a_colour_image_are_its_channels() {
        let img = RgbImage::from_fn(5, 3, |x, y| image::Rgb([x as u8, y as u8, (x * y) as u8]));
        let p = planes_of_rgb(&img);
        assert_eq!(p.len(), 3);
        for (c, plane) in p.iter().enumerate() {
            for (x, y, px) in img.enumerate_pixels() {
                assert_eq!(plane.get_pixel(x, y)[0], px[c]);
            }
        }
        let grey = RgbImage::from_fn(4, 2, |x, y| image::Rgb([(x + y) as u8; 3]));
        assert_eq!(planes_of_rgb(&grey).len(), 1);
    }
    use image::Luma;

    /// Every 8-bit colour, one per pixel of a 4096 × 4096 image.
    fn all_colours() -> RgbImage {
        RgbImage::from_fn(4096, 4096, |x, y| {
            let v = y * 4096 + x;
            image::Rgb([(v >> 16) as u8, (v >> 8) as u8, v as u8])
        })
    }

    #[test]
    fn luma_weights_are_near_rec_709s() {
        for (k, want) in image_luma().into_iter().zip([0.2126, 0.7152, 0.0722]) {
            assert!((k - want).abs() < 1e-4, "{k} against {want}");
        }
    }

    #[test]
    fn luma_is_images_to_luma8_for_every_colour() {
        let img = all_colours();
        let theirs = DynamicImage::ImageRgb8(img.clone()).to_luma8();
        assert_eq!(grey_of_rgb(&img), theirs);
        let p = planes_of_rgb(&img);
        assert_eq!(luma_of(&p), theirs);
        // The baseline loop too (the dispatched one may be AVX2's).
        let mut plain = vec![0u8; p[0].len()];
        luma_planes(&mut plain, &p[0], &p[1], &p[2]);
        assert_eq!(plain, theirs.as_raw().as_slice());
        assert_eq!(grey(&DynamicImage::ImageRgb8(img)), theirs);
    }

    #[test]
    fn chromaticity_is_the_rounded_ratio_for_every_colour() {
        let img = all_colours();
        let p = planes_of_rgb(&img);
        let c = chromaticity(&p);
        let (mut pr, mut pg) = (vec![0u8; p[0].len()], vec![0u8; p[0].len()]);
        chromaticity_planes([&mut pr, &mut pg], [&p[0], &p[1], &p[2]]);
        assert_eq!(
            (pr.as_slice(), pg.as_slice()),
            (c[0].as_raw().as_slice(), c[1].as_raw().as_slice())
        );
        for (i, px) in img.pixels().enumerate() {
            let [r, g, b] = px.0.map(|v| v as f32);
            let s = r + g + b + CHROMA_DARK_OFFSET;
            let want = [(255.0 * r / s).round() as u8, (255.0 * g / s).round() as u8];
            assert_eq!([c[0].as_raw()[i], c[1].as_raw()[i]], want, "{:?}", px.0);
        }
    }

    #[test]
    fn saturating_rounding_is_round_then_cast() {
        let mut vals = vec![f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, 0.0];
        for k in -4..=260 {
            let h = k as f32 + 0.5;
            vals.extend([h.next_down(), h, h.next_up(), k as f32]);
        }
        let mut x = -3.0f32;
        while x < 260.0 {
            vals.push(x);
            x += 0.001_7;
        }
        for v in vals {
            assert_eq!(round_saturate_u8(v), v.round() as u8, "{v}");
        }
    }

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

    #[test]
    fn canny_reusing_the_smoothed_gradient_gives_the_same_edges() {
        // A colour image with hue and grey steps and some texture.
        let img = RgbImage::from_fn(40, 30, |x, y| {
            let v = ((x * 37 + y * 91) % 23) as u8;
            image::Rgb(if (x as i32 - 20).pow(2) + (y as i32 - 15).pow(2) < 90 {
                [180 + v, 90, 90]
            } else if x < 12 {
                [60, 115 + v, 200]
            } else {
                [100 + v, 100, 100 + v]
            })
        });
        let t = DetectorTuning::default();
        assert_eq!(t.smoothing_sigma, CANNY_SIGMA);
        let planes = planes_of_rgb(&img);
        let gp = gradient_planes(&planes, t.colour_gradient_weight);
        let grad = smoothed_gradient_of(&gp, t.smoothing_sigma);
        let reused = canny_reusing(&gp, &grad, t.smoothing_sigma, &t);
        assert!(reused.contains(&255));
        assert_eq!(reused, canny_planes(&planes, &t));
        // Another smoothing: Canny blurs with its own σ.
        let grad2 = smoothed_gradient_of(&gp, 2.0);
        assert_eq!(
            canny_reusing(&gp, &grad2, 2.0, &t),
            canny_planes(&planes, &t)
        );
    }

    proptest::proptest! {
        /// The dispatched blur and strongest gradient (AVX2 where the CPU
        /// has it) are the baseline code's, bit for bit: random images of
        /// one and three channels, kernels of 3 to 41 taps (past
        /// `MAX_TAPS`, the tap-by-tap path), weights 1 and others.
        #[test]
        fn dispatched_loops_are_the_plain_ones(
            w in 1usize..70, h in 1usize..20, seed in 0u64..1000,
            ch in proptest::sample::select(vec![1usize, 3]),
            sigma in proptest::sample::select(vec![0.5f32, 0.8, 1.4, 2.7, 10.0]),
            wt in proptest::sample::select(vec![1.0f32, 0.5, 2.5]),
        ) {
            let mut s = seed;
            let mut byte = || {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 56) as u8
            };
            let src: Vec<u8> = (0..w * h * ch).map(|_| byte()).collect();
            let k = gaussian_kernel(sigma);
            proptest::prop_assert_eq!(
                separable_blur_u8(&src, w, h, ch, &k),
                separable_blur_u8_plain(&src, w, h, ch, &k)
            );
            let planes: Vec<GrayImage> = (0..3)
                .map(|_| GrayImage::from_fn(w as u32, h as u32, |_, _| Luma([byte()])))
                .collect();
            let weights = [1.0, wt, wt];
            let (a, b) = (strongest_sobel(&planes, &weights), strongest_sobel_plain(&planes, &weights));
            proptest::prop_assert_eq!((a.gx, a.gy), (b.gx, b.gy));
        }

        /// The row-at-a-time strongest gradient is the per-plane Sobel
        /// gradients' [`strongest_weighted`], bit for bit (random planes
        /// and weights, one to three planes, weight 1 included).
        #[test]
        fn strongest_sobel_is_strongest_weighted_of_the_planes(
            w in 1u32..24, h in 1u32..24, seed in 0u64..1000, n in 1usize..4,
            wt in proptest::sample::select(vec![1.0f32, 0.5, 2.5]),
        ) {
            let mut s = seed;
            let planes: Vec<GrayImage> = (0..n)
                .map(|_| GrayImage::from_fn(w, h, |_, _| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    Luma([(s >> 56) as u8])
                }))
                .collect();
            let weights: Vec<f32> = (0..n).map(|k| if k == 0 { 1.0 } else { wt }).collect();
            let per: Vec<(Vec<f32>, Vec<f32>)> = planes
                .iter()
                .map(|p| sobel_as(p, |v| v as f32))
                .collect();
            let (gx, gy) = strongest_weighted(per, &weights);
            let g = strongest_sobel(&planes, &weights);
            proptest::prop_assert_eq!(g.gx, gx);
            proptest::prop_assert_eq!(g.gy, gy);
        }

        /// The hand-written blur gives imageproc's output within two grey
        /// levels (the kernels' f32 rounding differs in the last bit, which
        /// can flip the truncation of each of the two passes: a 1×1 image
        /// at σ 2.3 gives 239 against imageproc's 241), and the Sobel
        /// exactly (random images, the Gaussian widths in use). With
        /// imageproc's own kernel the blur is byte-identical
        /// (`synth::noise`'s test).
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
                proptest::prop_assert!((*a as i32 - *b as i32).abs() <= 2, "{} vs {}", a, b);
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
