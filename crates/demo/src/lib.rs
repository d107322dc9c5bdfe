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

use glam::{Mat3, Quat, Vec2, Vec3};
use motif_bvh::{Bvh, Channel, Joint};
use motif_motion::rng::Rng;
use motif_motion::{Motion, Skeleton, forward_kinematics};
use std::f32::consts::{PI, TAU};
use std::ops::Range;

pub mod fixtures;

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
/// Share of full leg length a leg may stretch to; beyond it the pelvis is lowered.
const REACH: f32 = 0.995;
/// Width of the smooth minimum that lowers the pelvis to keep the feet in reach.
const REACH_BLEND: f32 = 3.0;

/// The moves, each recognisable on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Move {
    /// Step to the side, bring the other foot in to touch; arms swing with the travel.
    StepTouch,
    /// Arms out to the sides, a wave running through them; knees bounce.
    ArmWave,
    /// High-knee march forward four steps and back four, arms swinging.
    March,
    /// A full turn on the spot in small steps, hands in front of the chest.
    Turn,
    /// Wide stance, hips swaying side to side, a clap on every beat.
    SwayClap,
    /// Four front kicks, alternating legs, arms out for balance.
    Kick,
    /// Six jumping jacks: feet apart with hands overhead, then together with hands down.
    JumpingJack,
}

impl Move {
    pub const ALL: [Move; 7] =
        [Move::StepTouch, Move::ArmWave, Move::March, Move::Turn, Move::SwayClap, Move::Kick, Move::JumpingJack];

    pub fn name(self) -> &'static str {
        match self {
            Move::StepTouch => "step-touch",
            Move::ArmWave => "arm wave",
            Move::March => "march",
            Move::Turn => "turn",
            Move::SwayClap => "sway and clap",
            Move::Kick => "kick",
            Move::JumpingJack => "jumping jack",
        }
    }
}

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
    /// The dance as BVH values rounded to 4 decimals (1e-4 cm, 1e-4°), which keeps files small.
    pub fn to_bvh(&self) -> Bvh {
        let mut bvh = self.motion.to_bvh();
        for value in &mut bvh.values {
            // `+ 0.0` turns -0 into 0.
            *value = (*value * 1e4).round() / 1e4 + 0.0;
        }
        bvh
    }
}

/// Generates the dance, or says why the options are out of range.
pub fn generate(options: &Options) -> Result<Dance, String> {
    let Options { seconds, seed } = *options;
    if !(MIN_SECONDS..=MAX_SECONDS).contains(&seconds) {
        return Err(format!("demo length must be from {MIN_SECONDS} to {MAX_SECONDS} seconds, got {seconds}"));
    }
    let frames = (seconds * FPS).round() as usize;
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
        pose_frame(&mut pose, &schedule, &targets, t);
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

// Joint indices in file order (parents before children), as `skeleton` builds them.
const HIPS: usize = 0;
/// Per side (left, right): up-leg, leg, foot.
const LEG: [[usize; 3]; 2] = [[2, 3, 4], [7, 8, 9]];
const LOWER_BACK: usize = 11;
const SPINE1: usize = 13;
const NECK1: usize = 15;
const HEAD: usize = 16;
/// Per side: shoulder (clavicle), arm, fore-arm, hand.
const ARM: [[usize; 4]; 2] = [[17, 18, 19, 20], [24, 25, 26, 27]];
/// +1 for the left side (+X), -1 for the right.
const SIDE: [f32; 2] = [1.0, -1.0];
/// Share of the spine's bend, twist and side bend taken by LowerBack, Spine and Spine1.
const SPINE_SHARE: [f32; 3] = [0.3, 0.35, 0.35];

/// The 31-joint CMU-style skeleton (the cgspeed names, hierarchy and channel layout).
pub fn skeleton() -> Skeleton {
    struct Builder(Vec<Joint>);
    impl Builder {
        fn add(&mut self, name: &str, parent: Option<usize>, offset: [f32; 3], end: Option<[f32; 3]>) -> usize {
            let first_channel = self.0.last().map_or(0, |j| j.first_channel + j.channels.len());
            let channels = if parent.is_none() {
                vec![
                    Channel::Xposition,
                    Channel::Yposition,
                    Channel::Zposition,
                    Channel::Zrotation,
                    Channel::Yrotation,
                    Channel::Xrotation,
                ]
            } else {
                vec![Channel::Zrotation, Channel::Yrotation, Channel::Xrotation]
            };
            self.0.push(Joint {
                name: name.to_string(),
                parent,
                offset: Vec3::from(offset),
                channels,
                first_channel,
                end_site: end.map(Vec3::from),
            });
            self.0.len() - 1
        }
    }
    let mut b = Builder(Vec::with_capacity(31));
    let hips = b.add("Hips", None, [0.0; 3], None);
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        let hip = b.add(&format!("{}HipJoint", &side[..1]), Some(hips), [0.0; 3], None);
        let up = b.add(&format!("{side}UpLeg"), Some(hip), [9.0 * s, -6.0, 0.0], None);
        let leg = b.add(&format!("{side}Leg"), Some(up), [0.0, -42.0, 0.0], None);
        let foot = b.add(&format!("{side}Foot"), Some(leg), [0.0, -41.0, 0.0], None);
        b.add(&format!("{side}ToeBase"), Some(foot), [0.0, -6.0, 13.0], Some([0.0, 0.0, 6.0]));
    }
    let lower_back = b.add("LowerBack", Some(hips), [0.0; 3], None);
    let spine = b.add("Spine", Some(lower_back), [0.0, 12.0, -1.0], None);
    let chest = b.add("Spine1", Some(spine), [0.0, 14.0, 1.0], None);
    let neck = b.add("Neck", Some(chest), [0.0; 3], None);
    let neck1 = b.add("Neck1", Some(neck), [0.0, 20.0, -1.0], None);
    b.add("Head", Some(neck1), [0.0, 8.0, 1.0], Some([0.0, 18.0, 0.0]));
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        let shoulder = b.add(&format!("{side}Shoulder"), Some(chest), [0.0; 3], None);
        let arm = b.add(&format!("{side}Arm"), Some(shoulder), [17.0 * s, 18.0, -2.0], None);
        let fore = b.add(&format!("{side}ForeArm"), Some(arm), [28.0 * s, 0.0, 0.0], None);
        let hand = b.add(&format!("{side}Hand"), Some(fore), [25.0 * s, 0.0, 0.0], None);
        let fingers = b.add(&format!("{side}FingerBase"), Some(hand), [0.0; 3], None);
        b.add(&format!("{side}HandIndex1"), Some(fingers), [4.0 * s, 0.0, 0.0], Some([4.0 * s, 0.0, 0.0]));
        b.add(&format!("{}Thumb", &side[..1]), Some(hand), [0.0; 3], Some([2.5 * s, 0.0, 2.5]));
    }
    Skeleton { joints: b.0 }
}

