//! Level-by-level training, advanced in bounded chunks so a UI can yield, show progress and cancel.

use super::config::{Config, ReconstructionNoise, Scaling};
use super::contact::{ContactLayout, ContactLoss, DeviceContactLoss};
use super::losses;
use super::model::{Gan, LevelWeights, Normalisation};
use super::nets::{Net, constant, read_async, upload};
use super::penalty::gradient_penalty;
use super::pyramid;
use super::rng::{Draws, Rng, stream};
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use std::fmt;
use web_time::Instant;

/// One clip's per-frame feature vectors, `frames × channels`, and what the contact loss needs.
pub struct TrainData {
    pub frames: usize,
    pub channels: usize,
    pub data: Vec<f32>,
    pub contact: Option<ContactLayout>,
    /// The first this many channels are rotations ([`Scaling::SharedRotations`] scales them as one).
    pub rotation_channels: usize,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Losses {
    pub critic: f32,
    pub adversarial: f32,
    pub reconstruction: f32,
    pub contact: f32,
}

/// Where training stands after a chunk.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Level being trained (0 = coarsest); equals `levels` when done.
    pub level: usize,
    pub levels: usize,
    /// Iteration within the level.
    pub iteration: usize,
    pub iterations: usize,
    /// Mean losses over the last checked window (reconstruction is the unweighted L1).
    pub losses: Losses,
    /// Share of all work done, 0–1 (work is iterations weighted by level length).
    pub fraction: f64,
    /// Seconds spent inside `step`.
    pub elapsed_s: f64,
    pub eta_s: Option<f64>,
    /// Divergence restarts so far.
    pub restarts: usize,
    pub done: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TrainError {
    /// The clip cannot make a pyramid (too short, no channels, non-finite values).
    BadInput(String),
    /// A level kept going non-finite after repeated restarts with lower learning rates.
    Diverged { level: usize },
    /// A tensor could not be read back from the device.
    Device(String),
}

impl fmt::Display for TrainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrainError::BadInput(m) => write!(f, "cannot train on this clip: {m}"),
            TrainError::Diverged { level } => {
                write!(f, "training diverged at level {level} even after lowering the learning rate")
            }
            TrainError::Device(m) => write!(f, "device error: {m}"),
        }
    }
}

impl std::error::Error for TrainError {}

const MAX_RESTARTS: usize = 6;
/// A loss beyond this is treated as divergence even while still finite.
const LOSS_LIMIT: f32 = 1e6;

/// Trains the pyramid GAN on one clip, one level at a time.
///
/// The same code runs on every device: pass `Device::flex()`, a native wgpu device, or the
/// WebGPU device from `Device::wgpu_options().init_async().await` (autodiff is added here).
/// Nothing blocks on the GPU: losses are read with async reads every `check_every` iterations,
/// so on the web `step` must be awaited (natively `pollster::block_on` does it).
///
/// ```no_run
/// # async fn demo(data: motif_gan::TrainData) -> Result<(), motif_gan::TrainError> {
/// use motif_gan::{Config, Preset, Trainer};
/// let mut trainer = Trainer::new(data, Config::preset(Preset::Fast), &burn::prelude::Device::flex())?;
/// while !trainer.is_done() {
///     let p = trainer.step(10).await?; // bounded chunk; yield to the UI between chunks
///     println!("level {}/{} it {} eta {:?}", p.level, p.levels, p.iteration, p.eta_s);
/// }
/// let gan = trainer.finish()?; // also valid after stopping early: trained levels only
/// # Ok(()) }
/// ```
pub struct Trainer {
    config: Config,
    device: Device,
    channels: usize,
    norm: Normalisation,
    lengths: Vec<usize>,
    amplitudes: Vec<f32>,
    /// Normalised original per level, channel-major.
    levels: Vec<Vec<f32>>,
    z_star: Vec<f32>,
    contact: Option<ContactLoss>,
    trained: Vec<LevelWeights>,
    /// The trained levels' critic, kept to start the next level's critic from.
    last_critic: Option<LevelWeights>,
    /// Reconstruction from the trained levels, brought up to the current level.
    rec_input: Option<Tensor<3>>,
    /// Samples from the trained levels, brought up to the current level.
    pool: Vec<Tensor<3>>,
    /// The trained generators on the device, and resampling from each level to the next, for
    /// fresh coarser samples (`Config::pool` = 0).
    frozen: Vec<Net>,
    upsamplers: Vec<Upsampler>,
    run: Option<LevelRun>,
    rng: Rng,
    elapsed: f64,
    restarts: usize,
    losses: Losses,
}

