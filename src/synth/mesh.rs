//! Triangle meshes built from primitives (box, prism from a polygon,
//! frustum/cylinder/cone, ellipsoid, disc), with the extra geometry the
//! ground truth needs: surface patches (planar faces and smooth patches) and
//! circular rims.
//!
//! Within one primitive the vertices are shared, so that the crease and
//! silhouette edges can be found from the triangle adjacency; different
//! primitives never share vertices (where a wing enters a fuselage there is
//! no mesh edge — the ground truth does not see intersection curves).

use std::collections::BTreeMap;

use nalgebra::{Rotation3, Vector3};

/// A 3-D point or vector.
pub type Vec3 = Vector3<f64>;

/// Adjacent triangles whose normals differ by more than this angle meet at
/// a crease (a visible edge); smaller angles are tessellation of a smooth
/// surface. Tessellations here use at most 15° per segment.
pub const CREASE_ANGLE_DEG: f64 = 35.0;

/// Surface appearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Linear RGB albedo in [0, 1].
    pub albedo: [f32; 3],
    /// Specular (Blinn–Phong) strength.
    pub specular: f32,
    /// Blinn–Phong exponent.
    pub shininess: f32,
}

impl Material {
    /// A material with the given albedo (sRGB-ish 0–255) and a mild
    /// plastic specular.
    pub fn rgb(r: u8, g: u8, b: u8) -> Self {
        Material {
            albedo: [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0],
            specular: 0.25,
            shininess: 24.0,
        }
    }

    /// Same albedo, different specular strength and exponent.
    pub fn with_specular(mut self, specular: f32, shininess: f32) -> Self {
        self.specular = specular;
        self.shininess = shininess;
        self
    }
}

/// Kind of a surface patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PatchKind {
    /// A planar face.
    Planar,
    /// A smooth curved patch (side of a cylinder, an ellipsoid).
    Smooth,
}

/// A surface patch: the unit a region detector segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// Planar or smooth.
    pub kind: PatchKind,
    /// Index into [`Mesh::materials`].
    pub material: usize,
}

/// A triangle with per-corner shading normals and its patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// Vertex indices (counter-clockwise seen from outside).
    pub v: [u32; 3],
    /// Shading normals at the corners (unit).
    pub n: [Vec3; 3],
    /// Index into [`Mesh::patches`].
    pub patch: u32,
}

/// A circular rim (the edge of a cylinder cap, a wheel, an engine intake).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rim {
    /// Centre.
    pub centre: Vec3,
    /// Unit normal, pointing out of the solid.
    pub normal: Vec3,
    /// Radius.
    pub radius: f64,
}

/// A triangle mesh with patches, materials and rims.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<Triangle>,
    /// Surface patches.
    pub patches: Vec<Patch>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Circular rims.
    pub rims: Vec<Rim>,
}

/// Position and orientation of a primitive in the model.
#[derive(Debug, Clone, Copy)]
pub struct Place {
    /// Rotation applied first.
    pub rotation: Rotation3<f64>,
    /// Translation applied after the rotation.
    pub translation: Vec3,
}

impl Place {
    /// A translation.
    pub fn at(x: f64, y: f64, z: f64) -> Self {
        Place {
            rotation: Rotation3::identity(),
            translation: Vec3::new(x, y, z),
        }
    }

    /// Rotates about the x, y and z axes (degrees, applied in that order)
    /// before translating.
    pub fn rot(mut self, rx: f64, ry: f64, rz: f64) -> Self {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rz.to_radians())
            * Rotation3::from_axis_angle(&Vector3::y_axis(), ry.to_radians())
            * Rotation3::from_axis_angle(&Vector3::x_axis(), rx.to_radians());
        self.rotation = r * self.rotation;
        self
    }

    fn point(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    fn vector(&self, v: &Vec3) -> Vec3 {
        self.rotation * v
    }
}

/// A primitive in its own coordinates, before placing it in a mesh.
#[derive(Debug, Clone, Default)]
pub struct Part {
    vertices: Vec<Vec3>,
    /// (vertices, normals, local patch index)
    triangles: Vec<([u32; 3], [Vec3; 3], usize)>,
    patches: Vec<PatchKind>,
    rims: Vec<Rim>,
}

