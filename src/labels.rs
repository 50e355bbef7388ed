//! Raw aspect data: feature vectors (class-candidates) at the sites of a
//! viewing space, for one object and for a model base (paper, Section II).
//!
//! The JSON "labels" document (DESIGN §3) is parsed and validated here, from
//! text: no file system access. [`crate::io`] adds the file name to errors.
//!
//! A class-candidate *is* its feature vector: two sites share a
//! class-candidate iff their vectors are equal. The distance `d(a, b)` of
//! Section III is the Euclidean distance of the vectors after dividing each
//! feature by its range over the model base's raw data ([`FeatureScale`]).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::LabelsError;

/// One feature value: a count (lines, circles, regions, corners, faces).
pub type Feature = u32;

/// A feature vector, e.g. ⟨h v c⟩. Ordered lexicographically, which gives the
/// class-candidates of a model base a stable, data-independent numbering.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct FeatureVector(pub Vec<Feature>);

/// A class-candidate (Section II): a class as observed in raw aspect data.
/// It is identified with its feature vector.
pub type ClassCandidate = FeatureVector;

impl FeatureVector {
    /// The features as a slice.
    pub fn as_slice(&self) -> &[Feature] {
        &self.0
    }

    /// Number of features.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True for the empty vector.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl From<Vec<Feature>> for FeatureVector {
    fn from(v: Vec<Feature>) -> Self {
        FeatureVector(v)
    }
}

impl std::fmt::Display for FeatureVector {
    /// `⟨3 2 0⟩`, as the paper writes class-candidates.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "⟨")?;
        for (i, x) in self.0.iter().enumerate() {
            if i > 0 {
                write!(f, " ")?;
            }
            write!(f, "{x}")?;
        }
        write!(f, "⟩")
    }
}

/// The tessellated viewing space whose sites the data is given at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Topology {
    /// 1-DOF: `sites` positions on a circle (a turntable of `sites` steps).
    Circle {
        /// Number of sites G.
        sites: usize,
    },
    /// 3-DOF: the class-I geodesic subdivision of the icosahedron at
    /// frequency Q, with 10Q²+2 sites.
    Geodesic {
        /// Frequency of geodesic division Q.
        frequency: usize,
    },
}

impl Topology {
    /// The number of sites G of this viewing space (10·Q²+2 on the
    /// sphere), or `None` when it does not fit in a `usize`.
    pub fn checked_site_count(&self) -> Option<usize> {
        match *self {
            Topology::Circle { sites } => Some(sites),
            Topology::Geodesic { frequency } => frequency
                .checked_mul(frequency)
                .and_then(|q2| q2.checked_mul(10))
                .and_then(|n| n.checked_add(2)),
        }
    }

    /// The number of sites G of this viewing space; an error naming the
    /// field `frequency` (the paper's Q) when 10·Q²+2 does not fit in a
    /// `usize`.
    pub fn site_count(&self) -> Result<usize, crate::Error> {
        self.checked_site_count()
            .ok_or_else(|| crate::Error::Config {
                name: "frequency",
                reason: "the frequency Q is too large: 10·Q²+2 sites do not fit in a machine word"
                    .into(),
            })
    }
}

impl std::fmt::Display for Topology {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Topology::Circle { sites } => write!(f, "circle of {sites} sites"),
            Topology::Geodesic { frequency } => {
                write!(f, "geodesic sphere of frequency {frequency} (")?;
                match self.checked_site_count() {
                    Some(n) => write!(f, "{n} sites)"),
                    None => write!(f, "more sites than fit in a machine word)"),
                }
            }
        }
    }
}

/// Raw aspect data of one object: the class-candidate observed at each site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RawAspectData {
    /// Object name, unique within a model base.
    pub object: String,
    /// Feature names, e.g. `["h", "v", "c"]`.
    pub features: Vec<String>,
    /// The viewing space.
    pub topology: Topology,
    /// The observed feature vector at each site; `None` for a missing view.
    pub sites: Vec<Option<FeatureVector>>,
    /// The true feature vector at each site, when known (synthetic data).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<Vec<FeatureVector>>,
    /// Unit view direction of each site (3-DOF data), for checking.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub directions: Option<Vec<[f64; 3]>>,
    /// Where the data came from (images, extractor settings): kept as is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Value>,
}

impl RawAspectData {
    /// Number of sites.
    pub fn len(&self) -> usize {
        self.sites.len()
    }

