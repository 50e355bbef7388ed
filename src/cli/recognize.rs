//! `aag recognize`: active recognition with next-view planning (Section V)
//! on a model base — simulated trials, Table IV, or real images.
//!
//! A model base is either a folder written by `aag run` / `aag build`
//! (`<object>.aag.json`, and `labels/` from `aag run`) or a built-in one,
//! `builtin:aircraft` / `builtin:polyhedra`, rendered with `--build-seed`,
//! extracted and built in memory (nothing is cached on disk). Trials render
//! new views of the built-in models, so a folder model base must come from
//! `aag synth` images: its synth folder is found through
//! `labels/<object>.json` (`source.folder`) or given with `--synth`.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use super::progress::Bar;
use aag::aag::document::{file_stem, AagDocument};
use aag::experiment::images::{scaled_detector, DETECTOR_REFERENCE_WIDTH};
use aag::features::{self, folder, Backend, ExtractorConfig, Feature};
use aag::recognize::knowledge::{parse_aag_document, KbError};
use aag::recognize::trials::{self, Scene, TrialRecord, TrialTotals};
use aag::recognize::{KnowledgeBase, KnowledgeKind, PlannerConfig, RecognizeConfig, Session};
use aag::synth::{self, ModelBaseKind, SensorNoise, TurntableCamera};
use aag::{io, Error};
use anyhow::Context;
use serde_json::json;

use super::args::{config_error, parse_size, BuilderArgs, NoiseArg};
use super::merge::{shard_files, LoadedShard, PartRecord};
use super::table::markdown;
use super::GlobalArgs;

/// Recognise objects of a model base by active next-view planning
/// (paper Section V): simulated trials with rendered views, Table IV
/// (raw aspect data against AAGs), or real images.
///
/// Trial t draws its object, start step and rendering seed from a generator
/// seeded by SplitMix64(SEED, t); its views are rendered with that seed,
/// never the model base's (--build-seed, or the synth manifest's seed).
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
aag recognize --model-base builtin:polyhedra --trials 100 --seed 1 --knowledge both\n  \
aag synth polyhedra --out synth/mb2 && aag run synth/mb2 --out out/mb2 && aag recognize --model-base out/mb2 --trials 1000\n  \
aag recognize --table-iv --trials 100 --out table-iv/\n  \
aag recognize --model-base builtin:aircraft --trials 1000 --knowledge aag --size 160x120 -q\n  \
aag recognize --model-base builtin:aircraft --trials 100 --seed 1000 --knowledge both --plan-by-raw\n  \
aag recognize --model-base out/mb2 --image view.png\n  \
printf 'a.png\\nb.png\\n' | aag recognize --model-base out/mb2 --image first.png --interactive\n\n\
Per-trial records go to --out as JSON lines (the last line holds the totals).")]
pub struct RecognizeArgs {
    /// Model base: a folder written by `aag run`/`aag build`, or
    /// builtin:aircraft / builtin:polyhedra.
    #[arg(long, value_name = "DIR|builtin:NAME")]
    pub model_base: Option<String>,
    /// Knowledge base: aag (the AAGs and their ASSOC_TABLE), raw (the raw
    /// aspect data), or both (trials only).
    #[arg(long, value_enum, default_value_t = Knowledge::Aag)]
    pub knowledge: Knowledge,
    /// Number of simulated trials; 1..=100000.
    #[arg(long, default_value_t = 100, value_parser = super::args::count::<1, 100_000>)]
    pub trials: usize,
    /// Seed of the trials.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output: a JSON-lines file of the trials, or with --table-iv a folder
    /// (table-iv.md, table-iv.json, trials-<base>-<kind>.jsonl).
    #[arg(long, short, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Recognise from this image (prints ranked hypotheses and the next
    /// move) instead of running trials.
    #[arg(long, value_name = "IMG")]
    pub image: Option<PathBuf>,
    /// With --image: after each move read the next image's path from
    /// standard input, until decided.
    #[arg(long, requires = "image")]
    pub interactive: bool,
    /// Table IV: both built-in model bases, raw against AAG, beside the
    /// paper's numbers.
    #[arg(long, conflicts_with_all = ["model_base", "image"])]
    pub table_iv: bool,
    /// The `aag synth` folder a folder model base was made from [default:
    /// found through labels/<object>.json].
    #[arg(long, value_name = "DIR")]
    pub synth: Option<PathBuf>,
    /// With --table-iv: run shard I of N only (1 ≤ I ≤ N), its slice of
    /// the trials of each model base and knowledge kind (trial t is seeded
    /// by its index, so it is the same in any shard), to --out as a shard
    /// folder for `aag merge`.
    #[arg(long, value_name = "I/N", value_parser = super::merge::parse_shard)]
    pub shard: Option<aag::experiment::shard::Shard>,
    /// Hypotheses printed with --image; 1..=1000.
    #[arg(long, default_value_t = 10, value_parser = super::args::count::<1, 1000>)]
    pub top: usize,

