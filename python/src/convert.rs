//! NumPy and JSON at the boundary: every array is checked for dtype and
//! shape here, with an `AagValueError` naming the argument, before any
//! work starts; results become NumPy arrays and plain Python objects.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::errors::Failure;

/// An `AagValueError` at `field`.
pub fn bad(py: Python<'_>, field: &str, reason: impl std::fmt::Display) -> PyErr {
    Failure::bad(field, reason).into_pyerr(py)
}

/// What an argument is, as NumPy sees it.
struct Described<'py> {
    array: Bound<'py, PyAny>,
    kind: String,
    dtype: String,
    itemsize: usize,
    shape: Vec<usize>,
}

fn describe<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, field: &str) -> PyResult<Described<'py>> {
    let np = py.import("numpy")?;
    let array = np
        .call_method1("asarray", (x,))
        .map_err(|e| bad(py, field, format!("cannot be read as a NumPy array: {e}")))?;
    let dtype = array.getattr("dtype")?;
    Ok(Described {
        kind: dtype.getattr("kind")?.extract()?,
        dtype: dtype.str()?.to_cow()?.into_owned(),
        itemsize: dtype.getattr("itemsize")?.extract()?,
        shape: array.getattr("shape")?.extract()?,
        array,
    })
}

fn shape_text(shape: &[usize]) -> String {
    let inner: Vec<String> = shape.iter().map(|s| s.to_string()).collect();
    if inner.len() == 1 {
        format!("({},)", inner[0])
    } else {
        format!("({})", inner.join(", "))
    }
}

fn contiguous<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    dtype: &str,
) -> PyResult<Vec<T>> {
    let np = py.import("numpy")?;
    let c = np.call_method1("ascontiguousarray", (a, dtype))?;
    let arr = c.cast::<PyArrayDyn<T>>()?.readonly();
    Ok(read_all(&arr))
}

fn read_all<T: numpy::Element + Copy>(arr: &PyReadonlyArrayDyn<'_, T>) -> Vec<T> {
    match arr.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => arr.as_array().iter().copied().collect(),
    }
}

/// An integer array of `ndim` dimensions (any signed or unsigned dtype),
/// as its shape and int64 values in row-major order; values above
/// `i64::MAX` read as `i64::MAX` (out of every range the library takes).
pub fn int_array(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
    ndim: usize,
    what: &str,
) -> PyResult<(Vec<usize>, Vec<i64>)> {
    let d = describe(py, x, field)?;
    if d.kind != "i" && d.kind != "u" {
        return Err(bad(
            py,
            field,
            format!(
                "dtype {} is not an integer type ({what} are integers; convert with .astype(np.int64))",
                d.dtype
            ),
        ));
    }
    if d.shape.len() != ndim {
        return Err(bad(
            py,
            field,
            format!(
                "shape {} has {} dimension(s), expected {ndim}: {what}",
                shape_text(&d.shape),
                d.shape.len()
            ),
        ));
    }
    let values = if d.kind == "u" {
        contiguous::<u64>(py, &d.array, "uint64")?
            .into_iter()
            .map(|v| i64::try_from(v).unwrap_or(i64::MAX))
            .collect()
    } else {
        contiguous::<i64>(py, &d.array, "int64")?
    };
    Ok((d.shape, values))
}

/// A boolean array of `ndim` dimensions.
pub fn bool_array(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
    ndim: usize,
) -> PyResult<(Vec<usize>, Vec<bool>)> {
    let d = describe(py, x, field)?;
    if d.kind != "b" {
        return Err(bad(
            py,
            field,
            format!("dtype {} is not bool (True = missing view)", d.dtype),
        ));
    }
    if d.shape.len() != ndim {
        return Err(bad(
            py,
            field,
            format!(
                "shape {} has {} dimension(s), expected {ndim}",
                shape_text(&d.shape),
                d.shape.len()
            ),
        ));
    }
    Ok((d.shape, contiguous::<bool>(py, &d.array, "bool")?))
}

