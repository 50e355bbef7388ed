//! The 3-DOF AAG construction algorithm on the geodesic viewing sphere
//! (Sections II-A, III-B.5, IV-B; DESIGN §6).
//!
//! The three phases of the 1-DOF algorithm, over the site graph:
//! - **Phase I**: aspect-candidates are the connected components of equal
//!   labels (breadth-first search in site order, the graph version of the
//!   raster scan). ω = size in sites; valid when ω ≥ Ω_min
//!   ([`BuilderConfig::theta_min`]), prominent when ω ≥ Ω_p
//!   ([`BuilderConfig::theta_p`]). ASSOC[c][c] starts at the size of c's
//!   prominent candidates. Links: W(α₁, α₂) = min(|S₁|, |S₂|), S_i = the
//!   sites of α_i with a neighbour in the other.
//! - **Error regions** R: maximal connected groups of non-valid
//!   candidates (one small candidate or several adjacent small ones). Every
//!   neighbour of a region is a valid candidate.
//! - **Phase II** (Types II, III): a region of at most Ω_min sites whose
//!   adjacent valid candidates all share one class c joins c; ASSOC counts
//!   each merged site as (observed, c).
//! - **Phase III** (Types I, IV, V), a logical pass that only adds ASSOC
//!   counts and an actual pass with the table frozen, each over every
//!   remaining region: a small region (< Ω_min) takes the paper's
//!   compromise ([`compromise`]); a large one tries rule 1 (histogram max ≥
//!   T2, equal to the one adjacent class → all of R), rule 2 (adjacent
//!   classes with entry ≥ T3 grow into R from their borders, breadth-first),
//!   rule 3 (a class with entry ≥ T4 is closed within R — a site with at
//!   least half its neighbours of that class joins it — and its pieces of
//!   ≥ Ω_min sites are kept as new aspects; smaller pieces are undone);
//!   what remains takes the compromise, piece by piece.
//!
//! The compromise for a "decision boundary" (Section IV-B: an optimal one
//! costs exponential time): the region is given (a) wholly to the class of
//! each adjacent aspect-candidate, (b) split between the adjacent classes
//! by growing them breadth-first from their borders (the boundary midway:
//! the 2-D analogue of the 1-DOF split), and (c) each raw candidate in it
//! to the adjacent class that the ASSOC_TABLE estimates make cheapest. The
//! option with the lower error is taken; errors are the builder's
//! ASSOC-aware site costs ([`CostModel::with_assoc`]) when the decision rule
//! uses ASSOC, else the plain ones; ties keep the earlier option in the
//! order (b), (a) by link weight, (c).
//!
//! Every step touches a site a bounded number of times (the site graph has
//! degree ≤ 6), so the algorithm is linear in the number of sites (plus a
//! sort of the class-candidates).

use std::collections::{BTreeMap, HashMap, VecDeque};

use serde::{Deserialize, Serialize};

use super::assoc::{correctness, AssocOutput, AssocTable};
use super::boundary::CostModel;
use super::candidates::MISSING;
use super::circle::Link;
use super::BuilderConfig;
use crate::error::{Error, Result};
use crate::labels::{ClassCandidate, FeatureScale, FeatureVector, RawAspectData, Topology};
use crate::metrics::{Demerit, DemeritConfig};
use crate::viewspace::GeodesicSphere;

/// Default parameters for the sphere at Q = 14 (1962 sites, about 60
/// aspects): Ω_min 2, Ω_p 6, N_min 6, T1–T4 as in 1-DOF — chosen by the
/// sweep in docs/sphere.md: the best site accuracy against the clean data
/// at every noise level on five seeds, above the raw data's everywhere.
pub fn sphere_defaults() -> BuilderConfig {
    BuilderConfig {
        theta_min: 2,
        theta_p: 6,
        n_min: 6,
        ..BuilderConfig::default()
    }
}

/// An aspect of a 3-DOF AAG: a node of the weighted graph (Section II).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereAspect {
    /// Node id.
    pub id: usize,
    /// Its class, as a feature vector.
    pub class: ClassCandidate,
    /// Index of the class in [`SphereAag::classes`].
    pub class_index: u32,
    /// Extent ω in sites.
    pub extent: usize,
    /// Its sites, ascending.
    pub sites: Vec<usize>,
    /// Adjacent aspects with link weights W = min(|S₁|, |S₂|).
    pub neighbours: Vec<Link>,
}

