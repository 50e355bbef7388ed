//! # aag — approximate aspect graphs from noisy feature detectors
//!
//! An implementation of Dutta Roy, Chaudhury and Banerjee, "Aspect graph
//! construction with noisy feature detectors". Raw aspect data (the
//! class-candidate observed at each site of a viewing space) goes through the
//! three-phase AAG builder with its ASSOC_TABLE; the result is measured with
//! the paper's metrics and error census.
//!
//! Stages are plain functions over plain data with a config struct; only
//! [`io`] (and the CLI) touch the file system. See `ARCHITECTURE.md`.

#![warn(missing_docs)]

pub mod aag;
pub mod baseline;
pub mod cad;
pub mod error;
pub mod experiment;
pub mod features;
pub mod io;
pub mod labels;
pub mod metrics;
pub mod paper;
pub mod progress;
pub mod recognize;
pub mod report;
pub mod sim;
pub mod synth;
pub mod viewspace;

pub use error::{Error, LabelsError, Result};
pub use labels::{ClassCandidate, FeatureScale, FeatureVector, ModelBase, RawAspectData, Topology};
