//! The AAG builder (Section III-B): Phases I–III with the ASSOC_TABLE, and
//! the error census of Types I–V (Section II-A).
//!
//! [`build_model_base`] runs the algorithm over a model base of objects on
//! one viewing space: the turntable circle (1-DOF) or the geodesic sphere
//! (3-DOF). There is one builder ([`builder::build_with`]), generic over a
//! [`builder::Strategy`] that holds only what differs between the two
//! spaces ([`circle::CircleStrategy`], [`sphere::SphereStrategy`]). The
//! ASSOC_TABLE is shared by the model base, as the paper's 𝒜 and 𝒞 are:
//! Phase I runs over every object, then Phase II, then Phase III's logical
//! pass, then its actual pass.

pub mod assoc;
pub mod boundary;
pub mod builder;
pub(crate) mod candidates;
pub mod census;
pub mod circle;
pub mod class_id;
pub mod decode;
pub mod document;
pub mod output;
pub(crate) mod sites;
pub mod sphere;

use serde::{Deserialize, Serialize};

pub use assoc::{AssocOutput, AssocPrior, AssocTable};
pub use boundary::DecisionRule;
pub(crate) use builder::build_with;
pub use census::{Census, ErrorType};
pub(crate) use circle::CircleStrategy;
pub(crate) use class_id::MISSING;
pub use class_id::{ClassId, SiteLabel};
pub use output::{Aspect, AspectGraph, BuildOutput, Link, Neighbours, ObjectAag, PhaseStats};

use crate::error::{Error, Result};
use crate::labels::{ModelBase, Topology};
use crate::viewspace::GeodesicSphere;

/// Builds the AAG of every object of a model base whose objects all lie on
/// the circle, or all on one geodesic sphere.
pub fn build_model_base(mb: &ModelBase, cfg: &BuilderConfig) -> Result<BuildOutput> {
    let first = mb.objects.first().map(|o| o.topology);
    match first {
        Some(Topology::Geodesic { frequency }) => {
            let sphere = GeodesicSphere::new(frequency)?;
            sphere::build_sphere_base(mb, &sphere, cfg)
        }
        _ => build_with(mb, cfg, &CircleStrategy),
    }
}

/// The number of sites per object the builder's defaults were first set
/// for (DESIGN.md's 200-step turntable): a [`Extent::Fraction`] `f` is
/// `f × REFERENCE_SITES` sites there, and [`Extent::sites`] reads an
/// unresolved fraction at this count.
pub const REFERENCE_SITES: usize = 200;

/// A site-count threshold of the builder (Θmin, Θp, N_min): an absolute
/// number of sites, or a fraction of one object's viewing space (the turn
/// on the circle, the site count 10Q² + 2 on the sphere), so that the same
/// configuration means the same aspect extent at 36, 50 or 200 steps.
/// [`build_with`] resolves fractions against the model base's site count
/// ([`BuilderConfig::at_sites`]) before Phase I. In JSON an absolute
/// value is a number (`4`), a fraction `{"fraction": 0.02}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Extent {
    /// Exactly this many sites at any sampling.
    Sites(usize),
    /// This fraction of one object's sites, rounded to the nearest count,
    /// and at least `at_least` sites (sensor errors come per view, so
    /// their runs do not shorten with the sampling as aspects do).
    Fraction {
        /// The fraction, 0 < f ≤ 1.
        fraction: f64,
        /// The fewest sites, whatever the sampling.
        #[serde(default = "one")]
        at_least: usize,
    },
}

fn one() -> usize {
    1
}

impl Extent {
    /// A fraction of the sites, at least one site.
    pub const fn fraction(fraction: f64) -> Self {
        Extent::Fraction {
            fraction,
            at_least: 1,
        }
    }

    /// A fraction of the sites, at least `at_least` sites.
    pub const fn fraction_at_least(fraction: f64, at_least: usize) -> Self {
        Extent::Fraction { fraction, at_least }
    }

    /// The count at `sites` sites per object: a fraction rounded to the
    /// nearest integer, at least `floor`.
    pub fn at(self, sites: usize, floor: usize) -> usize {
        match self {
            Extent::Sites(n) => n,
            Extent::Fraction { fraction, at_least } => {
                fraction_at(fraction, at_least, sites, floor)
            }
        }
    }

    /// Whether the floor `at_least` binds at `sites` sites: a fraction whose
    /// rounded count is below it (never for an absolute value).
    pub fn floored(self, sites: usize) -> bool {
        match self {
            Extent::Sites(_) => false,
            Extent::Fraction { fraction, at_least } => {
                ((fraction * sites as f64).round() as usize) < at_least
            }
        }
    }

