//! The detectors' own thresholds: how the features are found, as opposed
//! to [`super::config::DetectorConfig`], which says what counts (and is
//! shared with the ground truth). Kept in a separate struct because the
//! shared config belongs to the synth stage. Defaults were chosen by
//! measurement on data set seed 1 (20 steps, medium noise, both model
//! bases) and are reported on seed 2 (`scripts/features-accuracy.sh`,
//! docs/features.md).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Thresholds of the edge, line, circle and region detectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectorTuning {
    /// Standard deviation (pixels) of the Gaussian smoothing before the
    /// Sobel gradients of the circle and region detectors.
    pub smoothing_sigma: f32,
    /// Canny low (hysteresis) threshold on the gradient magnitude.
    pub canny_low: f32,
    /// Canny high (seed) threshold on the gradient magnitude.
    pub canny_high: f32,
    /// A Hough line is a candidate when its votes (edge pixels on the
    /// infinite line) reach this fraction of `min_line_length_px`.
    pub line_vote_fraction: f64,
    /// Half-width (pixels) of the band about a Hough line in which edge
    /// pixels support a segment.
    pub line_band_px: f64,
    /// An edge pixel supports a line only when its gradient is within this
    /// angle (degrees) of the line's normal.
    pub line_gradient_tolerance_deg: f64,
    /// Every line piece found on the edge map is lengthened by this many
    /// pixels at each end before merging and the `min_line_length_px`
    /// test: the Canny edges of a corner are lost over about the smoothing
    /// width, so detected lines come out shorter than the truth's (median
    /// −4 px on the rendered views, `examples/line_diagnosis.rs`).
    pub line_end_extension_px: f64,
    /// The walk along a Hough line cuts its run of edge pixels at every
    /// hole longer than this (pixels) ...
    pub line_walk_gap_px: f64,
    /// ... and drops the pieces shorter than this (pixels): a line must be
    /// supported densely, so a faint shading edge, a curve grazing the band
    /// or a chain of noise pixels falls apart into fragments.
    pub line_min_piece_px: f64,
    /// Largest circle radius searched, as a fraction of half the shorter
    /// image side.
    pub circle_max_radius_fraction: f64,
    /// A centre is a candidate when its gradient votes reach this many per
    /// pixel of the smallest radius' circumference (2π r_min).
    pub circle_centre_votes_per_px: f64,
    /// An edge pixel supports a circle when its gradient is within this
    /// angle (degrees) of the radial direction.
    pub circle_gradient_tolerance_deg: f64,
    /// ... and its distance to the centre within this fraction of the
    /// radius (lets the ellipses of rims seen nearly face-on count).
    pub circle_radius_tolerance: f64,
    /// A circle is accepted when this fraction of the angular sectors about
    /// its centre hold a supporting edge pixel (the detector's counterpart
    /// of `circle_min_visible_fraction`).
    pub circle_min_coverage: f64,
    /// Two circles are one when their centres are closer than this
    /// fraction of the smaller radius and their radii differ by less than
    /// this fraction.
    pub circle_duplicate_fraction: f64,
    /// Region detector: pixels whose Sobel gradient magnitude is below this
    /// are region interior; the rest are boundary.
    pub region_gradient_threshold: f32,
    /// Region detector: the Canny edge pixels are boundary too
    /// (closes the gaps of faint boundaries; see
    /// [`super::regions::interior_mask_with_edges`]).
    pub region_edges: bool,
    /// Read colour images as colour (gradients across the channels, and
    /// the shadow rule's chromaticity); off, they are read as their Rec.
    /// 709 grey. Grey images give the same results either way.
    pub colour: bool,
    /// Weight of the chromaticity gradients against the grey's: the
    /// gradient of a colour view is, at each pixel, the strongest of the
    /// grey's and its two chromaticity planes' × this weight
    /// ([`super::edges::gradient_planes`]), so two faces of equal grey and
    /// different hue are two regions. 0: grey gradients only (colour still
    /// feeds the shadow rule); at most 4. 2.5 since issue #14 session 8
    /// (0.5 before): under the truth's colour rule a face of the floor's
    /// grey and another hue is a region, and its boundary a line, which the
    /// half-weighted chromaticity steps of muted paint did not reach
    /// (docs/features.md).
    pub colour_gradient_weight: f32,
    /// Cast shadows (colour views): a region whose mean brightness is at
    /// least this fraction of a neighbouring background region's (and at
    /// most equal), with the same chromaticity, is a shadow on it and
    /// joins the background. 1 turns the rule off.
    pub shadow_min_ratio: f32,
    /// Largest difference of the chromaticity coordinates r/(r+g+b) and
    /// g/(r+g+b) between a shadow and the background it falls on.
    pub shadow_chroma_tolerance: f32,
    /// With an empty-turntable image (`SceneConfig::background`): a pixel
    /// is background when every channel is within this many grey levels of
    /// the empty image's, or a shadow of it (as `shadow_min_ratio` and
    /// `shadow_chroma_tolerance`, per pixel; colour views only).
    pub background_tolerance: f32,
    /// Region contrast (grey levels): two neighbouring components whose
    /// mean greys differ by less than this (and, in colour views, whose
    /// chromaticities differ by at most `region_merge_chroma`) are one
    /// region — the detector's reading of the truth's `min_contrast_grey`
    /// (surfaces closer than that in shade are one region). Components are
    /// joined in order of increasing contrast with their joined means, so
    /// the grain of a textured floor, cut into many pieces by its Canny
    /// edges, becomes one background. 0 turns it off.
    pub region_merge_contrast: f32,
    /// Largest difference of the chromaticity coordinates r/(r+g+b) and
    /// g/(r+g+b) between two neighbouring components joined by
    /// `region_merge_contrast` (colour views): two faces of equal grey and
    /// different hue stay two.
    pub region_merge_chroma: f32,
    /// The floor model (colour views): a region of the floor's
    /// chromaticity whose mean grey lies within the grey range of the
    /// border-connected background at its height is floor texture and
    /// background (`regions::FLOOR_BAND_PX`).
    pub floor_model: bool,
    /// The floor's grey range at a height is from this quantile of the
    /// background's greys there to 1 minus it.
    pub floor_grey_quantile: f32,
    /// Largest difference of the chromaticity coordinates r/(r+g+b) and
    /// g/(r+g+b) between a floor region and the floor.
    pub floor_chroma_tolerance: f32,
    /// Circles (colour views): the Canny edges that the region
    /// classification puts wholly in the background (the floor's grain,
    /// cast shadows: `regions::background_pixels`) vote for no circle.
    pub circle_ignore_floor_edges: bool,
    /// Lines (colour views): the Canny edges that the region
    /// classification puts wholly in the background (the floor's grain,
    /// the edges of cast shadows on it) support no line, as a person
    /// counts the object's lines and not the floor's (the truth's h and v
    /// are the object's edges only).
    pub line_ignore_floor_edges: bool,
    /// ... and that floor includes the components the cast-shadow rule
    /// joins to it (`shadow_min_ratio`). Off by default: a part of the
    /// object of the floor's hue and darker than it looks exactly like a
    /// shadow (a grey aircraft on a grey mat), and its silhouette is a
    /// line; a shadow's soft edge is left to `line_min_contrast`.
    pub line_floor_shadows: bool,
    /// A line counts only when the mean colours either side of it differ
    /// (the truth's `colour_distance`) by at least this fraction of the
    /// truth's `min_contrast_grey` (the paper names no such threshold; it
    /// is the detector's counterpart of the truth's contrast rule,
    /// `lines::keep_contrasted`). 0: every line counts.
    pub line_min_contrast: f64,
    /// Two Hough peaks are one line (the weaker dropped before the walk)
    /// when their angles differ by at most `line_merge_angle_deg` and
    /// their distances by at most this fraction of the truth's
    /// `line_merge_distance_px` (so it scales with the image). 1: the
    /// truth's merge distance itself (until issue #14 session 10); below
    /// 1, two parallel edges a little farther apart than the truth
    /// merges (a thin strip's two sides) keep both their peaks.
    pub line_cluster_fraction: f64,
    /// A line piece is a duplicate of a longer kept one (the same edge
    /// found from two neighbouring Hough lines) when more than half its
    /// samples lie within `line_band_px` + this fraction of the truth's
    /// `line_merge_distance_px` of it. 1: until issue #14 session 10 (the
    /// test then dropped parallel edges the truth keeps apart).
    pub line_duplicate_fraction: f64,
    /// Each line piece takes the direction of its support's edges (the
    /// dominant orientation of the smoothed gradient over its pixels, a
    /// structure tensor) instead of the principal axis of the pixels'
    /// positions: h and v are decided by the edge's own direction, as
    /// the truth decides them by the projected edge's, so a run that
    /// hops between two parallel edges 9° off horizontal (a tapered
    /// tail's two outlines) is no horizontal chord.
    pub line_angle_from_gradient: bool,
    /// Gap bridging along a line: consecutive pieces of one Hough line's
    /// walk whose gap is at most this multiple of the truth's
    /// `line_merge_gap_px` (so it scales with the image) are one piece,
    /// when the joined span is supported on at least
    /// `line_bridge_min_support` of its length, the joined hits lie on
    /// one straight line and each piece 8 px or longer points within the
    /// truth's `line_merge_angle_deg` of the joined line
    /// (`lines::bridge_runs`). 4 since issue #14 session 11 (chosen on the
    /// seed-1 sum, docs/features.md "Lines (h, v), session 11"); 0 turns
    /// it off (as until session 10).
    pub line_bridge_gap: f64,
    /// The walk along a Hough line also cuts its run where two
    /// consecutive support pixels lie more than this many pixels apart
    /// across the line: the run has hopped from one edge to a parallel
    /// one (the two outlines of a wing's thin side face), and one run
    /// over both would fit a chord at neither edge's angle. 1.5 since
    /// issue #14 session 11; 0 turns it off (as until session 10).
    pub line_walk_max_hop_px: f64,
    /// ... the fraction of the joined span with support pixels (0.75
    /// since issue #14 session 11; 0.6 before, when bridging was off).
    pub line_bridge_min_support: f64,
    /// ... and, when above 0, the gap itself still shows the edge: on
    /// at least `line_bridge_min_support` of the gap's samples the
    /// smoothed gradient across the line (within `line_band_px`) reaches
    /// this fraction of `canny_low` — Canny's hysteresis dropped those
    /// pixels, the step is still there; a gap between two fragments of
    /// floor grain has none.
    pub line_bridge_min_gradient: f64,
    /// How the region count cuts a view into components: `edges`, the
    /// edge-closed interior mask (`region_gradient_threshold`,
    /// `region_edges`), or `graph`, the graph-based segmentation of
    /// [`super::graph`]; the background, contrast, floor and shadow rules
    /// apply to either.
    pub region_segmentation: RegionSegmentation,
    /// Graph segmentation: the scale k of Felzenszwalb–Huttenlocher (grey
    /// levels × pixels): a component of s pixels takes an edge up to its
    /// internal difference + k / s; larger k, larger regions.
    pub graph_k: f32,
    /// Graph segmentation: standard deviation (pixels) of the Gaussian
    /// smoothing before the edge weights.
    pub graph_sigma: f32,
    /// Graph segmentation: components smaller than this (pixels) join
    /// their lightest neighbour.
    pub graph_min_size: u32,
    /// Graph segmentation: a component with no pixel farther than this
    /// (pixels, Chebyshev) from another component is a strip along a
    /// boundary (blended silhouette pixels, a penumbra) and is boundary,
    /// not a region. 0 keeps every component.
    pub graph_strip_px: u32,
    /// Region contrast across the shared boundary: after the joining by
    /// mean greys, two neighbouring regions whose colours sampled on the
    /// two sides of their boundary (`regions::BOUNDARY_SAMPLE_DEPTH_PX`
    /// deep) differ by less than `region_merge_contrast` (the truth's
    /// `min_contrast_grey`) and `region_merge_chroma` are one, when the
    /// boundary has at least this many row and column crossings (a face
    /// whose shade changes smoothly across it). 0 turns it off.
    pub region_boundary_min_px: u32,
    /// How the step across a shared boundary is estimated: `samples` (the
    /// default: the colours sampled `regions::BOUNDARY_SAMPLE_DEPTH_PX`
    /// into each side) or `fit` (each region's colour fitted by least
    /// squares as an affine function of (x, y) over all its pixels, the
    /// two fits compared on the boundary: robust to the grain of the
    /// paint; measured in docs/features.md, session 7, and not chosen by
    /// the seed-1 tuning).
    pub region_boundary_step: BoundaryStep,
    /// Fewest pixels of a region whose colour the `fit` boundary step fits
    /// as an affine function of (x, y); a smaller region is fitted by its
    /// mean (an affine fit of a few grainy pixels extrapolates badly).
    pub region_fit_min_px: u32,
    /// Joining a region to the background (by `region_merge_contrast`)
    /// compares grey only, as the truth does (a patch within
    /// `min_contrast_grey` of the turntable top is background, whatever its
    /// hue); between two object regions chromaticity still separates.
    pub region_background_grey_only: bool,
    /// Colour views: the joining by mean colour (`region_merge_contrast`)
    /// reads the truth's colour rule — grey and hue difference of the mean
    /// colours below the contrast (the truth's `min_contrast_grey`,
    /// `synth::colour_distance`) — instead of the grey difference and
    /// `region_merge_chroma`. On since issue #14 session 8.
    pub region_merge_colour_rule: bool,
    /// The `fit` boundary step below which two neighbouring regions are
    /// pieces of one face (grey levels; the truth's `min_contrast_grey`
    /// is 14 between faces).
    pub region_step_contrast: f32,
    /// With the `fit` step: join the pieces of a face by their boundary
    /// step first, then the faces by their mean greys
    /// (`region_merge_contrast`, the truth's rule on whole faces), instead
    /// of the means first.
    pub region_fit_first: bool,
    /// The floor model (`floor_model`) reads the floor's chromaticity and
    /// grey range from the components that touch the border or known
    /// background before any joining, not from all that the merges joined
    /// to them (a face wrongly joined to the background then shifts the
    /// floor's colour no more).
    pub floor_from_border: bool,
    /// The min-area test of a region counted in r (the paper's ⟨r⟩; the
    /// truth's `min_region_area_px`,
    /// which counts every pixel of a face) reads its interior plus the
    /// boundary pixels (gradient or Canny boundary, label 0) within this
    /// many pixels (4-connected steps) of it, each given to the nearest
    /// labelled pixel (`regions::boundary_share`): the detector's
    /// interior of a face is its area less a band 2–4 px wide along its
    /// edges, so a thin face the truth counts (a sliver of 150–600 px)
    /// kept too few interior pixels. A region whose interior is below the
    /// min area and that borders one region only (a grain of the floor, a
    /// highlight on a face) gets no share. 1 since issue #14 session 10;
    /// 0: the interior alone, as before.
    pub region_area_share_px: u32,
    /// The cast-shadow rule (`shadow_min_ratio`) compares a region with
    /// the floor's colour (the mean of the components touching the border
    /// or known background, before any joining) instead of the mean of
    /// the background region beside it: a shadow is darker *floor*. On
    /// since issue #14 session 10; off (as before): once one face of a
    /// paint was made background, every darker face of that paint beside
    /// it was its "shadow" (left-out Mitsuba O8, seed 2: whole objects
    /// lost).
    pub shadow_against_floor: bool,
    /// Soft edges (`regions::join_soft_edges`): two neighbouring object
    /// regions are one surface when the step across their boundary
    /// sampled `regions::BOUNDARY_SAMPLE_DEPTH_PX` into each side is at
    /// most this fraction of the step `regions::SOFT_EDGE_FAR_DEPTH_PX`
    /// into each side (at least `region_merge_contrast`, the truth's
    /// `min_contrast_grey`), and, in colour views, the darker has the
    /// brighter's chromaticity and at least `shadow_min_ratio` of its
    /// brightness: a shadow cast on a face, or its shading, changes
    /// gradually, two faces meet at a crease (the paper's ⟨r⟩ counts
    /// faces; it names no such threshold). 0 turns it off (until issue
    /// #14 session 11).
    pub region_soft_edge_ratio: f32,
}

