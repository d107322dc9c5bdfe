//! A [`Motion`] out to the tools people use it in: an animated glTF 2.0 binary ([`glb`]) for game
//! engines, Blender and three.js, and a CSV of world joint positions per frame ([`csv`]) for
//! analysis and teaching.
//!
//! Both carry the skeleton's [`points`]: every joint, then every BVH End Site (the tip of a leaf
//! bone, as `<joint>_end`), so a client can draw the last bone of each chain.
//!
//! BVH says nothing about units and allows any up axis; glTF wants metres and +Y up. Both exports
//! go through one [`Conversion`]: the clip's up axis ([`Motion::up_axis`]) turned to +Y, and its
//! unit guessed from the skeleton's height ([`Unit::guess`]) unless the caller names it.
//! [`Format`] names every file a result downloads as, BVH included, for the CLI and the app alike.

mod csv;
mod glb;

pub use csv::csv;
pub use glb::glb;

use glam::{Quat, Vec3};
use motif_motion::{Motion, Skeleton};

/// A file a clip can be written as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Bvh,
    Glb,
    Csv,
}

impl Format {
    pub const ALL: [Format; 3] = [Format::Bvh, Format::Glb, Format::Csv];

    /// The name the CLI takes, also the file extension.
    pub fn name(self) -> &'static str {
        match self {
            Format::Bvh => "bvh",
            Format::Glb => "glb",
            Format::Csv => "csv",
        }
    }

    /// What a menu shows.
    pub fn label(self) -> &'static str {
        match self {
            Format::Bvh => "BVH",
            Format::Glb => "glTF (.glb)",
            Format::Csv => "CSV (joint positions)",
        }
    }

    pub fn mime(self) -> &'static str {
        match self {
            Format::Bvh => "text/plain",
            Format::Glb => "model/gltf-binary",
            Format::Csv => "text/csv",
        }
    }

    /// The format a name or file extension stands for, in any case (`GLB`, `csv`).
    pub fn parse(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name().eq_ignore_ascii_case(name))
    }

    /// `motion` as this format's bytes; the BVH keeps the clip's own units and axes.
    pub fn write(self, motion: &Motion, conversion: Conversion) -> Result<Vec<u8>, String> {
        match self {
            Format::Bvh => Ok(motif_bvh::write(&motion.to_bvh()).into_bytes()),
            Format::Glb => glb(motion, conversion),
            Format::Csv => Ok(csv(motion, conversion).into_bytes()),
        }
    }
}

/// A length unit a BVH file may be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Metres,
    Decimetres,
    Centimetres,
    Millimetres,
    Inches,
}

impl Unit {
    pub const ALL: [Unit; 5] = [Unit::Metres, Unit::Decimetres, Unit::Centimetres, Unit::Millimetres, Unit::Inches];

    /// The name the CLI takes.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Metres => "m",
            Unit::Decimetres => "dm",
            Unit::Centimetres => "cm",
            Unit::Millimetres => "mm",
            Unit::Inches => "in",
        }
    }

    pub fn parse(name: &str) -> Option<Unit> {
        Unit::ALL.into_iter().find(|u| u.name() == name)
    }

    pub fn metres(self) -> f32 {
        match self {
            Unit::Metres => 1.0,
            Unit::Decimetres => 0.1,
            Unit::Centimetres => 0.01,
            Unit::Millimetres => 0.001,
            Unit::Inches => 0.0254,
        }
    }

    /// The unit that makes a figure `height` units tall closest (by ratio) to a person's 1.7 m:
    /// Rokoko writes centimetres, MakeHuman decimetres, CMU's conversions inch-like units.
    pub fn guess(height: f32) -> Unit {
        let off = |unit: &Unit| (height * unit.metres() / 1.7).ln().abs();
        Unit::ALL.into_iter().min_by(|a, b| off(a).total_cmp(&off(b))).unwrap_or(Unit::Metres)
    }
}

/// How a clip's file units and axes map to glTF's metres and +Y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    pub unit: Unit,
    /// The clip's up axis: 1 (Y) or 2 (Z), as [`Motion::up_axis`].
    pub up_axis: usize,
}

impl Conversion {
    /// The clip's own up axis and the unit guessed from its height.
    pub fn of(motion: &Motion) -> Conversion {
        Conversion { unit: Unit::guess(motion.skeleton.height()), up_axis: motion.up_axis() }
    }

    /// The turn that takes the clip's up axis to +Y (for Z up: −90° about X, so +Z → +Y, +Y → −Z).
    pub fn rotation(&self) -> Quat {
        if self.up_axis == 2 { Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2) } else { Quat::IDENTITY }
    }

    /// A world point of the clip in glTF's space.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.rotation() * p * self.unit.metres()
    }

    /// World joint positions in glTF's space, row-major `frames × joints` (Motif's FK, converted).
    pub fn world_positions(&self, motion: &Motion) -> Vec<Vec3> {
        motion.world_positions().into_iter().map(|p| self.point(p)).collect()
    }

    /// World positions of the skeleton's [`points`] in glTF's space, row-major `frames × points`.
    pub fn world_points(&self, motion: &Motion) -> Vec<Vec3> {
        let n = motion.skeleton.len();
        let (joints, ends) = (motion.world_positions(), motion.world_end_sites());
        let mut out = Vec::with_capacity(motion.frames() * points(&motion.skeleton).len());
        for frame in 0..motion.frames() {
            out.extend(joints[frame * n..(frame + 1) * n].iter().map(|&p| self.point(p)));
            out.extend(ends[frame * n..(frame + 1) * n].iter().flatten().map(|&p| self.point(p)));
        }
        out
    }
}

/// A point of the skeleton that the exports place: a joint, or the End Site of one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Point {
    Joint(usize),
    EndSite(usize),
}

/// Every joint in skeleton order, then the End Site of each joint that has one, in the same order.
pub fn points(skeleton: &Skeleton) -> Vec<Point> {
    let ends = skeleton.joints.iter().enumerate().filter(|(_, j)| j.end_site.is_some()).map(|(j, _)| Point::EndSite(j));
    (0..skeleton.len()).map(Point::Joint).chain(ends).collect()
}

impl Point {
    /// The node or column name: the joint's, or `<joint>_end` for its End Site.
    pub fn name(self, skeleton: &Skeleton) -> String {
        match self {
            Point::Joint(j) => skeleton.joints[j].name.clone(),
            Point::EndSite(j) => format!("{}_end", skeleton.joints[j].name),
        }
    }
}

#[cfg(test)]
mod tests;
