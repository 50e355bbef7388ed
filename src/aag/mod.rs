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
pub mod sphere;

use serde::{Deserialize, Serialize};

pub use assoc::{AssocOutput, AssocPrior, AssocTable};
pub use boundary::DecisionRule;
pub(crate) use builder::build_with;
pub use census::{Census, ErrorType};
pub(crate) use circle::CircleStrategy;
pub(crate) use class_id::MISSING;
pub use class_id::{ClassId, SiteLabel};
pub use output::{Aspect, BuildOutput, Link, ObjectAag, PhaseStats};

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

/// Parameters of the AAG construction algorithm (Section II-A, III-B).
/// Defaults are for 200 sites; `docs/algorithm.md` says how they were chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BuilderConfig {
    /// Θmin: minimum extent (sites) of a *valid* aspect-candidate.
    pub theta_min: usize,
    /// Θp: minimum extent of a *prominent* aspect-candidate (Θp ≥ Θmin).
    pub theta_p: usize,
    /// N_min: a class-candidate observed at fewer sites over the model base,
    /// with no valid aspect-candidate, is not a valid class-candidate.
    pub n_min: usize,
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
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl Default for BuilderConfig {
    fn default() -> Self {
        BuilderConfig {
            theta_min: 4,
            theta_p: 8,
            n_min: 8,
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
            assoc_prior: None,
            anchor_valid_classes: false,
        }
    }
}

impl BuilderConfig {
    /// Rejects parameters outside their meaning. Errors name the field
    /// (`theta_p`) and the paper's symbol (Θp); the CLI renames the field
    /// to the flag the user typed.
    pub fn validate(&self) -> Result<()> {
        let cfg = |name, reason: String| Err(Error::Config { name, reason });
        if self.theta_min == 0 {
            return cfg("theta_min", "Θmin must be at least 1".into());
        }
        if self.theta_p < self.theta_min {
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
        if !(self.decode_penalty.is_finite() && self.decode_penalty >= 0.0) {
            return cfg(
                "decode_penalty",
                format!("λ_d = {} must be finite and ≥ 0", self.decode_penalty),
            );
        }
        Ok(())
    }

    /// The rule-3 gap in force.
    pub fn rule3_gap(&self) -> usize {
        self.rule3_gap.unwrap_or(self.theta_min)
    }

    /// The ASSOC row support in force.
    pub fn assoc_min_support(&self) -> usize {
        self.assoc_min_support.unwrap_or(self.n_min)
    }

    /// The census neighbourhood radius in force.
    pub fn census_neighbourhood(&self) -> usize {
        self.census_neighbourhood.unwrap_or(self.theta_min)
    }
}
