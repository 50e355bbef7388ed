//! Mesh files whose coordinates are rounded as files write them (issue
//! #19): a polygon of the file stays one face, an STL triangle soup merges
//! back into the same faces, and the 3-DOF features equal those of the
//! exact solid at every site where no face is nearly edge-on; a polygon
//! far from planar is an error naming it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use aag::cad::{sphere_labels, FeatureConfig, Mesh, Polyhedron, PolyhedronConfig};
use aag::io;
use aag::labels::FeatureVector;
use aag::viewspace::GeodesicSphere;

use crate::helpers::{aag, fails_with};

const PHI: f64 = 1.618_033_988_749_895;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    a.map(|x| x / l)
}

/// The faces of the convex hull of `v` (all points on it), each
/// counter-clockwise seen from outside. Brute force over vertex triples:
/// the test solids have at most 24 vertices.
fn hull_faces(v: &[[f64; 3]]) -> Vec<Vec<usize>> {
    let n = v.len();
    let c = v
        .iter()
        .fold([0.0; 3], |a, p| [a[0] + p[0], a[1] + p[1], a[2] + p[2]])
        .map(|x| x / n as f64);
    let mut seen = BTreeSet::new();
    let mut faces = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let m = cross(sub(v[j], v[i]), sub(v[k], v[i]));
                if dot(m, m).sqrt() < 1e-9 {
                    continue;
                }
                let mut nrm = unit(m);
                let mut d = dot(nrm, v[i]);
                if dot(nrm, c) > d {
                    nrm = nrm.map(|x| -x);
                    d = -d;
                }
                if v.iter().any(|&p| dot(nrm, p) > d + 1e-9) {
                    continue;
                }
                let on: Vec<usize> = (0..n)
                    .filter(|&q| (dot(nrm, v[q]) - d).abs() < 1e-9)
                    .collect();
                if !seen.insert(on.clone()) {
                    continue;
                }
                let fc = on
                    .iter()
                    .fold([0.0; 3], |a, &q| {
                        [a[0] + v[q][0], a[1] + v[q][1], a[2] + v[q][2]]
                    })
                    .map(|x| x / on.len() as f64);
                let u = unit(sub(v[on[0]], fc));
                let w = cross(nrm, u);
                let mut ring = on.clone();
                ring.sort_by(|&a, &b| {
                    let ang = |q: usize| {
                        let r = sub(v[q], fc);
                        dot(w, r).atan2(dot(u, r))
                    };
                    ang(a).total_cmp(&ang(b))
                });
                faces.push(ring);
            }
        }
    }
    faces
}

/// A fixed generic rotation (so that rounding moves every coordinate).
fn turn(p: [f64; 3]) -> [f64; 3] {
    let (a, b, c) = (0.37f64, 0.81f64, -0.52f64);
    let rz = |p: [f64; 3], t: f64| {
        [
            p[0] * t.cos() - p[1] * t.sin(),
            p[0] * t.sin() + p[1] * t.cos(),
            p[2],
        ]
    };
    let rx = |p: [f64; 3], t: f64| {
        [
            p[0],
            p[1] * t.cos() - p[2] * t.sin(),
            p[1] * t.sin() + p[2] * t.cos(),
        ]
    };
    rz(rx(rz(p, a), b), c)
}

fn dodecahedron() -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for s in 0..8 {
        let sg = |b: usize| if s >> b & 1 == 1 { -1.0 } else { 1.0 };
        v.push([sg(0), sg(1), sg(2)]);
    }
    for s in 0..4 {
        let (a, b) = (
            if s & 1 == 1 { -1.0 } else { 1.0 },
            if s & 2 == 2 { -1.0 } else { 1.0 },
        );
        v.push([0.0, a / PHI, b * PHI]);
        v.push([a / PHI, b * PHI, 0.0]);
        v.push([a * PHI, 0.0, b / PHI]);
    }
    v
}

