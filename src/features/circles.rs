//! Circles (⟨c⟩): a gradient Hough transform written here, because no
//! maintained pure-Rust crate has one (imageproc has only the line
//! transform).
//!
//! 1. Centre voting: every edge pixel votes along its gradient direction,
//!    both ways, at every radius in [r_min, r_max].
//! 2. Centre peaks: local maxima of the (3×3 box-smoothed) accumulator with
//!    enough votes, strongest first, each at least
//!    [`centre_min_distance`] from a stronger one.
//! 3. Radius support: for each peak, the edge pixels whose gradient points
//!    along the radial direction are binned by distance; the radius whose
//!    band (± `circle_radius_tolerance`) covers the most angular sectors
//!    wins, and the circle is accepted when that coverage reaches
//!    `circle_min_coverage`.
//! 4. Duplicate suppression: a circle whose centre and radius are close to
//!    a better-supported one is dropped.

use image::GrayImage;

use super::config::DetectorConfig;
use super::edges::Gradient;
use super::tuning::DetectorTuning;

/// Angular sectors about a centre used to measure coverage (at most).
const SECTORS: usize = 72;
/// Arc length (pixels) of one coverage sector at least: a circle of radius
/// r has only ~2πr edge pixels, so a fixed 72 sectors could never be
/// covered by a small circle (r = 6 has 38 pixels); the sector count is
/// 2πr / this, clamped to [`MIN_SECTORS`, `SECTORS`].
const SECTOR_ARC_PX: f64 = 2.0;
/// Fewest coverage sectors.
const MIN_SECTORS: usize = 12;
/// Radius bins per pixel in the radius search.
const RADIUS_STEP_PX: f64 = 1.0;
/// At most this many centre peaks are examined (strongest first).
const MAX_PEAKS: usize = 64;
/// Half-size of the window in which a centre peak must be the maximum.
const PEAK_WINDOW: i64 = 3;
/// Relative margin of the squared-distance pre-test in [`best_radius`]:
/// far above the rounding error of `hypot` and of a sum of two squares
/// (a few 10⁻¹⁶), so the pre-test rejects only pixels that the `hypot`
/// test rejects too.
const HYPOT_MARGIN: f64 = 1e-9;

/// A detected circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre x, pixels.
    pub x: f64,
    /// Centre y, pixels.
    pub y: f64,
    /// Radius, pixels.
    pub r: f64,
    /// Fraction of angular sectors with support.
    pub coverage: f64,
}

