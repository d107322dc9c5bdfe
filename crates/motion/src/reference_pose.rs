//! Exporters such as cgspeed's CMU conversions put a T-pose reference frame before the motion.
//! Training on it teaches the GAN a pose the performer never held, so the front ends drop it.

use super::Motion;
use super::rotation::angle_between;

impl Motion {
    /// Index of the first frame of the performance: 1 when frame 0 is a reference pose: the mean
    /// joint turn from frame 0 to 1 is far above any later frame's, else 0.
    pub fn performance_start(&self) -> usize {
        let frames = self.frames();
        if frames < 4 {
            return 0;
        }
        let step = |t: usize| {
            let (a, b) = (self.frame_rotations(t), self.frame_rotations(t + 1));
            a.iter().zip(b).map(|(&p, &q)| angle_between(p, q)).sum::<f32>() / a.len() as f32
        };
        let first = step(0);
        let largest_later = (1..frames - 1).map(step).fold(0.0f32, f32::max);
        // Joints turn by 0.33 rad on average out of cgspeed's T-pose; a performance at 30 fps or
        // more stays under 0.12 (measured on the shared CMU, Rokoko and FAIR clips).
        if first > 0.2 && first > 2.5 * largest_later { 1 } else { 0 }
    }

    /// The performance's frames: what the engines train on, and what output lengths are measured
    /// against ([`crate::length`]).
    pub fn performance_frames(&self) -> usize {
        self.frames() - self.performance_start()
    }

    /// The motion without a leading reference pose (see [`Motion::performance_start`]).
    pub fn without_reference_pose(&self) -> Motion {
        match self.performance_start() {
            0 => self.clone(),
            start => self.slice(start..self.frames()),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Motion;
    use crate::skeleton::tests::{joint, skeleton};
    use glam::{Quat, Vec3};
    use motif_bvh as bvh;
    use motif_bvh::Channel::*;

    /// A three-joint arm waving with bent joints; with `t_pose`, frame 0 has every joint straight.
    fn wave(frames: usize, t_pose: bool) -> Motion {
        let rot = [Zrotation, Xrotation, Yrotation];
        let s = skeleton(vec![
            joint("root", None, [0.0, 1.0, 0.0], &rot),
            joint("arm", Some(0), [0.3, 0.0, 0.0], &rot),
            joint("hand", Some(1), [0.3, 0.0, 0.0], &rot),
        ]);
        let mut rotations = Vec::new();
        for f in 0..frames {
            let swing = 0.1 * (f as f32 / 5.0).sin();
            let bent = |rest: f32| Quat::from_rotation_z(rest + swing) * Quat::from_rotation_x(0.5 * rest);
            rotations.extend(if t_pose && f == 0 { [Quat::IDENTITY; 3] } else { [bent(0.3), bent(0.6), bent(0.5)] });
        }
        let translations = (0..frames).flat_map(|_| s.joints.iter().map(|j| j.offset)).collect::<Vec<Vec3>>();
        Motion { skeleton: s, frame_time: 1.0 / 30.0, rotations, translations }
    }

    #[test]
    fn synthetic_t_pose_frame_is_dropped() {
        let clip = wave(40, true);
        assert_eq!(clip.performance_start(), 1);
        let performance = clip.without_reference_pose();
        assert_eq!(performance.frames(), 39);
        assert_eq!(performance.frame_rotations(0), clip.frame_rotations(1));
    }

    #[test]
    fn synthetic_motion_without_t_pose_is_kept() {
        let clip = wave(40, false);
        assert_eq!(clip.performance_start(), 0);
        assert_eq!(clip.without_reference_pose(), clip);
        // Too short to tell a reference frame from motion: kept whole.
        assert_eq!(wave(3, true).performance_start(), 0);
    }

    #[test]
    fn cgspeed_reference_frame_is_found_and_motion_frames_are_not() {
        let files = motif_testdata::all();
        for (name, text) in files {
            let motion = Motion::from_bvh(&bvh::read(&text).unwrap());
            let expected = usize::from(name == "cmu_01_01_fairmotion.bvh" || name == "cmu_12_01_walk_pybvh.bvh");
            assert_eq!(motion.performance_start(), expected, "{name}");
            // At 30 fps too: the reference frame stays a jump, the performance stays smooth.
            assert_eq!(motion.resample_fps(30.0).performance_start(), expected, "{name} at 30 fps");
        }
    }

    #[test]
    fn the_allowed_lengths_of_a_clip_with_a_reference_frame_leave_that_frame_out() {
        let Some(text) = motif_testdata::text("cmu_12_01_walk_pybvh.bvh") else { return };
        let motion = Motion::from_bvh(&bvh::read(&text).unwrap());
        assert_eq!(motion.performance_frames(), motion.frames() - 1);
        assert_eq!(crate::length::allowed(motion.performance_frames()), 131..=4184);
        let most = crate::length::Length { unit: crate::length::Unit::Ratio, value: 8.0 };
        assert_eq!(most.frames(motion.performance_frames(), motion.frame_time), Ok(4184));
    }
}
