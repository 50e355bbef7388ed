//! The one AAG builder (Section III-B), generic over the viewing space.
//!
//! The paper's 3-DOF algorithm "follows exactly on the same lines as the
//! 1-DOF algorithm"; so does this code. [`build_with`] runs the phases over
//! a whole model base with one shared ASSOC_TABLE, and asks a [`Strategy`]
//! only for what truly differs between the turntable circle and the
//! geodesic sphere: how aspect-candidates and error regions are found
//! (circular runs versus connected components), the links between aspects,
//! the census neighbourhood 𝒢_α, and how a region is cut (the 1-D
//! prefix-sum decision boundary versus the paper's 2-D compromise).
//!
//! - **Phase I**: the aspect-candidates of every object; valid when their
//!   extent is ≥ Θmin (and, with [`BuilderConfig::anchor_valid_classes`],
//!   whenever their class-candidate is valid); when an object has no valid
//!   candidate, its largest observed ones are (`stats.fallback_anchor`).
//!   ASSOC[c][c] starts at the extent of c's prominent candidates.
//! - **Error regions**: maximal connected groups of non-valid candidates,
//!   each with the valid candidates (anchors) around it.
//! - **Phase II** (Types II, III): a region of at most Θmin sites whose
//!   anchors share one class c joins c; ASSOC counts every merged site.
//! - **Phase III**: a logical pass with the Phase II table that only adds
//!   ASSOC counts, then the actual pass with the table frozen; each pass
//!   resolves every remaining region by Fig. 7: a small one (< Θmin) by a
//!   decision boundary; a large one by rule 1 (shared here), rule 2 and
//!   rule 3 with the remaining decision boundaries (the strategy's).
//!
//! Regions are independent (their borders are anchors, which no pass
//! relabels), so decisions do not depend on the order of regions or
//! objects.

use std::collections::{BTreeMap, HashMap};

use foldhash::fast::FixedState;

use super::assoc::AssocTable;
use super::boundary::CostModel;
use super::census::{census, ClassStats};
use super::class_id::{any_missing, class_range};
use super::decode::{Decoder, ASSOC_SMOOTHING};
use super::output::{Aspect, AspectGraph, BuildOutput, ObjectAag, PhaseStats};
use super::sites::SiteSet;
use super::{BuilderConfig, ClassId, MISSING};
use crate::error::{Error, LabelsError, Result};
use crate::labels::{ClassCandidate, FeatureScale, ModelBase, RawAspectData};

/// An aspect-candidate: a maximal connected set of sites with one label.
/// `T` is the viewing space's site set ([`Strategy::Sites`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Candidate<T = Vec<usize>> {
    /// Class-candidate index, or [`MISSING`] for missing views.
    pub class: ClassId,
    /// Its sites, in the space's order (on the circle an [`Arc`] from its
    /// first site, wrapping; on the sphere listed ascending).
    ///
    /// [`Arc`]: super::sites::Arc
    pub sites: T,
}

impl<T: SiteSet> Candidate<T> {
    /// The extent θ (ω on the sphere) in sites.
    pub fn len(&self) -> usize {
        self.sites.len()
    }
}

/// An error region: a maximal connected group of non-valid candidates.
/// `T` is the viewing space's site set ([`Strategy::Sites`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Region<T = Vec<usize>> {
    /// Its candidates (indices into the object's candidate list), in the
    /// space's order (on the circle an arc of consecutive candidates).
    pub members: T,
    /// Its sites, in the space's order (on the circle from the left anchor
    /// to the right one; on the sphere ascending).
    pub sites: T,
    /// The valid candidates around it (on the circle `[left, right]`, equal
    /// when the object has one valid candidate).
    pub anchors: Vec<usize>,
    /// The distinct classes of the anchors, ascending.
    pub classes: Vec<ClassId>,
}

/// What a Phase III pass decides with.
pub(crate) struct Pass<'a> {
    /// The object's raw class indices.
    pub raw: &'a [ClassId],
    /// The builder's parameters.
    pub cfg: &'a BuilderConfig,
    /// The site costs of decision boundaries.
    pub model: &'a CostModel<'a>,
    /// With a decode rule, the decoder that replaces Fig. 7 for every
    /// region ([`super::decode`]).
    pub decoder: Option<&'a Decoder>,
}

