//! The temporal pyramid on plain channel-major matrices (`channels × frames`): level lengths,
//! linear resampling in time, and per-level noise amplitudes.

use super::nets::PAD;

/// Level lengths from coarsest to finest, as GANimator builds them: `int(T · ratio)`, then
/// `int(l · growth)` (+1 when that does not grow) while below `T`; the last level is `T`.
pub fn level_lengths(frames: usize, coarsest_ratio: f32, growth: f32) -> Vec<usize> {
    let mut lengths = vec![((frames as f32 * coarsest_ratio) as usize).clamp(1, frames)];
    loop {
        let last = *lengths.last().unwrap();
        if last >= frames {
            break;
        }
        let mut next = (last as f32 * growth) as usize;
        if next <= last {
            next = last + 1;
        }
        lengths.push(next.min(frames));
    }
    lengths
}

/// The same pyramid scaled to an output of `target` frames (the last level is exactly `target`).
pub fn target_lengths(lengths: &[usize], target: usize) -> Vec<usize> {
    let finest = *lengths.last().unwrap() as f64;
    let mut out: Vec<usize> = lengths.iter().map(|&l| ((l as f64 * target as f64 / finest).round() as usize).max(2)).collect();
    *out.last_mut().unwrap() = target;
    out
}

/// Output frames within reach of the coarsest generator's view of a sequence end: its receptive
/// half-width (`PAD` per layer of `layers`) in coarsest frames, brought to the finest level's rate.
fn edge_margin(lengths: &[usize], layers: usize) -> usize {
    let finest = *lengths.last().unwrap();
    ((layers * PAD) as f64 * finest as f64 / lengths[0] as f64).ceil() as usize
}

/// The length a generation of `frames` from noise runs at: [`edge_margin`] longer at each end
/// (cut off afterwards).
pub fn generated_frames(lengths: &[usize], layers: usize, frames: usize) -> usize {
    frames + 2 * edge_margin(lengths, layers)
}

/// Where each of the `to` output frames of a `from → to` linear resampling in time reads: two
/// neighbouring input frames and the weight of the second. The first and last frames map onto
/// each other so a clip's ends are kept. Two taps per output frame keep memory linear in the
/// clip's length (a dense matrix would be `from × to`).
pub fn taps(from: usize, to: usize) -> Vec<(usize, usize, f32)> {
    (0..to)
        .map(|j| {
            let s = if to == 1 || from <= 1 { 0.0 } else { j as f64 * (from - 1) as f64 / (to - 1) as f64 };
            let i0 = (s.floor() as usize).min(from.saturating_sub(1));
            let i1 = (i0 + 1).min(from.saturating_sub(1));
            (i0, i1, (s - i0 as f64) as f32)
        })
        .collect()
}

/// Resamples a `channels × from` matrix to `channels × to`.
pub fn resample(data: &[f32], channels: usize, from: usize, to: usize) -> Vec<f32> {
    let taps = taps(from, to);
    let mut out = Vec::with_capacity(channels * to);
    for row in data.chunks_exact(from).take(channels) {
        out.extend(taps.iter().map(|&(i0, i1, w)| row[i0] * (1.0 - w) + row[i1] * w));
    }
    out
}

/// The original at every level (each resampled straight from the finest, so errors do not pile up).
pub fn build_levels(data: &[f32], channels: usize, lengths: &[usize]) -> Vec<Vec<f32>> {
    let frames = *lengths.last().unwrap();
    lengths.iter().map(|&l| resample(data, channels, frames, l)).collect()
}

/// Noise amplitude per level: level 0 the RMS of the coarsest original, above it the RMSE between
/// a level and the level below brought up to its length (the detail that level has to add).
pub fn amplitudes(levels: &[Vec<f32>], channels: usize) -> Vec<f32> {
    let rms = |v: &[f32]| (v.iter().map(|x| x * x).sum::<f32>() / v.len().max(1) as f32).sqrt();
    let mut amps = vec![rms(&levels[0])];
    for k in 1..levels.len() {
        let (lo, hi) = (levels[k - 1].len() / channels, levels[k].len() / channels);
        let up = resample(&levels[k - 1], channels, lo, hi);
        let diff: Vec<f32> = up.iter().zip(&levels[k]).map(|(a, b)| a - b).collect();
        amps.push(rms(&diff));
    }
    amps
}

/// Frames × channels (per-frame vectors, as features are stored) to channels × frames.
pub fn to_channel_major(data: &[f32], frames: usize, channels: usize) -> Vec<f32> {
    let mut out = vec![0.0; data.len()];
    for t in 0..frames {
        for c in 0..channels {
            out[c * frames + t] = data[t * channels + c];
        }
    }
    out
}

/// Channels × frames back to frames × channels.
pub fn to_frame_major(data: &[f32], frames: usize, channels: usize) -> Vec<f32> {
    to_channel_major(data, channels, frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_match_ganimator_for_the_walk() {
        assert_eq!(level_lengths(131, 0.2, 4.0 / 3.0), vec![26, 34, 45, 60, 80, 106, 131]);
        assert_eq!(level_lengths(3, 0.2, 4.0 / 3.0), vec![1, 2, 3]);
        let t = target_lengths(&[26, 34, 45, 60, 80, 106, 131], 262);
        assert_eq!((t[0], *t.last().unwrap()), (52, 262));
    }

    #[test]
    fn resampling_keeps_lines_and_ends() {
        let line: Vec<f32> = (0..10).map(|i| i as f32).collect();
        let up = resample(&line, 1, 10, 19);
        for (j, v) in up.iter().enumerate() {
            assert!((v - j as f32 * 0.5).abs() < 1e-5);
        }
        let down = resample(&line, 1, 10, 4);
        assert_eq!((down[0], down[3]), (0.0, 9.0));
    }

    #[test]
    fn amplitudes_measure_missing_detail() {
        // A smooth ramp loses nothing when coarsened; an alternating signal loses everything.
        let ch = 1;
        let ramp: Vec<f32> = (0..40).map(|i| i as f32 / 40.0).collect();
        let amps = amplitudes(&build_levels(&ramp, ch, &[10, 20, 40]), ch);
        assert!(amps[1] < 1e-5 && amps[2] < 1e-5 && amps[0] > 0.3);
        let zigzag: Vec<f32> = (0..40).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let amps = amplitudes(&build_levels(&zigzag, ch, &[10, 40]), ch);
        assert!(amps[1] > 0.5);
    }

    #[test]
    fn layout_round_trip() {
        let d: Vec<f32> = (0..12).map(|i| i as f32).collect();
        let cm = to_channel_major(&d, 3, 4);
        assert_eq!(cm[1], 4.0);
        assert_eq!(to_frame_major(&cm, 3, 4), d);
    }
}
