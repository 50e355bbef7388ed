//! Report stage: figures, pages, tables, DOT, the `aag report` command, and
//! a headless-Chromium check that every image of the HTML report loads.

use std::path::{Path, PathBuf};
use std::process::Command;

use aag::report::plots::{paper_scatters, AssocHeatMap, ClassDistribution, Gantt, SphereArray};
use aag::report::style::{to_png, to_svg};
use aag::report::{
    dot, render, sample, AspectView, AssocView, DataSetPoint, ModelBaseView, ObjectView,
    ReportConfig,
};
use aag::FeatureVector;

fn fv(v: &[u32]) -> FeatureVector {
    FeatureVector(v.to_vec())
}

/// Eight sites; A = ⟨1 0⟩, B = ⟨2 1⟩.
/// raw     A A B – B B A A   (site 3 missing)
/// cleaned A A B B B B A A
/// Aspects on the circle: a0 = A from site 6, extent 4 (6 7 0 1, wraps);
/// a1 = B from site 2, extent 4. ASSOC counts[observed][actual]:
/// A seen as A 4 times; B seen as B 3 times; nothing else.
fn tiny() -> ObjectView {
    let a = fv(&[1, 0]);
    let b = fv(&[2, 1]);
    let raw = vec![
        Some(a.clone()),
        Some(a.clone()),
        Some(b.clone()),
        None,
        Some(b.clone()),
        Some(b.clone()),
        Some(a.clone()),
        Some(a.clone()),
    ];
    let cleaned = vec![
        a.clone(),
        a.clone(),
        b.clone(),
        b.clone(),
        b.clone(),
        b.clone(),
        a.clone(),
        a.clone(),
    ];
    ObjectView {
        name: "tiny".into(),
        features: vec!["h".into(), "v".into()],
        raw,
        truth: Some(cleaned.clone()),
        cleaned,
        aspects: vec![
            AspectView {
                id: 0,
                class_index: 0,
                start: 6,
                extent: 4,
                neighbours: vec![(1, 1.0)],
            },
            AspectView {
                id: 1,
                class_index: 1,
                start: 2,
                extent: 4,
                neighbours: vec![(0, 2.0)],
            },
        ],
        assoc: AssocView {
            classes: vec![a, b],
            counts: vec![vec![4.0, 0.0], vec![0.0, 3.0]],
        },
        metrics: vec![("S(I)".into(), 2.0), ("S(O)".into(), 2.0)],
        census: vec![("Type I".into(), 0.0)],
        sphere: None,
        json: None,
        views: None,
    }
}

fn view(objects: Vec<ObjectView>, datasets: Vec<DataSetPoint>) -> ModelBaseView {
    ModelBaseView {
        title: "Tiny".into(),
        objects,
        summary_rows: vec![],
        census_rows: vec![],
        datasets,
        parameters: vec![],
    }
}

/// Number of data marks in an SVG (they alone use opacity 0.92).
fn marks(svg: &str) -> usize {
    svg.matches("opacity=\"0.92\"").count()
}

#[test]
fn class_distribution_has_one_bar_per_run() {
    let o = tiny();
    let svg = to_svg(&ClassDistribution::new(&o)).unwrap();
    // raw runs: A(0–1) B(2) B(4–5) A(6–7) = 4 (the missing site breaks the
    // B run and gets no bar); cleaned runs: A B A = 3.
    assert_eq!(marks(&svg), 7);
    // The missing site is drawn and named in the legend.
    assert!(svg.contains("missing site (1)"), "legend of missing sites");
    assert!(svg.contains(">\ntruth\n<") || svg.contains("truth"));
}

#[test]
fn gantt_has_one_bar_per_aspect_piece() {
    let o = tiny();
    let g = Gantt::new(&o);
    // a0 wraps past site 7: two pieces; a1 one piece.
    assert_eq!(g.pieces(), vec![(6, 8, 0, 0), (0, 2, 0, 0), (2, 6, 1, 1)]);
    let svg = to_svg(&g).unwrap();
    assert_eq!(marks(&svg), 3);
}

