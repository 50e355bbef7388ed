//! Image-folder helpers as pure functions: which names are images, their
//! natural order (img_2 before img_10), manifests, and decoding with size
//! limits. The file reads themselves are in [`crate::io`].

use std::cmp::Ordering;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageReader, Limits};

use crate::error::{Error, Result};

/// Largest accepted image side, pixels (a 50000×50000 header is refused
/// before any pixel memory is allocated).
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest decoder allocation, bytes.
pub const MAX_DECODE_BYTES: u64 = 1 << 30;
/// Names of the manifest files looked for in an image folder, in order.
pub const MANIFEST_NAMES: [&str; 2] = ["manifest.txt", "images.txt"];

/// Natural order of two names: runs of digits compare as numbers, the
/// rest as text (case-insensitively, then exactly).
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    fn chunks(s: &str) -> Vec<(bool, &str)> {
        let mut out = Vec::new();
        let mut start = 0;
        let bytes = s.as_bytes();
        for i in 1..=bytes.len() {
            if i == bytes.len() || bytes[i].is_ascii_digit() != bytes[start].is_ascii_digit() {
                out.push((bytes[start].is_ascii_digit(), &s[start..i]));
                start = i;
            }
        }
        out
    }
    if a.is_empty() || b.is_empty() {
        return a.cmp(b);
    }
    let (ca, cb) = (chunks(a), chunks(b));
    for ((da, sa), (db, sb)) in ca.iter().zip(&cb) {
        let o = if *da && *db {
            let ta = sa.trim_start_matches('0');
            let tb = sb.trim_start_matches('0');
            ta.len().cmp(&tb.len()).then_with(|| ta.cmp(tb))
        } else {
            sa.to_lowercase().cmp(&sb.to_lowercase())
        };
        if o != Ordering::Equal {
            return o;
        }
    }
    ca.len().cmp(&cb.len()).then_with(|| a.cmp(b))
}

/// True when the file name has an extension of a format the `image` crate
/// of this build reads.
pub fn is_image_name(path: &Path) -> bool {
    image::ImageFormat::from_path(path)
        .map(|f| f.reading_enabled())
        .unwrap_or(false)
}

/// The image files among `entries`, in natural order of their file names.
pub fn image_files(entries: &[PathBuf]) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = entries
        .iter()
        .filter(|p| is_image_name(p))
        .cloned()
        .collect();
    v.sort_by(|a, b| natural_cmp(&file_name(a), &file_name(b)));
    v
}

/// The file name of a path as text.
pub fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Parses a manifest: either a JSON array of file names, a JSON object with
/// an `images` array, or plain text with one name per line (blank lines
/// and lines starting with `#` are skipped). Names are relative to the
/// manifest's folder. `path` is only for the error message.
pub fn parse_manifest(path: &Path, text: &str) -> Result<Vec<String>> {
    let bad = |reason: String| Error::bad_file(path, reason);
    let trimmed = text.trim_start();
    let names: Vec<String> = if trimmed.starts_with('[') || trimmed.starts_with('{') {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
        let arr = match &v {
            serde_json::Value::Array(a) => a,
            serde_json::Value::Object(o) => o
                .get("images")
                .and_then(|x| x.as_array())
                .ok_or_else(|| bad("a JSON manifest needs an `images` array".into()))?,
            _ => return Err(bad("a JSON manifest is an array of names".into())),
        };
        arr.iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_str()
                    .map(str::to_string)
                    .ok_or_else(|| bad(format!("images[{i}] is not a file name")))
            })
            .collect::<Result<_>>()?
    } else {
        text.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(str::to_string)
            .collect()
    };
    if names.is_empty() {
        return Err(bad("the manifest lists no images".into()));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(bad(format!(
                "`{n}` is listed twice (each image is one turntable step)"
            )));
        }
        let p = Path::new(n);
        if p.is_absolute()
            || p.components()
                .any(|c| matches!(c, std::path::Component::ParentDir))
        {
            return Err(bad(format!("`{n}` must be a name inside the folder")));
        }
    }
    Ok(names)
}

/// Width and height from an image's header (no pixel decoding), with the
/// size limits checked. `path` names the file in errors.
pub fn image_dimensions(path: &Path, bytes: &[u8]) -> Result<(u32, u32)> {
    let reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::bad_file(path, format!("cannot read: {e}")))?;
    if reader.format().is_none() {
        return Err(Error::bad_file(path, "not an image in a known format"));
    }
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| Error::bad_file(path, format!("corrupt image header: {e}")))?;
    check_size(path, w, h)?;
    Ok((w, h))
}

fn check_size(path: &Path, w: u32, h: u32) -> Result<()> {
    if w == 0 || h == 0 {
        return Err(Error::bad_file(path, format!("empty image ({w}×{h})")));
    }
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(Error::bad_file(
            path,
            format!("image of {w}×{h} exceeds the limit of {MAX_IMAGE_SIDE} pixels a side"),
        ));
    }
    Ok(())
}

/// Decodes an image from its bytes (format from the content), refusing
/// empty, oversized or corrupt images. `path` names the file in errors.
pub fn decode_image(path: &Path, bytes: &[u8]) -> Result<DynamicImage> {
    let (w, h) = image_dimensions(path, bytes)?;
    let mut reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::bad_file(path, format!("cannot read: {e}")))?;
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| Error::bad_file(path, format!("corrupt image: {e}")))?;
    if (img.width(), img.height()) != (w, h) {
        return Err(Error::bad_file(
            path,
            "decoded size differs from the header",
        ));
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order_puts_img_2_before_img_10() {
        let mut v = vec![
            "img_10.png",
            "img_2.png",
            "img_1.png",
            "IMG_3.png",
            "img_010.png",
        ];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(
            v,
            [
                "img_1.png",
                "img_2.png",
                "IMG_3.png",
                "img_010.png",
                "img_10.png"
            ]
        );
    }

    #[test]
    fn only_image_names_are_kept() {
        let e: Vec<PathBuf> = ["b_10.jpg", "b_9.PNG", "truth.json", "notes.txt", "c.tiff"]
            .iter()
            .map(PathBuf::from)
            .collect();
        let got: Vec<String> = image_files(&e).iter().map(|p| file_name(p)).collect();
        assert_eq!(got, ["b_9.PNG", "b_10.jpg", "c.tiff"]);
    }

    #[test]
    fn manifests_parse_in_three_forms() {
        let p = Path::new("m");
        assert_eq!(
            parse_manifest(p, "# views\na.png\n\nb.png\n").unwrap(),
            ["a.png", "b.png"]
        );
        assert_eq!(
            parse_manifest(p, r#"["x.png","y.png"]"#).unwrap(),
            ["x.png", "y.png"]
        );
        assert_eq!(
            parse_manifest(p, r#"{"images":["z.png"]}"#).unwrap(),
            ["z.png"]
        );
        assert!(parse_manifest(p, "").is_err());
        assert!(parse_manifest(p, "../escape.png").is_err());
        assert!(parse_manifest(p, r#"{"images":[3]}"#).is_err());
        let dup = parse_manifest(p, "a.png\nb.png\na.png\n").unwrap_err();
        assert!(dup.to_string().contains("`a.png` is listed twice"), "{dup}");
    }

    #[test]
    fn text_named_png_is_refused() {
        let e = decode_image(Path::new("t.png"), b"hello, I am text").unwrap_err();
        assert!(e.to_string().contains("t.png"), "{e}");
    }
}
