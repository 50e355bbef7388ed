//! The report's input: plain, serde-(de)serialisable views of a model base
//! and its objects. The report draws only from these types, so it does not
//! depend on the AAG builder's internals; a small adapter turns the builder's
//! output into a [`ModelBaseView`] (the `report-input.json` of a run folder).
//!
//! [`ModelBaseView::validate`] checks every index and length, so the drawing
//! code can index without further checks and no input can make it panic.

use serde::{Deserialize, Serialize};

use crate::error::LabelsError;
use crate::labels::FeatureVector;

/// Largest row or column of a spherical-array layout (Q = 14 needs 28 × 77;
/// the limit keeps the picture's size bounded).
pub const MAX_LAYOUT: usize = 2000;

/// One aspect of an AAG (a node of the aspect graph).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AspectView {
    /// The aspect's id (unique within the object).
    pub id: usize,
    /// Index of the aspect's class in [`AssocView::classes`].
    pub class_index: usize,
    /// First site of the aspect (1-DOF; on the sphere: any site of it).
    pub start: usize,
    /// Extent θ (1-DOF: consecutive sites from `start`, wrapping around the
    /// circle; 3-DOF: ω, the number of sites).
    pub extent: usize,
    /// Neighbouring aspects as (index into [`ObjectView::aspects`], link
    /// weight W).
    #[serde(default)]
    pub neighbours: Vec<(usize, f64)>,
}

/// The ASSOC_TABLE of one object (Section III-B.1).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AssocView {
    /// The class-candidates the table is indexed by.
    pub classes: Vec<FeatureVector>,
    /// `counts[observed][actual]`: how often class `actual` was observed as
    /// class `observed` (N_C × N_C).
    pub counts: Vec<Vec<f64>>,
}

/// The 3-DOF spherical array of one object (Fig. 16).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphereView {
    /// Frequency of geodesic division Q.
    pub q: usize,
    /// The class-candidates `raw` and `cleaned` index into.
    pub classes: Vec<FeatureVector>,
    /// Raw class index at each site (`None`: missing view).
    pub raw: Vec<Option<usize>>,
    /// AAG class index at each site.
    pub cleaned: Vec<usize>,
    /// Cell (row, column) of each site in the flattened spherical array.
    pub layout: Vec<(usize, usize)>,
}

/// Everything the report shows about one object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectView {
    /// Object name.
    pub name: String,
    /// Feature names, e.g. `["h", "v", "c"]`.
    pub features: Vec<String>,
    /// Raw aspect data D (`None`: missing site, filled by the builder).
    pub raw: Vec<Option<FeatureVector>>,
    /// The AAG's label c at each site.
    pub cleaned: Vec<FeatureVector>,
    /// The true label at each site, when known.
    #[serde(default)]
    pub truth: Option<Vec<FeatureVector>>,
    /// The AAG's aspects, in order around the circle.
    #[serde(default)]
    pub aspects: Vec<AspectView>,
    /// The ASSOC_TABLE.
    #[serde(default)]
    pub assoc: AssocView,
    /// Metrics of this object (name, value), shown in that order.
    #[serde(default)]
    pub metrics: Vec<(String, f64)>,
    /// Error census of the raw data (type name, percentage of sites).
    #[serde(default)]
    pub census: Vec<(String, f64)>,
    /// The spherical array, for 3-DOF objects.
    #[serde(default)]
    pub sphere: Option<SphereView>,
    /// Link (relative to the run folder) to the object's JSON, if any.
    #[serde(default)]
    pub json: Option<String>,
    /// Thumbnails of the views, when the raw data came from images.
    #[serde(default)]
    pub views: Option<ViewThumbnails>,
}

/// Small images of an object's views, one per site (PNG bytes; `None`: no
/// view, e.g. an unreadable image). The report embeds them in the object
/// page, so a person can check the aspects by eye.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewThumbnails {
    /// One PNG per site, base64-encoded (so the report input stays text).
    pub png_base64: Vec<Option<String>>,
}

/// Width (pixels) of the view thumbnails `aag run` embeds in the report.
pub const THUMBNAIL_WIDTH: u32 = 96;

impl ViewThumbnails {
    /// A PNG thumbnail of a view, `width` pixels wide (at least 1; the
    /// height keeps the aspect ratio). No file is touched.
    pub fn png_of(img: &image::DynamicImage, width: u32) -> Vec<u8> {
        let width = width.max(1);
        let height =
            ((img.height() as u64 * width as u64) / img.width().max(1) as u64).max(1) as u32;
        let small = img
            .resize_exact(width, height, image::imageops::FilterType::Triangle)
            .to_rgb8();
        let mut out = Vec::new();
        let enc = image::codecs::png::PngEncoder::new(&mut out);
        // Encoding an in-memory RGB buffer of the right size cannot fail.
        let _ = image::ImageEncoder::write_image(
            enc,
            small.as_raw(),
            width,
            height,
            image::ExtendedColorType::Rgb8,
        );
        out
    }

