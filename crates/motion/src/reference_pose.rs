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
    use motif_bvh as bvh;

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
}