/// What the phases did.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SphereStats {
    /// Aspect-candidates of the raw data.
    pub candidates: usize,
    /// Valid aspect-candidates of the raw data.
    pub valid_candidates: usize,
    /// Error regions.
    pub regions: usize,
    /// Regions merged in Phase II.
    pub phase2_regions: usize,
    /// Sites relabelled in Phase II.
    pub phase2_sites: usize,
    /// Large regions resolved by rule 1.
    pub rule1: usize,
    /// Large regions resolved by rule 2.
    pub rule2: usize,
    /// Aspects grown and kept by rule 3.
    pub rule3_grown: usize,
    /// Compromise decisions taken.
    pub boundaries: usize,
    /// Of those, where the ASSOC option won.
    pub assoc_boundaries: usize,
    /// Sites inside compromise decisions (numerator of O.D.B.).
    pub odb_sites: usize,
    /// True when no candidate reached Ω_min and the largest was taken as
    /// valid.
    pub fallback_anchor: bool,
}

/// The 3-DOF AAG of one object.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereAag {
    /// Object name.
    pub object: String,
    /// Frequency Q.
    pub frequency: usize,
    /// The class-candidates, sorted; index = id.
    pub classes: Vec<ClassCandidate>,
    /// The normalisation of d.
    pub scale: FeatureScale,
    /// Raw class index per site ([`MISSING`] for a missing view).
    pub raw: Vec<u32>,
    /// Cleaned class index per site.
    pub labels: Vec<u32>,
    /// The actual pass's labels when decisions ignore the ASSOC_TABLE.
    pub labels_without_assoc: Vec<u32>,
    /// The aspects: connected components of the cleaned labels.
    pub aspects: Vec<SphereAspect>,
    /// ASSOC_TABLE after Phase II.
    pub assoc_phase2: AssocTable,
    /// ASSOC_TABLE after Phase III's logical pass (final).
    pub assoc: AssocTable,
    /// Error census of the raw data: sites of Type I … V (see
    /// [`census_of`]).
    pub census: [usize; 5],
    /// What the phases did (actual pass).
    pub stats: SphereStats,
    /// Parameters used.
    pub config: BuilderConfig,
}

