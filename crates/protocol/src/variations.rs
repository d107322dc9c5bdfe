//! Many variations from one model at once (the app's crowd, `motif resize --variations`):
//! consecutive seeds, a bounded count, and the speed figure both report.

/// How many variations the app asks for unless told otherwise: a 3 × 3 crowd.
pub const DEFAULT_COUNT: usize = 9;
/// The most one request makes: each is a whole generation, kept in memory and drawn at once.
pub const MAX_COUNT: usize = 32;

/// The seeds of `count` variations from `first` on (`first`, `first + 1`, …, wrapping past
/// 2^64 − 1), or the sentence that says why `count` is refused.
pub fn seeds(first: u64, count: usize) -> Result<Vec<u64>, String> {
    if !(1..=MAX_COUNT).contains(&count) {
        return Err(format!("{count} variations: from 1 to {MAX_COUNT} at once"));
    }
    Ok((0..count as u64).map(|k| first.wrapping_add(k)).collect())
}

/// Generation time per 1 000 frames, the figure that compares lengths (`millis` for `frames`).
pub fn ms_per_thousand_frames(millis: f64, frames: usize) -> f64 {
    millis * 1000.0 / frames.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_consecutive_and_the_count_is_bounded() {
        assert_eq!(seeds(7, 3), Ok(vec![7, 8, 9]));
        assert_eq!(seeds(u64::MAX, 2), Ok(vec![u64::MAX, 0]));
        assert_eq!(seeds(0, MAX_COUNT).map(|s| s.len()), Ok(MAX_COUNT));
        assert_eq!(seeds(0, 0), Err(format!("0 variations: from 1 to {MAX_COUNT} at once")));
        assert!(seeds(0, MAX_COUNT + 1).is_err());
    }

    #[test]
    fn time_per_thousand_frames_scales_with_length() {
        assert_eq!(ms_per_thousand_frames(50.0, 500), 100.0);
        assert_eq!(ms_per_thousand_frames(3.0, 0), 3000.0);
    }
}