    /// True when there are no sites.
    pub fn is_empty(&self) -> bool {
        self.sites.is_empty()
    }

    /// Number of `null` (missing) sites.
    pub fn missing(&self) -> usize {
        self.sites.iter().filter(|s| s.is_none()).count()
    }

    /// Checks the invariants that parsing also checks, for data built in
    /// code: vector lengths, site count against topology, at least one
    /// observed site, truth and directions of the right length.
    pub fn validate(&self) -> Result<(), LabelsError> {
        validate_object(self, "")
    }

    /// Serialises to JSON (the labels format): one field a line, one site
    /// a line.
    pub fn to_json(&self) -> String {
        // Serialising plain data with string keys cannot fail.
        let v = serde_json::to_value(self).unwrap_or(Value::Null);
        compact_lines(&v)
    }
}

/// JSON with each top-level field on a line and each element of a
/// top-level array on a line of its own.
pub fn compact_lines(v: &Value) -> String {
    let Some(map) = v.as_object() else {
        return v.to_string();
    };
    let mut out = String::from("{\n");
    for (i, (k, val)) in map.iter().enumerate() {
        out.push_str(&format!("  {}: ", Value::String(k.clone())));
        match val {
            Value::Array(items) if items.iter().any(|x| x.is_array() || x.is_null()) => {
                out.push_str("[\n");
                for (j, it) in items.iter().enumerate() {
                    out.push_str("    ");
                    out.push_str(&it.to_string());
                    out.push_str(if j + 1 < items.len() { ",\n" } else { "\n" });
                }
                out.push_str("  ]");
            }
            other => out.push_str(&other.to_string()),
        }
        out.push_str(if i + 1 < map.len() { ",\n" } else { "\n" });
    }
    out.push_str("}\n");
    out
}

/// A model base: objects sharing one feature list (Section II: 𝒜 and 𝒞 are
/// taken over a model base; distances are normalised over it).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelBase {
    /// The shared feature names.
    pub features: Vec<String>,
    /// The objects, in the order given.
    pub objects: Vec<RawAspectData>,
}

impl ModelBase {
    /// Groups objects into a model base: at least one object, one feature
    /// list, unique names, each object valid.
    pub fn new(objects: Vec<RawAspectData>) -> Result<Self, LabelsError> {
        let first = objects
            .first()
            .ok_or_else(|| LabelsError::new("objects", "a model base needs at least one object"))?;
        let features = first.features.clone();
        let mut names = std::collections::BTreeSet::new();
        for (i, o) in objects.iter().enumerate() {
            let at = format!("objects[{i}]");
            validate_object(o, &at)?;
            if o.features != features {
                return Err(LabelsError::new(
                    format!("{at}.features"),
                    format!(
                        "object `{}` has features {:?} but `{}` has {:?}: a model base shares one feature list",
                        o.object, o.features, first.object, features
                    ),
                ));
            }
            if !names.insert(o.object.as_str()) {
                return Err(LabelsError::new(
                    format!("{at}.object"),
                    format!("object name `{}` appears twice", o.object),
                ));
            }
        }
        Ok(ModelBase { features, objects })
    }

    /// The per-feature normalisation of the model base's raw data.
    pub fn scale(&self) -> FeatureScale {
        FeatureScale::from_data(
            self.features.len(),
            self.objects.iter().flat_map(|o| o.sites.iter().flatten()),
        )
    }

    /// Total number of sites over all objects.
    pub fn total_sites(&self) -> usize {
        self.objects.iter().map(|o| o.len()).sum()
    }
}

/// Per-feature ranges of a model base's raw data, which normalise the
/// distance `d(a, b)` between class-candidates (Section III).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeatureScale {
    /// Range (max − min) of each feature over the raw data, at least 1.
    pub ranges: Vec<f64>,
}

