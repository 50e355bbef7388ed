//! Issue #17: no panic, hang or half-written result on any input; exit 2
//! for the user's input or environment, with the flag or file named.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use rand::{Rng, SeedableRng};

use crate::helpers::{aag, object, seq};

/// Runs `cmd` and asserts the refusal chain: exit code 2, no panic, a
/// standard error that names each of `names`, and none of `absent`
/// created. Returns standard error.
fn refused(cmd: &mut assert_cmd::Command, names: &[&str], absent: &[&Path]) -> String {
    let out = cmd.output().expect("run aag");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in names {
        assert!(err.contains(n), "stderr does not name `{n}`: {err}");
    }
    for p in absent {
        assert!(
            std::fs::symlink_metadata(p).is_err(),
            "{} was written",
            p.display()
        );
    }
    err
}

fn write_labels(dir: &Path, name: &str, sites: &[u32]) -> PathBuf {
    let p = dir.join(format!("{}.json", name.replace('/', "-")));
    std::fs::write(&p, object(name, sites).to_json()).unwrap();
    p
}

fn small_labels(dir: &Path) -> PathBuf {
    write_labels(dir, "one", &seq(&[(0, 10), (1, 10), (2, 10)]))
}

/// Every file under `dir` (relative path → bytes).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.insert(
                    p.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    let mut m = BTreeMap::new();
    if dir.exists() {
        walk(dir, dir, &mut m);
    }
    m
}

/// Staging folders left beside an output folder.
fn staging_left(parent: &Path) -> Vec<String> {
    std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".aag-stage-"))
        .collect()
}

/// A tiny grey PNG.
fn png(path: &Path, shade: u8) {
    image::GrayImage::from_pixel(32, 32, image::Luma([shade]))
        .save(path)
        .unwrap();
}

fn image_folder(dir: &Path, n: usize) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    for i in 0..n {
        png(&dir.join(format!("img_{i:03}.png")), 40 * i as u8);
    }
    dir.to_path_buf()
}

fn build(labels: &[&Path], out: &Path, extra: &[&str]) -> std::process::Output {
    let mut c = aag();
    c.arg("-q").arg("build").args(labels).arg("--out").arg(out);
    c.args(extra).output().unwrap()
}

// Case 1: an AAG document with no sites.
#[test]
fn inspect_of_an_aag_without_sites_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert!(build(&[&small_labels(dir.path())], &out, &["--no-report"])
        .status
        .success());
    let doc = out.join("one.aag.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&doc).unwrap()).unwrap();
    v["labels"] = serde_json::json!([]);
    let empty = dir.path().join("empty.aag.json");
    std::fs::write(&empty, v.to_string()).unwrap();
    refused(
        aag().arg("inspect").arg(&empty),
        &["empty.aag.json", "labels"],
        &[],
    );
}

// Cases 3, 4, 5: unbounded counts.
#[test]
fn width_sample_and_threads_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let labels = small_labels(dir.path());
    let out = dir.path().join("out");
    for w in ["100000000000", "1e9", "1000000000", "-5", "9"] {
        refused(
            aag().arg("inspect").arg(&labels).args(["--width", w]),
            &["--width", "10..=1000"],
            &[],
        );
    }
    let run = dir.path().join("run");
    refused(
        aag().arg("report").arg(&run).args(["--sample", "1000000"]),
        &["--sample", "1..=100"],
        &[&run],
    );
    for t in ["100000", "0", "-1"] {
        refused(
            aag()
                .args(["--threads", t, "build"])
                .arg(&labels)
                .arg("--out")
                .arg(&out),
            &["--threads", "1..=256"],
            &[&out],
        );
    }
}

