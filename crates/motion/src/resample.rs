//! Changing a clip's frame rate or its number of frames by Catmull-Rom splines through the frames
//! (rotations as sign-aligned quaternions, renormalised): smooth in velocity, so upsampling a
//! 30 fps result to a 120 fps clip adds no jerk at the original frames (a straight-line blend
//! would, at every one of them).

use super::Motion;
use glam::{Quat, Vec4};

/// The highest rate a clip is resampled to: above any capture system's, low enough that a typo
/// cannot ask for gigabytes.
pub const MAX_FPS: f64 = 1000.0;

/// The most frames a resampled clip may have (over 9 hours at 30 fps).
pub const MAX_FRAMES: usize = 1 << 20;

impl Motion {
    /// The same clip at `fps` frames per second: frame k shows time k / fps, up to the clip's
    /// duration, so the motion keeps its speed. A 1-frame clip stays one frame.
    pub fn resample_fps(&self, fps: f64) -> Motion {
        assert!(fps.is_finite() && fps > 0.0, "resample_fps: frame rate must be positive, got {fps}");
        let frames = self.frames();
        if frames == 0 {
            return Motion { frame_time: 1.0 / fps, ..self.clone() };
        }
        let count = self.frames_at_fps(fps);
        let step = self.fps() / fps;
        let times: Vec<f64> = (0..count).map(|k| (k as f64 * step).min((frames - 1) as f64)).collect();
        self.sample(&times, 1.0 / fps)
    }

    /// How many frames [`Motion::resample_fps`] makes at `fps`.
    pub fn frames_at_fps(&self, fps: f64) -> usize {
        // Frame times are written rounded (0.0333333): a thousandth of a frame of slack keeps a
        // duration that is a whole number of new frames from losing the last one.
        if self.frames() == 0 { 0 } else { ((self.duration() * fps + 1e-3).floor() as usize).saturating_add(1) }
    }

    /// Why resampling to `fps` should not be tried, if it should not: a rate that is not a
    /// positive number, above [`MAX_FPS`], or an output above [`MAX_FRAMES`] frames.
    pub fn check_fps(&self, fps: f64) -> Result<(), String> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(format!("{fps} is not a positive frame rate"));
        }
        if fps > MAX_FPS {
            return Err(format!("{fps} fps is above the {MAX_FPS} fps limit"));
        }
        let frames = self.frames_at_fps(fps);
        if frames > MAX_FRAMES {
            return Err(format!("{fps} fps would make {frames} frames, above the {MAX_FRAMES}-frame limit"));
        }
        Ok(())
    }

    /// The clip stretched or squeezed to `frames` frames over the same duration (first and last
    /// frames kept), so the frame time changes and the motion keeps its speed. From a 1-frame
    /// clip every frame is that pose, at the original frame time.
    pub fn resample_frames(&self, frames: usize) -> Motion {
        let source = self.frames();
        let frame_time = if source > 1 && frames > 1 { self.duration() / (frames - 1) as f64 } else { self.frame_time };
        let scale = if frames > 1 { source.saturating_sub(1) as f64 / (frames - 1) as f64 } else { 0.0 };
        let times: Vec<f64> = (0..frames).map(|k| k as f64 * scale).collect();
        self.sample(&times, frame_time)
    }

    /// Frames at fractional source indices, each in `0..=frames-1`, played at `frame_time`
    /// (the length-changing methods build on this). Whole indices give the frames unchanged.
    pub fn sample(&self, times: &[f64], frame_time: f64) -> Motion {
        let n = self.skeleton.len();
        let last = self.frames().saturating_sub(1);
        let mut rotations = Vec::with_capacity(times.len() * n);
        let mut translations = Vec::with_capacity(times.len() * n);
        for &time in times {
            let below = (time.floor().max(0.0) as usize).min(last);
            let above = (below + 1).min(last);
            let t = (time - below as f64) as f32;
            if t == 0.0 || below == above {
                rotations.extend_from_slice(self.frame_rotations(below));
                translations.extend_from_slice(self.frame_translations(below));
                continue;
            }
            // Past either end the neighbour is extrapolated along the last step, which keeps
            // straight lines straight there too.
            let (before, after) = (below.checked_sub(1), (above < last).then_some(above + 1));
            let (r1, r2) = (self.frame_rotations(below), self.frame_rotations(above));
            let (p1, p2) = (self.frame_translations(below), self.frame_translations(above));
            for j in 0..n {
                let q1 = Vec4::from(r1[j]);
                let align = |q: Quat| if Vec4::from(q).dot(q1) < 0.0 { -Vec4::from(q) } else { Vec4::from(q) };
                let q2 = align(r2[j]);
                let q0 = before.map_or(q1 * 2.0 - q2, |f| align(self.frame_rotations(f)[j]));
                let q3 = after.map_or(q2 * 2.0 - q1, |f| align(self.frame_rotations(f)[j]));
                rotations.push(Quat::from_vec4(catmull_rom([q0, q1, q2, q3], t)).normalize());
                let p0 = before.map_or(p1[j] * 2.0 - p2[j], |f| self.frame_translations(f)[j]);
                let p3 = after.map_or(p2[j] * 2.0 - p1[j], |f| self.frame_translations(f)[j]);
                translations.push(catmull_rom([p0, p1[j], p2[j], p3], t));
            }
        }
        Motion { skeleton: self.skeleton.clone(), frame_time, rotations, translations }
    }
}

