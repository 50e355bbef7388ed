//! The memory traffic of one 1-DOF build on the input of
//! `benches/builder.rs` (issue #16: why the per-site cost grew with the
//! sites): bytes and blocks allocated per `build_model_base` call, the
//! peak of live bytes during it, and the minor page faults it takes.
//!
//! cargo run --release --example build_memory -- SITES [CALLS]
//!
//! Runs CALLS builds (default 3) after one warm-up build and prints the
//! figures of the last one: `/usr/bin/time -v` counts the whole process
//! (the simulator included), this counts one call. The counting allocator
//! is a few lines over the system allocator (no crate counts allocations
//! per call without a global allocator of its own).
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use aag::aag::build_model_base;

#[path = "../benches/common/builder_input.rs"]
mod input;

struct Counting;

static BYTES: AtomicUsize = AtomicUsize::new(0);
static BLOCKS: AtomicUsize = AtomicUsize::new(0);
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call forwards to the system allocator unchanged; the
// counters are plain atomics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        BYTES.fetch_add(l.size(), Relaxed);
        BLOCKS.fetch_add(1, Relaxed);
        let live = LIVE.fetch_add(l.size(), Relaxed) + l.size();
        PEAK.fetch_max(live, Relaxed);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Relaxed);
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        BYTES.fetch_add(new, Relaxed);
        BLOCKS.fetch_add(1, Relaxed);
        let live = LIVE.fetch_add(new, Relaxed) + new;
        PEAK.fetch_max(live, Relaxed);
        LIVE.fetch_sub(l.size(), Relaxed);
        System.realloc(p, l, new)
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Minor page faults of this process so far (field 10 of /proc/self/stat;
/// 0 where there is no /proc).
fn minor_faults() -> i64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // The command name (field 2) is parenthesised and may hold spaces.
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    rest.split_whitespace()
        .nth(7)
        .and_then(|f| f.parse().ok())
        .unwrap_or(0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sites: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let calls: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    // The input and parameters of benches/builder.rs.
    let mb = input::data(sites);
    let cfg = input::config();
    let mut kept = build_model_base(&mb, &cfg).expect("builds");
    for _ in 0..calls {
        drop(kept);
        let (b0, n0, f0) = (BYTES.load(Relaxed), BLOCKS.load(Relaxed), minor_faults());
        let live0 = LIVE.load(Relaxed);
        PEAK.store(live0, Relaxed);
        let t = std::time::Instant::now();
        kept = build_model_base(&mb, &cfg).expect("builds");
        let ms = t.elapsed().as_secs_f64() * 1e3;
        println!(
            "sites {sites}: {:.1} MB in {} blocks allocated, peak {:.1} MB live above the input, \
             {} minor faults, {ms:.1} ms",
            (BYTES.load(Relaxed) - b0) as f64 / 1e6,
            BLOCKS.load(Relaxed) - n0,
            (PEAK.load(Relaxed) - live0) as f64 / 1e6,
            minor_faults() - f0,
        );
    }
}
