//! A built-in synthetic model base rendered on the fly and put through
//! the feature detectors, in memory: the whole image path of `aag run`
//! (render → grey → detectors → raw aspect data with the exact truth)
//! without writing a single image. `aag demo --source images` uses it.

use rayon::prelude::*;
use serde_json::json;

use super::{feature_vector, Backend, ExtractorConfig, Feature};
use crate::error::Result;
use crate::labels::{ModelBase, RawAspectData, Topology};
use crate::synth::{self, ModelBaseKind, SensorNoise, TurntableCamera};

/// What to render and how to extract.
#[derive(Debug, Clone)]
pub struct RenderedConfig {
    /// Model Base I (aircraft, ⟨h v c⟩) or II (polyhedra, ⟨h v r⟩).
    pub base: ModelBaseKind,
    /// The turntable camera (its `steps` are the sites per object).
    pub camera: TurntableCamera,
    /// The sensor model.
    pub noise: SensorNoise,
    /// Data-set seed (as `aag synth --seed`).
    pub seed: u64,
    /// Detector configuration (its `detector` part also defines the truth).
    pub extractor: ExtractorConfig,
    /// Which detectors run.
    pub backend: Backend,
}

/// The detectors a model base needs: ⟨h v c⟩ for Model Base I, ⟨h v r⟩
/// for Model Base II (only these run). The one definition: the image
/// experiments, `aag demo --source images` and recognition read it.
pub fn base_features(base: ModelBaseKind) -> Vec<Feature> {
    match base {
        ModelBaseKind::Aircraft => vec![Feature::H, Feature::V, Feature::C],
        ModelBaseKind::Polyhedra => vec![Feature::H, Feature::V, Feature::R],
    }
}

/// Renders every view of every object of the model base, extracts its
/// feature vector, and returns the model base with the detected sites and
/// the exact truth. Deterministic for a given configuration (every view has
/// its own seeded generator; the order of work does not matter).
/// `progress` is called once per object done.
pub fn rendered_model_base(
    cfg: &RenderedConfig,
    progress: &dyn crate::progress::Progress,
) -> Result<ModelBase> {
    cfg.camera.validate()?;
    cfg.noise.validate()?;
    cfg.extractor.validate()?;
    let feats = base_features(cfg.base);
    let mut objects = Vec::new();
    for model in cfg.base.models() {
        let sites: Vec<_> = (0..cfg.camera.steps)
            .into_par_iter()
            .map(|s| {
                let img = synth::render_view(&model, &cfg.camera, s, &cfg.noise, cfg.seed)?;
                feature_vector(&img, &feats, &cfg.extractor, cfg.backend).map(Some)
            })
            .collect::<Result<_>>()?;
        let truth = synth::truth_sequence(&model, &cfg.camera, &cfg.extractor.detector);
        objects.push(RawAspectData {
            object: model.name.clone(),
            features: cfg.base.features(),
            topology: Topology::Circle {
                sites: cfg.camera.steps as usize,
            },
            sites,
            truth: Some(truth),
            directions: None,
            source: Some(json!({
                "rendered": cfg.base.name(),
                "seed": cfg.seed,
                "backend": cfg.backend.name(),
                "size": [cfg.camera.width, cfg.camera.height],
            })),
        });
        progress.tick();
    }
    Ok(ModelBase::new(objects)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_rendered_model_base_has_truth_and_sites_of_the_right_shape() {
        let cfg = RenderedConfig {
            base: ModelBaseKind::Polyhedra,
            camera: TurntableCamera {
                width: 80,
                height: 60,
                steps: 3,
                ..TurntableCamera::default()
            },
            noise: SensorNoise::none(),
            seed: 1,
            extractor: ExtractorConfig::default(),
            backend: Backend::Rust,
        };
        let mb = rendered_model_base(&cfg, &|| ()).unwrap();
        // Model Base II has eight objects O1…O8, three sites each, ⟨h v r⟩.
        assert_eq!(mb.objects.len(), 8);
        assert_eq!(mb.features, ["h", "v", "r"]);
        for o in &mb.objects {
            assert_eq!(o.sites.len(), 3);
            assert_eq!(o.truth.as_ref().unwrap().len(), 3);
            assert!(o.sites.iter().all(|s| s.as_ref().unwrap().0.len() == 3));
        }
        // Same configuration, same model base.
        let again = rendered_model_base(&cfg, &|| ()).unwrap();
        assert_eq!(
            serde_json::to_string(&again.objects[0].sites).unwrap(),
            serde_json::to_string(&mb.objects[0].sites).unwrap()
        );
    }
}
