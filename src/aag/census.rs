//! The error census of raw aspect data (Section II-A): every non-valid
//! aspect-candidate lying between two valid ones is classified as a Type I,
//! II, III, IV or V error, and the census counts their sites.
//!
//! Scope (docs/algorithm.md): 𝒜_c, the total extent of c and its valid
//! candidates are taken over the whole model base, as the paper defines 𝒜
//! and 𝒞 "for a particular model base". P(c' | c) comes from the final
//! ASSOC_TABLE.

use serde::{Deserialize, Serialize};

use super::assoc::AssocTable;
use super::builder::{Candidate, Region, Strategy};
use super::sites::SiteSet;
use super::{BuilderConfig, ClassId, MISSING};

/// The five error types of Section II-A.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ErrorType {
    /// A small transition region between two valid candidates of different
    /// classes (the "border effect").
    #[serde(rename = "I")]
    TypeI,
    /// A small isolated region inside an aspect whose class is not valid
    /// and is associated (P(c' | c) ≥ T1) with the enclosing class.
    #[serde(rename = "II")]
    TypeII,
    /// A small isolated region inside an aspect, not associated.
    #[serde(rename = "III")]
    TypeIII,
    /// In a large fragmented region: a fragment whose class has valid
    /// candidates elsewhere and a same-class neighbour nearby.
    #[serde(rename = "IV")]
    TypeIV,
    /// In a large fragmented region: any other fragment.
    #[serde(rename = "V")]
    TypeV,
}

impl ErrorType {
    /// All types, in order.
    pub const ALL: [ErrorType; 5] = [
        ErrorType::TypeI,
        ErrorType::TypeII,
        ErrorType::TypeIII,
        ErrorType::TypeIV,
        ErrorType::TypeV,
    ];

    /// "I" … "V".
    pub fn roman(self) -> &'static str {
        ["I", "II", "III", "IV", "V"][self as usize]
    }
}

/// Sites of each error type in one object's raw data.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Census {
    /// Number of sites G.
    pub sites: usize,
    /// Sites in Type I … V errors, in that order.
    pub counts: [usize; 5],
    /// Missing views (null sites), not counted as any type.
    pub missing: usize,
    /// Error type of each site (`None`: part of a valid candidate, or
    /// missing).
    #[serde(skip)]
    pub per_site: Vec<Option<ErrorType>>,
}

impl Census {
    /// Sites of type `t`.
    pub fn count(&self, t: ErrorType) -> usize {
        self.counts[t as usize]
    }

    /// Percentage of the sites that are of type `t` (Table II).
    pub fn percent(&self, t: ErrorType) -> f64 {
        if self.sites == 0 {
            0.0
        } else {
            100.0 * self.count(t) as f64 / self.sites as f64
        }
    }
}

/// Model-base-wide facts about each class-candidate that the census needs.
#[derive(Debug, Clone)]
pub(crate) struct ClassStats {
    /// Σ_{α∈𝒜_c} θ_α: sites observed as c.
    pub total: Vec<usize>,
    /// max_{β∈𝒜_c} θ_β: the largest candidate of c.
    pub max_extent: Vec<usize>,
}

impl ClassStats {
    /// Over the raw aspect-candidates of every object.
    pub fn new<T: SiteSet>(cands: &[Vec<Candidate<T>>], n_classes: usize) -> Self {
        let mut total = vec![0; n_classes];
        let mut max_extent = vec![0; n_classes];
        for c in cands.iter().flatten().filter(|c| c.class != MISSING) {
            total[c.class.index()] += c.len();
            let m = &mut max_extent[c.class.index()];
            *m = (*m).max(c.len());
        }
        ClassStats { total, max_extent }
    }

    /// A valid class-candidate: total ≥ N_min or a valid candidate.
    pub fn is_valid(&self, c: ClassId, cfg: &BuilderConfig) -> bool {
        let c = c.index();
        self.total[c] >= cfg.n_min() || self.max_extent[c] >= cfg.theta_min()
    }
}

