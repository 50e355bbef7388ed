//! Optional Python progress callbacks, `progress(done, total)`, as the
//! library's `aag::progress::Progress`. Calls come from worker threads; each
//! takes the GIL for the call. The first exception the callback raises is
//! kept and raised by the binding once the work ends.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use pyo3::prelude::*;

/// A `Progress` that calls a Python callable (or nothing).
pub struct PyProgress<'a> {
    callback: Option<&'a Py<PyAny>>,
    total: AtomicU64,
    done: AtomicU64,
    error: Mutex<Option<PyErr>>,
}

impl<'a> PyProgress<'a> {
    /// Reports to `callback` (None: reports nothing); `total` until a stage
    /// says otherwise.
    pub fn new(callback: Option<&'a Py<PyAny>>, total: u64) -> Self {
        PyProgress {
            callback,
            total: AtomicU64::new(total),
            done: AtomicU64::new(0),
            error: Mutex::new(None),
        }
    }

    /// The callback's first exception, if any.
    pub fn into_error(self) -> Option<PyErr> {
        self.error.into_inner().ok().flatten()
    }
}

impl aag::progress::Progress for PyProgress<'_> {
    fn start(&self, _what: &str, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
    }

    fn tick(&self) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let Some(cb) = self.callback else { return };
        let total = self.total.load(Ordering::Relaxed);
        Python::attach(|py| {
            if let Err(e) = cb.call1(py, (n, total)) {
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert(e);
                }
            }
        });
    }
}