#[derive(Clone)]
struct Snapshot {
    g: Net,
    d: Net,
    opt_g: ModuleOptimizer,
    opt_d: ModuleOptimizer,
    iteration: usize,
    rng: Rng,
}

struct LevelRun {
    level: usize,
    iteration: usize,
    lr: f64,
    g: Net,
    d: Net,
    opt_g: ModuleOptimizer,
    opt_d: ModuleOptimizer,
    real: Tensor<3>,
    rec_noise: Tensor<3>,
    /// The contact loss's constants on this level's device.
    contact: Option<DeviceContactLoss>,
    /// Past fakes for the critic (`Config::replay`).
    replay: Vec<Tensor<3>>,
    /// Sum of the loss vectors since the last check, and how many.
    pending: Option<Tensor<1>>,
    pending_count: usize,
    good: Snapshot,
}

impl Trainer {
    pub fn new(data: TrainData, config: Config, device: &Device) -> Result<Trainer, TrainError> {
        let TrainData { frames, channels, data, contact, rotation_channels } = data;
        if channels == 0 || frames < 8 {
            return Err(TrainError::BadInput(format!("needs at least 8 frames and 1 channel, got {frames} × {channels}")));
        }
        if data.len() != frames * channels {
            return Err(TrainError::BadInput(format!("{} values for {frames} × {channels}", data.len())));
        }
        if data.iter().any(|v| !v.is_finite()) {
            return Err(TrainError::BadInput("non-finite feature values".into()));
        }
        let shared = match config.scaling {
            Scaling::PerChannel => 0,
            Scaling::SharedRotations => rotation_channels,
        };
        let norm = Normalisation::fit(&data, frames, channels, shared);
        let contact = contact.map(|layout| ContactLoss::new(layout, norm.mean.clone(), norm.std.clone()));
        let normalised = pyramid::to_channel_major(&norm.apply(&data), frames, channels);
        let lengths = pyramid::level_lengths(frames, config.coarsest_ratio, config.growth);
        let levels = pyramid::build_levels(&normalised, channels, &lengths);
        let amplitudes = pyramid::amplitudes(&levels, channels);
        let rng = Rng::new(config.seed);
        let mut z_rng = stream(config.seed, u64::MAX);
        let z_star = match config.reconstruction_noise {
            ReconstructionNoise::SampleLike => scaled(&z_rng.noise_map(channels, lengths[0]), amplitudes[0]),
            ReconstructionNoise::PerChannel => z_rng.normals(channels * lengths[0]),
        };
        let upsamplers = lengths.windows(2).map(|w| Upsampler::new(w[0], w[1], &device.clone().autodiff())).collect();
        Ok(Trainer {
            device: device.clone().autodiff(),
            channels,
            norm,
            lengths,
            amplitudes,
            levels,
            z_star,
            contact,
            trained: vec![],
            last_critic: None,
            rec_input: None,
            pool: vec![],
            frozen: vec![],
            upsamplers,
            run: None,
            rng,
            elapsed: 0.0,
            restarts: 0,
            losses: Losses::default(),
            config,
        })
    }

    pub fn lengths(&self) -> &[usize] {
        &self.lengths
    }

    pub fn amplitudes(&self) -> &[f32] {
        &self.amplitudes
    }

    pub fn is_done(&self) -> bool {
        self.trained.len() == self.lengths.len()
    }

