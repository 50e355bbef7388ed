//! The command line: build, inspect, demo, and bad input.

use predicates::prelude::*;

use crate::helpers::{aag, fails_with, object, seq};

fn write_labels(dir: &std::path::Path, name: &str, sites: &[u32]) -> std::path::PathBuf {
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, object(name, sites).to_json()).unwrap();
    p
}

#[test]
fn build_writes_one_aag_per_object_and_a_summary_and_inspect_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_labels(
        dir.path(),
        "first",
        &seq(&[(0, 10), (7, 1), (0, 10), (3, 10)]),
    );
    let b = write_labels(dir.path(), "second", &seq(&[(1, 12), (2, 12)]));
    let out = dir.path().join("out");
    aag()
        .args(["build"])
        .arg(&a)
        .arg(&b)
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("S(I)"));
    for f in [
        "first.aag.json",
        "second.aag.json",
        "summary.json",
        "summary.md",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("first.aag.json")).unwrap())
            .unwrap();
    assert_eq!(doc["format"], "aag/2");
    assert_eq!(doc["aspects"].as_array().unwrap().len(), 2);
    assert_eq!(doc["labels"].as_array().unwrap().len(), 31);
    assert_eq!(doc["assoc"]["classes"].as_array().unwrap().len(), 5);
    assert_eq!(doc["census"]["counts"][1], 1, "one Type II site");
    aag()
        .arg("inspect")
        .arg(out.join("first.aag.json"))
        .assert()
        .success()
        .stdout(predicate::str::contains("2 aspects").and(predicate::str::contains("extent   21")));
}

#[test]
fn bad_labels_give_one_line_exit_2_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let good = write_labels(dir.path(), "good", &seq(&[(0, 10)]));
    let cases = [
        (
            r#"{"object":"x","features":["h"],"topology":{"kind":"circle","sites":2},"sites":[[1],[-1]]}"#,
            "sites[1][0]",
        ),
        (
            r#"{"object":"x","features":["h"],"topology":{"kind":"circle","sites":3},"sites":[[1],[1]]}"#,
            "has 2 sites",
        ),
        (
            r#"{"object":"x","features":["h"],"topology":{"kind":"circle","sites":2},"sites":[[1],[1.5]]}"#,
            "non-integer",
        ),
        (
            r#"{"object":"x","features":["h","v"],"topology":{"kind":"circle","sites":1},"sites":[[1]]}"#,
            "expected 2",
        ),
        (
            r#"{"object":"x","features":["h"],"topology":{"kind":"circle","sites":1},"sites":[]}"#,
            "empty",
        ),
        (r#"not json"#, "not valid JSON"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let bad = dir.path().join(format!("bad{k}.json"));
        std::fs::write(&bad, text).unwrap();
        let out = dir.path().join(format!("out{k}"));
        let err = fails_with(
            aag()
                .arg("build")
                .arg(&good)
                .arg(&bad)
                .arg("--out")
                .arg(&out),
            &[],
        );
        assert!(
            err.contains(needle) && err.contains(&format!("bad{k}.json")),
            "case {k}: {err}"
        );
        assert_eq!(
            err.trim().lines().count(),
            1,
            "case {k}: one line, got {err}"
        );
        assert!(!out.exists(), "case {k}: output written");
    }
    // Mixed feature lists across files.
    let other = dir.path().join("other.json");
    let mut o = object("other", &[1, 1]);
    o.features = vec!["r".into()];
    std::fs::write(&other, o.to_json()).unwrap();
    fails_with(
        aag()
            .arg("build")
            .arg(&good)
            .arg(&other)
            .arg("--out")
            .arg(dir.path().join("o")),
        &["feature list"],
    );
    // A missing file and bad parameters.
    fails_with(
        aag()
            .arg("build")
            .arg(dir.path().join("nope.json"))
            .arg("--out")
            .arg(dir.path().join("o")),
        &["nope.json"],
    );
    fails_with(
        aag()
            .arg("build")
            .arg(&good)
            .args(["--theta-min", "3", "--theta-p", "2"])
            .arg("--out")
            .arg(dir.path().join("o")),
        &["--theta-p", "Θp"],
    );
    // A geodesic frequency whose 10·Q²+2 sites overflow: the file and the
    // field named, not a panic; the flag named where Q is a flag.
    let huge = dir.path().join("huge.json");
    std::fs::write(
        &huge,
        r#"{"object":"a","features":["h"],"topology":{"kind":"geodesic","frequency":4294967296},"sites":[[1]]}"#,
    )
    .unwrap();
    fails_with(
        aag()
            .arg("build")
            .arg(&huge)
            .arg("--out")
            .arg(dir.path().join("o")),
        &["huge.json", "topology.frequency", "too large"],
    );
    fails_with(
        aag()
            .args(["sphere", "builtin", "--frequency", "4294967296", "--out"])
            .arg(dir.path().join("o")),
        &["--frequency"],
    );
    assert!(!dir.path().join("o").exists());
}

