//! Phase I on the sphere: aspect-candidates are the connected components
//! of equal labels over the site graph (breadth-first search in site order,
//! the graph version of Horn's raster scan); links W(α₁, α₂) =
//! min(|S₁|, |S₂|) with S_i the sites of α_i that have a neighbour in the
//! other; error regions are the maximal connected groups of non-valid
//! candidates (one small candidate or several adjacent small ones).

use std::collections::{BTreeSet, HashMap, VecDeque};

use crate::aag::builder::{Candidate, Region};
use crate::aag::output::{Aspect, AspectGraph};
use crate::aag::ClassId;
use crate::viewspace::GeodesicSphere;

/// Connected components of equal labels over the site graph: the
/// component of each site and the components (class, sites ascending), in
/// the order of their smallest site.
pub fn components(labels: &[ClassId], sphere: &GeodesicSphere) -> (Vec<u32>, Vec<Candidate>) {
    let n = labels.len();
    let mut comp = vec![u32::MAX; n];
    let mut out = Vec::new();
    let mut queue = VecDeque::new();
    for s in 0..n {
        if comp[s] != u32::MAX {
            continue;
        }
        let id = out.len() as u32;
        let mut sites = vec![s];
        comp[s] = id;
        queue.push_back(s);
        while let Some(a) = queue.pop_front() {
            for &b in sphere.neighbours(a) {
                let b = b as usize;
                if comp[b] == u32::MAX && labels[b] == labels[s] {
                    comp[b] = id;
                    sites.push(b);
                    queue.push_back(b);
                }
            }
        }
        sites.sort_unstable();
        out.push(Candidate {
            class: labels[s],
            sites,
        });
    }
    (comp, out)
}

/// |S(α→β)|: for each ordered pair of adjacent components, the number of
/// sites of α with a neighbour in β.
fn boundary_counts(comp: &[u32], sphere: &GeodesicSphere) -> HashMap<(u32, u32), u32> {
    let mut counts: HashMap<(u32, u32), u32> = HashMap::new();
    let mut seen: Vec<u32> = Vec::with_capacity(6);
    for (a, &ca) in comp.iter().enumerate() {
        seen.clear();
        for &b in sphere.neighbours(a) {
            let cb = comp[b as usize];
            if cb != ca && !seen.contains(&cb) {
                seen.push(cb);
                *counts.entry((ca, cb)).or_insert(0) += 1;
            }
        }
    }
    counts
}

/// Links W(α, β) = min(|S_α|, |S_β|) of every component, sorted by
/// neighbour.
pub(crate) fn links(comp: &[u32], n_comps: usize, sphere: &GeodesicSphere) -> Vec<Vec<(u32, u32)>> {
    let counts = boundary_counts(comp, sphere);
    let mut out = vec![Vec::new(); n_comps];
    for (&(a, b), &n) in &counts {
        let m = counts.get(&(b, a)).copied().unwrap_or(0);
        out[a as usize].push((b, n.min(m)));
    }
    for l in out.iter_mut() {
        l.sort_unstable();
    }
    out
}

/// The error regions of candidates `cands` (with `valid` marking anchors),
/// in the order of their first candidate.
pub(crate) fn regions(cands: &[Candidate], valid: &[bool], sphere: &GeodesicSphere) -> Vec<Region> {
    let mut comp = vec![0u32; sphere.len()];
    for (k, c) in cands.iter().enumerate() {
        for &s in &c.sites {
            comp[s] = k as u32;
        }
    }
    let cand_links = links(&comp, cands.len(), sphere);
    let mut region_of = vec![u32::MAX; cands.len()];
    let mut out: Vec<Region> = Vec::new();
    for k in 0..cands.len() {
        if valid[k] || region_of[k] != u32::MAX {
            continue;
        }
        let id = out.len() as u32;
        let mut members = vec![k];
        region_of[k] = id;
        let mut i = 0;
        while i < members.len() {
            let m = members[i];
            i += 1;
            for &(b, _) in &cand_links[m] {
                let b = b as usize;
                if !valid[b] && region_of[b] == u32::MAX {
                    region_of[b] = id;
                    members.push(b);
                }
            }
        }
        let anchors: BTreeSet<usize> = members
            .iter()
            .flat_map(|&m| cand_links[m].iter().map(|&(b, _)| b as usize))
            .filter(|&b| valid[b])
            .collect();
        let mut sites: Vec<usize> = members
            .iter()
            .flat_map(|&m| cands[m].sites.iter().copied())
            .collect();
        sites.sort_unstable();
        let mut classes: Vec<ClassId> = anchors.iter().map(|&a| cands[a].class).collect();
        classes.sort_unstable();
        classes.dedup();
        out.push(Region {
            members,
            sites,
            anchors: anchors.into_iter().collect(),
            classes,
        });
    }
    out
}

/// The aspects (connected components) of cleaned labels, with links.
pub fn aspects_of(labels: &[ClassId], sphere: &GeodesicSphere) -> (Vec<Aspect>, AspectGraph) {
    let (comp, comps) = components(labels, sphere);
    let l = links(&comp, comps.len(), sphere);
    let aspects = comps
        .iter()
        .map(|c| Aspect {
            class_index: c.class,
            start: c.sites.first().copied().unwrap_or(0) as u32,
            extent: c.sites.len() as u32,
        })
        .collect();
    let graph = AspectGraph::listed(
        l.iter()
            .zip(&comps)
            .map(|(l, c)| (l.iter().copied(), c.sites.iter().map(|&s| s as u32))),
    );
    (aspects, graph)
}
