//! The bridge between motions and feature matrices: preparing a clip for training (working
//! frame rate, features, contact layout) and the trained [`Model`] that generates motions.

use super::bytes::{ModelError, Reader, Writer};
use super::contact::{ContactLayout, FootChain, Rotation};
use super::drift::keep_root_in_range;
use super::footfix::{Ground, fix_foot_skate, held_contacts};
use super::model::Gan;
use super::support::follow_supporting_feet;
use super::train::TrainData;
use burn::prelude::*;
use glam::{Quat, Vec3};
use motif_bvh::{Channel, Joint};
use motif_motion::features::{FeatureOptions, Features};
use motif_motion::locks::{self, Constraints, Pin};
use motif_motion::rotation::quat_to_6d;
use motif_motion::{Motion, Skeleton};

/// GANimator's working rate: clips above it are brought down to it before training.
pub const WORKING_FPS: f64 = 30.0;

/// A clip made ready for training: at the working rate and encoded.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub features: Features,
    pub options: FeatureOptions,
    pub input_frame_time: f64,
}

impl Prepared {
    /// Brings `motion` to about 30 fps (clips at or below 36 fps are kept as they are) and
    /// encodes it.
    pub fn new(motion: &Motion, options: FeatureOptions) -> Result<Prepared, String> {
        if motion.frames() == 0 || !(motion.frame_time.is_finite() && motion.frame_time > 0.0) {
            return Err("the clip has no frames or no valid frame time".into());
        }
        let working = if motion.fps() > WORKING_FPS * 1.2 { motion.resample_fps(WORKING_FPS) } else { motion.clone() };
        let features = Features::encode(&working, &options).map_err(|e| e.to_string())?;
        Ok(Prepared { features, options, input_frame_time: motion.frame_time })
    }

    /// Working-rate frames that stand for `frames` frames of the input.
    pub fn working_frames(&self, frames: usize) -> usize {
        working_frames(frames, self.input_frame_time, self.features.template.frame_time)
    }

    /// The clip's length at the input's frame rate, as the working rate keeps it.
    pub fn input_frames(&self) -> usize {
        working_frames(self.features.frames, self.features.template.frame_time, self.input_frame_time)
    }

    /// What the trainer needs: the feature matrix and the foot chains for the contact loss.
    pub fn train_data(&self) -> TrainData {
        TrainData {
            frames: self.features.frames,
            channels: self.features.layout.channels,
            data: self.features.data.clone(),
            contact: contact_layout(&self.features),
            rotation_channels: self.features.layout.translations,
        }
    }

    pub fn into_model(self, gan: Gan) -> Model {
        Model { gan, features: self.features, options: self.options, input_frame_time: self.input_frame_time }
    }
}

pub(crate) fn working_frames(frames: usize, input_frame_time: f64, working_frame_time: f64) -> usize {
    ((frames.saturating_sub(1)) as f64 * input_frame_time / working_frame_time).round() as usize + 1
}

/// The foot chains as the contact loss reads them, or `None` when the clip has no feet.
pub fn contact_layout(features: &Features) -> Option<ContactLayout> {
    let layout = &features.layout;
    if layout.feet.is_empty() {
        return None;
    }
    let rotation = |j: usize| match layout.joints[j].rotation {
        Some(c) => Rotation::Channel(c),
        None => Rotation::Fixed(quat_to_6d(features.static_rotation(j))),
    };
    let feet = layout
        .chains
        .iter()
        .enumerate()
        .map(|(n, chain)| FootChain {
            joints: chain[1..].iter().map(|&j| (rotation(j), features.static_translation(j).to_array())).collect(),
            contact: layout.contacts + n,
        })
        .collect();
    Some(ContactLayout {
        feet,
        root_rotation: rotation(layout.chains[0][0]),
        root: layout.root,
        up: layout.up,
        scale: features.template.skeleton.height(),
    })
}

