//! GANimator's patch metrics (coverage, global and local diversity) on `frames × channels`
//! feature matrices, with its window lengths, threshold and window counts.
//!
//! The frame cost is the L2 distance between two frames' features. Every metric is a sum of frame
//! costs along a diagonal of the `result × original` cost matrix, so all three run in
//! O(N·M·C + N·M) instead of GANimator's O(N²·M) group-cost tensor.

use super::cost::{squared_distances, window_sums};

/// Window of the original that coverage looks for in the result.
pub const COVERAGE_WINDOW: usize = 30;
/// A window counts as covered when its mean frame cost is below this.
pub const COVERAGE_THRESHOLD: f64 = 2.0;
/// Shortest segment the global-diversity segmentation may copy.
pub const GLOBAL_MIN_SEGMENT: usize = 30;
/// Window of the result that local diversity looks up in the original.
pub const LOCAL_WINDOW: usize = 15;

/// The three patch metrics; `None` where a clip is too short for the metric's window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PatchScores {
    /// Fraction of the original's windows found in the result (1 = everything shows up).
    pub coverage: Option<f64>,
    /// Mean frame cost of the best segmentation of the result into copied segments (0 = a copy).
    pub global_diversity: Option<f64>,
    /// Mean cost of each result window's nearest original window (0 = only copied snippets).
    pub local_diversity: Option<f64>,
    /// Spearman rank correlation between where each result window sits and where its nearest
    /// original window sits: 1 = the original's order, stretched or squeezed; ≈ 0 = reordered.
    pub order: Option<f64>,
    /// Share of the result's two ends (first and last window) whose nearest original window is
    /// the original's own first or last one: a sample that always opens on the clip's first pose
    /// and closes on its last scores 1, wherever its middle comes from.
    pub ends: Option<f64>,
}

/// Scores `result` against `original`, both `frames × channels`, row-major.
pub fn patch_scores(original: &[f32], result: &[f32], channels: usize) -> PatchScores {
    let (cost, rows, cols) = frame_costs(original, result, channels);
    let nearest = nearest_windows(&cost, rows, cols);
    let starts: Option<Vec<usize>> = nearest.as_ref().map(|n| n.iter().map(|&(start, _)| start).collect());
    PatchScores {
        coverage: coverage(&cost, rows, cols),
        global_diversity: global_diversity(&cost, rows, cols),
        local_diversity: nearest.as_deref().and_then(local_diversity),
        order: starts.as_deref().and_then(rank_correlation),
        ends: starts.as_deref().map(|n| ends_copied(n, cols - LOCAL_WINDOW)),
    }
}

/// Local diversity over only the result windows that `kept` accepts for every frame they hold
/// (e.g. windows clear of locked frames); `None` where no window is kept.
pub fn local_diversity_where(original: &[f32], result: &[f32], channels: usize, kept: impl Fn(usize) -> bool) -> Option<f64> {
    let (cost, rows, cols) = frame_costs(original, result, channels);
    let nearest = nearest_windows(&cost, rows, cols)?;
    let costs: Vec<f64> = nearest
        .iter()
        .enumerate()
        .filter(|&(start, _)| (start..start + LOCAL_WINDOW).all(&kept))
        .map(|(_, &(_, sum))| sum as f64 / LOCAL_WINDOW as f64)
        .collect();
    (!costs.is_empty()).then(|| costs.iter().sum::<f64>() / costs.len() as f64)
}

// GANimator's loops take `len − window` windows (the last full window is left out); kept here so
// the figures compare with its papers.
fn window_count(len: usize, w: usize) -> usize {
    len.saturating_sub(w)
}

fn coverage(cost: &[f32], rows: usize, cols: usize) -> Option<f64> {
    let covered = covered(cost, rows, cols)?;
    Some(covered.iter().filter(|&&c| c).count() as f64 / covered.len() as f64)
}

/// Whether each of the original's windows (GANimator's count, by start frame) shows up in the
/// result, both `frames × channels`, row-major; `None` where a clip is too short for the window.
pub fn covered_windows(original: &[f32], result: &[f32], channels: usize) -> Option<Vec<bool>> {
    let (cost, rows, cols) = frame_costs(original, result, channels);
    covered(&cost, rows, cols)
}

/// The `result × original` matrix of frame costs (L2 distances), with its rows and columns.
fn frame_costs(original: &[f32], result: &[f32], channels: usize) -> (Vec<f32>, usize, usize) {
    let (rows, cols) = (result.len() / channels.max(1), original.len() / channels.max(1));
    let mut cost = squared_distances(result, original, channels);
    cost.iter_mut().for_each(|c| *c = c.sqrt());
    (cost, rows, cols)
}

