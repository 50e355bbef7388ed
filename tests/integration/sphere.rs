//! The 3-DOF case end to end: mesh files (good and bad), features on the
//! geodesic sphere, noise injection, the 3-DOF builder, and `aag sphere`.

use std::path::Path;

use aag::aag::sphere::{build_sphere, sphere_defaults};
use aag::cad::builtin::l_block;
use aag::cad::polyhedron::GENERIC_POSE;
use aag::cad::{
    inject_noise, parse_mesh, sphere_labels, view_features, FeatureConfig, MeshFormat, Polyhedron,
    PolyhedronConfig,
};
use aag::metrics::{sphere_metrics, DemeritConfig};
use aag::viewspace::GeodesicSphere;
use aag::{io, Error};
use assert_cmd::Command;
use proptest::prelude::*;

use crate::helpers::{aag, fails_with};

const CUBE_V: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, 1.0, 1.0],
];
/// Outward quads of the unit cube (counter-clockwise seen from outside).
const CUBE_Q: [[usize; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

fn cube_tris() -> Vec<[usize; 3]> {
    CUBE_Q
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect()
}

fn off(v: &[[f64; 3]], faces: &[Vec<usize>]) -> String {
    let mut s = format!("OFF\n{} {} 0\n", v.len(), faces.len());
    for p in v {
        s += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    for f in faces {
        s += &format!("{}", f.len());
        for i in f {
            s += &format!(" {i}");
        }
        s += "\n";
    }
    s
}

fn stl(v: &[[f64; 3]], tris: &[[usize; 3]]) -> String {
    let mut s = "solid t\n".to_string();
    for t in tris {
        s += " facet normal 0 0 0\n  outer loop\n";
        for &i in t {
            s += &format!("   vertex {} {} {}\n", v[i][0], v[i][1], v[i][2]);
        }
        s += "  endloop\n endfacet\n";
    }
    s + "endsolid t\n"
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn bad(dir: &Path, name: &str, text: &str) -> String {
    let p = write(dir, name, text);
    match io::load_mesh(&p) {
        Ok(_) => panic!("{name} was accepted"),
        Err(e) => {
            assert!(e.is_bad_input(), "{e}");
            assert!(matches!(e, Error::BadFile { .. }), "{e:?}");
            let msg = e.to_string();
            assert!(msg.contains(name), "error does not name the file: {msg}");
            msg
        }
    }
}

#[test]
fn the_three_formats_give_the_same_cube() {
    let dir = tempfile::tempdir().unwrap();
    let quads: Vec<Vec<usize>> = CUBE_Q.iter().map(|q| q.to_vec()).collect();
    let a = io::load_mesh(&write(dir.path(), "c.off", &off(&CUBE_V, &quads))).unwrap();
    let mut obj = String::new();
    for p in CUBE_V {
        obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for q in CUBE_Q {
        obj += &format!("f {} {} {} {}\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    }
    let b = io::load_mesh(&write(dir.path(), "c.obj", &obj)).unwrap();
    let c = io::load_mesh(&write(dir.path(), "c.stl", &stl(&CUBE_V, &cube_tris()))).unwrap();
    let d = [0.3, -0.5, 0.81];
    for p in [&a, &b, &c] {
        // Triangulated squares merge back into six faces.
        assert_eq!(p.faces.len(), 6);
        assert_eq!(p.corners.len(), 8);
        assert_eq!(
            view_features(p, d, &FeatureConfig::default()),
            [3, 4, 0, 0, 3]
        );
    }
}

#[test]
fn inward_orientation_is_flipped() {
    let dir = tempfile::tempdir().unwrap();
    let inward: Vec<Vec<usize>> = CUBE_Q
        .iter()
        .map(|q| q.iter().rev().copied().collect())
        .collect();
    let p = io::load_mesh(&write(dir.path(), "in.off", &off(&CUBE_V, &inward))).unwrap();
    assert!((p.volume() - 1.0).abs() < 1e-12);
    assert_eq!(
        view_features(&p, [0.0, 0.0, 1.0], &FeatureConfig::default()),
        [4, 0, 0, 0, 1]
    );
}

#[test]
fn bad_meshes_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let quads: Vec<Vec<usize>> = CUBE_Q.iter().map(|q| q.to_vec()).collect();
    // Empty.
    assert!(bad(d, "empty.off", "OFF\n0 0 0\n").contains("empty"));
    // Unreadable.
    assert!(bad(d, "junk.stl", "not an stl at all").contains("STL"));
    assert!(bad(d, "junk.off", "OFF\n3 1 0\n0 0\n").contains("line"));
    // Unknown format.
    assert!(bad(d, "cube.ply", "ply").contains("unknown mesh format"));
    // Open: the cube without its top.
    let open: Vec<Vec<usize>> = quads.iter().filter(|q| q[0] != 4).cloned().collect();
    assert!(bad(d, "open.off", &off(&CUBE_V, &open)).contains("open mesh"));
    // Non-manifold edge: the cube plus a fin on edge 0–1.
    let mut v = CUBE_V.to_vec();
    v.push([0.5, -1.0, -1.0]);
    let mut fin = quads.clone();
    fin.push(vec![0, 1, 8]);
    fin.push(vec![1, 0, 8]);
    assert!(bad(d, "fin.off", &off(&v, &fin)).contains("non-manifold"));
    // Degenerate: a zero-area triangle (collinear corners).
    let mut v = CUBE_V.to_vec();
    v.push([0.5, 0.0, 0.0]);
    let tris: Vec<Vec<usize>> = vec![vec![0, 8, 1]];
    let mut faces = quads.clone();
    faces.extend(tris);
    assert!(bad(d, "degenerate.off", &off(&v, &faces)).contains("degenerate"));
    // Inconsistent orientation: one face reversed.
    let mut flipped = quads.clone();
    flipped[0].reverse();
    assert!(bad(d, "flip.off", &off(&CUBE_V, &flipped)).contains("inconsistently oriented"));
    // Non-finite coordinate.
    let mut v = CUBE_V.to_vec();
    v[3] = [f64::NAN, 1.0, 0.0];
    assert!(bad(d, "nan.off", &off(&v, &quads)).contains("non-finite"));
    // Index out of range.
    let mut faces = quads.clone();
    faces[2][1] = 99;
    assert!(bad(d, "index.off", &off(&CUBE_V, &faces)).contains("vertex 99"));
    // Non-manifold vertex: two cubes touching at one corner.
    let mut v = CUBE_V.to_vec();
    v.extend(CUBE_V.iter().map(|p| [p[0] + 1.0, p[1] + 1.0, p[2] + 1.0]));
    let mut two = quads.clone();
    two.extend(
        quads
            .iter()
            .map(|q| q.iter().map(|i| i + 8).collect::<Vec<_>>()),
    );
    // Weld the shared corner (1,1,1) = vertex 7 = vertex 8.
    assert!(bad(d, "bowtie.off", &off(&v, &two)).contains("non-manifold vertex"));
    // Missing file: an IO error, still bad input.
    let e = io::load_mesh(&d.join("nope.off")).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("nope.off"),
        "{e}"
    );
}

#[test]
fn builtin_object_aag_improves_on_noisy_data() {
    // Q = 14 as in the paper; one noise level keeps the test short.
    let sphere = GeodesicSphere::new(14).unwrap();
    let poly = l_block().rotated(GENERIC_POSE);
    let clean = sphere_labels("lblock", &poly, &sphere, &FeatureConfig::default());
    for d in clean.directions.as_ref().unwrap() {
        assert!(((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 1.0).abs() < 1e-12);
    }
    let truth = clean.truth.clone().unwrap();
    let noisy = inject_noise(&clean, 10.0, 7).unwrap();
    let aag = build_sphere(&noisy.data, &sphere, &sphere_defaults()).unwrap();
    let m = sphere_metrics(&aag, &sphere, &DemeritConfig::default(), Some(&truth));
    assert!(m.eta_out.eta < 0.9 * m.eta_in.eta, "{m:?}");
    assert!(m.s_out < m.s_in);
    assert!(
        m.accuracy_out.unwrap() > m.accuracy_raw.unwrap() + 3.0,
        "{m:?}"
    );
}

#[test]
fn cli_writes_everything_deterministically_and_rejects_bad_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let run = |out: &Path| {
        Command::cargo_bin("aag")
            .unwrap()
            .args([
                "-q",
                "sphere",
                "builtin",
                "--frequency",
                "4",
                "--noise",
                "0,10",
                "--seed",
                "3",
                "--out",
            ])
            .arg(out)
            .assert()
            .success();
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&a);
    run(&b);
    for f in [
        "features.json",
        "noise_0.json",
        "noise_10.json",
        "aag_0.json",
        "aag_10.json",
        "aag_10.dot",
        "report/index.html",
        "report/objects/lblock_10/sphere.png",
        "table3.md",
        "table3.json",
    ] {
        let x = std::fs::read(a.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert_eq!(
            x,
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between runs"
        );
    }
    // The labels files are valid raw aspect data on the sphere.
    let feats = io::load_labels(&a.join("features.json")).unwrap();
    assert_eq!(feats[0].sites.len(), 162);
    assert_eq!(feats[0].features, ["n2", "n3", "n4", "n5", "f"]);
    let noisy = io::load_labels(&a.join("noise_10.json")).unwrap();
    let differ = noisy[0]
        .sites
        .iter()
        .zip(&feats[0].sites)
        .filter(|(x, y)| x != y)
        .count();
    assert!(
        differ > 0 && differ <= 16,
        "round(0.1·162) = 16 sites redrawn, {differ} differ"
    );
    // A bad mesh: exit code 2, nothing written.
    let bad = dir.path().join("bad.off");
    std::fs::write(&bad, "OFF\n0 0 0\n").unwrap();
    let out = dir.path().join("c");
    fails_with(
        aag()
            .args(["-q", "sphere"])
            .arg(&bad)
            .arg("--out")
            .arg(&out),
        &["bad.off"],
    );
    assert!(!out.exists());
    // A bad parameter is named by the flag typed (the library says
    // theta_p, Θp; the parser checks --omega-min's range itself).
    sphere_flags_fail(
        &out,
        &[
            (["--omega-p", "1"], ["--omega-p", "Θp"]),
            (["--omega-min", "0"], ["--omega-min", "0"]),
        ],
    );
}

/// Each `aag sphere builtin` run with one bad flag pair exits 2 with a
/// message naming both `named` strings, and writes nothing to `out`.
fn sphere_flags_fail(out: &Path, cases: &[([&str; 2], [&str; 2])]) {
    for (args, named) in cases {
        fails_with(
            aag()
                .args(["-q", "sphere", "builtin", "--frequency", "2"])
                .args(args)
                .arg("--out")
                .arg(out),
            named,
        );
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// `aag sphere --decision-rule decode --decode-penalty L` builds with the
/// decoder on the site graph (the rule `aag tables` tunes to), says so in
/// Table III's title and its JSON, and labels the noisy sphere otherwise
/// than the default Fig. 7 rules; a bad rule or penalty exits 2, nothing
/// written.
#[test]
fn cli_sphere_takes_the_decision_rule() {
    let dir = tempfile::tempdir().unwrap();
    let run = |out: &Path, extra: &[&str]| {
        Command::cargo_bin("aag")
            .unwrap()
            .args(["-q", "sphere", "builtin", "--frequency", "4"])
            .args(["--noise", "30", "--seed", "3"])
            .args(extra)
            .arg("--out")
            .arg(out)
            .assert()
            .success();
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&a, &[]);
    run(
        &b,
        &["--decision-rule", "decode", "--decode-penalty", "0.25"],
    );
    let md = std::fs::read_to_string(b.join("table3.md")).unwrap();
    assert!(md.contains("builder Decode, λ_d 0.25"), "{md}");
    let md_default = std::fs::read_to_string(a.join("table3.md")).unwrap();
    assert!(md_default.contains("builder Mismatch"), "{md_default}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(b.join("table3.json")).unwrap()).unwrap();
    assert_eq!(
        doc.pointer("/parameters/decision_rule"),
        Some(&serde_json::json!("decode")),
        "{doc}"
    );
    assert_ne!(
        std::fs::read(a.join("aag_30.json")).unwrap(),
        std::fs::read(b.join("aag_30.json")).unwrap(),
        "the decoder labels 30 % noise as Fig. 7 does"
    );
    let out = dir.path().join("c");
    sphere_flags_fail(
        &out,
        &[
            (["--decision-rule", "vote"], ["--decision-rule", "decode"]),
            (["--decode-penalty", "-1"], ["--decode-penalty", "-1"]),
        ],
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// On any sphere the builder labels every site with an observed class,
    /// keeps every valid candidate's sites, and its aspects partition the
    /// sites with symmetric links.
    #[test]
    fn builder_invariants(q in 1usize..5, seed in 0u64..1000, k in 0.0f64..40.0) {
        let sphere = GeodesicSphere::new(q).unwrap();
        let poly = l_block().rotated(GENERIC_POSE);
        let clean = sphere_labels("lblock", &poly, &sphere, &FeatureConfig::default());
        let noisy = inject_noise(&clean, k, seed).unwrap();
        // Exactly the chosen sites may differ.
        for s in 0..sphere.len() {
            if noisy.chosen.binary_search(&s).is_err() {
                prop_assert_eq!(&noisy.data.sites[s], &clean.sites[s]);
            }
        }
        let aag = build_sphere(&noisy.data, &sphere, &sphere_defaults()).unwrap();
        prop_assert_eq!(aag.objects[0].labels.len(), sphere.len());
        prop_assert!(aag.objects[0].labels.iter().all(|&c| c.index() < aag.classes.len()));
        let o = &aag.objects[0];
        let total: usize = o.aspects.iter().map(|a| a.extent as usize).sum();
        prop_assert_eq!(total, sphere.len());
        for id in 0..o.aspects.len() {
            for l in o.neighbours(id) {
                let back = o.neighbours(l.aspect).find(|m| m.aspect == id);
                prop_assert_eq!(back.map(|m| m.weight), Some(l.weight));
                prop_assert!(l.weight >= 1.0);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Arbitrary bytes in any format: an error or a valid polyhedron,
    /// never a panic.
    #[test]
    fn arbitrary_mesh_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        for fmt in [MeshFormat::Obj, MeshFormat::Stl, MeshFormat::Off] {
            if let Ok(m) = parse_mesh(&bytes, fmt) {
                let _ = Polyhedron::from_mesh(&m, &PolyhedronConfig::default());
            }
        }
    }

    /// OFF-shaped text with random counts, coordinates and indices.
    #[test]
    fn random_off_text_never_panics(
        v in proptest::collection::vec((-3i8..3, -3i8..3, -3i8..3), 0..9),
        f in proptest::collection::vec(proptest::collection::vec(0usize..10, 0..6), 0..10),
    ) {
        let mut s = format!("OFF\n{} {} 0\n", v.len(), f.len());
        for (x, y, z) in &v {
            s += &format!("{x} {y} {z}\n");
        }
        for face in &f {
            s += &format!("{}", face.len());
            for i in face {
                s += &format!(" {i}");
            }
            s += "\n";
        }
        if let Ok(m) = parse_mesh(s.as_bytes(), MeshFormat::Off) {
            if let Ok(p) = Polyhedron::from_mesh(&m, &PolyhedronConfig::default()) {
                let _ = view_features(&p, [0.3, 0.4, 0.5], &FeatureConfig::default());
            }
        }
    }
}

/// `table3.json` is versioned (issue #13): version 1 (written before
/// `SphereMetrics` was folded into `ObjectMetrics`, no `format` field;
/// `fixtures/table3/table3-v1.json` is `aag sphere builtin`'s file at
/// b2fa8e4) is still read with every value, a version-2 document written
/// now round-trips, and an unknown format is refused naming the field.
#[test]
fn table3_documents_of_both_versions_are_read() {
    use aag::experiment::sphere::{Table3Document, TABLE3_FORMAT};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let v1 = std::fs::read_to_string(root.join("fixtures/table3/table3-v1.json")).unwrap();
    let doc = Table3Document::from_json(&v1).unwrap();
    assert_eq!(doc.format, "aag-table3/1");
    assert_eq!(
        (doc.object.as_str(), doc.frequency, doc.sites),
        ("lblock", 14, 1962)
    );
    assert_eq!(doc.columns.len(), 8);
    let c = &doc.columns[3];
    assert_eq!(c.noise, 10.0);
    assert_eq!(c.metrics.correctness, Some(100.0));
    assert!(c.metrics.accuracy_out.unwrap() > c.metrics.accuracy_raw.unwrap());
    // Written now: version 2, the same values.
    let mut v2 = doc.clone();
    v2.format = TABLE3_FORMAT.to_string();
    let text = serde_json::to_string_pretty(&v2).unwrap();
    assert!(
        text.starts_with("{\n  \"format\": \"aag-table3/2\""),
        "{text}"
    );
    assert_eq!(Table3Document::from_json(&text).unwrap(), v2);
    let bad = text.replace("aag-table3/2", "aag-table3/9");
    let e = Table3Document::from_json(&bad).unwrap_err();
    assert!(e.to_string().contains("format"), "{e}");
}

/// `aag sphere` writes the version-2 document the library reads.
#[test]
fn aag_sphere_writes_a_version_2_table3() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    aag()
        .args([
            "sphere",
            "builtin",
            "--frequency",
            "3",
            "--noise",
            "0,10",
            "-q",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(out.join("table3.json")).unwrap();
    let doc = aag::experiment::sphere::Table3Document::from_json(&text).unwrap();
    assert_eq!(doc.format, aag::experiment::sphere::TABLE3_FORMAT);
    assert_eq!(doc.columns.len(), 2);
    assert!(doc.columns.iter().all(|c| c.metrics.err_redn.is_some()));
}