    /// Encodes one thumbnail per site from PNG bytes.
    pub fn from_png(pngs: Vec<Option<Vec<u8>>>) -> Self {
        use base64::Engine;
        let e = base64::engine::general_purpose::STANDARD;
        ViewThumbnails {
            png_base64: pngs.into_iter().map(|p| p.map(|b| e.encode(b))).collect(),
        }
    }
}

/// One row of a summary table (Table I, Table II): a parameter's mean and
/// variance over data sets, with the paper's value when there is one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// Parameter name, e.g. `S(I)`.
    pub name: String,
    /// Mean over the data sets.
    pub mean: f64,
    /// Variance over the data sets.
    pub var: f64,
    /// The paper's mean, when the paper reports one.
    #[serde(default)]
    pub paper: Option<f64>,
}

/// The metrics of one data set (one rendering of the model base): one point
/// of each of the scatter plots of Figs. 12–14.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DataSetPoint {
    /// Input smoothness S(I).
    pub s_in: f64,
    /// Output smoothness S(O).
    pub s_out: f64,
    /// Total model base error E(A).
    pub e: f64,
    /// Number of aspects (mean per object).
    pub aspects: f64,
    /// Demerit coefficient η of the input.
    pub eta_in: f64,
    /// Demerit coefficient η of the output.
    pub eta_out: f64,
    /// O.D.B., percent of sites with a single decision boundary.
    pub odb: f64,
    /// Correctness of the Phase II ASSOC estimates, percent.
    pub correctness: f64,
    /// Error reduction from using ASSOC, percent.
    pub err_redn: f64,
}

/// Everything the report shows about a model base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelBaseView {
    /// Report title, e.g. `Model Base I`.
    pub title: String,
    /// The objects (of the first or only data set).
    pub objects: Vec<ObjectView>,
    /// Table I rows.
    #[serde(default)]
    pub summary_rows: Vec<SummaryRow>,
    /// Table II rows (error types, percent of sites).
    #[serde(default)]
    pub census_rows: Vec<SummaryRow>,
    /// One point per data set, for Figs. 12–14.
    #[serde(default)]
    pub datasets: Vec<DataSetPoint>,
    /// Free-form parameters used (name, value), shown on the index.
    #[serde(default)]
    pub parameters: Vec<(String, String)>,
}

impl ModelBaseView {
    /// Parses a report input document (JSON) and validates it.
    pub fn from_json(text: &str) -> Result<Self, LabelsError> {
        let v: ModelBaseView = serde_json::from_str(text)
            .map_err(|e| LabelsError::new("(document)", format!("not a report input: {e}")))?;
        v.validate()?;
        Ok(v)
    }

    /// Serialises to pretty JSON.
    pub fn to_json(&self) -> String {
        // Plain data with string keys: serialisation cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks lengths, indices and finiteness, naming the field at fault.
    pub fn validate(&self) -> Result<(), LabelsError> {
        let mut names = std::collections::BTreeSet::new();
        for (i, o) in self.objects.iter().enumerate() {
            let at = format!("objects[{i}]");
            o.validate(&at)?;
            if !names.insert(o.name.as_str()) {
                return Err(LabelsError::new(
                    format!("{at}.name"),
                    format!("object name `{}` appears twice", o.name),
                ));
            }
        }
        for (field, rows) in [
            ("summary_rows", &self.summary_rows),
            ("census_rows", &self.census_rows),
        ] {
            for (i, r) in rows.iter().enumerate() {
                if !r.mean.is_finite() || !r.var.is_finite() {
                    return Err(LabelsError::new(
                        format!("{field}[{i}]"),
                        "mean and variance must be finite numbers",
                    ));
                }
            }
        }
        Ok(())
    }
}

impl ObjectView {
    /// Number of sites G.
    pub fn sites(&self) -> usize {
        self.raw.len()
    }

