//! The 3-DOF viewing space: the class-I geodesic subdivision of the
//! icosahedron at frequency Q (paper, Section II; Chen and Kak's
//! icosahedron-based tessellation), with 10Q²+2 sites.
//!
//! Written by hand rather than with the `hexasphere` crate: hexasphere
//! (v20) stores single-precision `glam` points, numbers its vertices per
//! icosahedron triangle, and has no notion of the *spherical array* (the 10
//! rhombi of Q×Q sites plus two poles) that the paper's raster-scan
//! clustering and its pictures (Fig. 16) use. Here the rhombus layout *is*
//! the site numbering, so the spherical array is free.
//!
//! Layout. The icosahedron has a north pole N, an upper ring U₀…U₄
//! (latitude +atan ½, longitude 72°k), a lower ring L₀…L₄ (latitude
//! −atan ½, longitude 72°k+36°) and a south pole S. Its 20 triangles pair
//! into 10 rhombi: north rhombus k has corners (top, left, bottom, right) =
//! (N, Uₖ, Lₖ, Uₖ₊₁); south rhombus k has (Uₖ₊₁, Lₖ, S, Lₖ₊₁). A point of
//! rhombus r has grid coordinates (i, j) ∈ [0, Q]², i along top→left and
//! j along top→right; the triangle i+j ≤ Q is (top, left, right), the other
//! (left, bottom, right). Rhombus r *owns* the Q×Q points with 1 ≤ i ≤ Q
//! and 0 ≤ j < Q: its top–left and left–bottom edges and its left corner,
//! but not its top–right and right–bottom edges (owned by the neighbouring
//! rhombi) nor its top, right and bottom corners. Every point of the
//! subdivision is then owned exactly once, except N and S.
//!
//! Site numbering: 0 is N; `1 + r·Q² + (i−1)·Q + j` is point (i, j) of
//! rhombus r (rhombi 0–4 north, 5–9 south); `10Q²+1` is S.
//! Directions are the planar subdivision points projected radially onto the
//! unit sphere.

use serde::Serialize;

use crate::error::{Error, Result};

/// Where a site sits in the spherical array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SiteIndex {
    /// The north pole N.
    North,
    /// The south pole S.
    South,
    /// Point (i, j) of rhombus `rhombus` (0–4 north, 5–9 south), with
    /// 1 ≤ i ≤ Q and 0 ≤ j < Q.
    Rhombus {
        /// Rhombus number, 0–9.
        rhombus: usize,
        /// Grid coordinate along top→left, 1..=Q.
        i: usize,
        /// Grid coordinate along top→right, 0..Q.
        j: usize,
    },
}

/// The largest frequency accepted: 10Q²+2 sites must stay addressable with
/// `u32` neighbour indices (Q = 10 000 gives 10⁹ sites).
pub const MAX_FREQUENCY: usize = 10_000;

/// The geodesic viewing sphere of frequency Q: sites, unit view
/// directions and neighbour lists (the site graph).
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicSphere {
    frequency: usize,
    directions: Vec<[f64; 3]>,
    /// CSR adjacency: neighbours of site s are `adj[offsets[s]..offsets[s+1]]`,
    /// sorted ascending.
    offsets: Vec<usize>,
    adj: Vec<u32>,
}

/// Icosahedron vertex ids used while building.
#[derive(Clone, Copy)]
enum Corner {
    N,
    S,
    U(usize),
    L(usize),
}

fn corner_pos(c: Corner) -> [f64; 3] {
    let lat = 0.5f64.atan();
    let ring = |lon_deg: f64, lat: f64| {
        let lon = lon_deg.to_radians();
        [lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()]
    };
    match c {
        Corner::N => [0.0, 0.0, 1.0],
        Corner::S => [0.0, 0.0, -1.0],
        Corner::U(k) => ring(72.0 * (k % 5) as f64, lat),
        Corner::L(k) => ring(72.0 * (k % 5) as f64 + 36.0, -lat),
    }
}

