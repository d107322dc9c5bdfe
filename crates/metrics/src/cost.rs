//! Frame-to-frame and patch-to-patch cost matrices, shared by the metrics and motion matching.
//!
//! A patch cost is a sum of frame costs along a diagonal of the frame-cost matrix, so every
//! window sum is one add and one subtract from its up-left neighbour: O(N·M) after the O(N·M·C)
//! frame costs, instead of O(N·M·w·C).

/// Squared Euclidean distance, with eight independent accumulators so it vectorises.
pub fn squared_distance(a: &[f32], b: &[f32]) -> f32 {
    debug_assert_eq!(a.len(), b.len());
    let mut lanes = [0.0f32; 8];
    let (a8, b8) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = a8.remainder().iter().zip(b8.remainder()).map(|(x, y)| (x - y) * (x - y)).sum();
    for (x, y) in a8.zip(b8) {
        for k in 0..8 {
            let d = x[k] - y[k];
            lanes[k] += d * d;
        }
    }
    lanes.iter().sum::<f32>() + tail
}

/// `rows × cols` matrix of squared distances between the frames (rows of `channels` values) of
/// `a` and of `b`. Computed as `|x|² + |y|² − 2x·y` (the inner loop is a multiply-add along
/// contiguous memory, several times faster than differences), then every entry small enough for
/// that form's rounding to matter is recomputed from the differences, so identical frames give
/// exactly 0.
pub fn squared_distances(a: &[f32], b: &[f32], channels: usize) -> Vec<f32> {
    let m = b.len() / channels.max(1);
    let norms = |x: &[f32]| x.chunks_exact(channels).map(|r| r.iter().map(|v| v * v).sum::<f32>()).collect::<Vec<_>>();
    let (na, nb) = (norms(a), norms(b));
    let mut out = dot_products(a, b, channels);
    for (i, (row, &x)) in out.chunks_exact_mut(m.max(1)).zip(&na).enumerate() {
        for (j, (d, &y)) in row.iter_mut().zip(&nb).enumerate() {
            *d = x + y - 2.0 * *d;
            if *d <= 1e-3 * (x + y) {
                *d = squared_distance(&a[i * channels..(i + 1) * channels], &b[j * channels..(j + 1) * channels]);
            }
        }
    }
    out
}

/// `a · bᵀ` for row-major `a` (n × channels) and `b` (m × channels), as n × m. A register-tiled
/// kernel: `b` is packed into panels of 8 frames, channel-major, and each 4 × 8 block of the
/// result is summed in registers over all channels (4 multiply-adds per 8 loaded values).
pub fn dot_products(a: &[f32], b: &[f32], channels: usize) -> Vec<f32> {
    const W: usize = 8;
    let (n, m) = (a.len() / channels.max(1), b.len() / channels.max(1));
    let panels = m.div_ceil(W);
    let mut packed = vec![0.0f32; panels * channels * W];
    for (j, row) in b.chunks_exact(channels).enumerate() {
        let panel = &mut packed[(j / W) * channels * W..];
        for (c, &v) in row.iter().enumerate() {
            panel[c * W + j % W] = v;
        }
    }
    let mut out = vec![0.0f32; n * m];
    let mut store = |i: usize, p: usize, acc: &[[f32; W]]| {
        let width = W.min(m - p * W);
        for (r, sums) in acc.iter().enumerate() {
            out[(i + r) * m + p * W..][..width].copy_from_slice(&sums[..width]);
        }
    };
    let blocks = n / 4;
    for block in 0..blocks {
        let rows = &a[block * 4 * channels..(block + 1) * 4 * channels];
        for (p, panel) in packed.chunks_exact(channels * W).enumerate() {
            store(block * 4, p, &tile::<4, W>(rows, panel, channels));
        }
    }
    for i in blocks * 4..n {
        let row = &a[i * channels..(i + 1) * channels];
        for (p, panel) in packed.chunks_exact(channels * W).enumerate() {
            store(i, p, &tile::<1, W>(row, panel, channels));
        }
    }
    out
}

