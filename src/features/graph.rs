//! Graph-based segmentation (P. F. Felzenszwalb and D. P. Huttenlocher,
//! "Efficient Graph-Based Image Segmentation", IJCV 59(2), 2004) for the
//! region count ⟨r⟩ (`DetectorTuning::region_segmentation = "graph"`).
//!
//! Pixels are the nodes of a 4-connected grid graph whose edge weights are
//! the colour distance (Euclidean over the planes) of the smoothed view.
//! Edges are taken in increasing weight; two components join when the
//! edge is no heavier than the internal difference of either (its largest
//! joining edge so far) plus `graph_k / size`. A face whose shade changes
//! slowly (an area light's fall-off) is a chain of light edges and stays
//! one component, however different its two ends are; a crease is a line
//! of heavier edges than either face holds inside, and stays a boundary.
//! Components below `graph_min_size` pixels then join their lightest
//! neighbour (the paper's post-processing). Components that are strips
//! (no pixel farther than `graph_strip_px` from another component: the
//! blended pixels along a silhouette) become boundary (label 0).
//!
//! Hand-written: neither imageproc nor another maintained crate has a
//! graph segmentation (OpenCV's `ximgproc` has one, but the Rust backend
//! must not need OpenCV).

use image::GrayImage;

use super::edges;
use super::tuning::DetectorTuning;

/// Weights are sorted by a counting sort on this many steps per grey
/// level (the order of edges within one step is raster order).
const WEIGHT_STEPS_PER_LEVEL: f32 = 8.0;

/// Labels of the graph segmentation of a view's planes (one: grey; three:
/// colour), row-major: 1..=n in raster order of each component's first
/// pixel, 0 on the pixels of strips. Empty planes give no labels.
pub fn segment(planes: &[GrayImage], t: &DetectorTuning) -> (Vec<u32>, u32) {
    let Some((w, h)) = planes.first().map(|p| p.dimensions()) else {
        return (Vec::new(), 0);
    };
    let (w, h) = (w as usize, h as usize);
    let n = w * h;
    let smoothed: Vec<GrayImage> = planes
        .iter()
        .take(3)
        .filter(|p| p.as_raw().len() == n)
        .map(|p| edges::smooth(p, t.graph_sigma))
        .collect();
    if n == 0 || smoothed.is_empty() {
        return (Vec::new(), 0);
    }
    let px: Vec<&[u8]> = smoothed.iter().map(|p| p.as_raw().as_slice()).collect();
    let graph = Grid::sorted(&px, w, h);
    let roots = graph.join(t);
    let core = strip_cores(&roots, w, h, t.graph_strip_px as usize);
    compact_labels(&roots, &core)
}

/// The 4-connected grid graph of a view, its edges sorted by weight: edge
/// e = 2·i joins pixel i to its right neighbour, 2·i + 1 to the one below.
struct Grid {
    /// Image width.
    w: usize,
    /// Weight bin of each edge (`u32::MAX`: no such edge, at the border).
    bin_of: Vec<u32>,
    /// The edges in increasing weight (raster order within a bin).
    order: Vec<u32>,
}

