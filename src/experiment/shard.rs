//! Splitting a run into shards (`--shard I/N`, issue #16): shard I of N
//! takes a contiguous, disjoint slice of the items (data sets, trials) by
//! their global index, so every item is computed exactly as in the
//! unsharded run and the slices of shards 1..N cover 0..n once, in order.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
}

/// Most shards a run may be split into.
pub const MAX_SHARDS: usize = 100_000;

impl Shard {
    /// Shard `index` of `count`: an error unless 1 ≤ index ≤ count ≤
    /// [`MAX_SHARDS`].
    pub fn new(index: usize, count: usize) -> Result<Self> {
        let bad = |reason: String| Error::Config {
            name: "--shard",
            reason,
        };
        if count == 0 {
            return Err(bad("N (the number of shards) must be at least 1".into()));
        }
        if count > MAX_SHARDS {
            return Err(bad(format!("N = {count} is above {MAX_SHARDS}")));
        }
        if index == 0 || index > count {
            return Err(bad(format!(
                "I must be 1..={count} (shards are numbered from 1), got {index}"
            )));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || Error::Config {
            name: "--shard",
            reason: format!("expected I/N with whole numbers, e.g. 2/4, got `{s}`"),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i: usize = i.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n)
    }

    /// This shard's slice of `n` items: `[(I−1)·n/N, I·n/N)`. The slices of
    /// shards 1..=N are disjoint, contiguous and cover `0..n` in order;
    /// their lengths differ by at most one (a shard of more shards than
    /// items may be empty).
    pub fn range(&self, n: usize) -> Range<usize> {
        let at = |i: usize| (i as u128 * n as u128 / self.count as u128) as usize;
        at(self.index - 1)..at(self.index)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_item_once_in_order() {
        for n in [0usize, 1, 3, 7, 100, 101] {
            for count in [1usize, 2, 3, 4, 7, 150] {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard::new(index, count).expect("valid").range(n);
                    assert_eq!(r.start, next, "n {n} shard {index}/{count}");
                    assert!(r.len() <= n / count + 1);
                    next = r.end;
                }
                assert_eq!(next, n);
            }
        }
    }

    #[test]
    fn bad_shards_are_refused_with_the_reason() {
        for s in [
            "0/4", "5/4", "1/0", "0/0", "x/4", "1/", "3", "-1/4", "1/4/2",
        ] {
            let e = Shard::parse(s).expect_err(s).to_string();
            assert!(e.contains("--shard"), "{s}: {e}");
        }
        assert_eq!(
            Shard::parse("2/4").expect("ok"),
            Shard { index: 2, count: 4 }
        );
        assert_eq!(Shard::parse("4/4").expect("ok").range(8), 6..8);
    }
}