impl Part {
    fn vertex(&mut self, p: Vec3) -> u32 {
        self.vertices.push(p);
        (self.vertices.len() - 1) as u32
    }

    fn patch(&mut self, kind: PatchKind) -> usize {
        self.patches.push(kind);
        self.patches.len() - 1
    }

    /// A flat triangle with the geometric normal.
    fn flat(&mut self, v: [u32; 3], patch: usize) {
        let [a, b, c] = v.map(|i| self.vertices[i as usize]);
        let n = (b - a).cross(&(c - a));
        let n = if n.norm() > 0.0 {
            n.normalize()
        } else {
            Vec3::z()
        };
        self.triangles.push((v, [n, n, n], patch));
    }

    /// A flat convex-or-not polygon (counter-clockwise seen along `normal`)
    /// as one planar patch.
    fn polygon(&mut self, idx: &[u32], patch: usize) {
        let pts: Vec<Vec3> = idx.iter().map(|&i| self.vertices[i as usize]).collect();
        for [a, b, c] in ear_clip(&pts) {
            self.flat([idx[a], idx[b], idx[c]], patch);
        }
    }
}

/// Ear-clipping triangulation of a simple planar polygon (counter-clockwise
/// about its own normal). Written by hand: the polygons here have at most a
/// dozen corners, and this is 30 lines against a dependency.
fn ear_clip(pts: &[Vec3]) -> Vec<[usize; 3]> {
    let n = pts.len();
    if n < 3 {
        return Vec::new();
    }
    // Newell normal of the polygon.
    let mut normal = Vec3::zeros();
    for i in 0..n {
        normal += pts[i].cross(&pts[(i + 1) % n]);
    }
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    let convex = |a: &Vec3, b: &Vec3, c: &Vec3| (b - a).cross(&(c - b)).dot(&normal) > 1e-12;
    let inside = |p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3| {
        let s = |u: &Vec3, v: &Vec3| (v - u).cross(&(p - u)).dot(&normal) >= -1e-12;
        s(a, b) && s(b, c) && s(c, a)
    };
    let mut guard = 0;
    while idx.len() > 3 && guard < n * n {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (&pts[ia], &pts[ib], &pts[ic]);
            if !convex(a, b, c) {
                continue;
            }
            let blocked = idx
                .iter()
                .filter(|&&j| j != ia && j != ib && j != ic)
                .any(|&j| inside(&pts[j], a, b, c));
            if !blocked {
                out.push([ia, ib, ic]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            break;
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// An axis-aligned box centred at the origin with sides `sx`, `sy`, `sz`;
/// six planar faces. With `open_bottom` the face at −z is left out (for a
/// box standing on another solid, where it would be hidden anyway).
pub fn cuboid(sx: f64, sy: f64, sz: f64, open_bottom: bool) -> Part {
    let poly = [
        (-sx / 2.0, -sy / 2.0),
        (sx / 2.0, -sy / 2.0),
        (sx / 2.0, sy / 2.0),
        (-sx / 2.0, sy / 2.0),
    ];
    prism_impl(&poly, -sz / 2.0, sz / 2.0, !open_bottom)
}

/// A right prism: the simple polygon `poly` (counter-clockwise in the xy
/// plane) extruded from `z0` to `z1`; each cap and each side is a planar
/// face. Rotate it with [`Place::rot`] for profiles in other planes.
pub fn prism(poly: &[(f64, f64)], z0: f64, z1: f64) -> Part {
    prism_impl(poly, z0, z1, true)
}

fn prism_impl(poly: &[(f64, f64)], z0: f64, z1: f64, bottom: bool) -> Part {
    // Either winding is accepted: make it counter-clockwise.
    let area: f64 = (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    let mut poly = poly.to_vec();
    if area < 0.0 {
        poly.reverse();
    }
    let (z0, z1) = (z0.min(z1), z0.max(z1));
    let mut p = Part::default();
    let n = poly.len();
    let lo: Vec<u32> = poly
        .iter()
        .map(|&(x, y)| p.vertex(Vec3::new(x, y, z0)))
        .collect();
    let hi: Vec<u32> = poly
        .iter()
        .map(|&(x, y)| p.vertex(Vec3::new(x, y, z1)))
        .collect();
    let top = p.patch(PatchKind::Planar);
    p.polygon(&hi, top);
    if bottom {
        let bot = p.patch(PatchKind::Planar);
        let rev: Vec<u32> = lo.iter().rev().copied().collect();
        p.polygon(&rev, bot);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        let side = p.patch(PatchKind::Planar);
        p.flat([lo[i], lo[j], hi[j]], side);
        p.flat([lo[i], hi[j], hi[i]], side);
    }
    p
}

/// A frustum along +z from z = 0 (radius `r0`) to z = `h` (radius `r1`),
/// with `segments` sides: a cylinder when `r0 == r1`, a cone when `r1 == 0`.
/// The side is one smooth patch; each cap of non-zero radius is a planar
/// face whose edge is a [`Rim`].
pub fn frustum(r0: f64, r1: f64, h: f64, segments: usize) -> Part {
    let segments = segments.max(3);
    let mut p = Part::default();
    let ring = |p: &mut Part, r: f64, z: f64| -> Vec<u32> {
        if r <= 0.0 {
            let apex = p.vertex(Vec3::new(0.0, 0.0, z));
            return vec![apex; segments];
        }
        (0..segments)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / segments as f64;
                p.vertex(Vec3::new(r * a.cos(), r * a.sin(), z))
            })
            .collect()
    };
    let lo = ring(&mut p, r0, 0.0);
    let hi = ring(&mut p, r1, h);
    let side = p.patch(PatchKind::Smooth);
    let slope = (r0 - r1) / h;
    let normal_at = |a: f64| Vec3::new(a.cos(), a.sin(), slope).normalize();
    for k in 0..segments {
        let j = (k + 1) % segments;
        let (ak, aj) = (
            std::f64::consts::TAU * k as f64 / segments as f64,
            std::f64::consts::TAU * (k + 1) as f64 / segments as f64,
        );
        let (nk, nj) = (normal_at(ak), normal_at(aj));
        let nm = normal_at((ak + aj) / 2.0);
        if r0 > 0.0 && r1 > 0.0 {
            p.triangles
                .push(([lo[k], lo[j], hi[j]], [nk, nj, nj], side));
            p.triangles
                .push(([lo[k], hi[j], hi[k]], [nk, nj, nk], side));
        } else if r0 > 0.0 {
            p.triangles
                .push(([lo[k], lo[j], hi[k]], [nk, nj, nm], side));
        } else {
            p.triangles
                .push(([lo[k], hi[j], hi[k]], [nm, nj, nk], side));
        }
    }
    if r0 > 0.0 {
        let cap = p.patch(PatchKind::Planar);
        let rev: Vec<u32> = lo.iter().rev().copied().collect();
        p.polygon(&rev, cap);
        p.rims.push(Rim {
            centre: Vec3::zeros(),
            normal: -Vec3::z(),
            radius: r0,
        });
    }
    if r1 > 0.0 {
        let cap = p.patch(PatchKind::Planar);
        p.polygon(&hi, cap);
        p.rims.push(Rim {
            centre: Vec3::new(0.0, 0.0, h),
            normal: Vec3::z(),
            radius: r1,
        });
    }
    p
}

/// A cylinder of radius `r` and height `h` along +z from z = 0.
pub fn cylinder(r: f64, h: f64, segments: usize) -> Part {
    frustum(r, r, h, segments)
}

/// A cone of base radius `r` and height `h` along +z from z = 0.
pub fn cone(r: f64, h: f64, segments: usize) -> Part {
    frustum(r, 0.0, h, segments)
}

/// A disc (a thin cylinder) of radius `r` and thickness `t`, centred at the
/// origin, normal along z; both faces are rims.
pub fn disc(r: f64, t: f64, segments: usize) -> Part {
    let mut p = cylinder(r, t, segments);
    for v in &mut p.vertices {
        v.z -= t / 2.0;
    }
    for rim in &mut p.rims {
        rim.centre.z -= t / 2.0;
    }
    p
}

/// An ellipsoid with semi-axes `a`, `b`, `c` along x, y, z, centred at the
/// origin: one smooth patch, `slices` around z and `stacks` from pole to
/// pole.
pub fn ellipsoid(a: f64, b: f64, c: f64, slices: usize, stacks: usize) -> Part {
    let (slices, stacks) = (slices.max(3), stacks.max(2));
    let mut p = Part::default();
    let patch = p.patch(PatchKind::Smooth);
    // Parameterised by the surface normal (uniform in its latitude and
    // longitude), so that adjacent triangles never differ by more than one
    // step of normal direction, however elongated the ellipsoid: the point
    // whose normal is n is (a²nx, b²ny, c²nz)/|(a nx, b ny, c nz)|.
    let point = |n: Vec3| {
        let q = Vec3::new(a * a * n.x, b * b * n.y, c * c * n.z);
        q / Vec3::new(a * n.x, b * n.y, c * n.z).norm()
    };
    let mut normals = vec![-Vec3::z()];
    let south = p.vertex(point(-Vec3::z()));
    let mut rings = Vec::new();
    for s in 1..stacks {
        let phi = std::f64::consts::PI * s as f64 / stacks as f64 - std::f64::consts::FRAC_PI_2;
        let ring: Vec<u32> = (0..slices)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / slices as f64;
                let n = Vec3::new(phi.cos() * t.cos(), phi.cos() * t.sin(), phi.sin());
                normals.push(n);
                p.vertex(point(n))
            })
            .collect();
        rings.push(ring);
    }
    normals.push(Vec3::z());
    let north = p.vertex(point(Vec3::z()));
    let tri = |p: &mut Part, v: [u32; 3]| {
        let n = v.map(|i| normals[i as usize]);
        p.triangles.push((v, n, patch));
    };
    for k in 0..slices {
        let j = (k + 1) % slices;
        tri(&mut p, [south, rings[0][j], rings[0][k]]);
        for s in 0..rings.len() - 1 {
            let (r0, r1) = (&rings[s], &rings[s + 1]);
            let (a0, a1, b0, b1) = (r0[k], r0[j], r1[k], r1[j]);
            tri(&mut p, [a0, a1, b1]);
            tri(&mut p, [a0, b1, b0]);
        }
        let last = &rings[rings.len() - 1];
        let (lk, lj) = (last[k], last[j]);
        tri(&mut p, [lk, lj, north]);
    }
    p
}

/// One edge of the mesh with its (one or two) triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// End vertices.
    pub a: u32,
    /// End vertices.
    pub b: u32,
    /// A triangle on the edge.
    pub t0: u32,
    /// The other triangle, when the edge is not a boundary.
    pub t1: Option<u32>,
    /// A boundary, non-manifold edge, or a crease (dihedral angle above
    /// [`CREASE_ANGLE_DEG`]); otherwise the edge can only ever be a
    /// silhouette.
    pub crease: bool,
}

