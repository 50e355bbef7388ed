//! Argument groups shared by several subcommands.

use aag::aag::{BuilderConfig, DecisionRule, Extent};
use aag::features::Backend;
use aag::metrics::DemeritConfig;
use aag::synth::NoiseLevel;

/// A bad option value as the library's typed error, for `anyhow` at the
/// CLI edge (exit code 2, the message names the option).
pub fn config_error(name: &'static str, reason: impl Into<String>) -> anyhow::Error {
    aag::Error::Config {
        name,
        reason: reason.into(),
    }
    .into()
}

/// Most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 256;
/// Largest site count a site option (Θmin, Θp, N_min, …) accepts.
pub const MAX_SITES: usize = 1_000_000;
/// Largest weight or distance threshold (τ, μ, ν, σ, λ) accepted: far
/// above any useful value, small enough that η stays finite.
pub const MAX_WEIGHT: f64 = 1e6;
/// Largest image side `--size` accepts, pixels (the renderer's limit).
pub const MAX_SIZE_SIDE: u32 = aag::synth::camera::MAX_IMAGE_SIDE;
/// Smallest image side `--size` accepts, pixels (the renderer's limit).
pub const MIN_SIZE_SIDE: u32 = 16;

/// A whole number within `LO..=HI`, for clap's `value_parser`: the error
/// (shown after clap's "invalid value for --flag") gives the bound.
pub fn count<const LO: usize, const HI: usize>(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (LO..=HI).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number within {LO}..={HI}")),
    }
}

/// [`count`] for `u32` options.
pub fn count_u32<const LO: u32, const HI: u32>(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if (LO..=HI).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number within {LO}..={HI}")),
    }
}

/// [`count`] for `u8` options.
pub fn count_u8<const LO: u8, const HI: u8>(s: &str) -> Result<u8, String> {
    match s.trim().parse::<u8>() {
        Ok(n) if (LO..=HI).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number within {LO}..={HI}")),
    }
}

/// A finite number within a range; `lo_open`/`hi_open` exclude the ends.
fn real(s: &str, lo: f64, hi: f64, lo_open: bool, hi_open: bool) -> Result<f64, String> {
    let range = format!(
        "{}{lo}, {hi}{}",
        if lo_open { '(' } else { '[' },
        if hi_open { ')' } else { ']' }
    );
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a number; must be within {range}"))?;
    let above_lo = if lo_open { v > lo } else { v >= lo };
    let below_hi = if hi_open { v < hi } else { v <= hi };
    if v.is_finite() && above_lo && below_hi {
        Ok(v)
    } else {
        Err(format!("must be a finite number within {range}"))
    }
}

/// A probability threshold in (0, 1).
pub fn open_unit(s: &str) -> Result<f64, String> {
    real(s, 0.0, 1.0, true, true)
}

/// A probability threshold in (0, 1].
pub fn positive_unit(s: &str) -> Result<f64, String> {
    real(s, 0.0, 1.0, true, false)
}

/// A fraction or weight in [0, 1].
pub fn unit(s: &str) -> Result<f64, String> {
    real(s, 0.0, 1.0, false, false)
}

/// A percentage in [0, 100].
pub fn percent(s: &str) -> Result<f64, String> {
    real(s, 0.0, 100.0, false, false)
}

/// A weight or distance threshold in [0, [`MAX_WEIGHT`]].
pub fn weight(s: &str) -> Result<f64, String> {
    real(s, 0.0, MAX_WEIGHT, false, false)
}

/// A noise or error scale in [0, 64].
pub fn scale(s: &str) -> Result<f64, String> {
    real(s, 0.0, 64.0, false, false)
}

