//! Phase III as decoding: the ASSOC_TABLE as an observation model
//! (issue #15; a documented extension beyond the paper, docs/algorithm.md).
//!
//! The paper's Fig. 7 votes inside an error region (histogram rules,
//! decision boundaries). Here a region between its left anchor (class L)
//! and its right anchor (class R) is instead *decoded*: the labelling
//! x_0 … x_{δ−1} over the model base's valid class-candidates minimising
//!
//! Σ_k −ln P(o_k | x_k) + λ_d · (number of class changes, the step into R
//! included)
//!
//! subject to every aspect the region creates lasting at least Θmin sites
//! (a semi-Markov constraint: a new class entered inside the region must
//! hold for Θmin sites before the next change; the run continuing L or
//! running into R may be shorter, it joins its anchor). The emissions
//! P(observed | actual) come from the ASSOC_TABLE's columns with additive
//! smoothing ([`ASSOC_SMOOTHING`]), so a class that the detector
//! *systematically* reports as another (ASSOC[b][a] large) is explained
//! away as a: the observation b costs little under actual class a.
//!
//! The pass without ASSOC (for Err. redn.) decodes with the same units but
//! an uninformative confusion: P(o | x) = 1 − ε for o = x and ε/(N − 1)
//! otherwise, ε the table's overall off-diagonal mass.
//!
//! Dynamic programming over (class, age) with the age capped at Θmin:
//! O(δ · K · Θmin) for K classes; hand-written (an HMM crate would not
//! carry the minimum extent or the fixed ends).

use std::collections::{BTreeMap, BTreeSet};

use super::assoc::AssocTable;
use super::{ClassId, MISSING};
use crate::labels::ClassCandidate;

/// Additive (Lidstone) smoothing α of the ASSOC_TABLE columns:
/// P(o | x) = (ASSOC[o][x] + α) / (Σ_o' ASSOC[o'][x] + α·N_C). Not in the
/// paper (which has no observation model); 0.5 is Jeffreys' prior.
pub const ASSOC_SMOOTHING: f64 = 0.5;

/// Smallest off-diagonal mass ε of the ASSOC-free emissions (keeps −ln ε
/// finite when the table has no off-diagonal count).
pub const MIN_PLAIN_ERROR: f64 = 1e-3;

/// Default transition penalty λ_d of the decoder (−ln units; not in the
/// paper). Chosen on the tuning seeds (docs/tables.md, `tuning.json`).
pub const DEFAULT_DECODE_PENALTY: f64 = 4.0;

/// Emission costs −ln P(o | x) for every observed class o and state x.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoder {
    /// The states: valid class-candidate indices, ascending.
    states: Vec<ClassId>,
    /// Number of class-candidates N_C (rows of `cost`).
    n_obs: usize,
    /// `cost[o * K + k]` = −ln P(o | states[k]).
    cost: Vec<f64>,
    /// λ_d.
    penalty: f64,
    /// Θmin: the shortest aspect the decoder may create.
    min_extent: usize,
}

impl Decoder {
    /// Emissions from the ASSOC_TABLE's columns, smoothed by `alpha`.
    pub fn from_assoc(
        assoc: &AssocTable,
        states: &[ClassId],
        alpha: f64,
        penalty: f64,
        min_extent: usize,
    ) -> Self {
        let n = assoc.len();
        let mut col = vec![0.0f64; n];
        for (_, a, c) in assoc.entries() {
            col[a.index()] += c as f64;
        }
        let k = states.len();
        let mut cost = vec![0.0; n * k];
        for o in 0..n {
            for (j, &x) in states.iter().enumerate() {
                let num = assoc.count(ClassId::new(o as u32), x) as f64 + alpha;
                let den = col[x.index()] + alpha * n as f64;
                cost[o * k + j] = -(num / den).ln();
            }
        }
        Decoder {
            states: states.to_vec(),
            n_obs: n,
            cost,
            penalty,
            min_extent: min_extent.max(1),
        }
    }

