//! Inverse kinematics in two steps: a solver says where a chain's joints go so that its end
//! reaches a target ([`two_bone`], analytic, for legs and arms; [`fabrik`], iterative, for chains
//! of any length), then each bone is turned from its old direction onto its new one ([`aim`]).

use glam::{Mat3, Quat, Vec3};

/// A solved two-bone chain (hip-knee-ankle, shoulder-elbow-wrist).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    /// The middle joint: knee or elbow.
    pub mid: Vec3,
    /// The end: the target, or as near as the chain reaches.
    pub end: Vec3,
    /// The axis the middle joint bends about, perpendicular to both bones.
    pub hinge: Vec3,
}

/// Solves a chain of bones `[upper, lower]` long from `root` towards `target`, bending towards
/// `pole` (any point or direction off the root-target line; only its part across that line counts).
pub fn two_bone(root: Vec3, target: Vec3, [a, b]: [f32; 2], pole: Vec3) -> TwoBone {
    let to = target - root;
    let u = to.try_normalize().unwrap_or(Vec3::NEG_Y);
    // A hair short of straight and of folded: the middle joint stays on the pole's side.
    let slack = 1e-6 * (a + b);
    // max/min, not clamp: a NaN input gives a NaN pose for the caller to catch, not a panic.
    let d = to.length().max((a - b).abs() + slack).min(a + b - slack);
    let x = (a * a - b * b + d * d) / (2.0 * d);
    let r = (a * a - x * x).max(0.0).sqrt();
    let v = (pole - u * pole.dot(u)).try_normalize().unwrap_or_else(|| u.any_orthonormal_vector());
    TwoBone { mid: root + u * x + v * r, end: root + u * d, hinge: u.cross(v) }
}

/// Moves the joints of a chain (`points[0]` its fixed root, the last its end) so that its end
/// reaches `target` within `tolerance`, keeping every bone's length: FABRIK (Aristidou and
/// Lasenby 2011), at most `iterations` passes down and up the chain. Starting from the chain's
/// own pose keeps its bends on their side; out of reach, the chain points straight at the target.
pub fn fabrik(points: &mut [Vec3], target: Vec3, tolerance: f32, iterations: usize) {
    let n = points.len();
    if n < 2 {
        return;
    }
    let lengths: Vec<f32> = points.windows(2).map(|w| w[0].distance(w[1])).collect();
    let root = points[0];
    // Each joint goes `length` from `from`, on the line to where it was.
    let place = |from: Vec3, was: Vec3, length: f32| from + (was - from).try_normalize().unwrap_or(Vec3::NEG_Y) * length;
    if root.distance(target) >= lengths.iter().sum::<f32>() {
        for i in 1..n {
            points[i] = place(points[i - 1], target, lengths[i - 1]);
        }
        return;
    }
    for _ in 0..iterations {
        if points[n - 1].distance(target) <= tolerance {
            break;
        }
        points[n - 1] = target;
        for i in (0..n - 1).rev() {
            points[i] = place(points[i + 1], points[i], lengths[i]);
        }
        points[0] = root;
        for i in 1..n {
            points[i] = place(points[i - 1], points[i], lengths[i - 1]);
        }
    }
}

/// The rotation taking a bone's frame (unit direction, unit hinge perpendicular to it) onto another.
pub fn aim(from_dir: Vec3, from_hinge: Vec3, to_dir: Vec3, to_hinge: Vec3) -> Quat {
    let frame = |d: Vec3, h: Vec3| Mat3::from_cols(d, h, d.cross(h));
    Quat::from_mat3(&(frame(to_dir, to_hinge) * frame(from_dir, from_hinge).transpose())).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_bone_reaches_reachable_targets() {
        let (root, target) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(20.0, -30.0, 10.0));
        let TwoBone { mid, end, hinge } = two_bone(root, target, [30.0, 25.0], Vec3::Z);
        assert!(end.distance(target) < 1e-3);
        assert!((mid.distance(root) - 30.0).abs() < 1e-3);
        assert!((mid.distance(end) - 25.0).abs() < 1e-3);
        assert!(hinge.dot(mid - root).abs() < 1e-3 && hinge.dot(end - mid).abs() < 1e-3);
        // The middle joint bends towards the pole.
        assert!((mid - root).dot(Vec3::Z) > 0.0);
        // Out of reach: the chain points straight at the target.
        let end = two_bone(root, root + Vec3::X * 100.0, [30.0, 25.0], Vec3::Z).end;
        assert!((end - root).normalize().distance(Vec3::X) < 1e-5);
        // A NaN bone (a diverged sample) gives a NaN pose for the caller to refuse, not a panic.
        assert!(two_bone(root, target, [f32::NAN, 25.0], Vec3::Z).mid.is_nan());
    }

    #[test]
    fn fabrik_reaches_with_a_four_bone_chain_and_keeps_its_lengths() {
        // A bent leg of four bones hanging from the origin.
        let start = [
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(9.0, 6.0, 0.0),
            Vec3::new(11.0, -8.0, 0.0),
            Vec3::new(12.0, -9.0, 1.0),
        ];
        let lengths = |p: &[Vec3]| p.windows(2).map(|w| w[0].distance(w[1])).collect::<Vec<f32>>();
        for target in [Vec3::new(8.0, -10.0, 3.0), Vec3::new(15.0, -2.0, -4.0), Vec3::new(3.0, -6.0, 0.5)] {
            let mut points = start;
            fabrik(&mut points, target, 1e-4, 64);
            assert!(points[4].distance(target) < 1e-3, "{target}: ends at {}", points[4]);
            assert_eq!(points[0], Vec3::ZERO, "the root stays");
            for (got, want) in lengths(&points).iter().zip(lengths(&start)) {
                assert!((got - want).abs() < 1e-4 * want, "{target}: a bone of {want} became {got}");
            }
        }
        // Out of reach: straight at the target, lengths kept.
        let mut points = start;
        fabrik(&mut points, Vec3::new(0.0, -100.0, 0.0), 1e-4, 64);
        assert!(points.iter().all(|p| p.x.abs() < 1e-4 && p.z.abs() < 1e-4 && p.y <= 0.0), "{points:?}");
        assert!((points[4].y + lengths(&start).iter().sum::<f32>()).abs() < 1e-3);
    }

    #[test]
    fn aim_maps_one_frame_onto_the_other() {
        let (dir, hinge) = (Vec3::new(1.0, 2.0, -0.5).normalize(), Vec3::new(0.3, 0.1, 1.0));
        let hinge = (hinge - dir * hinge.dot(dir)).normalize();
        let turn = Quat::from_euler(glam::EulerRot::ZYX, 0.4, -1.1, 2.0);
        let q = aim(dir, hinge, turn * dir, turn * hinge);
        assert!(q.angle_between(turn) < 1e-3, "{q} vs {turn}");
    }
}
