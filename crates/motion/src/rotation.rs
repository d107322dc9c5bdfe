//! Rotation conversions: Euler angles in all six orders ↔ quaternion ↔ matrix ↔ 6D.
//!
//! Conventions used everywhere in Motif:
//! - Matrices act on column vectors; a joint's world rotation is `parent_world * local`.
//! - An [`EulerOrder`] names the axes in the order BVH lists the rotation channels, and the
//!   rotation is their product in that order: `Zrotation Yrotation Xrotation` is
//!   `R = Rz(z) · Ry(y) · Rx(x)` (intrinsic: about Z, then the new Y, then the new X).
//! - 6D is GANimator's: the first two **rows** of `R` (`[R00 R01 R02 R10 R11 R12]`), decoded by
//!   Gram–Schmidt with the third row their cross product.
//!
//! Angles are radians. The maths runs in f64 and returns f32, so conversions lose no more than
//! f32 rounding.

use glam::{DMat3, DQuat, DVec3, Mat3, Quat};
use std::f64::consts::{PI, TAU};

/// The order of three distinct rotation axes, as BVH lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EulerOrder {
    XYZ,
    XZY,
    YXZ,
    YZX,
    ZXY,
    ZYX,
}

impl EulerOrder {
    pub const ALL: [EulerOrder; 6] =
        [EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ, EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX];

    /// Axis indices (0 = X, 1 = Y, 2 = Z), first to last.
    pub fn axes(self) -> [usize; 3] {
        match self {
            EulerOrder::XYZ => [0, 1, 2],
            EulerOrder::XZY => [0, 2, 1],
            EulerOrder::YXZ => [1, 0, 2],
            EulerOrder::YZX => [1, 2, 0],
            EulerOrder::ZXY => [2, 0, 1],
            EulerOrder::ZYX => [2, 1, 0],
        }
    }

    /// The order of three distinct axes; `None` if they repeat or are out of range.
    pub fn from_axes(axes: [usize; 3]) -> Option<EulerOrder> {
        EulerOrder::ALL.into_iter().find(|order| order.axes() == axes)
    }

    pub fn name(self) -> &'static str {
        match self {
            EulerOrder::XYZ => "XYZ",
            EulerOrder::XZY => "XZY",
            EulerOrder::YXZ => "YXZ",
            EulerOrder::YZX => "YZX",
            EulerOrder::ZXY => "ZXY",
            EulerOrder::ZYX => "ZYX",
        }
    }

    /// +1 when the axes run cyclically (X→Y→Z), −1 otherwise: the sign pattern of the decomposition.
    fn parity(self) -> f64 {
        let [i, j, _] = self.axes();
        if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 }
    }
}

fn unit(axis: usize) -> DVec3 {
    let mut v = DVec3::ZERO;
    v[axis] = 1.0;
    v
}

/// Rotation by `angle` radians about axis 0, 1 or 2, in f64.
pub(crate) fn axis_dquat(axis: usize, angle: f64) -> DQuat {
    DQuat::from_axis_angle(unit(axis), angle)
}

fn euler_to_dquat(order: EulerOrder, angles: [f64; 3]) -> DQuat {
    let [i, j, k] = order.axes();
    axis_dquat(i, angles[0]) * axis_dquat(j, angles[1]) * axis_dquat(k, angles[2])
}

/// `angles[n]` is the rotation about `order.axes()[n]`.
pub fn euler_to_quat(order: EulerOrder, angles: [f32; 3]) -> Quat {
    euler_to_dquat(order, angles.map(f64::from)).normalize().as_quat()
}

pub fn euler_to_mat(order: EulerOrder, angles: [f32; 3]) -> Mat3 {
    DMat3::from_quat(euler_to_dquat(order, angles.map(f64::from))).as_mat3()
}

/// Element at row `r`, column `c`.
fn el(m: &DMat3, r: usize, c: usize) -> f64 {
    m.col(c)[r]
}

/// Below this |cos(middle angle)| the first and last axes line up (gimbal lock) and only their
/// combination is defined.
const GIMBAL: f64 = 1e-7;

