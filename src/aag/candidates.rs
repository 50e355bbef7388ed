//! Phase I's clustering: a 1-D version of Horn's sequential labelling on
//! the circle of sites (Section III-B.2). Each maximal run of equal labels
//! is an aspect-candidate; the first and last runs join when their labels
//! are equal, since the viewing space is a circle.

/// Label of a site whose view is missing (`null` in the labels file). It
/// belongs to no class-candidate, is never valid and costs nothing in a
/// decision boundary; the builder assigns it a class like any error site.
pub const MISSING: u32 = u32::MAX;

/// An aspect-candidate on the circle: `len` sites from `start` (wrapping).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// First site (0 ≤ start < G).
    pub start: usize,
    /// Extent θ in sites (≥ 1).
    pub len: usize,
    /// Class-candidate index, or [`MISSING`].
    pub class: u32,
}

impl Run {
    /// The sites of the run, in order, wrapping at `g`.
    pub fn sites(&self, g: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.len).map(move |k| (self.start + k) % g)
    }
}

/// The aspect-candidates of a circular label sequence, in circular order.
/// When every site has the same label the single run starts at 0. Otherwise
/// the list starts with the first run that begins at or after site 0 (a run
/// wrapping past the end is last), so rotating the input rotates the runs.
pub fn circular_runs(labels: &[u32]) -> Vec<Run> {
    let g = labels.len();
    if g == 0 {
        return Vec::new();
    }
    // Find a run boundary: a site whose label differs from its predecessor.
    let first_break = (0..g).find(|&j| labels[j] != labels[(j + g - 1) % g]);
    let Some(b) = first_break else {
        return vec![Run {
            start: 0,
            len: g,
            class: labels[0],
        }];
    };
    let mut runs = Vec::new();
    let mut start = b;
    let mut len = 1;
    for k in 1..g {
        let j = (b + k) % g;
        if labels[j] == labels[(j + g - 1) % g] {
            len += 1;
        } else {
            runs.push(Run {
                start,
                len,
                class: labels[start],
            });
            start = j;
            len = 1;
        }
    }
    runs.push(Run {
        start,
        len,
        class: labels[start],
    });
    // `b` is the first break at or after 0, so runs are already in order of
    // their start, except that the one containing site 0 (if it wraps)
    // starts before `b` only when b == 0. Nothing to rotate.
    runs
}

/// Indices (into `runs`) of the valid aspect-candidates: extent ≥ Θmin and
/// not a missing-view run. When no run is valid, the longest observed runs
/// (all of the greatest length) are taken as valid, so that every object has
/// at least one anchor; the second value says whether that fallback was used.
pub fn valid_runs(runs: &[Run], theta_min: usize) -> (Vec<usize>, bool) {
    let v: Vec<usize> = (0..runs.len())
        .filter(|&i| runs[i].class != MISSING && runs[i].len >= theta_min)
        .collect();
    if !v.is_empty() {
        return (v, false);
    }
    let longest = runs
        .iter()
        .filter(|r| r.class != MISSING)
        .map(|r| r.len)
        .max()
        .unwrap_or(0);
    let v = (0..runs.len())
        .filter(|&i| runs[i].class != MISSING && runs[i].len == longest)
        .collect();
    (v, true)
}

/// The region between two consecutive valid candidates `a` and `b` (in
/// circular order): the sites strictly after `a` and before `b`. With a
/// single valid candidate, `a == b` and the region is the rest of the
/// circle.
pub fn gap_sites(a: &Run, b: &Run, g: usize) -> Vec<usize> {
    let from = (a.start + a.len) % g;
    let n = if a == b {
        g - a.len
    } else {
        (b.start + g - from) % g
    };
    (0..n).map(|k| (from + k) % g).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_join_across_the_wrap() {
        // 1 1 2 2 2 1 : the last 1 joins the first two.
        let r = circular_runs(&[1, 1, 2, 2, 2, 1]);
        assert_eq!(
            r,
            vec![
                Run {
                    start: 2,
                    len: 3,
                    class: 2
                },
                Run {
                    start: 5,
                    len: 3,
                    class: 1
                },
            ]
        );
        assert_eq!(r[1].sites(6).collect::<Vec<_>>(), vec![5, 0, 1]);
    }

    #[test]
    fn single_run_and_plain_runs() {
        assert_eq!(
            circular_runs(&[4, 4, 4]),
            vec![Run {
                start: 0,
                len: 3,
                class: 4
            }]
        );
        let r = circular_runs(&[1, 2, 2, 3]);
        assert_eq!(r.len(), 3);
        assert_eq!(
            r[0],
            Run {
                start: 0,
                len: 1,
                class: 1
            }
        );
        assert_eq!(
            r[2],
            Run {
                start: 3,
                len: 1,
                class: 3
            }
        );
    }

    #[test]
    fn fallback_takes_all_longest_runs() {
        let r = circular_runs(&[1, 1, 2, 3, 3, 4]);
        let (v, fallback) = valid_runs(&r, 4);
        assert!(fallback);
        assert_eq!(
            v.iter().map(|&i| r[i].class).collect::<Vec<_>>(),
            vec![1, 3]
        );
    }

    #[test]
    fn gap_between_candidates_wraps() {
        let a = Run {
            start: 5,
            len: 2,
            class: 0,
        };
        let b = Run {
            start: 1,
            len: 2,
            class: 1,
        };
        assert_eq!(gap_sites(&a, &b, 8), vec![7, 0]);
        assert_eq!(gap_sites(&a, &a, 8), vec![7, 0, 1, 2, 3, 4]);
    }
}