/// `WIDTHxHEIGHT` with each side within 16..=[`MAX_SIZE_SIDE`], checked at
/// parse time; the text is kept (parsed again by [`parse_size`]).
pub fn size(s: &str) -> Result<String, String> {
    let side = |t: &str| {
        t.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (MIN_SIZE_SIDE..=MAX_SIZE_SIDE).contains(v))
    };
    match s.split_once(['x', 'X']) {
        Some((w, h)) if side(w).is_some() && side(h).is_some() => Ok(s.to_string()),
        _ => Err(format!(
            "must be WIDTHxHEIGHT with each side a whole number within {MIN_SIZE_SIDE}..={MAX_SIZE_SIDE}, e.g. 320x240"
        )),
    }
}

/// An error when two values of a list option are equal (e.g. `--noise
/// 5,5`, whose outputs would share a file name).
pub fn distinct(name: &'static str, values: &[f64]) -> anyhow::Result<()> {
    for (i, a) in values.iter().enumerate() {
        if values[..i].contains(a) {
            return Err(config_error(name, format!("{a} is given twice")));
        }
    }
    Ok(())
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

/// A named sensor noise level (`--noise` of demo, synth, recognize), as
/// the library's [`NoiseLevel`]; clap rejects any other value and lists
/// these.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum NoiseArg {
    // A perfect sensor and turntable.
    None,
    // A good camera in a controlled lab.
    Low,
    // A webcam-class camera, some flicker, a worn turntable.
    Medium,
    // Poor light, cheap optics, heavy compression.
    High,
}

impl NoiseArg {
    /// The library's level.
    pub fn level(self) -> NoiseLevel {
        match self {
            NoiseArg::None => NoiseLevel::None,
            NoiseArg::Low => NoiseLevel::Low,
            NoiseArg::Medium => NoiseLevel::Medium,
            NoiseArg::High => NoiseLevel::High,
        }
    }

    /// The value as typed on the command line (`none`, `low`, …).
    pub fn name(self) -> &'static str {
        match self {
            NoiseArg::None => "none",
            NoiseArg::Low => "low",
            NoiseArg::Medium => "medium",
            NoiseArg::High => "high",
        }
    }
}

impl std::fmt::Display for NoiseArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The feature-detector implementation (`--backend`), as the library's
/// [`Backend`]; clap rejects any other value and lists these.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
pub enum BackendArg {
    // image + imageproc + our own circle Hough transform (always built).
    Rust,
    // OpenCV's imgproc (needs a build with `--features opencv`).
    #[value(name = "opencv")]
    OpenCv,
}

impl BackendArg {
    /// The library's backend; an error naming `--backend` when this build
    /// cannot run it.
    pub fn backend(self) -> Result<Backend, aag::Error> {
        let b = match self {
            BackendArg::Rust => Backend::Rust,
            BackendArg::OpenCv => Backend::OpenCv,
        };
        if b.available() {
            Ok(b)
        } else {
            Err(aag::Error::Config {
                name: "--backend",
                reason: "this build has no OpenCV backend (rebuild with `cargo build --features opencv`)"
                    .into(),
            })
        }
    }
}

/// How ASSOC_TABLE estimates enter a decision boundary (`--decision-rule`),
/// the CLI mirror of the library's [`DecisionRule`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DecisionRuleArg {
    /// Minimum square error against the raw data only; ASSOC unused.
    SquareError,
    /// Cost (1 − P(x | o))·d(o, x)²: an association explains away part of
    /// the disagreement with the raw data.
    AssocWeighted,
    /// Cost 0 when P(x | o) ≥ T1 (a known association), else d(o, x)².
    AssocThreshold,
    /// Cost [o ≠ x]: counts disagreeing sites, not distances; ASSOC unused.
    /// The default: best against ground truth (docs/algorithm.md).
    Mismatch,
    /// Cost [o ≠ x], discounted to 1 − P(x | o) where the association is
    /// established (P(x | o) ≥ T1): disagreeing sites, of which known
    /// associations count less.
    AssocMismatch,
    /// Phase III decodes each region (circular Viterbi with a minimum
    /// aspect extent Θmin) under an uninformative confusion model; ASSOC
    /// unused.
    Decode,
    /// Phase III decodes each region with the ASSOC_TABLE as the
    /// observation model P(observed | actual) (an extension beyond the
    /// paper, docs/algorithm.md).
    AssocDecode,
}