/// Connected components of equal labels over the site graph: the
/// component of each site and, per component, (class, sites).
pub fn components(labels: &[u32], sphere: &GeodesicSphere) -> (Vec<u32>, Vec<(u32, Vec<usize>)>) {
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
        out.push((labels[s], sites));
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
fn links(comp: &[u32], n_comps: usize, sphere: &GeodesicSphere) -> Vec<Vec<(u32, u32)>> {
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

/// Readings of the 3-DOF algorithm where the paper leaves a choice
/// (compared in `docs/sphere.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SphereReading {
    /// When true, a small candidate (ω < Ω_min) whose class-candidate is
    /// *valid* (observed at ≥ N_min sites, or with a valid candidate
    /// somewhere) is not an error but an anchor like a valid candidate:
    /// error regions are then made only of candidates of non-valid
    /// classes (the paper's condition 1–2 of a Type II error, applied to
    /// every type). When false, every candidate with ω < Ω_min is an error.
    pub anchor_valid_classes: bool,
}

impl Default for SphereReading {
    /// `anchor_valid_classes: true`: on the built-in object it keeps the
    /// exact small aspects of the clean data (accidental views exactly
    /// edge-on to a face) and beats the raw data's site accuracy at every
    /// noise level (docs/sphere.md).
    fn default() -> Self {
        SphereReading {
            anchor_valid_classes: true,
        }
    }
}

/// Builds the 3-DOF AAG of `data` (geodesic topology matching `sphere`)
/// with the default [`SphereReading`].
pub fn build_sphere(
    data: &RawAspectData,
    sphere: &GeodesicSphere,
    cfg: &BuilderConfig,
) -> Result<SphereAag> {
    build_sphere_with(data, sphere, cfg, SphereReading::default())
}

/// Builds the 3-DOF AAG of `data` with an explicit reading.
pub fn build_sphere_with(
    data: &RawAspectData,
    sphere: &GeodesicSphere,
    cfg: &BuilderConfig,
    reading: SphereReading,
) -> Result<SphereAag> {
    cfg.validate()?;
    data.validate()?;
    match data.topology {
        Topology::Geodesic { frequency } if frequency == sphere.frequency() => {}
        t => {
            return Err(Error::Config {
                name: "topology",
                reason: format!(
                    "object `{}` has topology {t:?}: the 3-DOF builder needs a geodesic sphere of frequency {}",
                    data.object,
                    sphere.frequency()
                ),
            })
        }
    }
    let mut classes: Vec<ClassCandidate> = data.sites.iter().flatten().cloned().collect();
    classes.sort();
    classes.dedup();
    let index: BTreeMap<&ClassCandidate, u32> = classes
        .iter()
        .enumerate()
        .map(|(i, c)| (c, i as u32))
        .collect();
    let raw: Vec<u32> = data
        .sites
        .iter()
        .map(|s| s.as_ref().map_or(MISSING, |v| index[v]))
        .collect();
    let scale = FeatureScale::from_data(data.features.len(), data.sites.iter().flatten());
    let dist_sq = |i: u32, j: u32| scale.distance_sq(&classes[i as usize], &classes[j as usize]);

    // Phase I.
    let (comp, cands) = components(&raw, sphere);
    let cand_links = links(&comp, cands.len(), sphere);
    let mut valid: Vec<bool> = cands
        .iter()
        .map(|(c, s)| *c != MISSING && s.len() >= cfg.theta_min)
        .collect();
    if reading.anchor_valid_classes {
        // Valid class-candidates: total extent ≥ N_min or a valid candidate.
        let mut total = vec![0usize; classes.len()];
        let mut has_valid = vec![false; classes.len()];
        for (k, (c, s)) in cands.iter().enumerate() {
            if *c != MISSING {
                total[*c as usize] += s.len();
                has_valid[*c as usize] |= valid[k];
            }
        }
        for (k, (c, _)) in cands.iter().enumerate() {
            if *c != MISSING && (total[*c as usize] >= cfg.n_min || has_valid[*c as usize]) {
                valid[k] = true;
            }
        }
    }
    let mut stats = SphereStats {
        candidates: cands.len(),
        ..Default::default()
    };
    if !valid.iter().any(|&v| v) {
        // No candidate reaches Ω_min: anchor on the largest observed one.
        if let Some(k) = (0..cands.len())
            .filter(|&k| cands[k].0 != MISSING)
            .max_by_key(|&k| (cands[k].1.len(), std::cmp::Reverse(k)))
        {
            valid[k] = true;
            stats.fallback_anchor = true;
        }
    }
    stats.valid_candidates = valid.iter().filter(|&&v| v).count();
    let mut assoc = AssocTable::new(classes.len());
    let mut counted = vec![false; raw.len()];
    for (c, sites) in &cands {
        if *c != MISSING && sites.len() >= cfg.theta_p {
            assoc.add(*c, *c, sites.len() as u64);
            for &s in sites {
                counted[s] = true;
            }
        }
    }

    // Error regions: connected groups of non-valid candidates.
    let mut region_of = vec![u32::MAX; cands.len()];
    let mut regions: Vec<Region> = Vec::new();
    for k in 0..cands.len() {
        if valid[k] || region_of[k] != u32::MAX {
            continue;
        }
        let id = regions.len() as u32;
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
        let mut adjacent: BTreeMap<u32, u32> = BTreeMap::new();
        for &m in &members {
            for &(b, w) in &cand_links[m] {
                if valid[b as usize] {
                    *adjacent.entry(b).or_insert(0) += w;
                }
            }
        }
        let mut sites: Vec<usize> = members
            .iter()
            .flat_map(|&m| cands[m].1.iter().copied())
            .collect();
        sites.sort_unstable();
        let mut classes: Vec<u32> = adjacent.keys().map(|&a| cands[a as usize].0).collect();
        classes.sort_unstable();
        classes.dedup();
        regions.push(Region {
            members,
            sites,
            adjacent: adjacent.into_iter().collect(),
            classes,
        });
    }
    stats.regions = regions.len();

    // Phase II.
    let mut labels = raw.clone();
    let mut resolved = vec![false; regions.len()];
    for (r, reg) in regions.iter().enumerate() {
        if reg.sites.len() <= cfg.theta_min && reg.classes.len() == 1 {
            let c = reg.classes[0];
            for &s in &reg.sites {
                labels[s] = c;
                if raw[s] != MISSING && !counted[s] {
                    assoc.add(raw[s], c, 1);
                    counted[s] = true;
                }
            }
            for &(a, _) in &reg.adjacent {
                for &s in &cands[a as usize].1 {
                    if !counted[s] {
                        assoc.add(c, c, 1);
                        counted[s] = true;
                    }
                }
            }
            resolved[r] = true;
            stats.phase2_regions += 1;
            stats.phase2_sites += reg.sites.len();
        }
    }
    let assoc_phase2 = assoc.clone();
    let census = census_of(&cands, &valid, &regions, &assoc_phase2, cfg);
    let after2 = labels;

    // Phase III: logical pass with the Phase II table, counting...
    let ctx = Ctx {
        sphere,
        raw: &raw,
        cfg,
        dist_sq: &dist_sq,
    };
    let (logical, _) = ctx.phase3(
        &after2,
        &regions,
        &resolved,
        &assoc_phase2,
        cfg.decision_rule,
    );
    let mut assoc_final = assoc_phase2.clone();
    for s in 0..raw.len() {
        if raw[s] != MISSING && !counted[s] {
            assoc_final.add(raw[s], logical[s], 1);
        }
    }
    // ...then the actual pass with the table frozen.
    let (labels, st3) = ctx.phase3(
        &after2,
        &regions,
        &resolved,
        &assoc_final,
        cfg.decision_rule,
    );
    let (labels_without_assoc, _) = ctx.phase3(
        &after2,
        &regions,
        &resolved,
        &assoc_final,
        cfg.decision_rule.without_assoc(),
    );
    stats.rule1 = st3.rule1;
    stats.rule2 = st3.rule2;
    stats.rule3_grown = st3.rule3_grown;
    stats.boundaries = st3.boundaries;
    stats.assoc_boundaries = st3.assoc_boundaries;
    stats.odb_sites = st3.odb_sites;

    let aspects = aspects_of(&labels, &classes, sphere);
    Ok(SphereAag {
        object: data.object.clone(),
        frequency: sphere.frequency(),
        classes,
        scale,
        raw,
        labels,
        labels_without_assoc,
        aspects,
        assoc_phase2,
        assoc: assoc_final,
        census,
        stats,
        config: cfg.clone(),
    })
}

/// The aspects (connected components) of cleaned labels, with links.
pub fn aspects_of(
    labels: &[u32],
    classes: &[ClassCandidate],
    sphere: &GeodesicSphere,
) -> Vec<SphereAspect> {
    let (comp, comps) = components(labels, sphere);
    let l = links(&comp, comps.len(), sphere);
    comps
        .into_iter()
        .enumerate()
        .map(|(id, (c, sites))| SphereAspect {
            id,
            class: classes.get(c as usize).cloned().unwrap_or_default(),
            class_index: c,
            extent: sites.len(),
            sites,
            neighbours: l[id]
                .iter()
                .map(|&(b, w)| Link {
                    aspect: b as usize,
                    weight: w as f64,
                })
                .collect(),
        })
        .collect()
}

/// The 3-DOF error census (Section II-A; the paper gives only pictures,
/// Fig. 5): every observed site of a candidate inside an error region R
/// is of
/// - Type I when |R| < Ω_min and R touches anchors of several classes;
/// - Type II / III when |R| ≤ Ω_min and R touches one class c′ only:
///   II when P(c′ | c) ≥ T1 by the ASSOC_TABLE after Phase II, else III;
/// - Type IV otherwise (a large region) when its class c has a valid
///   candidate somewhere and another candidate of c lies in the same
///   region (the neighbourhood 𝒢_α of the definition);
/// - Type V otherwise.
fn census_of(
    cands: &[(u32, Vec<usize>)],
    valid: &[bool],
    regions: &[Region],
    assoc: &AssocTable,
    cfg: &BuilderConfig,
) -> [usize; 5] {
    let n_classes = assoc.len();
    let mut has_valid = vec![false; n_classes];
    for (k, (c, _)) in cands.iter().enumerate() {
        if *c != MISSING && valid[k] && cands[k].1.len() >= cfg.theta_min {
            has_valid[*c as usize] = true;
        }
    }
    let mut out = [0usize; 5];
    for reg in regions {
        let size = reg.sites.len();
        for &m in &reg.members {
            let (c, sites) = &cands[m];
            if *c == MISSING {
                continue;
            }
            let t = if size < cfg.theta_min && reg.classes.len() > 1 {
                0
            } else if size <= cfg.theta_min && reg.classes.len() == 1 {
                if assoc.p(reg.classes[0], *c) >= cfg.t1 {
                    1
                } else {
                    2
                }
            } else {
                let twin = reg.members.iter().any(|&o| o != m && cands[o].0 == *c);
                if has_valid[*c as usize] && twin {
                    3
                } else {
                    4
                }
            };
            out[t] += sites.len();
        }
    }
    out
}

/// An error region: its sites and its adjacent valid candidates with the
/// summed link weights.
struct Region {
    /// Its raw candidates.
    members: Vec<usize>,
    sites: Vec<usize>,
    adjacent: Vec<(u32, u32)>,
    /// The distinct classes of the adjacent valid candidates.
    classes: Vec<u32>,
}

struct Ctx<'a> {
    sphere: &'a GeodesicSphere,
    raw: &'a [u32],
    cfg: &'a BuilderConfig,
    dist_sq: &'a dyn Fn(u32, u32) -> f64,
}

