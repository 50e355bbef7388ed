//! Exact ground truth: the feature vector an ideal detector would report,
//! computed from the scene geometry, never from the rendered pixels.
//!
//! - h, v: visible crease and silhouette edges of the mesh, projected;
//!   collinear pieces merged into one image line; a line counts when it is
//!   within the angle tolerance of horizontal or vertical and at least the
//!   minimum length ([`DetectorConfig`]).
//! - c: declared circular rims seen nearly face-on, mostly visible, and not
//!   too small.
//! - r: connected visible surface patches (from a face-id buffer rendered
//!   from the geometry) of at least the minimum area.
//!
//! Visibility of an edge sample is decided against a depth buffer of the
//! object at the image's own resolution: a sample is visible when some
//! pixel within one pixel of it is not nearer than the sample (minus a small
//! tolerance). This makes silhouettes visible (background next to them) and
//! hides edges behind a surface.

use image::{ImageBuffer, Luma};
use imageproc::region_labelling::{connected_components, Connectivity};
use serde::{Deserialize, Serialize};

use super::camera::{Projector, TurntableCamera};
use super::mesh::Vec3;
use super::raster::{Buffers, NONE};
use super::render::{ground_colour, surface_colour, Lighting, LUMA};
use super::Model;
use crate::features::config::DetectorConfig;

/// Spacing of the visibility samples along an edge, pixels.
const SAMPLE_SPACING_PX: f64 = 0.75;
/// Depth tolerance of the visibility test, in pixels (converted to model
/// units by the view's scale).
const VISIBILITY_DEPTH_TOLERANCE_PX: f64 = 2.0;
/// Visible edge pieces shorter than this are dropped before merging.
const MIN_PIECE_PX: f64 = 0.5;
/// Distance (pixels) across an edge at which the colours of its two sides
/// are compared for the contrast criterion.
const CONTRAST_PROBE_PX: f64 = 1.5;
/// Samples taken on a rim to measure its visible fraction.
const RIM_SAMPLES: usize = 48;

/// A 2-D image segment, pixel coordinates (y down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// One end.
    pub a: [f64; 2],
    /// The other end.
    pub b: [f64; 2],
}

impl Segment {
    /// Length, pixels.
    pub fn length(&self) -> f64 {
        ((self.b[0] - self.a[0]).powi(2) + (self.b[1] - self.a[1]).powi(2)).sqrt()
    }

    /// Image angle in degrees in [0, 180): 0 = horizontal, 90 = vertical.
    pub fn angle_deg(&self) -> f64 {
        let a = (self.b[1] - self.a[1])
            .atan2(self.b[0] - self.a[0])
            .to_degrees();
        rem_180(a)
    }

    /// Within `tol` degrees of horizontal.
    pub fn is_horizontal(&self, tol: f64) -> bool {
        let a = self.angle_deg();
        a.min(180.0 - a) <= tol
    }

    /// Within `tol` degrees of vertical.
    pub fn is_vertical(&self, tol: f64) -> bool {
        (self.angle_deg() - 90.0).abs() <= tol
    }

    /// Within `tol` degrees of the image direction `angle_deg` (degrees,
    /// modulo 180).
    pub fn is_towards(&self, angle_deg: f64, tol: f64) -> bool {
        let d = rem_180(self.angle_deg() - angle_deg);
        d.min(180.0 - d) <= tol
    }
}

/// `x.rem_euclid(180.0)`, bit for bit, without the `fmod` call on the
/// common case |x| < 180 (an angle or a difference of two angles in
/// [0, 180)): there `x % 180.0` is `x` itself, exactly, so the result is
/// `x`, or `x + 180.0` when `x` is negative — the same two operations
/// `rem_euclid` performs. Other values take `rem_euclid` itself.
#[inline]
pub fn rem_180(x: f64) -> f64 {
    if x.abs() < 180.0 {
        if x < 0.0 {
            x + 180.0
        } else {
            x
        }
    } else {
        x.rem_euclid(180.0)
    }
}

/// Merges collinear segment pieces into lines (what a Hough line detector
/// reports for them): pieces whose directions differ by at most
/// `line_merge_angle_deg`, whose ends lie within `line_merge_distance_px`
/// of the longer one's line, and that overlap or leave a gap of at most
/// `line_merge_gap_px` along it, become one line spanning both. Repeated
/// until nothing merges; the result does not depend on the input order
/// beyond ties in length.
pub fn merge_collinear(pieces: &[Segment], cfg: &DetectorConfig) -> Vec<Segment> {
    // (segment, length, angle), longest first.
    let key = |s: Segment| (s, s.length(), s.angle_deg());
    let mut lines: Vec<(Segment, f64, f64)> = pieces.iter().copied().map(key).collect();
    lines.sort_by(|x, y| y.1.total_cmp(&x.1));
    loop {
        let mut merged_any = false;
        let mut i = 0;
        while i < lines.len() {
            let mut j = i + 1;
            while j < lines.len() {
                if let Some(m) = try_merge(&lines[i], &lines[j], cfg) {
                    lines[i] = key(m);
                    lines.remove(j);
                    merged_any = true;
                } else {
                    j += 1;
                }
            }
            i += 1;
        }
        if !merged_any {
            break;
        }
        lines.sort_by(|x, y| y.1.total_cmp(&x.1));
    }
    lines.into_iter().map(|l| l.0).collect()
}

