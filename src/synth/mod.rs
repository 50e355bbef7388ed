//! Synthetic turntable model bases (DESIGN §7, paper Section IV-A): the
//! paper's rig — a camera over a 200-step turntable — replaced by a
//! renderer, so that anyone can rebuild every number and the true aspect
//! graph is known exactly.
//!
//! - [`mesh`]: primitives (box, prism from a polygon, cylinder, cone,
//!   frustum, ellipsoid, disc) with surface patches and circular rims.
//! - [`models_aircraft`] (Model Base I, ⟨h v c⟩) and [`models_polyhedra`]
//!   (Model Base II, ⟨h v r⟩).
//! - [`camera`]: the turntable and the orthographic or perspective camera.
//! - [`raster`], [`render`]: a z-buffer rasterizer, shading, shadows.
//! - [`noise`]: the seeded sensor model.
//! - [`truth`]: the exact feature vector of each view, from the geometry.
//! - [`export`]: the models as PLY meshes for another renderer, and the
//!   face shades it measures for the truth's contrast rule.
//!
//! Everything here is a plain function of its inputs and the seed; no file
//! system access (the CLI writes the files).

pub mod camera;
pub mod export;
pub mod mesh;
pub mod models_aircraft;
pub mod models_polyhedra;
pub mod noise;
pub mod raster;
pub mod render;
pub mod truth;

use image::RgbImage;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use camera::{Projection, TurntableCamera};
pub use export::FaceShades;
pub use mesh::{Mesh, Vec3};
pub use noise::{NoiseLevel, SensorNoise};
pub use truth::{
    colour_distance, merge_collinear, region_map, region_map_as_rendered, rem_180, truth_detail,
    truth_detail_with, RegionMap, Segment, TruthDetail, ViewShades,
};

use crate::error::Result;
use crate::features::config::DetectorConfig;
use crate::labels::{FeatureVector, RawAspectData, Topology};

/// Which built-in model base a model belongs to; it fixes the features.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelBaseKind {
    /// Model Base I: seven aircraft, features ⟨h v c⟩.
    Aircraft,
    /// Model Base II: eight polyhedral objects, features ⟨h v r⟩.
    Polyhedra,
}

impl ModelBaseKind {
    /// `aircraft` or `polyhedra`.
    pub fn name(&self) -> &'static str {
        match self {
            ModelBaseKind::Aircraft => "aircraft",
            ModelBaseKind::Polyhedra => "polyhedra",
        }
    }

    /// The feature names of the model base.
    pub fn features(&self) -> Vec<String> {
        let f: &[&str] = match self {
            ModelBaseKind::Aircraft => &["h", "v", "c"],
            ModelBaseKind::Polyhedra => &["h", "v", "r"],
        };
        f.iter().map(|s| s.to_string()).collect()
    }

    /// The models of the base.
    pub fn models(&self) -> Vec<Model> {
        match self {
            ModelBaseKind::Aircraft => model_base_i(),
            ModelBaseKind::Polyhedra => model_base_ii(),
        }
    }
}

/// A model: a named mesh of one model base, with what rendering and ground
/// truth need precomputed.
#[derive(Debug, Clone)]
pub struct Model {
    /// Object name, e.g. `plane_2` or `O6`.
    pub name: String,
    /// The model base it belongs to.
    pub base: ModelBaseKind,
    /// The geometry.
    pub mesh: Mesh,
    /// Mesh edges with crease flags.
    pub edges: Vec<mesh::Edge>,
    /// Geometric normal of each triangle.
    pub face_normals: Vec<Vec3>,
    /// Material index of each triangle.
    pub tri_material: Vec<usize>,
    /// Centre of the bounding box (the turntable axis passes through it).
    pub centre: Vec3,
    /// Radius of the bounding sphere about `centre`.
    pub radius: f64,
    /// Lowest point (stands on the turntable).
    pub min_z: f64,
}

impl Model {
    /// Wraps a mesh.
    pub fn new(name: &str, base: ModelBaseKind, mesh: Mesh) -> Self {
        let edges = mesh.edges();
        let face_normals = (0..mesh.triangles.len())
            .map(|t| mesh.face_normal(t))
            .collect();
        let tri_material = mesh
            .triangles
            .iter()
            .map(|t| mesh.patches[t.patch as usize].material)
            .collect();
        let (centre, radius) = mesh.bounds();
        let min_z = mesh.min_z();
        Model {
            name: name.to_string(),
            base,
            mesh,
            edges,
            face_normals,
            tri_material,
            centre,
            radius,
            min_z,
        }
    }
}

/// Model Base I: heli_1, heli_2, plane_1 … plane_4, biplane.
pub fn model_base_i() -> Vec<Model> {
    models_aircraft::all()
}

