//! The turntable camera: the object turns about the vertical axis through
//! its centre, in `steps` equal steps per turn; a camera looks down at it
//! from a fixed elevation, orthographic (the default: vertical edges project
//! vertical) or perspective (a pinhole at `distance` bounding-sphere radii
//! from the centre with vertical field of view `fov_deg`: world-vertical
//! edges lean towards the vertical vanishing point below the image,
//! [`TurntableCamera::local_vertical_deg`]).

use serde::{Deserialize, Serialize};

use super::mesh::Vec3;
use crate::error::{Error, Result};

/// How the camera projects the scene.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Parallel projection: the bounding sphere fills `fill` of the shorter
    /// side; vertical edges are vertical in the image.
    #[default]
    Orthographic,
    /// A pinhole camera: `distance` radii from the centre, vertical field of
    /// view `fov_deg`, principal point at the image centre, no roll.
    Perspective,
}

impl std::str::FromStr for Projection {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "orthographic" => Ok(Projection::Orthographic),
            "perspective" => Ok(Projection::Perspective),
            _ => Err(Error::Config {
                name: "projection",
                reason: format!("`{s}` is not one of orthographic, perspective"),
            }),
        }
    }
}

/// Default vertical field of view of the perspective camera, degrees: at
/// [`DEFAULT_DISTANCE_RADII`] the bounding sphere then fills about 92 % of
/// the image height, as the orthographic default does.
pub const DEFAULT_FOV_DEG: f64 = 25.0;
/// Default distance of the perspective camera from the object's centre, in
/// bounding-sphere radii (an object of 20 cm radius seen from 1 m).
pub const DEFAULT_DISTANCE_RADII: f64 = 5.0;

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
    /// object's bounding sphere (orthographic camera only).
    pub fill: f64,
    /// Orthographic or perspective.
    pub projection: Projection,
    /// Vertical field of view of the perspective camera, degrees.
    pub fov_deg: f64,
    /// Distance of the perspective camera from the object's centre, in
    /// bounding-sphere radii.
    pub distance: f64,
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
            projection: Projection::Orthographic,
            fov_deg: DEFAULT_FOV_DEG,
            distance: DEFAULT_DISTANCE_RADII,
        }
    }
}

/// Largest accepted image side.
pub const MAX_IMAGE_SIDE: u32 = 8192;

