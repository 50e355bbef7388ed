//! The 1-DOF viewing circle's part of the builder ([`CircleStrategy`]):
//! aspect-candidates are circular runs, error regions are the gaps between
//! consecutive valid candidates, and a region is cut by single decision
//! boundaries with prefix sums (Fig. 7; [`super::boundary`]).
//!
//! Reading of Fig. 7 (docs/algorithm.md has the evidence): Phase III's
//! logical pass takes its decisions with the ASSOC_TABLE as Phase II left
//! it and only adds counts; the actual pass recomputes every decision with
//! the table frozen after the logical pass. Decisions therefore do not
//! depend on the order in which regions or objects are visited, so rotating
//! an object's data rotates its AAG.

use super::boundary::{decision_boundary, CostModel};
use super::builder::{Candidate, Histogram, Pass, Region, Strategy};
use super::candidates::{circular_runs_map, circular_runs_map_n, linear_runs};
use super::decode::Decoder;
use super::output::{Aspect, AspectGraph, PhaseStats};
use super::sites::{Arc, SiteSet, MAX_CIRCLE_SITES};
use super::{ClassId, MISSING};
use crate::error::{Error, Result};
use crate::labels::{RawAspectData, Topology};

/// The builder's strategy on the turntable circle (1-DOF).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CircleStrategy;

impl Strategy for CircleStrategy {
    type Sites = Arc;

    fn check(&self, o: &RawAspectData) -> Result<()> {
        if o.sites.len() > MAX_CIRCLE_SITES {
            return Err(Error::Config {
                name: "topology",
                reason: format!(
                    "object `{}` has {} sites: the 1-DOF builder takes at most {MAX_CIRCLE_SITES}",
                    o.object,
                    o.sites.len()
                ),
            });
        }
        if matches!(o.topology, Topology::Circle { .. }) {
            return Ok(());
        }
        Err(Error::Config {
            name: "topology",
            reason: format!(
                "object `{}` is on a {}: the 1-DOF builder needs a circle",
                o.object, o.topology
            ),
        })
    }

    fn candidates(&self, labels: &[ClassId]) -> Vec<Candidate<Arc>> {
        let g = labels.len();
        circular_runs_map(labels, |r| Candidate {
            class: r.class,
            sites: Arc::new(r.start, r.len, g),
        })
    }

    /// The gap between each pair of consecutive valid candidates (the rest
    /// of the circle when there is one), left anchor first.
    fn regions(&self, cands: &[Candidate<Arc>], valid: &[bool], g: usize) -> Vec<Region<Arc>> {
        let n = cands.len();
        // The candidates strictly between a and b round the circle (all
        // but a when a = b).
        let between = |a: usize, b: usize| (b + n - a - 1) % n;
        // Each valid candidate with the next one round the circle (itself
        // when it is the only one), without a list of the valid ones:
        // counted first, so the list is allocated once at its size.
        let anchors = || valid.iter().enumerate().filter(|(_, &v)| v).map(|(k, _)| k);
        let (Some(first), Some(last)) = (anchors().next(), anchors().next_back()) else {
            return Vec::new();
        };
        let mut count = usize::from(between(last, first) != 0);
        let mut prev = first;
        for k in anchors().skip(1) {
            count += usize::from(k - prev > 1);
            prev = k;
        }
        let mut out = Vec::with_capacity(count);
        let mut push = |a: usize, b: usize| {
            // The members and their sites: one arc of each.
            let members = Arc::new((a + 1) % n, between(a, b), n);
            if members.is_empty() {
                return;
            }
            let mut len = 0;
            members.for_each(|m| len += cands[m].len());
            let sites = Arc::new(cands[members.first()].sites.first(), len, g);
            let mut classes = vec![cands[a].class, cands[b].class];
            classes.sort_unstable();
            classes.dedup();
            out.push(Region {
                members,
                sites,
                anchors: vec![a, b],
                classes,
            });
        };
        let mut prev = first;
        for k in anchors().skip(1) {
            push(prev, k);
            prev = k;
        }
        push(last, first);
        out
    }

    fn aspects(&self, labels: &[ClassId]) -> (Vec<Aspect>, AspectGraph) {
        (aspects_of(labels), AspectGraph::circle())
    }

