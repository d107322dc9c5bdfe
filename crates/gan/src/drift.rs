//! Root-drift control: keeps a generated root path within the original's spatial range.

/// Positions tried when sliding a range along one axis.
const SHIFT_STEPS: usize = 32;

/// Root path (x, z) from per-frame displacements at channels `root` of `frames × channels` data.
fn root_path(data: &[f32], channels: usize, root: [usize; 2]) -> Vec<[f32; 2]> {
    let mut p = [0f32; 2];
    data.chunks(channels)
        .map(|row| {
            let here = p;
            p = [p[0] + row[root[0]], p[1] + row[root[1]]];
            here
        })
        .collect()
}

/// Pulls a generated root path back into the original's range: the range is the original's
/// extent, stretched along its net travel in proportion to the output's length (a walk may go
/// further, a dance in place may not wander off). The range may slide to wherever the generated
/// path is, as long as it holds the start: only a path wider than the original is corrected, so
/// a dance that starts its moves elsewhere in the room keeps its full size. The overflow is
/// smoothed over about a second and subtracted, a few times, so the correction never jerks.
pub fn keep_root_in_range(data: &mut [f32], channels: usize, root: [usize; 2], original: &[f32]) {
    let frames = data.len() / channels;
    let reference = root_path(original, channels, root);
    let ratio = frames.saturating_sub(1) as f32 / reference.len().saturating_sub(1).max(1) as f32;
    let travel = |a: usize| reference.last().map_or(0.0, |p| p[a]) - reference[0][a];
    let range: Vec<(f32, f32)> = (0..2)
        .map(|a| {
            let lo = reference.iter().map(|p| p[a]).fold(f32::INFINITY, f32::min);
            let hi = reference.iter().map(|p| p[a]).fold(f32::NEG_INFINITY, f32::max);
            let extra = (ratio - 1.0).max(0.0) * travel(a);
            // A hair of slack so rounding in the running sum never counts as drift.
            let slack = 1e-3 * (hi - lo).max(1e-3);
            (lo + extra.min(0.0) - slack, hi + extra.max(0.0) + slack)
        })
        .collect();
    // Slide each range to the shift nearest 0 that holds the whole path or, for a path too wide
    // for it, to the one with the least overflow (from a grid); either way it still holds the
    // start (0), which no correction can move.
    let path = root_path(data, channels, root);
    let range: Vec<(f32, f32)> = range
        .iter()
        .enumerate()
        .map(|(a, &(lo, hi))| {
            let low = path.iter().map(|p| p[a]).fold(f32::INFINITY, f32::min);
            let high = path.iter().map(|p| p[a]).fold(f32::NEG_INFINITY, f32::max);
            let (need, allow) = (high - hi, low - lo);
            let shift = if need <= allow {
                0f32.clamp(need, allow)
            } else {
                let overflow = |d: f32| path.iter().map(|p| (p[a] - p[a].clamp(lo + d, hi + d)).abs()).sum::<f32>();
                (0..=SHIFT_STEPS)
                    .map(|k| -hi + (hi - lo) * k as f32 / SHIFT_STEPS as f32)
                    .min_by(|&x, &y| overflow(x).total_cmp(&overflow(y)))
                    .unwrap_or(0.0)
            };
            (lo + shift, hi + shift)
        })
        .collect();
    let window = 15.min(frames / 4).max(1);
    for _ in 0..4 {
        let path = root_path(data, channels, root);
        for (a, &(lo, hi)) in range.iter().enumerate() {
            let over: Vec<f32> = path.iter().map(|p| p[a] - p[a].clamp(lo, hi)).collect();
            if over.iter().all(|&o| o == 0.0) {
                continue;
            }
            let smooth = box_blur(&box_blur(&over, window), window);
            // New displacement = difference of the corrected path.
            for t in 0..frames.saturating_sub(1) {
                data[t * channels + root[a]] -= smooth[t + 1] - smooth[t];
            }
        }
    }
}

/// Moving average with edge replication.
pub(crate) fn box_blur(v: &[f32], half: usize) -> Vec<f32> {
    let n = v.len() as isize;
    (0..n)
        .map(|i| {
            let sum: f32 = (i - half as isize..=i + half as isize).map(|j| v[j.clamp(0, n - 1) as usize]).sum();
            sum / (2 * half + 1) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `frames × 3` data whose channels 0 and 2 are x/z displacements.
    fn with_steps(steps: impl Fn(usize) -> (f32, f32), frames: usize) -> Vec<f32> {
        (0..frames)
            .flat_map(|t| {
                let (x, z) = steps(t);
                [x, 0.0, z]
            })
            .collect()
    }

    #[test]
    fn a_wandering_dance_is_pulled_back_into_range() {
        // The original circles in place within ±1; the generated one drifts off along x.
        let original = with_steps(
            |t| {
                let a = t as f32 * 0.1;
                (-a.sin() * 0.1, a.cos() * 0.1)
            },
            100,
        );
        let mut generated = with_steps(
            |t| {
                let a = t as f32 * 0.1;
                (-a.sin() * 0.1 + 0.05, a.cos() * 0.1)
            },
            200,
        );
        let before = root_path(&generated, 3, [0, 2]);
        assert!(before.iter().any(|p| p[0] > 5.0));
        keep_root_in_range(&mut generated, 3, [0, 2], &original);
        let after = root_path(&generated, 3, [0, 2]);
        let extent = |path: &[[f32; 2]]| {
            let (lo, hi) = path.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| (lo.min(p[0]), hi.max(p[0])));
            hi - lo
        };
        let (wide, allowed) = (extent(&after), extent(&root_path(&original, 3, [0, 2])));
        // It wandered over five times the original's width; now it sways within about twice
        // it (the correction is smoothed over a second, slower than this circle's swing).
        assert!(extent(&before) > 5.0 * allowed && wide < 2.5 * allowed, "still spans {wide} along x against {allowed}");
        // Smooth: no step grows by more than a fraction of the original's.
        assert!(generated.chunks(3).all(|r| r[0].abs() < 0.3));
    }

    #[test]
    fn a_dance_starting_elsewhere_in_its_range_is_left_alone() {
        // The original circles to one side of its start, the generated one to the other side.
        let original = with_steps(
            |t| {
                let a = t as f32 * 0.1;
                (-a.sin() * 0.1, a.cos() * 0.1)
            },
            100,
        );
        let mut generated = with_steps(
            |t| {
                let a = t as f32 * 0.1;
                (a.sin() * 0.1, a.cos() * 0.1)
            },
            200,
        );
        let kept = generated.clone();
        keep_root_in_range(&mut generated, 3, [0, 2], &original);
        assert_eq!(generated, kept);
    }

    #[test]
    fn a_walk_may_travel_further_when_longer() {
        let original = with_steps(|_| (0.1, 0.0), 100);
        let mut generated = with_steps(|_| (0.1, 0.0), 200);
        let kept = generated.clone();
        keep_root_in_range(&mut generated, 3, [0, 2], &original);
        assert_eq!(generated, kept);
    }
}