/// How the boundary-step merge reads the step between two neighbouring
/// regions (`DetectorTuning::region_boundary_step`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryStep {
    /// The difference of the two regions' affine colour fits on their
    /// shared boundary.
    Fit,
    /// The colours sampled a few pixels into each side of every crossing.
    #[default]
    Samples,
}

/// How the region count cuts a view into components
/// (`DetectorTuning::region_segmentation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RegionSegmentation {
    /// Components of the interior mask (low gradient, no Canny edge).
    #[default]
    Edges,
    /// Felzenszwalb–Huttenlocher graph segmentation ([`super::graph`]).
    Graph,
}

impl Default for DetectorTuning {
    fn default() -> Self {
        DetectorTuning {
            smoothing_sigma: 1.4,
            canny_low: 10.0,
            canny_high: 30.0,
            line_vote_fraction: 0.7,
            line_band_px: 1.5,
            line_gradient_tolerance_deg: 15.0,
            line_end_extension_px: 2.0,
            line_walk_gap_px: 1.0,
            line_min_piece_px: 3.0,
            circle_max_radius_fraction: 0.5,
            circle_centre_votes_per_px: 0.35,
            circle_gradient_tolerance_deg: 25.0,
            circle_radius_tolerance: 0.10,
            circle_min_coverage: 0.95,
            circle_duplicate_fraction: 0.5,
            region_gradient_threshold: 24.0,
            region_edges: true,
            colour: true,
            colour_gradient_weight: 2.5,
            shadow_min_ratio: 0.4,
            shadow_chroma_tolerance: 0.03,
            background_tolerance: 24.0,
            region_merge_contrast: 14.0,
            region_merge_chroma: 0.05,
            floor_model: true,
            floor_grey_quantile: 0.01,
            floor_chroma_tolerance: 0.02,
            circle_ignore_floor_edges: true,
            line_ignore_floor_edges: true,
            line_floor_shadows: false,
            line_min_contrast: 1.0,
            line_cluster_fraction: 1.0,
            line_duplicate_fraction: 1.0,
            line_angle_from_gradient: false,
            line_bridge_gap: 4.0,
            line_walk_max_hop_px: 1.5,
            line_bridge_min_support: 0.75,
            line_bridge_min_gradient: 0.0,
            region_segmentation: RegionSegmentation::Edges,
            graph_k: 300.0,
            graph_sigma: 1.0,
            graph_min_size: 20,
            graph_strip_px: 2,
            region_boundary_min_px: 10,
            region_boundary_step: BoundaryStep::Samples,
            region_fit_min_px: 30,
            region_background_grey_only: false,
            region_merge_colour_rule: true,
            region_step_contrast: 14.0,
            region_fit_first: false,
            floor_from_border: false,
            region_area_share_px: 1,
            shadow_against_floor: true,
            region_soft_edge_ratio: 0.0,
        }
    }
}

