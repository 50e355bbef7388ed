//! Single decision boundaries (Section III-B.4, Case 1 and step 5 of
//! Fig. 7): a region of δ sites between a left aspect-candidate of class L
//! and a right one of class R is split at one position b ∈ [0, δ]: sites
//! before b take L, the rest R. With prefix sums of the per-site costs each
//! boundary is O(δ) (the paper's O(δ²) is the naive bound).
//!
//! Costs of giving class x to a site observed as o:
//! * the minimum-square-error boundary uses d(o, x)² against the raw data;
//! * the minimum-error boundary "considering ASSOC_TABLE info" uses a cost
//!   discounted by the association estimate P(x | o) (see [`DecisionRule`]).
//!
//! Of the two boundaries the one with the smaller error is taken (Fig. 7,
//! step b). Both are judged by the ASSOC-aware cost, which never exceeds the
//! square error; a tie keeps the square-error boundary.

use serde::{Deserialize, Serialize};

use super::assoc::AssocTable;
use super::{ClassId, MISSING};

/// How ASSOC_TABLE estimates enter a decision boundary: the readings of a
/// vague passage of the paper, compared against ground truth in
/// `docs/algorithm.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DecisionRule {
    /// Minimum square error against the raw data only; ASSOC unused.
    SquareError,
    /// Cost (1 − P(x | o))·d(o, x)²: an association explains away part of
    /// the disagreement with the raw data.
    AssocWeighted,
    /// Cost 0 when P(x | o) ≥ T1 (a known association), else d(o, x)².
    AssocThreshold,
    /// Cost [o ≠ x]: counts disagreeing sites, not distances; ASSOC unused.
    /// The default: best against ground truth (docs/algorithm.md).
    #[default]
    Mismatch,
    /// Cost [o ≠ x], discounted to 1 − P(x | o) where the association is
    /// established (P(x | o) ≥ T1): disagreeing sites, of which known
    /// associations count less.
    AssocMismatch,
    /// Phase III as decoding ([`super::decode`], an extension beyond the
    /// paper) with an uninformative confusion model: the ASSOC-free
    /// counterpart of [`DecisionRule::AssocDecode`].
    Decode,
    /// Phase III as decoding with the ASSOC_TABLE as the observation model
    /// P(observed | actual) ([`super::decode`], an extension beyond the
    /// paper): systematic errors are explained away, not voted on.
    AssocDecode,
}

impl DecisionRule {
    /// True when the rule uses ASSOC_TABLE estimates.
    pub fn uses_assoc(self) -> bool {
        !matches!(
            self,
            DecisionRule::SquareError | DecisionRule::Mismatch | DecisionRule::Decode
        )
    }

    /// True when Phase III decodes regions ([`super::decode`]) instead of
    /// Fig. 7's rules.
    pub fn decodes(self) -> bool {
        matches!(self, DecisionRule::Decode | DecisionRule::AssocDecode)
    }

    /// The same cost without ASSOC_TABLE estimates (for Err. redn.).
    pub fn without_assoc(self) -> DecisionRule {
        match self {
            DecisionRule::Mismatch | DecisionRule::AssocMismatch => DecisionRule::Mismatch,
            DecisionRule::Decode | DecisionRule::AssocDecode => DecisionRule::Decode,
            _ => DecisionRule::SquareError,
        }
    }
}

/// What a decision boundary needs to know besides the region.
pub(crate) struct CostModel<'a> {
    /// d(i, j)² between class-candidate indices.
    pub dist_sq: &'a dyn Fn(ClassId, ClassId) -> f64,
    /// Current ASSOC_TABLE estimates.
    pub assoc: &'a AssocTable,
    /// The reading in use.
    pub rule: DecisionRule,
    /// T1, for [`DecisionRule::AssocThreshold`].
    pub t1: f64,
    /// Fewest counted sites of an observed class before its row's
    /// estimates are used (rows resting on fewer sites count as unknown).
    pub min_support: u64,
}

impl CostModel<'_> {
    /// The plain (ASSOC-free) error of class `x` at a site observed as
    /// `o`: d(o, x)², or [o ≠ x] for the mismatch rules.
    pub fn square(&self, o: ClassId, x: ClassId) -> f64 {
        if o == MISSING || o == x {
            0.0
        } else if matches!(
            self.rule,
            DecisionRule::Mismatch
                | DecisionRule::AssocMismatch
                | DecisionRule::Decode
                | DecisionRule::AssocDecode
        ) {
            1.0
        } else {
            (self.dist_sq)(o, x)
        }
    }

    /// ASSOC-aware error of class `x` at a site observed as `o`.
    pub fn with_assoc(&self, o: ClassId, x: ClassId) -> f64 {
        if o == MISSING || o == x {
            return 0.0;
        }
        let p = if self.assoc.support(o) >= self.min_support {
            self.assoc.p(x, o)
        } else {
            0.0
        };
        match self.rule {
            DecisionRule::SquareError | DecisionRule::Mismatch | DecisionRule::Decode => {
                self.square(o, x)
            }
            DecisionRule::AssocWeighted => (1.0 - p) * self.square(o, x),
            DecisionRule::AssocThreshold => {
                if p >= self.t1 {
                    0.0
                } else {
                    self.square(o, x)
                }
            }
            // Where a space has no decoder (the sphere's fallback), the
            // decode rule cuts regions as assoc-mismatch does.
            DecisionRule::AssocMismatch | DecisionRule::AssocDecode => {
                if p >= self.t1 {
                    1.0 - p
                } else {
                    1.0
                }
            }
        }
    }
}