/// The first angle, given the other two, from `R · Rk(c)ᵀ · Rj(b)ᵀ = Ri(a)`.
fn first_angle_given(order: EulerOrder, m: &DMat3, b: f64, c: f64) -> f64 {
    let [i, j, k] = order.axes();
    let rest = *m * DMat3::from_quat(axis_dquat(k, -c)) * DMat3::from_quat(axis_dquat(j, -b));
    let (p, q) = ((i + 1) % 3, (i + 2) % 3);
    el(&rest, q, p).atan2(el(&rest, p, p))
}

/// Decomposition with the middle angle in [−π/2, π/2] and the others in (−π, π]; at gimbal lock
/// the last angle is `last_hint` (so a caller can keep it continuous).
fn decompose(order: EulerOrder, m: &DMat3, last_hint: f64) -> [f64; 3] {
    let [i, j, k] = order.axes();
    let s = order.parity();
    let cb = el(m, i, i).hypot(el(m, i, j));
    let b = (s * el(m, i, k)).atan2(cb);
    if cb > GIMBAL {
        let a = (-s * el(m, j, k)).atan2(el(m, k, k));
        let c = (-s * el(m, i, j)).atan2(el(m, i, i));
        [a, b, c]
    } else {
        [first_angle_given(order, m, b, last_hint), b, last_hint]
    }
}

fn to_dmat(q: Quat) -> DMat3 {
    DMat3::from_quat(q.as_dquat().normalize())
}

/// Euler angles of `q`: middle angle in [−π/2, π/2], the others in (−π, π].
pub fn quat_to_euler(order: EulerOrder, q: Quat) -> [f32; 3] {
    decompose(order, &to_dmat(q), 0.0).map(|a| a as f32)
}

pub fn mat_to_euler(order: EulerOrder, m: Mat3) -> [f32; 3] {
    decompose(order, &orthonormalize(m.as_dmat3()), 0.0).map(|a| a as f32)
}

/// The Euler angles of `q` closest to `previous` (sum of squared differences), among both
/// decompositions and all 2π shifts: consecutive frames of a continuous rotation then never jump
/// by 360° or flip to the mirrored solution.
pub fn quat_to_euler_near(order: EulerOrder, q: Quat, previous: [f32; 3]) -> [f32; 3] {
    euler_candidates_near(order, q, previous)[0]
}

/// Both decompositions of `q`, each shifted by multiples of 2π to lie closest to `previous`,
/// nearest first.
///
/// Exact ties (an angle half a turn from the previous one, or two equally near triples, as in a
/// first frame of `(180°, 0°, 90°)`) are broken the same way whatever the rounding noise, so that
/// writing what was read gives the same numbers: an angle goes to the upper side, and the
/// decomposition with the middle angle in [−π/2, π/2] wins.
pub fn euler_candidates_near(order: EulerOrder, q: Quat, previous: [f32; 3]) -> [[f32; 3]; 2] {
    const TIE_TURNS: f64 = 1e-6;
    const TIE_COST: f64 = 1e-5;
    let prev = previous.map(f64::from);
    let [a, b, c] = decompose(order, &to_dmat(q), prev[2]);
    // Every rotation has a second decomposition: (a + π, π − b, c + π).
    let [first, second] = [[a, b, c], [a + PI, PI - b, c + PI]].map(|candidate| {
        let shifted: [f64; 3] = std::array::from_fn(|n| {
            let turns = ((prev[n] - candidate[n] + PI) / TAU + TIE_TURNS).floor();
            candidate[n] + TAU * turns
        });
        let cost: f64 = (0..3).map(|n| (shifted[n] - prev[n]).powi(2)).sum();
        (cost, shifted.map(|x| x as f32))
    });
    if second.0 < first.0 - TIE_COST { [second.1, first.1] } else { [first.1, second.1] }
}

/// GANimator's 6D: the first two rows of the rotation matrix.
pub fn quat_to_6d(q: Quat) -> [f32; 6] {
    mat_to_6d(to_dmat(q).as_mat3())
}

pub fn mat_to_6d(m: Mat3) -> [f32; 6] {
    let (r0, r1) = (m.row(0), m.row(1));
    [r0.x, r0.y, r0.z, r1.x, r1.y, r1.z]
}