    /// Emissions factorised per feature: P(o | x) = Π_f P_f(o_f | x_f), each
    /// P_f from the ASSOC_TABLE's counts pooled over the classes with those
    /// feature values and smoothed by `alpha` over the values feature f
    /// takes in `classes`. A systematic error of one feature (a circle
    /// missed) is then learned once for every class that has it.
    pub fn from_assoc_factorised(
        assoc: &AssocTable,
        classes: &[ClassCandidate],
        states: &[ClassId],
        alpha: f64,
        penalty: f64,
        min_extent: usize,
    ) -> Self {
        let n = assoc.len();
        let nf = classes.first().map_or(0, |c| c.0.len());
        // Per feature: counts[(observed value, actual value)], column totals
        // by actual value, and the number of distinct values.
        let mut pair: Vec<BTreeMap<(u32, u32), f64>> = vec![BTreeMap::new(); nf];
        let mut col: Vec<BTreeMap<u32, f64>> = vec![BTreeMap::new(); nf];
        let mut values: Vec<BTreeSet<u32>> = vec![BTreeSet::new(); nf];
        for c in classes {
            for (f, &v) in c.0.iter().enumerate().take(nf) {
                values[f].insert(v);
            }
        }
        for (o, a, c) in assoc.entries() {
            let (ov, av) = (&classes[o.index()].0, &classes[a.index()].0);
            for f in 0..nf.min(ov.len()).min(av.len()) {
                *pair[f].entry((ov[f], av[f])).or_insert(0.0) += c as f64;
                *col[f].entry(av[f]).or_insert(0.0) += c as f64;
            }
        }
        let k = states.len();
        let mut cost = vec![0.0; n * k];
        for o in 0..n {
            for (j, &x) in states.iter().enumerate() {
                let (ov, xv) = (&classes[o].0, &classes[x.index()].0);
                let mut c = 0.0;
                for f in 0..nf.min(ov.len()).min(xv.len()) {
                    let num = pair[f].get(&(ov[f], xv[f])).copied().unwrap_or(0.0) + alpha;
                    let den =
                        col[f].get(&xv[f]).copied().unwrap_or(0.0) + alpha * values[f].len() as f64;
                    c -= (num / den).ln();
                }
                cost[o * k + j] = c;
            }
        }
        Decoder {
            states: states.to_vec(),
            n_obs: n,
            cost,
            penalty,
            min_extent: min_extent.max(1),
        }
    }

    /// The ASSOC-free emissions in the same units: 1 − ε on the diagonal,
    /// ε/(N − 1) elsewhere, ε the table's off-diagonal mass (at least
    /// [`MIN_PLAIN_ERROR`]).
    pub fn plain(assoc: &AssocTable, states: &[ClassId], penalty: f64, min_extent: usize) -> Self {
        let n = assoc.len();
        let (mut diag, mut total) = (0u64, 0u64);
        for (o, a, c) in assoc.entries() {
            total += c;
            if o == a {
                diag += c;
            }
        }
        let eps = if total == 0 {
            MIN_PLAIN_ERROR
        } else {
            (1.0 - diag as f64 / total as f64).clamp(MIN_PLAIN_ERROR, 1.0 - MIN_PLAIN_ERROR)
        };
        let off = eps / (n.max(2) - 1) as f64;
        let k = states.len();
        let mut cost = vec![0.0; n * k];
        for o in 0..n {
            for (j, &x) in states.iter().enumerate() {
                cost[o * k + j] = if o == x.index() {
                    -(1.0 - eps).ln()
                } else {
                    -off.ln()
                };
            }
        }
        Decoder {
            states: states.to_vec(),
            n_obs: n,
            cost,
            penalty,
            min_extent: min_extent.max(1),
        }
    }

    /// The states (valid classes), ascending.
    pub fn states(&self) -> &[ClassId] {
        &self.states
    }

    /// −ln P(o | states[k]); 0 for a missing view or an unknown class.
    fn emit(&self, o: ClassId, k: usize) -> f64 {
        if o == MISSING || o.index() >= self.n_obs {
            0.0
        } else {
            self.cost[o.index() * self.states.len() + k]
        }
    }

