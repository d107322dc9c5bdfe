//! Ways to change a clip's length, side by side: the thesis's baselines and training-free motion
//! matching. Each returns exactly the requested number of frames at the input's frame rate.
//!
//! The pyramid GAN is not among them: it needs training first and lives in `motif_gan`, on burn,
//! which this burn-free crate does not depend on. The CLI and the app offer it beside these
//! (`resize --method gan`; `compare` and the app's Compare table add its row).

mod drop;
pub mod matching;
mod pca;
mod resample;
mod seam;

pub use drop::drop_frames;
pub use matching::{MatchOptions, motion_matching, motion_matching_constrained};
pub use resample::resample;
pub use seam::{carve, seam_carve};

use motif_motion::Motion;

/// Every length-changing method Motif can compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    Resample,
    Drop,
    Seam,
    Match,
}

impl Method {
    /// In teaching order: from the naive to the generative.
    pub const ALL: [Method; 4] = [Method::Resample, Method::Drop, Method::Seam, Method::Match];

    /// Short name for the command line and CSV.
    pub fn name(self) -> &'static str {
        match self {
            Method::Resample => "resample",
            Method::Drop => "drop",
            Method::Seam => "seam",
            Method::Match => "match",
        }
    }

    /// Human-readable label for tables and the UI.
    pub fn label(self) -> &'static str {
        match self {
            Method::Resample => "Time resampling",
            Method::Drop => "Random frame drop/duplicate",
            Method::Seam => "Temporal seam carving",
            Method::Match => "Motion matching (GenMM)",
        }
    }

    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether `seed` changes the result.
    pub fn is_random(self) -> bool {
        matches!(self, Method::Drop | Method::Match)
    }
}

/// Runs `method` on `motion`, giving exactly `frames` frames at the input's frame time.
pub fn run(method: Method, motion: &Motion, frames: usize, seed: u64) -> Motion {
    if motion.frames() == 0 {
        return rest_pose(motion, frames);
    }
    match method {
        Method::Resample => resample(motion, frames),
        Method::Drop => drop_frames(motion, frames, seed),
        Method::Seam => seam_carve(motion, frames),
        Method::Match => motion_matching(motion, frames, seed),
    }
}

/// `frames` copies of the skeleton's rest pose: the only thing a clip without frames can give.
fn rest_pose(motion: &Motion, frames: usize) -> Motion {
    let joints = &motion.skeleton.joints;
    Motion {
        skeleton: motion.skeleton.clone(),
        frame_time: motion.frame_time,
        rotations: vec![glam::Quat::IDENTITY; frames * joints.len()],
        translations: (0..frames).flat_map(|_| joints.iter().map(|j| j.offset)).collect(),
    }
}

/// Frames at fractional source times for methods that cut the clip: poses are interpolated, but
/// the root's position on the floor is integrated from the source's per-frame motion, so a cut (a
/// step of more than one source frame) does not make the character jump.
fn sample_with_cuts(motion: &Motion, times: &[f64]) -> Motion {
    let mut out = motion.sample(times, motion.frame_time);
    let joints = motion.skeleton.len();
    let last = motion.frames() - 1;
    let root_at = |t: f64| {
        let i = (t.floor() as usize).min(last);
        let j = (i + 1).min(last);
        motion.translations[i * joints].lerp(motion.translations[j * joints], (t - i as f64) as f32)
    };
    let up = motion.up_axis();
    let mut position = out.translations.first().copied().unwrap_or_default();
    for k in 1..times.len() {
        let (t, before) = (times[k], times[k - 1]);
        // Across a cut, step the way the source steps into this frame.
        let from = if (t - before).abs() <= 1.0 + 1e-9 { before } else { (t - 1.0).max(0.0) };
        position += root_at(t) - root_at(from);
        // Height stays the pose's own; only the floor position is integrated.
        position[up] = out.translations[k * joints][up];
        out.translations[k * joints] = position;
    }
    out
}

#[cfg(test)]
pub(crate) mod tests;
