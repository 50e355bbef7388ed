//! `aag.RawAspectData`: one object's raw aspect data, from NumPy arrays or
//! a labels document, and the labels documents read and written.

use std::path::PathBuf;

use aag::labels::{parse_labels, FeatureVector, RawAspectData, Topology};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{bad, bool_array, float_array, int_array, matrix, to_python};
use crate::errors::{lift, Failure};

/// A feature value as the library holds it (a count), from int64.
pub fn feature_value(py: Python<'_>, field: &str, v: i64) -> PyResult<u32> {
    if v < 0 {
        return Err(bad(py, field, format!("negative feature: {v}")));
    }
    u32::try_from(v).map_err(|_| bad(py, field, format!("feature {v} is above {}", u32::MAX)))
}

/// Rows of a `(sites, features)` integer array as feature vectors.
pub fn vectors(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
    features: usize,
) -> PyResult<Vec<FeatureVector>> {
    let (shape, values) = int_array(py, x, field, 2, "shape (sites, features)")?;
    if shape[1] != features {
        return Err(bad(
            py,
            field,
            format!(
                "shape ({}, {}) has {} column(s) but there are {features} feature name(s)",
                shape[0], shape[1], shape[1]
            ),
        ));
    }
    let mut out = Vec::with_capacity(shape[0]);
    for (j, row) in values.chunks(features.max(1)).enumerate().take(shape[0]) {
        let mut v = Vec::with_capacity(features);
        for (k, &x) in row.iter().enumerate().take(features) {
            match u32::try_from(x) {
                Ok(x) => v.push(x),
                // The field is formatted only for the error.
                Err(_) => {
                    feature_value(py, &format!("{field}[{j}][{k}]"), x)?;
                }
            }
        }
        out.push(FeatureVector(v));
    }
    if features == 0 {
        out = vec![FeatureVector(Vec::new()); shape[0]];
    }
    Ok(out)
}

/// Raw aspect data of one object (Section II): the class-candidate (a
/// feature vector, e.g. ⟨h v c⟩) observed at each site of a viewing space,
/// a circle of G turntable steps or the geodesic sphere of frequency Q.
#[pyclass(name = "RawAspectData", module = "aag", frozen)]
#[derive(Clone)]
pub struct PyRaw {
    /// The library's data.
    pub inner: RawAspectData,
}

impl PyRaw {
    /// Wraps checked data.
    pub fn new_checked(inner: RawAspectData) -> Result<Self, Failure> {
        inner.validate()?;
        Ok(PyRaw { inner })
    }
}

#[pymethods]
impl PyRaw {
    #[new]
    #[pyo3(signature = (object, labels, features, missing=None, truth=None, frequency=None, directions=None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        object: String,
        labels: &Bound<'_, PyAny>,
        features: Vec<String>,
        missing: Option<&Bound<'_, PyAny>>,
        truth: Option<&Bound<'_, PyAny>>,
        frequency: Option<i64>,
        directions: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        // Q up to 10^5 (10^11 sites): 10Q²+2 cannot overflow.
        let frequency = match frequency {
            Some(q) => Some(crate::convert::in_range(py, "frequency", q, 1, 100_000)? as usize),
            None => None,
        };
        let f = features.len();
        let mut missing_mask = None;
        if let Some(m) = missing.filter(|m| !m.is_none()) {
            missing_mask = Some(bool_array(py, m, "missing", 1)?.1);
        }
        // A masked array's mask is the missing views (any masked feature).
        let (labels_arr, mask_from_ma) = unmask(py, labels)?;
        let rows = vectors(py, &labels_arr, "labels", f)?;
        let g = rows.len();
        let mask = match (missing_mask, mask_from_ma) {
            (Some(m), _) => m,
            (None, Some(m)) => m,
            (None, None) => vec![false; g],
        };
        if mask.len() != g {
            return Err(bad(
                py,
                "missing",
                format!("has {} entries but labels has {g} sites", mask.len()),
            ));
        }
        let sites: Vec<Option<FeatureVector>> = rows
            .into_iter()
            .zip(&mask)
            .map(|(v, &m)| (!m).then_some(v))
            .collect();
        let truth = match truth.filter(|t| !t.is_none()) {
            Some(t) => {
                let t = vectors(py, t, "truth", f)?;
                if t.len() != g {
                    return Err(bad(
                        py,
                        "truth",
                        format!("has {} sites but labels has {g}", t.len()),
                    ));
                }
                Some(t)
            }
            None => None,
        };
        let directions = match directions.filter(|d| !d.is_none()) {
            Some(d) => {
                let (shape, v) = float_array(py, d, "directions", 2)?;
                if shape[1] != 3 || shape[0] != g {
                    return Err(bad(
                        py,
                        "directions",
                        format!("shape ({}, {}) is not ({g}, 3)", shape[0], shape[1]),
                    ));
                }
                Some(v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
            }
            None => None,
        };
        let topology = match frequency {
            Some(q) => Topology::Geodesic { frequency: q },
            None => Topology::Circle { sites: g },
        };
        let inner = RawAspectData {
            object,
            features,
            topology,
            sites,
            truth,
            directions,
            source: None,
        };
        lift(py, PyRaw::new_checked(inner))
    }