/// The boundary position minimising Σ_{k<b} cost(o_k, L) + Σ_{k≥b}
/// cost(o_k, R); ties go to the position nearest the middle of the region
/// (then the smaller b), which keeps the result independent of where the
/// circle starts. Returns (b, cost).
pub(crate) fn best_split(
    obs: &[ClassId],
    left: ClassId,
    right: ClassId,
    cost: impl Fn(ClassId, ClassId) -> f64,
) -> (usize, f64) {
    let d = obs.len();
    // c(b) = Σ_{k<b} cost(o_k, L) + (Σ_k cost(o_k, R) − Σ_{k<b} cost(o_k, R)),
    // the prefix sums kept as running totals (accumulated in the same
    // order as stored prefix arrays would be, so the same values) rather
    // than two arrays allocated per boundary.
    let total_r = obs.iter().fold(0.0, |acc, &o| acc + cost(o, right));
    let (mut prefix_l, mut prefix_r) = (0.0, 0.0);
    let mut best = (0usize, f64::INFINITY);
    for b in 0..=d {
        if b > 0 {
            let o = obs[b - 1];
            prefix_l += cost(o, left);
            prefix_r += cost(o, right);
        }
        let c = prefix_l + (total_r - prefix_r);
        let better = c < best.1 - 1e-12
            || ((c - best.1).abs() <= 1e-12 && (2 * b).abs_diff(d) < (2 * best.0).abs_diff(d));
        if better {
            best = (b, c);
        }
    }
    best
}

/// A single decision boundary over `obs` between classes `left` and
/// `right` (Fig. 7, steps a–c). Returns the position b and whether the
/// ASSOC boundary was the one taken.
pub(crate) fn decision_boundary(
    obs: &[ClassId],
    left: ClassId,
    right: ClassId,
    model: &CostModel,
) -> (usize, bool) {
    let (b_sq, _) = best_split(obs, left, right, |o, x| model.square(o, x));
    if !model.rule.uses_assoc() {
        return (b_sq, false);
    }
    let (b_a, e_a) = best_split(obs, left, right, |o, x| model.with_assoc(o, x));
    // Judge both by the ASSOC-aware error; ties keep the square-error one.
    let e_sq_judged: f64 = obs[..b_sq]
        .iter()
        .map(|&o| model.with_assoc(o, left))
        .chain(obs[b_sq..].iter().map(|&o| model.with_assoc(o, right)))
        .sum();
    if e_a < e_sq_judged - 1e-12 {
        (b_a, true)
    } else {
        (b_sq, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::class_id::{c, ids};

    fn unit(a: ClassId, b: ClassId) -> f64 {
        let d = a.get() as f64 - b.get() as f64;
        d * d
    }

    #[test]
    fn split_follows_the_data() {
        // L=0, R=4; observations 0 1 3 4 → boundary between 1 and 3 (b=2).
        let (b, c) = best_split(&ids(&[0, 1, 3, 4]), c(0), c(4), unit);
        assert_eq!(b, 2);
        assert_eq!(c, 2.0);
    }

    #[test]
    fn ties_go_to_the_middle() {
        // All missing: every b costs 0; δ = 4 → b = 2.
        let (b, _) = best_split(&[MISSING; 4], c(0), c(1), |o, x| {
            if o == MISSING {
                0.0
            } else {
                unit(o, x)
            }
        });
        assert_eq!(b, 2);
    }

    #[test]
    fn assoc_moves_the_boundary() {
        // Region between L=0 and R=9, observed 8 8 9 9. Square error puts all
        // sites with R (b=0). If ASSOC says 8 is what 0 looks like
        // (P(0|8) = 1), the ASSOC boundary gives the two 8s to L (b=2).
        let mut assoc = AssocTable::new(10);
        assoc.add(c(8), c(0), 5);
        let d = |a: ClassId, b: ClassId| unit(a, b);
        let model = CostModel {
            dist_sq: &d,
            assoc: &assoc,
            rule: DecisionRule::AssocWeighted,
            t1: 0.5,
            min_support: 1,
        };
        assert_eq!(
            decision_boundary(&ids(&[8, 8, 9, 9]), c(0), c(9), &model),
            (2, true)
        );
        let plain = CostModel {
            rule: DecisionRule::SquareError,
            ..model
        };
        assert_eq!(
            decision_boundary(&ids(&[8, 8, 9, 9]), c(0), c(9), &plain),
            (0, false)
        );
    }
}