/// The uniform Catmull-Rom spline through `p[1]` (t = 0) and `p[2]` (t = 1), with `p[0]` and `p[3]`
/// setting the tangents. It passes through every frame and reproduces straight lines exactly.
fn catmull_rom<T>(p: [T; 4], t: f32) -> T
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<f32, Output = T>,
{
    let (t2, t3) = (t * t, t * t * t);
    let a = p[1] * 2.0;
    let b = (p[2] - p[0]) * t;
    let c = (p[0] * 2.0 - p[1] * 5.0 + p[2] * 4.0 - p[3]) * t2;
    let d = (p[1] * 3.0 - p[0] - p[2] * 3.0 + p[3]) * t3;
    (a + b + c + d) * 0.5
}

#[cfg(test)]
mod tests {
    use crate::Motion;
    use crate::rotation::angle_between;
    use crate::skeleton::tests::{joint, skeleton};
    use glam::{Quat, Vec3};
    use motif_bvh::Channel::*;

    /// One joint spinning about Y at 1 rad/s and moving along X at 1 unit/s.
    fn spin(frames: usize, fps: f64) -> Motion {
        let s = skeleton(vec![joint("root", None, [0.0; 3], &[Xposition, Yposition, Zposition, Yrotation])]);
        let time = |f: usize| f as f32 / fps as f32;
        Motion {
            skeleton: s,
            frame_time: 1.0 / fps,
            rotations: (0..frames).map(|f| Quat::from_rotation_y(time(f))).collect(),
            translations: (0..frames).map(|f| Vec3::new(time(f), 0.0, 0.0)).collect(),
        }
    }

    fn assert_on_path(motion: &Motion) {
        for f in 0..motion.frames() {
            let t = (f as f64 * motion.frame_time) as f32;
            assert!(angle_between(motion.rotations[f], Quat::from_rotation_y(t)) < 1e-5, "frame {f}");
            assert!((motion.translations[f].x - t).abs() < 1e-5);
        }
    }

    #[test]
    fn fps_keeps_speed_and_duration() {
        let clip = spin(121, 120.0); // exactly one second
        let down = clip.resample_fps(30.0);
        assert_eq!(down.frames(), 31);
        assert!((down.fps() - 30.0).abs() < 1e-9);
        assert_on_path(&down);
        // 120 → 30 lands on whole frames: no interpolation at all.
        assert_eq!(down.rotations[3], clip.rotations[12]);
        let odd = clip.resample_fps(47.0);
        assert_eq!(odd.frames(), 48);
        assert_on_path(&odd);
        assert_on_path(&clip.resample_fps(240.0));
    }

    #[test]
    fn rates_that_are_not_positive_or_too_high_are_refused() {
        let clip = spin(121, 120.0);
        for fps in [0.0, -30.0, f64::NAN, f64::INFINITY, 1e9] {
            assert!(clip.check_fps(fps).is_err(), "{fps}");
        }
        assert_eq!(clip.check_fps(super::MAX_FPS), Ok(()));
    }

    #[test]
    fn a_rate_that_makes_too_many_frames_is_refused() {
        // 19 day-long frame steps are 1 641 601 frames at 1 fps.
        let clip = Motion { frame_time: 86_400.0, ..spin(20, 1.0) };
        assert!(clip.check_fps(1.0).unwrap_err().contains("frame limit"));
        let huge = Motion { frame_time: 1e300, ..spin(2, 1.0) };
        assert_eq!(huge.frames_at_fps(30.0), usize::MAX);
        assert!(huge.check_fps(30.0).is_err());
    }

    #[test]
    fn frames_stretch_the_same_duration() {
        let clip = spin(31, 30.0);
        for frames in [2, 7, 31, 100] {
            let out = clip.resample_frames(frames);
            assert_eq!(out.frames(), frames);
            assert!((out.duration() - 1.0).abs() < 1e-9);
            assert_on_path(&out);
        }
        assert_eq!(clip.resample_frames(0).frames(), 0);
        assert_eq!(clip.resample_frames(1).rotations, clip.rotations[..1]);
    }

    #[test]
    fn single_frame_clip_stays_sensible() {
        let pose = spin(1, 24.0);
        let fps = pose.resample_fps(30.0);
        assert_eq!(fps.frames(), 1);
        assert!((fps.fps() - 30.0).abs() < 1e-9);
        let many = pose.resample_frames(5);
        assert_eq!(many.frames(), 5);
        assert!(many.rotations.iter().all(|q| *q == pose.rotations[0]));
        assert_eq!(many.frame_time, pose.frame_time);
    }
}