fn try_merge(
    l: &(Segment, f64, f64),
    s: &(Segment, f64, f64),
    cfg: &DetectorConfig,
) -> Option<Segment> {
    let d = rem_180(l.2 - s.2);
    if d.min(180.0 - d) > cfg.line_merge_angle_deg {
        return None;
    }
    let ((long, len, _), (short, _, _)) = if l.1 >= s.1 { (l, s) } else { (s, l) };
    let len = *len;
    if len <= 0.0 {
        return None;
    }
    let u = [(long.b[0] - long.a[0]) / len, (long.b[1] - long.a[1]) / len];
    let along = |p: &[f64; 2]| (p[0] - long.a[0]) * u[0] + (p[1] - long.a[1]) * u[1];
    let across = |p: &[f64; 2]| ((p[0] - long.a[0]) * u[1] - (p[1] - long.a[1]) * u[0]).abs();
    if across(&short.a) > cfg.line_merge_distance_px
        || across(&short.b) > cfg.line_merge_distance_px
    {
        return None;
    }
    let (s0, s1) = {
        let (p, q) = (along(&short.a), along(&short.b));
        (p.min(q), p.max(q))
    };
    let gap = (s0 - len).max(-s1).max(0.0);
    if gap > cfg.line_merge_gap_px {
        return None;
    }
    let (t0, t1) = (s0.min(0.0), s1.max(len));
    let at = |t: f64| [long.a[0] + t * u[0], long.a[1] + t * u[1]];
    Some(Segment {
        a: at(t0),
        b: at(t1),
    })
}

/// The ground truth of one view, with the geometry behind the counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthDetail {
    /// Merged visible image lines (all directions, all lengths).
    pub lines: Vec<Segment>,
    /// h: lines within the tolerance of horizontal and long enough.
    pub horizontal: u32,
    /// v: lines within the tolerance of vertical and long enough.
    pub vertical: u32,
    /// c: rims seen nearly face-on.
    pub circles: u32,
    /// r: visible connected surface regions of at least the minimum area.
    pub regions: u32,
    /// Areas (pixels) of all visible connected regions, largest first.
    pub region_areas: Vec<u32>,
}

struct Visibility<'a> {
    buf: &'a Buffers,
    eps: f64,
}

impl Visibility<'_> {
    fn visible(&self, p: [f64; 3]) -> bool {
        let (w, h) = (self.buf.w as i64, self.buf.h as i64);
        if !(p[0].is_finite() && p[1].is_finite()) {
            return false;
        }
        let (cx, cy) = (
            (p[0] + 1e6) as i64 - 1_000_000,
            (p[1] + 1e6) as i64 - 1_000_000,
        );
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (cx + dx, cy + dy);
                if x < 0 || y < 0 || x >= w || y >= h {
                    return true;
                }
                let z = self.buf.depth[(y * w + x) as usize] as f64;
                if z >= p[2] - self.eps {
                    return true;
                }
            }
        }
        false
    }
}

/// Measured shades of one view, for a truth whose contrast rule reads
/// another renderer's image instead of our shading model (the Mitsuba
/// development source, `scripts/mitsuba/`): the grey level (0–255, the
/// detectors' Rec. 709 grey of the display-encoded image) and the colour
/// (the median of each display-encoded channel) of each visible surface
/// patch's interior and of the floor around the object, measured on a
/// noise-free render. A document without colours (written before the
/// colour rule) is read as grey: each colour is its grey in all channels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewShades {
    /// Turntable step.
    pub step: u32,
    /// Grey level of the floor around the silhouette.
    pub background: f32,
    /// Grey level of each patch (index into `Mesh::patches`) seen in the
    /// render; a patch missing here has unknown shade, and its edges count
    /// as having contrast (the geometric truth).
    pub patches: std::collections::BTreeMap<u32, f32>,
    /// Colour (sRGB 0–255 per channel) of the floor around the silhouette;
    /// absent: the grey `background` in every channel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub background_colour: Option<[f32; 3]>,
    /// Colour of each patch in `patches`; a patch missing here has its grey
    /// in every channel.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub colours: std::collections::BTreeMap<u32, [f32; 3]>,
}

