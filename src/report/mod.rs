//! The report stage: raw versus cleaned aspect data as pictures and tables.
//!
//! Input is a [`ModelBaseView`] (see [`model`]); output is a list of
//! [`ReportFile`]s (relative path + bytes) that the caller writes, so this
//! module does no file-system IO. The layout under the report folder:
//!
//! ```text
//! index.html                   Table I, Table II, Figs. 12–14, objects
//! summary.{md,csv} census.{md,csv} datasets.csv
//! figs/<fig>.{svg,png}         the six scatter plots; figs12-14.png (grid)
//! objects/<slug>.html          one page per object
//! objects/<slug>/              class-distribution, gantt, assoc, sphere
//!                              (.svg/.png), aspects.{csv,md}, assoc.csv,
//!                              metrics.csv, graph.dot
//! ```
//!
//! Output is deterministic: the same view gives byte-identical files.

pub mod adapter;
pub mod dot;
pub mod html;
pub mod model;
pub mod plots;
pub mod raster;
pub mod sample;
pub mod style;
pub mod tables;

use std::collections::BTreeSet;
use std::path::PathBuf;

use rayon::prelude::*;

pub use model::{
    AspectView, AssocView, DataSetPoint, ModelBaseView, ObjectView, SphereView, SummaryRow,
};

use crate::error::Result;
use plots::{paper_scatters, AssocHeatMap, ClassDistribution, Gantt, ScatterGrid, SphereArray};
use style::{to_png, to_svg};

/// What to write besides the HTML pages and tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReportConfig {
    /// Also write every figure as PNG (and thumbnails on the index).
    pub png: bool,
    /// Also write each figure as a separate SVG file.
    pub svg_files: bool,
}

impl Default for ReportConfig {
    fn default() -> Self {
        ReportConfig {
            png: true,
            svg_files: true,
        }
    }
}

/// One output file, relative to the report folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFile {
    /// Relative path, e.g. `objects/plane_2.html`.
    pub path: PathBuf,
    /// Contents.
    pub bytes: Vec<u8>,
}

fn file(path: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) -> ReportFile {
    ReportFile {
        path: path.into(),
        bytes: bytes.into(),
    }
}

/// File-name-safe, unique names for the objects: characters other than
/// ASCII letters, digits, `-`, `_` become `_`; a clash gets `-2`, `-3`, ….
pub fn slugs(names: &[&str]) -> Vec<String> {
    let mut used = BTreeSet::new();
    names
        .iter()
        .map(|n| {
            let mut base: String = n
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            if base.is_empty() || base.starts_with('.') {
                base.insert(0, 'o');
            }
            let mut s = base.clone();
            let mut k = 2;
            while !used.insert(s.to_ascii_lowercase()) {
                s = format!("{base}-{k}");
                k += 1;
            }
            s
        })
        .collect()
}

/// Renders one figure to its SVG text plus the optional SVG and PNG files.
fn figure(
    fig: &impl style::Figure,
    stem: &str,
    cfg: &ReportConfig,
    out: &mut Vec<ReportFile>,
) -> Result<String> {
    let svg = to_svg(fig)?;
    if cfg.svg_files {
        out.push(file(format!("{stem}.svg"), svg.clone()));
    }
    if cfg.png {
        out.push(file(format!("{stem}.png"), to_png(fig)?));
    }
    Ok(svg)
}