    /// Decodes a region observed as `obs` between a left anchor of class
    /// `left` and a right one of class `right` (both are added to the
    /// states when they are not valid classes). Returns one class per
    /// site. Ties prefer staying in a class, then the smaller class index,
    /// so the result does not depend on where the circle starts.
    pub(crate) fn decode(&self, obs: &[ClassId], left: ClassId, right: ClassId) -> Vec<ClassId> {
        let d = obs.len();
        if d == 0 {
            return Vec::new();
        }
        let states = self.with_anchors(left, right);
        // Index into self.states, or None for an extra anchor class
        // (emission: mismatch under the worst known cost).
        let base: Vec<Option<usize>> = states
            .iter()
            .map(|c| self.states.binary_search(c).ok())
            .collect();
        let worst = self.cost.iter().copied().fold(0.0f64, f64::max);
        let emit = |o: ClassId, k: usize| -> f64 {
            match base[k] {
                Some(j) => self.emit(o, j),
                None if o == MISSING || o == states[k] => 0.0,
                None => worst,
            }
        };
        let li = states.iter().position(|&c| c == left);
        let ri = states.iter().position(|&c| c == right);
        let lattice = Lattice {
            k: states.len(),
            m: self.min_extent,
            penalty: self.penalty,
        };
        let (cost, back) = lattice.forward(obs, &emit, li);
        match lattice.best_end(&cost, ri) {
            Some(end) => lattice.trace_back(&back, end, d, &states),
            // No labelling satisfies the minimum extent (a region shorter
            // than Θmin between different anchors): the best single change
            // point between L and R.
            None => split_lr(obs, left, right, &emit, li, ri),
        }
    }

    /// The states with the anchor classes `left` and `right` added (in
    /// order) when they are not states already.
    fn with_anchors(&self, left: ClassId, right: ClassId) -> Vec<ClassId> {
        let mut states = self.states.clone();
        for c in [left, right] {
            if c != MISSING {
                if let Err(pos) = states.binary_search(&c) {
                    states.insert(pos, c);
                }
            }
        }
        states
    }
}

/// Upper bound on the passes of the graph decoder's minimum-extent step
/// (each pass only merges pieces, so a few passes settle it).
const MAX_EXTENT_PASSES: usize = 8;