/// (top, left, bottom, right) corners of rhombus r.
fn rhombus_corners(r: usize) -> [Corner; 4] {
    if r < 5 {
        let k = r;
        [Corner::N, Corner::U(k), Corner::L(k), Corner::U(k + 1)]
    } else {
        let k = r - 5;
        [Corner::U(k + 1), Corner::L(k), Corner::S, Corner::L(k + 1)]
    }
}

fn north(k: usize) -> usize {
    k % 5
}

fn south(k: usize) -> usize {
    5 + k % 5
}

impl GeodesicSphere {
    /// The sphere of frequency `q` (1 ≤ Q ≤ [`MAX_FREQUENCY`]).
    pub fn new(q: usize) -> Result<Self> {
        if q == 0 || q > MAX_FREQUENCY {
            return Err(Error::Config {
                name: "frequency",
                reason: format!("the frequency Q must be in 1..={MAX_FREQUENCY}, got {q}"),
            });
        }
        let n = 10 * q * q + 2;
        let mut directions = vec![[0.0; 3]; n];
        directions[0] = [0.0, 0.0, 1.0];
        directions[n - 1] = [0.0, 0.0, -1.0];
        for r in 0..10 {
            for i in 1..=q {
                for j in 0..q {
                    directions[1 + r * q * q + (i - 1) * q + j] = grid_direction(q, r, i, j);
                }
            }
        }
        // Edges of the subdivision: in every cell of every rhombus's full
        // (Q+1)×(Q+1) grid, the i-edge, the j-edge and the anti-diagonal
        // (i+1, j)–(i, j+1); the last row and column add the rhombus's far
        // edges. Endpoints are mapped to their owners; shared rhombus edges
        // appear twice and are deduplicated.
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(2 * 30 * q * q + 40 * q);
        let mut push = |a: usize, b: usize| {
            let (a, b) = (a.min(b) as u32, a.max(b) as u32);
            edges.push((a, b));
        };
        for r in 0..10 {
            for i in 0..=q {
                for j in 0..=q {
                    let here = canonical(q, r, i, j);
                    if i < q {
                        push(here, canonical(q, r, i + 1, j));
                    }
                    if j < q {
                        push(here, canonical(q, r, i, j + 1));
                    }
                    if i < q && j < q {
                        push(canonical(q, r, i + 1, j), canonical(q, r, i, j + 1));
                    }
                }
            }
        }
        edges.sort_unstable();
        edges.dedup();
        let mut degree = vec![0usize; n];
        for &(a, b) in &edges {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
        }
        let mut offsets = vec![0usize; n + 1];
        for s in 0..n {
            offsets[s + 1] = offsets[s] + degree[s];
        }
        let mut fill = offsets.clone();
        let mut adj = vec![0u32; offsets[n]];
        for &(a, b) in &edges {
            adj[fill[a as usize]] = b;
            fill[a as usize] += 1;
            adj[fill[b as usize]] = a;
            fill[b as usize] += 1;
        }
        for s in 0..n {
            adj[offsets[s]..offsets[s + 1]].sort_unstable();
        }
        Ok(GeodesicSphere {
            frequency: q,
            directions,
            offsets,
            adj,
        })
    }

    /// The frequency of geodesic division Q.
    pub fn frequency(&self) -> usize {
        self.frequency
    }

    /// Number of sites, 10Q²+2.
    pub fn len(&self) -> usize {
        self.directions.len()
    }

    /// Never true (Q ≥ 1 gives at least 12 sites).
    pub fn is_empty(&self) -> bool {
        self.directions.is_empty()
    }

    /// Unit view direction of every site (from the object towards the
    /// sensor).
    pub fn directions(&self) -> &[[f64; 3]] {
        &self.directions
    }

    /// The neighbours of site `s`, ascending (5 for the 12 icosahedron
    /// vertices, 6 otherwise).
    pub fn neighbours(&self, s: usize) -> &[u32] {
        &self.adj[self.offsets[s]..self.offsets[s + 1]]
    }

    /// Number of undirected edges of the site graph, 30Q².
    pub fn edge_count(&self) -> usize {
        self.adj.len() / 2
    }

