//! `aag synth`: render the built-in synthetic model bases as turntable image
//! folders with exact ground truth.
//!
//! Writes `OUT/<object>/img_000.png …`, `OUT/<object>/truth.json` (a labels
//! file whose `sites` and `truth` are the ideal features) and
//! `OUT/manifest.json`. Everything is first written under a staging folder
//! in OUT and moved into place at the end, so a failed run leaves no
//! half-written object folder; bad arguments are rejected before anything
//! is written.

use std::path::{Path, PathBuf};

use aag::features::config::DetectorConfig;
use aag::progress::Progress;
use aag::synth::{self, Model, ModelBaseKind, SensorNoise, TurntableCamera};
use anyhow::Context;

use super::progress::Bar;
use rayon::prelude::*;
use serde_json::json;

use super::args::{config_error, parse_size, NoiseArg};
use super::GlobalArgs;

/// Arguments of `aag synth`.
#[derive(Debug, clap::Args)]
pub struct SynthArgs {
    /// What to render: `aircraft` (Model Base I), `polyhedra` (Model Base
    /// II), or object names (heli_1 … biplane, O1 … O8) of one model base.
    #[arg(value_name = "aircraft|polyhedra|OBJECT", default_value = "aircraft")]
    pub targets: Vec<String>,
    /// Output folder.
    #[arg(long, short, default_value = "synth")]
    pub out: PathBuf,
    /// Seed of the data set (sensor noise, jitter).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "320x240", value_parser = super::args::size, allow_hyphen_values = true)]
    pub size: String,
    /// Turntable steps per turn (sites); 1..=100000.
    #[arg(long, default_value_t = 200, value_parser = super::args::count_u32::<1, 100_000>)]
    pub steps: u32,
    /// Camera elevation above the turntable, degrees.
    #[arg(long, default_value_t = 30.0)]
    pub elevation: f64,
    /// Camera model: orthographic (vertical edges stay vertical) or
    /// perspective (a pinhole at --distance looking at the object's
    /// centre; world-vertical edges lean towards the vanishing point below
    /// the image, and the truth's v follows them: docs/synth.md).
    #[arg(
        long,
        value_name = "orthographic|perspective",
        default_value = "orthographic"
    )]
    pub camera: String,
    /// Vertical field of view of the perspective camera, degrees.
    #[arg(long, value_name = "DEG", default_value_t = aag::synth::camera::DEFAULT_FOV_DEG)]
    pub fov: f64,
    /// Distance of the perspective camera from the object's centre, in
    /// bounding-sphere radii.
    #[arg(long, value_name = "RADII", default_value_t = aag::synth::camera::DEFAULT_DISTANCE_RADII)]
    pub distance: f64,
    /// Named noise level: none, low, medium, high (the knobs below override
    /// its settings).
    #[arg(long, value_enum, default_value_t = NoiseArg::Medium)]
    pub noise: NoiseArg,
    /// Gaussian pixel noise, standard deviation in grey levels.
    #[arg(long, value_name = "SIGMA")]
    pub gaussian: Option<f64>,
    /// Gaussian blur, standard deviation in pixels (0 = sharp).
    #[arg(long, value_name = "SIGMA")]
    pub blur: Option<f64>,
    /// Per-frame key-light intensity jitter (relative standard deviation).
    #[arg(long, value_name = "FRACTION")]
    pub light_jitter: Option<f64>,
    /// Per-frame key-light direction jitter, degrees.
    #[arg(long, value_name = "DEG")]
    pub light_direction_jitter: Option<f64>,
    /// Turntable position jitter, degrees (standard deviation).
    #[arg(long, value_name = "DEG")]
    pub table_jitter: Option<f64>,
    /// JPEG round trip at this quality (1–100); 0 = none.
    #[arg(long, value_name = "QUALITY", value_parser = super::args::count_u8::<0, 100>)]
    pub jpeg: Option<u8>,
    /// Supersampling factor per axis (1 = no anti-aliasing); 1..=4.
    #[arg(long, default_value_t = 2, value_parser = super::args::count_u32::<1, 4>)]
    pub supersample: u32,
    /// Detector tolerances for the ground truth (JSON of
    /// `DetectorConfig`; missing fields take their defaults).
    #[arg(long, value_name = "FILE")]
    pub detector: Option<PathBuf>,
    /// Write only truth.json and the manifest, no images.
    #[arg(long)]
    pub no_images: bool,
    /// Also write OUT/<object>/mesh/: one PLY file per surface patch and
    /// scene.json (materials, framing), for another renderer
    /// (scripts/mitsuba/render.sh).
    #[arg(long)]
    pub export_meshes: bool,
    /// Read the truth's contrast rule from measured face shades,
    /// DIR/<object>/shades.json (written by scripts/mitsuba/render.py),
    /// instead of our shading model.
    #[arg(long, value_name = "DIR")]
    pub face_shades: Option<PathBuf>,
    /// Also write OUT/contact_sheet.png: a grid of N views of each object.
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "8", value_parser = super::args::count_u32::<1, 100_000>)]
    pub sheet: Option<u32>,
}

