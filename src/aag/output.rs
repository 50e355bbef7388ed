//! What the builder returns, for both viewing spaces: the AAG of each
//! object (cleaned labels, aspects with links, census, phase statistics)
//! and the model base's shared ASSOC_TABLE.

use serde::{Deserialize, Serialize};

use super::assoc::AssocTable;
use super::census::Census;
use super::{BuilderConfig, ClassId};
use crate::labels::{ClassCandidate, FeatureScale, Topology};

/// A link from an aspect to a neighbouring one: the aspect's index in
/// [`ObjectAag::aspects`] and the link weight W (on the circle, the number
/// of boundaries the two share: 1, or 2 when only two aspects exist; on the
/// sphere W(α₁, α₂) = min(|S₁|, |S₂|), S_i the sites of α_i with a
/// neighbour in the other).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Index of the neighbouring aspect.
    pub aspect: usize,
    /// Length of the common boundary.
    pub weight: f64,
}

/// An aspect of the AAG: a node of the graph (Section II). Its id is its
/// index in [`ObjectAag::aspects`] (the position in the circular list, or
/// in site order on the sphere); its class's feature vector is
/// [`BuildOutput::class`]`(class_index)`, its links
/// [`ObjectAag::neighbours`] and, on the sphere, its sites
/// [`ObjectAag::aspect_sites`]. Twelve bytes and no allocation of its own
/// (issue #16: a 10⁶-site build makes ≈ 170 k of them; the file's form,
/// with the feature vector and the links, is
/// [`AspectDocument`](super::document::AspectDocument)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Aspect {
    /// Index of the class in the model base's class-candidate list.
    pub class_index: ClassId,
    /// First site (on the sphere, the smallest site id).
    pub start: u32,
    /// Extent θ (ω on the sphere) in sites.
    pub extent: u32,
}

/// The links between an object's aspects and, on the sphere, the aspects'
/// sites, each in one list for the whole object (no list per aspect).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct AspectGraph(Graph);

/// How an [`AspectGraph`] holds its links.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
enum Graph {
    /// Round the circle: each aspect is linked to the one before and the
    /// one after it in circular order (W = 1), to the other one with W = 2
    /// when there are two, and to none when there is one. Nothing stored.
    #[default]
    Circle,
    /// Listed (the sphere): aspect `a`'s links are
    /// `links[link_ends[a - 1]..link_ends[a]]` (from 0 for `a` = 0) as
    /// (neighbour, W), ascending by neighbour; its sites likewise in
    /// `sites`, ascending.
    Listed {
        link_ends: Vec<u32>,
        links: Vec<(u32, u32)>,
        site_ends: Vec<u32>,
        sites: Vec<u32>,
    },
}

impl AspectGraph {
    /// The circle's graph: links follow from the aspects' order.
    pub fn circle() -> Self {
        AspectGraph(Graph::Circle)
    }

    /// A listed graph, aspect by aspect: `links` its (neighbour, W) pairs
    /// and `sites` its sites.
    pub fn listed<L, S>(aspects: impl IntoIterator<Item = (L, S)>) -> Self
    where
        L: IntoIterator<Item = (u32, u32)>,
        S: IntoIterator<Item = u32>,
    {
        let (mut link_ends, mut links, mut site_ends, mut sites) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (l, s) in aspects {
            links.extend(l);
            sites.extend(s);
            link_ends.push(links.len() as u32);
            site_ends.push(sites.len() as u32);
        }
        AspectGraph(Graph::Listed {
            link_ends,
            links,
            site_ends,
            sites,
        })
    }

