//! Active recognition with next-view planning (paper Section V, Table IV;
//! DESIGN §8).
//!
//! - [`knowledge`]: the hierarchical knowledge base — objects → aspects
//!   (class, extent, start step on the turntable) → classes → features —
//!   with the ASSOC_TABLE estimates P(actual | observed), built from a model
//!   base's AAG documents or, for the comparison, from its raw aspect data.
//! - [`probability`]: observed features → class probabilities → hypothesis
//!   (object, turntable step) and object probabilities, updated by Bayes'
//!   rule over the views taken.
//! - [`planner`]: the next-view planner, a depth-limited search tree of
//!   turntable moves and predicted outcomes with beam pruning; it counts the
//!   search tree nodes it expands.
//! - [`trials`]: the recognition loop over a source of views, simulated
//!   trials on the synthetic renderer, and the Table IV rows.
//!
//! Everything here is a plain function of its inputs and a seed; no file
//! system access (the CLI reads the AAG documents and images).

pub mod knowledge;
pub mod planner;
pub mod probability;
pub mod trials;

pub use knowledge::{KnowledgeBase, KnowledgeKind};
pub use planner::{plan, plan_avoiding, Plan, PlannerConfig};
pub use probability::{Posterior, ProbabilityConfig};
pub use trials::{RecognizeConfig, Session, TrialRecord, TrialTotals};