impl Decoder {
    /// Decodes a region of a site graph (the sphere's, issue #15 item 3):
    /// the labelling of its sites over the states and the classes around
    /// it minimising
    ///
    /// Σ_s −ln P(o_s | x_s) + λ_d · (number of region edges and border
    /// edges whose two ends differ)
    ///
    /// by alpha-expansion ([`crate::baseline::sphere::expansion`]), the
    /// border edges' fixed ends entering as unary terms. `obs[i]` is the
    /// raw class of the region's i-th site, `inner[i]` its neighbours
    /// inside the region (positions into `obs`) and `outer[i]` the classes
    /// of its neighbours outside (the anchors; [`MISSING`] ignored). The
    /// minimum extent Θmin then holds as on the circle where a labelling
    /// allows it: a piece of a class that touches no anchor of that class
    /// and has fewer than Θmin sites takes the adjacent class that costs
    /// least (its emissions plus the edges it then cuts).
    pub(crate) fn decode_graph(
        &self,
        obs: &[ClassId],
        inner: &[Vec<u32>],
        outer: &[Vec<ClassId>],
    ) -> Vec<ClassId> {
        let n = obs.len();
        if n == 0 {
            return Vec::new();
        }
        let mut labels = self.states.clone();
        for &c in outer.iter().flatten() {
            if c != MISSING {
                if let Err(pos) = labels.binary_search(&c) {
                    labels.insert(pos, c);
                }
            }
        }
        let k = labels.len();
        if k == 0 {
            // No state and no anchor (a region with no valid class around
            // it): nothing to decode into; the raw classes stay.
            return obs.to_vec();
        }
        let base: Vec<Option<usize>> = labels
            .iter()
            .map(|c| self.states.binary_search(c).ok())
            .collect();
        let worst = self.cost.iter().copied().fold(0.0f64, f64::max);
        let mut unary = vec![0.0; n * k];
        for i in 0..n {
            for (l, &c) in labels.iter().enumerate() {
                let e = match base[l] {
                    Some(j) => self.emit(obs[i], j),
                    None if obs[i] == MISSING || obs[i] == c => 0.0,
                    None => worst,
                };
                let cut = outer[i].iter().filter(|&&b| b != MISSING && b != c).count();
                unary[i * k + l] = e + self.penalty * cut as f64;
            }
        }
        // Start: each site's cheapest label alone (ties: the smaller).
        let start: Vec<usize> = (0..n)
            .map(|i| {
                (0..k).fold(0, |b, l| {
                    if unary[i * k + l] < unary[i * k + b] - 1e-12 {
                        l
                    } else {
                        b
                    }
                })
            })
            .collect();
        let nb: Vec<&[u32]> = inner.iter().map(Vec::as_slice).collect();
        let mut x = crate::baseline::sphere::expansion(&unary, k, &nb, self.penalty, start);
        let anchor_of = |i: usize, l: usize| outer[i].contains(&labels[l]);
        for _ in 0..MAX_EXTENT_PASSES {
            let mut changed = false;
            for piece in graph_pieces(&x, &nb) {
                let l = x[piece[0]];
                if piece.len() >= self.min_extent || piece.iter().any(|&i| anchor_of(i, l)) {
                    continue;
                }
                // The adjacent classes (inside the region or anchors).
                let mut adj: Vec<usize> = Vec::new();
                for &i in &piece {
                    adj.extend(nb[i].iter().map(|&t| x[t as usize]).filter(|&m| m != l));
                    adj.extend(
                        outer[i]
                            .iter()
                            .filter_map(|c| labels.binary_search(c).ok())
                            .filter(|&m| m != l),
                    );
                }
                adj.sort_unstable();
                adj.dedup();
                let cost = |m: usize| -> f64 {
                    piece
                        .iter()
                        .map(|&i| {
                            let cut = nb[i]
                                .iter()
                                .filter(|&&t| x[t as usize] != l && x[t as usize] != m)
                                .count();
                            unary[i * k + m] + self.penalty * cut as f64
                        })
                        .sum()
                };
                let best = adj.iter().copied().fold(None::<(usize, f64)>, |b, m| {
                    let c = cost(m);
                    match b {
                        Some((_, bc)) if bc <= c + 1e-12 => b,
                        _ => Some((m, c)),
                    }
                });
                if let Some((m, _)) = best {
                    for &i in &piece {
                        x[i] = m;
                    }
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        x.into_iter().map(|l| labels[l]).collect()
    }
}

/// The connected pieces of equal label of `x` over the graph `nb`
/// (positions, each piece in discovery order, pieces by first position).
fn graph_pieces(x: &[usize], nb: &[&[u32]]) -> Vec<Vec<usize>> {
    let n = x.len();
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    for s in 0..n {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        let mut piece = vec![s];
        let mut head = 0;
        while head < piece.len() {
            let i = piece[head];
            head += 1;
            for &t in nb[i] {
                let t = t as usize;
                if t < n && !seen[t] && x[t] == x[s] {
                    seen[t] = true;
                    piece.push(t);
                }
            }
        }
        out.push(piece);
    }
    out
}

/// The decoder's dynamic programme over one region: state s = class · m +
/// (age − 1), the age capped at m = Θmin. The left anchor's run counts as
/// full (age m): it may continue or change.
struct Lattice {
    /// K: the number of classes (the states with the anchors).
    k: usize,
    /// m = Θmin.
    m: usize,
    /// λ_d.
    penalty: f64,
}

impl Lattice {
    /// The Viterbi forward pass over `obs`: the cost of the best path into
    /// each state after the last site, and the back pointers (`back[t · n
    /// + s]`, the state at site t − 1 of the best path into s at t).
    fn forward(
        &self,
        obs: &[ClassId],
        emit: &impl Fn(ClassId, usize) -> f64,
        li: Option<usize>,
    ) -> (Vec<f64>, Vec<u32>) {
        let (k, m, d) = (self.k, self.m, obs.len());
        let n = k * m;
        let inf = f64::INFINITY;
        let mut cost = vec![inf; n];
        let mut back: Vec<u32> = vec![u32::MAX; d * n];
        // Site 0: continue L (age m) or change into class c (age 1).
        for c in 0..k {
            let e = emit(obs[0], c);
            if Some(c) == li {
                cost[c * m + m - 1] = e;
            } else {
                cost[c * m] = self.penalty + e;
            }
        }
        let mut next = vec![inf; n];
        for t in 1..d {
            next.fill(inf);
            let row = &mut back[t * n..(t + 1) * n];
            self.step(&cost, &mut next, row, |c| emit(obs[t], c));
            std::mem::swap(&mut cost, &mut next);
        }
        (cost, back)
    }

    /// One site of the forward pass: `next` (all ∞ on entry) and the back
    /// pointers `row` from `cost`, with `emit(c)` the emission of class c
    /// at this site.
    fn step(&self, cost: &[f64], next: &mut [f64], row: &mut [u32], emit: impl Fn(usize) -> f64) {
        let (k, m) = (self.k, self.m);
        let inf = f64::INFINITY;
        // Best and second-best full-age states, for changes.
        let (mut b1, mut b1c, mut b2) = (inf, usize::MAX, inf);
        for c in 0..k {
            let v = cost[c * m + m - 1];
            if v < b1 {
                b2 = b1;
                b1 = v;
                b1c = c;
            } else if v < b2 {
                b2 = v;
            }
        }
        for c in 0..k {
            let e = emit(c);
            // Stay: age a → a + 1 (capped).
            for a in 0..m {
                let from = c * m + a;
                if cost[from] == inf {
                    continue;
                }
                let to = c * m + (a + 1).min(m - 1);
                let v = cost[from] + e;
                if v < next[to] {
                    next[to] = v;
                    row[to] = from as u32;
                }
            }
            // Change into c from the best other full-age class.
            let (prev, pc) = if b1c != c {
                (b1, b1c)
            } else {
                // second best; find its class
                let pc = (0..k)
                    .filter(|&x| x != c && cost[x * m + m - 1] == b2)
                    .min()
                    .unwrap_or(usize::MAX);
                (b2, pc)
            };
            if pc != usize::MAX && prev < inf {
                let v = prev + self.penalty + e;
                let to = c * m;
                // Strictly better only: ties prefer staying.
                if v < next[to] - 1e-12 {
                    next[to] = v;
                    row[to] = (pc * m + m - 1) as u32;
                }
            }
        }
    }

    /// End: run into R (class index `ri`, any age) or change into R from
    /// a full-age run. The best final state, `None` when no path reaches
    /// R.
    fn best_end(&self, cost: &[f64], ri: Option<usize>) -> Option<usize> {
        let m = self.m;
        let inf = f64::INFINITY;
        let mut best = (inf, usize::MAX);
        for (s, &v) in cost.iter().enumerate() {
            let c = s / m;
            let a = s % m;
            let total = if Some(c) == ri {
                v
            } else if a == m - 1 {
                v + self.penalty
            } else {
                inf
            };
            if total < best.0 - 1e-12 {
                best = (total, s);
            }
        }
        (best.1 != usize::MAX).then_some(best.1)
    }

    /// The classes along the best path of `d` sites ending in state `end`.
    fn trace_back(&self, back: &[u32], end: usize, d: usize, states: &[ClassId]) -> Vec<ClassId> {
        let (m, n) = (self.m, self.k * self.m);
        let mut out = vec![ClassId::default(); d];
        let mut s = end;
        for t in (0..d).rev() {
            out[t] = states[s / m];
            if t > 0 {
                s = back[t * n + s] as usize;
            }
        }
        out
    }
}

/// One change point between L and R (sites before it take L), by the
/// emissions; ties go to the middle.
fn split_lr(
    obs: &[ClassId],
    left: ClassId,
    right: ClassId,
    emit: &dyn Fn(ClassId, usize) -> f64,
    li: Option<usize>,
    ri: Option<usize>,
) -> Vec<ClassId> {
    let cost = |o: ClassId, x: ClassId| -> f64 {
        let k = if x == left { li } else { ri };
        k.map_or(0.0, |k| emit(o, k))
    };
    let (b, _) = super::boundary::best_split(obs, left, right, cost);
    let mut out = vec![right; obs.len()];
    out[..b].fill(left);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::class_id::{c, ids};
    use proptest::prelude::*;

    /// [`Decoder::decode`] over plain numbers.
    trait DecodeNumbers {
        fn decode_n(&self, obs: &[u32], left: u32, right: u32) -> Vec<u32>;
    }

    impl DecodeNumbers for Decoder {
        fn decode_n(&self, obs: &[u32], left: u32, right: u32) -> Vec<u32> {
            self.decode(&ids(obs), c(left), c(right))
                .iter()
                .map(|x| x.get())
                .collect()
        }
    }

    /// A table where the detector reads class 0 correctly `right` times
    /// and as class 1 `wrong` times; class 1 and 2 are read correctly.
    fn table(right: u64, wrong: u64) -> AssocTable {
        let mut t = AssocTable::new(3);
        t.add(c(0), c(0), right);
        t.add(c(1), c(0), wrong);
        t.add(c(1), c(1), 100);
        t.add(c(2), c(2), 100);
        t
    }

    #[test]
    fn a_systematic_error_is_explained_away() {
        // Class 0 is read as 1 four times in ten. A region between two
        // anchors of class 0 observed 1 1 1 1 1 1 0 1: the ASSOC decoder
        // keeps 0 (1 is what 0 often looks like), the plain decoder with
        // the same penalty creates an aspect of 1.
        let t = table(60, 40);
        let states = [0, 1, 2];
        let obs = [1, 1, 1, 1, 1, 1, 0, 1];
        let dec = Decoder::from_assoc(&t, &ids(&states), ASSOC_SMOOTHING, 3.0, 2);
        assert_eq!(dec.decode_n(&obs, 0, 0), vec![0; 8]);
        let plain = Decoder::plain(&t, &ids(&states), 3.0, 2);
        assert_ne!(plain.decode_n(&obs, 0, 0), vec![0; 8]);
    }

    #[test]
    fn a_real_aspect_is_kept() {
        // Class 2 is never confused: eight 2s between anchors of 0 are an
        // aspect of 2 for either decoder.
        let t = table(60, 40);
        let obs = [2; 8];
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 1.0, 2);
        assert_eq!(dec.decode_n(&obs, 0, 0), vec![2; 8]);
    }

    #[test]
    fn the_minimum_extent_is_respected() {
        // A single 2 inside 0s: with Θmin = 3 it may not become an aspect
        // of its own, whatever its emission.
        let t = table(60, 0);
        let obs = [0, 0, 2, 0, 0];
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 0.01, 3);
        assert_eq!(dec.decode_n(&obs, 0, 0), vec![0; 5]);
        // With Θmin = 1 and a tiny penalty it may.
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 0.01, 1);
        assert_eq!(dec.decode_n(&obs, 0, 0), vec![0, 0, 2, 0, 0]);
    }