impl Ctx<'_> {
    /// One Phase III pass over the unresolved regions, decisions taken
    /// with `assoc`; regions are independent (their neighbours are valid
    /// candidates, which no pass relabels), so the order does not matter.
    fn phase3(
        &self,
        after2: &[u32],
        regions: &[Region],
        resolved: &[bool],
        assoc: &AssocTable,
        rule: super::DecisionRule,
    ) -> (Vec<u32>, SphereStats) {
        let model = CostModel {
            dist_sq: self.dist_sq,
            assoc,
            rule,
            t1: self.cfg.t1,
            min_support: self.cfg.assoc_min_support() as u64,
        };
        let mut labels = after2.to_vec();
        let mut st = SphereStats::default();
        // in_region[s]: s belongs to the region being resolved.
        let mut in_region = vec![false; labels.len()];
        for (r, reg) in regions.iter().enumerate() {
            if resolved[r] {
                continue;
            }
            for &s in &reg.sites {
                in_region[s] = true;
                labels[s] = MISSING;
            }
            self.resolve(reg, &mut labels, &in_region, &model, &mut st);
            for &s in &reg.sites {
                in_region[s] = false;
            }
        }
        // Safety net: a site left unlabelled (a region with no labelled
        // border, which well-formed input does not produce) takes the
        // class of the nearest labelled site; with none at all, class 0.
        let rest: Vec<usize> = (0..labels.len())
            .filter(|&s| labels[s] == MISSING)
            .collect();
        if !rest.is_empty() {
            self.grow_from_border(&rest, &mut labels, |_| true);
            for l in labels.iter_mut() {
                if *l == MISSING {
                    *l = 0;
                }
            }
        }
        (labels, st)
    }

    /// Labels the sites of `reg` (all `MISSING` in `labels` on entry).
    fn resolve(
        &self,
        reg: &Region,
        labels: &mut [u32],
        in_region: &[bool],
        model: &CostModel,
        st: &mut SphereStats,
    ) {
        let cfg = self.cfg;
        let size = reg.sites.len();
        if size < cfg.theta_min {
            self.compromise(&reg.sites, labels, model, st);
            return;
        }
        // Histogram of observed classes in R.
        let mut hist: BTreeMap<u32, usize> = BTreeMap::new();
        let mut observed = 0usize;
        for &s in &reg.sites {
            if self.raw[s] != MISSING {
                *hist.entry(self.raw[s]).or_insert(0) += 1;
                observed += 1;
            }
        }
        let h = |c: u32| {
            if observed == 0 {
                0.0
            } else {
                hist.get(&c).copied().unwrap_or(0) as f64 / observed as f64
            }
        };
        let adj_classes = &reg.classes;
        // Rule 1.
        if let Some((&cmax, _)) = hist
            .iter()
            .max_by_key(|&(&c, &n)| (n, std::cmp::Reverse(c)))
        {
            if h(cmax) >= cfg.t2 && adj_classes[..] == [cmax] {
                for &s in &reg.sites {
                    labels[s] = cmax;
                }
                st.rule1 += 1;
                return;
            }
        }
        // Rule 2.
        let grow: Vec<u32> = adj_classes
            .iter()
            .copied()
            .filter(|&c| h(c) >= cfg.t3)
            .collect();
        if !grow.is_empty() {
            self.grow_from_border(&reg.sites, labels, |c| grow.contains(&c));
            st.rule2 += 1;
            return;
        }
        // Rule 3: close each frequent class within R; keep pieces ≥ Ω_min.
        let frequent: Vec<u32> = hist.keys().copied().filter(|&c| h(c) >= cfg.t4).collect();
        for c in frequent {
            let member: Vec<bool> = reg
                .sites
                .iter()
                .map(|&s| {
                    if labels[s] != MISSING {
                        return false; // already taken by an earlier class
                    }
                    if self.raw[s] == c {
                        return true;
                    }
                    let nb = self.sphere.neighbours(s);
                    let same = nb
                        .iter()
                        .filter(|&&b| self.raw[b as usize] == c && in_region[b as usize])
                        .count();
                    2 * same >= nb.len()
                })
                .collect();
            let mut mark = vec![false; reg.sites.len()];
            let pos = |s: usize| reg.sites.binary_search(&s).ok();
            for start in 0..reg.sites.len() {
                if !member[start] || mark[start] {
                    continue;
                }
                let mut piece = vec![start];
                mark[start] = true;
                let mut i = 0;
                while i < piece.len() {
                    let a = reg.sites[piece[i]];
                    i += 1;
                    for &b in self.sphere.neighbours(a) {
                        if let Some(k) = pos(b as usize) {
                            if member[k] && !mark[k] {
                                mark[k] = true;
                                piece.push(k);
                            }
                        }
                    }
                }
                if piece.len() >= cfg.theta_min {
                    for &k in &piece {
                        labels[reg.sites[k]] = c;
                    }
                    st.rule3_grown += 1;
                }
            }
        }
        // What remains: the compromise, per connected piece.
        let rest: Vec<usize> = reg
            .sites
            .iter()
            .copied()
            .filter(|&s| labels[s] == MISSING)
            .collect();
        let mut seen = vec![false; rest.len()];
        for start in 0..rest.len() {
            if seen[start] {
                continue;
            }
            let mut piece = vec![rest[start]];
            seen[start] = true;
            let mut i = 0;
            while i < piece.len() {
                let a = piece[i];
                i += 1;
                for &b in self.sphere.neighbours(a) {
                    if let Ok(k) = rest.binary_search(&(b as usize)) {
                        if !seen[k] {
                            seen[k] = true;
                            piece.push(rest[k]);
                        }
                    }
                }
            }
            piece.sort_unstable();
            self.compromise(&piece, labels, model, st);
        }
    }

    /// Breadth-first growth into the `MISSING` sites of `sites` from the
    /// labelled sites around them whose class passes `allow`; sites the
    /// growth cannot reach stay `MISSING`.
    fn grow_from_border(&self, sites: &[usize], labels: &mut [u32], allow: impl Fn(u32) -> bool) {
        let mut queue = VecDeque::new();
        for &s in sites {
            if labels[s] != MISSING {
                continue;
            }
            if self
                .sphere
                .neighbours(s)
                .iter()
                .any(|&b| labels[b as usize] != MISSING && allow(labels[b as usize]))
            {
                queue.push_back(s);
            }
        }
        // Seeds take their first allowed labelled neighbour's class; then
        // expand level by level.
        let mut next = VecDeque::new();
        while !queue.is_empty() {
            let mut assigned = Vec::new();
            while let Some(s) = queue.pop_front() {
                if labels[s] != MISSING {
                    continue;
                }
                if let Some(c) = self
                    .sphere
                    .neighbours(s)
                    .iter()
                    .map(|&b| labels[b as usize])
                    .find(|&c| c != MISSING && allow(c))
                {
                    assigned.push((s, c));
                }
            }
            for &(s, c) in &assigned {
                labels[s] = c;
            }
            for &(s, _) in &assigned {
                for &b in self.sphere.neighbours(s) {
                    let b = b as usize;
                    if labels[b] == MISSING && sites.binary_search(&b).is_ok() {
                        next.push_back(b);
                    }
                }
            }
            std::mem::swap(&mut queue, &mut next);
        }
    }

    /// The paper's compromise for a decision boundary over `sites` (all
    /// `MISSING` in `labels`): see the module docs.
    fn compromise(
        &self,
        sites: &[usize],
        labels: &mut [u32],
        model: &CostModel,
        st: &mut SphereStats,
    ) {
        // Adjacent classes with their boundary weight (sites of the piece
        // touching them).
        let mut weight: BTreeMap<u32, usize> = BTreeMap::new();
        for &s in sites {
            let mut seen: Vec<u32> = Vec::with_capacity(6);
            for &b in self.sphere.neighbours(s) {
                let c = labels[b as usize];
                if c != MISSING && !seen.contains(&c) {
                    seen.push(c);
                    *weight.entry(c).or_insert(0) += 1;
                }
            }
        }
        if weight.is_empty() {
            return; // isolated piece: nothing to decide against
        }
        let judge = |o: u32, x: u32| {
            if model.rule.uses_assoc() {
                model.with_assoc(o, x)
            } else {
                model.square(o, x)
            }
        };
        let cost_of = |assign: &[u32]| -> f64 {
            sites
                .iter()
                .zip(assign)
                .map(|(&s, &x)| judge(self.raw[s], x))
                .sum()
        };
        // (b) split by growth from the borders (written into `labels`,
        // read back, and undone: the piece's sites are MISSING again).
        self.grow_from_border(sites, labels, |_| true);
        let split: Vec<u32> = sites.iter().map(|&s| labels[s]).collect();
        for &s in sites {
            labels[s] = MISSING;
        }
        let mut best = (cost_of(&split), split, false);
        // (a) the whole piece to each adjacent class, heaviest link first.
        let mut by_weight: Vec<(u32, usize)> = weight.iter().map(|(&c, &w)| (c, w)).collect();
        by_weight.sort_by_key(|&(c, w)| (std::cmp::Reverse(w), c));
        for &(c, _) in &by_weight {
            let all = vec![c; sites.len()];
            let e = cost_of(&all);
            if e < best.0 - 1e-12 {
                best = (e, all, false);
            }
        }
        // (c) each raw candidate of the piece to its ASSOC-cheapest class.
        if model.rule.uses_assoc() {
            let assign: Vec<u32> = {
                // Group sites by raw class (a raw candidate inside a piece is
                // a set of equal raw labels).
                let mut choice: BTreeMap<u32, u32> = BTreeMap::new();
                for &s in sites {
                    let o = self.raw[s];
                    if choice.contains_key(&o) {
                        continue;
                    }
                    let mut pick = (f64::INFINITY, by_weight[0].0);
                    for &(c, _) in &by_weight {
                        let e = model.with_assoc(o, c);
                        if e < pick.0 - 1e-12 {
                            pick = (e, c);
                        }
                    }
                    choice.insert(o, pick.1);
                }
                sites.iter().map(|&s| choice[&self.raw[s]]).collect()
            };
            let e = cost_of(&assign);
            if e < best.0 - 1e-12 {
                best = (e, assign, true);
            }
        }
        for (&s, &x) in sites.iter().zip(&best.1) {
            labels[s] = if x == MISSING { by_weight[0].0 } else { x };
        }
        st.boundaries += 1;
        st.odb_sites += sites.len();
        if best.2 {
            st.assoc_boundaries += 1;
        }
    }
}

