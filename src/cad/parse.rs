//! Mesh input from bytes: OBJ (via `tobj`), STL ASCII or binary (via
//! `stl_io`) and OFF (a small parser by hand: no maintained crate reads
//! it). Polygons are triangulated by ear clipping ([`triangulate_polygon`]),
//! so that non-convex planar faces (an L-shaped cap) stay correct.

use super::{Mesh, MeshError};

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (positions and faces; materials ignored).
    Obj,
    /// STL, ASCII or binary.
    Stl,
    /// Object File Format (`OFF` header, counts, vertices, polygons).
    Off,
}

impl MeshFormat {
    /// The format named by a file extension (case-insensitive).
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(MeshFormat::Obj),
            "stl" => Some(MeshFormat::Stl),
            "off" => Some(MeshFormat::Off),
            _ => None,
        }
    }
}

/// Parses a mesh in `format` from its bytes. Geometry is not validated
/// here (see [`super::Polyhedron::from_mesh`]); indices are checked.
pub fn parse_mesh(bytes: &[u8], format: MeshFormat) -> Result<Mesh, MeshError> {
    let mesh = match format {
        MeshFormat::Obj => parse_obj(bytes)?,
        MeshFormat::Stl => parse_stl(bytes)?,
        MeshFormat::Off => parse_off(bytes)?,
    };
    if mesh.vertices.is_empty() || mesh.triangles.is_empty() {
        return Err(MeshError::new("empty mesh: no vertices or no faces"));
    }
    Ok(mesh)
}

fn parse_obj(bytes: &[u8]) -> Result<Mesh, MeshError> {
    let opts = tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ..Default::default()
    };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, _materials) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| MeshError::new(format!("not a readable OBJ file: {e}")))?;
    let mut mesh = Mesh::default();
    for m in models {
        let base = mesh.vertices.len();
        let pos = &m.mesh.positions;
        mesh.vertices.extend(
            pos.chunks_exact(3)
                .map(|c| [c[0] as f64, c[1] as f64, c[2] as f64]),
        );
        let n = pos.len() / 3;
        if let Some(k) = mesh.vertices[base..]
            .iter()
            .position(|v| v.iter().any(|x| !x.is_finite()))
        {
            return Err(MeshError::new(format!(
                "OBJ vertex {} has a non-finite coordinate",
                k + 1
            )));
        }
        let idx = &m.mesh.indices;
        let arities: Vec<usize> = if m.mesh.face_arities.is_empty() {
            vec![3; idx.len() / 3]
        } else {
            m.mesh.face_arities.iter().map(|&a| a as usize).collect()
        };
        let mut at = 0;
        for (f, &k) in arities.iter().enumerate() {
            let poly = idx
                .get(at..at + k)
                .ok_or_else(|| MeshError::new(format!("OBJ face {f} runs past the index list")))?;
            at += k;
            let poly: Vec<usize> = poly.iter().map(|&i| i as usize).collect();
            if let Some(&bad) = poly.iter().find(|&&i| i >= n) {
                return Err(MeshError::new(format!(
                    "OBJ face {f} refers to vertex {bad}, but there are {n}"
                )));
            }
            let poly: Vec<usize> = poly.into_iter().map(|i| i + base).collect();
            push_polygon(&mut mesh, &poly, f)?;
        }
    }
    Ok(mesh)
}

fn parse_stl(bytes: &[u8]) -> Result<Mesh, MeshError> {
    let mut cursor = std::io::Cursor::new(bytes);
    let stl = stl_io::read_stl(&mut cursor)
        .map_err(|e| MeshError::new(format!("not a readable STL file: {e}")))?;
    Ok(Mesh {
        vertices: stl
            .vertices
            .iter()
            .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
            .collect(),
        triangles: stl.faces.iter().map(|f| f.vertices).collect(),
    })
}

