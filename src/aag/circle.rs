//! The 1-DOF AAG construction algorithm on the viewing circle.
//!
//! Reading of Fig. 7 (docs/algorithm.md has the evidence): Phase III's
//! logical pass takes its decisions with the ASSOC_TABLE as Phase II left
//! it and only adds counts; the actual pass recomputes every decision with
//! the table frozen after the logical pass. Decisions therefore do not
//! depend on the order in which regions or objects are visited, so rotating
//! an object's data rotates its AAG.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::assoc::AssocTable;
use super::boundary::{decision_boundary, CostModel};
use super::candidates::{circular_runs, gap_sites, valid_runs, Run, MISSING};
use super::census::{census, Census, ClassStats};
use super::BuilderConfig;
use crate::error::{Error, Result};
use crate::labels::{ClassCandidate, FeatureScale, ModelBase, Topology};

/// A link from an aspect to a neighbouring one: the aspect's index in
/// [`ObjectAag::aspects`] and the link weight (on the circle, the number of
/// boundaries the two share: 1, or 2 when only two aspects exist).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Index of the neighbouring aspect.
    pub aspect: usize,
    /// Length of the common boundary.
    pub weight: f64,
}

/// An aspect of the AAG: a node of the circular list (Section II).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aspect {
    /// Position in the circular list, from 0.
    pub id: usize,
    /// Its class, as a feature vector.
    pub class: ClassCandidate,
    /// Index of the class in the model base's class-candidate list.
    pub class_index: u32,
    /// First site.
    pub start: usize,
    /// Angular extent in sites.
    pub extent: usize,
    /// Neighbouring aspects.
    pub neighbours: Vec<Link>,
}

/// What Phase II and III did on one object.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Phase3Stats {
    /// Pairs of proximal valid candidates merged in Phase II.
    pub phase2_merges: usize,
    /// Sites relabelled in Phase II.
    pub phase2_sites: usize,
    /// Large regions resolved by rule 1.
    pub rule1: usize,
    /// Large regions resolved by rule 2.
    pub rule2: usize,
    /// Aspect-candidates grown by rule 3 and kept.
    pub rule3_grown: usize,
    /// Single decision boundaries taken between two different classes.
    pub boundaries: usize,
    /// Of those, the ones where the ASSOC boundary was taken.
    pub assoc_boundaries: usize,
    /// Sites inside regions where a single decision boundary was taken
    /// (numerator of O.D.B.).
    pub odb_sites: usize,
    /// True when no candidate reached Θmin and the longest ones were taken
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
    /// Raw class-candidate index per site ([`MISSING`] for a missing view).
    pub raw: Vec<u32>,
    /// Cleaned class-candidate index per site.
    pub labels: Vec<u32>,
    /// Labels the actual pass gives when decision boundaries ignore the
    /// ASSOC_TABLE (for Err. redn.).
    pub labels_without_assoc: Vec<u32>,
    /// The aspects, in circular order.
    pub aspects: Vec<Aspect>,
    /// Error census of the raw data.
    pub census: Census,
    /// What the phases did.
    pub stats: Phase3Stats,
}

