//! Experiments over many data sets: simulate (or take) a model base per
//! data set, build its AAGs, measure, and aggregate Table I's rows as mean
//! and variance over the data sets.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aag::{build_model_base, BuilderConfig, ErrorType};
use crate::error::Result;
use crate::metrics::{evaluate, mean_var, DemeritConfig, ModelBaseMetrics};
use crate::sim::{simulate, SimConfig};

/// Table I of the paper, Model Base I column (mean, variance), in the order
/// of [`table_rows`]; `None` where the paper has no such row.
pub const PAPER_TABLE_I_MB1: [Option<(f64, f64)>; 9] = [
    Some((138.85, 4.51)),
    Some((20.99, 0.74)),
    Some((111.49, 5.01)),
    Some((94.51, 4.55)),
    Some((242.84, 7.32)),
    Some((34.13, 1.17)),
    Some((29.47, 1.85)),
    Some((91.91, 4.46)),
    Some((9.18, 2.08)),
];

/// Table II of the paper, Model Base I (mean and variance of the % of
/// sites), Types I–V.
pub const PAPER_TABLE_II_MB1: [(f64, f64); 5] = [
    (1.03, 0.19),
    (1.19, 0.27),
    (1.87, 1.26),
    (11.60, 1.45),
    (19.38, 0.62),
];

/// One row of a summary table: mean and variance over data sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRow {
    /// Row name as in the paper.
    pub name: String,
    /// Mean over data sets.
    pub mean: f64,
    /// Sample variance over data sets.
    pub var: f64,
    /// The paper's (mean, variance), where it has the row.
    pub paper: Option<(f64, f64)>,
}

/// The rows of Table I (and the truth rows beyond it) from per-data-set
/// metrics.
pub fn table_rows(sets: &[ModelBaseMetrics], paper: &[Option<(f64, f64)>]) -> Vec<TableRow> {
    type Getter = fn(&ModelBaseMetrics) -> Option<f64>;
    let rows: Vec<(&str, Getter)> = vec![
        ("S(I)", |m| Some(m.s_in)),
        ("S(O)", |m| Some(m.s_out)),
        ("E(A)", |m| Some(m.e)),
        ("# aspects", |m| Some(m.aspects as f64)),
        ("η (input data)", |m| Some(m.eta_in)),
        ("η (output data)", |m| Some(m.eta_out)),
        ("O. D. B. (%)", |m| Some(m.odb)),
        ("Correctness (%)", |m| Some(m.correctness)),
        ("Err. redn. (%)", |m| Some(m.err_redn)),
        ("Site accuracy, raw (%)", |m| {
            m.truth.as_ref().map(|t| t.accuracy_raw)
        }),
        ("Site accuracy, AAG (%)", |m| {
            m.truth.as_ref().map(|t| t.accuracy_out)
        }),
        ("Aspect-count error, raw", |m| {
            m.truth.as_ref().map(|t| t.aspect_error_raw as f64)
        }),
        ("Aspect-count error, AAG", |m| {
            m.truth.as_ref().map(|t| t.aspect_error_out as f64)
        }),
        ("Boundary F1 ±2, raw", |m| {
            m.truth.as_ref().map(|t| t.boundary_f1_raw)
        }),
        ("Boundary F1 ±2, AAG", |m| {
            m.truth.as_ref().map(|t| t.boundary_f1_out)
        }),
    ];
    rows.iter()
        .enumerate()
        .filter_map(|(i, (name, f))| {
            let xs: Option<Vec<f64>> = sets.iter().map(f).collect();
            let xs = xs?;
            let (mean, var) = mean_var(&xs);
            Some(TableRow {
                name: name.to_string(),
                mean,
                var,
                paper: paper.get(i).copied().flatten(),
            })
        })
        .collect()
}

/// Table II's rows: mean and variance of the percentage of sites of each
/// error type.
pub fn census_rows(sets: &[ModelBaseMetrics], paper: Option<&[(f64, f64); 5]>) -> Vec<TableRow> {
    ErrorType::ALL
        .iter()
        .map(|&t| {
            let xs: Vec<f64> = sets.iter().map(|m| m.census[t as usize]).collect();
            let (mean, var) = mean_var(&xs);
            TableRow {
                name: format!("Type {}", t.roman()),
                mean,
                var,
                paper: paper.map(|p| p[t as usize]),
            }
        })
        .collect()
}

/// Settings of a simulated experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimExperiment {
    /// The simulated model base (its seed is the first data set's).
    pub sim: SimConfig,
    /// Number of data sets (seeds sim.seed, sim.seed+1, …).
    pub datasets: usize,
    /// Builder parameters.
    pub builder: BuilderConfig,
    /// η constants.
    pub demerit: DemeritConfig,
}

/// Runs a simulated experiment, data sets in parallel; `progress` is called
/// once per finished data set. Results are in data-set order.
pub fn run_simulated(
    exp: &SimExperiment,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<ModelBaseMetrics>> {
    exp.builder.validate()?;
    (0..exp.datasets)
        .into_par_iter()
        .map(|k| {
            let sim = SimConfig {
                seed: exp.sim.seed.wrapping_add(k as u64),
                ..exp.sim.clone()
            };
            let data = simulate(&sim);
            let out = build_model_base(&data.model_base, &exp.builder)?;
            let (_, m) = evaluate(&data.model_base, &out, &exp.demerit);
            progress();
            Ok(m)
        })
        .collect()
}