/// The radius range searched: [max(circle_min_radius_px, 2),
/// circle_max_radius_fraction × min(w, h) / 2].
pub fn radius_range(
    width: u32,
    height: u32,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> (f64, f64) {
    let rmin = cfg.circle_min_radius_px.max(2.0);
    let rmax = t.circle_max_radius_fraction * width.min(height) as f64 / 2.0;
    (rmin, rmax)
}

/// The circles of an image from its Canny edge map and Sobel gradients
/// (same size), best supported first.
pub fn detect(
    edge: &GrayImage,
    grad: &Gradient,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<Circle> {
    let (w, h) = (edge.width() as usize, edge.height() as usize);
    if w == 0 || h == 0 || grad.width as usize != w || grad.height as usize != h {
        return Vec::new();
    }
    // The vote cells are u32s (with the spare one past the image); an
    // image of 2³² pixels or more (a 16 GiB accumulator) has no circles.
    if w as u64 * h as u64 >= u64::from(u32::MAX) {
        return Vec::new();
    }
    let (rmin, rmax) = radius_range(edge.width(), edge.height(), cfg, t);
    if rmax < rmin {
        return Vec::new();
    }
    let pts = edge_points(edge, grad);
    if pts.is_empty() {
        return Vec::new();
    }

    // 1. Centre voting: per edge pixel, the cells of all its votes first
    // (branch-free, `vote_cell`), then the increments; a vote outside the
    // image goes to one spare cell past the end.
    let mut acc = vec![0u32; w * h + 1];
    let n_r = ((rmax - rmin) / RADIUS_STEP_PX).floor() as usize + 1;
    let radii: Vec<f64> = (0..n_r).map(|k| rmin + k as f64 * RADIUS_STEP_PX).collect();
    vote(&mut acc, &pts, &radii, w, h);
    acc.truncate(w * h);
    // 3×3 box smoothing (votes of a real centre scatter by rounding),
    // clamped at the border: separable integer sums, the same totals.
    let mut rows = vec![0u32; w * h];
    for (src, dst) in acc.chunks_exact(w).zip(rows.chunks_exact_mut(w)) {
        // The pixel and its neighbours inside the row: shifted adds.
        dst.copy_from_slice(src);
        for (d, &v) in dst[1..].iter_mut().zip(src) {
            *d += v;
        }
        for (d, &v) in dst.iter_mut().zip(&src[1..]) {
            *d += v;
        }
    }
    let mut sm = vec![0u32; w * h];
    for y in 0..h {
        let out = &mut sm[y * w..(y + 1) * w];
        for yy in y.saturating_sub(1)..=(y + 1).min(h - 1) {
            for (o, &v) in out.iter_mut().zip(&rows[yy * w..(yy + 1) * w]) {
                *o += v;
            }
        }
    }

    // 2. Centre peaks.
    let min_votes = (t.circle_centre_votes_per_px * std::f64::consts::TAU * rmin).max(1.0) as u32;
    let mut peaks: Vec<(u32, usize, usize)> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let v = sm[y * w + x];
            if v < min_votes {
                continue;
            }
            let mut is_max = true;
            'win: for dy in -PEAK_WINDOW..=PEAK_WINDOW {
                for dx in -PEAK_WINDOW..=PEAK_WINDOW {
                    let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                    if (dx, dy) == (0, 0) || xx < 0 || yy < 0 || xx >= w as i64 || yy >= h as i64 {
                        continue;
                    }
                    let u = sm[yy as usize * w + xx as usize];
                    // Ties go to the first pixel in raster order.
                    if u > v || (u == v && (dy < 0 || (dy == 0 && dx < 0))) {
                        is_max = false;
                        break 'win;
                    }
                }
            }
            if is_max {
                peaks.push((v, x, y));
            }
        }
    }
    peaks.sort_by(|a, b| b.0.cmp(&a.0).then(a.2.cmp(&b.2)).then(a.1.cmp(&b.1)));
    // Centres closer than `centre_min_distance(rmin)` to a stronger one
    // are dropped, as OpenCV's HoughCircles does with its `minDist`.
    let min_dist = centre_min_distance(rmin);
    let mut centres: Vec<(f64, f64)> = Vec::new();
    for &(_, x, y) in &peaks {
        let (x, y) = (x as f64, y as f64);
        if centres
            .iter()
            .all(|&(kx, ky)| (kx - x).hypot(ky - y) >= min_dist)
        {
            centres.push((x, y));
            if centres.len() == MAX_PEAKS {
                break;
            }
        }
    }
    verify(&pts, &centres, rmin, rmax, t)
}

/// Step 1's votes of every edge point `pts` at every radius into `acc`
/// (`w`·`h` cells and the spare one): the AVX2 build of [`vote_plain`]
/// where the CPU has it ([`crate::features::edges::has_avx2`]; the same
/// f64 operations, so the same cells).
fn vote(acc: &mut [u32], pts: &[(f64, f64, f64, f64)], radii: &[f64], w: usize, h: usize) {
    #[cfg(target_arch = "x86_64")]
    if super::edges::has_avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        return unsafe { vote_avx2(acc, pts, radii, w, h) };
    }
    vote_plain(acc, pts, radii, w, h)
}

/// [`vote_plain`] compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn vote_avx2(acc: &mut [u32], pts: &[(f64, f64, f64, f64)], radii: &[f64], w: usize, h: usize) {
    vote_plain(acc, pts, radii, w, h)
}

