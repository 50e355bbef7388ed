//! `aag merge`: combines the shards of a sharded run (`aag tables --shard
//! I/N`, `aag recognize --table-iv --shard I/N`) into the outputs of the
//! unsharded run, byte for byte.
//!
//! # The shard format (`aag-shard/1`)
//!
//! A shard's output folder holds `shard.json` and one JSON-lines file per
//! part. `shard.json` is
//!
//! ```json
//! {"format": "aag-shard/1", "command": "tables" | "table-iv",
//!  "shard": {"index": I, "count": N},
//!  "settings": { every option of the run except --out and --shard },
//!  "parts": [{"name": "mb1", "items": 100, "start": 0, "end": 25,
//!             "file": "mb1.jsonl", "aspects": null, "classes": null}]}
//! ```
//!
//! A part is one list of items that the run splits by global index (the
//! data sets of a model base; the trials of one model base and knowledge
//! kind): this shard computed items `start..end` of `items`
//! ([`Shard::range`]), one line of `file` per item, in order. `aag tables`
//! writes a data set's raw aspect data (its objects, with truth) per line;
//! `aag recognize --table-iv` one trial record per line (the lines of
//! `trials-<base>-<kind>.jsonl`), with the knowledge base's aspect and
//! class counts. What all data sets share (baseline and builder tuning,
//! Table III, reports) is computed by the merge, once.
//!
//! The merge checks before writing anything: every folder a shard record
//! of this format, one command and identical settings, one N, each shard
//! 1..=N exactly once, each part's slice the one its I/N gives.

use std::path::{Path, PathBuf};

use aag::experiment::shard::Shard;
use aag::{io, Error};
use serde::{Deserialize, Serialize};

use super::GlobalArgs;

/// The shard format's name and version.
pub const SHARD_FORMAT: &str = "aag-shard/1";
/// The shard record's file name in a shard folder.
pub const SHARD_RECORD: &str = "shard.json";

/// The clap value parser of `--shard I/N`.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| match e {
        Error::Config { reason, .. } => reason,
        other => other.to_string(),
    })
}

/// A shard folder's `shard.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardRecord {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// The sharded command: `tables` or `table-iv`.
    pub command: String,
    /// Which shard.
    pub shard: Shard,
    /// The run's settings (identical in every shard of one run).
    pub settings: serde_json::Value,
    /// The split lists.
    pub parts: Vec<PartRecord>,
}

/// One split list of a shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartRecord {
    /// The list's name, e.g. `mb1` or `polyhedra-aag`.
    pub name: String,
    /// Items in the whole run.
    pub items: usize,
    /// First item of this shard.
    pub start: usize,
    /// One past its last.
    pub end: usize,
    /// The JSON-lines file (one item a line) in the shard folder.
    pub file: String,
    /// Aspects of the knowledge base (table-iv).
    pub aspects: Option<usize>,
    /// Classes of the knowledge base (table-iv).
    pub classes: Option<usize>,
}

impl PartRecord {
    /// The part `name` of shard `shard` over `items` items, its lines in
    /// `<name>.jsonl`.
    pub fn new(name: &str, shard: Shard, items: usize) -> Self {
        let r = shard.range(items);
        PartRecord {
            name: name.to_string(),
            items,
            start: r.start,
            end: r.end,
            file: format!("{name}.jsonl"),
            aspects: None,
            classes: None,
        }
    }
}

/// The shard folder's files: `shard.json` and each part's lines.
pub fn shard_files(
    out: &Path,
    command: &str,
    shard: Shard,
    settings: serde_json::Value,
    parts: Vec<(PartRecord, String)>,
) -> anyhow::Result<Vec<(PathBuf, Vec<u8>)>> {
    let record = ShardRecord {
        format: SHARD_FORMAT.into(),
        command: command.into(),
        shard,
        settings,
        parts: parts.iter().map(|(p, _)| p.clone()).collect(),
    };
    let mut files = vec![(out.join(SHARD_RECORD), serde_json::to_vec_pretty(&record)?)];
    for (p, lines) in parts {
        files.push((out.join(&p.file), lines.into_bytes()));
    }
    Ok(files)
}

/// A checked shard folder.
#[derive(Debug, Clone)]
pub struct LoadedShard {
    /// Its folder.
    pub dir: PathBuf,
    /// Its record.
    pub record: ShardRecord,
}

impl LoadedShard {
    /// The lines of part `name`, checked to be `end − start` JSON lines.
    pub fn lines(&self, name: &str) -> Result<Vec<String>, Error> {
        let part = self
            .record
            .parts
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| {
                Error::bad_file(self.dir.join(SHARD_RECORD), format!("has no part `{name}`"))
            })?;
        let path = self.dir.join(&part.file);
        let text = io::read_text(&path)?;
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        if lines.len() != part.end - part.start {
            return Err(Error::bad_file(
                &path,
                format!(
                    "has {} lines but shard {} holds items {}..{} ({} lines): the file is truncated or from another run",
                    lines.len(),
                    self.record.shard,
                    part.start,
                    part.end,
                    part.end - part.start
                ),
            ));
        }
        Ok(lines)
    }
}

