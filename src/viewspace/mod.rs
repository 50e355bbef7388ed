//! Viewing spaces: the tessellated sets of sites a sensor visits
//! (paper, Section II). The 3-DOF case is the geodesic sphere
//! ([`GeodesicSphere`]).

pub mod geodesic;

pub use geodesic::{GeodesicSphere, SiteIndex};
