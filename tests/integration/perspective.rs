//! The perspective camera (`aag synth --camera perspective`): its ground
//! truth worked by hand on a cube, the local-vertical reading of v, the
//! mesh export and measured face shades, and the command line.

use aag::features::config::DetectorConfig;
use aag::labels::FeatureVector;
use aag::synth::camera::Projector;
use aag::synth::mesh::{cuboid, Material, Mesh, Place};
use aag::synth::{self, Model, ModelBaseKind, Projection, TurntableCamera, Vec3};

use crate::helpers::aag;

fn cube() -> Model {
    let mut m = Mesh::default();
    let mat = m.material(Material::rgb(200, 80, 60));
    m.add(cuboid(1.0, 1.0, 1.0, false), Place::at(0.0, 0.0, 0.5), mat);
    Model::new("cube", ModelBaseKind::Polyhedra, m)
}

/// 320×240, elevation 30°, a pinhole 3 bounding radii from the centre
/// (3·√3/2 = 2.598) with a 40° vertical field of view: f = 120 / tan 20° =
/// 329.7 px. Eight steps: step 1 is 45°.
fn camera() -> TurntableCamera {
    TurntableCamera {
        steps: 8,
        projection: Projection::Perspective,
        fov_deg: 40.0,
        distance: 3.0,
        ..TurntableCamera::default()
    }
}

fn geometric() -> DetectorConfig {
    DetectorConfig {
        min_contrast_grey: 0.0,
        ..DetectorConfig::default()
    }
}

fn angle_from_vertical(s: &synth::Segment) -> f64 {
    (s.angle_deg() - 90.0).abs()
}

/// The unit cube standing on the table (centre (0, 0, 0.5)), worked by hand
/// in camera coordinates: a point q relative to the centre has depth
/// q.y cos 30° − q.z sin 30°, camera distance z = 2.598 + depth, height
/// up = q.y sin 30° + q.z cos 30°, and image position x = 160 + 329.7·q.x/z,
/// y = 120 − 329.7·up/z. World-vertical lines meet at the vanishing point
/// (160, 120 + f·cot 30°) = (160, 691).
#[test]
fn perspective_cube_ground_truth_by_hand() {
    let m = cube();
    let cam = camera();
    let cfg = geometric();
    let proj = Projector::new(&cam, 0.0, m.centre, m.radius, 1);
    // Step 0. The camera is at x = 0, so both side faces (x = ±0.5) face
    // away from it (under orthography they were edge-on): front and top are
    // seen, r = 2. The front face's right vertical edge runs from the
    // bottom corner q = (0.5, −0.5, −0.5) (depth −0.183, z 2.415, up −0.683
    // → (228.3, 213.2)) to the top corner q = (0.5, −0.5, 0.5) (depth
    // −0.683, z 1.915, up 0.183 → (246.1, 88.5)): 126 px long, leaning
    // atan(17.8 / 124.7) = 8.1° off the image vertical, more than the 5°
    // tolerance, but exactly along the local vertical (towards the
    // vanishing point). So is the left one (mirror image).
    let top = proj.project(&proj.turn(&Vec3::new(0.5, -0.5, 1.0)));
    assert!(
        (top[0] - 246.1).abs() < 0.2 && (top[1] - 88.5).abs() < 0.2,
        "{top:?}"
    );
    let bottom = proj.project(&proj.turn(&Vec3::new(0.5, -0.5, 0.0)));
    assert!((bottom[0] - 228.3).abs() < 0.2 && (bottom[1] - 213.2).abs() < 0.2);
    let mid = [(top[0] + bottom[0]) / 2.0, (top[1] + bottom[1]) / 2.0];
    let local = cam.local_vertical_deg(mid[0], mid[1]);
    // (Image angles are measured with y down: an edge whose top leans
    // right is at 90° + 8.1°.)
    assert!((local - (90.0 + 8.1)).abs() < 0.1, "local vertical {local}");
    // The x-edges (bottom-front 137 px, top-front 172 px, top-back 119 px)
    // are parallel to the image plane: exactly horizontal, h = 3. The top
    // face's side edges converge on the vanishing point of depth, above
    // the image: from (246.1, 88.5) to (219.3, 39.0), 28° off vertical,
    // neither h nor v. So v = 2 (a truth reading the image angle alone
    // would say 0).
    let d = synth::truth_detail(&m, &cam, 0, &cfg);
    assert_eq!([d.horizontal, d.vertical, d.regions], [3, 2, 2]);
    let plain_v = d
        .lines
        .iter()
        .filter(|l| l.length() >= cfg.min_line_length_px && l.is_vertical(5.0))
        .count();
    assert_eq!(plain_v, 0);
    let leaning: Vec<_> = d
        .lines
        .iter()
        .filter(|l| (angle_from_vertical(l) - 8.1).abs() < 0.3)
        .collect();
    assert_eq!(leaning.len(), 2, "{:?}", d.lines);
    assert!(leaning.iter().all(|l| (l.length() - 126.0).abs() < 2.0));
    assert!(d
        .lines
        .iter()
        .any(|l| (angle_from_vertical(l) - 28.4).abs() < 0.5));

    // Step 1 (45°): along the bisector; the two front faces and the top
    // are seen, r = 3. The front corner edge (q.x = 0) projects exactly
    // vertical, from (160, 236.0) to (160, 105.0). The silhouette edges at
    // q = (±0.707, 0, ∓…): bottom (depth 0.25, z 2.848, up −0.433 →
    // (241.9, 170.1)), top (depth −0.25, z 2.348, up 0.433 → (259.3,
    // 59.2)): 112 px leaning 8.9°. v = 3 (1 by the image angle alone). The
    // top face's front edges run from (160, 105) to (±259.3, 59.2), 24.8°
    // off horizontal: h = 0.
    let d = synth::truth_detail(&m, &cam, 1, &cfg);
    assert_eq!([d.horizontal, d.vertical, d.regions], [0, 3, 3]);
    let plain_v = d
        .lines
        .iter()
        .filter(|l| l.length() >= cfg.min_line_length_px && l.is_vertical(5.0))
        .count();
    assert_eq!(plain_v, 1);
    assert!(d
        .lines
        .iter()
        .any(|l| angle_from_vertical(l) < 1e-6 && (l.length() - 131.0).abs() < 2.0));
    assert_eq!(
        d.lines
            .iter()
            .filter(|l| (angle_from_vertical(l) - 8.9).abs() < 0.3)
            .count(),
        2
    );

    // The same poses under the orthographic camera: the side faces are
    // edge-on at 0° and every vertical edge is vertical (tests/integration/
    // synth.rs works these out).
    let ortho = TurntableCamera {
        projection: Projection::Orthographic,
        ..cam.clone()
    };
    assert_eq!(
        synth::ground_truth(&m, &ortho, 1, &cfg),
        FeatureVector(vec![0, 3, 3])
    );
    // The renderer uses the same camera: at 45° the pixel just inside the
    // right silhouette edge (x 250 at y 120, the edge runs from (241.9,
    // 170.1) to (259.3, 59.2), so x ≈ 251.7 there) is the red paint, and
    // 6 px outside it the grey table.
    let light = synth::render::Lighting::studio(0.0, 0.0, 1.0);
    let img = synth::render::shade_view(&m, &cam, cam.angle(1), &light);
    let red = |x: u32, y: u32| {
        let p = img.get_pixel(x, y);
        p[0] as i32 - p[1] as i32
    };
    assert!(red(248, 120) > 40, "{:?}", img.get_pixel(248, 120));
    assert!(red(258, 120).abs() < 15, "{:?}", img.get_pixel(258, 120));
}