/// A trained model for one clip: the pyramid plus everything needed to turn its features back
/// into motion on the input's skeleton and frame rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub gan: Gan,
    /// The clip at the working rate, encoded (layout, skeleton and decoder template).
    pub features: Features,
    pub options: FeatureOptions,
    /// Seconds per frame of the user's input: outputs are written at this rate.
    pub input_frame_time: f64,
}

impl Model {
    /// The model as a self-contained binary (weights, pyramid, normalisation, clip, version).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::default();
        self.gan.write(&mut w);
        write_motion(&mut w, &self.features.template);
        match &self.options.feet {
            Some(feet) => {
                w.u64(1);
                write_strings(&mut w, feet);
            }
            None => w.u64(0),
        }
        write_strings(&mut w, &self.options.exclude);
        w.f64(self.options.static_epsilon as f64);
        w.f64(self.options.contact_speed as f64);
        w.f64(self.input_frame_time);
        w.finish()
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Model, ModelError> {
        let mut r = Reader::open(bytes)?;
        let gan = Gan::read(&mut r)?;
        let clip = read_motion(&mut r)?;
        let feet = match r.u64("feet flag")? {
            0 => None,
            1 => Some(read_strings(&mut r, "feet")?),
            _ => return Err(ModelError::Corrupt("bad feet flag".into())),
        };
        let exclude = read_strings(&mut r, "excluded joints")?;
        let static_epsilon = r.f64("static epsilon")? as f32;
        let contact_speed = r.f64("contact speed")? as f32;
        let input_frame_time = r.f64("frame time")?;
        r.end()?;
        if !(input_frame_time.is_finite() && input_frame_time > 0.0) {
            return Err(ModelError::Corrupt(format!("frame time {input_frame_time}")));
        }
        let options = FeatureOptions { feet, exclude, static_epsilon, contact_speed };
        let features = Features::encode(&clip, &options).map_err(|e| ModelError::Corrupt(format!("its clip: {e}")))?;
        if features.layout.channels != gan.channels || features.frames != gan.frames() {
            return Err(ModelError::Corrupt(format!(
                "the clip encodes to {} × {} features but the network has {} × {}",
                features.frames,
                features.layout.channels,
                gan.frames(),
                gan.channels
            )));
        }
        Ok(Model { gan, features, options, input_frame_time })
    }
}

/// One level of the pyramid as motions ([`Model::levels_async`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LevelMotion {
    pub frames: usize,
    /// Seconds per frame at this level.
    pub frame_time: f64,
    /// The standard deviation of the noise this level's generator gets (normalised units).
    pub amplitude: f32,
    pub reconstruction: Motion,
    pub sample: Motion,
}

/// Choices for [`Model::generate_async`].
#[derive(Clone, Debug, PartialEq)]
pub struct GenerateOptions {
    pub seed: u64,
    /// 0: free generation from noise; k > 0: keep the original's structure above level k.
    pub keep_structure: usize,
    /// Keep the root path within the original's range (extended along its travel for longer outputs).
    pub drift_control: bool,
    /// Hold planted feet: the root follows the supporting foot, then leg IK holds each plant.
    pub foot_fix: bool,
    /// Rounds of the coverage search for the coarsest noise ([`crate::search`]) per coverage
    /// window of the result; 0 ships the seed's own draw.
    pub search: usize,
}

/// The coverage search's rounds per window unless asked otherwise: more cover more of the clip
/// for less diversity and a little more jitter (`cargo bench --bench quality -- search=N`).
pub const SEARCH_ROUNDS: usize = 8;

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions { seed: 0, keep_structure: 0, drift_control: true, foot_fix: true, search: SEARCH_ROUNDS }
    }
}

impl Model {
    /// A new motion of exactly `frames` frames at the input's frame rate, on the input skeleton.
    pub async fn generate_async(&self, device: &Device, frames: usize, options: &GenerateOptions) -> Result<Motion, String> {
        self.generate_pinned(device, frames, options, &[]).await
    }

