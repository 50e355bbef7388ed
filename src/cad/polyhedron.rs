//! A validated, closed, outward-oriented polyhedron: the file's polygons
//! checked for planarity and triangulated ([`super::polygon`]), grouped
//! into planar faces (a polygon of the file is one face; adjacent polygons
//! or triangles join while they stay within the planarity tolerance of the
//! face's plane), the object's edges (mesh edges between different faces)
//! and its corners (vertices where at least three object edges meet; a
//! vertex on a straight edge or inside a face is not a corner).
//!
//! Every step is linear in the size of the mesh, or n log n (welding by
//! hashing, sorting the edges, triangulating a non-convex polygon).

use std::collections::{HashMap, VecDeque};

use super::polygon::{self, PolygonError};
use super::{Mesh, MeshError};

/// Tolerances of validation and merging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolyhedronConfig {
    /// Planarity tolerance δ, a fraction of the mesh's length scale L (its
    /// bounding-box diagonal, or its largest absolute coordinate when that
    /// is larger: a written coordinate is rounded relative to its own
    /// magnitude). A polygon of the file is one face when every vertex
    /// lies within δ·L of its plane (Newell normal through the vertex
    /// mean), and is an error naming it and its deviation otherwise.
    /// Adjacent polygons (an STL's triangles) join one face while all
    /// their vertices lie within δ·L of the face's plane (area-weighted,
    /// refitted as the face grows from its largest polygon).
    /// 3·10⁻⁵: coordinates written with 6 significant digits move a vertex
    /// by at most √3·5·10⁻⁶·L ≈ 8.7·10⁻⁶·L off its plane, and the fitted
    /// plane by about as much again; single-precision (binary STL) and
    /// 9-digit files are far inside. Two faces at an angle θ whose far
    /// vertex is a from the common edge stay apart when a·sin θ > δ·L.
    pub planarity_tolerance: f64,
    /// A polygon with area ≤ this × (bounding-box diagonal)² is
    /// degenerate (an error).
    pub degenerate_area: f64,
}

impl Default for PolyhedronConfig {
    fn default() -> Self {
        PolyhedronConfig {
            planarity_tolerance: 3e-5,
            degenerate_area: 1e-14,
        }
    }
}

/// A planar face: adjacent coplanar polygons of the file merged.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Outward unit normal.
    pub normal: [f64; 3],
    /// Its triangles (indices into [`Polyhedron::triangles`]).
    pub triangles: Vec<usize>,
    /// The polygons of the file it is made of (indices into
    /// [`Mesh::polygons`], increasing).
    pub polygons: Vec<usize>,
}

/// An object edge segment: a mesh edge between two different faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObjectEdge {
    /// End vertices, in the direction in which the first face's
    /// (outward) triangles run the edge.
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
    /// The faces around it (increasing).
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
    /// How many polygons (faces, or triangles for STL) the file had.
    pub polygons_read: usize,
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

fn add_to(acc: &mut [f64; 3], a: [f64; 3], w: f64) {
    for k in 0..3 {
        acc[k] += w * a[k];
    }
}

/// The welded vertices, the polygons on them, and for each welded vertex
/// the first vertex of the file at its position (for messages).
struct Welded {
    vertices: Vec<[f64; 3]>,
    polygons: Vec<Vec<usize>>,
    first_input: Vec<usize>,
}