/// Gram–Schmidt: row 0 = normalised first triple, row 1 = the second triple made orthogonal to
/// it and normalised, row 2 = their cross product. Degenerate input (zero or parallel triples,
/// which a network can emit) still gives a rotation, never NaN.
pub fn mat_from_6d(six: &[f32]) -> Mat3 {
    let a = DVec3::new(six[0].into(), six[1].into(), six[2].into());
    let b = DVec3::new(six[3].into(), six[4].into(), six[5].into());
    let x = a.try_normalize().unwrap_or(DVec3::X);
    let y = (b - x * x.dot(b)).try_normalize().unwrap_or_else(|| x.any_orthonormal_vector());
    let z = x.cross(y);
    DMat3::from_cols(x, y, z).transpose().as_mat3()
}

pub fn quat_from_6d(six: &[f32]) -> Quat {
    Quat::from_mat3(&mat_from_6d(six)).normalize()
}

/// The nearest rotation by Gram–Schmidt on the columns (f32 input matrices are only nearly
/// orthonormal).
fn orthonormalize(m: DMat3) -> DMat3 {
    let x = m.x_axis.try_normalize().unwrap_or(DVec3::X);
    let y = (m.y_axis - x * x.dot(m.y_axis)).try_normalize().unwrap_or_else(|| x.any_orthonormal_vector());
    DMat3::from_cols(x, y, x.cross(y))
}

