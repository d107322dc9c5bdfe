//! Posing one frame: the moves' poses blended, the pelvis placed over the feet, then the limbs
//! solved towards the feet's and hands' targets.

use crate::STAND_Y;
use crate::easing::{smooth_min, smoothstep};
use crate::pose::Pose;
use crate::schedule::{Scheduled, weight};
use crate::skeleton::{ARM, HEAD, HIPS, LEG, LOWER_BACK, NECK1, SIDE, SPINE1};
use crate::steps::FootTarget;
use glam::{Quat, Vec2, Vec3};
use motif_motion::ik::{self, TwoBone};
use motif_motion::{Skeleton, forward_kinematics};

/// Share of full leg length a leg may stretch to; beyond it the pelvis is lowered.
const REACH: f32 = 0.995;
/// Width of the smooth minimum that lowers the pelvis to keep the feet in reach.
const REACH_BLEND: f32 = 3.0;
/// Share of the spine's bend, twist and side bend taken by LowerBack, Spine and Spine1.
const SPINE_SHARE: [f32; 3] = [0.3, 0.35, 0.35];

/// One frame's local transforms, and the world transforms of its partly posed state.
pub struct Frame<'a> {
    skeleton: &'a Skeleton,
    pub local: Vec<Quat>,
    pub translation: Vec<Vec3>,
    world_rotation: Vec<Quat>,
    world_position: Vec<Vec3>,
}

impl<'a> Frame<'a> {
    pub fn new(skeleton: &'a Skeleton) -> Self {
        let n = skeleton.joints.len();
        Frame {
            skeleton,
            local: vec![Quat::IDENTITY; n],
            translation: skeleton.joints.iter().map(|j| j.offset).collect(),
            world_rotation: vec![Quat::IDENTITY; n],
            world_position: vec![Vec3::ZERO; n],
        }
    }

