//! Model Bases I and II through the whole image pipeline: render every
//! turntable view of every object with the synthetic renderer, extract its
//! feature vector with the detectors, and assemble one model base (raw
//! aspect data with exact truth) per data set.
//!
//! What a data set varies. A view's image is the shading of the object at
//! its (jittered) turntable angle under (jittered) studio lights, followed by
//! the pixel-level sensor model (blur, Gaussian noise, JPEG round trip).
//! Shading dominates the cost of rendering, so with
//! [`ImageExperiment::shading_variants`] = V > 0 each (object, step) is
//! shaded V times, each with its own turntable and lighting jitter drawn
//! from the run's seed, and every data set picks one of the V shadings per
//! view at random and applies fresh sensor noise to it. Data sets then
//! differ in pixel noise at every view and in which of V jitters each view
//! got — not in a fresh jitter per view (with fewer data sets than V, only
//! as many shadings as data sets are drawn). V = 0 re-shades every view of
//! every data set (exactly [`crate::synth::render_view`], slower).
//!
//! The truth is the renderer's exact ground truth at the nominal angle and
//! the camera's image size, with the same [`DetectorConfig`] the detectors
//! count by ([`scaled_detector`] scales its pixel lengths with the image).

use image::RgbImage;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::features::config::DetectorConfig;
use crate::features::tuning::DetectorTuning;
use crate::features::{feature_vector, Backend, ExtractorConfig};
use crate::labels::{FeatureVector, ModelBase, RawAspectData, Topology};
use crate::synth::noise::{apply_sensor_to_blurred, blur, standard_normal};
use crate::synth::render::{shade_view, Lighting};
use crate::synth::{
    render_view, truth_sequence, view_seed, Model, ModelBaseKind, NoiseLevel, SensorNoise,
    TurntableCamera,
};

/// Default image width of the table runs (pixels). Half the renderer's
/// default 320×240: extraction cost grows with the pixel count, and the full
/// Table I run (140 000 views) must fit in 10 minutes on two cores
/// (docs/tables.md has the measurement).
pub const DEFAULT_TABLE_WIDTH: u32 = 160;
/// Default image height of the table runs (pixels).
pub const DEFAULT_TABLE_HEIGHT: u32 = 120;
/// Width the [`DetectorConfig`] defaults were chosen for (pixels).
pub const DETECTOR_REFERENCE_WIDTH: u32 = 320;
/// Default number of shading variants per (object, step).
pub const DEFAULT_SHADING_VARIANTS: usize = 4;
/// Salt that separates the shading seeds from the sensor-noise seeds.
const SHADING_SALT: u64 = 0x5ead_e5a1_7000_0000;

/// Scales the pixel lengths of `cfg` (line length, merge distance and gap,
/// circle radius) by `factor` and its region area by `factor²`, so that a
/// smaller image counts the same things as the reference size.
pub fn scaled_detector(cfg: &DetectorConfig, factor: f64) -> DetectorConfig {
    DetectorConfig {
        min_line_length_px: cfg.min_line_length_px * factor,
        line_merge_distance_px: (cfg.line_merge_distance_px * factor).max(1.0),
        line_merge_gap_px: (cfg.line_merge_gap_px * factor).max(1.0),
        circle_min_radius_px: (cfg.circle_min_radius_px * factor).max(2.0),
        min_region_area_px: ((cfg.min_region_area_px as f64) * factor * factor)
            .round()
            .max(1.0) as u32,
        ..cfg.clone()
    }
}

/// The sensor model at `scale` × the `medium` level: every σ and jitter
/// multiplied by `scale` (clamped to the valid ranges), the JPEG round trip
/// kept at medium's quality whenever `scale` > 0. Scale 0 is noise-free,
/// 1 is `medium`. This is the one knob `aag tables --calibrate` turns.
pub fn scaled_noise(scale: f64) -> SensorNoise {
    let m = SensorNoise::level(NoiseLevel::Medium);
    let s = if scale.is_finite() {
        scale.max(0.0)
    } else {
        0.0
    };
    SensorNoise {
        gaussian_sigma: (m.gaussian_sigma * s).min(128.0),
        blur_sigma: (m.blur_sigma * s).min(20.0),
        light_intensity_jitter: (m.light_intensity_jitter * s).min(1.0),
        light_direction_jitter_deg: (m.light_direction_jitter_deg * s).min(45.0),
        turntable_jitter_deg: (m.turntable_jitter_deg * s).min(180.0),
        jpeg_quality: if s > 0.0 { m.jpeg_quality } else { None },
    }
}

