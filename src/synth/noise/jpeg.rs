//! The sensor model's JPEG round trip without the entropy coder: what
//! `image`'s baseline encoder followed by the zune-jpeg decoder (the
//! crates `image::load_from_memory` uses) do to the pixels, step for step
//! in the same integer arithmetic, with no Huffman coding and no byte
//! stream (issue #16: the encoder's `roundf` per coefficient, its
//! `get_pixel` per sample and the bit writer were most of the stage).
//!
//! Hand-written because no crate offers a JPEG round trip without the
//! entropy coder. The lossy steps, per 8×8 block (4:4:4, as `image`'s
//! encoder writes colour images; blocks past the right or bottom edge
//! repeat the last column or row, as its `pixel_at_or_near` does):
//!
//! 1. RGB → YCbCr in 16-bit fixed point (`image`'s `rgb_to_ycbcr`);
//! 2. the forward DCT, IJG's `jfdctint` (`image`'s `transform::fdct`),
//!    coefficients scaled by 8;
//! 3. quantisation `round((c / 8) / Q)` with the libjpeg quality scaling
//!    of the standard tables (`image`'s `new_with_quality`);
//! 4. dequantisation `k · Q` and zune-jpeg's integer IDCT, which takes a
//!    DC-only, an upper-4×4 or the full transform by the position of the
//!    last non-zero coefficient in zig-zag order (`mcu.rs`), each clamped
//!    to 0–255;
//! 5. YCbCr → RGB in 14-bit fixed point (zune-jpeg's `color_convert`).
//!
//! `tests::matches_the_codec_round_trip` checks it against the codec
//! byte for byte.
//!
//! The forward DCT is a Rust translation of jfdctint.c from the
//! Independent JPEG Group's libjpeg version 9a (via `image`); this
//! software is based in part on the work of the Independent JPEG Group.

use image::RgbImage;

/// The standard luminance quantisation table (ITU T.81 table K.1), in
/// natural order.
#[rustfmt::skip]
const STD_LUMA_QTABLE: [u8; 64] = [
    16, 11, 10, 16,  24,  40,  51,  61,
    12, 12, 14, 19,  26,  58,  60,  55,
    14, 13, 16, 24,  40,  57,  69,  56,
    14, 17, 22, 29,  51,  87,  80,  62,
    18, 22, 37, 56,  68, 109, 103,  77,
    24, 35, 55, 64,  81, 104, 113,  92,
    49, 64, 78, 87, 103, 121, 120, 101,
    72, 92, 95, 98, 112, 100, 103,  99,
];

/// The standard chrominance quantisation table (table K.2).
#[rustfmt::skip]
const STD_CHROMA_QTABLE: [u8; 64] = [
    17, 18, 24, 47, 99, 99, 99, 99,
    18, 21, 26, 66, 99, 99, 99, 99,
    24, 26, 56, 99, 99, 99, 99, 99,
    47, 66, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99,
];

/// Natural index → zig-zag position (the inverse of the zig-zag scan).
#[rustfmt::skip]
const ZIGZAG_POS: [u8; 64] = [
     0,  1,  5,  6, 14, 15, 27, 28,
     2,  4,  7, 13, 16, 26, 29, 42,
     3,  8, 12, 17, 25, 30, 41, 43,
     9, 11, 18, 24, 31, 40, 44, 53,
    10, 19, 23, 32, 39, 45, 52, 54,
    20, 22, 33, 38, 46, 51, 55, 60,
    21, 34, 37, 47, 50, 56, 59, 61,
    35, 36, 48, 49, 57, 58, 62, 63,
];

/// The quantisation table of quality `q` (1–100) from a standard one:
/// libjpeg's scaling, as `image`'s `JpegEncoder::new_with_quality`.
fn scaled_table(base: &[u8; 64], q: u8) -> [i32; 64] {
    let scale = u32::from(q.clamp(1, 100));
    let scale = if scale < 50 {
        5000 / scale
    } else {
        200 - scale * 2
    };
    base.map(|v| ((u32::from(v) * scale + 50) / 100).clamp(1, 255) as i32)
}