/// OFF: optional `OFF` header line, then `nv nf ne`, `nv` lines `x y z`,
/// `nf` lines `k i₁ … i_k [colour]`; `#` starts a comment.
fn parse_off(bytes: &[u8]) -> Result<Mesh, MeshError> {
    let text =
        std::str::from_utf8(bytes).map_err(|_| MeshError::new("OFF file is not UTF-8 text"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(n, l)| (n + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (mut ln, mut first) = lines
        .next()
        .ok_or_else(|| MeshError::new("empty OFF file"))?;
    if let Some(rest) = first.strip_prefix("OFF") {
        if rest.trim().is_empty() {
            (ln, first) = lines
                .next()
                .ok_or_else(|| MeshError::new("OFF file ends after its header"))?;
        } else {
            first = rest.trim();
        }
    }
    let counts: Vec<usize> = first
        .split_whitespace()
        .map(|t| t.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            MeshError::new(format!("line {ln}: expected `vertices faces edges` counts"))
        })?;
    if counts.len() < 2 {
        return Err(MeshError::new(format!(
            "line {ln}: expected `vertices faces edges` counts"
        )));
    }
    let (nv, nf) = (counts[0], counts[1]);
    let mut mesh = Mesh::default();
    for v in 0..nv {
        let (ln, l) = lines
            .next()
            .ok_or_else(|| MeshError::new(format!("OFF file ends at vertex {v} of {nv}")))?;
        let xs: Vec<f64> = l
            .split_whitespace()
            .take(3)
            .map(|t| t.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| MeshError::new(format!("line {ln}: vertex {v} is not three numbers")))?;
        if xs.len() < 3 {
            return Err(MeshError::new(format!(
                "line {ln}: vertex {v} is not three numbers"
            )));
        }
        if xs.iter().any(|x| !x.is_finite()) {
            return Err(MeshError::new(format!(
                "line {ln}: vertex {v} has a non-finite coordinate"
            )));
        }
        mesh.vertices.push([xs[0], xs[1], xs[2]]);
    }
    for f in 0..nf {
        let (ln, l) = lines
            .next()
            .ok_or_else(|| MeshError::new(format!("OFF file ends at face {f} of {nf}")))?;
        let bad = || MeshError::new(format!("line {ln}: face {f} is not `k i1 ... ik`"));
        let mut toks = l.split_whitespace();
        let k: usize = toks.next().and_then(|t| t.parse().ok()).ok_or_else(bad)?;
        let poly: Vec<usize> = toks
            .take(k)
            .map(|t| t.parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        if poly.len() != k {
            return Err(bad());
        }
        if let Some(&i) = poly.iter().find(|&&i| i >= nv) {
            return Err(MeshError::new(format!(
                "line {ln}: face {f} refers to vertex {i}, but there are {nv}"
            )));
        }
        push_polygon(&mut mesh, &poly, f)?;
    }
    Ok(mesh)
}

fn push_polygon(mesh: &mut Mesh, poly: &[usize], f: usize) -> Result<(), MeshError> {
    if poly.len() < 3 {
        return Err(MeshError::new(format!(
            "face {f} has {} vertices: a face needs at least 3",
            poly.len()
        )));
    }
    let tris = triangulate_polygon(&mesh.vertices, poly).ok_or_else(|| {
        MeshError::new(format!(
            "face {f} is degenerate or not a simple planar polygon"
        ))
    })?;
    mesh.triangles.extend(tris);
    Ok(())
}

/// Triangulates a simple planar polygon (vertex ids into `vertices`, in
/// order) by ear clipping in its dominant projection plane; the triangles
/// keep the polygon's orientation. `None` for a degenerate polygon.
pub fn triangulate_polygon(vertices: &[[f64; 3]], poly: &[usize]) -> Option<Vec<[usize; 3]>> {
    if poly.len() == 3 {
        return Some(vec![[poly[0], poly[1], poly[2]]]);
    }
    // Newell normal → drop the dominant axis, keeping the orientation.
    let mut n = [0.0f64; 3];
    for k in 0..poly.len() {
        let a = vertices[poly[k]];
        let b = vertices[poly[(k + 1) % poly.len()]];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    let ax = (0..3).max_by(|&i, &j| n[i].abs().total_cmp(&n[j].abs()))?;
    if n[ax].abs() < 1e-300 || !n[ax].is_finite() {
        return None;
    }
    let (u, v) = match ax {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let sign = n[ax].signum();
    let p = |i: usize| {
        let q = vertices[i];
        [q[u], q[v] * sign]
    };
    let cross = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let scale = poly
        .iter()
        .map(|&i| p(i)[0].abs().max(p(i)[1].abs()))
        .fold(0.0, f64::max)
        .max(1e-300);
    let eps = 1e-12 * scale * scale;
    let mut rest: Vec<usize> = poly.to_vec();
    let mut out = Vec::with_capacity(poly.len() - 2);
    while rest.len() > 3 {
        let m = rest.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (rest[(k + m - 1) % m], rest[k], rest[(k + 1) % m]);
            let (a, b, c) = (p(ia), p(ib), p(ic));
            if cross(a, b, c) <= eps {
                continue; // reflex or collinear: not an ear
            }
            let blocked = rest.iter().any(|&j| {
                if j == ia || j == ib || j == ic {
                    return false;
                }
                let q = p(j);
                cross(a, b, q) >= -eps && cross(b, c, q) >= -eps && cross(c, a, q) >= -eps
            });
            if blocked {
                continue;
            }
            out.push([ia, ib, ic]);
            rest.remove(k);
            clipped = true;
            break;
        }
        if !clipped {
            return None;
        }
    }
    if cross(p(rest[0]), p(rest[1]), p(rest[2])) <= eps {
        return None;
    }
    out.push([rest[0], rest[1], rest[2]]);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ear_clipping_handles_an_l_and_collinear_points() {
        // L-hexagon (area 3) plus a collinear point (1,0) on the bottom
        // edge: 7 vertices → 5 triangles, total area 3.
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
        ];
        let tris = triangulate_polygon(&v, &[0, 1, 2, 3, 4, 5, 6]).unwrap();
        assert_eq!(tris.len(), 5);
        let area: f64 = tris
            .iter()
            .map(|t| {
                let (a, b, c) = (v[t[0]], v[t[1]], v[t[2]]);
                0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
            })
            .sum();
        // Every triangle keeps the polygon's (counter-clockwise) orientation.
        assert!((area - 3.0).abs() < 1e-12, "{area}");
    }

    #[test]
    fn off_errors_name_the_line() {
        let e = parse_mesh(
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
            MeshFormat::Off,
        )
        .unwrap_err();
        assert!(
            e.reason.contains("line 6") && e.reason.contains("vertex 7"),
            "{e}"
        );
        let e = parse_mesh(b"OFF\n3 1 0\n0 0 0\n1 x 0\n", MeshFormat::Off).unwrap_err();
        assert!(e.reason.contains("line 4"), "{e}");
        let e = parse_mesh(b"", MeshFormat::Off).unwrap_err();
        assert!(e.reason.contains("empty"), "{e}");
    }

    #[test]
    fn obj_and_stl_garbage_are_errors() {
        assert!(parse_mesh(b"this is not a mesh", MeshFormat::Stl).is_err());
        let e = parse_mesh(b"v 0 0 0\nf 1 2 3\n", MeshFormat::Obj).unwrap_err();
        assert!(!e.reason.is_empty());
    }
}
