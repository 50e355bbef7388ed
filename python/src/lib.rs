//! Python bindings of `aag` (issue #18): the library's stages over NumPy
//! arrays, in the library's terms. The Python layer (`python/aag/`)
//! re-exports these and adds the exception classes; the stubs are
//! `python/aag/_aag.pyi`.
//!
//! Nothing here reimplements a pipeline: each function checks its
//! arguments (dtype, shape, range, naming the argument), copies them out
//! of Python, releases the GIL and calls the library.

mod baseline;
mod build;
mod convert;
mod errors;
mod extract;
mod progress;
mod raw;
mod sphere;
mod synth;

use pyo3::prelude::*;

/// The native module `aag._aag`.
#[pymodule]
fn _aag(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<raw::PyRaw>()?;
    m.add_class::<build::PyAag>()?;
    m.add_class::<build::PyBuild>()?;
    m.add_class::<synth::PyRendered>()?;
    m.add_class::<sphere::PySphere>()?;
    m.add_class::<sphere::PySphereRun>()?;
    m.add_function(wrap_pyfunction!(raw::read_labels, m)?)?;
    m.add_function(wrap_pyfunction!(raw::loads_labels, m)?)?;
    m.add_function(wrap_pyfunction!(raw::read_model_base, m)?)?;
    m.add_function(wrap_pyfunction!(build::build, m)?)?;
    m.add_function(wrap_pyfunction!(build::read_aag, m)?)?;
    m.add_function(wrap_pyfunction!(build::loads_aag, m)?)?;
    m.add_function(wrap_pyfunction!(build::builder_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(build::sphere_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(build::demerit_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(build::object_file_stem, m)?)?;
    m.add_function(wrap_pyfunction!(extract::extract_image, m)?)?;
    m.add_function(wrap_pyfunction!(extract::extract_images, m)?)?;
    m.add_function(wrap_pyfunction!(extract::read_image, m)?)?;
    m.add_function(wrap_pyfunction!(extract::extract_folder, m)?)?;
    m.add_function(wrap_pyfunction!(synth::render, m)?)?;
    m.add_function(wrap_pyfunction!(synth::builtin_objects, m)?)?;
    m.add_function(wrap_pyfunction!(sphere::sphere_features, m)?)?;
    m.add_function(wrap_pyfunction!(sphere::sphere, m)?)?;
    m.add_function(wrap_pyfunction!(baseline::mode_filter, m)?)?;
    m.add_function(wrap_pyfunction!(baseline::potts_circle, m)?)?;
    m.add_function(wrap_pyfunction!(baseline::potts_sphere, m)?)?;
    m.add_function(wrap_pyfunction!(baseline::site_accuracy, m)?)?;
    m.add_function(wrap_pyfunction!(baseline::boundary_f1, m)?)?;
    Ok(())
}