// Case 7 and the exit-code cases: inputs that are not regular files.
#[test]
fn devices_folders_fifos_and_links_are_refused_as_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for dev in ["/dev/zero", "/dev/null"] {
        if Path::new(dev).exists() {
            refused(
                aag().arg("build").arg(dev).arg("--out").arg(&out),
                &[dev, "not a regular file"],
                &[&out],
            );
            refused(
                aag().arg("inspect").arg(dev),
                &[dev, "not a regular file"],
                &[],
            );
        }
    }
    let folder = dir.path().join("folder.json");
    std::fs::create_dir(&folder).unwrap();
    refused(
        aag().arg("build").arg(&folder).arg("--out").arg(&out),
        &["folder.json", "is a folder"],
        &[&out],
    );
    let fifo = dir.path().join("fifo.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        refused(
            aag().arg("build").arg(&fifo).arg("--out").arg(&out),
            &["fifo.json", "not a regular file"],
            &[&out],
        );
    }
    let (a, b) = (
        dir.path().join("loop_a.json"),
        dir.path().join("loop_b.json"),
    );
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    refused(
        aag().arg("build").arg(&a).arg("--out").arg(&out),
        &["loop_a.json"],
        &[&out],
    );
    let dangling = dir.path().join("gone.json");
    std::os::unix::fs::symlink(dir.path().join("nowhere.json"), &dangling).unwrap();
    refused(
        aag().arg("inspect").arg(&dangling),
        &["gone.json", "dangling symbolic link"],
        &[],
    );
}

#[test]
fn a_utf8_byte_order_mark_is_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bom.json");
    let mut bytes = b"\xEF\xBB\xBF".to_vec();
    bytes.extend(
        object("bom", &seq(&[(0, 10), (1, 10)]))
            .to_json()
            .as_bytes(),
    );
    std::fs::write(&p, bytes).unwrap();
    let out = dir.path().join("out");
    let o = build(&[&p], &out, &["--no-report"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("bom.aag.json").is_file());
}

#[test]
fn repeated_feature_names_are_refused_by_build() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hhc.json");
    std::fs::write(
        &p,
        r#"{"object":"x","features":["h","h","c"],"topology":{"kind":"circle","sites":2},"sites":[[1,1,0],[1,1,0]]}"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    refused(
        aag().arg("build").arg(&p).arg("--out").arg(&out),
        &["hhc.json", "features[1]", "`h` is listed twice"],
        &[&out],
    );
}

// Case 8: an output that is an input.
#[test]
fn extract_refuses_to_overwrite_an_input_image() {
    let dir = tempfile::tempdir().unwrap();
    let d = image_folder(&dir.path().join("obj"), 3);
    let target = d.join("img_000.png");
    let before = std::fs::read(&target).unwrap();
    refused(
        aag().arg("extract").arg(&d).arg("--out").arg(&target),
        &["img_000.png", "is one of the inputs"],
        &[],
    );
    assert_eq!(std::fs::read(&target).unwrap(), before);
}

#[test]
fn an_output_folder_holding_an_input_or_foreign_files_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let inside = small_labels(&out);
    refused(
        aag().arg("build").arg(&inside).arg("--out").arg(&out),
        &["out", "not written by aag"],
        &[],
    );
    // Even in a folder aag wrote, an input inside it is refused.
    let run = dir.path().join("run");
    assert!(build(&[&inside], &run, &["--no-report"]).status.success());
    let copy = run.join("one.json");
    std::fs::copy(&inside, &copy).unwrap();
    refused(
        aag().arg("build").arg(&copy).arg("--out").arg(&run),
        &["one.json", "is inside the output folder"],
        &[],
    );
    assert!(inside.is_file() && copy.is_file());
}

#[test]
fn an_output_path_through_a_file_is_refused_with_its_name() {
    let dir = tempfile::tempdir().unwrap();
    let labels = small_labels(dir.path());
    let file = dir.path().join("plain.txt");
    std::fs::write(&file, "x").unwrap();
    refused(
        aag().arg("build").arg(&labels).arg("--out").arg(&file),
        &["plain.txt", "not a folder"],
        &[],
    );
    let below = file.join("sub");
    refused(
        aag().arg("build").arg(&labels).arg("--out").arg(&below),
        &["plain.txt is a file"],
        &[],
    );
    refused(
        aag()
            .arg("extract")
            .arg(image_folder(&dir.path().join("obj"), 2))
            .arg("--out")
            .arg(file.join("x.json")),
        &["plain.txt is a file"],
        &[],
    );
}