    /// [`Model::generate_async`] that keeps `constraints`: each locked range of `original` (the
    /// clip at the input's rate the model was trained on) appears verbatim where it is placed, the
    /// generation conditioned on it at every level; with a loop the last frame flows into the
    /// first. The post-processing runs before the locks are copied in, so it moves no locked frame.
    pub async fn generate_constrained_async(
        &self,
        device: &Device,
        frames: usize,
        options: &GenerateOptions,
        original: &Motion,
        constraints: &Constraints,
    ) -> Result<Motion, String> {
        self.check_skeleton(&original.skeleton)?;
        let placements = constraints.place(original.frames(), frames)?;
        let scale = self.input_frame_time / self.features.template.frame_time;
        let pins: Vec<Pin> = placements.iter().map(|p| p.pin(scale)).collect();
        let mut out = self.generate_pinned(device, frames, options, &pins).await?;
        locks::apply(&mut out, original, &placements);
        if let Some(mode) = constraints.looping {
            let locked: Vec<_> = placements.iter().map(|p| p.result()).collect();
            locks::close_loop(&mut out, original, mode, &locked);
        }
        Ok(out)
    }

    async fn generate_pinned(
        &self,
        device: &Device,
        frames: usize,
        options: &GenerateOptions,
        pins: &[Pin],
    ) -> Result<Motion, String> {
        // Checked at the working rate, where the clip's last partial frame was dropped (2752 frames
        // at 120 fps train as 688 at 30, which stand for 2749): 8× of the user's clip may be up to
        // 8 working frames past 8× of the model's, and must not be refused for that.
        let work = self.working_frames(frames).max(2);
        let allowed = motif_motion::length::allowed(self.gan.frames());
        let resampled = self.input_frame_time != self.features.template.frame_time;
        let slack = if resampled { motif_motion::length::MAX_RATIO as usize } else { 0 };
        if work < *allowed.start() || work > allowed.end() + slack {
            return Err(format!(
                "{frames} frames is outside 0.25×–8× of the clip ({} frames at the input rate)",
                self.input_frames()
            ));
        }
        let layout = &self.features.layout;
        let c = layout.channels;
        let mut data =
            self.gan.generate_pinned_features(device, work, options.seed, options.keep_structure, pins, options.search).await?;
        if options.drift_control {
            let ground: Vec<usize> = (0..3).filter(|&a| a != layout.up).map(|a| layout.root + a).collect();
            let root = [ground[0], ground[1]];
            keep_root_in_range(&mut data, c, root, &self.features.data);
        }
        let mut out = self.at_input_rate(self.features.decode(&data, work), frames);
        if options.foot_fix && !layout.feet.is_empty() {
            let feet = layout.feet.len();
            let ground = Ground::of(&self.features.template, &layout.feet);
            follow_supporting_feet(&mut out, &layout.feet, &ground.floors, layout.up);
            let labels: Vec<bool> = (0..frames)
                .flat_map(|i| {
                    let t = if frames < 2 { 0 } else { (i as f64 * (work - 1) as f64 / (frames - 1) as f64).round() as usize };
                    let row = &data[t * c..(t + 1) * c];
                    (0..feet).map(move |n| row[layout.contacts + n] > 0.5)
                })
                .collect();
            let contacts = held_contacts(&out, &layout.feet, &labels, &ground, self.options.contact_speed);
            fix_foot_skate(&mut out, &layout.feet, &contacts, &ground);
        }
        if !out.is_finite() {
            return Err(format!("seed {}'s motion has non-finite values: try another seed", options.seed));
        }
        Ok(out)
    }

    /// The model's reconstruction of its clip from z*, as it comes out of the network (no drift
    /// control, no foot fix): how far from a perfect copy the model is, i.e. the diversity
    /// metrics' noise floor for this model.
    pub async fn reconstruct_async(&self, device: &Device) -> Result<Motion, String> {
        let data = self.gan.reconstruct_features(device).await?;
        Ok(self.at_input_rate(self.features.decode(&data, self.gan.frames()), self.input_frames()))
    }