    /// The undirected edges (a < b) of the site graph, in ascending order.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.len()).flat_map(move |a| {
            self.neighbours(a)
                .iter()
                .map(|&b| b as usize)
                .filter(move |&b| b > a)
                .map(move |b| (a, b))
        })
    }

    /// Site id of point (i, j) (any of 0..=Q each) of rhombus r (0..10):
    /// the owner of that point of the subdivision.
    pub fn site_at(&self, rhombus: usize, i: usize, j: usize) -> Option<usize> {
        let q = self.frequency;
        (rhombus < 10 && i <= q && j <= q).then(|| canonical(q, rhombus, i, j))
    }

    /// Where site `s` sits in the spherical array.
    pub fn index(&self, s: usize) -> Option<SiteIndex> {
        let q = self.frequency;
        let n = self.len();
        if s == 0 {
            Some(SiteIndex::North)
        } else if s + 1 == n {
            Some(SiteIndex::South)
        } else if s < n {
            let t = s - 1;
            Some(SiteIndex::Rhombus {
                rhombus: t / (q * q),
                i: (t % (q * q)) / q + 1,
                j: t % q,
            })
        } else {
            None
        }
    }

    /// The spherical array (Fig. 16): `rhombi[r][i−1][j]` is the site at
    /// point (i, j) of rhombus r, plus the two poles.
    pub fn spherical_array(&self) -> SphericalArray {
        let q = self.frequency;
        let rhombi = (0..10)
            .map(|r| {
                (1..=q)
                    .map(|i| (0..q).map(|j| 1 + r * q * q + (i - 1) * q + j).collect())
                    .collect()
            })
            .collect();
        SphericalArray {
            frequency: q,
            north: 0,
            south: self.len() - 1,
            rhombi,
        }
    }
}

/// The sphere flattened into 10 rhombi of Q×Q sites plus the two poles.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SphericalArray {
    /// Q.
    pub frequency: usize,
    /// Site id of the north pole.
    pub north: usize,
    /// Site id of the south pole.
    pub south: usize,
    /// `rhombi[r][i−1][j]`: site ids, rhombi 0–4 north, 5–9 south.
    pub rhombi: Vec<Vec<Vec<usize>>>,
}

/// Owner of point (i, j) ∈ [0, Q]² of rhombus r (see the module docs).
fn canonical(q: usize, mut r: usize, mut i: usize, mut j: usize) -> usize {
    let pole_s = 10 * q * q + 1;
    // Each step moves to a rhombus where the point lies further from an
    // unowned edge; at most three steps (a bottom corner: north B → south
    // left corner).
    loop {
        let is_north = r < 5;
        let k = r % 5;
        if i == 0 && j == 0 {
            // Top corner: N, or U_{k+1} = left corner of north k+1.
            if is_north {
                return 0;
            }
            (r, i, j) = (north(k + 1), q, 0);
        } else if i == q && j == q {
            // Bottom corner: L_k = left corner of south k, or S.
            if !is_north {
                return pole_s;
            }
            (r, i, j) = (south(k), q, 0);
        } else if i == 0 {
            // Top–right edge (a = 0), j in 1..=Q.
            (r, i, j) = if is_north {
                // N–U_{k+1} is north k+1's top–left edge.
                (north(k + 1), j, 0)
            } else {
                // U_{k+1}–L_{k+1} is north k+1's left–bottom edge.
                (north(k + 1), q, j)
            };
        } else if j == q {
            // Right–bottom edge (b = 1), i in 1..Q.
            (r, i, j) = if is_north {
                // U_{k+1}–L_k is south k's top–left edge.
                (south(k), i, 0)
            } else {
                // L_{k+1}–S is south k+1's left–bottom edge.
                (south(k + 1), q, i)
            };
        } else {
            return 1 + r * q * q + (i - 1) * q + j;
        }
    }
}