/// A real array of `ndim` dimensions (integer or float dtype), as float64.
pub fn float_array(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
    ndim: usize,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let d = describe(py, x, field)?;
    if !matches!(d.kind.as_str(), "i" | "u" | "f") {
        return Err(bad(
            py,
            field,
            format!("dtype {} is not a real number type", d.dtype),
        ));
    }
    if d.shape.len() != ndim {
        return Err(bad(
            py,
            field,
            format!(
                "shape {} has {} dimension(s), expected {ndim}",
                shape_text(&d.shape),
                d.shape.len()
            ),
        ));
    }
    let v = contiguous::<f64>(py, &d.array, "float64")?;
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(bad(py, &format!("{field}[{i}]"), "not a finite number"));
    }
    Ok((d.shape, v))
}

/// One 8-bit image: grey `(H, W)` or `(H, W, 1)`, colour `(H, W, 3)`, or
/// `(H, W, 4)` whose alpha is dropped. Returns width, height, channels (1
/// or 3) and the pixels row-major.
pub struct Image8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 1 (grey) or 3 (colour).
    pub channels: usize,
    /// Row-major pixels, `channels` bytes each.
    pub pixels: Vec<u8>,
}

/// Reads an 8-bit image array (see [`Image8`]).
pub fn image_array(py: Python<'_>, x: &Bound<'_, PyAny>, field: &str) -> PyResult<Image8> {
    let d = describe(py, x, field)?;
    if d.kind != "u" || d.itemsize != 1 {
        return Err(bad(
            py,
            field,
            format!(
                "dtype {} is not uint8 (8-bit images as cv2.imread and skimage.io.imread return them; \
                 a float image in 0..1 converts with (img * 255).round().astype(np.uint8))",
                d.dtype
            ),
        ));
    }
    let channels = match d.shape.as_slice() {
        [_, _] => 1,
        [_, _, c @ (1 | 3 | 4)] => *c,
        _ => {
            return Err(bad(
                py,
                field,
                format!(
                "shape {} is not (H, W) grey or (H, W, 3) colour (also (H, W, 1) and (H, W, 4))",
                shape_text(&d.shape)
            ),
            ))
        }
    };
    let (h, w) = (d.shape[0], d.shape[1]);
    let (Ok(width), Ok(height)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(bad(py, field, "image too large"));
    };
    let raw = contiguous::<u8>(py, &d.array, "uint8")?;
    let pixels = match channels {
        4 => raw
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
        _ => raw,
    };
    Ok(Image8 {
        width,
        height,
        channels: if channels == 1 { 1 } else { 3 },
        pixels,
    })
}

/// A 2-D array (int64, uint64 or float64 in NumPy, after `T`) from
/// row-major values.
pub fn matrix<'py, T: numpy::Element>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<T>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, data)
        .reshape([rows, cols])?
        .into_any())
}

/// Serialisable data as plain Python objects (through JSON: dicts, lists,
/// numbers, strings, None).
pub fn to_python<'py>(py: Python<'py>, v: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v)
        .map_err(|e| Failure {
            bad_input: false,
            field: None,
            message: format!("serialising: {e}"),
        })
        .map_err(|f| f.into_pyerr(py))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python dict (or None → the default) as a config struct; unknown keys