    /// Each trained level, coarsest first, as that level plays: its reconstruction of the clip and
    /// a sample from fresh noise (`seed`), decoded straight from the network (no drift control,
    /// no foot fix) at the level's own length and frame rate (every level spans the clip's
    /// duration).
    pub async fn levels_async(&self, device: &Device, seed: u64) -> Result<Vec<LevelMotion>, String> {
        let finest = self.gan.frames();
        let duration = (finest - 1) as f64 * self.features.template.frame_time;
        let levels = self.gan.level_features(device, seed).await?;
        let level_motion = |data: &[f32], frames: usize, frame_time: f64| {
            let mut motion = self.features.decode(data, frames);
            motion.frame_time = frame_time;
            motion
        };
        Ok(levels
            .into_iter()
            .map(|level| {
                let frame_time = duration / (level.frames.max(2) - 1) as f64;
                LevelMotion {
                    frames: level.frames,
                    frame_time,
                    amplitude: level.amplitude,
                    reconstruction: level_motion(&level.reconstruction, level.frames, frame_time),
                    sample: level_motion(&level.sample, level.frames, frame_time),
                }
            })
            .collect())
    }

    /// A working-rate motion brought to `frames` frames at the input's rate.
    fn at_input_rate(&self, motion: Motion, frames: usize) -> Motion {
        let mut out = if motion.frames() == frames { motion } else { motion.resample_frames(frames) };
        out.frame_time = self.input_frame_time;
        out
    }

    /// Blocking form of [`Model::generate_async`] (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn generate(&self, device: &Device, frames: usize, options: &GenerateOptions) -> Result<Motion, String> {
        pollster::block_on(self.generate_async(device, frames, options))
    }

    /// Blocking form of [`Model::generate_constrained_async`] (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn generate_constrained(
        &self,
        device: &Device,
        frames: usize,
        options: &GenerateOptions,
        original: &Motion,
        constraints: &Constraints,
    ) -> Result<Motion, String> {
        pollster::block_on(self.generate_constrained_async(device, frames, options, original, constraints))
    }

    /// Refuses a clip on another skeleton than the one trained on: its poses would not decode, and
    /// the metrics compare joint by joint.
    pub fn check_skeleton(&self, skeleton: &Skeleton) -> Result<(), String> {
        match self.features.template.skeleton == *skeleton {
            true => Ok(()),
            false => Err("the model was trained on another skeleton".into()),
        }
    }

    /// The clip's length at the input's frame rate.
    pub fn input_frames(&self) -> usize {
        working_frames(self.gan.frames(), self.features.template.frame_time, self.input_frame_time)
    }

    /// The same model with the noise generation starts from `gain` times as strong, at every
    /// level it can start at (training has ended: only generation reads the amplitudes).
    pub fn with_noise_gain(&self, gain: f32) -> Model {
        let mut model = self.clone();
        model.gan.amplitudes.iter_mut().for_each(|a| *a *= gain);
        model
    }

    pub(crate) fn working_frames(&self, frames: usize) -> usize {
        working_frames(frames, self.input_frame_time, self.features.template.frame_time)
    }
}

fn write_strings(w: &mut Writer, v: &[String]) {
    w.usizes(&[v.len()]);
    v.iter().for_each(|s| w.str(s));
}

fn read_strings(r: &mut Reader, what: &str) -> Result<Vec<String>, ModelError> {
    let n = *r.usizes(what)?.first().ok_or_else(|| ModelError::Corrupt(format!("{what}: no count")))?;
    (0..n).map(|_| r.str(what)).collect()
}

fn vec3s(v: &[Vec3]) -> Vec<f32> {
    v.iter().flat_map(|p| p.to_array()).collect()
}

fn write_motion(w: &mut Writer, m: &Motion) {
    w.f64(m.frame_time);
    w.usizes(&[m.skeleton.joints.len()]);
    for j in &m.skeleton.joints {
        w.str(&j.name);
        w.usizes(&[j.parent.map_or(0, |p| p + 1), j.first_channel]);
        w.f32s(&j.offset.to_array());
        w.str(&j.channels.iter().map(|c| c.name()).collect::<Vec<_>>().join(" "));
        w.f32s(&j.end_site.map(|e| e.to_array().to_vec()).unwrap_or_default());
    }
    w.f32s(&m.rotations.iter().flat_map(|q| q.to_array()).collect::<Vec<_>>());
    w.f32s(&vec3s(&m.translations));
}

