//! The target length, typed as frames, seconds or a ratio of the input.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Frames,
    Seconds,
    Ratio,
}

impl Unit {
    pub fn parse(name: &str) -> Unit {
        match name {
            "seconds" => Unit::Seconds,
            "ratio" => Unit::Ratio,
            _ => Unit::Frames,
        }
    }
}

/// The GAN generates from 0.25× to 8× the input.
pub const MIN_RATIO: f64 = 0.25;
pub const MAX_RATIO: f64 = 8.0;

/// A length request against a clip of `frames` frames at `fps`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    pub unit: Unit,
    pub value: f64,
}

impl Target {
    /// The frame count this asks for, kept within the supported ratios (and at least 2 frames).
    pub fn frames(&self, frames: usize, fps: f64) -> usize {
        let wanted = match self.unit {
            Unit::Frames => self.value,
            Unit::Seconds => self.value * fps,
            Unit::Ratio => self.value * frames as f64,
        };
        let (lo, hi) = ((frames as f64 * MIN_RATIO).ceil(), (frames as f64 * MAX_RATIO).floor());
        (wanted.round().clamp(lo, hi.max(lo)) as usize).max(2)
    }

    /// The same length in another unit (so switching units keeps what was asked for).
    pub fn convert(&self, unit: Unit, frames: usize, fps: f64) -> Target {
        let n = self.frames(frames, fps) as f64;
        let value = match unit {
            Unit::Frames => n,
            Unit::Seconds => (n / fps * 100.0).round() / 100.0,
            Unit::Ratio => (n / frames as f64 * 1000.0).round() / 1000.0,
        };
        Target { unit, value }
    }
}