/// Resolves the targets into models of one model base (the library's
/// `synth::resolve_targets`), its errors named by the argument `OBJECT`.
fn resolve_targets(targets: &[String]) -> anyhow::Result<(ModelBaseKind, Vec<Model>)> {
    synth::resolve_targets(targets).map_err(|e| match e {
        aag::Error::Config { reason, .. } => config_error("OBJECT", reason),
        other => other.into(),
    })
}

fn noise_from(args: &SynthArgs) -> anyhow::Result<SensorNoise> {
    let mut n = SensorNoise::level(args.noise.level());
    if let Some(x) = args.gaussian {
        n.gaussian_sigma = x;
    }
    if let Some(x) = args.blur {
        n.blur_sigma = x;
    }
    if let Some(x) = args.light_jitter {
        n.light_intensity_jitter = x;
    }
    if let Some(x) = args.light_direction_jitter {
        n.light_direction_jitter_deg = x;
    }
    if let Some(x) = args.table_jitter {
        n.turntable_jitter_deg = x;
    }
    if let Some(q) = args.jpeg {
        n.jpeg_quality = (q > 0).then_some(q);
    }
    n.validate()?;
    Ok(n)
}

fn png_bytes(img: &image::RgbImage) -> anyhow::Result<Vec<u8>> {
    png_encode(img, image::codecs::png::CompressionType::Fast)
}

fn png_encode(
    img: &image::RgbImage,
    level: image::codecs::png::CompressionType,
) -> anyhow::Result<Vec<u8>> {
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new_with_quality(
        &mut out,
        level,
        image::codecs::png::FilterType::Adaptive,
    );
    img.write_with_encoder(enc).context("encoding PNG")?;
    Ok(out)
}

/// Image file name of a step, zero-padded to at least three digits.
pub fn image_name(step: u32, steps: u32) -> String {
    let digits = (steps.saturating_sub(1)).to_string().len().max(3);
    format!("img_{step:0digits$}.png")
}