    /// Runs up to `iterations` training iterations (crossing into the next level when one ends).
    pub async fn step(&mut self, iterations: usize) -> Result<Progress, TrainError> {
        let start = Instant::now();
        let mut left = iterations;
        while left > 0 && !self.is_done() {
            if self.run.is_none() {
                self.start_level();
            }
            let level_iterations = self.iterations_at(self.trained.len());
            let level_done = {
                let run = self.run.as_mut().unwrap();
                let inputs = Inputs {
                    channels: self.channels,
                    lengths: &self.lengths,
                    amplitudes: &self.amplitudes,
                    pool: &self.pool,
                    frozen: &self.frozen,
                    upsamplers: &self.upsamplers,
                };
                let losses = Self::iterate(run, &self.config, inputs, &self.device, &mut self.rng);
                run.pending = Some(match run.pending.take() {
                    Some(sum) => sum + losses,
                    None => losses,
                });
                run.pending_count += 1;
                run.iteration += 1;
                run.iteration >= level_iterations
            };
            left -= 1;
            let at_check = self.run.as_ref().unwrap().pending_count >= self.config.check_every;
            if at_check || level_done {
                let ok = self.check().await?;
                if ok && level_done {
                    self.end_level().await?;
                }
            }
        }
        self.elapsed += start.elapsed().as_secs_f64();
        Ok(self.progress())
    }

    pub fn progress(&self) -> Progress {
        let work = |k: usize| (self.iterations_at(k) * self.lengths[k]) as f64;
        let total: f64 = (0..self.lengths.len()).map(work).sum();
        let mut done: f64 = (0..self.trained.len()).map(work).sum();
        let (level, iteration) = match &self.run {
            Some(run) => {
                done += (run.iteration * self.lengths[run.level]) as f64;
                (run.level, run.iteration)
            }
            None => (self.trained.len(), 0),
        };
        let fraction = if total > 0.0 { done / total } else { 1.0 };
        Progress {
            level,
            levels: self.lengths.len(),
            iteration,
            iterations: self.iterations_at(level.min(self.lengths.len() - 1)),
            losses: self.losses,
            fraction,
            elapsed_s: self.elapsed,
            eta_s: (done > 0.0).then(|| self.elapsed / done * (total - done)),
            restarts: self.restarts,
            done: self.is_done(),
        }
    }

    /// The trained model so far: every finished level (all of them once `is_done`).
    pub fn finish(self) -> Result<Gan, TrainError> {
        self.trained_so_far()
    }

    /// The same without ending training (e.g. to preview while later levels train).
    pub fn trained_so_far(&self) -> Result<Gan, TrainError> {
        if self.trained.is_empty() {
            return Err(TrainError::BadInput("stopped before the first level was trained".into()));
        }
        Ok(Gan {
            channels: self.channels,
            hidden: self.config.hidden.clone(),
            lengths: self.lengths.clone(),
            amplitudes: self.amplitudes.clone(),
            norm: self.norm.clone(),
            original: self.levels.last().unwrap().clone(),
            z_star: self.z_star.clone(),
            generators: self.trained.clone(),
        })
    }

    /// The iterations level `level` trains for ([`Config::coarse_emphasis`]).
    pub fn iterations_at(&self, level: usize) -> usize {
        let finest = *self.lengths.last().unwrap() as f32;
        let boost = (finest / self.lengths[level] as f32).powf(self.config.coarse_emphasis);
        (self.config.iterations as f32 * boost).round() as usize
    }

    fn widths(&self, outputs: usize) -> Vec<usize> {
        let mut w = vec![self.channels];
        w.extend(&self.config.hidden);
        w.push(outputs);
        w
    }

    fn start_level(&mut self) {
        let level = self.trained.len();
        let (gw, dw) = (self.widths(self.channels), self.widths(1));
        let device = &self.device;
        // Each level starts from the one below (as SinGAN does): same shapes, nearby task.
        let (g, d) = match (self.trained.last(), &self.last_critic) {
            (Some(g), Some(d)) => (Net::from_values(&g.0, &gw, device), Net::from_values(&d.0, &dw, device)),
            _ => {
                let mut init = stream(self.config.seed, level as u64);
                (Net::new(&gw, &mut init, device), Net::new(&dw, &mut init, device))
            }
        };
        let frames = self.lengths[level];
        let real = upload(&self.levels[level], self.channels, frames, device);
        let rec_noise = match &self.rec_input {
            Some(t) => t.clone(),
            None => upload(&self.z_star, self.channels, frames, device),
        };
        let opt = || AdamConfig::new().init();
        let good = Snapshot { g: g.clone(), d: d.clone(), opt_g: opt(), opt_d: opt(), iteration: 0, rng: self.rng.clone() };
        self.run = Some(LevelRun {
            level,
            iteration: 0,
            lr: self.config.learning_rate,
            g,
            d,
            opt_g: opt(),
            opt_d: opt(),
            real,
            rec_noise,
            contact: self.contact.as_ref().map(|c| c.on(device)),
            replay: vec![],
            pending: None,
            pending_count: 0,
            good,
        });
    }

