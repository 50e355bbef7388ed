//! What the detectors are told about the scene of a captured view, beyond
//! the pixels: a region of interest, a mask of where the object can be,
//! and an image of the empty turntable. Plain data, applied by
//! [`SceneConfig::apply`] before any detector runs; the CLI reads the
//! files (`aag extract/run --roi/--mask/--background`).

use image::{GrayImage, RgbImage};

use super::edges;
use super::lines::Vertical;
use super::regions::is_shadow_of;
use super::tuning::DetectorTuning;
use crate::error::{Error, Result};

/// A rectangle of the image, pixels: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roi {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width (≥ 1).
    pub width: u32,
    /// Height (≥ 1).
    pub height: u32,
}

impl std::str::FromStr for Roi {
    type Err = Error;
    /// `x,y,w,h` (non-negative integers, w and h at least 1).
    fn from_str(s: &str) -> Result<Self> {
        let bad = |reason: String| Error::Config {
            name: "roi",
            reason,
        };
        let v: Vec<u32> = s
            .split(',')
            .map(|p| p.trim().parse::<u32>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad(format!("`{s}` is not x,y,w,h (four non-negative integers)")))?;
        let [x, y, width, height] = v[..] else {
            return Err(bad(format!("`{s}` is not x,y,w,h (four numbers)")));
        };
        if width == 0 || height == 0 {
            return Err(bad(format!(
                "`{s}` is empty (width and height must be ≥ 1)"
            )));
        }
        Ok(Roi {
            x,
            y,
            width,
            height,
        })
    }
}

/// The scene knowledge of a folder of views (the same for every view).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneConfig {
    /// Only this rectangle is analysed (its border is the image border:
    /// what touches it is background).
    pub roi: Option<Roi>,
    /// Where the object can be: non-zero pixels are analysed, zero pixels
    /// are known background (no line, circle or region there). Same size
    /// as the views.
    pub mask: Option<GrayImage>,
    /// The empty turntable, same size and pose as the views: pixels that
    /// match it (or are a shadow on it) are known background.
    pub background: Option<RgbImage>,
    /// The camera, when known (a folder's manifest, or `--fov` and
    /// `--elevation`): v is then counted about its local vertical
    /// ([`Vertical::from_camera`], scaled to the views' size); without one,
    /// about the image vertical.
    pub camera: Option<crate::synth::TurntableCamera>,
}

impl SceneConfig {
    /// The vertical of views `w`×`h` in the coordinates of the planes
    /// [`SceneConfig::apply`] returns (shifted by the ROI's corner).
    pub fn vertical_in_cut(&self, w: u32, h: u32) -> Vertical {
        let v = match &self.camera {
            Some(c) => Vertical::from_camera(c, w, h),
            None => Vertical::image(),
        };
        match self.roi {
            Some(r) => v.shifted(r.x as f64, r.y as f64),
            None => v,
        }
    }

    /// True when nothing is known of the pixels (the detectors see the
    /// whole view; the vertical is not pixel knowledge).
    pub fn is_empty(&self) -> bool {
        self.roi.is_none() && self.mask.is_none() && self.background.is_none()
    }

    /// Checks the scene against the views' size `w`×`h`: the ROI inside
    /// the image, mask and background of the same size. The errors name
    /// the field (`roi`, `mask`, `background`).
    pub fn check(&self, w: u32, h: u32) -> Result<()> {
        if let Some(r) = self.roi {
            let inside = r.width >= 1
                && r.height >= 1
                && r.x.checked_add(r.width).is_some_and(|e| e <= w)
                && r.y.checked_add(r.height).is_some_and(|e| e <= h);
            if !inside {
                return Err(Error::Config {
                    name: "roi",
                    reason: format!(
                        "{},{},{},{} is not inside the {w}×{h} images",
                        r.x, r.y, r.width, r.height
                    ),
                });
            }
        }
        let same = |name: &'static str, d: (u32, u32)| {
            if d == (w, h) {
                Ok(())
            } else {
                Err(Error::Config {
                    name,
                    reason: format!("is {}×{} but the views are {w}×{h}", d.0, d.1),
                })
            }
        };
        if let Some(m) = &self.mask {
            same("mask", m.dimensions())?;
            if m.iter().all(|&p| p == 0) {
                return Err(Error::Config {
                    name: "mask",
                    reason: "is zero everywhere (no pixel would be analysed)".into(),
                });
            }
        }
        if let Some(b) = &self.background {
            same("background", b.dimensions())?;
        }
        Ok(())
    }

    /// The planes of a view cut to the ROI, and the pixels known to be
    /// background (outside the mask, or matching the empty turntable),
    /// row-major over the cut planes; `None` when none is known. A scene
    /// that does not fit the view ([`SceneConfig::check`]) is ignored
    /// (callers check first).
    pub fn apply(
        &self,
        planes: Vec<GrayImage>,
        t: &DetectorTuning,
    ) -> (Vec<GrayImage>, Option<Vec<bool>>) {
        let Some((w, h)) = planes.first().map(|p| p.dimensions()) else {
            return (planes, None);
        };
        if self.is_empty() || self.check(w, h).is_err() {
            return (planes, None);
        }
        let r = self.roi.unwrap_or(Roi {
            x: 0,
            y: 0,
            width: w,
            height: h,
        });
        let cut = |p: &GrayImage| {
            if (r.width, r.height) == (w, h) {
                p.clone()
            } else {
                image::imageops::crop_imm(p, r.x, r.y, r.width, r.height).to_image()
            }
        };
        let planes: Vec<GrayImage> = planes.iter().map(cut).collect();
        let mut known = vec![false; r.width as usize * r.height as usize];
        if let Some(m) = &self.mask {
            for (k, &p) in known.iter_mut().zip(cut(m).iter()) {
                *k |= p == 0;
            }
        }
        if let Some(b) = &self.background {
            let bplanes: Vec<GrayImage> = if planes.len() == 3 {
                (0..3)
                    .map(|c| GrayImage::from_fn(w, h, |x, y| image::Luma([b.get_pixel(x, y)[c]])))
                    .collect()
            } else {
                vec![edges::grey_of_rgb(b)]
            };
            let bplanes: Vec<GrayImage> = bplanes.iter().map(cut).collect();
            let tol = t.background_tolerance;
            for (i, k) in known.iter_mut().enumerate() {
                let v: Vec<f32> = planes.iter().map(|p| p.as_raw()[i] as f32).collect();
                let e: Vec<f32> = bplanes.iter().map(|p| p.as_raw()[i] as f32).collect();
                let matches = v.iter().zip(&e).all(|(a, b)| (a - b).abs() <= tol);
                let shadow = v.len() == 3
                    && t.shadow_min_ratio < 1.0
                    && is_shadow_of([v[0], v[1], v[2]], [e[0], e[1], e[2]], t);
                *k |= matches || shadow;
            }
        }
        (planes, known.iter().any(|&k| k).then_some(known))
    }
}