fn covered(cost: &[f32], rows: usize, cols: usize) -> Option<Vec<bool>> {
    let w = COVERAGE_WINDOW;
    let count = window_count(cols, w);
    if count == 0 || rows < w {
        return None;
    }
    let sums = window_sums(cost, rows, cols, w);
    let wc = cols - w + 1;
    let mut best = vec![f32::INFINITY; wc];
    for row in sums.chunks_exact(wc) {
        for (b, &s) in best.iter_mut().zip(row) {
            *b = b.min(s);
        }
    }
    Some(best[..count].iter().map(|&s| (s as f64 / w as f64) < COVERAGE_THRESHOLD).collect())
}

/// Mean over the result's windows (GANimator's count) of each one's nearest window cost per frame.
fn local_diversity(nearest: &[(usize, f32)]) -> Option<f64> {
    let count = window_count(nearest.len() + LOCAL_WINDOW - 1, LOCAL_WINDOW);
    let total: f64 = nearest[..count].iter().map(|&(_, sum)| sum as f64 / LOCAL_WINDOW as f64).sum();
    (count > 0).then(|| total / count as f64)
}

/// For each result window of `LOCAL_WINDOW` frames, the start of its nearest original window and
/// their cost (summed over the window).
fn nearest_windows(cost: &[f32], rows: usize, cols: usize) -> Option<Vec<(usize, f32)>> {
    let w = LOCAL_WINDOW;
    if rows < w || cols < w {
        return None;
    }
    let sums = window_sums(cost, rows, cols, w);
    let nearest = sums
        .chunks_exact(cols - w + 1)
        .map(|row| row.iter().enumerate().fold((0, f32::INFINITY), |best, (j, &s)| if s < best.1 { (j, s) } else { best }))
        .collect();
    Some(nearest)
}

/// Spearman's ρ between window position and `nearest`; `None` when either does not vary.
fn rank_correlation(nearest: &[usize]) -> Option<f64> {
    let n = nearest.len();
    let positions: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| nearest[i]);
    // Tied values share their mean rank.
    let mut ranks = vec![0.0; n];
    let mut start = 0;
    while start < n {
        let end = (start..n).find(|&k| nearest[order[k]] != nearest[order[start]]).unwrap_or(n);
        for &i in &order[start..end] {
            ranks[i] = (start + end - 1) as f64 / 2.0;
        }
        start = end;
    }
    pearson(&positions, &ranks)
}

fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// 0, ½ or 1: how many of the result's ends copy the matching end of the original, whose last
/// window starts at `last`. An end counts as copied when its match overlaps that end's window by
/// more than half.
fn ends_copied(nearest: &[usize], last: usize) -> f64 {
    let near = |a: usize, b: usize| a.abs_diff(b) <= LOCAL_WINDOW / 2;
    let first = near(nearest[0], 0) as u8;
    let closing = near(nearest[nearest.len() - 1], last) as u8;
    f64::from(first + closing) / 2.0
}

