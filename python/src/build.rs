//! The AAG builder over a model base, its results (`aag.Aag`,
//! `aag.ModelBaseAags`), and AAG documents read back.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use aag::aag::document::{documents, file_stem, AagDocument, SummaryDocument};
use aag::aag::{build_model_base, BuilderConfig, ErrorType};
use aag::labels::{ClassCandidate, ModelBase, Topology};
use aag::metrics::DemeritConfig;
use aag::recognize::knowledge::parse_aag_document;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{config_from, matrix, to_python};
use crate::errors::{lift, Checked, Failure};
use crate::raw::PyRaw;

/// The builder parameters from a dict (None or `{}`: `BuilderConfig::default()`,
/// the CLI's defaults; the keys given over them), validated; errors name
/// the key. As on the CLI (`aag build --theta-min`), an absolute Θmin
/// without `short_anchors` is the paper's rule: `short_anchors` off.
pub fn builder_config(py: Python<'_>, x: Option<&Bound<'_, PyAny>>) -> PyResult<BuilderConfig> {
    let mut cfg: BuilderConfig = config_from(py, x, "config", &["anchor_valid_classes"])?;
    let has = |key: &str| {
        x.and_then(|d| d.cast::<pyo3::types::PyDict>().ok())
            .is_some_and(|d| d.contains(key).unwrap_or(false))
    };
    if has("theta_min") && !has("short_anchors") {
        cfg.short_anchors = aag::aag::ShortAnchors::Off;
    }
    lift(py, cfg.validate().map_err(Failure::from))?;
    Ok(cfg)
}

/// The η constants from a dict (None: the defaults), checked finite and
/// non-negative.
pub fn demerit_config(py: Python<'_>, x: Option<&Bound<'_, PyAny>>) -> PyResult<DemeritConfig> {
    let d: DemeritConfig = config_from(py, x, "demerit", &[])?;
    for (name, v) in [
        ("tau", d.tau),
        ("mu", d.mu),
        ("nu", d.nu),
        ("sigma", d.sigma),
    ] {
        if !v.is_finite() || v < 0.0 {
            return Err(crate::convert::bad(
                py,
                &format!("demerit.{name}"),
                format!("{v} is not a finite number ≥ 0"),
            ));
        }
    }
    Ok(d)
}

/// Checks that an AAG document is consistent (read from JSON it may not
/// be), so that no accessor can index out of range.
fn check_document(doc: &AagDocument) -> Checked<()> {
    let f = doc.features.len();
    let k = doc.assoc.classes.len();
    let bad = |field: &str, reason: String| Err(Failure::bad(field, reason));
    let Some(g) = doc.topology.checked_site_count() else {
        return bad(
            "topology.frequency",
            "the frequency Q is too large: 10·Q²+2 sites do not fit in a machine word".into(),
        );
    };
    if g == 0 {
        return bad("topology", "the viewing space has no site".into());
    }
    for (name, n) in [("labels", doc.labels.len()), ("raw", doc.raw.len())] {
        if n != g {
            return bad(name, format!("{n} sites for a viewing space of {g}"));
        }
    }
    if let Some(t) = &doc.truth {
        if t.len() != g {
            return bad(
                "truth",
                format!("{} sites for a viewing space of {g}", t.len()),
            );
        }
    }
    let mut sorted = doc.assoc.classes.clone();
    sorted.sort();
    sorted.dedup();
    if sorted != doc.assoc.classes {
        return bad(
            "assoc.classes",
            "class-candidates must be distinct and sorted".into(),
        );
    }
    if doc.assoc.counts.len() != k || doc.assoc.counts.iter().any(|r| r.len() != k) {
        return bad("assoc.counts", format!("must be {k}×{k}"));
    }
    let known = |v: &ClassCandidate| doc.assoc.classes.binary_search(v).is_ok();
    for (i, v) in doc.labels.iter().enumerate() {
        if v.len() != f || !known(v) {
            return bad(
                &format!("labels[{i}]"),
                format!("{v} is not one of assoc.classes with {f} features"),
            );
        }
    }
    for (i, v) in doc.raw.iter().enumerate() {
        if let Some(v) = v {
            if v.len() != f || !known(v) {
                return bad(
                    &format!("raw[{i}]"),
                    format!("{v} is not one of assoc.classes with {f} features"),
                );
            }
        }
    }
    for (i, a) in doc.aspects.iter().enumerate() {
        if a.class_index.index() >= k || a.start >= g || a.extent > g {
            return bad(
                &format!("aspects[{i}]"),
                format!("class index, start or extent outside {k} classes and {g} sites"),
            );
        }
        if a.sites.iter().flatten().any(|&s| s >= g) {
            return bad(&format!("aspects[{i}].sites"), format!("a site ≥ {g}"));
        }
        if a.neighbours.iter().any(|l| l.aspect >= doc.aspects.len()) {
            return bad(
                &format!("aspects[{i}].neighbours"),
                "an aspect index out of range".into(),
            );
        }
    }
    if doc.filled.iter().any(|&s| s >= g) {
        return bad("filled", format!("a site ≥ {g}"));
    }
    Ok(())
}