/// Model Base II: O1 … O8.
pub fn model_base_ii() -> Vec<Model> {
    models_polyhedra::all()
}

/// Names of all built-in models, Model Base I then II.
pub fn model_names() -> Vec<String> {
    model_base_i()
        .into_iter()
        .chain(model_base_ii())
        .map(|m| m.name)
        .collect()
}

/// A built-in model by name.
pub fn model_by_name(name: &str) -> Option<Model> {
    models_aircraft::by_name(name).or_else(|| models_polyhedra::by_name(name))
}

/// The models a list of render targets names — `aircraft`, `polyhedra` or
/// built-in object names, duplicates dropped, in order — and their one
/// model base. Errors name the field `targets`: a name that is no target,
/// an empty list, or objects of two model bases (one run renders one model
/// base, whose objects share one feature list).
pub fn resolve_targets(targets: &[String]) -> crate::Result<(ModelBaseKind, Vec<Model>)> {
    let bad = |reason: String| crate::Error::Config {
        name: "targets",
        reason,
    };
    let mut models: Vec<Model> = Vec::new();
    for t in targets {
        let found = match t.as_str() {
            "aircraft" => ModelBaseKind::Aircraft.models(),
            "polyhedra" => ModelBaseKind::Polyhedra.models(),
            name => vec![model_by_name(name).ok_or_else(|| {
                bad(format!(
                    "`{name}` is not aircraft, polyhedra or a built-in object ({})",
                    model_names().join(", ")
                ))
            })?],
        };
        for m in found {
            if !models.iter().any(|x| x.name == m.name) {
                models.push(m);
            }
        }
    }
    let base = models
        .first()
        .map(|m| m.base)
        .ok_or_else(|| bad("nothing to render".to_string()))?;
    if let Some(m) = models.iter().find(|m| m.base != base) {
        return Err(bad(format!(
            "`{}` belongs to {} but the others to {}: one run renders one model base (one feature list)",
            m.name,
            m.base.name(),
            base.name()
        )));
    }
    Ok((base, models))
}

/// The seed of one view's generator, from the data set's seed, the object
/// and the step (FNV-1a of the name, mixed by SplitMix64): views are
/// independent of each other and of the rendering order.
pub fn view_seed(seed: u64, object: &str, step: u32) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in object.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    let mut z = seed ^ h.rotate_left(17) ^ (step as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Renders view `step` of `model` as the camera would record it, with the
/// sensor model drawn from `seed`: turntable jitter, lighting jitter, blur,
/// Gaussian noise, JPEG round trip.
pub fn render_view(
    model: &Model,
    camera: &TurntableCamera,
    step: u32,
    noise: &SensorNoise,
    seed: u64,
) -> Result<RgbImage> {
    camera.validate()?;
    noise.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(view_seed(seed, &model.name, step));
    let jitter = ViewJitter::draw(noise, &mut rng);
    let theta = camera.angle(step) + jitter.turntable_deg.to_radians();
    let img = render::shade_view(model, camera, theta, &jitter.light);
    noise::apply_sensor(img, noise, &mut rng)
}

/// The rig's jitter of one rendered view: the turntable's position error
/// and the lights the view was lit by ([`render_view`]'s draws).
#[derive(Debug, Clone, Copy)]
pub struct ViewJitter {
    /// Turntable position error (degrees) added to the step's angle.
    pub turntable_deg: f64,
    /// The view's lights: the studio lights with the key light's jitter.
    pub light: render::Lighting,
}

impl ViewJitter {
    /// The jitter [`render_view`] draws for view `step` of `object` with
    /// `noise` and data-set `seed` (read-only: for measuring what the
    /// truth's nominal lights and angle cost, `examples/region_diagnosis.rs`).
    pub fn of_view(noise: &SensorNoise, seed: u64, object: &str, step: u32) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(view_seed(seed, object, step));
        Self::draw(noise, &mut rng)
    }

    /// The first draws of a view's generator. Every jitter is drawn even
    /// when its knob is 0, so that turning one knob does not change the
    /// others' draws.
    fn draw(noise: &SensorNoise, rng: &mut ChaCha8Rng) -> Self {
        let table = noise::standard_normal(rng) * noise.turntable_jitter_deg;
        let gain = 1.0 + noise::standard_normal(rng) * noise.light_intensity_jitter;
        let d_az = noise::standard_normal(rng) * noise.light_direction_jitter_deg;
        let d_el = noise::standard_normal(rng) * noise.light_direction_jitter_deg;
        ViewJitter {
            turntable_deg: table,
            light: render::Lighting::studio(d_az, d_el, gain),
        }
    }
}

