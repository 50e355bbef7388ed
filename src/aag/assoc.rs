//! The ASSOC_TABLE (Section III-B.1): `counts[observed][actual]`, the
//! relative count of the number of times class-candidate `actual` is
//! observed as `observed`, and the estimates P(actual | observed) it gives.
//!
//! Reading (docs/algorithm.md): a count is a number of *sites*; each site of
//! the model base is counted at most once — Phase I counts the sites of
//! prominent candidates, Phase II the sites it merges (and the valid
//! candidates around them not yet counted), Phase III's logical pass the
//! rest. After Phase III the table is the confusion matrix of raw data
//! against the logical pass's labels.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::ClassId;
use crate::labels::ClassCandidate;

/// Sparse ASSOC_TABLE over the class-candidates of a model base.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AssocTable {
    rows: Vec<BTreeMap<ClassId, u64>>,
    totals: Vec<u64>,
}

impl AssocTable {
    /// An empty table over `n` class-candidates.
    pub fn new(n: usize) -> Self {
        AssocTable {
            rows: vec![BTreeMap::new(); n],
            totals: vec![0; n],
        }
    }

    /// Number of class-candidates N_C.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when N_C = 0.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Adds `n` to ASSOC[observed][actual].
    pub fn add(&mut self, observed: ClassId, actual: ClassId, n: u64) {
        if n == 0 {
            return;
        }
        let o = observed.index();
        *self.rows[o].entry(actual).or_insert(0) += n;
        self.totals[o] += n;
    }

    /// ASSOC[observed][actual].
    pub fn count(&self, observed: ClassId, actual: ClassId) -> u64 {
        self.rows[observed.index()]
            .get(&actual)
            .copied()
            .unwrap_or(0)
    }

    /// P(actual | observed) = ASSOC[o][a] / Σ_a' ASSOC[o][a']; 0 for a row
    /// with no counts (nothing is known about `observed` yet).
    pub fn p(&self, actual: ClassId, observed: ClassId) -> f64 {
        let t = self.totals[observed.index()];
        if t == 0 {
            0.0
        } else {
            self.count(observed, actual) as f64 / t as f64
        }
    }

    /// Σ_a ASSOC[observed][a]: how many sites the row's estimates rest on.
    pub fn support(&self, observed: ClassId) -> u64 {
        self.totals[observed.index()]
    }

    /// Non-zero entries `(observed, actual, count)` in index order.
    pub fn entries(&self) -> impl Iterator<Item = (ClassId, ClassId, u64)> + '_ {
        self.rows.iter().enumerate().flat_map(|(o, row)| {
            row.iter()
                .map(move |(&a, &n)| (ClassId::new(o as u32), a, n))
        })
    }

    /// Dense form for output, with the class vectors.
    pub fn to_output(&self, classes: &[ClassCandidate]) -> AssocOutput {
        let n = self.len();
        let mut counts = vec![vec![0u64; n]; n];
        for (o, a, c) in self.entries() {
            counts[o.index()][a.index()] = c;
        }
        AssocOutput {
            classes: classes.to_vec(),
            counts,
        }
    }
}

/// The ASSOC_TABLE as written to an AAG file: `counts[observed][actual]`
/// over `classes` (class-candidate index → feature vector).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssocOutput {
    /// The class-candidates of the model base, in index order.
    pub classes: Vec<ClassCandidate>,
    /// `counts[observed][actual]`.
    pub counts: Vec<Vec<u64>>,
}

/// A prior ASSOC_TABLE over feature vectors, learned where the truth is
/// known (rendered views of the rig, the same detector; issue #15):
/// `(observed, actual, count)` triples. The builder maps it onto a model
/// base's class-candidates and adds it to the ASSOC_TABLE the decoder
/// reads ([`crate::aag::BuilderConfig::assoc_prior`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AssocPrior {
    /// `(observed, actual, count)`, sorted, one triple per pair.
    pub pairs: Vec<(ClassCandidate, ClassCandidate, u64)>,
}

