//! The interface to other renderers (the Mitsuba 3 development source,
//! `scripts/mitsuba/`): the built-in models exported as meshes, one PLY file
//! per surface patch with its material, and the per-view face shades such a
//! renderer measures and hands back for the ground truth's contrast rule
//! ([`super::truth::ViewShades`]).
//!
//! Plain functions over plain data: the CLI writes and reads the files.

use serde::{Deserialize, Serialize};

use super::mesh::PatchKind;
use super::truth::ViewShades;
use super::Model;

/// One exported patch: its PLY file and material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PatchExport {
    /// File name of the patch's PLY mesh (`patch_007.ply`), next to the
    /// scene description.
    pub file: String,
    /// `planar` or `smooth`.
    pub kind: String,
    /// Linear RGB albedo in [0, 1].
    pub albedo: [f32; 3],
    /// Blinn–Phong specular strength of our renderer (a hint for a glossy
    /// coat; 0 = matte).
    pub specular: f32,
}

/// The scene description of one exported model (`scene.json`): patches in
/// the order of `Mesh::patches` (patch i is file i), model coordinates (z
/// up, metres-free units), and the framing the turntable camera uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneExport {
    /// Object name.
    pub object: String,
    /// `aircraft` or `polyhedra`.
    pub model_base: String,
    /// Centre of the bounding box: the turntable axis passes through it and
    /// the camera looks at it.
    pub centre: [f64; 3],
    /// Radius of the bounding sphere about `centre` (the unit of the
    /// camera's `distance`).
    pub radius: f64,
    /// Lowest point: the turntable top is the plane z = `min_z`.
    pub min_z: f64,
    /// The patches.
    pub patches: Vec<PatchExport>,
}

/// File name of patch `i`'s mesh.
pub fn patch_file_name(i: usize) -> String {
    format!("patch_{i:03}.ply")
}

/// The scene description of `model`.
pub fn scene_export(model: &Model) -> SceneExport {
    let mesh = &model.mesh;
    SceneExport {
        object: model.name.clone(),
        model_base: model.base.name().to_string(),
        centre: [model.centre.x, model.centre.y, model.centre.z],
        radius: model.radius,
        min_z: model.min_z,
        patches: mesh
            .patches
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let m = &mesh.materials[p.material];
                PatchExport {
                    file: patch_file_name(i),
                    kind: match p.kind {
                        PatchKind::Planar => "planar",
                        PatchKind::Smooth => "smooth",
                    }
                    .to_string(),
                    albedo: m.albedo,
                    specular: m.specular,
                }
            })
            .collect(),
    }
}

/// The triangles of patch `patch` of `model` as an ASCII PLY mesh with
/// per-corner shading normals (three vertices per triangle, so a smooth
/// patch keeps its normals and a planar one its flat normal). Written by
/// hand: the format is a header and two lists, no crate needed.
pub fn patch_ply(model: &Model, patch: usize) -> String {
    use std::fmt::Write;
    let mesh = &model.mesh;
    let tris: Vec<_> = mesh
        .triangles
        .iter()
        .filter(|t| t.patch as usize == patch)
        .collect();
    let mut s = String::new();
    let _ = write!(
        s,
        "ply\nformat ascii 1.0\ncomment aag synth --export-meshes: {} patch {patch}\n\
         element vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        model.name,
        3 * tris.len(),
        tris.len()
    );
    for t in &tris {
        for (k, &v) in t.v.iter().enumerate() {
            let p = mesh.vertices[v as usize];
            let n = t.n[k];
            let _ = writeln!(
                s,
                "{:.6} {:.6} {:.6} {:.6} {:.6} {:.6}",
                p.x, p.y, p.z, n.x, n.y, n.z
            );
        }
    }
    for i in 0..tris.len() {
        let _ = writeln!(s, "3 {} {} {}", 3 * i, 3 * i + 1, 3 * i + 2);
    }
    s
}

/// The face shades of one object over the turntable (`shades.json`, written
/// by the other renderer's script): one entry per step, in step order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceShades {
    /// Object name.
    pub object: String,
    /// One entry per turntable step.
    pub views: Vec<ViewShades>,
}

