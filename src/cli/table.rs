//! Plain-text tables for the terminal (Markdown pipe tables, readable as
//! text and pasteable into docs).

use aag::experiment::TableRow;

/// Formats a number compactly: two decimals, or "–" for NaN.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else {
        format!("{x:.2}")
    }
}

/// A Markdown table with aligned columns.
pub fn markdown(header: &[&str], rows: &[Vec<String>]) -> String {
    let n = header.len();
    let mut w: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (k, c) in r.iter().enumerate().take(n) {
            w[k] = w[k].max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        let mut s = String::from("|");
        for (k, c) in cells.iter().enumerate() {
            let pad = w[k] - c.chars().count();
            if k == 0 {
                s.push_str(&format!(" {c}{} |", " ".repeat(pad)));
            } else {
                s.push_str(&format!(" {}{c} |", " ".repeat(pad)));
            }
        }
        s.push('\n');
        s
    };
    let mut out = line(header.iter().map(|h| h.to_string()).collect());
    let mut sep = String::from("|");
    for (k, &wk) in w.iter().enumerate() {
        if k == 0 {
            sep.push_str(&format!(":{}|", "-".repeat(wk + 1)));
        } else {
            sep.push_str(&format!("{}:|", "-".repeat(wk + 1)));
        }
    }
    out.push_str(&sep);
    out.push('\n');
    for r in rows {
        out.push_str(&line(r.clone()));
    }
    out
}

/// Table I layout: row, mean, variance, and the paper's mean and variance.
pub fn summary_table(rows: &[TableRow], with_paper: bool) -> String {
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let mut v = vec![r.name.clone(), num(r.mean), num(r.var)];
            if with_paper {
                match r.paper {
                    Some((m, s)) => {
                        v.push(num(m));
                        v.push(num(s));
                    }
                    None => {
                        v.push("–".into());
                        v.push("–".into());
                    }
                }
            }
            v
        })
        .collect();
    if with_paper {
        markdown(
            &["Parameter", "Mean", "Var.", "Paper mean", "Paper var."],
            &body,
        )
    } else {
        markdown(&["Parameter", "Mean", "Var."], &body)
    }
}

/// A CSV table (RFC 4180 quoting of fields that need it).
pub fn csv(header: &[&str], rows: &[Vec<String>]) -> String {
    let line = |cells: Vec<String>| {
        let mut l = cells
            .iter()
            .map(|c| aag::report::tables::csv_field(c))
            .collect::<Vec<_>>()
            .join(",");
        l.push('\n');
        l
    };
    let mut out = line(header.iter().map(|h| h.to_string()).collect());
    for r in rows {
        out.push_str(&line(r.clone()));
    }
    out
}
