//! The turntable camera: the object turns about the vertical axis through
//! its centre, in `steps` equal steps per turn; an orthographic camera looks
//! down at it from a fixed elevation.

use serde::{Deserialize, Serialize};

use super::mesh::Vec3;
use crate::error::{Error, Result};

/// The turntable and camera set-up (paper, Section IV-A: a camera and a
/// stepper-motor turntable of 200 steps per turn).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TurntableCamera {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Turntable steps per full turn: the number of sites G.
    pub steps: u32,
    /// Camera elevation above the turntable plane, degrees (0 = level,
    /// 90 = straight down).
    pub elevation_deg: f64,
    /// Supersampling factor per axis for anti-aliasing (1 = none).
    pub supersample: u32,
    /// Fraction of the shorter image side taken by the diameter of the
    /// object's bounding sphere.
    pub fill: f64,
}

impl Default for TurntableCamera {
    fn default() -> Self {
        TurntableCamera {
            width: 320,
            height: 240,
            steps: 200,
            elevation_deg: 30.0,
            supersample: 2,
            fill: 0.92,
        }
    }
}

/// Largest accepted image side.
pub const MAX_IMAGE_SIDE: u32 = 8192;

impl TurntableCamera {
    /// Checks the set-up; every error names the CLI option.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, reason: String| Err(Error::Config { name, reason });
        if !(16..=MAX_IMAGE_SIDE).contains(&self.width)
            || !(16..=MAX_IMAGE_SIDE).contains(&self.height)
        {
            return bad(
                "--size",
                format!(
                    "{}x{}: each side must be within 16..={MAX_IMAGE_SIDE}",
                    self.width, self.height
                ),
            );
        }
        if !(1..=100_000).contains(&self.steps) {
            return bad("--steps", format!("{} is outside 1..=100000", self.steps));
        }
        if !(self.elevation_deg.is_finite() && (0.0..=90.0).contains(&self.elevation_deg)) {
            return bad(
                "--elevation",
                format!("{} is outside [0, 90] degrees", self.elevation_deg),
            );
        }
        if !(1..=4).contains(&self.supersample) {
            return bad(
                "supersample",
                format!("{} is outside 1..=4", self.supersample),
            );
        }
        if !(self.fill.is_finite() && self.fill > 0.0 && self.fill <= 2.0) {
            return bad("fill", format!("{} is outside (0, 2]", self.fill));
        }
        Ok(())
    }

    /// Turntable angle of `step`, radians.
    pub fn angle(&self, step: u32) -> f64 {
        std::f64::consts::TAU * step as f64 / self.steps.max(1) as f64
    }
}

/// The projection of one view: turntable angle, framing of one model, and
/// a resolution factor (the supersampling factor, or 1).
#[derive(Debug, Clone, Copy)]
pub struct Projector {
    centre: Vec3,
    cos_t: f64,
    sin_t: f64,
    sin_e: f64,
    cos_e: f64,
    /// Pixels per model unit.
    pub scale: f64,
    half_w: f64,
    half_h: f64,
}

impl Projector {
    /// The view at turntable angle `theta` (radians) of a model whose
    /// bounding sphere is (`centre`, `radius`), for an image `factor` times
    /// the camera's size.
    pub fn new(cam: &TurntableCamera, theta: f64, centre: Vec3, radius: f64, factor: u32) -> Self {
        let (w, h) = ((cam.width * factor) as f64, (cam.height * factor) as f64);
        let e = cam.elevation_deg.to_radians();
        Projector {
            centre,
            cos_t: theta.cos(),
            sin_t: theta.sin(),
            sin_e: e.sin(),
            cos_e: e.cos(),
            scale: cam.fill * w.min(h) / (2.0 * radius),
            half_w: w / 2.0,
            half_h: h / 2.0,
        }
    }

    /// Model point → turntable frame (centred on the model, turned by θ).
    pub fn turn(&self, p: &Vec3) -> Vec3 {
        let q = p - self.centre;
        Vec3::new(
            self.cos_t * q.x - self.sin_t * q.y,
            self.sin_t * q.x + self.cos_t * q.y,
            q.z,
        )
    }

    /// Model vector (a normal) → turntable frame.
    pub fn turn_vector(&self, v: &Vec3) -> Vec3 {
        Vec3::new(
            self.cos_t * v.x - self.sin_t * v.y,
            self.sin_t * v.x + self.cos_t * v.y,
            v.z,
        )
    }

    /// Unit vector from the scene towards the camera, in the turntable
    /// frame (the camera sits on the −y side, above).
    pub fn toward_camera(&self) -> Vec3 {
        Vec3::new(0.0, -self.cos_e, self.sin_e)
    }

    /// Turntable-frame point → (x, y, depth): pixel coordinates (y down)
    /// and depth along the view (larger is farther), in model units.
    pub fn project(&self, q: &Vec3) -> [f64; 3] {
        let up = q.y * self.sin_e + q.z * self.cos_e;
        let depth = q.y * self.cos_e - q.z * self.sin_e;
        [
            self.half_w + self.scale * q.x,
            self.half_h - self.scale * up,
            depth,
        ]
    }

    /// Inverse of [`Projector::project`].
    pub fn unproject(&self, x: f64, y: f64, depth: f64) -> Vec3 {
        let qx = (x - self.half_w) / self.scale;
        let up = (self.half_h - y) / self.scale;
        Vec3::new(
            qx,
            up * self.sin_e + depth * self.cos_e,
            up * self.cos_e - depth * self.sin_e,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn project_unproject_round_trip_and_vertical_stays_vertical() {
        let cam = TurntableCamera::default();
        let p = Projector::new(&cam, 0.7, Vec3::new(1.0, 2.0, 0.5), 2.0, 1);
        let q = p.turn(&Vec3::new(0.3, -0.4, 1.1));
        let [x, y, d] = p.project(&q);
        let back = p.unproject(x, y, d);
        assert!((back - q).norm() < 1e-12);
        // A vertical model edge projects to a vertical image line at any
        // turntable angle (orthographic camera with a level x axis).
        let a = p.project(&p.turn(&Vec3::new(0.3, 0.2, 0.0)));
        let b = p.project(&p.turn(&Vec3::new(0.3, 0.2, 1.0)));
        assert!((a[0] - b[0]).abs() < 1e-9);
        assert!(b[1] < a[1], "up is towards smaller y");
        // The centre of the model lands at the image centre.
        let c = p.project(&p.turn(&Vec3::new(1.0, 2.0, 0.5)));
        assert_eq!([c[0], c[1]], [160.0, 120.0]);
    }

    #[test]
    fn bad_setups_are_rejected() {
        let ok = TurntableCamera::default();
        ok.validate().unwrap();
        for bad in [
            TurntableCamera {
                width: 0,
                ..ok.clone()
            },
            TurntableCamera {
                steps: 0,
                ..ok.clone()
            },
            TurntableCamera {
                elevation_deg: 91.0,
                ..ok.clone()
            },
            TurntableCamera {
                elevation_deg: f64::NAN,
                ..ok.clone()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