impl FaceShades {
    /// Parses and checks a shades document for `model` on a turntable of
    /// `steps` steps: the object's name, one view per step in order,
    /// patch indices of the model, finite grey levels in [0, 255]. The
    /// error is the reason, for the caller to name the file.
    pub fn parse(text: &str, model: &Model, steps: u32) -> Result<Self, String> {
        let doc: FaceShades =
            serde_json::from_str(text).map_err(|e| format!("not a face-shades document: {e}"))?;
        if doc.object != model.name {
            return Err(format!(
                "object: `{}` where `{}` was expected",
                doc.object, model.name
            ));
        }
        if doc.views.len() != steps as usize {
            return Err(format!(
                "views: {} entries for a turntable of {steps} steps",
                doc.views.len()
            ));
        }
        let grey_ok = |g: f32| g.is_finite() && (0.0..=255.0).contains(&g);
        for (k, v) in doc.views.iter().enumerate() {
            if v.step as usize != k {
                return Err(format!("views[{k}].step: {} (expected {k})", v.step));
            }
            if !grey_ok(v.background) {
                return Err(format!(
                    "views[{k}].background: {} is not a grey level in [0, 255]",
                    v.background
                ));
            }
            for (&p, &g) in &v.patches {
                if p as usize >= model.mesh.patches.len() {
                    return Err(format!(
                        "views[{k}].patches: patch {p} does not exist ({} has {})",
                        model.name,
                        model.mesh.patches.len()
                    ));
                }
                if !grey_ok(g) {
                    return Err(format!(
                        "views[{k}].patches[{p}]: {g} is not a grey level in [0, 255]"
                    ));
                }
            }
            if let Some(c) = v.background_colour {
                if !c.iter().all(|&g| grey_ok(g)) {
                    return Err(format!(
                        "views[{k}].background_colour: {c:?} is not a colour in [0, 255]"
                    ));
                }
            }
            for (&p, c) in &v.colours {
                if !v.patches.contains_key(&p) {
                    return Err(format!(
                        "views[{k}].colours: patch {p} has a colour but no grey level"
                    ));
                }
                if !c.iter().all(|&g| grey_ok(g)) {
                    return Err(format!(
                        "views[{k}].colours[{p}]: {c:?} is not a colour in [0, 255]"
                    ));
                }
            }
        }
        Ok(doc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_triangle_is_exported_once_with_its_patch_material() {
        let m = super::super::model_by_name("O2").unwrap();
        let scene = scene_export(&m);
        assert_eq!(scene.patches.len(), m.mesh.patches.len());
        let faces: usize = (0..scene.patches.len())
            .map(|p| {
                let ply = patch_ply(&m, p);
                let line = ply.lines().find(|l| l.starts_with("element face")).unwrap();
                line.rsplit(' ').next().unwrap().parse::<usize>().unwrap()
            })
            .sum();
        assert_eq!(faces, m.mesh.triangles.len());
        assert_eq!(scene.patches[0].file, "patch_000.ply");
        assert_eq!(scene.patches[0].albedo, m.mesh.materials[0].albedo);
    }

    #[test]
    fn shades_are_checked_against_the_model_and_turntable() {
        let m = super::super::model_by_name("O1").unwrap();
        let ok = r#"{"object":"O1","views":[{"step":0,"background":120.0,"patches":{"0":80.5}},
                    {"step":1,"background":121.0,"patches":{}}]}"#;
        let doc = FaceShades::parse(ok, &m, 2).unwrap();
        assert_eq!(doc.views[0].patches[&0], 80.5);
        for (bad, why) in [
            (ok.replace("\"O1\"", "\"O2\""), "object"),
            (ok.replace("\"step\":1", "\"step\":5"), "views[1].step"),
            (ok.replace("\"0\":80.5", "\"99\":80.5"), "patch 99"),
            (ok.replace("80.5", "300"), "grey level"),
            (
                ok.replace(
                    "{\"0\":80.5}",
                    "{\"0\":80.5},\"colours\":{\"0\":[90,80,400]}",
                ),
                "views[0].colours[0]",
            ),
            (
                ok.replace(
                    "{\"0\":80.5}",
                    "{\"0\":80.5},\"colours\":{\"3\":[90,80,70]}",
                ),
                "no grey level",
            ),
            (
                ok.replace(
                    "{\"0\":80.5}",
                    "{\"0\":80.5},\"background_colour\":[1,2,-3]",
                ),
                "background_colour",
            ),
            ("[]".to_string(), "not a face-shades"),
        ] {
            let e = FaceShades::parse(&bad, &m, 2).unwrap_err();
            assert!(e.contains(why), "{e}");
        }
        assert!(FaceShades::parse(ok, &m, 3)
            .unwrap_err()
            .contains("3 steps"));
    }
}