impl DecisionRuleArg {
    /// The library's rule.
    pub fn rule(self) -> DecisionRule {
        match self {
            DecisionRuleArg::SquareError => DecisionRule::SquareError,
            DecisionRuleArg::AssocWeighted => DecisionRule::AssocWeighted,
            DecisionRuleArg::AssocThreshold => DecisionRule::AssocThreshold,
            DecisionRuleArg::Mismatch => DecisionRule::Mismatch,
            DecisionRuleArg::AssocMismatch => DecisionRule::AssocMismatch,
            DecisionRuleArg::Decode => DecisionRule::Decode,
            DecisionRuleArg::AssocDecode => DecisionRule::AssocDecode,
        }
    }

    /// The mirror of a library rule (for the default).
    pub fn of(rule: DecisionRule) -> Self {
        match rule {
            DecisionRule::SquareError => DecisionRuleArg::SquareError,
            DecisionRule::AssocWeighted => DecisionRuleArg::AssocWeighted,
            DecisionRule::AssocThreshold => DecisionRuleArg::AssocThreshold,
            DecisionRule::Mismatch => DecisionRuleArg::Mismatch,
            DecisionRule::AssocMismatch => DecisionRuleArg::AssocMismatch,
            DecisionRule::Decode => DecisionRuleArg::Decode,
            DecisionRule::AssocDecode => DecisionRuleArg::AssocDecode,
        }
    }
}

/// Which short aspect-candidates anchor in Phase I (`--short-anchors`), the
/// CLI mirror of the library's [`aag::aag::ShortAnchors`]
/// (docs/algorithm.md, "Short true aspects").
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum ShortAnchorsArg {
    /// The paper: a candidate anchors only when its extent is ≥ Θmin.
    Off,
    /// A short candidate whose class has a valid candidate somewhere in
    /// the model base.
    EstablishedClass,
    /// A short candidate whose class has a prominent candidate (≥ Θp)
    /// somewhere in the model base.
    ProminentClass,
    /// A short candidate whose class has a valid candidate in the same
    /// object.
    SameObject,
    /// A short candidate whose class is valid within its own object (a
    /// candidate ≥ Θmin there, or ≥ N_min of its sites); the default where
    /// Θmin's floor binds.
    ObjectValidClass,
    /// A short candidate whose class is valid over the model base.
    ValidClass,
}

impl ShortAnchorsArg {
    /// The library's rule.
    pub fn rule(self) -> aag::aag::ShortAnchors {
        use aag::aag::ShortAnchors as S;
        match self {
            ShortAnchorsArg::Off => S::Off,
            ShortAnchorsArg::EstablishedClass => S::EstablishedClass,
            ShortAnchorsArg::ProminentClass => S::ProminentClass,
            ShortAnchorsArg::SameObject => S::SameObject,
            ShortAnchorsArg::ObjectValidClass => S::ObjectValidClass,
            ShortAnchorsArg::ValidClass => S::ValidClass,
        }
    }
}