impl DetectorTuning {
    /// Checks every threshold (the image library panics on some invalid
    /// values, so this runs before any detector).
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
        check("smoothing_sigma", self.smoothing_sigma as f64, 0.1, 20.0)?;
        check("canny_low", self.canny_low as f64, 0.0, 2000.0)?;
        check("canny_high", self.canny_high as f64, 0.0, 2000.0)?;
        if self.canny_high < self.canny_low {
            return Err(Error::Config {
                name: "canny_high",
                reason: format!("{} is below canny_low {}", self.canny_high, self.canny_low),
            });
        }
        check("line_vote_fraction", self.line_vote_fraction, 0.05, 10.0)?;
        check("line_band_px", self.line_band_px, 0.0, 20.0)?;
        check("line_min_contrast", self.line_min_contrast, 0.0, 10.0)?;
        check(
            "region_soft_edge_ratio",
            self.region_soft_edge_ratio as f64,
            0.0,
            1.0,
        )?;
        check(
            "region_area_share_px",
            self.region_area_share_px as f64,
            0.0,
            32.0,
        )?;
        check(
            "line_cluster_fraction",
            self.line_cluster_fraction,
            0.0,
            10.0,
        )?;
        check(
            "line_duplicate_fraction",
            self.line_duplicate_fraction,
            0.0,
            10.0,
        )?;
        check("line_bridge_gap", self.line_bridge_gap, 0.0, 100.0)?;
        check(
            "line_walk_max_hop_px",
            self.line_walk_max_hop_px,
            0.0,
            100.0,
        )?;
        check(
            "line_bridge_min_support",
            self.line_bridge_min_support,
            0.0,
            1.0,
        )?;
        check(
            "line_end_extension_px",
            self.line_end_extension_px,
            0.0,
            20.0,
        )?;
        check(
            "line_gradient_tolerance_deg",
            self.line_gradient_tolerance_deg,
            0.0,
            90.0,
        )?;
        check(
            "circle_max_radius_fraction",
            self.circle_max_radius_fraction,
            0.0,
            2.0,
        )?;
        check(
            "circle_centre_votes_per_px",
            self.circle_centre_votes_per_px,
            0.0,
            100.0,
        )?;
        check(
            "circle_gradient_tolerance_deg",
            self.circle_gradient_tolerance_deg,
            0.0,
            90.0,
        )?;
        check(
            "circle_radius_tolerance",
            self.circle_radius_tolerance,
            0.0,
            1.0,
        )?;
        check("circle_min_coverage", self.circle_min_coverage, 0.0, 1.0)?;
        check(
            "circle_duplicate_fraction",
            self.circle_duplicate_fraction,
            0.0,
            1.0,
        )?;
        check(
            "region_gradient_threshold",
            self.region_gradient_threshold as f64,
            0.0,
            10_000.0,
        )?;
        check(
            "colour_gradient_weight",
            self.colour_gradient_weight as f64,
            0.0,
            4.0,
        )?;
        check("shadow_min_ratio", self.shadow_min_ratio as f64, 0.0, 1.0)?;
        check(
            "shadow_chroma_tolerance",
            self.shadow_chroma_tolerance as f64,
            0.0,
            1.0,
        )?;
        check(
            "background_tolerance",
            self.background_tolerance as f64,
            0.0,
            255.0,
        )?;
        check(
            "region_merge_contrast",
            self.region_merge_contrast as f64,
            0.0,
            255.0,
        )?;
        check(
            "region_step_contrast",
            self.region_step_contrast as f64,
            0.0,
            255.0,
        )?;
        check(
            "region_merge_chroma",
            self.region_merge_chroma as f64,
            0.0,
            1.0,
        )?;
        check(
            "floor_grey_quantile",
            self.floor_grey_quantile as f64,
            0.0,
            0.5,
        )?;
        check(
            "floor_chroma_tolerance",
            self.floor_chroma_tolerance as f64,
            0.0,
            1.0,
        )?;
        check("graph_k", self.graph_k as f64, 0.0, 1e7)?;
        check("graph_sigma", self.graph_sigma as f64, 0.0, 20.0)?;
        check("graph_min_size", self.graph_min_size as f64, 0.0, 1e6)?;
        check("graph_strip_px", self.graph_strip_px as f64, 0.0, 50.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_bridge_gaps_and_cut_hops_by_default() {
        // Issue #14 session 11: gap bridging (4 × the truth's merge gap,
        // support 0.75) and the hop cut (1.5 px) are the defaults.
        let t = DetectorTuning::default();
        assert_eq!(t.line_bridge_gap, 4.0);
        assert_eq!(t.line_bridge_min_support, 0.75);
        assert_eq!(t.line_walk_max_hop_px, 1.5);
        // A config that names none of them keeps them.
        let parsed: DetectorTuning = serde_json::from_str(r#"{"canny_low": 12}"#).unwrap();
        assert_eq!(parsed.line_bridge_gap, 4.0);
        assert_eq!(parsed.line_walk_max_hop_px, 1.5);
    }

    #[test]
    fn default_is_valid_and_inverted_canny_is_not() {
        DetectorTuning::default().validate().unwrap();
        let t = DetectorTuning {
            canny_low: 60.0,
            canny_high: 30.0,
            ..Default::default()
        };
        assert!(t.validate().is_err());
        let t = DetectorTuning {
            smoothing_sigma: 0.0,
            ..Default::default()
        };
        assert!(t.validate().is_err());
    }
}
