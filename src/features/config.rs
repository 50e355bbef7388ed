//! The tolerances of the feature detectors, shared by the synthetic
//! renderer's exact ground truth ([`crate::synth::ground_truth`]) and the
//! image feature detectors, so that "an ideal detector" and the real one
//! count the same things.
//!
//! All lengths are in pixels of the image being analysed; the defaults are
//! chosen for the default 320×240 turntable views.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Tolerances of the ⟨h v c r⟩ feature detectors (paper, Section IV-A:
/// number of horizontal lines h, vertical lines v, circles c, and
/// non-background segmented regions r).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectorConfig {
    /// A line counts as horizontal (h) or vertical (v) when its image angle
    /// is within this many degrees of 0° or 90°.
    pub line_angle_tolerance_deg: f64,
    /// Lines shorter than this (pixels, after merging collinear pieces) are
    /// not counted.
    pub min_line_length_px: f64,
    /// Two line pieces are collinear when their directions differ by at most
    /// this many degrees (the angular resolution of the line detector).
    pub line_merge_angle_deg: f64,
    /// ... and each end of one lies within this distance (pixels) of the
    /// other's supporting line (the detector's offset resolution).
    pub line_merge_distance_px: f64,
    /// ... and the gap between them along the line is at most this (pixels).
    pub line_merge_gap_px: f64,
    /// A circular rim counts as a circle (c) when it is seen nearly face-on:
    /// the ratio minor/major axis of its projected ellipse (|cos| of the
    /// angle between rim normal and view direction) is at least this.
    pub circle_min_axis_ratio: f64,
    /// Circles with a projected radius (major semi-axis) below this
    /// (pixels) are not counted.
    pub circle_min_radius_px: f64,
    /// A circle counts only when at least this fraction of its rim is
    /// visible.
    pub circle_min_visible_fraction: f64,
    /// Connected regions smaller than this (pixels) are not counted (r).
    pub min_region_area_px: u32,
    /// Smallest grey-level step (0–255) an ideal detector sees: an edge
    /// counts for h/v only where the surfaces on its two sides differ by at
    /// least this much in the renderer's unshadowed shading, and adjacent
    /// surface patches (or a patch and the turntable top) closer than this
    /// are one region for r. The paper's detectors see contrast, not
    /// geometry; this is how the truth says so (docs/features.md).
    pub min_contrast_grey: f64,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        DetectorConfig {
            line_angle_tolerance_deg: 5.0,
            min_line_length_px: 30.0,
            line_merge_angle_deg: 2.0,
            line_merge_distance_px: 5.0,
            line_merge_gap_px: 4.0,
            circle_min_axis_ratio: 0.85,
            circle_min_radius_px: 6.0,
            circle_min_visible_fraction: 0.7,
            min_region_area_px: 60,
            min_contrast_grey: 14.0,
        }
    }
}

impl DetectorConfig {
    /// Checks that every tolerance is finite and in its meaningful range.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &'static str, x: f64, lo: f64, hi: f64| {
            if x.is_finite() && x >= lo && x <= hi {
                Ok(())
            } else {
                Err(Error::Config {
                    name,
                    reason: format!("{x} is outside [{lo}, {hi}]"),
                })
            }
        };
        check(
            "line_angle_tolerance_deg",
            self.line_angle_tolerance_deg,
            0.0,
            45.0,
        )?;
        check("min_line_length_px", self.min_line_length_px, 0.0, 1e6)?;
        check("line_merge_angle_deg", self.line_merge_angle_deg, 0.0, 45.0)?;
        check(
            "line_merge_distance_px",
            self.line_merge_distance_px,
            0.0,
            1e3,
        )?;
        check("line_merge_gap_px", self.line_merge_gap_px, 0.0, 1e6)?;
        check(
            "circle_min_axis_ratio",
            self.circle_min_axis_ratio,
            0.0,
            1.0,
        )?;
        check("circle_min_radius_px", self.circle_min_radius_px, 0.0, 1e6)?;
        check(
            "circle_min_visible_fraction",
            self.circle_min_visible_fraction,
            0.0,
            1.0,
        )?;
        check("min_contrast_grey", self.min_contrast_grey, 0.0, 255.0)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_round_trips() {
        let c = DetectorConfig::default();
        c.validate().unwrap();
        let s = serde_json::to_string(&c).unwrap();
        let back: DetectorConfig = serde_json::from_str(&s).unwrap();
        assert_eq!(back, c);
        // Missing fields take their defaults.
        let partial: DetectorConfig =
            serde_json::from_str(r#"{"min_line_length_px": 40}"#).unwrap();
        assert_eq!(partial.min_line_length_px, 40.0);
        assert_eq!(partial.circle_min_axis_ratio, c.circle_min_axis_ratio);
    }

    #[test]
    fn out_of_range_is_rejected() {
        let c = DetectorConfig {
            circle_min_axis_ratio: 1.5,
            ..Default::default()
        };
        assert!(matches!(
            c.validate(),
            Err(Error::Config {
                name: "circle_min_axis_ratio",
                ..
            })
        ));
        let c = DetectorConfig {
            line_angle_tolerance_deg: f64::NAN,
            ..Default::default()
        };
        assert!(c.validate().is_err());
    }
}