#[test]
fn inspect_rejects_a_file_that_is_not_an_aag() {
    let dir = tempfile::tempdir().unwrap();
    let f = write_labels(dir.path(), "labels", &[1, 2, 3]);
    fails_with(aag().arg("inspect").arg(&f), &["not an AAG file"]);
}

#[test]
fn demo_prints_table_i_and_writes_its_first_data_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    aag()
        .args([
            "demo",
            "--datasets",
            "2",
            "--objects",
            "3",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success()
        .stdout(
            predicate::str::contains("Table I")
                .and(predicate::str::contains("Site accuracy, AAG"))
                .and(predicate::str::contains("Type V")),
        );
    assert!(out.join("summary.json").is_file());
    assert!(out.join("labels").join("sim_0.json").is_file());
    assert!(out.join("sim_2.aag.json").is_file());
    // The written labels are valid input for `aag build`.
    aag()
        .arg("build")
        .arg(out.join("labels").join("sim_0.json"))
        .arg("--out")
        .arg(dir.path().join("again"))
        .arg("--quiet")
        .assert()
        .success();
}

#[test]
fn demo_is_deterministic() {
    let run = || {
        aag()
            .args(["demo", "--datasets", "3", "--quiet"])
            .output()
            .unwrap()
            .stdout
    };
    let strip = |b: Vec<u8>| {
        String::from_utf8(b)
            .unwrap()
            .lines()
            .skip(1)
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(run()), strip(run()));
}

#[test]
fn build_draws_the_report_and_report_redraws_it() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_labels(
        dir.path(),
        "first",
        &seq(&[(0, 10), (7, 1), (0, 10), (3, 10)]),
    );
    let out = dir.path().join("out");
    aag()
        .arg("build")
        .arg(&a)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success();
    let index = std::fs::read_to_string(out.join("report").join("index.html")).unwrap();
    assert!(index.contains("first"), "the index lists the object");
    let page =
        std::fs::read_to_string(out.join("report").join("objects").join("first.html")).unwrap();
    assert!(
        page.contains("href=\"../../first.aag.json\""),
        "the object page links its AAG file"
    );
    assert!(out
        .join("report")
        .join("objects")
        .join("first")
        .join("gantt.svg")
        .is_file());
    assert!(out.join("report-input.json").is_file());
    // `aag report` redraws the same report from the run folder.
    let again = dir.path().join("again");
    aag()
        .arg("report")
        .arg(&out)
        .arg("--out")
        .arg(&again)
        .arg("--quiet")
        .assert()
        .success();
    assert_eq!(
        std::fs::read(again.join("index.html")).unwrap(),
        index.into_bytes()
    );
    // --no-report skips it.
    let bare = dir.path().join("bare");
    aag()
        .arg("build")
        .arg(&a)
        .arg("--out")
        .arg(&bare)
        .arg("--quiet")
        .arg("--no-report")
        .assert()
        .success();
    assert!(!bare.join("report").exists());
}

