//! Writes full-size JPEG "photos" from a folder of rendered views, for
//! scripts/bench-photos.sh: every PNG of IN upscaled to WxH (triangle
//! filter) and saved as IN's name with `.jpg` in OUT at quality Q.
//!
//! `cargo run --release --example large_jpegs -- IN OUT [4000x3000] [90]`

use std::path::PathBuf;

use rayon::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(input), Some(output)) = (args.first(), args.get(1)) else {
        eprintln!("usage: large_jpegs IN OUT [WxH] [QUALITY]");
        std::process::exit(2);
    };
    let size = args.get(2).map_or("4000x3000", |s| s.as_str());
    let (w, h) = size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .ok_or("size is WxH")?;
    let quality: u8 = args.get(3).map_or(Ok(90), |q| q.parse())?;
    std::fs::create_dir_all(output)?;
    let mut pngs: Vec<PathBuf> = std::fs::read_dir(input)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    pngs.sort();
    pngs.par_iter()
        .try_for_each(|p| -> Result<(), String> {
            let img = image::open(p).map_err(|e| format!("{}: {e}", p.display()))?;
            let big = image::imageops::resize(
                &img.to_rgb8(),
                w,
                h,
                image::imageops::FilterType::Triangle,
            );
            let name = p.with_extension("jpg");
            let out = PathBuf::from(output).join(name.file_name().unwrap_or_default());
            let f = std::fs::File::create(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            let mut wr = std::io::BufWriter::new(f);
            image::codecs::jpeg::JpegEncoder::new_with_quality(&mut wr, quality)
                .encode_image(&big)
                .map_err(|e| format!("{}: {e}", out.display()))
        })
        .map_err(|e| e.into())
}
