//! DOT (Graphviz) export of an aspect graph: one node per aspect, labelled
//! with its id, class vector and extent and filled with its class colour;
//! one undirected edge per pair of neighbouring aspects, labelled with the
//! link weight W (Section II). Written by hand: DOT is a few lines of text
//! and no crate is needed to print it.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::model::ObjectView;
use super::style::class_colour;

/// Escapes a DOT double-quoted string.
fn esc(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace('\n', "\\n")
}

fn weight(w: f64) -> String {
    if w.fract() == 0.0 && w.abs() < 1e15 {
        format!("{w:.0}")
    } else {
        format!("{w:.3}")
    }
}

/// The aspect graph of `o` as a DOT `graph`. An edge listed by both of its
/// aspects is written once, with the larger of the two weights.
pub fn to_dot(o: &ObjectView) -> String {
    let axis = o.class_axis();
    let mut out = String::new();
    let _ = writeln!(out, "graph \"{}\" {{", esc(&o.name));
    let _ = writeln!(
        out,
        "  graph [label=\"{} — AAG, {} aspects\", labelloc=t, fontname=\"DejaVu Sans\"];",
        esc(&o.name),
        o.aspects.len()
    );
    let _ = writeln!(
        out,
        "  node [shape=box, style=\"rounded,filled\", fontname=\"DejaVu Sans\"];"
    );
    let _ = writeln!(out, "  edge [fontname=\"DejaVu Sans\"];");
    for a in &o.aspects {
        let v = o.assoc.classes.get(a.class_index);
        let colour = v
            .and_then(|v| axis.binary_search(v).ok())
            .map(|i| {
                let c = class_colour(i);
                format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
            })
            .unwrap_or_else(|| "#DDDDDD".into());
        let label = format!(
            "a{}\nclass {} {}\nθ = {} (from site {})",
            a.id,
            a.class_index,
            v.map(|v| v.to_string()).unwrap_or_default(),
            a.extent,
            a.start
        );
        let _ = writeln!(
            out,
            "  a{} [label=\"{}\", fillcolor=\"{colour}\"];",
            a.id,
            esc(&label)
        );
    }
    let mut edges: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for a in &o.aspects {
        for &(b, w) in &a.neighbours {
            let Some(bid) = o.aspects.get(b).map(|x| x.id) else {
                continue;
            };
            if bid == a.id {
                continue;
            }
            let key = (a.id.min(bid), a.id.max(bid));
            let e = edges.entry(key).or_insert(w);
            *e = e.max(w);
        }
    }
    for ((x, y), w) in edges {
        let _ = writeln!(out, "  a{x} -- a{y} [label=\"{}\"];", weight(w));
    }
    out.push_str("}\n");
    out
}