#[test]
fn heat_map_has_one_cell_per_nonzero_count() {
    let mut o = tiny();
    let svg = to_svg(&AssocHeatMap { obj: &o }).unwrap();
    assert_eq!(marks(&svg), 2);
    o.assoc.counts[1][0] = 1.0;
    let svg = to_svg(&AssocHeatMap { obj: &o }).unwrap();
    assert_eq!(marks(&svg), 3);
}

#[test]
fn heat_map_of_many_classes_stays_bounded() {
    // 300 classes, counts on the diagonal only: 300 cells, no labels (cells
    // below 5 px), picture at most 560 + margins wide.
    let mut o = tiny();
    let n = 300u32;
    o.features = vec!["x".into()];
    o.raw = vec![Some(fv(&[0]))];
    o.cleaned = vec![fv(&[0])];
    o.truth = None;
    o.aspects.clear();
    o.assoc.classes = (0..n).map(|k| fv(&[k])).collect();
    o.assoc.counts = (0..n as usize)
        .map(|r| {
            (0..n as usize)
                .map(|c| if r == c { 1.0 } else { 0.0 })
                .collect()
        })
        .collect();
    view(vec![o.clone()], vec![]).validate().unwrap();
    let fig = AssocHeatMap { obj: &o };
    let (w, h) = aag::report::style::Figure::size(&fig);
    assert!(w <= 1000 && h <= 1000, "{w}×{h}");
    let svg = to_svg(&fig).unwrap();
    assert_eq!(marks(&svg), 300);
    assert!(!svg.contains("299 ⟨299⟩"));
}

#[test]
fn scatter_plots_have_one_point_per_data_set() {
    let p = |s: f64| DataSetPoint {
        s_in: s,
        s_out: s / 2.0,
        e: 1.0,
        aspects: 3.0,
        eta_in: 2.0 * s,
        eta_out: s,
        odb: 10.0,
        correctness: 90.0,
        err_redn: 5.0,
    };
    let mut pts: Vec<DataSetPoint> = (0..5).map(|i| p(i as f64)).collect();
    // A non-finite S(O) drops that point from Fig. 12(a) only.
    pts[2].s_out = f64::NAN;
    let plots = paper_scatters(&pts);
    assert_eq!(plots.len(), 6);
    let counts: Vec<usize> = plots
        .iter()
        .map(|(_, s)| marks(&to_svg(s).unwrap()))
        .collect();
    // 12(a) 4 (one NaN), 12(b) 5, 13(a) 5, 13(b) 5, 14(a) 5 + 5, 14(b) 5.
    assert_eq!(counts, vec![4, 5, 5, 5, 10, 5]);
    // No data sets: still a picture, with a note.
    let empty = paper_scatters(&[]);
    let svg = to_svg(&empty[0].1).unwrap();
    assert_eq!(marks(&svg), 0);
    assert!(svg.contains("no data sets"));
}

#[test]
fn sphere_array_has_one_cell_per_site() {
    let mut o = sample::sample_sphere_object("s", 2, 0.3, 3);
    // Q = 2: 10·4 + 2 = 42 sites, drawn raw and cleaned.
    let s = o.sphere.as_ref().unwrap();
    assert_eq!(s.layout.len(), 42);
    let svg = to_svg(&SphereArray {
        name: "s",
        sphere: s,
    })
    .unwrap();
    assert_eq!(marks(&svg), 84);
    // A missing raw site is drawn grey, not as a data mark.
    o.sphere.as_mut().unwrap().raw[5] = None;
    let s = o.sphere.as_ref().unwrap();
    let svg = to_svg(&SphereArray {
        name: "s",
        sphere: s,
    })
    .unwrap();
    assert_eq!(marks(&svg), 83);
}

#[test]
fn svg_snapshots_of_the_tiny_case() {
    let o = tiny();
    insta::assert_snapshot!(
        "tiny_class_distribution",
        to_svg(&ClassDistribution::new(&o)).unwrap()
    );
    insta::assert_snapshot!("tiny_gantt", to_svg(&Gantt::new(&o)).unwrap());
    insta::assert_snapshot!("tiny_dot", dot::to_dot(&o));
}