/// are refused naming the key and listing the known ones.
pub fn config_from<T: DeserializeOwned + Serialize + Default>(
    py: Python<'_>,
    x: Option<&Bound<'_, PyAny>>,
    field: &str,
    extra_keys: &[&str],
) -> PyResult<T> {
    let Some(x) = x.filter(|x| !x.is_none()) else {
        return Ok(T::default());
    };
    let Ok(dict) = x.cast::<PyDict>() else {
        return Err(bad(py, field, "must be a dict (or None for the defaults)"));
    };
    let known = serde_json::to_value(T::default()).unwrap_or_default();
    let mut names: Vec<String> = known
        .as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    names.extend(extra_keys.iter().map(|s| s.to_string()));
    for k in dict.keys() {
        let k: String = k
            .extract()
            .map_err(|_| bad(py, field, "keys must be strings"))?;
        if !names.contains(&k) {
            return Err(bad(
                py,
                &format!("{field}.{k}"),
                format!("unknown parameter; known: {}", names.join(", ")),
            ));
        }
    }
    let text: String = py
        .import("json")?
        .call_method1("dumps", (dict,))
        .map_err(|e| bad(py, field, format!("not JSON data: {e}")))?
        .extract()?;
    let given: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(py, field, format!("not JSON data: {e}")))?;
    // The given keys over the defaults' own values (not over serde's
    // per-field defaults, which may differ from `T::default()`): `{}` and
    // `None` give the same configuration.
    let over_defaults = |pairs: &mut dyn Iterator<Item = (&String, &serde_json::Value)>| {
        let mut one = known.clone();
        for (k, v) in pairs {
            overlay(&mut one, k, v);
        }
        serde_json::from_value::<T>(one)
    };
    let Some(pairs) = given.as_object() else {
        return Err(bad(py, field, "must be a dict (or None for the defaults)"));
    };
    over_defaults(&mut pairs.iter()).map_err(|e| {
        // Name the key whose value is refused: the first one that alone,
        // over the defaults, does not parse.
        let culprit = pairs
            .iter()
            .find(|&(k, v)| over_defaults(&mut std::iter::once((k, v))).is_err())
            .map(|(k, _)| k.clone());
        match culprit {
            Some(k) => bad(py, &format!("{field}.{k}"), e),
            None => bad(py, field, e),
        }
    })
}

/// Sets `base[key]` to `value`, merging nested objects key by key, so a
/// nested dict given in part keeps the defaults of the keys it leaves out.
fn overlay(base: &mut serde_json::Value, key: &str, value: &serde_json::Value) {
    let Some(o) = base.as_object_mut() else {
        return;
    };
    match (o.get_mut(key), value.as_object()) {
        (Some(inner @ serde_json::Value::Object(_)), Some(given)) => {
            for (k, v) in given {
                overlay(inner, k, v);
            }
        }
        _ => {
            o.insert(key.to_owned(), value.clone());
        }
    }
}

/// A Python dict as a JSON object (through `json.dumps`).
pub fn dict_json(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    field: &str,
) -> PyResult<serde_json::Map<String, serde_json::Value>> {
    let Ok(dict) = x.cast::<PyDict>() else {
        return Err(bad(py, field, "must be a dict"));
    };
    let text: String = py
        .import("json")?
        .call_method1("dumps", (dict,))
        .map_err(|e| bad(py, field, format!("not JSON data: {e}")))?
        .extract()?;
    match serde_json::from_str(&text) {
        Ok(serde_json::Value::Object(m)) => Ok(m),
        _ => Err(bad(py, field, "must be a dict with string keys")),
    }
}

/// An integer argument within `lo..=hi` (taken as i64 so that a negative
/// value is an `AagValueError` naming it, not an `OverflowError`).
pub fn in_range(py: Python<'_>, name: &str, v: i64, lo: i64, hi: i64) -> PyResult<u64> {
    if v < lo || v > hi {
        return Err(bad(py, name, format!("{v} is outside {lo}..={hi}")));
    }
    Ok(v as u64)
}

/// A seed: any integer in 0..=2⁶⁴−1 (a negative one is refused by name).
pub fn seed_arg(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<u64> {
    v.extract::<u64>()
        .map_err(|_| bad(py, name, "must be an integer in 0..=2^64-1"))
}

/// A region of interest `(x, y, width, height)` in pixels.
pub fn roi_arg(
    py: Python<'_>,
    roi: Option<(i64, i64, i64, i64)>,
) -> PyResult<Option<(u32, u32, u32, u32)>> {
    let Some((x, y, w, h)) = roi else {
        return Ok(None);
    };
    let m = u32::MAX as i64;
    Ok(Some((
        in_range(py, "roi", x, 0, m)? as u32,
        in_range(py, "roi", y, 0, m)? as u32,
        in_range(py, "roi", w, 1, m)? as u32,
        in_range(py, "roi", h, 1, m)? as u32,
    )))
}