/// The approximate aspect graph of one object (Section II): the cleaned
/// labels, the aspects with their links, the census of the raw data and
/// the paper's metrics. Built by `aag.build`, or read from an AAG file.
#[pyclass(name = "Aag", module = "aag", frozen)]
pub struct PyAag {
    doc: Arc<AagDocument>,
    per_site: Option<Vec<Option<ErrorType>>>,
}

impl PyAag {
    /// Wraps a checked document.
    pub fn from_document(
        doc: AagDocument,
        per_site: Option<Vec<Option<ErrorType>>>,
    ) -> Checked<Self> {
        check_document(&doc)?;
        Ok(PyAag {
            doc: Arc::new(doc),
            per_site,
        })
    }

    fn index(&self, v: &ClassCandidate) -> i64 {
        self.doc
            .assoc
            .classes
            .binary_search(v)
            .map_or(-1, |i| i as i64)
    }

    /// The document (for the Rust side).
    pub fn document(&self) -> &AagDocument {
        &self.doc
    }
}

fn vectors_matrix<'py, 'a>(
    py: Python<'py>,
    vs: impl Iterator<Item = Option<&'a ClassCandidate>>,
    rows: usize,
    f: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let data: Vec<i64> = vs
        .flat_map(|v| match v {
            Some(v) => v.0.iter().map(|&x| x as i64).collect::<Vec<_>>(),
            None => vec![0; f],
        })
        .collect();
    matrix(py, rows, f, data)
}

fn assoc_matrix<'py>(py: Python<'py>, counts: &[Vec<u64>]) -> PyResult<Bound<'py, PyAny>> {
    let k = counts.len();
    matrix(py, k, k, counts.iter().flatten().copied().collect())
}

fn classes_matrix<'py>(
    py: Python<'py>,
    classes: &[ClassCandidate],
    f: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let data: Vec<i64> = classes
        .iter()
        .flat_map(|v| v.0.iter().map(|&x| x as i64))
        .collect();
    matrix(py, classes.len(), f, data)
}

#[pymethods]
impl PyAag {
    /// Object name.
    #[getter]
    fn object(&self) -> String {
        self.doc.object.clone()
    }

    /// Feature names.
    #[getter]
    fn features(&self) -> Vec<String> {
        self.doc.features.clone()
    }

