//! Changing a clip's frame rate or its number of frames by natural cubic splines through the
//! frames (rotations as sign-aligned quaternions, renormalised): smooth in acceleration, so
//! upsampling a 30 fps result to a 120 fps clip adds no jerk at the original frames. Catmull-Rom,
//! smooth in velocity only, made the jump's jitter 1.7× the clip's on a round trip through 30 fps;
//! this spline 0.9× (`motif convert --fps 30`, then back, then `motif eval`).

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
        let frames = self.frames();
        let last = frames.saturating_sub(1);
        // Per joint, 7 curves: the quaternion's components (each frame on the previous one's
        // side, so the curve never swings the long way round) and the translation's.
        let curves: Vec<[Spline; 7]> = (0..n)
            .map(|j| {
                let mut quats: Vec<Vec4> = (0..frames).map(|t| Vec4::from(self.rotations[t * n + j])).collect();
                for t in 1..frames {
                    if quats[t].dot(quats[t - 1]) < 0.0 {
                        quats[t] = -quats[t];
                    }
                }
                std::array::from_fn(|k| match k {
                    0..4 => Spline::through(quats.iter().map(|q| q[k]).collect()),
                    _ => Spline::through((0..frames).map(|t| self.translations[t * n + j][k - 4]).collect()),
                })
            })
            .collect();
        let mut rotations = Vec::with_capacity(times.len() * n);
        let mut translations = Vec::with_capacity(times.len() * n);
        for &time in times {
            let whole = (time.floor().max(0.0) as usize).min(last);
            if time == whole as f64 || frames < 2 {
                rotations.extend_from_slice(self.frame_rotations(whole));
                translations.extend_from_slice(self.frame_translations(whole));
                continue;
            }
            let time = time.clamp(0.0, last as f64);
            for c in &curves {
                let at = |k: usize| c[k].at(time);
                rotations.push(Quat::from_vec4(Vec4::new(at(0), at(1), at(2), at(3))).normalize());
                translations.push(glam::Vec3::new(at(4), at(5), at(6)));
            }
        }
        Motion { skeleton: self.skeleton.clone(), frame_time, rotations, translations }
    }
}

/// The natural cubic spline through values at whole times 0, 1, …: C2, so its acceleration has
/// no steps at the knots, and straight lines stay straight.
struct Spline {
    values: Vec<f32>,
    /// The second derivative at each knot (0 at both ends).
    curvature: Vec<f32>,
}

impl Spline {
    fn through(values: Vec<f32>) -> Spline {
        let n = values.len();
        let mut curvature = vec![0.0; n];
        if n >= 3 {
            // m[i-1] + 4 m[i] + m[i+1] = 6 (y[i+1] - 2 y[i] + y[i-1]), solved by the Thomas algorithm.
            let (mut upper, mut rhs) = (vec![0.0f32; n], vec![0.0f32; n]);
            for i in 1..n - 1 {
                let pivot = 4.0 - upper[i - 1];
                upper[i] = 1.0 / pivot;
                rhs[i] = (6.0 * (values[i + 1] - 2.0 * values[i] + values[i - 1]) - rhs[i - 1]) / pivot;
            }
            for i in (1..n - 1).rev() {
                curvature[i] = rhs[i] - upper[i] * curvature[i + 1];
            }
        }
        Spline { values, curvature }
    }

    /// The value at `time`, within `0..=len-1` (at least two values).
    fn at(&self, time: f64) -> f32 {
        let i = (time.floor() as usize).min(self.values.len() - 2);
        let (u, m, y) = ((time - i as f64) as f32, &self.curvature, &self.values);
        let v = 1.0 - u;
        v * y[i] + u * y[i + 1] + ((v * v * v - v) * m[i] + (u * u * u - u) * m[i + 1]) / 6.0
    }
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
    fn upsampling_a_swing_adds_no_jerk_at_its_frames() {
        // A root swinging at 1.5 Hz, captured at 30 fps and upsampled to 120 fps: the jerk of
        // the curve through the frames should be that of the swing. Catmull-Rom's acceleration
        // steps at every frame and measured 2.0× it.
        let swing = |t: f64| (3.0 * std::f64::consts::PI * t).sin() as f32;
        let coarse =
            Motion { translations: (0..31).map(|f| Vec3::new(swing(f as f64 / 30.0), 0.0, 0.0)).collect(), ..spin(31, 30.0) };
        let fine = coarse.resample_fps(120.0);
        let x: Vec<f64> = fine.translations.iter().map(|p| p.x as f64).collect();
        let jerk =
            |x: &[f64]| x.windows(4).map(|w| (w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]).abs()).sum::<f64>() / (x.len() - 3) as f64;
        let truth: Vec<f64> = (0..x.len()).map(|f| swing(f as f64 / 120.0) as f64).collect();
        let ratio = jerk(&x[12..x.len() - 12]) / jerk(&truth[12..truth.len() - 12]);
        assert!(ratio < 1.2, "jerk {ratio:.2}× the swing's");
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