// ---------------------------------------------------------------------------------------------
// Easing

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// sin²(πs): 0 with zero slope at both ends, 1 in the middle.
fn hump(s: f32) -> f32 {
    (PI * s).sin().powi(2)
}

/// Position along 0..1 of a motion whose speed ramps up and down with half-cosines over the
/// first and last `ramp` share of the time (0 < ramp ≤ 0.5) and is constant in between.
fn ease_trapezoid(x: f32, ramp: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    let speed = 1.0 / (1.0 - ramp);
    let ramp_up = |x: f32| speed * (x / 2.0 - ramp / TAU * (PI * x / ramp).sin());
    if x < ramp {
        ramp_up(x)
    } else if x <= 1.0 - ramp {
        speed * (ramp / 2.0 + x - ramp)
    } else {
        1.0 - ramp_up(1.0 - x)
    }
}

/// Smoothstep interpolation of values given at whole beats 0, 1, 2, …
fn keyframes(values: &[f32], beats: f32) -> f32 {
    let last = values.len() - 1;
    let k = (beats.max(0.0).floor() as usize).min(last);
    let next = (k + 1).min(last);
    values[k] + (values[next] - values[k]) * smoothstep(beats - k as f32)
}

/// Smooth minimum (C¹), never above `min(a, b)`.
fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k / 4.0
}

fn mirror(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, v.z)
}

// ---------------------------------------------------------------------------------------------
// The step plan

/// Where a planted foot is: its ankle position and the heading of its toes (radians about +Y).
#[derive(Clone, Copy, Debug)]
struct Plant {
    ankle: Vec3,
    yaw: f32,
}

/// How a foot travels between plants.
#[derive(Clone, Copy, Debug)]
struct Style {
    /// Peak ankle lift.
    height: f32,
    /// Peak toe-down pitch (radians).
    pitch: f32,
    /// Peak extension along the foot's heading (a kick), on top of the path between plants.
    reach: f32,
    /// Lift on a parabola that leaves the floor at speed (a jump) instead of easing off it.
    ballistic: bool,
    /// How much of the foot's pull on the pelvis it loses mid-swing (1: pelvis over the other foot).
    unweight: f32,
}

impl Style {
    fn step(height: f32, pitch: f32) -> Style {
        Style { height, pitch, reach: 0.0, ballistic: false, unweight: 0.6 }
    }
}

#[derive(Clone, Copy, Debug)]
struct Step {
    lift: f32,
    land: f32,
    from: Plant,
    to: Plant,
    style: Style,
}

/// Where one foot should be at a time.
#[derive(Clone, Copy, Debug)]
struct FootTarget {
    ankle: Vec3,
    yaw: f32,
    pitch: f32,
    /// Progress through the swing (0..1), `None` when planted.
    swing: Option<f32>,
    /// Weight of this foot in the pelvis' position over the feet.
    weight: f32,
}

#[derive(Clone, Debug)]
struct FootPlan {
    start: Plant,
    steps: Vec<Step>,
}

impl FootPlan {
    /// The plant the foot ends on so far.
    fn last(&self) -> Plant {
        self.steps.last().map_or(self.start, |s| s.to)
    }

    fn step(&mut self, lift: f32, land: f32, to: Plant, style: Style) {
        debug_assert!(self.steps.last().is_none_or(|s| s.land <= lift) && lift < land);
        let from = self.last();
        self.steps.push(Step { lift, land, from, to, style });
    }

