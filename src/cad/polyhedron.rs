//! A validated, closed, outward-oriented polyhedron: triangles grouped into
//! planar faces (coplanar adjacent triangles merged), the object's edges
//! (mesh edges between different faces) and its corners (vertices where at
//! least three object edges meet; a vertex on a straight edge or inside a
//! face is not a corner).

use std::collections::HashMap;

use super::{Mesh, MeshError};

/// Tolerances of validation and merging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolyhedronConfig {
    /// Adjacent triangles with unit normals n₁·n₂ ≥ 1 − this are coplanar
    /// and merged into one face (1e-9 ≈ 4.5·10⁻⁵ rad, far above the
    /// rounding of single-precision STL input).
    pub coplanar_tolerance: f64,
    /// A triangle with area ≤ this × (bounding-box diagonal)² is
    /// degenerate (an error).
    pub degenerate_area: f64,
}

impl Default for PolyhedronConfig {
    fn default() -> Self {
        PolyhedronConfig {
            coplanar_tolerance: 1e-9,
            degenerate_area: 1e-14,
        }
    }
}

/// A planar face: coplanar adjacent triangles merged.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Outward unit normal.
    pub normal: [f64; 3],
    /// Its triangles (indices into [`Polyhedron::triangles`]).
    pub triangles: Vec<usize>,
}

/// An object edge segment: a mesh edge between two different faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObjectEdge {
    /// End vertices.
    pub ends: [usize; 2],
    /// The two faces it separates.
    pub faces: [usize; 2],
}

/// A corner: a vertex where at least three object edges meet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Corner {
    /// The vertex.
    pub vertex: usize,
    /// Its object edges (indices into [`Polyhedron::edges`]).
    pub edges: Vec<usize>,
    /// The faces around it.
    pub faces: Vec<usize>,
}

/// A closed, oriented, 2-manifold polyhedron with planar faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyhedron {
    /// Welded vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Outward-oriented triangles.
    pub triangles: Vec<[usize; 3]>,
    /// The face of each triangle.
    pub triangle_face: Vec<usize>,
    /// The planar faces.
    pub faces: Vec<Face>,
    /// The object edges.
    pub edges: Vec<ObjectEdge>,
    /// The corners.
    pub corners: Vec<Corner>,
    /// Bounding-box diagonal (the length scale of all tolerances).
    pub scale: f64,
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