/// The exact feature vector of view `step` of `model`: ⟨h v c⟩ for
/// aircraft, ⟨h v r⟩ for polyhedra. Depends only on the geometry, the
/// camera and the detector tolerances — never on noise.
pub fn ground_truth(
    model: &Model,
    camera: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
) -> FeatureVector {
    ground_truth_with(model, camera, step, cfg, None)
}

/// [`ground_truth`] with the contrast rule read from measured shades.
pub fn ground_truth_with(
    model: &Model,
    camera: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
    shades: Option<&ViewShades>,
) -> FeatureVector {
    let d = truth_detail_with(model, camera, step, cfg, shades);
    let third = match model.base {
        ModelBaseKind::Aircraft => d.circles,
        ModelBaseKind::Polyhedra => d.regions,
    };
    FeatureVector(vec![d.horizontal, d.vertical, third])
}

/// The ground truth of every step of the turntable, in parallel.
pub fn truth_sequence(
    model: &Model,
    camera: &TurntableCamera,
    cfg: &DetectorConfig,
) -> Vec<FeatureVector> {
    truth_sequence_with(model, camera, cfg, None)
}

/// [`truth_sequence`] with the contrast rule read from measured shades,
/// one view per step (checked by [`FaceShades::parse`]).
pub fn truth_sequence_with(
    model: &Model,
    camera: &TurntableCamera,
    cfg: &DetectorConfig,
    shades: Option<&FaceShades>,
) -> Vec<FeatureVector> {
    (0..camera.steps)
        .into_par_iter()
        .map(|s| {
            let view = shades.and_then(|f| f.views.get(s as usize));
            ground_truth_with(model, camera, s, cfg, view)
        })
        .collect()
}

/// The labels document of a rendered object: `sites` and `truth` both hold
/// the ideal features (an ideal detector's raw aspect data); `source` names
/// the images and the renderer's settings.
pub fn truth_labels(
    model: &Model,
    camera: &TurntableCamera,
    truth: Vec<FeatureVector>,
    source: serde_json::Value,
) -> RawAspectData {
    RawAspectData {
        object: model.name.clone(),
        features: model.base.features(),
        topology: Topology::Circle {
            sites: camera.steps as usize,
        },
        sites: truth.iter().cloned().map(Some).collect(),
        truth: Some(truth),
        directions: None,
        source: Some(source),
    }
}

/// Number of aspects (maximal runs of equal vectors on the circle, the
/// first and last runs joined when equal) and of distinct classes of a
/// circular sequence.
pub fn aspect_census(seq: &[FeatureVector]) -> (usize, usize) {
    let classes = seq.iter().collect::<std::collections::BTreeSet<_>>().len();
    if seq.is_empty() {
        return (0, 0);
    }
    let changes = (0..seq.len())
        .filter(|&i| seq[i] != seq[(i + 1) % seq.len()])
        .count();
    (changes.max(1), classes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: u32) -> FeatureVector {
        FeatureVector(vec![x])
    }

    #[test]
    fn aspect_census_joins_the_ends_of_the_circle() {
        // a a b b a: the last run joins the first → 2 aspects, 2 classes.
        let s = [v(1), v(1), v(2), v(2), v(1)];
        assert_eq!(aspect_census(&s), (2, 2));
        // a b c: 3 aspects.
        assert_eq!(aspect_census(&[v(1), v(2), v(3)]), (3, 3));
        // Constant: one aspect.
        assert_eq!(aspect_census(&[v(4), v(4)]), (1, 1));
        assert_eq!(aspect_census(&[]), (0, 0));
    }

    #[test]
    fn view_seeds_differ_by_object_step_and_seed() {
        let a = view_seed(1, "O1", 0);
        assert_eq!(a, view_seed(1, "O1", 0));
        assert_ne!(a, view_seed(2, "O1", 0));
        assert_ne!(a, view_seed(1, "O2", 0));
        assert_ne!(a, view_seed(1, "O1", 1));
    }

    #[test]
    fn models_are_found_by_name_and_stand_on_the_table() {
        assert_eq!(model_names().len(), 15);
        for name in model_names() {
            let m = model_by_name(&name).unwrap();
            assert_eq!(m.name, name);
            assert!(m.mesh.triangles.len() >= 8, "{name}");
            assert!(
                m.radius > 0.5 && m.radius < 5.0,
                "{name}: radius {}",
                m.radius
            );
        }
        assert!(model_by_name("O9").is_none());
        assert_eq!(
            model_by_name("O3").unwrap().base.features(),
            ["h", "v", "r"]
        );
        assert_eq!(
            model_by_name("biplane").unwrap().base.features(),
            ["h", "v", "c"]
        );
    }
}
