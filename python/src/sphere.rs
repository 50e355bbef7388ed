//! The 3-DOF case (Section IV-B, Table III): CAD features ⟨n2 n3 n4 n5 f⟩
//! of a polyhedron on the geodesic viewing sphere, noisy data sets and
//! their AAGs (the library's `cad::sphere_labels` and
//! `experiment::sphere::run_sphere`, as `aag sphere` calls them).

use aag::aag::sphere::sphere_defaults;
use aag::baseline::sphere::DEFAULT_SPHERE_POTTS_LAMBDA;
use aag::cad::Polyhedron;
use aag::experiment::sphere::{
    clean_sphere_labels, level_tag, run_sphere, Pose, SphereColumn, SphereExperiment,
    Table3Document,
};
use aag::labels::ModelBase;
use aag::metrics::DemeritConfig;
use aag::paper::TABLE_III_NOISE;
use aag::viewspace::GeodesicSphere;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

use crate::build::{one_document, pretty, PyAag};
use crate::convert::{bad, in_range, seed_arg, to_python};
use crate::errors::{lift, Checked, Failure};
use crate::progress::PyProgress;
use crate::raw::PyRaw;

/// A mesh argument (`builtin`, `builtin:NAME` or a mesh file: the
/// library's [`aag::io::load_sphere_object`]) in `pose`; returns the
/// object's name, the pose and the posed polyhedron.
fn load(mesh: &std::path::Path, pose: &str) -> Checked<(String, Pose, Polyhedron)> {
    let pose = match pose {
        "generic" => Pose::Generic,
        "as-is" | "as_is" => Pose::AsIs,
        other => {
            return Err(Failure::bad(
                "pose",
                format!("`{other}` is not generic or as-is"),
            ))
        }
    };
    let (name, poly) = aag::io::load_sphere_object(&mesh.to_string_lossy())?;
    Ok((name, pose, pose.apply(poly)))
}

fn frequency_sphere(q: usize) -> Checked<GeodesicSphere> {
    if !(1..=200).contains(&q) {
        return Err(Failure::bad("frequency", format!("{q} is outside 1..=200")));
    }
    Ok(GeodesicSphere::new(q)?)
}

/// The CAD features ⟨n2 n3 n4 n5 f⟩ of a polyhedron at every site of the
/// geodesic sphere of frequency Q (10Q²+2 sites), as raw aspect data with
/// the view directions: `aag sphere`'s `features.json`. `mesh` is
/// `"builtin"` (the L-block), `"builtin:NAME"` or a mesh file; `pose`
/// `generic` (roll 17°, pitch 23°, yaw 31°) or `as-is`.
#[pyfunction]
#[pyo3(signature = (mesh=PathBuf::from("builtin"), *, frequency=14, pose="generic"))]
pub fn sphere_features(
    py: Python<'_>,
    mesh: PathBuf,
    frequency: i64,
    pose: &str,
) -> PyResult<PyRaw> {
    let frequency = in_range(py, "frequency", frequency, 1, 200)? as usize;
    let r = py.detach(|| -> Checked<_> {
        let (name, pose, poly) = load(&mesh, pose)?;
        let sphere = frequency_sphere(frequency)?;
        Ok(clean_sphere_labels(&name, pose, &poly, &sphere))
    });
    let raw = lift(py, r)?;
    lift(py, PyRaw::new_checked(raw))
}

/// One noise level of Table III.
#[pyclass(name = "SphereRun", module = "aag", frozen)]
pub struct PySphereRun {
    column: SphereColumn,
    data: Py<PyRaw>,
    aag: Py<PyAag>,
}

#[pymethods]
impl PySphereRun {
    /// The noise level k (% of sites redrawn).
    #[getter]
    fn noise(&self) -> f64 {
        self.column.noise
    }

    /// The noisy raw aspect data (truth = the clean data).
    #[getter]
    fn data(&self, py: Python<'_>) -> Py<PyRaw> {
        self.data.clone_ref(py)
    }

