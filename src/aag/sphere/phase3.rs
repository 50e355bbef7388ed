//! Phase III on the sphere: rule 2 as growth from the region's border,
//! rule 3 as closure of a frequent class within the region, and the
//! paper's compromise for a decision boundary (Section IV-B: an optimal one
//! costs exponential time).
//!
//! The compromise: the region is given (a) wholly to the class of each
//! adjacent aspect-candidate, (b) split between the adjacent classes by
//! growing them breadth-first from their borders (the boundary midway: the
//! 2-D analogue of the 1-DOF split), and (c) each raw candidate in it to
//! the adjacent class that the ASSOC_TABLE estimates make cheapest. The
//! option with the lower error is taken; errors are the builder's
//! ASSOC-aware site costs ([`CostModel::with_assoc`]) when the decision
//! rule uses ASSOC, else the plain ones; ties keep the earlier option in
//! the order (b), (a) by link weight, (c).

use std::collections::{BTreeMap, VecDeque};

use crate::aag::boundary::CostModel;
use crate::aag::builder::{Histogram, Pass, Region};
use crate::aag::output::PhaseStats;
use crate::aag::{ClassId, MISSING};
use crate::viewspace::GeodesicSphere;

/// Rule 2: the anchors of the classes in `grow` take the region, growing
/// breadth-first from its border; sites they cannot reach stay
/// [`MISSING`].
pub(crate) fn rule2(
    sphere: &GeodesicSphere,
    reg: &Region,
    grow: &[ClassId],
    labels: &mut [ClassId],
) {
    grow_from_border(sphere, &reg.sites, labels, |c| grow.contains(&c));
}

/// Rule 3: each class with entry ≥ T4 (ascending) is closed within the
/// region — a site of that class, or with at least half its neighbours of
/// it inside the region, joins — and its connected pieces of ≥ Ω_min sites
/// are kept as new aspects; what remains takes the compromise, piece by
/// piece.
pub(crate) fn rule3(
    sphere: &GeodesicSphere,
    pass: &Pass,
    reg: &Region,
    hist: &Histogram,
    labels: &mut [ClassId],
    st: &mut PhaseStats,
) {
    let cfg = pass.cfg;
    let raw = pass.raw;
    let in_region = |b: usize| reg.sites.binary_search(&b).is_ok();
    let frequent: Vec<ClassId> = hist
        .counts
        .keys()
        .copied()
        .filter(|&c| hist.h(c) >= cfg.t4)
        .collect();
    for c in frequent {
        let member: Vec<bool> = reg
            .sites
            .iter()
            .map(|&s| {
                if labels[s] != MISSING {
                    return false; // already taken by an earlier class
                }
                if raw[s] == c {
                    return true;
                }
                let nb = sphere.neighbours(s);
                let same = nb
                    .iter()
                    .filter(|&&b| raw[b as usize] == c && in_region(b as usize))
                    .count();
                2 * same >= nb.len()
            })
            .collect();
        let pos = |s: usize| reg.sites.binary_search(&s).ok();
        for piece in pieces(
            sphere,
            reg.sites.len(),
            |k| member[k],
            |k| reg.sites[k],
            pos,
        ) {
            if piece.len() >= cfg.theta_min() {
                for &k in &piece {
                    labels[reg.sites[k]] = c;
                }
                st.rule3_grown += 1;
            }
        }
    }
    // What remains: the compromise, per connected piece.
    let rest: Vec<usize> = reg
        .sites
        .iter()
        .copied()
        .filter(|&s| labels[s] == MISSING)
        .collect();
    let pos = |s: usize| rest.binary_search(&s).ok();
    for piece in pieces(sphere, rest.len(), |_| true, |k| rest[k], pos) {
        let mut piece: Vec<usize> = piece.into_iter().map(|k| rest[k]).collect();
        piece.sort_unstable();
        compromise(sphere, pass, &piece, labels, st);
    }
}

/// The connected pieces (as positions 0..n, in discovery order) of the
/// positions where `member` holds, `site` mapping a position to its site
/// and `pos` a site back to its position.
fn pieces(
    sphere: &GeodesicSphere,
    n: usize,
    member: impl Fn(usize) -> bool,
    site: impl Fn(usize) -> usize,
    pos: impl Fn(usize) -> Option<usize>,
) -> Vec<Vec<usize>> {
    let mut mark = vec![false; n];
    let mut out = Vec::new();
    for start in 0..n {
        if !member(start) || mark[start] {
            continue;
        }
        let mut piece = vec![start];
        mark[start] = true;
        let mut i = 0;
        while i < piece.len() {
            let a = site(piece[i]);
            i += 1;
            for &b in sphere.neighbours(a) {
                if let Some(k) = pos(b as usize) {
                    if member(k) && !mark[k] {
                        mark[k] = true;
                        piece.push(k);
                    }
                }
            }
        }
        out.push(piece);
    }
    out
}

