//! One integration-test binary, a module per area.

mod builder;
mod census;
mod cli;
mod cone;
mod features;
mod helpers;
mod mesh;
mod mitsuba;
mod perspective;
mod recognize;
mod reliability;
mod report;
mod scene;
mod shard;
mod sphere;
mod synth;
mod tables;
mod worksize;
