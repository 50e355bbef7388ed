//! A synthetic report input, for tests, benchmarks, documentation pictures
//! and `aag report --sample`: piecewise-constant true labels, raw data with
//! label noise, and an "AAG output" that is the truth with a few shifted
//! boundaries. It is NOT the AAG builder's output and its metrics are only
//! plausible numbers: it exists to exercise the drawing code with data of
//! the right shape. Deterministic for a seed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::model::{
    AspectView, AssocView, DataSetPoint, ModelBaseView, ObjectView, SphereView, SummaryRow,
};
use crate::labels::{FeatureScale, FeatureVector};
use crate::paper;

fn random_vector(rng: &mut ChaCha8Rng) -> FeatureVector {
    FeatureVector(vec![
        rng.random_range(0..6),
        rng.random_range(0..5),
        rng.random_range(0..3),
    ])
}

/// Circular runs of equal labels (first and last joined when equal), from
/// the run holding site 0: (start, extent, label index).
fn circular_runs(labels: &[usize]) -> Vec<(usize, usize, usize)> {
    crate::aag::candidates::circular_runs_from_zero(labels)
        .iter()
        .map(|r| (r.start, r.len, r.class))
        .collect()
}

/// The truth of a sample object: `n_aspects` runs of random lengths over
/// `g` sites from `pool`, and the run starts (`cuts`).
fn sample_truth(
    g: usize,
    n_aspects: usize,
    pool: &[FeatureVector],
    rng: &mut ChaCha8Rng,
) -> (Vec<FeatureVector>, Vec<usize>) {
    // Truth: n_aspects runs of random lengths.
    let mut cuts: Vec<usize> = (0..n_aspects - 1)
        .map(|_| rng.random_range(1..g.max(2)))
        .collect();
    cuts.sort_unstable();
    cuts.dedup();
    let mut truth = Vec::with_capacity(g);
    let mut k = 0;
    let mut cls = rng.random_range(0..pool.len());
    for j in 0..g {
        if k < cuts.len() && j == cuts[k] {
            k += 1;
            let mut next = rng.random_range(0..pool.len());
            if next == cls {
                next = (next + 1) % pool.len();
            }
            cls = next;
        }
        truth.push(pool[cls].clone());
    }
    (truth, cuts)
}

/// Raw data of a sample object: label noise (a neighbouring vector, runs
/// of 1–3 sites) and missing views on `truth`.
fn sample_raw(truth: &[FeatureVector], rng: &mut ChaCha8Rng) -> Vec<Option<FeatureVector>> {
    let g = truth.len();
    // Raw: label noise (a neighbouring vector, runs of 1–3 sites), missing views.
    let mut raw: Vec<Option<FeatureVector>> = truth.iter().cloned().map(Some).collect();
    let mut j = 0;
    while j < g {
        let u: f64 = rng.random();
        if u < 0.06 {
            let len = rng.random_range(1..4);
            let mut v = truth[j].clone();
            let f = rng.random_range(0..3);
            v.0[f] = if v.0[f] == 0 || rng.random::<bool>() {
                v.0[f] + 1
            } else {
                v.0[f] - 1
            };
            for s in raw.iter_mut().skip(j).take(len) {
                *s = Some(v.clone());
            }
            j += len;
        } else if u < 0.065 {
            raw[j] = None;
            j += 1;
        } else {
            j += 1;
        }
    }
    raw
}

/// The "AAG output" of a sample object: the truth with every boundary
/// shifted by −2..=2 sites.
fn shifted_boundaries(
    truth: &[FeatureVector],
    cuts: &[usize],
    rng: &mut ChaCha8Rng,
) -> Vec<FeatureVector> {
    let g = truth.len();
    // "AAG output": the truth with every boundary shifted by −2..=2 sites.
    let mut cleaned = truth.to_vec();
    for &c in cuts {
        let shift: i64 = rng.random_range(-2..=2);
        let (from, to) = if shift < 0 {
            (c.saturating_sub(shift.unsigned_abs() as usize), c)
        } else {
            (c, (c + shift as usize).min(g))
        };
        let fill = if shift < 0 {
            truth[c].clone()
        } else {
            truth[c.saturating_sub(1)].clone()
        };
        for s in cleaned.iter_mut().take(to).skip(from) {
            *s = fill.clone();
        }
    }
    cleaned
}

