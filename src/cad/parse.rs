//! Mesh input from bytes: OBJ (via `tobj`), STL ASCII or binary (via
//! `stl_io`) and OFF (a small parser by hand: no maintained crate reads
//! it). Polygons are kept as polygons: [`super::Polyhedron::from_mesh`]
//! checks that each is planar and triangulates it.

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
    if mesh.vertices.is_empty() || mesh.polygons.is_empty() {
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
            mesh.polygons
                .push(poly.into_iter().map(|i| i + base).collect());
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
        polygons: stl.faces.iter().map(|f| f.vertices.to_vec()).collect(),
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
        mesh.polygons.push(poly);
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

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