/// Checks indices and arities, then welds exactly equal positions (STL
/// stores every triangle's corners separately); only used vertices are
/// kept, in input order.
fn weld(mesh: &Mesh) -> Result<Welded, MeshError> {
    let nv = mesh.vertices.len();
    let mut used = vec![false; nv];
    for (f, poly) in mesh.polygons.iter().enumerate() {
        if poly.len() < 3 {
            return Err(MeshError::new(format!(
                "face {f} has {} vertices: a face needs at least 3",
                poly.len()
            )));
        }
        for &i in poly {
            *used.get_mut(i).ok_or_else(|| {
                MeshError::new(format!("face {f} refers to vertex {i}, but there are {nv}"))
            })? = true;
        }
    }
    let mut ids: HashMap<[u64; 3], usize> = HashMap::new();
    let mut vertices = Vec::new();
    let mut first_input = Vec::new();
    let mut remap = vec![usize::MAX; nv];
    for (i, v) in mesh.vertices.iter().enumerate() {
        if used[i] {
            // +0.0 for −0.0 so that they weld.
            let key = v.map(|x| (x + 0.0).to_bits());
            remap[i] = *ids.entry(key).or_insert_with(|| {
                vertices.push(*v);
                first_input.push(i);
                vertices.len() - 1
            });
        }
    }
    let polygons = mesh
        .polygons
        .iter()
        .map(|p| p.iter().map(|&i| remap[i]).collect())
        .collect();
    Ok(Welded {
        vertices,
        polygons,
        first_input,
    })
}

/// A polygon of the file as the merging sees it.
#[derive(Debug, Clone, Copy)]
struct PolygonPlane {
    /// Vector area (outward after orientation).
    area: [f64; 3],
    /// Vertex mean.
    centroid: [f64; 3],
    /// Bounding-box diagonal.
    extent: f64,
}

