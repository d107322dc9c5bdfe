//! Training a prepared clip into a [`Model`], with a pace check at the end: a pyramid can come out
//! with its legs running several times the clip's pace while the mean speed over all joints looks
//! normal (a jump whose coarse levels diverged). The check samples the finished model and, where
//! one joint runs too fast, trains again from another seed. Then it keeps the tempo: the
//! coarsest noise sets how much a sample moves, so where the kept model's samples move slower or
//! faster than the clip, generation's noise is scaled until they keep its pace.

use super::config::{Config, TEMPO_BAND};
use super::motion_model::{GenerateOptions, Model, Prepared};
use super::train::{Progress, TrainError, Trainer};
use burn::prelude::*;
use motif_motion::Motion;

/// Trainings after the first, when the pace check fails.
const MAX_RETRAINS: usize = 2;
/// Samples the check draws, each twice the clip's length, straight from the network.
const CHECK_SAMPLES: u64 = 2;
/// The range of the noise gain that keeps the tempo: further out a sample's character changes,
/// not only its pace (jitter and coverage in the quality bench's `tempo=` runs).
const GAIN_RANGE: (f64, f64) = (0.5, 1.6);

/// The training seed of retrain `k` (1, 2, …) of a training from `seed`: 2^32 apart, above any
/// seed a person types, so a retrain of seed 1 is never seed 2's own training (with `seed + 1`,
/// a jump's seeds 0, 1 and 2 all ended on one model).
fn retrain_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add((k as u64) << 32)
}

/// How fast a model's samples move their fastest joint, against the clip.
#[derive(Clone, Debug, PartialEq)]
pub struct Pace {
    /// The training seed of the model checked.
    pub seed: u64,
    pub joint: String,
    /// That joint's mean world speed over the clip's, the highest over the check's samples.
    pub ratio: f64,
}

/// What keeping the tempo did to the kept model.
#[derive(Debug)]
struct Tempo {
    /// Its shipped samples' mean joint speed over the clip's, as trained.
    speed: f64,
    /// The factor on generation's noise that brings them into [`TEMPO_BAND`].
    gain: f64,
}

/// One clip's training, advanced in chunks like [`Trainer`], that ends in a checked [`Model`].
pub struct Training {
    prepared: Prepared,
    config: Config,
    device: Device,
    trainer: Trainer,
    /// Finished trainings and their pace, in the order trained.
    checked: Vec<(Model, Pace)>,
    /// The model kept, once the check passed or the retrains ran out.
    kept: Option<usize>,
    /// Where the kept model's noise was scaled to keep the tempo.
    tempo: Option<Tempo>,
}

impl Training {
    pub fn new(prepared: Prepared, config: Config, device: &Device) -> Result<Training, TrainError> {
        let trainer = Trainer::new(prepared.train_data(), config.clone(), device)?;
        Ok(Training { prepared, config, device: device.clone(), trainer, checked: vec![], kept: None, tempo: None })
    }

    pub fn prepared(&self) -> &Prepared {
        &self.prepared
    }

    /// The config of the training under way (its seed moves on with each retrain).
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The trainer of the training under way (level lengths, amplitudes, progress).
    pub fn trainer(&self) -> &Trainer {
        &self.trainer
    }

    pub fn is_done(&self) -> bool {
        self.kept.is_some()
    }

    /// Whether a whole training has finished (what [`Training::finish`] gives when stopped early).
    pub fn has_finished_model(&self) -> bool {
        !self.checked.is_empty()
    }

