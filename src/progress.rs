//! Progress of a long library pipeline, reported through a callback.
//!
//! The library never draws anything: a pipeline (folder extraction, the
//! model-base runs, Table III) takes a `&dyn Progress` and calls
//! [`Progress::start`] when it knows how much work a stage holds and
//! [`Progress::tick`] once per unit done (an image, a view, a data set, a
//! noise level). The CLI draws a bar from these calls; any `Fn() + Sync`
//! closure is a `Progress` that counts ticks only, and [`Silent`] reports
//! nothing. Calls may come from several threads at once.

/// A receiver of progress reports (see the module documentation).
pub trait Progress: Sync {
    /// A stage of `total` units described by `what` (an object's name, a
    /// run's label) starts; the count starts again from zero. The default
    /// ignores it.
    fn start(&self, what: &str, total: u64) {
        let _ = (what, total);
    }
    /// One more unit is done.
    fn tick(&self);
}

impl<F: Fn() + Sync> Progress for F {
    fn tick(&self) {
        self()
    }
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn tick(&self) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    #[test]
    fn a_closure_counts_ticks_and_ignores_starts() {
        let n = AtomicU64::new(0);
        let f = || {
            n.fetch_add(1, Ordering::Relaxed);
        };
        let p: &dyn Progress = &f;
        p.start("x", 10);
        p.tick();
        p.tick();
        assert_eq!(n.load(Ordering::Relaxed), 2);
        Silent.tick();
    }
}