// Case 9: a truncated model-base manifest.
#[test]
fn a_truncated_model_base_manifest_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mb = dir.path().join("mb");
    image_folder(&mb.join("a"), 3);
    image_folder(&mb.join("b"), 3);
    std::fs::write(
        mb.join("manifest.json"),
        r#"{"generator": "aag synth", "featu"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    refused(
        aag().arg("run").arg(&mb).arg("--out").arg(&out),
        &["manifest.json", "not a model-base manifest"],
        &[&out],
    );
}

// Case 10: duplicate manifest entries and dangling links.
#[test]
fn duplicate_manifest_entries_and_dangling_links_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let d = image_folder(&dir.path().join("obj"), 3);
    let m = dir.path().join("list.txt");
    std::fs::write(&m, "img_000.png\nimg_001.png\nimg_000.png\n").unwrap();
    let out = dir.path().join("o.json");
    refused(
        aag()
            .arg("extract")
            .arg(&d)
            .arg("--manifest")
            .arg(&m)
            .arg("--out")
            .arg(&out),
        &["list.txt", "`img_000.png` is listed twice"],
        &[&out],
    );
    std::os::unix::fs::symlink(d.join("missing.png"), d.join("img_003.png")).unwrap();
    refused(
        aag().arg("extract").arg(&d).arg("--out").arg(&out),
        &["img_003.png", "dangling symbolic link"],
        &[&out],
    );
    let o = aag()
        .arg("extract")
        .arg(&d)
        .args(["--skip-unreadable", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("img_003.png"));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(
        v["sites"].as_array().unwrap().len(),
        4,
        "the link is a site"
    );
    assert!(v["sites"][3].is_null());
}

// Case 11: non-finite and out-of-range floats, named by their flag at
// parse time.
#[test]
fn bad_float_values_are_named_by_their_flag() {
    let dir = tempfile::tempdir().unwrap();
    let labels = small_labels(dir.path());
    let out = dir.path().join("out");
    for (flag, v) in [
        ("--tau", "NaN"),
        ("--nu", "inf"),
        ("--mu", "1e308"),
        ("--sigma", "-1"),
        ("--t1", "-0.5"),
        ("--t1", "1"),
        ("--t2", "nan"),
        ("--theta-min", "-3"),
    ] {
        refused(
            aag()
                .arg("build")
                .arg(&labels)
                .arg("--out")
                .arg(&out)
                .args([flag, v]),
            &[flag, "must be"],
            &[&out],
        );
    }
    refused(
        aag()
            .args([
                "sphere",
                "builtin:cube",
                "--frequency",
                "2",
                "--noise",
                "5,5",
                "--out",
            ])
            .arg(&out),
        &["--noise", "5 is given twice"],
        &[&out],
    );
    refused(
        aag()
            .args(["sphere", "builtin:cube", "--noise", "-5,10", "--out"])
            .arg(&out),
        &["--noise", "[0, 100]"],
        &[&out],
    );
    refused(
        aag()
            .args(["tables", "--size", "-40x30", "--out"])
            .arg(&out),
        &["--size", "WIDTHxHEIGHT"],
        &[&out],
    );
    // Also `redesign`'s case: Ω_min is bounded at parse time by its own flag.
    refused(
        aag()
            .args(["sphere", "builtin:cube", "--omega-min", "0", "--out"])
            .arg(&out),
        &["--omega-min"],
        &[&out],
    );
}