fn read_motion(r: &mut Reader) -> Result<Motion, ModelError> {
    let bad = |m: &str| ModelError::Corrupt(format!("its clip: {m}"));
    let frame_time = r.f64("clip frame time")?;
    let count = *r.usizes("joint count")?.first().ok_or_else(|| bad("no joint count"))?;
    let mut joints = Vec::with_capacity(count.min(4096));
    for index in 0..count {
        let name = r.str("joint name")?;
        let ids = r.usizes("joint indices")?;
        let offset = r.f32s("joint offset")?;
        let channels = r.str("joint channels")?;
        let end = r.f32s("end site")?;
        let parent = match ids.first() {
            Some(0) => None,
            Some(&p) if p - 1 < index => Some(p - 1),
            _ => return Err(bad("a joint's parent does not come before it")),
        };
        if ids.len() != 2 || offset.len() != 3 || !(end.is_empty() || end.len() == 3) {
            return Err(bad("a joint record has the wrong size"));
        }
        let channels = channels
            .split_whitespace()
            .map(|c| Channel::from_name(c).ok_or_else(|| bad("unknown channel")))
            .collect::<Result<Vec<_>, _>>()?;
        joints.push(Joint {
            name,
            parent,
            offset: Vec3::from_slice(&offset),
            channels,
            first_channel: ids[1],
            end_site: (!end.is_empty()).then(|| Vec3::from_slice(&end)),
        });
    }
    let rotations = r.f32s("rotations")?;
    let translations = r.f32s("translations")?;
    if count == 0 || rotations.len() % (4 * count) != 0 || translations.len() * 4 != rotations.len() * 3 {
        return Err(bad("pose arrays do not match the skeleton"));
    }
    Ok(Motion {
        skeleton: Skeleton { joints },
        frame_time,
        rotations: rotations.chunks_exact(4).map(Quat::from_slice).collect(),
        translations: translations.chunks_exact(3).map(Vec3::from_slice).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bytes::VERSION;
    use crate::contact::ContactLoss;
    use crate::nets::{read, upload};
    use crate::{Config, Preset, Trainer, pyramid};
    use motif_demo::fixtures::walk;

    pub fn tiny_config() -> Config {
        Config {
            hidden: vec![16, 16, 16],
            iterations: 30,
            coarsest_ratio: 0.3,
            growth: 1.6,
            learning_rate: 1e-3,
            ..Config::preset(Preset::Fast)
        }
    }

    fn trained(motion: &Motion, device: &Device) -> Model {
        let prepared = Prepared::new(motion, FeatureOptions::default()).unwrap();
        assert!(prepared.train_data().contact.is_some(), "the test walk has feet");
        let mut trainer = Trainer::new(prepared.train_data(), tiny_config(), device).unwrap();
        while !trainer.is_done() {
            pollster::block_on(trainer.step(20)).unwrap();
        }
        prepared.into_model(trainer.finish().unwrap())
    }

    #[test]
    fn a_fast_clip_generates_exactly_eight_and_a_quarter_times_its_length() {
        // 63 frames at 120 fps train as 16 at 30 fps, which stand for 61 input frames: the range
        // must still take 8× and 0.25× of the 63 the user has.
        let device = Device::flex();
        let mut input = walk(63);
        input.frame_time = 1.0 / 120.0;
        let model = trained(&input, &device);
        for frames in [8 * 63, 63_usize.div_ceil(4)] {
            assert_eq!(model.generate(&device, frames, &GenerateOptions::default()).unwrap().frames(), frames);
        }
    }

    #[test]
    fn trains_generates_exact_lengths_and_round_trips() {
        let device = Device::flex();
        let input = walk(48);
        let model = trained(&input, &device);
        assert_eq!(model.input_frames(), 48);
        let options = GenerateOptions { seed: 3, ..GenerateOptions::default() };
        for frames in [12, 48, 100, 384] {
            let out = model.generate(&device, frames, &options).unwrap();
            assert_eq!(out.frames(), frames);
            assert_eq!(out.frame_time, input.frame_time);
            assert!(out.is_finite());
            let text = motif_bvh::write(&out.to_bvh());
            let back = motif_bvh::read(&text).expect("generated BVH reads back");
            assert_eq!((back.frames(), back.joints.len()), (frames, input.skeleton.joints.len()));
        }
        assert!(model.generate(&device, 11, &options).is_err(), "below 0.25×");
        assert!(model.generate(&device, 385, &options).is_err(), "above 8×");

        // Same seed, same output; another seed, another output; structure mode differs again.
        let a = model.generate(&device, 96, &options).unwrap();
        assert_eq!(a, model.generate(&device, 96, &options).unwrap());
        assert_ne!(a, model.generate(&device, 96, &GenerateOptions { seed: 4, ..options.clone() }).unwrap());
        let kept = GenerateOptions { keep_structure: 2, ..options.clone() };
        assert_ne!(a, model.generate(&device, 96, &kept).unwrap());
        let levels = model.gan.generators.len();
        let past = GenerateOptions { keep_structure: levels, ..options.clone() };
        let refused = model.generate(&device, 96, &past).unwrap_err();
        assert!(refused.starts_with(&format!("structure level {levels} is past the pyramid's finest level")), "{refused}");

        // Save → load → generate gives the same motion.
        let bytes = model.to_bytes();
        let loaded = Model::from_bytes(&bytes).unwrap();
        assert_eq!(loaded, model);
        assert_eq!(loaded.generate(&device, 96, &options).unwrap(), a);

        // The model is for its clip's skeleton only: a renamed joint is another skeleton.
        assert_eq!(loaded.check_skeleton(&input.skeleton), Ok(()));
        let mut other = input.skeleton.clone();
        other.joints[1].name.push('2');
        assert_eq!(loaded.check_skeleton(&other), Err("the model was trained on another skeleton".into()));

        // Damaged files are named as such.
        assert_eq!(Model::from_bytes(b"hello"), Err(ModelError::NotAModel));
        let mut flipped = bytes.clone();
        flipped[bytes.len() / 2] ^= 1;
        assert!(matches!(Model::from_bytes(&flipped), Err(ModelError::Corrupt(m)) if m.contains("checksum")));
        assert!(matches!(Model::from_bytes(&bytes[..bytes.len() - 9]), Err(ModelError::Corrupt(_))));
        let mut newer = bytes.clone();
        newer[8] = 99;
        assert_eq!(Model::from_bytes(&newer), Err(ModelError::Version { found: 99, expected: VERSION }));
    }

    #[test]
    fn every_level_plays_at_its_own_length_and_the_finest_is_the_reconstruction() {
        let device = Device::flex();
        let input = walk(48);
        let model = trained(&input, &device);
        let levels = pollster::block_on(model.levels_async(&device, 5)).unwrap();
        let trained = model.gan.generators.len();
        assert!(trained > 1, "a pyramid of {trained} levels");
        let frames: Vec<usize> = levels.iter().map(|l| l.frames).collect();
        assert_eq!(frames, model.gan.lengths[..trained]);
        let duration = (input.frames() - 1) as f64 * input.frame_time;
        for level in &levels {
            assert_eq!((level.reconstruction.frames(), level.sample.frames()), (level.frames, level.frames));
            assert!((level.frame_time * (level.frames - 1) as f64 - duration).abs() < 1e-9, "every level spans the clip");
            assert_eq!(level.reconstruction.frame_time, level.frame_time);
            assert_ne!(level.reconstruction, level.sample, "fresh noise gives another motion");
        }
        let amplitudes: Vec<f32> = levels.iter().map(|l| l.amplitude).collect();
        assert_eq!(amplitudes, model.gan.amplitudes[..trained]);
        let finest = levels.last().unwrap();
        let reconstruction = pollster::block_on(model.reconstruct_async(&device)).unwrap();
        assert_eq!(
            (&finest.reconstruction.rotations, &finest.reconstruction.translations),
            (&reconstruction.rotations, &reconstruction.translations)
        );
        assert!((finest.frame_time - reconstruction.frame_time).abs() < 1e-12);
        assert_eq!(levels, pollster::block_on(model.levels_async(&device, 5)).unwrap(), "the same seed, the same sample");
    }

    /// At most 1.25× the original's skate on every leg; the original's is ≈ 0 (1e-6 heights/s),
    /// so this floor (a planted foot creeping 1 % of the figure's height a second) stands under it.
    const SKATE_FLOOR: f64 = 0.01;

    #[test]
    fn creatures_trained_tiny_skate_no_more_than_their_originals_on_every_leg() {
        use motif_demo::creature::{self, Creature};
        use motif_metrics::foot_skating_per_leg;
        let device = Device::flex();
        for kind in Creature::ALL {
            let input = creature::generate(kind, &motif_demo::Options { seconds: 8.0, seed: 1 }).unwrap().motion;
            let prepared = Prepared::new(&input, FeatureOptions::default()).unwrap();
            let mut trainer = Trainer::new(prepared.train_data(), Config::preset(Preset::Tiny), &device).unwrap();
            while !trainer.is_done() {
                pollster::block_on(trainer.step(50)).unwrap();
            }
            let model = prepared.into_model(trainer.finish().unwrap());
            let original = foot_skating_per_leg(&input, &input);
            let [raw, fixed] = [false, true].map(|foot_fix| {
                let options = GenerateOptions { seed: 1, foot_fix, ..GenerateOptions::default() };
                foot_skating_per_leg(&input, &model.generate(&device, 2 * input.frames(), &options).unwrap())
            });
            for (((leg, original), (_, raw)), (_, fixed)) in original.iter().zip(&raw).zip(&fixed) {
                let names: Vec<&str> = leg.iter().map(|&j| input.skeleton.joints[j].name.as_str()).collect();
                eprintln!(
                    "{kind:?} {names:?}: skate in heights/s: original {original:.2e}, GAN 2x {raw:.2e}, after the foot fix {fixed:.2e}"
                );
                assert!(*original < 1e-4, "{kind:?} {names:?}: the original skates");
                assert!(
                    *fixed <= (1.25 * original).max(SKATE_FLOOR),
                    "{kind:?} {names:?}: the fix leaves {fixed} of {raw} heights/s"
                );
            }
        }
    }

    /// A shared clip as the CLI reads it.
    fn shared(name: &str) -> Option<Motion> {
        let text = motif_testdata::text(name)?;
        Some(Motion::from_bvh(&motif_bvh::read(&text).unwrap()).without_reference_pose())
    }

    #[test]
    fn locked_ranges_come_out_verbatim_and_loops_close_on_shared_clips() {
        use motif_metrics::score_constraints;
        use motif_motion::locks::Lock;
        let device = Device::flex();
        for name in ["cmu_12_01_walk_pybvh.bvh", "rokoko_jesse_dance.bvh"] {
            let Some(input) = shared(name) else { continue };
            let prepared = Prepared::new(&input, FeatureOptions::default()).unwrap();
            let mut trainer = Trainer::new(prepared.train_data(), Config::preset(Preset::Tiny), &device).unwrap();
            while !trainer.is_done() {
                pollster::block_on(trainer.step(50)).unwrap();
            }
            let model = prepared.into_model(trainer.finish().unwrap());
            let frames = input.frames();
            for (length, constraints) in motif_testdata::lock_cases(frames) {
                let options = GenerateOptions { seed: 7, ..GenerateOptions::default() };
                let out = model.generate_constrained(&device, length, &options, &input, &constraints).unwrap();
                // The BVH round trip, as a user gets the result.
                let back = Motion::from_bvh(&motif_bvh::read(&motif_bvh::write(&out.to_bvh())).unwrap());
                assert_eq!(back.frames(), length);
                let placements = constraints.place(frames, length).unwrap();
                let scores = score_constraints(&input, &back, &placements, constraints.looping.is_some());
                assert!(scores.locked_error < 1e-4, "{name} {constraints:?}: locked frames off by {} rad", scores.locked_error);
                let largest = scores.original_largest_change;
                assert!(scores.pops().is_empty(), "{name} {constraints:?}: {:?} above {largest}", scores.pops());
            }
            let too_long = Constraints { locks: vec![Lock { frames: 0..frames, at: None }], looping: None };
            let error = model.generate_constrained(&device, frames / 2, &GenerateOptions::default(), &input, &too_long);
            assert!(error.unwrap_err().contains("is longer than the"));
        }
    }

    #[test]
    fn tensor_fk_of_the_feet_matches_the_motion_module() {
        let device = Device::flex();
        let prepared = Prepared::new(&walk(40), FeatureOptions::default()).unwrap();
        let f = &prepared.features;
        let (frames, channels) = (f.frames, f.layout.channels);
        // Identity normalisation: the loss reads raw features.
        let loss = ContactLoss::new(contact_layout(f).unwrap(), vec![0.0; channels], vec![1.0; channels]).on(&device);
        let x = upload(&pyramid::to_channel_major(&f.data, frames, channels), channels, frames, &device);
        let steps = loss.foot_steps(&x);
        let reference = f.foot_positions(&f.data, frames);
        let feet = f.layout.feet.len();
        assert_eq!(steps.len(), feet);
        for (n, step) in steps.into_iter().enumerate() {
            let v = read(step);
            for t in 0..frames - 1 {
                let want = reference[(t + 1) * feet + n] - reference[t * feet + n];
                let got = Vec3::new(v[t], v[frames - 1 + t], v[2 * (frames - 1) + t]);
                assert!((want - got).length() < 1e-3 * (1.0 + want.length()), "foot {n} frame {t}: {got} vs {want}");
            }
        }
        // Sliding every planted foot makes the loss grow.
        let still = read(loss.loss(x.clone()))[0];
        let mut sliding = f.data.clone();
        for row in sliding.chunks_mut(channels) {
            row[f.layout.root] += 3.0;
        }
        let slid = upload(&pyramid::to_channel_major(&sliding, frames, channels), channels, frames, &device);
        assert!(read(loss.loss(slid))[0] > still + 0.5 * 3.0 / f.template.skeleton.height() * 0.5);
    }

    #[test]
    fn foot_fix_plants_sliding_feet() {
        let input = walk(48);
        let prepared = Prepared::new(&input, FeatureOptions::default()).unwrap();
        let layout = &prepared.features.layout;
        let feet = layout.feet.len();
        let contacts: Vec<bool> = prepared
            .features
            .data
            .chunks(layout.channels)
            .flat_map(|row| (0..feet).map(move |n| row[layout.contacts + n] > 0.5))
            .collect();
        assert!(contacts.iter().any(|&c| c) && contacts.iter().any(|&c| !c));
        // Drag the whole body forward: every planted foot now slides 0.7 units a frame.
        let mut sliding = input.clone();
        let n = input.skeleton.joints.len();
        for t in 0..input.frames() {
            sliding.translations[t * n].x += 0.7 * t as f32;
        }
        let before = sliding.world_positions();
        let mut fixed = sliding.clone();
        fix_foot_skate(&mut fixed, &layout.feet, &contacts, &Ground::of(&input, &layout.feet));
        let after = fixed.world_positions();
        for (k, &foot) in layout.feet.iter().enumerate() {
            // Toes ride on their foot's fix.
            if layout.chains[k][..layout.chains[k].len() - 1].iter().any(|j| layout.feet.contains(j)) {
                continue;
            }
            for t in 1..input.frames() {
                if contacts[t * feet + k] && contacts[(t - 1) * feet + k] {
                    let moved = (after[t * n + foot] - after[(t - 1) * n + foot]).length();
                    assert!(moved < 0.05, "planted foot {foot} moved {moved} at frame {t}");
                }
            }
        }
        // Joints off the legs are untouched.
        let head = input.skeleton.joints.iter().position(|j| j.name == "Spine").unwrap();
        assert!((0..input.frames()).all(|t| (after[t * n + head] - before[t * n + head]).length() < 1e-4));
    }
}
