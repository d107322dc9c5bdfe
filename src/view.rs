//! The viewer's geometry, free of the DOM so that native tests reach it: standing a clip up and
//! the orbit camera that frames and projects it.

use glam::{Mat4, Quat, Vec3, Vec4, camera};

/// The turn that stands a clip up in the viewer's Y-up world: Z-up clips (`Motion::up_axis` 2)
/// turn about X so that +Z becomes +Y and their front (−Y, as Z-up exporters face) becomes +Z,
/// toward the camera.
pub fn upright(up_axis: usize) -> Quat {
    if up_axis == 2 { Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2) } else { Quat::IDENTITY }
}

/// An orbit camera about `target`, Y up.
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

    /// Fits a bounding box, looking from the front and a little above.
    pub fn frame(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        let radius = ((hi - lo).length() * 0.5).max(1e-3);
        self.target = (lo + hi) * 0.5;
        self.yaw = 0.5;
        self.pitch = 0.25;
        let half_fov = (FOV_Y * 0.5).min(FOV_Y * 0.5 * aspect.max(0.1));
        self.distance = radius / half_fov.sin() * 1.05;
    }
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
    use motif_motion::Motion;

    /// A stick figure 180 units tall and 40 wide, standing along `up` (1 Y, 2 Z).
    fn figure(up: usize) -> Motion {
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

    /// Width and height in pixels of `motion`'s first frame, stood up and framed in a square view.
    fn projected_size(motion: &Motion) -> (f64, f64) {
        let turn = upright(motion.up_axis());
        let n = motion.skeleton.len();
        let points: Vec<Vec3> = motion.world_positions()[..n].iter().map(|p| turn * *p).collect();
        let (lo, hi) = points.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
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
        let motion = figure(2);
        assert_eq!(motion.up_axis(), 2);
        assert_taller_than_wide(&motion, "Z-up figure");
    }

    #[test]
    fn a_y_up_figure_is_drawn_taller_than_wide() {
        let motion = figure(1);
        assert_eq!(motion.up_axis(), 1);
        assert_taller_than_wide(&motion, "Y-up figure");
    }

    #[test]
    fn a_z_up_figure_keeps_its_head_above_its_feet() {
        let motion = figure(2);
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