impl ViewShades {
    /// The floor's colour.
    fn ground(&self) -> Colour {
        self.background_colour.unwrap_or([self.background; 3])
    }

    /// A patch's colour (NaN: not measured).
    fn patch(&self, patch: u32) -> Colour {
        match (self.colours.get(&patch), self.patches.get(&patch)) {
            (Some(&c), _) => c,
            (None, Some(&g)) => [g; 3],
            (None, None) => [f32::NAN; 3],
        }
    }
}

/// A display-encoded colour, 0–255 per channel (NaN: unknown).
type Colour = [f32; 3];

/// Below this grey level (of the pair's mean) a colour's hue is noise and
/// [`colour_distance`] reads grey alone (the detectors' chromaticity tests
/// stop at the same level, `regions`).
pub const HUE_MIN_GREY: f32 = 8.0;

/// The contrast rule's colour distance (sRGB 0–255): the larger of the
/// grey (Rec. 709 luma) difference and the **hue difference** — the
/// largest channel difference once both colours are scaled to the pair's
/// mean grey. Shading scales a paint's display-encoded channels together
/// (the gamma is a power law), so two faces of one paint differ by their
/// grey alone, as before; two faces of equal grey and different hue, or a
/// face and the floor of different hue, are as far apart as their
/// channels. Compared with `min_contrast_grey` (the paper's contrast on
/// the thresholded gradient image): a face is joined to the floor (is
/// background) only when both its grey and its hue are within it. NaN
/// when either colour is unknown.
pub fn colour_distance(a: [f32; 3], b: [f32; 3]) -> f32 {
    if a.iter().chain(&b).any(|x| x.is_nan()) {
        return f32::NAN;
    }
    let grey = |c: [f32; 3]| (0..3).map(|k| LUMA[k] * c[k]).sum::<f32>();
    let (ga, gb) = (grey(a), grey(b));
    let dg = (ga - gb).abs();
    let mean = 0.5 * (ga + gb);
    if ga < HUE_MIN_GREY || gb < HUE_MIN_GREY {
        return dg;
    }
    let hue = (0..3)
        .map(|k| (a[k] * mean / ga - b[k] * mean / gb).abs())
        .fold(0.0, f32::max);
    dg.max(hue)
}

/// Computes the ground truth of `model` at turntable step `step`.
pub fn truth_detail(
    model: &Model,
    cam: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
) -> TruthDetail {
    truth_detail_with(model, cam, step, cfg, None)
}

/// [`truth_detail`] with the contrast rule read from measured shades
/// (`shades`) instead of the renderer's unshadowed shading model.
pub fn truth_detail_with(
    model: &Model,
    cam: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
    shades: Option<&ViewShades>,
) -> TruthDetail {
    let proj = Projector::new(cam, cam.angle(step), model.centre, model.radius, 1);
    let view = RasterView::new(model, cam, &proj, shades, &Lighting::studio(0.0, 0.0, 1.0));
    let vis = Visibility {
        buf: &view.buf,
        eps: proj.depth_tolerance(VISIBILITY_DEPTH_TOLERANCE_PX),
    };
    let lines = merge_collinear(&view.line_pieces(model, &vis, cfg), cfg);
    let (horizontal, vertical) = count_hv(&lines, &proj, cfg);
    let circles = count_circles(model, &proj, &vis, cfg);
    let region_areas = view.region_areas(model, cam, cfg);
    let regions = region_areas
        .iter()
        .filter(|&&a| a >= cfg.min_region_area_px)
        .count() as u32;
    TruthDetail {
        lines,
        horizontal,
        vertical,
        circles,
        regions,
        region_areas,
    }
}

/// One view of a model rasterised for the truth: the projected vertices,
/// which triangles face the camera, the depth and face-id buffer, and the
/// colour of each triangle for the contrast rule.
struct RasterView {
    /// Screen position and depth of each vertex.
    screen: Vec<[f64; 3]>,
    /// Whether each triangle faces the camera.
    front: Vec<bool>,
    /// Depth and triangle id per pixel.
    buf: Buffers,
    /// Colour of each triangle (NaN: unknown, always in contrast).
    tri_colour: Vec<Colour>,
    /// Colour of the background.
    ground: Colour,
}

