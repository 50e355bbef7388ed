//! The self-contained HTML report: an index (Table I, Table II, Figs.
//! 12–14, the objects) and one page per object (plots, aspects,
//! ASSOC_TABLE, metrics). Plots are inline SVG; the only external
//! references are relative links to files of the same report (PNG
//! thumbnails, CSV, DOT, JSON); the views of a run from images are
//! embedded `data:` PNGs. No scripts, no network. HTML is printed by
//! hand: a template engine would add a dependency for a few pages of fixed
//! layout.

use std::fmt::Write;

use super::model::{ModelBaseView, ObjectView, SummaryRow, ViewThumbnails};
use super::style::class_colour;
use super::tables::{aspect_rows, num, ASPECT_HEADER};

/// Escapes text for HTML element content and attribute values.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

const CSS: &str = "body{font-family:'DejaVu Sans',sans-serif;margin:24px auto;max-width:1100px;color:#222;padding:0 12px}\
h1{font-size:1.6em}h2{font-size:1.25em;margin-top:1.6em;border-bottom:1px solid #ddd}\
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}\
th{background:#f3f3f3;white-space:nowrap}td:first-child,th:first-child{text-align:left}\
.fig svg{max-width:100%;height:auto;display:block;margin:8px 0}\
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(330px,1fr));gap:8px}\
.grid svg{max-width:100%;height:auto}\
.grid2{display:grid;grid-template-columns:repeat(auto-fill,minmax(480px,1fr));gap:8px}.thumb{width:320px;height:auto;border:1px solid #ddd}\
.note{color:#666;font-size:.9em}.scroll{overflow-x:auto}\
.strip{display:flex;flex-wrap:wrap;gap:2px}.strip img{width:40px;height:auto;border-bottom:5px solid;display:block}\
.strip span{width:40px;height:30px;border-bottom:5px solid;background:#eee;display:block}\
.aspects{display:flex;flex-wrap:wrap;gap:10px}.aspects figure{margin:0;width:170px;font-size:.85em}\
.aspects img{width:160px;height:auto;border:4px solid;display:block}";

fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        esc(title)
    )
}

/// Strips the XML prolog plotters may emit so the SVG can sit inline.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

fn summary_table(rows: &[SummaryRow], first: &str) -> String {
    if rows.is_empty() {
        return "<p class=\"note\">No rows.</p>\n".into();
    }
    let mut o = format!(
        "<table>\n<tr><th>{}</th><th>Mean</th><th>Var.</th><th>Paper (mean)</th></tr>\n",
        esc(first)
    );
    for r in rows {
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&r.name),
            num(r.mean),
            num(r.var),
            r.paper.map(num).unwrap_or_default()
        );
    }
    o.push_str("</table>\n");
    o
}

fn pairs_table(header: [&str; 2], pairs: &[(String, f64)]) -> String {
    if pairs.is_empty() {
        return "<p class=\"note\">None.</p>\n".into();
    }
    let mut o = format!(
        "<table>\n<tr><th>{}</th><th>{}</th></tr>\n",
        esc(header[0]),
        esc(header[1])
    );
    for (k, v) in pairs {
        let _ = writeln!(o, "<tr><td>{}</td><td>{}</td></tr>", esc(k), num(*v));
    }
    o.push_str("</table>\n");
    o
}

/// What the index page needs besides the view.
pub struct IndexParts<'a> {
    /// Inline SVG of each scatter plot of Figs. 12–14.
    pub scatter_svgs: &'a [String],
    /// Per object: page file name (relative to the index) and thumbnail
    /// PNG (relative), if written.
    pub objects: Vec<(String, Option<String>)>,
    /// Whether PNG copies of the figures were written.
    pub png: bool,
}