/// The first key at which two settings differ, for the error message.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value) -> String {
    match (a.as_object(), b.as_object()) {
        (Some(x), Some(y)) => {
            for (k, v) in x {
                if y.get(k) != Some(v) {
                    return format!(
                        "{k}: {v} against {}",
                        y.get(k).unwrap_or(&serde_json::Value::Null)
                    );
                }
            }
            y.keys()
                .find(|k| !x.contains_key(*k))
                .map_or_else(|| "?".into(), |k| format!("{k} only in one"))
        }
        _ => "the settings' shape".into(),
    }
}

/// Reads and checks the shard folders: one format, command, settings and
/// N; every shard 1..=N exactly once; each part's slice the one its shard
/// gives. Returns them in shard order.
pub fn load_shards(dirs: &[PathBuf]) -> Result<Vec<LoadedShard>, Error> {
    let mut shards: Vec<LoadedShard> = Vec::new();
    for dir in dirs {
        let path = dir.join(SHARD_RECORD);
        if !path.is_file() {
            return Err(Error::bad_file(
                dir,
                format!("is not a shard folder (no {SHARD_RECORD}; write one with --shard I/N)"),
            ));
        }
        let text = io::read_text(&path)?;
        let format = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(str::to_string));
        if format.as_deref() != Some(SHARD_FORMAT) {
            return Err(Error::bad_file(
                &path,
                format!(
                    "format {}, but this aag merges {SHARD_FORMAT}",
                    format.as_deref().unwrap_or("(none)")
                ),
            ));
        }
        let record: ShardRecord = serde_json::from_str(&text)
            .map_err(|e| Error::bad_file(&path, format!("not a valid shard record: {e}")))?;
        Shard::new(record.shard.index, record.shard.count)
            .map_err(|e| Error::bad_file(&path, e.to_string()))?;
        for p in &record.parts {
            let want = record.shard.range(p.items);
            if (p.start, p.end) != (want.start, want.end) || p.file.contains('/') {
                return Err(Error::bad_file(
                    &path,
                    format!(
                        "part {} holds items {}..{}, but shard {} of {} items is {}..{}",
                        p.name, p.start, p.end, record.shard, p.items, want.start, want.end
                    ),
                ));
            }
        }
        if let Some(first) = shards.first() {
            let (f, r) = (&first.record, &record);
            let differs = |what: String| {
                Error::bad_file(
                    &path,
                    format!(
                        "{what}, unlike {}: shards of different runs cannot be merged",
                        first.dir.display()
                    ),
                )
            };
            if r.command != f.command {
                return Err(differs(format!("is a shard of `{}`", r.command)));
            }
            if r.settings != f.settings {
                return Err(differs(format!(
                    "has other settings ({})",
                    first_difference(&r.settings, &f.settings)
                )));
            }
            if r.shard.count != f.shard.count {
                return Err(differs(format!("is one of {} shards", r.shard.count)));
            }
            let names = |x: &ShardRecord| -> Vec<(String, usize)> {
                x.parts.iter().map(|p| (p.name.clone(), p.items)).collect()
            };
            if names(r) != names(f) {
                return Err(differs("has other parts".into()));
            }
            if let Some(other) = shards
                .iter()
                .find(|s| s.record.shard.index == r.shard.index)
            {
                return Err(Error::bad_file(
                    dir,
                    format!(
                        "overlaps {}: both are shard {}",
                        other.dir.display(),
                        r.shard
                    ),
                ));
            }
        }
        shards.push(LoadedShard {
            dir: dir.clone(),
            record,
        });
    }
    let n = shards.first().map_or(0, |s| s.record.shard.count);
    let missing: Vec<String> = (1..=n)
        .filter(|i| !shards.iter().any(|s| s.record.shard.index == *i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::Config {
            name: "SHARD_DIR",
            reason: format!(
                "shard{} {} of {n} missing: give every shard's folder",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", ")
            ),
        });
    }
    shards.sort_by_key(|s| s.record.shard.index);
    Ok(shards)
}

/// Merge the shards of a sharded run into the unsharded run's outputs.
///
/// Reads each SHARD_DIR's shard.json (format aag-shard/1), checks that
/// they are shards 1..N of one run with one set of settings, computes
/// what the data sets share once (tuning, Table III, reports) and writes
/// OUT exactly as the unsharded run would have.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  parallel aag tables --out s/{}-4 --shard {}/4 --datasets-i 8 ::: 1 2 3 4\n  aag merge s/1-4 s/2-4 s/3-4 s/4-4 --out out/tables\n  aag merge s/*-4 --out out/tables"
)]
pub struct MergeArgs {
    /// The shard folders (each written with --shard I/N), any order.
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
    /// Output folder (as the unsharded run's --out).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `aag merge`.
pub fn run(args: MergeArgs, global: &GlobalArgs) -> anyhow::Result<()> {
    io::check_output_folder(&args.out, &args.shards)?;
    let shards = load_shards(&args.shards)?;
    let first = &shards[0].record;
    match first.command.as_str() {
        "tables" => super::tables::merge(&first.settings, &shards, &args.out, global),
        "table-iv" => super::recognize::merge_table_iv(&first.settings, &shards, &args.out, global),
        other => Err(Error::bad_file(
            shards[0].dir.join(SHARD_RECORD),
            format!("command `{other}` cannot be merged (tables or table-iv)"),
        )
        .into()),
    }
}