    /// The viewing space, as a dict.
    #[getter]
    fn topology<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.doc.topology)
    }

    /// Number of sites G.
    fn __len__(&self) -> usize {
        self.doc.labels.len()
    }

    /// The class-candidates 𝒞 of the model base, shape `(K, features)`,
    /// sorted; a row's position is its class index.
    #[getter]
    fn classes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        classes_matrix(py, &self.doc.assoc.classes, self.doc.features.len())
    }

    /// Cleaned class index of each site, shape `(sites,)`, int64 (rows of
    /// `classes`).
    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.doc.labels.iter().map(|v| self.index(v)).collect())
    }

    /// Raw class index of each site, −1 for a missing view.
    #[getter]
    fn raw<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(
            py,
            self.doc
                .raw
                .iter()
                .map(|v| v.as_ref().map_or(-1, |v| self.index(v)))
                .collect(),
        )
    }

    /// Cleaned feature vector of each site, shape `(sites, features)`.
    #[getter]
    fn label_vectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = self.doc.labels.len();
        vectors_matrix(
            py,
            self.doc.labels.iter().map(Some),
            g,
            self.doc.features.len(),
        )
    }

    /// Raw feature vector of each site, shape `(sites, features)`; rows of
    /// missing views are 0 (see `missing`).
    #[getter]
    fn raw_vectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = self.doc.raw.len();
        vectors_matrix(
            py,
            self.doc.raw.iter().map(|v| v.as_ref()),
            g,
            self.doc.features.len(),
        )
    }

    /// True where the raw view was missing.
    #[getter]
    fn missing<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(py, self.doc.raw.iter().map(|v| v.is_none()).collect())
    }

    /// True feature vectors `(sites, features)` when known, else None.
    #[getter]
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match &self.doc.truth {
            None => Ok(None),
            Some(t) => Ok(Some(vectors_matrix(
                py,
                t.iter().map(Some),
                t.len(),
                self.doc.features.len(),
            )?)),
        }
    }

    /// Sites that were missing and were filled by the builder.
    #[getter]
    fn filled<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.doc.filled.iter().map(|&s| s as i64).collect())
    }

    /// The aspects as rows `(start, extent, class)`: first site (on the
    /// sphere the smallest site id), extent θ (ω on the sphere) in sites,
    /// and class index; shape `(aspects, 3)`, int64.
    #[getter]
    fn aspects<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let data = self
            .doc
            .aspects
            .iter()
            .flat_map(|a| [a.start as i64, a.extent as i64, a.class_index.get() as i64])
            .collect();
        matrix(py, self.doc.aspects.len(), 3, data)
    }

    /// The sites of each aspect, one int64 array per aspect (round the
    /// circle from `start`, or listed on the sphere).
    #[getter]
    fn aspect_sites<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<i64>>> {
        let g = self.doc.labels.len().max(1);
        self.doc
            .aspects
            .iter()
            .map(|a| {
                let sites: Vec<i64> = match &a.sites {
                    Some(s) => s.iter().map(|&x| x as i64).collect(),
                    None => (0..a.extent).map(|k| ((a.start + k) % g) as i64).collect(),
                };
                PyArray1::from_vec(py, sites)
            })
            .collect()
    }

    /// The links of the graph as rows `(aspect, neighbour, W)`, W the link
    /// weight (the common boundary), shape `(links, 3)`, float64.
    #[getter]
    fn links<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let rows: Vec<f64> = self
            .doc
            .aspects
            .iter()
            .enumerate()
            .flat_map(|(i, a)| {
                a.neighbours
                    .iter()
                    .flat_map(move |l| [i as f64, l.aspect as f64, l.weight])
            })
            .collect();
        let n = rows.len() / 3;
        matrix(py, n, 3, rows)
    }

    /// The model base's ASSOC_TABLE after Phase III, `counts[observed][actual]`
    /// over `classes`, shape `(K, K)`, uint64.
    #[getter]
    fn assoc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        assoc_matrix(py, &self.doc.assoc.counts)
    }

    /// The error census of the raw data: `sites`, `missing`, `counts`
    /// (sites of Type I … V) and `percent`.
    #[getter]
    fn census<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.doc.census)
    }

    /// Error type of each site (1 … 5 for Type I … V, 0 for a site of a
    /// valid aspect-candidate or a missing one), int8; None for an AAG read
    /// from a file (the file keeps only the counts).
    #[getter]
    fn census_per_site<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i8>>> {
        self.per_site.as_ref().map(|p| {
            PyArray1::from_vec(py, p.iter().map(|t| t.map_or(0, |t| t as i8 + 1)).collect())
        })
    }

    /// What the phases did (candidates, regions, merges, rules 1–3, …).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.doc.stats)
    }

    /// The paper's metrics of this object: S(I), S(O), E, η with its terms,
    /// O.D.B., the census percentages, and scores against the truth.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.doc.metrics)
    }

    /// The builder and η parameters used.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.doc.parameters)
    }

    /// The raw aspect data this AAG was built from (its `raw` and `truth`).
    fn raw_aspect_data(&self, py: Python<'_>) -> PyResult<PyRaw> {
        let d = &self.doc;
        let inner = aag::labels::RawAspectData {
            object: d.object.clone(),
            features: d.features.clone(),
            topology: d.topology,
            sites: d.raw.clone(),
            truth: d.truth.clone(),
            directions: None,
            source: None,
        };
        lift(py, PyRaw::new_checked(inner))
    }

    /// The AAG document as a dict (format `aag/2`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &*self.doc)
    }

    /// The AAG document as text, byte for byte what `aag build` writes to
    /// `<object>.aag.json`.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        lift(py, pretty(&*self.doc))
    }

    /// Writes the AAG document to `path` (atomically).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = lift(py, pretty(&*self.doc))?;
        lift(
            py,
            py.detach(|| aag::io::write_atomic(&path, text.as_bytes()).map_err(Failure::from)),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Aag(object={:?}, {}, {} aspects)",
            self.doc.object,
            self.doc.topology,
            self.doc.aspects.len()
        )
    }
}

