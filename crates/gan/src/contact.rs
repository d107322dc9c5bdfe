//! Foot-contact consistency: feet that the generated contact channels say are planted should
//! not move. A differentiable forward kinematics of each foot chain, written with burn tensors,
//! gives world foot velocities from the generated features.

use super::nets::constant;
use burn::prelude::*;

/// A joint's rotation: a feature (first of its 6D channels) or a constant (6D, two matrix rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rotation {
    Channel(usize),
    Fixed([f32; 6]),
}

/// Where a foot chain's data sit in the (un-normalised) feature vector.
#[derive(Clone, Debug, PartialEq)]
pub struct FootChain {
    /// Joints below the root down to the foot: rotation and translation from the parent.
    pub joints: Vec<(Rotation, [f32; 3])>,
    /// The contact label channel of this foot.
    pub contact: usize,
}

/// Everything the loss needs, in channel indices of the feature vector.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactLayout {
    pub feet: Vec<FootChain>,
    pub root_rotation: Rotation,
    /// First of the root's three world-axis channels: displacement to the next frame on the
    /// ground axes, absolute height on the up axis.
    pub root: usize,
    /// The up axis (0, 1 or 2).
    pub up: usize,
    /// Lengths are divided by this (the skeleton height) so the loss is scale-free.
    pub scale: f32,
}

/// The loss, ready for tensors of one device and normalisation.
#[derive(Clone, Debug)]
pub struct ContactLoss {
    layout: ContactLayout,
    mean: Vec<f32>,
    std: Vec<f32>,
}

impl ContactLoss {
    pub fn new(layout: ContactLayout, mean: Vec<f32>, std: Vec<f32>) -> Self {
        ContactLoss { layout, mean, std }
    }

    /// Channel `c` (and the next `n − 1`) of normalised `x` `[1, C, T]`, back in feature units.
    fn channels(&self, x: &Tensor<3>, c: usize, n: usize) -> Tensor<3> {
        let device = x.device();
        let col = |v: &[f32]| constant::<3, Float>(TensorData::new(v[c..c + n].to_vec(), [1, n, 1]), &device);
        x.clone().narrow(1, c, n) * col(&self.std) + col(&self.mean)
    }

    /// Row-major rotation from 6D (rows a, b → Gram–Schmidt), as three row vectors `[1, 3, T]`.
    fn rotation(&self, x: &Tensor<3>, rotation: Rotation) -> [Tensor<3>; 3] {
        let unit = |v: Tensor<3>| v.clone() / v.powi_scalar(2).sum_dim(1).add_scalar(1e-8).sqrt();
        let (a, b) = match rotation {
            Rotation::Channel(c) => (self.channels(x, c, 3), self.channels(x, c + 3, 3)),
            Rotation::Fixed(six) => {
                let frames = x.dims()[2];
                let row =
                    |r: &[f32]| constant::<3, Float>(TensorData::new(r.to_vec(), [1, 3, 1]), &x.device()).repeat_dim(2, frames);
                (row(&six[..3]), row(&six[3..]))
            }
        };
        let r0 = unit(a);
        let r1 = unit(b.clone() - r0.clone() * (r0.clone() * b).sum_dim(1));
        let r2 = cross(&r0, &r1);
        [r0, r1, r2]
    }

    /// World displacement of each foot from frame t to t + 1, `[1, 3, T − 1]` per foot, in
    /// feature units (the differentiable twin of `Features::foot_positions`' differences).
    pub fn foot_steps(&self, x: &Tensor<3>) -> Vec<Tensor<3>> {
        let frames = x.dims()[2];
        let device = x.device();
        let l = &self.layout;
        let root = self.rotation(x, l.root_rotation);
        // Root displacement per world axis: the ground axes hold it, the up axis is absolute.
        let axes = (0..3)
            .map(|a| {
                let v = self.channels(x, l.root + a, 1);
                if a == l.up {
                    v.clone().narrow(2, 1, frames - 1) - v.narrow(2, 0, frames - 1)
                } else {
                    v.narrow(2, 0, frames - 1)
                }
            })
            .collect();
        let step = Tensor::cat(axes, 1);
        l.feet
            .iter()
            .map(|foot| {
                // Foot position in the root's frame: o1 + R1 (o2 + R2 (… + R(n-1) on)).
                let mut p: Option<Tensor<3>> = None;
                for &(rotation, offset) in foot.joints.iter().rev() {
                    let o = constant::<3, Float>(TensorData::new(offset.to_vec(), [1, 3, 1]), &device).repeat_dim(2, frames);
                    p = Some(match p {
                        None => o,
                        // The child's position is rotated by this joint, then offset.
                        Some(inner) => o + apply(&self.rotation(x, rotation), &inner),
                    });
                }
                let world = apply(&root, &p.expect("a foot chain has a joint below the root"));
                world.clone().narrow(2, 1, frames - 1) - world.narrow(2, 0, frames - 1) + step.clone()
            })
            .collect()
    }

    /// Mean over frames and feet of ‖foot velocity‖ / height · sigmoid(12 (contact − 0.5)).
    pub fn loss(&self, x: Tensor<3>) -> Tensor<1> {
        let frames = x.dims()[2];
        let l = &self.layout;
        if frames < 2 || l.feet.is_empty() {
            return Tensor::zeros([1], &x.device());
        }
        let mut total = Tensor::zeros([1], &x.device());
        for (foot, moved) in l.feet.iter().zip(self.foot_steps(&x)) {
            let speed = moved.powi_scalar(2).sum_dim(1).add_scalar(1e-10).sqrt().div_scalar(l.scale);
            let on = self.channels(&x, foot.contact, 1).narrow(2, 0, frames - 1);
            let weight = burn::tensor::activation::sigmoid(on.sub_scalar(0.5).mul_scalar(12.0));
            total = total + (speed * weight).mean();
        }
        total.div_scalar(l.feet.len() as f32)
    }
}

fn component(v: &Tensor<3>, i: usize) -> Tensor<3> {
    v.clone().narrow(1, i, 1)
}

fn cross(a: &Tensor<3>, b: &Tensor<3>) -> Tensor<3> {
    let (a0, a1, a2) = (component(a, 0), component(a, 1), component(a, 2));
    let (b0, b1, b2) = (component(b, 0), component(b, 1), component(b, 2));
    Tensor::cat(vec![a1.clone() * b2.clone() - a2.clone() * b1.clone(), a2 * b0.clone() - a0.clone() * b2, a0 * b1 - a1 * b0], 1)
}

/// `R v` with `R` given as rows.
fn apply(rows: &[Tensor<3>; 3], v: &Tensor<3>) -> Tensor<3> {
    Tensor::cat(rows.iter().map(|r| (r.clone() * v.clone()).sum_dim(1)).collect(), 1)
}