/// Breadth-first growth into the [`MISSING`] sites of `sites` (ascending)
/// from the labelled sites around them whose class passes `allow`; sites
/// the growth cannot reach stay [`MISSING`].
pub(crate) fn grow_from_border(
    sphere: &GeodesicSphere,
    sites: &[usize],
    labels: &mut [ClassId],
    allow: impl Fn(ClassId) -> bool,
) {
    let mut queue = VecDeque::new();
    for &s in sites {
        if labels[s] != MISSING {
            continue;
        }
        if sphere
            .neighbours(s)
            .iter()
            .any(|&b| labels[b as usize] != MISSING && allow(labels[b as usize]))
        {
            queue.push_back(s);
        }
    }
    // Seeds take their first allowed labelled neighbour's class; then
    // expand level by level.
    let mut next = VecDeque::new();
    while !queue.is_empty() {
        let mut assigned = Vec::new();
        while let Some(s) = queue.pop_front() {
            if labels[s] != MISSING {
                continue;
            }
            if let Some(c) = sphere
                .neighbours(s)
                .iter()
                .map(|&b| labels[b as usize])
                .find(|&c| c != MISSING && allow(c))
            {
                assigned.push((s, c));
            }
        }
        for &(s, c) in &assigned {
            labels[s] = c;
        }
        for &(s, _) in &assigned {
            for &b in sphere.neighbours(s) {
                let b = b as usize;
                if labels[b] == MISSING && sites.binary_search(&b).is_ok() {
                    next.push_back(b);
                }
            }
        }
        std::mem::swap(&mut queue, &mut next);
    }
}

/// The paper's compromise for a decision boundary over `sites` (ascending,
/// all [`MISSING`] in `labels`): see the module docs.
pub(crate) fn compromise(
    sphere: &GeodesicSphere,
    pass: &Pass,
    sites: &[usize],
    labels: &mut [ClassId],
    st: &mut PhaseStats,
) {
    let model: &CostModel = pass.model;
    let raw = pass.raw;
    // Adjacent classes with their boundary weight (sites of the piece
    // touching them).
    let mut weight: BTreeMap<ClassId, usize> = BTreeMap::new();
    for &s in sites {
        let mut seen: Vec<ClassId> = Vec::with_capacity(6);
        for &b in sphere.neighbours(s) {
            let c = labels[b as usize];
            if c != MISSING && !seen.contains(&c) {
                seen.push(c);
                *weight.entry(c).or_insert(0) += 1;
            }
        }
    }
    if weight.is_empty() {
        return; // isolated piece: nothing to decide against
    }
    let judge = |o: ClassId, x: ClassId| {
        if model.rule.uses_assoc() {
            model.with_assoc(o, x)
        } else {
            model.square(o, x)
        }
    };
    let cost_of = |assign: &[ClassId]| -> f64 {
        sites
            .iter()
            .zip(assign)
            .map(|(&s, &x)| judge(raw[s], x))
            .sum()
    };
    // (b) split by growth from the borders (written into `labels`, read
    // back, and undone: the piece's sites are MISSING again).
    grow_from_border(sphere, sites, labels, |_| true);
    let split: Vec<ClassId> = sites.iter().map(|&s| labels[s]).collect();
    for &s in sites {
        labels[s] = MISSING;
    }
    let mut best = (cost_of(&split), split, false);
    // (a) the whole piece to each adjacent class, heaviest link first.
    let mut by_weight: Vec<(ClassId, usize)> = weight.iter().map(|(&c, &w)| (c, w)).collect();
    by_weight.sort_by_key(|&(c, w)| (std::cmp::Reverse(w), c));
    for &(c, _) in &by_weight {
        let all = vec![c; sites.len()];
        let e = cost_of(&all);
        if e < best.0 - 1e-12 {
            best = (e, all, false);
        }
    }
    // (c) each raw candidate of the piece to its ASSOC-cheapest class.
    if model.rule.uses_assoc() {
        // Group sites by raw class (a raw candidate inside a piece is a set
        // of equal raw labels).
        let mut choice: BTreeMap<ClassId, ClassId> = BTreeMap::new();
        for &s in sites {
            let o = raw[s];
            if choice.contains_key(&o) {
                continue;
            }
            let mut pick = (f64::INFINITY, by_weight[0].0);
            for &(c, _) in &by_weight {
                let e = model.with_assoc(o, c);
                if e < pick.0 - 1e-12 {
                    pick = (e, c);
                }
            }
            choice.insert(o, pick.1);
        }
        let assign: Vec<ClassId> = sites.iter().map(|&s| choice[&raw[s]]).collect();
        let e = cost_of(&assign);
        if e < best.0 - 1e-12 {
            best = (e, assign, true);
        }
    }
    for (&s, &x) in sites.iter().zip(&best.1) {
        labels[s] = if x == MISSING { by_weight[0].0 } else { x };
    }
    st.boundaries += 1;
    st.odb_sites += sites.len();
    if best.2 {
        st.assoc_boundaries += 1;
    }
}
