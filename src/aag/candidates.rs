//! The run-length module: Phase I's clustering on the circle, a 1-D
//! version of Horn's sequential labelling (Section III-B.2). Each maximal
//! run of equal labels is an aspect-candidate; the first and last runs join
//! when their labels are equal, since the viewing space is a circle.
//! [`linear_runs`] is the same over a sequence that does not wrap. These
//! are the crate's only run-length encoders: the builder, the census, the
//! simulator, the report, the experiments and the knowledge base all call
//! them, over class indices or any other label type.

/// An aspect-candidate on the circle: `len` sites from `start` (wrapping).
/// Its label is a class-candidate index by default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run<T = u32> {
    /// First site (0 ≤ start < G).
    pub start: usize,
    /// Extent θ in sites (≥ 1).
    pub len: usize,
    /// The run's label (in the builder a class index, the sentinel
    /// `MISSING` for missing views).
    pub class: T,
}

impl<T> Run<T> {
    /// The sites of the run, in order, wrapping at `g`.
    pub fn sites(&self, g: usize) -> impl Iterator<Item = usize> + '_ {
        // Two plain ranges (to the end of the circle, then from site 0)
        // rather than a modulo per site.
        let end = self.start + self.len;
        (self.start..end.min(g)).chain(0..end.saturating_sub(g))
    }
}

/// The aspect-candidates of a circular label sequence, in circular order.
/// When every site has the same label the single run starts at 0. Otherwise
/// the list starts with the first run that begins at or after site 0 (a run
/// wrapping past the end is last), so rotating the input rotates the runs.
pub fn circular_runs<T: PartialEq + Copy>(labels: &[T]) -> Vec<Run<T>> {
    circular_runs_map(labels, |r| r)
}

/// The number of runs [`circular_runs`] finds in `labels`, without
/// listing them: one pass comparing each site with its predecessor.
pub(crate) fn circular_run_count<T: PartialEq>(labels: &[T]) -> usize {
    match labels {
        [] => 0,
        [first, .., last] if first != last => {
            1 + labels.windows(2).filter(|w| w[0] != w[1]).count()
        }
        _ => labels.windows(2).filter(|w| w[0] != w[1]).count().max(1),
    }
}

/// [`circular_runs`] with each run mapped by `f` as it is found: the
/// builder's candidates are made without an intermediate list of runs.
pub(crate) fn circular_runs_map<T: PartialEq + Copy, U>(
    labels: &[T],
    mut f: impl FnMut(Run<T>) -> U,
) -> Vec<U> {
    circular_runs_map_n(labels, |r, _| f(r))
}

/// [`circular_runs_map`] with the number of runs passed to `f` with each
/// run (the circle's aspects link to their neighbours by it).
pub(crate) fn circular_runs_map_n<T: PartialEq + Copy, U>(
    labels: &[T],
    mut f: impl FnMut(Run<T>, usize) -> U,
) -> Vec<U> {
    let g = labels.len();
    if g == 0 {
        return Vec::new();
    }
    // Find a run boundary: a site whose label differs from its predecessor.
    // One pass over the sites in circular order from the first break,
    // each compared with its predecessor (no modulo per site).
    let first_break = if labels[0] != labels[g - 1] {
        Some(0)
    } else {
        (1..g).find(|&j| labels[j] != labels[j - 1])
    };
    let Some(b) = first_break else {
        return vec![f(
            Run {
                start: 0,
                len: g,
                class: labels[0],
            },
            1,
        )];
    };
    // One run per break: counted first (a pass the compiler vectorises),
    // so the list is allocated once at its size rather than grown by
    // doubling (at 10⁶ sites the doublings copied as much as the list).
    let n = circular_run_count(labels);
    let mut runs = Vec::with_capacity(n);
    let mut start = b;
    let mut len = 1;
    let mut prev = labels[b];
    for j in (b + 1..g).chain(0..b) {
        let l = labels[j];
        if l == prev {
            len += 1;
        } else {
            runs.push(f(
                Run {
                    start,
                    len,
                    class: prev,
                },
                n,
            ));
            start = j;
            len = 1;
            prev = l;
        }
    }
    runs.push(f(
        Run {
            start,
            len,
            class: prev,
        },
        n,
    ));
    // `b` is the first break at or after 0, so runs are already in order of
    // their start, except that the one containing site 0 (if it wraps)
    // starts before `b` only when b == 0. Nothing to rotate.
    runs
}

/// [`circular_runs`] in circular order from the run that holds site 0
/// (the run wrapping past the end, if any, comes first).
pub fn circular_runs_from_zero<T: PartialEq + Copy>(labels: &[T]) -> Vec<Run<T>> {
    let g = labels.len();
    let mut runs = circular_runs(labels);
    if runs.last().is_some_and(|r| r.start + r.len > g) {
        runs.rotate_right(1);
    }
    runs
}

/// Runs of a non-circular sequence, in order.
pub fn linear_runs<T: PartialEq + Copy>(obs: &[T]) -> Vec<Run<T>> {
    let mut runs: Vec<Run<T>> = Vec::new();
    for (j, &o) in obs.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if r.class == o => r.len += 1,
            _ => runs.push(Run {
                start: j,
                len: 1,
                class: o,
            }),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_from_zero_put_the_wrapping_run_first() {
        let starts = |r: Vec<Run<i32>>| {
            r.iter()
                .map(|r| (r.start, r.len, r.class))
                .collect::<Vec<_>>()
        };
        assert_eq!(
            starts(circular_runs_from_zero(&[1, 1, 2, 2, 1])),
            [(4, 3, 1), (2, 2, 2)]
        );
        assert_eq!(starts(circular_runs_from_zero(&[5, 5])), [(0, 2, 5)]);
        assert_eq!(
            starts(circular_runs_from_zero(&[1, 2, 2, 3])),
            [(0, 1, 1), (1, 2, 2), (3, 1, 3)]
        );
        assert!(circular_runs_from_zero::<u8>(&[]).is_empty());
    }

    #[test]
    fn run_count_is_the_number_of_runs() {
        // Every sequence of up to 7 sites over 3 labels.
        for len in 0..=7u32 {
            for code in 0..3u32.pow(len) {
                let labels: Vec<u32> = (0..len).map(|k| code / 3u32.pow(k) % 3).collect();
                assert_eq!(
                    circular_run_count(&labels),
                    circular_runs(&labels).len(),
                    "{labels:?}"
                );
            }
        }
    }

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
}