/// Classifies the non-valid candidates of one object's raw data: every
/// observed site of a candidate inside an error region R is of
/// - Type I when |R| < Θmin and R lies between anchors of different
///   classes;
/// - Type II when |R| < Θmin, its anchors share one class c′, its own class
///   c is not valid and P(c′ | c) ≥ T1; Type III otherwise;
/// - Type IV (|R| ≥ Θmin) when c has a valid candidate somewhere and a
///   candidate of c lies in its neighbourhood 𝒢_α
///   ([`Strategy::near_same_class`]); Type V otherwise.
pub(crate) fn census<S: Strategy>(
    strategy: &S,
    raw: &[ClassId],
    cands: &[Candidate<S::Sites>],
    regions: &[Region<S::Sites>],
    cfg: &BuilderConfig,
    stats: &ClassStats,
    assoc: &AssocTable,
) -> Census {
    let g = raw.len();
    let mut per_site: Vec<Option<ErrorType>> = vec![None; g];
    let radius = cfg.census_neighbourhood();
    let theta_min = cfg.theta_min();
    for reg in regions {
        let large = reg.sites.len() >= theta_min;
        reg.members.for_each(|m| {
            let c = cands[m].class;
            if c == MISSING {
                return;
            }
            let t = if !large {
                if reg.classes.len() > 1 {
                    ErrorType::TypeI
                } else if !stats.is_valid(c, cfg) && assoc.p(reg.classes[0], c) >= cfg.t1 {
                    ErrorType::TypeII
                } else {
                    ErrorType::TypeIII
                }
            } else if stats.max_extent[c.index()] >= theta_min
                && strategy.near_same_class(reg, m, cands, radius)
            {
                ErrorType::TypeIV
            } else {
                ErrorType::TypeV
            };
            cands[m].sites.fill(&mut per_site, Some(t));
        });
    }
    let mut counts = [0; 5];
    for t in per_site.iter().flatten() {
        counts[*t as usize] += 1;
    }
    Census {
        sites: g,
        counts,
        missing: raw.iter().filter(|&&o| o == MISSING).count(),
        per_site,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::circle::CircleStrategy;
    use crate::aag::class_id::{c, ids};

    fn run_census(raw: &[ClassId], n: usize, assoc: &AssocTable) -> Census {
        let cfg = BuilderConfig::default();
        let circle = CircleStrategy;
        let cands = circle.candidates(raw);
        let stats = ClassStats::new(std::slice::from_ref(&cands), n);
        let valid: Vec<bool> = cands.iter().map(|c| c.len() >= cfg.theta_min()).collect();
        let regions = circle.regions(&cands, &valid, raw.len());
        census(&circle, raw, &cands, &regions, &cfg, &stats, assoc)
    }

    fn seq(parts: &[(u32, usize)]) -> Vec<ClassId> {
        let flat: Vec<u32> = parts
            .iter()
            .flat_map(|&(c, k)| std::iter::repeat_n(c, k))
            .collect();
        ids(&flat)
    }

    #[test]
    fn type_i_transition() {
        // 0×10, 2×2, 1×10: a 2-site region (< Θmin = 4) between two
        // different valid classes.
        let raw = seq(&[(0, 10), (2, 2), (1, 10)]);
        let c = run_census(&raw, 3, &AssocTable::new(3));
        assert_eq!(c.counts, [2, 0, 0, 0, 0]);
    }

    #[test]
    fn type_ii_needs_association_and_type_iii_otherwise() {
        // 0×10, 2×1, 0×10, 1×10: the blip of class 2 inside class 0.
        let raw = seq(&[(0, 10), (2, 1), (0, 10), (1, 10)]);
        let mut assoc = AssocTable::new(3);
        assoc.add(c(2), c(0), 1); // P(0 | 2) = 1 ≥ T1
        assert_eq!(run_census(&raw, 3, &assoc).counts, [0, 1, 0, 0, 0]);
        assert_eq!(
            run_census(&raw, 3, &AssocTable::new(3)).counts,
            [0, 0, 1, 0, 0]
        );
    }

    #[test]
    fn types_iv_and_v_in_a_large_region() {
        // 0×10 | 1 1 3 1 2 | 0×10, and a valid 1×6 elsewhere. The 1s have
        // a valid candidate elsewhere and same-class neighbours: Type IV;
        // 3 and 2 have no valid candidate anywhere: Type V.
        let raw = seq(&[(0, 10), (1, 2), (3, 1), (1, 1), (2, 1), (0, 10), (1, 6)]);
        let c = run_census(&raw, 4, &AssocTable::new(4));
        assert_eq!(c.counts, [0, 0, 0, 3, 2]);
    }
}