fn truncated_octahedron() -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for perm in [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ] {
        for s in 0..4 {
            let base = [
                0.0,
                if s & 1 == 1 { -1.0 } else { 1.0 },
                if s & 2 == 2 { -2.0 } else { 2.0 },
            ];
            v.push([base[perm[0]], base[perm[1]], base[perm[2]]]);
        }
    }
    v
}

/// A heptagonal prism with an irregular heptagon (7-sided faces).
fn heptagonal_prism() -> Vec<[f64; 3]> {
    let radii = [1.0, 1.2, 0.9, 1.1, 1.0, 1.3, 0.95];
    let mut v = Vec::new();
    for z in [-0.7, 0.8] {
        for (i, r) in radii.iter().enumerate() {
            let a = std::f64::consts::TAU * i as f64 / 7.0;
            v.push([r * a.cos(), r * a.sin(), z]);
        }
    }
    v
}

fn solids() -> Vec<(&'static str, Vec<[f64; 3]>, usize)> {
    vec![
        ("dodecahedron", dodecahedron(), 12),
        ("truncated_octahedron", truncated_octahedron(), 14),
        ("heptagonal_prism", heptagonal_prism(), 9),
    ]
}

fn off_text(v: &[[f64; 3]], faces: &[Vec<usize>], digits: usize) -> String {
    let mut s = format!("OFF\n{} {} 0\n", v.len(), faces.len());
    for p in v {
        s += &format!("{:.d$} {:.d$} {:.d$}\n", p[0], p[1], p[2], d = digits);
    }
    for f in faces {
        s += &f.len().to_string();
        for i in f {
            s += &format!(" {i}");
        }
        s += "\n";
    }
    s
}

/// An ASCII STL of the faces cut into fans, coordinates with `sig`
/// significant digits.
fn stl_text(v: &[[f64; 3]], faces: &[Vec<usize>], sig: usize) -> String {
    let mut s = "solid t\n".to_string();
    for f in faces {
        for k in 1..f.len() - 1 {
            s += " facet normal 0 0 0\n  outer loop\n";
            for i in [f[0], f[k], f[k + 1]] {
                s += &format!(
                    "   vertex {:.e$e} {:.e$e} {:.e$e}\n",
                    v[i][0],
                    v[i][1],
                    v[i][2],
                    e = sig - 1
                );
            }
            s += "  endloop\n endfacet\n";
        }
    }
    s + "endsolid t\n"
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn features(p: &Polyhedron, sphere: &GeodesicSphere) -> Vec<FeatureVector> {
    sphere_labels("t", p, sphere, &FeatureConfig::default())
        .truth
        .unwrap()
}

/// Sites where a face of `p` is within 10⁻⁴ of edge-on: rounding may turn
/// such a face towards or away from the sensor.
fn degenerate_sites(p: &Polyhedron, sphere: &GeodesicSphere) -> Vec<bool> {
    sphere
        .directions()
        .iter()
        .map(|&d| p.faces.iter().any(|f| dot(f.normal, d).abs() < 1e-4))
        .collect()
}

/// The solid from exact coordinates, its features, and its degenerate
/// sites.
fn exact_solid(
    v: &[[f64; 3]],
    faces: &[Vec<usize>],
    sphere: &GeodesicSphere,
) -> (Polyhedron, Vec<FeatureVector>, Vec<bool>) {
    let exact = Polyhedron::from_mesh(
        &Mesh {
            vertices: v.to_vec(),
            polygons: faces.to_vec(),
        },
        &PolyhedronConfig::default(),
    )
    .unwrap();
    let want = features(&exact, sphere);
    let skip = degenerate_sites(&exact, sphere);
    (exact, want, skip)
}

/// Features of `got` equal `want` at every non-degenerate site; returns
/// how many sites were compared.
fn assert_same_features(
    name: &str,
    want: &[FeatureVector],
    got: &[FeatureVector],
    skip: &[bool],
) -> usize {
    let mut compared = 0;
    for s in 0..want.len() {
        if !skip[s] {
            assert_eq!(got[s], want[s], "{name}: site {s}");
            compared += 1;
        }
    }
    compared
}

#[test]
fn rounded_polygon_files_keep_their_faces_and_features() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = GeodesicSphere::new(14).unwrap();
    for (name, v0, n_faces) in solids() {
        let faces = hull_faces(&v0);
        assert_eq!(faces.len(), n_faces, "{name}: the test's hull");
        let v: Vec<[f64; 3]> = v0.iter().map(|&p| turn(p)).collect();
        let (exact, want, skip) = exact_solid(&v, &faces, &sphere);
        assert_eq!(exact.faces.len(), n_faces, "{name}");
        let skipped = skip.iter().filter(|&&s| s).count();
        assert!(
            skipped < sphere.len() / 20,
            "{name}: {skipped} degenerate sites"
        );
        // OFF with 6 decimals, and OBJ (tobj reads single precision).
        let off = io::load_mesh(&write(
            dir.path(),
            &format!("{name}.off"),
            &off_text(&v, &faces, 6),
        ))
        .unwrap();
        let mut obj = String::new();
        for p in &v {
            obj += &format!("v {:.6} {:.6} {:.6}\n", p[0], p[1], p[2]);
        }
        for f in &faces {
            obj += "f";
            for i in f {
                obj += &format!(" {}", i + 1);
            }
            obj += "\n";
        }
        let obj = io::load_mesh(&write(dir.path(), &format!("{name}.obj"), &obj)).unwrap();
        for (kind, p) in [("OFF", &off), ("OBJ", &obj)] {
            assert_eq!(p.faces.len(), n_faces, "{name} {kind}: {}", p.summary());
            assert_eq!(p.corners.len(), v.len(), "{name} {kind}");
            // Euler: V − E + F = 2.
            assert_eq!(v.len() + n_faces, p.edge_count() + 2, "{name} {kind}");
            let got = features(p, &sphere);
            let n = assert_same_features(&format!("{name} {kind}"), &want, &got, &skip);
            assert_eq!(n + skipped, sphere.len());
        }
    }
}