impl Grid {
    /// The graph of the smoothed planes `px` (w × h), edge weights the
    /// Euclidean colour distance, counting-sorted.
    fn sorted(px: &[&[u8]], w: usize, h: usize) -> Self {
        let n = w * h;
        let dist = |a: usize, b: usize| -> f32 {
            px.iter()
                .map(|p| {
                    let d = p[a] as f32 - p[b] as f32;
                    d * d
                })
                .sum::<f32>()
                .sqrt()
        };
        let max_bin = (255.0 * (px.len() as f32).sqrt() * WEIGHT_STEPS_PER_LEVEL) as usize + 1;
        let mut bin_of = vec![u32::MAX; 2 * n];
        let mut count = vec![0u32; max_bin + 1];
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if x + 1 < w {
                    let b = ((dist(i, i + 1) * WEIGHT_STEPS_PER_LEVEL) as usize).min(max_bin);
                    bin_of[2 * i] = b as u32;
                    count[b] += 1;
                }
                if y + 1 < h {
                    let b = ((dist(i, i + w) * WEIGHT_STEPS_PER_LEVEL) as usize).min(max_bin);
                    bin_of[2 * i + 1] = b as u32;
                    count[b] += 1;
                }
            }
        }
        let mut start = vec![0u32; max_bin + 2];
        for b in 0..=max_bin {
            start[b + 1] = start[b] + count[b];
        }
        let mut order = vec![0u32; start[max_bin + 1] as usize];
        for (e, &b) in bin_of.iter().enumerate() {
            if b != u32::MAX {
                let s = &mut start[b as usize];
                order[*s as usize] = e as u32;
                *s += 1;
            }
        }
        Grid { w, bin_of, order }
    }

    /// The two pixels of edge `e`.
    fn ends(&self, e: u32) -> (usize, usize) {
        let i = e as usize / 2;
        if e.is_multiple_of(2) {
            (i, i + 1)
        } else {
            (i, i + self.w)
        }
    }

    /// The weight of edge `e` (its bin's lower bound).
    fn weight(&self, e: u32) -> f32 {
        self.bin_of[e as usize] as f32 / WEIGHT_STEPS_PER_LEVEL
    }

    /// The component root of every pixel: Felzenszwalb–Huttenlocher's
    /// joins in edge order (`graph_k`), then components below
    /// `graph_min_size` joined to their lightest neighbour.
    fn join(&self, t: &DetectorTuning) -> Vec<u32> {
        let n = self.bin_of.len() / 2;
        let mut parent: Vec<u32> = (0..n as u32).collect();
        let mut size = vec![1u32; n];
        let mut internal = vec![0f32; n];
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                let g = p[p[x as usize] as usize];
                p[x as usize] = g;
                x = g;
            }
            x
        }
        let k = t.graph_k.max(0.0);
        for &e in &self.order {
            let (a, b) = self.ends(e);
            let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
            if ra == rb {
                continue;
            }
            let wt = self.weight(e);
            let (ia, ib) = (ra as usize, rb as usize);
            let ta = internal[ia] + k / size[ia] as f32;
            let tb = internal[ib] + k / size[ib] as f32;
            if wt <= ta.min(tb) {
                let (keep, gone) = if size[ia] >= size[ib] {
                    (ia, ib)
                } else {
                    (ib, ia)
                };
                parent[gone] = keep as u32;
                size[keep] += size[gone];
                internal[keep] = wt.max(internal[keep]).max(internal[gone]);
            }
        }
        let min_size = t.graph_min_size;
        if min_size > 1 {
            for &e in &self.order {
                let (a, b) = self.ends(e);
                let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
                if ra != rb && (size[ra as usize] < min_size || size[rb as usize] < min_size) {
                    let (keep, gone) = if size[ra as usize] >= size[rb as usize] {
                        (ra, rb)
                    } else {
                        (rb, ra)
                    };
                    parent[gone as usize] = keep;
                    size[keep as usize] += size[gone as usize];
                }
            }
        }
        (0..n as u32).map(|i| find(&mut parent, i)).collect()
    }
}

/// Which component roots are regions rather than strips: a component none
/// of whose pixels lies farther than `r` px (`graph_strip_px`) from
/// another component (the blended pixels along a silhouette or crease, a
/// penumbra) is boundary, not a region. Indexed by root; `r` = 0 keeps
/// every component.
fn strip_cores(roots: &[u32], w: usize, h: usize, r: usize) -> Vec<bool> {
    let n = w * h;
    let mut core = vec![r == 0; n];
    if r > 0 {
        // Distance (Chebyshev, capped at r + 1) to the nearest pixel of
        // another component: one pass per step of a 3×3 erosion.
        let mut inside: Vec<bool> = (0..n)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let mut all = true;
                for yy in y.saturating_sub(1)..(y + 2).min(h) {
                    for xx in x.saturating_sub(1)..(x + 2).min(w) {
                        all &= roots[yy * w + xx] == roots[i];
                    }
                }
                all
            })
            .collect();
        for _ in 1..r {
            inside = (0..n)
                .map(|i| {
                    let (x, y) = (i % w, i / w);
                    let mut all = true;
                    for yy in y.saturating_sub(1)..(y + 2).min(h) {
                        for xx in x.saturating_sub(1)..(x + 2).min(w) {
                            all &= inside[yy * w + xx];
                        }
                    }
                    all
                })
                .collect();
        }
        for (i, &c) in inside.iter().enumerate() {
            if c {
                core[roots[i] as usize] = true;
            }
        }
    }
    core
}