/// The AAG builder's parameters (Section II-A, III-B); the site-count
/// defaults are fractions of the sites, so they follow the sampling.
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Builder parameters")]
pub struct BuilderArgs {
    /// Θmin: minimum extent (sites) of a valid aspect-candidate, 1..=10^6
    /// [default: scaled, 2 % of the sites per object, at least 2].
    #[arg(long, value_name = "SITES", value_parser = count::<1, MAX_SITES>)]
    pub theta_min: Option<usize>,
    /// Θp: minimum extent of a prominent aspect-candidate (≥ Θmin), 1..=10^6
    /// [default: scaled, 4 % of the sites, at least 2 and Θmin].
    #[arg(long, value_name = "SITES", value_parser = count::<1, MAX_SITES>)]
    pub theta_p: Option<usize>,
    /// N_min: fewest sites (over the model base) of a valid class-candidate
    /// that has no valid aspect-candidate, 0..=10^6 [default: scaled, 4 %
    /// of the sites per object, at least 2].
    #[arg(long, value_name = "SITES", value_parser = count::<0, MAX_SITES>)]
    pub n_min: Option<usize>,
    /// T1: association threshold on P(actual | observed), 0 < T1 < 1.
    #[arg(long, default_value_t = BuilderConfig::default().t1, value_parser = open_unit)]
    pub t1: f64,
    /// T2: Phase III rule 1 threshold (histogram maximum), 0 < T2 ≤ 1.
    #[arg(long, default_value_t = BuilderConfig::default().t2, value_parser = positive_unit)]
    pub t2: f64,
    /// T3: Phase III rule 2 threshold (neighbour's histogram entry), 0 < T3 ≤ 1.
    #[arg(long, default_value_t = BuilderConfig::default().t3, value_parser = positive_unit)]
    pub t3: f64,
    /// T4: Phase III rule 3 threshold (region growing), 0 < T4 ≤ 1.
    #[arg(long, default_value_t = BuilderConfig::default().t4, value_parser = positive_unit)]
    pub t4: f64,
    /// Largest gap bridged by rule 3's region growing, 0..=10^6 [default: Θmin].
    #[arg(long, value_name = "SITES", value_parser = count::<0, MAX_SITES>)]
    pub rule3_gap: Option<usize>,
    /// How ASSOC_TABLE estimates enter a single decision boundary.
    #[arg(long, value_enum, default_value_t = DecisionRuleArg::of(BuilderConfig::default().decision_rule))]
    pub decision_rule: DecisionRuleArg,
    /// Fewest sites an ASSOC_TABLE row must rest on before decision
    /// boundaries use it, 0..=10^6 [default: N_min].
    #[arg(long, value_name = "SITES", value_parser = count::<0, MAX_SITES>)]
    pub assoc_min_support: Option<usize>,
    /// Radius of the neighbourhood 𝒢_α in the Type IV/V census, 0..=10^6 [default: Θmin].
    #[arg(long, value_name = "SITES", value_parser = count::<0, MAX_SITES>)]
    pub census_neighbourhood: Option<usize>,
    /// λ_d: the decoder's penalty per aspect change (decode rules only;
    /// −ln units); 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = BuilderConfig::default().decode_penalty, value_parser = weight)]
    pub decode_penalty: f64,
    /// With `--decision-rule assoc-decode`, factorise the emissions per
    /// feature: P(o | x) = Π_f P_f(o_f | x_f).
    #[arg(long)]
    pub decode_factorised: bool,
    /// The decoder's minimum extent of an aspect it creates inside a
    /// region (decode rules only), 1..=10^6 [default: Θmin].
    #[arg(long, value_name = "SITES", value_parser = count::<1, MAX_SITES>)]
    pub decode_min_extent: Option<usize>,
    /// Which short aspect-candidates anchor in Phase I (docs/algorithm.md,
    /// "Short true aspects") [default: `object-valid-class` where Θmin's
    /// floor of 2 binds (below 75 sites with the scaled defaults), else
    /// `off`; `off` with an explicit --theta-min]. With the scaled Θmin a
    /// rule holds only where the floor binds; with --theta-min it holds
    /// at every sampling.
    #[arg(long, value_enum, value_name = "RULE")]
    pub short_anchors: Option<ShortAnchorsArg>,
    /// τ: steps with d > τ are prominent discontinuities (η's ρ); 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = DemeritConfig::default().tau, value_parser = weight, help_heading = "Demerit Coefficient η")]
    pub tau: f64,
    /// μ: weight of small steps in η; 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = DemeritConfig::default().mu, value_parser = weight, help_heading = "Demerit Coefficient η")]
    pub mu: f64,
    /// ν: weight of the distance to the raw data in η; 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = DemeritConfig::default().nu, value_parser = weight, help_heading = "Demerit Coefficient η")]
    pub nu: f64,
    /// σ: weight of the number of prominent discontinuities in η; 0 ≤ value ≤ 10^6.
    #[arg(long, default_value_t = DemeritConfig::default().sigma, value_parser = weight, help_heading = "Demerit Coefficient η")]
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

/// The library's config fields (as its [`aag::Error::Config`] names them)
/// and the flags that set them, for the fields outside the builder (whose
/// flags differ per subcommand and are mapped where they are parsed).
/// [`name_flag`] applies it to any error a subcommand returns.
pub const FIELD_FLAGS: [(&str, &str); 29] = [
    ("features", "--features"),
    ("backend", "--backend"),
    ("noise", "--noise"),
    ("noise_scale", "--noise-i/--noise-ii"),
    ("datasets", "--datasets-i/--datasets-ii"),
    ("shading_variants", "--shading-variants"),
    ("model_base", "--model-base"),
    ("floor", "--floor"),
    ("aspect_weight", "--aspect-weight"),
    ("raw_weight", "--raw-weight"),
    ("threshold", "--threshold"),
    ("max_views", "--max-views"),
    ("depth", "--depth"),
    ("beam", "--beam"),
    ("moves_per_turn", "--moves-per-turn"),
    ("projection", "--camera"),
    ("width/height", "--size"),
    ("steps", "--steps"),
    ("elevation_deg", "--elevation"),
    ("fov_deg", "--fov"),
    ("distance", "--distance"),
    ("supersample", "--supersample"),
    ("gaussian_sigma", "--gaussian"),
    ("blur_sigma", "--blur"),
    ("light_intensity_jitter", "--light-jitter"),
    ("light_direction_jitter_deg", "--light-direction-jitter"),
    ("turntable_jitter_deg", "--table-jitter"),
    ("jpeg_quality", "--jpeg"),
    ("mesh", "MESH"),
];

/// Renames the config field of the library error in `e` (if any) to the
/// flag that sets it ([`FIELD_FLAGS`]), keeping every context around it.
pub fn name_flag(mut e: anyhow::Error) -> anyhow::Error {
    if let Some(aag::Error::Config { name, .. }) = e.downcast_mut::<aag::Error>() {
        if let Some((_, flag)) = FIELD_FLAGS.iter().find(|(field, _)| field == name) {
            *name = flag;
        }
    }
    e
}

impl BuilderArgs {
    /// The builder configuration, validated; errors name the flag.
    pub fn builder(&self) -> Result<BuilderConfig, aag::Error> {
        let cfg = self.unchecked();
        cfg.validate().map_err(|e| flag_error(e, &BUILDER_FLAGS))?;
        Ok(cfg)
    }

    fn unchecked(&self) -> BuilderConfig {
        let def = BuilderConfig::default();
        BuilderConfig {
            theta_min: self.theta_min.map_or(def.theta_min, Extent::Sites),
            theta_p: self.theta_p.map_or(def.theta_p, Extent::Sites),
            n_min: self.n_min.map_or(def.n_min, Extent::Sites),
            t1: self.t1,
            t2: self.t2,
            t3: self.t3,
            t4: self.t4,
            rule3_gap: self.rule3_gap,
            decision_rule: self.decision_rule.rule(),
            assoc_min_support: self.assoc_min_support,
            census_neighbourhood: self.census_neighbourhood,
            decode_penalty: self.decode_penalty,
            decode_factorised: self.decode_factorised,
            decode_min_extent: self.decode_min_extent,
            assoc_prior: None,
            anchor_valid_classes: false,
            // An absolute Θmin is the paper's rule: only extent anchors,
            // unless the rule is given.
            short_anchors: match (self.short_anchors, self.theta_min) {
                (Some(a), _) => a.rule(),
                (None, Some(_)) => aag::aag::ShortAnchors::Off,
                (None, None) => def.short_anchors,
            },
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
