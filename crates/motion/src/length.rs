//! Output lengths: what a request in frames, seconds or a ratio means, which lengths the engines
//! make, and a clip's duration. The CLI, the app and the GAN all read these rules from here.

use std::ops::RangeInclusive;

/// Outputs span a quarter to eight times the input's frames: the range the GAN's pyramid is built
/// for, and the one every method is compared on.
pub const MIN_RATIO: f64 = 0.25;
pub const MAX_RATIO: f64 = 8.0;

/// Seconds from the first of `frames` frames to the last.
pub fn duration(frames: usize, frame_time: f64) -> f64 {
    frames.saturating_sub(1) as f64 * frame_time
}

/// The output lengths, in frames, allowed for an `input`-frame clip: 0.25× (rounded up, at least
/// one frame) to 8×. Empty when the input has no frames.
pub fn allowed(input: usize) -> RangeInclusive<usize> {
    if input == 0 {
        return RangeInclusive::new(1, 0); // empty: a clip without frames has no length to resize to
    }
    input.div_ceil(4)..=input.saturating_mul(MAX_RATIO as usize)
}

/// The unit a length is typed in; its name is also the CLI flag's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Frames,
    Seconds,
    Ratio,
}

impl Unit {
    pub const ALL: [Unit; 3] = [Unit::Frames, Unit::Seconds, Unit::Ratio];

    pub fn name(self) -> &'static str {
        match self {
            Unit::Frames => "frames",
            Unit::Seconds => "seconds",
            Unit::Ratio => "ratio",
        }
    }

    pub fn parse(name: &str) -> Option<Unit> {
        Unit::ALL.into_iter().find(|u| u.name() == name)
    }
}

/// A requested output length, against an input of some frames at some frame time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Length {
    pub unit: Unit,
    pub value: f64,
}

impl Length {
    /// The output's frames, or why this length cannot be made. Seconds count as [`duration`] does
    /// (n frames last n − 1 frame times); a ratio inside 0.25×–8× is always accepted, even where
    /// rounding would step just outside.
    pub fn frames(self, input: usize, frame_time: f64) -> Result<usize, String> {
        let range = allowed(input);
        if range.is_empty() {
            return Err("the clip has no frames".into());
        }
        if !self.value.is_finite() {
            return Err(format!("{} is not a number", self.value));
        }
        if self.value < 0.0 {
            return Err(format!("{} is negative", self.value));
        }
        if self.unit == Unit::Ratio {
            if !(MIN_RATIO..=MAX_RATIO).contains(&self.value) {
                return Err(format!("{}× is outside {MIN_RATIO}×–{MAX_RATIO}×", self.value));
            }
            return Ok(self.unclamped(input, frame_time).clamp(*range.start() as f64, *range.end() as f64) as usize);
        }
        let frames = self.unclamped(input, frame_time);
        if !(*range.start() as f64..=*range.end() as f64).contains(&frames) {
            let asked = match self.unit {
                Unit::Seconds => format!("{} s ({frames} frames)", self.value),
                _ => format!("{frames} frames"),
            };
            return Err(format!(
                "{asked} is outside {MIN_RATIO}×–{MAX_RATIO}× of the input's {input} ({}–{} frames)",
                range.start(),
                range.end()
            ));
        }
        Ok(frames as usize)
    }

    /// The nearest allowed length (what a slider or a half-typed number shows); `None` for an
    /// empty input.
    pub fn nearest(self, input: usize, frame_time: f64) -> Option<usize> {
        let range = allowed(input);
        if range.is_empty() {
            return None;
        }
        let frames = self.unclamped(input, frame_time);
        let frames = if frames.is_nan() { *range.start() as f64 } else { frames };
        Some(frames.clamp(*range.start() as f64, *range.end() as f64) as usize)
    }

    /// `frames` frames expressed in `unit`.
    pub fn of(frames: usize, unit: Unit, input: usize, frame_time: f64) -> Length {
        let value = match unit {
            Unit::Frames => frames as f64,
            Unit::Seconds => duration(frames, frame_time),
            Unit::Ratio => frames as f64 / input.max(1) as f64,
        };
        Length { unit, value }
    }

