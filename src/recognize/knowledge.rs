//! The knowledge base of recognition (Section V): objects → aspects (class,
//! extent, start step on the turntable) → classes → features, and the
//! ASSOC_TABLE estimates P(actual class | observed class).
//!
//! Two readings of one model base, for Table IV:
//!
//! - [`KnowledgeKind::Aag`]: the AAG documents the builder wrote — cleaned
//!   labels, their aspects, and the model base's ASSOC_TABLE after Phase III
//!   (the confusion of raw data against the cleaned labels).
//! - [`KnowledgeKind::Raw`]: the raw aspect data of the same documents.
//!   Every maximal circular run of equal raw labels is an aspect (a missing
//!   view is a run of its own, of unknown class). Raw data carries no
//!   estimate of detection errors — nothing says which observation was
//!   wrong — so its ASSOC_TABLE is the identity: P(c | c) = 1. The smoothing
//!   floor of [`super::ProbabilityConfig`] (the same for both kinds) is what
//!   keeps a detection error from being fatal there.

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};

use crate::aag::document::{reads_format, AagDocument, AAG_FORMAT};
use crate::labels::{ClassCandidate, FeatureScale, Topology};

/// Which data a knowledge base was built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KnowledgeKind {
    /// The raw aspect data, identity ASSOC_TABLE.
    Raw,
    /// The AAGs with the builder's ASSOC_TABLE.
    Aag,
}

impl KnowledgeKind {
    /// `raw` or `aag`.
    pub fn name(&self) -> &'static str {
        match self {
            KnowledgeKind::Raw => "raw",
            KnowledgeKind::Aag => "aag",
        }
    }
}

/// An aspect of an object in the knowledge base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KbAspect {
    /// Class index into [`KnowledgeBase::classes`]; `None` for a run of
    /// missing raw views.
    pub class: Option<u32>,
    /// First turntable step.
    pub start: usize,
    /// Extent in steps.
    pub extent: usize,
}

/// One object of the knowledge base.
#[derive(Debug, Clone, PartialEq)]
pub struct KbObject {
    /// Object name.
    pub name: String,
    /// Class index at each turntable step (`None`: unknown, a missing raw
    /// view).
    pub labels: Vec<Option<u32>>,
    /// The aspects in circular order; they tile the circle.
    pub aspects: Vec<KbAspect>,
    /// Index into `aspects` of the aspect containing each step.
    pub aspect_of: Vec<usize>,
    /// AAG only: per aspect, the observed classes of its raw sites with
    /// their frequencies (sorted by class) — the aspect's own feature data,
    /// P(observed | aspect). Empty for a raw knowledge base.
    pub aspect_views: Vec<Vec<(u32, f64)>>,
    /// The raw label (what the detector observed when the model base was
    /// built) at each step, as a class index; `None` for a missing view or
    /// a vector that is no class. Equal to `labels` for a raw knowledge
    /// base.
    pub raw: Vec<Option<u32>>,
}

impl KbObject {
    /// P(observed class `k` | the aspect containing `step`), from the
    /// aspect's raw sites; `None` without aspect data.
    pub fn aspect_frequency(&self, step: usize, k: u32) -> Option<f64> {
        let a = self.aspect_of[step % self.labels.len()];
        let v = self.aspect_views.get(a)?;
        Some(
            v.binary_search_by_key(&k, |e| e.0)
                .map(|i| v[i].1)
                .unwrap_or(0.0),
        )
    }
}

impl KbObject {
    /// The aspect containing `step` and the offset of `step` within it.
    pub fn locate(&self, step: usize) -> (usize, usize) {
        let n = self.labels.len();
        let a = self.aspect_of[step % n];
        let start = self.aspects[a].start;
        (a, (step % n + n - start) % n)
    }
}

/// The knowledge base of one model base.
#[derive(Debug, Clone, PartialEq)]
pub struct KnowledgeBase {
    /// What it was built from.
    pub kind: KnowledgeKind,
    /// Feature names.
    pub features: Vec<String>,
    /// The class-candidates, sorted; index = class id.
    pub classes: Vec<ClassCandidate>,
    /// Turntable steps per turn (the same for every object).
    pub steps: usize,
    /// The objects, in input order.
    pub objects: Vec<KbObject>,
    /// `assoc[observed][actual]` = P(actual | observed), rows summing to 1,
    /// or all zero when the observed class's row has no counts.
    pub assoc: Vec<Vec<f64>>,
    /// `likelihood[observed][actual]` = P(observed | actual): the same
    /// counts normalised over each actual class (column), the probability
    /// with which class `actual` appears as `observed`.
    pub likelihood: Vec<Vec<f64>>,
    /// Per-feature normalisation of the distance d between class vectors.
    pub scale: FeatureScale,
}