    /// The links of aspect `a` of `n`.
    fn neighbours(&self, a: usize, n: usize) -> Neighbours<'_> {
        match &self.0 {
            Graph::Circle => {
                let link = |aspect, weight| Link { aspect, weight };
                let (links, k) = match n {
                    0 | 1 => ([link(0, 0.0), link(0, 0.0)], 0),
                    2 => ([link(1 - a.min(1), 2.0), link(0, 0.0)], 1),
                    _ => ([link((a + n - 1) % n, 1.0), link((a + 1) % n, 1.0)], 2),
                };
                Neighbours::Circle(links.into_iter().take(k))
            }
            Graph::Listed {
                link_ends, links, ..
            } => Neighbours::Listed(range_of(link_ends, links, a).iter()),
        }
    }

    /// The listed sites of aspect `a` (`None` on the circle).
    fn sites(&self, a: usize) -> Option<&[u32]> {
        match &self.0 {
            Graph::Circle => None,
            Graph::Listed {
                site_ends, sites, ..
            } => Some(range_of(site_ends, sites, a)),
        }
    }
}

/// Item `a`'s part of a list cut at `ends` (empty past the end).
fn range_of<'a, T>(ends: &[u32], items: &'a [T], a: usize) -> &'a [T] {
    let from = if a == 0 {
        0
    } else {
        ends.get(a - 1).copied().unwrap_or(0)
    };
    let to = ends.get(a).copied().unwrap_or(from);
    items.get(from as usize..to as usize).unwrap_or(&[])
}

/// The links of one aspect ([`ObjectAag::neighbours`]).
pub enum Neighbours<'a> {
    /// Derived from the circular order.
    Circle(std::iter::Take<std::array::IntoIter<Link, 2>>),
    /// Listed.
    Listed(std::slice::Iter<'a, (u32, u32)>),
}

impl Iterator for Neighbours<'_> {
    type Item = Link;

    fn next(&mut self) -> Option<Link> {
        match self {
            Neighbours::Circle(it) => it.next(),
            Neighbours::Listed(it) => it.next().map(|&(b, w)| Link {
                aspect: b as usize,
                weight: w as f64,
            }),
        }
    }
}

/// What the phases did on one object.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PhaseStats {
    /// Aspect-candidates of the raw data (Phase I).
    pub candidates: usize,
    /// Valid aspect-candidates of the raw data (the anchors).
    pub valid_candidates: usize,
    /// Error regions between the anchors.
    pub regions: usize,
    /// Regions merged in Phase II.
    #[serde(alias = "phase2_regions")]
    pub phase2_merges: usize,
    /// Sites relabelled in Phase II.
    pub phase2_sites: usize,
    /// Large regions resolved by rule 1.
    pub rule1: usize,
    /// Large regions resolved by rule 2.
    pub rule2: usize,
    /// Aspect-candidates grown by rule 3 and kept.
    pub rule3_grown: usize,
    /// Decision boundaries taken between different classes (on the sphere,
    /// compromise decisions).
    pub boundaries: usize,
    /// Of those, the ones where the ASSOC boundary was taken.
    pub assoc_boundaries: usize,
    /// Sites inside regions where a decision boundary was taken (numerator
    /// of O.D.B.).
    pub odb_sites: usize,
    /// True when no candidate reached Θmin and the largest ones were taken
    /// as valid.
    pub fallback_anchor: bool,
}

/// The AAG of one object.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectAag {
    /// Object name.
    pub object: String,
    /// The viewing space.
    pub topology: Topology,
    /// Raw class-candidate per site (`None` for a missing view).
    pub raw: Vec<Option<ClassId>>,
    /// Cleaned class-candidate per site.
    pub labels: Vec<ClassId>,
    /// Labels the actual pass gives when decision boundaries ignore the
    /// ASSOC_TABLE (for Err. redn.).
    pub labels_without_assoc: Vec<ClassId>,
    /// The aspects (an aspect's id is its index).
    pub aspects: Vec<Aspect>,
    /// Their links and, on the sphere, their sites.
    pub graph: AspectGraph,
    /// Error census of the raw data.
    pub census: Census,
    /// What the phases did.
    pub stats: PhaseStats,
}

