//! A [`Motion`] out to the tools people use it in: an animated glTF 2.0 binary ([`glb`]) for game
//! engines, Blender and three.js, and a CSV of world joint positions per frame ([`csv`]) for
//! analysis and teaching.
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
use motif_motion::Motion;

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
}

#[cfg(test)]
mod tests;