    /// The count in force: an absolute value as it is; a fraction not yet
    /// resolved against a model base is read at [`REFERENCE_SITES`] (the
    /// builder itself only sees resolved values).
    pub fn sites(self) -> usize {
        self.at(REFERENCE_SITES, 1)
    }
}

/// [`Extent::at`] of a fraction. Out of line and cold: the builder reads
/// resolved counts ([`Extent::Sites`]) in its loops, and inlined, the
/// rounding was computed speculatively at every read.
#[cold]
#[inline(never)]
fn fraction_at(fraction: f64, at_least: usize, sites: usize, floor: usize) -> usize {
    ((fraction * sites as f64).round() as usize)
        .max(at_least)
        .max(floor)
}

impl From<usize> for Extent {
    fn from(n: usize) -> Self {
        Extent::Sites(n)
    }
}

impl std::fmt::Display for Extent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Extent::Sites(n) => write!(f, "{n}"),
            Extent::Fraction { fraction, at_least } if *at_least > 1 => {
                write!(f, "{}% of the sites (≥ {at_least})", 100.0 * fraction)
            }
            Extent::Fraction { fraction, .. } => write!(f, "{}% of the sites", 100.0 * fraction),
        }
    }
}

/// Θmin's default: 2 % of the sites, at least 2 (4 at 200 steps, 2 at 36
/// or 50). Chosen on the tuning seeds at 36, 50, 100 and 200 steps for both
/// image model bases and the simulator (docs/algorithm.md, "Defaults that
/// scale with the sampling").
pub const DEFAULT_THETA_MIN: Extent = Extent::fraction_at_least(0.02, 2);
/// Θp's default: 4 % of the sites, at least 2 (8 at 200 steps).
pub const DEFAULT_THETA_P: Extent = Extent::fraction_at_least(0.04, 2);
/// N_min's default: 4 % of one object's sites, at least 2 (8 at 200 steps).
pub const DEFAULT_N_MIN: Extent = Extent::fraction_at_least(0.04, 2);

/// Parameters of the AAG construction algorithm (Section II-A, III-B).
/// The site-count defaults are fractions of the sites ([`Extent`]), so
/// they follow the sampling; `docs/algorithm.md` says how they were chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BuilderConfig {
    /// Θmin: minimum extent (sites, or a fraction of the sites) of a
    /// *valid* aspect-candidate.
    pub theta_min: Extent,
    /// Θp: minimum extent of a *prominent* aspect-candidate (Θp ≥ Θmin).
    pub theta_p: Extent,
    /// N_min: a class-candidate observed at fewer sites over the model base,
    /// with no valid aspect-candidate, is not a valid class-candidate (a
    /// fraction is of one object's sites).
    pub n_min: Extent,
    /// T1: association threshold on P(c'_actual | c_observed) (Type II vs
    /// Type III, and the Correctness metric), 0 < T1 < 1.
    pub t1: f64,
    /// T2: Phase III rule 1, the histogram maximum needed to merge a whole
    /// large region into its (equal-class) neighbours.
    pub t2: f64,
    /// T3: Phase III rule 2, the histogram entry for a neighbour's class
    /// needed to give the region to the neighbours.
    pub t3: f64,
    /// T4: Phase III rule 3, the histogram entry needed to try region
    /// growing for a class inside the region.
    pub t4: f64,
    /// Largest gap (sites) that rule 3's region growing bridges between two
    /// candidates of one class (the blank in Fig. 7, "gap(a_k, a_l) ≤ _");
    /// `None` means Θmin.
    pub rule3_gap: Option<usize>,
    /// How ASSOC_TABLE estimates enter a decision boundary.
    pub decision_rule: DecisionRule,
    /// Fewest sites an observed class-candidate's ASSOC_TABLE row must rest
    /// on before a decision boundary uses its estimates; `None` means N_min.
    pub assoc_min_support: Option<usize>,
    /// Radius (sites) of the neighbourhood 𝒢_α of a candidate in the Type
    /// IV/V test of the census; `None` means Θmin.
    pub census_neighbourhood: Option<usize>,
    /// λ_d: the decoder's penalty per aspect change, in −ln P units, for
    /// the decode rules ([`DecisionRule::Decode`], [`DecisionRule::AssocDecode`];
    /// an extension beyond the paper, which has no such symbol).
    pub decode_penalty: f64,
    /// With [`DecisionRule::AssocDecode`], the emissions are factorised per
    /// feature (P(o | x) = Π_f P_f(o_f | x_f), [`decode::Decoder::from_assoc_factorised`]);
    /// otherwise one ASSOC_TABLE column per class.
    #[serde(skip_serializing_if = "is_false")]
    pub decode_factorised: bool,
    /// The decode rules' minimum extent (sites) of an aspect created inside
    /// a region — the decoder's Θmin, apart from the Θmin of Phase I's
    /// valid candidates (the anchors); `None` means Θmin. An extension
    /// beyond the paper (issue #15): long anchors with shorter decoded
    /// aspects between them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decode_min_extent: Option<usize>,
    /// With [`DecisionRule::AssocDecode`], a prior ASSOC_TABLE learned
    /// where the truth is known, added to the model base's table before the
    /// decoder reads it (an extension beyond the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assoc_prior: Option<AssocPrior>,
    /// When true, a small candidate (extent < Θmin) whose class-candidate
    /// is *valid* (observed at ≥ N_min sites, or with a valid candidate
    /// somewhere) is an anchor like a valid candidate, not an error (the
    /// paper's conditions 1–2 of a Type II error applied to every type).
    /// The sphere's default ([`sphere::sphere_defaults`], docs/sphere.md);
    /// off on the circle.
    #[serde(skip_serializing_if = "is_false")]
    pub anchor_valid_classes: bool,
    /// Which small candidates (extent < Θmin) are anchors on evidence
    /// other than their own extent ([`ShortAnchors`]; an extension beyond
    /// the paper, issue #15: true aspects shorter than Θmin). In force only
    /// where a fractional Θmin's floor binds (the sampling is so coarse
    /// that the fraction is below `at_least` sites, [`Extent::floored`]):
    /// [`BuilderConfig::at_sites`] turns it off elsewhere; with an
    /// absolute Θmin it applies as set (`aag build/run --theta-min` set it
    /// off). Default [`DEFAULT_SHORT_ANCHORS`]. Written only when on, so
    /// a document or config without the field reads as `off` (what wrote
    /// it: a document round-trips exactly, and a parameter set without it
    /// is the paper's rule, as `--theta-min` is).
    #[serde(
        default = "ShortAnchors::off",
        skip_serializing_if = "ShortAnchors::is_off"
    )]
    pub short_anchors: ShortAnchors,
}

