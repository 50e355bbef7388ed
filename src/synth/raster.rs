//! A z-buffer triangle rasterizer of our own. No maintained crate fits:
//! tiny-skia has no depth buffer and euc's published API is old; what is
//! needed here (depth, a triangle id and barycentrics per sample, for
//! deferred shading, shadow maps and the ground truth's face-id buffer) is
//! a hundred lines.

/// Id of "no triangle" in [`Buffers::id`].
pub const NONE: u32 = u32::MAX;

/// Per-sample depth and triangle id (the id buffer may be left out, for
/// shadow maps).
#[derive(Debug, Clone)]
pub struct Buffers {
    /// Width in samples.
    pub w: usize,
    /// Height in samples.
    pub h: usize,
    /// Depth (smaller is nearer); +∞ where nothing was drawn.
    pub depth: Vec<f32>,
    /// Id passed to [`Buffers::draw`], or [`NONE`]; empty for a depth-only
    /// buffer.
    pub id: Vec<u32>,
}

impl Buffers {
    /// Empty buffers of `w` × `h` samples.
    pub fn new(w: usize, h: usize) -> Self {
        Buffers {
            w,
            h,
            depth: vec![f32::INFINITY; w * h],
            id: vec![NONE; w * h],
        }
    }

    /// An empty depth-only buffer.
    pub fn depth_only(w: usize, h: usize) -> Self {
        Buffers {
            w,
            h,
            depth: vec![f32::INFINITY; w * h],
            id: Vec::new(),
        }
    }

    /// Draws a triangle given as (x, y, depth) per corner, sample centres at
    /// half-integer coordinates; either winding. Samples exactly on an edge
    /// are drawn (both triangles of a shared edge may cover them; the depth
    /// test decides).
    pub fn draw(&mut self, p: [[f32; 3]; 3], id: u32) {
        if self.id.is_empty() {
            self.draw_impl::<false>(p, id)
        } else {
            self.draw_impl::<true>(p, id)
        }
    }

    fn draw_impl<const ID: bool>(&mut self, p: [[f32; 3]; 3], id: u32) {
        let [a, b, c] = p;
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if !area.is_finite() || area.abs() < 1e-12 {
            return;
        }
        let inv = 1.0 / area;
        let min_x = a[0].min(b[0]).min(c[0]);
        let max_x = a[0].max(b[0]).max(c[0]);
        let min_y = a[1].min(b[1]).min(c[1]);
        let max_y = a[1].max(b[1]).max(c[1]);
        if max_x < 0.0 || max_y < 0.0 || min_x > self.w as f32 || min_y > self.h as f32 {
            return;
        }
        let x0 = (min_x - 0.5).ceil().max(0.0) as usize;
        let x1 = ((max_x - 0.5).floor() as i64).min(self.w as i64 - 1);
        let y0 = (min_y - 0.5).ceil().max(0.0) as usize;
        let y1 = ((max_y - 0.5).floor() as i64).min(self.h as i64 - 1);
        if x1 < x0 as i64 || y1 < y0 as i64 {
            return;
        }
        let (x1, y1) = (x1 as usize, y1 as usize);
        // Edge functions, normalised by the area so that they are the
        // barycentric weights: w1 for corner b, w2 for corner c.
        let e1 = |x: f32, y: f32| ((x - a[0]) * (c[1] - a[1]) - (y - a[1]) * (c[0] - a[0])) * inv;
        let e2 = |x: f32, y: f32| ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])) * inv;
        let (dx1, dx2) = ((c[1] - a[1]) * inv, -(b[1] - a[1]) * inv);
        let eps = -1e-6f32;
        let dx0 = -dx1 - dx2;
        for y in y0..=y1 {
            let py = y as f32 + 0.5;
            let px0 = x0 as f32 + 0.5;
            let r1 = e1(px0, py);
            let r2 = e2(px0, py);
            let r0 = 1.0 - r1 - r2;
            // The samples of this row inside all three half-planes form one
            // span: bound it from the edge functions (linear in x), widened
            // by a sample for rounding; the exact test below decides.
            let (mut lo, mut hi) = (0.0f32, (x1 - x0) as f32);
            let mut empty = false;
            for (r, d) in [(r0, dx0), (r1, dx1), (r2, dx2)] {
                if d > 0.0 {
                    lo = lo.max((eps - r) / d);
                } else if d < 0.0 {
                    hi = hi.min((eps - r) / d);
                } else if r < eps {
                    empty = true;
                }
            }
            if empty || lo.is_nan() || hi.is_nan() || lo > hi + 1.0 {
                continue;
            }
            let xs = x0 + (lo - 1.0).max(0.0) as usize;
            let xe = x1.min(x0 + (hi + 1.0).max(0.0) as usize);
            let mut w1 = r1 + dx1 * (xs - x0) as f32;
            let mut w2 = r2 + dx2 * (xs - x0) as f32;
            let row = y * self.w;
            for x in xs..=xe {
                let w0 = 1.0 - w1 - w2;
                if w0 >= eps && w1 >= eps && w2 >= eps {
                    let z = a[2] + w1 * (b[2] - a[2]) + w2 * (c[2] - a[2]);
                    let i = row + x;
                    if z < self.depth[i] {
                        self.depth[i] = z;
                        if ID {
                            self.id[i] = id;
                        }
                    }
                }
                w1 += dx1;
                w2 += dx2;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_of_two_triangles_covers_exactly_its_pixels() {
        let mut b = Buffers::new(8, 8);
        // Square [2,6]×[1,5]: pixel centres 2.5..5.5 × 1.5..4.5 → 4×4 = 16.
        b.draw([[2.0, 1.0, 1.0], [6.0, 1.0, 1.0], [6.0, 5.0, 1.0]], 7);
        b.draw([[2.0, 1.0, 1.0], [2.0, 5.0, 1.0], [6.0, 5.0, 1.0]], 7);
        assert_eq!(b.id.iter().filter(|&&i| i == 7).count(), 16);
        assert_eq!(b.id[8 + 2], 7);
        assert_eq!(b.id[8 + 1], NONE);
    }

    #[test]
    fn nearer_triangle_wins_and_depth_interpolates() {
        let mut b = Buffers::new(10, 10);
        let far = [[0.0, 0.0, 5.0], [10.0, 0.0, 5.0], [0.0, 10.0, 5.0]];
        let near = [[0.0, 0.0, 1.0], [10.0, 0.0, 3.0], [0.0, 10.0, 1.0]];
        b.draw(near, 1);
        b.draw(far, 2);
        // Pixel (4, 0): x = 4.5 → weight of corner b is 0.45, depth 1.9.
        let i = 4;
        assert_eq!(b.id[i], 1);
        assert!((b.depth[i] - 1.9).abs() < 1e-5);
    }
}
