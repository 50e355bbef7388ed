//! The ⟨n2, n3, n4, n5, f⟩ features of a polyhedron seen orthographically
//! along a view direction (paper, Section IV-B): the number of visible
//! corners at which 2, 3, 4 and 5 visible edges meet, and the number of
//! visible faces.
//!
//! Definitions (exact geometry, ray casting; no pixels):
//! - A face *faces the sensor* when n·v > [`FeatureConfig::edge_on_tolerance`]
//!   (v: unit direction from the object towards the sensor). A face seen
//!   exactly edge-on (n·v = 0 up to rounding) is not visible, nor are its
//!   edges unless the other face of the edge faces the sensor.
//! - A point is *occluded* when the ray from it towards the sensor meets a
//!   triangle of another face (barycentric test inclusive of the triangle's
//!   border, so a ray leaving the solid through an edge or a vertex still
//!   counts as blocked).
//! - A face is *visible* when it faces the sensor and at least one of its
//!   sample points (centroids of a k×k subdivision of each triangle) is not
//!   occluded. Faces visible only through slivers thinner than the sample
//!   spacing are missed: that is the one approximation here.
//! - An edge is *visible at a corner* when one of its two faces faces the
//!   sensor and the point at a fraction [`FeatureConfig::edge_probe`] along
//!   the edge from the corner is not occluded (faces of the corner may
//!   occlude it: a concave corner seen from behind).
//! - A corner is *visible* when the ray from the vertex meets no triangle
//!   of a face not incident to it; it counts in n_k when exactly k of its
//!   edges are visible at it (k = 2…5; a corner with one or six and more
//!   visible edges is not counted: the paper's vector stops at five).
//!   Crossings of an occluding contour with an edge are not corners: only
//!   vertices of the polyhedron are.

use bvh::aabb::{Aabb, Bounded, IntersectsAabb};
use bvh::bounding_hierarchy::BHShape;
use bvh::bvh::Bvh;
use rayon::prelude::*;

use super::polyhedron::{cross, dot, sub};
use super::Polyhedron;
use crate::labels::{FeatureVector, RawAspectData, Topology};
use crate::viewspace::GeodesicSphere;

/// Feature names, in vector order.
pub const CAD_FEATURES: [&str; 5] = ["n2", "n3", "n4", "n5", "f"];

/// Tolerances of the visibility computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureConfig {
    /// A face faces the sensor when n·v exceeds this cosine (1e-9: only
    /// faces seen edge-on up to rounding, |angle − 90°| < 10⁻⁹ rad, are
    /// rejected; a face at 89.9° counts).
    pub edge_on_tolerance: f64,
    /// Face samples: each triangle is cut into k² sub-triangles whose
    /// centroids are tested for occlusion.
    pub face_samples: usize,
    /// Where an edge's visibility at a corner is tested, as a fraction of
    /// the edge's length from the corner.
    pub edge_probe: f64,
}

impl Default for FeatureConfig {
    fn default() -> Self {
        FeatureConfig {
            edge_on_tolerance: 1e-9,
            face_samples: 4,
            edge_probe: 1e-4,
        }
    }
}

/// Calls `visit` on the sample points of face `face` (centroids of a k×k
/// subdivision of each of its triangles, upright then inverted), in order,
/// until it returns true; true when one did.
fn any_sample(
    p: &Polyhedron,
    face: usize,
    k: usize,
    mut visit: impl FnMut([f64; 3]) -> bool,
) -> bool {
    let k = k.max(1);
    let kf = k as f64;
    for &t in &p.faces[face].triangles {
        let [a, b, c] = p.triangles[t].map(|i| p.vertices[i]);
        let at = |u: f64, w: f64| -> [f64; 3] {
            std::array::from_fn(|x| a[x] + u * (b[x] - a[x]) + w * (c[x] - a[x]))
        };
        for i in 0..k {
            for j in 0..k - i {
                // Upright sub-triangle centroid.
                if visit(at((i as f64 + 1.0 / 3.0) / kf, (j as f64 + 1.0 / 3.0) / kf)) {
                    return true;
                }
                // Inverted sub-triangle centroid.
                if i + j + 1 < k
                    && visit(at((i as f64 + 2.0 / 3.0) / kf, (j as f64 + 2.0 / 3.0) / kf))
                {
                    return true;
                }
            }
        }
    }
    false
}

/// A triangle in the bounding-volume hierarchy.
struct Boxed {
    triangle: u32,
    aabb: Aabb<f64, 3>,
    node: usize,
}

impl Bounded<f64, 3> for Boxed {
    fn aabb(&self) -> Aabb<f64, 3> {
        self.aabb
    }
}

