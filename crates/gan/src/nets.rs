//! The per-level generator and critic: a stack of kernel-5 Conv1d layers with replicate padding and
//! LeakyReLU(0.2) between them (none after the last). Weights are drawn on the host from a seeded
//! [`Rng`], so a seed gives the same network on every device.

use super::rng::{Draws, Rng};
use burn::module::Param;
use burn::prelude::*;
use burn::tensor::activation::leaky_relu;
use burn::tensor::kind::Basic;
use burn::tensor::module::conv1d;
use burn::tensor::ops::ConvOptions;
use std::sync::atomic::{AtomicUsize, Ordering};

pub const KERNEL: usize = 5;
pub const PAD: usize = KERNEL / 2;
pub const SLOPE: f64 = 0.2;

/// One Conv1d: weight `[out, in, KERNEL]`, bias `[out]`.
#[derive(Module, Debug)]
pub struct Conv {
    pub weight: Param<Tensor<3>>,
    pub bias: Param<Tensor<1>>,
}

impl Conv {
    /// PyTorch's default initialisation: uniform in ±1/√fan_in for weight and bias.
    fn init(inputs: usize, outputs: usize, rng: &mut Rng, device: &Device) -> Self {
        let bound = 1.0 / ((inputs * KERNEL) as f32).sqrt();
        let mut draw = |n: usize| (0..n).map(|_| (rng.unit() * 2.0 - 1.0) * bound).collect::<Vec<_>>();
        let weight = draw(outputs * inputs * KERNEL);
        let bias = draw(outputs);
        Conv::from_values(&weight, &bias, inputs, outputs, device)
    }

    pub fn from_values(weight: &[f32], bias: &[f32], inputs: usize, outputs: usize, device: &Device) -> Self {
        Conv {
            weight: Param::from_tensor(constant(TensorData::new(weight.to_vec(), [outputs, inputs, KERNEL]), device)),
            bias: Param::from_tensor(constant(TensorData::new(bias.to_vec(), [outputs]), device)),
        }
    }

    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        self.apply(x, self.weight.val(), self.bias.val())
    }

    fn apply(&self, x: Tensor<3>, weight: Tensor<3>, bias: Tensor<1>) -> Tensor<3> {
        let padded = x.clone().select(2, edge_frames(x.dims()[2], &x.device()));
        conv1d(padded, weight, Some(bias), ConvOptions::new([1], [0], [1], 1))
    }

    pub fn inputs(&self) -> usize {
        self.weight.val().dims()[1]
    }

    pub fn outputs(&self) -> usize {
        self.weight.val().dims()[0]
    }
}

/// Replicate padding by `PAD` frames at both ends as one gather: the frame each padded frame
/// copies, the clip's own clamped at its ends (built on the device, so nothing is uploaded).
/// burn's `PadMode::Edge` is a copy per side and a fill, forward and backward.
pub fn edge_frames(frames: usize, device: &Device) -> Tensor<1, Int> {
    Tensor::arange(0..(frames + 2 * PAD) as i64, device).sub_scalar(PAD as i64).clamp(0, frames as i64 - 1)
}

/// A generator or a critic: `widths[0] → widths[1] → … → widths[n]` channels.
#[derive(Module, Debug)]
pub struct Net {
    pub layers: Vec<Conv>,
}

