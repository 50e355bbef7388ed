//! The paper's noise injection for the 3-DOF experiments (Section IV-B):
//! k% of the sites are chosen at random, and every feature of a chosen
//! site is replaced by a uniform random integer in the range of that
//! feature's observed values.
//!
//! "Chosen" is exact: [`NoisyData::chosen`] lists the round(k·G/100)
//! distinct sites whose vectors were redrawn. A redrawn vector may equal
//! the old one (the draw does not avoid it, as in the paper), so the sites
//! that *differ* are a subset of the chosen ones; every other site is left
//! untouched.

use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::labels::{Feature, FeatureVector, RawAspectData};

/// Noisy raw aspect data and the sites chosen for it.
#[derive(Debug, Clone, PartialEq)]
pub struct NoisyData {
    /// The data with the chosen sites redrawn; `truth` is the clean data.
    pub data: RawAspectData,
    /// The chosen sites, ascending.
    pub chosen: Vec<usize>,
}

/// Injects `percent`% noise into `clean` (0 ≤ percent ≤ 100) with `seed`.
pub fn inject_noise(clean: &RawAspectData, percent: f64, seed: u64) -> Result<NoisyData> {
    if !(0.0..=100.0).contains(&percent) {
        return Err(Error::Config {
            name: "noise",
            reason: format!("a noise level is a percentage in 0..=100, got {percent}"),
        });
    }
    clean.validate()?;
    let g = clean.len();
    let n = clean.features.len();
    let mut lo = vec![Feature::MAX; n];
    let mut hi = vec![0; n];
    for v in clean.sites.iter().flatten() {
        for (k, &x) in v.0.iter().enumerate() {
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    let count = ((percent / 100.0) * g as f64).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut chosen = sample(&mut rng, g, count.min(g)).into_vec();
    chosen.sort_unstable();
    let mut data = clean.clone();
    for &s in &chosen {
        let v: Vec<Feature> = (0..n).map(|k| rng.random_range(lo[k]..=hi[k])).collect();
        data.sites[s] = Some(FeatureVector(v));
    }
    if data.truth.is_none() {
        data.truth = Some(
            clean
                .sites
                .iter()
                .map(|s| s.clone().unwrap_or_default())
                .collect(),
        );
    }
    let mut source = serde_json::Map::new();
    if let Some(serde_json::Value::Object(m)) = &clean.source {
        source = m.clone();
    }
    source.insert(
        "noise".into(),
        serde_json::json!({ "percent": percent, "seed": seed, "chosen": chosen.len() }),
    );
    data.source = Some(serde_json::Value::Object(source));
    Ok(NoisyData { data, chosen })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::labels::Topology;

    fn clean(g: usize) -> RawAspectData {
        // Feature 0 ranges over 2..=5, feature 1 is constant 7.
        RawAspectData {
            object: "o".into(),
            features: vec!["a".into(), "b".into()],
            topology: Topology::Circle { sites: g },
            sites: (0..g)
                .map(|i| Some(FeatureVector(vec![2 + (i % 4) as u32, 7])))
                .collect(),
            truth: None,
            directions: None,
            source: None,
        }
    }

    #[test]
    fn changes_exactly_the_chosen_sites() {
        let c = clean(1962);
        let nd = inject_noise(&c, 10.0, 42).unwrap();
        // round(0.10 · 1962) = 196 distinct sites.
        assert_eq!(nd.chosen.len(), 196);
        assert!(nd.chosen.windows(2).all(|w| w[0] < w[1]));
        let mut changed = 0;
        for s in 0..c.len() {
            let (old, new) = (&c.sites[s], &nd.data.sites[s]);
            if nd.chosen.binary_search(&s).is_err() {
                assert_eq!(old, new, "unchosen site {s} changed");
            } else {
                let v = new.as_ref().unwrap();
                assert!((2..=5).contains(&v.0[0]) && v.0[1] == 7, "{v:?}");
                changed += usize::from(old != new);
            }
        }
        // Feature 0 has 4 values, so a redraw keeps the old vector with
        // probability 1/4: about 147 of 196 change; far from 0 and 196.
        assert!((100..196).contains(&changed), "{changed}");
        assert_eq!(
            nd.data.truth.as_ref().unwrap()[5],
            c.sites[5].clone().unwrap()
        );
    }

    #[test]
    fn seeded_and_zero_is_identity() {
        let c = clean(200);
        assert_eq!(
            inject_noise(&c, 5.0, 1).unwrap(),
            inject_noise(&c, 5.0, 1).unwrap()
        );
        assert_ne!(
            inject_noise(&c, 5.0, 1).unwrap().chosen,
            inject_noise(&c, 5.0, 2).unwrap().chosen
        );
        let z = inject_noise(&c, 0.0, 9).unwrap();
        assert!(z.chosen.is_empty());
        assert_eq!(z.data.sites, c.sites);
        assert!(inject_noise(&c, 101.0, 9).is_err());
        assert_eq!(inject_noise(&c, 100.0, 9).unwrap().chosen.len(), 200);
    }
}