/// The paper's measures of a 3-DOF AAG (Table III), S and η summed over
/// the site graph's undirected edges.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SphereMetrics {
    /// S(I).
    pub s_in: f64,
    /// S(O).
    pub s_out: f64,
    /// E(A): distance of the AAG to the raw data.
    pub e: f64,
    /// E when decisions ignore the ASSOC_TABLE.
    pub e_without_assoc: f64,
    /// Aspect-candidates of the raw data.
    pub aspects_in: usize,
    /// # aspects of the AAG.
    pub aspects: usize,
    /// η(I) with its terms.
    pub eta_in: Demerit,
    /// η(O) with its terms.
    pub eta_out: Demerit,
    /// O.D.B. (% of sites).
    pub odb: f64,
    /// Correctness of Phase II ASSOC_TABLE estimates (%).
    pub correctness: f64,
    /// Err. redn. (%): reduction of E due to the ASSOC_TABLE.
    pub err_redn: f64,
    /// Error census: percentage of sites of Type I … V.
    pub census: [f64; 5],
    /// Site accuracy of the raw data against the truth (%), when known.
    pub accuracy_raw: Option<f64>,
    /// Site accuracy of the AAG against the truth (%), when known.
    pub accuracy_out: Option<f64>,
}

fn graph_demerit(
    labels: &[u32],
    raw: &[u32],
    sphere: &GeodesicSphere,
    cfg: &DemeritConfig,
    d: &dyn Fn(u32, u32) -> f64,
) -> (f64, Demerit) {
    let (mut s, mut smooth, mut jumps) = (0.0, 0.0, 0.0);
    for (a, b) in sphere.edges() {
        let (x, y) = (labels[a], labels[b]);
        if x == MISSING || y == MISSING {
            continue;
        }
        let step = d(x, y);
        s += step;
        if step > cfg.tau {
            jumps += 1.0;
        } else {
            smooth += step;
        }
    }
    let fidelity: f64 = labels
        .iter()
        .zip(raw)
        .filter(|&(&c, &o)| c != MISSING && o != MISSING)
        .map(|(&c, &o)| d(c, o))
        .sum();
    (
        s,
        Demerit {
            smooth,
            fidelity,
            jumps,
            eta: cfg.mu * smooth + cfg.nu * fidelity + cfg.sigma * jumps,
        },
    )
}