/// A bound above every |quantised coefficient| + 0.5 (they are at most
/// 1 024), so that the conversion to an integer is in range whatever the
/// input.
const QUANT_MAX: f32 = 16_777_216.0;

/// One colour channel's quantiser: the table and its values as `f32`.
struct Quantiser {
    q: [i32; 64],
    qf: [f32; 64],
}

impl Quantiser {
    fn new(base: &[u8; 64], quality: u8) -> Self {
        let q = scaled_table(base, quality);
        Quantiser {
            q,
            qf: q.map(|v| v as f32),
        }
    }

    /// Quantises the forward DCT's output (scaled by 8) and dequantises
    /// it in place; returns the zig-zag length the decoder sees (the last
    /// non-zero AC coefficient's zig-zag position + 1, or 1).
    ///
    /// The encoder computes `((c / 8) as f32 / Q).round()`; here
    /// `trunc(|x| + 0.5)` with x's sign, the same value without a libm
    /// call: |c / 8| ≤ 1 024, so x = (c / 8) / Q is either a half-integer
    /// exactly (then both round away from zero) or at least 1 / (2Q)
    /// from one, far more than the f32 rounding of x and of |x| + 0.5.
    #[inline(always)]
    fn round_trip(&self, block: &mut [i32; 64]) -> usize {
        // One branch-free pass the compiler vectorises; the zig-zag
        // position of each non-zero AC coefficient (0 elsewhere) is kept
        // and its maximum taken after.
        let mut zz = [0i32; 64];
        let lanes = block.iter_mut().zip(&self.qf).zip(&self.q);
        for (((c, &qf), &q), (z, &pos)) in lanes.zip(zz.iter_mut().zip(&ZIGZAG_POS)) {
            let x = (*c / 8) as f32 / qf;
            // |x| ≤ 1 024 (an 8-bit block's coefficients, Q ≥ 1), so
            // |x| + 0.5 is finite and inside i32: the unchecked
            // conversion is the checked one's value, and, unlike it, the
            // compiler vectorises it (the checked `as` compiles to four
            // scalar conversions with range tests per four lanes).
            let m = (x.abs() + 0.5).min(QUANT_MAX);
            // SAFETY: `m` is finite and in [0.5, 2^24]: representable in i32.
            let k = unsafe { m.to_int_unchecked::<i32>() };
            let k = if x < 0.0 { -k } else { k };
            *c = k * q;
            *z = if k != 0 { i32::from(pos) } else { 0 };
        }
        // Position 0 (the DC coefficient) is 0 in `zz` either way.
        zz.into_iter().max().unwrap_or(0) as usize + 1
    }
}

/// The decoded image of `img` written as a JPEG of quality `quality`
/// (1–100) by `image`'s encoder and read by zune-jpeg: the same bytes as
/// encoding and decoding, without either.
pub(crate) fn round_trip(img: &RgbImage, quality: u8) -> RgbImage {
    #[cfg(target_arch = "x86_64")]
    if crate::features::edges::has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        return unsafe { round_trip_avx2(img, quality) };
    }
    round_trip_plain(img, quality)
}

/// [`round_trip_plain`] compiled with AVX2 (integer arithmetic and one
/// IEEE division per coefficient: the same bits on any CPU).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn round_trip_avx2(img: &RgbImage, quality: u8) -> RgbImage {
    round_trip_plain(img, quality)
}

