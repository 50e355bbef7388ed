//! Next-view planning (Section V): choose the turntable move that best
//! separates the competing hypotheses.
//!
//! A search tree alternates moves and outcomes. A node is a weighted set of
//! hypotheses (object, start step); a move m sends each to the class its
//! object shows at step start + δ + m, and the outcomes of the move are the
//! groups of hypotheses predicting the same class (the knowledge base's
//! noise-free prediction; the noise enters only through the ASSOC-based
//! update after the real view). A node's value is the expected number of
//! further views to a decision: each move costs one view, an outcome where
//! one object reaches the threshold costs nothing more, and an undecided
//! leaf (at the depth limit or pruned) costs its object entropy in bits.
//! The planner picks the move of least value, ties broken by the expected
//! number of surviving hypotheses and then by the smaller move, so plans
//! are deterministic.
//!
//! Pruning: only hypotheses within a factor `plan_ratio` of the most
//! probable one take part; a node where one object already reaches the
//! decision threshold, or an outcome of probability below `min_branch`, is
//! not expanded; below the root only the `beam` best moves by their
//! one-step value are expanded further. Every outcome node generated counts
//! as one search tree node (plus one for the root of each plan).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::knowledge::KnowledgeBase;
use crate::error::{Error, Result};

/// Default most views in one recognition: a budget, not part of the
/// decision (the paper stops at its threshold and names no budget). 12:
/// on the tuning seed 1000 (Model Base I, 100 trials,
/// `scripts/tune-max-views.sh 100 1000 12`) the smallest budget that cuts
/// off at most 1 % of the
/// trials of either knowledge base; at the former 6 it cut off 13 % of the
/// AAG's, which decides more slowly than raw and wrongly half as often
/// (docs/tables.md, "Table IV").
pub const DEFAULT_MAX_VIEWS: usize = 12;

/// Parameters of recognition and of the next-view planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// The decision threshold: recognition stops when one object's
    /// probability reaches it (the paper's "predetermined threshold").
    pub threshold: f64,
    /// Most views (images processed) in one recognition.
    pub max_views: usize,
    /// Depth of the search tree in moves (1 = greedy one-step look-ahead).
    pub depth: usize,
    /// Moves expanded further at each level below the root's one-step
    /// evaluation (beam width).
    pub beam: usize,
    /// Candidate moves per turn: moves are the multiples of
    /// ⌈steps / moves_per_turn⌉ below one turn.
    pub moves_per_turn: usize,
    /// Hypotheses with probability below `plan_ratio` × the largest take
    /// no part in planning.
    pub plan_ratio: f64,
    /// Outcomes less probable than this are not expanded.
    pub min_branch: f64,
    /// Predict a move's outcomes by the model base's raw labels (what the
    /// detector observed there) instead of the knowledge base's labels (an
    /// AAG's cleaned ones); the same for a raw knowledge base.
    pub predict_raw: bool,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            threshold: 0.95,
            max_views: DEFAULT_MAX_VIEWS,
            depth: 2,
            beam: 3,
            moves_per_turn: 40,
            plan_ratio: 1e-3,
            min_branch: 0.02,
            predict_raw: false,
        }
    }
}

impl PlannerConfig {
    /// Rejects values outside their meaning.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, reason: String| Err(Error::Config { name, reason });
        if !(self.threshold > 0.0 && self.threshold <= 1.0) {
            return bad(
                "threshold",
                format!("{} is outside 0 < T ≤ 1", self.threshold),
            );
        }
        if self.max_views == 0 {
            return bad("max_views", "at least one view is needed".into());
        }
        if self.depth == 0 || self.depth > 4 {
            return bad("depth", format!("{} is outside 1..=4", self.depth));
        }
        if self.beam == 0 {
            return bad("beam", "the beam must hold at least one move".into());
        }
        if self.moves_per_turn == 0 {
            return bad("moves_per_turn", "at least one move is needed".into());
        }
        if !(self.plan_ratio >= 0.0 && self.plan_ratio < 1.0) {
            return bad(
                "plan_ratio",
                format!("{} is outside 0 ≤ r < 1", self.plan_ratio),
            );
        }
        if !(self.min_branch >= 0.0 && self.min_branch < 1.0) {
            return bad(
                "min_branch",
                format!("{} is outside 0 ≤ p < 1", self.min_branch),
            );
        }
        Ok(())
    }

    /// The candidate moves (in steps) for a turntable of `steps` steps.
    pub fn moves(&self, steps: usize) -> Vec<usize> {
        let stride = steps.div_ceil(self.moves_per_turn).max(1);
        (1..)
            .map(|k| k * stride)
            .take_while(|&m| m < steps)
            .collect()
    }
}

/// The planner's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    /// The move to make, in turntable steps (forward).
    pub step: usize,
    /// Expected number of further views to a decision, by the search.
    pub expected_cost: f64,
    /// Expected number of hypotheses that survive its first outcome.
    pub expected_hypotheses: f64,
    /// Search tree nodes generated.
    pub nodes: usize,
}