/// Table III's measures of `aag`; `truth` (per site) gives the site
/// accuracies.
pub fn sphere_metrics(
    aag: &SphereAag,
    sphere: &GeodesicSphere,
    demerit: &DemeritConfig,
    truth: Option<&[FeatureVector]>,
) -> SphereMetrics {
    let d = |i: u32, j: u32| {
        if i == j {
            0.0
        } else {
            aag.scale
                .distance(&aag.classes[i as usize], &aag.classes[j as usize])
        }
    };
    let (s_in, eta_in) = graph_demerit(&aag.raw, &aag.raw, sphere, demerit, &d);
    let (s_out, eta_out) = graph_demerit(&aag.labels, &aag.raw, sphere, demerit, &d);
    let (_, without) = graph_demerit(&aag.labels_without_assoc, &aag.raw, sphere, demerit, &d);
    let e = eta_out.fidelity;
    let e_without_assoc = without.fidelity;
    let g = aag.raw.len().max(1) as f64;
    let acc = |labels: &[u32]| {
        truth.map(|t| {
            let ok = labels
                .iter()
                .zip(t)
                .filter(|&(&c, tv)| c != MISSING && aag.classes[c as usize] == *tv)
                .count();
            100.0 * ok as f64 / g
        })
    };
    SphereMetrics {
        s_in,
        s_out,
        e,
        e_without_assoc,
        aspects_in: aag.stats.candidates,
        aspects: aag.aspects.len(),
        eta_in,
        eta_out,
        odb: 100.0 * aag.stats.odb_sites as f64 / g,
        correctness: correctness(&aag.assoc_phase2, &aag.assoc, aag.config.t1),
        err_redn: if e_without_assoc > 0.0 {
            100.0 * (e_without_assoc - e) / e_without_assoc
        } else {
            0.0
        },
        census: aag.census.map(|n| 100.0 * n as f64 / g),
        accuracy_raw: acc(&aag.raw),
        accuracy_out: acc(&aag.labels),
    }
}

