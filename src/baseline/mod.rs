//! Other ways to clean raw aspect data, for comparison with the AAG
//! builder: each is a plain function over the same labels (a class per
//! site, `None` for a missing view) that returns a full labelling.
//!
//! * [`mode_filter`]: a circular majority filter of window w.
//! * [`potts_circle`]: the exact minimiser of
//!   Σ_j [c_j ≠ D_j] + λ·Σ_j [c_j ≠ c_j+1] on the circle (Viterbi).
//! * [`sphere::potts_graph_icm`]: the same energy on the geodesic sphere's
//!   site graph, by iterated conditional modes.

pub mod maxflow;
pub mod sphere;

use crate::aag::ClassId;

/// The builder's sentinel as a number: the baselines' loops run over
/// `u32` labels, `MISSING` for a missing view (crate-private; the public
/// functions take and return `Option<ClassId>`).
pub(crate) const MISSING: u32 = crate::aag::MISSING.get();

/// API labels as the loops' numbers.
pub(crate) fn dense(labels: &[Option<ClassId>]) -> Vec<u32> {
    labels
        .iter()
        .map(|c| c.map_or(MISSING, ClassId::get))
        .collect()
}

/// The loops' numbers as API labels.
pub(crate) fn sparse(labels: Vec<u32>) -> Vec<Option<ClassId>> {
    labels
        .into_iter()
        .map(|c| (c != MISSING).then_some(ClassId::new(c)))
        .collect()
}

/// Default window of the mode filter (chosen on seeds 1..50 of the demo
/// simulator, `scripts/tune-baselines.sh`).
pub const DEFAULT_MODE_WINDOW: usize = 11;

/// Default λ of the Potts model (chosen like the window).
pub const DEFAULT_POTTS_LAMBDA: f64 = 3.0;

/// Circular majority filter: each site takes the most frequent observed
/// label within `window` sites centred on it (window rounded up to odd).
/// Ties keep the site's own label when it is among the most frequent, else
/// take the smallest index. A window with no observed site takes the
/// nearest observed label. All-missing input is returned unchanged.
pub fn mode_filter(labels: &[Option<ClassId>], window: usize) -> Vec<Option<ClassId>> {
    sparse(mode_filter_dense(&dense(labels), window))
}

fn mode_filter_dense(labels: &[u32], window: usize) -> Vec<u32> {
    let g = labels.len();
    if g == 0 || labels.iter().all(|&x| x == MISSING) {
        return labels.to_vec();
    }
    let half = window.max(1) / 2;
    let span = (2 * half + 1).min(g);
    let n_classes = labels
        .iter()
        .filter(|&&x| x != MISSING)
        .max()
        .map_or(0, |&m| m as usize + 1);
    let mut count = vec![0usize; n_classes];
    let add = |count: &mut Vec<usize>, x: u32, d: isize| {
        if x != MISSING {
            count[x as usize] = (count[x as usize] as isize + d) as usize;
        }
    };
    // Window of site j: j-half ..= j+half (mod g), `span` sites.
    for k in 0..span {
        add(&mut count, labels[(k + g - half % g) % g], 1);
    }
    let mut out = vec![0; g];
    for j in 0..g {
        let best = count.iter().copied().max().unwrap_or(0);
        out[j] = if best == 0 {
            nearest_observed(labels, j)
        } else if labels[j] != MISSING && count[labels[j] as usize] == best {
            labels[j]
        } else {
            count.iter().position(|&c| c == best).unwrap_or(0) as u32
        };
        if span < g {
            // Slide: drop j-half, add j+half+1.
            add(&mut count, labels[(j + g - half % g) % g], -1);
            add(&mut count, labels[(j + half + 1) % g], 1);
        }
    }
    out
}

/// The observed label nearest to site `j` (ties: the earlier site).
fn nearest_observed(labels: &[u32], j: usize) -> u32 {
    let g = labels.len();
    (0..g)
        .flat_map(|k| [(j + g - k) % g, (j + k) % g])
        .map(|s| labels[s])
        .find(|&x| x != MISSING)
        .unwrap_or(MISSING)
}

/// Parameters of the baselines.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BaselineConfig {
    /// Window w of the mode filter (sites).
    pub mode_window: usize,
    /// λ of the Potts model.
    pub potts_lambda: f64,
}