/// The default [`ShortAnchors`] rule (in force where Θmin's floor binds):
/// chosen on the tuning seeds at 36 and 50 steps (docs/algorithm.md,
/// "Short true aspects").
pub const DEFAULT_SHORT_ANCHORS: ShortAnchors = ShortAnchors::ObjectValidClass;

/// Which candidates shorter than Θmin are anchors (valid) anyway: the
/// evidence that a short run is a true aspect rather than a detector error.
/// At coarse sampling (36–50 views) a fifth of the true aspects are a
/// single view, shorter than the floor of Θmin, and the paper's rule (only
/// extent counts) merges every one of them away: on clean labels the AAG
/// was then below the raw data (docs/algorithm.md, "Short true aspects").
/// The classes are the paper's validity tests (extent ≥ Θmin, ≥ N_min
/// sites) applied over the model base or over one object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShortAnchors {
    /// The paper: a candidate anchors only when its extent is ≥ Θmin.
    #[default]
    Off,
    /// A short candidate whose class-candidate has a valid candidate
    /// (extent ≥ Θmin) somewhere in the model base.
    EstablishedClass,
    /// A short candidate whose class-candidate has a prominent candidate
    /// (extent ≥ Θp) somewhere in the model base.
    ProminentClass,
    /// A short candidate whose class-candidate has a valid candidate
    /// (extent ≥ Θmin) in the same object.
    SameObject,
    /// A short candidate whose class-candidate is valid within its own
    /// object: a candidate of extent ≥ Θmin there, or ≥ N_min sites of the
    /// object observed as it (a symmetric object shows a short aspect once
    /// per period).
    ObjectValidClass,
    /// A short candidate whose class-candidate is valid
    /// ([`BuilderConfig::anchor_valid_classes`]: observed at ≥ N_min sites
    /// of the model base, or with a valid candidate).
    ValidClass,
}

impl ShortAnchors {
    fn off() -> Self {
        ShortAnchors::Off
    }