#[test]
fn dot_export_has_aspects_and_one_edge_per_pair() {
    let o = tiny();
    let d = dot::to_dot(&o);
    assert!(d.starts_with("graph \"tiny\" {"));
    assert_eq!(d.matches(" [label=\"a").count(), 2, "{d}");
    // a0–a1 is listed by both aspects (weights 1 and 2): one edge, weight 2.
    assert_eq!(d.matches(" -- ").count(), 1, "{d}");
    assert!(d.contains("a0 -- a1 [label=\"2\"]"), "{d}");
    assert!(d.contains("θ = 4 (from site 6)"), "{d}");
}

#[test]
fn png_is_a_png_of_the_figure_size() {
    let o = tiny();
    let fig = Gantt::new(&o);
    let png = to_png(&fig).unwrap();
    let img = image::load_from_memory(&png).unwrap();
    let (w, h) = aag::report::style::Figure::size(&fig);
    assert_eq!((img.width(), img.height()), (w, h));
    // Not blank: the bars are coloured.
    let rgb = img.to_rgb8();
    assert!(rgb.pixels().any(|p| p.0 != [255, 255, 255]));
}

#[test]
fn render_is_deterministic_and_lists_the_pages() {
    let v = view(vec![tiny()], vec![]);
    let a = render(&v, &ReportConfig::default()).unwrap();
    let b = render(&v, &ReportConfig::default()).unwrap();
    assert_eq!(a, b);
    let paths: Vec<String> = a.iter().map(|f| f.path.display().to_string()).collect();
    for p in [
        "index.html",
        "summary.md",
        "summary.csv",
        "census.csv",
        "datasets.csv",
        "figs/fig12a-smoothness.svg",
        "figs/figs12-14.png",
        "objects/tiny.html",
        "objects/tiny/class-distribution.svg",
        "objects/tiny/class-distribution.png",
        "objects/tiny/gantt.png",
        "objects/tiny/assoc.svg",
        "objects/tiny/aspects.csv",
        "objects/tiny/graph.dot",
    ] {
        assert!(paths.contains(&p.to_string()), "missing {p} in {paths:?}");
    }
    let page = &a
        .iter()
        .find(|f| f.path == Path::new("objects/tiny.html"))
        .unwrap()
        .bytes;
    let page = String::from_utf8(page.clone()).unwrap();
    // Inline SVG, no script, no remote reference.
    assert!(page.contains("<svg"));
    assert!(!page.contains("<script"));
    assert!(
        !page.contains("http://")
            || page.matches("http://").count()
                == page.matches("xmlns=\"http://www.w3.org/2000/svg\"").count()
    );
    assert!(page.contains("1 missing site(s)"));
    let csv = &a
        .iter()
        .find(|f| f.path == Path::new("objects/tiny/aspects.csv"))
        .unwrap()
        .bytes;
    assert_eq!(
        String::from_utf8_lossy(csv),
        "aspect,class,vector,start,extent,sites,neighbours (link weight)\n\
a0,0,⟨1 0⟩,6,4,6–1,a1:1\na1,1,⟨2 1⟩,2,4,2–5,a0:2\n"
    );
    // Without PNG: no PNG files, no thumbnails.
    let c = render(
        &v,
        &ReportConfig {
            png: false,
            svg_files: true,
        },
    )
    .unwrap();
    assert!(c
        .iter()
        .all(|f| f.path.extension().unwrap_or_default() != "png"));
}

