//! The error census against the simulator as oracle: with one error type
//! injected at a time, the census finds exactly the injected sites, with
//! the type (or, where the definitions allow two, one of the two types)
//! they were injected as.

use aag::aag::{build_model_base, BuilderConfig, ErrorType};
use aag::sim::{simulate, ErrorRates, SimConfig};

fn census_vs_injected(rates: ErrorRates, seed: u64) -> Vec<(Option<ErrorType>, Option<ErrorType>)> {
    let sim = simulate(&SimConfig {
        seed,
        rates,
        ..SimConfig::default()
    });
    let out = build_model_base(&sim.model_base, &BuilderConfig::default()).unwrap();
    let mut pairs = Vec::new();
    for (o, inj) in out.objects.iter().zip(&sim.injected) {
        for (found, injected) in o.census.per_site.iter().zip(inj) {
            pairs.push((*injected, *found));
        }
    }
    pairs
}

#[test]
fn type_i_transitions_are_found_exactly() {
    for seed in 1..=4 {
        let pairs = census_vs_injected(
            ErrorRates {
                type_i: 1.0,
                ..ErrorRates::none()
            },
            seed,
        );
        assert!(
            pairs.iter().any(|p| p.0.is_some()),
            "seed {seed}: nothing injected"
        );
        for (k, (inj, found)) in pairs.iter().enumerate() {
            assert_eq!(inj, found, "seed {seed}, site {k}");
        }
    }
}

#[test]
fn isolated_blips_are_type_ii_or_iii_exactly_where_injected() {
    for seed in 1..=4 {
        for rates in [
            ErrorRates {
                type_ii: 1.5,
                ..ErrorRates::none()
            },
            ErrorRates {
                type_iii: 1.5,
                ..ErrorRates::none()
            },
        ] {
            let pairs = census_vs_injected(rates.clone(), seed);
            let injected = pairs.iter().filter(|p| p.0.is_some()).count();
            assert!(injected > 0);
            for (k, (inj, found)) in pairs.iter().enumerate() {
                match inj {
                    None => assert_eq!(*found, None, "seed {seed}, site {k}"),
                    Some(_) => assert!(
                        matches!(found, Some(ErrorType::TypeII | ErrorType::TypeIII)),
                        "seed {seed}, site {k}: {found:?}"
                    ),
                }
            }
            // Association errors are mostly recognised as such (Phase II
            // records them in the ASSOC_TABLE); random blips mostly not.
            let ii = pairs
                .iter()
                .filter(|p| p.1 == Some(ErrorType::TypeII))
                .count();
            if rates.type_ii > 0.0 {
                assert!(
                    2 * ii >= injected,
                    "seed {seed}: {ii} of {injected} Type II"
                );
            }
        }
    }
}

#[test]
fn fragmented_regions_are_type_iv_and_v_exactly_where_injected() {
    for seed in 1..=4 {
        let pairs = census_vs_injected(
            ErrorRates {
                fragmented: 1.0,
                ..ErrorRates::none()
            },
            seed,
        );
        assert!(pairs.iter().any(|p| p.0.is_some()));
        for (k, (inj, found)) in pairs.iter().enumerate() {
            match inj {
                None => assert_eq!(*found, None, "seed {seed}, site {k}"),
                // A fragment of the true class has valid candidates
                // elsewhere and same-class neighbours: always Type IV.
                Some(ErrorType::TypeIV) => {
                    assert_eq!(*found, Some(ErrorType::TypeIV), "seed {seed}, site {k}")
                }
                // Noise is Type V unless its random class happens to have a
                // valid candidate and a same-class neighbour.
                Some(_) => assert!(
                    matches!(found, Some(ErrorType::TypeIV | ErrorType::TypeV)),
                    "seed {seed}, site {k}: {found:?}"
                ),
            }
        }
    }
}
