//! The 3-DOF viewing sphere's part of the builder ([`SphereStrategy`];
//! Sections II-A, III-B.5, IV-B; DESIGN §6): the three phases of the 1-DOF
//! algorithm over the geodesic site graph.
//!
//! - **Phase I** ([`phase1`]): aspect-candidates are the connected
//!   components of equal labels; ω = size in sites, valid when ω ≥ Ω_min
//!   ([`BuilderConfig::theta_min`]), prominent when ω ≥ Ω_p
//!   ([`BuilderConfig::theta_p`]); links W(α₁, α₂) = min(|S₁|, |S₂|). Error
//!   regions are connected groups of non-valid candidates; every neighbour
//!   of a region is a valid candidate.
//! - **Phase II** is the shared one ([`crate::aag::builder`]).
//! - **Phase III** ([`phase3`]): rule 1 is shared; rule 2 grows the
//!   frequent adjacent classes into the region from its border; rule 3
//!   closes each frequent class within it; small regions and what remains
//!   take the paper's compromise. With a decode rule each region is
//!   instead decoded on the site graph
//!   (`Decoder::decode_graph` in `aag::decode`, issue #15).
//!
//! Every step touches a site a bounded number of times (the site graph has
//! degree ≤ 6), so the algorithm is linear in the number of sites (plus a
//! sort of the class-candidates).

pub(crate) mod phase1;
mod phase3;

pub(crate) use phase1::{aspects_of, components};

use super::builder::{build_with, Candidate, Histogram, Pass, Region, Strategy};
use super::decode::Decoder;
use super::output::{Aspect, AspectGraph, BuildOutput, PhaseStats};
use super::{BuilderConfig, ClassId, Extent, MISSING};
use crate::error::{Error, Result};
use crate::labels::{ModelBase, RawAspectData, Topology};
use crate::viewspace::GeodesicSphere;

/// The sphere's Ω_min default: 2 sites at every Q. Absolute, unlike the
/// circle's: Table III's noise redraws single sites, so error regions do
/// not shrink with Q, and 0.1 % of the 10Q² + 2 sites (2 at Q = 14) left
/// the AAG equal to the raw data at Q = 7 and 10 (docs/algorithm.md,
/// "Defaults that scale with the sampling").
pub const SPHERE_OMEGA_MIN: Extent = Extent::Sites(2);
/// The sphere's Ω_p default: 6 sites at every Q.
pub const SPHERE_OMEGA_P: Extent = Extent::Sites(6);
/// The sphere's N_min default: 6 sites at every Q.
pub const SPHERE_N_MIN: Extent = Extent::Sites(6);

/// Default parameters for the sphere at Q = 14 (1962 sites, about 60
/// aspects): Ω_min 2, Ω_p 6, N_min 6, T1–T4 as in 1-DOF, small candidates
/// of valid classes as anchors — chosen by the sweep in docs/sphere.md:
/// the best site accuracy against the clean data at every noise level on
/// five seeds, above the raw data's everywhere.
pub fn sphere_defaults() -> BuilderConfig {
    BuilderConfig {
        theta_min: SPHERE_OMEGA_MIN,
        theta_p: SPHERE_OMEGA_P,
        n_min: SPHERE_N_MIN,
        anchor_valid_classes: true,
        short_anchors: super::ShortAnchors::Off,
        ..BuilderConfig::default()
    }
}

/// The builder's strategy on a geodesic sphere (3-DOF).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SphereStrategy<'a> {
    sphere: &'a GeodesicSphere,
}

impl<'a> SphereStrategy<'a> {
    /// The strategy for objects on `sphere`.
    pub fn new(sphere: &'a GeodesicSphere) -> Self {
        SphereStrategy { sphere }
    }
}

/// Builds the 3-DOF AAG of one object (geodesic topology matching
/// `sphere`): a model base of that object alone.
pub fn build_sphere(
    data: &RawAspectData,
    sphere: &GeodesicSphere,
    cfg: &BuilderConfig,
) -> Result<BuildOutput> {
    data.validate()?;
    let mb = ModelBase::new(vec![data.clone()])?;
    build_sphere_base(&mb, sphere, cfg)
}

