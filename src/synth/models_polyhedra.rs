//! Model Base II (paper, Fig. 9): eight polyhedral objects O1 … O8 —
//! blocks, L, T and stepped shapes, prisms and a house — with features
//! ⟨h v r⟩. Several are extrusions of one profile, so their caps are single
//! faces (no coplanar seams for the region count).

use super::mesh::{cuboid, prism, Material, Mesh, Place};
use super::{Model, ModelBaseKind};

/// Names of Model Base II.
pub const NAMES: [&str; 8] = ["O1", "O2", "O3", "O4", "O5", "O6", "O7", "O8"];

/// A profile in the xz plane extruded along y over `depth`, standing on
/// z = 0 and centred on y = 0.
fn side_profile(m: &mut Mesh, profile: &[(f64, f64)], depth: f64, mat: usize) {
    // rot x +90°: (x, y, z) → (x, −z, y): the polygon's y becomes height and
    // the extrusion along z becomes −y.
    m.add(
        prism(profile, -depth / 2.0, depth / 2.0),
        Place::at(0.0, 0.0, 0.0).rot(90.0, 0.0, 0.0),
        mat,
    );
}

/// A polygon in plan extruded upwards from z = 0 to `height`.
fn plan(m: &mut Mesh, outline: &[(f64, f64)], height: f64, mat: usize) {
    m.add(prism(outline, 0.0, height), Place::at(0.0, 0.0, 0.0), mat);
}

fn build(name: &str) -> Option<Mesh> {
    let mut m = Mesh::default();
    match name {
        // A rectangular block.
        "O1" => {
            let mat = m.material(Material::rgb(196, 64, 52));
            m.add(cuboid(2.0, 1.2, 1.0, false), Place::at(0.0, 0.0, 0.5), mat);
        }
        // An L in plan.
        "O2" => {
            let mat = m.material(Material::rgb(60, 110, 190));
            plan(
                &mut m,
                &[
                    (0.0, 0.0),
                    (2.0, 0.0),
                    (2.0, 0.8),
                    (0.8, 0.8),
                    (0.8, 2.0),
                    (0.0, 2.0),
                ],
                0.9,
                mat,
            );
        }
        // A T in plan.
        "O3" => {
            let mat = m.material(Material::rgb(225, 175, 50));
            plan(
                &mut m,
                &[
                    (0.6, 0.0),
                    (1.2, 0.0),
                    (1.2, 1.4),
                    (1.8, 1.4),
                    (1.8, 2.0),
                    (0.0, 2.0),
                    (0.0, 1.4),
                    (0.6, 1.4),
                ],
                0.8,
                mat,
            );
        }
        // Three steps.
        "O4" => {
            let mat = m.material(Material::rgb(80, 160, 90));
            side_profile(
                &mut m,
                &[
                    (0.0, 0.0),
                    (2.1, 0.0),
                    (2.1, 0.5),
                    (1.4, 0.5),
                    (1.4, 1.0),
                    (0.7, 1.0),
                    (0.7, 1.5),
                    (0.0, 1.5),
                ],
                1.1,
                mat,
            );
        }
        // A triangular prism lying on a face.
        "O5" => {
            let mat = m.material(Material::rgb(150, 80, 170));
            side_profile(&mut m, &[(0.0, 0.0), (1.6, 0.0), (0.8, 1.1)], 1.8, mat);
        }
        // A house: a pentagonal prism.
        "O6" => {
            let mat = m.material(Material::rgb(205, 120, 70));
            side_profile(
                &mut m,
                &[(0.0, 0.0), (1.4, 0.0), (1.4, 0.9), (0.7, 1.5), (0.0, 0.9)],
                2.0,
                mat,
            );
        }
        // A standing hexagonal prism.
        "O7" => {
            let mat = m.material(Material::rgb(70, 170, 175));
            let hex: Vec<(f64, f64)> = (0..6)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 6.0;
                    (0.8 * a.cos(), 0.8 * a.sin())
                })
                .collect();
            plan(&mut m, &hex, 1.4, mat);
        }
        // Two tiers: a small block standing off-centre on a wide slab.
        "O8" => {
            let mat = m.material(Material::rgb(185, 185, 80));
            m.add(cuboid(1.8, 1.8, 0.6, false), Place::at(0.0, 0.0, 0.3), mat);
            m.add(cuboid(0.9, 0.9, 0.7, true), Place::at(0.3, 0.3, 0.95), mat);
        }
        _ => return None,
    }
    Some(m)
}

/// A model of Model Base II by name.
pub fn by_name(name: &str) -> Option<Model> {
    build(name).map(|m| Model::new(name, ModelBaseKind::Polyhedra, m))
}

/// All of Model Base II, in order.
pub fn all() -> Vec<Model> {
    NAMES.iter().filter_map(|n| by_name(n)).collect()
}