    /// 𝒢_α: the candidates of the region and its two anchors within
    /// `radius` sites of α.
    fn near_same_class(
        &self,
        reg: &Region<Arc>,
        m: usize,
        cands: &[Candidate<Arc>],
        radius: usize,
    ) -> bool {
        // Each member with its offset from the region's first site.
        let mut offsets = Vec::with_capacity(reg.members.len());
        let mut off = 0usize;
        let mut at = None;
        reg.members.for_each(|k| {
            if k == m && at.is_none() {
                at = Some(offsets.len());
            }
            offsets.push((k, off));
            off += cands[k].len();
        });
        let (o, len, c) = (offsets[at.unwrap_or(0)].1, cands[m].len(), cands[m].class);
        let lo = o as isize - radius as isize;
        let hi = (o + len + radius) as isize;
        let near_inner = offsets.iter().any(|&(k, o2)| {
            o2 != o
                && cands[k].class == c
                && (o2 as isize) < hi
                && ((o2 + cands[k].len()) as isize) > lo
        });
        let (left, right) = ends(reg, cands);
        near_inner || (left == c && lo < 0) || (right == c && hi > reg.sites.len() as isize)
    }

    fn boundary(
        &self,
        pass: &Pass,
        reg: &Region<Arc>,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) {
        let (left, right) = ends_of(pass, reg, labels);
        let obs = reg.sites.gather(pass.raw);
        let b = split(&obs, left, right, pass.model, st);
        reg.sites.head(b).fill(labels, left);
        reg.sites.tail(b).fill(labels, right);
    }

    /// On the circle the region goes to its two neighbours, split by one
    /// decision boundary when they differ.
    fn rule2(
        &self,
        pass: &Pass,
        reg: &Region<Arc>,
        _grow: &[ClassId],
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) {
        self.boundary(pass, reg, labels, st);
    }

    fn rule3(
        &self,
        pass: &Pass,
        reg: &Region<Arc>,
        hist: &Histogram,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) {
        let (left, right) = ends_of(pass, reg, labels);
        let obs = reg.sites.gather(pass.raw);
        let part = grow_and_split(&obs, left, right, hist, pass, st);
        reg.sites.scatter(labels, &part);
    }

    /// The region's sites decoded between its two anchors.
    fn decode(
        &self,
        pass: &Pass,
        dec: &Decoder,
        reg: &Region<Arc>,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) -> bool {
        let (left, right) = ends_of(pass, reg, labels);
        let obs = reg.sites.gather(pass.raw);
        let part = dec.decode(&obs, left, right);
        st.boundaries += 1;
        st.odb_sites += obs.len();
        if pass.model.rule.uses_assoc() {
            st.assoc_boundaries += 1;
        }
        reg.sites.scatter(labels, &part);
        true
    }

    /// Never needed on the circle (every region has two anchors); fills
    /// from the previous labelled site for safety.
    fn fill_unlabelled(&self, labels: &mut [ClassId]) {
        let g = labels.len();
        let Some(first) = (0..g).find(|&s| labels[s] != MISSING) else {
            labels.fill(ClassId::new(0));
            return;
        };
        for k in 1..g {
            let s = (first + k) % g;
            if labels[s] == MISSING {
                labels[s] = labels[(s + g - 1) % g];
            }
        }
    }
}

/// The classes of a circle region's left and right anchors.
fn ends(reg: &Region<Arc>, cands: &[Candidate<Arc>]) -> (ClassId, ClassId) {
    let a = reg.anchors[0];
    let b = reg.anchors.last().copied().unwrap_or(a);
    (cands[a].class, cands[b].class)
}

/// The classes around a region during a pass: the labels of the sites just
/// before and after it (its anchors, which no pass relabels).
fn ends_of(pass: &Pass, reg: &Region<Arc>, labels: &[ClassId]) -> (ClassId, ClassId) {
    let g = pass.raw.len();
    let (first, last) = (reg.sites.first(), reg.sites.last());
    (labels[(first + g - 1) % g], labels[(last + 1) % g])
}

