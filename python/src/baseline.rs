//! The baselines (other ways to clean the same labels) and the measures
//! against the truth, over 1-D label arrays (−1 = missing view).

use aag::aag::ClassId;
use aag::baseline::sphere::{potts_graph_icm, DEFAULT_SPHERE_POTTS_LAMBDA};
use aag::baseline::{
    mode_filter as lib_mode_filter, potts_circle as lib_potts, DEFAULT_MODE_WINDOW,
    DEFAULT_POTTS_LAMBDA,
};
use aag::metrics::{boundary_f1 as lib_f1, site_accuracy as lib_accuracy, BOUNDARY_TOLERANCE};
use aag::viewspace::GeodesicSphere;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{bad, in_range, int_array};
use crate::errors::{lift, Failure};

/// Labels as dense class indices (the library's baselines index arrays by
/// label), with the table back to the caller's labels. −1 is a missing
/// view; other negative values are refused.
fn dense(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
) -> PyResult<(Vec<Option<ClassId>>, Vec<i64>)> {
    let (_, v) = int_array(py, x, field, 1, "a label per site")?;
    let mut seen: Vec<i64> = v.iter().copied().filter(|&l| l != -1).collect();
    seen.sort_unstable();
    seen.dedup();
    if let Some(&l) = seen.first().filter(|&&l| l < 0) {
        return Err(bad(
            py,
            field,
            format!("label {l}: labels are ≥ 0, −1 for a missing view"),
        ));
    }
    let out = v
        .iter()
        .map(|&l| {
            if l == -1 {
                None
            } else {
                seen.binary_search(&l).ok().and_then(ClassId::from_index)
            }
        })
        .collect();
    Ok((out, seen))
}

fn back<'py>(
    py: Python<'py>,
    labels: Vec<Option<ClassId>>,
    table: &[i64],
) -> Bound<'py, PyArray1<i64>> {
    PyArray1::from_vec(
        py,
        labels
            .into_iter()
            .map(|c| c.and_then(|c| table.get(c.index()).copied()).unwrap_or(-1))
            .collect(),
    )
}

fn lambda(py: Python<'_>, lam: f64) -> PyResult<f64> {
    if !lam.is_finite() || lam < 0.0 {
        return Err(bad(
            py,
            "lam",
            format!("λ = {lam} is not a finite number ≥ 0"),
        ));
    }
    Ok(lam)
}

/// The circular mode filter of window w (sites): each site takes the most
/// frequent label around it (ties keep its own). −1 = missing.
#[pyfunction]
#[pyo3(signature = (labels, window=DEFAULT_MODE_WINDOW as i64))]
pub fn mode_filter<'py>(
    py: Python<'py>,
    labels: &Bound<'py, PyAny>,
    window: i64,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let (l, table) = dense(py, labels, "labels")?;
    let window = in_range(py, "window", window, 1, 1_000_000)? as usize;
    let out = py.detach(|| lib_mode_filter(&l, window));
    Ok(back(py, out, &table))
}

/// The exact Potts model on the circle (Viterbi): minimises
/// Σ_j [c_j ≠ D_j] + λ·Σ_j [c_j ≠ c_{j+1}] over the labels the data shows.
/// O(G·K²) time and O(G·K) memory for K labels.
#[pyfunction]
#[pyo3(signature = (labels, lam=DEFAULT_POTTS_LAMBDA))]
pub fn potts_circle<'py>(
    py: Python<'py>,
    labels: &Bound<'py, PyAny>,
    lam: f64,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let lam = lambda(py, lam)?;
    let (l, table) = dense(py, labels, "labels")?;
    let out = py.detach(|| lib_potts(&l, lam));
    Ok(back(py, out, &table))
}

/// The Potts model on the geodesic sphere of frequency Q, by iterated
/// conditional modes (a local minimum): `labels` has 10Q²+2 sites.
#[pyfunction]
#[pyo3(signature = (labels, frequency, lam=DEFAULT_SPHERE_POTTS_LAMBDA))]
pub fn potts_sphere<'py>(
    py: Python<'py>,
    labels: &Bound<'py, PyAny>,
    frequency: i64,
    lam: f64,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let lam = lambda(py, lam)?;
    let (l, table) = dense(py, labels, "labels")?;
    let frequency = in_range(py, "frequency", frequency, 1, 200)? as usize;
    let out = py.detach(|| -> Result<Vec<Option<ClassId>>, Failure> {
        let sphere = GeodesicSphere::new(frequency)?;
        if sphere.len() != l.len() {
            return Err(Failure::bad(
                "labels",
                format!(
                    "{} sites, but the sphere of frequency {frequency} has {}",
                    l.len(),
                    sphere.len()
                ),
            ));
        }
        let nb: Vec<&[u32]> = (0..sphere.len()).map(|s| sphere.neighbours(s)).collect();
        Ok(potts_graph_icm(&l, &nb, lam))
    });
    Ok(back(py, lift(py, out)?, &table))
}

fn pair(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
) -> PyResult<(Vec<i64>, Vec<i64>)> {
    let (_, x) = int_array(py, a, "labels", 1, "a label per site")?;
    let (_, y) = int_array(py, b, "truth", 1, "a label per site")?;
    if x.len() != y.len() {
        return Err(bad(
            py,
            "truth",
            format!("{} sites but labels has {}", y.len(), x.len()),
        ));
    }
    Ok((x, y))
}

/// Percentage of sites whose label equals the true one.
#[pyfunction]
pub fn site_accuracy(
    py: Python<'_>,
    labels: &Bound<'_, PyAny>,
    truth: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let (x, y) = pair(py, labels, truth)?;
    Ok(lib_accuracy(&x, &y))
}

/// F1 of the boundaries of `labels` against those of `truth` on the circle,
/// a boundary matching within `tolerance` sites (each used once).
#[pyfunction]
#[pyo3(signature = (labels, truth, tolerance=BOUNDARY_TOLERANCE as i64))]
pub fn boundary_f1(
    py: Python<'_>,
    labels: &Bound<'_, PyAny>,
    truth: &Bound<'_, PyAny>,
    tolerance: i64,
) -> PyResult<f64> {
    let (x, y) = pair(py, labels, truth)?;
    let tolerance = in_range(py, "tolerance", tolerance, 0, 1_000_000)? as usize;
    Ok(py.detach(|| lib_f1(&x, &y, tolerance)))
}