    fn is_off(&self) -> bool {
        *self == ShortAnchors::Off
    }
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl Default for BuilderConfig {
    fn default() -> Self {
        BuilderConfig {
            theta_min: DEFAULT_THETA_MIN,
            theta_p: DEFAULT_THETA_P,
            n_min: DEFAULT_N_MIN,
            t1: 0.5,
            t2: 0.6,
            t3: 0.3,
            t4: 0.2,
            rule3_gap: None,
            decision_rule: DecisionRule::default(),
            assoc_min_support: None,
            census_neighbourhood: None,
            decode_penalty: decode::DEFAULT_DECODE_PENALTY,
            decode_factorised: false,
            decode_min_extent: None,
            assoc_prior: None,
            anchor_valid_classes: false,
            short_anchors: DEFAULT_SHORT_ANCHORS,
        }
    }
}

impl BuilderConfig {
    /// Rejects parameters outside their meaning. Errors name the field
    /// (`theta_p`) and the paper's symbol (Θp); the CLI renames the field
    /// to the flag the user typed.
    pub fn validate(&self) -> Result<()> {
        let cfg = |name, reason: String| Err(Error::Config { name, reason });
        for (name, symbol, e) in [
            ("theta_min", "Θmin", self.theta_min),
            ("theta_p", "Θp", self.theta_p),
            ("n_min", "N_min", self.n_min),
        ] {
            if let Extent::Fraction { fraction, .. } = e {
                if !(fraction.is_finite() && fraction > 0.0 && fraction <= 1.0) {
                    return cfg(
                        name,
                        format!("{symbol} = {fraction} of the sites is outside 0 < f ≤ 1"),
                    );
                }
            }
        }
        if self.theta_min == Extent::Sites(0) {
            return cfg("theta_min", "Θmin must be at least 1".into());
        }
        let shorter = match (self.theta_p, self.theta_min) {
            (Extent::Sites(p), Extent::Sites(m)) => p < m,
            (
                Extent::Fraction {
                    fraction: p,
                    at_least: ap,
                },
                Extent::Fraction {
                    fraction: m,
                    at_least: am,
                },
            ) => p < m && ap <= am,
            // Mixed: checked once resolved (`at_sites`).
            _ => false,
        };
        if shorter {
            return cfg(
                "theta_p",
                format!(
                    "Θp ({}) must be at least Θmin ({})",
                    self.theta_p, self.theta_min
                ),
            );
        }
        for (name, symbol, v, open) in [
            ("t1", "T1", self.t1, true),
            ("t2", "T2", self.t2, false),
            ("t3", "T3", self.t3, false),
            ("t4", "T4", self.t4, false),
        ] {
            let ok = if open {
                v > 0.0 && v < 1.0
            } else {
                v > 0.0 && v <= 1.0
            };
            if !ok || !v.is_finite() {
                let range = if open { "0 < T < 1" } else { "0 < T ≤ 1" };
                return cfg(name, format!("{symbol} = {v} is outside {range}"));
            }
        }
        if self.decode_min_extent == Some(0) {
            return cfg(
                "decode_min_extent",
                "the decoder's Θmin must be at least 1".into(),
            );
        }
        if !(self.decode_penalty.is_finite() && self.decode_penalty >= 0.0) {
            return cfg(
                "decode_penalty",
                format!("λ_d = {} must be finite and ≥ 0", self.decode_penalty),
            );
        }
        Ok(())
    }

    /// The configuration at `sites` sites per object: every fraction
    /// resolved to a count ([`Extent::at`]; Θmin and Θp at least 1, a
    /// fractional Θp at least Θmin), then validated (an absolute Θp below
    /// a resolved Θmin is an error naming `theta_p`). Absolute values and
    /// the other fields are kept.
    pub fn at_sites(&self, sites: usize) -> Result<BuilderConfig> {
        let theta_min = self.theta_min.at(sites, 1);
        let theta_p = self.theta_p.at(sites, 1);
        let theta_p = match self.theta_p {
            Extent::Fraction { .. } => theta_p.max(theta_min),
            Extent::Sites(_) => theta_p,
        };
        let out = BuilderConfig {
            theta_min: Extent::Sites(theta_min),
            theta_p: Extent::Sites(theta_p),
            n_min: Extent::Sites(self.n_min.at(sites, 1)),
            short_anchors: match self.theta_min {
                Extent::Fraction { .. } if !self.theta_min.floored(sites) => ShortAnchors::Off,
                _ => self.short_anchors,
            },
            ..self.clone()
        };
        out.validate()?;
        Ok(out)
    }

    /// Θmin in force (resolved; [`Extent::sites`]).
    pub fn theta_min(&self) -> usize {
        self.theta_min.sites()
    }

    /// Θp in force.
    pub fn theta_p(&self) -> usize {
        self.theta_p.sites()
    }

    /// N_min in force.
    pub fn n_min(&self) -> usize {
        self.n_min.sites()
    }