/// Runs `aag synth`.
pub fn run(args: SynthArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    // Everything that can be wrong with the arguments is checked before
    // anything is written.
    let (base, models) = resolve_targets(&args.targets)?;
    let (width, height) = parse_size(&args.size, "320x240")?;
    let camera = TurntableCamera {
        width,
        height,
        steps: args.steps,
        elevation_deg: args.elevation,
        supersample: args.supersample,
        projection: args.camera.parse()?,
        fov_deg: args.fov,
        distance: args.distance,
        ..TurntableCamera::default()
    };
    camera.validate()?;
    let shades = match &args.face_shades {
        None => None,
        Some(dir) => Some(read_face_shades(dir, &models, camera.steps)?),
    };
    let noise = noise_from(&args)?;
    let detector = match &args.detector {
        None => DetectorConfig::default(),
        Some(p) => {
            let text = aag::io::read_text(p)?;
            let cfg: DetectorConfig = serde_json::from_str(&text)
                .map_err(|e| aag::Error::bad_file(p, format!("not a detector config: {e}")))?;
            cfg.validate()?;
            cfg
        }
    };
    if let Some(n) = args.sheet {
        if n == 0 || n > camera.steps {
            return Err(config_error(
                "--sheet",
                format!("{n} views: must be within 1..={}", camera.steps),
            ));
        }
    }
    aag::io::check_output_location(&args.out)?;

    // Staging folders of killed runs go first.
    aag::io::remove_stale_pid_folders(&args.out, ".aag-synth-tmp-");
    let staging = args
        .out
        .join(format!(".aag-synth-tmp-{}", std::process::id()));
    let result = render_all(
        &args,
        global,
        &camera,
        &noise,
        &detector,
        &models,
        shades.as_deref(),
        &staging,
    );
    let result = result.and_then(|census| {
        publish(&args, base, &camera, &noise, &detector, &models, &staging)?;
        Ok(census)
    });
    let _ = std::fs::remove_dir_all(&staging);
    let census = result?;
    if !global.quiet {
        println!(
            "object\taspects\tclasses\t(true aspects over {} steps)",
            camera.steps
        );
        for (name, (aspects, classes)) in models.iter().map(|m| &m.name).zip(census) {
            println!("{name}\t{aspects}\t{classes}");
        }
    }
    Ok(())
}

/// Reads DIR/<object>/shades.json for every model (all before anything is
/// written).
fn read_face_shades(
    dir: &Path,
    models: &[Model],
    steps: u32,
) -> anyhow::Result<Vec<synth::FaceShades>> {
    models
        .iter()
        .map(|m| {
            let p = dir.join(&m.name).join("shades.json");
            let text = aag::io::read_text(&p)?;
            synth::FaceShades::parse(&text, m, steps)
                .map_err(|reason| aag::Error::bad_file(&p, reason).into())
        })
        .collect()
}

/// Writes OUT/<object>/mesh/ (staged): scene.json and one PLY per patch.
fn export_meshes(model: &Model, dir: &Path) -> anyhow::Result<()> {
    let mesh_dir = dir.join("mesh");
    std::fs::create_dir_all(&mesh_dir).map_err(|e| aag::Error::io(&mesh_dir, e))?;
    let scene = synth::export::scene_export(model);
    for (i, p) in scene.patches.iter().enumerate() {
        let ply = synth::export::patch_ply(model, i);
        aag::io::write_atomic(&mesh_dir.join(&p.file), ply.as_bytes())?;
    }
    let text = serde_json::to_string_pretty(&scene).context("serialising scene.json")?;
    aag::io::write_atomic(&mesh_dir.join("scene.json"), text.as_bytes())?;
    Ok(())
}