#[test]
fn bad_views_are_errors_naming_the_field() {
    let mut o = tiny();
    o.aspects[1].class_index = 9;
    let e = render(&view(vec![o], vec![]), &ReportConfig::default()).unwrap_err();
    assert!(
        e.to_string().contains("objects[0].aspects[1].class_index"),
        "{e}"
    );
    let mut o = tiny();
    o.cleaned.pop();
    let e = view(vec![o], vec![]).validate().unwrap_err();
    assert_eq!(e.field, "objects[0].cleaned");
    let mut o = tiny();
    o.aspects[0].neighbours.push((7, 1.0));
    let e = view(vec![o], vec![]).validate().unwrap_err();
    assert_eq!(e.field, "objects[0].aspects[0].neighbours[1]");
    let e = view(vec![tiny(), tiny()], vec![]).validate().unwrap_err();
    assert_eq!(e.field, "objects[1].name");
    assert!(ModelBaseView::from_json("{\"title\": 3}").is_err());
}

#[test]
fn slugs_are_safe_and_unique() {
    let s = aag::report::slugs(&["plane 2", "plane_2", "../x", "", "Plane_2"]);
    assert_eq!(s, vec!["plane_2", "plane_2-2", "___x", "o", "Plane_2-3"]);
}

fn aag() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aag"))
}

#[test]
fn cli_report_draws_from_report_input() {
    let dir = tempfile::tempdir().unwrap();
    let v = view(vec![tiny()], vec![]);
    std::fs::write(dir.path().join("report-input.json"), v.to_json()).unwrap();
    let out = aag()
        .arg("report")
        .arg(dir.path())
        .arg("-q")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index = dir.path().join("report/index.html");
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        index.display().to_string()
    );
    assert!(index.exists());
    assert!(dir.path().join("report/objects/tiny/graph.dot").exists());
}

#[test]
fn report_written_elsewhere_links_its_own_input() {
    // The index links `report-input.json` beside itself; the report carries
    // that copy, so the link resolves wherever `--out` puts the report.
    let dir = tempfile::tempdir().unwrap();
    let elsewhere = tempfile::tempdir().unwrap();
    let v = view(vec![tiny()], vec![]);
    std::fs::write(dir.path().join("report-input.json"), v.to_json()).unwrap();
    let out = aag()
        .arg("report")
        .arg(dir.path())
        .arg("--out")
        .arg(elsewhere.path())
        .arg("-q")
        .output()
        .unwrap();
    assert!(out.status.success());
    let index = std::fs::read_to_string(elsewhere.path().join("index.html")).unwrap();
    assert!(index.contains("href=\"report-input.json\""));
    let copy = std::fs::read_to_string(elsewhere.path().join("report-input.json")).unwrap();
    assert_eq!(copy, v.to_json());
}

#[test]
fn cli_report_bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut o = tiny();
    o.raw.pop();
    std::fs::write(
        dir.path().join("report-input.json"),
        view(vec![o], vec![]).to_json(),
    )
    .unwrap();
    let out = aag().arg("report").arg(dir.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("report-input.json") && err.contains("objects[0].cleaned"),
        "{err}"
    );
    assert!(!dir.path().join("report").exists());
    // A run folder without the file: exit 2 naming it.
    let empty = tempfile::tempdir().unwrap();
    let out = aag().arg("report").arg(empty.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("report-input.json"));
}

// ---------------------------------------------------------------------------
// Headless Chromium: every <img> decodes and every inline <svg> has a size.

const CHECK_SCRIPT: &str = r#"<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); })
                   .map(function (i) { return i.getAttribute('src'); });
  var svgs = Array.prototype.slice.call(document.querySelectorAll('svg'));
  var flat = svgs.filter(function (s) { var r = s.getBoundingClientRect(); return !(r.width > 0 && r.height > 0); }).length;
  var p = document.createElement('pre');
  p.id = 'aag-check';
  p.textContent = 'AAGCHECK imgs=' + imgs.length + ' svgs=' + svgs.length + ' flat=' + flat + ' broken=' + JSON.stringify(broken) + ' END';
  document.body.appendChild(p);
});
</script>"#;

