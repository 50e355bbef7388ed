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

/// Sample points of every face, computed once per polyhedron.
struct Samples {
    per_face: Vec<Vec<[f64; 3]>>,
}

impl Samples {
    fn new(p: &Polyhedron, k: usize) -> Self {
        let k = k.max(1);
        let per_face = p
            .faces
            .iter()
            .map(|f| {
                let mut pts = Vec::new();
                for &t in &f.triangles {
                    let [a, b, c] = p.triangles[t].map(|i| p.vertices[i]);
                    let at = |u: f64, w: f64| -> [f64; 3] {
                        std::array::from_fn(|x| a[x] + u * (b[x] - a[x]) + w * (c[x] - a[x]))
                    };
                    let kf = k as f64;
                    for i in 0..k {
                        for j in 0..k - i {
                            // Upright sub-triangle centroid.
                            pts.push(at((i as f64 + 1.0 / 3.0) / kf, (j as f64 + 1.0 / 3.0) / kf));
                            if i + j + 1 < k {
                                // Inverted sub-triangle centroid.
                                pts.push(at(
                                    (i as f64 + 2.0 / 3.0) / kf,
                                    (j as f64 + 2.0 / 3.0) / kf,
                                ));
                            }
                        }
                    }
                }
                pts
            })
            .collect();
        Samples { per_face }
    }
}

/// Per-view occlusion oracle: triangles binned on a uniform grid in the
/// image plane, so that a ray meets only the triangles of its cell.
struct View<'a> {
    p: &'a Polyhedron,
    v: [f64; 3],
    u: [f64; 3],
    w: [f64; 3],
    lo: [f64; 2],
    cell: f64,
    n: usize,
    bins: Vec<Vec<u32>>,
    eps: f64,
}

/// Barycentric slack of the inclusive triangle test.
const BARY_EPS: f64 = 1e-9;

impl<'a> View<'a> {
    fn new(p: &'a Polyhedron, v: [f64; 3]) -> Self {
        // Orthonormal image basis (u, w) ⟂ v.
        let helper = if v[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let u = cross(v, helper);
        let lu = dot(u, u).sqrt();
        let u = u.map(|x| x / lu);
        let w = cross(v, u);
        let proj: Vec<[f64; 2]> = p.vertices.iter().map(|&q| [dot(q, u), dot(q, w)]).collect();
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for q in &proj {
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        let eps = 1e-9 * p.scale;
        let n = ((p.triangles.len() as f64).sqrt().ceil() as usize).clamp(1, 128);
        let cell = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / n as f64).max(1e-300) * (1.0 + 1e-9);
        let mut bins = vec![Vec::new(); n * n];
        let clamp = |x: f64| (x.max(0.0) as usize).min(n - 1);
        for (t, tri) in p.triangles.iter().enumerate() {
            let pts = tri.map(|i| proj[i]);
            let (mut a, mut b) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for q in pts {
                for k in 0..2 {
                    a[k] = a[k].min(q[k]);
                    b[k] = b[k].max(q[k]);
                }
            }
            let (x0, x1) = (
                clamp((a[0] - eps - lo[0]) / cell),
                clamp((b[0] + eps - lo[0]) / cell),
            );
            let (y0, y1) = (
                clamp((a[1] - eps - lo[1]) / cell),
                clamp((b[1] + eps - lo[1]) / cell),
            );
            for y in y0..=y1 {
                for x in x0..=x1 {
                    bins[y * n + x].push(t as u32);
                }
            }
        }
        View {
            p,
            v,
            u,
            w,
            lo,
            cell,
            n,
            bins,
            eps,
        }
    }

    /// True when the ray from `o` towards the sensor meets a triangle whose
    /// face is not in `exclude`.
    fn occluded(&self, o: [f64; 3], exclude: &[usize]) -> bool {
        let (x, y) = (dot(o, self.u), dot(o, self.w));
        let cx = ((x - self.lo[0]) / self.cell).floor();
        let cy = ((y - self.lo[1]) / self.cell).floor();
        if cx < 0.0 || cy < 0.0 || cx >= self.n as f64 || cy >= self.n as f64 {
            // Outside the image of the object: nothing in front (points of
            // the object itself project inside; rounding may push one a
            // hair outside, into the nearest cell).
            let cx = cx.clamp(0.0, (self.n - 1) as f64) as usize;
            let cy = cy.clamp(0.0, (self.n - 1) as f64) as usize;
            return self.hit_in(cy * self.n + cx, o, exclude);
        }
        self.hit_in(cy as usize * self.n + cx as usize, o, exclude)
    }

    fn hit_in(&self, bin: usize, o: [f64; 3], exclude: &[usize]) -> bool {
        let d = self.v;
        for &t in &self.bins[bin] {
            let t = t as usize;
            if exclude.contains(&self.p.triangle_face[t]) {
                continue;
            }
            let [a, b, c] = self.p.triangles[t].map(|i| self.p.vertices[i]);
            // Möller–Trumbore.
            let e1 = sub(b, a);
            let e2 = sub(c, a);
            let pv = cross(d, e2);
            let det = dot(e1, pv);
            if det.abs() < 1e-15 * self.p.scale * self.p.scale {
                continue; // triangle seen edge-on: it covers no area
            }
            let inv = 1.0 / det;
            let s = sub(o, a);
            let bu = dot(s, pv) * inv;
            if !(-BARY_EPS..=1.0 + BARY_EPS).contains(&bu) {
                continue;
            }
            let qv = cross(s, e1);
            let bv = dot(d, qv) * inv;
            if bv < -BARY_EPS || bu + bv > 1.0 + BARY_EPS {
                continue;
            }
            let dist = dot(e2, qv) * inv;
            if dist > self.eps {
                return true;
            }
        }
        false
    }
}

/// ⟨n2, n3, n4, n5, f⟩ of `p` seen along `dir` (from the object towards
/// the sensor; need not be unit length, must not be zero).
pub fn view_features(p: &Polyhedron, dir: [f64; 3], cfg: &FeatureConfig) -> [u32; 5] {
    let samples = Samples::new(p, cfg.face_samples);
    features_with(p, &samples, dir, cfg)
}

fn features_with(
    p: &Polyhedron,
    samples: &Samples,
    dir: [f64; 3],
    cfg: &FeatureConfig,
) -> [u32; 5] {
    let l = dot(dir, dir).sqrt();
    let mut out = [0u32; 5];
    if l.is_nan() || l <= 0.0 || !l.is_finite() {
        return out;
    }
    let v = dir.map(|x| x / l);
    let view = View::new(p, v);
    let front: Vec<bool> = p
        .faces
        .iter()
        .map(|f| dot(f.normal, v) > cfg.edge_on_tolerance)
        .collect();
    for (fi, pts) in samples.per_face.iter().enumerate() {
        if front[fi] && pts.iter().any(|&q| !view.occluded(q, &[fi])) {
            out[4] += 1;
        }
    }
    for c in &p.corners {
        let o = p.vertices[c.vertex];
        if view.occluded(o, &c.faces) {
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
            if !view.occluded(probe, &edge.faces) {
                k += 1;
            }
        }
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
    let samples = Samples::new(p, cfg.face_samples);
    sphere
        .directions()
        .par_iter()
        .map(|&d| FeatureVector(features_with(p, &samples, d, cfg).to_vec()))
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
