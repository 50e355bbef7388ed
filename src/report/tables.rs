//! Tables as Markdown and CSV: the model-base summary (Table I layout), the
//! error census (Table II), the data-set points of Figs. 12–14, and per
//! object its aspects, ASSOC_TABLE and metrics.
//!
//! CSV is written by hand (RFC 4180 quoting of a field that holds a comma,
//! quote or line break): the output is a handful of small tables and needs
//! nothing else of a CSV library.

use std::fmt::Write;

use super::model::{DataSetPoint, ObjectView, SummaryRow};

/// Quotes a CSV field when needed (RFC 4180).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn csv_line(fields: &[String]) -> String {
    let mut l = fields
        .iter()
        .map(|f| csv_field(f))
        .collect::<Vec<_>>()
        .join(",");
    l.push('\n');
    l
}

/// Escapes a Markdown table cell (pipes and line breaks).
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

fn md_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let _ = writeln!(
        out,
        "|{}|",
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for r in rows {
        let cells: Vec<String> = r.iter().map(|c| md_cell(c)).collect();
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
    out
}

/// A number as the tables print it: 2 decimals, no `-0.00`.
pub fn num(x: f64) -> String {
    let s = format!("{x:.2}");
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

fn summary_cells(rows: &[SummaryRow]) -> Vec<Vec<String>> {
    rows.iter()
        .map(|r| vec![r.name.clone(), num(r.mean), num(r.var), opt(r.paper)])
        .collect()
}

/// A summary table (Table I or II) in Markdown.
pub fn summary_markdown(title: &str, rows: &[SummaryRow]) -> String {
    format!(
        "### {}\n\n{}",
        md_cell(title),
        md_table(
            &["Parameter", "Mean", "Var.", "Paper (mean)"],
            &summary_cells(rows)
        )
    )
}

/// A summary table (Table I or II) as CSV.
pub fn summary_csv(rows: &[SummaryRow]) -> String {
    let mut out = csv_line(&["parameter", "mean", "var", "paper_mean"].map(String::from));
    for r in rows {
        out += &csv_line(&[
            r.name.clone(),
            r.mean.to_string(),
            r.var.to_string(),
            r.paper.map(|p| p.to_string()).unwrap_or_default(),
        ]);
    }
    out
}

/// The data-set points of Figs. 12–14 as CSV.
pub fn datasets_csv(points: &[DataSetPoint]) -> String {
    let mut out = csv_line(
        &[
            "data_set",
            "s_in",
            "s_out",
            "e",
            "aspects",
            "eta_in",
            "eta_out",
            "odb",
            "correctness",
            "err_redn",
        ]
        .map(String::from),
    );
    for (i, p) in points.iter().enumerate() {
        out += &csv_line(&[
            i.to_string(),
            p.s_in.to_string(),
            p.s_out.to_string(),
            p.e.to_string(),
            p.aspects.to_string(),
            p.eta_in.to_string(),
            p.eta_out.to_string(),
            p.odb.to_string(),
            p.correctness.to_string(),
            p.err_redn.to_string(),
        ]);
    }
    out
}

/// Rows of the aspects table: id, class index, class vector, start,
/// extent, sites, neighbours (`aN:w`).
pub fn aspect_rows(o: &ObjectView) -> Vec<Vec<String>> {
    let g = o.sites().max(1);
    o.aspects
        .iter()
        .map(|a| {
            let class = o
                .assoc
                .classes
                .get(a.class_index)
                .map(|v| v.to_string())
                .unwrap_or_default();
            let last = (a.start + a.extent + g - 1) % g;
            let nb = a
                .neighbours
                .iter()
                .map(|&(b, w)| {
                    let id = o.aspects.get(b).map(|x| x.id).unwrap_or(b);
                    format!("a{id}:{}", trim_num(w))
                })
                .collect::<Vec<_>>()
                .join(" ");
            vec![
                format!("a{}", a.id),
                a.class_index.to_string(),
                class,
                a.start.to_string(),
                a.extent.to_string(),
                format!("{}–{last}", a.start),
                nb,
            ]
        })
        .collect()
}

fn trim_num(w: f64) -> String {
    if w.fract() == 0.0 && w.abs() < 1e15 {
        format!("{w:.0}")
    } else {
        format!("{w:.3}")
    }
}

/// Header of the aspects table.
pub const ASPECT_HEADER: [&str; 7] = [
    "aspect",
    "class",
    "vector",
    "start",
    "extent",
    "sites",
    "neighbours (link weight)",
];

/// The aspects table in Markdown.
pub fn aspects_markdown(o: &ObjectView) -> String {
    md_table(&ASPECT_HEADER, &aspect_rows(o))
}

/// The aspects table as CSV.
pub fn aspects_csv(o: &ObjectView) -> String {
    let mut out = csv_line(&ASPECT_HEADER.map(String::from));
    for r in aspect_rows(o) {
        out += &csv_line(&r);
    }
    out
}

/// The ASSOC_TABLE as CSV: first column the observed class vector, then one
/// column per actual class.
pub fn assoc_csv(o: &ObjectView) -> String {
    let mut head = vec!["observed \\ actual".to_string()];
    head.extend(o.assoc.classes.iter().map(|v| v.to_string()));
    let mut out = csv_line(&head);
    for (v, row) in o.assoc.classes.iter().zip(&o.assoc.counts) {
        let mut r = vec![v.to_string()];
        r.extend(row.iter().map(|&x| trim_num(x)));
        out += &csv_line(&r);
    }
    out
}

/// (name, value) pairs as CSV.
pub fn pairs_csv(header: [&str; 2], pairs: &[(String, f64)]) -> String {
    let mut out = csv_line(&header.map(String::from));
    for (k, v) in pairs {
        out += &csv_line(&[k.clone(), v.to_string()]);
    }
    out
}

/// (name, value) pairs in Markdown.
pub fn pairs_markdown(header: [&str; 2], pairs: &[(String, f64)]) -> String {
    let rows: Vec<Vec<String>> = pairs
        .iter()
        .map(|(k, v)| vec![k.clone(), num(*v)])
        .collect();
    md_table(&header, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_when_needed() {
        assert_eq!(csv_field("S(I)"), "S(I)");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }

    #[test]
    fn summary_tables() {
        let rows = vec![SummaryRow {
            name: "S(I)".into(),
            mean: 138.854,
            var: 4.5,
            paper: Some(138.85),
        }];
        let md = summary_markdown("Table I", &rows);
        assert!(md.contains("| S(I) | 138.85 | 4.50 | 138.85 |"), "{md}");
        let csv = summary_csv(&rows);
        assert_eq!(
            csv,
            "parameter,mean,var,paper_mean\nS(I),138.854,4.5,138.85\n"
        );
        assert_eq!(num(-0.001), "0.00");
    }
}