/// Rule 3 on a region observed as `obs` between `left` and `right`: region
/// growing for classes with entries ≥ T4 (by decreasing entry, then class),
/// undone when the grown candidate stays below Θmin; then step 5, single
/// decision boundaries between consecutive anchors.
fn grow_and_split(
    obs: &[ClassId],
    left: ClassId,
    right: ClassId,
    hist: &Histogram,
    pass: &Pass,
    st: &mut PhaseStats,
) -> Vec<ClassId> {
    let cfg = pass.cfg;
    let d = obs.len();
    let mut entries: Vec<(ClassId, f64)> = hist.counts.keys().map(|&c| (c, hist.h(c))).collect();
    entries.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
    let mut claim: Vec<Option<ClassId>> = vec![None; d];
    let local = linear_runs(obs);
    let bridge = cfg.rule3_gap();
    for &(c, _) in entries.iter().filter(|&&(_, h)| h >= cfg.t4) {
        let mut seg: Option<(usize, usize)> = None; // [start, end)
        let close =
            |seg: Option<(usize, usize)>, claim: &mut Vec<Option<ClassId>>, st: &mut PhaseStats| {
                if let Some((s, e)) = seg {
                    if e - s >= cfg.theta_min() {
                        for x in claim.iter_mut().take(e).skip(s) {
                            *x = Some(c);
                        }
                        st.rule3_grown += 1;
                    }
                }
            };
        for r in local.iter().filter(|r| r.class == c) {
            if claim[r.start].is_some() {
                close(seg.take(), &mut claim, st);
                continue;
            }
            seg = match seg {
                Some((s, e))
                    if r.start - e <= bridge && claim[e..r.start].iter().all(|x| x.is_none()) =>
                {
                    Some((s, r.start + r.len))
                }
                other => {
                    close(other, &mut claim, st);
                    Some((r.start, r.start + r.len))
                }
            };
        }
        close(seg, &mut claim, st);
    }
    // Step 5: single decision boundaries between consecutive anchors.
    let mut out = vec![left; d];
    let mut k = 0;
    let mut prev = left;
    while k < d {
        if let Some(c) = claim[k] {
            out[k] = c;
            prev = c;
            k += 1;
            continue;
        }
        let s = k;
        while k < d && claim[k].is_none() {
            k += 1;
        }
        let next = if k < d {
            claim[k].unwrap_or(right)
        } else {
            right
        };
        let b = split(&obs[s..k], prev, next, pass.model, st);
        out[s..s + b].fill(prev);
        out[s + b..k].fill(next);
    }
    out
}

/// A single decision boundary over `obs` between `left` and `right`: the
/// sites before the returned position take `left`, the rest `right`;
/// between equal classes the region simply takes that class (position
/// `obs.len()`).
fn split(
    obs: &[ClassId],
    left: ClassId,
    right: ClassId,
    model: &CostModel,
    st: &mut PhaseStats,
) -> usize {
    let d = obs.len();
    if left == right {
        return d;
    }
    let (b, used_assoc) = decision_boundary(obs, left, right, model);
    st.boundaries += 1;
    st.odb_sites += d;
    if used_assoc {
        st.assoc_boundaries += 1;
    }
    b
}