impl Polyhedron {
    /// Validates `mesh` and builds the polyhedron. Errors: empty mesh,
    /// non-finite coordinates, bad indices, degenerate triangles, open
    /// (boundary) edges, non-manifold edges or vertices, inconsistent
    /// orientation, no enclosed volume. Exactly equal positions are welded
    /// first (STL stores every triangle's corners separately); an inward
    /// orientation is flipped.
    pub fn from_mesh(mesh: &Mesh, cfg: &PolyhedronConfig) -> Result<Self, MeshError> {
        if mesh.vertices.is_empty() || mesh.triangles.is_empty() {
            return Err(MeshError::new("empty mesh: no vertices or no faces"));
        }
        for (i, v) in mesh.vertices.iter().enumerate() {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(MeshError::new(format!(
                    "vertex {i} has a non-finite coordinate {v:?}"
                )));
            }
        }
        // Weld exact duplicates; keep only used vertices, in input order.
        let mut used = vec![false; mesh.vertices.len()];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            for &i in tri {
                *used.get_mut(i).ok_or_else(|| {
                    MeshError::new(format!(
                        "triangle {t} refers to vertex {i}, but there are {}",
                        mesh.vertices.len()
                    ))
                })? = true;
            }
        }
        let mut ids: HashMap<[u64; 3], usize> = HashMap::new();
        let mut vertices = Vec::new();
        let mut remap = vec![usize::MAX; mesh.vertices.len()];
        for (i, v) in mesh.vertices.iter().enumerate() {
            if used[i] {
                // +0.0 for −0.0 so that they weld.
                let key = v.map(|x| (x + 0.0).to_bits());
                remap[i] = *ids.entry(key).or_insert_with(|| {
                    vertices.push(*v);
                    vertices.len() - 1
                });
            }
        }
        let mut triangles: Vec<[usize; 3]> =
            mesh.triangles.iter().map(|t| t.map(|i| remap[i])).collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in &vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let scale = norm(sub(hi, lo));
        if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
            return Err(MeshError::new(
                "the mesh has no extent (all vertices coincide)",
            ));
        }
        let mut normals = Vec::with_capacity(triangles.len());
        for (t, &[a, b, c]) in triangles.iter().enumerate() {
            let n = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]));
            let area2 = norm(n);
            if a == b || b == c || a == c || area2 <= 2.0 * cfg.degenerate_area * scale * scale {
                return Err(MeshError::new(format!(
                    "triangle {t} is degenerate (zero area or repeated vertex)"
                )));
            }
            normals.push(n.map(|x| x / area2));
        }
        // Edge topology: every undirected edge in exactly two triangles,
        // once in each direction.
        let mut directed: HashMap<(usize, usize), usize> =
            HashMap::with_capacity(3 * triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                if let Some(&other) = directed.get(&(a, b)) {
                    return Err(if directed.contains_key(&(b, a)) {
                        MeshError::new(format!(
                            "non-manifold edge {a}–{b}: in more than two triangles ({other}, {t}, …)"
                        ))
                    } else {
                        MeshError::new(format!(
                            "triangles {other} and {t} are inconsistently oriented (both run edge {a}→{b}), or the edge is non-manifold"
                        ))
                    });
                }
                directed.insert((a, b), t);
            }
        }
        for &(a, b) in directed.keys() {
            if !directed.contains_key(&(b, a)) {
                return Err(MeshError::new(format!(
                    "open mesh: edge {a}–{b} belongs to one triangle only (the surface must be closed)"
                )));
            }
        }
        // Vertex manifoldness: the triangles around a vertex form one fan.
        let mut next: Vec<Vec<(usize, usize)>> = vec![Vec::new(); vertices.len()];
        for tri in &triangles {
            for k in 0..3 {
                next[tri[k]].push((tri[(k + 1) % 3], tri[(k + 2) % 3]));
            }
        }
        for (v, fan) in next.iter().enumerate() {
            let map: HashMap<usize, usize> = fan.iter().copied().collect();
            let Some(&(start, _)) = fan.first() else {
                continue;
            };
            let (mut cur, mut len) = (start, 0usize);
            loop {
                cur = map[&cur];
                len += 1;
                if cur == start || len > fan.len() {
                    break;
                }
            }
            if len != fan.len() {
                return Err(MeshError::new(format!(
                    "non-manifold vertex {v}: its triangles form more than one fan"
                )));
            }
        }
        // Orientation: outward when the signed volume is positive.
        let volume: f64 = triangles
            .iter()
            .map(|&[a, b, c]| dot(vertices[a], cross(vertices[b], vertices[c])) / 6.0)
            .sum();
        if volume.abs() <= 1e-12 * scale * scale * scale {
            return Err(MeshError::new("the mesh encloses no volume"));
        }
        if volume < 0.0 {
            for t in triangles.iter_mut() {
                t.swap(1, 2);
            }
            for n in normals.iter_mut() {
                *n = n.map(|x| -x);
            }
        }
        // Merge coplanar adjacent triangles.
        let mut parent: Vec<usize> = (0..triangles.len()).collect();
        let mut edge_tris: Vec<((usize, usize), usize, usize)> = Vec::new();
        for (&(a, b), &t1) in &directed {
            if a < b {
                let t2 = directed[&(b, a)];
                edge_tris.push(((a, b), t1, t2));
            }
        }
        edge_tris.sort_unstable();
        for &(_, t1, t2) in &edge_tris {
            if dot(normals[t1], normals[t2]) >= 1.0 - cfg.coplanar_tolerance {
                let (r1, r2) = (find(&mut parent, t1), find(&mut parent, t2));
                if r1 != r2 {
                    parent[r1.max(r2)] = r1.min(r2);
                }
            }
        }
        let mut face_of_root: HashMap<usize, usize> = HashMap::new();
        let mut triangle_face = vec![0; triangles.len()];
        let mut faces: Vec<Face> = Vec::new();
        for (t, tf) in triangle_face.iter_mut().enumerate() {
            let r = find(&mut parent, t);
            let f = *face_of_root.entry(r).or_insert_with(|| {
                faces.push(Face {
                    normal: [0.0; 3],
                    triangles: Vec::new(),
                });
                faces.len() - 1
            });
            *tf = f;
            faces[f].triangles.push(t);
        }
        for face in faces.iter_mut() {
            let mut n = [0.0; 3];
            for &t in &face.triangles {
                let [a, b, c] = triangles[t];
                let w = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]));
                for k in 0..3 {
                    n[k] += w[k];
                }
            }
            let l = norm(n);
            face.normal = n.map(|x| x / l);
        }
        let mut edges = Vec::new();
        let mut vertex_edges: Vec<Vec<usize>> = vec![Vec::new(); vertices.len()];
        for &((a, b), t1, t2) in &edge_tris {
            let (f1, f2) = (triangle_face[t1], triangle_face[t2]);
            if f1 != f2 {
                vertex_edges[a].push(edges.len());
                vertex_edges[b].push(edges.len());
                edges.push(ObjectEdge {
                    ends: [a, b],
                    faces: [f1, f2],
                });
            }
        }
        let mut vertex_faces: Vec<Vec<usize>> = vec![Vec::new(); vertices.len()];
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                vertex_faces[v].push(triangle_face[t]);
            }
        }
        let corners = (0..vertices.len())
            .filter(|&v| vertex_edges[v].len() >= 3)
            .map(|v| {
                let mut fs = vertex_faces[v].clone();
                fs.sort_unstable();
                fs.dedup();
                Corner {
                    vertex: v,
                    edges: vertex_edges[v].clone(),
                    faces: fs,
                }
            })
            .collect();
        Ok(Polyhedron {
            vertices,
            triangles,
            triangle_face,
            faces,
            edges,
            corners,
            scale,
        })
    }

    /// The enclosed volume (positive: outward orientation).
    pub fn volume(&self) -> f64 {
        let v = &self.vertices;
        self.triangles
            .iter()
            .map(|&[a, b, c]| dot(v[a], cross(v[b], v[c])) / 6.0)
            .sum()
    }
}