    /// Its 3-DOF AAG.
    #[getter]
    fn aag(&self, py: Python<'_>) -> Py<PyAag> {
        self.aag.clone_ref(py)
    }

    /// Its column of Table III (S, E, aspects, η, O.D.B., Correctness, the
    /// accuracy of raw, AAG and the sphere Potts baseline), as a dict.
    #[getter]
    fn column<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.column)
    }

    /// `{"column": ..., "data": labels document, "aag": AAG document}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        d.set_item("column", to_python(py, &self.column)?)?;
        d.set_item("data", to_python(py, &self.data.get().inner)?)?;
        d.set_item("aag", to_python(py, self.aag.get().document())?)?;
        Ok(d.into_any())
    }

    /// `to_dict()` as JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        lift(
            py,
            pretty(&serde_json::json!({
                "column": &self.column,
                "data": &self.data.get().inner,
                "aag": self.aag.get().document(),
            })),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "SphereRun(noise={}, seed={})",
            self.column.noise, self.column.seed
        )
    }
}

/// The 3-DOF experiment: Table III's columns with the data and AAGs.
#[pyclass(name = "SphereResult", module = "aag", frozen)]
pub struct PySphere {
    features: Py<PyRaw>,
    runs: Vec<Py<PySphereRun>>,
    files: Vec<(String, String)>,
    columns: Vec<SphereColumn>,
}

#[pymethods]
impl PySphere {
    /// The clean features on the sphere (the truth).
    #[getter]
    fn features(&self, py: Python<'_>) -> Py<PyRaw> {
        self.features.clone_ref(py)
    }

    /// One run per noise level, in the order given.
    #[getter]
    fn runs(&self, py: Python<'_>) -> Vec<Py<PySphereRun>> {
        self.runs.iter().map(|r| r.clone_ref(py)).collect()
    }

    /// Table III's columns, as a list of dicts (`table3.json`'s `columns`).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.columns)
    }

    /// The JSON files `aag sphere` writes, name → text, byte for byte:
    /// `features.json`, `noise_K.json`, `aag_K.json`, `table3.json`.
    fn files<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.files {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// `table3.json` (Table III with the run's parameters) as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self
            .files
            .iter()
            .find(|(k, _)| k == "table3.json")
            .map_or("null", |(_, v)| v.as_str());
        py.import("json")?.call_method1("loads", (text,))
    }

    /// `table3.json`, as `aag sphere` writes it.
    fn to_json(&self) -> String {
        self.files
            .iter()
            .find(|(k, _)| k == "table3.json")
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    }

    fn __repr__(&self) -> String {
        format!("SphereResult({} noise levels)", self.runs.len())
    }
}