/// Renders every object into the staging folder; returns the aspect census
/// (aspects, classes) of each object's truth.
#[allow(clippy::too_many_arguments)]
fn render_all(
    args: &SynthArgs,
    global: &GlobalArgs,
    camera: &TurntableCamera,
    noise: &SensorNoise,
    detector: &DetectorConfig,
    models: &[Model],
    shades: Option<&[synth::FaceShades]>,
    staging: &Path,
) -> anyhow::Result<Vec<(usize, usize)>> {
    let per_object = if args.no_images {
        0
    } else {
        camera.steps as u64
    };
    let pb = Bar::new(global.quiet, "", per_object * models.len() as u64, "views");
    let mut census = Vec::new();
    let mut sheet_rows = Vec::new();
    for (k, model) in models.iter().enumerate() {
        pb.label(&model.name);
        let dir = staging.join(&model.name);
        std::fs::create_dir_all(&dir).map_err(|e| aag::Error::io(&dir, e))?;
        if args.export_meshes {
            export_meshes(model, &dir)?;
        }
        let images: Vec<String> = (0..camera.steps)
            .map(|s| image_name(s, camera.steps))
            .collect();
        if !args.no_images {
            (0..camera.steps).into_par_iter().try_for_each(|s| {
                let img = synth::render_view(model, camera, s, noise, args.seed)?;
                aag::io::write_atomic(&dir.join(&images[s as usize]), &png_bytes(&img)?)?;
                pb.tick();
                anyhow::Ok(())
            })?;
        }
        if let Some(n) = args.sheet {
            let row: Vec<image::RgbImage> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let s = (k as u64 * camera.steps as u64 / n as u64) as u32;
                    synth::render_view(model, camera, s, noise, args.seed)
                })
                .collect::<Result<_, _>>()?;
            sheet_rows.push(row);
        }
        let object_shades = shades.map(|s| &s[k]);
        let truth = synth::truth_sequence_with(model, camera, detector, object_shades);
        census.push(synth::aspect_census(&truth));
        let source = json!({
            "generator": "aag synth",
            "model_base": model.base.name(),
            "seed": args.seed,
            "images": if args.no_images { serde_json::Value::Null } else { json!(images) },
            "camera": camera,
            "noise": noise,
            "detector": detector,
        });
        let mut source = source;
        if object_shades.is_some() {
            source["contrast"] = json!("measured face shades (shades.json)");
        }
        let labels = synth::truth_labels(model, camera, truth, source);
        labels.validate().map_err(aag::Error::from)?;
        aag::io::write_atomic(&dir.join("truth.json"), labels.to_json().as_bytes())?;
    }
    pb.finish();
    if !sheet_rows.is_empty() {
        let sheet = contact_sheet(&sheet_rows);
        aag::io::write_atomic(
            &staging.join("contact_sheet.png"),
            &png_encode(&sheet, image::codecs::png::CompressionType::Best)?,
        )?;
    }
    Ok(census)
}

/// Tiles rows of equally sized views into one image.
fn contact_sheet(rows: &[Vec<image::RgbImage>]) -> image::RgbImage {
    let (w, h) = rows
        .first()
        .and_then(|r| r.first())
        .map(|i| i.dimensions())
        .unwrap_or((1, 1));
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(1) as u32;
    let mut sheet =
        image::RgbImage::from_pixel(cols * w, rows.len() as u32 * h, image::Rgb([255, 255, 255]));
    for (r, row) in rows.iter().enumerate() {
        for (c, img) in row.iter().enumerate() {
            image::imageops::replace(&mut sheet, img, c as i64 * w as i64, r as i64 * h as i64);
        }
    }
    sheet
}

/// Moves the staged object folders into OUT and writes the manifest last.
fn publish(
    args: &SynthArgs,
    base: ModelBaseKind,
    camera: &TurntableCamera,
    noise: &SensorNoise,
    detector: &DetectorConfig,
    models: &[Model],
    staging: &Path,
) -> anyhow::Result<()> {
    for m in models {
        let to = args.out.join(&m.name);
        if to.exists() {
            std::fs::remove_dir_all(&to).map_err(|e| aag::Error::io(&to, e))?;
        }
        std::fs::rename(staging.join(&m.name), &to).map_err(|e| aag::Error::io(&to, e))?;
    }
    let sheet = staging.join("contact_sheet.png");
    if sheet.exists() {
        let to = args.out.join("contact_sheet.png");
        std::fs::rename(&sheet, &to).map_err(|e| aag::Error::io(&to, e))?;
    }
    let objects: Vec<serde_json::Value> = models
        .iter()
        .map(|m| {
            let images: Vec<String> = if args.no_images {
                Vec::new()
            } else {
                (0..camera.steps)
                    .map(|s| image_name(s, camera.steps))
                    .collect()
            };
            json!({
                "object": m.name,
                "folder": m.name,
                "truth": format!("{}/truth.json", m.name),
                "images": images,
            })
        })
        .collect();
    let manifest = json!({
        "generator": "aag synth",
        "model_base": base.name(),
        "features": base.features(),
        "seed": args.seed,
        "camera": camera,
        "noise": noise,
        "detector": detector,
        "objects": objects,
    });
    let text = serde_json::to_string_pretty(&manifest).context("serialising the manifest")?;
    aag::io::write_atomic(&args.out.join("manifest.json"), text.as_bytes())?;
    Ok(())
}