/// [`round_trip`] for any CPU.
#[inline(always)]
fn round_trip_plain(img: &RgbImage, quality: u8) -> RgbImage {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let luma = Quantiser::new(&STD_LUMA_QTABLE, quality);
    let chroma = Quantiser::new(&STD_CHROMA_QTABLE, quality);
    let src = img.as_raw();
    let mut out = vec![0u8; w * h * 3];
    let mut planes = [[0u8; 64]; 3];
    let mut coeffs = [[0i32; 64]; 3];
    let mut decoded = [[0i16; 64]; 3];
    for by in (0..h).step_by(8) {
        for bx in (0..w).step_by(8) {
            gather_ycbcr(src, w, h, bx, by, &mut planes);
            for c in 0..3 {
                fdct(&planes[c], &mut coeffs[c]);
                let quant = if c == 0 { &luma } else { &chroma };
                let len = quant.round_trip(&mut coeffs[c]);
                idct(&mut coeffs[c], &mut decoded[c], len);
            }
            let (bw, bh) = ((w - bx).min(8), (h - by).min(8));
            for y in 0..bh {
                let lane = |c: usize| -> &[i16; 8] {
                    decoded[c][y * 8..y * 8 + 8].try_into().expect("8 samples")
                };
                let rgb = ycbcr_to_rgb8(lane(0), lane(1), lane(2));
                let row = &mut out[((by + y) * w + bx) * 3..][..bw * 3];
                for (x, px) in row.chunks_exact_mut(3).enumerate() {
                    px.copy_from_slice(&[rgb[0][x], rgb[1][x], rgb[2][x]]);
                }
            }
        }
    }
    RgbImage::from_raw(w as u32, h as u32, out).expect("w × h × 3 bytes")
}

/// The block at (`bx`, `by`) as Y, Cb and Cr samples, positions past the
/// image taking the nearest pixel inside it (`image`'s
/// `pixel_at_or_near`).
#[inline(always)]
fn gather_ycbcr(src: &[u8], w: usize, h: usize, bx: usize, by: usize, planes: &mut [[u8; 64]; 3]) {
    // Eight pixels of one block row at a time, as arrays the compiler
    // vectorises (the arithmetic is `rgb_to_ycbcr`'s, lane by lane).
    let inside = bx + 8 <= w;
    for y in 0..8 {
        let row = &src[(by + y).min(h - 1) * w * 3..][..w * 3];
        let mut rgb = [[0i32; 8]; 3];
        if inside {
            for (x, p) in row[bx * 3..][..24].chunks_exact(3).enumerate() {
                for c in 0..3 {
                    rgb[c][x] = i32::from(p[c]);
                }
            }
        } else {
            for x in 0..8 {
                let p = &row[(bx + x).min(w - 1) * 3..][..3];
                for c in 0..3 {
                    rgb[c][x] = i32::from(p[c]);
                }
            }
        }
        let [yc, cb, cr] = rgb_to_ycbcr8(&rgb);
        planes[0][y * 8..y * 8 + 8].copy_from_slice(&yc);
        planes[1][y * 8..y * 8 + 8].copy_from_slice(&cb);
        planes[2][y * 8..y * 8 + 8].copy_from_slice(&cr);
    }
}

/// `image`'s encoder colour conversion (BT.601 full range, 16-bit fixed
/// point with rounding) of eight pixels, R, G and B planes in.
#[inline(always)]
fn rgb_to_ycbcr8(rgb: &[[i32; 8]; 3]) -> [[u8; 8]; 3] {
    let mut out = [[0u8; 8]; 3];
    for x in 0..8 {
        let (y, cb, cr) = rgb_to_ycbcr(rgb[0][x], rgb[1][x], rgb[2][x]);
        out[0][x] = y;
        out[1][x] = cb;
        out[2][x] = cr;
    }
    out
}

/// `image`'s encoder colour conversion of one pixel (`image`'s
/// `rgb_to_ycbcr`).
#[inline(always)]
fn rgb_to_ycbcr(r: i32, g: i32, b: i32) -> (u8, u8, u8) {
    const C_YR: i32 = 19595;
    const C_YG: i32 = 38469;
    const C_YB: i32 = 7471;
    const Y_ROUNDING: i32 = (1 << 15) - 1;
    const C_UR: i32 = 11059;
    const C_UG: i32 = 21709;
    const C_UB: i32 = 32768;
    const UV_BIAS_ROUNDING: i32 = (128 * (1 << 16)) + ((1 << 15) - 1);
    const C_VR: i32 = C_UB;
    const C_VG: i32 = 27439;
    const C_VB: i32 = 5329;
    let y = (C_YR * r + C_YG * g + C_YB * b + Y_ROUNDING) >> 16;
    let cb = (-C_UR * r - C_UG * g + C_UB * b + UV_BIAS_ROUNDING) >> 16;
    let cr = (C_VR * r - C_VG * g - C_VB * b + UV_BIAS_ROUNDING) >> 16;
    (y as u8, cb as u8, cr as u8)
}

