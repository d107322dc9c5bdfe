//! BVH files: a raw, lossless view of the hierarchy and the channel values.
//!
//! `read` turns text into a [`Bvh`] (`read_bytes` a file's bytes, whatever their encoding),
//! `write` turns a [`Bvh`] back into text. Nothing here knows about rotations or skeleton maths:
//! that is `motion`'s job.

mod decode;
mod error;
mod read;
mod write;

pub use decode::{Decoded, SNIFF_BYTES, decode, read_bytes, sniff};
pub use error::{ParseError, Warning};
pub use read::read;
pub use write::write;

use glam::Vec3;

/// One of the six BVH channel kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

impl Channel {
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The channel a CHANNELS entry names (exporters differ in case: `XROTATION`, `xrotation`).
    pub fn from_name(name: &str) -> Option<Channel> {
        const ALL: [Channel; 6] = [
            Channel::Xposition,
            Channel::Yposition,
            Channel::Zposition,
            Channel::Xrotation,
            Channel::Yrotation,
            Channel::Zrotation,
        ];
        ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(name))
    }

    pub fn is_rotation(self) -> bool {
        matches!(self, Channel::Xrotation | Channel::Yrotation | Channel::Zrotation)
    }

    /// 0, 1 or 2 for the X, Y or Z axis.
    pub fn axis(self) -> usize {
        match self {
            Channel::Xposition | Channel::Xrotation => 0,
            Channel::Yposition | Channel::Yrotation => 1,
            Channel::Zposition | Channel::Zrotation => 2,
        }
    }
}

/// A ROOT or JOINT entry, in file order (parents always come before their children).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub parent: Option<usize>,
    pub offset: Vec3,
    /// Channels in the order the file lists them.
    pub channels: Vec<Channel>,
    /// Index of this joint's first value within a frame.
    pub first_channel: usize,
    /// OFFSET of the `End Site` block, when the joint has one.
    pub end_site: Option<Vec3>,
}

/// The `Frame Time:` a file may declare, in seconds: 10 000 frames per second (ten times the
/// fastest capture systems) down to one frame every 10 s (slower is a slide show, not motion).
/// Outside it the clip is broken, and a time like 1e-300 s would make every length in frames
/// computed from seconds overflow.
pub const FRAME_TIME: std::ops::RangeInclusive<f64> = 1e-4..=10.0;

/// A whole BVH file.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    pub joints: Vec<Joint>,
    /// Seconds per frame, as declared by `Frame Time:` (within [`FRAME_TIME`]).
    pub frame_time: f64,
    /// Values per frame (sum of every joint's channel count).
    pub channels_per_frame: usize,
    /// Row-major: `frames × channels_per_frame`.
    pub values: Vec<f32>,
    /// Exporter quirks that were tolerated while reading (shown by the CLI and the UI).
    pub warnings: Vec<Warning>,
}

impl Bvh {
    pub fn frames(&self) -> usize {
        self.values.len().checked_div(self.channels_per_frame).unwrap_or(0)
    }

    pub fn frame(&self, index: usize) -> &[f32] {
        let n = self.channels_per_frame;
        &self.values[index * n..(index + 1) * n]
    }
}
