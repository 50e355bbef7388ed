//! The sensor model: everything that makes a rendered view look like a
//! photograph from a real rig, all drawn from a seeded generator. None of it
//! touches the ground truth.

mod jpeg;

use image::RgbImage;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::features::edges::separable_blur_u8;

/// Named noise levels (`--noise`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NoiseLevel {
    /// A perfect sensor and turntable.
    None,
    /// A good camera in a controlled lab.
    Low,
    /// The default: a webcam-class camera, some flicker, a worn turntable.
    Medium,
    /// Poor light, cheap optics, heavy compression.
    High,
}

impl std::str::FromStr for NoiseLevel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "none" => Ok(NoiseLevel::None),
            "low" => Ok(NoiseLevel::Low),
            "medium" => Ok(NoiseLevel::Medium),
            "high" => Ok(NoiseLevel::High),
            _ => Err(Error::Config {
                name: "noise",
                reason: format!("`{s}` is not one of none, low, medium, high"),
            }),
        }
    }
}

/// Sensor and rig imperfections of one data set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorNoise {
    /// Standard deviation of additive Gaussian pixel noise, grey levels
    /// (0–255), per channel.
    pub gaussian_sigma: f64,
    /// Standard deviation of the Gaussian blur (optics, focus), pixels;
    /// 0 = sharp.
    pub blur_sigma: f64,
    /// Per-frame relative jitter of the key light's intensity (standard
    /// deviation; 0.1 = ±10 %).
    pub light_intensity_jitter: f64,
    /// Per-frame jitter of the key light's direction, degrees (standard
    /// deviation, in azimuth and in elevation).
    pub light_direction_jitter_deg: f64,
    /// Turntable position error, degrees (standard deviation; one step of
    /// a 200-step table is 1.8°).
    pub turntable_jitter_deg: f64,
    /// JPEG quality (1–100) of a compression round trip; `None` = none.
    pub jpeg_quality: Option<u8>,
}

impl SensorNoise {
    /// The settings of a named level.
    pub fn level(level: NoiseLevel) -> Self {
        let (g, b, li, ld, t, q) = match level {
            NoiseLevel::None => (0.0, 0.0, 0.0, 0.0, 0.0, None),
            NoiseLevel::Low => (2.0, 0.5, 0.03, 2.0, 0.3, None),
            NoiseLevel::Medium => (5.0, 0.8, 0.08, 5.0, 0.6, Some(85)),
            NoiseLevel::High => (10.0, 1.2, 0.15, 10.0, 1.0, Some(60)),
        };
        SensorNoise {
            gaussian_sigma: g,
            blur_sigma: b,
            light_intensity_jitter: li,
            light_direction_jitter_deg: ld,
            turntable_jitter_deg: t,
            jpeg_quality: q,
        }
    }

    /// No noise at all.
    pub fn none() -> Self {
        Self::level(NoiseLevel::None)
    }

    /// Checks every knob; errors name the field.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &'static str, x: f64, hi: f64| {
            if x.is_finite() && (0.0..=hi).contains(&x) {
                Ok(())
            } else {
                Err(Error::Config {
                    name,
                    reason: format!("{x} is outside [0, {hi}]"),
                })
            }
        };
        check("gaussian_sigma", self.gaussian_sigma, 128.0)?;
        check("blur_sigma", self.blur_sigma, 20.0)?;
        check("light_intensity_jitter", self.light_intensity_jitter, 1.0)?;
        check(
            "light_direction_jitter_deg",
            self.light_direction_jitter_deg,
            45.0,
        )?;
        check("turntable_jitter_deg", self.turntable_jitter_deg, 180.0)?;
        if let Some(q) = self.jpeg_quality {
            if !(1..=100).contains(&q) {
                return Err(Error::Config {
                    name: "jpeg_quality",
                    reason: format!("quality {q} is outside 1..=100"),
                });
            }
        }
        Ok(())
    }
}

/// A standard normal sample (Box–Muller; written by hand to avoid a
/// `rand_distr` dependency for one function).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Applies the image-side part of the sensor model in camera order: blur
/// (optics), additive noise (sensor), JPEG round trip (encoder). Each
/// stage is its own function ([`blur`], [`add_noise`], [`jpeg_round_trip`])
/// so that `benches/synth.rs` can time them one by one.
pub fn apply_sensor(img: RgbImage, noise: &SensorNoise, rng: &mut ChaCha8Rng) -> Result<RgbImage> {
    apply_sensor_to_blurred(blur(img, noise.blur_sigma), noise, rng)
}