/// zune-jpeg's colour conversion (14-bit fixed point) of eight pixels,
/// R, G and B planes out (lane by lane, so the compiler vectorises it).
#[inline(always)]
fn ycbcr_to_rgb8(y: &[i16; 8], cb: &[i16; 8], cr: &[i16; 8]) -> [[u8; 8]; 3] {
    let mut out = [[0u8; 8]; 3];
    for x in 0..8 {
        let [r, g, b] = ycbcr_to_rgb(y[x], cb[x], cr[x]);
        out[0][x] = r;
        out[1][x] = g;
        out[2][x] = b;
    }
    out
}

/// zune-jpeg's colour conversion (14-bit fixed point), one pixel.
#[inline(always)]
fn ycbcr_to_rgb(y: i16, cb: i16, cr: i16) -> [u8; 3] {
    const Y_CF: i32 = 16384;
    const CR_CF: i32 = 22970;
    const CB_CF: i32 = 29032;
    const C_G_CR_COEF_1: i32 = -11700;
    const C_G_CB_COEF_2: i32 = -5638;
    const YUV_PREC: i32 = 14;
    const YUV_RND: i32 = (1 << (YUV_PREC - 1)) - 1;
    let (cr, cb) = (i32::from(cr) - 128, i32::from(cb) - 128);
    let y0 = i32::from(y) * Y_CF + YUV_RND;
    let r = (y0 + cr * CR_CF) >> YUV_PREC;
    let g = (y0 + cr * C_G_CR_COEF_1 + cb * C_G_CB_COEF_2) >> YUV_PREC;
    let b = (y0 + cb * CB_CF) >> YUV_PREC;
    [r, g, b].map(|v| v.clamp(0, 255) as u8)
}

const CONST_BITS: i32 = 13;
const PASS1_BITS: i32 = 2;
const FIX_0_298631336: i32 = 2446;
const FIX_0_390180644: i32 = 3196;
const FIX_0_541196100: i32 = 4433;
const FIX_0_765366865: i32 = 6270;
const FIX_0_899976223: i32 = 7373;
const FIX_1_175875602: i32 = 9633;
const FIX_1_501321110: i32 = 12_299;
const FIX_1_847759065: i32 = 15_137;
const FIX_1_961570560: i32 = 16_069;
const FIX_2_053119869: i32 = 16_819;
const FIX_2_562915447: i32 = 20_995;
const FIX_3_072711026: i32 = 25_172;

/// IJG's `jfdctint` forward DCT (`image`'s `transform::fdct`): the
/// coefficients of the level-shifted samples, scaled by 8.
#[inline(always)]
fn fdct(samples: &[u8; 64], coeffs: &mut [i32; 64]) {
    // Pass 1: rows, results scaled by sqrt(8) · 2^PASS1_BITS.
    for y in 0..8 {
        let s = |k: usize| i32::from(samples[y * 8 + k]);
        let c = &mut coeffs[y * 8..y * 8 + 8];
        let (t0, t1, t2, t3) = (s(0) + s(7), s(1) + s(6), s(2) + s(5), s(3) + s(4));
        let (t10, t12, t11, t13) = (t0 + t3, t0 - t3, t1 + t2, t1 - t2);
        let (t0, t1, t2, t3) = (s(0) - s(7), s(1) - s(6), s(2) - s(5), s(3) - s(4));
        c[0] = (t10 + t11 - 8 * 128) << PASS1_BITS;
        c[4] = (t10 - t11) << PASS1_BITS;
        let z1 = (t12 + t13) * FIX_0_541196100 + (1 << (CONST_BITS - PASS1_BITS - 1));
        c[2] = (z1 + t12 * FIX_0_765366865) >> (CONST_BITS - PASS1_BITS);
        c[6] = (z1 - t13 * FIX_1_847759065) >> (CONST_BITS - PASS1_BITS);
        let [o1, o3, o5, o7] = odd_part(t0, t1, t2, t3, CONST_BITS - PASS1_BITS);
        c[1] = o1;
        c[3] = o3;
        c[5] = o5;
        c[7] = o7;
    }
    // Pass 2: columns, the PASS1_BITS scaling removed (overall scale 8).
    for x in (0..8).rev() {
        let c = |k: usize| coeffs[x + 8 * k];
        let (t0, t1, t2, t3) = (c(0) + c(7), c(1) + c(6), c(2) + c(5), c(3) + c(4));
        let t10 = t0 + t3 + (1 << (PASS1_BITS - 1));
        let (t12, t11, t13) = (t0 - t3, t1 + t2, t1 - t2);
        let (t0, t1, t2, t3) = (c(0) - c(7), c(1) - c(6), c(2) - c(5), c(3) - c(4));
        coeffs[x] = (t10 + t11) >> PASS1_BITS;
        coeffs[x + 8 * 4] = (t10 - t11) >> PASS1_BITS;
        let z1 = (t12 + t13) * FIX_0_541196100 + (1 << (CONST_BITS + PASS1_BITS - 1));
        coeffs[x + 8 * 2] = (z1 + t12 * FIX_0_765366865) >> (CONST_BITS + PASS1_BITS);
        coeffs[x + 8 * 6] = (z1 - t13 * FIX_1_847759065) >> (CONST_BITS + PASS1_BITS);
        let [o1, o3, o5, o7] = odd_part(t0, t1, t2, t3, CONST_BITS + PASS1_BITS);
        coeffs[x + 8] = o1;
        coeffs[x + 8 * 3] = o3;
        coeffs[x + 8 * 5] = o5;
        coeffs[x + 8 * 7] = o7;
    }
}

