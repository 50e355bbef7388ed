//! What the builder returns, for both viewing spaces: the AAG of each
//! object (cleaned labels, aspects with links, census, phase statistics)
//! and the model base's shared ASSOC_TABLE.

use serde::{Deserialize, Serialize};

use super::assoc::AssocTable;
use super::census::Census;
use super::{BuilderConfig, ClassId};
use crate::labels::{ClassCandidate, FeatureScale, Topology};

/// A link from an aspect to a neighbouring one: the aspect's index in
/// [`ObjectAag::aspects`] and the link weight W (on the circle, the number
/// of boundaries the two share: 1, or 2 when only two aspects exist; on the
/// sphere W(α₁, α₂) = min(|S₁|, |S₂|), S_i the sites of α_i with a
/// neighbour in the other).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Index of the neighbouring aspect.
    pub aspect: usize,
    /// Length of the common boundary.
    pub weight: f64,
}

/// An aspect of the AAG: a node of the graph (Section II).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aspect {
    /// Node id: position in the circular list, or in site order on the
    /// sphere.
    pub id: usize,
    /// Its class, as a feature vector.
    pub class: ClassCandidate,
    /// Index of the class in the model base's class-candidate list.
    pub class_index: ClassId,
    /// First site (on the sphere, the smallest site id).
    #[serde(default)]
    pub start: usize,
    /// Extent θ (ω on the sphere) in sites.
    pub extent: usize,
    /// Its sites, ascending, where they are not `start..start + extent`
    /// round the circle (on the sphere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sites: Option<Vec<usize>>,
    /// Neighbouring aspects.
    pub neighbours: Vec<Link>,
}

/// What the phases did on one object.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PhaseStats {
    /// Aspect-candidates of the raw data (Phase I).
    pub candidates: usize,
    /// Valid aspect-candidates of the raw data (the anchors).
    pub valid_candidates: usize,
    /// Error regions between the anchors.
    pub regions: usize,
    /// Regions merged in Phase II.
    #[serde(alias = "phase2_regions")]
    pub phase2_merges: usize,
    /// Sites relabelled in Phase II.
    pub phase2_sites: usize,
    /// Large regions resolved by rule 1.
    pub rule1: usize,
    /// Large regions resolved by rule 2.
    pub rule2: usize,
    /// Aspect-candidates grown by rule 3 and kept.
    pub rule3_grown: usize,
    /// Decision boundaries taken between different classes (on the sphere,
    /// compromise decisions).
    pub boundaries: usize,
    /// Of those, the ones where the ASSOC boundary was taken.
    pub assoc_boundaries: usize,
    /// Sites inside regions where a decision boundary was taken (numerator
    /// of O.D.B.).
    pub odb_sites: usize,
    /// True when no candidate reached Θmin and the largest ones were taken
    /// as valid.
    pub fallback_anchor: bool,
}

/// The AAG of one object.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectAag {
    /// Object name.
    pub object: String,
    /// The viewing space.
    pub topology: Topology,
    /// Raw class-candidate per site (`None` for a missing view).
    pub raw: Vec<Option<ClassId>>,
    /// Cleaned class-candidate per site.
    pub labels: Vec<ClassId>,
    /// Labels the actual pass gives when decision boundaries ignore the
    /// ASSOC_TABLE (for Err. redn.).
    pub labels_without_assoc: Vec<ClassId>,
    /// The aspects.
    pub aspects: Vec<Aspect>,
    /// Error census of the raw data.
    pub census: Census,
    /// What the phases did.
    pub stats: PhaseStats,
}

impl ObjectAag {
    /// Sites that were missing in the input and were filled.
    pub fn filled(&self) -> Vec<usize> {
        (0..self.raw.len())
            .filter(|&j| self.raw[j].is_none())
            .collect()
    }
}

/// The AAGs of a model base with its shared ASSOC_TABLE.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOutput {
    /// The class-candidates 𝒞 of the model base, sorted; index = id.
    pub classes: Vec<ClassCandidate>,
    /// The normalisation of d.
    pub scale: FeatureScale,
    /// One AAG per object, in input order.
    pub objects: Vec<ObjectAag>,
    /// ASSOC_TABLE after Phase II.
    pub assoc_phase2: AssocTable,
    /// ASSOC_TABLE after Phase III (final).
    pub assoc: AssocTable,
    /// Parameters used.
    pub config: BuilderConfig,
}

impl BuildOutput {
    /// The feature vector of class `i`.
    pub fn class(&self, i: ClassId) -> &ClassCandidate {
        &self.classes[i.index()]
    }

    /// d(i, j) between classes.
    pub fn distance(&self, i: ClassId, j: ClassId) -> f64 {
        self.scale
            .distance(&self.classes[i.index()], &self.classes[j.index()])
    }
}
