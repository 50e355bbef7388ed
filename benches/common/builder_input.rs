//! The input and parameters of the 1-DOF builder benchmark, shared by
//! `benches/builder.rs` and `examples/build_memory.rs` (included by
//! `#[path]`).

use aag::aag::{BuilderConfig, Extent};
use aag::sim::{simulate, ErrorRates, SimConfig};

/// One simulated object of `sites` sites, about one true aspect per 14
/// sites (as at 200 sites), error level 1, seed 7.
pub fn data(sites: usize) -> aag::ModelBase {
    simulate(&SimConfig {
        objects: 1,
        sites,
        min_aspects: (sites / 20).max(8),
        max_aspects: (sites / 12).max(14),
        rates: ErrorRates::level(1.0),
        seed: 7,
        ..SimConfig::default()
    })
    .model_base
}

/// Absolute Θmin/Θp/N_min (the pre-#15 defaults 4/8/8), not the scaled
/// defaults: those grow with the sites (Θmin 20 000 at 10⁶ sites), so
/// the per-site cost would mix sampling with speed, and
/// scripts/bench-builders.sh compares against commits whose defaults
/// were these absolute values (issue #13).
pub fn config() -> BuilderConfig {
    BuilderConfig {
        theta_min: Extent::Sites(4),
        theta_p: Extent::Sites(8),
        n_min: Extent::Sites(8),
        ..BuilderConfig::default()
    }
}