impl Polyhedron {
    /// Validates `mesh` and builds the polyhedron. Errors (each naming the
    /// face, edge or vertex of the file): empty mesh, non-finite
    /// coordinates, bad indices, a face with fewer than 3 vertices, a
    /// degenerate face, a face not planar within
    /// [`PolyhedronConfig::planarity_tolerance`] (with its deviation), a
    /// self-crossing face, open (boundary) edges, non-manifold edges or
    /// vertices, inconsistent orientation, no enclosed volume. An inward
    /// orientation is flipped.
    pub fn from_mesh(mesh: &Mesh, cfg: &PolyhedronConfig) -> Result<Self, MeshError> {
        if mesh.vertices.is_empty() || mesh.polygons.is_empty() {
            return Err(MeshError::new("empty mesh: no vertices or no faces"));
        }
        for (i, v) in mesh.vertices.iter().enumerate() {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(MeshError::new(format!(
                    "vertex {i} has a non-finite coordinate {v:?}"
                )));
            }
        }
        let Welded {
            vertices,
            mut polygons,
            first_input,
        } = weld(mesh)?;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let mut largest = 0.0f64;
        for v in &vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
                largest = largest.max(v[k].abs());
            }
        }
        let scale = norm(sub(hi, lo));
        if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
            return Err(MeshError::new(
                "the mesh has no extent (all vertices coincide)",
            ));
        }
        let length = scale.max(largest);
        let flat = cfg.planarity_tolerance * length;
        let (mut triangles, triangle_polygon, mut planes) =
            triangulate_all(&vertices, &polygons, &first_input, cfg, scale, length)?;
        let name = |v: usize| first_input[v];
        let directed = edge_topology(&triangles, &triangle_polygon, &name)?;
        check_vertex_fans(&triangles, vertices.len(), &name)?;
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
            for p in polygons.iter_mut() {
                p.reverse();
            }
            for p in planes.iter_mut() {
                p.area = p.area.map(|x| -x);
            }
        }
        // Mesh edges as (a < b, triangle on each side), sorted.
        let mut edge_tris: Vec<((usize, usize), usize, usize)> = Vec::new();
        for (&(a, b), &t1) in &directed {
            if a < b {
                let t2 = directed[&(b, a)];
                edge_tris.push(((a, b), t1, t2));
            }
        }
        edge_tris.sort_unstable();
        let polygon_face = merge_polygons(
            &vertices,
            &polygons,
            &planes,
            &edge_tris,
            &triangle_polygon,
            flat,
        );
        let n_faces = polygon_face.iter().max().map_or(0, |&f| f + 1);
        let mut faces: Vec<Face> = (0..n_faces)
            .map(|_| Face {
                normal: [0.0; 3],
                triangles: Vec::new(),
                polygons: Vec::new(),
            })
            .collect();
        for (p, &f) in polygon_face.iter().enumerate() {
            faces[f].polygons.push(p);
        }
        let triangle_face: Vec<usize> = triangle_polygon.iter().map(|&p| polygon_face[p]).collect();
        for (t, &f) in triangle_face.iter().enumerate() {
            faces[f].triangles.push(t);
        }
        for face in faces.iter_mut() {
            let mut n = [0.0; 3];
            for &t in &face.triangles {
                let [a, b, c] = triangles[t];
                let w = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]));
                add_to(&mut n, w, 1.0);
            }
            let l = norm(n);
            face.normal = n.map(|x| x / l);
        }
        let (edges, corners) =
            edges_and_corners(&triangles, &triangle_face, &edge_tris, vertices.len());
        Ok(Polyhedron {
            vertices,
            triangles,
            triangle_face,
            faces,
            edges,
            corners,
            scale,
            polygons_read: mesh.polygons.len(),
        })
    }

    /// Object edges, counting a straight edge cut by vertices on it (two
    /// segments between the same two faces, meeting at a vertex with no
    /// other object edge) once.
    pub fn edge_count(&self) -> usize {
        let mut degree = vec![0usize; self.vertices.len()];
        for e in &self.edges {
            degree[e.ends[0]] += 1;
            degree[e.ends[1]] += 1;
        }
        self.edges.len() - degree.iter().filter(|&&d| d == 2).count()
    }

    /// True when every object edge is convex ((n₁ × n₂)·(b − a) > 0 for
    /// the edge a→b as its first face runs it): the solid is convex.
    pub fn is_convex(&self) -> bool {
        self.edges.iter().all(|e| {
            let [f1, f2] = e.faces;
            let [a, b] = e.ends;
            let n = cross(self.faces[f1].normal, self.faces[f2].normal);
            dot(n, sub(self.vertices[b], self.vertices[a])) > 0.0
        })
    }

    /// One line for the user: what the file held and what the model is.
    pub fn summary(&self) -> String {
        format!(
            "{} faces, {} edges, {} corners (from {} polygons of the file)",
            self.faces.len(),
            self.edge_count(),
            self.corners.len(),
            self.polygons_read
        )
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

/// Triangles of every polygon, the polygon of each triangle, and each
/// polygon's plane data.
type Triangulated = (Vec<[usize; 3]>, Vec<usize>, Vec<PolygonPlane>);

/// Checks every polygon (not degenerate, planar within the tolerance,
/// simple) and triangulates it.
fn triangulate_all(
    vertices: &[[f64; 3]],
    polygons: &[Vec<usize>],
    first_input: &[usize],
    cfg: &PolyhedronConfig,
    scale: f64,
    length: f64,
) -> Result<Triangulated, MeshError> {
    let flat = cfg.planarity_tolerance * length;
    let mut triangles = Vec::new();
    let mut owner = Vec::new();
    let mut planes = Vec::with_capacity(polygons.len());
    let mut seen = vec![usize::MAX; vertices.len()];
    for (f, poly) in polygons.iter().enumerate() {
        let repeated = poly.iter().fold(false, |r, &v| {
            let again = seen[v] == f;
            seen[v] = f;
            r || again
        });
        let area = polygon::vector_area(vertices, poly);
        let a = norm(area);
        if repeated || a.is_nan() || a <= cfg.degenerate_area * scale * scale {
            return Err(MeshError::new(format!(
                "face {f} is degenerate (zero area or repeated vertex)"
            )));
        }
        let normal = area.map(|x| x / a);
        let centroid = polygon::centroid(vertices, poly);
        let (dev, k) = polygon::deviation(vertices, poly, normal, centroid);
        if dev > flat {
            return Err(MeshError::new(format!(
                "face {f} is not planar: its vertex {} is {dev:.3e} off the face's plane \
                 ({:.2e} of the mesh's size {length:.6}), more than the planarity tolerance \
                 {:e} of the size; split it into planar polygons",
                first_input[poly[k]],
                dev / length,
                cfg.planarity_tolerance
            )));
        }
        let tris = polygon::triangulate(vertices, poly, normal, flat).map_err(|e| match e {
            PolygonError::NotSimple => MeshError::new(format!(
                "face {f} is not a simple polygon: its edges cross or touch"
            )),
        })?;
        owner.extend(std::iter::repeat_n(f, tris.len()));
        triangles.extend(tris);
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for &i in poly {
            for k in 0..3 {
                lo[k] = lo[k].min(vertices[i][k]);
                hi[k] = hi[k].max(vertices[i][k]);
            }
        }
        planes.push(PolygonPlane {
            area,
            centroid,
            extent: norm(sub(hi, lo)),
        });
    }
    Ok((triangles, owner, planes))
}

/// Every undirected edge in exactly two triangles, once in each
/// direction; the map from directed edges to their triangle.
fn edge_topology(
    triangles: &[[usize; 3]],
    owner: &[usize],
    name: &dyn Fn(usize) -> usize,
) -> Result<HashMap<(usize, usize), usize>, MeshError> {
    let mut directed: HashMap<(usize, usize), usize> = HashMap::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if let Some(&other) = directed.get(&(a, b)) {
                let (va, vb, fo, ft) = (name(a), name(b), owner[other], owner[t]);
                return Err(if directed.contains_key(&(b, a)) {
                    MeshError::new(format!(
                        "non-manifold edge {va}–{vb}: in more than two faces ({fo}, {ft}, …)"
                    ))
                } else {
                    MeshError::new(format!(
                        "faces {fo} and {ft} are inconsistently oriented (both run edge {va}→{vb}), or the edge is non-manifold"
                    ))
                });
            }
            directed.insert((a, b), t);
        }
    }
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if !directed.contains_key(&(b, a)) {
                return Err(MeshError::new(format!(
                    "open mesh: edge {}–{} belongs to face {} only (the surface must be closed)",
                    name(a),
                    name(b),
                    owner[t]
                )));
            }
        }
    }
    Ok(directed)
}

