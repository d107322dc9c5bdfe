//! The viewer's geometry, free of the DOM so that native tests reach it: standing a clip up and
//! the orbit camera that frames and projects it.

use glam::{Mat4, Quat, Vec3, Vec4, camera};
use motif_motion::Motion;

/// The turn that stands a clip up in the viewer's Y-up world: Z-up clips (`Motion::up_axis` 2)
/// turn about X so that +Z becomes +Y and their front (−Y, as Z-up exporters face) becomes +Z,
/// toward the camera.
pub fn upright(up_axis: usize) -> Quat {
    if up_axis == 2 { Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2) } else { Quat::IDENTITY }
}

/// An orbit camera about `target`, Y up.
#[derive(Clone, Copy)]
pub struct Camera {
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

const FOV_Y: f32 = 0.8;

impl Camera {
    pub fn eye(&self) -> Vec3 {
        let dir = Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos());
        self.target + dir * self.distance
    }

    pub fn matrix(&self, aspect: f32) -> Mat4 {
        let near = self.distance * 0.01;
        let projection = camera::rh::proj::opengl::perspective(FOV_Y, aspect.max(0.1), near, self.distance * 100.0);
        projection * camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Fits a bounding box, looking from the front and a little above: the nearest distance at
    /// which all eight corners (so everything inside) project within [`FILL`] of the viewport.
    pub fn frame(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        self.target = (lo + hi) * 0.5;
        self.yaw = 0.5;
        self.pitch = 0.25;
        let back = (self.eye() - self.target).normalize_or(Vec3::Z);
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let tan_y = (FOV_Y * 0.5).tan() * FILL;
        let tan_x = tan_y * aspect.max(0.1);
        let size = (hi - lo).length().max(1e-3);
        let mut distance = size * 0.05;
        for corner in 0..8 {
            let pick = |bit: usize, a: f32, b: f32| if corner & bit == 0 { a } else { b };
            let q = Vec3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z)) - self.target;
            // The corner lies `distance - q·back` in front of the eye, and needs this much.
            let depth = (q.dot(right).abs() / tan_x).max(q.dot(up).abs() / tan_y).max(size * 0.05);
            distance = distance.max(q.dot(back) + depth);
        }
        self.distance = distance;
    }
}

/// Share of a viewport's half-width and half-height that a framed clip may fill.
pub const FILL: f32 = 0.9;

/// A canvas rectangle (x, y, width, height) and the tracks drawn in it.
pub type Viewport = ((f64, f64, f64, f64), Vec<usize>);

/// Viewport rectangles (x, y, width, height) of a `width × height` canvas and the tracks each
/// shows: every track in one, or one each in a row (a grid of two rows past three).
pub fn viewports(tracks: usize, overlay: bool, width: f64, height: f64) -> Vec<Viewport> {
    if overlay || tracks <= 1 {
        return vec![((0.0, 0.0, width, height), (0..tracks).collect())];
    }
    let columns = if tracks <= 3 { tracks } else { tracks.div_ceil(2) };
    let rows = tracks.div_ceil(columns);
    let (w, h) = (width / columns as f64, height / rows as f64);
    (0..tracks).map(|i| (((i % columns) as f64 * w, (i / columns) as f64 * h, w, h), vec![i])).collect()
}

/// What the viewer draws of `motion`: the parent of each point, and per frame every joint's world
/// position plus each end site as an extra leaf (so hands, feet and the head have their last
/// bone), turned so the clip's up axis is the viewer's Y. Points past the joints are end sites.
pub fn figure(motion: &Motion) -> (Vec<Option<usize>>, Vec<Vec3>) {
    let joints = &motion.skeleton.joints;
    let turn = upright(motion.up_axis());
    let (rotations, positions) = motion.world_transforms();
    let ends: Vec<usize> = (0..joints.len()).filter(|&j| joints[j].end_site.is_some()).collect();
    let mut parents: Vec<Option<usize>> = joints.iter().map(|j| j.parent).collect();
    parents.extend(ends.iter().map(|&j| Some(j)));
    let mut points = Vec::with_capacity(motion.frames() * parents.len());
    for frame in 0..motion.frames() {
        let at = frame * joints.len();
        points.extend(positions[at..at + joints.len()].iter().map(|p| turn * *p));
        points.extend(
            ends.iter().map(|&j| turn * (positions[at + j] + rotations[at + j] * joints[j].end_site.unwrap_or_default())),
        );
    }
    (parents, points)
}

/// The box around `points`.
pub fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Where the root of each frame of `points` (`per_frame` points a frame, the root first) stands on
/// the floor: its position with the height dropped.
pub fn ground_path(points: &[Vec3], per_frame: usize) -> impl Iterator<Item = Vec3> + '_ {
    points.chunks_exact(per_frame.max(1)).map(|pose| Vec3::new(pose[0].x, 0.0, pose[0].z))
}