/// Dynamic programme over the result: `g[i]` = least total cost of covering frames `0..i` with
/// segments of at least `GLOBAL_MIN_SEGMENT` frames, each copied from a contiguous run of the
/// original. A segment `[l, i)` copied from offset `d` (original frame = result frame + d) costs
/// `P_d(i) − P_d(l)` with `P_d` the prefix sum along diagonal `d`, so per diagonal only the best
/// `g[l] − P_d(l)` seen so far matters: O(rows · (rows + cols)).
fn global_diversity(cost: &[f32], rows: usize, cols: usize) -> Option<f64> {
    let tmin = GLOBAL_MIN_SEGMENT;
    if rows < tmin || cols < tmin {
        return None;
    }
    // Diagonal index: d + rows − 1, for d in −(rows−1) ..= cols−1.
    let diagonals = rows + cols - 1;
    let shift = rows - 1;
    // prefix[r % (tmin+1)][diag] = P_d(r), kept for the last tmin+1 rows.
    let mut prefix = vec![vec![0.0f64; diagonals]; tmin + 1];
    let mut best = vec![f64::INFINITY; diagonals];
    let mut g = vec![f64::INFINITY; rows + 1];
    g[0] = 0.0;
    for i in 0..=rows {
        let slot = i % (tmin + 1);
        if i >= tmin {
            let l = i - tmin;
            if g[l].is_finite() {
                let at_l = &prefix[l % (tmin + 1)];
                // Diagonals whose column l + d is inside the original.
                for (idx, b) in best.iter_mut().enumerate().skip(shift.saturating_sub(l)) {
                    *b = b.min(g[l] - at_l[idx]);
                }
            }
            // Diagonals where the segment's last frame i − 1 + d is still inside the original.
            let at_i = &prefix[slot];
            let end = (shift + cols + 1 - i).min(diagonals);
            g[i] = (0..end).map(|idx| best[idx] + at_i[idx]).fold(f64::INFINITY, f64::min);
        }
        if i < rows {
            let next = (i + 1) % (tmin + 1);
            let (cur, nxt) = if next > slot {
                let (a, b) = prefix.split_at_mut(next);
                (&a[slot], &mut b[0])
            } else {
                let (a, b) = prefix.split_at_mut(slot);
                (&b[0], &mut a[next])
            };
            nxt.copy_from_slice(cur);
            // Row i touches diagonals d = j − i for every original frame j.
            let row = &cost[i * cols..(i + 1) * cols];
            for (j, &c) in row.iter().enumerate() {
                nxt[j + shift - i] += c as f64;
            }
        }
    }
    g[rows].is_finite().then(|| g[rows] / rows as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// GANimator's O(N²·M) formulation, for small cases.
    fn naive_global(cost: &[f32], rows: usize, cols: usize) -> f64 {
        let seg = |l: usize, i: usize, k: usize| (l..i).map(|t| cost[t * cols + k + t - l] as f64).sum::<f64>();
        let mut g = vec![f64::INFINITY; rows + 1];
        g[0] = 0.0;
        for i in GLOBAL_MIN_SEGMENT..=rows {
            for l in 0..=i - GLOBAL_MIN_SEGMENT {
                for k in 0..cols {
                    if k + i - l <= cols {
                        g[i] = g[i].min(g[l] + seg(l, i, k));
                    }
                }
            }
        }
        g[rows] / rows as f64
    }

    fn noise_matrix(rows: usize, cols: usize, seed: u64) -> Vec<f32> {
        let mut s = seed;
        (0..rows * cols)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 40) as f32 / (1u64 << 24) as f32 * 3.0
            })
            .collect()
    }

    #[test]
    fn global_diversity_equals_ganimators_dynamic_programme() {
        for (rows, cols, seed) in [(70, 45, 1), (64, 90, 2), (30, 30, 3), (93, 31, 4)] {
            let cost = noise_matrix(rows, cols, seed);
            let fast = global_diversity(&cost, rows, cols).unwrap();
            let naive = naive_global(&cost, rows, cols);
            assert!((fast - naive).abs() < 1e-9 * naive.max(1.0), "{rows}×{cols}: {fast} vs {naive}");
        }
        assert_eq!(global_diversity(&noise_matrix(29, 40, 5), 29, 40), None);
        // 95 frames cannot be cut into pieces of 30 to 31 frames (the whole original).
        assert_eq!(global_diversity(&noise_matrix(95, 31, 6), 95, 31), None);
    }

    #[test]
    fn coverage_and_local_diversity_match_brute_force() {
        let (rows, cols) = (50, 60);
        let cost = noise_matrix(rows, cols, 9);
        let window = |i: usize, k: usize, w: usize| (0..w).map(|t| cost[(i + t) * cols + k + t] as f64).sum::<f64>() / w as f64;
        let w = COVERAGE_WINDOW;
        let covered = (0..cols - w)
            .filter(|&k| (0..=rows - w).map(|i| window(i, k, w)).fold(f64::INFINITY, f64::min) < COVERAGE_THRESHOLD)
            .count();
        let expected = covered as f64 / (cols - w) as f64;
        assert!((coverage(&cost, rows, cols).unwrap() - expected).abs() < 1e-12);
        let w = LOCAL_WINDOW;
        let local: f64 =
            (0..rows - w).map(|i| (0..=cols - w).map(|k| window(i, k, w)).fold(f64::INFINITY, f64::min)).sum::<f64>()
                / (rows - w) as f64;
        assert!((local_diversity(&nearest_windows(&cost, rows, cols).unwrap()).unwrap() - local).abs() < 1e-5);
    }

    /// A `frames × 1` signal of distinct values, so each window has one exact match.
    fn ramp(frames: usize) -> Vec<f32> {
        (0..frames).map(|t| (t as f32 * 0.37).sin() * 2.0 + t as f32 * 0.05).collect()
    }

    #[test]
    fn a_copy_keeps_order_and_ends_and_a_reordering_does_not() {
        let original = ramp(90);
        let copy = patch_scores(&original, &original, 1);
        assert!((copy.order.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(copy.ends, Some(1.0));
        // The second half first: order turns negative-ish, neither end is the original's.
        let swapped: Vec<f32> = original[45..].iter().chain(&original[..45]).copied().collect();
        let s = patch_scores(&original, &swapped, 1);
        assert!(s.order.unwrap() < 0.0, "order {:?}", s.order);
        assert_eq!(s.ends, Some(0.0));
        // Reversed in time: order −1 (windows are not time-symmetric, but the ramp's trend wins).
        let reversed: Vec<f32> = original.iter().rev().copied().collect();
        assert!(patch_scores(&original, &reversed, 1).order.unwrap() < -0.5);
    }

    #[test]
    fn ties_share_their_rank_and_a_constant_has_no_order() {
        assert_eq!(rank_correlation(&[3, 3, 3]), None);
        let r = rank_correlation(&[0, 0, 1, 1]).unwrap();
        // Ranks 0.5, 0.5, 2.5, 2.5 against 0..4: ρ = 4 / √20.
        assert!((r - 4.0 / 20f64.sqrt()).abs() < 1e-12, "{r}");
    }
}