    /// Object name.
    #[getter]
    fn object(&self) -> String {
        self.inner.object.clone()
    }

    /// Feature names, e.g. `["h", "v", "c"]`.
    #[getter]
    fn features(&self) -> Vec<String> {
        self.inner.features.clone()
    }

    /// The viewing space: `{"kind": "circle", "sites": G}` or
    /// `{"kind": "geodesic", "frequency": Q}`.
    #[getter]
    fn topology<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.topology)
    }

    /// Frequency Q of the geodesic sphere, or None on the circle.
    #[getter]
    fn frequency(&self) -> Option<usize> {
        match self.inner.topology {
            Topology::Geodesic { frequency } => Some(frequency),
            Topology::Circle { .. } => None,
        }
    }

    /// Number of sites G.
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The observed feature vectors, shape `(sites, features)`, int64;
    /// rows of missing views are 0 (see `missing`).
    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let f = self.inner.features.len();
        let data: Vec<i64> = self
            .inner
            .sites
            .iter()
            .flat_map(|s| match s {
                Some(v) => v.0.iter().map(|&x| x as i64).collect::<Vec<_>>(),
                None => vec![0; f],
            })
            .collect();
        matrix(py, self.inner.len(), f, data)
    }

    /// True where the view is missing (a `null` site), shape `(sites,)`.
    #[getter]
    fn missing<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(py, self.inner.sites.iter().map(|s| s.is_none()).collect())
    }

    /// The true feature vectors `(sites, features)` when known, else None.
    #[getter]
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let f = self.inner.features.len();
        match &self.inner.truth {
            None => Ok(None),
            Some(t) => {
                let data = t
                    .iter()
                    .flat_map(|v| v.0.iter().map(|&x| x as i64))
                    .collect();
                Ok(Some(matrix(py, t.len(), f, data)?))
            }
        }
    }

    /// Unit view direction of each site `(sites, 3)` (3-DOF data), or None.
    #[getter]
    fn directions<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match &self.inner.directions {
            None => Ok(None),
            Some(d) => Ok(Some(matrix(
                py,
                d.len(),
                3,
                d.iter().flat_map(|x| x.iter().copied()).collect(),
            )?)),
        }
    }

    /// Where the data came from (images, extractor settings), or None.
    #[getter]
    fn source<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.source)
    }

    /// The labels document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// The labels document as text, exactly as `aag extract` writes it.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Writes the labels document to `path` (atomically).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = self.inner.to_json();
        lift(
            py,
            py.detach(|| aag::io::write_atomic(&path, text.as_bytes()).map_err(Failure::from)),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "RawAspectData(object={:?}, features={:?}, {}, {} missing)",
            self.inner.object,
            self.inner.features,
            self.inner.topology,
            self.inner.missing()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyRaw>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }
}

/// A NumPy masked array → its data and per-site mask (any feature masked);
/// anything else passes through.
fn unmask<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Option<Vec<bool>>)> {
    let ma = py.import("numpy.ma")?;
    let is_masked: bool = ma
        .getattr("isMaskedArray")?
        .call1((x,))?
        .extract()
        .unwrap_or(false);
    if !is_masked {
        return Ok((x.clone(), None));
    }
    let data = x.getattr("data")?;
    let mask = ma.call_method1("getmaskarray", (x,))?;
    let ndim: usize = mask.getattr("ndim")?.extract()?;
    let per_site = if ndim == 2 {
        mask.call_method1("any", (1,))?
    } else {
        mask
    };
    let (_, m) = bool_array(py, &per_site, "labels.mask", 1)?;
    Ok((data, Some(m)))
}

/// Reads a labels file (one object, or a model base `{"objects": [...]}`),
/// as `aag build` reads it; errors name the file and field.
#[pyfunction]
pub fn read_labels(py: Python<'_>, path: PathBuf) -> PyResult<Vec<PyRaw>> {
    let r = py.detach(|| aag::io::load_labels(&path).map_err(Failure::from));
    Ok(lift(py, r)?
        .into_iter()
        .map(|inner| PyRaw { inner })
        .collect())
}

/// Parses a labels document from text; errors name the field.
#[pyfunction]
pub fn loads_labels(py: Python<'_>, text: &str) -> PyResult<Vec<PyRaw>> {
    let r = parse_labels(text).map_err(Failure::from);
    Ok(lift(py, r)?
        .into_iter()
        .map(|inner| PyRaw { inner })
        .collect())
}

/// Reads several labels files as one model base (one feature list, unique
/// names), exactly as `aag build LABELS...` does.
#[pyfunction]
pub fn read_model_base(py: Python<'_>, paths: Vec<PathBuf>) -> PyResult<Vec<PyRaw>> {
    let r = py.detach(|| aag::io::load_model_base(&paths).map_err(Failure::from));
    Ok(lift(py, r)?
        .objects
        .into_iter()
        .map(|inner| PyRaw { inner })
        .collect())
}