/// Calls `f(item, n)` once per run of `n` equal consecutive items: the
/// builder's counts are sums over sites, and neighbouring sites mostly
/// carry the same label, so one map update per run gives the same counts
/// with far fewer updates (the per-site map update was 40 % of the 1-DOF
/// builder at 10⁶ sites, issue #16).
fn for_each_run<T: PartialEq + Copy>(items: impl Iterator<Item = T>, mut f: impl FnMut(T, u64)) {
    let mut run: Option<(T, u64)> = None;
    for x in items {
        match &mut run {
            Some((r, n)) if *r == x => *n += 1,
            _ => {
                if let Some((r, n)) = run.replace((x, 1)) {
                    f(r, n);
                }
            }
        }
    }
    if let Some((r, n)) = run {
        f(r, n);
    }
}

/// The normalised frequency histogram of the observed classes of a region.
pub(crate) struct Histogram {
    /// Sites per observed class.
    pub counts: BTreeMap<ClassId, usize>,
    /// Observed (non-missing) sites of the region.
    pub observed: usize,
}

impl Histogram {
    /// The histogram of `raw` over `sites`.
    pub fn of(raw: &[ClassId], sites: &impl SiteSet) -> Self {
        let mut counts = BTreeMap::new();
        let mut observed = 0;
        let mut run: Option<(ClassId, usize)> = None;
        let mut flush = |run: Option<(ClassId, usize)>| {
            if let Some((c, n)) = run {
                *counts.entry(c).or_insert(0) += n;
                observed += n;
            }
        };
        // One count update per run of equal observed classes.
        sites.for_each(|s| {
            let c = raw[s];
            match &mut run {
                _ if c == MISSING => {}
                Some((r, n)) if *r == c => *n += 1,
                _ => flush(run.replace((c, 1))),
            }
        });
        flush(run);
        Histogram { counts, observed }
    }

    /// The histogram entry of class `c` (0 for an empty region).
    pub fn h(&self, c: ClassId) -> f64 {
        if self.observed == 0 {
            0.0
        } else {
            self.counts.get(&c).copied().unwrap_or(0) as f64 / self.observed as f64
        }
    }

    /// The most frequent class (the smaller index on ties).
    pub fn top(&self) -> Option<ClassId> {
        self.counts
            .iter()
            .max_by_key(|&(&c, &n)| (n, std::cmp::Reverse(c)))
            .map(|(&c, _)| c)
    }
}

/// The steps where the 1-DOF and 3-DOF builders differ. Every method works
/// on one object; `labels.len()` is its number of sites.
pub(crate) trait Strategy: Sync {
    /// How a candidate's or region's sites are held ([`super::sites`]).
    type Sites: SiteSet;

    /// Rejects an object that does not lie on this viewing space.
    fn check(&self, o: &RawAspectData) -> Result<()>;

    /// Phase I's clustering: the aspect-candidates of `labels`.
    fn candidates(&self, labels: &[ClassId]) -> Vec<Candidate<Self::Sites>>;

    /// The error regions of an object of `g` sites whose candidates are
    /// `cands`, `valid` marking the anchors.
    fn regions(
        &self,
        cands: &[Candidate<Self::Sites>],
        valid: &[bool],
        g: usize,
    ) -> Vec<Region<Self::Sites>>;

    /// The aspects of cleaned labels, and their links.
    fn aspects(&self, labels: &[ClassId]) -> (Vec<Aspect>, AspectGraph);

    /// The census's 𝒢_α test: does member `m` (an index into `cands`) of
    /// the large region `reg` have a candidate of its own class nearby
    /// (within `radius` sites where the space measures it)?
    fn near_same_class(
        &self,
        reg: &Region<Self::Sites>,
        m: usize,
        cands: &[Candidate<Self::Sites>],
        radius: usize,
    ) -> bool;

