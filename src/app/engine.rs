//! The app's only door to the GAN: presets, a chunked trainer, and the trained model. Everything
//! behind it is the `gan` module's public API; the UI sees plain numbers and motions.

use super::plot;
use crate::gan::{self, Config, Preset, Trainer};
use crate::motion::Motion;
use crate::motion::features::FeatureOptions;
use burn::prelude::Device;

/// Preset ids and what the menu says. `test` exists so the browser tests (and a curious class)
/// can run the whole pipeline in seconds; it is not meant to look good.
pub const PRESETS: &[(&str, &str)] = &[
    ("fast", "fast"),
    ("balanced", "balanced"),
    ("quality", "quality (slow)"),
    ("test", "tiny test (seconds, rough)"),
];

pub fn preset_label(id: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(p, _)| *p == id).map(|(_, label)| *label)
}

fn config(preset: &str) -> Result<Config, String> {
    match Preset::parse(preset) {
        Some(preset) => Ok(Config::preset(preset)),
        None if preset == "test" => Ok(Config { hidden: vec![16, 16], iterations: 4, ..Config::preset(Preset::Fast) }),
        None => Err(format!("unknown preset `{preset}`")),
    }
}

/// Where training stands, for the progress bar and the loss plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    pub level: usize,
    pub levels: usize,
    pub iteration: usize,
    pub iterations: usize,
    pub fraction: f64,
    pub eta_s: Option<f64>,
    /// A new loss reading, when this chunk produced one.
    pub loss: Option<plot::Point>,
    pub done: bool,
}

pub struct Training {
    trainer: Trainer,
    clip: gan::clip::Prepared,
    last_losses: gan::Losses,
}

impl Training {
    pub fn start(motion: &Motion, preset: &str, device: &Device) -> Result<Training, String> {
        let config = config(preset)?;
        let clip = gan::clip::Prepared::new(motion, FeatureOptions::default())?;
        let trainer = Trainer::new(clip.train_data(), config, device).map_err(|e| e.to_string())?;
        Ok(Training { trainer, clip, last_losses: gan::Losses::default() })
    }

    /// One iteration: the smallest unit of work the trainer has.
    pub async fn step(&mut self) -> Result<Status, String> {
        let p = self.trainer.step(1).await.map_err(|e| e.to_string())?;
        let loss = (p.losses != self.last_losses).then(|| plot::Point {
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
            done: p.done,
        })
    }

    /// The model from the levels trained so far (all of them when training ran to the end).
    pub fn finish(self) -> Result<Model, String> {
        let gan = self.trainer.finish().map_err(|e| e.to_string())?;
        Ok(Model(self.clip.into_model(gan)))
    }
}

pub struct Model(gan::clip::Model);

impl Model {
    /// Trained levels: the structure slider goes from 0 to one less.
    pub fn levels(&self) -> usize {
        self.0.gan.generators.len()
    }

    pub async fn generate(
        &self,
        device: &Device,
        frames: usize,
        seed: u64,
        structure: usize,
    ) -> Result<Motion, String> {
        let options = gan::clip::GenerateOptions { seed, keep_structure: structure, ..Default::default() };
        self.0.generate_async(device, frames, &options).await
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        self.0.to_bytes()
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Model, String> {
        gan::clip::Model::from_bytes(bytes).map(Model).map_err(|e| e.to_string())
    }
}
