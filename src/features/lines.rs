//! Horizontal and vertical lines (⟨h⟩, ⟨v⟩): a standard Hough transform
//! restricted to near-h/v angles ([`hough_hv`]) proposes infinite lines; a walk along each line over the edge
//! map cuts it into segments; near-duplicates are clustered; collinear
//! pieces are merged with the same rule as the ground truth
//! ([`crate::synth::merge_collinear`]); segments are counted when long
//! enough and within the angle tolerance of horizontal or vertical.
//!
//! The transform (like imageproc's and OpenCV's) reports the angle of the
//! line's *normal* in whole degrees in 0..180, so a vertical line can
//! appear both at 0° and at 179° (imageproc issue #481); [`same_line`] compares angles modulo 180° with the sign of
//! r flipped across the wrap, so those two are one line.

use image::GrayImage;

use serde::{Deserialize, Serialize};

use super::config::DetectorConfig;
use super::edges::Gradient;
use super::tuning::DetectorTuning;
use crate::synth::{merge_collinear, Projection, Segment, TurntableCamera};

/// Non-maximum suppression radius in the Hough accumulator (bins of 1 px
/// and 1°).
const HOUGH_SUPPRESSION_RADIUS: u32 = 2;
/// Step (pixels) of the walk along a Hough line.
const WALK_STEP_PX: f64 = 1.0;
/// A segment is a duplicate of a kept one when more than this fraction of
/// its samples lie near the kept one.
const DUPLICATE_OVERLAP: f64 = 0.5;
/// The contrast test of a line ([`keep_contrasted`]) reads the colours
/// this far (pixels) from the line on either side: clear of the edge's
/// blur (anti-aliasing and the σ 1.4 smoothing), as the truth reads the
/// faces 1.5 px from an exact edge.
pub const LINE_CONTRAST_OFFSET_PX: f64 = 3.0;
/// A line's two sides need this many samples inside the image to be
/// judged by [`keep_contrasted`]; a line with fewer is kept.
const LINE_CONTRAST_MIN_SAMPLES: usize = 8;

/// What "vertical" means at each pixel of a view. The paper's ⟨v⟩ counts
/// the object's vertical edges; under an orthographic camera (or a level
/// one) they are vertical in the image, under a perspective camera that
/// looks down they lean towards the vertical vanishing point below the
/// image (with the default camera by 8.6° at the top corners and 11.1° at
/// the bottom ones), and the
/// ground truth counts them about that local vertical
/// ([`TurntableCamera::local_vertical_deg`]). The detectors do the same
/// when they know the vanishing point: the Hough search for vertical lines
/// widens by the largest lean in the image, and a line counts as vertical
/// when it is within `line_angle_tolerance_deg` of the local vertical at
/// its midpoint. Without a vanishing point (captured photos without a
/// camera; the default) vertical is the image vertical.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vertical {
    /// The vertical vanishing point in the view's pixel coordinates (x
    /// right, y down), or `None`: world-vertical edges are image-vertical.
    pub vanishing_point: Option<[f64; 2]>,
}

impl Vertical {
    /// The image vertical everywhere (orthographic camera, or unknown).
    pub fn image() -> Self {
        Vertical::default()
    }

    /// The vertical of a turntable camera's views, for views `width` ×
    /// `height` pixels (the camera's own size scaled to them: a scaled
    /// image keeps its vanishing point at the scaled position). A
    /// perspective camera at elevation e with vertical field of view φ
    /// has its principal point at the centre, focal length f = H/2 ÷
    /// tan(φ/2), and the vanishing point at (W/2, H/2 + f·cot e); a level
    /// camera (e = 0) or an orthographic one has none.
    pub fn from_camera(cam: &TurntableCamera, width: u32, height: u32) -> Self {
        let e = cam.elevation_deg.to_radians();
        if cam.projection == Projection::Orthographic || e.sin() < 1e-9 || cam.height == 0 {
            return Vertical::image();
        }
        let f = cam.height as f64 / 2.0 / (cam.fov_deg.to_radians() / 2.0).tan();
        let (sx, sy) = (
            width as f64 / cam.width.max(1) as f64,
            height as f64 / cam.height as f64,
        );
        Vertical {
            vanishing_point: Some([
                sx * cam.width as f64 / 2.0,
                sy * (cam.height as f64 / 2.0 + f * e.cos() / e.sin()),
            ]),
        }
    }

    /// The same vertical in the coordinates of a cut of the view whose
    /// top-left corner is pixel (`x`, `y`) (a region of interest).
    pub fn shifted(self, x: f64, y: f64) -> Self {
        Vertical {
            vanishing_point: self.vanishing_point.map(|[vx, vy]| [vx - x, vy - y]),
        }
    }

    /// The image angle, degrees in [0, 180) (90 = vertical), of a
    /// world-vertical edge through (`x`, `y`).
    pub fn angle_at(&self, x: f64, y: f64) -> f64 {
        match self.vanishing_point {
            None => 90.0,
            Some([vx, vy]) => {
                if (vx - x).hypot(vy - y) < 1e-9 {
                    return 90.0;
                }
                (vy - y).atan2(vx - x).to_degrees().rem_euclid(180.0)
            }
        }
    }

    /// The largest lean of the local vertical off the image vertical over
    /// a `width` × `height` view, degrees (0 without a vanishing point).
    pub fn max_lean_deg(&self, width: u32, height: u32) -> f64 {
        if self.vanishing_point.is_none() {
            return 0.0;
        }
        let (w, h) = (width as f64, height as f64);
        [[0.0, 0.0], [w, 0.0], [0.0, h], [w, h]]
            .iter()
            .map(|&[x, y]| (self.angle_at(x, y) - 90.0).abs())
            .fold(0.0, f64::max)
            .min(45.0)
    }

    /// True when `s` is within `tol` degrees of the local vertical at its
    /// midpoint.
    pub fn is_vertical(&self, s: &Segment, tol: f64) -> bool {
        if self.vanishing_point.is_none() {
            return s.is_vertical(tol);
        }
        let m = [(s.a[0] + s.b[0]) / 2.0, (s.a[1] + s.b[1]) / 2.0];
        s.is_towards(self.angle_at(m[0], m[1]), tol)
    }
}

/// A Hough line: normal angle in whole degrees (0..180) and signed
/// distance r from the origin (top-left pixel): x cos θ + y sin θ = r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoughLine {
    /// Normal angle, degrees, 0..180 (0 = vertical line, 90 = horizontal).
    pub angle_deg: f64,
    /// Signed distance from the origin, pixels.
    pub r: f64,
    /// Edge pixels on the line (accumulator votes).
    pub votes: u32,
}

/// True when two Hough lines are the same line within `max_angle` degrees
/// and `max_r` pixels, comparing angles modulo 180° (0° and 179° are 1°
/// apart, and r changes sign across the wrap).
pub fn same_line(a: &HoughLine, b: &HoughLine, max_angle: f64, max_r: f64) -> bool {
    let d = a.angle_deg - b.angle_deg;
    let (d, rb) = if d > 90.0 {
        (d - 180.0, -b.r)
    } else if d < -90.0 {
        (d + 180.0, -b.r)
    } else {
        (d, b.r)
    };
    d.abs() <= max_angle && (a.r - rb).abs() <= max_r
}