impl Mesh {
    /// Adds a material and returns its index.
    pub fn material(&mut self, m: Material) -> usize {
        self.materials.push(m);
        self.materials.len() - 1
    }

    /// Places a primitive in the mesh with the given material.
    pub fn add(&mut self, part: Part, place: Place, material: usize) {
        let base = self.vertices.len() as u32;
        let pbase = self.patches.len() as u32;
        self.vertices
            .extend(part.vertices.iter().map(|v| place.point(v)));
        for kind in &part.patches {
            self.patches.push(Patch {
                kind: *kind,
                material,
            });
        }
        for (v, n, patch) in &part.triangles {
            self.triangles.push(Triangle {
                v: v.map(|i| i + base),
                n: n.map(|n| place.vector(&n)),
                patch: pbase + *patch as u32,
            });
        }
        for r in &part.rims {
            self.rims.push(Rim {
                centre: place.point(&r.centre),
                normal: place.vector(&r.normal),
                radius: r.radius,
            });
        }
    }

    /// Geometric (unnormalised-area) normal of a triangle, normalised.
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangles[t].v.map(|i| self.vertices[i as usize]);
        let n = (b - a).cross(&(c - a));
        if n.norm() > 0.0 {
            n.normalize()
        } else {
            Vec3::zeros()
        }
    }

    /// The edges of the mesh with their triangles and crease flag, in a
    /// deterministic order.
    pub fn edges(&self) -> Vec<Edge> {
        let mut map: BTreeMap<(u32, u32), Vec<u32>> = BTreeMap::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri.v[k], tri.v[(k + 1) % 3]);
                if a == b {
                    continue;
                }
                map.entry((a.min(b), a.max(b))).or_default().push(t as u32);
            }
        }
        let cos_crease = CREASE_ANGLE_DEG.to_radians().cos();
        map.into_iter()
            .filter_map(|((a, b), ts)| {
                let t0 = *ts.first()?;
                let (t1, crease) = match ts.len() {
                    1 => (None, true),
                    2 => {
                        let c = self
                            .face_normal(t0 as usize)
                            .dot(&self.face_normal(ts[1] as usize));
                        (Some(ts[1]), c < cos_crease)
                    }
                    _ => (None, true),
                };
                Some(Edge {
                    a,
                    b,
                    t0,
                    t1,
                    crease,
                })
            })
            .collect()
    }

    /// Centre of the bounding box and the radius of the sphere about it that
    /// holds every vertex.
    pub fn bounds(&self) -> (Vec3, f64) {
        if self.vertices.is_empty() {
            return (Vec3::zeros(), 1.0);
        }
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let c = (lo + hi) / 2.0;
        let r = self
            .vertices
            .iter()
            .map(|v| (v - c).norm())
            .fold(0.0, f64::max);
        (c, r.max(1e-9))
    }

    /// Lowest z of the mesh (where it stands on the turntable).
    pub fn min_z(&self) -> f64 {
        self.vertices
            .iter()
            .map(|v| v.z)
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn add(part: Part) -> Mesh {
        let mut m = Mesh::default();
        let mat = m.material(Material::rgb(200, 200, 200));
        m.add(part, Place::at(0.0, 0.0, 0.0), mat);
        m
    }

    #[test]
    fn cube_has_twelve_crease_edges_and_six_faces() {
        let m = add(cuboid(1.0, 1.0, 1.0, false));
        assert_eq!(m.triangles.len(), 12);
        assert_eq!(m.patches.len(), 6);
        let e = m.edges();
        // 12 cube edges + 6 face diagonals; the diagonals join coplanar
        // triangles and are not creases.
        assert_eq!(e.len(), 18);
        assert_eq!(e.iter().filter(|e| e.crease).count(), 12);
        assert!(e.iter().all(|e| e.t1.is_some()));
    }

    #[test]
    fn l_shaped_prism_is_closed_with_eight_faces() {
        let l = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let m = add(prism(&l, 0.0, 1.0));
        // caps: 6 corners → 4 triangles each; 6 sides × 2.
        assert_eq!(m.triangles.len(), 4 + 4 + 12);
        assert_eq!(m.patches.len(), 8);
        // Closed: every edge has two triangles. Creases: 6 top + 6 bottom +
        // 6 vertical.
        let e = m.edges();
        assert!(e.iter().all(|e| e.t1.is_some()));
        assert_eq!(e.iter().filter(|e| e.crease).count(), 18);
        // Outward normals: the top cap's triangles point up.
        assert!(m.face_normal(0).z > 0.99);
    }

    #[test]
    fn cylinder_rims_and_smooth_side() {
        let m = add(cylinder(1.0, 2.0, 24));
        assert_eq!(m.rims.len(), 2);
        assert_eq!(m.rims[1].centre, Vec3::new(0.0, 0.0, 2.0));
        let e = m.edges();
        assert!(e.iter().all(|e| e.t1.is_some()), "closed");
        // The two rim circles are creases (24 edges each); side seams are not.
        assert_eq!(e.iter().filter(|e| e.crease).count(), 48);
        let c = add(cone(1.0, 1.0, 24));
        assert!(c.edges().iter().all(|e| e.t1.is_some()), "cone closed");
        assert_eq!(c.rims.len(), 1);
    }

    #[test]
    fn ellipsoid_is_closed_and_has_no_creases() {
        let m = add(ellipsoid(2.0, 1.0, 0.5, 24, 12));
        let e = m.edges();
        assert!(e.iter().all(|e| e.t1.is_some()));
        assert_eq!(e.iter().filter(|e| e.crease).count(), 0);
        for t in 0..m.triangles.len() {
            let c = m.triangles[t].v.map(|i| m.vertices[i as usize]);
            let centre = (c[0] + c[1] + c[2]) / 3.0;
            assert!(m.face_normal(t).dot(&centre) > 0.0, "outward");
        }
    }
}