    /// One iteration: `critic_steps` critic updates, then one generator update with the
    /// adversarial, reconstruction and contact losses. Returns the losses on the device.
    fn iterate(run: &mut LevelRun, config: &Config, inputs: Inputs, device: &Device, rng: &mut Rng) -> Tensor<1> {
        let fake = inputs.fake(&run.g, run.level, rng, device);
        let mut critic_loss = Tensor::zeros([1], device);
        for step in 0..config.critic_steps {
            let seen = if config.fresh_fakes && step > 0 { inputs.fake(&run.g, run.level, rng, device) } else { fake.clone() };
            let seen = replay(&mut run.replay, config.replay, seen.detach(), rng);
            // Real and fake through the critic as one batch of two: each one's mean score, in one pass.
            let frames = run.real.dims()[2];
            let scores = run.d.forward(Tensor::cat(vec![run.real.clone(), seen.clone()], 0)).reshape([2, frames]).mean_dim(1);
            let (d_real, d_fake) = (scores.clone().narrow(0, 0, 1), scores.narrow(0, 1, 1));
            let gp = gradient_penalty(&run.d, run.real.clone(), seen, rng.unit());
            let loss = (d_fake - d_real).reshape([1]).mul_scalar(0.5) + gp.mul_scalar(config.lambda_gp);
            critic_loss = loss.clone().detach();
            let grads = GradientsParams::from_grads(loss.backward(), &run.d);
            run.d = run.opt_d.step(run.lr, run.d.clone(), grads);
        }

        // The critic is a constant here: only the generator's weights get gradients.
        let critic = run.d.clone().no_grad();
        let adversarial = critic.forward(fake.clone()).mean().neg();
        let rec_prev = (run.level > 0).then(|| run.rec_noise.clone());
        let rec_in = if run.level > 0 { Tensor::zeros(run.real.dims(), device) } else { run.rec_noise.clone() };
        let rec = residual(&run.g, rec_in, rec_prev);
        let reconstruction = losses::reconstruction(rec, run.real.clone());
        let mut total = adversarial.clone() + reconstruction.clone().mul_scalar(config.lambda_rec);
        let contact_loss = match &run.contact {
            Some(c) if config.lambda_contact > 0.0 => {
                let l = c.loss(fake.clone());
                total = total + l.clone().mul_scalar(config.lambda_contact);
                l
            }
            _ => Tensor::zeros([1], device),
        };
        if config.lambda_coherence > 0.0 {
            total = total + losses::coherence(fake).mul_scalar(config.lambda_coherence);
        }
        let grads = GradientsParams::from_grads(total.backward(), &run.g);
        run.g = run.opt_g.step(run.lr, run.g.clone(), grads);
        Tensor::cat(vec![critic_loss, adversarial.detach(), reconstruction.detach(), contact_loss.detach()], 0)
    }

    /// Reads the pending losses; on a non-finite or exploding value restores the last good state
    /// with half the learning rate. Returns whether the state was good.
    async fn check(&mut self) -> Result<bool, TrainError> {
        let run = self.run.as_mut().unwrap();
        let Some(sum) = run.pending.take() else { return Ok(true) };
        let n = run.pending_count as f32;
        run.pending_count = 0;
        let values = read_async(sum).await.map_err(TrainError::Device)?;
        let healthy = values.iter().all(|v| v.is_finite() && v.abs() < LOSS_LIMIT * n);
        if healthy {
            self.losses = Losses {
                critic: values[0] / n,
                adversarial: values[1] / n,
                reconstruction: values[2] / n,
                contact: values[3] / n,
            };
            run.good = Snapshot {
                g: run.g.clone(),
                d: run.d.clone(),
                opt_g: run.opt_g.clone(),
                opt_d: run.opt_d.clone(),
                iteration: run.iteration,
                rng: self.rng.clone(),
            };
            return Ok(true);
        }
        self.restarts += 1;
        if self.restarts > MAX_RESTARTS {
            return Err(TrainError::Diverged { level: run.level });
        }
        let good = run.good.clone();
        run.g = good.g;
        run.d = good.d;
        run.opt_g = good.opt_g;
        run.opt_d = good.opt_d;
        run.iteration = good.iteration;
        self.rng = good.rng;
        run.lr *= 0.5;
        Ok(false)
    }