    /// A decision boundary over the whole of `reg` (a small region).
    /// `labels` holds [`MISSING`] on the region's sites on entry; the
    /// strategy labels them.
    fn boundary(
        &self,
        pass: &Pass,
        reg: &Region<Self::Sites>,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    );

    /// Rule 2: the anchors whose classes are in `grow` (each with histogram
    /// entry ≥ T3) take the region.
    fn rule2(
        &self,
        pass: &Pass,
        reg: &Region<Self::Sites>,
        grow: &[ClassId],
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    );

    /// Rule 3 (region growing for classes with entry ≥ T4, undone below
    /// Θmin) and decision boundaries for what remains.
    fn rule3(
        &self,
        pass: &Pass,
        reg: &Region<Self::Sites>,
        hist: &Histogram,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    );

    /// Phase III as decoding ([`super::decode`]): labels the whole of `reg`
    /// with `dec` and returns true, or returns false where the space has no
    /// decoder (Fig. 7's rules then run with the rule's fallback costs).
    fn decode(
        &self,
        _pass: &Pass,
        _dec: &Decoder,
        _reg: &Region<Self::Sites>,
        _labels: &mut [ClassId],
        _st: &mut PhaseStats,
    ) -> bool {
        false
    }

    /// Labels any site a pass left [`MISSING`] (a region without labelled
    /// border, which well-formed input does not produce).
    fn fill_unlabelled(&self, labels: &mut [ClassId]);
}

/// Phase I of one object.
struct Phase1<T> {
    cands: Vec<Candidate<T>>,
    valid: Vec<bool>,
    regions: Vec<Region<T>>,
    fallback: bool,
}