/// Unit direction of point (i, j) of rhombus r.
fn grid_direction(q: usize, r: usize, i: usize, j: usize) -> [f64; 3] {
    let [t, l, b, rt] = rhombus_corners(r).map(corner_pos);
    let a = i as f64 / q as f64;
    let c = j as f64 / q as f64;
    let p: [f64; 3] = if i + j <= q {
        std::array::from_fn(|x| t[x] + a * (l[x] - t[x]) + c * (rt[x] - t[x]))
    } else {
        std::array::from_fn(|x| b[x] + (1.0 - a) * (rt[x] - b[x]) + (1.0 - c) * (l[x] - b[x]))
    };
    let norm = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    p.map(|x| x / norm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn counts_euler_and_degrees() {
        for q in [1, 2, 3, 5, 14] {
            let g = GeodesicSphere::new(q).unwrap();
            // 10Q²+2 vertices, 30Q² edges, 20Q² triangles: V − E + F = 2.
            assert_eq!(g.len(), 10 * q * q + 2, "Q={q}");
            assert_eq!(g.edge_count(), 30 * q * q, "Q={q}");
            let faces = 20 * q * q;
            assert_eq!(g.len() as i64 - g.edge_count() as i64 + faces as i64, 2);
            let five = (0..g.len()).filter(|&s| g.neighbours(s).len() == 5).count();
            let six = (0..g.len()).filter(|&s| g.neighbours(s).len() == 6).count();
            assert_eq!(five, 12, "Q={q}");
            assert_eq!(five + six, g.len(), "Q={q}");
        }
    }

    #[test]
    fn neighbours_symmetric_and_near() {
        let q = 6;
        let g = GeodesicSphere::new(q).unwrap();
        // The chord between neighbours is about the icosahedron edge
        // (≈ 1.05 rad) divided by Q; allow a factor 2 for the distortion
        // of the radial projection.
        let max_angle = 2.0 * 1.1071 / q as f64;
        for s in 0..g.len() {
            for &t in g.neighbours(s) {
                let t = t as usize;
                assert_ne!(s, t);
                assert!(g.neighbours(t).contains(&(s as u32)), "{s}–{t}");
                let ang = dot(g.directions()[s], g.directions()[t])
                    .clamp(-1.0, 1.0)
                    .acos();
                assert!(ang < max_angle && ang > 0.2 / q as f64, "{s}–{t}: {ang}");
            }
        }
    }

    #[test]
    fn directions_unit_and_distinct() {
        let g = GeodesicSphere::new(7).unwrap();
        for d in g.directions() {
            assert!((dot(*d, *d) - 1.0).abs() < 1e-12);
        }
        let mut keys: Vec<[i64; 3]> = g
            .directions()
            .iter()
            .map(|d| d.map(|x| (x * 1e6).round() as i64))
            .collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), g.len());
    }

    #[test]
    fn spherical_array_covers_every_site_once() {
        let q = 4;
        let g = GeodesicSphere::new(q).unwrap();
        let a = g.spherical_array();
        let mut seen = vec![0; g.len()];
        seen[a.north] += 1;
        seen[a.south] += 1;
        for (r, rh) in a.rhombi.iter().enumerate() {
            assert_eq!(rh.len(), q);
            for (i, row) in rh.iter().enumerate() {
                assert_eq!(row.len(), q);
                for (j, &s) in row.iter().enumerate() {
                    seen[s] += 1;
                    assert_eq!(
                        g.index(s),
                        Some(SiteIndex::Rhombus {
                            rhombus: r,
                            i: i + 1,
                            j
                        })
                    );
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        // The 12 five-neighbour sites are N, S and the left corners (Q, 0).
        for r in 0..10 {
            let s = g.site_at(r, q, 0).unwrap();
            assert_eq!(g.neighbours(s).len(), 5);
        }
        assert_eq!(g.neighbours(0).len(), 5);
        // Shared corners agree: the right corner of north 0 is U₁, the
        // left corner of north 1; the bottom of north 0 is L₀, the left
        // corner of south 0.
        assert_eq!(g.site_at(0, 0, q), g.site_at(1, q, 0));
        assert_eq!(g.site_at(0, q, q), g.site_at(5, q, 0));
        assert_eq!(g.site_at(5, q, q), Some(g.len() - 1));
    }

    #[test]
    fn rejects_zero_frequency() {
        assert!(GeodesicSphere::new(0).is_err());
    }
}
