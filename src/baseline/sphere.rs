//! The Potts model on a site graph (the geodesic viewing sphere), solved by
//! iterated conditional modes (ICM, Besag 1986): minimise
//! Σ_s [c_s ≠ D_s] + λ·Σ_{(s,t) ∈ edges} [c_s ≠ c_t] by visiting the sites in
//! order and giving each the label that minimises its local energy given
//! its neighbours', until a sweep changes nothing (a local minimum).
//!
//! Written by hand: ICM is a dozen lines over our own neighbour lists, and
//! no maintained crate offers a Potts/MRF solver over an arbitrary graph.
//! Deterministic: sites are visited in index order, ties keep the current
//! label, else take the smaller index.

use super::{dense, sparse, MISSING};
use crate::aag::ClassId;

/// Default λ of the sphere Potts model (chosen on the tuning seeds of
/// `aag tables`, docs/tables.md).
pub const DEFAULT_SPHERE_POTTS_LAMBDA: f64 = 0.5;

/// Upper bound on ICM sweeps; each sweep strictly lowers the energy, so
/// this only guards against a pathological input.
pub const MAX_ICM_SWEEPS: usize = 100;

/// ICM for the Potts model over `neighbours` (one list per site, indices
/// into `labels`; any out-of-range index is ignored). The unary cost is 1
/// for a label different from the observed one, 0 at a missing site; the
/// start is the observed labelling with each missing site given its first
/// observed neighbour's label (or left missing when it has none). Only the
/// site's own observation and its neighbours' current labels are tried: any
/// other label costs 1 + λ·deg, which the neighbour's label never exceeds.
pub fn potts_graph_icm(
    labels: &[Option<ClassId>],
    neighbours: &[&[u32]],
    lambda: f64,
) -> Vec<Option<ClassId>> {
    sparse(potts_graph_icm_dense(&dense(labels), neighbours, lambda))
}

