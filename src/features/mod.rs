//! Image → feature vector: the feature detectors (lines, circles, regions)
//! and the tolerances they share with the renderer's ground truth.

pub mod config;
