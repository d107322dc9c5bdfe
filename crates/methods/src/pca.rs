//! A low-dimensional orthonormal basis for frame features, so that motion matching compares
//! frames with a few dozen numbers instead of hundreds: joints move together, and the leading
//! directions hold nearly all of a clip's variance.

use motif_metrics::cost::dot_products;
use motif_motion::rng::Rng;

pub(crate) struct Basis {
    /// `dims × channels`, orthonormal rows; empty for the identity.
    axes: Vec<f32>,
    /// The data mean, projected on the axes.
    offset: Vec<f32>,
    pub(crate) channels: usize,
}

impl Basis {
    /// At most `dims` orthonormal directions spanning most of the variance of `data`
    /// (`frames × channels`), by a randomised range finder with two power iterations (Halko,
    /// Martinsson and Tropp 2011). With no more than `dims` channels, the identity.
    pub(crate) fn fit(data: &[f32], channels: usize, dims: usize, seed: u64) -> Basis {
        let frames = data.len() / channels.max(1);
        let identity = Basis { axes: Vec::new(), offset: Vec::new(), channels };
        if channels <= dims || frames == 0 {
            return identity;
        }
        let mut mean = vec![0.0f32; channels];
        for row in data.chunks_exact(channels) {
            mean.iter_mut().zip(row).for_each(|(m, v)| *m += v / frames as f32);
        }
        let centred: Vec<f32> = data.iter().enumerate().map(|(k, v)| v - mean[k % channels]).collect();
        let mut transposed = vec![0.0f32; data.len()];
        for (i, row) in centred.chunks_exact(channels).enumerate() {
            for (c, &v) in row.iter().enumerate() {
                transposed[c * frames + i] = v;
            }
        }
        let mut rng = Rng::new(seed);
        let probes: Vec<f32> = (0..dims * channels).map(|_| rng.normal() as f32).collect();
        // Columns of X·Ω, then (XᵀX)·…, kept as orthonormal rows.
        let mut range = orthonormal_rows(dot_products(&probes, &centred, channels), frames);
        for _ in 0..2 {
            let back = orthonormal_rows(dot_products(&range, &transposed, frames), channels);
            range = orthonormal_rows(dot_products(&back, &centred, channels), frames);
        }
        let axes = orthonormal_rows(dot_products(&range, &transposed, frames), channels);
        if axes.is_empty() {
            return identity; // constant data: nothing to reduce
        }
        let offset = dot_products(&mean, &axes, channels);
        Basis { axes, offset, channels }
    }

    pub(crate) fn dims(&self) -> usize {
        if self.axes.is_empty() { self.channels } else { self.axes.len() / self.channels }
    }

    /// Coordinates of every frame of `data` on the axes: `frames × dims`.
    pub(crate) fn project(&self, data: &[f32]) -> Vec<f32> {
        if self.axes.is_empty() {
            return data.to_vec();
        }
        let mut out = dot_products(data, &self.axes, self.channels);
        for row in out.chunks_exact_mut(self.offset.len()) {
            row.iter_mut().zip(&self.offset).for_each(|(v, o)| *v -= o);
        }
        out
    }
}

/// Modified Gram–Schmidt, twice for round-off, on the rows (`len` values each) of `rows`; rows
/// that are (numerically) combinations of earlier ones are dropped.
fn orthonormal_rows(mut rows: Vec<f32>, len: usize) -> Vec<f32> {
    let count = rows.len() / len;
    let scale: f32 = rows.iter().map(|v| v * v).sum::<f32>().sqrt() / (count as f32).sqrt();
    let mut kept = 0;
    for r in 0..count {
        let mut row: Vec<f32> = rows[r * len..(r + 1) * len].to_vec();
        for _ in 0..2 {
            for q in rows[..kept * len].chunks_exact(len) {
                let dot: f32 = row.iter().zip(q).map(|(a, b)| a * b).sum();
                row.iter_mut().zip(q).for_each(|(a, b)| *a -= dot * b);
            }
        }
        let norm = row.iter().map(|v| v * v).sum::<f32>().sqrt();
        if norm > 1e-5 * scale && norm > 0.0 {
            rows[kept * len..(kept + 1) * len].iter_mut().zip(&row).for_each(|(d, v)| *d = v / norm);
            kept += 1;
        }
    }
    rows.truncate(kept * len);
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_metrics::cost::squared_distances;

    #[test]
    fn low_rank_data_keeps_its_distances() {
        // 40 channels that are mixes of 5 signals: an 8-direction basis loses nothing.
        let (frames, channels) = (200, 40);
        let data: Vec<f32> = (0..frames)
            .flat_map(|t| {
                let s = [0.1, 0.23, 0.37, 0.05, 0.61].map(|f: f32| (t as f32 * f).sin());
                (0..channels).map(move |c| s.iter().enumerate().map(|(k, v)| v * ((c * (k + 3)) % 7) as f32).sum::<f32>() + 2.0)
            })
            .collect();
        let basis = Basis::fit(&data, channels, 8, 1);
        assert!(basis.dims() <= 8, "{}", basis.dims());
        let keys = basis.project(&data);
        let (full, reduced) = (squared_distances(&data, &data, channels), squared_distances(&keys, &keys, basis.dims()));
        let worst = full.iter().zip(&reduced).map(|(a, b)| (a - b).abs() / a.max(1.0)).fold(0.0, f32::max);
        assert!(worst < 1e-3, "relative distance error {worst}");
        assert_eq!(Basis::fit(&data, channels, 64, 1).dims(), channels, "few channels: the identity");
    }
}