    /// Runs up to `iterations` iterations; when the last level ends, runs the pace check, and
    /// where it fails starts again from another seed (the progress then starts from 0).
    pub async fn step(&mut self, iterations: usize) -> Result<Progress, TrainError> {
        let progress = self.trainer.step(iterations).await?;
        if !progress.done || self.kept.is_some() {
            return Ok(progress);
        }
        let model = self.prepared.clone().into_model(self.trainer.trained_so_far()?);
        let pace = pace(&model, self.config.seed, &self.device).await.map_err(TrainError::Device)?;
        let passed = self.config.pace_limit <= 0.0 || pace.ratio <= self.config.pace_limit;
        self.checked.push((model, pace));
        if passed || self.checked.len() > MAX_RETRAINS {
            let last = self.checked.len() - 1;
            let kept = if passed { last } else { self.calmest().unwrap_or(last) };
            if self.config.keep_tempo {
                let model = &mut self.checked[kept].0;
                self.tempo = keep_tempo(model, &self.device).await.map_err(TrainError::Device)?;
            }
            self.kept = Some(kept);
            return Ok(progress);
        }
        self.config.seed = retrain_seed(self.checked[0].1.seed, self.checked.len());
        self.trainer = Trainer::new(self.prepared.train_data(), self.config.clone(), &self.device)?;
        Ok(self.trainer.progress())
    }

    /// The same training on another device: trained levels carry over, the current one restarts.
    pub fn continue_on(self, device: &Device) -> Training {
        Training { trainer: self.trainer.continue_on(device), device: device.clone(), ..self }
    }

    /// What the pace check found and did, then what keeping the tempo changed, as sentences.
    pub fn notes(&self) -> Vec<String> {
        let tempo = self.tempo.iter().map(|t| {
            format!(
                "its samples moved at {:.2}× the clip's speed: their noise is scaled by {:.2} to keep its tempo",
                t.speed, t.gain
            )
        });
        self.pace_notes().into_iter().chain(tempo).collect()
    }

    /// What the pace check found on each training that failed it, and what was done, as sentences.
    pub fn pace_notes(&self) -> Vec<String> {
        let limit = self.config.pace_limit;
        let last = self.checked.len().saturating_sub(1);
        let failed = self.checked.iter().enumerate().filter(|(_, (_, pace))| limit > 0.0 && pace.ratio > limit);
        let name = |k: usize| match k {
            0 => format!("seed {}", self.checked[0].1.seed),
            k => format!("retrain {k}"),
        };
        failed
            .map(|(k, (_, pace))| {
                let then = match (k < last, self.kept) {
                    (true, _) => "trained again from another seed".into(),
                    (false, Some(kept)) => format!("kept {}, the calmest of {} trainings", name(kept), self.checked.len()),
                    (false, None) => "training again".into(),
                };
                format!(
                    "{}'s samples moved {} {:.1}× as fast as the clip (limit {limit}×): {then}",
                    name(k),
                    pace.joint,
                    pace.ratio
                )
            })
            .collect()
    }

    /// The kept model. Stopped before the end: the calmest finished training, if one failed the
    /// check already (a whole model beats part of the next), else the levels trained so far.
    pub fn finish(mut self) -> Result<Model, TrainError> {
        match self.kept.or_else(|| self.calmest()) {
            Some(k) => Ok(self.checked.swap_remove(k).0),
            None => Ok(self.prepared.into_model(self.trainer.finish()?)),
        }
    }

    /// The finished training whose fastest joint is the slowest.
    fn calmest(&self) -> Option<usize> {
        (0..self.checked.len()).min_by(|&a, &b| self.checked[a].1.ratio.total_cmp(&self.checked[b].1.ratio))
    }
}

/// The fastest joint over [`CHECK_SAMPLES`] samples of `model` at twice the clip's length, against
/// the clip as trained on (at the working rate).
async fn pace(model: &Model, seed: u64, device: &Device) -> Result<Pace, String> {
    let clip = trained_clip(model);
    let mut fastest = (0, 0.0f64);
    for motion in check_samples(model, false, device).await? {
        if let Some((joint, ratio)) = motif_metrics::fastest_joint(&clip, &motion).filter(|f| f.1 > fastest.1) {
            fastest = (joint, ratio);
        }
    }
    let joint = clip.skeleton.joints[fastest.0].name.clone();
    Ok(Pace { seed, joint, ratio: fastest.1 })
}