/// One synthetic object with `sites` sites (1-DOF).
pub fn sample_object(name: &str, sites: usize, rng: &mut ChaCha8Rng) -> ObjectView {
    let g = sites.max(1);
    let n_aspects = (g / 16).clamp(1, 14);
    let pool: Vec<FeatureVector> = (0..(n_aspects / 2 + 2))
        .map(|_| random_vector(rng))
        .collect();
    let (truth, cuts) = sample_truth(g, n_aspects, &pool, rng);
    let raw = sample_raw(&truth, rng);
    let cleaned = shifted_boundaries(&truth, &cuts, rng);
    // Class list of the ASSOC_TABLE: every vector seen.
    let mut classes: Vec<FeatureVector> = raw.iter().flatten().chain(&cleaned).cloned().collect();
    classes.sort();
    classes.dedup();
    let idx = |v: &FeatureVector| classes.binary_search(v).unwrap_or(0);
    let cleaned_idx: Vec<usize> = cleaned.iter().map(idx).collect();
    let runs = circular_runs(&cleaned_idx);
    let na = runs.len();
    let aspects: Vec<AspectView> = runs
        .iter()
        .enumerate()
        .map(|(i, &(start, extent, c))| AspectView {
            id: i,
            class_index: c,
            start,
            extent,
            neighbours: if na > 1 {
                let mut nb = vec![((i + na - 1) % na, 1.0)];
                if na > 2 {
                    nb.push(((i + 1) % na, 1.0));
                }
                nb
            } else {
                vec![]
            },
        })
        .collect();
    let mut counts = vec![vec![0.0; classes.len()]; classes.len()];
    for (r, c) in raw.iter().zip(&cleaned) {
        if let Some(r) = r {
            counts[idx(r)][idx(c)] += 1.0;
        }
    }
    let scale = FeatureScale::from_data(3, raw.iter().flatten());
    let smooth = |l: &[FeatureVector]| -> f64 {
        (0..g).map(|j| scale.distance(&l[j], &l[(j + 1) % g])).sum()
    };
    let raw_filled: Vec<FeatureVector> = raw
        .iter()
        .zip(&cleaned)
        .map(|(r, c)| r.clone().unwrap_or_else(|| c.clone()))
        .collect();
    let e: f64 = raw_filled
        .iter()
        .zip(&cleaned)
        .map(|(a, b)| scale.distance(a, b))
        .sum();
    let accuracy = crate::metrics::site_accuracy(&cleaned, &truth);
    let metrics = vec![
        ("S(I)".to_string(), smooth(&raw_filled)),
        ("S(O)".to_string(), smooth(&cleaned)),
        ("E(A)".to_string(), e),
        ("# aspects".to_string(), na as f64),
        ("site accuracy %".to_string(), accuracy),
    ];
    let census = paper::TABLE_II_ROWS
        .iter()
        .zip(paper::TABLE_II_MB1)
        .map(|(n, (m, _))| (n.to_string(), m * rng.random_range(0.5..1.5)))
        .collect();
    ObjectView {
        name: name.to_string(),
        features: vec!["h".into(), "v".into(), "c".into()],
        raw,
        cleaned,
        truth: Some(truth),
        aspects,
        assoc: AssocView { classes, counts },
        metrics,
        census,
        sphere: None,
        json: None,
        views: None,
    }
}

/// A synthetic spherical array with frequency `q` (10q²+2 sites): ten q×q
/// rhombi in two rows of five plus the two poles, classes in bands, `noise`
/// of the raw sites relabelled at random.
pub fn sample_sphere(q: usize, noise: f64, rng: &mut ChaCha8Rng) -> SphereView {
    let q = q.max(1);
    let n = 10 * q * q + 2;
    let n_classes = 8;
    let mut layout = Vec::with_capacity(n);
    let mut cleaned = Vec::with_capacity(n);
    for i in 0..10 * q * q {
        let k = i / (q * q);
        let (r, c) = ((i % (q * q)) / q, i % q);
        let row = r + (k % 2) * q;
        let col = c + (k / 2) * q + (k % 2) * (q / 2);
        layout.push((row, col));
        cleaned.push(((row * 3 / q.max(1)) * 2 + (col * 2 / (5 * q).max(1))) % n_classes);
    }
    layout.push((0, 5 * q + q / 2));
    cleaned.push(0);
    layout.push((2 * q - 1, 5 * q + q / 2));
    cleaned.push(n_classes - 1);
    let raw = cleaned
        .iter()
        .map(|&c| {
            if rng.random::<f64>() < noise {
                Some(rng.random_range(0..n_classes))
            } else {
                Some(c)
            }
        })
        .collect();
    let classes = (0..n_classes as u32)
        .map(|k| FeatureVector(vec![k % 4, k / 4, 0, 0, k + 1]))
        .collect();
    SphereView {
        q,
        classes,
        raw,
        cleaned,
        layout,
    }
}

fn mean_var(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (0.0, 0.0);
    }
    let m = xs.iter().sum::<f64>() / xs.len() as f64;
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / xs.len() as f64;
    (m, v)
}