/// [`vote`] for any CPU: per edge point, the cells of all its votes
/// first (branch-free, [`vote_cell`]), then the increments.
#[inline(always)]
fn vote_plain(acc: &mut [u32], pts: &[(f64, f64, f64, f64)], radii: &[f64], w: usize, h: usize) {
    let mut cells = vec![0u32; 2 * radii.len()];
    let spare = (acc.len() - 1) as u32;
    for &(x, y, ux, uy) in pts {
        for (c, &r) in cells.chunks_exact_mut(2).zip(radii) {
            // x ± r·ux: the same value as x + (±1 · r) · ux.
            let (du, dv) = (r * ux, r * uy);
            c[0] = vote_cell(x - du, y - dv, w, h, spare);
            c[1] = vote_cell(x + du, y + dv, w, h, spare);
        }
        for &c in &cells {
            acc[c as usize] += 1;
        }
    }
}

/// The accumulator cell of a vote at (vx, vy), `w`×`h` row-major, or
/// `spare` (the cell past them, `w · h`) when it falls outside: the cell of (`round_i64(vx)`,
/// `round_i64(vy)`) when both are in the image. Rounding half away from
/// zero puts v in [0, n) exactly when −½ < v < n − ½ (both bounds exact
/// in f64); there v.max(0) truncated is t ≥ 0 and the rounding is t plus
/// one when the fraction reaches ½ (for −½ < v < 0 both give 0). No
/// branch, so that the vote loop does not mispredict on the border.
#[inline(always)]
fn vote_cell(vx: f64, vy: f64, w: usize, h: usize, spare: u32) -> u32 {
    let inside = vx > -0.5 && vy > -0.5 && vx < w as f64 - 0.5 && vy < h as f64 - 0.5;
    let round = |v: f64, n: usize| {
        // Clamped into [0, n) first so that the conversion is exact and
        // in range also for the votes outside (their cell is discarded).
        let c = v.max(0.0).min(n as f64 - 1.0);
        // SAFETY: `c` is a number in [0, n − 1] (`max` returns 0 for
        // NaN) and n is an image side (< 2³¹): its truncation fits an
        // i32. Unlike the checked cast, this converts four lanes at once.
        let t = unsafe { c.to_int_unchecked::<i32>() };
        (t + i32::from(c - t as f64 >= 0.5)).min(n as i32 - 1) as u32
    };
    let cell = round(vy, h) * w as u32 + round(vx, w);
    if inside {
        cell
    } else {
        spare
    }
}

/// `v.round() as i64` (half away from zero) for |v| < 2⁵², without the
/// libm call `f64::round` is on the baseline x86-64 target: the
/// truncation t moved by one when the fraction v − t (exact) reaches ½.
/// (The reference of [`vote_cell`]'s rounding; the vote loop used it.)
#[cfg(test)]
fn round_i64(v: f64) -> i64 {
    let t = v as i64;
    let f = v - t as f64;
    t + i64::from(f >= 0.5) - i64::from(f <= -0.5)
}

/// Smallest distance (pixels) between two circle centres: twice the
/// smallest radius searched. Both backends use it (OpenCV's HoughCircles
/// as its `minDist`), so a stronger centre hides the weaker ones around it
/// — the scatter of votes that noise leaves near a real rim.
pub fn centre_min_distance(rmin: f64) -> f64 {
    (2.0 * rmin).max(1.0)
}

/// Edge pixels with a usable gradient: (x, y, unit gradient x, y).
pub fn edge_points(edge: &GrayImage, grad: &Gradient) -> Vec<(f64, f64, f64, f64)> {
    let w = edge.width() as usize;
    if grad.width != edge.width() || grad.height != edge.height() {
        return Vec::new();
    }
    edge.enumerate_pixels()
        .filter(|(_, _, p)| p[0] > 0)
        .filter_map(|(x, y, _)| {
            let i = y as usize * w + x as usize;
            let m = grad.magnitude(i) as f64;
            (m > 0.0).then(|| {
                (
                    x as f64,
                    y as f64,
                    grad.gx[i] as f64 / m,
                    grad.gy[i] as f64 / m,
                )
            })
        })
        .collect()
}

