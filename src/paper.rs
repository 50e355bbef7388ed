//! Every reference value of the paper ("Aspect graph construction with
//! noisy feature detectors", Tables I–IV) in one place; the CLI, the report
//! and the experiments read them from here. Values are copied from the
//! paper's tables as printed.

/// Row names of Table I, in the paper's order (the order of every Table I
/// array here).
pub const TABLE_I_ROWS: [&str; 9] = [
    "S(I)",
    "S(O)",
    "E(A)",
    "# aspects",
    "η (input data)",
    "η (output data)",
    "O.D.B. %",
    "Correctness %",
    "Err. redn. %",
];

/// Table I, Model Base I column (mean, variance), in the order of
/// [`TABLE_I_ROWS`]; `None` where the paper has no such row.
pub const TABLE_I_MB1: [Option<(f64, f64)>; 9] = [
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

/// Table I, Model Base II column (4 data sets), in the order of
/// [`TABLE_I_ROWS`].
pub const TABLE_I_MB2: [Option<(f64, f64)>; 9] = [
    Some((43.99, 0.47)),
    Some((18.93, 0.34)),
    Some((27.97, 1.35)),
    Some((80.5, 1.12)),
    Some((67.69, 2.59)),
    Some((28.99, 0.48)),
    Some((7.47, 0.41)),
    Some((94.74, 3.72)),
    Some((4.85, 0.37)),
];

/// The mean raw smoothness S(I) of Model Base I (Table I).
pub const S_IN_I: f64 = 138.85;
/// The mean raw smoothness S(I) of Model Base II (Table I).
pub const S_IN_II: f64 = 43.99;

/// Row names of Table II: the error types I–V.
pub const TABLE_II_ROWS: [&str; 5] = ["Type I", "Type II", "Type III", "Type IV", "Type V"];

/// Table II, Model Base I (mean and variance of the % of sites), Types I–V.
pub const TABLE_II_MB1: [(f64, f64); 5] = [
    (1.03, 0.19),
    (1.19, 0.27),
    (1.87, 1.26),
    (11.60, 1.45),
    (19.38, 0.62),
];

/// Table II, Model Base II (mean and variance of the % of sites), Types
/// I–V.
pub const TABLE_II_MB2: [(f64, f64); 5] = [
    (3.97, 0.03),
    (0.19, 0.00),
    (0.50, 0.00),
    (0.46, 0.02),
    (2.09, 0.02),
];

/// Table II's total error census of a model base: the sum of its Types
/// I–V means (% of sites in error regions; 35.07 for Model Base I, 7.21
/// for Model Base II), the target of `aag tables --calibrate
/// --calibration-target census`.
pub fn census_total(table: &[(f64, f64); 5]) -> f64 {
    table.iter().map(|(mean, _)| mean).sum()
}

/// Table III's noise levels k (% of sites redrawn), one column each.
pub const TABLE_III_NOISE: [f64; 8] = [0.0, 1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0];

/// Table III (3-DOF, 1962 sites), columns [`TABLE_III_NOISE`]: S(I), S(O),
/// E(A), # aspects, η(I), η(O), O.D.B. %, Correctness %, Err. redn. %.
pub const TABLE_III: [[f64; 8]; 9] = [
    [
        1405.71, 1578.89, 2281.07, 2945.86, 3338.91, 3629.05, 4347.85, 4344.85,
    ],
    [
        1183.51, 1203.18, 1208.42, 1306.09, 1238.04, 1605.85, 1619.39, 1817.89,
    ],
    [
        329.31, 411.99, 851.48, 1370.09, 1661.98, 1893.88, 2385.50, 2204.72,
    ],
    [59.0, 59.0, 57.0, 56.0, 57.0, 61.0, 63.0, 60.0],
    [
        2762.44, 2979.42, 3857.72, 4621.23, 5090.32, 5419.53, 6212.21, 6239.06,
    ],
    [
        2427.16, 2469.35, 2457.10, 2553.13, 2504.53, 2846.96, 2962.20, 3214.79,
    ],
    [4.08, 5.05, 4.18, 5.86, 5.40, 3.36, 5.81, 5.35],
    [97.78, 88.68, 90.79, 88.31, 87.84, 86.25, 95.00, 86.42],
    [0.00, 0.18, 0.00, 0.01, 0.70, 0.25, 0.00, 0.60],
];

/// The column of Table III for noise level `k`, if the paper has one.
pub fn table_iii_column(k: f64) -> Option<usize> {
    TABLE_III_NOISE.iter().position(|&p| p == k)
}

/// Table IV: (Model Base II raw, AAG, Model Base I raw, AAG) for detection
/// errors, recoveries (`NaN`: "-"), failures, image processing operations
/// (avg.) and search tree nodes (avg.).
pub const TABLE_IV: [(&str, [f64; 4]); 5] = [
    ("Feature det. errors", [24.0, 26.0, 77.0, 40.0]),
    ("Cases of Recovery", [f64::NAN, 6.0, f64::NAN, 16.0]),
    ("Cases of Failure", [24.0, 20.0, 77.0, 24.0]),
    ("Im. Proc. Opns. (avg.)", [2.322, 2.242, 2.368, 1.784]),
    (
        "Search tree nodes (avg.)",
        [450.373, 136.468, 264.684, 24.431],
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s_in_is_table_i_first_row() {
        assert_eq!(TABLE_I_MB1[0].map(|p| p.0), Some(S_IN_I));
        assert_eq!(TABLE_I_MB2[0].map(|p| p.0), Some(S_IN_II));
        assert_eq!(table_iii_column(10.0), Some(3));
        assert_eq!(table_iii_column(2.0), None);
    }

    #[test]
    fn census_totals_are_table_ii_column_sums() {
        assert!((census_total(&TABLE_II_MB1) - 35.07).abs() < 1e-9);
        assert!((census_total(&TABLE_II_MB2) - 7.21).abs() < 1e-9);
    }
}
