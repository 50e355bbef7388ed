//! CAD polyhedra for the 3-DOF case (paper, Section IV-B): mesh input
//! ([`parse`]), planar polygons and their triangulation ([`polygon`]),
//! validation and coplanar-face merging ([`Polyhedron`]), the
//! ⟨n2, n3, n4, n5, f⟩ features seen orthographically from every site of a
//! geodesic sphere ([`features`]), the built-in objects ([`builtin`]) and
//! the paper's noise injection ([`noise`]).
//!
//! Everything here works on bytes and plain data; [`crate::io::load_mesh`]
//! reads the file and names it in errors.

pub mod builtin;
pub mod features;
pub mod noise;
pub mod parse;
pub mod polygon;
pub mod polyhedron;

pub use features::{sphere_labels, view_features, FeatureConfig, CAD_FEATURES};
pub use noise::{inject_noise, NoisyData};
pub use parse::{parse_mesh, MeshFormat};
pub use polyhedron::{Polyhedron, PolyhedronConfig};

/// A polygon mesh as read: positions and faces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// The faces of the file, in order: polygons of vertex indices (an
    /// STL's triangles), all counter-clockwise or all clockwise seen from
    /// outside.
    pub polygons: Vec<Vec<usize>>,
}

/// Why a mesh cannot be used (the caller adds the file name).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{reason}")]
pub struct MeshError {
    /// What is wrong, with the face, edge or vertex when there is one.
    pub reason: String,
}

impl MeshError {
    /// A mesh error.
    pub fn new(reason: impl Into<String>) -> Self {
        MeshError {
            reason: reason.into(),
        }
    }
}