/// Vertex manifoldness: the triangles around a vertex form one fan.
fn check_vertex_fans(
    triangles: &[[usize; 3]],
    n_vertices: usize,
    name: &dyn Fn(usize) -> usize,
) -> Result<(), MeshError> {
    let mut next: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n_vertices];
    for tri in triangles {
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
                "non-manifold vertex {}: its faces form more than one fan",
                name(v)
            )));
        }
    }
    Ok(())
}

/// Groups the polygons into faces by region growing: from the largest
/// polygon not yet in a face, a neighbour (across a mesh edge) joins when
/// it faces the same way and all its vertices lie within `flat` of the
/// face's current plane (area-weighted normal through the area-weighted
/// centroid, refitted at each join). A polygon is tested once per face.
/// Returns the face of each polygon, faces numbered in the order of their
/// first polygon.
fn merge_polygons(
    vertices: &[[f64; 3]],
    polygons: &[Vec<usize>],
    planes: &[PolygonPlane],
    edge_tris: &[((usize, usize), usize, usize)],
    owner: &[usize],
    flat: f64,
) -> Vec<usize> {
    let np = polygons.len();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); np];
    for &(_, t1, t2) in edge_tris {
        let (p, q) = (owner[t1], owner[t2]);
        if p != q {
            adj[p].push(q);
            adj[q].push(p);
        }
    }
    for a in adj.iter_mut() {
        a.sort_unstable();
        a.dedup();
    }
    let mut order: Vec<usize> = (0..np).collect();
    order.sort_by(|&a, &b| {
        norm(planes[b].area)
            .total_cmp(&norm(planes[a].area))
            .then(a.cmp(&b))
    });
    let none = usize::MAX;
    let mut face = vec![none; np];
    let mut tested = vec![none; np];
    let mut queue = VecDeque::new();
    let mut n_faces = 0;
    for &seed in &order {
        if face[seed] != none {
            continue;
        }
        let id = n_faces;
        n_faces += 1;
        face[seed] = id;
        let mut area = planes[seed].area;
        let mut weight = norm(area);
        let mut point_sum = planes[seed].centroid.map(|x| x * weight);
        queue.push_back(seed);
        while let Some(p) = queue.pop_front() {
            for &q in &adj[p] {
                if face[q] != none || tested[q] == id {
                    continue;
                }
                tested[q] = id;
                let qa = planes[q].area;
                if dot(qa, area) <= 0.0 {
                    continue;
                }
                let n = area.map(|x| x / norm(area));
                // Necessary for every vertex within `flat` of the plane:
                // the part of q's vector area along the plane is at most
                // 2·flat·(q's extent). Checked first, in O(1).
                if norm(cross(qa, n)) > 2.0 * flat * planes[q].extent * (1.0 + 1e-9) {
                    continue;
                }
                let point = point_sum.map(|x| x / weight);
                if polygon::deviation(vertices, &polygons[q], n, point).0 > flat {
                    continue;
                }
                face[q] = id;
                let w = norm(qa);
                add_to(&mut area, qa, 1.0);
                add_to(&mut point_sum, planes[q].centroid, w);
                weight += w;
                queue.push_back(q);
            }
        }
    }
    let mut rank = vec![none; n_faces];
    let mut next = 0;
    for &f in &face {
        if rank[f] == none {
            rank[f] = next;
            next += 1;
        }
    }
    face.iter().map(|&f| rank[f]).collect()
}