    fn at(&self, t: f32) -> FootTarget {
        // Steps are in time order: the last one lifted by `t` decides.
        let index = self.steps.partition_point(|s| s.lift <= t);
        let Some(step) = index.checked_sub(1).map(|i| &self.steps[i]).filter(|s| t < s.land) else {
            let plant = index.checked_sub(1).map_or(self.start, |i| self.steps[i].to);
            return FootTarget { ankle: plant.ankle, yaw: plant.yaw, pitch: 0.0, swing: None, weight: 1.0 };
        };
        let s = (t - step.lift) / (step.land - step.lift);
        let style = step.style;
        let e = smoothstep(s);
        let yaw = step.from.yaw + (step.to.yaw - step.from.yaw) * e;
        let lift = if style.ballistic { 4.0 * s * (1.0 - s) } else { hump(s) };
        let heading = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        let ankle =
            step.from.ankle.lerp(step.to.ankle, e) + Vec3::Y * (style.height * lift) + heading * (style.reach * hump(s).powi(2));
        FootTarget { ankle, yaw, pitch: style.pitch * hump(s), swing: Some(s), weight: 1.0 - style.unweight * hump(s) }
    }
}

// ---------------------------------------------------------------------------------------------
// Upper-body poses

/// Everything but the feet, in the dancer's facing frame (x left, y up, z forward).
#[derive(Clone, Copy, Debug)]
struct Pose {
    /// Pelvis offset from its place over the feet (y from the standing height).
    pelvis: Vec3,
    /// Pelvis pitch (x, + forward), yaw (y, + left) and roll (z, + towards the right), radians.
    hips: Vec3,
    /// Spine bend, twist and side bend in the same convention, spread over three joints.
    spine: Vec3,
    head: Vec3,
    /// Wrist targets relative to each shoulder joint, in the chest's frame.
    hands: [Vec3; 2],
    /// Directions the elbows point to, in the chest's frame.
    elbows: [Vec3; 2],
    /// Wrist flex about the elbow's hinge axis, radians.
    wrists: [f32; 2],
}

impl Pose {
    /// Arms hanging, elbows a little back.
    fn neutral() -> Pose {
        Pose {
            pelvis: Vec3::ZERO,
            hips: Vec3::ZERO,
            spine: Vec3::new(0.03, 0.0, 0.0),
            head: Vec3::ZERO,
            hands: sides(Vec3::new(4.0, -50.0, 5.0)),
            elbows: sides(Vec3::new(0.2, 0.0, -1.0)),
            wrists: [0.0; 2],
        }
    }

    /// `self += w · other`: poses are blended as weighted sums whose weights add up to one.
    fn add_weighted(&mut self, other: &Pose, w: f32) {
        self.pelvis += w * other.pelvis;
        self.hips += w * other.hips;
        self.spine += w * other.spine;
        self.head += w * other.head;
        for i in 0..2 {
            self.hands[i] += w * other.hands[i];
            self.elbows[i] += w * other.elbows[i];
            self.wrists[i] += w * other.wrists[i];
        }
    }

    fn zero() -> Pose {
        Pose {
            pelvis: Vec3::ZERO,
            hips: Vec3::ZERO,
            spine: Vec3::ZERO,
            head: Vec3::ZERO,
            hands: [Vec3::ZERO; 2],
            elbows: [Vec3::ZERO; 2],
            wrists: [0.0; 2],
        }
    }
}

/// A left-side value and its mirror image for the right.
fn sides(left: Vec3) -> [Vec3; 2] {
    [left, mirror(left)]
}

// ---------------------------------------------------------------------------------------------
// Choreography

/// One move placed in time and space.
#[derive(Clone, Copy, Debug)]
struct Scheduled {
    kind: Move,
    /// Start time and beat length, seconds.
    start: f32,
    beat: f32,
    /// Where the stance centre is and where the dancer faces when the move starts.
    origin: Vec3,
    yaw: f32,
    /// Which side leads (+1 left, -1 right); for the turn also its direction.
    side: f32,
    /// Size of the move's dynamics (bounce, sway, lean, jump height), about 1.
    amp: f32,
}

/// Foot index of the leading side.
fn lead(side: f32) -> usize {
    if side > 0.0 { 0 } else { 1 }
}

impl Scheduled {
    /// Beats since the move started, clamped to the move.
    fn beats(&self, t: f32) -> f32 {
        ((t - self.start) / self.beat).clamp(0.0, BEATS)
    }

    fn time(&self, beats: f32) -> f32 {
        self.start + beats * self.beat
    }

    /// A plant at a point of the move's frame (x left, z forward), with a heading relative to it.
    fn plant(&self, x: f32, z: f32, yaw: f32) -> Plant {
        let ankle = self.origin + Quat::from_rotation_y(self.yaw) * Vec3::new(x, ANKLE_Y, z);
        Plant { ankle: Vec3::new(ankle.x, ANKLE_Y, ankle.z), yaw: self.yaw + yaw }
    }