    #[test]
    fn the_change_from_left_to_right_follows_the_data() {
        let t = table(100, 0);
        let obs = [0, 0, 0, 2, 2];
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 2.0, 3);
        assert_eq!(dec.decode_n(&obs, 0, 2), vec![0, 0, 0, 2, 2]);
        // Missing views cost nothing; the change still happens once.
        let obs = [0, MISSING.get(), MISSING.get(), 2, 2];
        let out = dec.decode_n(&obs, 0, 2);
        assert_eq!(out[0], 0);
        assert_eq!(out[4], 2);
        assert_eq!(out.windows(2).filter(|w| w[0] != w[1]).count(), 1);
    }

    #[test]
    fn anchors_outside_the_states_are_allowed() {
        let t = table(100, 0);
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1]), ASSOC_SMOOTHING, 2.0, 2);
        let out = dec.decode_n(&[2, 2, 2], 0, 2);
        assert_eq!(out, vec![2, 2, 2]);
    }

    /// A path of `n` region sites (each joined to the next), the two ends
    /// touching anchors of classes `left` and `right`.
    fn path(n: usize, left: u32, right: u32) -> (Vec<Vec<u32>>, Vec<Vec<ClassId>>) {
        let inner = (0..n)
            .map(|i| {
                let mut v = Vec::new();
                if i > 0 {
                    v.push(i as u32 - 1);
                }
                if i + 1 < n {
                    v.push(i as u32 + 1);
                }
                v
            })
            .collect();
        let mut outer = vec![Vec::new(); n];
        outer[0].push(c(left));
        outer[n - 1].push(c(right));
        (inner, outer)
    }

    fn decode_graph_n(dec: &Decoder, obs: &[u32], left: u32, right: u32) -> Vec<u32> {
        let (inner, outer) = path(obs.len(), left, right);
        dec.decode_graph(&ids(obs), &inner, &outer)
            .iter()
            .map(|x| x.get())
            .collect()
    }

    #[test]
    fn on_a_graph_a_systematic_error_is_explained_away() {
        // As on the circle: 0 is read as 1 four times in ten; the ASSOC
        // emissions keep the region 0, the plain ones make it 1.
        let t = table(60, 40);
        let states = ids(&[0, 1, 2]);
        let obs = [1, 1, 1, 1, 1, 1, 0, 1];
        let dec = Decoder::from_assoc(&t, &states, ASSOC_SMOOTHING, 3.0, 2);
        assert_eq!(decode_graph_n(&dec, &obs, 0, 0), vec![0; 8]);
        let plain = Decoder::plain(&t, &states, 3.0, 2);
        assert_ne!(decode_graph_n(&plain, &obs, 0, 0), vec![0; 8]);
    }

    #[test]
    fn on_a_graph_the_minimum_extent_is_respected() {
        let t = table(60, 0);
        let obs = [0, 0, 2, 0, 0];
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 0.01, 3);
        assert_eq!(decode_graph_n(&dec, &obs, 0, 0), vec![0; 5]);
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 0.01, 1);
        assert_eq!(decode_graph_n(&dec, &obs, 0, 0), vec![0, 0, 2, 0, 0]);
        // A piece touching an anchor of its class may be short: it joins
        // that anchor's aspect.
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2]), ASSOC_SMOOTHING, 0.01, 3);
        assert_eq!(decode_graph_n(&dec, &[0, 0, 0, 2], 0, 2), vec![0, 0, 0, 2]);
    }

    #[test]
    fn on_a_graph_without_states_or_anchors_the_raw_classes_stay() {
        let t = table(100, 0);
        let dec = Decoder::from_assoc(&t, &[], ASSOC_SMOOTHING, 2.0, 2);
        let inner = vec![vec![1], vec![0]];
        let outer = vec![Vec::new(), vec![MISSING]];
        assert_eq!(
            dec.decode_graph(&ids(&[2, 1]), &inner, &outer),
            ids(&[2, 1])
        );
    }

    #[test]
    fn on_a_graph_anchors_outside_the_states_are_allowed() {
        let t = table(100, 0);
        let dec = Decoder::from_assoc(&t, &ids(&[0, 1]), ASSOC_SMOOTHING, 2.0, 2);
        assert_eq!(decode_graph_n(&dec, &[2, 2, 2], 0, 2), vec![2, 2, 2]);
    }

    proptest! {
        /// Noise-free data (runs of ≥ Θmin sites of valid classes between
        /// anchors of the first and last run's class) decodes to itself.
        #[test]
        fn noise_free_data_decodes_to_itself(
            runs in proptest::collection::vec((0u32..4, 3usize..8), 1..6),
            penalty in 0.1f64..3.0,
        ) {
            let mut t = AssocTable::new(4);
            for k in 0..4 {
                t.add(c(k), c(k), 50);
            }
            let obs: Vec<u32> = runs
                .iter()
                .flat_map(|&(c, n)| std::iter::repeat_n(c, n))
                .collect();
            let dec = Decoder::from_assoc(&t, &ids(&[0, 1, 2, 3]), ASSOC_SMOOTHING, penalty, 3);
            let out = dec.decode_n(&obs, obs[0], obs[obs.len() - 1]);
            prop_assert_eq!(&out, &obs);
            // The graph decoder on the same region as a path.
            let out = decode_graph_n(&dec, &obs, obs[0], obs[obs.len() - 1]);
            prop_assert_eq!(out, obs);
        }
    }
}