/// Pretty JSON as the CLI writes it.
pub fn pretty(v: &impl serde::Serialize) -> Checked<String> {
    serde_json::to_vec_pretty(v)
        .map_err(|e| Failure {
            bad_input: false,
            field: None,
            message: format!("serialising: {e}"),
        })
        .map(|b| String::from_utf8_lossy(&b).into_owned())
}

/// The AAGs of a model base with its shared ASSOC_TABLE and Table I/II
/// measures: what `aag build` writes, as Python objects.
#[pyclass(name = "ModelBaseAags", module = "aag", frozen)]
pub struct PyBuild {
    objects: Vec<Py<PyAag>>,
    summary: SummaryDocument,
    names: BTreeMap<String, usize>,
    files: Vec<(String, String)>,
}

#[pymethods]
impl PyBuild {
    /// The AAG of each object, in input order.
    #[getter]
    fn objects(&self, py: Python<'_>) -> Vec<Py<PyAag>> {
        self.objects.iter().map(|o| o.clone_ref(py)).collect()
    }

    /// Object names, in input order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.summary
            .objects
            .iter()
            .map(|o| o.object.clone())
            .collect()
    }

    fn __len__(&self) -> usize {
        self.objects.len()
    }

    /// An object's AAG by position or name.
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<Py<PyAag>> {
        let i = if let Ok(name) = key.extract::<String>() {
            *self
                .names
                .get(&name)
                .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name))?
        } else {
            let i: isize = key.extract()?;
            let n = self.objects.len() as isize;
            let j = if i < 0 { i + n } else { i };
            if j < 0 || j >= n {
                return Err(pyo3::exceptions::PyIndexError::new_err(i));
            }
            j as usize
        };
        Ok(self.objects[i].clone_ref(py))
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let list = PyList::new(py, self.objects.iter().map(|o| o.clone_ref(py)))?;
        Ok(list.call_method0("__iter__")?.unbind())
    }

    /// Feature names.
    #[getter]
    fn features(&self) -> Vec<String> {
        self.summary.features.clone()
    }

    /// The class-candidates 𝒞 `(K, features)`, sorted; index = class id.
    #[getter]
    fn classes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        classes_matrix(py, &self.summary.assoc.classes, self.summary.features.len())
    }

    /// ASSOC_TABLE after Phase III, `counts[observed][actual]`, `(K, K)`.
    #[getter]
    fn assoc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        assoc_matrix(py, &self.summary.assoc.counts)
    }

    /// ASSOC_TABLE after Phase II.
    #[getter]
    fn assoc_phase2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        assoc_matrix(py, &self.summary.assoc_phase2.counts)
    }

    /// P(actual | observed): each row of `assoc` divided by its sum (a row
    /// without support is 0), `(K, K)` float64.
    fn assoc_probability<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let c = &self.summary.assoc.counts;
        let k = c.len();
        let data = c
            .iter()
            .flat_map(|row| {
                let s: u64 = row.iter().sum();
                row.iter()
                    .map(move |&x| if s == 0 { 0.0 } else { x as f64 / s as f64 })
            })
            .collect();
        matrix(py, k, k, data)
    }

    /// Table I's rows for this data set (S(I), S(O), E(A), aspects, η,
    /// O.D.B., Correctness, Err. redn.) and Table II's census, as a dict.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.summary.model_base)
    }

    /// Table II: percentage of all sites of Type I … V.
    #[getter]
    fn census(&self) -> Vec<f64> {
        self.summary.model_base.census.to_vec()
    }

    /// The summary document (`summary.json`) as a dict.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.summary)
    }

    /// The files `aag build --no-report` writes, name → text, byte for byte
    /// (`<object>.aag.json` and `summary.json`; not `summary.md`).
    fn files<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.files {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// Writes `files()` into the folder `dir` (created if needed; each file
    /// written atomically).
    fn save(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        let files = self.files.clone();
        lift(
            py,
            py.detach(move || -> Checked<()> {
                std::fs::create_dir_all(&dir).map_err(|e| aag::Error::io(&dir, e))?;
                for (name, text) in &files {
                    aag::io::write_atomic(&dir.join(name), text.as_bytes())?;
                }
                Ok(())
            }),
        )
    }

    /// `{"summary": ..., "objects": [AAG documents]}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        d.set_item("summary", self.summary(py)?)?;
        let objs = PyList::empty(py);
        for o in &self.objects {
            objs.append(o.get().to_dict(py)?)?;
        }
        d.set_item("objects", objs)?;
        Ok(d.into_any())
    }

    /// `to_dict()` as JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let docs: Vec<&AagDocument> = self.objects.iter().map(|o| o.get().document()).collect();
        lift(
            py,
            pretty(&serde_json::json!({ "summary": &self.summary, "objects": docs })),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "ModelBaseAags({} objects, features {:?}, {} classes)",
            self.objects.len(),
            self.summary.features,
            self.summary.assoc.classes.len()
        )
    }
}

