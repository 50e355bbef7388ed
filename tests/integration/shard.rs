//! Sharded runs (`--shard I/N`, `aag merge`): four shards of a reduced
//! `aag tables` and of a reduced `aag recognize --table-iv`, run under GNU
//! parallel, merge into outputs byte-identical to the unsharded run; bad
//! shard specifications and bad merges are refused, nothing written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::helpers::{aag, fails_with};

/// Every file under `dir` (relative path → bytes).
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Asserts that two output folders hold the same files, byte for byte.
fn assert_same_tree(a: &Path, b: &Path) {
    let (ta, tb) = (tree(a), tree(b));
    assert_eq!(
        ta.keys().collect::<Vec<_>>(),
        tb.keys().collect::<Vec<_>>(),
        "file lists differ"
    );
    for (name, bytes) in &ta {
        assert!(bytes == &tb[name], "{name} differs");
    }
}

/// `aag merge SHARDS --out TMP/merged` succeeds, prints `title`, and gives
/// the files of the unsharded run `full`, byte for byte; returns the merge.
fn merge_matches(shards: &[PathBuf], full: &Path, tmp: &Path, title: &str) -> PathBuf {
    let merged = tmp.join("merged");
    aag()
        .arg("merge")
        .args(shards)
        .args(["-q", "--out"])
        .arg(&merged)
        .assert()
        .success()
        .stdout(predicates::str::contains(title));
    assert_same_tree(full, &merged);
    merged
}

/// Runs `aag ARGS --out DIR/s{I} --shard I/4` for I = 1..4 under GNU
/// parallel (two jobs at once) and returns the shard folders.
fn parallel_shards(dir: &Path, args: &[&str]) -> Vec<PathBuf> {
    let bin = assert_cmd::cargo::cargo_bin("aag");
    let status = std::process::Command::new("parallel")
        .args(["--halt", "now,fail=1", "-j", "2"])
        .arg(&bin)
        .args(args)
        .arg("--out")
        .arg(dir.join("s{}"))
        .args([
            "--shard",
            "{}/4",
            "--threads",
            "1",
            "-q",
            ":::",
            "1",
            "2",
            "3",
            "4",
        ])
        .status()
        .expect("GNU parallel (Debian package `parallel`) is installed");
    assert!(status.success(), "a shard failed under parallel");
    (1..=4).map(|i| dir.join(format!("s{i}"))).collect()
}

/// A reduced `aag tables`: 3 + 2 data sets (so some shards hold none of a
/// model base), 10 steps of 64×48, with the 3-DOF part.
const TABLES: [&str; 15] = [
    "tables",
    "--datasets-i",
    "3",
    "--datasets-ii",
    "2",
    "--steps",
    "10",
    "--size",
    "64x48",
    "--tuning-datasets",
    "1",
    "--frequency",
    "3",
    "--seed",
    "5",
];

#[test]
fn four_tables_shards_under_parallel_merge_to_the_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    aag()
        .args(TABLES)
        .args(["--no-report", "-q", "--out"])
        .arg(&full)
        .assert()
        .success();
    let mut shards = parallel_shards(tmp.path(), &[&TABLES[..], &["--no-report"]].concat());
    // Each shard holds only its slice: shard 1 of 4 has no data set of
    // Model Base II (2 data sets: slices 0..0, 0..1, 1..1, 1..2).
    let rec: serde_json::Value =
        serde_json::from_slice(&std::fs::read(shards[0].join("shard.json")).unwrap()).unwrap();
    assert_eq!(rec["format"], "aag-shard/1");
    assert_eq!(rec["parts"][1]["end"], 0);
    assert!(!shards[0].join("table1.json").exists());
    // Any order of the folders.
    shards.reverse();
    let merged = merge_matches(&shards, &full, tmp.path(), "Table III");
    assert!(merged.join("table1.json").is_file() && merged.join("mb1").is_dir());

    // Bad merges: nothing written.
    let out = tmp.path().join("bad");
    let merge = |dirs: &[&Path]| {
        let mut c = aag();
        c.arg("merge").args(dirs).arg("--out").arg(&out).arg("-q");
        c
    };
    let s: Vec<&Path> = (1..=4)
        .map(|i| tmp.path().join(format!("s{i}")))
        .map(|p| &*Box::leak(p.into_boxed_path()))
        .collect();
    fails_with(&mut merge(&[s[0], s[1], s[3]]), &["shard 3 of 4 missing"]);
    fails_with(
        &mut merge(&[s[0], s[1], s[1], s[2], s[3]]),
        &["overlaps", "2/4"],
    );
    fails_with(&mut merge(&[s[0], &full]), &["not a shard folder"]);
    // A shard of another run (another seed) cannot join.
    let other = tmp.path().join("other");
    aag()
        .args(TABLES)
        .args([
            "--tuning-seed",
            "7",
            "--no-report",
            "--shard",
            "3/4",
            "-q",
            "--out",
        ])
        .arg(&other)
        .assert()
        .success();
    fails_with(
        &mut merge(&[s[0], s[1], &other, s[3]]),
        &["other settings", "tuning_seed"],
    );
    // A truncated part file.
    let cut = tmp.path().join("cut");
    std::fs::create_dir(&cut).unwrap();
    for f in ["shard.json", "mb1.jsonl", "mb2.jsonl", ".aag-output"] {
        if s[3].join(f).exists() {
            std::fs::copy(s[3].join(f), cut.join(f)).unwrap();
        }
    }
    std::fs::write(cut.join("mb1.jsonl"), "").unwrap();
    fails_with(
        &mut merge(&[s[0], s[1], s[2], &cut]),
        &["mb1.jsonl", "lines"],
    );
    assert!(!out.exists(), "a refused merge wrote {}", out.display());
}