impl RasterView {
    fn new(
        model: &Model,
        cam: &TurntableCamera,
        proj: &Projector,
        shades: Option<&ViewShades>,
        light: &Lighting,
    ) -> Self {
        let mesh = &model.mesh;
        let turned: Vec<Vec3> = mesh.vertices.iter().map(|v| proj.turn(v)).collect();
        let screen: Vec<[f64; 3]> = turned.iter().map(|q| proj.project(q)).collect();
        // Direction to the camera at each triangle (one vertex suffices: the
        // sign of n·(camera − p) is the same everywhere on the plane).
        let tri_view: Vec<Vec3> = mesh
            .triangles
            .iter()
            .map(|t| proj.view_from(&turned[t.v[0] as usize]))
            .collect();
        let front: Vec<bool> = model
            .face_normals
            .iter()
            .zip(&tri_view)
            .map(|(n, view)| proj.turn_vector(n).dot(view) > 1e-9)
            .collect();
        let mut buf = Buffers::new(cam.width as usize, cam.height as usize);
        for (t, tri) in mesh.triangles.iter().enumerate() {
            if front[t] {
                buf.draw(
                    tri.v.map(|i| screen[i as usize].map(|x| x as f32)),
                    t as u32,
                );
            }
        }
        // Contrast: the renderer's unshadowed shading of each front triangle
        // under `light` (the truth's: the nominal studio lights), the
        // background the turntable top; or the measured shades (NaN:
        // unknown, always in contrast).
        let ground = shades.map_or_else(|| ground_colour(light), ViewShades::ground);
        let tri_colour: Vec<Colour> = (0..mesh.triangles.len())
            .map(|t| {
                if !front[t] {
                    ground
                } else if let Some(s) = shades {
                    s.patch(mesh.triangles[t].patch)
                } else {
                    let n = proj.turn_vector(&model.face_normals[t]).normalize();
                    let m = &mesh.materials[model.tri_material[t]];
                    surface_colour(m, &n, light, &tri_view[t])
                }
            })
            .collect();
        RasterView {
            screen,
            front,
            buf,
            tri_colour,
            ground,
        }
    }

    /// The colour at pixel (x, y); the background outside the image.
    fn colour_at(&self, x: f64, y: f64) -> Colour {
        let buf = &self.buf;
        if !(x >= 0.0 && y >= 0.0 && x < buf.w as f64 && y < buf.h as f64) {
            return self.ground;
        }
        match buf.id[y as usize * buf.w + x as usize] {
            NONE => self.ground,
            id => self.tri_colour[id as usize],
        }
    }

    /// Whether the two sides of an edge through `p` with unit normal `n`
    /// differ in colour ([`colour_distance`]) by at least the contrast
    /// threshold.
    fn contrast(&self, p: [f64; 3], n: [f64; 2], cfg: &DetectorConfig) -> bool {
        let d = CONTRAST_PROBE_PX;
        let c1 = self.colour_at(p[0] + d * n[0], p[1] + d * n[1]);
        let c2 = self.colour_at(p[0] - d * n[0], p[1] - d * n[1]);
        // An unknown (NaN) shade counts as contrast.
        let diff = colour_distance(c1, c2) as f64;
        diff.is_nan() || diff >= cfg.min_contrast_grey
    }