    /// Freezes the level: stores its weights, its reconstruction and a fresh pool for the next.
    async fn end_level(&mut self) -> Result<(), TrainError> {
        let run = self.run.take().unwrap();
        let g = run.g.no_grad();
        let level = run.level;
        let weights = LevelWeights(g.values_async().await.map_err(TrainError::Device)?);
        self.last_critic = Some(LevelWeights(run.d.values_async().await.map_err(TrainError::Device)?));
        self.trained.push(weights);
        self.advance_inputs(&g, level);
        Ok(())
    }

    /// The next level's inputs from trained level `level`'s generator: the reconstruction of
    /// z* and a fresh pool of samples, both brought up to the next level's length.
    fn advance_inputs(&mut self, g: &Net, level: usize) {
        self.frozen.push(g.clone());
        if level + 1 == self.lengths.len() {
            self.pool.clear();
            self.frozen.clear();
            self.rec_input = None;
            return;
        }
        let (from, to) = (self.lengths[level], self.lengths[level + 1]);
        let up = Upsampler::new(from, to, &self.device);
        let rec = match self.rec_input.take() {
            Some(prev) => residual(g, Tensor::zeros([1, self.channels, from], &self.device), Some(prev)),
            None => residual(g, upload(&self.z_star, self.channels, from, &self.device), None),
        };
        self.rec_input = Some(up.apply(rec.detach()));
        let amp = self.amplitudes[level];
        let mut pool = Vec::with_capacity(self.config.pool);
        for i in 0..self.config.pool {
            let noise = upload(&scaled(&self.rng.noise_map(self.channels, from), amp), self.channels, from, &self.device);
            let prev = self.pool.get(i % self.pool.len().max(1)).cloned();
            pool.push(up.apply(residual(g, noise, prev).detach()));
        }
        self.pool = pool;
    }

    /// The same training moved to `device`, e.g. the CPU after the GPU was lost. The trained
    /// levels are host data and carry over; the level in progress lived on the old device and
    /// starts again.
    pub fn continue_on(mut self, device: &Device) -> Trainer {
        self.device = device.clone().autodiff();
        self.run = None;
        self.rec_input = None;
        self.pool.clear();
        self.frozen.clear();
        self.upsamplers = self.lengths.windows(2).map(|w| Upsampler::new(w[0], w[1], &self.device)).collect();
        let widths = self.widths(self.channels);
        for level in 0..self.trained.len() {
            let g = Net::from_values(&self.trained[level].0, &widths, &self.device).no_grad();
            self.advance_inputs(&g, level);
        }
        self
    }
}

/// `G(noise + prev) + prev`, or `G(noise)` at the coarsest level.
pub fn residual(g: &Net, noise: Tensor<3>, prev: Option<Tensor<3>>) -> Tensor<3> {
    match prev {
        Some(p) => g.forward(noise + p.clone()) + p,
        None => g.forward(noise),
    }
}

/// What a level's generator is fed besides its own noise: coarser samples, from a pool drawn
/// when the level started or fresh through the frozen levels below.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    channels: usize,
    lengths: &'a [usize],
    amplitudes: &'a [f32],
    pool: &'a [Tensor<3>],
    frozen: &'a [Net],
    upsamplers: &'a [Upsampler],
}

impl Inputs<'_> {
    fn noise(&self, level: usize, rng: &mut Rng, device: &Device) -> Tensor<3> {
        let (c, frames) = (self.channels, self.lengths[level]);
        upload(&scaled(&rng.noise_map(c, frames), self.amplitudes[level]), c, frames, device)
    }

    /// A coarser sample brought up to `level` (none at level 0).
    fn coarser(&self, level: usize, rng: &mut Rng, device: &Device) -> Option<Tensor<3>> {
        if level == 0 {
            return None;
        }
        if !self.pool.is_empty() {
            return Some(self.pool[rng.below(self.pool.len())].clone());
        }
        let mut x = None;
        for (k, g) in self.frozen.iter().enumerate().take(level) {
            let noise = self.noise(k, rng, device);
            x = Some(self.upsamplers[k].apply(residual(g, noise, x).detach()));
        }
        x
    }

    /// A fake at `level` from fresh noise, on the tape of `g`.
    fn fake(&self, g: &Net, level: usize, rng: &mut Rng, device: &Device) -> Tensor<3> {
        let noise = self.noise(level, rng, device);
        let prev = self.coarser(level, rng, device);
        residual(g, noise, prev)
    }
}