    pub fn forward_kinematics(&mut self) {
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
    /// so the middle joint and the end land where [`ik::two_bone`] says. Returns the lower bone's
    /// world rotation.
    pub fn solve_limb(&mut self, [upper, lower, end]: [usize; 3], target: Vec3, pole: Vec3, rest_pole: Vec3) -> Quat {
        let root = self.world_position[upper];
        let TwoBone { mid, end: tip, hinge } = ik::two_bone(root, target, [self.bone(lower), self.bone(end)], pole);
        let rest_hinge = self.rest_hinge(lower, rest_pole);
        let rest = |child: usize| self.translation[child].normalize();
        let upper_world = ik::aim(rest(lower), rest_hinge, (mid - root).normalize(), hinge);
        let lower_world = ik::aim(rest(end), rest_hinge, (tip - mid).normalize(), hinge);
        let parent = self.skeleton.joints[upper].parent.map_or(Quat::IDENTITY, |p| self.world_rotation[p]);
        self.local[upper] = (parent.inverse() * upper_world).normalize();
        self.local[lower] = (upper_world.inverse() * lower_world).normalize();
        lower_world
    }

    /// Poses the dancer at time `t` with the feet at `feet`.
    pub fn pose(&mut self, schedule: &[Scheduled], feet: &[FootTarget; 2], t: f32) {
        let (facing, pose) = blend(schedule, t);
        let hips = facing * turn(pose.hips);
        let pelvis = self.pelvis(feet, &pose, facing, hips);
        self.pose_trunk(pelvis, hips, &pose);
        self.pose_legs(feet, hips);
        self.pose_arms(&pose);
    }

    /// Pelvis: over the feet (a swinging foot pulls less), offset by the pose, lowered where
    /// needed so both feet stay in reach.
    fn pelvis(&self, feet: &[FootTarget; 2], pose: &Pose, facing: Quat, hips: Quat) -> Vec3 {
        let total: f32 = feet.iter().map(|f| f.weight).sum();
        let over: Vec3 = feet.iter().map(|f| f.ankle * f.weight).sum::<Vec3>() / total;
        let mut pelvis = Vec3::new(over.x, STAND_Y, over.z) + facing * pose.pelvis;
        for (side, foot) in feet.iter().enumerate() {
            let [upper, lower, end] = LEG[side];
            // Hip joints have no offset and never turn: the socket is the up-leg's offset.
            let socket = hips * (self.translation[upper] + self.translation[upper - 1]);
            let reach = REACH * (self.bone(lower) + self.bone(end));
            let across = Vec2::new(foot.ankle.x - pelvis.x - socket.x, foot.ankle.z - pelvis.z - socket.z).length();
            let highest = foot.ankle.y + (reach * reach - (across * across).min(reach * reach)).sqrt() - socket.y;
            pelvis.y = smooth_min(pelvis.y, highest, REACH_BLEND);
        }
        pelvis
    }

    /// Everything the limbs hang from, then one FK pass for where they hang. Joints not set
    /// here (hip joints, neck, toes, fingers) stay at identity.
    fn pose_trunk(&mut self, pelvis: Vec3, hips: Quat, pose: &Pose) {
        self.local.fill(Quat::IDENTITY);
        self.translation[HIPS] = pelvis;
        self.local[HIPS] = hips;
        // The spine's bend is shared out so the back curves.
        for (k, share) in SPINE_SHARE.iter().enumerate() {
            self.local[LOWER_BACK + k] = turn(pose.spine * *share);
        }
        self.local[NECK1] = turn(pose.head * 0.4);
        self.local[HEAD] = turn(pose.head * 0.6);
        // The clavicles shrug as the hands rise.
        for side in 0..2 {
            let shrug = 0.12 * smoothstep((pose.hands[side].y + 10.0) / 50.0);
            self.local[ARM[side][0]] = Quat::from_rotation_z(SIDE[side] * shrug);
        }
        self.forward_kinematics();
    }

    /// Legs: knees point between the pelvis' and the foot's heading; the foot takes the planned
    /// heading and pitch.
    fn pose_legs(&mut self, feet: &[FootTarget; 2], hips: Quat) {
        let hips_forward = hips * Vec3::Z;
        for (side, foot) in feet.iter().enumerate() {
            let heading = Vec3::new(foot.yaw.sin(), 0.0, foot.yaw.cos());
            let knee = (hips_forward + heading).try_normalize().unwrap_or(heading);
            let shin = self.solve_limb(LEG[side], foot.ankle, knee, Vec3::Z);
            let sole = Quat::from_rotation_y(foot.yaw) * Quat::from_rotation_x(foot.pitch);
            self.local[LEG[side][2]] = (shin.inverse() * sole).normalize();
        }
    }

    /// Arms: IK from the shoulder to the wrist target, both given in the chest's frame. Elbows
    /// bend about the rest Z axis, the first of the ZYX channels, so no bend reaches the Euler
    /// singularity of the middle one (Y at ±90°).
    fn pose_arms(&mut self, pose: &Pose) {
        let chest = self.world_rotation[SPINE1];
        let rest_pole = Vec3::NEG_Y;
        for (side, &[_, arm, fore, hand]) in ARM.iter().enumerate() {
            let wrist = self.world_position[arm] + chest * pose.hands[side];
            self.solve_limb([arm, fore, hand], wrist, chest * pose.elbows[side], rest_pole);
            self.local[hand] = Quat::from_axis_angle(self.rest_hinge(fore, rest_pole), pose.wrists[side]);
        }
    }
}

/// Where the dancer faces at time `t`, and the moves' poses there cross-faded.
fn blend(schedule: &[Scheduled], t: f32) -> (Quat, Pose) {
    let current = schedule.partition_point(|m| m.start <= t).saturating_sub(1);
    let facing = Quat::from_rotation_y(schedule[current].facing(t));
    let mut pose = Pose::zero();
    for i in current.saturating_sub(1)..(current + 2).min(schedule.len()) {
        let w = weight(schedule, i, t);
        if w > 0.0 {
            pose.add_weighted(&schedule[i].pose(t), w);
        }
    }
    (facing, pose)
}

/// Local rotation from pitch (x), yaw (y) and roll (z) in the Pose convention.
fn turn(angles: Vec3) -> Quat {
    Quat::from_rotation_y(angles.y) * Quat::from_rotation_x(angles.x) * Quat::from_rotation_z(angles.z)
}
