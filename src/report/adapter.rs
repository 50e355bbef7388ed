//! From the builder's documents (what `aag build` writes) to the report's
//! input: one [`ObjectView`] per AAG file, and the summary's Table I and II
//! rows; with many data sets (`aag demo`), their rows and scatter points.

use crate::aag::document::{file_stem, AagDocument, SummaryDocument};
use crate::aag::{AssocOutput, ErrorType, Link};
use crate::experiment::TableRow;
use crate::metrics::ModelBaseMetrics;

use super::model::{AspectView, AssocView, DataSetPoint, ModelBaseView, ObjectView, SummaryRow};

/// The report view of one AAG document.
pub fn object_view(doc: &AagDocument) -> ObjectView {
    let m = &doc.metrics;
    let mut metrics = vec![
        ("S(I)".to_string(), m.s_in),
        ("S(O)".into(), m.s_out),
        ("E".into(), m.e),
        ("aspect-candidates".into(), m.aspects_in as f64),
        ("aspects".into(), m.aspects as f64),
        ("η(I)".into(), m.eta_in.eta),
        ("η(O)".into(), m.eta_out.eta),
        ("O.D.B. (%)".into(), m.odb),
        ("missing views filled".into(), doc.filled.len() as f64),
    ];
    if let Some(t) = &m.truth {
        metrics.extend([
            ("site accuracy, raw (%)".to_string(), t.accuracy_raw),
            ("site accuracy, AAG (%)".into(), t.accuracy_out),
            ("true aspects".into(), t.aspects_truth as f64),
            ("aspect-count error, raw".into(), t.aspect_error_raw as f64),
            ("aspect-count error, AAG".into(), t.aspect_error_out as f64),
            ("boundary F1 ±2, raw".into(), t.boundary_f1_raw),
            ("boundary F1 ±2, AAG".into(), t.boundary_f1_out),
        ]);
    }
    ObjectView {
        name: doc.object.clone(),
        features: doc.features.clone(),
        raw: doc.raw.clone(),
        cleaned: doc.labels.clone(),
        truth: doc.truth.clone(),
        aspects: doc
            .aspects
            .iter()
            .map(|a| aspect_view(a.id, a.class_index.get(), a.start, a.extent, &a.neighbours))
            .collect(),
        assoc: assoc_view(&doc.assoc),
        metrics,
        census: census_view(&doc.census.percent),
        sphere: None,
        json: Some(format!("{}.aag.json", file_stem(&doc.object))),
        views: None,
    }
}

/// An aspect as the report shows it (1-DOF and 3-DOF alike).
fn aspect_view(
    id: usize,
    class_index: u32,
    start: usize,
    extent: usize,
    links: &[Link],
) -> AspectView {
    AspectView {
        id,
        class_index: class_index as usize,
        start,
        extent,
        neighbours: links.iter().map(|l| (l.aspect, l.weight)).collect(),
    }
}

/// The ASSOC_TABLE as the report shows it.
fn assoc_view(assoc: &AssocOutput) -> AssocView {
    AssocView {
        classes: assoc.classes.clone(),
        counts: assoc
            .counts
            .iter()
            .map(|r| r.iter().map(|&c| c as f64).collect())
            .collect(),
    }
}

/// The census rows (type name, percentage of sites).
fn census_view(percent: &[f64; 5]) -> Vec<(String, f64)> {
    ErrorType::ALL
        .iter()
        .map(|&t| (format!("Type {}", t.roman()), percent[t as usize]))
        .collect()
}

/// One scatter point of Figs. 12–14.
pub fn dataset_point(m: &ModelBaseMetrics, objects: usize) -> DataSetPoint {
    DataSetPoint {
        s_in: m.s_in,
        s_out: m.s_out,
        e: m.e,
        aspects: m.aspects as f64 / objects.max(1) as f64,
        eta_in: m.eta_in,
        eta_out: m.eta_out,
        odb: m.odb,
        correctness: m.correctness,
        err_redn: m.err_redn,
    }
}

fn rows(rows: &[TableRow]) -> Vec<SummaryRow> {
    rows.iter()
        .map(|r| SummaryRow {
            name: r.name.clone(),
            mean: r.mean,
            var: r.var,
            paper: r.paper.map(|p| p.0),
        })
        .collect()
}