/// The 3-DOF AAG file: cleaned labels, aspects (weighted graph), ASSOC_TABLE,
/// stats, metrics, parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereAagDocument {
    /// Always `"aag-sphere/1"`.
    pub format: String,
    /// Object name.
    pub object: String,
    /// Feature names.
    pub features: Vec<String>,
    /// The viewing space.
    pub topology: Topology,
    /// Cleaned class-candidate of each site.
    pub labels: Vec<ClassCandidate>,
    /// The aspects with links.
    pub aspects: Vec<SphereAspect>,
    /// ASSOC_TABLE `counts[observed][actual]`.
    pub assoc: AssocOutput,
    /// What the phases did.
    pub stats: SphereStats,
    /// Table III's measures.
    pub metrics: SphereMetrics,
    /// Builder parameters.
    pub parameters: BuilderConfig,
}

impl SphereAag {
    /// The output document.
    pub fn document(&self, features: &[String], metrics: &SphereMetrics) -> SphereAagDocument {
        SphereAagDocument {
            format: "aag-sphere/1".into(),
            object: self.object.clone(),
            features: features.to_vec(),
            topology: Topology::Geodesic {
                frequency: self.frequency,
            },
            labels: self
                .labels
                .iter()
                .map(|&c| self.classes[c as usize].clone())
                .collect(),
            aspects: self.aspects.clone(),
            assoc: self.assoc.to_output(&self.classes),
            stats: self.stats.clone(),
            metrics: metrics.clone(),
            parameters: self.config.clone(),
        }
    }