/// [`apply_sensor`] after the optics: `img` already [`blur`]red with
/// `noise.blur_sigma`, then the additive noise and the JPEG round trip.
/// The blur draws nothing from `rng`, so `apply_sensor(img, …)` is
/// `apply_sensor_to_blurred(blur(img, σ), …)` byte for byte: a shading
/// that many views share is blurred once (`experiment::images`, issue #16).
pub fn apply_sensor_to_blurred(
    mut img: RgbImage,
    noise: &SensorNoise,
    rng: &mut ChaCha8Rng,
) -> Result<RgbImage> {
    add_noise(&mut img, noise.gaussian_sigma, rng);
    match noise.jpeg_quality {
        Some(q) => jpeg_round_trip(&img, q),
        None => Ok(img),
    }
}

/// The optics: a Gaussian blur of standard deviation `sigma` pixels (none
/// when `sigma` is 0).
///
/// The same bytes as `imageproc::filter::gaussian_blur_f32` (its kernel,
/// its sums in its order, its rounding: a test checks), computed by
/// [`crate::features::edges::separable_blur_u8`] over whole rows.
pub fn blur(img: RgbImage, sigma: f64) -> RgbImage {
    if sigma > 0.0 {
        let (w, h) = img.dimensions();
        let out = separable_blur_u8(
            img.as_raw(),
            w as usize,
            h as usize,
            3,
            &imageproc_gaussian_kernel(sigma as f32),
        );
        RgbImage::from_raw(w, h, out).unwrap_or(img)
    } else {
        img
    }
}

/// imageproc's `gaussian_kernel_f32` (private there), term for term:
/// radius ⌈2σ⌉, the normal density at each integer offset, normalised to
/// sum 1.
fn imageproc_gaussian_kernel(sigma: f32) -> Vec<f32> {
    let pdf = |x: f32| {
        (sigma * (2.0 * std::f32::consts::PI).sqrt()).recip()
            * (-x.powi(2) / (2.0 * sigma.powi(2))).exp()
    };
    let r = (2.0 * sigma).ceil() as usize;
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

/// The sensor: additive, approximately Gaussian noise of standard
/// deviation `sigma` grey levels on every channel, drawn from `rng` (no
/// draw when `sigma` is 0).
pub fn add_noise(img: &mut RgbImage, sigma: f64, rng: &mut ChaCha8Rng) {
    if sigma <= 0.0 {
        return;
    }
    // Per-pixel noise is approximately Gaussian: the Irwin–Hall sum of
    // four uniforms (16 bits each, one 64-bit draw), scaled to unit
    // variance — indistinguishable here and ten times cheaper than
    // Box–Muller.
    let sigma = sigma as f32 * NOISE_SCALE;
    // The draws a block at a time, as 32-bit words: `fill` yields the
    // stream of one `random::<u64>()` per value (ChaCha's words in order,
    // little-endian), and the words of a [u32] fill are the same bytes,
    // the low half of each u64 first. The arithmetic loop has no
    // generator call in it and vectorises.
    let mut draws = [0u32; 2 * NOISE_BLOCK];
    let data: &mut [u8] = img;
    for chunk in data.chunks_mut(NOISE_BLOCK) {
        let draws = &mut draws[..2 * chunk.len()];
        rng.fill(draws);
        #[cfg(target_arch = "x86_64")]
        if crate::features::edges::has_avx2() {
            // SAFETY: the CPU has AVX2 (checked at run time).
            unsafe { add_noise_block_avx2(chunk, draws, sigma) };
            continue;
        }
        add_noise_block(chunk, draws, sigma);
    }
}

/// [`add_noise_block`] compiled with AVX2 (the same IEEE operations,
/// nothing fused: the same bytes).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn add_noise_block_avx2(chunk: &mut [u8], draws: &[u32], sigma: f32) {
    add_noise_block(chunk, draws, sigma)
}

/// √3 / 65 535: the unit variance of the sum of four 16-bit uniforms
/// (1/σ of the sum of four U(0, 1)), per 16-bit step.
const NOISE_SCALE: f32 = 1.732_050_8 / 65535.0;

/// Samples whose draws are made at once.
const NOISE_BLOCK: usize = 1024;