/// `--export-meshes` writes one PLY per patch and a scene description, and
/// a truth computed from measured face shades (`--face-shades`) follows
/// them: equal shades everywhere hide every edge and join every face into
/// the background; shades far apart give back the geometric truth.
#[test]
fn cli_exports_meshes_and_reads_face_shades() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    let cam = [
        "--camera",
        "perspective",
        "--steps",
        "4",
        "--size",
        "160x120",
        "--quiet",
        "--no-images",
    ];
    aag()
        .args(["synth", "O1"])
        .args(cam)
        .arg("--export-meshes")
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let scene: synth::export::SceneExport =
        serde_json::from_str(&std::fs::read_to_string(out.join("O1/mesh/scene.json")).unwrap())
            .unwrap();
    let model = synth::model_by_name("O1").unwrap();
    assert_eq!(scene.patches.len(), model.mesh.patches.len());
    for p in &scene.patches {
        let ply = std::fs::read_to_string(out.join("O1/mesh").join(&p.file)).unwrap();
        assert!(ply.starts_with("ply\nformat ascii 1.0\n"));
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["camera"]["projection"], "perspective");

    // Every visible patch the same grey as the floor: no contrast anywhere.
    let shades_dir = dir.path().join("shades");
    std::fs::create_dir_all(shades_dir.join("O1")).unwrap();
    let flat = |grey: f32| {
        let views: Vec<_> = (0..4)
            .map(|s| {
                let patches: serde_json::Map<_, _> = (0..scene.patches.len())
                    .map(|p| (p.to_string(), serde_json::json!(grey)))
                    .collect();
                serde_json::json!({"step": s, "background": 128.0, "patches": patches})
            })
            .collect();
        serde_json::json!({"object": "O1", "views": views}).to_string()
    };
    let truth_out = dir.path().join("t");
    let truth_from = |shades: String| -> Vec<FeatureVector> {
        std::fs::write(shades_dir.join("O1/shades.json"), shades).unwrap();
        aag()
            .args(["synth", "O1"])
            .args(cam)
            .arg("--face-shades")
            .arg(&shades_dir)
            .arg("--out")
            .arg(&truth_out)
            .assert()
            .success();
        aag::io::load_labels(&truth_out.join("O1/truth.json")).unwrap()[0]
            .truth
            .clone()
            .unwrap()
    };
    let truth = truth_from(flat(128.0));
    assert!(
        truth.iter().all(|t| t.0 == vec![0, 0, 0]),
        "no contrast, nothing counts: {truth:?}"
    );
    // Every patch its own grey (10, 45, 80, … ≥ 35 apart) and the floor at
    // 250: every edge and face has contrast, so the truth is the geometric
    // one (min_contrast_grey 0).
    let mut doc: serde_json::Value = serde_json::from_str(&flat(0.0)).unwrap();
    for v in doc["views"].as_array_mut().unwrap() {
        v["background"] = serde_json::json!(250.0);
        for (p, g) in v["patches"].as_object_mut().unwrap().iter_mut() {
            *g = serde_json::json!(10.0 + 35.0 * p.parse::<f64>().unwrap());
        }
    }
    let measured = truth_from(doc.to_string());
    let c = TurntableCamera {
        width: 160,
        height: 120,
        steps: 4,
        projection: Projection::Perspective,
        ..TurntableCamera::default()
    };
    let no_contrast_rule = DetectorConfig {
        min_contrast_grey: 0.0,
        ..DetectorConfig::default()
    };
    assert_eq!(
        measured,
        synth::truth_sequence(&model, &c, &no_contrast_rule)
    );
    // Some view has more than the all-equal truth's nothing.
    assert!(measured.iter().any(|t| t.0.iter().sum::<u32>() > 0));
}