    /// The rule-3 gap in force.
    pub fn rule3_gap(&self) -> usize {
        self.rule3_gap.unwrap_or(self.theta_min())
    }

    /// The ASSOC row support in force.
    pub fn assoc_min_support(&self) -> usize {
        self.assoc_min_support.unwrap_or(self.n_min())
    }

    /// The decoder's minimum extent in force.
    pub fn decode_min_extent(&self) -> usize {
        self.decode_min_extent.unwrap_or(self.theta_min())
    }

    /// The census neighbourhood radius in force.
    pub fn census_neighbourhood(&self) -> usize {
        self.census_neighbourhood.unwrap_or(self.theta_min())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_thresholds_follow_the_sampling_with_a_floor() {
        let d = BuilderConfig::default();
        let at = |g| {
            let c = d.at_sites(g).unwrap();
            (c.theta_min(), c.theta_p(), c.n_min())
        };
        // 200 steps keeps DESIGN.md's starting points; fewer steps shrink
        // them down to the floor of 2 sites; more grow them.
        assert_eq!(at(200), (4, 8, 8));
        assert_eq!(at(100), (2, 4, 4));
        assert_eq!(at(50), (2, 2, 2));
        assert_eq!(at(36), (2, 2, 2));
        assert_eq!(at(400), (8, 16, 16));
    }

    #[test]
    fn short_anchors_hold_only_where_the_floor_of_theta_min_binds() {
        let d = BuilderConfig::default();
        assert_eq!(d.short_anchors, DEFAULT_SHORT_ANCHORS);
        // 2 % of 36 or 50 sites rounds below the floor of 2: in force.
        for g in [36, 50, 74] {
            let r = d.at_sites(g).unwrap();
            assert_eq!(r.short_anchors, DEFAULT_SHORT_ANCHORS, "{g} sites");
            // Resolving again changes nothing.
            assert_eq!(r.at_sites(g).unwrap(), r);
        }
        // From 100 sites the fraction reaches the floor: the paper's rule.
        for g in [75, 100, 200, 400] {
            let r = d.at_sites(g).unwrap();
            assert_eq!(r.short_anchors, ShortAnchors::Off, "{g} sites");
            assert_eq!(r.at_sites(g).unwrap(), r);
        }
        // An absolute Θmin keeps what was set, at any sampling.
        let abs = BuilderConfig {
            theta_min: Extent::Sites(4),
            theta_p: Extent::Sites(8),
            ..d.clone()
        };
        assert_eq!(
            abs.at_sites(200).unwrap().short_anchors,
            DEFAULT_SHORT_ANCHORS
        );
        assert!(!Extent::Sites(1).floored(10));
        assert!(Extent::fraction_at_least(0.02, 2).floored(50));
        assert!(!Extent::fraction_at_least(0.02, 2).floored(100));
    }

    #[test]
    fn absolute_values_are_kept_and_mixed_ones_checked_once_resolved() {
        let c = BuilderConfig {
            theta_min: Extent::Sites(3),
            ..BuilderConfig::default()
        };
        let r = c.at_sites(50).unwrap();
        // Θmin as given; a fractional Θp never below it.
        assert_eq!((r.theta_min(), r.theta_p()), (3, 3));
        let bad = BuilderConfig {
            theta_min: Extent::fraction(0.1),
            theta_p: Extent::Sites(4),
            ..BuilderConfig::default()
        };
        assert!(bad.validate().is_ok());
        let e = bad.at_sites(200).unwrap_err().to_string();
        assert!(e.contains("theta_p"), "{e}");
    }

    #[test]
    fn fractions_outside_the_unit_interval_are_refused() {
        for f in [0.0, -0.1, 1.5, f64::NAN] {
            let c = BuilderConfig {
                n_min: Extent::fraction(f),
                ..BuilderConfig::default()
            };
            let e = c.validate().unwrap_err().to_string();
            assert!(e.contains("n_min"), "{f}: {e}");
        }
    }

    #[test]
    fn extents_read_and_write_both_json_forms() {
        let c: BuilderConfig = serde_json::from_str(
            r#"{"theta_min": 5, "theta_p": {"fraction": 0.05}, "n_min": {"fraction": 0.1, "at_least": 3}}"#,
        )
        .unwrap();
        assert_eq!(c.theta_min, Extent::Sites(5));
        assert_eq!(c.theta_p, Extent::fraction(0.05));
        assert_eq!(c.n_min, Extent::fraction_at_least(0.1, 3));
        let back: BuilderConfig =
            serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
        assert_eq!(c.n_min.at(20, 1), 3);
    }
}
