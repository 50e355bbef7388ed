//! The site sets of aspect-candidates and error regions (and a circle
//! region's members), one representation per viewing space
//! ([`super::builder::Strategy::Sites`]).
//!
//! On the circle a candidate or region is a run of consecutive sites, so
//! it is held as an [`Arc`] (first site and extent): no list of site
//! indices per candidate, and the phases fill, copy and count over at most
//! two plain slices. Listing every site (8 bytes per site, one allocation
//! per candidate and per region) was most of the 1-DOF builder's memory
//! traffic and page faults at 10⁶ sites (issue #16). On the sphere the
//! sites are listed, ascending (`Vec<usize>`).

use std::ops::Range;

/// A set of sites in the space's order: what the shared phases of the
/// builder do with a candidate's or a region's sites.
pub(crate) trait SiteSet: Clone + std::fmt::Debug + PartialEq + Sync {
    /// Number of sites (the extent θ, or ω on the sphere).
    fn len(&self) -> usize;

    /// True for a set without sites.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `f` on every site, in order.
    fn for_each(&self, f: impl FnMut(usize));

    /// Sets `xs[s] = v` at every site `s`.
    fn fill<T: Copy>(&self, xs: &mut [T], v: T);

    /// Appends `xs[s]` of every site, in order, to `out`.
    fn gather_into<T: Copy>(&self, xs: &[T], out: &mut Vec<T>);

    /// `xs[s]` of every site, in order.
    fn gather<T: Copy>(&self, xs: &[T]) -> Vec<T> {
        let mut out = Vec::with_capacity(self.len());
        self.gather_into(xs, &mut out);
        out
    }

    /// Sets `xs[s_k] = part[k]` for the k-th site `s_k`.
    fn scatter<T: Copy>(&self, xs: &mut [T], part: &[T]);
}

/// `len` consecutive sites from `start` round a circle of `g` sites
/// (wrapping past site g − 1 to site 0). Held as `u32`s, so that a
/// candidate is 16 bytes: the circle's strategy refuses objects of more
/// than `u32::MAX` sites ([`MAX_CIRCLE_SITES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Arc {
    start: u32,
    len: u32,
    g: u32,
}

/// The most sites an object on the circle may have (an [`Arc`] holds
/// site indices as `u32`).
pub(crate) const MAX_CIRCLE_SITES: usize = u32::MAX as usize;

impl Arc {
    /// `len` sites from `start` on a circle of `g` sites; all three at
    /// most [`MAX_CIRCLE_SITES`], `start < g` and `len ≤ g`.
    pub fn new(start: usize, len: usize, g: usize) -> Self {
        debug_assert!(g <= MAX_CIRCLE_SITES && start < g.max(1) && len <= g);
        Arc {
            start: start as u32,
            len: len as u32,
            g: g as u32,
        }
    }

    /// The first `k` sites (k ≤ len).
    pub fn head(&self, k: usize) -> Arc {
        Arc::new(self.first(), k, self.g as usize)
    }

    /// The sites after the first `k` (k ≤ len).
    pub fn tail(&self, k: usize) -> Arc {
        let g = self.g as usize;
        Arc::new((self.first() + k) % g.max(1), SiteSet::len(self) - k, g)
    }

    /// The arc's sites as two index ranges of the circle: up to its end,
    /// then from site 0 (empty unless the arc wraps).
    pub fn ranges(&self) -> [Range<usize>; 2] {
        let (start, g) = (self.start as usize, self.g as usize);
        let end = start + self.len as usize;
        [start..end.min(g), 0..end.saturating_sub(g)]
    }

    /// The sites in order.
    pub fn iter(&self) -> impl Iterator<Item = usize> {
        let [a, b] = self.ranges();
        a.chain(b)
    }

    /// The first site.
    pub fn first(&self) -> usize {
        self.start as usize
    }

    /// The last site (`start` for an empty arc).
    pub fn last(&self) -> usize {
        (self.first() + (self.len as usize).max(1) - 1) % (self.g as usize).max(1)
    }
}

impl SiteSet for Arc {
    fn len(&self) -> usize {
        self.len as usize
    }

    fn for_each(&self, f: impl FnMut(usize)) {
        self.iter().for_each(f);
    }

    fn fill<T: Copy>(&self, xs: &mut [T], v: T) {
        for r in self.ranges() {
            xs[r].fill(v);
        }
    }

    fn gather_into<T: Copy>(&self, xs: &[T], out: &mut Vec<T>) {
        for r in self.ranges() {
            out.extend_from_slice(&xs[r]);
        }
    }

    fn scatter<T: Copy>(&self, xs: &mut [T], part: &[T]) {
        let [a, b] = self.ranges();
        let k = a.len().min(part.len());
        xs[a.start..a.start + k].copy_from_slice(&part[..k]);
        let rest = &part[k..];
        let m = b.len().min(rest.len());
        xs[..m].copy_from_slice(&rest[..m]);
    }
}

impl SiteSet for Vec<usize> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }

    fn for_each(&self, f: impl FnMut(usize)) {
        self.iter().copied().for_each(f);
    }

    fn fill<T: Copy>(&self, xs: &mut [T], v: T) {
        for &s in self {
            xs[s] = v;
        }
    }

    fn gather_into<T: Copy>(&self, xs: &[T], out: &mut Vec<T>) {
        out.extend(self.iter().map(|&s| xs[s]));
    }

    fn scatter<T: Copy>(&self, xs: &mut [T], part: &[T]) {
        for (&s, &v) in self.iter().zip(part) {
            xs[s] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arc_is_the_listed_sites_it_stands_for() {
        // 4 sites from 6 round a circle of 8: 6 7 0 1.
        let arc = Arc::new(6, 4, 8);
        let list: Vec<usize> = arc.iter().collect();
        assert_eq!(list, [6, 7, 0, 1]);
        assert_eq!((arc.first(), arc.last()), (6, 1));
        let xs: Vec<u32> = (10..18).collect();
        assert_eq!(arc.gather(&xs), list.gather(&xs));
        assert_eq!(arc.gather(&xs), [16, 17, 10, 11]);
        let (mut a, mut b) = (vec![0u32; 8], vec![0u32; 8]);
        arc.fill(&mut a, 5);
        list.fill(&mut b, 5);
        assert_eq!(a, b);
        assert_eq!(a, [5, 5, 0, 0, 0, 0, 5, 5]);
        arc.scatter(&mut a, &[1, 2, 3, 4]);
        list.scatter(&mut b, &[1, 2, 3, 4]);
        assert_eq!(a, b);
        assert_eq!(a, [3, 4, 0, 0, 0, 0, 1, 2]);
        let mut seen = Vec::new();
        arc.for_each(|s| seen.push(s));
        assert_eq!(seen, list);
        // Not wrapping, and the whole circle.
        let inner = Arc::new(2, 3, 8);
        assert_eq!(inner.iter().collect::<Vec<_>>(), [2, 3, 4]);
        assert_eq!(inner.last(), 4);
        let whole = Arc::new(3, 8, 8);
        assert_eq!(whole.iter().collect::<Vec<_>>(), [3, 4, 5, 6, 7, 0, 1, 2]);
        assert_eq!(whole.last(), 2);
        assert_eq!(arc.head(1).iter().collect::<Vec<_>>(), [6]);
        assert_eq!(arc.tail(1).iter().collect::<Vec<_>>(), [7, 0, 1]);
        assert_eq!(arc.tail(2).iter().collect::<Vec<_>>(), [0, 1]);
        assert_eq!(arc.tail(4).len(), 0);
        assert_eq!(std::mem::size_of::<Arc>(), 12);
    }
}
