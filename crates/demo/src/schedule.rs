//! The choreography: which moves, in which order, where and when.

use crate::easing::smoothstep;
use crate::moves::{Move, turn};
use crate::steps::{FootPlan, Plant, Style};
use crate::{ANKLE_Y, BEATS, STANCE_X};
use glam::{Quat, Vec3};
use motif_motion::rng::Rng;

/// One move placed in time and space.
#[derive(Clone, Copy, Debug)]
pub struct Scheduled {
    pub kind: Move,
    /// Start time and beat length, seconds.
    pub start: f32,
    pub beat: f32,
    /// Where the stance centre is and where the dancer faces when the move starts.
    pub origin: Vec3,
    pub yaw: f32,
    /// Which side leads (+1 left, -1 right); for the turn also its direction.
    pub side: f32,
    /// Size of the move's dynamics (bounce, sway, lean, jump height), about 1.
    pub amp: f32,
}

/// Foot index of the leading side.
pub fn lead(side: f32) -> usize {
    if side > 0.0 { 0 } else { 1 }
}

impl Scheduled {
    /// Beats since the move started, clamped to the move.
    pub fn beats(&self, t: f32) -> f32 {
        ((t - self.start) / self.beat).clamp(0.0, BEATS)
    }

    pub fn time(&self, beats: f32) -> f32 {
        self.start + beats * self.beat
    }

    /// A plant at a point of the move's frame (x left, z forward), toes along its facing.
    pub fn plant(&self, x: f32, z: f32) -> Plant {
        let ankle = self.origin + Quat::from_rotation_y(self.yaw) * Vec3::new(x, ANKLE_Y, z);
        Plant { ankle: Vec3::new(ankle.x, ANKLE_Y, ankle.z), yaw: self.yaw }
    }

    /// Plans a step of `foot` from beat `lift` to beat `land`.
    pub fn step(&self, feet: &mut [FootPlan; 2], foot: usize, lift: f32, land: f32, to: Plant, style: Style) {
        feet[foot].step(self.time(lift), self.time(land), to, style);
    }

    /// Where the dancer faces at time `t`.
    pub fn facing(&self, t: f32) -> f32 {
        match self.kind {
            Move::Turn => turn::yaw(self, self.beats(t)),
            _ => self.yaw,
        }
    }
}

/// Picks the moves (each run of seven in a seeded order, no move twice in a row), places them
/// one after another and plans the feet.
pub fn choreograph(moves: usize, beat: f32, seed: u64) -> (Vec<Scheduled>, [FootPlan; 2]) {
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
    let mut feet = [STANCE_X, -STANCE_X].map(|x| FootPlan::new(start(x)));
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
pub fn weight(schedule: &[Scheduled], i: usize, t: f32) -> f32 {
    let m = &schedule[i];
    let end = m.time(BEATS);
    let fade_in = if i == 0 { 1.0 } else { smoothstep((t - m.start) / m.beat + 0.5) };
    let fade_out = if i + 1 == schedule.len() { 1.0 } else { smoothstep((end - t) / m.beat + 0.5) };
    fade_in * fade_out
}