/// The box around every frame of `points` as seen from its root's place on the floor: what a
/// camera that follows the root must fit (a walk's path left out, its poses all in).
pub fn bounds_around_root(points: &[Vec3], per_frame: usize) -> (Vec3, Vec3) {
    let n = per_frame.max(1);
    let relative =
        points.chunks_exact(n).zip(ground_path(points, n)).flat_map(|(pose, root)| pose.iter().map(move |p| *p - root));
    relative.fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(p), hi.max(p)))
}

/// A viewport (x, y, width, height in pixels, y down) and its camera transform.
pub struct View {
    pub matrix: Mat4,
    pub x0: f64,
    pub y0: f64,
    pub w: f64,
    pub h: f64,
}

impl View {
    /// Where `p` lands in the viewport, or `None` behind the camera.
    pub fn project(&self, p: Vec3) -> Option<(f64, f64)> {
        let clip = self.matrix * Vec4::new(p.x, p.y, p.z, 1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let (x, y) = (clip.x / clip.w, clip.y / clip.w);
        Some((self.x0 + (x as f64 + 1.0) * 0.5 * self.w, self.y0 + (1.0 - y as f64) * 0.5 * self.h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stick figure 180 units tall and 40 wide, standing along `up` (1 Y, 2 Z).
    fn stick_figure(up: usize) -> Motion {
        let along = |x: f32, height: f32| if up == 2 { format!("{x} 0 {height}") } else { format!("{x} {height} 0") };
        let text = format!(
            "HIERARCHY\nROOT Hips\n{{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n  JOINT Head\n  {{\n    OFFSET {}\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {{\n      OFFSET {}\n    }}\n  }}\n  JOINT LeftFoot\n  {{\n    OFFSET {}\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {{\n      OFFSET {}\n    }}\n  }}\n  JOINT RightFoot\n  {{\n    OFFSET {}\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {{\n      OFFSET {}\n    }}\n  }}\n}}\nMOTION\nFrames: 1\nFrame Time: 0.04\n{}\n",
            along(0.0, 80.0),
            along(0.0, 10.0),
            along(20.0, -90.0),
            along(0.0, -0.1),
            along(-20.0, -90.0),
            along(0.0, -0.1),
            ["0"; 15].join(" ")
        );
        Motion::from_bvh(&motif_bvh::read(&text).unwrap())
    }

    /// The smallest margin, as a share of the viewport's width or height, between any point of
    /// any frame of `motion` and its viewport's edge, with `tracks` tracks laid out in a 900 × 560
    /// canvas (side by side, or a grid past three) framed on `motion`.
    fn smallest_margin(motion: &Motion, tracks: usize) -> f64 {
        let (_, points) = figure(motion);
        let (lo, hi) = bounds(&points);
        let mut margin = f64::MAX;
        for ((x0, y0, w, h), _) in viewports(tracks, false, 900.0, 560.0) {
            let mut camera = Camera { target: Vec3::ZERO, yaw: 0.0, pitch: 0.0, distance: 1.0 };
            camera.frame(lo, hi, (w / h) as f32);
            let view = View { matrix: camera.matrix((w / h) as f32), x0, y0, w, h };
            for p in &points {
                let (x, y) = view.project(*p).expect("in front of the camera");
                margin = margin.min((x - x0).min(x0 + w - x) / w).min((y - y0).min(y0 + h - y) / h);
            }
        }
        margin
    }

    #[test]
    fn every_clip_fits_its_viewport_in_every_layout() {
        let mut clips = vec![
            ("demo".to_string(), include_str!("../www/demo.bvh").to_string()),
            ("quadruped".into(), include_str!("../www/quadruped.bvh").into()),
            ("hexapod".into(), include_str!("../www/hexapod.bvh").into()),
        ];
        clips.extend(motif_testdata::all());
        for (name, text) in clips {
            let motion = Motion::from_bvh(&motif_bvh::read(&text).unwrap());
            // One clip, a result beside it, and the comparison's grid of five.
            let margins = [1, 2, 5].map(|tracks| smallest_margin(&motion, tracks));
            eprintln!(
                "{name}: smallest margin {:.3} alone, {:.3} side by side, {:.3} in a grid of five",
                margins[0], margins[1], margins[2]
            );
            // `FILL` leaves (1 - FILL) / 2 of each side free; the rest is the box's corners reaching further.
            assert!(margins.iter().all(|&m| m >= (1.0 - FILL as f64) / 2.0 - 1e-3), "{name}: {margins:?}");
        }
    }

    /// A camera following the root, framed on the box around it: every frame of the demo clips
    /// stays inside the viewport, with the root's place on the floor at its centre line.
    #[test]
    fn a_followed_clip_stays_inside_its_viewport_with_the_root_centred() {
        let clips = [
            ("demo", include_str!("../www/demo.bvh")),
            ("quadruped", include_str!("../www/quadruped.bvh")),
            ("hexapod", include_str!("../www/hexapod.bvh")),
        ];
        for (name, text) in clips {
            let motion = Motion::from_bvh(&motif_bvh::read(text).unwrap());
            let (parents, points) = figure(&motion);
            let n = parents.len();
            let (lo, hi) = bounds_around_root(&points, n);
            let (whole_lo, whole_hi) = bounds(&points);
            let (w, h) = (900.0, 560.0);
            let mut camera = Camera { target: Vec3::ZERO, yaw: 0.0, pitch: 0.0, distance: 1.0 };
            camera.frame(lo, hi, (w / h) as f32);
            let (mut margin, mut off_centre) = (f64::MAX, 0f64);
            for (pose, root) in points.chunks_exact(n).zip(ground_path(&points, n)) {
                let followed = Camera { target: camera.target + root, ..camera };
                let view = View { matrix: followed.matrix((w / h) as f32), x0: 0.0, y0: 0.0, w, h };
                for p in pose {
                    let (x, y) = view.project(*p).expect("in front of the camera");
                    margin = margin.min(x.min(w - x) / w).min(y.min(h - y) / h);
                }
                let (x, _) = view.project(root + Vec3::new(0.0, camera.target.y, 0.0)).unwrap();
                off_centre = off_centre.max((x - w / 2.0).abs() / w);
            }
            let travel = (whole_hi - whole_lo).length() / (hi - lo).length();
            eprintln!(
                "{name}: followed, smallest margin {margin:.3}, root at most {off_centre:.3} of the width off centre; whole box / followed box {travel:.2}"
            );
            assert!(margin >= (1.0 - FILL as f64) / 2.0 - 1e-3, "{name}: margin {margin}");
            assert!(off_centre < 0.2, "{name}: the root strays {off_centre} of the width from the centre");
        }
    }

    /// Width and height in pixels of `motion`'s first frame, stood up and framed in a square view.
    fn projected_size(motion: &Motion) -> (f64, f64) {
        let turn = upright(motion.up_axis());
        let n = motion.skeleton.len();
        let points: Vec<Vec3> = motion.world_positions()[..n].iter().map(|p| turn * *p).collect();
        let (lo, hi) = bounds(&points);
        let mut camera = Camera { target: Vec3::ZERO, yaw: 0.0, pitch: 0.0, distance: 1.0 };
        camera.frame(lo, hi, 1.0);
        let view = View { matrix: camera.matrix(1.0), x0: 0.0, y0: 0.0, w: 400.0, h: 400.0 };
        let pixels: Vec<(f64, f64)> = points.iter().map(|p| view.project(*p).expect("in front of the camera")).collect();
        let span = |f: fn(&(f64, f64)) -> f64| {
            let values = pixels.iter().map(f);
            values.clone().fold(f64::MIN, f64::max) - values.fold(f64::MAX, f64::min)
        };
        (span(|p| p.0), span(|p| p.1))
    }

    fn assert_taller_than_wide(motion: &Motion, what: &str) {
        let (width, height) = projected_size(motion);
        assert!(height > width, "{what}: {width} × {height} px");
    }

    #[test]
    fn a_z_up_figure_is_drawn_taller_than_wide() {
        let motion = stick_figure(2);
        assert_eq!(motion.up_axis(), 2);
        assert_taller_than_wide(&motion, "Z-up figure");
    }

    #[test]
    fn a_y_up_figure_is_drawn_taller_than_wide() {
        let motion = stick_figure(1);
        assert_eq!(motion.up_axis(), 1);
        assert_taller_than_wide(&motion, "Y-up figure");
    }

    #[test]
    fn a_z_up_figure_keeps_its_head_above_its_feet() {
        let motion = stick_figure(2);
        let turn = upright(motion.up_axis());
        let p = motion.world_positions();
        assert!((turn * p[1]).y > (turn * p[2]).y + 100.0);
    }

    #[test]
    fn the_shared_z_up_clips_are_drawn_taller_than_wide() {
        for name in ["pybvh_bvh_example_mixed_orders.bvh", "fair1_jumping.bvh", "makehuman_face-poseunits.bvh"] {
            let Some(text) = motif_testdata::text(name) else { continue };
            let motion = Motion::from_bvh(&motif_bvh::read(&text).unwrap());
            assert_eq!(motion.up_axis(), 2, "{name}");
            assert_taller_than_wide(&motion, name);
        }
    }
}