/// Steps 3 and 4 for candidate centres from any centre detector (ours or
/// OpenCV's HoughCircles): radius support, acceptance by coverage,
/// duplicate suppression.
pub fn verify(
    pts: &[(f64, f64, f64, f64)],
    centres: &[(f64, f64)],
    rmin: f64,
    rmax: f64,
    t: &DetectorTuning,
) -> Vec<Circle> {
    let cos_tol = t.circle_gradient_tolerance_deg.to_radians().cos();
    let mut found = Vec::new();
    for &(cx, cy) in centres {
        if let Some(c) = best_radius(cx, cy, pts, rmin, rmax, cos_tol, t) {
            if c.coverage >= t.circle_min_coverage {
                found.push(c);
            }
        }
    }
    // 4. Duplicate suppression.
    found.sort_by(|a, b| b.coverage.total_cmp(&a.coverage).then(a.r.total_cmp(&b.r)));
    let mut kept: Vec<Circle> = Vec::new();
    let f = t.circle_duplicate_fraction;
    for c in found {
        let dup = kept.iter().any(|k| {
            let rs = k.r.min(c.r);
            (k.x - c.x).hypot(k.y - c.y) < f * rs + 1.0 && (k.r - c.r).abs() < f * k.r.max(c.r)
        });
        if !dup {
            kept.push(c);
        }
    }
    kept
}