impl Polyhedron {
    /// The same polyhedron turned by the rotation with Euler angles
    /// (roll, pitch, yaw) in degrees (nalgebra's convention): vertices and
    /// face normals rotate; topology, faces, edges and corners are
    /// unchanged.
    pub fn rotated(&self, roll_pitch_yaw_deg: [f64; 3]) -> Polyhedron {
        let [r, p, y] = roll_pitch_yaw_deg.map(f64::to_radians);
        let rot = nalgebra::Rotation3::from_euler_angles(r, p, y);
        let turn = |v: [f64; 3]| {
            let w = rot * nalgebra::Vector3::new(v[0], v[1], v[2]);
            [w.x, w.y, w.z]
        };
        let mut out = self.clone();
        for v in out.vertices.iter_mut() {
            *v = turn(*v);
        }
        for f in out.faces.iter_mut() {
            f.normal = turn(f.normal);
        }
        out
    }
}

/// A generic pose for CAD objects on the sphere (roll, pitch, yaw in
/// degrees): no face normal of an axis-aligned object lies in one of the
/// geodesic grid's planes of sites, so no site sees a face exactly edge-on
/// (an accidental view that an AAG removes as a one-site "aspect").
pub const GENERIC_POSE: [f64; 3] = [17.0, 23.0, 31.0];