pub use crate::features::rendered::base_features;

/// Settings of an image-pipeline experiment over one model base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageExperiment {
    /// Which synthetic model base.
    pub base: ModelBaseKind,
    /// Turntable camera (image size, steps).
    pub camera: TurntableCamera,
    /// Noise scale over the `medium` sensor level ([`scaled_noise`]).
    pub noise_scale: f64,
    /// What the detectors (and the truth) count, at this image size.
    pub detector: DetectorConfig,
    /// How the detectors find it.
    pub tuning: DetectorTuning,
    /// Detector backend.
    pub backend: Backend,
    /// Shadings per (object, step); 0 = re-shade every view.
    pub shading_variants: usize,
    /// Seed of the first data set; data set k uses seed + k.
    pub seed: u64,
    /// Number of data sets.
    pub datasets: usize,
}

impl ImageExperiment {
    /// The defaults of `aag tables` for `base`: 160×120 images, 200 steps,
    /// detector lengths scaled to the image, 4 shading variants.
    pub fn new(base: ModelBaseKind, noise_scale: f64, seed: u64, datasets: usize) -> Self {
        let camera = TurntableCamera {
            width: DEFAULT_TABLE_WIDTH,
            height: DEFAULT_TABLE_HEIGHT,
            ..TurntableCamera::default()
        };
        ImageExperiment {
            base,
            detector: scaled_detector(
                &DetectorConfig::default(),
                camera.width as f64 / DETECTOR_REFERENCE_WIDTH as f64,
            ),
            camera,
            noise_scale,
            tuning: DetectorTuning::default(),
            backend: Backend::Rust,
            shading_variants: DEFAULT_SHADING_VARIANTS,
            seed,
            datasets,
        }
    }

    /// Checks every part before any work.
    pub fn validate(&self) -> Result<()> {
        self.camera.validate()?;
        scaled_noise(self.noise_scale).validate()?;
        ExtractorConfig {
            detector: self.detector.clone(),
            tuning: self.tuning.clone(),
        }
        .validate()?;
        if !self.backend.available() {
            return Err(Error::Config {
                name: "backend",
                reason: format!("the {} backend is not in this build", self.backend.name()),
            });
        }
        if !self.noise_scale.is_finite() || self.noise_scale < 0.0 {
            return Err(Error::Config {
                name: "noise_scale",
                reason: format!("a noise scale is ≥ 0, got {}", self.noise_scale),
            });
        }
        if self.datasets == 0 {
            return Err(Error::Config {
                name: "datasets",
                reason: "need at least one data set".into(),
            });
        }
        if self.shading_variants > 64 {
            return Err(Error::Config {
                name: "shading_variants",
                reason: format!("{} is above 64", self.shading_variants),
            });
        }
        Ok(())
    }

    /// Number of views the experiment renders and analyses.
    pub fn views(&self) -> u64 {
        self.datasets as u64 * self.base.models().len() as u64 * self.camera.steps as u64
    }
}

/// The jitter of one shading: turntable angle offset (degrees) and the
/// lights, drawn exactly as [`crate::synth::render_view`] draws them.
fn jittered_shading(
    model: &Model,
    camera: &TurntableCamera,
    step: u32,
    noise: &SensorNoise,
    rng: &mut ChaCha8Rng,
) -> RgbImage {
    let table = standard_normal(rng) * noise.turntable_jitter_deg;
    let gain = 1.0 + standard_normal(rng) * noise.light_intensity_jitter;
    let d_az = standard_normal(rng) * noise.light_direction_jitter_deg;
    let d_el = standard_normal(rng) * noise.light_direction_jitter_deg;
    let theta = camera.angle(step) + table.to_radians();
    shade_view(model, camera, theta, &Lighting::studio(d_az, d_el, gain))
}

/// The raw aspect data of one object for every data set: `[dataset][step]`
/// feature vectors, plus the truth. `progress` is called once per view.
pub fn object_raw_data(
    exp: &ImageExperiment,
    model: &Model,
    progress: &dyn crate::progress::Progress,
) -> Result<(Vec<Vec<FeatureVector>>, Vec<FeatureVector>)> {
    object_raw_data_range(exp, model, 0..exp.datasets, progress)
}