    /// The visible pieces with contrast of the model's feature edges
    /// (creases facing the camera, silhouettes, borders), in edge order.
    fn line_pieces(&self, model: &Model, vis: &Visibility, cfg: &DetectorConfig) -> Vec<Segment> {
        let (front, screen) = (&self.front, &self.screen);
        let mut pieces = Vec::new();
        for e in &model.edges {
            let f0 = front[e.t0 as usize];
            let feature = match e.t1 {
                None => true,
                Some(t1) => {
                    let f1 = front[t1 as usize];
                    if e.crease {
                        f0 || f1
                    } else {
                        f0 != f1
                    }
                }
            };
            if !feature {
                continue;
            }
            let (a, b) = (screen[e.a as usize], screen[e.b as usize]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if len <= 0.0 {
                continue;
            }
            let across = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
            let n = ((len / SAMPLE_SPACING_PX).ceil() as usize).max(1) + 1;
            let at = |k: usize| {
                let t = k as f64 / (n - 1) as f64;
                [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]))
            };
            let mut run: Option<usize> = None;
            for k in 0..=n {
                let v = k < n && vis.visible(at(k)) && self.contrast(at(k), across, cfg);
                match (v, run) {
                    (true, None) => run = Some(k),
                    (false, Some(s)) => {
                        let (p, q) = (at(s), at(k - 1));
                        let seg = Segment {
                            a: [p[0], p[1]],
                            b: [q[0], q[1]],
                        };
                        if seg.length() >= MIN_PIECE_PX {
                            pieces.push(seg);
                        }
                        run = None;
                    }
                    _ => {}
                }
            }
        }
        pieces
    }

    /// Areas (pixels) of the visible connected regions, largest first
    /// (those of [`RasterView::region_map`]).
    fn region_areas(&self, model: &Model, cam: &TurntableCamera, cfg: &DetectorConfig) -> Vec<u32> {
        let mut region_areas: Vec<u32> = self.region_map(model, cam, cfg).areas[1..]
            .iter()
            .copied()
            .filter(|&a| a > 0)
            .collect();
        region_areas.sort_unstable_by(|a, b| b.cmp(a));
        region_areas
    }

    /// The visible connected regions: connected components of equal patch
    /// id, after joining adjacent patches (and patches next to the
    /// turntable top) whose mean colours differ by less than the contrast
    /// threshold ([`colour_distance`]: grey and hue within it).
    fn region_map(&self, model: &Model, cam: &TurntableCamera, cfg: &DetectorConfig) -> RegionMap {
        let (mesh, buf, tri_colour, ground) =
            (&model.mesh, &self.buf, &self.tri_colour, self.ground);
        let npatch = mesh.patches.len() + 1; // 0 = background
        let patch_at = |i: usize| -> usize {
            match buf.id[i] {
                NONE => 0,
                id => mesh.triangles[id as usize].patch as usize + 1,
            }
        };
        let mut sum = vec![[0.0f64; 3]; npatch];
        let mut count = vec![0u32; npatch];
        for i in 0..buf.id.len() {
            let p = patch_at(i);
            if p != 0 {
                let c = tri_colour[buf.id[i] as usize];
                for k in 0..3 {
                    sum[p][k] += c[k] as f64;
                }
                count[p] += 1;
            }
        }
        let mean: Vec<Colour> = (0..npatch)
            .map(|p| {
                if p == 0 || count[p] == 0 {
                    ground
                } else {
                    sum[p].map(|v| (v / count[p] as f64) as f32)
                }
            })
            .collect();
        let mut parent: Vec<usize> = (0..npatch).collect();
        fn root(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        for y in 0..buf.h {
            for x in 0..buf.w {
                let i = y * buf.w + x;
                let p = patch_at(i);
                for j in [
                    (x + 1 < buf.w).then_some(i + 1),
                    (y + 1 < buf.h).then_some(i + buf.w),
                ]
                .into_iter()
                .flatten()
                {
                    let q = patch_at(j);
                    if p != q && (colour_distance(mean[p], mean[q]) as f64) < cfg.min_contrast_grey
                    {
                        let (rp, rq) = (root(&mut parent, p), root(&mut parent, q));
                        // The smaller root wins, so the background (0) stays 0.
                        parent[rp.max(rq)] = rp.min(rq);
                    }
                }
            }
        }
        let roots: Vec<u32> = (0..npatch).map(|p| root(&mut parent, p) as u32).collect();
        let ids: ImageBuffer<Luma<u32>, Vec<u32>> =
            ImageBuffer::from_fn(cam.width, cam.height, |x, y| {
                Luma([roots[patch_at(y as usize * buf.w + x as usize)]])
            });
        let labels = connected_components(&ids, Connectivity::Four, Luma([0u32]));
        let n = labels.pixels().map(|p| p[0]).max().unwrap_or(0) as usize;
        let mut areas = vec![0u32; n + 1];
        let mut csum = vec![[0.0f64; 3]; n + 1];
        let mut patches = vec![Vec::<u32>::new(); n + 1];
        let (w, _) = (cam.width as usize, cam.height as usize);
        for (i, p) in labels.pixels().enumerate() {
            let l = p[0] as usize;
            if l == 0 {
                continue;
            }
            areas[l] += 1;
            let patch = patch_at((i / w) * buf.w + i % w);
            for k in 0..3 {
                csum[l][k] += mean[patch][k] as f64;
            }
            if patch != 0 && !patches[l].contains(&(patch as u32 - 1)) {
                patches[l].push(patch as u32 - 1);
            }
        }
        let colours = (0..=n)
            .map(|l| {
                if l == 0 || areas[l] == 0 {
                    ground
                } else {
                    csum[l].map(|v| (v / areas[l] as f64) as f32)
                }
            })
            .collect();
        let patch_of_pixel = (0..labels.len())
            .map(|i| match patch_at((i / w) * buf.w + i % w) {
                0 => u32::MAX,
                p => p as u32 - 1,
            })
            .collect();
        RegionMap {
            width: cam.width,
            height: cam.height,
            labels: labels.into_raw(),
            patch_of_pixel,
            patch_colours: mean[1..].to_vec(),
            areas,
            colours,
            patches,
            ground,
        }
    }
}