impl ObjectAag {
    /// Sites that were missing in the input and were filled.
    pub fn filled(&self) -> Vec<usize> {
        (0..self.raw.len())
            .filter(|&j| self.raw[j].is_none())
            .collect()
    }

    /// The links of aspect `a` (an index into [`ObjectAag::aspects`]).
    pub fn neighbours(&self, a: usize) -> Neighbours<'_> {
        self.graph.neighbours(a, self.aspects.len())
    }

    /// The sites of aspect `a`, ascending, where they are listed (on the
    /// sphere); `None` where they are the arc `start..start + extent`
    /// round the circle.
    pub fn aspect_sites(&self, a: usize) -> Option<&[u32]> {
        self.graph.sites(a)
    }
}

/// The AAGs of a model base with its shared ASSOC_TABLE.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOutput {
    /// The class-candidates 𝒞 of the model base, sorted; index = id.
    pub classes: Vec<ClassCandidate>,
    /// The normalisation of d.
    pub scale: FeatureScale,
    /// One AAG per object, in input order.
    pub objects: Vec<ObjectAag>,
    /// ASSOC_TABLE after Phase II.
    pub assoc_phase2: AssocTable,
    /// ASSOC_TABLE after Phase III (final).
    pub assoc: AssocTable,
    /// Parameters used.
    pub config: BuilderConfig,
}

impl BuildOutput {
    /// The feature vector of class `i`.
    pub fn class(&self, i: ClassId) -> &ClassCandidate {
        &self.classes[i.index()]
    }

    /// d(i, j) between classes.
    pub fn distance(&self, i: ClassId, j: ClassId) -> f64 {
        self.scale
            .distance(&self.classes[i.index()], &self.classes[j.index()])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn object(n: usize, graph: AspectGraph) -> ObjectAag {
        ObjectAag {
            object: "t".into(),
            topology: Topology::Circle { sites: n },
            raw: Vec::new(),
            labels: Vec::new(),
            labels_without_assoc: Vec::new(),
            aspects: vec![
                Aspect {
                    class_index: ClassId::new(0),
                    start: 0,
                    extent: 1,
                };
                n
            ],
            graph,
            census: Census::default(),
            stats: PhaseStats::default(),
        }
    }

    fn links(o: &ObjectAag, a: usize) -> Vec<(usize, f64)> {
        o.neighbours(a).map(|l| (l.aspect, l.weight)).collect()
    }

    #[test]
    fn circle_links_follow_the_order() {
        assert!(links(&object(1, AspectGraph::circle()), 0).is_empty());
        let two = object(2, AspectGraph::circle());
        assert_eq!(links(&two, 0), [(1, 2.0)]);
        assert_eq!(links(&two, 1), [(0, 2.0)]);
        let four = object(4, AspectGraph::circle());
        assert_eq!(links(&four, 0), [(3, 1.0), (1, 1.0)]);
        assert_eq!(links(&four, 3), [(2, 1.0), (0, 1.0)]);
        assert_eq!(four.aspect_sites(0), None);
    }

    #[test]
    fn listed_links_and_sites_are_each_aspects_own() {
        let graph = AspectGraph::listed([
            (vec![(1, 3), (2, 1)], vec![0, 4]),
            (vec![], vec![1]),
            (vec![(0, 1)], vec![2, 3, 5]),
        ]);
        let o = object(3, graph);
        assert_eq!(links(&o, 0), [(1, 3.0), (2, 1.0)]);
        assert!(links(&o, 1).is_empty());
        assert_eq!(links(&o, 2), [(0, 1.0)]);
        assert_eq!(o.aspect_sites(0), Some(&[0, 4][..]));
        assert_eq!(o.aspect_sites(1), Some(&[1][..]));
        assert_eq!(o.aspect_sites(2), Some(&[2, 3, 5][..]));
        // Past the end: nothing, not a panic.
        assert!(links(&o, 7).is_empty());
        assert_eq!(o.aspect_sites(7), Some(&[][..]));
    }
}
