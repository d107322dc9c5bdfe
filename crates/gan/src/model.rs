//! A trained pyramid: generator weights per level, the pyramid, the normalisation, and the
//! original at the finest level (for structure-preserving generation and root-drift control).
//! `bytes` turns it into a versioned, checksummed binary.

use super::bytes::{ModelError, Reader, Writer};
use super::nets::{KERNEL, Net};
use burn::prelude::*;

/// Per-channel standardisation fitted on the clip (tiny spreads floored so static channels do
/// not blow up).
#[derive(Clone, Debug, PartialEq)]
pub struct Normalisation {
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
}

const STD_FLOOR: f32 = 1e-2;

impl Normalisation {
    /// Fits on `frames × channels` data; with `shared`, the first `shared` channels get one
    /// common spread (the root mean square of their spreads).
    pub fn fit(data: &[f32], frames: usize, channels: usize, shared: usize) -> Self {
        let mut mean = vec![0f64; channels];
        let mut sq = vec![0f64; channels];
        for row in data.chunks(channels) {
            for (c, &v) in row.iter().enumerate() {
                mean[c] += v as f64;
                sq[c] += (v as f64) * (v as f64);
            }
        }
        let n = frames.max(1) as f64;
        let mean: Vec<f32> = mean.iter().map(|m| (m / n) as f32).collect();
        let variance: Vec<f64> = sq.iter().zip(&mean).map(|(s, &m)| (s / n - (m as f64) * (m as f64)).max(0.0)).collect();
        let mut std: Vec<f32> = variance.iter().map(|v| (v.sqrt() as f32).max(STD_FLOOR)).collect();
        let shared = shared.min(channels);
        if shared > 0 {
            let common = ((variance[..shared].iter().sum::<f64>() / shared as f64).sqrt() as f32).max(STD_FLOOR);
            std[..shared].fill(common);
        }
        Normalisation { mean, std }
    }

    /// Standardises `frames × channels` data.
    pub fn apply(&self, data: &[f32]) -> Vec<f32> {
        let c = self.mean.len();
        data.iter().enumerate().map(|(i, v)| (v - self.mean[i % c]) / self.std[i % c]).collect()
    }

    /// Undoes `apply` on `frames × channels` data.
    pub fn invert(&self, data: &[f32]) -> Vec<f32> {
        let c = self.mean.len();
        data.iter().enumerate().map(|(i, v)| v * self.std[i % c] + self.mean[i % c]).collect()
    }
}

/// One network's (weight, bias) per layer, on the host.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelWeights(pub Vec<(Vec<f32>, Vec<f32>)>);

/// The trained pyramid on feature matrices; knows nothing about skeletons.
#[derive(Clone, Debug, PartialEq)]
pub struct Gan {
    pub channels: usize,
    pub hidden: Vec<usize>,
    /// Level lengths of the full pyramid (some may be untrained if training was stopped).
    pub lengths: Vec<usize>,
    /// The spread of each level's noise: RMSE(real_k, up(real_{k-1})) as trained, times the
    /// gain that keeps the tempo ([`crate::training`]) once training has ended.
    pub amplitudes: Vec<f32>,
    pub norm: Normalisation,
    /// Normalised original at the finest level, channel-major.
    pub original: Vec<f32>,
    /// The fixed level-0 input (at the scale it is used) that reconstructs the original.
    pub z_star: Vec<f32>,
    /// Trained generators, coarsest first.
    pub generators: Vec<LevelWeights>,
}

impl Gan {
    pub fn frames(&self) -> usize {
        *self.lengths.last().unwrap()
    }

    pub fn generator_widths(&self) -> Vec<usize> {
        let mut w = vec![self.channels];
        w.extend(&self.hidden);
        w.push(self.channels);
        w
    }

    pub fn generator(&self, level: usize, device: &Device) -> Net {
        Net::from_values(&self.generators[level].0, &self.generator_widths(), device)
    }
}

impl Gan {
    pub fn write(&self, w: &mut Writer) {
        w.usizes(&[self.channels]);
        w.usizes(&self.hidden);
        w.usizes(&self.lengths);
        w.f32s(&self.amplitudes);
        w.f32s(&self.norm.mean);
        w.f32s(&self.norm.std);
        w.f32s(&self.original);
        w.f32s(&self.z_star);
        w.usizes(&[self.generators.len()]);
        for level in &self.generators {
            for (weight, bias) in &level.0 {
                w.f32s(weight);
                w.f32s(bias);
            }
        }
    }

    /// Reads what `write` wrote, checking every size against the declared shapes.
    pub fn read(r: &mut Reader) -> Result<Gan, ModelError> {
        let bad = |m: String| ModelError::Corrupt(m);
        let channels = *r.usizes("channels")?.first().ok_or_else(|| bad("no channel count".into()))?;
        let hidden = r.usizes("hidden widths")?;
        let lengths = r.usizes("level lengths")?;
        let amplitudes = r.f32s("amplitudes")?;
        let mean = r.f32s("normalisation mean")?;
        let std = r.f32s("normalisation spread")?;
        let original = r.f32s("original")?;
        let z_star = r.f32s("z*")?;
        let levels = *r.usizes("level count")?.first().ok_or_else(|| bad("no level count".into()))?;
        let frames = *lengths.last().ok_or_else(|| bad("no levels".into()))?;
        if channels == 0
            || hidden.is_empty()
            || amplitudes.len() != lengths.len()
            || mean.len() != channels
            || std.len() != channels
            || original.len() != channels * frames
            || z_star.len() != channels * lengths[0]
            || levels == 0
            || levels > lengths.len()
        {
            return Err(bad("sizes do not agree with each other".into()));
        }
        let mut gan = Gan {
            channels,
            hidden,
            lengths,
            amplitudes,
            norm: Normalisation { mean, std },
            original,
            z_star,
            generators: vec![],
        };
        let widths = gan.generator_widths();
        for level in 0..levels {
            let mut layers = Vec::with_capacity(widths.len() - 1);
            for io in widths.windows(2) {
                let weight = r.f32s("weights")?;
                let bias = r.f32s("biases")?;
                if weight.len() != io[0] * io[1] * KERNEL || bias.len() != io[1] {
                    return Err(bad(format!("level {level}: a layer does not match its {} → {} shape", io[0], io[1])));
                }
                layers.push((weight, bias));
            }
            gan.generators.push(LevelWeights(layers));
        }
        let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
        let weights_finite = gan.generators.iter().all(|l| l.0.iter().all(|(w, b)| finite(w) && finite(b)));
        if !(weights_finite && finite(&gan.original) && finite(&gan.z_star) && finite(&gan.norm.std)) {
            return Err(bad("non-finite values".into()));
        }
        Ok(gan)
    }
}