impl Default for BaselineConfig {
    fn default() -> Self {
        BaselineConfig {
            mode_window: DEFAULT_MODE_WINDOW,
            potts_lambda: DEFAULT_POTTS_LAMBDA,
        }
    }
}

/// The exact minimiser on the circle of Σ_j cost(c_j, D_j) +
/// λ·Σ_j [c_j ≠ c_{j+1}], with cost 1 for a label different from the
/// observed one (0 at a missing site) and labels drawn from the classes the
/// object's raw data shows. Viterbi with a fixed label at site 0, once per
/// label: O(G·K²) for K labels. Ties go to the smaller label index.
pub fn potts_circle(labels: &[Option<ClassId>], lambda: f64) -> Vec<Option<ClassId>> {
    sparse(potts_circle_dense(&dense(labels), lambda))
}

fn potts_circle_dense(labels: &[u32], lambda: f64) -> Vec<u32> {
    let g = labels.len();
    let mut cands: Vec<u32> = labels.iter().copied().filter(|&x| x != MISSING).collect();
    cands.sort_unstable();
    cands.dedup();
    if g == 0 || cands.is_empty() {
        return labels.to_vec();
    }
    let k = cands.len();
    let unary = |j: usize, i: usize| -> f64 {
        let o = labels[j];
        if o == MISSING || o == cands[i] {
            0.0
        } else {
            1.0
        }
    };
    let mut best_total = f64::INFINITY;
    let mut best_path: Vec<usize> = Vec::new();
    let mut back = vec![0usize; g * k];
    for first in 0..k {
        // cost[i] after site j, with site 0 fixed to `first`.
        let mut cost: Vec<f64> = (0..k)
            .map(|i| {
                if i == first {
                    unary(0, i)
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        for j in 1..g {
            let (mut m, mut arg) = (f64::INFINITY, 0);
            for (i, &c) in cost.iter().enumerate() {
                if c < m {
                    m = c;
                    arg = i;
                }
            }
            let mut next = vec![0.0; k];
            for i in 0..k {
                let (c, from) = if cost[i] <= m + lambda {
                    (cost[i], i)
                } else {
                    (m + lambda, arg)
                };
                next[i] = c + unary(j, i);
                back[j * k + i] = from;
            }
            cost = next;
        }
        // Close the circle: the step from site g-1 back to site 0.
        for (last, &c) in cost.iter().enumerate() {
            let total = c + if last != first && g > 1 { lambda } else { 0.0 };
            if total < best_total - 1e-12 {
                best_total = total;
                let mut path = vec![0usize; g];
                path[g - 1] = last;
                for j in (1..g).rev() {
                    path[j - 1] = back[j * k + path[j]];
                }
                best_path = path;
            }
        }
    }
    best_path.into_iter().map(|i| cands[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_filter_removes_a_blip_and_keeps_boundaries() {
        let raw = [0, 0, 0, 0, 9, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 0];
        let out = mode_filter_dense(&raw, 5);
        assert_eq!(out, vec![0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 0]);
    }

    #[test]
    fn mode_filter_fills_missing_views() {
        let raw = [2, 2, MISSING, MISSING, MISSING, MISSING, MISSING, 3];
        let out = mode_filter_dense(&raw, 3);
        assert!(out.iter().all(|&x| x != MISSING), "{out:?}");
    }

    #[test]
    fn potts_trades_flips_against_boundaries() {
        // A 2-site blip costs 2 to remove and saves 2 boundaries (2λ):
        // removed when λ > 1, kept when λ < 1.
        let raw = [0, 0, 0, 0, 0, 5, 5, 0, 0, 0, 0, 0];
        assert_eq!(potts_circle_dense(&raw, 1.5), vec![0; 12]);
        assert_eq!(potts_circle_dense(&raw, 0.5), raw.to_vec());
    }

    #[test]
    fn potts_handles_the_wrap() {
        // The run of 1s crosses the end of the circle.
        let raw = [1, 1, 0, 0, 0, 0, 0, 0, 7, 0, 0, 1, 1, 1];
        let out = potts_circle_dense(&raw, 2.0);
        assert_eq!(out, vec![1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1]);
    }
}