    /// Facing of the turn at a number of beats: a full turn with eased speed over beats 0.25–7.25.
    fn turn_yaw(&self, beats: f32) -> f32 {
        self.yaw + self.side * TAU * ease_trapezoid((beats - 0.25) / 7.0, TURN_RAMP)
    }

    /// Where the dancer faces at time `t`.
    fn facing(&self, t: f32) -> f32 {
        match self.kind {
            Move::Turn => self.turn_yaw(self.beats(t)),
            _ => self.yaw,
        }
    }

    /// Adds this move's steps to the plan; every move starts and ends in the neutral stance.
    fn plan(&self, feet: &mut [FootPlan; 2]) {
        let d = self.side;
        let (lead, trail) = (lead(d), 1 - lead(d));
        let mut step = |foot: usize, lift: f32, land: f32, to: Plant, style: Style| {
            feet[foot].step(self.time(lift), self.time(land), to, style);
        };
        let at = |x: f32, z: f32| self.plant(x, z, 0.0);
        match self.kind {
            Move::StepTouch => {
                // (foot, x): out, touch, across, touch, out, touch, home, home.
                let pattern = [
                    (lead, 25.0),
                    (trail, 5.0),
                    (trail, -25.0),
                    (lead, -5.0),
                    (lead, 25.0),
                    (trail, 5.0),
                    (trail, -STANCE_X),
                    (lead, STANCE_X),
                ];
                for (k, (foot, x)) in pattern.into_iter().enumerate() {
                    let k = k as f32;
                    step(foot, k + 0.15, k + 0.75, at(d * x, 0.0), Style::step(8.0, 0.2));
                }
            }
            Move::ArmWave | Move::SwayClap => {
                // Step out into a wide stance and back; the wave opens with the leading foot.
                let (foot, width) = if self.kind == Move::ArmWave { (lead, 20.0) } else { (trail, 22.0) };
                let s = SIDE[foot];
                step(foot, 0.2, 0.8, at(s * width, 0.0), Style::step(6.0, 0.15));
                step(foot, 7.2, 7.8, at(s * STANCE_X, 0.0), Style::step(6.0, 0.15));
            }
            Move::March => {
                // Forward 20, 40, 60, close; back 40, 20, 0, close.
                let pattern = [20.0, 40.0, 60.0, 60.0, 40.0, 20.0, 0.0, 0.0];
                for (k, z) in pattern.into_iter().enumerate() {
                    let foot = if k % 2 == 0 { lead } else { trail };
                    let k = k as f32;
                    let style = Style::step(22.0 * self.amp, 0.35);
                    step(foot, k + 0.1, k + 0.8, at(SIDE[foot] * STANCE_X, z), style);
                }
            }
            Move::Turn => {
                // Sixteen small steps, each landing in the neutral stance of the facing a little
                // ahead, so that the planted foot never lags the pelvis by much.
                for k in 0..16 {
                    let foot = if k % 2 == 0 { lead } else { trail };
                    let (lift, land) = (0.5 * k as f32 + 0.05, 0.5 * k as f32 + 0.4);
                    let yaw = self.turn_yaw(land + 0.25);
                    let ankle = self.origin + Quat::from_rotation_y(yaw) * Vec3::new(SIDE[foot] * STANCE_X, 0.0, 0.0);
                    let to = Plant { ankle: Vec3::new(ankle.x, ANKLE_Y, ankle.z), yaw };
                    step(foot, lift, land, to, Style { unweight: 0.5, ..Style::step(5.0, 0.15) });
                }
            }
            Move::Kick => {
                for k in 0..4 {
                    let foot = if k % 2 == 0 { lead } else { trail };
                    let k = 2.0 * k as f32;
                    let style = Style {
                        // Ankle 70 cm up and 78 forward: the leg nearly straight.
                        height: 62.0,
                        pitch: 0.9,
                        reach: 78.0,
                        ballistic: false,
                        unweight: 0.97,
                    };
                    step(foot, k + 0.2, k + 1.8, at(SIDE[foot] * STANCE_X, 0.0), style);
                }
            }
            Move::JumpingJack => {
                let style = Style { height: 1.4 * self.jump_height(), pitch: 0.3, reach: 0.0, ballistic: true, unweight: 0.0 };
                for j in 0..6 {
                    let x = if j % 2 == 0 { 24.0 } else { STANCE_X };
                    let takeoff = JACK_TAKEOFF + j as f32;
                    for (foot, side) in SIDE.into_iter().enumerate() {
                        step(foot, takeoff, takeoff + 0.5, at(side * x, 0.0), style);
                    }
                }
            }
        }
    }

    /// Crouch depth of the jumping jack; the flight height follows so that take-off and
    /// landing speeds match the crouch's.
    fn jack_crouch(&self) -> f32 {
        12.0 * self.amp
    }

    fn jump_height(&self) -> f32 {
        PI * self.jack_crouch() / 4.0
    }