/// A synthetic model base view: `objects` objects of `sites` sites and
/// `datasets` data-set points for Figs. 12–14.
pub fn sample_model_base(
    objects: usize,
    sites: usize,
    datasets: usize,
    seed: u64,
) -> ModelBaseView {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let objs: Vec<ObjectView> = (0..objects)
        .map(|i| sample_object(&format!("object_{}", i + 1), sites, &mut rng))
        .collect();
    let points: Vec<DataSetPoint> = (0..datasets)
        .map(|_| {
            let s_in = 138.85 + rng.random_range(-4.0..4.0);
            let k = (s_in - 138.85) / 4.0;
            DataSetPoint {
                s_in,
                s_out: 20.99 + 0.6 * k + rng.random_range(-0.8..0.8),
                e: 111.49 + 2.5 * k + rng.random_range(-2.0..2.0),
                aspects: 94.51 + 2.0 * k + rng.random_range(-2.0..2.0),
                eta_in: 242.84 + 5.0 * k + rng.random_range(-2.0..2.0),
                eta_out: 34.13 + rng.random_range(-1.2..1.2),
                odb: 29.47 + rng.random_range(-1.5..1.5),
                correctness: 91.91 + rng.random_range(-2.5..2.5),
                err_redn: 9.18 + rng.random_range(-1.5..1.5),
            }
        })
        .collect();
    let cols: [Vec<f64>; 9] = [
        points.iter().map(|p| p.s_in).collect(),
        points.iter().map(|p| p.s_out).collect(),
        points.iter().map(|p| p.e).collect(),
        points.iter().map(|p| p.aspects).collect(),
        points.iter().map(|p| p.eta_in).collect(),
        points.iter().map(|p| p.eta_out).collect(),
        points.iter().map(|p| p.odb).collect(),
        points.iter().map(|p| p.correctness).collect(),
        points.iter().map(|p| p.err_redn).collect(),
    ];
    let summary_rows = paper::TABLE_I_ROWS
        .iter()
        .zip(paper::TABLE_I_MB1.map(|p| p.map_or(f64::NAN, |p| p.0)))
        .zip(&cols)
        .map(|((name, paper), xs)| {
            let (mean, var) = mean_var(xs);
            SummaryRow {
                name: name.to_string(),
                mean,
                var,
                paper: Some(paper),
            }
        })
        .collect();
    let census_rows = paper::TABLE_II_ROWS
        .iter()
        .zip(paper::TABLE_II_MB1.map(|p| p.0))
        .enumerate()
        .map(|(k, (name, paper))| {
            let xs: Vec<f64> = objs
                .iter()
                .filter_map(|o| o.census.get(k).map(|c| c.1))
                .collect();
            let (mean, var) = mean_var(&xs);
            SummaryRow {
                name: name.to_string(),
                mean,
                var,
                paper: Some(paper),
            }
        })
        .collect();
    ModelBaseView {
        title: "Sample model base (synthetic report input)".into(),
        objects: objs,
        summary_rows,
        census_rows,
        datasets: points,
        parameters: vec![
            (
                "input".into(),
                "aag::report::sample (not an AAG build)".into(),
            ),
            ("seed".into(), seed.to_string()),
        ],
    }
}

/// A sample 3-DOF object: an [`ObjectView`] whose labels are the sphere's
/// class vectors, with its [`SphereView`].
pub fn sample_sphere_object(name: &str, q: usize, noise: f64, seed: u64) -> ObjectView {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = sample_sphere(q, noise, &mut rng);
    let raw: Vec<Option<FeatureVector>> = s
        .raw
        .iter()
        .map(|c| c.map(|c| s.classes[c].clone()))
        .collect();
    let cleaned: Vec<FeatureVector> = s.cleaned.iter().map(|&c| s.classes[c].clone()).collect();
    let nc = s.classes.len();
    let mut counts = vec![vec![0.0; nc]; nc];
    for (r, &c) in s.raw.iter().zip(&s.cleaned) {
        if let Some(r) = r {
            counts[*r][c] += 1.0;
        }
    }
    ObjectView {
        name: name.to_string(),
        features: ["c2", "c3", "c4", "c5", "f"].map(String::from).to_vec(),
        raw,
        cleaned,
        truth: None,
        aspects: Vec::new(),
        assoc: AssocView {
            classes: s.classes.clone(),
            counts,
        },
        metrics: vec![("noise %".into(), noise * 100.0)],
        census: Vec::new(),
        sphere: Some(s),
        json: None,
        views: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_is_valid_and_deterministic() {
        let a = sample_model_base(3, 200, 10, 7);
        a.validate().unwrap();
        assert_eq!(a, sample_model_base(3, 200, 10, 7));
        assert_ne!(a, sample_model_base(3, 200, 10, 8));
        let s = sample_sphere_object("s", 4, 0.3, 1);
        assert_eq!(s.raw.len(), 162);
        let v = ModelBaseView {
            objects: vec![s],
            ..a
        };
        v.validate().unwrap();
    }

    #[test]
    fn circular_runs_join_the_ends() {
        // 1 1 2 2 1 → the last run joins the first: (4, 3, 1), (2, 2, 2).
        assert_eq!(circular_runs(&[1, 1, 2, 2, 1]), vec![(4, 3, 1), (2, 2, 2)]);
        assert_eq!(circular_runs(&[5, 5]), vec![(0, 2, 5)]);
    }
}