/// Angular distance (degrees) of a line's normal from the normal of a
/// horizontal line (90°) and from that of a vertical line (0°/180°).
fn off_axis(angle_deg: f64) -> (f64, f64) {
    let h = (angle_deg - 90.0).abs();
    let v = angle_deg.min(180.0 - angle_deg);
    (h, v)
}

/// Hough candidates near horizontal or vertical, strongest first, with
/// near-duplicates (including the 0°/179° pair) clustered into the
/// strongest of each cluster.
pub fn hough_candidates(
    edge: &GrayImage,
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<HoughLine> {
    let votes = (cfg.min_line_length_px * t.line_vote_fraction)
        .ceil()
        .max(2.0) as u32;
    // One degree of slack: the accumulator's angle bins are 1° wide.
    let tol = cfg.line_angle_tolerance_deg + 1.0;
    let lean = vertical.max_lean_deg(edge.width(), edge.height());
    cluster(
        hough_hv(edge, votes, tol, tol + lean),
        edge.dimensions(),
        vertical,
        cfg,
        t,
    )
}

/// A standard Hough transform (1 px × 1° bins, x cos θ + y sin θ = r, θ
/// the normal's angle in whole degrees 0..180) restricted to the normal
/// angles within `tol_v_deg` of 0°/180° (vertical lines) and `tol_h_deg`
/// of 90° (horizontal lines): only h and v lines count, so the other ~150 angle
/// columns of imageproc's `detect_lines` were wasted work (written here
/// because imageproc's transform has no angle range). Cells with at least
/// `vote_threshold` votes that are the maximum of their
/// ±[`HOUGH_SUPPRESSION_RADIUS`] neighbourhood (ties: the first in
/// (angle, r) order) are returned, votes = the cell's count.
pub fn hough_hv(
    edge: &GrayImage,
    vote_threshold: u32,
    tol_h_deg: f64,
    tol_v_deg: f64,
) -> Vec<HoughLine> {
    let (w, h) = edge.dimensions();
    let tol_h = tol_h_deg.clamp(0.0, 45.0).floor() as i64;
    let tol = tol_v_deg.clamp(0.0, 45.0).floor() as i64;
    let mut angles: Vec<i64> = (0..=tol).chain(90 - tol_h..=90 + tol_h).collect();
    angles.extend((180 - tol).max(tol + 1)..180);
    angles.sort_unstable();
    angles.dedup();
    let rmax = ((w as f64).hypot(h as f64)).ceil() as i64 + 1;
    let nr = (2 * rmax + 1) as usize;
    let trig: Vec<(f32, f32)> = angles
        .iter()
        .map(|&a| {
            let (s, c) = (a as f64).to_radians().sin_cos();
            (c as f32, s as f32)
        })
        .collect();
    let mut acc = vec![0u32; angles.len() * nr];
    // y·sin per angle, once per row: the same f32 product the vote's sum
    // x·cos + y·sin adds, so the same r.
    let mut y_sin = vec![0f32; trig.len()];
    for (y, row) in edge.rows().enumerate() {
        let yf = y as f32;
        for (ys, &(_, s)) in y_sin.iter_mut().zip(&trig) {
            *ys = yf * s;
        }
        for (x, p) in row.enumerate() {
            if p[0] == 0 {
                continue;
            }
            let xf = x as f32;
            for (k, (&(c, _), &ys)) in trig.iter().zip(&y_sin).enumerate() {
                let r = round_half_away(xf * c + ys) + rmax;
                acc[k * nr + r as usize] += 1;
            }
        }
    }
    let rad = HOUGH_SUPPRESSION_RADIUS as i64;
    let mut out = Vec::new();
    for (k, &a) in angles.iter().enumerate() {
        for ri in 0..nr {
            let v = acc[k * nr + ri];
            if v < vote_threshold.max(1) {
                continue;
            }
            let mut is_max = true;
            'nb: for dk in -rad..=rad {
                // Neighbours in angle are neighbouring whole degrees only.
                let kk = k as i64 + dk;
                if kk < 0 || kk >= angles.len() as i64 || (angles[kk as usize] - a).abs() > rad {
                    continue;
                }
                for dr in -rad..=rad {
                    let rr = ri as i64 + dr;
                    if (dk, dr) == (0, 0) || rr < 0 || rr >= nr as i64 {
                        continue;
                    }
                    let u = acc[kk as usize * nr + rr as usize];
                    if u > v || (u == v && (dk < 0 || (dk == 0 && dr < 0))) {
                        is_max = false;
                        break 'nb;
                    }
                }
            }
            if is_max {
                out.push(HoughLine {
                    angle_deg: a as f64,
                    r: (ri as i64 - rmax) as f64,
                    votes: v,
                });
            }
        }
    }
    out
}