impl BHShape<f64, 3> for Boxed {
    fn set_bh_node_index(&mut self, index: usize) {
        self.node = index;
    }
    fn bh_node_index(&self) -> usize {
        self.node
    }
}

/// The half-line from `o` along `d`, as a query of the hierarchy: a box
/// is met when the slabs overlap at some t ≥ 0 (a zero direction
/// component: when `o` is within that slab). The boxes are padded, so the
/// test can be loose by rounding and still never drop a triangle.
struct HalfLine {
    o: [f64; 3],
    d: [f64; 3],
}

impl IntersectsAabb<f64, 3> for HalfLine {
    fn intersects_aabb(&self, b: &Aabb<f64, 3>) -> bool {
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for k in 0..3 {
            let (lo, hi) = (b.min[k], b.max[k]);
            if self.d[k] == 0.0 {
                if self.o[k] < lo || self.o[k] > hi {
                    return false;
                }
                continue;
            }
            let (mut x, mut y) = ((lo - self.o[k]) / self.d[k], (hi - self.o[k]) / self.d[k]);
            if x > y {
                std::mem::swap(&mut x, &mut y);
            }
            t0 = t0.max(x);
            t1 = t1.min(y);
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

/// The occlusion oracle of a polyhedron, built once for all views: its
/// triangles in a bounding-volume hierarchy (the `bvh` crate), so that a
/// ray meets O(log n) boxes instead of every triangle.
struct Occluder<'a> {
    p: &'a Polyhedron,
    bvh: Bvh<f64, 3>,
    boxes: Vec<Boxed>,
    eps: f64,
    /// Every object edge convex: the solid is convex, and a ray from its
    /// surface is blocked only when it starts into the solid (back-face
    /// culling is exact), so no ray needs casting.
    convex: bool,
}

/// Barycentric slack of the inclusive triangle test.
const BARY_EPS: f64 = 1e-9;

impl<'a> Occluder<'a> {
    fn new(p: &'a Polyhedron, cast_rays: bool) -> Self {
        let convex = !cast_rays && p.is_convex();
        if convex {
            return Occluder {
                p,
                bvh: Bvh { nodes: Vec::new() },
                boxes: Vec::new(),
                eps: 0.0,
                convex,
            };
        }
        // Padding far above the slack of the exact test (BARY_EPS of a
        // triangle's size, eps along the ray).
        let pad = 1e-7 * p.scale;
        let mut boxes: Vec<Boxed> = p
            .triangles
            .iter()
            .enumerate()
            .map(|(t, tri)| {
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for &i in tri {
                    for k in 0..3 {
                        lo[k] = lo[k].min(p.vertices[i][k] - pad);
                        hi[k] = hi[k].max(p.vertices[i][k] + pad);
                    }
                }
                Boxed {
                    triangle: t as u32,
                    aabb: Aabb::with_bounds(lo.into(), hi.into()),
                    node: 0,
                }
            })
            .collect();
        let bvh = Bvh::build(&mut boxes);
        Occluder {
            p,
            bvh,
            boxes,
            eps: 1e-9 * p.scale,
            convex,
        }
    }

    /// True when the ray from `o` along the unit direction `d` (towards
    /// the sensor) meets a triangle whose face is not in `exclude`
    /// (increasing).
    fn occluded(&self, o: [f64; 3], d: [f64; 3], exclude: &[usize]) -> bool {
        let ray = HalfLine { o, d };
        self.bvh
            .traverse_iterator(&ray, &self.boxes)
            .any(|b| self.hits(b.triangle as usize, o, d, exclude))
    }

    fn hits(&self, t: usize, o: [f64; 3], d: [f64; 3], exclude: &[usize]) -> bool {
        if exclude.binary_search(&self.p.triangle_face[t]).is_ok() {
            return false;
        }
        let [a, b, c] = self.p.triangles[t].map(|i| self.p.vertices[i]);
        // Möller–Trumbore.
        let e1 = sub(b, a);
        let e2 = sub(c, a);
        let pv = cross(d, e2);
        let det = dot(e1, pv);
        if det.abs() < 1e-15 * self.p.scale * self.p.scale {
            return false; // triangle seen edge-on: it covers no area
        }
        let inv = 1.0 / det;
        let s = sub(o, a);
        let bu = dot(s, pv) * inv;
        if !(-BARY_EPS..=1.0 + BARY_EPS).contains(&bu) {
            return false;
        }
        let qv = cross(s, e1);
        let bv = dot(d, qv) * inv;
        if bv < -BARY_EPS || bu + bv > 1.0 + BARY_EPS {
            return false;
        }
        dot(e2, qv) * inv > self.eps
    }
}

/// ⟨n2, n3, n4, n5, f⟩ of `p` seen along `dir` (from the object towards
/// the sensor; need not be unit length, must not be zero).
pub fn view_features(p: &Polyhedron, dir: [f64; 3], cfg: &FeatureConfig) -> [u32; 5] {
    features_with(&Occluder::new(p, false), dir, cfg)
}

fn features_with(occ: &Occluder, dir: [f64; 3], cfg: &FeatureConfig) -> [u32; 5] {
    let p = occ.p;
    let l = dot(dir, dir).sqrt();
    let mut out = [0u32; 5];
    if l.is_nan() || l <= 0.0 || !l.is_finite() {
        return out;
    }
    let v = dir.map(|x| x / l);
    let front: Vec<bool> = p
        .faces
        .iter()
        .map(|f| dot(f.normal, v) > cfg.edge_on_tolerance)
        .collect();
    if occ.convex {
        return convex_features(p, v, &front);
    }
    for (fi, &facing) in front.iter().enumerate() {
        if facing && any_sample(p, fi, cfg.face_samples, |q| !occ.occluded(q, v, &[fi])) {
            out[4] += 1;
        }
    }
    for c in &p.corners {
        let o = p.vertices[c.vertex];
        if occ.occluded(o, v, &c.faces) {
            continue;
        }
        let mut k = 0;
        for &e in &c.edges {
            let edge = p.edges[e];
            if !(front[edge.faces[0]] || front[edge.faces[1]]) {
                continue;
            }
            let other = if edge.ends[0] == c.vertex {
                edge.ends[1]
            } else {
                edge.ends[0]
            };
            let q = p.vertices[other];
            let probe: [f64; 3] = std::array::from_fn(|x| o[x] + cfg.edge_probe * (q[x] - o[x]));
            let faces = [
                edge.faces[0].min(edge.faces[1]),
                edge.faces[0].max(edge.faces[1]),
            ];
            if !occ.occluded(probe, v, &faces) {
                k += 1;
                if k > 5 {
                    break; // the paper's vector stops at five
                }
            }
        }
        if (2..=5).contains(&k) {
            out[k - 2] += 1;
        }
    }
    out
}

/// The features of a convex polyhedron: a face is visible when it faces
/// the sensor, a corner when one of its faces has n·v > 0 (the ray from it
/// leaves the solid), and an edge at a visible corner when one of its faces
/// faces the sensor — what the ray casting finds on a convex solid, without
/// casting (tested against it).
fn convex_features(p: &Polyhedron, v: [f64; 3], front: &[bool]) -> [u32; 5] {
    let mut out = [0u32; 5];
    out[4] = front.iter().filter(|&&f| f).count() as u32;
    for c in &p.corners {
        if !c.faces.iter().any(|&f| dot(p.faces[f].normal, v) > 0.0) {
            continue;
        }
        let k = c
            .edges
            .iter()
            .filter(|&&e| front[p.edges[e].faces[0]] || front[p.edges[e].faces[1]])
            .count();
        if (2..=5).contains(&k) {
            out[k - 2] += 1;
        }
    }
    out
}

/// The features at every site of `sphere` (in parallel).
pub fn sphere_features(
    p: &Polyhedron,
    sphere: &GeodesicSphere,
    cfg: &FeatureConfig,
) -> Vec<FeatureVector> {
    let occ = Occluder::new(p, false);
    sphere
        .directions()
        .par_iter()
        .map(|&d| FeatureVector(features_with(&occ, d, cfg).to_vec()))
        .collect()
}

/// Raw aspect data of `p` on `sphere`: features at every site, the same
/// as truth, and each site's unit view direction.
pub fn sphere_labels(
    object: &str,
    p: &Polyhedron,
    sphere: &GeodesicSphere,
    cfg: &FeatureConfig,
) -> RawAspectData {
    let feats = sphere_features(p, sphere, cfg);
    RawAspectData {
        object: object.to_string(),
        features: CAD_FEATURES.iter().map(|s| s.to_string()).collect(),
        topology: Topology::Geodesic {
            frequency: sphere.frequency(),
        },
        sites: feats.iter().cloned().map(Some).collect(),
        truth: Some(feats),
        directions: Some(sphere.directions().to_vec()),
        source: Some(serde_json::json!({
            "cad": {
                "faces": p.faces.len(),
                "corners": p.corners.len(),
                "edge_on_tolerance": cfg.edge_on_tolerance,
                "face_samples": cfg.face_samples,
                "edge_probe": cfg.edge_probe,
            }
        })),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cad::builtin::{cube, l_prism};
    use crate::cad::polyhedron::GENERIC_POSE;

    fn f(p: &Polyhedron, d: [f64; 3]) -> [u32; 5] {
        view_features(p, d, &FeatureConfig::default())
    }

    #[test]
    fn cube_face_edge_and_vertex_views() {
        let c = cube();
        // Along a face normal: one square, four corners of two edges each
        // (the side faces are edge-on, so the four edges along the view
        // are not seen).
        for d in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ] {
            assert_eq!(f(&c, d), [4, 0, 0, 0, 1], "{d:?}");
        }
        // Along an edge bisector: two faces; the two ends of the middle
        // edge have three visible edges, the four outer corners two.
        for d in [[1.0, 1.0, 0.0], [0.0, -1.0, 1.0], [-1.0, 0.0, -1.0]] {
            assert_eq!(f(&c, d), [4, 2, 0, 0, 2], "{d:?}");
        }
        // Along a body diagonal: three faces; the centre corner and the
        // three hexagon corners joined to it have three edges, the other
        // three hexagon corners two; the far corner is hidden.
        for d in [[1.0, 1.0, 1.0], [-1.0, 1.0, -1.0], [1.0, -1.0, -1.0]] {
            assert_eq!(f(&c, d), [3, 4, 0, 0, 3], "{d:?}");
        }
    }

    #[test]
    fn l_prism_self_occlusion_worked_by_hand() {
        let p = l_prism();
        // Seen from v = (2, −1, 1): facing faces y=0, x=2, x=1 (the inner
        // wall of the short arm, y ∈ [1, 2]) and the top. The inner wall is
        // partly hidden by the long arm (points with y < 1.5 and
        // z < 2 − y), but visible elsewhere: f = 4.
        // Corners: b₃ = (1,1,0) is hidden inside the long arm's shadow
        // (its ray exits through the x = 2 face at (2, 0.5, 0.5)); at
        // t₃ = (1,1,1) the concave vertical edge is hidden, leaving two
        // visible edges. Two edges: b₀, b₂, b₄, t₃, t₅; three: b₁, t₀,
        // t₁, t₂, t₄; b₅ has none.
        assert_eq!(f(&p, [2.0, -1.0, 1.0]), [5, 5, 0, 0, 4]);
        // From v = (1, −2, −0.1) the inner wall x = 1 faces the sensor but
        // is entirely behind the long arm: the visible faces are y = 0,
        // x = 2 and the bottom only.
        assert_eq!(f(&p, [1.0, -2.0, -0.1])[4], 3);
    }

    #[test]
    fn convex_shortcut_equals_ray_casting() {
        // A turned cube and a turned heptagonal prism: at every site of
        // the Q = 8 sphere the convex rule gives what the rays give.
        let sphere = GeodesicSphere::new(8).unwrap();
        let radii = [1.0, 1.2, 0.9, 1.1, 1.0, 1.3, 0.95];
        let base: Vec<[f64; 2]> = (0..7)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 7.0;
                [radii[i] * a.cos(), radii[i] * a.sin()]
            })
            .collect();
        let prism = crate::cad::builtin::prism(&base, -0.7, 0.8);
        let cfg = FeatureConfig::default();
        for p in [
            cube().rotated(GENERIC_POSE),
            prism.rotated([5.0, 40.0, 70.0]),
        ] {
            assert!(p.is_convex());
            let (fast, rays) = (Occluder::new(&p, false), Occluder::new(&p, true));
            assert!(fast.convex && !rays.convex);
            for &d in sphere.directions() {
                assert_eq!(
                    features_with(&fast, d, &cfg),
                    features_with(&rays, d, &cfg),
                    "{d:?}"
                );
            }
        }
        assert!(!l_prism().is_convex());
    }

    #[test]
    fn features_are_invariant_under_the_cube_symmetries() {
        // The 48 symmetries of the cube permute views; the features of a
        // generic direction and its image must agree.
        let c = cube();
        let d = [0.3, 0.5, 0.81];
        let want = f(&c, d);
        for perm in [[0, 1, 2], [1, 2, 0], [2, 0, 1], [1, 0, 2]] {
            for signs in [[1.0, 1.0, 1.0], [-1.0, 1.0, -1.0], [1.0, -1.0, -1.0]] {
                let e: [f64; 3] = std::array::from_fn(|k| signs[k] * d[perm[k]]);
                assert_eq!(f(&c, e), want, "{e:?}");
            }
        }
        assert_eq!(want, [3, 4, 0, 0, 3]);
    }
}