/// [`object_raw_data`] for the data sets `range` only (a shard of the
/// experiment, `aag tables --shard`): data set k still uses seed + k and
/// the shadings are those of the whole experiment, so each data set's
/// views are the same whichever slice it is computed in. Returns
/// `[k - range.start][step]`.
pub fn object_raw_data_range(
    exp: &ImageExperiment,
    model: &Model,
    range: std::ops::Range<usize>,
    progress: &dyn crate::progress::Progress,
) -> Result<(Vec<Vec<FeatureVector>>, Vec<FeatureVector>)> {
    let range = range.start.min(exp.datasets)..range.end.min(exp.datasets);
    let noise = scaled_noise(exp.noise_scale);
    let cam = &exp.camera;
    let steps = cam.steps as usize;
    let features = base_features(exp.base);
    let ext = ExtractorConfig {
        detector: exp.detector.clone(),
        tuning: exp.tuning.clone(),
    };
    let truth = truth_sequence(model, cam, &exp.detector);
    // With fewer data sets than variants, only as many shadings as data
    // sets are drawn (each data set uses one shading per view anyway).
    let v = exp.shading_variants.min(exp.datasets);
    // The shadings, each through the sensor's optics (blur).
    let shadings: Vec<RgbImage> = if v > 0 && !range.is_empty() {
        (0..steps * v)
            .into_par_iter()
            .map(|i| {
                let (s, k) = ((i / v) as u32, i % v);
                let seed =
                    view_seed(exp.seed ^ SHADING_SALT, &model.name, s).wrapping_add(k as u64);
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                // Blurred once here, not at each of the data sets' views
                // that pick it (the optics are deterministic).
                blur(
                    jittered_shading(model, cam, s, &noise, &mut rng),
                    noise.blur_sigma,
                )
            })
            .collect()
    } else {
        Vec::new()
    };
    let flat: Vec<FeatureVector> = (range.start * steps..range.end * steps)
        .into_par_iter()
        .map(|i| {
            let (k, s) = (i / steps, (i % steps) as u32);
            let seed = exp.seed.wrapping_add(k as u64);
            let img = if v > 0 {
                let mut rng = ChaCha8Rng::seed_from_u64(view_seed(seed, &model.name, s));
                let pick = rng.random_range(0..v);
                apply_sensor_to_blurred(shadings[s as usize * v + pick].clone(), &noise, &mut rng)?
            } else {
                render_view(model, cam, s, &noise, seed)?
            };
            let fv = feature_vector(&img, &features, &ext, exp.backend)?;
            progress.tick();
            Ok(fv)
        })
        .collect::<Result<_>>()?;
    let per_set = flat.chunks(steps.max(1)).map(|c| c.to_vec()).collect();
    Ok((per_set, truth))
}

