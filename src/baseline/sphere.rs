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

use crate::aag::candidates::MISSING;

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
pub fn potts_graph_icm(labels: &[u32], neighbours: &[&[u32]], lambda: f64) -> Vec<u32> {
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

/// The Potts energy of `out` against the observed `labels` (for tests and
/// reports): Σ_s [c_s ≠ D_s] + λ·Σ_edges [c_s ≠ c_t], each undirected edge
/// counted once (the lists are symmetric).
pub fn potts_energy(out: &[u32], labels: &[u32], neighbours: &[&[u32]], lambda: f64) -> f64 {
    let unary = out
        .iter()
        .zip(labels)
        .filter(|&(&c, &d)| d != MISSING && c != d)
        .count() as f64;
    let mut pairs = 0usize;
    for (s, list) in neighbours.iter().enumerate() {
        for &t in list.iter() {
            let t = t as usize;
            if t > s && t < out.len() && out[s] != out[t] {
                pairs += 1;
            }
        }
    }
    unary + lambda * pairs as f64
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

    #[test]
    fn icm_removes_a_lone_site_when_lambda_exceeds_half() {
        // Site 3 disagrees with both neighbours: keeping it costs 2λ,
        // flipping it costs 1. Flipped when λ > 0.5, kept when λ < 0.5.
        let nb = ring(6);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [0, 0, 0, 7, 0, 0];
        assert_eq!(potts_graph_icm(&raw, &nb, 0.8), vec![0; 6]);
        assert_eq!(potts_graph_icm(&raw, &nb, 0.3), raw.to_vec());
    }

    #[test]
    fn icm_fills_missing_sites_and_never_raises_the_energy() {
        let nb = ring(8);
        let nb: Vec<&[u32]> = nb.iter().map(|v| v.as_slice()).collect();
        let raw = [1, 1, MISSING, 1, 2, 2, 2, 5];
        let out = potts_graph_icm(&raw, &nb, 1.0);
        assert!(out.iter().all(|&c| c != MISSING), "{out:?}");
        // The missing site takes its first observed neighbour's label (1);
        // the lone 5 at site 7 sits between 2 and 1: keeping it costs 2λ =
        // 2, taking 1 or 2 costs 1 + λ = 2 — a tie, so it stays.
        assert_eq!(out, vec![1, 1, 1, 1, 2, 2, 2, 5]);
        let start = [1, 1, 1, 1, 2, 2, 2, 5];
        assert!(potts_energy(&out, &raw, &nb, 1.0) <= potts_energy(&start, &raw, &nb, 1.0));
    }
}