/// One block of [`add_noise`]: sample k gets the draw of words 2k (low)
/// and 2k + 1 (high). The Irwin–Hall sum fits 18 bits, so it goes to f32
/// through i32 (exact either way, and a vector conversion, unlike u64's);
/// the clamp is `max`/`min` (0 for NaN, as `clamp` then the saturating
/// cast gave) and the conversion unchecked, so the loop vectorises.
#[inline(always)]
#[allow(clippy::manual_clamp)]
fn add_noise_block(chunk: &mut [u8], draws: &[u32], sigma: f32) {
    let half = |w: u32| (w & 0xffff) + (w >> 16);
    for (v, d) in chunk.iter_mut().zip(draws.chunks_exact(2)) {
        let sum = half(d[0]) + half(d[1]);
        let z = sum as i32 as f32 - 2.0 * 65535.0;
        let x = *v as f32 + 0.5 + sigma * z;
        let c = x.max(0.0).min(255.0);
        // SAFETY: `c` is a number in [0, 255]: its truncation fits an i32.
        *v = unsafe { c.to_int_unchecked::<i32>() } as u8;
    }
}

/// The encoder: the image written as a JPEG of quality `q` and read back,
/// as `image`'s JPEG encoder and decoder would, byte for byte, without
/// the entropy coding ([`jpeg`]). The codec rejects an empty image or a
/// side above 65 535 pixels, and so does this.
pub fn jpeg_round_trip(img: &RgbImage, q: u8) -> Result<RgbImage> {
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 || w > u32::from(u16::MAX) || h > u32::from(u16::MAX) {
        return Err(Error::Config {
            name: "jpeg_quality",
            reason: format!(
                "JPEG encoding at quality {q} failed: a {w}×{h} image has no JPEG form \
                 (each side 1 to 65535 pixels)"
            ),
        });
    }
    Ok(jpeg::round_trip(img, q))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`add_noise`] as it was: one u64 draw per sample, the sum through
    /// u64, `clamp` and the saturating cast (the reference of the test
    /// below).
    fn add_noise_reference(img: &mut RgbImage, sigma: f64, rng: &mut ChaCha8Rng) {
        if sigma <= 0.0 {
            return;
        }
        let sigma = sigma as f32 * NOISE_SCALE;
        let mut draws = [0u64; NOISE_BLOCK];
        let data: &mut [u8] = img;
        for chunk in data.chunks_mut(NOISE_BLOCK) {
            let draws = &mut draws[..chunk.len()];
            rng.fill(draws);
            for (v, &r) in chunk.iter_mut().zip(draws.iter()) {
                let sum = (r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48);
                let z = sum as f32 - 2.0 * 65535.0;
                let x = *v as f32 + 0.5 + sigma * z;
                *v = x.clamp(0.0, 255.0) as u8;
            }
        }
    }

    proptest::proptest! {
        /// The vectorised noise is the per-u64 loop's, byte for byte, and
        /// leaves the generator at the same place (random images of 1 to
        /// 3 000 pixels, so blocks end anywhere; sensor levels' σ and a
        /// huge one that saturates).
        #[test]
        fn noise_is_the_per_draw_loop(
            n in 1usize..3_000, seed in 0u64..1000,
            sigma in proptest::sample::select(vec![0.5f64, 2.0, 5.0, 10.0, 128.0]),
        ) {
            use rand::SeedableRng;
            let mut s = seed;
            let img = RgbImage::from_fn(n as u32, 1, |_, _| {
                let mut px = [0u8; 3];
                for c in &mut px {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    *c = (s >> 56) as u8;
                }
                image::Rgb(px)
            });
            let (mut a, mut b) = (img.clone(), img);
            let mut ra = ChaCha8Rng::seed_from_u64(seed);
            let mut rb = ChaCha8Rng::seed_from_u64(seed);
            add_noise(&mut a, sigma, &mut ra);
            add_noise_reference(&mut b, sigma, &mut rb);
            proptest::prop_assert_eq!(a.as_raw(), b.as_raw());
            proptest::prop_assert_eq!(ra.random::<u64>(), rb.random::<u64>());
        }

        /// The row-wise blur is imageproc's, byte for byte (random colour
        /// images, including ones narrower or lower than the kernel, at
        /// the sensor levels' σ and others).
        #[test]
        fn blur_is_imageprocs_gaussian(
            w in 1u32..40, h in 1u32..40, seed in 0u64..1000,
            sigma in proptest::sample::select(vec![0.5f64, 0.8, 1.2, 2.7]),
        ) {
            let mut s = seed;
            let img = RgbImage::from_fn(w, h, |_, _| {
                let mut px = [0u8; 3];
                for c in &mut px {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    *c = (s >> 56) as u8;
                }
                image::Rgb(px)
            });
            let theirs = imageproc::filter::gaussian_blur_f32(&img, sigma as f32);
            let ours = blur(img, sigma);
            proptest::prop_assert_eq!(ours.as_raw(), theirs.as_raw());
        }
    }
}