/// `R` rows of `a` against one packed panel of `W` frames of `b`.
#[inline(always)]
fn tile<const R: usize, const W: usize>(rows: &[f32], panel: &[f32], channels: usize) -> [[f32; W]; R] {
    let mut acc = [[0.0f32; W]; R];
    for (c, column) in panel.chunks_exact(W).enumerate().take(channels) {
        for (r, sums) in acc.iter_mut().enumerate() {
            let x = rows[r * channels + c];
            for (s, &y) in sums.iter_mut().zip(column) {
                *s += x * y;
            }
        }
    }
    acc
}

/// Window sums along the diagonals of the `rows × cols` matrix `cost`:
/// `out[i·(cols−w+1) + j] = Σ_{t<w} cost[(i+t)·cols + j+t]`, for `rows−w+1 × cols−w+1` windows.
/// Accumulates in f64 so that long diagonals do not drift (exact zeros stay zero).
pub fn window_sums(cost: &[f32], rows: usize, cols: usize, w: usize) -> Vec<f32> {
    if w == 0 || rows < w || cols < w {
        return Vec::new();
    }
    let (wr, wc) = (rows - w + 1, cols - w + 1);
    let at = |i: usize, j: usize| cost[i * cols + j] as f64;
    let diagonal = |i: usize, j: usize| (0..w).map(|t| at(i + t, j + t)).sum::<f64>();
    let mut out = Vec::with_capacity(wr * wc);
    let mut prev: Vec<f64> = (0..wc).map(|j| diagonal(0, j)).collect();
    out.extend(prev.iter().map(|&v| v as f32));
    let mut cur = vec![0.0f64; wc];
    for i in 1..wr {
        cur[0] = diagonal(i, 0);
        let (enter, leave) = (&cost[(i + w - 1) * cols..], &cost[(i - 1) * cols..]);
        for j in 1..wc {
            cur[j] = prev[j - 1] + enter[j + w - 1] as f64 - leave[j - 1] as f64;
        }
        out.extend(cur.iter().map(|&v| v.max(0.0) as f32));
        std::mem::swap(&mut prev, &mut cur);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_sums_equal_the_naive_sums() {
        let (rows, cols, w) = (13, 9, 4);
        let cost: Vec<f32> = (0..rows * cols).map(|k| ((k * 37) % 11) as f32 * 0.5).collect();
        let sums = window_sums(&cost, rows, cols, w);
        let wc = cols - w + 1;
        for i in 0..rows - w + 1 {
            for j in 0..wc {
                let naive: f32 = (0..w).map(|t| cost[(i + t) * cols + j + t]).sum();
                assert!((sums[i * wc + j] - naive).abs() < 1e-4, "({i},{j}) {} vs {naive}", sums[i * wc + j]);
            }
        }
        assert!(window_sums(&cost, 3, cols, w).is_empty());
    }

    #[test]
    fn squared_distance_counts_every_channel() {
        let a: Vec<f32> = (0..19).map(|k| k as f32).collect();
        let b = vec![0.0; 19];
        let expected: f32 = (0..19).map(|k| (k * k) as f32).sum();
        assert_eq!(squared_distance(&a, &b), expected);
        assert_eq!(squared_distances(&a, &b, 19), vec![expected]);
    }

    #[test]
    fn distance_matrix_agrees_with_differences_and_keeps_exact_zeros() {
        let channels = 13;
        let data = |n: usize, k: usize| (0..n * channels).map(|i| ((i * k) % 17) as f32 * 0.1 + 3.0).collect::<Vec<_>>();
        // 9 rows: two blocks of four and a remainder row; b (9 rows: a panel of 8 and one more)
        // repeats a's rows 2..8.
        let a = data(9, 7);
        let b = [&a[2 * channels..8 * channels], &data(3, 5)].concat();
        let matrix = squared_distances(&a, &b, channels);
        for i in 0..9 {
            for j in 0..9 {
                let exact = squared_distance(&a[i * channels..(i + 1) * channels], &b[j * channels..(j + 1) * channels]);
                assert!((matrix[i * 9 + j] - exact).abs() <= 1e-4 * exact.max(1.0), "({i},{j})");
                if exact == 0.0 {
                    assert_eq!(matrix[i * 9 + j], 0.0);
                }
            }
        }
        assert_eq!(matrix[2 * 9], 0.0, "a[2] = b[0]");
    }
}
