//! Synthetic many-legged creatures, for tests and the demo: a quadruped's walk and a hexapod's
//! tripod gait, freely redistributable as the dance is.
//!
//! Units are centimetres; Y is up and the creature faces +Z at the start. It walks a gently
//! winding path at a gently varying speed. Each leg follows a step plan (`steps`, as the dance's
//! feet do): it stays planted for the gait's duty share of every cycle, at the point under its
//! hip at mid-stance, and swings to the next plant in between; the legs are solved by two-bone IK
//! (`frame`) towards those targets, the foot keeping the plant's heading, so a planted foot keeps
//! its world position and orientation exactly. The body bobs with the gait; head and tail sway.
//! Joint names say nothing human (no `Foot`, `Toe`, `Hand`): the contacts must be found from the
//! motion.

use crate::frame::Frame;
use crate::skeleton::Builder;
use crate::steps::{FootPlan, Plant, Style};
use crate::{FPS, Options, frames_for};
use glam::{Quat, Vec3};
use motif_bvh::Bvh;
use motif_motion::rng::Rng;
use motif_motion::{Motion, Skeleton};
use std::f32::consts::TAU;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Creature {
    /// Four legs in a lateral-sequence walk (left hind, left fore, right hind, right fore).
    Quadruped,
    /// Six legs in a tripod gait (front and hind of one side with the middle of the other).
    Hexapod,
}

impl Creature {
    pub const ALL: [Creature; 2] = [Creature::Quadruped, Creature::Hexapod];

    pub fn name(self) -> &'static str {
        match self {
            Creature::Quadruped => "quadruped",
            Creature::Hexapod => "hexapod",
        }
    }

    pub fn from_name(name: &str) -> Option<Creature> {
        Creature::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// One leg's joints, hip to toe: the IK solves hip and knee so the ankle reaches its target; the
/// toe (a leaf with an end site) rests on the floor while the leg is planted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Leg {
    pub hip: usize,
    pub knee: usize,
    pub ankle: usize,
    pub toe: usize,
}

/// A generated walk.
#[derive(Clone, Debug)]
pub struct Walk {
    pub motion: Motion,
    pub legs: Vec<Leg>,
    /// Row-major `frames × legs`: whether that leg is planted.
    pub planted: Vec<bool>,
}

impl Walk {
    /// The walk as BVH, rounded as [`crate::rounded_bvh`] says.
    pub fn to_bvh(&self) -> Bvh {
        crate::rounded_bvh(&self.motion)
    }
}

/// How one leg is built and stepped.
struct LegDesign {
    leg: Leg,
    /// Where its ankle is planted, in the body's frame (x left, z forward) at floor level.
    home: Vec3,
    /// Share of the cycle at which its stance starts.
    phase: f32,
    /// The side the knee bends to, in the body's frame; and the same in the rest pose.
    pole: Vec3,
    rest_pole: Vec3,
}

/// A joint that sways: its local rotation is `amplitude` (pitch, yaw, roll, radians) times the
/// sine of the gait phase, shifted by `lag` cycles.
struct Sway {
    joint: usize,
    amplitude: Vec3,
    lag: f32,
}

/// A creature's skeleton and gait.
struct Design {
    skeleton: Skeleton,
    legs: Vec<LegDesign>,
    sways: Vec<Sway>,
    /// Seconds per gait cycle, share of it each leg is planted, and the mean walking speed.
    cycle: f32,
    duty: f32,
    speed: f32,
    /// Root height when walking, and its bob (twice a cycle).
    body_y: f32,
    bob: f32,
    /// Ankle height of a planted foot, and a swinging ankle's peak lift.
    ankle_y: f32,
    lift: f32,
}

/// Left is +X: the sign of each side's x.
const SIDES: [(&str, f32); 2] = [("Left", 1.0), ("Right", -1.0)];

