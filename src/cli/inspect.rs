//! `aag inspect`: a readable summary of an AAG file.

use std::collections::BTreeMap;
use std::path::PathBuf;

use aag::aag::document::{reads_format, AagDocument, AAG_FORMAT};
use aag::aag::ErrorType;
use aag::{io, Error};

use super::table::num;

/// Print a readable summary of an AAG file: aspects in order with their
/// extents, a one-line text Gantt chart, the census and the metrics.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  aag inspect out/plane_2.aag.json")]
pub struct InspectArgs {
    /// An AAG file written by `aag build`.
    #[arg(value_name = "AAG.json")]
    pub aag: PathBuf,
    /// Width of the text Gantt chart in characters; 10..=1000.
    #[arg(long, default_value_t = 100, value_parser = super::args::count::<10, 1000>)]
    pub width: usize,
}

/// Runs `aag inspect`.
pub fn run(args: InspectArgs) -> anyhow::Result<()> {
    let text = io::read_text(&args.aag)?;
    let doc: AagDocument = serde_json::from_str(&text)
        .map_err(|e| Error::bad_file(&args.aag, format!("not an AAG file: {e}")))?;
    if !reads_format(&doc.format) {
        return Err(Error::bad_file(
            &args.aag,
            format!("format `{}`, expected `{AAG_FORMAT}`", doc.format),
        )
        .into());
    }
    if doc.labels.is_empty() {
        return Err(
            Error::bad_file(&args.aag, "`labels` is empty: an AAG has at least one site").into(),
        );
    }
    print!("{}", render(&doc, args.width));
    Ok(())
}

/// The text of `aag inspect`.
pub fn render(doc: &AagDocument, width: usize) -> String {
    let g = doc.labels.len().max(1);
    // A letter per class, in order of first appearance.
    let mut letter: BTreeMap<&aag::ClassCandidate, char> = BTreeMap::new();
    let alphabet: Vec<char> = ('A'..='Z').chain('a'..='z').chain('0'..='9').collect();
    for a in &doc.aspects {
        let n = letter.len();
        letter
            .entry(&a.class)
            .or_insert(*alphabet.get(n).unwrap_or(&'?'));
    }
    let mut out = format!(
        "{}: {} sites, features ⟨{}⟩, {} aspects, {} classes{}\n\n",
        doc.object,
        doc.labels.len(),
        doc.features.join(" "),
        doc.aspects.len(),
        letter.len(),
        if doc.filled.is_empty() {
            String::new()
        } else {
            format!(", {} missing views filled", doc.filled.len())
        }
    );
    out.push_str("Gantt (one character ≈ ");
    out.push_str(&format!("{:.1} sites):\n", g as f64 / width as f64));
    let gantt: String = (0..width)
        .map(|k| {
            let s = (k * g) / width;
            letter
                .get(&doc.labels[s.min(g - 1)])
                .copied()
                .unwrap_or('?')
        })
        .collect();
    out.push_str(&format!("  |{gantt}|\n\n"));
    out.push_str("Aspects (id, class, first site, extent):\n");
    for a in &doc.aspects {
        out.push_str(&format!(
            "  {:>3}  {}  {:<16} start {:>4}  extent {:>4}\n",
            a.id,
            letter.get(&a.class).copied().unwrap_or('?'),
            a.class.to_string(),
            a.start,
            a.extent
        ));
    }
    let m = &doc.metrics;
    out.push_str(&format!(
        "\nMetrics: S(I) {}  S(O) {}  E {}  η(I) {}  η(O) {}  O.D.B. {}%  candidates {} → aspects {}\n",
        num(m.s_in),
        num(m.s_out),
        num(m.e),
        num(m.eta_in.eta),
        num(m.eta_out.eta),
        num(m.odb),
        m.aspects_in,
        m.aspects
    ));
    if let Some(t) = &m.truth {
        out.push_str(&format!(
            "Against truth: site accuracy {}% raw → {}% AAG; aspects {} true, error {} raw → {} AAG; boundary F1 {} raw → {} AAG\n",
            num(t.accuracy_raw),
            num(t.accuracy_out),
            t.aspects_truth,
            t.aspect_error_raw,
            t.aspect_error_out,
            num(t.boundary_f1_raw),
            num(t.boundary_f1_out)
        ));
    }
    out.push_str("Census (% of sites): ");
    let parts: Vec<String> = ErrorType::ALL
        .iter()
        .map(|&t| format!("{} {}", t.roman(), num(doc.census.percent[t as usize])))
        .collect();
    out.push_str(&parts.join("  "));
    out.push('\n');
    out
}