/// The forward DCT's odd part, outputs 1, 3, 5, 7 shifted right by
/// `shift`. jfdctint's fudge factor is 2^(CONST_BITS − PASS1_BITS − 1)
/// in both passes (so, as in `image`'s code, not half of the second
/// pass's shift).
#[inline(always)]
fn odd_part(t0: i32, t1: i32, t2: i32, t3: i32, shift: i32) -> [i32; 4] {
    let (t12, t13) = (t0 + t2, t1 + t3);
    let z1 = (t12 + t13) * FIX_1_175875602 + (1 << (CONST_BITS - PASS1_BITS - 1));
    let t12 = t12 * -FIX_0_390180644 + z1;
    let t13 = t13 * -FIX_1_961570560 + z1;
    let z1 = (t0 + t3) * -FIX_0_899976223;
    let t0 = t0 * FIX_1_501321110 + z1 + t12;
    let t3 = t3 * FIX_0_298631336 + z1 + t13;
    let z1 = (t1 + t2) * -FIX_2_562915447;
    let t1 = t1 * FIX_3_072711026 + z1 + t13;
    let t2 = t2 * FIX_2_053119869 + z1 + t12;
    [t0 >> shift, t1 >> shift, t2 >> shift, t3 >> shift]
}

/// zune-jpeg's choice of inverse DCT by the zig-zag length `len` of the
/// block (`mcu.rs`): DC only, the upper 4×4, or the whole block.
#[inline(always)]
fn idct(coeffs: &mut [i32; 64], out: &mut [i16; 64], len: usize) {
    // Dequantised coefficients are non-zero exactly where the quantised
    // ones are (Q ≥ 1), so `len` ≤ 1 is "all AC coefficients zero", the
    // test zune-jpeg's full IDCT makes again.
    if len <= 1 {
        idct_1x1(coeffs[0], out);
    } else if len <= 10 {
        idct_4x4(coeffs, out);
    } else {
        idct_8x8(coeffs, out);
    }
}

/// zune-jpeg's `SCALE_BITS`: rounding and the +128 level shift of the
/// second pass.
const SCALE_BITS: i32 = 512 + 65536 + (128 << 17);

/// Clamps to a sample.
#[inline(always)]
fn clamp(a: i32) -> i16 {
    a.clamp(0, 255) as i16
}

/// zune-jpeg's `idct_int_1x1`.
#[inline(always)]
fn idct_1x1(dc: i32, out: &mut [i16; 64]) {
    out.fill(((dc.wrapping_add(4).wrapping_add(1024) >> 3).clamp(0, 255)) as i16);
}