/// A hypothesis in the tree: object, start step, weight.
#[derive(Debug, Clone, Copy)]
struct H {
    o: usize,
    s: usize,
    w: f64,
}

fn object_entropy(set: &[H], objects: usize) -> (f64, f64) {
    let mut p = vec![0.0; objects];
    let mut t = 0.0;
    for h in set {
        p[h.o] += h.w;
        t += h.w;
    }
    if t <= 0.0 {
        return (0.0, 0.0);
    }
    let mut e = 0.0;
    let mut best: f64 = 0.0;
    for x in p {
        let q = x / t;
        best = best.max(q);
        if q > 0.0 {
            e -= q * q.log2();
        }
    }
    (e.max(0.0), best)
}

/// The outcomes of move `m` from offset `delta`: (probability, hypotheses).
/// `raw`: predict by the model base's raw labels instead of the knowledge
/// base's labels.
fn partition(kb: &KnowledgeBase, set: &[H], at: usize, raw: bool) -> Vec<(f64, Vec<H>)> {
    let mut groups: BTreeMap<Option<u32>, (f64, Vec<H>)> = BTreeMap::new();
    for h in set {
        let c = if raw {
            kb.objects[h.o].raw[(h.s + at) % kb.steps]
        } else {
            kb.label(h.o, h.s + at)
        };
        let g = groups.entry(c).or_insert((0.0, Vec::new()));
        g.0 += h.w;
        g.1.push(*h);
    }
    let t: f64 = groups.values().map(|g| g.0).sum();
    groups
        .into_values()
        .map(|(w, v)| (if t > 0.0 { w / t } else { 0.0 }, v))
        .collect()
}

struct Search<'a> {
    kb: &'a KnowledgeBase,
    cfg: &'a PlannerConfig,
    moves: Vec<usize>,
    /// Turntable positions (offsets mod steps) already seen; moves landing
    /// there are not candidates.
    visited: &'a [usize],
    nodes: usize,
}

/// One move scored: (value, expected hypotheses, move).
type Scored = (f64, f64, usize);

fn cmp_scored(a: &Scored, b: &Scored) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0)
        .then(a.1.total_cmp(&b.1))
        .then(a.2.cmp(&b.2))
}

impl Search<'_> {
    /// Cost of an outcome node without looking further: 0 when one object
    /// reaches the threshold (recognition stops there), else its object
    /// entropy in bits (a lower estimate of the views still needed).
    fn leaf_cost(&self, sub: &[H]) -> (f64, bool) {
        let (e, top) = object_entropy(sub, self.kb.objects.len());
        if top >= self.cfg.threshold {
            (0.0, true)
        } else {
            (e, false)
        }
    }

    /// The best move from `set` at offset `delta`, looking `depth` moves
    /// ahead: (expected cost in views, expected surviving hypotheses, move).
    fn best(&mut self, set: &[H], delta: usize, depth: usize) -> Option<Scored> {
        let mut scored: Vec<Scored> = Vec::with_capacity(self.moves.len());
        let n = self.kb.steps;
        let fresh: Vec<usize> = self
            .moves
            .iter()
            .copied()
            .filter(|&m| !self.visited.contains(&((delta + m) % n)))
            .collect();
        let moves = if fresh.is_empty() {
            self.moves.clone()
        } else {
            fresh
        };
        for &m in &moves {
            let parts = partition(self.kb, set, delta + m, self.cfg.predict_raw);
            self.nodes += parts.len();
            let (mut c, mut k) = (1.0, 0.0);
            for (p, sub) in &parts {
                c += p * self.leaf_cost(sub).0;
                k += p * sub.len() as f64;
            }
            scored.push((c, k, m));
        }
        scored.sort_by(cmp_scored);
        let first = *scored.first()?;
        if depth <= 1 {
            return Some(first);
        }
        let mut best: Option<Scored> = None;
        for &(_, k, m) in scored.iter().take(self.cfg.beam) {
            let mut c = 1.0;
            for (p, sub) in partition(self.kb, set, delta + m, self.cfg.predict_raw) {
                let (leaf, decided) = self.leaf_cost(&sub);
                let child = if decided || p < self.cfg.min_branch || sub.len() < 2 {
                    leaf
                } else {
                    self.best(&sub, delta + m, depth - 1)
                        .map(|s| s.0)
                        .unwrap_or(leaf)
                };
                c += p * child;
            }
            let cand = (c, k, m);
            if best.is_none_or(|b| cmp_scored(&cand, &b).is_lt()) {
                best = Some(cand);
            }
        }
        best
    }
}

/// Plans the next move from the hypothesis probabilities `p` (index
/// `object · steps + start`, as [`super::Posterior::probabilities`]) after
/// moves summing to `delta`. `None` when the knowledge base has no move
/// (one step per turn).
pub fn plan(kb: &KnowledgeBase, p: &[f64], delta: usize, cfg: &PlannerConfig) -> Option<Plan> {
    plan_avoiding(kb, p, delta, &[], cfg)
}

