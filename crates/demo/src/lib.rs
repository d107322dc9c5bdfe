//! The synthetic demo dance: a seeded sequence of distinct moves on a 31-joint CMU-style skeleton.
//!
//! No permissively licensed real dance may be embedded in the app, so its default clip is made
//! here. Units are centimetres; Y is up, the dancer faces +Z and its left is +X (as in the cgspeed
//! CMU files, whose joint names, hierarchy and ZYX channel layout it shares; the offsets are our
//! own, a figure about 170 cm tall).
//!
//! Two layers make the motion. The feet follow a step plan: between steps a foot is planted and
//! keeps its world position and orientation exactly, because the legs are solved by analytic
//! two-bone IK towards those targets. Everything else (pelvis offset and tilt, spine, head, hand
//! targets, elbow directions) is a per-move pose, cross-faded with a smoothstep over one beat at
//! each boundary.
//!
//! `schedule` picks and places the moves, `moves` holds each move's steps and pose (one file a
//! move), `steps` turns the step plan into foot targets, and `frame` poses one frame from them on
//! the `skeleton`.

use frame::Frame;
use motif_bvh::Bvh;
use motif_motion::Motion;
use schedule::choreograph;
use std::ops::Range;

pub mod creature;
mod easing;
pub mod fixtures;
mod frame;
mod moves;
mod pose;
mod schedule;
mod skeleton;
mod steps;

pub use moves::Move;
pub use skeleton::skeleton;

/// Frames per second of the generated clip.
pub const FPS: f64 = 30.0;
pub const DEFAULT_SECONDS: f64 = 30.0;
pub const DEFAULT_SEED: u64 = 1;
/// Accepted clip lengths in seconds.
pub const MIN_SECONDS: f64 = 4.0;
pub const MAX_SECONDS: f64 = 600.0;

/// Each move lasts this many beats; the tempo follows from the clip length.
const BEATS: f32 = 8.0;
/// About how long one move takes (the move count is the clip length over this, rounded).
const MOVE_SECONDS: f64 = 4.25;
/// Ankle height of a planted foot (the ball of the foot is then 2 cm above the floor).
const ANKLE_Y: f32 = 8.0;
/// Pelvis height when standing with slightly bent knees.
const STAND_Y: f32 = 95.0;
/// Half the distance between the ankles in the neutral stance.
const STANCE_X: f32 = 10.0;
/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub seconds: f64,
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options { seconds: DEFAULT_SECONDS, seed: DEFAULT_SEED }
    }
}

/// One move of the dance and the frames it spans (boundaries sit mid-way through the cross-fades).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub kind: Move,
    pub frames: Range<usize>,
}

/// A generated dance.
#[derive(Clone, Debug)]
pub struct Dance {
    pub motion: Motion,
    /// Per frame: whether the left and the right foot are planted.
    pub planted: Vec<[bool; 2]>,
    pub segments: Vec<Segment>,
}

impl Dance {
    /// The dance as BVH, rounded as [`rounded_bvh`] says.
    pub fn to_bvh(&self) -> Bvh {
        rounded_bvh(&self.motion)
    }
}

/// A motion as BVH values rounded to 4 decimals (1e-4 cm, 1e-4°), which keeps files small.
pub fn rounded_bvh(motion: &Motion) -> Bvh {
    let mut bvh = motion.to_bvh();
    for value in &mut bvh.values {
        // `+ 0.0` turns -0 into 0.
        *value = (*value * 1e4).round() / 1e4 + 0.0;
    }
    bvh
}

/// Frames at [`FPS`] of a clip `seconds` long, or why that length is out of range.
fn frames_for(seconds: f64) -> Result<usize, String> {
    if !(MIN_SECONDS..=MAX_SECONDS).contains(&seconds) {
        return Err(format!("demo length must be from {MIN_SECONDS} to {MAX_SECONDS} seconds, got {seconds}"));
    }
    Ok((seconds * FPS).round() as usize)
}