impl TurntableCamera {
    /// Checks the set-up; every error names the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, reason: String| Err(Error::Config { name, reason });
        if !(16..=MAX_IMAGE_SIDE).contains(&self.width)
            || !(16..=MAX_IMAGE_SIDE).contains(&self.height)
        {
            return bad(
                "width/height",
                format!(
                    "{}x{}: each side must be within 16..={MAX_IMAGE_SIDE}",
                    self.width, self.height
                ),
            );
        }
        if !(1..=100_000).contains(&self.steps) {
            return bad("steps", format!("{} is outside 1..=100000", self.steps));
        }
        if !(self.elevation_deg.is_finite() && (0.0..=90.0).contains(&self.elevation_deg)) {
            return bad(
                "elevation_deg",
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
        if !(self.fov_deg.is_finite() && self.fov_deg >= 1.0 && self.fov_deg <= 120.0) {
            return bad(
                "fov_deg",
                format!("{} is outside [1, 120] degrees", self.fov_deg),
            );
        }
        if !(self.distance.is_finite() && self.distance >= 1.5 && self.distance <= 1000.0) {
            return bad(
                "distance",
                format!(
                    "{} is outside [1.5, 1000] bounding-sphere radii",
                    self.distance
                ),
            );
        }
        Ok(())
    }

    /// Focal length of the perspective camera in pixels of an image
    /// `factor` times the camera's size.
    fn focal_px(&self, factor: u32) -> f64 {
        (self.height * factor) as f64 / 2.0 / (self.fov_deg.to_radians() / 2.0).tan()
    }

    /// The image angle, degrees in [0, 180) (90 = vertical), of a
    /// world-vertical edge through pixel (`x`, `y`): 90 everywhere for the
    /// orthographic camera; for the perspective camera the direction
    /// towards the vertical vanishing point (x = W/2, y = H/2 + f·cot e,
    /// below the image for a camera looking down), so an edge leans by
    /// about (x − W/2)·tan e / f radians. This is how "vertical" is read
    /// under perspective, by the ground truth and for the detectors.
    pub fn local_vertical_deg(&self, x: f64, y: f64) -> f64 {
        let e = self.elevation_deg.to_radians();
        if self.projection == Projection::Orthographic || e.sin() < 1e-9 {
            return 90.0;
        }
        let f = self.focal_px(1);
        let (vx, vy) = (
            self.width as f64 / 2.0,
            self.height as f64 / 2.0 + f * e.cos() / e.sin(),
        );
        (vy - y).atan2(vx - x).to_degrees().rem_euclid(180.0)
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
    /// Perspective camera: (focal length in pixels, distance from the
    /// centre in model units); `None` for orthographic.
    persp: Option<(f64, f64)>,
}

impl Projector {
    /// The view at turntable angle `theta` (radians) of a model whose
    /// bounding sphere is (`centre`, `radius`), for an image `factor` times
    /// the camera's size.
    pub fn new(cam: &TurntableCamera, theta: f64, centre: Vec3, radius: f64, factor: u32) -> Self {
        let (w, h) = ((cam.width * factor) as f64, (cam.height * factor) as f64);
        let e = cam.elevation_deg.to_radians();
        let (scale, persp) = match cam.projection {
            Projection::Orthographic => (cam.fill * w.min(h) / (2.0 * radius), None),
            Projection::Perspective => {
                let (f, dist) = (cam.focal_px(factor), cam.distance * radius);
                (f / dist, Some((f, dist)))
            }
        };
        Projector {
            centre,
            cos_t: theta.cos(),
            sin_t: theta.sin(),
            sin_e: e.sin(),
            cos_e: e.cos(),
            scale,
            half_w: w / 2.0,
            half_h: h / 2.0,
            persp,
        }
    }

    /// True for the perspective camera.
    pub fn is_perspective(&self) -> bool {
        self.persp.is_some()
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
    /// frame (the camera sits on the −y side, above): the direction of view
    /// at the model's centre.
    pub fn toward_camera(&self) -> Vec3 {
        Vec3::new(0.0, -self.cos_e, self.sin_e)
    }

    /// Unit vector from the turntable-frame point `q` towards the camera
    /// (the same everywhere for the orthographic camera).
    pub fn view_from(&self, q: &Vec3) -> Vec3 {
        match self.persp {
            None => self.toward_camera(),
            Some((_, dist)) => (self.toward_camera() * dist - q).normalize(),
        }
    }

    /// Turntable-frame point → (x, y, depth): pixel coordinates (y down)
    /// and a depth that grows with the distance from the camera: the
    /// distance along the view in model units (orthographic), or −1/z of
    /// the camera-space distance z (perspective: linear in image space, so
    /// the rasterizer interpolates it exactly).
    pub fn project(&self, q: &Vec3) -> [f64; 3] {
        let up = q.y * self.sin_e + q.z * self.cos_e;
        let depth = q.y * self.cos_e - q.z * self.sin_e;
        match self.persp {
            None => [
                self.half_w + self.scale * q.x,
                self.half_h - self.scale * up,
                depth,
            ],
            Some((f, dist)) => {
                let z = dist + depth;
                [
                    self.half_w + f * q.x / z,
                    self.half_h - f * up / z,
                    -1.0 / z,
                ]
            }
        }
    }

    /// Inverse of [`Projector::project`].
    pub fn unproject(&self, x: f64, y: f64, depth: f64) -> Vec3 {
        let (qx, up, depth) = match self.persp {
            None => (
                (x - self.half_w) / self.scale,
                (self.half_h - y) / self.scale,
                depth,
            ),
            Some((f, dist)) => {
                let z = -1.0 / depth;
                (
                    (x - self.half_w) * z / f,
                    (self.half_h - y) * z / f,
                    z - dist,
                )
            }
        };
        Vec3::new(
            qx,
            up * self.sin_e + depth * self.cos_e,
            up * self.cos_e - depth * self.sin_e,
        )
    }

    /// A depth tolerance of `px` pixels (at the model's centre) in the
    /// units of [`Projector::project`]'s depth.
    pub fn depth_tolerance(&self, px: f64) -> f64 {
        match self.persp {
            None => px / self.scale,
            Some((_, dist)) => px / self.scale / (dist * dist),
        }
    }

    /// Depth of the horizontal plane z = `zg` (turntable frame) seen at
    /// pixel (`x`, `y`), or `None` where the view ray does not meet it.
    pub fn ground_depth(&self, x: f64, y: f64, zg: f64) -> Option<f64> {
        if self.sin_e < 1e-3 {
            return None;
        }
        match self.persp {
            None => {
                let up = (self.half_h - y) / self.scale;
                Some((up * self.cos_e - zg) / self.sin_e)
            }
            Some((_, dist)) => {
                // The ray from the camera through the point of the pixel at
                // camera distance `dist`, scaled to meet the plane.
                let c = self.toward_camera() * dist;
                let p = self.unproject(x, y, -1.0 / dist);
                let t = (zg - c.z) / (p.z - c.z);
                (t.is_finite() && t > 0.0).then(|| -1.0 / (t * dist))
            }
        }
    }

    /// The image angle (degrees, 90 = vertical) of a world-vertical edge
    /// through pixel (`x`, `y`) of this view's image: see
    /// [`TurntableCamera::local_vertical_deg`].
    pub fn local_vertical_deg(&self, x: f64, y: f64) -> f64 {
        match self.persp {
            None => 90.0,
            Some((f, _)) => {
                if self.sin_e < 1e-9 {
                    return 90.0;
                }
                let vy = self.half_h + f * self.cos_e / self.sin_e;
                (vy - y)
                    .atan2(self.half_w - x)
                    .to_degrees()
                    .rem_euclid(180.0)
            }
        }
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
    fn perspective_round_trips_and_verticals_meet_at_the_vanishing_point() {
        let cam = TurntableCamera {
            projection: Projection::Perspective,
            ..TurntableCamera::default()
        };
        let p = Projector::new(&cam, 0.4, Vec3::new(0.5, 0.0, 1.0), 2.0, 1);
        let q = p.turn(&Vec3::new(1.3, -0.9, 0.2));
        let [x, y, d] = p.project(&q);
        assert!((p.unproject(x, y, d) - q).norm() < 1e-9);
        // Nearer points have smaller depth.
        let near = p.project(&(q + p.toward_camera()));
        assert!(near[2] < d);
        // A vertical edge off-centre leans; its image direction is the
        // local vertical at its midpoint.
        let a = p.project(&Vec3::new(1.5, 0.3, -0.5));
        let b = p.project(&Vec3::new(1.5, 0.3, 0.5));
        let ang = (b[1] - a[1])
            .atan2(b[0] - a[0])
            .to_degrees()
            .rem_euclid(180.0);
        assert!((ang - 90.0).abs() > 2.0, "leans: {ang}");
        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        let local = p.local_vertical_deg(mid[0], mid[1]);
        assert!((ang - local).abs() < 1e-6, "{ang} vs {local}");
        assert_eq!(local, cam.local_vertical_deg(mid[0], mid[1]));
        // The ground plane's depth at a pixel unprojects onto the plane.
        let g = p.ground_depth(100.0, 200.0, -0.8).unwrap();
        assert!((p.unproject(100.0, 200.0, g).z + 0.8).abs() < 1e-9);
        // The orthographic camera: vertical everywhere.
        assert_eq!(
            TurntableCamera::default().local_vertical_deg(3.0, 7.0),
            90.0
        );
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
            TurntableCamera {
                fov_deg: 0.0,
                ..ok.clone()
            },
            TurntableCamera {
                distance: 1.0,
                ..ok.clone()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
