//! The moves: one file each, with where the feet step ([`Scheduled::plan`]) and how the rest of
//! the body poses at each beat ([`Scheduled::pose`]). Every move starts and ends in the neutral
//! stance.

mod arm_wave;
mod jumping_jack;
mod kick;
mod march;
mod step_touch;
mod sway_clap;
pub mod turn;

use crate::STANCE_X;
use crate::pose::Pose;
use crate::schedule::Scheduled;
use crate::skeleton::SIDE;
use crate::steps::{FootPlan, Style};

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

impl Scheduled {
    /// Adds this move's steps to the plan.
    pub fn plan(&self, feet: &mut [FootPlan; 2]) {
        match self.kind {
            Move::StepTouch => step_touch::plan(self, feet),
            Move::ArmWave => arm_wave::plan(self, feet),
            Move::March => march::plan(self, feet),
            Move::Turn => turn::plan(self, feet),
            Move::SwayClap => sway_clap::plan(self, feet),
            Move::Kick => kick::plan(self, feet),
            Move::JumpingJack => jumping_jack::plan(self, feet),
        }
    }

    /// The pose of this move at time `t` (clamped to the move).
    pub fn pose(&self, t: f32) -> Pose {
        let u = self.beats(t);
        match self.kind {
            Move::StepTouch => step_touch::pose(self, u),
            Move::ArmWave => arm_wave::pose(self, u),
            Move::March => march::pose(self, u),
            Move::Turn => turn::pose(self, u),
            Move::SwayClap => sway_clap::pose(self, u),
            Move::Kick => kick::pose(self, u),
            Move::JumpingJack => jumping_jack::pose(self, u),
        }
    }
}

/// Steps `foot` out to `width` from the centre and back at the end, for the moves danced in a
/// wide stance.
fn wide_stance(m: &Scheduled, feet: &mut [FootPlan; 2], foot: usize, width: f32) {
    let s = SIDE[foot];
    m.step(feet, foot, 0.2, 0.8, m.plant(s * width, 0.0), Style::step(6.0, 0.15));
    m.step(feet, foot, 7.2, 7.8, m.plant(s * STANCE_X, 0.0), Style::step(6.0, 0.15));
}
