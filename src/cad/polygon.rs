//! One planar polygon of a mesh file: its vector area, how far its vertices
//! are from its plane, and its triangulation, in time linear in the number
//! of vertices for a convex polygon and by a constrained Delaunay
//! triangulation (`spade`) otherwise.
//!
//! A polygon that is convex up to its planarity tolerance (a finely cut
//! circle whose rounded vertices wobble in and out) is cut level by level: every other vertex is
//! clipped as an ear, then every other remaining one, and so on, so its
//! n − 2 triangles are local (a level-k triangle spans about 2^k edges)
//! instead of the n − 2 slivers of a fan. No crate triangulates a convex
//! polygon this way; it is a dozen lines. A genuinely non-convex polygon
//! (an L-shaped cap) is triangulated by `spade` with its edges as
//! constraints, and the triangles inside it are kept.

use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::polyhedron::{cross, dot, sub};

/// Why a polygon cannot be triangulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolygonError {
    /// It crosses or touches itself, or visits a point twice.
    NotSimple,
}

/// The polygon's vector area (its unit direction is the normal by the
/// right-hand rule; its length the area), by Newell's formula.
pub fn vector_area(vertices: &[[f64; 3]], poly: &[usize]) -> [f64; 3] {
    let mut n = [0.0f64; 3];
    for k in 0..poly.len() {
        let a = vertices[poly[k]];
        let b = vertices[poly[(k + 1) % poly.len()]];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    n.map(|x| 0.5 * x)
}

/// The mean of the polygon's vertices.
pub fn centroid(vertices: &[[f64; 3]], poly: &[usize]) -> [f64; 3] {
    let mut c = [0.0f64; 3];
    for &i in poly {
        for k in 0..3 {
            c[k] += vertices[i][k];
        }
    }
    c.map(|x| x / poly.len() as f64)
}

/// The largest distance of a vertex of `poly` from the plane through
/// `point` with unit normal `normal`, and the position in `poly` of a
/// vertex that reaches it.
pub fn deviation(
    vertices: &[[f64; 3]],
    poly: &[usize],
    normal: [f64; 3],
    point: [f64; 3],
) -> (f64, usize) {
    poly.iter()
        .enumerate()
        .map(|(k, &i)| (dot(normal, sub(vertices[i], point)).abs(), k))
        .fold((0.0, 0), |best, x| if x.0 > best.0 { x } else { best })
}

/// Triangulates the planar polygon `poly` (vertex ids, in order) whose
/// unit normal is `normal`; the triangles keep the polygon's orientation
/// and none has zero area. `flat` is the planarity tolerance (a length): a
/// polygon whose every vertex lies within it of the boundary of its convex
/// hull is convex up to rounding and is cut in levels.
pub fn triangulate(
    vertices: &[[f64; 3]],
    poly: &[usize],
    normal: [f64; 3],
    flat: f64,
) -> Result<Vec<[usize; 3]>, PolygonError> {
    if poly.len() == 3 {
        return Ok(vec![[poly[0], poly[1], poly[2]]]);
    }
    // Orthonormal basis (u, w) of the plane with u × w = normal, so that
    // the projection is counter-clockwise.
    let helper = if normal[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = cross(helper, normal);
    let lu = dot(u, u).sqrt();
    let u = u.map(|x| x / lu);
    let w = cross(normal, u);
    let pts: Vec<[f64; 2]> = poly
        .iter()
        .map(|&i| [dot(vertices[i], u), dot(vertices[i], w)])
        .collect();
    if !convex_up_to(&pts, flat) {
        return constrained_delaunay(poly, &pts);
    }
    let (tris, rest) = level_ears(&pts);
    let mut out: Vec<[usize; 3]> = tris.into_iter().map(|t| t.map(|k| poly[k])).collect();
    if rest.len() > 3 {
        // A level cut less than a quarter of the ring (long straight runs
        // of vertices): the rest goes to the general triangulation.
        let ids: Vec<usize> = rest.iter().map(|&k| poly[k]).collect();
        let sub: Vec<[f64; 2]> = rest.iter().map(|&k| pts[k]).collect();
        out.extend(constrained_delaunay(&ids, &sub)?);
    }
    Ok(out)
}

fn turn(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// True when the counter-clockwise polygon `pts` is convex up to `flat`:
/// its convex hull's vertices come in the polygon's cyclic order and every
/// vertex lies within `flat` of the hull edge it falls between (a finely
/// cut circle with rounded coordinates passes; an L, a crescent or a star
/// does not). Andrew's monotone chain, O(n log n).
fn convex_up_to(pts: &[[f64; 2]], flat: f64) -> bool {
    let n = pts.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        pts[a][0]
            .total_cmp(&pts[b][0])
            .then(pts[a][1].total_cmp(&pts[b][1]))
    });
    let mut hull: Vec<usize> = Vec::with_capacity(n + 1);
    for pass in 0..2 {
        let start = hull.len();
        let seq: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(order.iter())
        } else {
            Box::new(order.iter().rev())
        };
        for &i in seq {
            while hull.len() >= start + 2
                && turn(pts[hull[hull.len() - 2]], pts[hull[hull.len() - 1]], pts[i]) <= 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    if hull.len() < 3 {
        return false;
    }
    // Hull vertices in polygon order: rotate so the smallest index leads,
    // then they must increase.
    let lead = (0..hull.len()).min_by_key(|&k| hull[k]).unwrap_or(0);
    hull.rotate_left(lead);
    if hull.windows(2).any(|w| w[0] >= w[1]) {
        return false;
    }
    for (j, &h) in hull.iter().enumerate() {
        let next = hull[(j + 1) % hull.len()];
        let (a, b) = (pts[h], pts[next]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let mut k = (h + 1) % n;
        while k != next {
            if turn(a, b, pts[k]).abs() > flat * len {
                return false;
            }
            k = (k + 1) % n;
        }
    }
    true
}

/// Level-by-level ear clipping of a polygon convex up to rounding (`pts`
/// counter-clockwise): each level walks the ring and cuts every ear that
/// turns left by more than rounding (10⁻¹² of the extent squared), never
/// two neighbours in one level, so a strictly convex ring halves at each
/// level (for a quadrilateral: the diagonal from the last vertex). Stops
/// when a level cuts less than a quarter of the ring; returns the
/// triangles (positions in `pts`) and the ring left (empty when done).
fn level_ears(pts: &[[f64; 2]]) -> (Vec<[usize; 3]>, Vec<usize>) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let eps = 1e-12 * ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2));
    let mut out = Vec::with_capacity(pts.len() - 2);
    let mut ring: Vec<usize> = (0..pts.len()).collect();
    while ring.len() > 3 {
        let m = ring.len();
        let mut next = Vec::with_capacity(m);
        let mut first_cut = false;
        let mut i = 0;
        while i < m {
            let prev = next.last().copied().unwrap_or(ring[m - 1]);
            let wraps_onto_cut = i + 1 == m && first_cut;
            let (a, b, c) = (prev, ring[i], ring[(i + 1) % m]);
            if !wraps_onto_cut && turn(pts[a], pts[b], pts[c]) > eps {
                out.push([a, b, c]);
                first_cut |= i == 0;
                if i + 1 < m {
                    next.push(ring[i + 1]);
                }
                i += 2;
            } else {
                next.push(b);
                i += 1;
            }
        }
        let cut = m - next.len();
        ring = next;
        if ring.len() > 3 && 4 * cut < m {
            return (out, ring);
        }
    }
    if ring.len() == 3 {
        out.push([ring[0], ring[1], ring[2]]);
    }
    (out, Vec::new())
}

