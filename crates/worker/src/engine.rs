//! The app's only door to the GAN: presets, a chunked trainer, and the trained model. Everything
//! behind it is the `gan` crate's public API; the page sees plain numbers and motions.

use crate::compute::Compute;
use motif_gan::{self as gan, Config, Preset, Training};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use motif_motion::locks::Constraints;
use motif_protocol::{Point, Status};

fn config(preset: &str) -> Result<Config, String> {
    Preset::parse(preset).map(Config::preset).ok_or_else(|| format!("unknown preset `{preset}`"))
}

pub struct TrainingRun {
    training: Training,
    /// The clip at its own rate: locked ranges are copied from it.
    clip: Motion,
    last_losses: gan::Losses,
}

impl TrainingRun {
    /// `feet` names the contact joints; none: those found from the motion. Refused with a sentence
    /// where the clip's buffers cannot fit the device.
    pub fn start(motion: &Motion, preset: &str, feet: Option<Vec<String>>, compute: &Compute) -> Result<TrainingRun, String> {
        let config = config(preset)?;
        if let Some(unknown) = feet.iter().flatten().find(|name| motion.skeleton.find(name).is_none()) {
            return Err(format!("the clip has no joint named {unknown:?} to stand on"));
        }
        let prepared = gan::Prepared::new(motion, FeatureOptions { feet, ..FeatureOptions::default() })?;
        prepared.check_training(&config, compute.limit)?;
        let training = Training::new(prepared, config, &compute.device).map_err(|e| e.to_string())?;
        Ok(TrainingRun { training, clip: motion.clone(), last_losses: gan::Losses::default() })
    }

    /// One iteration: the smallest unit of work the trainer has.
    pub async fn step(&mut self) -> Result<Status, gan::TrainError> {
        let p = self.training.step(1).await?;
        let loss = (p.losses != self.last_losses).then(|| Point {
            level: p.level.min(p.levels.saturating_sub(1)),
            reconstruction: p.losses.reconstruction,
            critic: -p.losses.critic,
        });
        self.last_losses = p.losses;
        Ok(Status {
            level: p.level,
            levels: p.levels,
            iteration: p.iteration,
            iterations: p.iterations,
            fraction: p.fraction,
            eta_s: p.eta_s,
            loss,
            retraining: self.training.pace_notes().pop(),
            done: p.done,
        })
    }

    /// The level being trained (0 = coarsest).
    pub fn level(&self) -> usize {
        self.training.trainer().progress().level
    }

    /// The same training on another device: trained levels carry over, the current one restarts.
    /// Refused with a sentence where the clip cannot fit that device.
    pub fn continue_on(self, compute: &Compute) -> Result<TrainingRun, String> {
        self.training.prepared().check_training(self.training.config(), compute.limit)?;
        Ok(TrainingRun { training: self.training.continue_on(&compute.device), ..self })
    }

    /// The model from the levels trained so far (all of them when training ran to the end).
    pub fn finish(self) -> Result<TrainedModel, String> {
        let model = self.training.finish().map_err(|e| e.to_string())?;
        Ok(TrainedModel { model, clip: self.clip })
    }

    /// Whether a cancel now keeps a whole model (one that failed the pace check) rather than part
    /// of the next.
    pub fn has_finished_model(&self) -> bool {
        self.training.has_finished_model()
    }

    /// What the pace check did (a retrain from another seed) and keeping the tempo, as sentences
    /// for the page.
    pub fn notes(&self) -> Vec<String> {
        self.training.notes()
    }
}

pub struct TrainedModel {
    model: gan::Model,
    /// The clip it was trained on (or loaded for), at its own rate.
    clip: Motion,
}

impl TrainedModel {
    /// Trained levels: the structure slider goes from 0 to one less.
    pub fn levels(&self) -> usize {
        self.model.gan.generators.len()
    }

    /// Refused with a sentence, before anything is allocated, where the output cannot fit the device
    /// or the constraints do not fit the output.
    pub async fn generate(
        &self,
        compute: &Compute,
        frames: usize,
        seed: u64,
        structure: usize,
        constraints: &Constraints,
    ) -> Result<Motion, String> {
        self.model.check_generation(frames, compute.limit)?;
        let options = gan::GenerateOptions { seed, keep_structure: structure, ..Default::default() };
        self.model.generate_constrained_async(&compute.device, frames, &options, &self.clip, constraints).await
    }

    /// Every trained level's reconstruction and a sample from `seed`, at each level's rate.
    pub async fn pyramid(&self, compute: &Compute, seed: u64) -> Result<Vec<gan::LevelMotion>, String> {
        self.model.levels_async(&compute.device, seed).await
    }

    /// The contact joints it was trained with, where they were chosen rather than found.
    pub fn feet(&self) -> Option<Vec<String>> {
        self.model.options.feet.clone()
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        self.model.to_bytes()
    }

    /// A model file, for `clip`: refused when it was trained on another skeleton.
    pub fn load(bytes: &[u8], clip: &Motion) -> Result<TrainedModel, String> {
        let model = gan::Model::from_bytes(bytes).map_err(|e| e.to_string())?;
        model.check_skeleton(&clip.skeleton)?;
        Ok(TrainedModel { model, clip: clip.clone() })
    }
}