/// One model base per data set (objects in the model base's order), each
/// object's raw data with its exact truth. Objects are processed one after
/// another (so only one object's shadings are held), views in parallel.
pub fn raw_model_bases(
    exp: &ImageExperiment,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<ModelBase>> {
    raw_model_bases_range(exp, 0..exp.datasets, progress)
}

/// [`raw_model_bases`] for the data sets `range` only (clamped to the
/// experiment's): the same model bases as the whole run's `range` slice,
/// byte for byte ([`object_raw_data_range`]). An empty range gives none.
pub fn raw_model_bases_range(
    exp: &ImageExperiment,
    range: std::ops::Range<usize>,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<ModelBase>> {
    exp.validate()?;
    let range = range.start.min(exp.datasets)..range.end.min(exp.datasets);
    let models = exp.base.models();
    let mut objects: Vec<Vec<RawAspectData>> = vec![Vec::new(); range.len()];
    for model in &models {
        let (sets, truth) = object_raw_data_range(exp, model, range.clone(), progress)?;
        for (j, sites) in sets.into_iter().enumerate() {
            let k = range.start + j;
            objects[j].push(RawAspectData {
                object: model.name.clone(),
                features: exp.base.features(),
                topology: Topology::Circle {
                    sites: exp.camera.steps as usize,
                },
                sites: sites.into_iter().map(Some).collect(),
                truth: Some(truth.clone()),
                directions: None,
                source: Some(serde_json::json!({
                    "generator": "aag tables",
                    "model_base": exp.base.name(),
                    "seed": exp.seed.wrapping_add(k as u64),
                    "noise_scale": exp.noise_scale,
                    "width": exp.camera.width,
                    "height": exp.camera.height,
                    "steps": exp.camera.steps,
                    "shading_variants": exp.shading_variants,
                })),
            });
        }
    }
    objects
        .into_iter()
        .map(|o| ModelBase::new(o).map_err(Error::InvalidData))
        .collect()
}

/// Noise scale (× `medium`, [`scaled_noise`]) of Model Base I in the table
/// runs, from `aag tables --calibrate` on the issue-#4 detectors
/// (docs/tables.md, calibration seed 2000001, 160×120): the paper's
/// [`crate::paper::S_IN_I`] = 139 is not reached at any scale (S(I) 35.6 at 0,
/// 45.7 at 2, its maximum 91.5 at 4, 77.5 at 8: heavy blur erases
/// features). Rule: the largest grid scale whose full Table I run fits the
/// 10-minute budget on two cores; scale 4 costs about twice the CPU per
/// view of scale 2 (benches/tables.rs) and does not fit.
pub const NOISE_SCALE_I: f64 = 2.0;
/// Noise scale of Model Base II in the table runs (`aag tables
/// --calibrate`), nearest the paper's [`crate::paper::S_IN_II`] = 43.99: S(I) 43.25
/// at 1.75 (44.98 at 2.0; calibration seed 2000001, 160×120).
pub const NOISE_SCALE_II: f64 = 1.75;

/// One calibration point: a noise scale and the mean S(I) of its raw data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalibrationPoint {
    /// Noise scale over `medium`.
    pub scale: f64,
    /// Mean S(I) over the calibration data sets.
    pub s_in: f64,
}

/// Mean raw S(I) of `exp` (its data sets are the calibration seeds) with
/// the builder's feature scale (the same d and normalisation as Table I).
pub fn mean_s_in(
    exp: &ImageExperiment,
    builder: &crate::aag::BuilderConfig,
    demerit: &crate::metrics::DemeritConfig,
    progress: &dyn crate::progress::Progress,
) -> Result<f64> {
    Ok(mean_raw_census(exp, builder, demerit, progress)?.0)
}

/// Calibration: S(I) at each of `grid` (ascending noise scales), then
/// `refine` bisection steps between the first two grid points that bracket
/// `target` (where the sign of S(I) − target changes). Returns every point
/// measured (grid first) and the scale whose S(I) is nearest the target
/// (ties: the smaller scale). When no grid point reaches the target (e.g.
/// even noise-free images give S(I) above it) no bisection is done and the
/// nearest grid point is returned.
pub fn calibrate(
    exp: &ImageExperiment,
    builder: &crate::aag::BuilderConfig,
    demerit: &crate::metrics::DemeritConfig,
    grid: &[f64],
    refine: usize,
    target: f64,
    progress: &(dyn Fn(CalibrationPoint) + Sync),
) -> Result<(Vec<CalibrationPoint>, f64)> {
    calibrate_with(grid, refine, target, &|scale| {
        let e = ImageExperiment {
            noise_scale: scale,
            ..exp.clone()
        };
        let s_in = mean_s_in(&e, builder, demerit, &|| {})?;
        progress(CalibrationPoint { scale, s_in });
        Ok(s_in)
    })
}

/// One point of the census calibration ([`calibrate_census`]): a noise
/// scale, the mean total error census of its raw data (% of the sites in
/// Types I–V, Table II's column sum) and its mean S(I).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CensusPoint {
    /// Noise scale over `medium`.
    pub scale: f64,
    /// Mean % of the sites in error regions of Types I–V.
    pub census: f64,
    /// Mean S(I) at the same scale.
    pub s_in: f64,
}

/// Mean raw S(I) and total error census (% of the sites in Types I–V) of
/// `exp`, over its data sets, with the builder's Θmin and feature scale.
pub fn mean_raw_census(
    exp: &ImageExperiment,
    builder: &crate::aag::BuilderConfig,
    demerit: &crate::metrics::DemeritConfig,
    progress: &dyn crate::progress::Progress,
) -> Result<(f64, f64)> {
    let sets = raw_model_bases(exp, progress)?;
    let res = super::run_model_bases(
        &sets,
        builder,
        demerit,
        &crate::baseline::BaselineConfig::default(),
    )?;
    let n = res.len().max(1) as f64;
    let s_in = res.iter().map(|r| r.metrics.s_in).sum::<f64>() / n;
    let census = res
        .iter()
        .map(|r| r.metrics.census.iter().sum::<f64>())
        .sum::<f64>()
        / n;
    Ok((s_in, census))
}

