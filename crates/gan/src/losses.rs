//! The generator's losses besides the adversarial one (the critic's live in `train`).

use burn::prelude::*;

/// L1 reconstruction of the original from the fixed noise map.
pub fn reconstruction(rec: Tensor<3>, real: Tensor<3>) -> Tensor<1> {
    (rec - real).abs().mean()
}

/// The thesis's temporal coherence: mean absolute change between consecutive frames.
pub fn coherence(x: Tensor<3>) -> Tensor<1> {
    let frames = x.dims()[2];
    if frames < 2 {
        return Tensor::zeros([1], &x.device());
    }
    (x.clone().narrow(2, 1, frames - 1) - x.narrow(2, 0, frames - 1)).abs().mean()
}