    #[command(flatten)]
    pub recog: RecognizerArgs,
    #[command(flatten)]
    pub builtin: BuiltinArgs,
    #[command(flatten)]
    pub params: BuilderArgs,
}

/// Recognition parameters.
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Recognition")]
pub struct RecognizerArgs {
    /// Decision threshold on an object's probability; 0 < T ≤ 1.
    #[arg(long, default_value_t = PlannerConfig::default().threshold, value_parser = super::args::positive_unit)]
    pub threshold: f64,
    /// Most views (images processed) per recognition; 1..=1000.
    #[arg(long, default_value_t = PlannerConfig::default().max_views, value_parser = super::args::count::<1, 1000>)]
    pub max_views: usize,
    /// Search tree depth, in moves; 1..=4.
    #[arg(long, default_value_t = PlannerConfig::default().depth, value_parser = super::args::count::<1, 4>)]
    pub depth: usize,
    /// Moves expanded further at each level of the search tree; 1..=64.
    #[arg(long, default_value_t = PlannerConfig::default().beam, value_parser = super::args::count::<1, 64>)]
    pub beam: usize,
    /// Candidate moves per turn; 1..=1000.
    #[arg(long, default_value_t = PlannerConfig::default().moves_per_turn, value_parser = super::args::count::<1, 1000>)]
    pub moves_per_turn: usize,
    /// Plan by the model base's raw labels (what the detector saw) instead
    /// of the AAG's cleaned labels.
    #[arg(long)]
    pub plan_by_raw: bool,
    /// ε: smoothing floor of the class probabilities; 0 < ε < 1.
    #[arg(long, default_value_t = aag::recognize::ProbabilityConfig::default().floor, value_parser = super::args::open_unit)]
    pub floor: f64,
    /// λ: weight of an AAG aspect's own observation frequencies against the
    /// ASSOC_TABLE's P(observed | class) (0 = ASSOC only); 0 ≤ λ ≤ 1.
    #[arg(long, default_value_t = aag::recognize::ProbabilityConfig::default().aspect_weight, value_parser = super::args::unit)]
    pub aspect_weight: f64,
    /// μ: weight of the model base's raw label at the predicted step (what
    /// the same detector saw when the model base was built) in an AAG
    /// knowledge base's likelihood (0 = the AAG's ASSOC and aspect terms
    /// only); 0 ≤ μ ≤ 1.
    #[arg(long, default_value_t = aag::recognize::ProbabilityConfig::default().raw_weight, value_parser = super::args::unit)]
    pub raw_weight: f64,
}

impl RecognizerArgs {
    fn config(&self) -> RecognizeConfig {
        let mut c = RecognizeConfig::default();
        c.planner.threshold = self.threshold;
        c.planner.max_views = self.max_views;
        c.planner.depth = self.depth;
        c.planner.beam = self.beam;
        c.planner.moves_per_turn = self.moves_per_turn;
        c.planner.predict_raw = self.plan_by_raw;
        c.probability.floor = self.floor;
        c.probability.aspect_weight = self.aspect_weight;
        c.probability.raw_weight = self.raw_weight;
        c
    }
}

/// How a built-in model base is rendered.
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Built-in model bases")]
pub struct BuiltinArgs {
    /// Turntable steps per turn; 1..=100000.
    #[arg(long, default_value_t = 200, value_parser = super::args::count_u32::<1, 100_000>)]
    pub steps: u32,
    /// Image size, WIDTHxHEIGHT (the detector's pixel lengths scale with
    /// the width; 160x120 renders and extracts ≈2.7× faster); each side 16..=8192.
    #[arg(long, default_value = "320x240", value_parser = super::args::size, allow_hyphen_values = true)]
    pub size: String,
    /// Sensor noise of the model base and of the trials: none, low, medium,
    /// high.
    #[arg(long, value_enum, default_value_t = NoiseArg::Medium)]
    pub noise: NoiseArg,
    /// Seed the model base is rendered with.
    #[arg(long, default_value_t = 0)]
    pub build_seed: u64,
    /// Supersampling factor per axis; 1..=4.
    #[arg(long, default_value_t = 2, value_parser = super::args::count_u32::<1, 4>)]
    pub supersample: u32,
}

/// A loaded model base: its AAG documents and, when trials can be
/// rendered, the scene.
struct Loaded {
    docs: Vec<AagDocument>,
    scene: Option<Scene>,
    features: Vec<Feature>,
    extractor: ExtractorConfig,
    backend: Backend,
}