/// Scales `model`'s generation noise so that its shipped samples' mean joint speed comes into
/// [`TEMPO_BAND`], aiming halfway from the band's nearer edge to the clip's own speed. Speed grows
/// with the noise but not in proportion: a first guess in proportion, then one secant step.
async fn keep_tempo(model: &mut Model, device: &Device) -> Result<Option<Tempo>, String> {
    let (low, high) = TEMPO_BAND;
    let clip = trained_clip(model);
    let speed = speed_with_gain(model, &clip, 1.0, device).await?;
    if (low..=high).contains(&speed) {
        return Ok(None);
    }
    let target = (speed.clamp(low, high) + 1.0) / 2.0;
    let within = |gain: f64| gain.clamp(GAIN_RANGE.0, GAIN_RANGE.1);
    let first = within(target / speed);
    let at_first = speed_with_gain(model, &clip, first, device).await?;
    let gain = match at_first - speed {
        rise if rise.abs() > 1e-6 => within(1.0 + (target - speed) * (first - 1.0) / rise),
        _ => first,
    };
    *model = model.with_noise_gain(gain as f32);
    Ok(Some(Tempo { speed, gain }))
}

/// The mean joint speed of [`CHECK_SAMPLES`] samples of `model` as shipped (post-processed, at
/// twice the clip's length) over `clip`'s, with generation's noise times `gain`.
async fn speed_with_gain(model: &Model, clip: &Motion, gain: f64, device: &Device) -> Result<f64, String> {
    let samples = check_samples(&model.with_noise_gain(gain as f32), true, device).await?;
    Ok(samples.iter().map(|motion| motif_metrics::speed_ratio(clip, motion)).sum::<f64>() / CHECK_SAMPLES as f64)
}

/// The clip as trained on, at the working rate: what the checks compare samples with.
fn trained_clip(model: &Model) -> Motion {
    model.features.decode(&model.features.data, model.features.frames)
}