/// The constrained Delaunay triangulation of the polygon's vertices with
/// its edges as constraints; the triangles not reachable from outside
/// without crossing an edge are the polygon's. Vertices are inserted in
/// polygon order, so the result does not depend on anything else.
fn constrained_delaunay(poly: &[usize], pts: &[[f64; 2]]) -> Result<Vec<[usize; 3]>, PolygonError> {
    let n = poly.len();
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::new();
    let mut handles: Vec<FixedVertexHandle> = Vec::with_capacity(n);
    for p in pts {
        let h = cdt
            .insert(Point2::new(p[0], p[1]))
            .map_err(|_| PolygonError::NotSimple)?;
        handles.push(h);
    }
    if cdt.num_vertices() != n {
        return Err(PolygonError::NotSimple); // a point visited twice
    }
    for k in 0..n {
        // One new constraint edge per polygon edge: none when it crosses
        // another edge, several when it runs through another vertex.
        if cdt
            .try_add_constraint(handles[k], handles[(k + 1) % n])
            .len()
            != 1
        {
            return Err(PolygonError::NotSimple);
        }
    }
    // Faces joined across non-constraint edges; the outer face's class is
    // outside.
    let mut parent: Vec<usize> = (0..cdt.num_all_faces()).collect();
    for e in cdt.undirected_edges() {
        if e.is_constraint_edge() {
            continue;
        }
        let d = e.as_directed();
        let (a, b) = (d.face().fix().index(), d.rev().face().fix().index());
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let outside = find(&mut parent, cdt.outer_face().fix().index());
    let mut out = Vec::with_capacity(n - 2);
    for f in cdt.inner_faces() {
        if find(&mut parent, f.fix().index()) != outside {
            let [a, b, c] = f.vertices().map(|v| poly[v.fix().index()]);
            out.push([a, b, c]);
        }
    }
    if out.len() != n - 2 {
        return Err(PolygonError::NotSimple);
    }
    Ok(out)
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(v: &[[f64; 3]], tris: &[[usize; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let (a, b, c) = (v[t[0]], v[t[1]], v[t[2]]);
                0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
            })
            .sum()
    }

    #[test]
    fn l_shape_with_a_collinear_point() {
        // L-hexagon (area 3) plus a collinear point (1,0) on the bottom
        // edge: 7 vertices → 5 triangles, every one counter-clockwise.
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
        ];
        let poly = [0, 1, 2, 3, 4, 5, 6];
        let tris = triangulate(&v, &poly, [0.0, 0.0, 1.0], 1e-9).unwrap();
        assert_eq!(tris.len(), 5);
        assert!((area(&v, &tris) - 3.0).abs() < 1e-12);
        for t in &tris {
            assert!(area(&v, &[*t]) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn convex_polygons_are_cut_in_levels() {
        // A regular 1000-gon: 998 triangles of total area = the polygon's;
        // a vertex is in at most two triangles per level (2·⌈log₂ 1000⌉ =
        // 20), where a fan puts one vertex in all 998.
        let n = 1000;
        let v: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [a.cos(), a.sin(), 0.0]
            })
            .collect();
        let poly: Vec<usize> = (0..n).collect();
        let tris = triangulate(&v, &poly, [0.0, 0.0, 1.0], 1e-9).unwrap();
        assert_eq!(tris.len(), n - 2);
        let want = vector_area(&v, &poly)[2];
        assert!((area(&v, &tris) - want).abs() < 1e-9);
        let uses: usize = tris.iter().filter(|t| t.contains(&(n - 1))).count();
        assert!(uses <= 20, "vertex {} in {uses} triangles", n - 1);
        // A quadrilateral keeps the diagonal from its last vertex.
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(level_ears(&sq), (vec![[3, 0, 1], [1, 2, 3]], vec![]));
    }

    #[test]
    fn self_crossing_polygons_are_refused() {
        // A bow tie and a pentagram (convex turns, winding twice).
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        assert_eq!(
            triangulate(&v, &[0, 1, 2, 3], [0.0, 0.0, 1.0], 1e-9),
            Err(PolygonError::NotSimple)
        );
        let star: Vec<[f64; 3]> = (0..5)
            .map(|i| {
                let a = std::f64::consts::TAU * (2 * i) as f64 / 5.0;
                [a.cos(), a.sin(), 0.0]
            })
            .collect();
        assert_eq!(
            triangulate(&star, &[0, 1, 2, 3, 4], [0.0, 0.0, 1.0], 1e-9),
            Err(PolygonError::NotSimple)
        );
    }
}