/// The object edges (mesh edges between different faces, in the order of
/// `edge_tris`) and the corners (vertices with ≥ 3 object edges).
fn edges_and_corners(
    triangles: &[[usize; 3]],
    triangle_face: &[usize],
    edge_tris: &[((usize, usize), usize, usize)],
    n_vertices: usize,
) -> (Vec<ObjectEdge>, Vec<Corner>) {
    let mut edges = Vec::new();
    let mut vertex_edges: Vec<Vec<usize>> = vec![Vec::new(); n_vertices];
    for &((a, b), t1, t2) in edge_tris {
        let (f1, f2) = (triangle_face[t1], triangle_face[t2]);
        if f1 != f2 {
            vertex_edges[a].push(edges.len());
            vertex_edges[b].push(edges.len());
            let tri = triangles[t1];
            let runs_ab = (0..3).any(|k| tri[k] == a && tri[(k + 1) % 3] == b);
            edges.push(ObjectEdge {
                ends: if runs_ab { [a, b] } else { [b, a] },
                faces: [f1, f2],
            });
        }
    }
    let mut vertex_faces: Vec<Vec<usize>> = vec![Vec::new(); n_vertices];
    for (t, tri) in triangles.iter().enumerate() {
        for &v in tri {
            vertex_faces[v].push(triangle_face[t]);
        }
    }
    let mut corners = Vec::new();
    for v in 0..n_vertices {
        if vertex_edges[v].len() >= 3 {
            let mut fs = std::mem::take(&mut vertex_faces[v]);
            fs.sort_unstable();
            fs.dedup();
            corners.push(Corner {
                vertex: v,
                edges: std::mem::take(&mut vertex_edges[v]),
                faces: fs,
            });
        }
    }
    (edges, corners)
}

/// A generic pose for CAD objects on the sphere (roll, pitch, yaw in
/// degrees): no face normal of an axis-aligned object lies in one of the
/// geodesic grid's planes of sites, so no site sees a face exactly edge-on
/// (an accidental view that an AAG removes as a one-site "aspect").
pub const GENERIC_POSE: [f64; 3] = [17.0, 23.0, 31.0];