#[test]
fn bad_shard_specifications_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    for bad in ["0/4", "5/4", "1/0", "2", "a/b"] {
        fails_with(
            aag()
                .args(TABLES)
                .args(["--shard", bad, "-q", "--out"])
                .arg(&out),
            &["--shard"],
        );
        fails_with(
            aag()
                .args(["recognize", "--table-iv", "--shard", bad, "-q", "--out"])
                .arg(&out),
            &["--shard"],
        );
    }
    // --shard needs --table-iv; --calibrate cannot be sharded.
    fails_with(
        aag()
            .args([
                "recognize",
                "--model-base",
                "builtin:polyhedra",
                "--shard",
                "1/2",
                "--out",
            ])
            .arg(&out),
        &["--table-iv"],
    );
    fails_with(
        aag()
            .args(["tables", "--calibrate", "--shard", "1/2", "--out"])
            .arg(&out),
        &["--calibrate"],
    );
    assert!(!out.exists());
}

#[test]
fn four_table_iv_shards_under_parallel_merge_to_the_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "recognize",
        "--table-iv",
        "--trials",
        "6",
        "--steps",
        "16",
        "--size",
        "64x48",
        "--supersample",
        "1",
        "--noise",
        "low",
        "--seed",
        "3",
    ];
    let full = tmp.path().join("full");
    aag()
        .args(args)
        .args(["-q", "--out"])
        .arg(&full)
        .assert()
        .success();
    let shards = parallel_shards(tmp.path(), &args);
    let merged = merge_matches(&shards, &full, tmp.path(), "Table IV");
    let lines = std::fs::read_to_string(merged.join("trials-polyhedra-aag.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 6);
    // A Table IV shard does not merge with a tables shard.
    let t = tmp.path().join("t");
    aag()
        .args(TABLES)
        .args([
            "--no-report",
            "--skip",
            "i,ii,iii",
            "--shard",
            "2/4",
            "-q",
            "--out",
        ])
        .arg(&t)
        .assert()
        .success();
    fails_with(
        aag()
            .arg("merge")
            .args([&shards[0], &t, &shards[2], &shards[3]])
            .arg("--out")
            .arg(tmp.path().join("bad")),
        &["tables", "different runs"],
    );
}

/// scripts/slurm-tables.sh under a stand-in `sbatch` that runs each array
/// task (and then the dependent merge) at once, as Slurm would on the
/// nodes: the merged folder equals the unsharded run's.
#[test]
fn slurm_script_submits_the_shards_and_a_dependent_merge() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = tmp.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let log = tmp.path().join("sbatch.log");
    // The stand-in: records its arguments, applies --export, runs the
    // script once per array index (or once), prints a job id.
    let fake = format!(
        r#"#!/usr/bin/env bash
set -euo pipefail
echo "$*" >> '{log}'
array='' ; exports=''
while [ $# -gt 0 ]; do
  case "$1" in
    --array) array=$2; shift 2 ;;
    --export) exports=$2; shift 2 ;;
    --parsable) shift ;;
    --*) shift 2 ;;
    *) break ;;
  esac
done
IFS=, read -ra kv <<< "$exports"
for e in "${{kv[@]}}"; do [ "$e" = ALL ] || export "$e"; done
if [ -n "$array" ]; then
  for i in $(seq "${{array%-*}}" "${{array#*-}}"); do SLURM_ARRAY_TASK_ID=$i bash "$@" >/dev/null; done
else
  bash "$@" >/dev/null
fi
echo 4242
"#,
        log = log.display()
    );
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, fake).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
    let args = [
        "--datasets-i",
        "2",
        "--datasets-ii",
        "1",
        "--steps",
        "8",
        "--size",
        "64x48",
        "--tuning-datasets",
        "1",
        "--skip",
        "iii",
        "--no-report",
    ];
    let full = tmp.path().join("full");
    aag()
        .arg("tables")
        .args(args)
        .args(["-q", "--out"])
        .arg(&full)
        .assert()
        .success();
    let out = tmp.path().join("slurm");
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-tables.sh");
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let status = std::process::Command::new("bash")
        .arg(&script)
        .arg("3")
        .arg(&out)
        .args(args)
        .env("PATH", path)
        .env("AAG", assert_cmd::cargo::cargo_bin("aag"))
        .env("CPUS", "1")
        .status()
        .unwrap();
    assert!(status.success());
    assert_same_tree(&full, &out);
    let calls = std::fs::read_to_string(&log).unwrap();
    assert!(calls.contains("--array 1-3"), "{calls}");
    assert!(calls.contains("--dependency afterok:4242"), "{calls}");
}