/// The browser: `AAG_CHROMIUM` when set (absent if that file does not
/// exist), else the first of chromium, chromium-browser, google-chrome on
/// the PATH.
fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("AAG_CHROMIUM") {
        let p = PathBuf::from(p);
        return p.exists().then_some(p);
    }
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let out = Command::new("sh")
            .arg("-c")
            .arg(format!("command -v {name}"))
            .output()
            .ok()?;
        if out.status.success() {
            let p = String::from_utf8_lossy(&out.stdout).trim().to_string();
            if !p.is_empty() {
                return Some(PathBuf::from(p));
            }
        }
    }
    None
}

fn chromium(bin: &Path, profile: &Path, extra: &[String], url: &str) -> std::process::Output {
    Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--allow-file-access-from-files",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("run chromium")
}

/// Parses `AAGCHECK imgs=N svgs=N flat=N broken=[...] END`.
fn parse_check(dom: &str) -> Option<(usize, usize, usize, String)> {
    // The last occurrence: the script's own source holds the word too.
    let s = dom.rsplit("AAGCHECK ").next()?.split(" END").next()?;
    let field = |k: &str| -> Option<String> {
        s.split(' ')
            .find_map(|t| t.strip_prefix(&format!("{k}=")).map(str::to_string))
    };
    Some((
        field("imgs")?.parse().ok()?,
        field("svgs")?.parse().ok()?,
        field("flat")?.parse().ok()?,
        s.split("broken=").nth(1)?.to_string(),
    ))
}