impl FeatureScale {
    /// The ranges of `n` features over `vectors`; a feature that never
    /// varies gets range 1.
    pub fn from_data<'a>(n: usize, vectors: impl IntoIterator<Item = &'a FeatureVector>) -> Self {
        let mut lo = vec![Feature::MAX; n];
        let mut hi = vec![0; n];
        for v in vectors {
            for (k, &x) in v.0.iter().enumerate().take(n) {
                lo[k] = lo[k].min(x);
                hi[k] = hi[k].max(x);
            }
        }
        let ranges = lo
            .iter()
            .zip(&hi)
            .map(|(&l, &h)| if h > l { (h - l) as f64 } else { 1.0 })
            .collect();
        FeatureScale { ranges }
    }

    /// Unit ranges (plain Euclidean distance).
    pub fn unit(n: usize) -> Self {
        FeatureScale {
            ranges: vec![1.0; n],
        }
    }

    /// `d(a, b)`: Euclidean distance of the range-normalised vectors.
    pub fn distance(&self, a: &FeatureVector, b: &FeatureVector) -> f64 {
        self.distance_sq(a, b).sqrt()
    }

    /// `d(a, b)²`.
    pub fn distance_sq(&self, a: &FeatureVector, b: &FeatureVector) -> f64 {
        a.0.iter()
            .zip(&b.0)
            .zip(&self.ranges)
            .map(|((&x, &y), r)| {
                let t = (x as f64 - y as f64) / r;
                t * t
            })
            .sum()
    }
}

/// Raw shape of a labels document before validation; sites stay generic
/// JSON values so that errors can name the index of a bad one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObjectDoc {
    object: Value,
    features: Value,
    topology: Value,
    sites: Value,
    #[serde(default)]
    truth: Option<Value>,
    #[serde(default)]
    directions: Option<Value>,
    #[serde(default)]
    source: Option<Value>,
}

/// Parses a labels document: either one object (DESIGN §3) or a model base
/// `{"features": [...], "objects": [ {object}, ... ]}`. Returns the objects.
pub fn parse_labels(text: &str) -> Result<Vec<RawAspectData>, LabelsError> {
    let doc: Value = serde_json::from_str(text)
        .map_err(|e| LabelsError::new("(document)", format!("not valid JSON: {e}")))?;
    let obj = doc
        .as_object()
        .ok_or_else(|| LabelsError::new("(document)", "expected a JSON object"))?;
    if let Some(objects) = obj.get("objects") {
        let list = objects
            .as_array()
            .ok_or_else(|| LabelsError::new("objects", "expected an array of objects"))?;
        if list.is_empty() {
            return Err(LabelsError::new(
                "objects",
                "empty: a model base needs at least one object",
            ));
        }
        let shared = obj.get("features");
        let mut out = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            let at = format!("objects[{i}]");
            let mut item = item.clone();
            if let (Some(f), Some(m)) = (shared, item.as_object_mut()) {
                m.entry("features").or_insert_with(|| f.clone());
            }
            out.push(parse_object(item, &at)?);
        }
        ModelBase::new(out.clone())?;
        Ok(out)
    } else {
        Ok(vec![parse_object(doc, "")?])
    }
}

fn join(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    }
}

fn parse_object(v: Value, at: &str) -> Result<RawAspectData, LabelsError> {
    let doc: RawObjectDoc = serde_json::from_value(v).map_err(|e| {
        LabelsError::new(if at.is_empty() { "(document)" } else { at }, e.to_string())
    })?;
    let object = doc
        .object
        .as_str()
        .filter(|s| !s.trim().is_empty())
        .ok_or_else(|| LabelsError::new(join(at, "object"), "expected a non-empty string"))?
        .to_string();
    let features: Vec<String> = serde_json::from_value(doc.features).map_err(|_| {
        LabelsError::new(join(at, "features"), "expected an array of feature names")
    })?;
    let topology: Topology = serde_json::from_value(doc.topology).map_err(|e| {
        LabelsError::new(
            join(at, "topology"),
            format!("expected {{\"kind\":\"circle\",\"sites\":N}} or {{\"kind\":\"geodesic\",\"frequency\":Q}} ({e})"),
        )
    })?;
    let sites = parse_sites(&doc.sites, &join(at, "sites"), features.len(), true)?
        .into_iter()
        .collect::<Vec<_>>();
    let truth = match doc.truth {
        None | Some(Value::Null) => None,
        Some(t) => Some(
            parse_sites(&t, &join(at, "truth"), features.len(), false)?
                .into_iter()
                .map(|s| s.unwrap_or_default())
                .collect(),
        ),
    };
    let directions = match doc.directions {
        None | Some(Value::Null) => None,
        Some(d) => Some(serde_json::from_value::<Vec<[f64; 3]>>(d).map_err(|e| {
            LabelsError::new(
                join(at, "directions"),
                format!("expected an array of [x, y, z] ({e})"),
            )
        })?),
    };
    let data = RawAspectData {
        object,
        features,
        topology,
        sites,
        truth,
        directions,
        source: doc.source,
    };
    validate_object(&data, at)?;
    Ok(data)
}