impl ObjectAag {
    /// Sites that were missing in the input and were filled.
    pub fn filled(&self) -> Vec<usize> {
        (0..self.raw.len())
            .filter(|&j| self.raw[j] == MISSING)
            .collect()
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
    /// The feature vector of class index `i`.
    pub fn class(&self, i: u32) -> &ClassCandidate {
        &self.classes[i as usize]
    }

    /// d(i, j) between class indices.
    pub fn distance(&self, i: u32, j: u32) -> f64 {
        self.scale
            .distance(&self.classes[i as usize], &self.classes[j as usize])
    }
}

/// Builds the AAG of every object of a 1-DOF model base.
pub fn build_model_base(mb: &ModelBase, cfg: &BuilderConfig) -> Result<BuildOutput> {
    cfg.validate()?;
    for o in &mb.objects {
        if !matches!(o.topology, Topology::Circle { .. }) {
            return Err(Error::Config {
                name: "topology",
                reason: format!(
                    "object `{}` is on a {}: the 1-DOF builder needs a circle",
                    o.object, o.topology
                ),
            });
        }
    }
    let mut classes: Vec<ClassCandidate> = mb
        .objects
        .iter()
        .flat_map(|o| o.sites.iter().flatten().cloned())
        .collect();
    classes.sort();
    classes.dedup();
    let index: BTreeMap<&ClassCandidate, u32> = classes
        .iter()
        .enumerate()
        .map(|(i, c)| (c, i as u32))
        .collect();
    let scale = mb.scale();
    let raw: Vec<Vec<u32>> = mb
        .objects
        .iter()
        .map(|o| {
            o.sites
                .iter()
                .map(|s| s.as_ref().map_or(MISSING, |v| index[v]))
                .collect()
        })
        .collect();
    let dist_sq = |i: u32, j: u32| scale.distance_sq(&classes[i as usize], &classes[j as usize]);

    let mut assoc = AssocTable::new(classes.len());
    let mut counted: Vec<Vec<bool>> = raw.iter().map(|r| vec![false; r.len()]).collect();
    let mut stats: Vec<Phase3Stats> = vec![Phase3Stats::default(); raw.len()];

    // Phase I: identification of valid class-candidates; ASSOC[c][c] starts
    // at the extent of c's prominent candidates.
    for (i, r) in raw.iter().enumerate() {
        let g = r.len();
        for run in circular_runs(r) {
            if run.class != MISSING && run.len >= cfg.theta_p {
                assoc.add(run.class, run.class, run.len as u64);
                for s in run.sites(g) {
                    counted[i][s] = true;
                }
            }
        }
    }

    // Phase II: merge proximal valid candidates of one class across small
    // gaps (Types II and III).
    let mut after2: Vec<Vec<u32>> = Vec::with_capacity(raw.len());
    for (i, r) in raw.iter().enumerate() {
        let (labels, merges, sites, fallback) = phase2(r, cfg, &mut assoc, &mut counted[i]);
        stats[i].phase2_merges = merges;
        stats[i].phase2_sites = sites;
        stats[i].fallback_anchor = fallback;
        after2.push(labels);
    }
    let assoc_phase2 = assoc.clone();

    // Phase III, logical pass: decisions with the Phase II table; every
    // site not yet counted is counted as (observed, assigned).
    for (i, l2) in after2.iter().enumerate() {
        let model = CostModel {
            dist_sq: &dist_sq,
            assoc: &assoc_phase2,
            rule: cfg.decision_rule,
            t1: cfg.t1,
            min_support: cfg.assoc_min_support() as u64,
        };
        let (logical, _) = phase3(l2, cfg, &model);
        for (s, (&o, &a)) in raw[i].iter().zip(&logical).enumerate() {
            if !counted[i][s] && o != MISSING {
                assoc.add(o, a, 1);
                counted[i][s] = true;
            }
        }
    }

    // Phase III, actual pass, with the table frozen; and the same without
    // ASSOC estimates, for Err. redn.
    let class_stats = ClassStats::new(&raw, classes.len(), cfg.theta_min);
    let mut objects = Vec::with_capacity(raw.len());
    for (i, l2) in after2.iter().enumerate() {
        let model = CostModel {
            dist_sq: &dist_sq,
            assoc: &assoc,
            rule: cfg.decision_rule,
            t1: cfg.t1,
            min_support: cfg.assoc_min_support() as u64,
        };
        let (labels, s3) = phase3(l2, cfg, &model);
        let plain = CostModel {
            rule: cfg.decision_rule.without_assoc(),
            ..model
        };
        let (labels_without_assoc, _) = phase3(l2, cfg, &plain);
        let st = Phase3Stats {
            phase2_merges: stats[i].phase2_merges,
            phase2_sites: stats[i].phase2_sites,
            fallback_anchor: stats[i].fallback_anchor,
            ..s3
        };
        let o = &mb.objects[i];
        objects.push(ObjectAag {
            object: o.object.clone(),
            topology: o.topology,
            aspects: aspects_of(&labels, &classes),
            census: census(&raw[i], cfg, &class_stats, &assoc),
            raw: raw[i].clone(),
            labels,
            labels_without_assoc,
            stats: st,
        });
    }
    Ok(BuildOutput {
        classes,
        scale,
        objects,
        assoc_phase2,
        assoc,
        config: cfg.clone(),
    })
}

/// Phase II on one object. Returns the labels, the number of merges, the
/// number of sites relabelled, and whether the fallback anchor was used.
fn phase2(
    raw: &[u32],
    cfg: &BuilderConfig,
    assoc: &mut AssocTable,
    counted: &mut [bool],
) -> (Vec<u32>, usize, usize, bool) {
    let g = raw.len();
    let mut labels = raw.to_vec();
    let runs = circular_runs(raw);
    let (valid, fallback) = valid_runs(&runs, cfg.theta_min);
    let m = valid.len();
    let (mut merges, mut sites) = (0, 0);
    for k in 0..m {
        let a = &runs[valid[k]];
        let b = &runs[valid[(k + 1) % m]];
        if a.class != b.class {
            continue;
        }
        let gap = gap_sites(a, b, g);
        if gap.is_empty() || gap.len() > cfg.theta_min {
            continue;
        }
        merges += 1;
        let c = a.class;
        for &s in &gap {
            if raw[s] != MISSING {
                assoc.add(raw[s], c, 1);
            }
            counted[s] = true;
            labels[s] = c;
            sites += 1;
        }
        for run in [a, b] {
            for s in run.sites(g) {
                if !counted[s] {
                    assoc.add(c, c, 1);
                    counted[s] = true;
                }
            }
        }
    }
    (labels, merges, sites, fallback)
}

/// Phase III on one object's Phase II labels: every region between
/// consecutive valid candidates is resolved (Fig. 7).
fn phase3(labels: &[u32], cfg: &BuilderConfig, model: &CostModel) -> (Vec<u32>, Phase3Stats) {
    let g = labels.len();
    let mut out = labels.to_vec();
    let mut st = Phase3Stats::default();
    let runs = circular_runs(labels);
    let (valid, _) = valid_runs(&runs, cfg.theta_min);
    let m = valid.len();
    for k in 0..m {
        let a = &runs[valid[k]];
        let b = &runs[valid[(k + 1) % m]];
        let gap = gap_sites(a, b, g);
        if gap.is_empty() {
            continue;
        }
        let obs: Vec<u32> = gap.iter().map(|&s| labels[s]).collect();
        let assigned = resolve_region(&obs, a.class, b.class, cfg, model, &mut st);
        for (&s, &c) in gap.iter().zip(&assigned) {
            out[s] = c;
        }
    }
    (out, st)
}

/// Resolves one region between a left candidate of class `left` and a
/// right one of class `right` (Fig. 7, both cases).
fn resolve_region(
    obs: &[u32],
    left: u32,
    right: u32,
    cfg: &BuilderConfig,
    model: &CostModel,
    st: &mut Phase3Stats,
) -> Vec<u32> {
    let d = obs.len();
    if d < cfg.theta_min {
        // Case 1: a single decision boundary (Type I errors).
        return split(obs, left, right, model, st);
    }
    // Case 2: the normalised frequency histogram of the region.
    let mut hist: BTreeMap<u32, usize> = BTreeMap::new();
    for &o in obs.iter().filter(|&&o| o != MISSING) {
        *hist.entry(o).or_insert(0) += 1;
    }
    let n: usize = hist.values().sum();
    if n == 0 {
        return split(obs, left, right, model, st);
    }
    // Entries by decreasing frequency, then class index (deterministic).
    let mut entries: Vec<(u32, f64)> = hist
        .iter()
        .map(|(&c, &k)| (c, k as f64 / n as f64))
        .collect();
    entries.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
    // Rule 1: the region is mostly the class of both neighbours.
    let (top, top_h) = entries[0];
    if top_h >= cfg.t2 && top == left && top == right {
        st.rule1 += 1;
        return vec![left; d];
    }
    // Rule 2: a neighbour's class is frequent: the region goes to the
    // neighbour(s), with a decision boundary when they differ.
    if entries
        .iter()
        .any(|&(c, h)| h >= cfg.t3 && (c == left || c == right))
    {
        st.rule2 += 1;
        return split(obs, left, right, model, st);
    }
    // Rule 3: region growing for classes with entries ≥ T4, undone when the
    // grown candidate stays below Θmin.
    let mut claim: Vec<Option<u32>> = vec![None; d];
    let local = linear_runs(obs);
    let bridge = cfg.rule3_gap();
    for &(c, h) in entries.iter().filter(|&&(_, h)| h >= cfg.t4) {
        let _ = h;
        let mut seg: Option<(usize, usize)> = None; // [start, end)
        let close =
            |seg: Option<(usize, usize)>, claim: &mut Vec<Option<u32>>, st: &mut Phase3Stats| {
                if let Some((s, e)) = seg {
                    if e - s >= cfg.theta_min {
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
        let part = split(&obs[s..k], prev, next, model, st);
        out[s..k].copy_from_slice(&part);
    }
    out
}

/// A single decision boundary over `obs` between `left` and `right`;
/// between equal classes the region simply takes that class.
fn split(obs: &[u32], left: u32, right: u32, model: &CostModel, st: &mut Phase3Stats) -> Vec<u32> {
    let d = obs.len();
    if left == right {
        return vec![left; d];
    }
    let (b, used_assoc) = decision_boundary(obs, left, right, model);
    st.boundaries += 1;
    st.odb_sites += d;
    if used_assoc {
        st.assoc_boundaries += 1;
    }
    let mut out = vec![right; d];
    out[..b].fill(left);
    out
}

/// Runs of a non-circular sequence.
fn linear_runs(obs: &[u32]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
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

/// The aspects of a cleaned circular label sequence, with neighbours.
pub fn aspects_of(labels: &[u32], classes: &[ClassCandidate]) -> Vec<Aspect> {
    let runs = circular_runs(labels);
    let n = runs.len();
    runs.iter()
        .enumerate()
        .map(|(id, r)| {
            let neighbours = match n {
                1 => Vec::new(),
                2 => vec![Link {
                    aspect: 1 - id,
                    weight: 2.0,
                }],
                _ => vec![
                    Link {
                        aspect: (id + n - 1) % n,
                        weight: 1.0,
                    },
                    Link {
                        aspect: (id + 1) % n,
                        weight: 1.0,
                    },
                ],
            };
            Aspect {
                id,
                class: classes.get(r.class as usize).cloned().unwrap_or_default(),
                class_index: r.class,
                start: r.start,
                extent: r.len,
                neighbours,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::DecisionRule;
    use crate::labels::{FeatureVector, RawAspectData};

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
            ..BuilderConfig::default()
        };
        let (v, out) = clean(&mb, &cfg);
        assert_eq!(v, flat(&[(0, 12), (5, 10)]));
        assert_eq!(out.objects[0].stats.boundaries, 1);
        assert_eq!(out.objects[0].stats.odb_sites, 2);
        assert_eq!(out.objects[0].census.counts, [2, 0, 0, 0, 0]);
        // The mismatch rule sees a tie (each site disagrees with both) and
        // puts the boundary in the middle of the region.
        let (v, _) = clean(&mb, &BuilderConfig::default());
        assert_eq!(v, flat(&[(0, 11), (5, 11)]));
    }

    #[test]
    fn isolated_region_is_merged_in_phase_ii() {
        // Fig. 4(b) / region A of Fig. 6: A ×10, X, A ×10, B ×10. Phase II
        // merges X into A and records ASSOC[X][A] = 1, so P(A | X) = 1 ≥ T1
        // and X is a Type II error (X is seen once: not a valid class).
        let mb = object(&seq(&[(0, 10), (7, 1), (0, 10), (3, 10)]));
        let (v, out) = clean(&mb, &BuilderConfig::default());
        assert_eq!(v, flat(&[(0, 21), (3, 10)]));
        let x = out.classes.iter().position(|c| c.0 == vec![7]).unwrap() as u32;
        let a = out.classes.iter().position(|c| c.0 == vec![0]).unwrap() as u32;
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
        let (v, out) = clean(&mb, &BuilderConfig::default());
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
        let (v, out) = clean(&mb, &BuilderConfig::default());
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
        let (v, out) = clean(&mb, &BuilderConfig::default());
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
        let (v, out) = clean(&mb, &BuilderConfig::default());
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
        let (v, out) = clean(&object(&s), &BuilderConfig::default());
        assert_eq!(v[0], 0);
        assert_eq!(&v[1..], flat(&[(0, 10), (3, 10), (0, 10)]).as_slice());
        assert_eq!(out.objects[0].aspects.len(), 2);
        let ext: usize = out.objects[0].aspects.iter().map(|a| a.extent).sum();
        assert_eq!(ext, 31);
    }

    #[test]
    fn missing_views_are_filled() {
        let mut s = seq(&[(0, 10)]);
        s.extend([None, None]);
        s.extend(seq(&[(5, 10)]));
        let (v, out) = clean(&object(&s), &BuilderConfig::default());
        assert_eq!(out.objects[0].filled(), vec![10, 11]);
        assert_eq!(v, flat(&[(0, 11), (5, 11)]));
        assert_eq!(out.objects[0].census.missing, 2);
    }

    #[test]
    fn no_valid_candidate_falls_back_to_the_longest() {
        let (v, out) = clean(
            &object(&seq(&[(1, 2), (2, 1), (3, 2), (4, 1)])),
            &BuilderConfig::default(),
        );
        assert!(out.objects[0].stats.fallback_anchor);
        assert!(v.iter().all(|&x| x == 1 || x == 3), "{v:?}");
    }

    #[test]
    fn rejects_bad_parameters_and_sphere_data() {
        let mb = object(&seq(&[(0, 10)]));
        let bad = BuilderConfig {
            theta_p: 2,
            ..BuilderConfig::default()
        };
        assert!(matches!(
            build_model_base(&mb, &bad),
            Err(Error::Config {
                name: "--theta-p",
                ..
            })
        ));
        let mut sphere = mb.clone();
        sphere.objects[0].topology = Topology::Geodesic { frequency: 1 };
        sphere.objects[0].sites = vec![Some(FeatureVector(vec![0])); 12];
        assert!(build_model_base(&sphere, &BuilderConfig::default()).is_err());
    }
}