    fn validate(&self, at: &str) -> Result<(), LabelsError> {
        let err = |f: &str, r: String| LabelsError::new(format!("{at}.{f}"), r);
        if self.name.trim().is_empty() {
            return Err(err("name", "expected a non-empty name".into()));
        }
        let g = self.raw.len();
        if g == 0 {
            return Err(err("raw", "no sites".into()));
        }
        let n = self.features.len();
        let check_vec = |f: &str, j: usize, v: &FeatureVector| {
            if v.len() != n {
                Err(err(
                    &format!("{f}[{j}]"),
                    format!("has {} features, expected {n}", v.len()),
                ))
            } else {
                Ok(())
            }
        };
        for (j, v) in self.raw.iter().enumerate() {
            if let Some(v) = v {
                check_vec("raw", j, v)?;
            }
        }
        if self.cleaned.len() != g {
            return Err(err(
                "cleaned",
                format!("has {} sites but raw has {g}", self.cleaned.len()),
            ));
        }
        for (j, v) in self.cleaned.iter().enumerate() {
            check_vec("cleaned", j, v)?;
        }
        if let Some(t) = &self.truth {
            if t.len() != g {
                return Err(err(
                    "truth",
                    format!("has {} sites but raw has {g}", t.len()),
                ));
            }
            for (j, v) in t.iter().enumerate() {
                check_vec("truth", j, v)?;
            }
        }
        let nc = self.assoc.classes.len();
        for (j, v) in self.assoc.classes.iter().enumerate() {
            check_vec("assoc.classes", j, v)?;
        }
        if self.assoc.counts.len() != nc {
            return Err(err(
                "assoc.counts",
                format!("has {} rows, expected {nc}", self.assoc.counts.len()),
            ));
        }
        for (r, row) in self.assoc.counts.iter().enumerate() {
            if row.len() != nc {
                return Err(err(
                    &format!("assoc.counts[{r}]"),
                    format!("has {} entries, expected {nc}", row.len()),
                ));
            }
            if row.iter().any(|x| !x.is_finite() || *x < 0.0) {
                return Err(err(
                    &format!("assoc.counts[{r}]"),
                    "counts must be finite and non-negative".into(),
                ));
            }
        }
        self.validate_views(&err, g)?;
        self.validate_aspects(&err, g, nc)?;
        for (field, list) in [("metrics", &self.metrics), ("census", &self.census)] {
            for (i, (_, v)) in list.iter().enumerate() {
                if !v.is_finite() {
                    return Err(err(&format!("{field}[{i}]"), "not a finite number".into()));
                }
            }
        }
        self.validate_sphere(&err, g)
    }

    /// The thumbnails: one per site, base64 text.
    fn validate_views(
        &self,
        err: &dyn Fn(&str, String) -> LabelsError,
        g: usize,
    ) -> Result<(), LabelsError> {
        if let Some(v) = &self.views {
            if v.png_base64.len() != g {
                return Err(err(
                    "views.png_base64",
                    format!(
                        "has {} thumbnails but raw has {g} sites",
                        v.png_base64.len()
                    ),
                ));
            }
            let ok = |c: u8| c.is_ascii_alphanumeric() || matches!(c, b'+' | b'/' | b'=');
            if let Some(j) = v
                .png_base64
                .iter()
                .position(|t| t.as_ref().is_some_and(|t| !t.bytes().all(ok)))
            {
                return Err(err(
                    &format!("views.png_base64[{j}]"),
                    "is not base64 text".into(),
                ));
            }
        }
        Ok(())
    }

    /// Every aspect's class, sites and links within range.
    fn validate_aspects(
        &self,
        err: &dyn Fn(&str, String) -> LabelsError,
        g: usize,
        nc: usize,
    ) -> Result<(), LabelsError> {
        let na = self.aspects.len();
        for (k, a) in self.aspects.iter().enumerate() {
            let f = format!("aspects[{k}]");
            if a.class_index >= nc {
                return Err(err(
                    &format!("{f}.class_index"),
                    format!("{} but assoc has {nc} classes", a.class_index),
                ));
            }
            if a.start >= g || a.extent == 0 || a.extent > g {
                return Err(err(
                    &f,
                    format!("start {} extent {} do not fit {g} sites", a.start, a.extent),
                ));
            }
            for (m, &(b, w)) in a.neighbours.iter().enumerate() {
                if b >= na || !w.is_finite() {
                    return Err(err(
                        &format!("{f}.neighbours[{m}]"),
                        format!("aspect {b} (of {na}) with weight {w}"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The spherical array: one class index and position per site.
    fn validate_sphere(
        &self,
        err: &dyn Fn(&str, String) -> LabelsError,
        g: usize,
    ) -> Result<(), LabelsError> {
        if let Some(s) = &self.sphere {
            let sc = s.classes.len();
            for (f, len) in [
                ("sphere.raw", s.raw.len()),
                ("sphere.cleaned", s.cleaned.len()),
                ("sphere.layout", s.layout.len()),
            ] {
                if len != g {
                    return Err(err(f, format!("has {len} sites but raw has {g}")));
                }
            }
            let bad = s.raw.iter().flatten().chain(&s.cleaned).any(|&c| c >= sc);
            if bad {
                return Err(err(
                    "sphere",
                    format!("a class index is not below the {sc} classes"),
                ));
            }
            if s.layout
                .iter()
                .any(|&(r, c)| r >= MAX_LAYOUT || c >= MAX_LAYOUT)
            {
                return Err(err(
                    "sphere.layout",
                    format!("a row or column beyond {MAX_LAYOUT}"),
                ));
            }
        }
        Ok(())
    }

    /// The class-candidates drawn on this object's class axis: the sorted
    /// union of the vectors in the raw data, the AAG, the truth and the
    /// ASSOC_TABLE. Sorting gives the data-independent numbering of
    /// [`FeatureVector`]'s order.
    pub fn class_axis(&self) -> Vec<FeatureVector> {
        let mut set: std::collections::BTreeSet<&FeatureVector> = std::collections::BTreeSet::new();
        set.extend(self.raw.iter().flatten());
        set.extend(&self.cleaned);
        if let Some(t) = &self.truth {
            set.extend(t);
        }
        set.extend(&self.assoc.classes);
        set.into_iter().cloned().collect()
    }
}
