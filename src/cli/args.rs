//! Argument groups shared by several subcommands.

use aag::aag::{BuilderConfig, DecisionRule};
use aag::metrics::DemeritConfig;

/// A bad option value as the library's typed error, for `anyhow` at the
/// CLI edge (exit code 2, the message names the option).
pub fn config_error(name: &'static str, reason: impl Into<String>) -> anyhow::Error {
    aag::Error::Config {
        name,
        reason: reason.into(),
    }
    .into()
}

/// Parses `--size WIDTHxHEIGHT`; `example` (e.g. `320x240`, the command's
/// default) is shown in the error.
pub fn parse_size(s: &str, example: &str) -> anyhow::Result<(u32, u32)> {
    let bad = || {
        config_error(
            "--size",
            format!("`{s}` is not WIDTHxHEIGHT, e.g. {example}"),
        )
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok((
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    ))
}

/// The AAG builder's parameters (Section II-A, III-B); defaults are for
/// 200 sites.
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Builder parameters")]
pub struct BuilderArgs {
    /// Θmin: minimum extent (sites) of a valid aspect-candidate.
    #[arg(long, value_name = "SITES", default_value_t = BuilderConfig::default().theta_min)]
    pub theta_min: usize,
    /// Θp: minimum extent of a prominent aspect-candidate (≥ Θmin).
    #[arg(long, value_name = "SITES", default_value_t = BuilderConfig::default().theta_p)]
    pub theta_p: usize,
    /// N_min: fewest sites (over the model base) of a valid class-candidate
    /// that has no valid aspect-candidate.
    #[arg(long, value_name = "SITES", default_value_t = BuilderConfig::default().n_min)]
    pub n_min: usize,
    /// T1: association threshold on P(actual | observed), 0 < T1 < 1.
    #[arg(long, default_value_t = BuilderConfig::default().t1)]
    pub t1: f64,
    /// T2: Phase III rule 1 threshold (histogram maximum).
    #[arg(long, default_value_t = BuilderConfig::default().t2)]
    pub t2: f64,
    /// T3: Phase III rule 2 threshold (neighbour's histogram entry).
    #[arg(long, default_value_t = BuilderConfig::default().t3)]
    pub t3: f64,
    /// T4: Phase III rule 3 threshold (region growing).
    #[arg(long, default_value_t = BuilderConfig::default().t4)]
    pub t4: f64,
    /// Largest gap bridged by rule 3's region growing [default: Θmin].
    #[arg(long, value_name = "SITES")]
    pub rule3_gap: Option<usize>,
    /// How ASSOC_TABLE estimates enter a single decision boundary.
    #[arg(long, value_enum, default_value_t = DecisionRule::default())]
    pub decision_rule: DecisionRule,
    /// Fewest sites an ASSOC_TABLE row must rest on before decision
    /// boundaries use it [default: N_min].
    #[arg(long, value_name = "SITES")]
    pub assoc_min_support: Option<usize>,
    /// Radius of the neighbourhood 𝒢_α in the Type IV/V census [default: Θmin].
    #[arg(long, value_name = "SITES")]
    pub census_neighbourhood: Option<usize>,
    /// τ: steps with d > τ are prominent discontinuities (η's ρ).
    #[arg(long, default_value_t = DemeritConfig::default().tau, help_heading = "Demerit Coefficient η")]
    pub tau: f64,
    /// μ: weight of small steps in η.
    #[arg(long, default_value_t = DemeritConfig::default().mu, help_heading = "Demerit Coefficient η")]
    pub mu: f64,
    /// ν: weight of the distance to the raw data in η.
    #[arg(long, default_value_t = DemeritConfig::default().nu, help_heading = "Demerit Coefficient η")]
    pub nu: f64,
    /// σ: weight of the number of prominent discontinuities in η.
    #[arg(long, default_value_t = DemeritConfig::default().sigma, help_heading = "Demerit Coefficient η")]
    pub sigma: f64,
}

/// The flags of [`BuilderArgs`] by the builder-config field they set.
pub const BUILDER_FLAGS: [(&str, &str); 7] = [
    ("theta_min", "--theta-min"),
    ("theta_p", "--theta-p"),
    ("n_min", "--n-min"),
    ("t1", "--t1"),
    ("t2", "--t2"),
    ("t3", "--t3"),
    ("t4", "--t4"),
];

/// A library [`aag::Error::Config`] that names a config field, renamed to
/// the flag that sets it (`flags`: field → flag); other errors unchanged.
pub fn flag_error(e: aag::Error, flags: &[(&str, &'static str)]) -> aag::Error {
    match e {
        aag::Error::Config { name, reason } => aag::Error::Config {
            name: flags
                .iter()
                .find(|(field, _)| *field == name)
                .map_or(name, |(_, flag)| flag),
            reason,
        },
        other => other,
    }
}

impl BuilderArgs {
    /// The builder configuration, validated; errors name the flag.
    pub fn builder(&self) -> Result<BuilderConfig, aag::Error> {
        let cfg = self.unchecked();
        cfg.validate().map_err(|e| flag_error(e, &BUILDER_FLAGS))?;
        Ok(cfg)
    }

    fn unchecked(&self) -> BuilderConfig {
        BuilderConfig {
            theta_min: self.theta_min,
            theta_p: self.theta_p,
            n_min: self.n_min,
            t1: self.t1,
            t2: self.t2,
            t3: self.t3,
            t4: self.t4,
            rule3_gap: self.rule3_gap,
            decision_rule: self.decision_rule,
            assoc_min_support: self.assoc_min_support,
            census_neighbourhood: self.census_neighbourhood,
            anchor_valid_classes: false,
        }
    }

    /// The η constants.
    pub fn demerit(&self) -> DemeritConfig {
        DemeritConfig {
            tau: self.tau,
            mu: self.mu,
            nu: self.nu,
            sigma: self.sigma,
        }
    }
}