/// [`plan`], with moves that land on a turntable position in `visited`
/// (offsets mod steps, the views already taken) left out, unless no other
/// move is left. A view of the same step again is rendered with new noise,
/// but the detector's errors are largely systematic (the same view is
/// misread the same way), so it would repeat the evidence rather than add
/// to it while Bayes' rule counts it as independent: without this rule the
/// planner went back and forth between two steps (moves 5, 195, 5, …) on
/// Model Base I.
pub fn plan_avoiding(
    kb: &KnowledgeBase,
    p: &[f64],
    delta: usize,
    visited: &[usize],
    cfg: &PlannerConfig,
) -> Option<Plan> {
    let n = kb.steps;
    let max = p.iter().copied().fold(0.0, f64::max);
    let set: Vec<H> = p
        .iter()
        .enumerate()
        .filter(|&(_, &w)| w > 0.0 && w >= cfg.plan_ratio * max)
        .map(|(i, &w)| H {
            o: i / n,
            s: i % n,
            w,
        })
        .collect();
    let mut search = Search {
        kb,
        cfg,
        moves: cfg.moves(n),
        visited,
        nodes: 1,
    };
    let (e, k, m) = search.best(&set, delta, cfg.depth)?;
    Some(Plan {
        step: m,
        expected_cost: e,
        expected_hypotheses: k,
        nodes: search.nodes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::labels::FeatureVector;
    use crate::recognize::knowledge::KnowledgeKind;

    fn v(x: u32) -> FeatureVector {
        FeatureVector(vec![x])
    }

    #[test]
    fn candidate_moves_are_multiples_of_the_stride() {
        let cfg = PlannerConfig {
            moves_per_turn: 4,
            ..PlannerConfig::default()
        };
        assert_eq!(cfg.moves(10), vec![3, 6, 9]);
        assert_eq!(cfg.moves(4), vec![1, 2, 3]);
        assert!(cfg.moves(1).is_empty());
    }

    /// A = 0 0 1 1, B = 0 0 2 2 (identity ASSOC) and the posterior after a
    /// first view ⟨0⟩: (A,0) (A,1) (B,0) (B,1) at ¼ each.
    fn a_and_b_after_a_first_view() -> (KnowledgeBase, [f64; 8]) {
        let kb = KnowledgeBase::from_labels(
            KnowledgeKind::Aag,
            vec![v(0), v(1), v(2)],
            &[("A", vec![0, 0, 1, 1]), ("B", vec![0, 0, 2, 2])],
            &[vec![1, 0, 0], vec![0, 1, 0], vec![0, 0, 1]],
        )
        .unwrap();
        (kb, [0.25, 0.25, 0.0, 0.0, 0.25, 0.25, 0.0, 0.0])
    }

    #[test]
    fn the_move_that_separates_is_chosen() {
        // Two objects over 4 steps; both show ⟨0⟩ at steps 0 and 1. After a
        // first view ⟨0⟩ the live hypotheses are (A,0) (A,1) (B,0) (B,1).
        // A = 0 0 1 1, B = 0 0 2 2. Move 1: (A,0)→0 (A,1)→1 (B,0)→0 (B,1)→2,
        // outcomes {A0,B0} (p ½, 1 bit), {A1}, {B1} → 0.5 bits. Move 2:
        // A→1,1 and B→2,2 → two pure outcomes, 0 bits. Move 3: A0→1, A1→0,
        // B0→2, B1→0 → {A1,B1} ½ → 0.5 bits. A move costs one view and an
        // undecided outcome its entropy: costs 1.5, 1, 1.5 → move 2.
        let (kb, p) = a_and_b_after_a_first_view();
        let cfg = PlannerConfig {
            depth: 1,
            ..PlannerConfig::default()
        };
        let plan = plan(&kb, &p, 0, &cfg).unwrap();
        assert_eq!(plan.step, 2);
        assert_eq!(plan.expected_cost, 1.0);
        // Root + outcomes of moves 1, 2, 3: 1 + 3 + 2 + 3.
        assert_eq!(plan.nodes, 9);
    }

    #[test]
    fn a_visited_position_is_not_planned_again() {
        // The model base of `the_move_that_separates_is_chosen`, with the
        // position after move 2 already seen: move 2 is no candidate. Moves
        // 1 and 3 both cost 1.5 and leave 2·½ + 1·¼ + 1·¼ = 1.5 expected
        // hypotheses, so the smaller move, 1, wins. Nodes: root + 3 + 3.
        let (kb, p) = a_and_b_after_a_first_view();
        let cfg = PlannerConfig {
            depth: 1,
            ..PlannerConfig::default()
        };
        let plan = plan_avoiding(&kb, &p, 0, &[0, 2], &cfg).unwrap();
        assert_eq!(plan.step, 1);
        assert_eq!(plan.expected_cost, 1.5);
        assert_eq!(plan.expected_hypotheses, 1.5);
        assert_eq!(plan.nodes, 7);
        // With every position seen, all moves are candidates again.
        let plan = plan_avoiding(&kb, &p, 0, &[0, 1, 2, 3], &cfg).unwrap();
        assert_eq!(plan.step, 2);
    }
}