#[test]
fn rounded_stl_triangle_soups_merge_into_the_same_faces() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = GeodesicSphere::new(14).unwrap();
    for (name, v0, n_faces) in solids() {
        let faces = hull_faces(&v0);
        // Scaled and moved off the origin, so that the largest coordinate,
        // not the size, sets the rounding.
        let v: Vec<[f64; 3]> = v0
            .iter()
            .map(|&p| turn(p).map(|x| 37.0 * x + 120.0))
            .collect();
        let (_, want, skip) = exact_solid(&v, &faces, &sphere);
        for sig in [6, 7, 9] {
            let path = write(
                dir.path(),
                &format!("{name}_{sig}.stl"),
                &stl_text(&v, &faces, sig),
            );
            let p = io::load_mesh(&path).unwrap();
            assert_eq!(
                p.faces.len(),
                n_faces,
                "{name}, {sig} digits: {}",
                p.summary()
            );
            assert_eq!(p.corners.len(), v.len(), "{name}, {sig} digits");
            assert_same_features(
                &format!("{name} STL {sig}"),
                &want,
                &features(&p, &sphere),
                &skip,
            );
        }
    }
}

/// A unit box whose top is a ridge along y at x = 0.5, raised by `rise`:
/// two faces each at rise/0.5 rad to the horizontal. Written with 9
/// significant digits (so the rise is in the file), a rise of 10⁻³ keeps
/// the two halves apart (a far vertex 2·10⁻³ off the other half's plane,
/// about 40 times δ·L = 3·10⁻⁵·√3), one of 10⁻⁵ (2·10⁻⁵ off) is one face.
#[test]
fn a_real_small_angle_survives_the_merge_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    for (rise, want) in [(1e-3, 7), (1e-5, 6)] {
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
            [0.5, 0.0, 1.0 + rise],
            [0.5, 1.0, 1.0 + rise],
        ];
        let faces: Vec<Vec<usize>> = vec![
            vec![0, 3, 2, 1],
            vec![0, 1, 5, 8, 4],
            vec![2, 3, 7, 9, 6],
            vec![1, 2, 6, 5],
            vec![0, 4, 7, 3],
            vec![4, 8, 9, 7],
            vec![8, 5, 6, 9],
        ];
        let path = write(dir.path(), "ridge.stl", &stl_text(&v, &faces, 9));
        let p = io::load_mesh(&path).unwrap();
        assert_eq!(p.faces.len(), want, "rise {rise}: {}", p.summary());
    }
}

