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
use super::candidates::{circular_runs, gap_sites, valid_runs, Run, MISSING};
use super::BuilderConfig;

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
pub struct ClassStats {
    /// Σ_{α∈𝒜_c} θ_α: sites observed as c.
    pub total: Vec<usize>,
    /// max_{β∈𝒜_c} θ_β: the largest candidate of c.
    pub max_extent: Vec<usize>,
}

impl ClassStats {
    /// Over the raw data of every object.
    pub fn new(raw: &[Vec<u32>], n_classes: usize, _theta_min: usize) -> Self {
        let mut total = vec![0; n_classes];
        let mut max_extent = vec![0; n_classes];
        for r in raw {
            for run in circular_runs(r) {
                if run.class != MISSING {
                    total[run.class as usize] += run.len;
                    let m = &mut max_extent[run.class as usize];
                    *m = (*m).max(run.len);
                }
            }
        }
        ClassStats { total, max_extent }
    }

    /// A valid class-candidate: total ≥ N_min or a valid candidate.
    pub fn is_valid(&self, c: u32, cfg: &BuilderConfig) -> bool {
        let c = c as usize;
        self.total[c] >= cfg.n_min || self.max_extent[c] >= cfg.theta_min
    }
}

/// Classifies the non-valid candidates of one object's raw data.
pub fn census(raw: &[u32], cfg: &BuilderConfig, stats: &ClassStats, assoc: &AssocTable) -> Census {
    let g = raw.len();
    let mut per_site: Vec<Option<ErrorType>> = vec![None; g];
    let runs = circular_runs(raw);
    let (valid, _) = valid_runs(&runs, cfg.theta_min);
    let m = valid.len();
    let radius = cfg.census_neighbourhood();
    for k in 0..m {
        let a = runs[valid[k]];
        let b = runs[valid[(k + 1) % m]];
        let gap = gap_sites(&a, &b, g);
        if gap.is_empty() {
            continue;
        }
        // The candidates of the region, in order, with their offsets.
        let inner: Vec<(usize, Run)> = region_runs(&runs, &valid, k, &gap, g);
        let large = gap.len() >= cfg.theta_min;
        for &(off, r) in &inner {
            if r.class == MISSING {
                continue;
            }
            let t = if !large {
                if a.class != b.class {
                    ErrorType::TypeI
                } else if !stats.is_valid(r.class, cfg) && assoc.p(a.class, r.class) >= cfg.t1 {
                    ErrorType::TypeII
                } else {
                    ErrorType::TypeIII
                }
            } else {
                // 𝒢_α: candidates of the region and the two enclosing valid
                // ones within `radius` sites of α.
                let lo = off as isize - radius as isize;
                let hi = (off + r.len + radius) as isize;
                let near_same = inner.iter().any(|&(o2, r2)| {
                    o2 != off
                        && r2.class == r.class
                        && (o2 as isize) < hi
                        && ((o2 + r2.len) as isize) > lo
                }) || (a.class == r.class && lo < 0)
                    || (b.class == r.class && hi > gap.len() as isize);
                if stats.max_extent[r.class as usize] >= cfg.theta_min && near_same {
                    ErrorType::TypeIV
                } else {
                    ErrorType::TypeV
                }
            };
            for j in 0..r.len {
                per_site[gap[off + j]] = Some(t);
            }
        }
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

/// The runs strictly between valid candidate `k` and the next one, with
/// their offsets into `gap`.
fn region_runs(
    runs: &[Run],
    valid: &[usize],
    k: usize,
    gap: &[usize],
    _g: usize,
) -> Vec<(usize, Run)> {
    let n = runs.len();
    let first = (valid[k] + 1) % n;
    let mut out = Vec::new();
    let mut off = 0;
    let mut i = first;
    while off < gap.len() {
        let r = runs[i];
        out.push((off, r));
        off += r.len;
        i = (i + 1) % n;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_census(raw: &[u32], n: usize, assoc: &AssocTable) -> Census {
        let cfg = BuilderConfig::default();
        let stats = ClassStats::new(&[raw.to_vec()], n, cfg.theta_min);
        census(raw, &cfg, &stats, assoc)
    }

    fn seq(parts: &[(u32, usize)]) -> Vec<u32> {
        parts
            .iter()
            .flat_map(|&(c, k)| std::iter::repeat_n(c, k))
            .collect()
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
        assoc.add(2, 0, 1); // P(0 | 2) = 1 ≥ T1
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