// Case 12: object names that collide after cleaning, or are too long.
#[test]
fn colliding_or_overlong_object_names_are_refused_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_labels(dir.path(), "a/b", &seq(&[(0, 10), (1, 10)]));
    let b = write_labels(dir.path(), "a_b", &seq(&[(0, 10), (1, 10)]));
    let out = dir.path().join("out");
    refused(
        aag().arg("build").arg(&a).arg(&b).arg("--out").arg(&out),
        &["`a/b`", "`a_b`", "rename one"],
        &[&out],
    );
    let long = "n".repeat(300);
    let l = dir.path().join("long.json");
    std::fs::write(&l, object(&long, &seq(&[(0, 10), (1, 10)])).to_json()).unwrap();
    let err = refused(
        aag().arg("build").arg(&l).arg("--out").arg(&out),
        &["object name is 300 bytes long"],
        &[&out],
    );
    assert!(!err.contains(".tmp"), "{err}");
    assert!(staging_left(dir.path()).is_empty());
}

// Case 13: stale outputs of an earlier run.
#[test]
fn a_rerun_into_the_same_folder_leaves_no_stale_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_labels(dir.path(), "alpha", &seq(&[(0, 10), (1, 10)]));
    let b = write_labels(dir.path(), "beta", &seq(&[(0, 10), (1, 10)]));
    let c = write_labels(dir.path(), "gamma", &seq(&[(0, 10), (1, 10)]));
    let out = dir.path().join("out");
    assert!(build(&[&a, &b], &out, &[]).status.success());
    assert!(out.join("beta.aag.json").is_file());
    assert!(build(&[&c], &out, &[]).status.success());
    let names: Vec<String> = snapshot(&out)
        .keys()
        .filter(|p| p.to_string_lossy().ends_with(".aag.json"))
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["gamma.aag.json"]);
    assert!(staging_left(dir.path()).is_empty());
    // And `aag report` redraws the report folder in place.
    let o = aag().arg("-q").arg("report").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("report/index.html").is_file());
}

#[test]
fn a_killed_synth_staging_folder_is_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("synth");
    let stale = out.join(".aag-synth-tmp-999999999");
    std::fs::create_dir_all(stale.join("plane_2")).unwrap();
    std::fs::write(stale.join("plane_2/img_000.png"), b"half").unwrap();
    let o = aag()
        .args([
            "-q",
            "synth",
            "aircraft",
            "--no-images",
            "--steps",
            "8",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!stale.exists());
    assert!(out.join("manifest.json").is_file());
}

/// `kill -9` at seeded random moments of a command that writes `out`:
/// after each kill `out` is exactly one of the two complete states.
/// `runs[k % 2]` alternates the two commands; returns the number of kills
/// that landed before the run finished.
fn kill_test(parent: &Path, out: &Path, runs: [Vec<String>; 2], kills: usize, seed: u64) -> usize {
    let bin = assert_cmd::cargo::cargo_bin("aag");
    let run = |args: &[String]| {
        let t = Instant::now();
        let o = std::process::Command::new(&bin)
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        t.elapsed()
    };
    run(&runs[0]);
    let sa = snapshot(out);
    run(&runs[1]);
    let sb = snapshot(out);
    assert!(!sa.is_empty() && sa != sb, "the two runs must differ");
    // The median of three warm runs; the files are written at the end of
    // a run, so most kills aim there.
    let mut times: Vec<f64> = (0..3).map(|k| run(&runs[k % 2]).as_secs_f64()).collect();
    times.sort_by(f64::total_cmp);
    let typical = times[1];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut killed, mut mid_write) = (0, 0);
    for k in 0..kills {
        let mut child = std::process::Command::new(&bin)
            .args(&runs[k % 2])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_secs_f64(
            rng.random_range(0.3..1.05) * typical,
        ));
        if child.try_wait().unwrap().is_none() {
            killed += 1;
        }
        let _ = child.kill(); // SIGKILL
        child.wait().unwrap();
        let now = snapshot(out);
        assert!(
            now == sa || now == sb,
            "after kill {k} the folder is neither complete state ({} files)",
            now.len()
        );
        let pid = format!("-{}", child.id());
        if staging_left(parent).iter().any(|n| n.ends_with(&pid)) {
            mid_write += 1;
        }
    }
    eprintln!(
        "kill test {}: {kills} kills, {killed} before the run ended, {mid_write} of them while staging or swapping the folder",
        out.display()
    );
    // The next complete run removes what the killed runs left.
    run(&runs[0]);
    assert_eq!(snapshot(out), sa);
    assert!(
        staging_left(parent).is_empty(),
        "{:?}",
        staging_left(parent)
    );
    killed
}