/// zune-jpeg's `idct_int` (stb_image's integer IDCT), in wrapping
/// arithmetic as there.
#[inline(always)]
fn idct_8x8(v: &mut [i32; 64], out: &mut [i16; 64]) {
    // Vertical pass.
    for p in 0..8 {
        let col = |k: usize| v[p + 8 * k];
        let r = idct_1d(
            [
                col(0),
                col(1),
                col(2),
                col(3),
                col(4),
                col(5),
                col(6),
                col(7),
            ],
            512,
        );
        for (k, x) in r.into_iter().enumerate() {
            v[p + 8 * k] = x >> 10;
        }
    }
    // Horizontal pass.
    for (row, o) in v.chunks_exact(8).zip(out.chunks_exact_mut(8)) {
        let r = idct_1d(row.try_into().expect("8 coefficients"), SCALE_BITS);
        for (o, x) in o.iter_mut().zip(r) {
            *o = clamp(x >> 17);
        }
    }
}

/// One 1-D pass of zune-jpeg's `idct_int`, before its shift: the eight
/// outputs with `bias` added.
#[inline(always)]
fn idct_1d(s: [i32; 8], bias: i32) -> [i32; 8] {
    let (wa, ws, wm) = (i32::wrapping_add, i32::wrapping_sub, i32::wrapping_mul);
    let p1 = wm(wa(s[2], s[6]), 2217);
    let t2 = wa(p1, wm(s[6], -7567));
    let t3 = wa(p1, wm(s[2], 3135));
    let t0 = wa(s[0], s[4]) << 12;
    let t1 = ws(s[0], s[4]) << 12;
    let x0 = wa(wa(t0, t3), bias);
    let x3 = wa(ws(t0, t3), bias);
    let x1 = wa(wa(t1, t2), bias);
    let x2 = wa(ws(t1, t2), bias);
    let (q0, q1, q2, q3) = (s[7], s[5], s[3], s[1]);
    let p3 = wa(q0, q2);
    let p4 = wa(q1, q3);
    let p1 = wa(q0, q3);
    let p2 = wa(q1, q2);
    let p5 = wm(wa(p3, p4), 4816);
    let p1 = wa(p5, wm(p1, -3685));
    let p2 = wa(p5, wm(p2, -10497));
    let p3 = wm(p3, -8034);
    let p4 = wm(p4, -1597);
    let t3 = wa(wm(q3, 6149), wa(p1, p4));
    let t2 = wa(wm(q2, 12586), wa(p2, p3));
    let t1 = wa(wm(q1, 8410), wa(p2, p4));
    let t0 = wa(wm(q0, 1223), wa(p1, p3));
    [
        wa(x0, t3),
        wa(x1, t2),
        wa(x2, t1),
        wa(x3, t0),
        ws(x3, t0),
        ws(x2, t1),
        ws(x1, t2),
        ws(x0, t3),
    ]
}