/// Removes the edge pixels whose whole 3×3 neighbourhood is known
/// background (floor texture, shadow edges), keeping the silhouette.
pub fn clear_background_edges(edge: &mut GrayImage, known: &[bool]) {
    let (w, h) = (edge.width() as usize, edge.height() as usize);
    if known.len() != w * h {
        return;
    }
    let all_bg = |x: usize, y: usize| {
        (y.saturating_sub(1)..(y + 2).min(h))
            .all(|yy| (x.saturating_sub(1)..(x + 2).min(w)).all(|xx| known[yy * w + xx]))
    };
    let mut clear = Vec::new();
    for (i, &e) in edge.as_raw().iter().enumerate() {
        if e != 0 && all_bg(i % w, i / w) {
            clear.push(i);
        }
    }
    let raw: &mut [u8] = edge;
    for i in clear {
        raw[i] = 0;
    }
}

/// The camera of a folder's manifest (`aag synth`'s and
/// `scripts/mitsuba/render.py`'s `manifest.json`, or a labels/truth file's
/// `source`): its `camera` object, or `None` when there is none. A
/// `camera` that is there but not a camera is an error naming `path`.
pub fn camera_of_manifest(
    path: &std::path::Path,
    text: &str,
) -> Result<Option<crate::synth::TurntableCamera>> {
    let v: serde_json::Value = match serde_json::from_str(text) {
        Ok(v) => v,
        // A plain-text manifest (one name a line) has no camera.
        Err(_) => return Ok(None),
    };
    let cam = v
        .get("camera")
        .or_else(|| v.get("source").and_then(|s| s.get("camera")));
    let Some(cam) = cam else {
        return Ok(None);
    };
    let cam: crate::synth::TurntableCamera = serde_json::from_value(cam.clone())
        .map_err(|e| Error::bad_file(path, format!("`camera` is not a camera: {e}")))?;
    cam.validate()
        .map_err(|e| Error::bad_file(path, format!("`camera`: {e}")))?;
    Ok(Some(cam))
}

/// The planes a view is read as: colour channels when `colour` and the
/// view has colour ([`edges::planes_of_rgb`]), else its grey.
pub fn view_planes(img: &RgbImage, colour: bool) -> Vec<GrayImage> {
    if colour {
        edges::planes_of_rgb(img)
    } else {
        vec![edges::grey_of_rgb(img)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Luma, Rgb};

    #[test]
    fn rois_parse_and_empty_ones_are_refused() {
        let r: Roi = "1,2,30,40".parse().unwrap();
        assert_eq!((r.x, r.y, r.width, r.height), (1, 2, 30, 40));
        assert!("1,2,0,40".parse::<Roi>().is_err());
        assert!("1,2,3".parse::<Roi>().is_err());
        assert!("a,b,c,d".parse::<Roi>().is_err());
        let s = SceneConfig {
            roi: Some(r),
            ..Default::default()
        };
        assert!(s.check(31, 42).is_ok());
        assert!(s.check(30, 42).is_err());
    }

    #[test]
    fn the_mask_marks_background_and_the_roi_cuts() {
        let planes = vec![GrayImage::from_pixel(4, 3, Luma([9]))];
        let mask = GrayImage::from_fn(4, 3, |x, _| Luma([if x < 2 { 0 } else { 255 }]));
        let s = SceneConfig {
            roi: Some(Roi {
                x: 1,
                y: 0,
                width: 2,
                height: 2,
            }),
            mask: Some(mask),
            ..Default::default()
        };
        let (p, known) = s.apply(planes, &DetectorTuning::default());
        assert_eq!(p[0].dimensions(), (2, 2));
        assert_eq!(known.unwrap(), vec![true, false, true, false]);
    }

    #[test]
    fn the_empty_turntable_and_its_shadow_are_background() {
        // Floor (200, 150, 100); pixel 1 the same; pixel 2 a shadow (half
        // as bright, same chromaticity); pixel 3 a blue object.
        let bg = RgbImage::from_pixel(3, 1, Rgb([200, 150, 100]));
        let view = RgbImage::from_fn(3, 1, |x, _| match x {
            0 => Rgb([201, 149, 100]),
            1 => Rgb([100, 75, 50]),
            _ => Rgb([40, 60, 200]),
        });
        let s = SceneConfig {
            background: Some(bg),
            ..Default::default()
        };
        let (_, known) = s.apply(edges::planes_of_rgb(&view), &DetectorTuning::default());
        assert_eq!(known.unwrap(), vec![true, true, false]);
    }
}
