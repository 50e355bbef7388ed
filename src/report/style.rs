//! Font, colours and the SVG/PNG rendering of one figure.
//!
//! Text is drawn with the embedded DejaVu Sans (assets/DejaVuSans.ttf,
//! registered with plotters' `ab_glyph` backend), so PNG output needs no
//! system font library. SVG output names the family `sans-serif`; the
//! browser supplies the glyphs.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// The embedded font (DejaVu Sans 2.37, Bitstream Vera licence; see
/// assets/README.md).
pub static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family name every plot uses.
pub const FONT: &str = "sans-serif";

/// Opacity of the data marks (class bars, aspect bars, scatter points,
/// sphere cells). Nothing else is drawn with it, so a test can count data
/// marks in the SVG by `opacity="0.92"`.
pub const DATA_ALPHA: f64 = 0.92;

static REGISTER: Once = Once::new();

/// Registers the embedded font with plotters (once per process).
pub fn ensure_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType file checked by a unit test; a
        // failure here would only make text invisible in PNGs.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// Hand-picked distinct colours (Tableau 20 without its greys, which are
/// kept for missing data and axes); class i > 17 gets a golden-ratio hue.
const BASE: [(u8, u8, u8); 18] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (188, 189, 34),
    (23, 190, 207),
    (174, 199, 232),
    (255, 187, 120),
    (152, 223, 138),
    (255, 152, 150),
    (197, 176, 213),
    (196, 156, 148),
    (247, 182, 210),
    (219, 219, 141),
    (158, 218, 229),
];

/// The colour of class `i` (index on the object's class axis).
pub fn class_colour(i: usize) -> RGBColor {
    if let Some(&(r, g, b)) = BASE.get(i) {
        return RGBColor(r, g, b);
    }
    let k = (i - BASE.len()) as f64;
    let h = (k * 0.618_033_988_75).fract();
    let l = if i.is_multiple_of(2) { 0.45 } else { 0.62 };
    let c = HSLColor(h, 0.65, l).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// Colour of missing sites.
pub const MISSING: RGBColor = RGBColor(120, 120, 120);

/// One figure: knows its pixel size and how to draw itself on any plotters
/// backend.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws on `root` (already the figure's full size).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
    /// Name used in error messages.
    fn name(&self) -> String;
}

fn render_error(what: String, e: impl std::fmt::Debug) -> Error {
    Error::Render {
        what,
        reason: format!("{e:?}"),
    }
}

/// Renders a figure as an SVG document.
pub fn to_svg(fig: &impl Figure) -> Result<String> {
    ensure_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, fig.size()).into_drawing_area();
        fig.draw(&root).map_err(|e| render_error(fig.name(), e))?;
        root.present().map_err(|e| render_error(fig.name(), e))?;
    }
    Ok(out)
}

/// Renders a figure as a PNG (RGB, 8 bits per channel).
pub fn to_png(fig: &impl Figure) -> Result<Vec<u8>> {
    ensure_font();
    let (w, h) = fig.size();
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let canvas = super::raster::PngCanvas::new(&mut buf, (w, h))
            .ok_or_else(|| render_error(fig.name(), "the embedded font does not parse"))?;
        let root = canvas.into_drawing_area();
        fig.draw(&root).map_err(|e| render_error(fig.name(), e))?;
        root.present().map_err(|e| render_error(fig.name(), e))?;
    }
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut png);
    image::ImageEncoder::write_image(encoder, &buf, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| render_error(fig.name(), e))?;
    Ok(png)
}

/// A text style of the embedded font at `size` px.
pub fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font())
}

/// Draws "no data" in the middle of an area.
pub fn no_data<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    msg: &str,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    area.draw_text(
        msg,
        &font(16.0)
            .color(&MISSING)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
        (w as i32 / 2, h as i32 / 2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_parses_and_has_the_glyphs_we_draw() {
        use ab_glyph::Font;
        let f = ab_glyph::FontRef::try_from_slice(FONT_BYTES).expect("valid TrueType");
        // ⟨ ⟩ frame class vectors; η, θ, ω appear in metric names.
        for c in ['A', '0', '⟨', '⟩', 'η', 'θ', 'ω', '%'] {
            assert_ne!(f.glyph_id(c).0, 0, "no glyph for {c:?}");
        }
    }

    #[test]
    fn class_colours_are_distinct_for_many_classes() {
        let cols: std::collections::BTreeSet<(u8, u8, u8)> = (0..60)
            .map(|i| {
                let c = class_colour(i);
                (c.0, c.1, c.2)
            })
            .collect();
        assert_eq!(cols.len(), 60);
    }
}
