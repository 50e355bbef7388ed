//! The AAG file (DESIGN §3) and the model-base summary, as plain
//! serialisable data: what `aag build` writes and `aag inspect` and
//! `aag report` read.

use serde::{Deserialize, Serialize};

use super::assoc::AssocOutput;
use super::output::{BuildOutput, Link, ObjectAag, PhaseStats};
use super::BuilderConfig;
use super::ClassId;
use crate::labels::{ClassCandidate, ModelBase, Topology};
use crate::metrics::{evaluate, DemeritConfig, ModelBaseMetrics, ObjectMetrics};

/// Format tag of an AAG file, for both viewing spaces. Version 2 (issue
/// #13): one document for the circle and the sphere (aspects on the sphere
/// list their `sites`), and the phase statistics count candidates and
/// regions.
pub const AAG_FORMAT: &str = "aag/2";

/// The AAG format tags this version reads: `aag/1` (1-DOF documents
/// before version 2, whose fields version 2 keeps) and [`AAG_FORMAT`].
pub const AAG_FORMATS_READ: [&str; 2] = ["aag/1", AAG_FORMAT];

/// True when an AAG document with format tag `format` can be read.
pub fn reads_format(format: &str) -> bool {
    AAG_FORMATS_READ.contains(&format)
}
/// Format tag of a summary file.
pub const SUMMARY_FORMAT: &str = "aag-summary/1";

/// The parameters a build used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Builder parameters.
    pub builder: BuilderConfig,
    /// Demerit Coefficient constants.
    pub demerit: DemeritConfig,
}

/// Sites of each error type in the raw data (Section II-A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CensusDocument {
    /// Number of sites.
    pub sites: usize,
    /// Missing views.
    pub missing: usize,
    /// Sites of Type I … V.
    pub counts: [usize; 5],
    /// Percentage of sites of Type I … V.
    pub percent: [f64; 5],
}

/// An aspect as the AAG file holds it: a node of the graph (Section II)
/// with its class's feature vector and its links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AspectDocument {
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

/// The aspects of `o` as the file holds them, `classes` the model base's
/// class-candidates.
pub fn aspect_documents(o: &ObjectAag, classes: &[ClassCandidate]) -> Vec<AspectDocument> {
    o.aspects
        .iter()
        .enumerate()
        .map(|(id, a)| AspectDocument {
            id,
            class: classes
                .get(a.class_index.index())
                .cloned()
                .unwrap_or_default(),
            class_index: a.class_index,
            start: a.start as usize,
            extent: a.extent as usize,
            sites: o
                .aspect_sites(id)
                .map(|s| s.iter().map(|&x| x as usize).collect()),
            neighbours: o.neighbours(id).collect(),
        })
        .collect()
}

/// One object's AAG.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AagDocument {
    /// Always [`AAG_FORMAT`].
    pub format: String,
    /// Object name.
    pub object: String,
    /// Feature names.
    pub features: Vec<String>,
    /// Viewing space.
    pub topology: Topology,
    /// The cleaned class-candidate of each site.
    pub labels: Vec<ClassCandidate>,
    /// The raw data (`null` for a missing view).
    pub raw: Vec<Option<ClassCandidate>>,
    /// The true labels, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<Vec<ClassCandidate>>,
    /// Sites that were missing and were filled by the builder.
    pub filled: Vec<usize>,
    /// The aspects in circular order, with neighbours and link weights.
    pub aspects: Vec<AspectDocument>,
    /// The model base's ASSOC_TABLE, `counts[observed][actual]`.
    pub assoc: AssocOutput,
    /// Error census of the raw data.
    pub census: CensusDocument,
    /// What the phases did.
    pub stats: PhaseStats,
    /// The paper's metrics for this object.
    pub metrics: ObjectMetrics,
    /// Parameters used.
    pub parameters: Parameters,
}

/// A row of the summary: one object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// Object name.
    pub object: String,
    /// File the AAG was written to (relative to the summary).
    pub file: String,
    /// Its metrics.
    pub metrics: ObjectMetrics,
}

/// The model-base summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryDocument {
    /// Always [`SUMMARY_FORMAT`].
    pub format: String,
    /// Feature names.
    pub features: Vec<String>,
    /// Per object.
    pub objects: Vec<SummaryRow>,
    /// Table I's rows for this data set, and Table II's census.
    pub model_base: ModelBaseMetrics,
    /// ASSOC_TABLE after Phase II.
    pub assoc_phase2: AssocOutput,
    /// ASSOC_TABLE after Phase III.
    pub assoc: AssocOutput,
    /// Parameters used.
    pub parameters: Parameters,
}

/// A file name for an object: letters, digits, `-`, `_` and `.` kept,
/// anything else replaced by `_`.
pub fn file_stem(object: &str) -> String {
    let s: String = object
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.trim_matches('.').is_empty() {
        "object".into()
    } else {
        s
    }
}

/// The documents of a build: one AAG per object and the summary.
pub fn documents(
    mb: &ModelBase,
    out: &BuildOutput,
    demerit: &DemeritConfig,
) -> (Vec<AagDocument>, SummaryDocument) {
    let (per, mbm) = evaluate(mb, out, demerit);
    let assoc = out.assoc.to_output(&out.classes);
    let parameters = Parameters {
        builder: out.config.clone(),
        demerit: demerit.clone(),
    };
    let docs: Vec<AagDocument> = mb
        .objects
        .iter()
        .zip(&out.objects)
        .zip(&per)
        .map(|((raw, o), m)| AagDocument {
            format: AAG_FORMAT.into(),
            object: o.object.clone(),
            features: mb.features.clone(),
            topology: o.topology,
            labels: o.labels.iter().map(|&c| out.class(c).clone()).collect(),
            raw: raw.sites.clone(),
            truth: raw.truth.clone(),
            filled: o.filled(),
            aspects: aspect_documents(o, &out.classes),
            assoc: assoc.clone(),
            census: CensusDocument {
                sites: o.census.sites,
                missing: o.census.missing,
                counts: o.census.counts,
                percent: m.census,
            },
            stats: o.stats.clone(),
            metrics: m.clone(),
            parameters: parameters.clone(),
        })
        .collect();
    let summary = SummaryDocument {
        format: SUMMARY_FORMAT.into(),
        features: mb.features.clone(),
        objects: docs
            .iter()
            .map(|d| SummaryRow {
                object: d.object.clone(),
                file: format!("{}.aag.json", file_stem(&d.object)),
                metrics: d.metrics.clone(),
            })
            .collect(),
        model_base: mbm,
        assoc_phase2: out.assoc_phase2.to_output(&out.classes),
        assoc,
        parameters,
    };
    (docs, summary)
}