fn potts_graph_icm_dense(labels: &[u32], neighbours: &[&[u32]], lambda: f64) -> Vec<u32> {
    let g = labels.len();
    let nb = |s: usize| -> &[u32] { neighbours.get(s).copied().unwrap_or(&[]) };
    let mut cur: Vec<u32> = labels.to_vec();
    for (s, c) in cur.iter_mut().enumerate() {
        if *c == MISSING {
            if let Some(&t) = nb(s)
                .iter()
                .find(|&&t| (t as usize) < g && labels[t as usize] != MISSING)
            {
                *c = labels[t as usize];
            }
        }
    }
    let local = |cur: &[u32], s: usize, c: u32| -> f64 {
        let unary = if labels[s] == MISSING || labels[s] == c {
            0.0
        } else {
            1.0
        };
        let disagree = nb(s)
            .iter()
            .filter(|&&t| (t as usize) < g && cur[t as usize] != c)
            .count();
        unary + lambda * disagree as f64
    };
    for _ in 0..MAX_ICM_SWEEPS {
        let mut changed = false;
        for s in 0..g {
            let mut best = cur[s];
            let mut best_e = if best == MISSING {
                f64::INFINITY
            } else {
                local(&cur, s, best)
            };
            let mut tried: Vec<u32> = nb(s)
                .iter()
                .filter(|&&t| (t as usize) < g)
                .map(|&t| cur[t as usize])
                .chain(std::iter::once(labels[s]))
                .filter(|&c| c != MISSING)
                .collect();
            tried.sort_unstable();
            tried.dedup();
            for c in tried {
                let e = local(&cur, s, c);
                if e < best_e - 1e-12 {
                    best = c;
                    best_e = e;
                }
            }
            if best != cur[s] {
                cur[s] = best;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    cur
}

/// Upper bound on alpha-expansion cycles (each accepted expansion strictly
/// lowers the energy; a cycle without one ends the search).
pub const MAX_EXPANSION_CYCLES: usize = 20;

/// The same Potts energy minimised by alpha-expansion (Boykov, Veksler &
/// Zabih 2001): for each label α in turn, the best labelling in which every
/// site keeps its label or takes α is one minimum cut
/// ([`super::maxflow::Graph`]; the Potts term is a metric, so each move is
/// exact); repeated until a cycle over the labels lowers nothing. The
/// result is within a factor 2 of the global minimum. Labels are the
/// observed ones; the start is ICM's start (missing sites take their first
/// observed neighbour's label). Deterministic: labels in ascending order,
/// an expansion is kept only when it lowers the energy.
pub fn potts_graph_expansion(
    labels: &[Option<ClassId>],
    neighbours: &[&[u32]],
    lambda: f64,
) -> Vec<Option<ClassId>> {
    sparse(potts_graph_expansion_dense(
        &dense(labels),
        neighbours,
        lambda,
    ))
}

fn potts_graph_expansion_dense(labels: &[u32], neighbours: &[&[u32]], lambda: f64) -> Vec<u32> {
    let g = labels.len();
    let nb = |s: usize| -> &[u32] { neighbours.get(s).copied().unwrap_or(&[]) };
    let mut cands: Vec<u32> = labels.iter().copied().filter(|&c| c != MISSING).collect();
    cands.sort_unstable();
    cands.dedup();
    if cands.is_empty() {
        return labels.to_vec();
    }
    let k = cands.len();
    let index = |c: u32| cands.binary_search(&c).ok();
    let start: Vec<usize> = (0..g)
        .map(|s| {
            let c = if labels[s] == MISSING {
                nb(s)
                    .iter()
                    .find(|&&t| (t as usize) < g && labels[t as usize] != MISSING)
                    .map_or(cands[0], |&t| labels[t as usize])
            } else {
                labels[s]
            };
            index(c).unwrap_or(0)
        })
        .collect();
    let mut unary = vec![0.0; g * k];
    for (s, &d) in labels.iter().enumerate() {
        if d != MISSING {
            for (l, &c) in cands.iter().enumerate() {
                unary[s * k + l] = if c == d { 0.0 } else { 1.0 };
            }
        }
    }
    expansion(&unary, k, neighbours, lambda, start)
        .into_iter()
        .map(|l| cands[l])
        .collect()
}

/// Alpha-expansion (Boykov, Veksler & Zabih 2001) for any unary costs
/// with a Potts pairwise term: minimises
/// Σ_s unary[s·k + x_s] + λ·Σ_{(s,t) ∈ edges} [x_s ≠ x_t] over labels
/// x_s ∈ 0..k, from `start` (one label per site). For each label α in
/// ascending order, the best move in which every site keeps its label or
/// takes α is one minimum cut ([`super::maxflow::Graph`]; exact, the Potts
/// term being a metric); repeated until a cycle over the labels lowers
/// nothing (at most [`MAX_EXPANSION_CYCLES`]). A move is kept only when it
/// lowers the energy, so the result is never above the start's. Shared by
/// the Potts baseline ([`potts_graph_expansion`]) and the builder's
/// decoder on the sphere (`aag::decode`, issue #15).
pub fn expansion(
    unary: &[f64],
    k: usize,
    neighbours: &[&[u32]],
    lambda: f64,
    start: Vec<usize>,
) -> Vec<usize> {
    let g = start.len();
    if k == 0 || g == 0 || unary.len() < g * k {
        return start;
    }
    let nb = |s: usize| -> &[u32] { neighbours.get(s).copied().unwrap_or(&[]) };
    let energy_of = |x: &[usize]| -> f64 {
        let e: f64 = x.iter().enumerate().map(|(s, &l)| unary[s * k + l]).sum();
        e + lambda * cut_edges(x, neighbours) as f64
    };
    let mut cur = start;
    let potts = |a: usize, b: usize| if a == b { 0.0 } else { lambda };
    let mut energy = energy_of(&cur);
    // One graph, emptied for each label: its buffers are allocated once.
    let mut graph = super::maxflow::Graph::new(g);
    let mut next: Vec<usize> = Vec::with_capacity(g);
    for _ in 0..MAX_EXPANSION_CYCLES {
        let mut improved = false;
        for alpha in 0..k {
            // x_s = 0 (source side): keep cur[s]; x_s = 1 (sink side): α.
            graph.reset(g);
            for (s, &c) in cur.iter().enumerate() {
                // E(0) = unary(keep), E(1) = unary(α): source capacity is
                // paid when s is on the sink side.
                graph.add_tweights(s, unary[s * k + alpha], unary[s * k + c]);
            }
            for s in 0..g {
                for &t in nb(s) {
                    let t = t as usize;
                    if t <= s || t >= g {
                        continue;
                    }
                    // E(x_s, x_t) = A + (C−A)x_s + (D−C)x_t + (B+C−A−D)(1−x_s)x_t.
                    let a = potts(cur[s], cur[t]);
                    let b = potts(cur[s], alpha);
                    let c = potts(alpha, cur[t]);
                    let d = 0.0;
                    add_term1(&mut graph, s, c - a);
                    add_term1(&mut graph, t, d - c);
                    graph.add_edge(s, t, b + c - a - d, 0.0);
                }
            }
            graph.maxflow();
            next.clear();
            next.extend((0..g).map(|s| {
                if graph.in_source_segment(s) {
                    cur[s]
                } else {
                    alpha
                }
            }));
            let e = energy_of(&next);
            if e < energy - 1e-9 {
                energy = e;
                std::mem::swap(&mut cur, &mut next);
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    cur
}

/// Adds the unary term w·x_s (x_s = 1 on the sink side) to `graph`: a
/// source capacity w when w ≥ 0, else the constant w plus a sink capacity
/// −w (constants do not move the cut).
fn add_term1(graph: &mut super::maxflow::Graph, s: usize, w: f64) {
    if w >= 0.0 {
        graph.add_tweights(s, w, 0.0);
    } else {
        graph.add_tweights(s, 0.0, -w);
    }
}

/// The Potts energy of `out` against the observed `labels` (for tests and
/// reports): Σ_s [c_s ≠ D_s] + λ·Σ_edges [c_s ≠ c_t], each undirected edge
/// counted once (the lists are symmetric).
pub fn potts_energy(
    out: &[Option<ClassId>],
    labels: &[Option<ClassId>],
    neighbours: &[&[u32]],
    lambda: f64,
) -> f64 {
    potts_energy_dense(&dense(out), &dense(labels), neighbours, lambda)
}

fn potts_energy_dense(out: &[u32], labels: &[u32], neighbours: &[&[u32]], lambda: f64) -> f64 {
    let unary = out
        .iter()
        .zip(labels)
        .filter(|&(&c, &d)| d != MISSING && c != d)
        .count() as f64;
    unary + lambda * cut_edges(out, neighbours) as f64
}

/// The number of graph edges (s, t), s < t < x.len(), whose two ends
/// differ in `x`: the Potts term's count.
fn cut_edges<T: PartialEq>(x: &[T], neighbours: &[&[u32]]) -> usize {
    let mut pairs = 0usize;
    for (s, list) in neighbours.iter().enumerate() {
        for &t in list.iter() {
            let t = t as usize;
            if t > s && t < x.len() && x[s] != x[t] {
                pairs += 1;
            }
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of 6 sites as a graph (each site has 2 neighbours).
    fn ring(n: usize) -> Vec<Vec<u32>> {
        (0..n)
            .map(|s| vec![((s + n - 1) % n) as u32, ((s + 1) % n) as u32])
            .collect()
    }

    /// The global minimum by enumeration over the observed labels.
    fn brute_potts(raw: &[u32], nb: &[&[u32]], lambda: f64) -> f64 {
        let mut cands: Vec<u32> = raw.iter().copied().filter(|&c| c != MISSING).collect();
        cands.sort_unstable();
        cands.dedup();
        let k = cands.len();
        let n = raw.len();
        let mut best = f64::INFINITY;
        for m in 0..k.pow(n as u32) {
            let mut x = m;
            let out: Vec<u32> = (0..n)
                .map(|_| {
                    let c = cands[x % k];
                    x /= k;
                    c
                })
                .collect();
            best = best.min(potts_energy_dense(&out, raw, nb, lambda));
        }
        best
    }

    #[test]
    fn expansion_removes_a_lone_site_like_icm() {
        let nb = ring(6);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [0, 0, 0, 7, 0, 0];
        assert_eq!(potts_graph_expansion_dense(&raw, &nb, 0.8), vec![0; 6]);
        assert_eq!(potts_graph_expansion_dense(&raw, &nb, 0.3), raw.to_vec());
    }

    #[test]
    fn expansion_escapes_a_local_minimum_of_icm() {
        // A run of two 5s in 0s on a ring: flipping one site alone never
        // pays (site 4: keep 5 costs λ = 1.2, taking 0 costs 1 + λ), so ICM
        // keeps both; flipping both (cost 2 against 2λ = 2.4) does pay.
        let nb = ring(10);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [0, 0, 0, 0, 5, 5, 0, 0, 0, 0];
        let lambda = 1.2;
        let icm = potts_graph_icm_dense(&raw, &nb, lambda);
        let exp = potts_graph_expansion_dense(&raw, &nb, lambda);
        assert_eq!(icm, raw.to_vec(), "ICM is stuck");
        assert_eq!(exp, vec![0; 10]);
        assert!(
            potts_energy_dense(&exp, &raw, &nb, lambda)
                < potts_energy_dense(&icm, &raw, &nb, lambda)
        );
    }

    proptest::proptest! {
        /// Alpha-expansion's energy is within a factor 2 of the global
        /// minimum (Boykov et al.) and never above ICM's start.
        #[test]
        fn expansion_is_within_twice_the_minimum(
            raw in proptest::collection::vec(0u32..3, 3..7),
            lambda in 0.1f64..2.0,
        ) {
            let nb = ring(raw.len());
            let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
            let out = potts_graph_expansion_dense(&raw, &nb, lambda);
            let e = potts_energy_dense(&out, &raw, &nb, lambda);
            let best = brute_potts(&raw, &nb, lambda);
            proptest::prop_assert!(e <= 2.0 * best + 1e-9, "{} > 2 × {}", e, best);
            proptest::prop_assert!(e <= potts_energy_dense(&raw, &raw, &nb, lambda) + 1e-9);
        }
    }

    #[test]
    fn icm_removes_a_lone_site_when_lambda_exceeds_half() {
        // Site 3 disagrees with both neighbours: keeping it costs 2λ,
        // flipping it costs 1. Flipped when λ > 0.5, kept when λ < 0.5.
        let nb = ring(6);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [0, 0, 0, 7, 0, 0];
        assert_eq!(potts_graph_icm_dense(&raw, &nb, 0.8), vec![0; 6]);
        assert_eq!(potts_graph_icm_dense(&raw, &nb, 0.3), raw.to_vec());
    }

    #[test]
    fn icm_fills_missing_sites_and_never_raises_the_energy() {
        let nb = ring(8);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [1, 1, MISSING, 1, 2, 2, 2, 5];
        let out = potts_graph_icm_dense(&raw, &nb, 1.0);
        assert!(out.iter().all(|&c| c != MISSING), "{out:?}");
        // The missing site takes its first observed neighbour's label (1);
        // the lone 5 at site 7 sits between 2 and 1: keeping it costs 2λ =
        // 2, taking 1 or 2 costs 1 + λ = 2 — a tie, so it stays.
        assert_eq!(out, vec![1, 1, 1, 1, 2, 2, 2, 5]);
        let start = [1, 1, 1, 1, 2, 2, 2, 5];
        assert!(
            potts_energy_dense(&out, &raw, &nb, 1.0) <= potts_energy_dense(&start, &raw, &nb, 1.0)
        );
    }
}