/// Keeps lines near horizontal or near the vertical (within the largest
/// lean of the local vertical over a view of `size`) and clusters
/// near-duplicates: peaks within `line_merge_angle_deg` and
/// `line_cluster_fraction` × `line_merge_distance_px` of a stronger one.
pub fn cluster(
    mut lines: Vec<HoughLine>,
    size: (u32, u32),
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<HoughLine> {
    // One degree of slack: the accumulator's angle bins are 1° wide.
    let tol = cfg.line_angle_tolerance_deg + 1.0;
    let tol_v = tol + vertical.max_lean_deg(size.0, size.1);
    lines.retain(|l| {
        let (h, v) = off_axis(l.angle_deg);
        h <= tol || v <= tol_v
    });
    lines.sort_by(|a, b| {
        b.votes
            .cmp(&a.votes)
            .then(a.angle_deg.total_cmp(&b.angle_deg))
            .then(a.r.total_cmp(&b.r))
    });
    let max_r = cfg.line_merge_distance_px * t.line_cluster_fraction;
    let mut kept: Vec<HoughLine> = Vec::new();
    for l in lines {
        if !kept
            .iter()
            .any(|k| same_line(k, &l, cfg.line_merge_angle_deg, max_r))
        {
            kept.push(l);
        }
    }
    kept
}

/// Walks along the line x cos θ + y sin θ = r in steps of 1 px through the
/// image, calling `f(t, hit)` where `hit` says whether an edge pixel lies
/// within `band` pixels across the line.
fn walk(
    edge: &GrayImage,
    orient: Option<(&Gradient, f64)>,
    angle_deg: f64,
    r: f64,
    band: f64,
    mut f: impl FnMut(f64, Option<[f64; 2]>),
) {
    let (w, h) = (edge.width() as f64, edge.height() as f64);
    let (s, c) = angle_deg.to_radians().sin_cos();
    let p0 = [r * c, r * s];
    let u = [-s, c];
    let n = [c, s];
    let reach = w.hypot(h);
    let steps = (2.0 * reach / WALK_STEP_PX).ceil() as i64;
    // Nearest offsets first, so a hit is the edge pixel closest to the line.
    let offsets: Vec<f64> = {
        let k = band.floor() as i64;
        let mut o: Vec<i64> = (-k..=k).collect();
        o.sort_by_key(|i| (i.abs(), *i));
        o.into_iter().map(|i| i as f64).collect()
    };
    for i in 0..=steps {
        let t = -reach + i as f64 * WALK_STEP_PX;
        let p = [p0[0] + t * u[0], p0[1] + t * u[1]];
        if p[0] < -band - 1.0 || p[1] < -band - 1.0 || p[0] > w + band || p[1] > h + band {
            continue;
        }
        let hit = offsets.iter().find_map(|&o| {
            let x = round_f64(p[0] + o * n[0]);
            let y = round_f64(p[1] + o * n[1]);
            if !(x >= 0.0
                && y >= 0.0
                && x < w
                && y < h
                && edge.get_pixel(x as u32, y as u32)[0] > 0)
            {
                return None;
            }
            // The edge's gradient must point along the line's normal.
            orient
                .is_none_or(|(g, min_cos)| {
                    let i = y as usize * edge.width() as usize + x as usize;
                    let m = g.magnitude(i) as f64;
                    m > 0.0
                        && ((g.gx[i] as f64 * n[0] + g.gy[i] as f64 * n[1]) / m).abs() >= min_cos
                })
                .then_some([x, y])
        });
        f(t, hit);
    }
}

/// Cuts a Hough line into segments of edge pixels: runs of hits along the
/// line whose holes are at most `line_walk_gap_px` (and, with
/// `line_walk_max_hop_px`, whose consecutive hits lie at most that far
/// apart across the line), at least `line_min_piece_px` long; with gap bridging (`line_bridge_gap` > 0)
/// consecutive runs whose gap is at most `line_bridge_gap` ×
/// `line_merge_gap_px` become one piece when the joined span is
/// supported on at least `line_bridge_min_support` of its length
/// ([`bridge_runs`]). Longer gaps are bridged later, by the end extension
/// and the merge with the truth's rule (`line_merge_gap_px`).
pub fn segments_on(
    edge: &GrayImage,
    grad: &Gradient,
    l: &HoughLine,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Segment> {
    let min_cos = t.line_gradient_tolerance_deg.to_radians().cos();
    let mut runs: Vec<Vec<(f64, [f64; 2])>> = Vec::new();
    let mut run: Vec<(f64, [f64; 2])> = Vec::new();
    let (sin, cos) = l.angle_deg.to_radians().sin_cos();
    let across = |p: &[f64; 2]| p[0] * cos + p[1] * sin;
    let max_hop = t.line_walk_max_hop_px;
    walk(
        edge,
        Some((grad, min_cos)),
        l.angle_deg,
        l.r,
        t.line_band_px,
        |tt, hit| {
            let Some(p) = hit else {
                return;
            };
            if let Some(&(last, q)) = run.last() {
                let hop = max_hop > 0.0 && (across(&p) - across(&q)).abs() > max_hop;
                if tt - last > t.line_walk_gap_px + WALK_STEP_PX || hop {
                    runs.push(std::mem::take(&mut run));
                }
            }
            run.push((tt, p));
        },
    );
    if !run.is_empty() {
        runs.push(run);
    }
    let orient = t.line_angle_from_gradient.then_some(grad);
    let fit = |r: &[(f64, [f64; 2])]| fit_segment(r, orient);
    if t.line_bridge_gap > 0.0 {
        // The pieces too short on their own are dropped before bridging,
        // as without it.
        runs.retain(|r| fit(r).is_some_and(|s| s.length() >= t.line_min_piece_px));
        runs = bridge_runs(
            runs,
            t.line_bridge_gap * cfg.line_merge_gap_px,
            t.line_bridge_min_support,
            cfg.line_merge_angle_deg,
            |a, b| {
                (max_hop <= 0.0 || (across(a) - across(b)).abs() <= max_hop)
                    && gap_shows_edge(grad, a, b, [cos, sin], t)
                    && gap_has_no_junction(edge, grad, a, b, [cos, sin], t.line_band_px)
            },
        );
    }
    let mut out: Vec<Segment> = runs.iter().filter_map(|r| fit(r)).collect();
    out.retain(|s| s.length() >= t.line_min_piece_px);
    out
}

/// Joins consecutive runs of a walk (hits at positions `t` along the
/// line, 1 px apart, in order) whose gap is at most `max_gap` pixels,
/// when the joined span holds hits on at least `min_support` of its
/// length: the silhouette of a part whose Canny support breaks where its
/// contrast dips (a facet of a tessellated fuselage nearer the floor's
/// shade, a crossing strut) stays one line, a chain of grain fragments
/// (sparse hits) does not. Runs are joined only where `continues(last
/// hit, next first hit)` (no hop across the line between them, no edges of
/// another direction in the gap: [`gap_has_no_junction`]) and the
/// joined hits lie within [`BRIDGE_MAX_RESIDUAL_PX`] of their own
/// principal axis: pieces of one straight edge, not consecutive facets of
/// a curved outline, whose chord the truth does not have.
fn bridge_runs(
    runs: Vec<Vec<(f64, [f64; 2])>>,
    max_gap: f64,
    min_support: f64,
    max_angle_deg: f64,
    continues: impl Fn(&[f64; 2], &[f64; 2]) -> bool,
) -> Vec<Vec<(f64, [f64; 2])>> {
    let mut out: Vec<Vec<(f64, [f64; 2])>> = Vec::new();
    for r in runs {
        if let Some(cur) = out.last_mut() {
            let (first, last) = (cur[0].0, cur[cur.len() - 1].0);
            let next_first = r[0].0;
            let next_last = r[r.len() - 1].0;
            let gap = next_first - last - WALK_STEP_PX;
            let span = next_last - first + WALK_STEP_PX;
            let hits = (cur.len() + r.len()) as f64;
            if gap <= max_gap
                && hits >= min_support * span / WALK_STEP_PX
                && continues(&cur[cur.len() - 1].1, &r[0].1)
                && straight(cur, &r)
                && same_direction(cur, &r, max_angle_deg)
            {
                cur.extend(r);
                continue;
            }
        }
        out.push(r);
    }
    out
}

/// An edge pixel in a gap whose gradient is at least this far (degrees)
/// off the line's normal belongs to another edge crossing or meeting the
/// line (a junction), not to the line's own faint, noisy edge
/// ([`gap_has_no_junction`]).
const JUNCTION_MIN_ANGLE_DEG: f64 = 45.0;

/// Whether no edge pixel of another direction lies within `band` pixels
/// across the line (unit normal `n`) strictly between support pixels `a`
/// and `b`: the gap is where Canny lost or bent a faint edge (its pixels
/// there, if any, still roughly along the line), not a junction where
/// other edges ([`JUNCTION_MIN_ANGLE_DEG`] or more off: a wing root, a
/// strut crossing the outline) take the band. Only such a gap is
/// bridged: two outlines that meet at a junction and happen to be
/// collinear are two lines.
fn gap_has_no_junction(
    edge: &GrayImage,
    grad: &Gradient,
    a: &[f64; 2],
    b: &[f64; 2],
    n: [f64; 2],
    band: f64,
) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let samples = d[0].hypot(d[1]).ceil() as usize;
    let (w, h) = (edge.width() as i64, edge.height() as i64);
    let k = band.floor() as i64;
    let min_cos = JUNCTION_MIN_ANGLE_DEG.to_radians().cos();
    (1..samples).all(|i| {
        let f = i as f64 / samples as f64;
        let p = [a[0] + f * d[0], a[1] + f * d[1]];
        (-k..=k).all(|o| {
            let x = round_f64(p[0] + o as f64 * n[0]) as i64;
            let y = round_f64(p[1] + o as f64 * n[1]) as i64;
            if x < 0 || y < 0 || x >= w || y >= h || edge.get_pixel(x as u32, y as u32)[0] == 0 {
                return true;
            }
            let j = (y * w + x) as usize;
            let m = grad.magnitude(j) as f64;
            m > 0.0 && ((grad.gx[j] as f64 * n[0] + grad.gy[j] as f64 * n[1]) / m).abs() > min_cos
        })
    })
}

/// Largest distance (pixels) of a bridged run's hits from their principal
/// axis ([`bridge_runs`]): pixel rounding of one straight edge stays
/// within about 0.7 px.
const BRIDGE_MAX_RESIDUAL_PX: f64 = 1.0;

/// A run at least this long (pixels along the line) has a direction of
/// its own that [`same_direction`] compares; a shorter one (a Canny
/// fragment of a few pixels) has none worth the name (±1 px over 8 px is
/// ±7°).
const BRIDGE_ANGLE_MIN_PX: f64 = 8.0;

/// The direction (radians, modulo π) of the principal axis of `points`.
fn axis_angle(points: impl Iterator<Item = [f64; 2]> + Clone) -> f64 {
    let n = points.clone().count().max(1) as f64;
    let (mx, my) = points
        .clone()
        .fold((0.0, 0.0), |(x, y), p| (x + p[0] / n, y + p[1] / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    0.5 * (2.0 * sxy).atan2(sxx - syy)
}

/// Whether each of `a` and `b` that is at least [`BRIDGE_ANGLE_MIN_PX`]
/// long points within `max_angle_deg` (the truth's
/// `line_merge_angle_deg`, the angle within which it merges two pieces)
/// of the direction of the two together: pieces of one straight edge, not
/// a straight edge and the facets of a curved outline beyond a gap, whose
/// hits may still lie within [`BRIDGE_MAX_RESIDUAL_PX`] of one axis.
fn same_direction(a: &[(f64, [f64; 2])], b: &[(f64, [f64; 2])], max_angle_deg: f64) -> bool {
    let joined = axis_angle(a.iter().chain(b).map(|h| h.1)).to_degrees();
    [a, b].iter().all(|r| {
        let span = r[r.len() - 1].0 - r[0].0;
        span < BRIDGE_ANGLE_MIN_PX
            || angle_gap_deg(axis_angle(r.iter().map(|h| h.1)).to_degrees(), joined)
                <= max_angle_deg
    })
}

/// Whether the hits of `a` and `b` together lie within
/// [`BRIDGE_MAX_RESIDUAL_PX`] of their principal axis.
fn straight(a: &[(f64, [f64; 2])], b: &[(f64, [f64; 2])]) -> bool {
    let all = || a.iter().chain(b).map(|h| h.1);
    let n = (a.len() + b.len()) as f64;
    let (mx, my) = all().fold((0.0, 0.0), |(x, y), p| (x + p[0] / n, y + p[1] / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in all() {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let (s, c) = theta.sin_cos();
    all().all(|p| ((p[0] - mx) * -s + (p[1] - my) * c).abs() <= BRIDGE_MAX_RESIDUAL_PX)
}

/// Whether the gap from support pixel `a` to `b` still shows the edge
/// (`line_bridge_min_gradient`; always, when it is 0): on at least
/// `line_bridge_min_support` of the 1-px samples between them the
/// smoothed gradient's component along the line's normal `n`, at some
/// pixel within `line_band_px` across, reaches `line_bridge_min_gradient`
/// × `canny_low`.
fn gap_shows_edge(
    grad: &Gradient,
    a: &[f64; 2],
    b: &[f64; 2],
    n: [f64; 2],
    t: &DetectorTuning,
) -> bool {
    if t.line_bridge_min_gradient <= 0.0 {
        return true;
    }
    let min = t.line_bridge_min_gradient * t.canny_low as f64;
    let d = [b[0] - a[0], b[1] - a[1]];
    let samples = d[0].hypot(d[1]).ceil() as usize;
    if samples < 2 {
        return true;
    }
    let (w, h) = (grad.width as i64, grad.height as i64);
    let k = t.line_band_px.floor() as i64;
    let strong = (1..samples)
        .filter(|&i| {
            let f = i as f64 / samples as f64;
            let p = [a[0] + f * d[0], a[1] + f * d[1]];
            (-k..=k).any(|o| {
                let x = round_f64(p[0] + o as f64 * n[0]) as i64;
                let y = round_f64(p[1] + o as f64 * n[1]) as i64;
                if x < 0 || y < 0 || x >= w || y >= h {
                    return false;
                }
                let j = (y * w + x) as usize;
                (grad.gx[j] as f64 * n[0] + grad.gy[j] as f64 * n[1]).abs() >= min
            })
        })
        .count();
    strong as f64 >= t.line_bridge_min_support * (samples - 1) as f64
}

/// The segment of a run of support pixels: through their centroid, from
/// the extreme projections, along their principal axis (total least
/// squares) — or, given the gradient (`line_angle_from_gradient`),
/// along the dominant edge direction of the gradient at those pixels (a
/// structure tensor), falling back to the principal axis where the
/// gradient is zero. A chord of a slanted edge that happens to lie in
/// the band of a near-horizontal Hough line thus keeps the slanted
/// edge's own angle.
fn fit_segment(run: &[(f64, [f64; 2])], orient: Option<&Gradient>) -> Option<Segment> {
    if run.len() < 2 {
        return None;
    }
    let n = run.len() as f64;
    let (mx, my) = run
        .iter()
        .fold((0.0, 0.0), |(a, b), (_, p)| (a + p[0] / n, b + p[1] / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (_, p) in run {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let mut theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    if let Some(g) = orient {
        let (mut jxx, mut jyy, mut jxy) = (0.0f64, 0.0f64, 0.0f64);
        for (_, p) in run {
            let i = p[1] as usize * g.width as usize + p[0] as usize;
            let (gx, gy) = (g.gx[i] as f64, g.gy[i] as f64);
            jxx += gx * gx;
            jyy += gy * gy;
            jxy += gx * gy;
        }
        if jxx + jyy > 0.0 {
            // The gradient's dominant direction, turned 90° to the edge's.
            theta = 0.5 * (2.0 * jxy).atan2(jxx - jyy) + std::f64::consts::FRAC_PI_2;
        }
    }
    let u = [theta.cos(), theta.sin()];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, p) in run {
        let k = (p[0] - mx) * u[0] + (p[1] - my) * u[1];
        lo = lo.min(k);
        hi = hi.max(k);
    }
    Some(Segment {
        a: [mx + lo * u[0], my + lo * u[1]],
        b: [mx + hi * u[0], my + hi * u[1]],
    })
}

/// `s` lengthened by `by` pixels at each end, along its own direction.
fn extend(s: &Segment, by: f64) -> Segment {
    let len = s.length();
    if len <= 0.0 || by == 0.0 {
        return *s;
    }
    let u = [(s.b[0] - s.a[0]) / len, (s.b[1] - s.a[1]) / len];
    Segment {
        a: [s.a[0] - by * u[0], s.a[1] - by * u[1]],
        b: [s.b[0] + by * u[0], s.b[1] + by * u[1]],
    }
}

/// Distance from point `p` to segment `s`.
fn point_segment_distance(p: [f64; 2], s: &Segment) -> f64 {
    let d = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let k = if len2 > 0.0 {
        (((p[0] - s.a[0]) * d[0] + (p[1] - s.a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - s.a[0] - k * d[0]).hypot(p[1] - s.a[1] - k * d[1])
}

/// The gap between two image angles in [0, 180] degrees (directions
/// modulo 180).
fn angle_gap_deg(a: f64, b: f64) -> f64 {
    let d = crate::synth::rem_180(a - b);
    d.min(180.0 - d)
}

/// Drops segments that mostly lie on a longer kept one (the same edge
/// found by two neighbouring Hough lines).
///
/// Speed (the same decisions as testing every sample of every pair): each
/// kept segment's angle and bounding box are computed once, a kept
/// segment whose box lies farther than `near` from the candidate's (plus
/// [`BOX_SLACK_PX`] for rounding) can hold none of its samples, and the
/// count of close samples stops once the overlap is decided either way.
pub fn drop_duplicates(
    mut segs: Vec<Segment>,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Segment> {
    segs.sort_by(|x, y| y.length().total_cmp(&x.length()));
    let near = cfg.line_merge_distance_px * t.line_duplicate_fraction + t.line_band_px;
    let mut kept: Vec<(Segment, f64, SegmentBox)> = Vec::new();
    for s in segs {
        let n = (s.length() / 2.0).ceil().max(1.0) as usize;
        let angle = s.angle_deg();
        let bbox = SegmentBox::of(&s);
        let needed = DUPLICATE_OVERLAP * (n + 1) as f64;
        let dup = kept.iter().any(|(k, k_angle, k_box)| {
            if angle_gap_deg(*k_angle, angle) > cfg.line_angle_tolerance_deg {
                return false;
            }
            if bbox.gap(k_box) > near + BOX_SLACK_PX {
                return false;
            }
            let mut close = 0usize;
            for i in 0..=n {
                let f = i as f64 / n as f64;
                let p = [
                    s.a[0] + f * (s.b[0] - s.a[0]),
                    s.a[1] + f * (s.b[1] - s.a[1]),
                ];
                if point_segment_distance(p, k) <= near {
                    close += 1;
                    if close as f64 > needed {
                        return true;
                    }
                } else if (close + (n - i)) as f64 <= needed {
                    return false;
                }
            }
            close as f64 > needed
        });
        if !dup {
            kept.push((s, angle, bbox));
        }
    }
    kept.into_iter().map(|(s, _, _)| s).collect()
}

/// Slack, pixels, added to [`drop_duplicates`]'s distance before its
/// bounding-box test rejects a pair: far above the rounding of a sample
/// point or a projection (≈ 1e-13 px at image sizes), so the test never
/// rejects a pair the exact sample count would keep.
const BOX_SLACK_PX: f64 = 1.0;

/// A segment's axis-aligned bounding box.
#[derive(Clone, Copy, Debug)]
struct SegmentBox {
    min: [f64; 2],
    max: [f64; 2],
}

impl SegmentBox {
    fn of(s: &Segment) -> Self {
        SegmentBox {
            min: [s.a[0].min(s.b[0]), s.a[1].min(s.b[1])],
            max: [s.a[0].max(s.b[0]), s.a[1].max(s.b[1])],
        }
    }

    /// The largest per-axis gap between the two boxes (0 when they
    /// overlap): a lower bound on the distance of any point of one to
    /// any point of the other.
    fn gap(&self, o: &SegmentBox) -> f64 {
        let gx = (o.min[0] - self.max[0]).max(self.min[0] - o.max[0]);
        let gy = (o.min[1] - self.max[1]).max(self.min[1] - o.max[1]);
        gx.max(gy).max(0.0)
    }
}

/// `x.round() as i64` (halves away from zero) for |x| < 2³¹, without the
/// `roundf` call `f32::round` compiles to on baseline x86-64: the f32 is
/// exact as an f64, so [`round_f64`] rounds the same number.
#[inline]
fn round_half_away(x: f32) -> i64 {
    round_f64(x as f64) as i64
}

/// `x.round()` (halves away from zero, the sign of zero kept) without the
/// libm `round` call it compiles to on baseline x86-64, for |x| < 2³¹ (a
/// pixel coordinate); other values take `round` itself. Exact: truncation
/// is one conversion and `x - trunc(x)` is exact in f64.
#[inline]
fn round_f64(x: f64) -> f64 {
    if x.abs() < 2_147_483_648.0 {
        let t = x as i64;
        let frac = x - t as f64;
        let r = if frac >= 0.5 {
            t + 1
        } else if frac <= -0.5 {
            t - 1
        } else {
            t
        };
        (r as f64).copysign(x)
    } else {
        x.round()
    }
}

/// The horizontal and vertical image lines of an edge map, merged and
/// long enough.
pub fn detect_segments_from(
    edge: &GrayImage,
    grad: &Gradient,
    candidates: &[HoughLine],
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Segment> {
    let pieces: Vec<Segment> = candidates
        .iter()
        .flat_map(|l| segments_on(edge, grad, l, cfg, t))
        .map(|s| extend(&s, t.line_end_extension_px))
        .collect();
    let merged = merge_collinear(&drop_duplicates(pieces, cfg, t), cfg);
    let tol = cfg.line_angle_tolerance_deg;
    merged
        .into_iter()
        .filter(|s| {
            s.length() >= cfg.min_line_length_px
                && (s.is_horizontal(tol) || vertical.is_vertical(s, tol))
        })
        .collect()
}

/// The mean colour of a view's planes (one plane: grey, three: r, g, b)
/// at the samples `p + off·n` along a segment, every pixel, its first and
/// last `LINE_CONTRAST_OFFSET_PX` skipped (a corner's other face); `None`
/// when fewer than `LINE_CONTRAST_MIN_SAMPLES` fall inside the image.
fn side_mean(planes: &[GrayImage], s: &Segment, off: f64) -> Option<[f32; 3]> {
    let first = planes.first()?;
    let (w, h) = first.dimensions();
    let len = s.length();
    if len <= 0.0 {
        return None;
    }
    let u = [(s.b[0] - s.a[0]) / len, (s.b[1] - s.a[1]) / len];
    let n = [-u[1], u[0]];
    let mut sum = [0f64; 3];
    let mut count = 0usize;
    let mut t = LINE_CONTRAST_OFFSET_PX;
    while t <= len - LINE_CONTRAST_OFFSET_PX {
        let x = (s.a[0] + t * u[0] + off * n[0]).round();
        let y = (s.a[1] + t * u[1] + off * n[1]).round();
        t += WALK_STEP_PX;
        if x < 0.0 || y < 0.0 || x >= w as f64 || y >= h as f64 {
            continue;
        }
        let (x, y) = (x as u32, y as u32);
        for (k, acc) in sum.iter_mut().enumerate() {
            let p = planes
                .get(k)
                .filter(|p| p.dimensions() == (w, h))
                .unwrap_or(first);
            *acc += p.get_pixel(x, y)[0] as f64;
        }
        count += 1;
    }
    (count >= LINE_CONTRAST_MIN_SAMPLES).then(|| sum.map(|v| (v / count as f64) as f32))
}

/// The lines whose two sides differ in colour (the truth's
/// [`crate::synth::colour_distance`]: grey or hue) by at least
/// `line_min_contrast` (a fraction of the truth's `min_contrast_grey`),
/// the mean colours read `LINE_CONTRAST_OFFSET_PX` either side of the
/// line on the view's planes. The truth counts an edge only where the two
/// faces' shades differ by `min_contrast_grey`; a chain of floor grain
/// or noise edges that lines up, or a faint shading band, has the same
/// colour on both sides and is no line. A line too close to the border
/// to read both sides is kept. `line_min_contrast` 0 keeps every line.
pub fn keep_contrasted(
    segs: Vec<Segment>,
    planes: &[GrayImage],
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Segment> {
    let min = t.line_min_contrast * cfg.min_contrast_grey;
    if min <= 0.0 || planes.is_empty() {
        return segs;
    }
    segs.into_iter()
        .filter(|s| {
            match (
                side_mean(planes, s, LINE_CONTRAST_OFFSET_PX),
                side_mean(planes, s, -LINE_CONTRAST_OFFSET_PX),
            ) {
                (Some(a), Some(b)) => crate::synth::colour_distance(a, b) as f64 >= min,
                _ => true,
            }
        })
        .collect()
}

/// ⟨h⟩ and ⟨v⟩ of a view with the pure-Rust Hough transform: the lines of
/// [`segments`] that pass [`keep_contrasted`] on the view's planes.
pub fn count_hv_in(
    edge: &GrayImage,
    grad: &Gradient,
    planes: &[GrayImage],
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> (u32, u32) {
    let segs = keep_contrasted(segments(edge, grad, vertical, cfg, t), planes, cfg, t);
    count_segments(&segs, vertical, cfg)
}

/// Counts (h, v) from a list of segments: horizontal within the tolerance
/// of the image horizontal, vertical within it of the local vertical
/// (as the ground truth counts them).
pub fn count_segments(segs: &[Segment], vertical: &Vertical, cfg: &DetectorConfig) -> (u32, u32) {
    let tol = cfg.line_angle_tolerance_deg;
    let h = segs.iter().filter(|s| s.is_horizontal(tol)).count() as u32;
    let v = segs.iter().filter(|s| vertical.is_vertical(s, tol)).count() as u32;
    (h, v)
}

/// The counted horizontal and vertical lines of an edge map with the
/// pure-Rust Hough transform.
pub fn segments(
    edge: &GrayImage,
    grad: &Gradient,
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Segment> {
    let cands = hough_candidates(edge, vertical, cfg, t);
    detect_segments_from(edge, grad, &cands, vertical, cfg, t)
}

/// ⟨h⟩ and ⟨v⟩ of an edge map with the pure-Rust Hough transform, v about
/// `vertical`.
pub fn count_hv(
    edge: &GrayImage,
    grad: &Gradient,
    vertical: &Vertical,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> (u32, u32) {
    count_segments(&segments(edge, grad, vertical, cfg, t), vertical, cfg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    fn hl(angle: f64, r: f64) -> HoughLine {
        HoughLine {
            angle_deg: angle,
            r,
            votes: 1,
        }
    }

    #[test]
    fn vertical_line_at_0_and_179_degrees_is_one_line() {
        // x = 10 is (θ = 0°, r = 10); at θ = 179° the same line has
        // r ≈ −10 (cos 179° ≈ −1). Within 2° and 2 px they are the same.
        assert!(same_line(&hl(0.0, 10.0), &hl(179.0, -10.0), 2.0, 2.0));
        assert!(!same_line(&hl(0.0, 10.0), &hl(179.0, 10.0), 2.0, 2.0));
        let kept = cluster(
            vec![hl(0.0, 10.0), hl(179.0, -10.0), hl(90.0, 5.0)],
            (100, 100),
            &Vertical::image(),
            &DetectorConfig::default(),
            &DetectorTuning::default(),
        );
        assert_eq!(kept.len(), 2);
    }

    /// The defaults with the walk of issue #14 session 10: no gap
    /// bridging, no hop cut (the rules those tests are about).
    fn plain_walk() -> DetectorTuning {
        DetectorTuning {
            line_bridge_gap: 0.0,
            line_walk_max_hop_px: 0.0,
            ..Default::default()
        }
    }

    /// A `width` × 12 edge map with edge pixels on row y = 5 at `xs`, and
    /// the vertical gradient of a horizontal edge everywhere.
    fn row_edges(width: u32, xs: impl Iterator<Item = u32>) -> (GrayImage, Gradient) {
        let mut e = GrayImage::new(width, 12);
        for x in xs {
            e.put_pixel(x, 5, Luma([255]));
        }
        let n = (width * 12) as usize;
        let g = Gradient {
            width,
            height: 12,
            gx: vec![0.0; n],
            gy: vec![100.0; n],
        };
        (e, g)
    }

    #[test]
    fn a_line_with_a_wide_gap_is_two_segments() {
        // Pixels of row y = 5 at x in 0..=29 and 40..=69: a 10 px gap (> 4)
        // cuts the Hough line (90°, r = 5) into two segments of ~29 px.
        let (e, g) = row_edges(80, (0..30).chain(40..70));
        let segs = segments_on(
            &e,
            &g,
            &hl(90.0, 5.0),
            &DetectorConfig::default(),
            &plain_walk(),
        );
        assert_eq!(segs.len(), 2);
        // Bridged by default (10 px ≤ 4 × the merge gap): one.
        let bridged = segments_on(
            &e,
            &g,
            &hl(90.0, 5.0),
            &DetectorConfig::default(),
            &DetectorTuning::default(),
        );
        assert_eq!(bridged.len(), 1, "{bridged:?}");
        for s in &segs {
            assert!((s.length() - 29.0).abs() <= 1.0, "{s:?}");
        }
    }

    #[test]
    fn the_walk_cuts_at_holes_and_the_extension_bridges_short_ones() {
        // Row y = 5: x in 0..=19, a 1 px hole, 21..=39, a 3 px hole,
        // 43..=79. The walk (holes ≤ 1 px) gives two pieces, 0..39 and
        // 43..79; extended by 2 px at each end the 3 px hole closes and
        // they merge into one line of ~83 px (79 + 2 + 2).
        let (e, g) = row_edges(100, (0..20).chain(21..40).chain(43..80));
        let t = plain_walk();
        let cfg = DetectorConfig::default();
        let pieces = segments_on(&e, &g, &hl(90.0, 5.0), &cfg, &t);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        let lines = detect_segments_from(&e, &g, &[hl(90.0, 5.0)], &Vertical::image(), &cfg, &t);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!((lines[0].length() - 83.0).abs() <= 1.0, "{lines:?}");
        // Without the extension and with a merge gap of 2 px the 4 px
        // between the pieces' ends stay open: two lines (39 and 36 px).
        let t0 = DetectorTuning {
            line_end_extension_px: 0.0,
            ..t
        };
        let tight = DetectorConfig {
            line_merge_gap_px: 2.0,
            ..cfg
        };
        assert_eq!(
            detect_segments_from(&e, &g, &[hl(90.0, 5.0)], &Vertical::image(), &tight, &t0).len(),
            2
        );
    }

    #[test]
    fn bridging_joins_a_faint_gap_but_not_a_junction_or_a_sparse_chain() {
        // Row y = 5: x in 0..=39, a 10 px hole, 50..=89. Without bridging
        // the hole (10 > 4 + 2 × 2) keeps two lines; with gaps up to
        // 4 × line_merge_gap_px (16 px) bridged, one line of ~93 px
        // (89 + 2 + 2).
        let (e, g) = row_edges(100, (0..40).chain(50..90));
        let cfg = DetectorConfig::default();
        let off = plain_walk();
        let on = DetectorTuning {
            line_bridge_gap: 4.0,
            line_bridge_min_support: 0.6,
            ..off.clone()
        };
        let lines = |e: &GrayImage, g: &Gradient, t: &DetectorTuning| {
            detect_segments_from(e, g, &[hl(90.0, 5.0)], &Vertical::image(), &cfg, t)
        };
        assert_eq!(lines(&e, &g, &off).len(), 2);
        let one = lines(&e, &g, &on);
        assert_eq!(one.len(), 1, "{one:?}");
        assert!((one[0].length() - 93.0).abs() <= 1.0, "{one:?}");
        // An edge pixel in the gap of the line's own direction (a noisy
        // piece of it) still lets it bridge.
        let mut noisy = e.clone();
        noisy.put_pixel(45, 6, Luma([255]));
        assert_eq!(lines(&noisy, &g, &on).len(), 1);
        // An edge crossing the gap (a junction: a vertical edge at x = 45,
        // its gradient horizontal) keeps the two apart.
        let mut junction = e.clone();
        let mut jg = g.clone();
        for y in 0..12 {
            junction.put_pixel(45, y, Luma([255]));
            let i = (y * 100 + 45) as usize;
            jg.gx[i] = 100.0;
            jg.gy[i] = 0.0;
        }
        assert_eq!(lines(&junction, &jg, &on).len(), 2);
        // Too little support over the joined span (under 0.6): pieces of
        // 4 pixels with 9-px holes are no line, bridged or not.
        let (sparse, _) = row_edges(100, (0..90).filter(|x| x % 13 < 4));
        assert!(lines(&sparse, &g, &off).is_empty());
        assert!(lines(&sparse, &g, &on).is_empty());
    }

    #[test]
    fn bridging_joins_pieces_of_one_direction_only() {
        // A straight piece (t 0..=29 on y = 5) and, beyond an 8 px gap, a
        // piece of 15 px (t 38..=52): on y = 5 it is one edge; turned 4°
        // (a facet of a curved outline, within 0.8 px of the joined axis,
        // so the straightness test alone passes it) it is not. A piece
        // under 8 px has no direction of its own and joins either way.
        let run = |t0: i32, t1: i32, deg: f64| -> Vec<(f64, [f64; 2])> {
            let k = deg.to_radians().tan();
            (t0..=t1)
                .map(|t| (t as f64, [t as f64, 5.0 + (t - t0) as f64 * k]))
                .collect()
        };
        let joined = |b: Vec<(f64, [f64; 2])>| {
            bridge_runs(vec![run(0, 29, 0.0), b], 16.0, 0.75, 2.0, |_, _| true).len()
        };
        assert_eq!(joined(run(38, 52, 0.0)), 1);
        assert_eq!(joined(run(38, 52, 4.0)), 2);
        assert_eq!(joined(run(38, 43, 4.0)), 1);
        // The angle test alone: the turned piece is within the residual.
        assert!(straight(&run(0, 29, 0.0), &run(38, 52, 4.0)));
        assert!(!same_direction(&run(0, 29, 0.0), &run(38, 52, 4.0), 2.0));
    }

    #[test]
    fn a_run_that_hops_to_a_parallel_edge_is_cut() {
        // Two horizontal edges 3 px apart (rows 4 and 7): x in 0..=29 on
        // row 4, 30..=59 on row 7. The walk along y = 5.5 (band widened
        // to ±2 px) takes both as one run and fits a chord between them; with line_walk_max_hop_px 1.5 the jump across
        // cuts it into the two edges, each at 0°.
        let mut e = GrayImage::new(80, 12);
        for x in 0..30 {
            e.put_pixel(x, 4, Luma([255]));
        }
        for x in 30..60 {
            e.put_pixel(x, 7, Luma([255]));
        }
        let n = 80 * 12;
        let g = Gradient {
            width: 80,
            height: 12,
            gx: vec![0.0; n],
            gy: vec![100.0; n],
        };
        let cfg = DetectorConfig::default();
        let t = DetectorTuning {
            line_band_px: 2.0,
            ..plain_walk()
        };
        let l = hl(90.0, 5.5);
        let joined = segments_on(&e, &g, &l, &cfg, &t);
        assert_eq!(joined.len(), 1, "{joined:?}");
        assert!(joined[0].angle_deg().min(180.0 - joined[0].angle_deg()) > 2.0);
        let cut = segments_on(
            &e,
            &g,
            &l,
            &cfg,
            &DetectorTuning {
                line_walk_max_hop_px: 1.5,
                ..t
            },
        );
        assert_eq!(cut.len(), 2, "{cut:?}");
        for s in &cut {
            assert!(s.angle_deg().min(180.0 - s.angle_deg()) < 0.5, "{s:?}");
        }
    }

    #[test]
    fn the_vertical_follows_the_cameras_vanishing_point() {
        let cam = TurntableCamera {
            projection: Projection::Perspective,
            ..Default::default()
        };
        let v = Vertical::from_camera(&cam, cam.width, cam.height);
        for (x, y) in [(0.0, 0.0), (319.0, 10.0), (160.0, 120.0), (40.0, 230.0)] {
            let want = cam.local_vertical_deg(x, y);
            assert!((v.angle_at(x, y) - want).abs() < 1e-9, "({x}, {y})");
        }
        // The default camera leans the verticals by 8.6° at the top
        // corners and 11.1° at the bottom ones; the orthographic camera
        // not at all.
        assert!((v.max_lean_deg(320, 240) - 11.1).abs() < 0.1, "{v:?}");
        let ortho = Vertical::from_camera(&TurntableCamera::default(), 320, 240);
        assert_eq!(ortho, Vertical::image());
        // A view cut at (100, 50) sees the same direction at the cut pixel.
        let cut = v.shifted(100.0, 50.0);
        assert!((cut.angle_at(0.0, 0.0) - v.angle_at(100.0, 50.0)).abs() < 1e-9);
        // Twice the size: the same angles at the scaled pixels.
        let big = Vertical::from_camera(&cam, 640, 480);
        assert!((big.angle_at(20.0, 40.0) - v.angle_at(10.0, 20.0)).abs() < 1e-9);
    }

    #[test]
    fn a_leaning_vertical_edge_counts_only_about_the_local_vertical() {
        // A 60 px edge leaning 7° off the image vertical, drawn with its
        // gradient along its normal: with the vanishing point the lines
        // through it lean that way too, without it the edge is outside
        // the 5° tolerance.
        let (w, h) = (120u32, 100u32);
        let lean = 7f64.to_radians();
        let mut e = GrayImage::new(w, h);
        let n = (w * h) as usize;
        let (mut gx, mut gy) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..60 {
            let y = 20.0 + k as f64;
            let x = 60.0 + (y - 50.0) * lean.tan();
            let (xi, yi) = (x.round() as u32, y as u32);
            e.put_pixel(xi, yi, Luma([255]));
            let i = (yi * w + xi) as usize;
            gx[i] = 100.0 * lean.cos() as f32;
            gy[i] = -100.0 * lean.sin() as f32;
        }
        let g = Gradient {
            width: w,
            height: h,
            gx,
            gy,
        };
        let cfg = DetectorConfig::default();
        let t = DetectorTuning::default();
        // Vanishing point below the image, on the edge's line.
        let vp = [60.0 + 1000.0 * lean.tan(), 1050.0];
        let leaning = Vertical {
            vanishing_point: Some(vp),
        };
        assert_eq!(count_hv(&e, &g, &leaning, &cfg, &t), (0, 1));
        assert_eq!(count_hv(&e, &g, &Vertical::image(), &cfg, &t), (0, 0));
    }

    #[test]
    fn a_line_counts_only_where_its_two_sides_differ_by_the_contrast() {
        // Left half 100, right half 100 + step: a vertical line at x = 40.
        let plane =
            |step: u8| GrayImage::from_fn(80, 60, |x, _| Luma([100 + step * (x >= 40) as u8]));
        let line = Segment {
            a: [39.5, 5.0],
            b: [39.5, 55.0],
        };
        let cfg = DetectorConfig::default();
        let mut t = DetectorTuning {
            line_min_contrast: 1.0,
            ..Default::default()
        };
        let kept = |step: u8, t: &DetectorTuning| {
            keep_contrasted(vec![line], &[plane(step)], &cfg, t).len()
        };
        assert_eq!(kept(40, &t), 1, "a step of 40 is a line");
        assert_eq!(kept(0, &t), 0, "no step, no line");
        assert_eq!(kept(10, &t), 0, "a step below the truth's 14 is no line");
        t.line_min_contrast = 0.5;
        assert_eq!(
            kept(10, &t),
            1,
            "half the truth's contrast admits a step of 10"
        );
        t.line_min_contrast = 0.0;
        assert_eq!(kept(0, &t), 1, "0: every line counts");
        // Too near the border to read a side: kept.
        let edge_line = Segment {
            a: [0.5, 5.0],
            b: [0.5, 55.0],
        };
        t.line_min_contrast = 1.0;
        assert_eq!(
            keep_contrasted(vec![edge_line], &[plane(0)], &cfg, &t).len(),
            1
        );
    }

    /// [`drop_duplicates`] as first written: every sample of every pair,
    /// the angles recomputed per pair. The reference the fast one must
    /// equal.
    fn drop_duplicates_reference(
        mut segs: Vec<Segment>,
        cfg: &DetectorConfig,
        t: &DetectorTuning,
    ) -> Vec<Segment> {
        segs.sort_by(|x, y| y.length().total_cmp(&x.length()));
        let near = cfg.line_merge_distance_px * t.line_duplicate_fraction + t.line_band_px;
        let mut kept: Vec<Segment> = Vec::new();
        for s in segs {
            let n = (s.length() / 2.0).ceil().max(1.0) as usize;
            let dup = kept.iter().any(|k| {
                let d = (k.angle_deg() - s.angle_deg()).rem_euclid(180.0);
                if d.min(180.0 - d) > cfg.line_angle_tolerance_deg {
                    return false;
                }
                let close = (0..=n)
                    .filter(|&i| {
                        let f = i as f64 / n as f64;
                        let p = [
                            s.a[0] + f * (s.b[0] - s.a[0]),
                            s.a[1] + f * (s.b[1] - s.a[1]),
                        ];
                        point_segment_distance(p, k) <= near
                    })
                    .count();
                close as f64 > DUPLICATE_OVERLAP * (n + 1) as f64
            });
            if !dup {
                kept.push(s);
            }
        }
        kept
    }

    proptest::proptest! {
        /// `round_half_away` is `f32::round` on the Hough votes' range,
        /// halves and negative values included.
        #[test]
        fn round_half_away_is_round(x in -20000.0f32..20000.0, half in -20000i32..20000) {
            proptest::prop_assert_eq!(round_half_away(x), x.round() as i64);
            let h = half as f32 + 0.5;
            proptest::prop_assert_eq!(round_half_away(h), h.round() as i64);
            proptest::prop_assert_eq!(round_half_away(-h), (-h).round() as i64);
        }

        /// `round_f64` is `f64::round` bit for bit (the sign of zero too),
        /// in and beyond its fast range.
        #[test]
        fn round_f64_is_round(x in -5000.0f64..5000.0, half in -5000i32..5000, pick in 0u8..8) {
            let x = match pick {
                0 => -0.0,
                1 => -0.3,
                2 => 3.0e9,
                3 => f64::NAN,
                _ => x,
            };
            proptest::prop_assert_eq!(round_f64(x).to_bits(), x.round().to_bits());
            let h = half as f64 + 0.5;
            proptest::prop_assert_eq!(round_f64(h).to_bits(), h.round().to_bits());
            proptest::prop_assert_eq!(round_f64(-h).to_bits(), (-h).round().to_bits());
        }
    }

    proptest::proptest! {
        /// The bounding-box test and the early stops change no decision:
        /// near-parallel, overlapping, touching and far segments alike.
        #[test]
        fn drop_duplicates_equals_the_exhaustive_test(
            raw in proptest::collection::vec(
                (0.0f64..60.0, 0.0f64..60.0, -30.0f64..30.0, -3.0f64..3.0, 0u8..3),
                0..40,
            ),
        ) {
            // Mostly horizontal and vertical pieces near each other (the
            // duplicates the function exists for), some at any angle.
            let segs: Vec<Segment> = raw
                .iter()
                .map(|&(x, y, len, skew, kind)| {
                    let b = match kind {
                        0 => [x + len, y + skew],
                        1 => [x + skew, y + len],
                        _ => [x + len, y + len * skew],
                    };
                    Segment { a: [x, y], b }
                })
                .collect();
            let cfg = DetectorConfig::default();
            let t = DetectorTuning::default();
            let fast = drop_duplicates(segs.clone(), &cfg, &t);
            let slow = drop_duplicates_reference(segs, &cfg, &t);
            proptest::prop_assert_eq!(
                fast.iter().map(|s| (s.a, s.b)).collect::<Vec<_>>(),
                slow.iter().map(|s| (s.a, s.b)).collect::<Vec<_>>()
            );
        }
    }
}