#[test]
fn cli_rejects_bad_camera_and_shades_with_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let shades = dir.path().join("shades");
    std::fs::create_dir_all(shades.join("O1")).unwrap();
    std::fs::write(
        shades.join("O1/shades.json"),
        r#"{"object":"O1","views":[{"step":0,"background":400,"patches":{}}]}"#,
    )
    .unwrap();
    let s = shades.to_str().unwrap();
    let bad: &[&[&str]] = &[
        &["synth", "O1", "--camera", "fisheye"],
        &["synth", "O1", "--camera", "perspective", "--fov", "0"],
        &["synth", "O1", "--camera", "perspective", "--distance", "1"],
        &["synth", "O1", "--face-shades", "/no/such/folder"],
        // One view for a turntable of 200 steps.
        &["synth", "O1", "--face-shades", s],
        // The right count, but a grey level of 400.
        &["synth", "O1", "--steps", "1", "--face-shades", s],
        // O2 has no shades.json there.
        &["synth", "O1", "O2", "--steps", "1", "--face-shades", s],
    ];
    for args in bad {
        crate::helpers::refused_leaving_nothing(args, &out);
    }
}

/// `aag extract` counts v about the local vertical of the camera in the
/// folder's manifest (or given by `--fov/--elevation`), and about the
/// image vertical without one: on perspective views of O1 the first gets
/// more of the truth's v right.
#[test]
fn extract_reads_the_camera_for_v_under_perspective() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("s");
    aag()
        .args(["synth", "O1", "--camera", "perspective", "--steps", "8"])
        .args(["--noise", "low", "--quiet", "--out"])
        .arg(&set)
        .assert()
        .success();
    let v_right = |folder: &std::path::Path, extra: &[&str]| -> (usize, serde_json::Value) {
        let out = dir.path().join(format!("l{}.json", extra.len()));
        aag()
            .args(["extract", "--features", "hvr", "--quiet"])
            .arg(folder)
            .arg("--truth")
            .arg(set.join("O1/truth.json"))
            .args(extra)
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        let l: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let sites = l["sites"].as_array().unwrap();
        let truth = l["truth"].as_array().unwrap();
        let right = sites
            .iter()
            .zip(truth)
            .filter(|(s, t)| s[1] == t[1])
            .count();
        (right, l["source"]["extractor"].clone())
    };
    let (with, ex) = v_right(&set.join("O1"), &[]);
    assert_eq!(ex["camera"]["projection"], "perspective");
    assert_eq!(ex["camera"]["fov_deg"], 25.0);
    // The same images without the manifest: the image vertical.
    let bare = dir.path().join("bare/O1");
    std::fs::create_dir_all(&bare).unwrap();
    for e in std::fs::read_dir(set.join("O1")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "png") {
            std::fs::copy(&p, bare.join(p.file_name().unwrap())).unwrap();
        }
    }
    let (without, ex0) = v_right(&bare, &[]);
    assert!(ex0["camera"].is_null());
    let (given, ex1) = v_right(&bare, &["--fov", "25", "--elevation", "30"]);
    assert_eq!(ex1["camera"]["elevation_deg"], 30.0);
    assert_eq!(given, with);
    assert!(
        with >= without + 3,
        "v right: {with} with the camera, {without} without"
    );
    // --fov without --elevation, or out of range: exit 2, nothing written.
    let out = dir.path().join("never.json");
    crate::helpers::refused_leaving_nothing(
        &["extract", bare.to_str().unwrap(), "--fov", "25"],
        &out,
    );
    crate::helpers::refused_leaving_nothing(
        &[
            "extract",
            bare.to_str().unwrap(),
            "--fov",
            "500",
            "--elevation",
            "30",
        ],
        &out,
    );
}