    /// The pose of this move at time `t` (clamped to the move).
    fn pose(&self, t: f32) -> Pose {
        let u = self.beats(t);
        let (d, a) = (self.side, self.amp);
        let mut pose = Pose::neutral();
        match self.kind {
            Move::StepTouch => {
                // Where the feet take the body (-1..1 towards the leading side), beat by beat.
                let travel = d * keyframes(&[0.0, 0.5, 1.0, 0.0, -1.0, 0.0, 1.0, 0.5, 0.0], u);
                let dip = hump(u - 0.25);
                pose.pelvis.y = -3.0 * a * dip;
                pose.hips.z = -0.05 * travel;
                pose.spine.z = 0.06 * travel;
                pose.head.z = -0.05 * travel;
                let swing = Vec3::new(12.0 * travel, 4.0 * dip, 0.0);
                pose.hands = sides(Vec3::new(-4.0, -30.0, 24.0)).map(|h| h + swing);
                pose.elbows = sides(Vec3::new(0.5, -1.0, -0.5));
                pose.wrists = [0.3; 2];
            }
            Move::ArmWave => {
                // The wave starts in the leading arm; the other arm lags a quarter period, the
                // elbow lags its hand by a quarter and the wrist lags the elbow by another.
                let bounce = hump(u);
                pose.pelvis.y = -4.0 * a * bounce;
                let lead = lead(d);
                for arm in 0..2 {
                    let phase = PI * u - if arm == lead { 0.0 } else { PI / 2.0 };
                    let hand = Vec3::new(46.0, 14.0 * a * phase.sin(), 4.0);
                    // Elbows down (as in the poses before and after) when the wave starts and ends.
                    let elbow = Vec3::new(0.0, -phase.cos(), -0.4);
                    pose.hands[arm] = if arm == 0 { hand } else { mirror(hand) };
                    pose.elbows[arm] = if arm == 0 { elbow } else { mirror(elbow) };
                    pose.wrists[arm] = 0.5 * (phase - PI).sin();
                }
                let wave = (PI * u).sin();
                pose.spine.z = 0.06 * wave;
                pose.head.z = -0.08 * wave;
                pose.head.x = -0.05;
            }
            Move::March => {
                // Arms swing against the legs: the leading arm goes back as the leading leg lifts.
                let swing = -(PI * u).sin();
                pose.pelvis.y = -2.0 * a * hump(u);
                pose.hips.y = 0.08 * d * swing;
                pose.spine = Vec3::new(0.05, -0.1 * d * swing, 0.0);
                let arm = |s: f32| Vec3::new(-2.0, -38.0, 6.0 + 20.0 * s);
                let lead = lead(d);
                pose.hands[lead] = arm(swing);
                pose.hands[1 - lead] = arm(-swing);
                pose.hands[1] = mirror(pose.hands[1]);
                pose.elbows = sides(Vec3::new(0.1, -0.3, -1.0));
            }
            Move::Turn => {
                // Head and chest lead the turn; the arms open as it speeds up.
                let peak = TAU / (7.0 * (1.0 - TURN_RAMP));
                let open = (self.turn_yaw(u + 0.05) - self.turn_yaw(u - 0.05)).abs() / (0.1 * peak);
                pose.pelvis.y = -3.0 * a;
                pose.head.y = 0.35 * d * open;
                pose.spine.y = 0.12 * d * open;
                pose.hands = sides(Vec3::new(-13.0 + 22.0 * open, -18.0 + 6.0 * open, 26.0 - 6.0 * open));
                pose.elbows = sides(Vec3::new(1.0, -0.4, 0.0));
            }
            Move::SwayClap => {
                // Hips sway one side a beat; hands clap in front of the face on every beat,
                // following the sway.
                let sway = (PI * u).sin();
                let clap = (PI * u).cos().powi(2);
                pose.pelvis = Vec3::new(7.0 * a * sway, -5.0 - 2.0 * a * hump(u), 0.0);
                pose.hips.z = -0.08 * sway;
                pose.spine.z = 0.12 * sway;
                pose.head.x = 0.1 * clap;
                let centre = 10.0 * sway;
                let half_gap = 1.5 + 13.0 * (1.0 - clap);
                // Shoulder joints sit 17 cm either side of the chest centre.
                pose.hands[0] = Vec3::new(centre + half_gap - 17.0, 8.0, 28.0);
                pose.hands[1] = Vec3::new(centre - half_gap + 17.0, 8.0, 28.0);
                pose.elbows = sides(Vec3::new(1.0, -1.0, 0.0));
                pose.wrists = [-0.2; 2];
            }
            Move::Kick => {
                // Lean back into each kick; the arm opposite the kicking leg swings forward.
                let k = ((u - 0.2) / 2.0).floor().clamp(0.0, 3.0);
                let lean = hump(((u - 0.2 - 2.0 * k) / 1.6).clamp(0.0, 1.0));
                let kicking = if (k as usize).is_multiple_of(2) { lead(d) } else { 1 - lead(d) };
                pose.pelvis.y = -2.0 * lean;
                pose.hips.x = -0.12 * a * lean;
                pose.spine.x = -0.06 * lean;
                for arm in 0..2 {
                    let forward = if arm == kicking { 0.0 } else { 16.0 * lean };
                    let hand = Vec3::new(34.0, -22.0 + 10.0 * lean, 14.0 + forward);
                    pose.hands[arm] = if arm == 0 { hand } else { mirror(hand) };
                }
                pose.elbows = sides(Vec3::new(0.0, -1.0, -0.3));
            }
            Move::JumpingJack => {
                pose.pelvis.y = self.jack_height(u);
                // Arms open on the way out and close on the way in, over the beat around each
                // flight, sweeping the frontal plane from hanging (0) to overhead (2.9 rad).
                let open = (0..6)
                    .map(|j| {
                        let s = smoothstep(u - JACK_TAKEOFF - j as f32 + 0.25);
                        if j % 2 == 0 { s } else { -s }
                    })
                    .sum::<f32>();
                let angle = 2.9 * open;
                pose.hands = sides(Vec3::new(50.0 * angle.sin(), -50.0 * angle.cos(), 6.0));
                pose.elbows = sides(Vec3::new(0.0, 0.0, -1.0));
                pose.spine.x = -0.05 * open;
                pose.head.x = -0.08 * open;
            }
        }
        pose
    }

