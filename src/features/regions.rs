//! Regions (⟨r⟩): sequential labelling (connected components) of a
//! thresholded gradient image. Pixels whose (colour) gradient magnitude is
//! below the threshold and that are no Canny edge pixel are region
//! interior, so regions are closed along the creases Canny follows.
//! Background: components that touch the image border or a pixel known
//! to be background (a mask, an empty-turntable image: [`super::scene`]),
//! and, in colour views, the cast shadows on them — a neighbouring
//! component of the same chromaticity, darker by at most
//! `shadow_min_ratio`. The others of at least `min_region_area_px` pixels
//! are counted.

use std::collections::HashMap;

// foldhash with a fixed seed for the boundary maps: a few thousand short
// keys per view, where SipHash cost more than the scan; the sums in them
// are of integers (exact in f64) and every order taken from them is
// sorted, so the hasher changes no result.
use foldhash::fast::FixedState;

use image::GrayImage;
#[cfg(test)]
use image::Luma;
#[cfg(test)]
use imageproc::region_labelling::{connected_components, Connectivity};

use super::config::DetectorConfig;
use super::edges::Gradient;
use super::tuning::{BoundaryStep, DetectorTuning, RegionSegmentation};

/// The interior mask: 255 where the gradient magnitude is below the
/// threshold, 0 on boundaries.
pub fn interior_mask(grad: &Gradient, t: &DetectorTuning) -> GrayImage {
    // Compared squared (no square root per pixel).
    let thr = t.region_gradient_threshold.max(0.0);
    let thr2 = thr * thr;
    let raw: Vec<u8> = grad
        .gx
        .iter()
        .zip(&grad.gy)
        .map(|(&a, &b)| if a * a + b * b < thr2 { 255 } else { 0 })
        .collect();
    GrayImage::from_raw(grad.width, grad.height, raw)
        .unwrap_or_else(|| GrayImage::new(grad.width, grad.height))
}

/// The interior mask with the Canny edge pixels (255 in `edge`, same size)
/// also made boundary: a faint boundary between two surfaces of similar
/// shade, partly below the gradient threshold, leaks one region into the
/// other through its gaps; Canny's hysteresis keeps such a boundary
/// connected, and its 8-connected edge curves block the 4-connected
/// labelling of the interior.
pub fn interior_mask_with_edges(
    grad: &Gradient,
    edge: &GrayImage,
    t: &DetectorTuning,
) -> GrayImage {
    let mut m = interior_mask(grad, t);
    if edge.dimensions() == m.dimensions() {
        for (p, e) in m.iter_mut().zip(edge.iter()) {
            if *e != 0 {
                *p = 0;
            }
        }
    }
    m
}

/// Component labels of a binary mask (non-zero = interior, 4-connected):
/// 0 on boundary pixels, 1..=n on the n components, numbered in raster
/// order of their first pixel. A two-pass union-find labelling written
/// here (the same components as imageproc's `connected_components`,
/// checked by a proptest) because the general one was the slowest stage
/// of ⟨h v r⟩ (~1.4 ms of ~3 ms per 320×240 view).
pub fn label_components(mask: &GrayImage) -> (Vec<u32>, u32) {
    let (w, h) = (mask.width() as usize, mask.height() as usize);
    let m = mask.as_raw();
    const NO: u32 = u32::MAX;
    let mut label = vec![NO; w * h];
    let mut parent: Vec<u32> = Vec::new();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let p = parent[parent[x as usize] as usize];
            parent[x as usize] = p;
            x = p;
        }
        x
    }
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if m[i] == 0 {
                continue;
            }
            let left = if x > 0 { label[i - 1] } else { NO };
            let up = if y > 0 { label[i - w] } else { NO };
            label[i] = match (left, up) {
                (NO, NO) => {
                    parent.push(parent.len() as u32);
                    parent.len() as u32 - 1
                }
                (l, NO) => l,
                (NO, u) => u,
                // Inside a run under the same provisional label: nothing
                // to join (the roots, and so the final labels, are those
                // the join below would give).
                (l, u) if l == u => l,
                (l, u) => {
                    let (rl, ru) = (find(&mut parent, l), find(&mut parent, u));
                    if rl != ru {
                        parent[rl.max(ru) as usize] = rl.min(ru);
                    }
                    rl.min(ru)
                }
            };
        }
    }
    // Roots are numbered 1.. in the order they first appear.
    let mut compact = vec![0u32; parent.len()];
    let mut n = 0u32;
    // The last provisional label and its number (runs repeat it).
    let (mut last, mut last_n) = (NO, 0u32);
    for l in label.iter_mut() {
        if *l == NO {
            *l = 0;
            continue;
        }
        if *l == last {
            *l = last_n;
            continue;
        }
        last = *l;
        let r = find(&mut parent, *l) as usize;
        if compact[r] == 0 {
            n += 1;
            compact[r] = n;
        }
        *l = compact[r];
        last_n = *l;
    }
    (label, n)
}

/// Areas of the non-background components of a binary mask (non-zero =
/// interior, 4-connected), largest first: components touching the border
/// are background.
pub fn component_areas(mask: &GrayImage) -> Vec<u32> {
    let (labels, n) = label_components(mask);
    let stats = component_stats(&labels, n, mask.width(), mask.height(), &[], None, false);
    let mut out: Vec<u32> = stats
        .iter()
        .skip(1)
        .filter(|c| c.area > 0 && !c.background)
        .map(|c| c.area)
        .collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out
}

/// What the region count knows of one labelled component.
#[derive(Debug, Clone, Default)]
struct Component {
    area: u32,
    /// Touches the image border or a pixel known to be background.
    background: bool,
    /// Sum of each plane's values over the component.
    sums: [u64; 3],
    /// The sums of the least-squares affine colour fit.
    moments: Moments,
}

impl Component {
    /// Mean colour (grey images repeat their one plane).
    fn mean(&self, planes: usize) -> [f32; 3] {
        let a = self.area.max(1) as f32;
        let m = |c: usize| self.sums[c.min(planes.saturating_sub(1))] as f32 / a;
        [m(0), m(1), m(2)]
    }

    /// Joins `g` into this component (area, background flag, sums and
    /// moments add up).
    fn absorb(&mut self, g: Component) {
        self.area += g.area;
        self.background |= g.background;
        for (s, x) in self.sums.iter_mut().zip(g.sums) {
            *s += x;
        }
        self.moments.add(&g.moments);
    }
}

/// Smallest determinant (px⁴) of a region's pixel-position covariance for
/// an affine fit (a region at least about 2 px across in both principal
/// directions); a thinner region is fitted by its mean.
pub const FIT_MIN_SPREAD_PX4: f64 = 4.0;

/// The sums of a least-squares fit of each colour plane as an affine
/// function v = a + b·x + c·y over a region's pixels (additive: the fit
/// of two joined regions is that of the summed moments). A planar face
/// under an area light shades smoothly, so the fit averages the grain of
/// the paint away and follows the fall-off; written here, as the normal
/// equations of a 3-parameter fit are a few lines.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
    v: [f64; 3],
    xv: [f64; 3],
    yv: [f64; 3],
}

impl Moments {
    fn add_pixel(&mut self, x: f64, y: f64, v: [f64; 3]) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
        self.yy += y * y;
        for (c, &vc) in v.iter().enumerate() {
            self.v[c] += vc;
            self.xv[c] += x * vc;
            self.yv[c] += y * vc;
        }
    }

    fn add(&mut self, o: &Moments) {
        self.n += o.n;
        self.x += o.x;
        self.y += o.y;
        self.xx += o.xx;
        self.xy += o.xy;
        self.yy += o.yy;
        for c in 0..3 {
            self.v[c] += o.v[c];
            self.xv[c] += o.xv[c];
            self.yv[c] += o.yv[c];
        }
    }

    /// The fitted colour at (px, py), clamped to 0–255: the mean when the
    /// region has fewer than `min_px` pixels (`region_fit_min_px`) or is
    /// thinner than [`FIT_MIN_SPREAD_PX4`].
    fn fit_at(&self, px: f64, py: f64, min_px: f64) -> [f32; 3] {
        if self.n <= 0.0 {
            return [0.0; 3];
        }
        let n = self.n;
        let (mx, my) = (self.x / n, self.y / n);
        let (cxx, cxy, cyy) = (
            self.xx / n - mx * mx,
            self.xy / n - mx * my,
            self.yy / n - my * my,
        );
        let det = cxx * cyy - cxy * cxy;
        let affine = n >= min_px && det >= FIT_MIN_SPREAD_PX4;
        let mut out = [0f32; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let mv = self.v[c] / n;
            let mut v = mv;
            if affine {
                let cxv = self.xv[c] / n - mx * mv;
                let cyv = self.yv[c] / n - my * mv;
                let gx = (cyy * cxv - cxy * cyv) / det;
                let gy = (cxx * cyv - cxy * cxv) / det;
                v += gx * (px - mx) + gy * (py - my);
            }
            *o = v.clamp(0.0, 255.0) as f32;
        }
        out
    }
}

/// Area, background flag and colour sums of every component (index =
/// label), and the affine-fit moments when `moments` (only the
/// [`BoundaryStep::Fit`] merge reads them; they are most of this pass's
/// arithmetic).
fn component_stats(
    labels: &[u32],
    n: u32,
    w: u32,
    h: u32,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    moments: bool,
) -> Vec<Component> {
    let (w, h) = (w as usize, h as usize);
    let mut c = vec![Component::default(); n as usize + 1];
    let planes: Vec<&[u8]> = planes
        .iter()
        .take(3)
        .map(|p| p.as_raw().as_slice())
        .filter(|p| p.len() == labels.len())
        .collect();
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let l = labels[i] as usize;
            if l == 0 {
                continue;
            }
            let k = &mut c[l];
            k.area += 1;
            if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
                k.background = true;
            }
            if known_background.is_some_and(|b| b.get(i).copied().unwrap_or(false)) {
                k.background = true;
            }
            for (s, p) in k.sums.iter_mut().zip(&planes) {
                *s += p[i] as u64;
            }
            if moments && !planes.is_empty() {
                let v = |c: usize| planes[c.min(planes.len() - 1)][i] as f64;
                k.moments.add_pixel(x as f64, y as f64, [v(0), v(1), v(2)]);
            }
        }
    }
    c
}