    /// DOT export of the weighted graph: nodes = aspects (class, extent),
    /// edges = shared boundaries with weight W.
    pub fn to_dot(&self) -> String {
        let mut s = format!("graph \"{}\" {{\n", self.object.replace('"', "'"));
        for a in &self.aspects {
            s.push_str(&format!(
                "  a{} [label=\"{}\\n{}\\nω={}\"];\n",
                a.id, a.id, a.class, a.extent
            ));
        }
        for a in &self.aspects {
            for l in &a.neighbours {
                if l.aspect > a.id {
                    s.push_str(&format!(
                        "  a{} -- a{} [label=\"{}\", weight={}];\n",
                        a.id, l.aspect, l.weight, l.weight
                    ));
                }
            }
        }
        s.push_str("}\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(q: usize, labels: &[u32]) -> RawAspectData {
        RawAspectData {
            object: "t".into(),
            features: vec!["a".into()],
            topology: Topology::Geodesic { frequency: q },
            sites: labels
                .iter()
                .map(|&x| Some(FeatureVector(vec![x])))
                .collect(),
            truth: None,
            directions: None,
            source: None,
        }
    }

    /// Hemisphere labelling: class 0 where z > 0, else 4.
    fn hemispheres(g: &GeodesicSphere) -> Vec<u32> {
        g.directions()
            .iter()
            .map(|d| if d[2] > 1e-9 { 0 } else { 4 })
            .collect()
    }

    #[test]
    fn clean_data_is_unchanged_and_gives_two_aspects() {
        let g = GeodesicSphere::new(6).unwrap();
        let lab = hemispheres(&g);
        let aag = build_sphere(&data(6, &lab), &g, &sphere_defaults()).unwrap();
        assert_eq!(aag.aspects.len(), 2);
        let out: Vec<u32> = aag
            .labels
            .iter()
            .map(|&c| aag.classes[c as usize].0[0])
            .collect();
        assert_eq!(out, lab);
        // Links are symmetric and the two hemispheres share a boundary.
        assert_eq!(aag.aspects[0].neighbours.len(), 1);
        assert_eq!(
            aag.aspects[0].neighbours[0].weight,
            aag.aspects[1].neighbours[0].weight
        );
    }

    #[test]
    fn isolated_errors_are_removed_as_type_ii_iii() {
        let g = GeodesicSphere::new(6).unwrap();
        let mut lab = hemispheres(&g);
        // Flip well-separated single sites deep inside each hemisphere: each
        // is a region of one site surrounded by one class → Phase II.
        let mut flipped = Vec::new();
        for s in (0..g.len()).step_by(37) {
            let z = g.directions()[s][2];
            if z.abs() > 0.3
                && g.neighbours(s)
                    .iter()
                    .all(|&b| !flipped.contains(&(b as usize)))
            {
                // A distinct class per error: each is a non-valid class.
                lab[s] = 10 + flipped.len() as u32;
                flipped.push(s);
            }
        }
        assert!(flipped.len() > 5);
        let aag = build_sphere(&data(6, &lab), &g, &sphere_defaults()).unwrap();
        assert_eq!(aag.stats.phase2_regions, flipped.len());
        // Each is a one-site region inside one class, and Phase II counts
        // it as (its class → the surrounding class): P = 1 ≥ T1, Type II.
        assert_eq!(aag.census, [0, flipped.len(), 0, 0, 0]);
        assert_eq!(aag.aspects.len(), 2);
        let clean = hemispheres(&g);
        let out: Vec<u32> = aag
            .labels
            .iter()
            .map(|&c| aag.classes[c as usize].0[0])
            .collect();
        assert_eq!(out, clean);
    }

    #[test]
    fn rejects_circle_topology() {
        let g = GeodesicSphere::new(2).unwrap();
        let mut d = data(2, &vec![0; g.len()]);
        d.topology = Topology::Circle { sites: g.len() };
        assert!(build_sphere(&d, &g, &sphere_defaults()).is_err());
    }
}