/// Builds the AAG of every object of a model base (Phases I–III with the
/// shared ASSOC_TABLE); objects all on the circle, or all on one geodesic
/// sphere. `config` and `demerit` are dicts of `BuilderConfig` and
/// `DemeritConfig` fields (None: the CLI's defaults). The GIL is released
/// while building.
#[pyfunction]
#[pyo3(signature = (objects, config=None, demerit=None))]
pub fn build(
    py: Python<'_>,
    objects: Vec<PyRef<'_, PyRaw>>,
    config: Option<&Bound<'_, PyAny>>,
    demerit: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyBuild> {
    let cfg = builder_config(py, config)?;
    let dem = demerit_config(py, demerit)?;
    let raw: Vec<_> = objects.iter().map(|o| o.inner.clone()).collect();
    drop(objects);
    let work = py.detach(move || -> Checked<_> {
        let mb = ModelBase::new(raw)?;
        if let Some(Topology::Geodesic { frequency }) = mb.objects.first().map(|o| o.topology) {
            if mb
                .objects
                .iter()
                .any(|o| o.topology != (Topology::Geodesic { frequency }))
            {
                return Err(Failure::bad(
                    "objects",
                    "one model base lies on one viewing space (all on the circle, or all on one geodesic sphere)",
                ));
            }
        } else if mb
            .objects
            .iter()
            .any(|o| matches!(o.topology, Topology::Geodesic { .. }))
        {
            return Err(Failure::bad(
                "objects",
                "one model base lies on one viewing space (all on the circle, or all on one geodesic sphere)",
            ));
        }
        let out = build_model_base(&mb, &cfg)?;
        let per_site: Vec<_> = out.objects.iter().map(|o| o.census.per_site.clone()).collect();
        let (docs, summary) = documents(&mb, &out, &dem);
        let mut files = Vec::with_capacity(docs.len() + 1);
        for d in &docs {
            files.push((format!("{}.aag.json", file_stem(&d.object)), pretty(d)?));
        }
        files.push(("summary.json".to_string(), pretty(&summary)?));
        Ok((docs, per_site, summary, files))
    });
    let (docs, per_site, summary, files) = lift(py, work)?;
    make_build(py, docs, per_site, summary, files)
}

fn make_build(
    py: Python<'_>,
    docs: Vec<AagDocument>,
    per_site: Vec<Vec<Option<ErrorType>>>,
    summary: SummaryDocument,
    files: Vec<(String, String)>,
) -> PyResult<PyBuild> {
    let mut objects = Vec::with_capacity(docs.len());
    let mut names = BTreeMap::new();
    for (i, (d, p)) in docs.into_iter().zip(per_site).enumerate() {
        names.insert(d.object.clone(), i);
        objects.push(Py::new(py, lift(py, PyAag::from_document(d, Some(p)))?)?);
    }
    Ok(PyBuild {
        objects,
        summary,
        names,
        files,
    })
}

/// Builds one object on the geodesic sphere's documents (for the sphere
/// experiment): the AAG document of a one-object model base.
pub fn one_document(
    mb: &ModelBase,
    out: &aag::aag::BuildOutput,
    demerit: &DemeritConfig,
) -> (AagDocument, Vec<Option<ErrorType>>) {
    let (mut docs, _) = documents(mb, out, demerit);
    let per = out
        .objects
        .first()
        .map(|o| o.census.per_site.clone())
        .unwrap_or_default();
    let doc = docs.swap_remove(0);
    (doc, per)
}

/// Parses an AAG document (`aag/1` or `aag/2`) and checks it.
fn parse_checked(text: &str) -> Checked<AagDocument> {
    let doc = parse_aag_document(text).map_err(|r| Failure::bad("(document)", r))?;
    check_document(&doc)?;
    Ok(doc)
}

/// Reads an AAG file (what `aag build` writes); errors name the file.
#[pyfunction]
pub fn read_aag(py: Python<'_>, path: PathBuf) -> PyResult<PyAag> {
    let r = py.detach(|| {
        let text = aag::io::read_text(&path)?;
        parse_checked(&text).map_err(|f| Failure {
            message: format!("{}: {}", path.display(), f.message),
            ..f
        })
    });
    let doc = lift(py, r)?;
    Ok(PyAag {
        doc: Arc::new(doc),
        per_site: None,
    })
}

/// Parses an AAG document from text.
#[pyfunction]
pub fn loads_aag(py: Python<'_>, text: &str) -> PyResult<PyAag> {
    let doc = lift(py, parse_checked(text))?;
    Ok(PyAag {
        doc: Arc::new(doc),
        per_site: None,
    })
}

/// The builder's defaults on the circle (`BuilderConfig::default()`), as
/// a dict.
#[pyfunction]
pub fn builder_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    to_python(py, &BuilderConfig::default())
}

/// The 3-DOF builder's defaults (`sphere_defaults()`: Ω_min = 2, Ω_p = 6,
/// N_min = 6, valid classes anchor), as a dict.
#[pyfunction]
pub fn sphere_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    to_python(py, &aag::aag::sphere::sphere_defaults())
}

/// The η constants' defaults, as a dict.
#[pyfunction]
pub fn demerit_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    to_python(py, &DemeritConfig::default())
}

/// The file stem `aag build` gives an object's AAG file.
#[pyfunction]
pub fn object_file_stem(object: &str) -> String {
    file_stem(object)
}