/// [`CHECK_SAMPLES`] samples of `model` at twice the clip's length (seeds 0, 1, …), `shipped`
/// (drift control and foot fix) or straight from the network. Each is its seed's own draw: the
/// coverage search made every training several seconds longer (the quality bench's walk, 17.6 →
/// 23.5 CPU s) and, measuring the pace of chosen draws, kept the tempo worse (walk 0.89 for 1.00).
async fn check_samples(model: &Model, shipped: bool, device: &Device) -> Result<Vec<Motion>, String> {
    let mut samples = Vec::with_capacity(CHECK_SAMPLES as usize);
    for seed in 0..CHECK_SAMPLES {
        let options = GenerateOptions { seed, drift_control: shipped, foot_fix: shipped, search: 0, ..Default::default() };
        samples.push(model.generate_async(device, 2 * model.input_frames(), &options).await?);
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;
    use motif_demo::fixtures::walk;
    use motif_motion::features::FeatureOptions;

    /// Trains the test walk from seed 7 with the pace check at `limit`: what the check saw of each
    /// training, its notes and the model kept.
    fn trained(limit: f64) -> (Vec<Pace>, Vec<String>, Model) {
        let prepared = Prepared::new(&walk(90), FeatureOptions::default()).unwrap();
        let config = Config { pace_limit: limit, seed: 7, ..Config::preset(Preset::Tiny) };
        let mut training = Training::new(prepared, config, &Device::flex()).unwrap();
        while !training.is_done() {
            pollster::block_on(training.step(50)).unwrap();
        }
        let paces = training.checked.iter().map(|(_, pace)| pace.clone()).collect();
        (paces, training.notes(), training.finish().unwrap())
    }

    #[test]
    fn a_model_slower_than_the_clip_gets_stronger_noise_and_moves_nearer_its_tempo() {
        let (_, _, trained) = trained(0.0);
        let device = Device::flex();
        // Weaker noise makes the samples move less: a model that lost the clip's tempo.
        let mut slow = trained.with_noise_gain(0.6);
        let clip = trained_clip(&slow);
        let before = pollster::block_on(speed_with_gain(&slow, &clip, 1.0, &device)).unwrap();
        assert!(before < TEMPO_BAND.0, "the weakened model's samples move at {before}");
        let tempo = pollster::block_on(keep_tempo(&mut slow, &device)).unwrap().expect("out of the band");
        assert_eq!(tempo.speed, before);
        assert!(tempo.gain > 1.0 && tempo.gain <= GAIN_RANGE.1, "{tempo:?}");
        let after = pollster::block_on(speed_with_gain(&slow, &clip, 1.0, &device)).unwrap();
        assert!((after - 1.0).abs() < (before - 1.0).abs(), "speed {before} became {after}");
    }

    #[test]
    fn stopped_during_a_retrain_the_finished_model_is_kept() {
        let prepared = Prepared::new(&walk(90), FeatureOptions::default()).unwrap();
        let config = Config { pace_limit: 1e-9, seed: 7, ..Config::preset(Preset::Tiny) };
        let mut training = Training::new(prepared, config, &Device::flex()).unwrap();
        while training.checked.is_empty() {
            pollster::block_on(training.step(50)).unwrap();
        }
        pollster::block_on(training.step(1)).unwrap();
        let first = training.checked[0].0.clone();
        assert!(!training.is_done() && training.trainer().progress().iteration > 0, "stopped inside retrain 1");
        assert_eq!(training.finish().unwrap(), first, "seed 7's whole model, not retrain 1's first level");
    }

    #[test]
    fn a_model_within_the_limit_is_kept_as_trained() {
        let (paces, notes, model) = trained(1e9);
        assert_eq!(paces.iter().map(|p| p.seed).collect::<Vec<_>>(), [7]);
        assert!(paces[0].ratio > 0.0 && !paces[0].joint.is_empty(), "{paces:?}");
        assert!(notes.is_empty(), "{notes:?}");
        let data = Prepared::new(&walk(90), FeatureOptions::default()).unwrap().train_data();
        let mut again = Trainer::new(data, Config { seed: 7, ..Config::preset(Preset::Tiny) }, &Device::flex()).unwrap();
        while !again.is_done() {
            pollster::block_on(again.step(50)).unwrap();
        }
        assert_eq!(model.gan, again.finish().unwrap(), "no check, no retrain: the plain trainer's model");
    }

    #[test]
    fn a_model_over_the_limit_is_trained_again_and_the_calmest_is_kept() {
        let (paces, notes, model) = trained(1e-9);
        let seeds: Vec<u64> = paces.iter().map(|p| p.seed).collect();
        assert_eq!(seeds, [7, 7 + (1 << 32), 7 + (2 << 32)], "two retrains, on seeds no other training starts from");
        assert_eq!(notes.len(), 3, "{notes:?}");
        assert!(
            notes[0].starts_with("seed 7's samples moved ") && notes[0].ends_with("trained again from another seed"),
            "{notes:?}"
        );
        assert!(notes[1].starts_with("retrain 1's samples moved "), "{notes:?}");
        let calmest = (0..3).min_by(|&a, &b| paces[a].ratio.total_cmp(&paces[b].ratio)).unwrap();
        let kept = if calmest == 0 { "seed 7".to_string() } else { format!("retrain {calmest}") };
        assert!(notes[2].ends_with(&format!("kept {kept}, the calmest of 3 trainings")), "{notes:?}");
        let calmest = &paces[calmest];
        let (_, _, plain) = trained(0.0);
        assert_eq!(calmest.seed == 7, model.gan == plain.gan, "the kept model is the calmest seed's");
    }
}