/// Parses an array of feature vectors; `null` entries allowed when
/// `allow_null`.
fn parse_sites(
    v: &Value,
    at: &str,
    n: usize,
    allow_null: bool,
) -> Result<Vec<Option<FeatureVector>>, LabelsError> {
    let list = v
        .as_array()
        .ok_or_else(|| LabelsError::new(at, "expected an array of feature vectors"))?;
    let mut out = Vec::with_capacity(list.len());
    for (j, item) in list.iter().enumerate() {
        match item {
            Value::Null if allow_null => out.push(None),
            Value::Null => {
                return Err(LabelsError::new(
                    format!("{at}[{j}]"),
                    "null is not allowed here",
                ))
            }
            Value::Array(xs) => {
                if xs.len() != n {
                    return Err(LabelsError::new(
                        format!("{at}[{j}]"),
                        format!(
                            "has {} features, expected {n} (one per name in `features`)",
                            xs.len()
                        ),
                    ));
                }
                let mut vec = Vec::with_capacity(n);
                for (k, x) in xs.iter().enumerate() {
                    let bad = |why: &str| {
                        LabelsError::new(format!("{at}[{j}][{k}]"), format!("{why}: {x}"))
                    };
                    let num = x
                        .as_number()
                        .ok_or_else(|| bad("expected a non-negative integer"))?;
                    if let Some(u) = num.as_u64() {
                        let f = Feature::try_from(u).map_err(|_| bad("feature too large"))?;
                        vec.push(f);
                    } else if num.as_i64().is_some() {
                        return Err(bad("negative feature"));
                    } else {
                        return Err(bad("non-integer feature"));
                    }
                }
                out.push(Some(FeatureVector(vec)));
            }
            _ => {
                return Err(LabelsError::new(
                    format!("{at}[{j}]"),
                    format!(
                        "expected an array of {n} integers{}, found {item}",
                        if allow_null { " or null" } else { "" }
                    ),
                ))
            }
        }
    }
    Ok(out)
}

