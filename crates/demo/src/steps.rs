//! The step plan: where each foot is planted, and how it travels from one plant to the next.

use crate::easing::{hump, smoothstep};
use glam::Vec3;

/// Where a planted foot is: its ankle position and the heading of its toes (radians about +Y).
#[derive(Clone, Copy, Debug)]
pub struct Plant {
    pub ankle: Vec3,
    pub yaw: f32,
}

/// How a foot travels between plants.
#[derive(Clone, Copy, Debug)]
pub struct Style {
    /// Peak ankle lift.
    pub height: f32,
    /// Peak toe-down pitch (radians).
    pub pitch: f32,
    /// Peak extension along the foot's heading (a kick), on top of the path between plants.
    pub reach: f32,
    /// Lift on a parabola that leaves the floor at speed (a jump) instead of easing off it.
    pub ballistic: bool,
    /// How much of the foot's pull on the pelvis it loses mid-swing (1: pelvis over the other foot).
    pub unweight: f32,
    /// Share of the swing at each end in which the foot only rises or sets down, travelling in
    /// between: a foot that clears the floor before it moves never slides on it.
    pub clear: f32,
}

impl Style {
    pub fn step(height: f32, pitch: f32) -> Style {
        Style { height, pitch, reach: 0.0, ballistic: false, unweight: 0.6, clear: 0.0 }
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
pub struct FootTarget {
    pub ankle: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    /// Progress through the swing (0..1), `None` when planted.
    pub swing: Option<f32>,
    /// Weight of this foot in the pelvis' position over the feet.
    pub weight: f32,
}

#[derive(Clone, Debug)]
pub struct FootPlan {
    start: Plant,
    steps: Vec<Step>,
}

impl FootPlan {
    /// A foot planted at `start` until its first step.
    pub fn new(start: Plant) -> FootPlan {
        FootPlan { start, steps: Vec::new() }
    }

    /// The plant the foot ends on so far.
    pub fn last(&self) -> Plant {
        self.steps.last().map_or(self.start, |s| s.to)
    }

    pub fn step(&mut self, lift: f32, land: f32, to: Plant, style: Style) {
        debug_assert!(self.steps.last().is_none_or(|s| s.land <= lift) && lift < land);
        let from = self.last();
        self.steps.push(Step { lift, land, from, to, style });
    }

    pub fn at(&self, t: f32) -> FootTarget {
        // Steps are in time order: the last one lifted by `t` decides.
        let index = self.steps.partition_point(|s| s.lift <= t);
        let Some(step) = index.checked_sub(1).map(|i| &self.steps[i]).filter(|s| t < s.land) else {
            let plant = index.checked_sub(1).map_or(self.start, |i| self.steps[i].to);
            return FootTarget { ankle: plant.ankle, yaw: plant.yaw, pitch: 0.0, swing: None, weight: 1.0 };
        };
        let s = (t - step.lift) / (step.land - step.lift);
        let style = step.style;
        let e = smoothstep((s - style.clear) / (1.0 - 2.0 * style.clear));
        let yaw = step.from.yaw + (step.to.yaw - step.from.yaw) * e;
        let lift = if style.ballistic { 4.0 * s * (1.0 - s) } else { hump(s) };
        let heading = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        let ankle =
            step.from.ankle.lerp(step.to.ankle, e) + Vec3::Y * (style.height * lift) + heading * (style.reach * hump(s).powi(2));
        FootTarget { ankle, yaw, pitch: style.pitch * hump(s), swing: Some(s), weight: 1.0 - style.unweight * hump(s) }
    }
}