/// Why documents do not make a knowledge base (the CLI adds the file).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KbError {
    /// Index of the offending document.
    pub document: usize,
    /// The reason.
    pub reason: String,
}

/// Parses an AAG document (`aag/1`, what `aag build` and `aag run` write).
pub fn parse_aag_document(text: &str) -> Result<AagDocument, String> {
    let doc: AagDocument =
        serde_json::from_str(text).map_err(|e| format!("not an AAG document (aag/1): {e}"))?;
    if !reads_format(&doc.format) {
        return Err(format!(
            "format is `{}`, expected `{AAG_FORMAT}`",
            doc.format
        ));
    }
    Ok(doc)
}

fn circle_sites(doc: &AagDocument, i: usize) -> Result<usize, KbError> {
    let err = |reason: String| KbError {
        document: i,
        reason,
    };
    match doc.topology {
        Topology::Circle { sites } if sites > 0 => {
            if doc.labels.len() != sites || doc.raw.len() != sites {
                return Err(err(format!(
                    "object `{}`: {} labels and {} raw sites for a circle of {sites}",
                    doc.object,
                    doc.labels.len(),
                    doc.raw.len()
                )));
            }
            Ok(sites)
        }
        _ => Err(err(format!(
            "object `{}` is not a 1-DOF (turntable circle) AAG",
            doc.object
        ))),
    }
}

/// Checks what both kinds need: at least one document, one feature list,
/// circles of one size, unique names.
fn check_documents(docs: &[AagDocument]) -> Result<usize, KbError> {
    let first = docs.first().ok_or(KbError {
        document: 0,
        reason: "a model base needs at least one AAG document".into(),
    })?;
    let steps = circle_sites(first, 0)?;
    let mut names = BTreeSet::new();
    for (i, d) in docs.iter().enumerate() {
        let err = |reason: String| KbError {
            document: i,
            reason,
        };
        let n = circle_sites(d, i)?;
        if n != steps {
            return Err(err(format!(
                "object `{}` has {n} turntable steps but `{}` has {steps}",
                d.object, first.object
            )));
        }
        if d.features != first.features {
            return Err(err(format!(
                "object `{}` has features {:?} but `{}` has {:?}",
                d.object, d.features, first.object, first.features
            )));
        }
        if !names.insert(d.object.clone()) {
            return Err(err(format!("object `{}` appears twice", d.object)));
        }
        let nf = first.features.len();
        let bad_len = d
            .labels
            .iter()
            .chain(d.raw.iter().flatten())
            .any(|v| v.len() != nf);
        if bad_len {
            return Err(err(format!(
                "object `{}` has a feature vector whose length is not {nf}",
                d.object
            )));
        }
    }
    Ok(steps)
}

/// Maximal circular runs of equal labels: the aspects of a label sequence
/// (first and last run joined when equal; one aspect for a constant one).
pub fn circular_aspects(labels: &[Option<u32>]) -> (Vec<KbAspect>, Vec<usize>) {
    let n = labels.len();
    let runs = crate::aag::candidates::circular_runs_from_zero(labels);
    let mut aspect_of = vec![0; n];
    for (k, r) in runs.iter().enumerate() {
        for j in r.sites(n) {
            aspect_of[j] = k;
        }
    }
    let aspects = runs
        .iter()
        .map(|r| KbAspect {
            class: r.class,
            start: r.start,
            extent: r.len,
        })
        .collect();
    (aspects, aspect_of)
}

fn object(name: &str, labels: Vec<Option<u32>>) -> KbObject {
    let (aspects, aspect_of) = circular_aspects(&labels);
    KbObject {
        name: name.to_string(),
        aspects,
        aspect_of,
        aspect_views: Vec::new(),
        raw: labels.clone(),
        labels,
    }
}

/// The observed-class frequencies of each aspect's raw sites.
fn aspect_views(obj: &KbObject, raw: &[Option<u32>]) -> Vec<Vec<(u32, f64)>> {
    obj.aspects
        .iter()
        .map(|a| {
            let mut h: BTreeMap<u32, usize> = BTreeMap::new();
            let mut n = 0;
            for k in 0..a.extent {
                if let Some(c) = raw[(a.start + k) % raw.len()] {
                    *h.entry(c).or_insert(0) += 1;
                    n += 1;
                }
            }
            h.into_iter()
                .map(|(c, m)| (c, m as f64 / n.max(1) as f64))
                .collect()
        })
        .collect()
}