    /// Pelvis height of the jumping jack relative to standing: a crouch into the first jump,
    /// parabolic flights, a dip between landing and take-off, and a settle after the last.
    /// Each piece meets the next with the same height and speed.
    fn jack_height(&self, u: f32) -> f32 {
        let crouch = self.jack_crouch();
        let flight = self.jump_height();
        let first = JACK_TAKEOFF;
        let last_landing = first + 5.5;
        if u < first - 1.0 || u >= last_landing + 1.0 {
            0.0
        } else if u < first {
            // Hermite: rest → rising at the speed of take-off (2πC per beat).
            let g = u - (first - 1.0);
            TAU * crouch * (g * g * g - g * g)
        } else if u >= last_landing {
            let g = u - last_landing;
            -TAU * crouch * (g * g * g - 2.0 * g * g + g)
        } else {
            let phase = (u - first).fract();
            if phase < 0.5 {
                let s = phase / 0.5;
                flight * 4.0 * s * (1.0 - s)
            } else {
                -crouch * (PI * (phase - 0.5) / 0.5).sin()
            }
        }
    }
}

/// Share of the turn spent speeding up, and again slowing down.
const TURN_RAMP: f32 = 0.2;

/// Beat of the first jumping-jack take-off; one jump a beat, half a beat in the air.
const JACK_TAKEOFF: f32 = 1.25;

/// Picks the moves (each run of seven in a seeded order, no move twice in a row), places them
/// one after another and plans the feet.
fn choreograph(moves: usize, beat: f32, seed: u64) -> (Vec<Scheduled>, [FootPlan; 2]) {
    let mut rng = Rng::new(seed);
    let mut order: Vec<Move> = Vec::with_capacity(moves);
    while order.len() < moves {
        let mut round = Move::ALL;
        for i in (1..round.len()).rev() {
            round.swap(i, rng.below(i + 1));
        }
        if order.last() == Some(&round[0]) {
            let other = 1 + rng.below(round.len() - 1);
            round.swap(0, other);
        }
        order.extend(round);
    }
    order.truncate(moves);

    let start = |x: f32| Plant { ankle: Vec3::new(x, ANKLE_Y, 0.0), yaw: 0.0 };
    let mut feet = [STANCE_X, -STANCE_X].map(|x| FootPlan { start: start(x), steps: Vec::new() });
    let mut schedule = Vec::with_capacity(moves);
    let mut yaw = 0.0;
    for (i, kind) in order.into_iter().enumerate() {
        let [left, right] = [feet[0].last().ankle, feet[1].last().ankle];
        let m = Scheduled {
            kind,
            start: i as f32 * BEATS * beat,
            beat,
            origin: Vec3::new((left.x + right.x) / 2.0, 0.0, (left.z + right.z) / 2.0),
            yaw,
            side: if rng.below(2) == 0 { 1.0 } else { -1.0 },
            amp: rng.uniform(0.85, 1.15) as f32,
        };
        m.plan(&mut feet);
        yaw = m.facing(m.time(BEATS));
        schedule.push(m);
    }
    (schedule, feet)
}

/// Cross-fade weight of move `i` at time `t`: one inside the move, smoothstepping to zero over
/// one beat centred on each boundary with a neighbour, so the weights always add up to one.
fn weight(schedule: &[Scheduled], i: usize, t: f32) -> f32 {
    let m = &schedule[i];
    let end = m.time(BEATS);
    let fade_in = if i == 0 { 1.0 } else { smoothstep((t - m.start) / m.beat + 0.5) };
    let fade_out = if i + 1 == schedule.len() { 1.0 } else { smoothstep((end - t) / m.beat + 0.5) };
    fade_in * fade_out
}

// ---------------------------------------------------------------------------------------------
// Posing one frame

/// One frame's local transforms, and the world transforms of its partly posed state.
struct Frame<'a> {
    skeleton: &'a Skeleton,
    local: Vec<Quat>,
    translation: Vec<Vec3>,
    world_rotation: Vec<Quat>,
    world_position: Vec<Vec3>,
}