/// The index page.
pub fn index_page(v: &ModelBaseView, parts: &IndexParts<'_>) -> String {
    let mut b = String::new();
    let _ = writeln!(b, "<h1>{}</h1>", esc(&v.title));
    let _ = writeln!(
        b,
        "<p>{} objects, {} data sets. Input: <a href=\"report-input.json\">report-input.json</a>. \
Tables: <a href=\"summary.md\">summary.md</a>, <a href=\"summary.csv\">summary.csv</a>, \
<a href=\"census.md\">census.md</a>, <a href=\"census.csv\">census.csv</a>, \
<a href=\"datasets.csv\">datasets.csv</a>.</p>",
        v.objects.len(),
        v.datasets.len()
    );
    if !v.parameters.is_empty() {
        b.push_str("<h2>Parameters</h2>\n<table>\n");
        for (k, val) in &v.parameters {
            let _ = writeln!(b, "<tr><td>{}</td><td>{}</td></tr>", esc(k), esc(val));
        }
        b.push_str("</table>\n");
    }
    b.push_str("<h2>Summary (Table I layout)</h2>\n");
    b.push_str(&summary_table(&v.summary_rows, "Parameter"));
    b.push_str("<h2>Error census (Table II layout, percent of sites)</h2>\n");
    b.push_str(&summary_table(&v.census_rows, "Error type"));
    b.push_str("<h2>Figs. 12–14: one point per data set</h2>\n<div class=\"grid2 fig\">\n");
    for s in parts.scatter_svgs {
        b.push_str(inline_svg(s));
        b.push('\n');
    }
    b.push_str("</div>\n");
    if parts.png {
        b.push_str(
            "<p class=\"note\">PNG copies: <a href=\"figs/figs12-14.png\">figs12-14.png</a>.</p>\n",
        );
    }
    b.push_str("<h2>Objects</h2>\n");
    // The union of metric names, in first-seen order.
    let mut names: Vec<&str> = Vec::new();
    for o in &v.objects {
        for (k, _) in &o.metrics {
            if !names.contains(&k.as_str()) {
                names.push(k);
            }
        }
    }
    b.push_str("<div class=\"scroll\"><table>\n<tr><th>Object</th><th>Sites</th><th>Missing</th><th>Aspects</th>");
    for n in &names {
        let _ = write!(b, "<th>{}</th>", esc(n));
    }
    b.push_str("</tr>\n");
    for (o, (href, _)) in v.objects.iter().zip(&parts.objects) {
        let _ = write!(
            b,
            "<tr><td><a href=\"{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td>",
            esc(href),
            esc(&o.name),
            o.sites(),
            o.raw.iter().filter(|s| s.is_none()).count(),
            o.aspects.len()
        );
        for n in &names {
            let val = o.metrics.iter().find(|(k, _)| k == n).map(|(_, x)| num(*x));
            let _ = write!(b, "<td>{}</td>", val.unwrap_or_default());
        }
        b.push_str("</tr>\n");
    }
    b.push_str("</table></div>\n");
    if parts.objects.iter().any(|(_, t)| t.is_some()) {
        b.push_str("<div class=\"grid\">\n");
        for (o, (href, thumb)) in v.objects.iter().zip(&parts.objects) {
            if let Some(t) = thumb {
                let _ = writeln!(
                    b,
                    "<a href=\"{}\"><img class=\"thumb\" src=\"{}\" alt=\"class distribution of {}\"></a>",
                    esc(href),
                    esc(t),
                    esc(&o.name)
                );
            }
        }
        b.push_str("</div>\n");
    }
    page(&v.title, &b)
}

/// The figures of one object page, as inline SVG.
pub struct ObjectFigures<'a> {
    /// Class distribution (Figs. 10/11), when drawn.
    pub class_distribution: Option<&'a str>,
    /// Gantt chart, when drawn.
    pub gantt: Option<&'a str>,
    /// Spherical array, when the object has one.
    pub sphere: Option<&'a str>,
    /// ASSOC_TABLE heat map.
    pub assoc: &'a str,
}

/// Largest ASSOC_TABLE printed as an HTML table (bigger ones: CSV only).
pub const MAX_HTML_ASSOC: usize = 30;

/// The views of an object: a strip of every site's thumbnail underlined
/// in its AAG class colour (the colours of the figures), then one
/// representative view (the middle site) per aspect. Thumbnails are
/// embedded as `data:` URIs (validated base64), so the page stays
/// self-contained.
fn views_section(o: &ObjectView, v: &ViewThumbnails) -> String {
    let axis = o.class_axis();
    let colour = |fv: &crate::labels::FeatureVector| {
        let c = class_colour(axis.binary_search(fv).unwrap_or(0));
        format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
    };
    let img = |j: usize| v.png_base64.get(j).cloned().flatten();
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h2>Views</h2>\n<p class=\"note\">All {} views in turntable order, underlined in the colour of their AAG class (as in the figures below); hover for the labels.</p>\n<div class=\"strip\">",
        o.sites()
    );
    for (j, c) in o.cleaned.iter().enumerate() {
        let raw = o.raw[j]
            .as_ref()
            .map(|r| r.to_string())
            .unwrap_or_else(|| "missing".into());
        let title = format!("site {j}: raw {raw}, AAG {c}");
        match img(j) {
            Some(d) => {
                let _ = writeln!(
                    b,
                    "<img src=\"data:image/png;base64,{d}\" style=\"border-color:{}\" title=\"{}\" alt=\"view {j}\">",
                    colour(c),
                    esc(&title)
                );
            }
            None => {
                let _ = writeln!(
                    b,
                    "<span style=\"border-color:{}\" title=\"{} (no image)\"></span>",
                    colour(c),
                    esc(&title)
                );
            }
        }
    }
    b.push_str("</div>\n<h2>One view per aspect</h2>\n<div class=\"aspects\">\n");
    let g = o.sites();
    for a in &o.aspects {
        let mid = (a.start + a.extent / 2) % g.max(1);
        let class = &o.cleaned[a.start % g.max(1)];
        let _ = write!(b, "<figure>");
        match img(mid) {
            Some(d) => {
                let _ = write!(
                    b,
                    "<img src=\"data:image/png;base64,{d}\" style=\"border-color:{}\" alt=\"aspect {} view {mid}\">",
                    colour(class),
                    a.id
                );
            }
            None => b.push_str("<p class=\"note\">(no image)</p>"),
        }
        let end = (a.start + a.extent - 1) % g.max(1);
        let _ = writeln!(
            b,
            "<figcaption>aspect {}: {}, sites {}–{end} ({} views), shown: {mid}</figcaption></figure>",
            a.id,
            esc(&class.to_string()),
            a.start,
            a.extent
        );
    }
    b.push_str("</div>\n");
    b
}