#[test]
fn a_polygon_far_from_planar_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut v0 = heptagonal_prism();
    let faces = hull_faces(&v0);
    // Lift one top vertex along its vertical edge: the two side quads at it
    // stay planar, the top heptagon is bent by far more than rounding.
    let top = faces
        .iter()
        .position(|f| f.len() == 7 && f.iter().all(|&i| i >= 7))
        .unwrap();
    v0[9][2] += 0.05;
    let v: Vec<[f64; 3]> = v0.iter().map(|&p| turn(p)).collect();
    let path = write(dir.path(), "bent.off", &off_text(&v, &faces, 6));
    let e = io::load_mesh(&path).unwrap_err();
    let msg = e.to_string();
    assert!(e.is_bad_input(), "{msg}");
    assert!(
        msg.contains("bent.off") && msg.contains(&format!("face {top} is not planar")),
        "{msg}"
    );
    assert!(msg.contains("vertex ") && msg.contains("e-2 off"), "{msg}");
    // The CLI: exit 2, the message, nothing written.
    let out = dir.path().join("out");
    fails_with(
        aag()
            .args(["sphere"])
            .arg(&path)
            .args(["--frequency", "2", "--noise", "0", "--out"])
            .arg(&out),
        &["not planar"],
    );
    assert!(!out.exists());
}

#[test]
fn sphere_prints_what_it_read_unless_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let v0 = truncated_octahedron();
    let faces = hull_faces(&v0);
    let v: Vec<[f64; 3]> = v0.iter().map(|&p| turn(p)).collect();
    let path = write(dir.path(), "to.off", &off_text(&v, &faces, 6));
    let run = |quiet: bool, out: &str| {
        let mut cmd = aag();
        if quiet {
            cmd.arg("-q");
        }
        let a = cmd
            .arg("sphere")
            .arg(&path)
            .args(["--frequency", "2", "--noise", "0", "--out"])
            .arg(dir.path().join(out))
            .assert()
            .success();
        String::from_utf8(a.get_output().stderr.clone()).unwrap()
    };
    let err = run(false, "a");
    assert!(
        err.contains("to: 14 faces, 36 edges, 24 corners (from 14 polygons of the file)"),
        "{err}"
    );
    assert!(!run(true, "b").contains("faces"));
}

/// Issue #17, case 6: a face of 30 000 vertices (the old quadratic polygon
/// code took 15–18 s on 8 000) is read as one face, and seen from below
/// the cone shows that face alone. The time is a benchmark figure
/// (`mesh_100k_face`), not checked here.
#[test]
fn a_polygon_of_thirty_thousand_vertices_is_one_face() {
    let n = 30_000;
    let mesh = aag::cad::parse_mesh(
        crate::cone::cone_off(n).as_bytes(),
        aag::cad::MeshFormat::Off,
    )
    .unwrap();
    let p = Polyhedron::from_mesh(&mesh, &PolyhedronConfig::default()).unwrap();
    let base: Vec<_> = p.faces.iter().filter(|f| f.polygons.contains(&0)).collect();
    assert_eq!(base.len(), 1, "the base polygon is in exactly one face");
    assert_eq!(base[0].polygons, vec![0], "no side triangle joins the base");
    assert!(dot(base[0].normal, [0.0, 0.0, -1.0]) > 1.0 - 1e-9);
    let below = aag::cad::view_features(&p, [0.0, 0.0, -1.0], &FeatureConfig::default());
    assert_eq!(
        below[4], 1,
        "from below only the base is visible: {below:?}"
    );
}
