//! The length field: a request kept in the unit picked, converted as a person would type it.

use motif_motion::length::{Length, Unit};

/// `length` in `unit` for an `input`-frame clip, rounded to what one types (0.01 s, 0.001×).
pub fn convert(length: Length, unit: Unit, input: usize, frame_time: f64) -> Length {
    let Some(frames) = length.nearest(input, frame_time) else { return Length { unit, value: length.value } };
    let exact = Length::of(frames, unit, input, frame_time).value;
    let value = match unit {
        Unit::Frames => exact,
        Unit::Seconds => (exact * 100.0).round() / 100.0,
        Unit::Ratio => (exact * 1000.0).round() / 1000.0,
    };
    Length { unit, value }
}