    fn unclamped(self, input: usize, frame_time: f64) -> f64 {
        match self.unit {
            Unit::Frames => self.value.round(),
            Unit::Seconds => (self.value / frame_time).round() + 1.0,
            Unit::Ratio => (self.value * input as f64).round(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 30.0;

    fn frames(unit: Unit, value: f64, input: usize) -> Result<usize, String> {
        Length { unit, value }.frames(input, DT)
    }

    #[test]
    fn ratios_at_exactly_the_ends_are_accepted() {
        // 0.25 × 9 rounds to 2, below the 3 frames 0.25× allows: the end is kept all the same.
        assert_eq!(frames(Unit::Ratio, 0.25, 9), Ok(3));
        assert_eq!(frames(Unit::Ratio, 8.0, 9), Ok(72));
        assert!(frames(Unit::Ratio, 0.2499, 9).is_err());
        assert!(frames(Unit::Ratio, 8.001, 9).is_err());
    }

    #[test]
    fn frames_at_exactly_the_ends_are_accepted() {
        assert_eq!(frames(Unit::Frames, 3.0, 9), Ok(3));
        assert_eq!(frames(Unit::Frames, 72.0, 9), Ok(72));
        assert!(frames(Unit::Frames, 2.0, 9).is_err());
        assert!(frames(Unit::Frames, 73.0, 9).is_err());
    }

    #[test]
    fn seconds_count_frames_as_duration_does() {
        // 1 s at 30 fps is 31 frames, whose duration is 1 s again.
        let n = frames(Unit::Seconds, 1.0, 30).unwrap();
        assert_eq!(n, 31);
        assert!((duration(n, DT) - 1.0).abs() < 1e-12);
        assert_eq!(Length::of(n, Unit::Seconds, 30, DT).value, duration(n, DT));
    }

    #[test]
    fn seconds_outside_the_range_are_named_in_seconds_and_frames() {
        assert_eq!(
            frames(Unit::Seconds, 1.0, 200),
            Err("1 s (31 frames) is outside 0.25×–8× of the input's 200 (50–1600 frames)".into())
        );
    }

    #[test]
    fn a_one_frame_clip_allows_one_to_eight_frames() {
        assert_eq!(allowed(1), 1..=8);
        assert_eq!(frames(Unit::Ratio, 0.25, 1), Ok(1));
        assert_eq!(frames(Unit::Seconds, 0.0, 1), Ok(1));
        assert_eq!(duration(1, DT), 0.0);
    }

    #[test]
    fn an_empty_clip_allows_nothing() {
        assert!(allowed(0).is_empty());
        assert_eq!(frames(Unit::Frames, 1.0, 0), Err("the clip has no frames".into()));
        assert_eq!(Length { unit: Unit::Frames, value: 1.0 }.nearest(0, DT), None);
    }

    #[test]
    fn nan_infinite_and_negative_lengths_are_refused() {
        for value in [f64::NAN, f64::INFINITY, -1.0] {
            for unit in Unit::ALL {
                assert!(frames(unit, value, 30).is_err(), "{unit:?} {value}");
            }
        }
    }

    #[test]
    fn huge_requests_are_refused_without_overflow() {
        assert!(frames(Unit::Frames, 1e300, 30).is_err());
        assert!(frames(Unit::Seconds, 1e300, 30).is_err());
        assert_eq!(allowed(usize::MAX).end(), &usize::MAX);
    }

    #[test]
    fn nearest_keeps_a_request_inside_the_range() {
        let nearest = |unit, value| Length { unit, value }.nearest(40, DT);
        assert_eq!(nearest(Unit::Ratio, 100.0), Some(320));
        assert_eq!(nearest(Unit::Frames, 0.0), Some(10));
        assert_eq!(nearest(Unit::Seconds, 1.0), Some(31));
    }

    #[test]
    fn unit_names_read_back() {
        for unit in Unit::ALL {
            assert_eq!(Unit::parse(unit.name()), Some(unit));
        }
        assert_eq!(Unit::parse("minutes"), None);
    }
}