#[test]
fn html_report_loads_every_image_in_headless_chromium() {
    let Some(bin) = find_chromium() else {
        if std::env::var("AAG_REQUIRE_CHROMIUM").as_deref() == Ok("1") {
            panic!("AAG_REQUIRE_CHROMIUM=1 but no chromium on PATH (apt-get install -y chromium)");
        }
        eprintln!("SKIPPED html_report_loads_every_image_in_headless_chromium: chromium not found (apt-get install -y chromium; set AAG_REQUIRE_CHROMIUM=1 to make this a failure)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut v = sample::sample_model_base(2, 200, 20, 5);
    v.objects
        .push(sample::sample_sphere_object("sphere", 3, 0.3, 5));
    std::fs::write(dir.path().join("report-input.json"), v.to_json()).unwrap();
    let report = dir.path().join("report");
    for f in render(&v, &ReportConfig::default()).unwrap() {
        let p = report.join(&f.path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, f.bytes).unwrap();
    }
    let pages = [
        ("index.html", 3usize),
        ("objects/object_1.html", 0),
        ("objects/object_2.html", 0),
        ("objects/sphere.html", 0),
    ];
    let profile = tempfile::tempdir().unwrap();
    for (page, min_imgs) in pages {
        // A copy of the page with the check script, beside the original so
        // relative links resolve the same way.
        let orig = report.join(page);
        let html = std::fs::read_to_string(&orig).unwrap();
        let checked = orig.with_file_name(format!(
            "check-{}",
            orig.file_name().unwrap().to_string_lossy()
        ));
        std::fs::write(
            &checked,
            html.replace("</body>", &format!("{CHECK_SCRIPT}</body>")),
        )
        .unwrap();
        let url = format!("file://{}", checked.display());
        let out = chromium(&bin, profile.path(), &["--dump-dom".into()], &url);
        let dom = String::from_utf8_lossy(&out.stdout);
        let (imgs, svgs, flat, broken) = parse_check(&dom).unwrap_or_else(|| {
            panic!(
                "{page}: no check result in the DOM; chromium stderr: {}",
                String::from_utf8_lossy(&out.stderr)
            )
        });
        assert!(
            imgs >= min_imgs,
            "{page}: {imgs} images, expected ≥ {min_imgs}"
        );
        assert!(svgs >= 1, "{page}: no inline SVG");
        assert_eq!(flat, 0, "{page}: {flat} SVGs of zero size");
        assert_eq!(broken, "[]", "{page}: broken images {broken}");
    }
    // The check itself sees a broken image (so the passes above mean
    // something): a page with a missing PNG.
    let bad = report.join("check-broken.html");
    std::fs::write(
        &bad,
        format!("<html><body><img src=\"nope.png\"><svg width=\"5\" height=\"5\"></svg>{CHECK_SCRIPT}</body></html>"),
    )
    .unwrap();
    let out = chromium(
        &bin,
        profile.path(),
        &["--dump-dom".into()],
        &format!("file://{}", bad.display()),
    );
    let (imgs, _, _, broken) =
        parse_check(&String::from_utf8_lossy(&out.stdout)).expect("check result");
    assert_eq!(imgs, 1);
    assert!(broken.contains("nope.png"), "{broken}");
    // A screenshot of the index: a PNG of the window size.
    let shot = dir.path().join("index.png");
    let out = chromium(
        &bin,
        profile.path(),
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1200,1600".into(),
        ],
        &format!("file://{}", report.join("index.html").display()),
    );
    assert!(
        shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&shot).unwrap();
    assert_eq!((img.width(), img.height()), (1200, 1600));
    if let Ok(keep) = std::env::var("AAG_KEEP_SCREENSHOT") {
        std::fs::copy(&shot, keep).unwrap();
    }
}

// ---------------------------------------------------------------------------
// Invariants over random inputs.

mod props {
    use super::*;
    use proptest::prelude::*;

    /// An object over classes {⟨0⟩, ⟨1⟩, ⟨2⟩} from raw labels (None =
    /// missing) and cleaned labels, with arbitrary (maybe invalid) aspects.
    fn object(
        raw: Vec<Option<u32>>,
        cleaned: Vec<u32>,
        aspects: Vec<(usize, usize, usize, usize)>,
    ) -> ObjectView {
        ObjectView {
            name: "p".into(),
            features: vec!["x".into()],
            raw: raw.iter().map(|r| r.map(|c| fv(&[c]))).collect(),
            cleaned: cleaned.iter().map(|&c| fv(&[c])).collect(),
            truth: None,
            aspects: aspects
                .into_iter()
                .enumerate()
                .map(|(id, (class_index, start, extent, nb))| AspectView {
                    id,
                    class_index,
                    start,
                    extent,
                    neighbours: vec![(nb, 1.0)],
                })
                .collect(),
            assoc: AssocView {
                classes: (0..3).map(|c| fv(&[c])).collect(),
                counts: vec![vec![1.0; 3]; 3],
            },
            metrics: vec![],
            census: vec![],
            sphere: None,
            json: None,
            views: None,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// One bar per run of equal observed labels in each panel.
        #[test]
        fn bars_equal_runs(labels in proptest::collection::vec((proptest::option::weighted(0.9, 0u32..3), 0u32..3), 1..60)) {
            let raw: Vec<Option<u32>> = labels.iter().map(|l| l.0).collect();
            let cleaned: Vec<u32> = labels.iter().map(|l| l.1).collect();
            let o = object(raw.clone(), cleaned.clone(), vec![]);
            let svg = to_svg(&ClassDistribution::new(&o)).unwrap();
            let runs_raw = aag::report::plots::runs(&raw).iter().filter(|r| r.2.is_some()).count();
            let runs_clean = aag::report::plots::runs(&cleaned).len();
            prop_assert_eq!(marks(&svg), runs_raw + runs_clean);
        }

        /// Whatever the aspects say, rendering returns Ok or an error: no panic.
        #[test]
        fn render_never_panics(
            g in 1usize..20,
            aspects in proptest::collection::vec((0usize..5, 0usize..25, 0usize..25, 0usize..5), 0..5),
        ) {
            let raw: Vec<Option<u32>> = (0..g).map(|j| Some((j % 3) as u32)).collect();
            let cleaned: Vec<u32> = (0..g).map(|j| (j / 4 % 3) as u32).collect();
            let v = view(vec![object(raw, cleaned, aspects)], vec![]);
            let cfg = ReportConfig { png: false, svg_files: false };
            match render(&v, &cfg) {
                Ok(files) => prop_assert!(files.iter().any(|f| f.path == Path::new("index.html"))),
                Err(e) => prop_assert!(e.is_bad_input(), "{}", e),
            }
        }
    }
}
