//! The exact WGAN-GP gradient penalty without double backward.
//!
//! burn differentiates only once, and `x.grad()` comes back detached, so a penalty built from it
//! would train nothing. Instead ∂(Σ D(x))/∂x is written out by hand from forward ops: backwards
//! through each layer with `conv_transpose1d` on that layer's (tracked) weight, the adjoint of the
//! replicate padding, and the LeakyReLU slopes taken from the detached pre-activations. Those
//! slopes are piecewise constant, so holding them fixed is exact, and the whole expression stays on
//! the tape: one ordinary backward gives ∂GP/∂θ.

use super::nets::{Net, SLOPE, edge_frames};
use burn::prelude::*;
use burn::tensor::IndexingUpdateOp;
use burn::tensor::module::conv_transpose1d;
use burn::tensor::ops::ConvTransposeOptions;

/// ∂(Σ_{b,t} D(x)_{b,t})/∂x, shaped like `x`, differentiable with respect to the critic's weights.
pub fn critic_input_gradient(critic: &Net, x: Tensor<3>) -> Tensor<3> {
    let autodiff = x.is_autodiff();
    let pre = critic.hidden_pre_activations(x.clone());
    let [batch, _, frames] = x.dims();
    let last = critic.layers.len() - 1;
    let mut g: Tensor<3> = Tensor::ones([batch, critic.layers[last].outputs(), frames], &x.device());
    for i in (0..=last).rev() {
        let transposed =
            conv_transpose1d(g, critic.layers[i].weight.val(), None, ConvTransposeOptions::new([1], [0], [0], [1], 1));
        g = fold_edge_padding(transposed, frames);
        if i > 0 {
            let slope = pre[i - 1].clone().greater_elem(0.0).float().mul_scalar(1.0 - SLOPE).add_scalar(SLOPE);
            g = g * if autodiff { slope.autodiff() } else { slope };
        }
    }
    g
}

/// Adjoint of replicate padding by `PAD`: each padded frame's gradient added back onto the frame
/// it copied ([`edge_frames`]), in one scatter.
fn fold_edge_padding(g: Tensor<3>, frames: usize) -> Tensor<3> {
    let [batch, channels, _] = g.dims();
    let device = g.device();
    Tensor::zeros([batch, channels, frames], &device).select_assign(2, edge_frames(frames, &device), g, IndexingUpdateOp::Add)
}

/// GANimator's penalty: one interpolation weight `alpha` for the batch, the gradient's norm over
/// channels per frame, `(‖∇‖ − 1)²` averaged over frames. `real` and `fake` must be constants.
pub fn gradient_penalty(critic: &Net, real: Tensor<3>, fake: Tensor<3>, alpha: f32) -> Tensor<1> {
    let mixed = real.mul_scalar(alpha) + fake.mul_scalar(1.0 - alpha);
    let grad = critic_input_gradient(critic, mixed);
    let norm = grad.powi_scalar(2).sum_dim(1).add_scalar(1e-12).sqrt();
    norm.sub_scalar(1.0).powi_scalar(2).mean()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::{read, upload};
    use crate::rng::{Draws, Rng};

    const WIDTHS: [usize; 5] = [5, 7, 9, 7, 1];
    const FRAMES: usize = 9;

    fn critic_sum(critic: &Net, x: &[f32], device: &Device) -> f64 {
        read(critic.forward(upload(x, WIDTHS[0], FRAMES, device))).iter().map(|&v| v as f64).sum()
    }

    fn penalty_value(critic: &Net, real: &[f32], fake: &[f32], device: &Device) -> f64 {
        let (r, f) = (upload(real, WIDTHS[0], FRAMES, device), upload(fake, WIDTHS[0], FRAMES, device));
        read(gradient_penalty(critic, r, f, 0.3))[0] as f64
    }

    #[test]
    fn input_gradient_equals_autodiff_and_finite_differences() {
        let device = Device::flex().autodiff();
        let critic = Net::new(&WIDTHS, &mut Rng::new(3), &device);
        let x = Rng::new(4).normals(WIDTHS[0] * FRAMES);

        let tracked = upload(&x, WIDTHS[0], FRAMES, &device).require_grad();
        let grads = critic.forward(tracked.clone()).sum().backward();
        let autodiff = read(tracked.grad(&grads).expect("x has a gradient"));
        let by_hand = read(critic_input_gradient(&critic, upload(&x, WIDTHS[0], FRAMES, &device)));
        let scale = autodiff.iter().fold(0f32, |m, v| m.max(v.abs()));
        for (a, b) in autodiff.iter().zip(&by_hand) {
            assert!((a - b).abs() <= 1e-5 * scale, "autodiff {a} vs by hand {b}");
        }

        let h = 1e-3;
        // Every edge frame (where the padding adjoint matters) and some interior ones.
        for &i in &[0, 1, 8, 9, 17, 22, 26, 36, 44] {
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[i] += h;
            minus[i] -= h;
            let fd = (critic_sum(&critic, &plus, &device) - critic_sum(&critic, &minus, &device)) / (2.0 * h as f64);
            assert!((fd - by_hand[i] as f64).abs() < 2e-2 * scale as f64, "element {i}: fd {fd} vs {}", by_hand[i]);
        }
    }

    #[test]
    fn penalty_trains_the_critic_weights() {
        let device = Device::flex().autodiff();
        let critic = Net::new(&WIDTHS, &mut Rng::new(5), &device);
        let real = Rng::new(6).normals(WIDTHS[0] * FRAMES);
        let fake = Rng::new(7).normals(WIDTHS[0] * FRAMES);
        let gp =
            gradient_penalty(&critic, upload(&real, WIDTHS[0], FRAMES, &device), upload(&fake, WIDTHS[0], FRAMES, &device), 0.3);
        let grads = gp.backward();
        let values = critic.values();
        // ∂GP/∂w for weights of the first and the last layer against central differences.
        for (layer, index) in [(0usize, 3usize), (0, 40), (3, 2), (2, 100)] {
            let analytic = read(critic.layers[layer].weight.val().grad(&grads).expect("weight gradient"))[index] as f64;
            let h = 1e-3;
            let at = |delta: f32| {
                let mut v = values.clone();
                v[layer].0[index] += delta;
                penalty_value(&Net::from_values(&v, &WIDTHS, &device), &real, &fake, &device)
            };
            let fd = (at(h) - at(-h)) / (2.0 * h as f64);
            assert!(analytic.abs() > 1e-6, "layer {layer} weight {index} gets no gradient");
            assert!((fd - analytic).abs() < 2e-2 * analytic.abs().max(1e-2), "layer {layer}[{index}]: fd {fd} vs {analytic}");
        }
    }
}