impl<'a> Frame<'a> {
    fn new(skeleton: &'a Skeleton) -> Self {
        let n = skeleton.joints.len();
        Frame {
            skeleton,
            local: vec![Quat::IDENTITY; n],
            translation: skeleton.joints.iter().map(|j| j.offset).collect(),
            world_rotation: vec![Quat::IDENTITY; n],
            world_position: vec![Vec3::ZERO; n],
        }
    }

    fn forward_kinematics(&mut self) {
        let Frame { skeleton, local, translation, world_rotation, world_position } = self;
        forward_kinematics(skeleton, local, translation, world_rotation, world_position);
    }

    /// Length of the bone that ends at joint `child`.
    fn bone(&self, child: usize) -> f32 {
        self.translation[child].length()
    }

    /// The rest hinge of a limb whose upper bone ends at `lower`: the bone's rest direction
    /// crossed with the side the middle joint bends towards.
    fn rest_hinge(&self, lower: usize, rest_pole: Vec3) -> Vec3 {
        self.translation[lower].normalize().cross(rest_pole).normalize()
    }

    /// Poses a two-bone limb from its root joint's world position (posed parents, limb not yet)
    /// so the middle joint and the end land where `two_bone` says. Returns the lower bone's
    /// world rotation.
    fn solve_limb(&mut self, [upper, lower, end]: [usize; 3], target: Vec3, pole: Vec3, rest_pole: Vec3) -> Quat {
        let root = self.world_position[upper];
        let (mid, tip, hinge) = two_bone(root, target, self.bone(lower), self.bone(end), pole);
        let rest_hinge = self.rest_hinge(lower, rest_pole);
        let rest = |child: usize| self.translation[child].normalize();
        let upper_world = aim(rest(lower), rest_hinge, (mid - root).normalize(), hinge);
        let lower_world = aim(rest(end), rest_hinge, (tip - mid).normalize(), hinge);
        let parent = self.skeleton.joints[upper].parent.map_or(Quat::IDENTITY, |p| self.world_rotation[p]);
        self.local[upper] = (parent.inverse() * upper_world).normalize();
        self.local[lower] = (upper_world.inverse() * lower_world).normalize();
        lower_world
    }
}

/// The rotation taking the rest frame (bone direction, hinge axis) onto the posed one.
fn aim(rest_dir: Vec3, rest_hinge: Vec3, dir: Vec3, hinge: Vec3) -> Quat {
    let frame = |d: Vec3, h: Vec3| Mat3::from_cols(d, h, d.cross(h));
    Quat::from_mat3(&(frame(dir, hinge) * frame(rest_dir, rest_hinge).transpose())).normalize()
}

/// Solves a two-bone chain (upper bone `a`, lower bone `b`) from `root` towards `target`,
/// bending towards `pole`. Returns the middle joint's position, the end's (the target, or as
/// near as the chain reaches) and the hinge axis, perpendicular to both bones.
fn two_bone(root: Vec3, target: Vec3, a: f32, b: f32, pole: Vec3) -> (Vec3, Vec3, Vec3) {
    let to = target - root;
    let u = to.try_normalize().unwrap_or(Vec3::NEG_Y);
    let d = to.length().clamp((a - b).abs() + 1e-3, (a + b) * (1.0 - 1e-4));
    let x = (a * a - b * b + d * d) / (2.0 * d);
    let r = (a * a - x * x).max(0.0).sqrt();
    let v = (pole - u * pole.dot(u)).try_normalize().unwrap_or_else(|| u.any_orthonormal_vector());
    (root + u * x + v * r, root + u * d, u.cross(v))
}

/// Local rotation from pitch (x), yaw (y) and roll (z) in the Pose convention.
fn turn(angles: Vec3) -> Quat {
    Quat::from_rotation_y(angles.y) * Quat::from_rotation_x(angles.x) * Quat::from_rotation_z(angles.z)
}

