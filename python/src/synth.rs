//! The synthetic model bases rendered to NumPy arrays with their exact
//! ground truth (the library's `synth::render_view` and
//! `synth::truth_sequence`, as `aag synth` calls them).

use std::collections::BTreeMap;

use aag::features::config::DetectorConfig;
use aag::synth::{self, Model, ModelBaseKind, NoiseLevel, SensorNoise, TurntableCamera};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::convert::{bad, config_from, dict_json, in_range, seed_arg, to_python};
use crate::errors::{lift, Checked, Failure};
use crate::raw::PyRaw;

/// The models a target list names (`aag synth`'s resolution, the
/// library's `synth::resolve_targets`), its errors named by the argument
/// `objects`.
fn resolve(targets: &[String]) -> Checked<(ModelBaseKind, Vec<Model>)> {
    synth::resolve_targets(targets).map_err(|e| match e {
        aag::Error::Config { reason, .. } => Failure::bad("objects", reason),
        other => other.into(),
    })
}

/// A rendered model base: per object, its views as one uint8 array
/// `(steps, H, W, 3)` (RGB) and its exact ground truth.
#[pyclass(name = "RenderedModelBase", module = "aag", frozen)]
pub struct PyRendered {
    model_base: String,
    names: Vec<String>,
    images: Vec<Py<PyAny>>,
    truth: Vec<Py<PyRaw>>,
}

#[pymethods]
impl PyRendered {
    /// `aircraft` (Model Base I, ⟨h v c⟩) or `polyhedra` (Model Base II,
    /// ⟨h v r⟩).
    #[getter]
    fn model_base(&self) -> String {
        self.model_base.clone()
    }

    /// Object names, in order.
    #[getter]
    fn objects(&self) -> Vec<String> {
        self.names.clone()
    }

    /// Object name → its views, uint8 `(steps, H, W, 3)` RGB (empty
    /// `(0, H, W, 3)` when rendered with `images=False`).
    #[getter]
    fn images<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, a) in self.names.iter().zip(&self.images) {
            d.set_item(n, a.bind(py))?;
        }
        Ok(d)
    }

    /// Object name → its ground truth as raw aspect data (`labels` and
    /// `truth` both the exact feature vectors: an ideal detector's data).
    #[getter]
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, t) in self.names.iter().zip(&self.truth) {
            d.set_item(n, t.bind(py))?;
        }
        Ok(d)
    }

    /// `{"model_base", "objects", "truth": {name: labels document}}` (the
    /// views stay arrays: `images`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        d.set_item("model_base", &self.model_base)?;
        d.set_item("objects", &self.names)?;
        let t = PyDict::new(py);
        for (n, raw) in self.names.iter().zip(&self.truth) {
            t.set_item(n, to_python(py, &raw.get().inner)?)?;
        }
        d.set_item("truth", t)?;
        Ok(d.into_any())
    }

    /// `to_dict()` as JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let truth: serde_json::Map<String, serde_json::Value> = self
            .names
            .iter()
            .zip(&self.truth)
            .map(|(n, raw)| {
                (
                    n.clone(),
                    serde_json::to_value(&raw.get().inner).unwrap_or_default(),
                )
            })
            .collect();
        lift(
            py,
            crate::build::pretty(&serde_json::json!({
                "model_base": &self.model_base,
                "objects": &self.names,
                "truth": truth,
            })),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "RenderedModelBase({}, objects={:?})",
            self.model_base, self.names
        )
    }
}