/// A goat-like quadruped about 90 cm tall to the top of its raised head and 65 long: pelvis,
/// spine, chest, neck, head, a hanging tail, and four legs of thigh (hip), shin (knee), paw
/// (ankle) and digits (toe). (Taller than long: `Motion::up_axis` reads the longer of Y and Z
/// as up, so a longer body would be read as lying along Z.)
fn quadruped() -> Design {
    let mut b = Builder(Vec::new());
    let mut legs = Vec::new();
    // Joints in file order (each subtree whole): the legs go in beside the chest and the tail.
    let mut add_legs = |b: &mut Builder, end: &str, parent: usize, socket: [f32; 3], z: f32, phases: [f32; 2], knee: Vec3| {
        for ((side, x), phase) in SIDES.into_iter().zip(phases) {
            let name = |part: &str| format!("{end}{side}{part}");
            let hip = b.add(&name("Thigh"), Some(parent), [socket[0] * x, socket[1], socket[2]], None);
            let knee_joint = b.add(&name("Shin"), Some(hip), [0.0, -25.0, 0.0], None);
            let ankle = b.add(&name("Paw"), Some(knee_joint), [0.0, -25.0, 0.0], None);
            let toe = b.add(&name("Digits"), Some(ankle), [0.0, -5.0, 6.0], Some([0.0, 0.0, 4.0]));
            let leg = Leg { hip, knee: knee_joint, ankle, toe };
            let home = Vec3::new(socket[0] * x, 0.0, z + socket[2]);
            legs.push(LegDesign { leg, home, phase, pole: knee, rest_pole: knee });
        }
    };
    let pelvis = b.add("Pelvis", None, [0.0; 3], None);
    let spine = b.add("Spine", Some(pelvis), [0.0, 2.0, 15.0], None);
    let chest = b.add("Chest", Some(spine), [0.0, 1.0, 15.0], None);
    let neck = b.add("Neck", Some(chest), [0.0, 20.0, 8.0], None);
    let head = b.add("Head", Some(neck), [0.0, 8.0, 4.0], Some([0.0, 4.0, 10.0]));
    // Phases of a lateral-sequence walk: left hind, left fore, right hind, right fore; elbows
    // bend back, knees forward.
    add_legs(&mut b, "Front", chest, [7.0, -4.0, 4.0], 30.0, [0.25, 0.75], Vec3::NEG_Z);
    let tail = b.add("Tail", Some(pelvis), [0.0, 2.0, -5.0], None);
    let tail_tip = b.add("TailTip", Some(tail), [0.0, -10.0, -6.0], Some([0.0, -8.0, -2.0]));
    add_legs(&mut b, "Hind", pelvis, [8.0, -3.0, 0.0], 0.0, [0.0, 0.5], Vec3::Z);
    let sways = vec![
        Sway { joint: neck, amplitude: Vec3::new(0.05, 0.04, 0.0), lag: 0.1 },
        Sway { joint: head, amplitude: Vec3::new(0.06, 0.0, 0.0), lag: 0.2 },
        Sway { joint: tail, amplitude: Vec3::new(0.05, 0.25, 0.0), lag: 0.0 },
        Sway { joint: tail_tip, amplitude: Vec3::new(0.0, 0.3, 0.0), lag: 0.15 },
    ];
    Design {
        skeleton: Skeleton { joints: b.0 },
        legs,
        sways,
        cycle: 0.9,
        duty: 0.7,
        speed: 40.0,
        body_y: 51.0,
        bob: 0.8,
        ankle_y: 5.0,
        lift: 10.0,
    }
}

/// An insect-like hexapod about 20 cm tall and 40 long: thorax, head, abdomen, and six legs of
/// coxa (fixed), femur (hip), tibia (knee, raised above the body), tarsus (ankle) and claw (toe).
fn hexapod() -> Design {
    let mut b = Builder(Vec::new());
    let thorax = b.add("Thorax", None, [0.0; 3], None);
    let head = b.add("Head", Some(thorax), [0.0, 1.0, 9.0], Some([0.0, 0.0, 5.0]));
    let abdomen = b.add("Abdomen", Some(thorax), [0.0, 0.0, -8.0], Some([0.0, -1.0, -14.0]));
    let mut legs = Vec::new();
    for (pair, z) in [8.0f32, 0.0, -8.0].into_iter().enumerate() {
        for (s, (side, x)) in SIDES.into_iter().enumerate() {
            let name = |part: &str| format!("{}{}{part}", &side[..1], pair + 1);
            let coxa = b.add(&name("Coxa"), Some(thorax), [5.0 * x, 0.0, z], None);
            let hip = b.add(&name("Femur"), Some(coxa), [4.0 * x, 0.0, 0.0], None);
            let knee = b.add(&name("Tibia"), Some(hip), [10.0 * x, 6.0, 0.0], None);
            let ankle = b.add(&name("Tarsus"), Some(knee), [4.0 * x, -14.0, 0.0], None);
            let toe = b.add(&name("Claw"), Some(ankle), [3.5 * x, -1.0, 0.0], Some([1.5 * x, 0.0, 0.0]));
            // Tripods: front and hind legs of one side with the middle leg of the other.
            let phase = if (pair + s) % 2 == 0 { 0.0 } else { 0.5 };
            let home = Vec3::new(20.0 * x, 0.0, 1.4 * z);
            legs.push(LegDesign { leg: Leg { hip, knee, ankle, toe }, home, phase, pole: Vec3::Y, rest_pole: Vec3::Y });
        }
    }
    let sways = vec![
        Sway { joint: head, amplitude: Vec3::new(0.04, 0.08, 0.0), lag: 0.0 },
        Sway { joint: abdomen, amplitude: Vec3::new(0.03, 0.06, 0.0), lag: 0.25 },
    ];
    Design {
        skeleton: Skeleton { joints: b.0 },
        legs,
        sways,
        cycle: 0.8,
        duty: 0.55,
        speed: 15.0,
        body_y: 12.0,
        bob: 0.3,
        ankle_y: 1.0,
        lift: 3.0,
    }
}