fn normalised_columns(counts: &[Vec<u64>]) -> Vec<Vec<f64>> {
    let n = counts.len();
    let totals: Vec<u64> = (0..n).map(|a| counts.iter().map(|r| r[a]).sum()).collect();
    counts
        .iter()
        .map(|row| {
            row.iter()
                .zip(&totals)
                .map(|(&c, &t)| if t == 0 { 0.0 } else { c as f64 / t as f64 })
                .collect()
        })
        .collect()
}

fn normalised_rows(counts: &[Vec<u64>]) -> Vec<Vec<f64>> {
    counts
        .iter()
        .map(|row| {
            let t: u64 = row.iter().sum();
            row.iter()
                .map(|&c| if t == 0 { 0.0 } else { c as f64 / t as f64 })
                .collect()
        })
        .collect()
}

impl KnowledgeBase {
    /// The knowledge base of a model base's AAGs: cleaned labels, the
    /// builder's aspects, and its ASSOC_TABLE (shared by the model base; the
    /// first document's is used and the others must agree).
    pub fn from_aag(docs: &[AagDocument]) -> Result<Self, KbError> {
        let steps = check_documents(docs)?;
        let assoc = &docs[0].assoc;
        let nc = assoc.classes.len();
        if assoc.counts.len() != nc || assoc.counts.iter().any(|r| r.len() != nc) {
            return Err(KbError {
                document: 0,
                reason: format!("the ASSOC_TABLE is not {nc}×{nc}"),
            });
        }
        let index: BTreeMap<&ClassCandidate, u32> = assoc
            .classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c, i as u32))
            .collect();
        if index.len() != nc {
            return Err(KbError {
                document: 0,
                reason: "the ASSOC_TABLE lists a class twice".into(),
            });
        }
        let mut objects = Vec::with_capacity(docs.len());
        for (i, d) in docs.iter().enumerate() {
            if d.assoc != *assoc {
                return Err(KbError {
                    document: i,
                    reason: format!(
                        "object `{}` has another ASSOC_TABLE than `{}`: the documents are not of one model base",
                        d.object, docs[0].object
                    ),
                });
            }
            let labels = d
                .labels
                .iter()
                .map(|c| {
                    index.get(c).map(|&k| Some(k)).ok_or_else(|| KbError {
                        document: i,
                        reason: format!(
                            "object `{}`: label {c} is not a class of the ASSOC_TABLE",
                            d.object
                        ),
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            let mut obj = object(&d.object, labels);
            let raw: Vec<Option<u32>> = d
                .raw
                .iter()
                .map(|r| r.as_ref().and_then(|c| index.get(c).copied()))
                .collect();
            obj.aspect_views = aspect_views(&obj, &raw);
            obj.raw = raw;
            objects.push(obj);
        }
        let scale = FeatureScale::from_data(
            docs[0].features.len(),
            docs.iter().flat_map(|d| d.raw.iter().flatten()),
        );
        Ok(KnowledgeBase {
            kind: KnowledgeKind::Aag,
            features: docs[0].features.clone(),
            classes: assoc.classes.clone(),
            steps,
            objects,
            assoc: normalised_rows(&assoc.counts),
            likelihood: normalised_columns(&assoc.counts),
            scale,
        })
    }

    /// The knowledge base of the same documents' raw aspect data: every
    /// maximal run of equal raw labels is an aspect; identity ASSOC_TABLE.
    pub fn from_raw(docs: &[AagDocument]) -> Result<Self, KbError> {
        let steps = check_documents(docs)?;
        let classes: Vec<ClassCandidate> = docs
            .iter()
            .flat_map(|d| d.raw.iter().flatten().cloned())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let index: BTreeMap<&ClassCandidate, u32> = classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c, i as u32))
            .collect();
        let objects = docs
            .iter()
            .map(|d| {
                let labels = d
                    .raw
                    .iter()
                    .map(|s| s.as_ref().and_then(|c| index.get(c).copied()))
                    .collect();
                object(&d.object, labels)
            })
            .collect();
        let nc = classes.len();
        let assoc: Vec<Vec<f64>> = (0..nc)
            .map(|o| (0..nc).map(|a| if a == o { 1.0 } else { 0.0 }).collect())
            .collect();
        let scale = FeatureScale::from_data(
            docs[0].features.len(),
            docs.iter().flat_map(|d| d.raw.iter().flatten()),
        );
        Ok(KnowledgeBase {
            kind: KnowledgeKind::Raw,
            features: docs[0].features.clone(),
            classes,
            steps,
            objects,
            likelihood: assoc.clone(),
            assoc,
            scale,
        })
    }

    /// A knowledge base from literal label sequences (one class index per
    /// step) and an ASSOC_TABLE of counts `[observed][actual]`; for tests
    /// and hand-worked examples.
    pub fn from_labels(
        kind: KnowledgeKind,
        classes: Vec<ClassCandidate>,
        objects: &[(&str, Vec<u32>)],
        assoc_counts: &[Vec<u64>],
    ) -> Result<Self, KbError> {
        let err = |document, reason: String| KbError { document, reason };
        let nc = classes.len();
        let steps = objects.first().map(|o| o.1.len()).unwrap_or(0);
        if steps == 0 {
            return Err(err(0, "no object, or an object with no step".into()));
        }
        for (i, (name, l)) in objects.iter().enumerate() {
            if l.len() != steps {
                return Err(err(
                    i,
                    format!("`{name}` has {} steps, not {steps}", l.len()),
                ));
            }
            if let Some(c) = l.iter().find(|&&c| c as usize >= nc) {
                return Err(err(i, format!("`{name}`: class {c} of {nc}")));
            }
        }
        if assoc_counts.len() != nc || assoc_counts.iter().any(|r| r.len() != nc) {
            return Err(err(0, format!("the ASSOC_TABLE is not {nc}×{nc}")));
        }
        let nf = classes.first().map(|c| c.len()).unwrap_or(0);
        Ok(KnowledgeBase {
            kind,
            features: (0..nf).map(|k| format!("f{k}")).collect(),
            scale: FeatureScale::from_data(nf, classes.iter()),
            classes,
            steps,
            objects: objects
                .iter()
                .map(|(n, l)| object(n, l.iter().map(|&c| Some(c)).collect()))
                .collect(),
            assoc: normalised_rows(assoc_counts),
            likelihood: normalised_columns(assoc_counts),
        })
    }

    /// Index of a class vector, if it is a class of the knowledge base.
    pub fn class_index(&self, v: &ClassCandidate) -> Option<u32> {
        self.classes.binary_search(v).ok().map(|i| i as u32)
    }

    /// Class index of object `o` at turntable step `step` (mod the steps).
    pub fn label(&self, o: usize, step: usize) -> Option<u32> {
        self.objects[o].labels[step % self.steps]
    }

    /// Total number of aspects over the objects.
    pub fn aspect_count(&self) -> usize {
        self.objects.iter().map(|o| o.aspects.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_runs_join_across_step_zero() {
        // a a b b a → aspects {a: 4,0,1 (start 4, extent 3)}, {b: 2,3}.
        let l = [Some(0), Some(0), Some(1), Some(1), Some(0)];
        let (asp, of) = circular_aspects(&l);
        assert_eq!(asp.len(), 2);
        assert_eq!(
            asp[0],
            KbAspect {
                class: Some(0),
                start: 4,
                extent: 3
            }
        );
        assert_eq!(
            asp[1],
            KbAspect {
                class: Some(1),
                start: 2,
                extent: 2
            }
        );
        assert_eq!(of, vec![0, 0, 1, 1, 0]);
        // Constant: one aspect; a missing view is its own run.
        assert_eq!(circular_aspects(&[Some(3); 4]).0.len(), 1);
        assert_eq!(circular_aspects(&[Some(3), None, Some(3)]).0.len(), 2);
    }

    #[test]
    fn locate_gives_aspect_and_offset() {
        let kb = KnowledgeBase::from_labels(
            KnowledgeKind::Aag,
            vec![FeatureVector(vec![0]), FeatureVector(vec![1])],
            &[("A", vec![0, 0, 1, 1, 0])],
            &[vec![1, 0], vec![0, 1]],
        )
        .unwrap();
        // Step 0 is the second site of the aspect starting at step 4.
        assert_eq!(kb.objects[0].locate(0), (0, 1));
        assert_eq!(kb.objects[0].locate(3), (1, 1));
        assert_eq!(kb.aspect_count(), 2);
    }

    use crate::labels::FeatureVector;
}