/// Renders built-in synthetic objects as turntable views with the exact
/// ground truth, as `aag synth` does (same seed → the same pixels as its
/// PNGs). `objects` is `"aircraft"`, `"polyhedra"` or a list of names of
/// one model base; `size` is `(width, height)`; `noise` a level (`none`,
/// `low`, `medium`, `high`) or a dict of `SensorNoise` fields; `camera`
/// `orthographic` or `perspective`. `progress(done, total)` is called
/// after each object. The GIL is released while rendering.
#[pyfunction]
#[pyo3(signature = (objects=None, *, steps=200, size=(320, 240), elevation=30.0, camera="orthographic", fov=None, distance=None, supersample=2, noise=None, seed=None, detector=None, images=true, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn render(
    py: Python<'_>,
    objects: Option<&Bound<'_, PyAny>>,
    steps: i64,
    size: (i64, i64),
    elevation: f64,
    camera: &str,
    fov: Option<f64>,
    distance: Option<f64>,
    supersample: i64,
    noise: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    detector: Option<&Bound<'_, PyAny>>,
    images: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRendered> {
    let targets: Vec<String> = match objects.filter(|o| !o.is_none()) {
        None => vec!["polyhedra".to_string()],
        Some(o) => match o.extract::<String>() {
            Ok(s) => vec![s],
            Err(_) => o
                .extract()
                .map_err(|_| bad(py, "objects", "must be a name or a list of names"))?,
        },
    };
    let (base, models) = lift(py, resolve(&targets))?;
    let steps = in_range(py, "steps", steps, 1, 100_000)? as u32;
    let supersample = in_range(py, "supersample", supersample, 1, 4)? as u32;
    let size = (
        in_range(py, "size", size.0, 0, u32::MAX as i64)? as u32,
        in_range(py, "size", size.1, 0, u32::MAX as i64)? as u32,
    );
    let seed = match seed {
        Some(s) => seed_arg(py, "seed", s)?,
        None => 0,
    };
    let defaults = TurntableCamera::default();
    let cam = TurntableCamera {
        width: size.0,
        height: size.1,
        steps,
        elevation_deg: elevation,
        supersample,
        projection: lift(
            py,
            camera.parse().map_err(|e| match e {
                aag::Error::Config { reason, .. } => Failure::bad("camera", reason),
                other => other.into(),
            }),
        )?,
        fov_deg: fov.unwrap_or(defaults.fov_deg),
        distance: distance.unwrap_or(defaults.distance),
        ..defaults
    };
    lift(
        py,
        cam.validate().map_err(|e| match e {
            // The camera's fields, renamed to this function's arguments.
            aag::Error::Config { name, reason } => {
                let arg = match name {
                    "width/height" | "width" | "height" => "size",
                    "fov_deg" => "fov",
                    "projection" => "camera",
                    "elevation_deg" => "elevation",
                    other => other,
                };
                Failure::bad(arg, reason)
            }
            other => other.into(),
        }),
    )?;
    let noise = match noise.filter(|n| !n.is_none()) {
        None => SensorNoise::level(NoiseLevel::Medium),
        Some(n) => match n.extract::<String>() {
            Ok(level) => SensorNoise::level(lift(
                py,
                level.parse::<NoiseLevel>().map_err(|e| match e {
                    aag::Error::Config { reason, .. } => Failure::bad("noise", reason),
                    other => other.into(),
                }),
            )?),
            Err(_) => {
                let given = dict_json(py, n, "noise")?;
                let mut merged = serde_json::to_value(SensorNoise::level(NoiseLevel::Medium))
                    .unwrap_or_default();
                if let Some(m) = merged.as_object_mut() {
                    for (k, x) in given {
                        if !m.contains_key(&k) {
                            let known: Vec<&String> = m.keys().collect();
                            return Err(bad(
                                py,
                                &format!("noise.{k}"),
                                format!("unknown parameter; known: {known:?}"),
                            ));
                        }
                        m.insert(k, x);
                    }
                }
                serde_json::from_value(merged).map_err(|e| bad(py, "noise", e))?
            }
        },
    };
    lift(py, noise.validate().map_err(Failure::from))?;
    let detector: DetectorConfig = config_from(py, detector, "detector", &[])?;
    lift(py, detector.validate().map_err(Failure::from))?;

    let total = models.len();
    let (w, h) = (cam.width as usize, cam.height as usize);
    let mut names = Vec::new();
    let mut out_images = Vec::new();
    let mut out_truth = Vec::new();
    for (k, model) in models.iter().enumerate() {
        let work = py.detach(|| -> Checked<_> {
            let pixels: Vec<u8> = if images {
                let views: Vec<image::RgbImage> = (0..cam.steps)
                    .into_par_iter()
                    .map(|s| synth::render_view(model, &cam, s, &noise, seed))
                    .collect::<Result<_, _>>()?;
                let mut all = Vec::with_capacity(views.len() * w * h * 3);
                for v in views {
                    all.extend_from_slice(v.as_raw());
                }
                all
            } else {
                Vec::new()
            };
            let truth = synth::truth_sequence(model, &cam, &detector);
            let source = serde_json::json!({
                "generator": "aag (Python) render",
                "model_base": model.base.name(),
                "seed": seed,
                "camera": cam,
                "noise": noise,
                "detector": detector,
            });
            let labels = synth::truth_labels(model, &cam, truth, source);
            labels.validate()?;
            Ok((pixels, labels))
        });
        let (pixels, labels) = lift(py, work)?;
        let n_views = if images { cam.steps as usize } else { 0 };
        let arr = PyArray1::from_vec(py, pixels).reshape([n_views, h, w, 3])?;
        names.push(model.name.clone());
        out_images.push(arr.into_any().unbind());
        out_truth.push(Py::new(py, PyRaw { inner: labels })?);
        if let Some(cb) = &progress {
            cb.call1(py, (k + 1, total))?;
        }
    }
    Ok(PyRendered {
        model_base: base.name().to_string(),
        names,
        images: out_images,
        truth: out_truth,
    })
}

/// The built-in synthetic objects, model base name → object names.
#[pyfunction]
pub fn builtin_objects<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let mut m = BTreeMap::new();
    for b in [ModelBaseKind::Aircraft, ModelBaseKind::Polyhedra] {
        m.insert(
            b.name(),
            b.models().into_iter().map(|x| x.name).collect::<Vec<_>>(),
        );
    }
    to_python(py, &m)
}