/// GANimator's image pool for the critic: while not full, a fake is kept and used; after that,
/// half the time a random kept fake is used instead and replaced by the new one.
fn replay(kept: &mut Vec<Tensor<3>>, capacity: usize, fake: Tensor<3>, rng: &mut Rng) -> Tensor<3> {
    if capacity == 0 {
        return fake;
    }
    if kept.len() < capacity {
        kept.push(fake.clone());
        return fake;
    }
    if rng.unit() < 0.5 {
        let i = rng.below(kept.len());
        return std::mem::replace(&mut kept[i], fake);
    }
    fake
}

pub fn scaled(values: &[f32], by: f32) -> Vec<f32> {
    values.iter().map(|v| v * by).collect()
}

/// Linear resampling in time on the device: two gathers and a blend (differentiable, and memory
/// linear in the length).
pub struct Upsampler {
    first: Tensor<1, Int>,
    second: Tensor<1, Int>,
    weight: Tensor<3>,
}

impl Upsampler {
    pub fn new(from: usize, to: usize, device: &Device) -> Self {
        let taps = pyramid::taps(from, to);
        let index = |pick: fn(&(usize, usize, f32)) -> usize| {
            constant(TensorData::new(taps.iter().map(|t| pick(t) as i32).collect::<Vec<_>>(), [to]), device)
        };
        let weight = TensorData::new(taps.iter().map(|t| t.2).collect::<Vec<_>>(), [1, 1, to]);
        Upsampler { first: index(|t| t.0), second: index(|t| t.1), weight: constant(weight, device) }
    }