/// The report view of a build: its objects, and Table I/II rows. With
/// `sets` (one entry per data set, as `aag demo` makes) the rows are mean
/// and variance over them and the scatter plots get one point per set;
/// otherwise the one data set of `summary` gives the rows (variance 0).
pub fn model_base_view(
    title: &str,
    summary: &SummaryDocument,
    docs: &[AagDocument],
    sets: Option<(&[ModelBaseMetrics], &[TableRow], &[TableRow])>,
) -> ModelBaseView {
    let objects: Vec<ObjectView> = docs.iter().map(object_view).collect();
    let (summary_rows, census_rows, datasets) = match sets {
        Some((ms, table, census)) => (
            rows(table),
            rows(census),
            ms.iter().map(|m| dataset_point(m, docs.len())).collect(),
        ),
        None => {
            let one = std::slice::from_ref(&summary.model_base);
            (
                rows(&crate::experiment::table_rows(
                    one,
                    &crate::paper::TABLE_I_MB1.map(|_| None),
                )),
                rows(&crate::experiment::census_rows(one, None)),
                vec![dataset_point(&summary.model_base, docs.len())],
            )
        }
    };
    let b = &summary.parameters.builder;
    let d = &summary.parameters.demerit;
    let parameters = vec![
        ("Θmin".to_string(), b.theta_min.to_string()),
        ("Θp".into(), b.theta_p.to_string()),
        ("N_min".into(), b.n_min.to_string()),
        ("T1".into(), b.t1.to_string()),
        ("T2".into(), b.t2.to_string()),
        ("T3".into(), b.t3.to_string()),
        ("T4".into(), b.t4.to_string()),
        ("decision rule".into(), format!("{:?}", b.decision_rule)),
        ("τ".into(), d.tau.to_string()),
        ("μ".into(), d.mu.to_string()),
        ("ν".into(), d.nu.to_string()),
        ("σ".into(), d.sigma.to_string()),
    ];
    ModelBaseView {
        title: title.to_string(),
        objects,
        summary_rows,
        census_rows,
        datasets,
        parameters,
    }
}

/// Cell (row, column) of each site of a geodesic sphere in the flattened
/// spherical array (Fig. 16): the 10 rhombi of Q×Q sites as squares in the
/// staircase net where they join edge to edge — north rhombus k at block
/// (4 − k, k), south rhombus k to its right at (4 − k, k + 1) — and the
/// poles as the top-left (N) and bottom-right (S) cells.
pub fn spherical_array_layout(sphere: &crate::viewspace::GeodesicSphere) -> Vec<(usize, usize)> {
    let q = sphere.frequency();
    let array = sphere.spherical_array();
    let mut layout = vec![(0, 0); sphere.len()];
    for (r, rh) in array.rhombi.iter().enumerate() {
        let k = r % 5;
        let (br, bc) = if r < 5 { (4 - k, k) } else { (4 - k, k + 1) };
        for (i, row) in rh.iter().enumerate() {
            for (j, &s) in row.iter().enumerate() {
                layout[s] = (br * q + i, bc * q + j);
            }
        }
    }
    layout[array.north] = (0, 0);
    layout[array.south] = (5 * q, 6 * q - 1);
    layout
}

/// The report view of a 3-DOF AAG (the first object of `out`): its
/// spherical array raw and cleaned, its aspects (with their link weights)
/// and ASSOC_TABLE, and `metrics`.
pub fn sphere_object_view(
    name: &str,
    features: &[String],
    out: &crate::aag::BuildOutput,
    sphere: &crate::viewspace::GeodesicSphere,
    metrics: Vec<(String, f64)>,
    census: [f64; 5],
) -> ObjectView {
    let empty = crate::aag::ObjectAag {
        object: String::new(),
        topology: crate::labels::Topology::Geodesic {
            frequency: sphere.frequency(),
        },
        raw: Vec::new(),
        labels: Vec::new(),
        labels_without_assoc: Vec::new(),
        aspects: Vec::new(),
        graph: Default::default(),
        census: Default::default(),
        stats: Default::default(),
    };
    let aag = out.objects.first().unwrap_or(&empty);
    let class = |c: crate::aag::ClassId| out.class(c).clone();
    ObjectView {
        name: name.to_string(),
        features: features.to_vec(),
        raw: aag.raw.iter().map(|&c| c.map(class)).collect(),
        cleaned: aag.labels.iter().map(|&c| class(c)).collect(),
        truth: None,
        aspects: aag
            .aspects
            .iter()
            .enumerate()
            .map(|(id, a)| {
                let links: Vec<Link> = aag.neighbours(id).collect();
                aspect_view(
                    id,
                    a.class_index.get(),
                    a.start as usize,
                    a.extent as usize,
                    &links,
                )
            })
            .collect(),
        assoc: assoc_view(&out.assoc.to_output(&out.classes)),
        metrics,
        census: census_view(&census),
        sphere: Some(super::model::SphereView {
            q: sphere.frequency(),
            classes: out.classes.clone(),
            raw: aag.raw.iter().map(|&c| c.map(|c| c.index())).collect(),
            cleaned: aag.labels.iter().map(|c| c.index()).collect(),
            layout: spherical_array_layout(sphere),
        }),
        json: None,
        views: None,
    }
}