impl AssocPrior {
    /// Counts every observed site of `objects` with a truth as
    /// (observed, true) pairs.
    pub fn learn<'a>(objects: impl IntoIterator<Item = &'a crate::labels::RawAspectData>) -> Self {
        let mut m: BTreeMap<(ClassCandidate, ClassCandidate), u64> = BTreeMap::new();
        for o in objects {
            let Some(truth) = o.truth.as_ref() else {
                continue;
            };
            for (s, t) in o.sites.iter().zip(truth) {
                if let Some(s) = s {
                    *m.entry((s.clone(), t.clone())).or_insert(0) += 1;
                }
            }
        }
        AssocPrior {
            pairs: m.into_iter().map(|((o, a), n)| (o, a, n)).collect(),
        }
    }

    /// Per class-candidate of `classes`, the prior's count of sites whose
    /// actual class it is.
    pub fn actual_support(&self, classes: &[ClassCandidate]) -> Vec<u64> {
        let mut out = vec![0; classes.len()];
        for (_, a, n) in &self.pairs {
            if let Ok(ai) = classes.binary_search(a) {
                out[ai] += n;
            }
        }
        out
    }

    /// `table` plus the prior's counts for the pairs whose two vectors are
    /// class-candidates of `classes` (index order, sorted).
    pub fn added_to(&self, table: &AssocTable, classes: &[ClassCandidate]) -> AssocTable {
        let mut t = table.clone();
        for (o, a, n) in &self.pairs {
            if let (Ok(oi), Ok(ai)) = (classes.binary_search(o), classes.binary_search(a)) {
                t.add(ClassId::new(oi as u32), ClassId::new(ai as u32), *n);
            }
        }
        t
    }
}

/// "Correctness" of Phase II estimates (Table I): the percentage of
/// ASSOC_TABLE entries whose side of T1 — P(actual | observed) ≥ T1 or
/// below — after Phase II is the same after Phase III. The entries judged
/// are the estimates Phase II made: the (observed, actual) pairs with a
/// non-zero count after Phase II. 100 when there are none.
pub fn correctness(after_phase2: &AssocTable, after_phase3: &AssocTable, t1: f64) -> f64 {
    let pairs: Vec<(ClassId, ClassId)> = after_phase2.entries().map(|(o, a, _)| (o, a)).collect();
    if pairs.is_empty() {
        return 100.0;
    }
    let same = pairs
        .iter()
        .filter(|&&(o, a)| (after_phase2.p(a, o) >= t1) == (after_phase3.p(a, o) >= t1))
        .count();
    100.0 * same as f64 / pairs.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::class_id::c;

    #[test]
    fn probabilities_are_row_normalised() {
        let mut t = AssocTable::new(3);
        t.add(c(0), c(0), 6);
        t.add(c(0), c(1), 2);
        t.add(c(2), c(1), 1);
        assert_eq!(t.p(c(0), c(0)), 0.75);
        assert_eq!(t.p(c(1), c(0)), 0.25);
        assert_eq!(t.p(c(1), c(2)), 1.0);
        assert_eq!(t.p(c(0), c(1)), 0.0, "an empty row knows nothing");
    }

    #[test]
    fn a_prior_is_learned_from_the_truth_and_mapped_onto_classes() {
        use crate::labels::{FeatureVector, RawAspectData, Topology};
        let fv = |x: u32| FeatureVector(vec![x]);
        let o = RawAspectData {
            object: "t".into(),
            features: vec!["x".into()],
            topology: Topology::Circle { sites: 4 },
            sites: vec![Some(fv(1)), Some(fv(1)), None, Some(fv(2))],
            truth: Some(vec![fv(2), fv(1), fv(2), fv(2)]),
            directions: None,
            source: None,
        };
        let p = AssocPrior::learn([&o]);
        assert_eq!(
            p.pairs,
            vec![(fv(1), fv(1), 1), (fv(1), fv(2), 1), (fv(2), fv(2), 1)]
        );
        // Classes ⟨1⟩ ⟨2⟩ ⟨5⟩: ⟨1⟩ observed as actual ⟨2⟩ once.
        let t = p.added_to(&AssocTable::new(3), &[fv(1), fv(2), fv(5)]);
        assert_eq!(t.count(c(0), c(1)), 1);
        assert_eq!(t.count(c(1), c(1)), 1);
        assert_eq!(t.support(c(2)), 0);
    }

    #[test]
    fn correctness_counts_entries_that_keep_their_side() {
        let mut a = AssocTable::new(2);
        a.add(c(1), c(0), 3); // P(0|1) = 1 ≥ 0.5
        a.add(c(0), c(0), 10);
        let mut b = a.clone();
        b.add(c(1), c(1), 7); // P(0|1) = 0.3 < 0.5; (1,1) is new in Phase III
                              // Phase II's entries: (0,0) keeps its side, (1,0) flips; (1,1) is
                              // not a Phase II estimate and is not judged.
        let c = correctness(&a, &b, 0.5);
        assert!((c - 50.0).abs() < 1e-9, "{c}");
    }
}