    pub fn apply(&self, x: Tensor<3>) -> Tensor<3> {
        let (a, b) = (x.clone().select(2, self.first.clone()), x.select(2, self.second.clone()));
        a.clone() + (b - a) * self.weight.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;

    /// Six smooth channels with different periods, 48 frames: a stand-in for features.
    pub fn synthetic(frames: usize) -> TrainData {
        let channels = 6;
        let data = (0..frames)
            .flat_map(|t| (0..channels).map(move |c| ((t as f32) * 0.2 * (c + 1) as f32).sin() * (1.0 + c as f32)))
            .collect();
        TrainData { frames, channels, data, contact: None, rotation_channels: 0 }
    }

    pub fn tiny_config() -> Config {
        Config {
            hidden: vec![24, 24, 24],
            iterations: 120,
            coarsest_ratio: 0.3,
            growth: 1.6,
            learning_rate: 2e-3,
            // The tests count iterations per level.
            coarse_emphasis: 0.0,
            ..Config::preset(Preset::Fast)
        }
    }

    fn rmse(a: &[f32], b: &[f32]) -> f32 {
        (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f32>() / a.len() as f32).sqrt()
    }

    #[test]
    fn tiny_pyramid_learns_to_reconstruct() {
        let device = Device::flex();
        let data = synthetic(48);
        let original = data.data.clone();
        let mut trainer = Trainer::new(data, tiny_config(), &device).unwrap();
        let levels = trainer.lengths().len();
        assert!(levels >= 3, "{:?}", trainer.lengths());
        let mut last = trainer.progress();
        while !trainer.is_done() {
            let p = pollster::block_on(trainer.step(25)).unwrap();
            assert!(p.fraction >= last.fraction && p.losses.reconstruction.is_finite());
            last = p;
        }
        assert!(last.done && last.fraction == 1.0 && last.level == levels);
        let gan = trainer.finish().unwrap();
        let rec = pollster::block_on(gan.reconstruct_features(&device)).unwrap();
        // Compare in normalised units, where level 0's noise amplitude is the signal's RMS.
        let err = rmse(&gan.norm.apply(&rec), &gan.norm.apply(&original));
        assert!(err < 0.25 * gan.amplitudes[0], "reconstruction error {err} vs amplitude {}", gan.amplitudes[0]);
    }

    #[test]
    fn chunks_are_deterministic_and_cancel_keeps_trained_levels() {
        let device = Device::flex();
        let config = Config { iterations: 10, ..tiny_config() };
        let run = |chunk: usize, stop_after: usize| {
            let mut t = Trainer::new(synthetic(48), config.clone(), &device).unwrap();
            let mut steps = 0;
            while !t.is_done() && steps < stop_after {
                pollster::block_on(t.step(chunk)).unwrap();
                steps += chunk;
            }
            t.finish().unwrap()
        };
        // Chunk size does not change the result.
        let a = run(3, usize::MAX);
        assert_eq!(a, run(7, usize::MAX));
        // Stopped during level 2: levels 0 and 1 are kept and still generate the right length.
        let partial = run(5, 25);
        assert_eq!(partial.generators.len(), 2);
        let out = pollster::block_on(partial.generate_features(&device, 70, 1, 0)).unwrap();
        assert_eq!(out.len(), 70 * 6);
        assert!(out.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn continuing_on_another_device_keeps_trained_levels() {
        let device = Device::flex();
        let config = Config { iterations: 10, ..tiny_config() };
        let mut t = Trainer::new(synthetic(48), config, &device).unwrap();
        pollster::block_on(t.step(25)).unwrap();
        let values = |x: &Option<Tensor<3>>| x.clone().unwrap().into_data().try_to_vec::<f32>().unwrap();
        let rec = values(&t.rec_input);
        // The level in progress starts again; the next level's inputs are rebuilt from the weights.
        let mut t = t.continue_on(&Device::flex());
        let p = t.progress();
        assert_eq!((p.level, p.iteration, t.trained.len(), t.pool.len()), (2, 0, 2, t.config.pool));
        let moved = values(&t.rec_input);
        assert!(rec.iter().zip(&moved).all(|(a, b)| (a - b).abs() < 1e-5), "reconstruction input changed");
        while !t.is_done() {
            pollster::block_on(t.step(10)).unwrap();
        }
        let gan = t.finish().unwrap();
        assert_eq!(gan.generators.len(), gan.lengths.len());
        let out = pollster::block_on(gan.generate_features(&device, 60, 3, 0)).unwrap();
        assert!(out.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn coarse_levels_train_longer_by_the_emphasis() {
        let device = Device::flex();
        let trainer = |coarse_emphasis| {
            let config = Config { iterations: 10, coarse_emphasis, ..tiny_config() };
            Trainer::new(synthetic(48), config, &device).unwrap()
        };
        let same_count = trainer(0.0);
        assert!((0..same_count.lengths().len()).all(|k| same_count.iterations_at(k) == 10));
        // Emphasis 1: the same work (iterations × frames) at every level, up to rounding.
        let mut t = trainer(1.0);
        let lengths = t.lengths().to_vec();
        for (k, &frames) in lengths.iter().enumerate() {
            let work = (t.iterations_at(k) * frames) as f32;
            assert!((work - 480.0).abs() <= frames as f32 / 2.0, "level {k}: {work} for {lengths:?}");
        }
        assert!(t.iterations_at(0) > 10);
        // Level 0 ends after its own count, not the finest level's.
        let p = pollster::block_on(t.step(t.iterations_at(0))).unwrap();
        assert_eq!((p.level, p.iteration, p.iterations), (1, 0, t.iterations_at(1)));
    }

    #[test]
    fn divergence_is_caught_not_returned() {
        // An absurd learning rate blows the weights up; halving it six times cannot save it.
        let config = Config { learning_rate: 1e6, ..tiny_config() };
        let mut t = Trainer::new(synthetic(48), config, &Device::flex()).unwrap();
        let result = pollster::block_on(t.step(1000));
        assert_eq!(result, Err(TrainError::Diverged { level: 0 }));
    }

    #[test]
    fn bad_input_is_refused() {
        let device = Device::flex();
        let mut short = synthetic(48);
        short.data[5] = f32::NAN;
        assert!(matches!(Trainer::new(short, tiny_config(), &device), Err(TrainError::BadInput(_))));
        assert!(matches!(Trainer::new(synthetic(4), tiny_config(), &device), Err(TrainError::BadInput(_))));
    }
}