/// Renders, extracts and builds a built-in model base in memory.
fn load_builtin(
    kind: ModelBaseKind,
    b: &BuiltinArgs,
    params: &BuilderArgs,
    quiet: bool,
) -> anyhow::Result<Loaded> {
    let (width, height) = parse_size(&b.size, "320x240")?;
    let camera = TurntableCamera {
        width,
        height,
        steps: b.steps,
        supersample: b.supersample,
        ..TurntableCamera::default()
    };
    let noise = SensorNoise::level(b.noise.level());
    let builder = params.builder()?;
    let features = features::rendered::base_features(kind);
    // The detector's pixel lengths are set for 320-pixel-wide images; at
    // another size they are scaled so that the same things are counted (as
    // `aag tables` does; the identity at 320×240).
    let mut extractor = ExtractorConfig::default();
    extractor.detector = scaled_detector(
        &extractor.detector,
        width as f64 / DETECTOR_REFERENCE_WIDTH as f64,
    );
    let scene = Scene::new(
        kind.models(),
        camera,
        noise,
        extractor.clone(),
        features.clone(),
        Backend::Rust,
        b.build_seed,
    )?;
    let total = scene.models.len() as u64 * b.steps as u64;
    let pb = Bar::new(quiet, &format!("builtin:{}", kind.name()), total, "views");
    let observed = trials::observe_all(&scene, b.build_seed, &pb)?;
    pb.finish();
    let docs = trials::build_documents(&scene, observed, &builder)?;
    Ok(Loaded {
        docs,
        scene: Some(scene),
        features,
        extractor,
        backend: Backend::Rust,
    })
}

/// The `<object>.aag.json` files of a folder, in natural order.
fn aag_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let meta = std::fs::metadata(dir).map_err(|e| Error::io(dir, e))?;
    if !meta.is_dir() {
        return Err(Error::bad_file(
            dir,
            "not a folder: a model base is an `aag run`/`aag build` output folder or builtin:aircraft|builtin:polyhedra",
        )
        .into());
    }
    let mut files: Vec<PathBuf> = io::list_folder(dir)?
        .into_iter()
        .filter(|p| p.is_file() && folder::file_name(p).ends_with(".aag.json"))
        .collect();
    files.sort_by(|a, b| folder::natural_cmp(&folder::file_name(a), &folder::file_name(b)));
    if files.is_empty() {
        return Err(Error::bad_file(
            dir,
            "not a model base: the folder holds no <object>.aag.json (write one with `aag run` or `aag build`)",
        )
        .into());
    }
    check_against_summary(dir, &files)?;
    Ok(files)
}

/// When the folder has the `summary.json` of the build that wrote it, its
/// AAG files must be exactly the ones the summary lists: a folder missing
/// some, or holding another run's, is refused.
fn check_against_summary(dir: &Path, files: &[PathBuf]) -> anyhow::Result<()> {
    let path = dir.join("summary.json");
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(());
    }
    let v: serde_json::Value = serde_json::from_str(&io::read_text(&path)?)
        .map_err(|e| Error::bad_file(&path, format!("not a build summary: {e}")))?;
    let listed: Option<Vec<&str>> = v
        .get("objects")
        .and_then(|o| o.as_array())
        .and_then(|o| o.iter().map(|r| r.get("file")?.as_str()).collect());
    let listed =
        listed.ok_or_else(|| Error::bad_file(&path, "not a build summary: no `objects[].file`"))?;
    let found: Vec<String> = files.iter().map(|p| folder::file_name(p)).collect();
    let missing: Vec<&str> = listed
        .iter()
        .copied()
        .filter(|l| !found.iter().any(|f| f == l))
        .collect();
    let extra: Vec<&str> = found
        .iter()
        .map(String::as_str)
        .filter(|f| !listed.contains(f))
        .collect();
    if !missing.is_empty() || !extra.is_empty() {
        return Err(Error::bad_file(
            &path,
            format!(
                "an incomplete or mixed run folder: listed but missing [{}], present but not listed [{}]; rebuild it with `aag build` or `aag run`",
                missing.join(", "),
                extra.join(", ")
            ),
        )
        .into());
    }
    Ok(())
}

/// The extractor settings recorded in `DIR/labels/<object>.json` by
/// `aag run`, and the image folder the labels came from.
fn labels_source(dir: &Path, object: &str) -> Option<(Option<ExtractorConfig>, Backend, PathBuf)> {
    let p = dir
        .join("labels")
        .join(format!("{}.json", file_stem(object)));
    let objs = io::load_labels(&p).ok()?;
    let src = objs.into_iter().next()?.source?;
    let ex = src.get("extractor");
    let config = ex
        .and_then(|e| e.get("config"))
        .and_then(|c| serde_json::from_value::<ExtractorConfig>(c.clone()).ok());
    let backend = ex
        .and_then(|e| e.get("backend"))
        .and_then(|b| b.as_str())
        .and_then(|b| b.parse().ok())
        .unwrap_or_default();
    let folder = PathBuf::from(src.get("folder")?.as_str()?);
    Some((config, backend, folder))
}