/// zune-jpeg's `idct4x4`: the inverse DCT when only the upper-left 4×4
/// coefficients can be non-zero.
#[inline(always)]
fn idct_4x4(v: &mut [i32; 64], out: &mut [i16; 64]) {
    let (wa, ws, wm) = (i32::wrapping_add, i32::wrapping_sub, i32::wrapping_mul);
    // Vertical pass over the first four columns.
    for p in 0..4 {
        let i0 = wa(v[p] << 12, 512);
        let i2 = v[p + 16];
        let p1 = wm(i2, 2217);
        let p3 = wm(i2, 5352);
        let x0 = wa(i0, p3);
        let x1 = wa(i0, p1);
        let x2 = ws(i0, p1);
        let x3 = ws(i0, p3);
        let i4 = v[p + 24];
        let i3 = v[p + 8];
        let p5 = wm(wa(i4, i3), 4816);
        let p1 = wa(p5, wm(i3, -3685));
        let p2 = wa(p5, wm(i4, -10497));
        let t3 = wa(p5, wm(i3, 867));
        let t2 = wa(p5, wm(i4, -5945));
        let t1 = wa(p2, wm(i3, -1597));
        let t0 = wa(p1, wm(i4, -8034));
        let r = [
            wa(x0, t3),
            wa(x1, t2),
            wa(x2, t1),
            wa(x3, t0),
            ws(x3, t0),
            ws(x2, t1),
            ws(x1, t2),
            ws(x0, t3),
        ];
        for (k, x) in r.into_iter().enumerate() {
            v[p + 8 * k] = x >> 10;
        }
    }
    // Horizontal pass.
    for (row, o) in v.chunks_exact(8).zip(out.chunks_exact_mut(8)) {
        let t0 = wa(row[0] << 12, SCALE_BITS);
        let t2 = wm(row[2], 2217);
        let t3 = wm(row[2], 5352);
        let x0 = wa(t0, t3);
        let x3 = ws(t0, t3);
        let x1 = wa(t0, t2);
        let x2 = ws(t0, t2);
        let (i3, i1) = (row[3], row[1]);
        let p5 = wm(wa(i3, i1), 4816);
        let p1 = wa(p5, wm(i1, -3685));
        let p2 = wa(p5, wm(i3, -10497));
        let t3 = wa(p5, wm(i1, 867));
        let t2 = wa(p5, wm(i3, -5945));
        let t1 = wa(p2, wm(i1, -1597));
        let t0 = wa(p1, wm(i3, -8034));
        let r = [
            wa(x0, t3),
            wa(x1, t2),
            wa(x2, t1),
            wa(x3, t0),
            ws(x3, t0),
            ws(x2, t1),
            ws(x1, t2),
            ws(x0, t3),
        ];
        for (o, x) in o.iter_mut().zip(r) {
            *o = clamp(x >> 17);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The codec round trip this module replaces: `image`'s encoder, then
    /// `image`'s decoder (zune-jpeg).
    fn codec_round_trip(img: &RgbImage, q: u8) -> RgbImage {
        let mut bytes = Vec::new();
        let enc = image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, q);
        img.write_with_encoder(enc).expect("encodes");
        image::load_from_memory_with_format(&bytes, image::ImageFormat::Jpeg)
            .expect("decodes")
            .into_rgb8()
    }

    /// A random image: colour, grey (R = G = B) or smooth (a ramp with a
    /// little noise, so that most blocks keep few coefficients).
    fn image(w: u32, h: u32, seed: u64, kind: u8) -> RgbImage {
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 56) as u8
        };
        RgbImage::from_fn(w, h, |x, y| {
            let px = match kind {
                0 => [next(), next(), next()],
                1 => [next(); 3],
                _ => {
                    let base = ((x * 7 + y * 3) % 256) as u8;
                    let n = next() % 8;
                    [base.wrapping_add(n), base / 2 + n, 255 - base]
                }
            };
            image::Rgb(px)
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(96))]
        /// Byte for byte the codec's round trip: odd sizes (partial edge
        /// blocks), colour, grey and smooth images, the sensor levels'
        /// qualities (85, 60) and the extremes.
        #[test]
        fn matches_the_codec_round_trip(
            w in 1u32..41, h in 1u32..41, seed in 0u64..10_000, kind in 0u8..3,
            q in proptest::sample::select(vec![1u8, 25, 50, 60, 85, 95, 100]),
        ) {
            let img = image(w, h, seed, kind);
            let ours = round_trip(&img, q);
            let theirs = codec_round_trip(&img, q);
            proptest::prop_assert_eq!(ours.as_raw(), theirs.as_raw());
        }
    }

    #[test]
    fn the_dispatched_round_trip_is_the_plain_one() {
        for (w, h, kind, q) in [(320, 240, 0u8, 85u8), (67, 41, 2, 60), (9, 13, 1, 1)] {
            let img = image(w, h, 3, kind);
            assert_eq!(
                round_trip(&img, q).as_raw(),
                round_trip_plain(&img, q).as_raw(),
                "{w}×{h} kind {kind}, quality {q}"
            );
        }
    }

    #[test]
    fn a_320_by_240_view_matches_the_codec() {
        for (kind, q) in [(0u8, 85u8), (2, 85), (2, 60), (1, 60)] {
            let img = image(320, 240, 7, kind);
            assert_eq!(
                round_trip(&img, q).as_raw(),
                codec_round_trip(&img, q).as_raw(),
                "kind {kind}, quality {q}"
            );
        }
    }
}