/// Labels 1..=m in raster order of each kept component's first pixel, 0
/// on the pixels of components not in `core`.
fn compact_labels(roots: &[u32], core: &[bool]) -> (Vec<u32>, u32) {
    let n = roots.len();
    let mut compact = vec![0u32; n];
    let mut labels = vec![0u32; n];
    let mut m = 0u32;
    for (i, l) in labels.iter_mut().enumerate() {
        let r = roots[i] as usize;
        if !core[r] {
            continue;
        }
        if compact[r] == 0 {
            m += 1;
            compact[r] = m;
        }
        *l = compact[r];
    }
    (labels, m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    fn tuning() -> DetectorTuning {
        DetectorTuning {
            graph_sigma: 0.5,
            graph_k: 300.0,
            graph_min_size: 20,
            graph_strip_px: 2,
            ..Default::default()
        }
    }

    #[test]
    fn a_ramp_is_one_region_and_a_step_is_two() {
        // 60×40: the left half a ramp from 60 to 110 grey (a face under
        // light fall-off: its two ends differ by 50 levels), the right half
        // flat 140 (a step of 30 at the crease).
        let img = GrayImage::from_fn(60, 40, |x, _| {
            Luma([if x < 30 {
                60 + (x * 50 / 29) as u8
            } else {
                140
            }])
        });
        let (labels, n) = segment(&[img], &tuning());
        assert_eq!(n, 2);
        // (The columns next to the crease, blended by the smoothing, may
        // be a strip: 0.)
        assert_eq!(labels[0], labels[27]);
        assert_ne!(labels[27], labels[32]);
        assert!(labels[27] >= 1 && labels[32] >= 1);
        assert!(labels.iter().all(|&l| l <= n));
        // A blended column between the two (a silhouette's anti-aliasing)
        // is a strip: boundary, not a third region.
        let img = GrayImage::from_fn(60, 40, |x, _| {
            Luma([match x {
                0..=29 => 60,
                30 => 100,
                _ => 140,
            }])
        });
        let fine = DetectorTuning {
            graph_k: 10.0,
            graph_min_size: 0,
            graph_sigma: 0.0,
            ..tuning()
        };
        let (labels, n) = segment(std::slice::from_ref(&img), &fine);
        assert_eq!(n, 2);
        assert_eq!(labels[30], 0);
        let keep = DetectorTuning {
            graph_strip_px: 0,
            ..fine
        };
        assert_eq!(segment(&[img], &keep).1, 3);
    }

    #[test]
    fn equal_grey_different_hue_is_two_regions() {
        // Two halves of one luma, red against green.
        let (w, h) = (40u32, 30u32);
        let c = |x: u32, red: u8, green: u8| if x < 20 { red } else { green };
        let planes = vec![
            GrayImage::from_fn(w, h, |x, _| Luma([c(x, 180, 60)])),
            GrayImage::from_fn(w, h, |x, _| Luma([c(x, 80, 113)])),
            GrayImage::from_fn(w, h, |x, _| Luma([c(x, 60, 60)])),
        ];
        let (_, n) = segment(&planes, &tuning());
        assert_eq!(n, 2);
        let (_, n) = segment(&planes[..1], &tuning());
        assert_eq!(n, 2, "the red plane alone differs too");
    }

    #[test]
    fn empty_input_gives_no_labels() {
        assert_eq!(segment(&[], &tuning()), (Vec::new(), 0));
        assert_eq!(segment(&[GrayImage::new(0, 0)], &tuning()), (Vec::new(), 0));
    }
}