/// The truth's regions of one view, pixel by pixel (what
/// [`TruthDetail::regions`] counts, for diagnosis: `examples/region_diagnosis.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionMap {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Row-major: 0 = background (the turntable top and the patches
    /// joined to it), 1..=n the connected visible regions.
    pub labels: Vec<u32>,
    /// Row-major: the mesh patch seen at each pixel (`u32::MAX`: none).
    pub patch_of_pixel: Vec<u32>,
    /// Mean colour of each mesh patch over its visible pixels (the
    /// floor's colour where it is not visible).
    pub patch_colours: Vec<[f32; 3]>,
    /// Area (pixels) of each label (index 0: unused, 0).
    pub areas: Vec<u32>,
    /// Mean colour of each label's patches, area-weighted (index 0: the
    /// floor's colour).
    pub colours: Vec<[f32; 3]>,
    /// The mesh patches joined into each label.
    pub patches: Vec<Vec<u32>>,
    /// The floor's colour.
    pub ground: [f32; 3],
}

/// The truth's region map of view `step` (see [`RegionMap`]); its labels
/// of at least `min_region_area_px` pixels are what
/// [`truth_detail_with`] counts as r.
pub fn region_map(
    model: &Model,
    cam: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
    shades: Option<&ViewShades>,
) -> RegionMap {
    let proj = Projector::new(cam, cam.angle(step), model.centre, model.radius, 1);
    let view = RasterView::new(model, cam, &proj, shades, &Lighting::studio(0.0, 0.0, 1.0));
    view.region_map(model, cam, cfg)
}

/// The region map of view `step` as it was rendered (`jitter`: the
/// turntable's error and the view's own lights, [`super::ViewJitter`])
/// instead of the truth's nominal angle and lights: a measurement of what
/// the truth's nominal reading costs (issue #14; the truth itself stays
/// nominal, [`region_map`]).
pub fn region_map_as_rendered(
    model: &Model,
    cam: &TurntableCamera,
    step: u32,
    cfg: &DetectorConfig,
    jitter: &super::ViewJitter,
) -> RegionMap {
    let angle = cam.angle(step) + jitter.turntable_deg.to_radians();
    let proj = Projector::new(cam, angle, model.centre, model.radius, 1);
    let view = RasterView::new(model, cam, &proj, None, &jitter.light);
    view.region_map(model, cam, cfg)
}

/// h and v: the lines at least the minimum length within the angle
/// tolerance of horizontal, and of the image direction of a world-vertical
/// edge.
fn count_hv(lines: &[Segment], proj: &Projector, cfg: &DetectorConfig) -> (u32, u32) {
    let long: Vec<&Segment> = lines
        .iter()
        .filter(|l| l.length() >= cfg.min_line_length_px)
        .collect();
    let tol = cfg.line_angle_tolerance_deg;
    let horizontal = long.iter().filter(|l| l.is_horizontal(tol)).count() as u32;
    // Vertical: within the tolerance of the image direction of a
    // world-vertical edge at the line's midpoint (90° everywhere for the
    // orthographic camera; leaning towards the vertical vanishing point
    // under perspective).
    let vertical = long
        .iter()
        .filter(|l| {
            if !proj.is_perspective() {
                return l.is_vertical(tol);
            }
            let m = [(l.a[0] + l.b[0]) / 2.0, (l.a[1] + l.b[1]) / 2.0];
            l.is_towards(proj.local_vertical_deg(m[0], m[1]), tol)
        })
        .count() as u32;
    (horizontal, vertical)
}