/// The best-covered radius about centre (cx, cy).
fn best_radius(
    cx: f64,
    cy: f64,
    pts: &[(f64, f64, f64, f64)],
    rmin: f64,
    rmax: f64,
    cos_tol: f64,
    t: &DetectorTuning,
) -> Option<Circle> {
    // Supporting pixels: distance and sector.
    let lo = rmin * (1.0 - t.circle_radius_tolerance);
    let hi = rmax * (1.0 + t.circle_radius_tolerance);
    let lo1 = lo.max(1.0);
    // Squared distances surely outside [lo1, hi] (a margin of 10⁻⁹ over
    // the few ulps by which `hypot` and the squared sum can differ), so
    // that most pixels are rejected without `hypot` (a libm call): the
    // pixels kept, and their distances, are those of the `hypot` test.
    let (lo2, hi2) = (
        (lo1 * (1.0 - HYPOT_MARGIN)).powi(2),
        (hi * (1.0 + HYPOT_MARGIN)).powi(2),
    );
    let mut sup: Vec<(f64, f64)> = Vec::new();
    for &(x, y, ux, uy) in pts {
        let (dx, dy) = (x - cx, y - cy);
        let d2 = dx * dx + dy * dy;
        if d2 < lo2 || d2 > hi2 {
            continue;
        }
        let d = dx.hypot(dy);
        if d < lo1 || d > hi {
            continue;
        }
        let cos = ((dx * ux + dy * uy) / d).abs();
        if cos < cos_tol {
            continue;
        }
        let a = dy.atan2(dx).rem_euclid(std::f64::consts::TAU);
        sup.push((d, a / std::f64::consts::TAU));
    }
    if sup.is_empty() {
        return None;
    }
    // By distance, so that each radius's band is one run of `sup` (d − r
    // grows with d; the sectors marked do not depend on the order).
    sup.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n_r = ((rmax - rmin) / RADIUS_STEP_PX).floor() as usize + 1;
    let mut best: Option<Circle> = None;
    let mut sectors = [false; SECTORS];
    for k in 0..n_r {
        let r = rmin + k as f64 * RADIUS_STEP_PX;
        let band = (t.circle_radius_tolerance * r).max(1.0);
        let n_sec =
            ((std::f64::consts::TAU * r / SECTOR_ARC_PX) as usize).clamp(MIN_SECTORS, SECTORS);
        sectors.iter_mut().for_each(|s| *s = false);
        // The run with |d − r| ≤ band: −band ≤ d − r ≤ band.
        let start = sup.partition_point(|&(d, _)| d - r < -band);
        let end = start + sup[start..].partition_point(|&(d, _)| d - r <= band);
        for &(_, frac) in &sup[start..end] {
            sectors[(frac * n_sec as f64) as usize % n_sec] = true;
        }
        let cov = sectors[..n_sec].iter().filter(|&&s| s).count() as f64 / n_sec as f64;
        // Prefer the larger coverage; on ties the smaller radius.
        if best.is_none_or(|b| cov > b.coverage) {
            best = Some(Circle {
                x: cx,
                y: cy,
                r,
                coverage: cov,
            });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_range_follows_the_image() {
        // 320×240: r_max = 0.5 × 240 / 2 = 60; r_min = 6 (the default).
        let (lo, hi) = radius_range(
            320,
            240,
            &DetectorConfig::default(),
            &DetectorTuning::default(),
        );
        assert_eq!((lo, hi), (6.0, 60.0));
    }

    #[test]
    fn vote_cell_is_the_rounded_vote_when_inside() {
        let (w, h) = (7usize, 5usize);
        let mut vals: Vec<f64> = vec![-0.5, 0.5, 6.5, 4.5, -0.49999999999999994, 0.0, 6.0];
        for k in -4..=10 {
            let c = k as f64 - 0.5;
            vals.extend([c.next_down(), c, c.next_up()]);
        }
        let mut s = 11u64;
        for _ in 0..2_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            vals.push(((s >> 11) as f64 / (1u64 << 53) as f64) * 12.0 - 3.0);
        }
        for &vx in &vals {
            for &vy in vals.iter().step_by(7) {
                let (cx, cy) = (round_i64(vx), round_i64(vy));
                let want = if cx >= 0 && cy >= 0 && cx < w as i64 && cy < h as i64 {
                    cy as usize * w + cx as usize
                } else {
                    w * h
                };
                assert_eq!(
                    vote_cell(vx, vy, w, h, (w * h) as u32),
                    want as u32,
                    "{vx} {vy}"
                );
            }
        }
    }

    /// Step 1 as it was: usize cells from `round_i64` and a bounds test
    /// per vote (the reference of the test below).
    fn vote_reference(pts: &[(f64, f64, f64, f64)], radii: &[f64], w: usize, h: usize) -> Vec<u32> {
        let mut acc = vec![0u32; w * h + 1];
        for &(x, y, ux, uy) in pts {
            for &r in radii {
                for s in [-1.0, 1.0] {
                    let (vx, vy) = (round_i64(x + s * r * ux), round_i64(y + s * r * uy));
                    let inside = vx >= 0 && vy >= 0 && vx < w as i64 && vy < h as i64;
                    acc[if inside {
                        vy as usize * w + vx as usize
                    } else {
                        w * h
                    }] += 1;
                }
            }
        }
        acc
    }

    proptest::proptest! {
        /// The branch-free votes (AVX2 where the CPU has it, and the
        /// baseline loop) fill the accumulator as the plain rounding and
        /// bounds test did: random edge points and directions, votes in
        /// and out of the image.
        #[test]
        fn votes_are_the_rounded_votes(seed in 0u64..2_000, n in 1usize..60, w in 1usize..50, h in 1usize..40) {
            let mut s = seed;
            let mut u = || {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            let pts: Vec<(f64, f64, f64, f64)> = (0..n)
                .map(|_| {
                    let a = u() * std::f64::consts::TAU;
                    ((u() * w as f64).floor(), (u() * h as f64).floor(), a.cos(), a.sin())
                })
                .collect();
            let radii: Vec<f64> = (0..25).map(|k| 2.0 + k as f64 * 0.75).collect();
            let want = vote_reference(&pts, &radii, w, h);
            let mut acc = vec![0u32; w * h + 1];
            vote(&mut acc, &pts, &radii, w, h);
            proptest::prop_assert_eq!(&acc, &want);
            let mut plain = vec![0u32; w * h + 1];
            vote_plain(&mut plain, &pts, &radii, w, h);
            proptest::prop_assert_eq!(&plain, &want);
        }
    }

    #[test]
    fn round_i64_is_f64_round() {
        let mut s = 7u64;
        let mut vals = vec![
            -0.5,
            0.5,
            -1.5,
            1.5,
            2.5,
            -0.49999999999999994,
            0.49999999999999994,
        ];
        for _ in 0..10_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            vals.push((u - 0.5) * 1000.0);
            vals.push(((u * 2000.0).round() - 1000.0) / 2.0);
        }
        for v in vals {
            assert_eq!(round_i64(v), v.round() as i64, "{v}");
        }
    }
    /// [`best_radius`] as it was before its squared-distance pre-test and
    /// its sorted radius scan (the reference of the test below).
    #[allow(clippy::too_many_arguments)]
    fn best_radius_reference(
        cx: f64,
        cy: f64,
        pts: &[(f64, f64, f64, f64)],
        rmin: f64,
        rmax: f64,
        cos_tol: f64,
        t: &DetectorTuning,
    ) -> Option<Circle> {
        // Supporting pixels: distance and sector.
        let lo = rmin * (1.0 - t.circle_radius_tolerance);
        let hi = rmax * (1.0 + t.circle_radius_tolerance);
        let mut sup: Vec<(f64, f64)> = Vec::new();
        for &(x, y, ux, uy) in pts {
            let (dx, dy) = (x - cx, y - cy);
            let d = dx.hypot(dy);
            if d < lo.max(1.0) || d > hi {
                continue;
            }
            let cos = ((dx * ux + dy * uy) / d).abs();
            if cos < cos_tol {
                continue;
            }
            let a = dy.atan2(dx).rem_euclid(std::f64::consts::TAU);
            sup.push((d, a / std::f64::consts::TAU));
        }
        if sup.is_empty() {
            return None;
        }
        let n_r = ((rmax - rmin) / RADIUS_STEP_PX).floor() as usize + 1;
        let mut best: Option<Circle> = None;
        let mut sectors = [false; SECTORS];
        for k in 0..n_r {
            let r = rmin + k as f64 * RADIUS_STEP_PX;
            let band = (t.circle_radius_tolerance * r).max(1.0);
            let n_sec =
                ((std::f64::consts::TAU * r / SECTOR_ARC_PX) as usize).clamp(MIN_SECTORS, SECTORS);
            sectors.iter_mut().for_each(|s| *s = false);
            for &(d, frac) in &sup {
                if (d - r).abs() <= band {
                    sectors[(frac * n_sec as f64) as usize % n_sec] = true;
                }
            }
            let cov = sectors[..n_sec].iter().filter(|&&s| s).count() as f64 / n_sec as f64;
            // Prefer the larger coverage; on ties the smaller radius.
            if best.is_none_or(|b| cov > b.coverage) {
                best = Some(Circle {
                    x: cx,
                    y: cy,
                    r,
                    coverage: cov,
                });
            }
        }
        best
    }

    proptest::proptest! {
        /// The pre-tested, sorted radius search finds the circle the
        /// plain one does, bit for bit: random edge pixels (on a ring and
        /// scattered), integer and fractional centres.
        #[test]
        fn best_radius_is_the_plain_search(seed in 0u64..5_000, n in 1usize..300, frac in proptest::bool::ANY) {
            let mut s = seed;
            let mut u = || {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            let (cx, cy) = (40.0 + (u() * 40.0).floor(), 30.0 + (u() * 30.0).floor());
            let (cx, cy) = if frac { (cx + u(), cy + u()) } else { (cx, cy) };
            let r0 = 6.0 + u() * 30.0;
            let pts: Vec<(f64, f64, f64, f64)> = (0..n)
                .map(|i| {
                    let a = u() * std::f64::consts::TAU;
                    let (x, y) = if i % 3 == 0 {
                        ((u() * 160.0).floor(), (u() * 120.0).floor())
                    } else {
                        ((cx + r0 * a.cos()).round(), (cy + r0 * a.sin()).round())
                    };
                    let g = a + (u() - 0.5) * 0.6;
                    (x, y, g.cos(), g.sin())
                })
                .collect();
            let t = DetectorTuning::default();
            let cos_tol = t.circle_gradient_tolerance_deg.to_radians().cos();
            let a = best_radius(cx, cy, &pts, 6.0, 60.0, cos_tol, &t);
            let b = best_radius_reference(cx, cy, &pts, 6.0, 60.0, cos_tol, &t);
            proptest::prop_assert_eq!(a, b);
        }
    }
}