/// Generates the dance, or says why the options are out of range.
pub fn generate(options: &Options) -> Result<Dance, String> {
    let Options { seconds, seed } = *options;
    let frames = frames_for(seconds)?;
    let moves = ((seconds / MOVE_SECONDS).round() as usize).max(1);
    let beat = (seconds / moves as f64 / f64::from(BEATS)) as f32;
    let skeleton = skeleton();
    let (schedule, feet) = choreograph(moves, beat, seed);

    let joints = skeleton.joints.len();
    let mut rotations = Vec::with_capacity(frames * joints);
    let mut translations = Vec::with_capacity(frames * joints);
    let mut planted = Vec::with_capacity(frames);
    let mut pose = Frame::new(&skeleton);
    for frame in 0..frames {
        let t = (frame as f64 / FPS) as f32;
        let targets = [feet[0].at(t), feet[1].at(t)];
        pose.pose(&schedule, &targets, t);
        rotations.extend_from_slice(&pose.local);
        translations.extend_from_slice(&pose.translation);
        planted.push([targets[0].swing.is_none(), targets[1].swing.is_none()]);
    }

    let frame_of = |time: f32| ((f64::from(time) * FPS).round() as usize).min(frames);
    let segments = schedule
        .iter()
        .map(|m| Segment { kind: m.kind, frames: frame_of(m.start)..frame_of(m.start + BEATS * m.beat) })
        .collect();
    let motion = Motion { skeleton, frame_time: 1.0 / FPS, rotations, translations };
    Ok(Dance { motion, planted, segments })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::{HIPS, LEG};
    use glam::{Quat, Vec3};
    use motif_bvh as bvh;
    use std::sync::OnceLock;

    /// The default dance, and its BVH text read back as a motion.
    fn default_dance() -> &'static (Dance, Bvh, Motion) {
        static DANCE: OnceLock<(Dance, Bvh, Motion)> = OnceLock::new();
        DANCE.get_or_init(|| {
            let dance = generate(&Options::default()).unwrap();
            let back = bvh::read(&bvh::write(&dance.to_bvh())).unwrap();
            let motion = Motion::from_bvh(&back);
            (dance, back, motion)
        })
    }

    #[test]
    fn default_clip_has_the_cmu_layout_and_length() {
        let (dance, back, _) = default_dance();
        assert_eq!(back.joints.len(), 31);
        assert_eq!(back.channels_per_frame, 96);
        assert_eq!(back.frames(), 900);
        assert!((back.frame_time - 1.0 / 30.0).abs() < 1e-9);
        assert!(back.values.iter().all(|v| v.is_finite()));
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
        assert_eq!(back.joints, dance.motion.skeleton.joints);
        assert_eq!(back.joints.iter().filter(|j| j.end_site.is_some()).count(), 7);
        let height = dance.motion.skeleton.height();
        assert!((160.0..180.0).contains(&height), "height {height}");

        let Some(text) = motif_testdata::text("cmu_12_01_walk_pybvh.bvh") else { return };
        let cmu = bvh::read(&text).unwrap();
        let shape = |b: &Bvh| -> Vec<_> {
            b.joints.iter().map(|j| (j.name.clone(), j.parent, j.channels.clone(), j.end_site.is_some())).collect()
        };
        assert_eq!(shape(back), shape(&cmu));
    }

    #[test]
    fn committed_clip_is_the_default_dance() {
        let (_, back, _) = default_dance();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../www/demo.bvh");
        let committed = bvh::read(&std::fs::read_to_string(path).unwrap()).unwrap();
        assert_eq!(committed.joints, back.joints);
        assert_eq!(committed.values.len(), back.values.len(), "regenerate it: motif demo -o www/demo.bvh");
        for (a, b) in committed.values.iter().zip(&back.values) {
            assert!((a - b).abs() <= 2e-4 * b.abs().max(1.0), "{a} vs {b}: regenerate it: motif demo -o www/demo.bvh");
        }
    }

    #[test]
    fn writes_and_reads_back_the_same_values() {
        let (dance, back, _) = default_dance();
        let written = dance.to_bvh();
        assert_eq!(back.values.len(), written.values.len());
        for (a, b) in back.values.iter().zip(&written.values) {
            assert!((a - b).abs() <= 1e-4 * b.abs().max(1.0), "{a} vs {b}");
        }
    }

    /// World positions of each foot's ankle, toe and toe tip, row-major `frames × 3`.
    fn foot_points(motion: &Motion, side: usize) -> Vec<Vec3> {
        let n = motion.skeleton.joints.len();
        let (foot, toe) = (LEG[side][2], LEG[side][2] + 1);
        let positions = motion.world_positions();
        let ends = motion.world_end_sites();
        (0..motion.frames()).flat_map(|f| [positions[f * n + foot], positions[f * n + toe], ends[f * n + toe].unwrap()]).collect()
    }

    #[test]
    fn planted_feet_stay_put_on_the_floor() {
        // FK of the BVH as written: the IK, the Euler conversion and the rounding all count.
        let (dance, _, motion) = default_dance();
        let frames = motion.frames();
        for side in 0..2 {
            let points = foot_points(motion, side);
            let mut plants = 0;
            let mut planted_frames = 0;
            let mut f = 0;
            while f < frames {
                if !dance.planted[f][side] {
                    f += 1;
                    continue;
                }
                let first = f;
                while f < frames && dance.planted[f][side] {
                    for k in 0..3 {
                        let drift = points[f * 3 + k].distance(points[first * 3 + k]);
                        assert!(drift < 0.01, "side {side}: point {k} drifts {drift} cm at frame {f} (plant from {first})");
                    }
                    f += 1;
                }
                plants += 1;
                planted_frames += f - first;
                // The ball of the foot and the toe tip rest 2 cm above the floor.
                for k in 1..3 {
                    let y = points[first * 3 + k].y;
                    assert!((y - 2.0).abs() < 0.01, "side {side}: plant at frame {first} has toe height {y}");
                }
            }
            assert!(plants >= 20, "side {side}: only {plants} plants");
            assert!(planted_frames * 2 > frames, "side {side}: planted {planted_frames} of {frames} frames");
            let lowest = points.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
            assert!(lowest > 1.0, "side {side}: foot goes down to {lowest} cm");
        }
    }

    /// Per frame: joint positions relative to the hips in the hips' heading frame, and the hips'
    /// height.
    fn pose_features(motion: &Motion) -> Vec<Vec<f32>> {
        let n = motion.skeleton.joints.len();
        let positions = motion.world_positions();
        let rotations = motion.world_rotations();
        (0..motion.frames())
            .map(|f| {
                let forward = rotations[f * n + HIPS] * Vec3::Z;
                let unturn = Quat::from_rotation_y(-forward.x.atan2(forward.z));
                let hips = positions[f * n + HIPS];
                let mut feature: Vec<f32> = (0..n).flat_map(|j| (unturn * (positions[f * n + j] - hips)).to_array()).collect();
                feature.push(hips.y);
                feature
            })
            .collect()
    }

    #[test]
    fn moves_are_distinct() {
        let (dance, _, motion) = default_dance();
        let kinds: Vec<Move> = dance.segments.iter().map(|s| s.kind).collect();
        for kind in Move::ALL {
            assert_eq!(kinds.iter().filter(|&&k| k == kind).count(), 1, "{kinds:?}");
        }
        let features = pose_features(motion);
        let distance = |a: usize, b: usize| -> f32 {
            features[a].iter().zip(&features[b]).map(|(x, y)| (x - y).powi(2)).sum::<f32>().sqrt()
        };
        // Leave out the cross-fades: one beat at each end of a move.
        let beat = (dance.segments[0].frames.len() as f32 / BEATS).round() as usize;
        let cores: Vec<Range<usize>> = dance.segments.iter().map(|s| s.frames.start + beat..s.frames.end - beat).collect();
        // Mean distance from each frame of `a` to its nearest frame of `b` (at least a beat
        // away in time, when `b` is `a`).
        let nearest = |a: &Range<usize>, b: &Range<usize>| -> f32 {
            let sum: f32 = a
                .clone()
                .map(|f| b.clone().filter(|&g| g.abs_diff(f) >= beat).map(|g| distance(f, g)).fold(f32::INFINITY, f32::min))
                .sum();
            sum / a.len() as f32
        };
        let within: Vec<f32> = cores.iter().map(|c| nearest(c, c)).collect();
        for (i, a) in cores.iter().enumerate() {
            for (j, b) in cores.iter().enumerate() {
                if i != j {
                    let between = nearest(a, b);
                    let ratio = between / within[i].max(within[j]);
                    println!("{:>14} → {:<14} {between:6.1} cm, {ratio:4.1}× within", kinds[i].name(), kinds[j].name());
                    assert!(ratio > 3.0, "{} looks like {}", kinds[i].name(), kinds[j].name());
                }
            }
        }
    }

    #[test]
    fn same_seed_same_dance_other_seed_other_dance() {
        let options = Options { seconds: 12.0, seed: 42 };
        let a = generate(&options).unwrap();
        let b = generate(&options).unwrap();
        assert_eq!(a.motion, b.motion);
        assert_eq!(a.planted, b.planted);
        let c = generate(&Options { seed: 43, ..options }).unwrap();
        assert_ne!(a.motion.rotations, c.motion.rotations);
    }

    #[test]
    fn length_follows_the_seconds_asked_for() {
        for (seconds, frames, moves) in [(4.0, 120, 1), (20.0, 600, 5), (40.0, 1200, 9), (61.5, 1845, 14)] {
            let dance = generate(&Options { seconds, seed: 3 }).unwrap();
            assert_eq!(dance.motion.frames(), frames);
            assert_eq!(dance.planted.len(), frames);
            assert_eq!(dance.segments.len(), moves);
            assert_eq!(dance.segments.last().unwrap().frames.end, frames);
            for pair in dance.segments.windows(2) {
                assert_ne!(pair[0].kind, pair[1].kind, "a move twice in a row");
                assert_eq!(pair[0].frames.end, pair[1].frames.start);
            }
        }
        for seconds in [3.9, 600.5, f64::NAN, f64::INFINITY] {
            let error = generate(&Options { seconds, seed: 0 }).unwrap_err();
            assert!(error.contains("seconds"), "{error}");
        }
    }
}