/// Calibration to the paper's error census (issue #15, item 4): the total
/// census of the raw data at each of `grid`, then `refine` bisection steps
/// in the bracket of `target` (the paper's Table II column sum: 35.07 % for
/// Model Base I, 7.21 % for II), as [`calibrate_with`] does for S(I).
/// Returns every point measured and the scale nearest the target.
pub fn calibrate_census(
    exp: &ImageExperiment,
    builder: &crate::aag::BuilderConfig,
    demerit: &crate::metrics::DemeritConfig,
    grid: &[f64],
    refine: usize,
    target: f64,
    progress: &(dyn Fn(CensusPoint) + Sync),
) -> Result<(Vec<CensusPoint>, f64)> {
    let seen = std::sync::Mutex::new(Vec::new());
    let (_, best) = calibrate_with(grid, refine, target, &|scale| {
        let e = ImageExperiment {
            noise_scale: scale,
            ..exp.clone()
        };
        let (s_in, census) = mean_raw_census(&e, builder, demerit, &|| {})?;
        let p = CensusPoint {
            scale,
            census,
            s_in,
        };
        progress(p);
        seen.lock().unwrap_or_else(|e| e.into_inner()).push(p);
        Ok(census)
    })?;
    Ok((seen.into_inner().unwrap_or_else(|e| e.into_inner()), best))
}

/// The search of [`calibrate`] over any measurement `s_in(scale)`.
pub fn calibrate_with(
    grid: &[f64],
    refine: usize,
    target: f64,
    s_in: &dyn Fn(f64) -> Result<f64>,
) -> Result<(Vec<CalibrationPoint>, f64)> {
    let measure = |scale: f64| -> Result<CalibrationPoint> {
        Ok(CalibrationPoint {
            scale,
            s_in: s_in(scale)?,
        })
    };
    let mut pts = Vec::new();
    for &s in grid {
        pts.push(measure(s)?);
    }
    let bracket = pts
        .windows(2)
        .find(|w| (w[0].s_in - target) * (w[1].s_in - target) <= 0.0)
        .map(|w| (w[0], w[1]));
    if let Some((mut lo, mut hi)) = bracket {
        for _ in 0..refine {
            let mid = measure(0.5 * (lo.scale + hi.scale))?;
            pts.push(mid);
            if (lo.s_in - target) * (mid.s_in - target) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let best = pts
        .iter()
        .min_by(|a, b| {
            (a.s_in - target)
                .abs()
                .total_cmp(&(b.s_in - target).abs())
                .then(a.scale.total_cmp(&b.scale))
        })
        .map_or(0.0, |p| p.scale);
    Ok((pts, best))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibration_bisects_the_bracket() {
        // S(I) = 10·scale; target 25. Grid 0, 1, 2, 4 → 0, 10, 20, 40:
        // the bracket is (2, 4). Bisection: 3 → 30 > 25, so (2, 3);
        // 2.5 → 25 = target. Nearest: 2.5.
        let (pts, best) =
            calibrate_with(&[0.0, 1.0, 2.0, 4.0], 2, 25.0, &|x| Ok(10.0 * x)).expect("no error");
        let scales: Vec<f64> = pts.iter().map(|p| p.scale).collect();
        assert_eq!(scales, vec![0.0, 1.0, 2.0, 4.0, 3.0, 2.5]);
        assert_eq!(best, 2.5);
    }

    #[test]
    fn calibration_without_a_bracket_takes_the_nearest_grid_point() {
        // Even scale 0 gives S(I) 50 > target 25: no bisection, scale 0.
        let (pts, best) =
            calibrate_with(&[0.0, 1.0], 3, 25.0, &|x| Ok(50.0 + x)).expect("no error");
        assert_eq!(pts.len(), 2);
        assert_eq!(best, 0.0);
    }

    #[test]
    fn noise_scale_zero_is_noise_free_and_one_is_medium() {
        assert_eq!(scaled_noise(0.0), SensorNoise::none());
        assert_eq!(scaled_noise(1.0), SensorNoise::level(NoiseLevel::Medium));
        let two = scaled_noise(2.0);
        assert_eq!(two.gaussian_sigma, 10.0);
        assert_eq!(two.turntable_jitter_deg, 1.2);
        assert!(scaled_noise(1e9).validate().is_ok());
        assert_eq!(scaled_noise(f64::NAN), SensorNoise::none());
    }

    #[test]
    fn detector_lengths_scale_with_the_image() {
        let d = DetectorConfig::default();
        let h = scaled_detector(&d, 0.5);
        assert_eq!(h.min_line_length_px, d.min_line_length_px / 2.0);
        // Area scales with the square: 60 px → 15 px.
        assert_eq!(h.min_region_area_px, 15);
        assert_eq!(h.line_angle_tolerance_deg, d.line_angle_tolerance_deg);
        assert_eq!(scaled_detector(&d, 1.0), d);
    }
}