/// Largest boundary width (pixels) across which two components are
/// neighbours for the shadow rule (the Canny and gradient boundaries
/// between two regions are 1–4 px wide, a soft shadow's penumbra up to
/// about 8).
pub const REGION_ADJACENCY_PX: usize = 8;

/// Pairs of components (a < b) separated by at most
/// [`REGION_ADJACENCY_PX`] boundary pixels along a row or a column.
fn adjacent_pairs(labels: &[u32], w: usize, h: usize) -> Vec<(u32, u32)> {
    let mut pairs = Vec::new();
    // One row (stride 1) or column (stride w) of `len` pixels from `start`.
    let mut scan = |start: usize, stride: usize, len: usize| {
        let (mut last, mut gap) = (0u32, usize::MAX);
        for &l in labels[start..].iter().step_by(stride).take(len) {
            if l == 0 {
                gap = gap.saturating_add(1);
                continue;
            }
            if last != 0 && l != last && gap <= REGION_ADJACENCY_PX {
                let p = (last.min(l), last.max(l));
                // Sorted and deduplicated below; a repeat of the last
                // pair (one boundary crossed row after row) is not kept.
                if pairs.last() != Some(&p) {
                    pairs.push(p);
                }
            }
            last = l;
            gap = 0;
        }
    };
    for y in 0..h {
        scan(y * w, 1, w);
    }
    for x in 0..w {
        scan(x, w, h);
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// Colour sums on the two sides of one boundary ([`boundary_sides`]):
/// sampled [`BOUNDARY_SAMPLE_DEPTH_PX`] into each side (`a`, `b`) and
/// [`SOFT_EDGE_FAR_DEPTH_PX`] into each (`far_a`, `far_b`), and the number
/// of crossings.
#[derive(Debug, Clone, Copy, Default)]
struct Sides {
    a: [f64; 3],
    b: [f64; 3],
    far_a: [f64; 3],
    far_b: [f64; 3],
    n: u32,
}

impl Sides {
    /// These sums with the two sides exchanged.
    fn swapped(self) -> Self {
        Sides {
            a: self.b,
            b: self.a,
            far_a: self.far_b,
            far_b: self.far_a,
            n: self.n,
        }
    }

    fn add(&mut self, o: &Sides) {
        for c in 0..3 {
            self.a[c] += o.a[c];
            self.b[c] += o.b[c];
            self.far_a[c] += o.far_a[c];
            self.far_b[c] += o.far_b[c];
        }
        self.n += o.n;
    }

    /// The mean colours (near a, near b, far a, far b).
    fn means(&self) -> [[f32; 3]; 4] {
        let n = self.n.max(1) as f64;
        [self.a, self.b, self.far_a, self.far_b].map(|s| s.map(|x| (x / n) as f32))
    }
}

/// Depth (pixels) into each side at which [`boundary_sides`] samples the
/// colour across a boundary: past the blended pixels of the crease.
pub const BOUNDARY_SAMPLE_DEPTH_PX: usize = 2;

/// Second, farther depth (pixels) into each side at which
/// [`boundary_sides`] samples the colour (the last pixel of a thinner
/// component): across a crease the colour is the same there as at
/// [`BOUNDARY_SAMPLE_DEPTH_PX`]; across a soft edge (a penumbra, shading
/// across one face) it goes on changing ([`join_soft_edges`]).
pub const SOFT_EDGE_FAR_DEPTH_PX: usize = 12;

/// The colour on the two sides of the boundary between each pair of
/// neighbouring components (a < b, as [`adjacent_pairs`]): sums of the
/// planes at [`BOUNDARY_SAMPLE_DEPTH_PX`] and at [`SOFT_EDGE_FAR_DEPTH_PX`]
/// into a's side and into b's side (the last pixel of that component
/// before it when the component is thinner), over every row and column
/// crossing of that boundary, and the number of crossings. What the step
/// across the shared boundary is, as against the difference of the two
/// components' means (which an area light's fall-off across one face
/// makes large).
fn boundary_sides(
    labels: &[u32],
    w: usize,
    h: usize,
    planes: &[&[u8]],
) -> HashMap<(u32, u32), Sides, FixedState> {
    let mut out: HashMap<(u32, u32), Sides, FixedState> = HashMap::default();
    let (d, far) = (BOUNDARY_SAMPLE_DEPTH_PX, SOFT_EDGE_FAR_DEPTH_PX);
    let colour = |i: usize| -> [f64; 3] {
        let m = |c: usize| planes[c.min(planes.len() - 1)][i] as f64;
        [m(0), m(1), m(2)]
    };
    if planes.is_empty() {
        return out;
    }
    let mut scan = |idx: &[usize]| {
        let (mut last, mut last_at, mut gap) = (0u32, 0usize, usize::MAX);
        for (k, &i) in idx.iter().enumerate() {
            let l = labels[i];
            if l == 0 {
                gap = gap.saturating_add(1);
                continue;
            }
            if last != 0 && l != last && gap <= REGION_ADJACENCY_PX {
                // Step back into `last` and forward into `l` by d (and
                // far) pixels, staying on each component.
                // The far walk passes boundary pixels inside the
                // component's region (the Canny edges of its grain when
                // `labels` are joined regions) and stops at another label.
                let (mut back, mut back_far, mut near_open) = (last_at, last_at, true);
                for j in (last_at.saturating_sub(far)..last_at).rev() {
                    let lj = labels[idx[j]];
                    if lj != last {
                        near_open = false;
                        if lj != 0 {
                            break;
                        }
                        continue;
                    }
                    if near_open && last_at - j <= d {
                        back = j;
                    }
                    back_far = j;
                }
                let (mut fwd, mut fwd_far, mut near_open) = (k, k, true);
                for (j, &q) in idx
                    .iter()
                    .enumerate()
                    .take((k + far + 1).min(idx.len()))
                    .skip(k + 1)
                {
                    if labels[q] != l {
                        near_open = false;
                        if labels[q] != 0 {
                            break;
                        }
                        continue;
                    }
                    if near_open && j - k <= d {
                        fwd = j;
                    }
                    fwd_far = j;
                }
                let sides = Sides {
                    a: colour(idx[back]),
                    b: colour(idx[fwd]),
                    far_a: colour(idx[back_far]),
                    far_b: colour(idx[fwd_far]),
                    n: 1,
                };
                let key = (last.min(l), last.max(l));
                let sides = if last < l { sides } else { sides.swapped() };
                out.entry(key).or_default().add(&sides);
            }
            last = l;
            last_at = k;
            gap = 0;
        }
    };
    let mut idx: Vec<usize> = Vec::with_capacity(w.max(h));
    for y in 0..h {
        idx.clear();
        idx.extend(y * w..(y + 1) * w);
        scan(&idx);
    }
    for x in 0..w {
        idx.clear();
        idx.extend((0..h).map(|y| y * w + x));
        scan(&idx);
    }
    out
}

/// The sums of [`boundary_sides`] between each pair of joined regions
/// (`root`: the root of every component; keys (smaller, larger) root),
/// over every pair of components between the two.
fn root_sides(
    labels: &[u32],
    (w, h): (usize, usize),
    planes: &[&[u8]],
    root: &[usize],
) -> HashMap<(usize, usize), Sides, FixedState> {
    let mut sides: HashMap<(usize, usize), Sides, FixedState> = HashMap::default();
    for ((a, b), s) in boundary_sides(labels, w, h, planes) {
        let (ra, rb) = (root[a as usize], root[b as usize]);
        if ra == rb {
            continue;
        }
        let (key, s) = if ra < rb {
            ((ra, rb), s)
        } else {
            ((rb, ra), s.swapped())
        };
        sides.entry(key).or_default().add(&s);
    }
    sides
}

/// The planes of a view as slices of the labelling's size (at most three).
fn plane_slices(planes: &[GrayImage], len: usize) -> Vec<&[u8]> {
    planes
        .iter()
        .take(3)
        .map(|p| p.as_raw().as_slice())
        .filter(|p| p.len() == len)
        .collect()
}

/// Joins, after the merges, the neighbouring object regions (neither
/// background) whose shared boundary is a soft edge, not a crease
/// (`region_soft_edge_ratio`): the step across it sampled
/// [`BOUNDARY_SAMPLE_DEPTH_PX`] into each side is at most
/// `region_soft_edge_ratio` of the step sampled [`SOFT_EDGE_FAR_DEPTH_PX`]
/// into each side, which is at least `region_merge_contrast` (the truth's
/// `min_contrast_grey`), over at least `region_boundary_min_px` crossings;
/// in colour views the two have the same chromaticity
/// (`shadow_chroma_tolerance`) and the darker at least `shadow_min_ratio`
/// of the brighter's brightness. Two faces meet at a crease, where the
/// colour steps within a pixel or two; a shadow cast on a face (its
/// penumbra) or the shading across one face changes gradually: a darker
/// region of a face's paint behind a gradual edge is that face. `root` is
/// updated.
fn join_soft_edges(
    comps: &mut [Component],
    root: &mut [usize],
    labels: &[u32],
    (w, h): (usize, usize),
    planes: &[GrayImage],
    t: &DetectorTuning,
) {
    if t.region_soft_edge_ratio <= 0.0 || t.region_boundary_min_px == 0 {
        return;
    }
    let p = plane_slices(planes, labels.len());
    if p.is_empty() {
        return;
    }
    let colour_view = p.len() == 3;
    let np = if colour_view { 3 } else { 1 };
    let grey = |c: [f32; 3]| if colour_view { luma(c) } else { c[0] };
    // The sides of the joined regions: a region's grain edges do not stop
    // the far samples.
    let joined: Vec<u32> = labels
        .iter()
        .map(|&l| if l == 0 { 0 } else { root[l as usize] as u32 })
        .collect();
    let mut soft: Vec<(usize, usize)> = boundary_sides(&joined, w, h, &p)
        .into_iter()
        .map(|((a, b), s)| ((a as usize, b as usize), s))
        .filter(|&((a, b), ref s)| {
            if s.n < t.region_boundary_min_px || comps[a].background || comps[b].background {
                return false;
            }
            let [na, nb, fa, fb] = s.means();
            let (near, far) = ((grey(na) - grey(nb)).abs(), (grey(fa) - grey(fb)).abs());
            if far < t.region_merge_contrast || near > t.region_soft_edge_ratio * far {
                return false;
            }
            if !colour_view {
                return true;
            }
            let (ma, mb) = (comps[a].mean(np), comps[b].mean(np));
            let (dark, light) = if luma(ma) <= luma(mb) {
                (ma, mb)
            } else {
                (mb, ma)
            };
            is_shadow_of(dark, light, t)
        })
        .map(|(k, _)| k)
        .collect();
    soft.sort_unstable();
    join_in_order(comps, root, soft);
}

/// Joins, after [`merge_low_contrast`], the neighbouring regions whose
/// colours on the two sides of their shared boundary
/// ([`boundary_sides`], summed over every pair of components between the
/// two) differ by less than `region_merge_contrast` in grey and at most
/// `region_merge_chroma` in chromaticity, over at least
/// `region_boundary_min_px` crossings: a face split by a smooth change of
/// shade is one region; two faces meeting at a crease keep the step.
/// Pairs in order of increasing step; `root` is updated.
fn merge_boundary_contrast(
    comps: &mut [Component],
    root: &mut [usize],
    labels: &[u32],
    (w, h): (usize, usize),
    planes: &[GrayImage],
    t: &DetectorTuning,
) {
    if t.region_merge_contrast <= 0.0 || t.region_boundary_min_px == 0 {
        return;
    }
    let p = plane_slices(planes, labels.len());
    if p.is_empty() {
        return;
    }
    let colour_view = p.len() == 3;
    let sides = root_sides(labels, (w, h), &p, root);
    let grey = |c: [f32; 3]| if colour_view { luma(c) } else { c[0] };
    let chroma_close = |a: [f32; 3], b: [f32; 3]| {
        if !colour_view {
            return true;
        }
        let (sa, sb) = (a.iter().sum::<f32>(), b.iter().sum::<f32>());
        if sa < 24.0 || sb < 24.0 {
            return true;
        }
        (0..2).all(|k| (a[k] / sa - b[k] / sb).abs() <= t.region_merge_chroma)
    };
    let mut order: Vec<(f32, usize, usize)> = sides
        .iter()
        .filter(|(_, v)| v.n >= t.region_boundary_min_px)
        .filter_map(|(&(a, b), s)| {
            let [ma, mb, _, _] = s.means();
            if colour_view && t.region_merge_colour_rule {
                // The truth's colour rule on the boundary samples.
                let d = crate::synth::colour_distance(ma, mb);
                return (d < t.region_merge_contrast).then_some((d, a, b));
            }
            let d = (grey(ma) - grey(mb)).abs();
            (d < t.region_merge_contrast && chroma_close(ma, mb)).then_some((d, a, b))
        })
        .collect();
    order.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    join_in_order(comps, root, order.into_iter().map(|(_, a, b)| (a, b)));
}

/// The crossings of one boundary ([`boundary_crossings`]): their number
/// and the sums of their midpoints' coordinates.
#[derive(Debug, Clone, Copy, Default)]
struct Crossings {
    n: u32,
    x: f64,
    y: f64,
}

impl Crossings {
    fn add(&mut self, o: Crossings) {
        self.n += o.n;
        self.x += o.x;
        self.y += o.y;
    }
}

/// The crossings of the boundary between each pair of neighbouring
/// components (a < b, as [`adjacent_pairs`]): every row and column run
/// from a pixel of one to a pixel of the other across at most
/// [`REGION_ADJACENCY_PX`] boundary pixels, with its midpoint.
fn boundary_crossings(labels: &[u32], w: usize, h: usize) -> HashMap<(u32, u32), Crossings> {
    let mut out: HashMap<(u32, u32), Crossings> = HashMap::new();
    let mut scan = |idx: &mut dyn Iterator<Item = usize>| {
        let (mut last, mut last_i, mut gap) = (0u32, 0usize, usize::MAX);
        for i in idx {
            let l = labels[i];
            if l == 0 {
                gap = gap.saturating_add(1);
                continue;
            }
            if last != 0 && l != last && gap <= REGION_ADJACENCY_PX {
                let e = out.entry((last.min(l), last.max(l))).or_default();
                e.n += 1;
                e.x += ((last_i % w) + (i % w)) as f64 / 2.0;
                e.y += ((last_i / w) + (i / w)) as f64 / 2.0;
            }
            last = l;
            last_i = i;
            gap = 0;
        }
    };
    for y in 0..h {
        scan(&mut (y * w..(y + 1) * w));
    }
    for x in 0..w {
        scan(&mut (0..h).map(|y| y * w + x));
    }
    out
}

/// Joins, after [`merge_low_contrast`], the neighbouring regions whose
/// affine colour fits ([`Moments::fit_at`], over all their pixels)
/// evaluated on their shared boundary (the mean of the fits' difference
/// over its crossings, [`boundary_crossings`]) differ by less than
/// `region_merge_contrast` in grey and at most `region_merge_chroma` in
/// chromaticity, over at least `region_boundary_min_px` crossings. The
/// pair of smallest step first; the fits and boundaries of joined regions
/// are those of their union, so each later step is read on the joined
/// regions. `root` is updated.
fn merge_boundary_fit(
    comps: &mut [Component],
    root: &mut [usize],
    labels: &[u32],
    (w, h): (usize, usize),
    colour_view: bool,
    t: &DetectorTuning,
) {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    if t.region_step_contrast <= 0.0 || t.region_boundary_min_px == 0 {
        return;
    }
    let n = comps.len();
    let mut adj: Vec<HashMap<usize, Crossings>> = vec![HashMap::new(); n];
    for ((a, b), c) in boundary_crossings(labels, w, h) {
        let (ra, rb) = (root[a as usize], root[b as usize]);
        if ra != rb {
            adj[ra].entry(rb).or_default().add(c);
            adj[rb].entry(ra).or_default().add(c);
        }
    }
    let step = |comps: &[Component], a: usize, b: usize, c: &Crossings| -> Option<f32> {
        if c.n < t.region_boundary_min_px {
            return None;
        }
        let (px, py) = (c.x / c.n as f64, c.y / c.n as f64);
        let (ca, cb) = (
            comps[a].moments.fit_at(px, py, t.region_fit_min_px as f64),
            comps[b].moments.fit_at(px, py, t.region_fit_min_px as f64),
        );
        let grey = |c: [f32; 3]| if colour_view { luma(c) } else { c[0] };
        let against_floor =
            t.region_background_grey_only && (comps[a].background != comps[b].background);
        let d = if against_floor {
            // The truth's rule against the turntable top: the region's
            // mean grey against the floor's (fitted) grey beside it.
            let np = if colour_view { 3 } else { 1 };
            if comps[a].background {
                (grey(ca) - grey(comps[b].mean(np))).abs()
            } else {
                (grey(comps[a].mean(np)) - grey(cb)).abs()
            }
        } else {
            (grey(ca) - grey(cb)).abs()
        };
        if colour_view && t.region_merge_colour_rule && !against_floor {
            // The truth's colour rule on the fits.
            let d = crate::synth::colour_distance(ca, cb);
            return (d < t.region_step_contrast).then_some(d);
        }
        let grey_only = !colour_view || against_floor;
        (d < t.region_step_contrast && (grey_only || chroma_close(ca, cb, t))).then_some(d)
    };
    // (step's bits, a < b, a's and b's join counts when it was read)
    type Entry = (u32, usize, usize, u32, u32);
    let mut heap: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
    for (a, m) in adj.iter().enumerate() {
        for (&b, c) in m {
            if a < b {
                if let Some(d) = step(comps, a, b, c) {
                    heap.push(Reverse((d.to_bits(), a, b, 0, 0)));
                }
            }
        }
    }
    let mut stamp = vec![0u32; n];
    let mut parent: Vec<usize> = (0..n).collect();
    while let Some(Reverse((_, a, b, sa, sb))) = heap.pop() {
        if parent[a] != a || parent[b] != b || stamp[a] != sa || stamp[b] != sb {
            continue;
        }
        let (keep, gone) = (a, b);
        let g = std::mem::take(&mut comps[gone]);
        comps[keep].absorb(g);
        parent[gone] = keep;
        stamp[keep] += 1;
        stamp[gone] += 1;
        for (o, c) in std::mem::take(&mut adj[gone]) {
            adj[o].remove(&gone);
            if o != keep {
                adj[o].entry(keep).or_default().add(c);
                adj[keep].entry(o).or_default().add(c);
            }
        }
        for (&o, c) in &adj[keep] {
            if let Some(d) = step(comps, keep, o, c) {
                let (x, y) = (keep.min(o), keep.max(o));
                heap.push(Reverse((d.to_bits(), x, y, stamp[x], stamp[y])));
            }
        }
    }
    for r in root.iter_mut() {
        *r = find_root(&mut parent, *r);
    }
}

/// The root of `x` in the union-find forest `p` (path halving).
fn find_root(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// Joins the components of each pair, in the given order, into the lower
/// of their two roots (the later-numbered component is absorbed), then
/// maps `root` through the joins: the step shared by the boundary-contrast
/// and soft-edge merges.
fn join_in_order(
    comps: &mut [Component],
    root: &mut [usize],
    pairs: impl IntoIterator<Item = (usize, usize)>,
) {
    let mut parent: Vec<usize> = (0..comps.len()).collect();
    for (a, b) in pairs {
        let (ra, rb) = (find_root(&mut parent, a), find_root(&mut parent, b));
        if ra == rb {
            continue;
        }
        let (keep, gone) = (ra.min(rb), ra.max(rb));
        let g = std::mem::take(&mut comps[gone]);
        comps[keep].absorb(g);
        parent[gone] = keep;
    }
    for r in root.iter_mut() {
        *r = find_root(&mut parent, *r);
    }
}

/// True when two colours' chromaticities (r, g of r+g+b) differ by at
/// most `region_merge_chroma`, or either is too dark (below ~8 grey
/// levels a channel ratio is noise: grey decides).
fn chroma_close(a: [f32; 3], b: [f32; 3], t: &DetectorTuning) -> bool {
    let (sa, sb) = (a.iter().sum::<f32>(), b.iter().sum::<f32>());
    if sa < 24.0 || sb < 24.0 {
        return true;
    }
    (0..2).all(|k| (a[k] / sa - b[k] / sb).abs() <= t.region_merge_chroma)
}

/// `x.round().clamp(0.0, 255.0) as usize` for a luma x ≥ 0 (0–255 up to
/// rounding), without the libm call `f32::round` is on the baseline
/// x86-64 target: the truncation t plus one when the fraction x − t
/// (exact below 2²³) is at least ½, which is round-half-away-from-zero
/// for x ≥ 0.
fn round_grey(x: f32) -> usize {
    let t = x.clamp(0.0, 255.0) as u32;
    (t + u32::from(x - t as f32 >= 0.5)).min(255) as usize
}

/// Rec. 709 luma of a mean colour (the grey `to_luma8` gives).
fn luma(c: [f32; 3]) -> f32 {
    use crate::synth::render::LUMA;
    LUMA[0] * c[0] + LUMA[1] * c[1] + LUMA[2] * c[2]
}

/// Joins neighbouring components of low contrast (`region_merge_contrast`,
/// `region_merge_chroma`): the pairs in order of increasing grey
/// difference of their current joined means (a union-find whose roots
/// carry the joined sums and area), so a small piece between a face and
/// the floor joins the closer one first and cannot chain them. The root
/// of every component afterwards, with the joined sums, area and
/// background flag on the roots.
fn merge_low_contrast(
    comps: &mut [Component],
    pairs: &[(u32, u32)],
    planes: usize,
    t: &DetectorTuning,
) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..comps.len()).collect();
    if t.region_merge_contrast <= 0.0 {
        return parent;
    }
    let grey = |c: &Component| {
        let m = c.mean(planes);
        if planes == 3 {
            luma(m)
        } else {
            m[0]
        }
    };
    let close_chroma = |a: &Component, b: &Component| {
        if planes != 3 {
            return true;
        }
        let (ma, mb) = (a.mean(3), b.mean(3));
        let (sa, sb) = (ma.iter().sum::<f32>(), mb.iter().sum::<f32>());
        // Below ~8 grey levels a channel ratio is noise: grey decides.
        if sa < 24.0 || sb < 24.0 {
            return true;
        }
        (0..2).all(|k| (ma[k] / sa - mb[k] / sb).abs() <= t.region_merge_chroma)
    };
    // The truth's colour rule (`region_merge_colour_rule`): grey and hue
    // difference of the mean colours, which no chromaticity test needs.
    let max_channel = planes == 3 && t.region_merge_colour_rule;
    let dist = |a: &Component, b: &Component| {
        if max_channel {
            crate::synth::colour_distance(a.mean(3), b.mean(3))
        } else {
            (grey(a) - grey(b)).abs()
        }
    };
    let mut order: Vec<(f32, usize, usize)> = pairs
        .iter()
        .map(|&(a, b)| {
            let (a, b) = (a as usize, b as usize);
            (dist(&comps[a], &comps[b]), a, b)
        })
        .filter(|&(d, _, _)| d < t.region_merge_contrast)
        .collect();
    order.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    for (_, a, b) in order {
        let (ra, rb) = (find_root(&mut parent, a), find_root(&mut parent, b));
        if ra == rb {
            continue;
        }
        let (ca, cb) = (&comps[ra], &comps[rb]);
        let grey_only =
            max_channel || (t.region_background_grey_only && (ca.background || cb.background));
        if dist(ca, cb) >= t.region_merge_contrast || !(grey_only || close_chroma(ca, cb)) {
            continue;
        }
        let (keep, gone) = (ra.min(rb), ra.max(rb));
        let g = std::mem::take(&mut comps[gone]);
        comps[keep].absorb(g);
        parent[gone] = keep;
    }
    (0..comps.len())
        .map(|i| find_root(&mut parent, i))
        .collect()
}

/// Rows per band of the floor model: the floor's brightness changes down
/// the image (light fall-off, the view's slant), so its grey range is
/// taken per band of this many rows.
pub const FLOOR_BAND_PX: usize = 16;

/// The floor model (colour views, `floor_model`): the pixels of the
/// background regions (border-connected or known) give the floor's mean
/// chromaticity and, per band of [`FLOOR_BAND_PX`] rows, its grey range
/// (the `floor_grey_quantile` and 1 − `floor_grey_quantile` quantiles).
/// A region whose mean chromaticity is within `floor_chroma_tolerance` of
/// the floor's and whose mean grey lies in the range of the band of its
/// centre row is a piece of floor texture (grain and blotches cut off by
/// their own edges) and joins the background.
#[allow(clippy::too_many_arguments)]
fn floor_model(
    comps: &mut [Component],
    root: &[usize],
    border: &[bool],
    labels: &[u32],
    (w, h): (u32, u32),
    planes: &[GrayImage],
    t: &DetectorTuning,
) {
    let (w, h) = (w as usize, h as usize);
    let p: Vec<&[u8]> = planes
        .iter()
        .take(3)
        .map(|p| p.as_raw().as_slice())
        .collect();
    if w == 0 || h == 0 || p.len() != 3 || p.iter().any(|q| q.len() != w * h) {
        return;
    }
    let bands = h.div_ceil(FLOOR_BAND_PX);
    let mut hist = vec![[0u32; 256]; bands];
    let mut rows = vec![(0u64, 0u32); comps.len()];
    // Whether each label's pixels are floor, looked up once per label.
    let floor: Vec<bool> = (0..comps.len())
        .map(|l| {
            l != 0
                && if t.floor_from_border {
                    border[l]
                } else {
                    comps[root[l]].background
                }
        })
        .collect();
    // Integer sums (the f64 sums they replace were of integers, exact).
    let mut isums = [0u64; 3];
    for (y, row) in labels.chunks_exact(w).enumerate().take(h) {
        let hb = &mut hist[y / FLOOR_BAND_PX];
        for (x, &l) in row.iter().enumerate() {
            let l = l as usize;
            if l == 0 {
                continue;
            }
            let i = y * w + x;
            if floor[l] {
                let c = [p[0][i], p[1][i], p[2][i]];
                hb[round_grey(luma(c.map(|v| v as f32)))] += 1;
                for k in 0..3 {
                    isums[k] += c[k] as u64;
                }
            } else {
                let r = root[l];
                rows[r].0 += y as u64;
                rows[r].1 += 1;
            }
        }
    }
    let sums = isums.map(|v| v as f64);
    let total: f64 = sums.iter().sum();
    if total <= 0.0 {
        return;
    }
    let chroma = [sums[0] / total, sums[1] / total];
    let q = t.floor_grey_quantile.clamp(0.0, 0.5) as f64;
    let range: Vec<Option<(f32, f32)>> = hist
        .iter()
        .map(|hb| {
            let n: u32 = hb.iter().sum();
            // Too few floor pixels in a band to say what the floor is.
            if n < (w as u32).max(1) {
                return None;
            }
            let at = |f: f64| {
                let target = (f * n as f64).ceil().max(1.0) as u32;
                let mut acc = 0;
                for (g, &c) in hb.iter().enumerate() {
                    acc += c;
                    if acc >= target {
                        return g as f32;
                    }
                }
                255.0
            };
            Some((at(q), at(1.0 - q)))
        })
        .collect();
    for (i, c) in comps.iter_mut().enumerate().skip(1) {
        if root[i] != i || c.background || rows[i].1 == 0 {
            continue;
        }
        let m = c.mean(3);
        let s: f32 = m.iter().sum();
        if s < 24.0 {
            continue;
        }
        let close = (0..2).all(|k| (m[k] / s - chroma[k] as f32).abs() <= t.floor_chroma_tolerance);
        let band = (rows[i].0 / rows[i].1 as u64) as usize / FLOOR_BAND_PX;
        let g = luma(m);
        if close && range[band.min(bands - 1)].is_some_and(|(lo, hi)| g >= lo && g <= hi) {
            c.background = true;
        }
    }
}

/// True when a component of mean colour `c` is a cast shadow on a
/// background component of mean colour `b`: the same chromaticity (r, g of
/// r+g+b within `shadow_chroma_tolerance`) and a brightness between
/// `shadow_min_ratio` and 1 (+ `shadow_chroma_tolerance`) of it.
pub fn is_shadow_of(c: [f32; 3], b: [f32; 3], t: &DetectorTuning) -> bool {
    let (sc, sb) = (c.iter().sum::<f32>(), b.iter().sum::<f32>());
    // Below ~8 grey levels a channel ratio is noise.
    if sc < 24.0 || sb < 24.0 {
        return false;
    }
    let ratio = sc / sb;
    let tol = t.shadow_chroma_tolerance;
    let chroma_close = (0..2).all(|k| (c[k] / sc - b[k] / sb).abs() <= tol);
    chroma_close && ratio >= t.shadow_min_ratio && ratio <= 1.0 + tol
}

/// ⟨r⟩ of labelled components (`labels`: 0 = boundary, 1..=n, row-major,
/// `w`×`h`), whatever labelled them: components that touch the border or a
/// pixel of `known_background` are background, then (colour views, three
/// `planes`) every component that [`is_shadow_of`] a neighbouring
/// background component joins the background, until none does; the rest
/// of at least `min_region_area_px` pixels are counted.
pub fn count_labelled(
    labels: &[u32],
    n: u32,
    size: (u32, u32),
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> u32 {
    counted_regions(labels, n, size, planes, known_background, cfg, t).len() as u32
}

/// The components of a labelling joined and classified: the joined
/// components (sums and background flag on the roots) and the root of
/// every component (see [`count_labelled`]).
fn classify(
    labels: &[u32],
    n: u32,
    size: (u32, u32),
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> (Vec<Component>, Vec<usize>) {
    let (mut comps, root, pairs, floor) =
        classify_unshadowed(labels, n, size, planes, known_background, t);
    join_shadows(&mut comps, &pairs, floor, planes.len(), t);
    (comps, root)
}

/// [`classify`] up to the cast-shadow rule ([`Unshadowed`]).
fn classify_unshadowed(
    labels: &[u32],
    n: u32,
    (w, h): (u32, u32),
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> Unshadowed {
    let fit = t.region_boundary_step == BoundaryStep::Fit;
    let mut comps = component_stats(labels, n, w, h, planes, known_background, fit);
    // Background before any joining: border-connected or known.
    let border: Vec<bool> = comps.iter().map(|c| c.background).collect();
    // The floor's colour: the mean of those components (for the shadow
    // rule's `shadow_against_floor`).
    let mut floor = Component::default();
    for c in comps.iter().filter(|c| c.background) {
        floor.area += c.area;
        for (s, x) in floor.sums.iter_mut().zip(c.sums) {
            *s += x;
        }
    }
    let floor = (floor.area > 0).then(|| floor.mean(planes.len().min(3)));
    let pairs = adjacent_pairs(labels, w as usize, h as usize);
    let np = if planes.len() == 3 { 3 } else { 1 };
    let root = if t.region_fit_first && t.region_boundary_step == BoundaryStep::Fit {
        // Pieces of one face first (by the step on their boundary), then
        // the truth's rule on the joined faces (by their mean greys).
        let mut root: Vec<usize> = (0..comps.len()).collect();
        merge_boundary_fit(
            &mut comps,
            &mut root,
            labels,
            (w as usize, h as usize),
            np == 3,
            t,
        );
        let joined = joined_pairs(&pairs, &root);
        let second = merge_low_contrast(&mut comps, &joined, np, t);
        for r in root.iter_mut() {
            *r = second[*r];
        }
        root
    } else {
        let mut root = merge_low_contrast(&mut comps, &pairs, np, t);
        match t.region_boundary_step {
            BoundaryStep::Fit => merge_boundary_fit(
                &mut comps,
                &mut root,
                labels,
                (w as usize, h as usize),
                np == 3,
                t,
            ),
            BoundaryStep::Samples => merge_boundary_contrast(
                &mut comps,
                &mut root,
                labels,
                (w as usize, h as usize),
                planes,
                t,
            ),
        }
        root
    };
    let mut root = root;
    join_soft_edges(
        &mut comps,
        &mut root,
        labels,
        (w as usize, h as usize),
        planes,
        t,
    );
    classify_background(
        comps,
        root,
        &pairs,
        &border,
        floor,
        labels,
        (w, h),
        planes,
        t,
    )
}

/// The distinct pairs of neighbouring joined regions (`root`: the root of
/// every component), each as (smaller, larger) root, sorted.
fn joined_pairs(pairs: &[(u32, u32)], root: &[usize]) -> Vec<(u32, u32)> {
    let mut joined: Vec<(u32, u32)> = pairs
        .iter()
        .map(|&(a, b)| {
            let (a, b) = (root[a as usize] as u32, root[b as usize] as u32);
            (a.min(b), a.max(b))
        })
        .filter(|(a, b)| a != b)
        .collect();
    joined.sort_unstable();
    joined.dedup();
    joined
}

/// The floor model and the cast shadows of [`classify`] on joined
/// components (`root`: the root of every component; `pairs`: the
/// neighbouring components before joining; `border`: the components that
/// were background before joining; `floor`: their mean colour).
#[allow(clippy::too_many_arguments)]
fn classify_background(
    mut comps: Vec<Component>,
    root: Vec<usize>,
    pairs: &[(u32, u32)],
    border: &[bool],
    floor: Option<[f32; 3]>,
    labels: &[u32],
    (w, h): (u32, u32),
    planes: &[GrayImage],
    t: &DetectorTuning,
) -> Unshadowed {
    // The pairs between the joined regions.
    let pairs = joined_pairs(pairs, &root);
    if planes.len() == 3 && t.floor_model {
        floor_model(&mut comps, &root, border, labels, (w, h), planes, t);
    }
    (comps, root, pairs, floor)
}

/// What [`classify`] has before the cast-shadow rule: the joined
/// components, the root of every component, the pairs of neighbouring
/// joined components and the floor's mean colour. The rule is the only
/// step that reads `shadow_min_ratio` and `shadow_against_floor` (issue
/// #16: the views' two background masks share the rest,
/// [`background_pixels_each`]).
type Unshadowed = (
    Vec<Component>,
    Vec<usize>,
    Vec<(u32, u32)>,
    Option<[f32; 3]>,
);

/// The cast-shadow rule of [`classify`] (colour views, three `planes`):
/// every component that [`is_shadow_of`] a neighbouring background
/// component (`pairs`) joins the background, until none does.
fn join_shadows(
    comps: &mut [Component],
    pairs: &[(u32, u32)],
    floor: Option<[f32; 3]>,
    planes: usize,
    t: &DetectorTuning,
) {
    if planes == 3 && t.shadow_min_ratio < 1.0 {
        loop {
            let mut changed = false;
            for &(a, b) in pairs {
                let (a, b) = (a as usize, b as usize);
                for (x, y) in [(a, b), (b, a)] {
                    // The shadow's floor: the background neighbour's
                    // colour, or with `shadow_against_floor` the floor's
                    // (a face wrongly made background casts no "shadow"
                    // onto the darker faces of its paint).
                    let of = match floor {
                        Some(f) if t.shadow_against_floor => f,
                        _ => comps[y].mean(3),
                    };
                    if !comps[x].background
                        && comps[y].background
                        && is_shadow_of(comps[x].mean(3), of, t)
                    {
                        comps[x].background = true;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
    }
}

/// Distance (pixels) within which a boundary pixel looks for labelled
/// pixels in [`background_pixels`].
pub const BACKGROUND_EDGE_RADIUS_PX: usize = 2;

/// The pixels of a view that the region classification calls background
/// (border-connected, known, floor texture, cast shadows), row-major; a
/// boundary pixel is background when every labelled pixel within
/// [`BACKGROUND_EDGE_RADIUS_PX`] is (and there is one): the edges of the
/// floor's grain, not a silhouette. Used to keep the floor's edges from
/// voting for circles.
pub fn background_pixels(
    grad: &Gradient,
    edge: Option<&GrayImage>,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> Vec<bool> {
    let mut masks = background_pixels_each(grad, edge, planes, known_background, &[t]);
    masks.pop().unwrap_or_default()
}

/// [`background_pixels`] with each of `tunings`, one mask each. Tunings
/// that differ from the first in `shadow_min_ratio` only (the lines' floor
/// and the circles', [`super::line_floor_tuning`]) share the labelling
/// and the classification up to the cast-shadow rule, the one step that
/// reads it (issue #16: the two masks of a colour view were two whole
/// classifications); any other is computed on its own. The same masks as
/// one [`background_pixels`] call per tuning (a test).
pub fn background_pixels_each(
    grad: &Gradient,
    edge: Option<&GrayImage>,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    tunings: &[&DetectorTuning],
) -> Vec<Vec<bool>> {
    let Some(&first) = tunings.first() else {
        return Vec::new();
    };
    let (w, h) = (grad.width, grad.height);
    let (labels, n) = label_view(grad, edge, planes, known_background, first);
    if labels.len() != w as usize * h as usize {
        return vec![vec![false; w as usize * h as usize]; tunings.len()];
    }
    let shares = |t: &DetectorTuning| {
        *t == DetectorTuning {
            shadow_min_ratio: t.shadow_min_ratio,
            shadow_against_floor: t.shadow_against_floor,
            ..first.clone()
        }
    };
    let unshadowed = classify_unshadowed(&labels, n, (w, h), planes, known_background, first);
    tunings
        .iter()
        .map(|&t| {
            if !shares(t) {
                return background_pixels_each(grad, edge, planes, known_background, &[t])
                    .pop()
                    .unwrap_or_default();
            }
            let (comps, root, pairs, floor) = &unshadowed;
            let mut comps = comps.clone();
            join_shadows(&mut comps, pairs, *floor, planes.len(), t);
            background_mask(&labels, &comps, root, w as usize, h as usize)
        })
        .collect()
}

/// The mask of [`background_pixels`] from a classified labelling.
fn background_mask(
    labels: &[u32],
    comps: &[Component],
    root: &[usize],
    w: usize,
    h: usize,
) -> Vec<bool> {
    // Per pixel: 0 boundary, 1 background, 2 other (a region's label).
    let kind: Vec<u8> = (0..comps.len())
        .map(|l| match l {
            0 => 0,
            l if comps[root[l]].background => 1,
            _ => 2,
        })
        .collect();
    let state: Vec<u8> = labels.iter().map(|&l| kind[l as usize]).collect();
    // A boundary pixel is background when the OR of the states within the
    // (2k + 1)² window (clamped at the border) is 1: some labelled pixel
    // is background and none is not. The window's OR is separable: one
    // pass along the rows, one down the columns.
    let win = window_or(&state, w, h, BACKGROUND_EDGE_RADIUS_PX);
    state
        .iter()
        .zip(&win)
        .map(|(&s, &o)| match s {
            0 => o == 1,
            s => s == 1,
        })
        .collect()
}

/// The OR of `v` (`w`×`h`, row-major) over the window of radius `k`
/// about each pixel, clamped at the image border: a row pass, then a
/// column pass.
fn window_or(v: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
    if w == 0 || h == 0 || v.len() != w * h {
        return v.to_vec();
    }
    let mut rows = vec![0u8; w * h];
    for (src, dst) in v.chunks_exact(w).zip(rows.chunks_exact_mut(w)) {
        // The clamped window is the pixel and its neighbours at offsets
        // ±1..=k that are inside the row: one shifted OR per offset.
        dst.copy_from_slice(src);
        for d in 1..=k.min(w - 1) {
            for (o, &s) in dst[d..].iter_mut().zip(&src[..w - d]) {
                *o |= s;
            }
            for (o, &s) in dst[..w - d].iter_mut().zip(&src[d..]) {
                *o |= s;
            }
        }
    }
    let mut out = vec![0u8; w * h];
    for (y, dst) in out.chunks_exact_mut(w).enumerate() {
        for yy in y.saturating_sub(k)..(y + k + 1).min(h) {
            for (d, &s) in dst.iter_mut().zip(&rows[yy * w..(yy + 1) * w]) {
                *d |= s;
            }
        }
    }
    out
}

/// One region [`count_labelled`] counts.
#[derive(Debug, Clone, PartialEq)]
pub struct CountedRegion {
    /// The component label it is known by (the smallest of those joined).
    pub label: u32,
    /// Every component label joined into it (`label` among them).
    pub labels: Vec<u32>,
    /// Pixels.
    pub area: u32,
    /// Mean colour (a grey view repeats its plane).
    pub mean: [f32; 3],
}

/// The boundary pixels (label 0) each component is given for its area
/// (`region_area_share_px`): `radius` passes of a 4-connected dilation of
/// the labels into the boundary, each boundary pixel taking the label of
/// the first already-labelled neighbour (left, up, right, down) of the
/// previous pass — the nearest component in 4-connected steps, ties to
/// that order. Per label (index = label, 0 unused), the number of boundary
/// pixels given to it. Written here (a bounded multi-source breadth-first
/// spread; imageproc's distance transform gives no nearest label).
pub fn boundary_share(labels: &[u32], w: usize, h: usize, n: u32, radius: u32) -> Vec<u32> {
    let mut share = vec![0u32; n as usize + 1];
    if radius == 0 || w == 0 || h == 0 || labels.len() != w * h {
        return share;
    }
    let mut cur = labels.to_vec();
    let mut next = cur.clone();
    for _ in 0..radius {
        let mut grew = false;
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if cur[i] != 0 {
                    continue;
                }
                let l = [
                    (x > 0).then(|| cur[i - 1]),
                    (y > 0).then(|| cur[i - w]),
                    (x + 1 < w).then(|| cur[i + 1]),
                    (y + 1 < h).then(|| cur[i + w]),
                ]
                .into_iter()
                .flatten()
                .find(|&l| l != 0);
                if let Some(l) = l {
                    next[i] = l;
                    share[l as usize] += 1;
                    grew = true;
                }
            }
        }
        if !grew {
            break;
        }
        cur.copy_from_slice(&next);
    }
    share
}

/// The regions [`count_labelled`] counts, by smallest label.
pub fn counted_regions(
    labels: &[u32],
    n: u32,
    (w, h): (u32, u32),
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> Vec<CountedRegion> {
    if labels.len() != w as usize * h as usize {
        return Vec::new();
    }
    let np = if planes.len() == 3 { 3 } else { 1 };
    let (comps, root) = classify(labels, n, (w, h), planes, known_background, t);
    // The area the min-area test reads: the interior plus the boundary
    // pixels given to the region's components.
    let mut full: Vec<u32> = comps.iter().map(|c| c.area).collect();
    if t.region_area_share_px > 0 {
        let share = boundary_share(labels, w as usize, h as usize, n, t.region_area_share_px);
        let mut with_share = full.clone();
        for (l, &s) in share.iter().enumerate().skip(1) {
            if let Some(f) = root.get(l).and_then(|&r| with_share.get_mut(r)) {
                *f += s;
            }
        }
        // A region below the min area by its interior that borders one
        // region only is a spot on it (a grain of the floor, a highlight
        // on a face), not a thin face between two others: its share does
        // not count.
        let mut first_neighbour = vec![usize::MAX; comps.len()];
        let mut two = vec![false; comps.len()];
        for (a, b) in adjacent_pairs(labels, w as usize, h as usize) {
            // Every background region is one neighbour: the floor.
            let id = |r: usize| if comps[r].background { 0 } else { r };
            let (ra, rb) = (root[a as usize], root[b as usize]);
            if ra == rb || id(ra) == id(rb) {
                continue;
            }
            for (x, y) in [(ra, id(rb)), (rb, id(ra))] {
                match first_neighbour[x] {
                    usize::MAX => first_neighbour[x] = y,
                    f if f != y => two[x] = true,
                    _ => {}
                }
            }
        }
        for (i, f) in full.iter_mut().enumerate() {
            if two[i] {
                *f = with_share[i];
            }
        }
    }
    let mut out: Vec<CountedRegion> = comps
        .iter()
        .enumerate()
        .skip(1)
        .filter(|&(i, c)| root[i] == i && !c.background && full[i] >= cfg.min_region_area_px)
        .map(|(i, c)| CountedRegion {
            label: i as u32,
            labels: Vec::new(),
            area: c.area,
            mean: c.mean(np),
        })
        .collect();
    for (i, &r) in root.iter().enumerate().skip(1) {
        if let Ok(k) = out.binary_search_by_key(&(r as u32), |c| c.label) {
            out[k].labels.push(i as u32);
        }
    }
    out
}

/// ⟨r⟩ of a view by the pure-Rust backend: the interior mask of the
/// smoothed gradient (minus the Canny edges when given, see
/// [`interior_mask_with_edges`]; pixels of `known_background` are
/// interior), our labelling, then [`count_labelled`].
pub fn count_view(
    grad: &Gradient,
    edge: Option<&GrayImage>,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    cfg: &DetectorConfig,
    t: &DetectorTuning,
) -> u32 {
    let (labels, n) = label_view(grad, edge, planes, known_background, t);
    count_labelled(
        &labels,
        n,
        (grad.width, grad.height),
        planes,
        known_background,
        cfg,
        t,
    )
}

/// The components of a view the region count classifies, by
/// `region_segmentation`: the edge-closed interior mask of the smoothed
/// gradient (minus the Canny edges when given; pixels of
/// `known_background` are interior) labelled by [`label_components`], or
/// the graph segmentation of the planes ([`super::graph::segment`]).
pub fn label_view(
    grad: &Gradient,
    edge: Option<&GrayImage>,
    planes: &[GrayImage],
    known_background: Option<&[bool]>,
    t: &DetectorTuning,
) -> (Vec<u32>, u32) {
    if t.region_segmentation == RegionSegmentation::Graph {
        return super::graph::segment(planes, t);
    }
    let mut mask = match edge {
        Some(e) => interior_mask_with_edges(grad, e, t),
        None => interior_mask(grad, t),
    };
    open_known_background(&mut mask, known_background);
    label_components(&mask)
}

/// Makes every pixel of `known_background` interior (255) in an interior
/// mask, so that the known background and what touches it is one
/// background component.
pub fn open_known_background(mask: &mut GrayImage, known_background: Option<&[bool]>) {
    if let Some(b) = known_background {
        if b.len() == mask.as_raw().len() {
            for (p, &bg) in mask.iter_mut().zip(b) {
                if bg {
                    *p = 255;
                }
            }
        }
    }
}

/// The same areas by imageproc's labelling (the reference of the test).
#[cfg(test)]
fn component_areas_imageproc(mask: &GrayImage) -> Vec<u32> {
    let (w, h) = mask.dimensions();
    let labels = connected_components(mask, Connectivity::Four, Luma([0u8]));
    let mut area: Vec<u32> = Vec::new();
    let mut border: Vec<bool> = Vec::new();
    for (x, y, p) in labels.enumerate_pixels() {
        let l = p[0] as usize;
        if l == 0 {
            continue;
        }
        if area.len() <= l {
            area.resize(l + 1, 0);
            border.resize(l + 1, false);
        }
        area[l] += 1;
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
            border[l] = true;
        }
    }
    let mut out: Vec<u32> = area
        .iter()
        .zip(&border)
        .skip(1)
        .filter(|(&a, &b)| a > 0 && !b)
        .map(|(&a, _)| a)
        .collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn border_components_are_background() {
        // A 10×10 mask, interior everywhere except a ring at rows/cols 2
        // and 7: the inside of the ring (4×4 = 16 px) is one region; the
        // outside touches the border.
        let m = GrayImage::from_fn(10, 10, |x, y| {
            let ring = ((x == 2 || x == 7) && (2..=7).contains(&y))
                || ((y == 2 || y == 7) && (2..=7).contains(&x));
            Luma([if ring { 0 } else { 255 }])
        });
        assert_eq!(component_areas(&m), vec![16]);
        assert_eq!(component_areas_imageproc(&m), vec![16]);
        // A 1×1 interior pixel touches the border: background.
        assert!(component_areas(&GrayImage::from_pixel(1, 1, Luma([255]))).is_empty());
    }

    #[test]
    fn a_shadow_is_darker_floor_of_the_same_chromaticity() {
        let t = DetectorTuning::default();
        let floor = [170.0, 150.0, 120.0];
        assert!(is_shadow_of(floor.map(|c| c * 0.6), floor, &t));
        assert!(is_shadow_of(floor, floor, &t));
        // Too dark, brighter, or another hue: no shadow.
        assert!(!is_shadow_of(floor.map(|c| c * 0.3), floor, &t));
        assert!(!is_shadow_of(floor.map(|c| c * 1.3), floor, &t));
        assert!(!is_shadow_of([150.0, 60.0, 60.0], floor, &t));
    }

    /// A w×h labelling and its three colour planes, both from `at(x, y)`
    /// = (label, RGB) per pixel.
    fn labelled_rgb(
        w: u32,
        h: u32,
        at: impl Fn(usize, usize) -> (u32, [u8; 3]),
    ) -> (Vec<u32>, Vec<GrayImage>) {
        let mut labels = vec![0u32; (w * h) as usize];
        let mut planes = vec![GrayImage::from_pixel(w, h, Luma([0])); 3];
        for y in 0..h as usize {
            for x in 0..w as usize {
                let i = y * w as usize + x;
                let (l, c) = at(x, y);
                labels[i] = l;
                for (p, v) in planes.iter_mut().zip(c) {
                    let px: &mut [u8] = p;
                    px[i] = v;
                }
            }
        }
        (labels, planes)
    }

    #[test]
    fn a_shadow_next_to_the_background_joins_it() {
        // 12×6, three planes: the border floor (label 1) around a shadow
        // (2, cols 2..5) and an object (3, cols 7..10), each 4×4 inside a
        // boundary ring; labels by hand.
        let (w, h) = (12u32, 6u32);
        let floor = [170u8, 150, 120];
        let (labels, planes) = labelled_rgb(w, h, |x, y| match (x, y) {
            (2..=4, 2..=3) => (2, floor.map(|c| (c as f32 * 0.6) as u8)),
            (7..=9, 2..=3) => (3, [60, 150, 70]),
            (1..=5, 1..=4) | (6..=10, 1..=4) => (0, [0, 0, 0]),
            _ => (1, floor),
        });
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let t = DetectorTuning::default();
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes, None, &cfg, &t),
            1
        );
        let off = DetectorTuning {
            shadow_min_ratio: 1.0,
            ..t.clone()
        };
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes, None, &cfg, &off),
            2
        );
        // Grey views have no chromaticity: the rule does not apply.
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes[..1], None, &cfg, &t),
            2
        );
        // A pixel known to be background makes its component background.
        let mut known = vec![false; 72];
        known[2 * 12 + 8] = true;
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes, Some(&known), &cfg, &t),
            0
        );
    }

    #[test]
    fn a_thin_face_counts_by_its_share_of_the_boundary_band_and_a_spot_does_not() {
        // 40×20 by hand: the border floor (label 1, grey 150); a red face
        // (2: rows 5–10, 18×6 = 108 px); below it, across a boundary band
        // of 2 rows, a thin blue face (3: row 13, 18 px: a sliver whose
        // band took the rest); boundary rows 14–16 down to the floor; and
        // in the floor a bright spot (4: 4×4 = 16 px inside a 2-px ring).
        let (labels, planes) = labelled_rgb(40, 20, |x, y| match (x, y) {
            (6..=23, 5..=10) => (2, [200, 60, 60]),
            (6..=23, 13) => (3, [60, 60, 200]),
            (4..=25, 3..=16) => (0, [0, 0, 0]),
            (31..=34, 7..=10) => (4, [230, 230, 230]),
            (29..=36, 5..=12) => (0, [0, 0, 0]),
            _ => (1, [150, 150, 150]),
        });
        let (w, h) = (40u32, 20u32);
        let cfg = DetectorConfig {
            min_region_area_px: 60,
            ..Default::default()
        };
        let share = |px: u32| DetectorTuning {
            region_area_share_px: px,
            ..DetectorTuning::default()
        };
        let count = |cfg: &DetectorConfig, t: &DetectorTuning| {
            count_labelled(&labels, 4, (w, h), &planes, None, cfg, t)
        };
        // The interior alone: the sliver's 18 px are below the min area.
        assert_eq!(count(&cfg, &share(0)), 1);
        // With its band (rows 12, 14 and 15, and the ends) it is a face.
        assert_eq!(count(&cfg, &share(2)), 2);
        let bands = boundary_share(&labels, w as usize, h as usize, 4, 2);
        assert!(bands[3] + 18 >= 60 && bands[3] <= 3 * 22 + 4, "{bands:?}");
        // The spot: 16 px inside, its inner ring (16 px more) given to it,
        // but it borders the floor only: a grain of the floor, no face,
        // whatever its share — with a min area of 20 it is not counted
        // (the face and the sliver are), with one of 16 its interior alone
        // counts it.
        assert!(bands[4] >= 16, "{bands:?}");
        let small = |a: u32| DetectorConfig {
            min_region_area_px: a,
            ..Default::default()
        };
        assert_eq!(count(&small(20), &share(2)), 2);
        assert_eq!(count(&small(16), &share(2)), 3);
    }

    #[test]
    fn a_shadow_is_darker_floor_not_a_darker_face_beside_a_background_face() {
        // 40×12: the border floor (1, grey) takes most of the border; an
        // olive face (2) touches the border (so it is background, like a
        // face joined to the floor) and beside it a darker face of the
        // same paint (3), which does not.
        let (w, h) = (40u32, 12u32);
        let olive = [150u8, 150, 80];
        let (labels, planes) = labelled_rgb(w, h, |x, y| match (x, y) {
            (0..=5, 3..=8) => (2, olive),
            (9..=14, 3..=8) => (3, olive.map(|c| (c as f32 * 0.6) as u8)),
            (6..=8, 2..=9) | (9..=15, 2) | (9..=15, 9) | (15, 2..=9) => (0, [0, 0, 0]),
            (0..=5, 2) | (0..=5, 9) => (0, [0, 0, 0]),
            _ => (1, [140, 140, 140]),
        });
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let t = DetectorTuning::default();
        assert!(t.shadow_against_floor);
        // Against the floor's colour: olive is no darker grey, a face.
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes, None, &cfg, &t),
            1
        );
        // Against the background face beside it: its "shadow".
        let old = DetectorTuning {
            shadow_against_floor: false,
            ..t
        };
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &planes, None, &cfg, &old),
            0
        );
    }

    #[test]
    fn a_muted_face_of_the_floors_grey_is_a_region_by_the_colour_rule() {
        // 12×8: the border floor (label 1) around a muted yellow face (2,
        // cols 3..8, rows 2..5) inside a boundary ring: its grey 10 levels
        // above the floor's and its chromaticity 0.035 from it (within
        // `region_merge_chroma`), its blue 31 levels below the floor's.
        let (w, h) = (12u32, 8u32);
        let (labels, planes) = labelled_rgb(w, h, |x, y| match (x, y) {
            (3..=8, 2..=5) => (2, [150u8, 150, 100]),
            (2..=9, 1..=6) => (0, [0, 0, 0]),
            _ => (1, [138, 136, 131]),
        });
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let grey_and_chroma = DetectorTuning {
            region_merge_colour_rule: false,
            ..DetectorTuning::default()
        };
        assert_eq!(
            count_labelled(&labels, 2, (w, h), &planes, None, &cfg, &grey_and_chroma),
            0
        );
        let colour_rule = DetectorTuning::default();
        assert!(colour_rule.region_merge_colour_rule);
        assert_eq!(
            count_labelled(&labels, 2, (w, h), &planes, None, &cfg, &colour_rule),
            1
        );
    }

    #[test]
    fn a_face_split_by_fall_off_is_one_region_and_a_crease_two() {
        // 44×20 grey, one object inside a floor ring (label 1, 255): the
        // columns 2..=41 labelled by hand as two components (2: x < 22,
        // 3: x ≥ 22) with one boundary column (x = 22).
        let (w, h) = (44u32, 20u32);
        let labels: Vec<u32> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                match (x, y) {
                    (2..=21, 2..=17) => 2,
                    (23..=41, 2..=17) => 3,
                    (0 | 43, _) | (_, 0 | 19) => 1,
                    _ => 0,
                }
            })
            .collect();
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let t = DetectorTuning::default();
        // A ramp of 2 grey levels a column (fall-off): the two halves'
        // means differ by 40, the step across their boundary is 4.
        let ramp = GrayImage::from_fn(w, h, |x, y| {
            Luma([if (2..=41).contains(&x) && (2..=17).contains(&y) {
                40 + 2 * x as u8
            } else {
                255
            }])
        });
        assert_eq!(
            count_labelled(
                &labels,
                3,
                (w, h),
                std::slice::from_ref(&ramp),
                None,
                &cfg,
                &t
            ),
            1
        );
        let off = DetectorTuning {
            region_boundary_min_px: 0,
            ..t.clone()
        };
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &[ramp], None, &cfg, &off),
            2
        );
        // The same means with a crease: each half flat, a step of 40.
        let crease = GrayImage::from_fn(w, h, |x, y| {
            Luma([match (x, y) {
                (2..=21, 2..=17) => 62,
                (22..=41, 2..=17) => 102,
                _ => 255,
            }])
        });
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &[crease], None, &cfg, &t),
            2
        );
    }

    #[test]
    fn a_soft_edge_of_one_paint_is_one_surface_and_a_crease_two() {
        // 40×16 by hand: the border floor (label 1, grey) around two
        // components of one paint (2: x 2..=15, 3: x 17..=37, rows 2..=13)
        // with one boundary column (x = 16). A ramp of 4 levels a column
        // across both (a penumbra): the step 2 px into each side is 24,
        // 12 px into each 104, the means 74 apart. The same means as two
        // flat faces: a crease.
        let (w, h) = (40u32, 16u32);
        let paint = |v: f32| [v, v, 0.7 * v].map(|c| c as u8);
        let view = |ramp: bool| {
            labelled_rgb(w, h, |x, y| {
                let v = |flat: f32| {
                    if ramp {
                        200.0 - 4.0 * (x as f32 - 2.0)
                    } else {
                        flat
                    }
                };
                match (x, y) {
                    (2..=15, 2..=13) => (2, paint(v(174.0))),
                    (17..=37, 2..=13) => (3, paint(v(100.0))),
                    (16, 2..=13) => (0, [0, 0, 0]),
                    _ => (1, [120, 120, 120]),
                }
            })
        };
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let soft = DetectorTuning {
            region_soft_edge_ratio: 0.6,
            ..DetectorTuning::default()
        };
        let off = DetectorTuning::default();
        let count = |(labels, planes): &(Vec<u32>, Vec<GrayImage>), t: &DetectorTuning| {
            count_labelled(labels, 3, (w, h), planes, None, &cfg, t)
        };
        let (ramp, crease) = (view(true), view(false));
        assert_eq!(count(&ramp, &soft), 1);
        assert_eq!(count(&ramp, &off), 2);
        assert_eq!(count(&crease, &soft), 2);
        // Another paint (redder) behind the soft edge: two regions.
        let (labels, mut planes) = view(true);
        for (i, &l) in labels.iter().enumerate() {
            if l == 3 {
                let px: &mut [u8] = &mut planes[0];
                px[i] = px[i].saturating_add(60);
            }
        }
        assert_eq!(count(&(labels, planes), &soft), 2);
    }

    #[test]
    fn an_affine_fit_recovers_a_plane_and_a_thin_region_its_mean() {
        let mut m = Moments::default();
        for y in 0..10 {
            for x in 0..12 {
                let v = 20.0 + 3.0 * x as f64 - 2.0 * y as f64;
                m.add_pixel(x as f64, y as f64, [v, v + 1.0, v + 2.0]);
            }
        }
        // Extrapolated 5 px past the region: exact for a plane.
        let at = m.fit_at(16.0, 4.0, 30.0);
        assert!((at[0] - (20.0 + 48.0 - 8.0)).abs() < 1e-3, "{at:?}");
        assert!((at[2] - at[0] - 2.0).abs() < 1e-3);
        // Below the pixel floor it is the mean (20 + 3·5.5 − 2·4.5 = 27.5).
        let mean = m.fit_at(16.0, 4.0, 1000.0);
        assert!((mean[0] - 27.5).abs() < 1e-3, "{mean:?}");
        // One row: no spread across it, the mean.
        let mut row = Moments::default();
        for x in 0..50 {
            row.add_pixel(x as f64, 3.0, [x as f64; 3]);
        }
        assert!((row.fit_at(60.0, 3.0, 30.0)[0] - 24.5).abs() < 1e-3);
    }

    #[test]
    fn the_fitted_step_ignores_grain_that_fools_the_samples() {
        // The two halves of the fall-off test, a ramp of 2 levels a
        // column, with a grain of ±12 levels in a fixed pattern that is
        // dark just left of the boundary and light just right of it: the
        // 2-px samples read a step of 28, the fits about 2.
        let (w, h) = (44u32, 20u32);
        let labels: Vec<u32> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                match (x, y) {
                    (2..=21, 2..=17) => 2,
                    (23..=41, 2..=17) => 3,
                    (0 | 43, _) | (_, 0 | 19) => 1,
                    _ => 0,
                }
            })
            .collect();
        let grain = |x: u32, y: u32| -> i32 {
            match x {
                19 | 20 => -12,
                23 | 24 => 12,
                _ => [7, -5, 11, -9, 3, -11, 5, -3][((x * 5 + y * 3) % 8) as usize],
            }
        };
        let img = GrayImage::from_fn(w, h, |x, y| {
            Luma([if (2..=41).contains(&x) && (2..=17).contains(&y) {
                (60 + 2 * x as i32 + grain(x, y)) as u8
            } else {
                255
            }])
        });
        let cfg = DetectorConfig {
            min_region_area_px: 1,
            ..Default::default()
        };
        let fit = DetectorTuning {
            region_boundary_step: BoundaryStep::Fit,
            ..Default::default()
        };
        let planes = std::slice::from_ref(&img);
        assert_eq!(
            count_labelled(&labels, 3, (w, h), planes, None, &cfg, &fit),
            1
        );
        let samples = DetectorTuning {
            region_boundary_step: BoundaryStep::Samples,
            ..fit.clone()
        };
        assert_eq!(
            count_labelled(&labels, 3, (w, h), planes, None, &cfg, &samples),
            2
        );
        // A real crease under the same grain keeps its step of 40.
        let crease = GrayImage::from_fn(w, h, |x, y| {
            Luma([match (x, y) {
                (2..=21, 2..=17) => (80 + grain(x, y)) as u8,
                (22..=41, 2..=17) => (120 + grain(x, y)) as u8,
                _ => 255,
            }])
        });
        assert_eq!(
            count_labelled(&labels, 3, (w, h), &[crease], None, &cfg, &fit),
            2
        );
    }

    #[test]
    fn shared_background_masks_equal_one_classification_each() {
        // Rendered colour views (an aircraft with its cast shadow, a
        // polyhedron): the circles' tuning, the lines' (no shadow rule)
        // and one differing elsewhere (not shared), against one
        // `background_pixels` call each.
        use crate::features::edges::{canny_reusing, gradient_planes, smoothed_gradient_of};
        use crate::synth::{model_by_name, render_view, NoiseLevel, SensorNoise, TurntableCamera};
        let cam = TurntableCamera::default();
        let t = DetectorTuning::default();
        let lines = super::super::line_floor_tuning(&t);
        let other = DetectorTuning {
            region_gradient_threshold: t.region_gradient_threshold * 1.5,
            ..t.clone()
        };
        let noise = SensorNoise::level(NoiseLevel::Medium);
        let mut differ = 0;
        for (name, step) in [("plane_2", 37), ("plane_2", 150), ("O6", 11)] {
            let model = model_by_name(name).expect("a built-in model");
            let img = render_view(&model, &cam, step, &noise, 1).expect("renders");
            let planes = crate::features::scene::view_planes(&img, true);
            let gp = gradient_planes(&planes, t.colour_gradient_weight);
            let grad = smoothed_gradient_of(&gp, t.smoothing_sigma);
            let edge = canny_reusing(&gp, &grad, t.smoothing_sigma, &t);
            for e in [None, Some(&edge)] {
                let each = background_pixels_each(&grad, e, &planes, None, &[&t, &lines, &other]);
                let one = |t| background_pixels(&grad, e, &planes, None, t);
                assert_eq!(each, [one(&t), one(&lines), one(&other)]);
                differ += usize::from(each[0] != each[1]);
            }
        }
        // The shadow rule changes some mask: the sharing is exercised.
        assert!(differ > 0, "the shadow rule changed no mask");
    }

    proptest::proptest! {
        /// Our labelling gives imageproc's component areas on random
        /// masks (sparse to dense). Sides from 2: imageproc's labelling
        /// panics on a 1×1 foreground image (an assertion in its
        /// union-find); ours gives no region there (see below).
        #[test]
        fn labelling_matches_imageproc(w in 2u32..30, h in 2u32..30, seed in 0u64..10_000, density in 1u64..8) {
            let mut s = seed;
            let m = GrayImage::from_fn(w, h, |_, _| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                Luma([if (s >> 61) < density { 255 } else { 0 }])
            });
            proptest::prop_assert_eq!(component_areas(&m), component_areas_imageproc(&m));
        }

        /// `boundary_share` gives each boundary pixel within `radius`
        /// 4-connected steps (= Manhattan distance: a nearer labelled pixel
        /// would be met first) of a labelled pixel to one of the nearest
        /// labels, and no other pixel to any.
        #[test]
        fn boundary_share_gives_each_near_boundary_pixel_to_a_nearest_label(w in 1usize..16, h in 1usize..16, seed in 0u64..10_000, radius in 0u32..5) {
            let mut s = seed;
            let labels: Vec<u32> = (0..w * h)
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    [0u32, 0, 0, 0, 1, 2, 3][(s >> 61) as usize % 7]
                })
                .collect();
            let share = boundary_share(&labels, w, h, 3, radius);
            // Per label: the boundary pixels it is a nearest label of.
            let mut bound = [0u32; 4];
            let mut total = 0u32;
            for i in (0..w * h).filter(|&i| labels[i] == 0) {
                let (x, y) = ((i % w) as i64, (i / w) as i64);
                let d = |j: usize| (x - (j % w) as i64).abs() + (y - (j / w) as i64).abs();
                let Some(best) = (0..w * h).filter(|&j| labels[j] != 0).map(d).min() else {
                    continue;
                };
                if best > radius as i64 {
                    continue;
                }
                total += 1;
                let mut seen = [false; 4];
                for j in (0..w * h).filter(|&j| labels[j] != 0 && d(j) == best) {
                    seen[labels[j] as usize] = true;
                }
                for l in 1..4 {
                    bound[l] += u32::from(seen[l]);
                }
            }
            proptest::prop_assert_eq!(share.iter().sum::<u32>(), total);
            for l in 1..4 {
                proptest::prop_assert!(share[l] <= bound[l], "{:?} {:?}", share, bound);
            }
        }

        /// The separable window OR of `background_pixels` is the OR over
        /// each pixel's clamped (2k + 1)² window, as the per-pixel loop it
        /// replaced took it (random states 0–2, radii 0–3).
        #[test]
        fn window_or_is_the_or_over_each_window(w in 1usize..20, h in 1usize..20, seed in 0u64..10_000, k in 0usize..4) {
            let mut s = seed;
            let v: Vec<u8> = (0..w * h)
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    [0u8, 0, 0, 1, 2][(s >> 61) as usize % 5]
                })
                .collect();
            let mut want = vec![0u8; w * h];
            for y in 0..h {
                for x in 0..w {
                    for yy in y.saturating_sub(k)..(y + k + 1).min(h) {
                        for xx in x.saturating_sub(k)..(x + k + 1).min(w) {
                            want[y * w + x] |= v[yy * w + xx];
                        }
                    }
                }
            }
            proptest::prop_assert_eq!(window_or(&v, w, h, k), want);
        }
    }

    #[test]
    fn round_grey_is_round_and_clamp() {
        let mut xs: Vec<f32> = (0..=600).map(|i| i as f32 / 2.0 - 10.0).collect();
        // Every 997th f32 from 0 to 300, and both neighbours of each half.
        let mut b = 0u32;
        while f32::from_bits(b) < 300.0 {
            xs.push(f32::from_bits(b));
            b += 997;
        }
        for i in 0..600 {
            let half = i as f32 + 0.5;
            xs.extend([half.next_down(), half, half.next_up()]);
        }
        xs.extend([f32::NAN, -1.0e9, 1.0e9]);
        for x in xs {
            assert_eq!(round_grey(x), x.round().clamp(0.0, 255.0) as usize, "{x}");
        }
    }
}
