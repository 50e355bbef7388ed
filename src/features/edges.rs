//! Grey conversion, smoothing, gradients and Canny edges (image +
//! imageproc).

use image::{DynamicImage, GrayImage};

use super::tuning::DetectorTuning;

/// The grey image of any decoded image (colour or grey, any depth).
pub fn grey(img: &DynamicImage) -> GrayImage {
    img.to_luma8()
}

/// Gaussian smoothing with standard deviation `sigma` (pixels).
pub fn smooth(img: &GrayImage, sigma: f32) -> GrayImage {
    // `gaussian_blur_f32` panics on sigma ≤ 0; the tuning is validated, and
    // this guard keeps a direct caller safe too.
    if sigma > 0.0 && sigma.is_finite() {
        imageproc::filter::gaussian_blur_f32(img, sigma)
    } else {
        img.clone()
    }
}

/// Canny edges (imageproc's Canny smooths with σ = 1.4 itself): 255 on an
/// edge pixel, 0 elsewhere.
pub fn canny(img: &GrayImage, t: &DetectorTuning) -> GrayImage {
    let low = t.canny_low.max(0.0);
    let high = t.canny_high.max(low);
    imageproc::edges::canny(img, low, high)
}

/// Sobel gradients of an image, row-major.
#[derive(Debug, Clone)]
pub struct Gradient {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// ∂I/∂x per pixel (Sobel, unnormalised).
    pub gx: Vec<f32>,
    /// ∂I/∂y per pixel.
    pub gy: Vec<f32>,
}

impl Gradient {
    /// Gradient magnitude at pixel index `i`.
    pub fn magnitude(&self, i: usize) -> f32 {
        self.gx[i].hypot(self.gy[i])
    }
}

/// 3×3 Sobel gradients.
pub fn sobel(img: &GrayImage) -> Gradient {
    let gx = imageproc::gradients::horizontal_sobel(img);
    let gy = imageproc::gradients::vertical_sobel(img);
    Gradient {
        width: img.width(),
        height: img.height(),
        gx: gx.as_raw().iter().map(|&v| v as f32).collect(),
        gy: gy.as_raw().iter().map(|&v| v as f32).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    #[test]
    fn a_step_has_a_horizontal_gradient_and_an_edge() {
        // Left half 0, right half 200: the Sobel x-response at the step is
        // 4 × 200 = 800 (kernel weights 1 2 1), y-response 0.
        let img = GrayImage::from_fn(20, 20, |x, _| Luma([if x < 10 { 0 } else { 200 }]));
        let g = sobel(&img);
        let i = (10 * 20 + 10) as usize;
        assert_eq!(g.gx[i], 800.0);
        assert_eq!(g.gy[i], 0.0);
        let e = canny(&img, &DetectorTuning::default());
        assert!((0..20).any(|x| e.get_pixel(x, 10)[0] == 255));
        assert_eq!(e.get_pixel(2, 10)[0], 0);
    }
}