/// One object's page. `dir` is the folder (relative to the page) holding
/// the object's CSV, DOT and PNG files.
pub fn object_page(
    title: &str,
    o: &ObjectView,
    figs: &ObjectFigures<'_>,
    dir: &str,
    png: bool,
) -> String {
    let mut b = String::new();
    let d = esc(dir);
    let _ = writeln!(
        b,
        "<p><a href=\"../index.html\">← {}</a></p>\n<h1>{}</h1>",
        esc(title),
        esc(&o.name)
    );
    let missing = o.raw.iter().filter(|s| s.is_none()).count();
    let _ = write!(
        b,
        "<p>{} sites, features ⟨{}⟩, {} aspects, {} class-candidates",
        o.sites(),
        esc(&o.features.join(" ")),
        o.aspects.len(),
        o.assoc.classes.len()
    );
    if missing > 0 {
        let _ = write!(
            b,
            "; <strong>{missing} missing site(s)</strong> (no view; filled by the builder)"
        );
    }
    b.push_str(".</p>\n<p>Files: ");
    let _ = write!(
        b,
        "<a href=\"{d}/aspects.csv\">aspects.csv</a>, <a href=\"{d}/aspects.md\">aspects.md</a>, \
<a href=\"{d}/assoc.csv\">assoc.csv</a>, <a href=\"{d}/metrics.csv\">metrics.csv</a>, \
<a href=\"{d}/graph.dot\">graph.dot</a>"
    );
    if let Some(j) = &o.json {
        let _ = write!(b, ", <a href=\"../../{}\">JSON</a>", esc(j));
    }
    b.push_str(".</p>\n");
    if let Some(v) = &o.views {
        b.push_str(&views_section(o, v));
    }
    b.push_str("<h2>Metrics</h2>\n");
    b.push_str(&pairs_table(["Metric", "Value"], &o.metrics));
    if !o.census.is_empty() {
        b.push_str("<h2>Error census of the raw data (percent of sites)</h2>\n");
        b.push_str(&pairs_table(["Type", "Percent"], &o.census));
    }
    let fig = |b: &mut String, head: &str, svg: &str, file: &str| {
        let _ = writeln!(b, "<h2>{}</h2>\n<div class=\"fig\">", esc(head));
        b.push_str(inline_svg(svg));
        b.push_str("\n</div>\n");
        if png {
            let _ = writeln!(
                b,
                "<p class=\"note\"><a href=\"{d}/{file}.png\">PNG</a> · <a href=\"{d}/{file}.svg\">SVG</a></p>"
            );
        }
    };
    if let Some(s) = figs.sphere {
        fig(&mut b, "Spherical array (Fig. 16)", s, "sphere");
    }
    if let Some(s) = figs.class_distribution {
        fig(
            &mut b,
            "Class distribution (Figs. 10/11): raw above, AAG below",
            s,
            "class-distribution",
        );
    }
    if let Some(s) = figs.gantt {
        fig(&mut b, "Gantt chart (Fig. 1(c))", s, "gantt");
    }
    fig(&mut b, "ASSOC_TABLE", figs.assoc, "assoc");
    let n = o.assoc.classes.len();
    if n > 0 && n <= MAX_HTML_ASSOC {
        b.push_str("<div class=\"scroll\"><table>\n<tr><th>observed \\ actual</th>");
        for (i, v) in o.assoc.classes.iter().enumerate() {
            let _ = write!(b, "<th>{i} {}</th>", esc(&v.to_string()));
        }
        b.push_str("</tr>\n");
        for (i, (v, row)) in o.assoc.classes.iter().zip(&o.assoc.counts).enumerate() {
            let _ = write!(b, "<tr><th>{i} {}</th>", esc(&v.to_string()));
            for x in row {
                if *x == 0.0 {
                    b.push_str("<td></td>");
                } else {
                    let _ = write!(b, "<td>{}</td>", esc(&trim(*x)));
                }
            }
            b.push_str("</tr>\n");
        }
        b.push_str("</table></div>\n");
    } else if n > MAX_HTML_ASSOC {
        let _ = writeln!(
            b,
            "<p class=\"note\">{n} classes: the full table is in <a href=\"{d}/assoc.csv\">assoc.csv</a>.</p>"
        );
    }
    if !o.aspects.is_empty() {
        b.push_str("<h2>Aspects</h2>\n<div class=\"scroll\"><table>\n<tr>");
        for h in ASPECT_HEADER {
            let _ = write!(b, "<th>{}</th>", esc(h));
        }
        b.push_str("</tr>\n");
        for r in aspect_rows(o) {
            b.push_str("<tr>");
            for c in r {
                let _ = write!(b, "<td>{}</td>", esc(&c));
            }
            b.push_str("</tr>\n");
        }
        b.push_str("</table></div>\n");
    }
    page(&format!("{} — {}", o.name, title), &b)
}

fn trim(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(
            esc("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }
}