/// The aspects of a cleaned circular label sequence (their links follow
/// from their order: [`AspectGraph::circle`]).
pub(crate) fn aspects_of(labels: &[ClassId]) -> Vec<Aspect> {
    // Each run becomes its aspect as it is found (no list of runs first:
    // 16 bytes per aspect of fresh memory at every build, issue #16).
    circular_runs_map_n(labels, |r, _| Aspect {
        class_index: r.class,
        start: r.start as u32,
        extent: r.len as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults resolved at 200 steps (Θmin 4, Θp 8, N_min 8): the
    /// rules' cases below are written for them, whatever their length.
    fn at200() -> BuilderConfig {
        BuilderConfig::default().at_sites(200).unwrap()
    }
    use crate::aag::builder::build_with;
    use crate::aag::class_id::{c, ids};
    use crate::aag::{build_model_base, BuildOutput, BuilderConfig, DecisionRule, Extent};
    use crate::labels::{FeatureVector, ModelBase};

    /// One object whose sites are the one-feature vectors ⟨x⟩ (None for
    /// a missing view).
    fn object(sites: &[Option<u32>]) -> ModelBase {
        ModelBase::new(vec![RawAspectData {
            object: "t".into(),
            features: vec!["x".into()],
            topology: Topology::Circle { sites: sites.len() },
            sites: sites
                .iter()
                .map(|s| s.map(|x| FeatureVector(vec![x])))
                .collect(),
            truth: None,
            directions: None,
            source: None,
        }])
        .unwrap()
    }

    fn seq(parts: &[(u32, usize)]) -> Vec<Option<u32>> {
        parts
            .iter()
            .flat_map(|&(c, k)| std::iter::repeat_n(Some(c), k))
            .collect()
    }

    /// Cleaned labels as feature values.
    fn clean(mb: &ModelBase, cfg: &BuilderConfig) -> (Vec<u32>, BuildOutput) {
        let out = build_model_base(mb, cfg).unwrap();
        let v = out.objects[0]
            .labels
            .iter()
            .map(|&c| out.class(c).0[0])
            .collect();
        (v, out)
    }

    fn flat(parts: &[(u32, usize)]) -> Vec<u32> {
        seq(parts).into_iter().flatten().collect()
    }

    #[test]
    fn type_i_transition_gets_one_boundary() {
        // Fig. 4(a): A=⟨0⟩ ×10, a 2-site transition ⟨1⟩, B=⟨5⟩ ×10. With
        // the square-error rule ⟨1⟩ is nearer A, so both sites join A.
        let mb = object(&seq(&[(0, 10), (1, 2), (5, 10)]));
        let cfg = BuilderConfig {
            decision_rule: DecisionRule::SquareError,
            ..at200()
        };
        let (v, out) = clean(&mb, &cfg);
        assert_eq!(v, flat(&[(0, 12), (5, 10)]));
        assert_eq!(out.objects[0].stats.boundaries, 1);
        assert_eq!(out.objects[0].stats.odb_sites, 2);
        assert_eq!(out.objects[0].census.counts, [2, 0, 0, 0, 0]);
        // The mismatch rule sees a tie (each site disagrees with both) and
        // puts the boundary in the middle of the region.
        let (v, _) = clean(&mb, &at200());
        assert_eq!(v, flat(&[(0, 11), (5, 11)]));
    }

    #[test]
    fn isolated_region_is_merged_in_phase_ii() {
        // Fig. 4(b) / region A of Fig. 6: A ×10, X, A ×10, B ×10. Phase II
        // merges X into A and records ASSOC[X][A] = 1, so P(A | X) = 1 ≥ T1
        // and X is a Type II error (X is seen once: not a valid class).
        let mb = object(&seq(&[(0, 10), (7, 1), (0, 10), (3, 10)]));
        let (v, out) = clean(&mb, &at200());
        assert_eq!(v, flat(&[(0, 21), (3, 10)]));
        let x = out.classes.iter().position(|c| c.0 == vec![7]).unwrap() as u32;
        let x = c(x);
        let a = out.classes.iter().position(|c| c.0 == vec![0]).unwrap() as u32;
        let a = c(a);
        assert_eq!(out.assoc_phase2.count(x, a), 1);
        assert_eq!(out.objects[0].stats.phase2_merges, 1);
        assert_eq!(out.objects[0].census.counts, [0, 1, 0, 0, 0]);
    }

    #[test]
    fn large_region_of_the_neighbours_class_is_merged_by_rule_1() {
        // Fig. 4(c): A ×10 | X A A Y A A A Z | A ×10 | B ×10. The region has
        // 8 sites (≥ Θmin), A is 5/8 = 0.625 ≥ T2 of it, and both
        // neighbours are A: rule 1 merges everything.
        let mb = object(&seq(&[
            (0, 10),
            (7, 1),
            (0, 2),
            (8, 1),
            (0, 3),
            (9, 1),
            (0, 10),
            (3, 10),
        ]));
        let (v, out) = clean(&mb, &at200());
        assert_eq!(v, flat(&[(0, 28), (3, 10)]));
        assert_eq!(out.objects[0].stats.rule1, 1);
    }

    #[test]
    fn rule_3_grows_an_aspect_inside_a_region() {
        // Region D of Fig. 6: A ×10 | C C X C C Y C C | B ×10. C (6/8) is
        // neither neighbour's class, so rules 1 and 2 fail; rule 3 chains
        // the C fragments across 1-site gaps into an 8-site aspect.
        let mb = object(&seq(&[
            (0, 10),
            (2, 2),
            (7, 1),
            (2, 2),
            (8, 1),
            (2, 2),
            (5, 10),
        ]));
        let (v, out) = clean(&mb, &at200());
        assert_eq!(v, flat(&[(0, 10), (2, 8), (5, 10)]));
        assert_eq!(out.objects[0].stats.rule3_grown, 1);
        assert_eq!(out.objects[0].aspects.len(), 3);
    }

    #[test]
    fn rule_3_undoes_growth_that_stays_small() {
        // A ×10 | C X Y Z W V C | B ×10: the two C sites are 5 apart (more
        // than the rule-3 gap Θmin = 4), each stays below Θmin and is
        // undone; one decision boundary splits the region between A and B.
        let mb = object(&seq(&[
            (0, 10),
            (2, 1),
            (11, 1),
            (12, 1),
            (13, 1),
            (14, 1),
            (15, 1),
            (2, 1),
            (5, 10),
        ]));
        let (v, out) = clean(&mb, &at200());
        assert_eq!(out.objects[0].stats.rule3_grown, 0);
        assert_eq!(out.objects[0].stats.boundaries, 1);
        assert!(v.iter().all(|&x| x == 0 || x == 5));
        assert_eq!(out.objects[0].aspects.len(), 2);
    }

    #[test]
    fn rule_2_gives_a_region_to_its_neighbours() {
        // A ×10 | X A Y A Z W | B ×10: A is 2/6 ≥ T3 of the region (rule 1
        // needs T2 = 0.6), so the region goes to A and B, split by one
        // boundary; no aspect is grown inside.
        let mb = object(&seq(&[
            (0, 10),
            (7, 1),
            (0, 1),
            (8, 1),
            (0, 1),
            (9, 1),
            (10, 1),
            (5, 10),
        ]));
        let (v, out) = clean(&mb, &at200());
        assert_eq!(out.objects[0].stats.rule2, 1);
        assert!(v.iter().all(|&x| x == 0 || x == 5));
        assert_eq!(out.objects[0].aspects.len(), 2);
    }

    #[test]
    fn error_across_the_wrap_is_cleaned() {
        // The isolated X sits at site 0, between the last A run and the
        // first: the circle joins them.
        let mut s = vec![Some(7)];
        s.extend(seq(&[(0, 10), (3, 10), (0, 10)]));
        let (v, out) = clean(&object(&s), &at200());
        assert_eq!(v[0], 0);
        assert_eq!(&v[1..], flat(&[(0, 10), (3, 10), (0, 10)]).as_slice());
        assert_eq!(out.objects[0].aspects.len(), 2);
        let ext: usize = out.objects[0]
            .aspects
            .iter()
            .map(|a| a.extent as usize)
            .sum();
        assert_eq!(ext, 31);
    }

    #[test]
    fn missing_views_are_filled() {
        let mut s = seq(&[(0, 10)]);
        s.extend([None, None]);
        s.extend(seq(&[(5, 10)]));
        let (v, out) = clean(&object(&s), &at200());
        assert_eq!(out.objects[0].filled(), vec![10, 11]);
        assert_eq!(v, flat(&[(0, 11), (5, 11)]));
        assert_eq!(out.objects[0].census.missing, 2);
    }

    #[test]
    fn no_valid_candidate_falls_back_to_the_longest() {
        let (v, out) = clean(&object(&seq(&[(1, 2), (2, 1), (3, 2), (4, 1)])), &at200());
        assert!(out.objects[0].stats.fallback_anchor);
        assert!(v.iter().all(|&x| x == 1 || x == 3), "{v:?}");
    }

    #[test]
    fn regions_are_the_gaps_between_anchors_and_wrap() {
        // Runs: 0×3 (sites 0-2), 1×1, 2×5, 3×1 (site 9), 4×2 (10-11) joining
        // nothing; anchors (≥ Θmin = 4): the 2×5 only.
        let labels = ids(&[0, 0, 0, 1, 2, 2, 2, 2, 2, 3, 4, 4]);
        let s = CircleStrategy;
        let cands = s.candidates(&labels);
        let valid: Vec<bool> = cands.iter().map(|c| c.len() >= 4).collect();
        let regions = s.regions(&cands, &valid, labels.len());
        assert_eq!(regions.len(), 1);
        // The rest of the circle, in order from the anchor's end.
        let listed = |r: &Region<Arc>| r.sites.iter().collect::<Vec<usize>>();
        assert_eq!(listed(&regions[0]), vec![9, 10, 11, 0, 1, 2, 3]);
        assert_eq!(regions[0].classes, ids(&[2]));
        // Two anchors: two gaps, each left anchor first.
        let labels = ids(&[5, 5, 5, 5, 1, 6, 6, 6, 6, 2, 3]);
        let cands = s.candidates(&labels);
        let valid: Vec<bool> = cands.iter().map(|c| c.len() >= 4).collect();
        let regions = s.regions(&cands, &valid, labels.len());
        let sites: Vec<Vec<usize>> = regions.iter().map(listed).collect();
        assert_eq!(sites, vec![vec![4], vec![9, 10]]);
        assert_eq!(regions[1].classes, ids(&[5, 6]));
        assert_eq!(regions[1].anchors, vec![2, 0]);
    }

    #[test]
    fn a_short_run_of_a_class_established_in_its_object_is_kept() {
        // 50 sites: Θmin's floor (2) binds. One view of ⟨2⟩ between ⟨1⟩
        // and ⟨3⟩, where ⟨2⟩ also has a run of 5 in the same object; one
        // view of ⟨9⟩, seen nowhere else, between ⟨3⟩ and ⟨1⟩.
        let mut sites = seq(&[(1, 10), (2, 1), (3, 10), (2, 5), (3, 10), (9, 1)]);
        sites.extend(seq(&[(1, 13)]));
        let mb = object(&sites);
        let def = BuilderConfig::default();
        let (kept, _) = clean(&mb, &def);
        assert_eq!(kept[10], 2, "the short true aspect stays");
        assert_eq!(sites.len(), 50);
        assert!(
            kept[36] == 3 || kept[36] == 1,
            "an unestablished single view is still merged: {}",
            kept[36]
        );
        let paper = BuilderConfig {
            short_anchors: crate::aag::ShortAnchors::Off,
            ..def
        };
        let (merged, _) = clean(&mb, &paper);
        assert_ne!(merged[10], 2, "the paper's rule merges it away");
    }

    #[test]
    fn the_decoders_own_minimum_extent_keeps_a_short_aspect_between_long_anchors() {
        // A ×10 | B B B | C ×10 | B ×10 at Θmin 4: the anchors are the three
        // runs of 10, B is a valid class (its run of 10), and the 3-site
        // region lies between A and C (Phase II leaves it). The decoder at
        // Θmin may not create an aspect of 3 sites there, so the region
        // goes to A and C; with its own minimum extent 3 (or 1) the three
        // B views, which the nearly diagonal table explains only as B,
        // are an aspect.
        let sites = seq(&[(0, 10), (1, 3), (2, 10), (1, 10)]);
        let mb = object(&sites);
        let cfg = BuilderConfig {
            decision_rule: DecisionRule::Decode,
            ..at200()
        };
        let (v, _) = clean(&mb, &cfg);
        assert!(
            v[10..13].iter().all(|&x| x == 0 || x == 2),
            "at Θmin the region is split between its anchors: {v:?}"
        );
        for m in [1, 3] {
            let short = BuilderConfig {
                decode_min_extent: Some(m),
                ..cfg.clone()
            };
            let (v, _) = clean(&mb, &short);
            assert_eq!(v, flat(&[(0, 10), (1, 3), (2, 10), (1, 10)]), "m = {m}");
        }
        // A minimum extent of 0 is refused.
        let zero = BuilderConfig {
            decode_min_extent: Some(0),
            ..cfg
        };
        assert!(matches!(
            build_model_base(&mb, &zero),
            Err(Error::Config {
                name: "decode_min_extent",
                ..
            })
        ));
    }

    #[test]
    fn rejects_bad_parameters_and_sphere_data() {
        let mb = object(&seq(&[(0, 10)]));
        let bad = BuilderConfig {
            theta_min: Extent::Sites(4),
            theta_p: Extent::Sites(2),
            ..at200()
        };
        assert!(matches!(
            build_model_base(&mb, &bad),
            Err(Error::Config {
                name: "theta_p",
                ..
            })
        ));
        let mut sphere = mb.clone();
        sphere.objects[0].topology = Topology::Geodesic { frequency: 1 };
        sphere.objects[0].sites = vec![Some(FeatureVector(vec![0])); 12];
        assert!(build_with(&sphere, &at200(), &CircleStrategy).is_err());
    }
}
