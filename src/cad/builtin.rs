//! Built-in polyhedra: the unit cube (the feature checks of DESIGN §6) and
//! a non-convex object in the spirit of the paper's Fig. 15.

use super::{Mesh, Polyhedron, PolyhedronConfig};

/// The names `aag sphere builtin:NAME` accepts.
pub const BUILTIN_NAMES: &[&str] = &["lblock", "lprism", "cube"];

/// A built-in polyhedron by name.
pub fn builtin(name: &str) -> Option<Polyhedron> {
    let poly = match name {
        "cube" => cube(),
        "lprism" => l_prism(),
        "lblock" => l_block(),
        _ => return None,
    };
    Some(poly)
}

/// A mesh from planar polygons (counter-clockwise seen from outside).
pub fn mesh_from_polygons(vertices: &[[f64; 3]], polygons: &[&[usize]]) -> Mesh {
    Mesh {
        vertices: vertices.to_vec(),
        polygons: polygons.iter().map(|p| p.to_vec()).collect(),
    }
}

fn build(vertices: &[[f64; 3]], polygons: &[&[usize]]) -> Polyhedron {
    // The built-in data is fixed and valid (tested); a failure here is a
    // programming error caught by the tests, not an input error.
    Polyhedron::from_mesh(
        &mesh_from_polygons(vertices, polygons),
        &PolyhedronConfig::default(),
    )
    .expect("built-in polyhedron is valid")
}

/// The unit cube [0, 1]³.
pub fn cube() -> Polyhedron {
    let v: Vec<[f64; 3]> = (0..8)
        .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
        .collect();
    build(
        &v,
        &[
            &[0, 2, 3, 1], // z = 0
            &[4, 5, 7, 6], // z = 1
            &[0, 1, 5, 4], // y = 0
            &[2, 6, 7, 3], // y = 1
            &[0, 4, 6, 2], // x = 0
            &[1, 3, 7, 5], // x = 1
        ],
    )
}

/// The L-shaped base p₀…p₅ = (0,0), (2,0), (2,1), (1,1), (1,2), (0,2)
/// (counter-clockwise; p₃ is the concave corner).
const L_BASE: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [2.0, 0.0],
    [2.0, 1.0],
    [1.0, 1.0],
    [1.0, 2.0],
    [0.0, 2.0],
];

/// The L-shaped prism of height 1 over [`L_BASE`]: 8 faces, 12 corners,
/// one concave edge (above p₃). Vertices b₀…b₅ (z = 0) are 0–5, t₀…t₅
/// (z = 1) are 6–11.
pub fn l_prism() -> Polyhedron {
    prism(&L_BASE, 0.0, 1.0)
}

/// The right prism over the counter-clockwise polygon `base` from z = `z0`
/// to z = `z1`: vertices bᵢ = (baseᵢ, z0) are 0…n−1, tᵢ = (baseᵢ, z1) are
/// n…2n−1; faces bottom, top, then the sides bᵢ bᵢ₊₁ tᵢ₊₁ tᵢ.
pub fn prism(base: &[[f64; 2]], z0: f64, z1: f64) -> Polyhedron {
    let n = base.len();
    let mut v: Vec<[f64; 3]> = base.iter().map(|p| [p[0], p[1], z0]).collect();
    v.extend(base.iter().map(|p| [p[0], p[1], z1]));
    let bottom: Vec<usize> = (0..n).rev().collect();
    let top: Vec<usize> = (n..2 * n).collect();
    let sides: Vec<Vec<usize>> = (0..n)
        .map(|i| vec![i, (i + 1) % n, n + (i + 1) % n, n + i])
        .collect();
    let mut polys: Vec<&[usize]> = vec![&bottom, &top];
    polys.extend(sides.iter().map(|s| s.as_slice()));
    build(&v, &polys)
}

/// The built-in non-convex object ("lblock"), in the spirit of Fig. 15:
/// the L-prism of [`l_prism`] with a square pyramid (apex (1.5, 0.5, 1.6))
/// on the top of its long arm, over [1, 2]×[0, 1]. 12 faces (bottom, six
/// sides, the remaining flat top [0, 1]×[0, 2], four pyramid faces), two
/// concave edges (the vertical one above p₃ and the pyramid's west base
/// edge), corners with 3, 4 and 5 object edges (t₃ = (1, 1, 1) has five).
/// Vertices: b₀…b₅ = 0–5, t₀…t₅ = 6–11, m = (1, 0, 1) = 12, apex = 13.
pub fn l_block() -> Polyhedron {
    let mut v: Vec<[f64; 3]> = L_BASE.iter().map(|p| [p[0], p[1], 0.0]).collect();
    v.extend(L_BASE.iter().map(|p| [p[0], p[1], 1.0]));
    v.push([1.0, 0.0, 1.0]);
    v.push([1.5, 0.5, 1.6]);
    let (t0, t1, t2, t3, t4, t5, m, a) = (6, 7, 8, 9, 10, 11, 12, 13);
    build(
        &v,
        &[
            &[0, 5, 4, 3, 2, 1],  // bottom
            &[0, 1, t1, m, t0],   // y = 0 (m on its top edge)
            &[1, 2, t2, t1],      // x = 2
            &[2, 3, t3, t2],      // y = 1, x ∈ [1, 2]
            &[3, 4, t4, t3],      // x = 1, y ∈ [1, 2]
            &[4, 5, t5, t4],      // y = 2
            &[5, 0, t0, t5],      // x = 0
            &[t0, m, t3, t4, t5], // flat top [0, 1]×[0, 2]
            &[m, t1, a],          // pyramid south
            &[t1, t2, a],         // pyramid east
            &[t2, t3, a],         // pyramid north
            &[t3, m, a],          // pyramid west (concave base edge m–t₃)
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn degrees(p: &Polyhedron) -> Vec<(usize, usize)> {
        let mut d: Vec<(usize, usize)> = p
            .corners
            .iter()
            .map(|c| (c.vertex, c.edges.len()))
            .collect();
        d.sort();
        d
    }

    #[test]
    fn cube_has_six_faces_twelve_edges_eight_corners() {
        let c = cube();
        assert_eq!(c.faces.len(), 6);
        assert_eq!(c.edges.len(), 12);
        assert_eq!(c.corners.len(), 8);
        assert!((c.volume() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn l_block_faces_and_corner_degrees() {
        let p = l_block();
        assert_eq!(p.faces.len(), 12);
        // Volume: L area 3 × height 1, plus the pyramid 1·0.6/3 = 0.2.
        assert!((p.volume() - 3.2).abs() < 1e-12, "{}", p.volume());
        // Degrees worked out by hand: every bottom corner and t₀, t₄, t₅
        // have 3; t₁, t₂ (two base edges, a vertical, a pyramid edge), m
        // and the apex have 4; t₃ (vertical, two base edges, the top's
        // edge to t₄, a pyramid edge) has 5.
        let want = vec![
            (0, 3),
            (1, 3),
            (2, 3),
            (3, 3),
            (4, 3),
            (5, 3),
            (6, 3),
            (7, 4),
            (8, 4),
            (9, 5),
            (10, 3),
            (11, 3),
            (12, 4),
            (13, 4),
        ];
        assert_eq!(degrees(&p), want);
        let p = l_prism();
        assert_eq!(p.faces.len(), 8);
        assert_eq!(p.corners.len(), 12);
    }
}