#[test]
fn kill_9_during_build_and_tables_leaves_a_complete_folder() {
    let dir = tempfile::tempdir().unwrap();
    let mut labels = Vec::new();
    for i in 0..4u32 {
        let p = write_labels(
            dir.path(),
            &format!("obj{i}"),
            &seq(&[(i, 300), (i + 1, 5), (i, 300), (i + 2, 400)]),
        );
        labels.push(p.to_string_lossy().into_owned());
    }
    let out = dir.path().join("out");
    let o = out.to_string_lossy().into_owned();
    let build_args = |theta: &str| {
        let mut v: Vec<String> = ["-q", "build", "--out", &o, "--theta-min", theta]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(labels.iter().cloned());
        v
    };
    let killed_build = kill_test(dir.path(), &out, [build_args("4"), build_args("6")], 20, 17);

    let tdir = tempfile::tempdir().unwrap();
    let tout = tdir.path().join("tables");
    let t = tout.to_string_lossy().into_owned();
    let tables_args = |seed: &str| -> Vec<String> {
        [
            "-q",
            "tables",
            "--out",
            &t,
            "--datasets-i",
            "1",
            "--datasets-ii",
            "0",
            "--steps",
            "8",
            "--size",
            "64x48",
            "--tuning-datasets",
            "1",
            "--frequency",
            "2",
            "--seed",
            seed,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let killed_tables = kill_test(
        tdir.path(),
        &tout,
        [tables_args("3"), tables_args("4")],
        10,
        18,
    );
    // Most kills must land inside a run, or the test shows nothing.
    assert!(
        killed_build + killed_tables >= 15,
        "only {killed_build} + {killed_tables} kills landed during a run"
    );
}

/// Numeric options of every subcommand, with a command that fails fast
/// (exit 2) after parsing when the value is accepted, so that only the
/// parse-time checks are exercised for the expensive commands.
fn fuzz_command(dir: &Path, case: usize, value: &str) -> assert_cmd::Command {
    let labels = dir.join("one.json");
    let absent = dir.join("absent");
    let blocked = dir.join("one.json").join("out"); // parent is a file
    let mut c = aag();
    c.arg("-q");
    let build_flags = [
        "--theta-min",
        "--theta-p",
        "--n-min",
        "--t1",
        "--t2",
        "--t3",
        "--t4",
        "--rule3-gap",
        "--assoc-min-support",
        "--census-neighbourhood",
        "--tau",
        "--mu",
        "--nu",
        "--sigma",
    ];
    let demo_flags = [
        "--datasets",
        "--level",
        "--objects",
        "--sites",
        "--mode-window",
        "--potts-lambda",
        "--seed",
    ];
    let tables_flags = [
        "--datasets-i",
        "--datasets-ii",
        "--noise-i",
        "--noise-ii",
        "--steps",
        "--size",
        "--shading-variants",
        "--tuning-datasets",
        "--frequency",
        "--calibration-datasets",
        "--calibration-grid",
        "--calibration-refine",
    ];
    let recognize_flags = [
        "--trials",
        "--top",
        "--threshold",
        "--max-views",
        "--depth",
        "--beam",
        "--moves-per-turn",
        "--floor",
        "--aspect-weight",
        "--raw-weight",
    ];
    let synth_flags = [
        "--steps",
        "--size",
        "--elevation",
        "--gaussian",
        "--blur",
        "--light-jitter",
        "--light-direction-jitter",
        "--table-jitter",
        "--jpeg",
        "--supersample",
        "--sheet",
    ];
    let sphere_flags = [
        "--frequency",
        "--noise",
        "--omega-min",
        "--omega-p",
        "--n-min",
    ];
    let n = build_flags.len()
        + demo_flags.len()
        + tables_flags.len()
        + recognize_flags.len()
        + sphere_flags.len()
        + synth_flags.len()
        + 3;
    let mut i = case % n;
    let flag_value = |flag: &str| format!("{flag}={value}");
    if i < build_flags.len() {
        c.arg("build")
            .arg(&labels)
            .arg("--no-report")
            .arg("--out")
            .arg(dir.join("b"));
        c.arg(flag_value(build_flags[i]));
        return c;
    }
    i -= build_flags.len();
    if i < demo_flags.len() {
        c.args(["demo", "--datasets", "1", "--objects", "1", "--sites", "30"]);
        c.arg(flag_value(demo_flags[i]));
        return c;
    }
    i -= demo_flags.len();
    if i < tables_flags.len() {
        c.arg("tables").arg("--out").arg(&blocked);
        c.arg(flag_value(tables_flags[i]));
        return c;
    }
    i -= tables_flags.len();
    if i < recognize_flags.len() {
        c.arg("recognize").arg("--model-base").arg(&absent);
        c.arg(flag_value(recognize_flags[i]));
        return c;
    }
    i -= recognize_flags.len();
    if i < sphere_flags.len() {
        c.arg("sphere").arg(&absent).arg("--out").arg(dir.join("s"));
        c.arg(flag_value(sphere_flags[i]));
        return c;
    }
    i -= sphere_flags.len();
    if i < synth_flags.len() {
        c.args(["synth", "--no-images", "--out"]).arg(&blocked);
        c.arg(flag_value(synth_flags[i]));
        return c;
    }
    i -= synth_flags.len();
    match i {
        0 => c
            .arg("inspect")
            .arg(dir.join("b/one.aag.json"))
            .arg(flag_value("--width")),
        1 => c.arg("report").arg(&absent).arg(flag_value("--sample")),
        _ => c.arg(flag_value("--threads")).arg("inspect").arg(&absent),
    };
    c
}

fn fuzz_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("-0".to_string()),
        Just("1e308".to_string()),
        Just("18446744073709551616".to_string()),
        Just("".to_string()),
        (-1_000_000i64..1_000_000).prop_map(|v| v.to_string()),
        (-1e9f64..1e9).prop_map(|v| v.to_string()),
        (-2.0f64..2.0).prop_map(|v| format!("{v:.3}")),
        (0u32..100).prop_map(|v| format!("{v}x-{v}")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn numeric_options_never_panic_and_exit_0_or_2(case in 0usize..1000, value in fuzz_value()) {
        let dir = tempfile::tempdir().unwrap();
        small_labels(dir.path());
        let o = fuzz_command(dir.path(), case, &value).timeout(Duration::from_secs(60)).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        prop_assert!(!err.contains("panicked"), "{value}: {err}");
        prop_assert!(matches!(o.status.code(), Some(0) | Some(2)), "{value}: {:?} {err}", o.status.code());
    }
}

// The "not atomic" part: a model base missing some of its AAGs (a folder
// written by an older aag, or edited by hand) is refused by recognize.
#[test]
fn recognize_refuses_a_model_base_folder_missing_aags_of_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_labels(dir.path(), "alpha", &seq(&[(0, 10), (1, 10)]));
    let b = write_labels(dir.path(), "beta", &seq(&[(1, 10), (0, 10)]));
    let out = dir.path().join("out");
    assert!(build(&[&a, &b], &out, &["--no-report"]).status.success());
    let complete = aag()
        .args(["recognize", "--trials", "1", "--model-base"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&complete.stderr);
    assert!(!err.contains("summary.json"), "{err}");
    std::fs::remove_file(out.join("beta.aag.json")).unwrap();
    refused(
        aag()
            .args(["recognize", "--trials", "1", "--model-base"])
            .arg(&out),
        &["summary.json", "missing [beta.aag.json]"],
        &[],
    );
}
