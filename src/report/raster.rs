//! The PNG canvas: plotters' bitmap backend with our own text rasteriser.
//!
//! plotters 0.3.7's `ab_glyph` text path places each glyph at its pixel
//! bounds without the glyph's side bearing, which spaces letters unevenly
//! ("ob ject", "1 0"). This wrapper delegates every shape to
//! [`BitMapBackend`] and draws text itself with `ab_glyph`: glyphs on a
//! common baseline at their outline positions, kerned, with coverage as
//! alpha. Anchors and the four rotations follow plotters' conventions
//! (`FontTransform::transform`), so the PNG matches the SVG layout.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

use super::style::FONT_BYTES;

/// Width in pixels of `text` at plotters text size `size` in the embedded
/// font (what both the PNG and, up to the browser's font, the SVG draw).
pub fn text_width(text: &str, size: f64) -> f64 {
    let Ok(font) = FontRef::try_from_slice(FONT_BYTES) else {
        return 0.6 * size * text.chars().count() as f64;
    };
    let em = (size / 1.24) as f32;
    let upem = font.units_per_em().unwrap_or(2048.0);
    let f = font.as_scaled(PxScale::from(em * font.height_unscaled() / upem));
    let mut w = 0.0;
    let mut prev = None;
    for c in text.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            w += f.kern(p, id);
        }
        w += f.h_advance(id);
        prev = Some(id);
    }
    w as f64
}

/// A bitmap backend that draws text with the embedded font.
pub struct PngCanvas<'a> {
    inner: BitMapBackend<'a>,
    font: FontRef<'static>,
}

impl<'a> PngCanvas<'a> {
    /// Wraps an RGB buffer of `w × h` pixels. `None` when the embedded font
    /// does not parse (checked by a unit test).
    pub fn new(buf: &'a mut [u8], (w, h): (u32, u32)) -> Option<Self> {
        let font = FontRef::try_from_slice(FONT_BYTES).ok()?;
        Some(PngCanvas {
            inner: BitMapBackend::with_buffer(buf, (w, h)),
            font,
        })
    }

    /// plotters' text size is the SVG `font-size` × 1.24; the em square is
    /// `size / 1.24` pixels.
    fn scale(&self, size: f64) -> PxScale {
        let em = (size / 1.24) as f32;
        let upem = self.font.units_per_em().unwrap_or(2048.0);
        PxScale::from(em * self.font.height_unscaled() / upem)
    }

    /// Advance width of `text` and (ascent, descent) in pixels.
    fn metrics(&self, text: &str, size: f64) -> (f32, f32, f32) {
        let f = self.font.as_scaled(self.scale(size));
        let mut w = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                w += f.kern(p, id);
            }
            w += f.h_advance(id);
            prev = Some(id);
        }
        (w, f.ascent(), f.descent())
    }
}

impl DrawingBackend for PngCanvas<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }
    fn draw_pixel(
        &mut self,
        p: BackendCoord,
        c: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(p, c)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(a, b, s)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(a, b, s, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        s: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, s)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        s: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(c, r, s, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        v: I,
        s: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(v, s)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let (w, a, d) = self.metrics(text, style.size());
        Ok((w.ceil() as u32, (a - d).ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let (w, ascent, descent) = self.metrics(text, style.size());
        let h = ascent - descent;
        // Offset of the text's top-left corner from the anchor, in the
        // text's own (unrotated) frame.
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -w / 2.0,
            HPos::Right => -w,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -h / 2.0,
            VPos::Bottom => -h,
        };
        let trans = style.transform();
        let scale = self.scale(style.size());
        let font = self.font.clone();
        let f = font.as_scaled(scale);
        let mut caret = 0.0f32;
        let mut prev = None;
        let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                caret += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(dx + caret, dy + ascent));
            if let Some(o) = f.outline_glyph(glyph) {
                let b = o.px_bounds();
                o.draw(|x, y, cov| {
                    if cov > 0.0 {
                        pixels.push((b.min.x as i32 + x as i32, b.min.y as i32 + y as i32, cov));
                    }
                });
            }
            caret += f.h_advance(id);
            prev = Some(id);
        }
        for (x, y, cov) in pixels {
            let (tx, ty) = trans.transform(x, y);
            self.inner.draw_pixel(
                (pos.0 + tx, pos.1 + ty),
                BackendColor {
                    alpha: color.alpha * cov.min(1.0) as f64,
                    rgb: color.rgb,
                },
            )?;
        }
        Ok(())
    }
}
