//! Recognition speed without the renderer: planning one move and a whole
//! recognition on Model Base I's exact aspect sequences (200 steps), with
//! the raw and the AAG knowledge base. Views are the exact truth, so these
//! figures are the recogniser's own cost (the trials add rendering and
//! feature extraction per view: docs/recognition.md).

use aag::aag::document::documents;
use aag::aag::{build_model_base, BuilderConfig};
use aag::features::config::DetectorConfig;
use aag::labels::{FeatureVector, ModelBase, RawAspectData, Topology};
use aag::metrics::DemeritConfig;
use aag::recognize::trials::{recognise, View};
use aag::recognize::{KnowledgeBase, RecognizeConfig, Session};
use aag::synth::{self, TurntableCamera};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let cam = TurntableCamera::default();
    let cfg = DetectorConfig::default();
    let models = synth::model_base_i();
    let truth: Vec<Vec<FeatureVector>> = models
        .iter()
        .map(|m| synth::truth_sequence(m, &cam, &cfg))
        .collect();
    let mb = ModelBase::new(
        models
            .iter()
            .zip(&truth)
            .map(|(m, t)| RawAspectData {
                object: m.name.clone(),
                features: m.base.features(),
                topology: Topology::Circle { sites: t.len() },
                sites: t.iter().cloned().map(Some).collect(),
                truth: None,
                directions: None,
                source: None,
            })
            .collect(),
    )
    .expect("model base");
    let out = build_model_base(&mb, &BuilderConfig::default()).expect("build");
    let (docs, _) = documents(&mb, &out, &DemeritConfig::default());
    let rc = RecognizeConfig::default();
    for kb in [
        KnowledgeBase::from_raw(&docs).expect("raw"),
        KnowledgeBase::from_aag(&docs).expect("aag"),
    ] {
        let name = kb.kind.name();
        c.bench_function(&format!("plan after one view, MB I truth, {name}"), |b| {
            b.iter(|| {
                let mut s = Session::new(&kb, &rc);
                s.observe(&truth[3][17]);
                s.plan_next().map(|p| p.nodes)
            })
        });
        c.bench_function(
            &format!("recognise plane_2 from step 17, MB I truth, {name}"),
            |b| {
                b.iter(|| {
                    recognise(&kb, &rc, |d| {
                        let v = truth[3][(17 + d) % 200].clone();
                        Ok(View {
                            observed: v.clone(),
                            truth: Some(v),
                        })
                    })
                    .map(|o| o.views)
                })
            },
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
