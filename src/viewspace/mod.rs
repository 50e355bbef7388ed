//! Viewing spaces: the tessellated sets of sites a sensor visits
//! (paper, Section II). A [`ViewSpace`] is a site graph: the 1-DOF
//! turntable circle ([`Circle`]) and the 3-DOF geodesic sphere
//! ([`GeodesicSphere`]) both implement it, so the builder, the metrics and
//! the baselines are written once over sites, neighbours and edges.

pub mod geodesic;

pub use geodesic::{GeodesicSphere, SiteIndex};

/// A viewing space: `len()` sites numbered from 0, each with its
/// neighbours; the undirected edges are the pairs the smoothness S and the
/// Demerit Coefficient η sum over.
pub trait ViewSpace {
    /// Number of sites G.
    fn len(&self) -> usize;
    /// True when the space has no site.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The neighbours of site `s`.
    fn neighbours(&self, s: usize) -> impl Iterator<Item = usize> + '_;
    /// The edges over which S and η sum, each once, in a fixed order.
    fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_;
}

/// The 1-DOF viewing circle: G turntable steps, site j next to j ± 1
/// (mod G).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Circle {
    /// Number of sites G.
    pub sites: usize,
}

impl ViewSpace for Circle {
    fn len(&self) -> usize {
        self.sites
    }

    fn neighbours(&self, s: usize) -> impl Iterator<Item = usize> + '_ {
        let g = self.sites;
        let both = [(s + g - 1) % g, (s + 1) % g];
        // One neighbour when G = 2, none when G = 1.
        let n = g.saturating_sub(1).min(2);
        both.into_iter().take(n)
    }

    /// (j, j + 1 mod G) for every j: the circular sums of S and η (with
    /// G = 2 both steps between the two sites count; with G = 1 none).
    fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let g = self.sites;
        (0..if g > 1 { g } else { 0 }).map(move |j| (j, (j + 1) % g))
    }
}

impl ViewSpace for GeodesicSphere {
    fn len(&self) -> usize {
        GeodesicSphere::len(self)
    }

    fn neighbours(&self, s: usize) -> impl Iterator<Item = usize> + '_ {
        GeodesicSphere::neighbours(self, s)
            .iter()
            .map(|&b| b as usize)
    }

    /// The undirected edges (a < b), ascending.
    fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        GeodesicSphere::edges(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_sites_neighbours_and_edges() {
        let c = Circle { sites: 5 };
        assert_eq!(c.neighbours(0).collect::<Vec<_>>(), vec![4, 1]);
        assert_eq!(c.edges().count(), 5);
        assert_eq!(c.edges().last(), Some((4, 0)));
        let two = Circle { sites: 2 };
        assert_eq!(two.neighbours(0).collect::<Vec<_>>(), vec![1]);
        assert_eq!(two.edges().count(), 2);
        assert_eq!(Circle { sites: 1 }.edges().count(), 0);
        assert_eq!(Circle { sites: 1 }.neighbours(0).count(), 0);
    }

    #[test]
    fn sphere_edges_match_its_neighbour_lists() {
        let g = GeodesicSphere::new(2).unwrap();
        let total: usize = (0..ViewSpace::len(&g))
            .map(|s| ViewSpace::neighbours(&g, s).count())
            .sum();
        assert_eq!(ViewSpace::edges(&g).count() * 2, total);
    }
}