/// c: the rims seen nearly face-on, large enough and mostly visible.
fn count_circles(model: &Model, proj: &Projector, vis: &Visibility, cfg: &DetectorConfig) -> u32 {
    let mesh = &model.mesh;
    let mut circles = 0;
    for rim in &mesh.rims {
        let n = proj.turn_vector(&rim.normal);
        let view = proj.view_from(&proj.turn(&rim.centre));
        if n.dot(&view) < cfg.circle_min_axis_ratio
            || rim.radius * proj.scale < cfg.circle_min_radius_px
        {
            continue;
        }
        let helper = if rim.normal.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let e1 = rim.normal.cross(&helper).normalize();
        let e2 = rim.normal.cross(&e1);
        let seen = (0..RIM_SAMPLES)
            .filter(|&k| {
                let a = std::f64::consts::TAU * k as f64 / RIM_SAMPLES as f64;
                let p = rim.centre + rim.radius * (a.cos() * e1 + a.sin() * e2);
                vis.visible(proj.project(&proj.turn(&p)))
            })
            .count();
        if seen as f64 >= cfg.circle_min_visible_fraction * RIM_SAMPLES as f64 {
            circles += 1;
        }
    }
    circles
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(a: [f64; 2], b: [f64; 2]) -> Segment {
        Segment { a, b }
    }

    /// Shades of one view in which every patch has grey `grey(patch)` and,
    /// when `colour` is given, the colour `colour(patch)`; the floor grey
    /// 100 (colour 100, 100, 100).
    fn shades_of(
        model: &Model,
        grey: impl Fn(u32) -> f32,
        colour: Option<&dyn Fn(u32) -> [f32; 3]>,
    ) -> ViewShades {
        let n = model.mesh.patches.len() as u32;
        ViewShades {
            step: 0,
            background: 100.0,
            patches: (0..n).map(|p| (p, grey(p))).collect(),
            background_colour: colour.map(|_| [100.0; 3]),
            colours: colour.map_or_else(Default::default, |c| (0..n).map(|p| (p, c(p))).collect()),
        }
    }

    #[test]
    fn the_region_map_is_what_the_region_count_counts() {
        // Every step of two models, both cameras: the map's labels have the
        // truth's region areas, its counted labels are r, each label's
        // patches are the patches seen on its pixels, and the background
        // label covers every pixel no patch is seen on.
        let cfg = DetectorConfig::default();
        for (name, projection) in [
            ("O3", crate::synth::Projection::Orthographic),
            ("O6", crate::synth::Projection::Perspective),
        ] {
            let model = crate::synth::model_by_name(name).unwrap();
            let cam = TurntableCamera {
                steps: 6,
                projection,
                ..TurntableCamera::default()
            };
            for step in 0..cam.steps {
                let d = truth_detail(&model, &cam, step, &cfg);
                let m = region_map(&model, &cam, step, &cfg, None);
                let mut areas: Vec<u32> = m.areas[1..].to_vec();
                areas.sort_unstable_by(|a, b| b.cmp(a));
                assert_eq!(areas, d.region_areas, "{name} {step}");
                let counted = areas.iter().filter(|&&a| a >= cfg.min_region_area_px);
                assert_eq!(counted.count() as u32, d.regions);
                assert!(d.regions >= 1, "{name} {step}");
                for (i, (&l, &p)) in m.labels.iter().zip(&m.patch_of_pixel).enumerate() {
                    if p == u32::MAX {
                        assert_eq!(l, 0, "{name} {step} pixel {i}");
                    } else if l != 0 {
                        assert!(
                            m.patches[l as usize].contains(&p),
                            "{name} {step} pixel {i}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_region_map_as_rendered_is_the_truths_without_jitter_and_follows_the_lights() {
        // No jitter (noise `none`): the nominal map at every step. The
        // view's own lights change the faces' colours; a key light turned
        // far enough changes some view's regions.
        use crate::synth::{SensorNoise, ViewJitter};
        let cfg = DetectorConfig::default();
        let model = crate::synth::model_by_name("O1").unwrap();
        let cam = TurntableCamera {
            steps: 8,
            ..TurntableCamera::default()
        };
        let mut changed = 0;
        for step in 0..cam.steps {
            let none = ViewJitter::of_view(&SensorNoise::none(), 1, "O1", step);
            let nominal = region_map(&model, &cam, step, &cfg, None);
            assert_eq!(
                region_map_as_rendered(&model, &cam, step, &cfg, &none),
                nominal
            );
            let turned = ViewJitter {
                turntable_deg: 0.0,
                light: Lighting::studio(40.0, -20.0, 1.3),
            };
            let lit = region_map_as_rendered(&model, &cam, step, &cfg, &turned);
            assert_ne!(lit.patch_colours, nominal.patch_colours, "step {step}");
            changed += usize::from(lit.labels != nominal.labels);
        }
        assert!(changed > 0, "no view's regions changed");
    }

    #[test]
    fn faces_of_the_floor_grey_and_another_hue_are_regions() {
        let model = crate::synth::model_by_name("O2").unwrap();
        let cam = TurntableCamera {
            steps: 8,
            ..TurntableCamera::default()
        };
        let cfg = DetectorConfig::default();
        let regions = |s: &ViewShades| truth_detail_with(&model, &cam, 1, &cfg, Some(s)).regions;
        // Far-apart greys: every visible face is a region.
        let faces = regions(&shades_of(&model, |p| 130.0 + 15.0 * (p % 8) as f32, None));
        assert!(faces >= 2, "{faces}");
        // All faces the floor's grey, grey only: all joined to the floor.
        assert_eq!(regions(&shades_of(&model, |_| 100.0, None)), 0);
        // The same greys, each face another hue (a channel 20+ levels from
        // the floor's, red 25+ levels from every other face's; green sets
        // the grey to the floor's): every face counts again.
        let hue = |p: u32| {
            let (r, b) = ((40 + 25 * (p % 8)) as f32, 180.0);
            [r, (100.0 - 0.2126 * r - 0.0722 * b) / 0.7152, b]
        };
        let shades = shades_of(&model, |_| 100.0, Some(&hue));
        assert_eq!(regions(&shades), faces);
        // A colour within the threshold of the floor in grey and hue is
        // still background.
        let near = |_| [110.0, 95.0, 105.0];
        assert_eq!(regions(&shades_of(&model, |_| 100.0, Some(&near))), 0);
        // Grey of a grey pair; a paint in two shades differs by its grey
        // alone; equal greys of different hue by their channels.
        assert!((colour_distance([100.0; 3], [120.0; 3]) - 20.0).abs() < 1e-3);
        let paint = [200.0, 80.0, 70.0];
        let darker = paint.map(|c| c * 0.9);
        let dg = 0.1 * (0.2126 * 200.0 + 0.7152 * 80.0 + 0.0722 * 70.0);
        assert!((colour_distance(paint, darker) - dg).abs() < 1e-3, "{dg}");
        assert!(colour_distance([130.0, 90.0, 100.0], [90.0, 106.0, 100.0]) > 39.0);
        assert!(colour_distance([f32::NAN, 0.0, 0.0], [0.0; 3]).is_nan());
    }

    #[test]
    fn collinear_pieces_merge_and_others_do_not() {
        let cfg = DetectorConfig::default();
        // Two pieces of the line y = 10 with a 3 px gap (≤ 4): one line
        // from x = 0 to x = 23. A parallel line 7 px away (> 5) and a
        // vertical one stay apart.
        let pieces = [
            seg([0.0, 10.0], [10.0, 10.0]),
            seg([13.0, 10.2], [23.0, 10.2]),
            seg([0.0, 17.0], [20.0, 17.0]),
            seg([5.0, 0.0], [5.0, 30.0]),
        ];
        let lines = merge_collinear(&pieces, &cfg);
        assert_eq!(lines.len(), 3);
        let h: Vec<_> = lines.iter().filter(|l| l.is_horizontal(5.0)).collect();
        assert_eq!(h.len(), 2);
        assert!(h.iter().any(|l| (l.length() - 23.0).abs() < 0.1));
        // A gap of 6 px (> 4) keeps pieces apart.
        let apart = merge_collinear(
            &[seg([0.0, 0.0], [10.0, 0.0]), seg([16.0, 0.0], [26.0, 0.0])],
            &cfg,
        );
        assert_eq!(apart.len(), 2);
    }

    proptest::proptest! {
        /// `rem_180` is `rem_euclid(180.0)` bit for bit, in and out of
        /// its fast range (negative zero, ±180 and beyond).
        #[test]
        fn rem_180_is_rem_euclid(x in -1000.0f64..1000.0, pick in 0u8..6) {
            let x = match pick {
                0 => -0.0,
                1 => 180.0,
                2 => -180.0,
                3 => -1e-300,
                _ => x,
            };
            proptest::prop_assert_eq!(rem_180(x).to_bits(), x.rem_euclid(180.0).to_bits());
        }
    }

    proptest::proptest! {
        /// A line cut into collinear pieces with gaps no larger than the
        /// merge gap merges back into one line with the original ends.
        #[test]
        fn cut_lines_merge_back(
            x0 in 0.0f64..100.0, y0 in 0.0f64..100.0,
            angle in 0.0f64..180.0, len in 30.0f64..200.0,
            cuts in proptest::collection::vec((0.05f64..0.95, 0.0f64..3.5), 0..6),
        ) {
            let cfg = DetectorConfig::default();
            let (dx, dy) = (angle.to_radians().cos(), angle.to_radians().sin());
            let at = |t: f64| [x0 + t * dx, y0 + t * dy];
            let mut ts: Vec<(f64, f64)> = cuts.iter().map(|&(f, g)| (f * len, g)).collect();
            ts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut pieces = Vec::new();
            let mut start = 0.0;
            for (t, gap) in ts {
                if t > start + 1.0 {
                    pieces.push(seg(at(start), at(t)));
                    start = (t + gap).min(len);
                }
            }
            if len > start + 1.0 {
                pieces.push(seg(at(start), at(len)));
            }
            let lines = merge_collinear(&pieces, &cfg);
            proptest::prop_assert_eq!(lines.len(), 1);
            let total = lines[0].length();
            let first = pieces.first().map(|p| p.a).unwrap_or(at(0.0));
            let last = pieces.last().map(|p| p.b).unwrap_or(at(len));
            let expect = seg(first, last).length();
            proptest::prop_assert!((total - expect).abs() < 1e-6, "{} vs {}", total, expect);
        }
    }

    #[test]
    fn segment_angles() {
        assert!(seg([0.0, 0.0], [10.0, 0.5]).is_horizontal(5.0));
        assert!(seg([10.0, 0.5], [0.0, 0.0]).is_horizontal(5.0));
        assert!(seg([0.0, 0.0], [0.5, -10.0]).is_vertical(5.0));
        assert!(!seg([0.0, 0.0], [10.0, 10.0]).is_vertical(5.0));
    }
}