/// Where the body is and where it heads, sampled finely from before the clip to after it.
struct Path {
    start: f32,
    step: f32,
    points: Vec<(Vec3, f32)>,
}

impl Path {
    /// A path that winds (heading ±0.5 rad over a period of 10 to 16 s) at a speed that varies
    /// by ±15 % over 6 to 9 s, phases drawn from `seed`, over `from..to` seconds.
    fn new(speed: f32, seed: u64, from: f32, to: f32) -> Path {
        let mut rng = Rng::new(seed);
        let mut draw = |lo: f64, hi: f64| rng.uniform(lo, hi) as f32;
        let (turn_period, turn_phase) = (draw(10.0, 16.0), draw(0.0, 1.0));
        let (pace_period, pace_phase) = (draw(6.0, 9.0), draw(0.0, 1.0));
        let heading = |t: f32| 0.5 * (TAU * (t / turn_period + turn_phase)).sin();
        let pace = |t: f32| speed * (1.0 + 0.15 * (TAU * (t / pace_period + pace_phase)).sin());
        let step = 1.0 / 240.0;
        let count = ((to - from) / step).ceil() as usize + 2;
        let mut points = Vec::with_capacity(count);
        let mut at = Vec3::ZERO;
        for k in 0..count {
            let t = from + k as f32 * step;
            points.push((at, heading(t)));
            // Midpoint rule for the next step.
            let mid = heading(t + step / 2.0);
            at += Vec3::new(mid.sin(), 0.0, mid.cos()) * pace(t + step / 2.0) * step;
        }
        // The clip starts at the origin.
        let origin = points[((-from / step).round() as usize).min(count - 1)].0;
        points.iter_mut().for_each(|(p, _)| *p -= origin);
        Path { start: from, step, points }
    }

    /// Position and heading at `t`, interpolated.
    fn at(&self, t: f32) -> (Vec3, f32) {
        let x = ((t - self.start) / self.step).clamp(0.0, (self.points.len() - 2) as f32);
        let k = x.floor() as usize;
        let (a, b) = (self.points[k], self.points[k + 1]);
        let w = x - k as f32;
        (a.0.lerp(b.0, w), a.1 + (b.1 - a.1) * w)
    }
}

/// Each leg's step plan: planted from `(i + phase) · cycle` for `duty · cycle`, at its home under
/// the body at mid-stance, from the stance before the clip to the one after it.
fn step_plans(design: &Design, path: &Path, seconds: f32) -> Vec<FootPlan> {
    let Design { cycle, duty, ankle_y, lift, .. } = *design;
    // Feet clear the floor (and the metrics' plant tolerance) before they travel.
    let style = Style { clear: 0.2, ..Style::step(lift, 0.0) };
    let plant = |leg: &LegDesign, stance: i32| {
        let mid = (stance as f32 + leg.phase + duty / 2.0) * cycle;
        let (at, yaw) = path.at(mid);
        Plant { ankle: at + Quat::from_rotation_y(yaw) * leg.home + Vec3::Y * ankle_y, yaw }
    };
    let stances = (seconds / cycle).ceil() as i32 + 1;
    design
        .legs
        .iter()
        .map(|leg| {
            let mut plan = FootPlan::new(plant(leg, -1));
            for stance in -1..stances {
                let lift = (stance as f32 + leg.phase + duty) * cycle;
                plan.step(lift, lift + (1.0 - duty) * cycle, plant(leg, stance + 1), style);
            }
            plan
        })
        .collect()
}