impl Net {
    pub fn new(widths: &[usize], rng: &mut Rng, device: &Device) -> Self {
        let layers = widths.windows(2).map(|w| Conv::init(w[0], w[1], rng, device)).collect();
        Net { layers }
    }

    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        let last = self.layers.len() - 1;
        self.layers.iter().enumerate().fold(x, |h, (i, layer)| {
            let h = layer.forward(h);
            if i < last { leaky_relu(h, SLOPE) } else { h }
        })
    }

    /// The pre-activations of every hidden layer, computed off the tape: only their signs are
    /// needed (LeakyReLU's derivative is piecewise constant), so nothing is recorded.
    pub fn hidden_pre_activations(&self, x: Tensor<3>) -> Vec<Tensor<3>> {
        let mut out = Vec::with_capacity(self.layers.len() - 1);
        let mut h = x.inner();
        for layer in &self.layers[..self.layers.len() - 1] {
            let pre = layer.apply(h, layer.weight.val().inner(), layer.bias.val().inner());
            h = leaky_relu(pre.clone(), SLOPE);
            out.push(pre);
        }
        out
    }

    /// All weights and biases on the host, layer by layer (blocking read: native and flex only).
    pub fn values(&self) -> Vec<(Vec<f32>, Vec<f32>)> {
        self.layers.iter().map(|l| (read(l.weight.val()), read(l.bias.val()))).collect()
    }

    /// The same, read asynchronously (needed for WebGPU).
    pub async fn values_async(&self) -> Result<Vec<(Vec<f32>, Vec<f32>)>, String> {
        let mut out = Vec::with_capacity(self.layers.len());
        for l in &self.layers {
            out.push((read_async(l.weight.val()).await?, read_async(l.bias.val()).await?));
        }
        Ok(out)
    }

    pub fn from_values(values: &[(Vec<f32>, Vec<f32>)], widths: &[usize], device: &Device) -> Self {
        let layers =
            values.iter().zip(widths.windows(2)).map(|((w, b), io)| Conv::from_values(w, b, io[0], io[1], device)).collect();
        Net { layers }
    }
}

/// Host↔device copies the engine has asked of its devices since the process started: every
/// upload goes through [`constant`] and every read back through [`read`] or [`read_async`], so a
/// bench can report them per training iteration (burn's backends count none of their own).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Transfers {
    /// Host to device.
    pub writes: usize,
    /// Device to host.
    pub reads: usize,
}

static WRITES: AtomicUsize = AtomicUsize::new(0);
static READS: AtomicUsize = AtomicUsize::new(0);

impl Transfers {
    pub fn so_far() -> Transfers {
        Transfers { writes: WRITES.load(Ordering::Relaxed), reads: READS.load(Ordering::Relaxed) }
    }

    /// The copies made after `earlier` was taken.
    pub fn since(self, earlier: Transfers) -> Transfers {
        Transfers { writes: self.writes - earlier.writes, reads: self.reads - earlier.reads }
    }
}

/// Host values as a tensor on `device`: one host→device write.
pub fn constant<const D: usize, K: Basic>(data: TensorData, device: &Device) -> Tensor<D, K> {
    WRITES.fetch_add(1, Ordering::Relaxed);
    Tensor::from_data(data, device)
}

pub fn read<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    READS.fetch_add(1, Ordering::Relaxed);
    t.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 tensor")
}

pub async fn read_async<const D: usize>(t: Tensor<D>) -> Result<Vec<f32>, String> {
    READS.fetch_add(1, Ordering::Relaxed);
    let data = t.into_data_async().await.map_err(|e| format!("reading a tensor back: {e:?}"))?;
    data.convert::<f32>().try_to_vec::<f32>().map_err(|e| format!("reading a tensor back: {e:?}"))
}

/// Host matrix (`channels × frames`) to a `[1, channels, frames]` tensor.
pub fn upload(data: &[f32], channels: usize, frames: usize, device: &Device) -> Tensor<3> {
    constant(TensorData::new(data.to_vec(), [1, channels, frames]), device)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_and_seeded_weights() {
        let device = Device::flex();
        let net = Net::new(&[6, 8, 8, 3], &mut Rng::new(1), &device);
        let out = net.forward(upload(&vec![0.5; 6 * 11], 6, 11, &device));
        assert_eq!(out.dims(), [1, 3, 11]);
        let again = Net::new(&[6, 8, 8, 3], &mut Rng::new(1), &device);
        assert_eq!(net.values(), again.values());
        // Replicate padding: a constant input gives a constant output along time.
        let v = read(out);
        assert!(v[..11].iter().all(|x| (x - v[0]).abs() < 1e-5));
    }
}