/// Builds the AAG of every object of `mb` with `strategy`'s viewing space.
///
/// Never inlined: one frame whose instructions
/// `scripts/callgrind-builders.sh` counts (called once per model base).
#[inline(never)]
pub(crate) fn build_with<S: Strategy>(
    mb: &ModelBase,
    cfg: &BuilderConfig,
    strategy: &S,
) -> Result<BuildOutput> {
    cfg.validate()?;
    // Fractions of the sites (Θmin, Θp, N_min) become counts at this model
    // base's sampling: the largest object's site count.
    let sites = mb.objects.iter().map(|o| o.sites.len()).max().unwrap_or(0);
    let cfg = &cfg.at_sites(sites)?;
    check_inputs(mb, cfg, strategy)?;
    let (classes, mut raw) = class_indices(mb);
    // The ranges over the distinct classes are the ranges over every site.
    let scale = FeatureScale::from_data(mb.features.len(), &classes);
    let dist_sq =
        |i: ClassId, j: ClassId| scale.distance_sq(&classes[i.index()], &classes[j.index()]);

    // Phase I over every object, then the model-base facts about classes.
    let cands: Vec<Vec<Candidate<S::Sites>>> = raw.iter().map(|r| strategy.candidates(r)).collect();
    let class_stats = ClassStats::new(&cands, classes.len());
    let mut assoc = AssocTable::new(classes.len());
    let mut counted: Vec<Vec<bool>> = raw.iter().map(|r| vec![false; r.len()]).collect();
    let phase1 = phase1_all(
        strategy,
        &raw,
        cands,
        cfg,
        &class_stats,
        &mut assoc,
        &mut counted,
    );

    let (stats, mut after2, resolved) = phase2_all(&raw, &phase1, cfg, &mut assoc, &mut counted);
    let assoc_phase2 = assoc.clone();

    // Phase III, logical pass: decisions with the Phase II table; every
    // site not yet counted is counted as (observed, assigned).
    let model = |table, rule| CostModel {
        dist_sq: &dist_sq,
        assoc: table,
        rule,
        t1: cfg.t1,
        min_support: cfg.assoc_min_support() as u64,
    };
    let decoders = Decoders::new(&classes, &class_stats, cfg);
    let logical_decoder = decoders.of(&assoc_phase2, cfg.decision_rule);
    // The logical pass's labels are only counted: one buffer for every
    // object, then the first object's actual labels (issue #16: fewer
    // fresh pages per build).
    let mut scratch = Vec::new();
    for (i, p) in phase1.iter().enumerate() {
        let m = model(&assoc_phase2, cfg.decision_rule);
        let (logical, _) = phase3(
            strategy,
            &raw[i],
            copied(scratch, &after2[i]),
            p,
            &resolved[i],
            cfg,
            &m,
            logical_decoder.as_ref(),
        );
        count_pairs(&raw[i], &logical, &mut counted[i], &mut assoc);
        scratch = logical;
    }
    let mut scratch = Some(scratch);

    // Phase III, actual pass with the table frozen; and the same without
    // ASSOC estimates, for Err. redn.
    let actual = model(&assoc, cfg.decision_rule);
    let plain = model(&assoc, cfg.decision_rule.without_assoc());
    let actual_decoder = decoders.of(&assoc, cfg.decision_rule);
    let plain_decoder = decoders.of(&assoc, cfg.decision_rule.without_assoc());
    drop(counted);
    let mut objects = Vec::with_capacity(raw.len());
    for (i, p) in phase1.into_iter().enumerate() {
        let pass = |from, m, d| phase3(strategy, &raw[i], from, &p, &resolved[i], cfg, m, d);
        let from = copied(scratch.take().unwrap_or_default(), &after2[i]);
        let (labels, s3) = pass(from, &actual, actual_decoder.as_ref());
        // The object's last pass works in Phase II's labels themselves.
        let from = std::mem::take(&mut after2[i]);
        let (labels_without_assoc, _) = pass(from, &plain, plain_decoder.as_ref());
        let census = census(
            strategy,
            &raw[i],
            &p.cands,
            &p.regions,
            cfg,
            &class_stats,
            &assoc,
        );
        // Phase I's candidates and regions are done with: freed before the
        // aspects are made, so that the build's peak memory holds the
        // output and not both (issue #16: page faults at 10⁶ sites).
        drop(p);
        let o = &mb.objects[i];
        let (aspects, graph) = strategy.aspects(&labels);
        objects.push(ObjectAag {
            object: o.object.clone(),
            topology: o.topology,
            aspects,
            graph,
            census,
            // In place: the ids become the public labels in their own
            // allocation (the same size and alignment), not a copy.
            raw: std::mem::take(&mut raw[i])
                .into_iter()
                .map(ClassId::observed)
                .collect(),
            labels,
            labels_without_assoc,
            stats: PhaseStats {
                rule1: s3.rule1,
                rule2: s3.rule2,
                rule3_grown: s3.rule3_grown,
                boundaries: s3.boundaries,
                assoc_boundaries: s3.assoc_boundaries,
                odb_sites: s3.odb_sites,
                ..stats[i].clone()
            },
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

/// `buf` holding a copy of `from` (its allocation reused when large
/// enough).
fn copied(mut buf: Vec<ClassId>, from: &[ClassId]) -> Vec<ClassId> {
    buf.clear();
    buf.extend_from_slice(from);
    buf
}

/// Counts every site not yet `counted` and not missing as (observed `raw`,
/// assigned `labels`) in `assoc`, and marks it counted. Runs of one pair
/// are added at once (labels are piecewise constant), the same table as
/// site by site.
fn count_pairs(raw: &[ClassId], labels: &[ClassId], counted: &mut [bool], assoc: &mut AssocTable) {
    let fresh = raw.iter().zip(labels).zip(counted.iter_mut());
    let pairs = fresh.filter_map(|((&o, &a), done)| {
        (!*done && o != MISSING).then(|| {
            *done = true;
            (o, a)
        })
    });
    for_each_run(pairs, |(o, a), n| assoc.add(o, a, n));
}

/// What the decode rules ([`super::decode`]) build their decoder from:
/// the classes, the states and the parameters.
struct Decoders<'a> {
    classes: &'a [ClassCandidate],
    states: Vec<ClassId>,
    cfg: &'a BuilderConfig,
}

impl<'a> Decoders<'a> {
    /// The decode rules' states: the model base's valid class-candidates;
    /// with a prior, also the classes the prior has seen as actual at ≥
    /// N_min sites (true aspects the raw data rarely shows as themselves).
    fn new(
        classes: &'a [ClassCandidate],
        class_stats: &ClassStats,
        cfg: &'a BuilderConfig,
    ) -> Self {
        let prior_actual = cfg
            .assoc_prior
            .as_ref()
            .map(|p| p.actual_support(classes))
            .unwrap_or_default();
        let states = class_range(classes.len())
            .filter(|&c| {
                class_stats.is_valid(c, cfg)
                    || prior_actual
                        .get(c.index())
                        .is_some_and(|&n| n >= cfg.n_min() as u64)
            })
            .collect();
        Decoders {
            classes,
            states,
            cfg,
        }
    }

    /// The decoder of `rule` over `table` (with the prior added), or `None`
    /// for a rule that does not decode.
    fn of(&self, table: &AssocTable, rule: super::DecisionRule) -> Option<Decoder> {
        let cfg = self.cfg;
        let with_prior = |table: &AssocTable| match &cfg.assoc_prior {
            Some(p) => p.added_to(table, self.classes),
            None => table.clone(),
        };
        match rule {
            super::DecisionRule::AssocDecode if cfg.decode_factorised => {
                Some(Decoder::from_assoc_factorised(
                    &with_prior(table),
                    self.classes,
                    &self.states,
                    ASSOC_SMOOTHING,
                    cfg.decode_penalty,
                    cfg.decode_min_extent(),
                ))
            }
            super::DecisionRule::AssocDecode => Some(Decoder::from_assoc(
                &with_prior(table),
                &self.states,
                ASSOC_SMOOTHING,
                cfg.decode_penalty,
                cfg.decode_min_extent(),
            )),
            super::DecisionRule::Decode => Some(Decoder::plain(
                table,
                &self.states,
                cfg.decode_penalty,
                cfg.decode_min_extent(),
            )),
            _ => None,
        }
    }
}

/// The configuration and every object checked before any work: the
/// strategy's viewing space, and at least one observed view per object.
fn check_inputs<S: Strategy>(mb: &ModelBase, cfg: &BuilderConfig, strategy: &S) -> Result<()> {
    cfg.validate()?;
    for (i, o) in mb.objects.iter().enumerate() {
        strategy.check(o)?;
        if o.sites.iter().all(Option::is_none) {
            return Err(Error::InvalidData(LabelsError::new(
                format!("objects[{i}].sites"),
                format!(
                    "object `{}` has no observed view ({} sites, all missing): the builder \
                     needs at least one class-candidate to label its sites with",
                    o.object,
                    o.sites.len()
                ),
            )));
        }
    }
    Ok(())
}

/// The model base's distinct class-candidates in ascending order, and each
/// object's sites as indices into them ([`MISSING`] for a missing view).
///
/// One hash look-up per site (none where a site repeats its predecessor's
/// class-candidate, the common case), then a sort of the distinct classes
/// only: linear in the number of sites, where sorting and deduplicating a
/// clone of every site's feature vector was O(G log G) with an allocation
/// per site.
fn class_indices(mb: &ModelBase) -> (Vec<ClassCandidate>, Vec<Vec<ClassId>>) {
    // foldhash with a fixed seed: fast on short keys, and the ids do not
    // depend on the hash anyway (assigned in site order, then sorted).
    let mut ids: HashMap<&ClassCandidate, ClassId, FixedState> = HashMap::default();
    let mut distinct: Vec<&ClassCandidate> = Vec::new();
    let mut raw: Vec<Vec<ClassId>> = Vec::with_capacity(mb.objects.len());
    for o in &mb.objects {
        let mut prev: Option<(&ClassCandidate, ClassId)> = None;
        let ids_of_object = o
            .sites
            .iter()
            .map(|s| {
                let Some(v) = s else { return MISSING };
                if let Some((p, id)) = prev {
                    // Element by element: a feature vector is a few
                    // numbers, and `==` on the vectors calls memcmp (8 %
                    // of the build at 10⁶ sites).
                    if p.0.len() == v.0.len() && p.0.iter().zip(&v.0).all(|(a, b)| a == b) {
                        return id;
                    }
                }
                let id = *ids.entry(v).or_insert_with(|| {
                    distinct.push(v);
                    ClassId::new((distinct.len() - 1) as u32)
                });
                prev = Some((v, id));
                id
            })
            .collect();
        raw.push(ids_of_object);
    }
    let mut order: Vec<u32> = (0..distinct.len() as u32).collect();
    order.sort_unstable_by(|&a, &b| distinct[a as usize].cmp(distinct[b as usize]));
    // First-seen id → sorted id, as ids (no conversion per site).
    let mut rank = vec![ClassId::default(); distinct.len()];
    for (r, &p) in order.iter().enumerate() {
        rank[p as usize] = ClassId::new(r as u32);
    }
    for ids_of_object in &mut raw {
        for id in ids_of_object.iter_mut().filter(|id| **id != MISSING) {
            *id = rank[id.index()];
        }
    }
    let classes = order
        .iter()
        .map(|&p| distinct[p as usize].clone())
        .collect();
    (classes, raw)
}

/// Phase I's anchors and error regions of every object; the anchors of
/// extent ≥ Θp enter the ASSOC_TABLE as (c, c), their sites `counted`.
fn phase1_all<S: Strategy>(
    strategy: &S,
    raw: &[Vec<ClassId>],
    cands: Vec<Vec<Candidate<S::Sites>>>,
    cfg: &BuilderConfig,
    class_stats: &ClassStats,
    assoc: &mut AssocTable,
    counted: &mut [Vec<bool>],
) -> Vec<Phase1<S::Sites>> {
    let mut phase1: Vec<Phase1<S::Sites>> = Vec::with_capacity(raw.len());
    let theta_p = cfg.theta_p();
    for (i, cands) in cands.into_iter().enumerate() {
        let (valid, fallback) = valid_candidates(&cands, cfg, class_stats);
        for c in &cands {
            if c.class != MISSING && c.len() >= theta_p {
                assoc.add(c.class, c.class, c.len() as u64);
                c.sites.fill(&mut counted[i], true);
            }
        }
        let regions = strategy.regions(&cands, &valid, raw[i].len());
        phase1.push(Phase1 {
            cands,
            valid,
            regions,
            fallback,
        });
    }
    phase1
}

/// The anchors of Phase I: candidates of extent ≥ Θmin (or, with
/// `anchor_valid_classes`, of a valid class-candidate); when none, every
/// largest observed candidate, and `true`.
fn valid_candidates<T: SiteSet>(
    cands: &[Candidate<T>],
    cfg: &BuilderConfig,
    class_stats: &ClassStats,
) -> (Vec<bool>, bool) {
    use super::ShortAnchors;
    let theta_min = cfg.theta_min();
    // The longest candidate and the sites of each class in this object.
    let mut own: HashMap<ClassId, (usize, usize), FixedState> = HashMap::default();
    if matches!(
        cfg.short_anchors,
        ShortAnchors::SameObject | ShortAnchors::ObjectValidClass
    ) {
        for c in cands {
            let m = own.entry(c.class).or_insert((0, 0));
            m.0 = m.0.max(c.len());
            m.1 += c.len();
        }
    }
    let short_anchor = |c: &Candidate<T>| {
        let k = c.class.index();
        match cfg.short_anchors {
            ShortAnchors::Off => false,
            ShortAnchors::EstablishedClass => class_stats.max_extent[k] >= theta_min,
            ShortAnchors::ProminentClass => class_stats.max_extent[k] >= cfg.theta_p(),
            ShortAnchors::SameObject => own.get(&c.class).is_some_and(|m| m.0 >= theta_min),
            ShortAnchors::ObjectValidClass => own
                .get(&c.class)
                .is_some_and(|m| m.0 >= theta_min || m.1 >= cfg.n_min()),
            ShortAnchors::ValidClass => class_stats.is_valid(c.class, cfg),
        }
    };
    let mut valid: Vec<bool> = cands
        .iter()
        .map(|c| {
            c.class != MISSING
                && (c.len() >= theta_min
                    || (cfg.anchor_valid_classes && class_stats.is_valid(c.class, cfg))
                    || short_anchor(c))
        })
        .collect();
    if valid.iter().any(|&v| v) {
        return (valid, false);
    }
    let observed = || cands.iter().filter(|c| c.class != MISSING);
    let longest = observed().map(Candidate::len).max().unwrap_or(0);
    for (v, c) in valid.iter_mut().zip(cands) {
        *v = c.class != MISSING && c.len() == longest;
    }
    (valid, true)
}

/// Phase II over every object: each object's phase statistics so far,
/// labels after Phase II, and which of its regions Phase II resolved.
#[allow(clippy::type_complexity)]
fn phase2_all<T: SiteSet>(
    raw: &[Vec<ClassId>],
    phase1: &[Phase1<T>],
    cfg: &BuilderConfig,
    assoc: &mut AssocTable,
    counted: &mut [Vec<bool>],
) -> (Vec<PhaseStats>, Vec<Vec<ClassId>>, Vec<Vec<bool>>) {
    let mut stats: Vec<PhaseStats> = Vec::with_capacity(raw.len());
    let mut after2: Vec<Vec<ClassId>> = Vec::with_capacity(raw.len());
    let mut resolved: Vec<Vec<bool>> = Vec::with_capacity(raw.len());
    for (i, p) in phase1.iter().enumerate() {
        let mut st = PhaseStats {
            candidates: p.cands.len(),
            valid_candidates: p.valid.iter().filter(|&&v| v).count(),
            regions: p.regions.len(),
            fallback_anchor: p.fallback,
            ..PhaseStats::default()
        };
        let (labels, done) = phase2(&raw[i], p, cfg, assoc, &mut counted[i], &mut st);
        after2.push(labels);
        resolved.push(done);
        stats.push(st);
    }
    (stats, after2, resolved)
}

/// Phase II on one object: returns its labels and which regions it
/// resolved.
fn phase2<T: SiteSet>(
    raw: &[ClassId],
    p: &Phase1<T>,
    cfg: &BuilderConfig,
    assoc: &mut AssocTable,
    counted: &mut [bool],
    st: &mut PhaseStats,
) -> (Vec<ClassId>, Vec<bool>) {
    let mut labels = raw.to_vec();
    let mut resolved = vec![false; p.regions.len()];
    for (r, reg) in p.regions.iter().enumerate() {
        if reg.sites.len() > cfg.theta_min() || reg.classes.len() != 1 {
            continue;
        }
        let c = reg.classes[0];
        reg.sites.fill(&mut labels, c);
        reg.sites.for_each(|s| {
            if raw[s] != MISSING && !counted[s] {
                assoc.add(raw[s], c, 1);
                counted[s] = true;
            }
        });
        // The anchors' sites not yet counted, as (c, c): one entry update
        // for all of them.
        let mut anchor_sites = 0;
        for &a in &reg.anchors {
            p.cands[a].sites.for_each(|s| {
                if !counted[s] {
                    anchor_sites += 1;
                    counted[s] = true;
                }
            });
        }
        assoc.add(c, c, anchor_sites);
        resolved[r] = true;
        st.phase2_merges += 1;
        st.phase2_sites += reg.sites.len();
    }
    (labels, resolved)
}

/// One Phase III pass over the regions Phase II left, decisions taken with
/// `model` (and `decoder`, for the decode rules): `labels` holds the
/// labels after Phase II on entry and the pass's labels on return (the
/// caller picks the buffer: a reused one, or Phase II's own for the
/// object's last pass).
#[allow(clippy::too_many_arguments)]
fn phase3<S: Strategy>(
    strategy: &S,
    raw: &[ClassId],
    mut labels: Vec<ClassId>,
    p: &Phase1<S::Sites>,
    resolved: &[bool],
    cfg: &BuilderConfig,
    model: &CostModel,
    decoder: Option<&Decoder>,
) -> (Vec<ClassId>, PhaseStats) {
    let pass = Pass {
        raw,
        cfg,
        model,
        decoder,
    };
    let mut st = PhaseStats::default();
    for (reg, _) in p.regions.iter().zip(resolved).filter(|(_, &done)| !done) {
        reg.sites.fill(&mut labels, MISSING);
        resolve(strategy, &pass, reg, &mut labels, &mut st);
    }
    if any_missing(&labels) {
        strategy.fill_unlabelled(&mut labels);
    }
    (labels, st)
}

/// Resolves one region (Fig. 7): a small one by a decision boundary, a
/// large one by the histogram rules.
fn resolve<S: Strategy>(
    strategy: &S,
    pass: &Pass,
    reg: &Region<S::Sites>,
    labels: &mut [ClassId],
    st: &mut PhaseStats,
) {
    let cfg = pass.cfg;
    if let Some(dec) = pass.decoder {
        if strategy.decode(pass, dec, reg, labels, st) {
            return;
        }
    }
    if reg.sites.len() < cfg.theta_min() {
        strategy.boundary(pass, reg, labels, st);
        return;
    }
    let hist = Histogram::of(pass.raw, &reg.sites);
    // Rule 1: the region is mostly the class of all its anchors.
    if let Some(top) = hist.top() {
        if hist.h(top) >= cfg.t2 && reg.classes[..] == [top] {
            reg.sites.fill(labels, top);
            st.rule1 += 1;
            return;
        }
    }
    // Rule 2: an anchor's class is frequent in the region.
    let grow: Vec<ClassId> = reg
        .classes
        .iter()
        .copied()
        .filter(|&c| hist.h(c) >= cfg.t3)
        .collect();
    if !grow.is_empty() {
        st.rule2 += 1;
        strategy.rule2(pass, reg, &grow, labels, st);
        return;
    }
    strategy.rule3(pass, reg, &hist, labels, st);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aag::class_id::ids;

    #[test]
    fn each_run_is_reported_once_with_its_length() {
        let mut got = Vec::new();
        for_each_run([1, 1, 2, 2, 2, 1, 3].into_iter(), |x, n| got.push((x, n)));
        assert_eq!(got, [(1, 2), (2, 3), (1, 1), (3, 1)]);
        let mut none: Vec<(u8, u64)> = Vec::new();
        for_each_run(std::iter::empty::<u8>(), |x, n| none.push((x, n)));
        assert!(none.is_empty());
    }

    #[test]
    fn histogram_counts_every_observed_site_of_the_region() {
        let c = ClassId::new;
        let raw = [c(0), c(0), MISSING, c(2), c(0), c(2), c(2), MISSING, c(1)];
        let sites = vec![8, 0, 1, 2, 3, 4, 5, 6];
        let h = Histogram::of(&raw, &sites);
        assert_eq!(h.observed, 7);
        let counts: Vec<(ClassId, usize)> = h.counts.into_iter().collect();
        assert_eq!(counts, [(c(0), 3), (c(1), 1), (c(2), 3)]);
    }

    #[test]
    fn pairs_counted_by_runs_equal_site_by_site() {
        let m = MISSING.get();
        let raw = ids(&[0, 0, 1, m, 1, 2, 2, 0, 0, 0]);
        let labels = ids(&[0, 0, 0, 0, 2, 2, 2, 2, 0, 0]);
        let mut counted = vec![false; raw.len()];
        counted[1] = true;
        counted[6] = true;
        let mut by_runs = AssocTable::new(3);
        let mut marks = counted.clone();
        count_pairs(&raw, &labels, &mut marks, &mut by_runs);
        let mut by_sites = AssocTable::new(3);
        for s in 0..raw.len() {
            if !counted[s] && raw[s] != MISSING {
                by_sites.add(raw[s], labels[s], 1);
            }
        }
        assert_eq!(by_runs, by_sites);
        assert_eq!(by_runs.count(raw[0], labels[0]), 3);
        assert_eq!(
            marks,
            [true, true, true, false, true, true, true, true, true, true]
        );
    }
}