/// Closed-set options are clap value enums: an unknown value exits 2 at
/// parse time (nothing is run or written), and the message names the flag
/// and lists the valid values (issue #17: `aag demo --noise foo` was
/// accepted with the default simulated source; issue #13: `--knowledge`'s
/// catch-all silently meant `aag`).
#[test]
fn unknown_closed_set_values_are_refused_with_the_valid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 9] = [
        (
            &["demo", "--noise", "foo", "--out", o],
            &["--noise", "foo", "none, low, medium, high"],
        ),
        (
            &["demo", "--source", "images", "--backend", "foo", "--out", o],
            &["--backend", "foo", "rust, opencv"],
        ),
        (
            &[
                "recognize",
                "--model-base",
                "builtin:aircraft",
                "--knowledge",
                "foo",
            ],
            &["--knowledge", "foo", "aag, raw, both"],
        ),
        (
            &["recognize", "--table-iv", "--noise", "loud", "--out", o],
            &["--noise", "loud", "none, low, medium, high"],
        ),
        (
            &["extract", o, "--backend", "foo", "--out", o],
            &["--backend", "foo", "rust, opencv"],
        ),
        (
            &["run", o, "--backend", "foo", "--out", o],
            &["--backend", "foo", "rust, opencv"],
        ),
        (
            &["synth", "O1", "--noise", "foo", "--out", o],
            &["--noise", "foo", "none, low, medium, high"],
        ),
        (
            &["tables", "--out", o, "--backend", "foo", "--skip", "iv"],
            &["--backend", "foo", "rust, opencv"],
        ),
        (
            &["tables", "--out", o, "--skip", "ii,iv"],
            &["--skip", "iv", "i, ii, iii"],
        ),
    ];
    for (args, needles) in cases {
        fails_with(aag().args(args), needles);
        assert!(!out.exists(), "{args:?} wrote output");
    }
    fails_with(
        aag().args(["demo", "--decision-rule", "foo"]),
        &["--decision-rule", "foo", "square-error", "assoc-mismatch"],
    );
    for cmd in [
        &["build", "x.json", "--out", o][..],
        &["run", o, "--out", o],
        &["tables", "--out", o],
    ] {
        fails_with(
            aag().args(cmd).args(["--short-anchors", "foo"]),
            &["--short-anchors", "foo", "off, established-class"],
        );
        assert!(!out.exists(), "{cmd:?} wrote output");
    }
}

/// `--short-anchors`: the default is the library's (object-valid-class
/// where Θmin's floor binds, as at 30 sites), `off` is the paper's rule.
#[test]
fn short_anchors_flag_selects_the_phase_i_rule() {
    let dir = tempfile::tempdir().unwrap();
    // A one-site view of class 5, whose class has a 3-site aspect in the
    // same object: it anchors under object-valid-class, and is merged
    // away (shorter than Θmin = 2) under the paper's rule.
    let a = write_labels(
        dir.path(),
        "o",
        &seq(&[(0, 10), (5, 1), (0, 4), (5, 3), (0, 12)]),
    );
    let aspects = |extra: &[&str], name: &str| -> usize {
        let out = dir.path().join(name);
        aag()
            .arg("build")
            .arg(&a)
            .arg("--out")
            .arg(&out)
            .args(extra)
            .arg("-q")
            .assert()
            .success();
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("o.aag.json")).unwrap())
                .unwrap();
        doc["aspects"].as_array().unwrap().len()
    };
    let default = aspects(&[], "default");
    assert_eq!(
        default,
        aspects(&["--short-anchors", "object-valid-class"], "ovc")
    );
    assert_eq!(default, 4, "0 5 0 5 (the ends joined)");
    assert_eq!(aspects(&["--short-anchors", "off"], "off"), 2);
    // An explicit --theta-min is the paper's rule unless the rule is given.
    assert_eq!(aspects(&["--theta-min", "2"], "t2"), 2);
    assert_eq!(
        aspects(
            &["--theta-min", "2", "--short-anchors", "object-valid-class"],
            "t2ovc"
        ),
        4
    );
}

/// `--help` still lists the values of the closed-set options.
#[test]
fn help_lists_the_values_of_closed_set_options() {
    for (cmd, needles) in [
        (
            "demo",
            &["none, low, medium, high", "rust, opencv", "square-error"][..],
        ),
        (
            "recognize",
            &["aag, raw, both", "none, low, medium, high"][..],
        ),
        ("extract", &["rust, opencv"][..]),
        ("tables", &["rust, opencv", "i, ii, iii"][..]),
        ("synth", &["none, low, medium, high"][..]),
    ] {
        let o = aag().args([cmd, "--help"]).assert().success();
        let text = String::from_utf8_lossy(&o.get_output().stdout).to_string();
        for n in needles {
            assert!(
                text.contains(n),
                "aag {cmd} --help does not list {n:?}:\n{text}"
            );
        }
    }
}