/// Table III on a polyhedron, as `aag sphere` runs it: the clean features
/// on the sphere, at each noise level k (% of sites redrawn, seed + the
/// level's position) a noisy data set, its 3-DOF AAG and the sphere Potts
/// baseline. Builder defaults are `sphere_defaults()`; `omega_min` (Ω_min),
/// `omega_p` (Ω_p) and `n_min` (N_min) override them; `strict_extent`
/// treats every candidate below Ω_min as an error. `progress(done, total)`
/// is called after each level (from worker threads). The GIL is released.
#[pyfunction]
#[pyo3(signature = (mesh=PathBuf::from("builtin"), *, frequency=14, noise=TABLE_III_NOISE.to_vec(), seed=None, omega_min=None, omega_p=None, n_min=None, strict_extent=false, pose="generic", potts_lambda=DEFAULT_SPHERE_POTTS_LAMBDA, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sphere(
    py: Python<'_>,
    mesh: PathBuf,
    frequency: i64,
    noise: Vec<f64>,
    seed: Option<&Bound<'_, PyAny>>,
    omega_min: Option<i64>,
    omega_p: Option<i64>,
    n_min: Option<i64>,
    strict_extent: bool,
    pose: &str,
    potts_lambda: f64,
    progress: Option<Py<PyAny>>,
) -> PyResult<PySphere> {
    let frequency = in_range(py, "frequency", frequency, 1, 200)? as usize;
    let seed = match seed {
        Some(s) => seed_arg(py, "seed", s)?,
        None => 1,
    };
    if noise.is_empty() {
        return Err(bad(py, "noise", "give at least one noise level"));
    }
    for (i, &k) in noise.iter().enumerate() {
        if !k.is_finite() || !(0.0..=100.0).contains(&k) {
            return Err(bad(
                py,
                &format!("noise[{i}]"),
                format!("{k} is outside 0..=100"),
            ));
        }
        if noise[..i].contains(&k) {
            return Err(bad(
                py,
                &format!("noise[{i}]"),
                format!("{k} is given twice"),
            ));
        }
    }
    if !potts_lambda.is_finite() || potts_lambda < 0.0 {
        return Err(bad(
            py,
            "potts_lambda",
            format!("{potts_lambda} is not a finite number ≥ 0"),
        ));
    }
    let mut cfg = sphere_defaults();
    for (v, slot, name) in [
        (omega_min, &mut cfg.theta_min, "omega_min"),
        (omega_p, &mut cfg.theta_p, "omega_p"),
        (n_min, &mut cfg.n_min, "n_min"),
    ] {
        if let Some(v) = v {
            *slot = aag::aag::Extent::Sites(in_range(py, name, v, 0, 1_000_000)? as usize);
        }
    }
    cfg.anchor_valid_classes = !strict_extent;
    lift(
        py,
        cfg.validate().map_err(|e| match e {
            aag::Error::Config { name, reason } => {
                let n = match name {
                    "theta_min" => "omega_min",
                    "theta_p" => "omega_p",
                    other => other,
                };
                Failure::bad(n, reason)
            }
            other => other.into(),
        }),
    )?;
    let demerit = DemeritConfig::default();
    let tick = PyProgress::new(progress.as_ref(), noise.len() as u64);
    let work = py.detach(|| -> Checked<_> {
        let (name, pose, poly) = load(&mesh, pose)?;
        let sphere = frequency_sphere(frequency)?;
        let clean = clean_sphere_labels(&name, pose, &poly, &sphere);
        let exp = SphereExperiment {
            noise: noise.clone(),
            seed,
            builder: cfg.clone(),
            demerit: demerit.clone(),
            potts_lambda,
            // As `aag sphere`: alpha-expansion's λ is the library default.
            expansion_lambda: aag::baseline::sphere::DEFAULT_SPHERE_POTTS_LAMBDA,
        };
        let runs = run_sphere(&clean, &sphere, &exp, &tick)?;
        let mut files = vec![("features.json".to_string(), clean.to_json())];
        let mut out = Vec::new();
        for run in runs {
            let tag = level_tag(run.column.noise);
            files.push((format!("noise_{tag}.json"), run.data.to_json()));
            let mb = ModelBase::new(vec![run.data.clone()])?;
            let (doc, per) = one_document(&mb, &run.aag, &demerit);
            files.push((format!("aag_{tag}.json"), pretty(&doc)?));
            out.push((run.column, run.data, doc, per));
        }
        let columns: Vec<SphereColumn> = out.iter().map(|r| r.0.clone()).collect();
        let doc = Table3Document::new(&name, &poly, &sphere, &clean, &exp, columns.clone());
        files.push(("table3.json".to_string(), pretty(&doc)?));
        Ok((clean, out, files, columns))
    });
    if let Some(e) = tick.into_error() {
        return Err(e);
    }
    let (clean, out, files, columns) = lift(py, work)?;
    let mut runs = Vec::new();
    for (column, data, doc, per) in out {
        let aag = Py::new(py, lift(py, PyAag::from_document(doc, Some(per)))?)?;
        let data = Py::new(py, PyRaw { inner: data })?;
        runs.push(Py::new(py, PySphereRun { column, data, aag })?);
    }
    Ok(PySphere {
        features: Py::new(py, PyRaw { inner: clean })?,
        runs,
        files,
        columns,
    })
}
