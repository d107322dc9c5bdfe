//! Random frame removal or duplication (the thesis's first attempt): frames picked at random are
//! dropped, or repeated, until the length fits. The speed stays, the motion stutters and jumps.

use super::sample_with_cuts;
use motif_motion::Motion;
use motif_motion::rng::Rng;

pub fn drop_frames(motion: &Motion, frames: usize, seed: u64) -> Motion {
    sample_with_cuts(motion, &kept_frames(motion.frames(), frames, seed))
}

/// Source frame of every output frame, in order: a random subset when shortening, every frame
/// plus random repeats when lengthening.
fn kept_frames(source: usize, frames: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    let mut picked: Vec<usize> = if frames <= source {
        // Partial Fisher–Yates: the first `frames` of a random permutation.
        let mut all: Vec<usize> = (0..source).collect();
        for k in 0..frames {
            let swap = k + rng.below(source - k);
            all.swap(k, swap);
        }
        all.truncate(frames);
        all
    } else {
        (0..source).chain((source..frames).map(|_| rng.below(source))).collect()
    };
    picked.sort_unstable();
    picked.into_iter().map(|f| f as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::kept_frames;

    #[test]
    fn picks_are_ordered_and_cover_the_request() {
        let short = kept_frames(100, 40, 1);
        assert_eq!(short.len(), 40);
        assert!(short.windows(2).all(|w| w[0] < w[1]));
        let long = kept_frames(100, 250, 1);
        assert_eq!(long.len(), 250);
        assert!(long.windows(2).all(|w| w[0] <= w[1]));
        assert!((0..100).all(|f| long.contains(&(f as f64))), "lengthening keeps every frame");
        assert_ne!(kept_frames(100, 40, 2), short);
    }
}