/// Loads a folder model base; the scene when its synth folder is found.
fn load_folder(dir: &Path, synth_dir: Option<&Path>, need_scene: bool) -> anyhow::Result<Loaded> {
    let files = aag_files(dir)?;
    let mut docs = Vec::new();
    for f in &files {
        let text = io::read_text(f)?;
        docs.push(parse_aag_document(&text).map_err(|r| Error::bad_file(f, r))?);
    }
    let kb_err = |e: KbError| Error::bad_file(&files[e.document.min(files.len() - 1)], e.reason);
    KnowledgeBase::from_aag(&docs).map_err(kb_err)?;
    let features = features::parse_features(&docs[0].features.join(","))
        .map_err(|e| Error::bad_file(&files[0], format!("features: {e}")))?;
    let source = labels_source(dir, &docs[0].object);
    let backend = source.as_ref().map(|s| s.1).unwrap_or_default();
    let recorded = source.as_ref().and_then(|s| s.0.clone());
    let synth_dir: Option<PathBuf> = synth_dir.map(Path::to_path_buf).or_else(|| {
        let f = &source.as_ref()?.2;
        let parent = f.parent()?;
        [parent.to_path_buf(), dir.join("..").join(parent)]
            .into_iter()
            .find(|p| p.join("manifest.json").is_file())
    });
    let mut extractor = recorded.clone().unwrap_or_default();
    let scene = match (&synth_dir, need_scene) {
        (_, false) => None,
        (None, true) => {
            return Err(Error::bad_file(
                dir,
                "trials render new views of the model base's objects, but no `aag synth` folder (manifest.json) was found through labels/<object>.json: pass --synth SYNTH_DIR",
            )
            .into())
        }
        (Some(sd), true) => {
            let mpath = sd.join("manifest.json");
            let text = io::read_text(&mpath)?;
            let m: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| Error::bad_file(&mpath, format!("not JSON: {e}")))?;
            let field = |k: &str| {
                m.get(k)
                    .cloned()
                    .ok_or_else(|| Error::bad_file(&mpath, format!("not an `aag synth` manifest: no `{k}`")))
            };
            let camera: TurntableCamera = serde_json::from_value(field("camera")?)
                .map_err(|e| Error::bad_file(&mpath, format!("camera: {e}")))?;
            let noise: SensorNoise = serde_json::from_value(field("noise")?)
                .map_err(|e| Error::bad_file(&mpath, format!("noise: {e}")))?;
            let seed = field("seed")?
                .as_u64()
                .ok_or_else(|| Error::bad_file(&mpath, "seed: not an unsigned integer"))?;
            if recorded.is_none() {
                if let Ok(d) = serde_json::from_value(field("detector")?) {
                    extractor.detector = d;
                }
            }
            let models = docs
                .iter()
                .map(|d| {
                    synth::model_by_name(&d.object).ok_or_else(|| {
                        Error::bad_file(
                            &mpath,
                            format!("`{}` is not a built-in model: trials can only render built-in models", d.object),
                        )
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            Some(
                Scene::new(models, camera, noise, extractor.clone(), features.clone(), backend, seed)
                    .with_context(|| format!("the scene of {}", mpath.display()))?,
            )
        }
    };
    Ok(Loaded {
        docs,
        scene,
        features,
        extractor,
        backend,
    })
}

fn load(args: &RecognizeArgs, spec: &str, need_scene: bool, quiet: bool) -> anyhow::Result<Loaded> {
    match spec.strip_prefix("builtin:") {
        Some("aircraft") => {
            load_builtin(ModelBaseKind::Aircraft, &args.builtin, &args.params, quiet)
        }
        Some("polyhedra") => {
            load_builtin(ModelBaseKind::Polyhedra, &args.builtin, &args.params, quiet)
        }
        Some(other) => Err(config_error(
            "--model-base",
            format!("`builtin:{other}` is not builtin:aircraft or builtin:polyhedra"),
        )),
        None => load_folder(Path::new(spec), args.synth.as_deref(), need_scene),
    }
}

fn knowledge(docs: &[AagDocument], kind: KnowledgeKind) -> anyhow::Result<KnowledgeBase> {
    let kb = match kind {
        KnowledgeKind::Aag => KnowledgeBase::from_aag(docs),
        KnowledgeKind::Raw => KnowledgeBase::from_raw(docs),
    };
    kb.map_err(|e| {
        anyhow::anyhow!(Error::bad_file(
            PathBuf::from(&docs[e.document].object),
            e.reason
        ))
    })
}

/// `--knowledge`: which knowledge base(s) recognition uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Knowledge {
    // The AAGs and their ASSOC_TABLE.
    Aag,
    // The raw aspect data.
    Raw,
    // Both, one after the other (trials only; with --image: aag).
    Both,
}

impl Knowledge {
    /// The library's knowledge kinds to run, in order.
    fn kinds(self) -> Vec<KnowledgeKind> {
        match self {
            Knowledge::Aag => vec![KnowledgeKind::Aag],
            Knowledge::Raw => vec![KnowledgeKind::Raw],
            Knowledge::Both => vec![KnowledgeKind::Raw, KnowledgeKind::Aag],
        }
    }

    /// The one kind used to recognise given images (`both` means aag).
    fn single(self) -> KnowledgeKind {
        match self {
            Knowledge::Raw => KnowledgeKind::Raw,
            Knowledge::Aag | Knowledge::Both => KnowledgeKind::Aag,
        }
    }
}

/// Runs `aag recognize`.
pub fn run(args: RecognizeArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    let cfg = args.recog.config();
    cfg.validate()?;
    if args.shard.is_some() && !args.table_iv {
        // clap's `requires` counts a flag's default as present.
        return Err(config_error(
            "--shard",
            "shards only Table IV's trials: give it with --table-iv",
        ));
    }
    match (&args.out, args.table_iv) {
        (Some(out), true) => io::check_output_folder(out, &[])?,
        (Some(out), false) => {
            io::check_output_file(out, &args.image.iter().cloned().collect::<Vec<_>>())?
        }
        (None, _) => {}
    }
    if args.table_iv {
        if let Some(shard) = args.shard {
            let out = args.out.as_ref().ok_or_else(|| {
                config_error("--out", "a shard (--shard) is written to an --out folder")
            })?;
            return table_iv_shard(&args, &cfg, shard, out, global);
        }
        return table_iv(&args, &cfg, global);
    }
    let spec = args.model_base.clone().ok_or_else(|| {
        config_error(
            "--model-base",
            "give a model base (DIR or builtin:NAME), or --table-iv",
        )
    })?;
    if let Some(img) = &args.image {
        let loaded = load(&args, &spec, false, global.quiet)?;
        let kb = knowledge(&loaded.docs, args.knowledge.single())?;
        return from_images(&args, &loaded, &kb, &cfg, img);
    }
    let loaded = load(&args, &spec, true, global.quiet)?;
    let scene = loaded
        .scene
        .as_ref()
        .ok_or_else(|| config_error("--model-base", "no scene to render trials in"))?;
    let mut lines = String::new();
    let mut all_totals = Vec::new();
    for kind in args.knowledge.kinds() {
        let kb = knowledge(&loaded.docs, kind)?;
        let (records, totals) = run_kind(&kb, scene, &cfg, args.seed, args.trials, global.quiet)?;
        for r in &records {
            lines.push_str(&serde_json::to_string(r).context("serialising a trial")?);
            lines.push('\n');
        }
        all_totals.push(totals);
    }
    lines.push_str(
        &serde_json::to_string(&json!({ "totals": all_totals })).context("serialising totals")?,
    );
    lines.push('\n');
    if let Some(out) = &args.out {
        io::write_atomic(out, lines.as_bytes())?;
    }
    print!("{}", totals_table(&all_totals));
    Ok(())
}

fn run_kind(
    kb: &KnowledgeBase,
    scene: &Scene,
    cfg: &RecognizeConfig,
    seed: u64,
    n: usize,
    quiet: bool,
) -> anyhow::Result<(Vec<TrialRecord>, TrialTotals)> {
    let pb = Bar::new(quiet, kb.kind.name(), n as u64, "trials");
    let records = trials::run_trials(kb, scene, cfg, seed, n, &pb)?;
    pb.finish();
    let totals = trials::totals(kb, &records);
    Ok((records, totals))
}

fn totals_table(t: &[TrialTotals]) -> String {
    let rows: Vec<Vec<String>> = t
        .iter()
        .map(|x| {
            vec![
                x.knowledge.name().to_string(),
                x.trials.to_string(),
                x.correct.to_string(),
                format!("{:.1}", x.accuracy),
                format!("{:.1}", x.best_guess_accuracy),
                x.detection_errors.to_string(),
                x.recoveries.to_string(),
                x.failures.to_string(),
                x.undecided.to_string(),
                format!("{:.3}", x.mean_views),
                format!("{:.3}", x.mean_nodes),
                x.aspects.to_string(),
                x.classes.to_string(),
            ]
        })
        .collect();
    markdown(
        &[
            "knowledge",
            "trials",
            "correct",
            "accuracy %",
            "best guess %",
            "det. errors",
            "recoveries",
            "failures",
            "undecided",
            "views (avg.)",
            "nodes (avg.)",
            "aspects",
            "classes",
        ],
        &rows,
    )
}

/// Reads and extracts one image.
fn observe_image(loaded: &Loaded, path: &Path) -> anyhow::Result<aag::FeatureVector> {
    let bytes = io::read_bytes(path)?;
    let img = folder::decode_image(path, &bytes)?;
    let colour = img.to_rgb8();
    Ok(features::feature_vector(
        &colour,
        &loaded.features,
        &loaded.extractor,
        loaded.backend,
    )?)
}

fn print_status(s: &Session, kb: &KnowledgeBase, path: &Path, v: &aag::FeatureVector, top: usize) {
    println!("view {}: {} observed {v}", s.views, path.display());
    println!("hypotheses (object, first step, step now, aspect, offset, p):");
    for h in s.ranked(top) {
        println!(
            "  {}\tstart {}\tstep {}\taspect {}\toffset {}\tp {:.4}",
            h.name, h.start, h.step, h.aspect, h.offset, h.p
        );
    }
    let po = s.object_probabilities();
    let mut order: Vec<usize> = (0..po.len()).collect();
    order.sort_by(|&a, &b| po[b].total_cmp(&po[a]).then(a.cmp(&b)));
    let objs: Vec<String> = order
        .iter()
        .take(top)
        .map(|&o| format!("{} {:.4}", kb.objects[o].name, po[o]))
        .collect();
    println!("objects: {}", objs.join(", "));
}

/// `--image` (and `--interactive`): ranked hypotheses and the next move.
fn from_images(
    args: &RecognizeArgs,
    loaded: &Loaded,
    kb: &KnowledgeBase,
    cfg: &RecognizeConfig,
    first: &Path,
) -> anyhow::Result<()> {
    let mut s = Session::new(kb, cfg);
    let mut path = first.to_path_buf();
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    loop {
        let v = observe_image(loaded, &path)?;
        s.observe(&v);
        print_status(&s, kb, &path, &v, args.top);
        if let Some(o) = s.decision() {
            println!(
                "decided: {} (p {:.4}) after {} view(s)",
                kb.objects[o].name,
                s.best_object().1,
                s.views
            );
            return Ok(());
        }
        if s.views >= cfg.planner.max_views {
            let (o, p) = s.best_object();
            println!(
                "undecided after {} view(s) (--max-views); most probable: {} (p {p:.4})",
                s.views, kb.objects[o].name
            );
            return Ok(());
        }
        let Some(plan) = s.plan_next() else {
            println!("no move possible (one step per turn)");
            return Ok(());
        };
        println!(
            "next move: turn the turntable forward by {} step(s) ({:.1}°); {} search tree nodes",
            plan.step,
            360.0 * plan.step as f64 / kb.steps as f64,
            plan.nodes
        );
        if !args.interactive {
            return Ok(());
        }
        s.make_move(plan.step);
        println!("path of the next image:");
        match lines.next() {
            Some(line) => {
                let line = line.context("reading standard input")?;
                let t = line.trim();
                if t.is_empty() {
                    return Err(config_error(
                        "--interactive",
                        "an empty line is not an image path",
                    ));
                }
                path = PathBuf::from(t);
            }
            None => {
                let (o, p) = s.best_object();
                println!(
                    "end of input; most probable: {} (p {p:.4})",
                    kb.objects[o].name
                );
                return Ok(());
            }
        }
    }
}

/// What Table IV's outputs say about the run (and what its shards must
/// share): recorded in each shard folder and read back by the merge.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableIvSettings {
    /// Trials per model base and knowledge kind.
    pub trials: usize,
    /// Seed of the trials.
    pub seed: u64,
    /// Turntable steps.
    pub steps: u32,
    /// Image size WxH.
    pub size: String,
    /// Sensor noise level name.
    pub noise: String,
    /// Seed the model bases are rendered with.
    pub build_seed: u64,
    /// Supersampling factor.
    pub supersample: u32,
    /// Recognition parameters.
    pub config: RecognizeConfig,
    /// Builder parameters (compared only).
    pub builder: serde_json::Value,
}

impl TableIvSettings {
    fn of(args: &RecognizeArgs, cfg: &RecognizeConfig) -> anyhow::Result<Self> {
        Ok(TableIvSettings {
            trials: args.trials,
            seed: args.seed,
            steps: args.builtin.steps,
            size: args.builtin.size.clone(),
            noise: args.builtin.noise.name().to_string(),
            build_seed: args.builtin.build_seed,
            supersample: args.builtin.supersample,
            config: cfg.clone(),
            builder: serde_json::to_value(args.params.builder()?)?,
        })
    }
}

/// Table IV's model bases and knowledge kinds, in column order.
const TABLE_IV_COLUMNS: [(ModelBaseKind, KnowledgeKind); 4] = [
    (ModelBaseKind::Polyhedra, KnowledgeKind::Raw),
    (ModelBaseKind::Polyhedra, KnowledgeKind::Aag),
    (ModelBaseKind::Aircraft, KnowledgeKind::Raw),
    (ModelBaseKind::Aircraft, KnowledgeKind::Aag),
];

/// The trials file (and shard part) name of a column.
fn trials_name(kind: ModelBaseKind, k: KnowledgeKind) -> String {
    format!("trials-{}-{}", kind.name(), k.name())
}

/// `--table-iv`: MB II and MB I, raw and AAG, beside the paper.
fn table_iv(
    args: &RecognizeArgs,
    cfg: &RecognizeConfig,
    global: &GlobalArgs,
) -> anyhow::Result<()> {
    let settings = TableIvSettings::of(args, cfg)?;
    let mut totals: Vec<TrialTotals> = Vec::new();
    let mut lines: Vec<String> = Vec::new();
    for kind in [ModelBaseKind::Polyhedra, ModelBaseKind::Aircraft] {
        let loaded = load_builtin(kind, &args.builtin, &args.params, global.quiet)?;
        let scene = loaded.scene.as_ref().context("built-in scene")?;
        for k in [KnowledgeKind::Raw, KnowledgeKind::Aag] {
            let kb = knowledge(&loaded.docs, k)?;
            let (records, t) = run_kind(&kb, scene, cfg, args.seed, args.trials, global.quiet)?;
            let mut s = String::new();
            for r in &records {
                s.push_str(&serde_json::to_string(r).context("serialising a trial")?);
                s.push('\n');
            }
            lines.push(s);
            totals.push(t);
        }
    }
    table_iv_outputs(&settings, &totals, lines, args.out.as_deref())
}

/// `--table-iv --shard I/N`: both model bases built in full (as every
/// shard and the unsharded run build them), shard I's slice of each
/// column's trials, written as a shard folder.
fn table_iv_shard(
    args: &RecognizeArgs,
    cfg: &RecognizeConfig,
    shard: aag::experiment::shard::Shard,
    out: &Path,
    global: &GlobalArgs,
) -> anyhow::Result<()> {
    let settings = TableIvSettings::of(args, cfg)?;
    let mut parts = Vec::new();
    for kind in [ModelBaseKind::Polyhedra, ModelBaseKind::Aircraft] {
        let loaded = load_builtin(kind, &args.builtin, &args.params, global.quiet)?;
        let scene = loaded.scene.as_ref().context("built-in scene")?;
        for k in [KnowledgeKind::Raw, KnowledgeKind::Aag] {
            let kb = knowledge(&loaded.docs, k)?;
            let mut part = PartRecord::new(&trials_name(kind, k), shard, args.trials);
            part.aspects = Some(kb.aspect_count());
            part.classes = Some(kb.classes.len());
            let range = part.start..part.end;
            let pb = Bar::new(
                global.quiet,
                &format!("{} shard {shard}", kb.kind.name()),
                range.len() as u64,
                "trials",
            );
            let records = trials::run_trials_range(&kb, scene, cfg, args.seed, range, &pb)?;
            pb.finish();
            let mut s = String::new();
            for r in &records {
                s.push_str(&serde_json::to_string(r).context("serialising a trial")?);
                s.push('\n');
            }
            parts.push((part, s));
        }
    }
    let files = shard_files(
        out,
        "table-iv",
        shard,
        serde_json::to_value(&settings)?,
        parts,
    )?;
    io::write_folder_atomic(out, &files)?;
    if !global.quiet {
        eprintln!("Wrote Table IV shard {shard} to {}", out.display());
    }
    Ok(())
}

/// `aag merge` of `aag recognize --table-iv` shards: each column's trial
/// lines concatenated in shard order, the totals counted from them.
pub fn merge_table_iv(
    settings: &serde_json::Value,
    shards: &[LoadedShard],
    out: &Path,
    _global: &GlobalArgs,
) -> anyhow::Result<()> {
    let first = shards.first().context("no shard")?;
    let record_path = first.dir.join(super::merge::SHARD_RECORD);
    let settings: TableIvSettings = serde_json::from_value(settings.clone()).map_err(|e| {
        Error::bad_file(
            &record_path,
            format!("settings are not those of this aag recognize --table-iv: {e}"),
        )
    })?;
    let mut totals = Vec::new();
    let mut all_lines = Vec::new();
    for (kind, k) in TABLE_IV_COLUMNS {
        let name = trials_name(kind, k);
        let mut text = String::new();
        let mut records: Vec<TrialRecord> = Vec::new();
        let mut counts: Option<(usize, usize)> = None;
        for s in shards {
            let part = s.record.parts.iter().find(|p| p.name == name);
            let c = part.and_then(|p| Some((p.aspects?, p.classes?)));
            let bad =
                |reason: String| Error::bad_file(s.dir.join(super::merge::SHARD_RECORD), reason);
            let c =
                c.ok_or_else(|| bad(format!("part {name} lacks its aspect and class counts")))?;
            if counts.is_some_and(|x| x != c) {
                return Err(bad(format!("part {name}'s knowledge base differs from the other shards' (aspects, classes {c:?})")).into());
            }
            counts = Some(c);
            for (i, line) in s.lines(&name)?.into_iter().enumerate() {
                let r: TrialRecord = serde_json::from_str(&line).map_err(|e| {
                    Error::bad_file(
                        s.dir.join(format!("{name}.jsonl")),
                        format!("line {}: {e}", i + 1),
                    )
                })?;
                records.push(r);
                text.push_str(&line);
                text.push('\n');
            }
        }
        let (aspects, classes) = counts.context("no shard")?;
        if records
            .iter()
            .enumerate()
            .any(|(t, r)| r.trial != t || r.knowledge != k)
        {
            return Err(Error::bad_file(
                &record_path,
                format!(
                    "the shards' {name} trials are not 0..{} in order",
                    settings.trials
                ),
            )
            .into());
        }
        totals.push(trials::totals_of(k, aspects, classes, &records));
        all_lines.push(text);
    }
    table_iv_outputs(&settings, &totals, all_lines, Some(out))
}

/// Prints Table IV and, with `out`, writes table-iv.md, table-iv.json and
/// each column's trials (`lines`, in [`TABLE_IV_COLUMNS`] order).
fn table_iv_outputs(
    s: &TableIvSettings,
    totals: &[TrialTotals],
    lines: Vec<String>,
    out: Option<&Path>,
) -> anyhow::Result<()> {
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    if let Some(out) = out {
        for ((kind, k), text) in TABLE_IV_COLUMNS.iter().zip(lines) {
            files.push((
                out.join(format!("{}.jsonl", trials_name(*kind, *k))),
                text.into_bytes(),
            ));
        }
    }
    let rows = trials::table_iv([&totals[0], &totals[1], &totals[2], &totals[3]]);
    // Percentages with one decimal in every cell (92.0 beside 96.3, not
    // 92 beside 96.333); counts as integers; averages with three decimals.
    let fmt = |percent: bool, x: f64| {
        if percent {
            format!("{x:.1}")
        } else if x.fract() == 0.0 {
            format!("{x:.0}")
        } else {
            format!("{x:.3}")
        }
    };
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let percent = r.name.ends_with("(%)");
            let mut v = vec![r.name.clone()];
            for k in 0..4 {
                v.push(fmt(percent, r.ours[k]));
                v.push(
                    r.paper[k]
                        .map(|x| fmt(percent, x))
                        .unwrap_or_else(|| "-".into()),
                );
            }
            v
        })
        .collect();
    let md = format!(
        "Table IV: trials {} seed {}, {} steps, {} images, noise {}, build seed {}\n\n{}",
        s.trials,
        s.seed,
        s.steps,
        s.size,
        s.noise,
        s.build_seed,
        markdown(
            &[
                "",
                "MB II raw",
                "(paper)",
                "MB II AAG",
                "(paper)",
                "MB I raw",
                "(paper)",
                "MB I AAG",
                "(paper)",
            ],
            &body,
        )
    );
    print!("{md}");
    if let Some(out) = out {
        let j = json!({
            "trials": s.trials,
            "seed": s.seed,
            "builtin": {
                "steps": s.steps,
                "size": s.size,
                "noise": s.noise,
                "build_seed": s.build_seed,
            },
            "config": s.config,
            "columns": ["MB II raw", "MB II AAG", "MB I raw", "MB I AAG"],
            "totals": totals,
            "rows": rows,
        });
        files.push((out.join("table-iv.md"), md.into_bytes()));
        files.push((
            out.join("table-iv.json"),
            serde_json::to_string_pretty(&j)
                .context("serialising Table IV")?
                .into_bytes(),
        ));
        io::write_folder_atomic(out, &files)?;
    }
    Ok(())
}