fn object_files(
    view: &ModelBaseView,
    o: &ObjectView,
    slug: &str,
    cfg: &ReportConfig,
) -> Result<Vec<ReportFile>> {
    let mut out = Vec::new();
    let dir = format!("objects/{slug}");
    let (cd, gantt) = if o.sphere.is_some() {
        (None, None)
    } else {
        let cd = figure(
            &ClassDistribution::new(o),
            &format!("{dir}/class-distribution"),
            cfg,
            &mut out,
        )?;
        let gantt = if o.aspects.is_empty() {
            None
        } else {
            Some(figure(
                &Gantt::new(o),
                &format!("{dir}/gantt"),
                cfg,
                &mut out,
            )?)
        };
        (Some(cd), gantt)
    };
    let sphere = match &o.sphere {
        Some(s) => Some(figure(
            &SphereArray {
                name: &o.name,
                sphere: s,
            },
            &format!("{dir}/sphere"),
            cfg,
            &mut out,
        )?),
        None => None,
    };
    let assoc = figure(
        &AssocHeatMap { obj: o },
        &format!("{dir}/assoc"),
        cfg,
        &mut out,
    )?;
    let page = html::object_page(
        &view.title,
        o,
        &html::ObjectFigures {
            class_distribution: cd.as_deref(),
            gantt: gantt.as_deref(),
            sphere: sphere.as_deref(),
            assoc: &assoc,
        },
        slug,
        cfg.png,
    );
    out.push(file(format!("objects/{slug}.html"), page));
    out.push(file(format!("{dir}/aspects.csv"), tables::aspects_csv(o)));
    out.push(file(
        format!("{dir}/aspects.md"),
        tables::aspects_markdown(o),
    ));
    out.push(file(format!("{dir}/assoc.csv"), tables::assoc_csv(o)));
    out.push(file(
        format!("{dir}/metrics.csv"),
        tables::pairs_csv(["metric", "value"], &o.metrics),
    ));
    out.push(file(format!("{dir}/graph.dot"), dot::to_dot(o)));
    Ok(out)
}

/// The name of the copy of the report's input inside the report folder.
pub const INPUT_COPY: &str = "report-input.json";

/// Renders the whole report of a model base (objects in parallel). The
/// view is validated first, so bad input is an error, never a panic.
pub fn render(view: &ModelBaseView, cfg: &ReportConfig) -> Result<Vec<ReportFile>> {
    view.validate()?;
    let names: Vec<&str> = view.objects.iter().map(|o| o.name.as_str()).collect();
    let slugs = slugs(&names);
    let per_object: Vec<Vec<ReportFile>> = view
        .objects
        .par_iter()
        .zip(slugs.par_iter())
        .map(|(o, s)| object_files(view, o, s, cfg))
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    let scatters = paper_scatters(&view.datasets);
    let mut scatter_svgs = Vec::new();
    for (stem, s) in &scatters {
        scatter_svgs.push(figure(s, &format!("figs/{stem}"), cfg, &mut out)?);
    }
    if cfg.png {
        let grid = ScatterGrid {
            plots: scatters.into_iter().map(|(_, s)| s).collect(),
            cols: 3,
            cell: (520, 400),
        };
        out.push(file("figs/figs12-14.png", to_png(&grid)?));
    }
    let index_objects = view
        .objects
        .iter()
        .zip(&slugs)
        .map(|(o, s)| {
            let thumb = if cfg.png {
                Some(if o.sphere.is_some() {
                    format!("objects/{s}/sphere.png")
                } else {
                    format!("objects/{s}/class-distribution.png")
                })
            } else {
                None
            };
            (format!("objects/{s}.html"), thumb)
        })
        .collect();
    let index = html::index_page(
        view,
        &html::IndexParts {
            scatter_svgs: &scatter_svgs,
            objects: index_objects,
            png: cfg.png,
        },
    );
    out.push(file("index.html", index));
    out.push(file(
        "summary.md",
        tables::summary_markdown(
            &format!("{}: summary (Table I layout)", view.title),
            &view.summary_rows,
        ),
    ));
    out.push(file("summary.csv", tables::summary_csv(&view.summary_rows)));
    out.push(file(
        "census.md",
        tables::summary_markdown(
            &format!(
                "{}: error census, percent of sites (Table II layout)",
                view.title
            ),
            &view.census_rows,
        ),
    ));
    out.push(file("census.csv", tables::summary_csv(&view.census_rows)));
    out.push(file("datasets.csv", tables::datasets_csv(&view.datasets)));
    // The input travels with the report, so the index's link holds
    // wherever the report is written (`aag report --out elsewhere`).
    out.push(file(INPUT_COPY, view.to_json()));
    out.extend(per_object.into_iter().flatten());
    Ok(out)
}