/// Angle in radians between two rotations (0 when equal, sign of the quaternion ignored).
pub fn angle_between(a: Quat, b: Quat) -> f32 {
    let d = a.as_dquat().normalize().dot(b.as_dquat().normalize()).abs().min(1.0);
    (2.0 * d.acos()) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use glam::Vec3;

    fn random_angles(rng: &mut Rng) -> [f32; 3] {
        [rng.uniform(-PI, PI) as f32, rng.uniform(-PI / 2.0, PI / 2.0) as f32, rng.uniform(-PI, PI) as f32]
    }

    /// The product of elementary matrices, built independently of the code under test.
    fn reference_mat(order: EulerOrder, angles: [f32; 3]) -> Mat3 {
        let axis = |a: usize, t: f32| match a {
            0 => Mat3::from_rotation_x(t),
            1 => Mat3::from_rotation_y(t),
            _ => Mat3::from_rotation_z(t),
        };
        let [i, j, k] = order.axes();
        axis(i, angles[0]) * axis(j, angles[1]) * axis(k, angles[2])
    }

    fn mat_close(a: Mat3, b: Mat3, tol: f32) -> bool {
        (a - b).to_cols_array().iter().all(|d| d.abs() <= tol)
    }

    #[test]
    fn euler_matches_elementary_products() {
        let mut rng = Rng::new(1);
        for order in EulerOrder::ALL {
            for _ in 0..500 {
                let angles = random_angles(&mut rng);
                let reference = reference_mat(order, angles);
                assert!(mat_close(euler_to_mat(order, angles), reference, 1e-6), "{order:?} {angles:?}");
                assert!(mat_close(Mat3::from_quat(euler_to_quat(order, angles)), reference, 1e-6));
            }
        }
    }

    #[test]
    fn bvh_channel_semantics() {
        // ZYX with only a 90° Z turn maps +X to +Y; with only Y it maps +Z to +X.
        let q = euler_to_quat(EulerOrder::ZYX, [90f32.to_radians(), 0.0, 0.0]);
        assert!((q * Vec3::X - Vec3::Y).length() < 1e-6);
        let q = euler_to_quat(EulerOrder::ZYX, [0.0, 90f32.to_radians(), 0.0]);
        assert!((q * Vec3::Z - Vec3::X).length() < 1e-6);
        // Intrinsic: in Rz·Rx the vector meets Rx first, so +Y goes to +Z (Rx) and stays (Rz).
        let q = euler_to_quat(EulerOrder::ZXY, [90f32.to_radians(), 90f32.to_radians(), 0.0]);
        assert!((q * Vec3::Y - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn euler_round_trip_recovers_angles() {
        let mut rng = Rng::new(2);
        for order in EulerOrder::ALL {
            for _ in 0..2000 {
                let angles = random_angles(&mut rng);
                if angles[1].abs() > 1.55 {
                    continue; // near gimbal only the rotation is unique: tested below
                }
                let back = quat_to_euler(order, euler_to_quat(order, angles));
                for n in 0..3 {
                    assert!((back[n] - angles[n]).abs() < 2e-5, "{order:?} {angles:?} -> {back:?}");
                }
                let back = mat_to_euler(order, euler_to_mat(order, angles));
                assert!((0..3).all(|n| (back[n] - angles[n]).abs() < 2e-5));
            }
        }
    }

    #[test]
    fn near_gimbal_keeps_the_rotation() {
        let mut rng = Rng::new(3);
        let offsets = [0.0, 1e-7, -1e-7, 1e-5, 1e-4, -1e-3, 1e-2];
        for order in EulerOrder::ALL {
            for sign in [1.0f64, -1.0] {
                for offset in offsets {
                    for _ in 0..50 {
                        let mut angles = random_angles(&mut rng);
                        angles[1] = (sign * (PI / 2.0 - offset)) as f32;
                        let q = euler_to_quat(order, angles);
                        let back = quat_to_euler(order, q);
                        assert!(back.iter().all(|a| a.is_finite()));
                        let error = angle_between(euler_to_quat(order, back), q);
                        assert!(error < 1e-5, "{order:?} {angles:?} -> {back:?}: {error}");
                        let near = quat_to_euler_near(order, q, angles);
                        assert!(angle_between(euler_to_quat(order, near), q) < 1e-5);
                    }
                }
            }
        }
    }

    #[test]
    fn near_solution_follows_previous_frame() {
        let mut rng = Rng::new(4);
        for order in EulerOrder::ALL {
            for _ in 0..500 {
                // Any angles, even far outside the canonical ranges, come back as themselves when
                // the previous frame is close to them.
                let angles: [f32; 3] = std::array::from_fn(|_| rng.uniform(-4.0 * PI, 4.0 * PI) as f32);
                let previous = angles.map(|a| a + rng.uniform(-0.05, 0.05) as f32);
                let back = quat_to_euler_near(order, euler_to_quat(order, angles), previous);
                let q = euler_to_quat(order, angles);
                assert!(angle_between(euler_to_quat(order, back), q) < 1e-5);
                let cost: f32 = (0..3).map(|n| (back[n] - previous[n]).powi(2)).sum();
                let direct: f32 = (0..3).map(|n| (angles[n] - previous[n]).powi(2)).sum();
                assert!(cost <= direct + 1e-5, "{order:?} {angles:?} -> {back:?}");
            }
        }
    }

    #[test]
    fn six_d_round_trip_and_convention() {
        let mut rng = Rng::new(5);
        for _ in 0..2000 {
            let order = EulerOrder::ALL[rng.below(6)];
            let q = euler_to_quat(order, random_angles(&mut rng));
            let m = Mat3::from_quat(q);
            let six = quat_to_6d(q);
            let rows = [m.row(0).to_array(), m.row(1).to_array()].concat();
            assert!(six.iter().zip(&rows).all(|(a, b)| (a - b).abs() < 1e-6), "{six:?} vs {rows:?}");
            assert!(angle_between(quat_from_6d(&six), q) < 1e-5);
            assert!(mat_close(mat_from_6d(&six), m, 1e-6));
            // A perturbed 6D decodes to a proper rotation near the original.
            let noisy: Vec<f32> = six.iter().map(|v| v + rng.uniform(-1e-3, 1e-3) as f32).collect();
            let r = mat_from_6d(&noisy);
            assert!(mat_close(r * r.transpose(), Mat3::IDENTITY, 1e-6));
            assert!((r.determinant() - 1.0).abs() < 1e-6);
            assert!(angle_between(Quat::from_mat3(&r), q) < 5e-3);
        }
    }

    #[test]
    fn degenerate_six_d_is_still_a_rotation() {
        for six in [[0.0; 6], [1.0, 0.0, 0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]] {
            let r = mat_from_6d(&six);
            assert!(r.is_finite());
            assert!(mat_close(r * r.transpose(), Mat3::IDENTITY, 1e-6));
            assert!((r.determinant() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn orders_round_trip_through_axes() {
        for order in EulerOrder::ALL {
            assert_eq!(EulerOrder::from_axes(order.axes()), Some(order));
            assert_eq!(order.name().len(), 3);
        }
        assert_eq!(EulerOrder::from_axes([0, 0, 1]), None);
    }
}
