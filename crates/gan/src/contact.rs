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

/// The loss for one normalisation, described on the host.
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

    /// The loss with its constants (normalisation, offsets, fixed rotations) on `device`: uploaded
    /// once, when a training level starts, so an iteration writes nothing to the device.
    pub fn on(&self, device: &Device) -> DeviceContactLoss {
        let column = |v: &[f32]| constant(TensorData::new(v.to_vec(), [1, v.len(), 1]), device);
        let picks = |order: [i32; 3]| constant(TensorData::new(order.to_vec(), [3]), device);
        let cross = Cross { next: picks([1, 2, 0]), after: picks([2, 0, 1]) };
        let rows = |rotation: Rotation| match rotation {
            Rotation::Channel(c) => Rows::Channel(c),
            Rotation::Fixed(six) => Rows::Fixed(Box::new(rotation_matrix(column(&six[..3]), column(&six[3..]), &cross))),
        };
        let l = &self.layout;
        DeviceContactLoss {
            mean: column(&self.mean),
            std: column(&self.std),
            root_rotation: rows(l.root_rotation),
            feet: l
                .feet
                .iter()
                .map(|foot| {
                    (foot.joints.iter().map(|&(rotation, offset)| (rows(rotation), column(&offset))).collect(), foot.contact)
                })
                .collect(),
            root: l.root,
            up: l.up,
            scale: l.scale,
            cross,
        }
    }
}

/// A joint's rotation: from the features, or fixed (its matrix, `[3, 3, 1]`).
#[derive(Clone, Debug)]
enum Rows {
    Channel(usize),
    Fixed(Box<Tensor<3>>),
}

/// The components a cross product pairs: `(a × b)_i = a_next(i) b_after(i) − a_after(i) b_next(i)`.
#[derive(Clone, Debug)]
struct Cross {
    next: Tensor<1, Int>,
    after: Tensor<1, Int>,
}

/// [`ContactLoss`] on one device.
#[derive(Clone, Debug)]
pub struct DeviceContactLoss {
    /// The normalisation, `[1, C, 1]`.
    mean: Tensor<3>,
    std: Tensor<3>,
    root_rotation: Rows,
    /// Per foot: its chain (rotation, offset `[1, 3, 1]` from the parent) and contact channel.
    feet: Vec<(Vec<(Rows, Tensor<3>)>, usize)>,
    root: usize,
    up: usize,
    scale: f32,
    cross: Cross,
}

impl DeviceContactLoss {
    /// Normalised `x` `[1, C, T]` back in feature units.
    fn denormalised(&self, x: &Tensor<3>) -> Tensor<3> {
        x.clone() * self.std.clone() + self.mean.clone()
    }

    /// A joint's rotation matrix from denormalised features `y`; each channel's is built once per
    /// call however many foot chains share the joint.
    fn rotation(&self, y: &Tensor<3>, rows: &Rows, built: &mut Vec<(usize, Tensor<3>)>) -> Tensor<3> {
        match rows {
            Rows::Fixed(matrix) => *matrix.clone(),
            Rows::Channel(c) => {
                if let Some((_, matrix)) = built.iter().find(|(k, _)| k == c) {
                    return matrix.clone();
                }
                let matrix = rotation_matrix(y.clone().narrow(1, *c, 3), y.clone().narrow(1, c + 3, 3), &self.cross);
                built.push((*c, matrix.clone()));
                matrix
            }
        }
    }

    /// World displacement of each foot from frame t to t + 1, `[1, 3, T − 1]` per foot, in
    /// feature units (the differentiable twin of `Features::foot_positions`' differences).
    pub fn foot_steps(&self, x: &Tensor<3>) -> Vec<Tensor<3>> {
        self.steps(&self.denormalised(x))
    }

    fn steps(&self, y: &Tensor<3>) -> Vec<Tensor<3>> {
        let frames = y.dims()[2];
        let mut built = vec![];
        let root = self.rotation(y, &self.root_rotation, &mut built);
        // Root displacement per world axis: the ground axes hold it, the up axis is absolute.
        let axes = (0..3)
            .map(|a| {
                let v = y.clone().narrow(1, self.root + a, 1);
                if a == self.up {
                    v.clone().narrow(2, 1, frames - 1) - v.narrow(2, 0, frames - 1)
                } else {
                    v.narrow(2, 0, frames - 1)
                }
            })
            .collect();
        let step = Tensor::cat(axes, 1);
        self.feet
            .iter()
            .map(|(joints, _)| {
                // Foot position in the root's frame: o1 + R1 (o2 + R2 (… + R(n-1) on)).
                let mut p: Option<Tensor<3>> = None;
                for (rotation, offset) in joints.iter().rev() {
                    p = Some(match p {
                        // The innermost offset spans every frame, so every product after it does.
                        None => offset.clone().repeat_dim(2, frames),
                        // The child's position is rotated by this joint, then offset.
                        Some(inner) => offset.clone() + apply(&self.rotation(y, rotation, &mut built), &inner),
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
        if frames < 2 || self.feet.is_empty() {
            return Tensor::zeros([1], &x.device());
        }
        let y = self.denormalised(&x);
        let mut total = Tensor::zeros([1], &x.device());
        for ((_, contact), moved) in self.feet.iter().zip(self.steps(&y)) {
            let speed = moved.powi_scalar(2).sum_dim(1).add_scalar(1e-10).sqrt().div_scalar(self.scale);
            let on = y.clone().narrow(1, *contact, 1).narrow(2, 0, frames - 1);
            let weight = burn::tensor::activation::sigmoid(on.sub_scalar(0.5).mul_scalar(12.0));
            total = total + (speed * weight).mean();
        }
        total.div_scalar(self.feet.len() as f32)
    }
}

/// Row-major rotation from 6D (rows a, b → Gram–Schmidt), `[3, 3, T]`: rows along the first axis.
fn rotation_matrix(a: Tensor<3>, b: Tensor<3>, cross: &Cross) -> Tensor<3> {
    let unit = |v: Tensor<3>| v.clone() / v.powi_scalar(2).sum_dim(1).add_scalar(1e-8).sqrt();
    let r0 = unit(a);
    let r1 = unit(b.clone() - r0.clone() * (r0.clone() * b).sum_dim(1));
    let pick = |v: &Tensor<3>, order: &Tensor<1, Int>| v.clone().select(1, order.clone());
    let r2 = pick(&r0, &cross.next) * pick(&r1, &cross.after) - pick(&r0, &cross.after) * pick(&r1, &cross.next);
    Tensor::cat(vec![r0, r1, r2], 0)
}

/// `R v`, `[1, 3, T]`, for a rotation matrix `R` and a vector `v` `[1, 3, T]`: one product and
/// one sum over the whole matrix.
fn apply(matrix: &Tensor<3>, v: &Tensor<3>) -> Tensor<3> {
    let frames = v.dims()[2];
    (matrix.clone() * v.clone()).sum_dim(1).reshape([1, 3, frames])
}