/// Builds the 3-DOF AAGs of a model base whose objects lie on `sphere`,
/// with one shared ASSOC_TABLE ([`crate::aag::build_model_base`] with a
/// sphere built once by the caller).
pub fn build_sphere_base(
    mb: &ModelBase,
    sphere: &GeodesicSphere,
    cfg: &BuilderConfig,
) -> Result<BuildOutput> {
    build_with(mb, cfg, &SphereStrategy::new(sphere))
}

impl Strategy for SphereStrategy<'_> {
    fn check(&self, o: &RawAspectData) -> Result<()> {
        match o.topology {
            Topology::Geodesic { frequency } if frequency == self.sphere.frequency() => Ok(()),
            t => Err(Error::Config {
                name: "topology",
                reason: format!(
                    "object `{}` has topology {t:?}: the 3-DOF builder needs a geodesic sphere of frequency {}",
                    o.object,
                    self.sphere.frequency()
                ),
            }),
        }
    }

    type Sites = Vec<usize>;

    fn candidates(&self, labels: &[ClassId]) -> Vec<Candidate> {
        components(labels, self.sphere).1
    }

    fn regions(&self, cands: &[Candidate], valid: &[bool], _g: usize) -> Vec<Region> {
        phase1::regions(cands, valid, self.sphere)
    }

    fn aspects(&self, labels: &[ClassId]) -> (Vec<Aspect>, AspectGraph) {
        aspects_of(labels, self.sphere)
    }

    /// 𝒢_α on the sphere: another candidate of the same class in the same
    /// error region.
    fn near_same_class(&self, reg: &Region, m: usize, cands: &[Candidate], _radius: usize) -> bool {
        reg.members
            .iter()
            .any(|&o| o != m && cands[o].class == cands[m].class)
    }

    fn boundary(&self, pass: &Pass, reg: &Region, labels: &mut [ClassId], st: &mut PhaseStats) {
        phase3::compromise(self.sphere, pass, &reg.sites, labels, st);
    }

    fn rule2(
        &self,
        _pass: &Pass,
        reg: &Region,
        grow: &[ClassId],
        labels: &mut [ClassId],
        _st: &mut PhaseStats,
    ) {
        phase3::rule2(self.sphere, reg, grow, labels);
    }

    fn rule3(
        &self,
        pass: &Pass,
        reg: &Region,
        hist: &Histogram,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) {
        phase3::rule3(self.sphere, pass, reg, hist, labels, st);
    }

    /// Phase III as decoding on the site graph
    /// ([`super::decode::Decoder::decode_graph`], issue #15 item 3): the
    /// region's sites by alpha-expansion over the valid classes and the
    /// anchors' classes, with the decoder's emissions and λ_d per cut edge.
    fn decode(
        &self,
        pass: &Pass,
        dec: &Decoder,
        reg: &Region,
        labels: &mut [ClassId],
        st: &mut PhaseStats,
    ) -> bool {
        let pos = |s: usize| reg.sites.binary_search(&s).ok();
        let obs: Vec<ClassId> = reg.sites.iter().map(|&s| pass.raw[s]).collect();
        let mut inner = Vec::with_capacity(reg.sites.len());
        let mut outer = Vec::with_capacity(reg.sites.len());
        for &s in &reg.sites {
            let (mut i, mut o) = (Vec::new(), Vec::new());
            for &b in self.sphere.neighbours(s) {
                match pos(b as usize) {
                    Some(p) => i.push(p as u32),
                    None => o.push(labels[b as usize]),
                }
            }
            inner.push(i);
            outer.push(o);
        }
        let part = dec.decode_graph(&obs, &inner, &outer);
        st.boundaries += 1;
        st.odb_sites += obs.len();
        if pass.model.rule.uses_assoc() {
            st.assoc_boundaries += 1;
        }
        for (&s, &c) in reg.sites.iter().zip(&part) {
            labels[s] = c;
        }
        true
    }

    /// The class of the nearest labelled site; with none at all, class 0.
    fn fill_unlabelled(&self, labels: &mut [ClassId]) {
        let rest: Vec<usize> = (0..labels.len())
            .filter(|&s| labels[s] == MISSING)
            .collect();
        phase3::grow_from_border(self.sphere, &rest, labels, |_| true);
        for l in labels.iter_mut().filter(|l| **l == MISSING) {
            *l = ClassId::new(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::labels::FeatureVector;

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
        assert_eq!(aag.objects[0].aspects.len(), 2);
        let out: Vec<u32> = aag.objects[0]
            .labels
            .iter()
            .map(|&c| aag.class(c).0[0])
            .collect();
        assert_eq!(out, lab);
        // Links are symmetric and the two hemispheres share a boundary.
        let o = &aag.objects[0];
        let (l0, l1): (Vec<_>, Vec<_>) = (o.neighbours(0).collect(), o.neighbours(1).collect());
        assert_eq!(l0.len(), 1);
        assert_eq!((l0[0].aspect, l1[0].aspect), (1, 0));
        assert!(l0[0].weight > 0.0);
        assert_eq!(l0[0].weight, l1[0].weight);
        // Each aspect lists its sites, ascending, and they are its labels'.
        for (a, asp) in o.aspects.iter().enumerate() {
            let sites = o.aspect_sites(a).expect("listed on the sphere");
            assert_eq!(sites.len(), asp.extent as usize);
            assert_eq!(sites[0], asp.start);
            assert!(sites.windows(2).all(|w| w[0] < w[1]));
            assert!(sites
                .iter()
                .all(|&s| o.labels[s as usize] == asp.class_index));
        }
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
        assert_eq!(aag.objects[0].stats.phase2_merges, flipped.len());
        // Each is a one-site region inside one class, and Phase II counts
        // it as (its class → the surrounding class): P = 1 ≥ T1, Type II.
        assert_eq!(aag.objects[0].census.counts, [0, flipped.len(), 0, 0, 0]);
        assert_eq!(aag.objects[0].aspects.len(), 2);
        let clean = hemispheres(&g);
        let out: Vec<u32> = aag.objects[0]
            .labels
            .iter()
            .map(|&c| aag.class(c).0[0])
            .collect();
        assert_eq!(out, clean);
    }

    #[test]
    fn the_decoder_resolves_a_region_between_two_aspects() {
        // Junk labels (each its own class, so none is valid) at every
        // other site of a belt along the equator: error regions touching
        // both hemispheres. The graph decoder gives each junk site the
        // class most of its neighbours have and recovers most of the clean
        // labelling (a belt wholly of junk would carry no information on
        // where the boundary lies).
        let g = GeodesicSphere::new(8).unwrap();
        let clean = hemispheres(&g);
        let mut lab = clean.clone();
        let mut belt = 0;
        for (s, d) in g.directions().iter().enumerate() {
            if d[2].abs() < 0.15 && s % 2 == 0 {
                lab[s] = 100 + s as u32;
                belt += 1;
            }
        }
        assert!(belt > 20);
        let fig7 = build_sphere(&data(8, &lab), &g, &sphere_defaults()).unwrap();
        let cfg = BuilderConfig {
            decision_rule: crate::aag::DecisionRule::Decode,
            ..sphere_defaults()
        };
        let aag = build_sphere(&data(8, &lab), &g, &cfg).unwrap();
        let o = &aag.objects[0];
        assert!(o.stats.boundaries > 0, "the decoder ran");
        let out: Vec<u32> = o.labels.iter().map(|&c| aag.class(c).0[0]).collect();
        assert!(out.iter().all(|&c| c == 0 || c == 4), "only valid classes");
        let wrong = out.iter().zip(&clean).filter(|(a, b)| a != b).count();
        assert!(wrong * 4 < belt, "{wrong} of {belt} belt sites wrong");
        let fig7: Vec<u32> = fig7.objects[0]
            .labels
            .iter()
            .map(|&c| fig7.class(c).0[0])
            .collect();
        let wrong7 = fig7.iter().zip(&clean).filter(|(a, b)| a != b).count();
        assert!(wrong <= wrong7, "decoder {wrong} wrong, Fig. 7 {wrong7}");
    }

    #[test]
    fn rejects_circle_topology() {
        let g = GeodesicSphere::new(2).unwrap();
        let mut d = data(2, &vec![0; g.len()]);
        d.topology = Topology::Circle { sites: g.len() };
        assert!(build_sphere(&d, &g, &sphere_defaults()).is_err());
    }
}