fn pose_frame(frame: &mut Frame, schedule: &[Scheduled], feet: &[FootTarget; 2], t: f32) {
    let current = schedule.partition_point(|m| m.start <= t).saturating_sub(1);
    let facing = Quat::from_rotation_y(schedule[current].facing(t));
    let mut pose = Pose::zero();
    for i in current.saturating_sub(1)..(current + 2).min(schedule.len()) {
        let w = weight(schedule, i, t);
        if w > 0.0 {
            pose.add_weighted(&schedule[i].pose(t), w);
        }
    }

    // Pelvis: over the feet (a swinging foot pulls less), offset by the pose, lowered where
    // needed so both feet stay in reach.
    let total: f32 = feet.iter().map(|f| f.weight).sum();
    let over: Vec3 = feet.iter().map(|f| f.ankle * f.weight).sum::<Vec3>() / total;
    let hips = facing * turn(pose.hips);
    let mut pelvis = Vec3::new(over.x, STAND_Y, over.z) + facing * pose.pelvis;
    for (side, foot) in feet.iter().enumerate() {
        let [upper, lower, end] = LEG[side];
        // Hip joints have no offset and never turn: the socket is the up-leg's offset.
        let socket = hips * (frame.translation[upper] + frame.translation[upper - 1]);
        let reach = REACH * (frame.bone(lower) + frame.bone(end));
        let across = Vec2::new(foot.ankle.x - pelvis.x - socket.x, foot.ankle.z - pelvis.z - socket.z).length();
        let highest = foot.ankle.y + (reach * reach - (across * across).min(reach * reach)).sqrt() - socket.y;
        pelvis.y = smooth_min(pelvis.y, highest, REACH_BLEND);
    }

    // Everything the limbs hang from, then one FK pass for where they hang. Joints not set
    // here (hip joints, neck, toes, fingers) stay at identity.
    frame.local.fill(Quat::IDENTITY);
    frame.translation[HIPS] = pelvis;
    frame.local[HIPS] = hips;
    // The spine's bend is shared out so the back curves.
    for (k, share) in SPINE_SHARE.iter().enumerate() {
        frame.local[LOWER_BACK + k] = turn(pose.spine * *share);
    }
    frame.local[NECK1] = turn(pose.head * 0.4);
    frame.local[HEAD] = turn(pose.head * 0.6);
    // The clavicles shrug as the hands rise.
    for side in 0..2 {
        let shrug = 0.12 * smoothstep((pose.hands[side].y + 10.0) / 50.0);
        frame.local[ARM[side][0]] = Quat::from_rotation_z(SIDE[side] * shrug);
    }
    frame.forward_kinematics();

    // Legs: knees point between the pelvis' and the foot's heading; the foot takes the
    // planned heading and pitch.
    let hips_forward = hips * Vec3::Z;
    for (side, foot) in feet.iter().enumerate() {
        let heading = Vec3::new(foot.yaw.sin(), 0.0, foot.yaw.cos());
        let knee = (hips_forward + heading).try_normalize().unwrap_or(heading);
        let shin = frame.solve_limb(LEG[side], foot.ankle, knee, Vec3::Z);
        let sole = Quat::from_rotation_y(foot.yaw) * Quat::from_rotation_x(foot.pitch);
        frame.local[LEG[side][2]] = (shin.inverse() * sole).normalize();
    }

    // Arms: IK from the shoulder to the wrist target, both given in the chest's frame.
    // Elbows bend about the rest Z axis, the first of the ZYX channels, so no bend reaches
    // the Euler singularity of the middle one (Y at ±90°).
    let chest = frame.world_rotation[SPINE1];
    let rest_pole = Vec3::NEG_Y;
    for (side, [_, arm, fore, hand]) in ARM.into_iter().enumerate() {
        let wrist = frame.world_position[arm] + chest * pose.hands[side];
        frame.solve_limb([arm, fore, hand], wrist, chest * pose.elbows[side], rest_pole);
        frame.local[hand] = Quat::from_axis_angle(frame.rest_hinge(fore, rest_pole), pose.wrists[side]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
    fn joint_indices_name_the_joints_they_pose() {
        let skeleton = skeleton();
        let name = |j: usize| skeleton.joints[j].name.as_str();
        assert_eq!([HIPS, LOWER_BACK, SPINE1, NECK1, HEAD].map(name), ["Hips", "LowerBack", "Spine1", "Neck1", "Head"]);
        for (side, word) in ["Left", "Right"].into_iter().enumerate() {
            assert_eq!(LEG[side].map(name), ["UpLeg", "Leg", "Foot"].map(|p| format!("{word}{p}")));
            assert_eq!(name(LEG[side][2] + 1), format!("{word}ToeBase"));
            assert_eq!(ARM[side].map(name), ["Shoulder", "Arm", "ForeArm", "Hand"].map(|p| format!("{word}{p}")));
        }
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

    #[test]
    fn easing_helpers() {
        for ramp in [0.1, 0.2, 0.5] {
            assert_eq!(ease_trapezoid(0.0, ramp), 0.0);
            assert!((ease_trapezoid(1.0, ramp) - 1.0).abs() < 1e-6);
            assert!((ease_trapezoid(0.5, ramp) - 0.5).abs() < 1e-6);
            // Continuous where the pieces meet.
            let x = ramp;
            assert!((ease_trapezoid(x - 1e-4, ramp) - ease_trapezoid(x + 1e-4, ramp)).abs() < 1e-3);
        }
        assert!(smooth_min(1.0, 5.0, 3.0) == 1.0);
        assert!(smooth_min(2.0, 2.0, 3.0) < 2.0);
    }

    #[test]
    fn two_bone_reaches_reachable_targets() {
        let (root, target) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(20.0, -30.0, 10.0));
        let (mid, end, hinge) = two_bone(root, target, 30.0, 25.0, Vec3::Z);
        assert!(end.distance(target) < 1e-3);
        assert!((mid.distance(root) - 30.0).abs() < 1e-3);
        assert!((mid.distance(end) - 25.0).abs() < 1e-3);
        assert!(hinge.dot(mid - root).abs() < 1e-3 && hinge.dot(end - mid).abs() < 1e-3);
        // Out of reach: the chain points straight at the target.
        let (_, end, _) = two_bone(root, root + Vec3::X * 100.0, 30.0, 25.0, Vec3::Z);
        assert!((end - root).normalize().distance(Vec3::X) < 1e-5);
    }
}