fn validate_object(o: &RawAspectData, at: &str) -> Result<(), LabelsError> {
    if o.object.trim().is_empty() {
        return Err(LabelsError::new(
            join(at, "object"),
            "expected a non-empty string",
        ));
    }
    if o.features.is_empty() {
        return Err(LabelsError::new(
            join(at, "features"),
            "empty: at least one feature is needed",
        ));
    }
    for (i, f) in o.features.iter().enumerate() {
        if o.features[..i].contains(f) {
            return Err(LabelsError::new(
                join(at, &format!("features[{i}]")),
                format!("`{f}` is listed twice"),
            ));
        }
    }
    let Some(expected) = o.topology.checked_site_count() else {
        return Err(LabelsError::new(
            join(at, "topology.frequency"),
            "the frequency Q is too large: 10·Q²+2 sites do not fit in a machine word",
        ));
    };
    if expected == 0 {
        return Err(LabelsError::new(
            join(at, "topology"),
            "a viewing space with no sites",
        ));
    }
    if o.sites.is_empty() {
        return Err(LabelsError::new(join(at, "sites"), "empty"));
    }
    if o.sites.len() != expected {
        return Err(LabelsError::new(
            join(at, "sites"),
            format!(
                "has {} sites but the topology is a {}",
                o.sites.len(),
                o.topology
            ),
        ));
    }
    for (j, s) in o.sites.iter().enumerate() {
        if let Some(v) = s {
            if v.len() != o.features.len() {
                return Err(LabelsError::new(
                    format!("{}[{j}]", join(at, "sites")),
                    format!("has {} features, expected {}", v.len(), o.features.len()),
                ));
            }
        }
    }
    if o.sites.iter().all(|s| s.is_none()) {
        return Err(LabelsError::new(
            join(at, "sites"),
            "every site is null: nothing was observed",
        ));
    }
    if let Some(t) = &o.truth {
        if t.len() != o.sites.len() {
            return Err(LabelsError::new(
                join(at, "truth"),
                format!(
                    "has {} entries but there are {} sites",
                    t.len(),
                    o.sites.len()
                ),
            ));
        }
        for (j, v) in t.iter().enumerate() {
            if v.len() != o.features.len() {
                return Err(LabelsError::new(
                    format!("{}[{j}]", join(at, "truth")),
                    format!("has {} features, expected {}", v.len(), o.features.len()),
                ));
            }
        }
    }
    if let Some(d) = &o.directions {
        if d.len() != o.sites.len() {
            return Err(LabelsError::new(
                join(at, "directions"),
                format!(
                    "has {} entries but there are {} sites",
                    d.len(),
                    o.sites.len()
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(sites: &str) -> String {
        format!(
            r#"{{"object":"o","features":["h","v"],"topology":{{"kind":"circle","sites":3}},"sites":{sites}}}"#
        )
    }

    #[test]
    fn parses_one_object_with_null_site() {
        let objs = parse_labels(&doc("[[1,2],null,[0,0]]")).unwrap();
        assert_eq!(objs.len(), 1);
        assert_eq!(objs[0].sites[0], Some(FeatureVector(vec![1, 2])));
        assert_eq!(objs[0].missing(), 1);
    }

    #[test]
    fn rejects_bad_vectors_with_index() {
        let e = parse_labels(&doc("[[1,2],[1],[0,0]]")).unwrap_err();
        assert_eq!(e.field, "sites[1]");
        let e = parse_labels(&doc("[[1,2],[1,-3],[0,0]]")).unwrap_err();
        assert_eq!(e.field, "sites[1][1]");
        assert!(e.reason.contains("negative"), "{e}");
        let e = parse_labels(&doc("[[1,2],[1,2.5],[0,0]]")).unwrap_err();
        assert!(e.reason.contains("non-integer"), "{e}");
        let e = parse_labels(&doc("[[1,2],[1,2]]")).unwrap_err();
        assert_eq!(e.field, "sites");
        assert!(e.reason.contains("has 2 sites"), "{e}");
        let e = parse_labels(&doc("[null,null,null]")).unwrap_err();
        assert!(e.reason.contains("null"), "{e}");
        let e = parse_labels(&doc("[]")).unwrap_err();
        assert_eq!(e.field, "sites");
    }

    #[test]
    fn model_base_rejects_mixed_features() {
        let text = r#"{"objects":[
          {"object":"a","features":["h","v"],"topology":{"kind":"circle","sites":1},"sites":[[1,1]]},
          {"object":"b","features":["h","r"],"topology":{"kind":"circle","sites":1},"sites":[[1,1]]}]}"#;
        let e = parse_labels(text).unwrap_err();
        assert_eq!(e.field, "objects[1].features");
    }

    #[test]
    fn distance_is_range_normalised() {
        let a = FeatureVector(vec![0, 0]);
        let b = FeatureVector(vec![4, 1]);
        let s = FeatureScale::from_data(2, [&a, &b]);
        assert_eq!(s.ranges, vec![4.0, 1.0]);
        assert!((s.distance(&a, &b) - 2f64.sqrt()).abs() < 1e-12);
        // A constant feature gets range 1.
        let s = FeatureScale::from_data(2, [&a, &a]);
        assert_eq!(s.ranges, vec![1.0, 1.0]);
    }

    #[test]
    fn to_json_round_trips() {
        let mut o = parse_labels(&doc("[[1,2],null,[0,0]]")).unwrap().remove(0);
        o.truth = Some(vec![FeatureVector(vec![1, 2]); 3]);
        let text = o.to_json();
        assert!(text.contains("\n    [1,2],\n    null,\n"), "{text}");
        assert_eq!(parse_labels(&text).unwrap(), vec![o]);
    }

    #[test]
    fn geodesic_site_count() {
        assert_eq!(
            Topology::Geodesic { frequency: 14 }.site_count().unwrap(),
            1962
        );
    }

    #[test]
    fn a_frequency_whose_site_count_overflows_is_refused() {
        // Q = 2^32: 10·Q² + 2 does not fit in 64 bits.
        let huge = Topology::Geodesic { frequency: 1 << 32 };
        assert_eq!(huge.checked_site_count(), None);
        let e = huge.site_count().unwrap_err();
        assert!(
            matches!(
                e,
                crate::Error::Config {
                    name: "frequency",
                    ..
                }
            ),
            "{e}"
        );
        assert!(huge.to_string().contains("more sites than fit"), "{huge}");
        // A large Q that fits is still counted.
        let q = 1usize << 30;
        assert_eq!(
            Topology::Geodesic { frequency: q }.checked_site_count(),
            Some(10 * q * q + 2)
        );
        let text = r#"{"object":"a","features":["h"],"topology":{"kind":"geodesic","frequency":4294967296},"sites":[[1]]}"#;
        let e = parse_labels(text).unwrap_err();
        assert_eq!(e.field, "topology.frequency");
        assert!(e.reason.contains("too large"), "{e}");
    }
}