/// Generates the creature's walk, or says why the options are out of range.
pub fn generate(creature: Creature, options: &Options) -> Result<Walk, String> {
    let frames = frames_for(options.seconds)?;
    let design = match creature {
        Creature::Quadruped => quadruped(),
        Creature::Hexapod => hexapod(),
    };
    let seconds = options.seconds as f32;
    let margin = 2.0 * design.cycle;
    let path = Path::new(design.speed, options.seed, -margin, seconds + margin);
    let plans = step_plans(&design, &path, seconds);
    let skeleton = &design.skeleton;
    let joints = skeleton.len();
    let mut rotations = Vec::with_capacity(frames * joints);
    let mut translations = Vec::with_capacity(frames * joints);
    let mut planted = Vec::with_capacity(frames * design.legs.len());
    let mut pose = Frame::new(skeleton);
    for frame in 0..frames {
        let t = (frame as f64 / FPS) as f32;
        let (at, yaw) = path.at(t);
        let phase = TAU * t / design.cycle;
        let heading = Quat::from_rotation_y(yaw);
        pose.local.fill(Quat::IDENTITY);
        pose.translation[0] = at + Vec3::Y * (design.body_y + design.bob * (2.0 * phase).cos());
        pose.local[0] = heading;
        for sway in &design.sways {
            let a = sway.amplitude * (phase - TAU * sway.lag).sin();
            pose.local[sway.joint] = Quat::from_rotation_y(a.y) * Quat::from_rotation_x(a.x) * Quat::from_rotation_z(a.z);
        }
        pose.forward_kinematics();
        for (leg, plan) in design.legs.iter().zip(&plans) {
            let target = plan.at(t);
            let Leg { hip, knee, ankle, .. } = leg.leg;
            let shin = pose.solve_limb([hip, knee, ankle], target.ankle, heading * leg.pole, leg.rest_pole);
            pose.local[ankle] = (shin.inverse() * Quat::from_rotation_y(target.yaw)).normalize();
            planted.push(target.swing.is_none());
        }
        rotations.extend_from_slice(&pose.local);
        translations.extend_from_slice(&pose.translation);
    }
    let legs = design.legs.iter().map(|l| l.leg).collect();
    let motion = Motion { skeleton: design.skeleton, frame_time: 1.0 / FPS, rotations, translations };
    Ok(Walk { motion, legs, planted })
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_bvh as bvh;
    use motif_motion::contacts::{contact_labels, find_feet_in};
    use motif_motion::features::FeatureOptions;
    use std::sync::OnceLock;

    /// Each creature's default walk, and its BVH text read back as a motion.
    fn default_walks() -> &'static [(Creature, Walk, Bvh, Motion)] {
        static WALKS: OnceLock<Vec<(Creature, Walk, Bvh, Motion)>> = OnceLock::new();
        WALKS.get_or_init(|| {
            Creature::ALL
                .into_iter()
                .map(|creature| {
                    let walk = generate(creature, &Options::default()).unwrap();
                    let back = bvh::read(&bvh::write(&walk.to_bvh())).unwrap();
                    let motion = Motion::from_bvh(&back);
                    (creature, walk, back, motion)
                })
                .collect()
        })
    }

    #[test]
    fn committed_clips_are_the_default_walks() {
        for (creature, _, back, _) in default_walks() {
            let name = creature.name();
            let path = format!("{}/../../www/{name}.bvh", env!("CARGO_MANIFEST_DIR"));
            let committed = bvh::read(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let regenerate = format!("regenerate it: motif demo --creature {name} -o www/{name}.bvh");
            assert_eq!(committed.joints, back.joints, "{regenerate}");
            assert_eq!(committed.values.len(), back.values.len(), "{regenerate}");
            for (a, b) in committed.values.iter().zip(&back.values) {
                assert!((a - b).abs() <= 2e-4 * b.abs().max(1.0), "{a} vs {b}: {regenerate}");
            }
        }
    }

    #[test]
    fn planted_feet_stay_put_on_the_floor() {
        // FK of the BVH as written: the IK, the Euler conversion and the rounding all count.
        for (creature, walk, back, motion) in default_walks() {
            assert!(back.warnings.is_empty(), "{:?}", back.warnings);
            let (frames, n, legs) = (motion.frames(), motion.skeleton.len(), walk.legs.len());
            let positions = motion.world_positions();
            let ends = motion.world_end_sites();
            let points =
                |f: usize, leg: &Leg| [positions[f * n + leg.ankle], positions[f * n + leg.toe], ends[f * n + leg.toe].unwrap()];
            for (k, leg) in walk.legs.iter().enumerate() {
                let mut plants = 0;
                let mut f = 0;
                while f < frames {
                    if !walk.planted[f * legs + k] {
                        f += 1;
                        continue;
                    }
                    let first = points(f, leg);
                    // The toe and its tip rest on the floor.
                    for p in &first[1..] {
                        assert!(p.y.abs() < 0.01, "{creature:?} leg {k}: toe at height {} at frame {f}", p.y);
                    }
                    while f < frames && walk.planted[f * legs + k] {
                        for (p, q) in points(f, leg).iter().zip(&first) {
                            let drift = p.distance(*q);
                            assert!(drift < 0.01, "{creature:?} leg {k}: drifts {drift} cm at frame {f}");
                        }
                        f += 1;
                    }
                    plants += 1;
                }
                assert!(plants >= 30, "{creature:?} leg {k}: only {plants} plants");
                let lowest = (0..frames).flat_map(|f| points(f, leg)).map(|p| p.y).fold(f32::INFINITY, f32::min);
                assert!(lowest > -0.01, "{creature:?} leg {k}: goes down to {lowest} cm");
            }
        }
    }

    #[test]
    fn every_planted_foot_is_found_from_the_motion() {
        for (creature, walk, _, motion) in default_walks() {
            let mut want: Vec<usize> = walk.legs.iter().flat_map(|l| [l.ankle, l.toe]).collect();
            want.sort_unstable();
            let feet = find_feet_in(motion);
            let names: Vec<&str> = feet.iter().map(|&j| motion.skeleton.joints[j].name.as_str()).collect();
            println!("{creature:?}: {names:?}");
            assert_eq!(feet, want, "{creature:?}: {names:?}");
            // The contact labels agree with the plan wherever a foot is planted (the last frames
            // before a lift and after a touch-down blur into the swing's speed).
            let labels = contact_labels(motion, &feet, FeatureOptions::default().contact_speed);
            for (k, leg) in walk.legs.iter().enumerate() {
                let toe = feet.iter().position(|&j| j == leg.toe).unwrap();
                let planted = (0..motion.frames()).filter(|&f| walk.planted[f * walk.legs.len() + k]);
                let (all, labelled) = planted.fold((0, 0), |(a, l), f| (a + 1, l + usize::from(labels[f * feet.len() + toe])));
                assert!(labelled * 10 >= all * 9, "{creature:?} leg {k}: {labelled} of {all} planted frames labelled");
            }
        }
    }

    #[test]
    fn gaits_keep_their_support() {
        for (creature, walk, _, _) in default_walks() {
            let legs = walk.legs.len();
            for row in walk.planted.chunks(legs) {
                let down = row.iter().filter(|&&p| p).count();
                match creature {
                    // Two feet or more down at every moment of a walk.
                    Creature::Quadruped => assert!(down >= 2, "{row:?}"),
                    // A whole tripod down at every moment: L1, R2, L3 or R1, L2, R3.
                    Creature::Hexapod => {
                        let tripod = |first: usize| (0..3).all(|pair| row[2 * pair + (pair + first) % 2]);
                        assert!(tripod(0) || tripod(1), "{row:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn seeds_and_lengths() {
        let options = Options { seconds: 6.0, seed: 42 };
        for creature in Creature::ALL {
            let a = generate(creature, &options).unwrap();
            assert_eq!(a.motion, generate(creature, &options).unwrap().motion);
            assert_eq!(a.motion.frames(), 180);
            assert_ne!(a.motion.rotations, generate(creature, &Options { seed: 43, ..options }).unwrap().motion.rotations);
            let error = generate(creature, &Options { seconds: 2.0, seed: 0 }).unwrap_err();
            assert!(error.contains("seconds"), "{error}");
            assert_eq!(Creature::from_name(creature.name()), Some(creature));
        }
        assert_eq!(Creature::from_name("octopus"), None);
    }
}
