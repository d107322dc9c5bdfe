//! The loaded clip: where it came from, the parsed file, and its summary.

use crate::player::Selection;
use motif_bvh::{self as bvh, Bvh};
use motif_motion::{Motion, contacts};

/// The synthetic clips embedded in the app (`motif demo`, `motif demo --creature …`): free to
/// redistribute, so they load without a network.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Demo {
    Dance,
    Quadruped,
    Hexapod,
}

impl Demo {
    pub const ALL: [Demo; 3] = [Demo::Dance, Demo::Quadruped, Demo::Hexapod];

    /// Its name in a share link's `clip` parameter and in download names.
    pub fn name(self) -> &'static str {
        match self {
            Demo::Dance => "demo",
            Demo::Quadruped => "quadruped",
            Demo::Hexapod => "hexapod",
        }
    }

    pub fn from_name(name: &str) -> Option<Demo> {
        Demo::ALL.into_iter().find(|d| d.name() == name)
    }

    /// What the demo menu says.
    pub fn label(self) -> &'static str {
        match self {
            Demo::Dance => "dance",
            Demo::Quadruped => "quadruped",
            Demo::Hexapod => "hexapod",
        }
    }

    pub fn text(self) -> &'static str {
        match self {
            Demo::Dance => include_str!("../../www/demo.bvh"),
            Demo::Quadruped => include_str!("../../www/quadruped.bvh"),
            Demo::Hexapod => include_str!("../../www/hexapod.bvh"),
        }
    }

    fn file(self) -> &'static str {
        match self {
            Demo::Dance => "www/demo.bvh",
            Demo::Quadruped => "www/quadruped.bvh",
            Demo::Hexapod => "www/hexapod.bvh",
        }
    }
}

/// Where the current clip came from; a share link can only name demo and URL sources.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    Demo(Demo),
    File(String),
    Url(String),
}

impl Source {
    /// What the header shows.
    pub fn describe(&self) -> String {
        match self {
            Source::Demo(demo) => format!("demo clip (synthetic, {})", demo.file()),
            Source::File(name) => format!("file {name}"),
            Source::Url(url) => format!("from {url}"),
        }
    }

    /// A file name stem for downloads.
    pub fn stem(&self) -> String {
        let name = match self {
            Source::Demo(demo) => demo.name(),
            Source::File(name) => name.as_str(),
            Source::Url(url) => url.rsplit('/').next().unwrap_or(url).split(['?', '#']).next().unwrap_or(url),
        };
        let stem = name.strip_suffix(".bvh").or_else(|| name.strip_suffix(".BVH")).unwrap_or(name);
        let clean: String =
            stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
        if clean.is_empty() { "clip".into() } else { clean }
    }

    /// The value of the share link's `clip` parameter, when there is one.
    pub fn share_value(&self) -> Option<String> {
        match self {
            Source::Demo(demo) => Some(demo.name().into()),
            Source::Url(url) => Some(url.clone()),
            Source::File(_) => None,
        }
    }
}

pub struct Clip {
    pub source: Source,
    /// The file's text as read (decoded from Latin-1 where it was not UTF-8), sent as is to the
    /// engine worker.
    pub text: String,
    pub bvh: Bvh,
    pub motion: Motion,
    /// The frames the engines train on: without a leading T-pose reference frame.
    pub performance_frames: usize,
    /// The contact joints, in skeleton order: those found from the motion, until the user clicks
    /// joints in or out (or loads a model trained on other ones).
    pub feet: Vec<usize>,
    pub found_feet: Vec<usize>,
}

impl Clip {
    /// Reads a file's bytes as the CLI does (8-bit joint names with a warning, binary data
    /// refused); the error names the source and the reader's line (and column).
    pub fn parse(source: Source, bytes: &[u8]) -> Result<Clip, String> {
        let failed = |error: bvh::ParseError| format!("{}: {}", source.describe(), motif_protocol::bvh_error(&error));
        let decoded = bvh::decode(bytes).map_err(failed)?;
        let mut bvh = bvh::read(&decoded.text).map_err(failed)?;
        bvh.warnings.splice(0..0, decoded.warning);
        let text = decoded.text.into_owned();
        let motion = Motion::from_bvh(&bvh);
        let performance_frames = motion.performance_frames();
        let feet = contacts::find_feet_in(&motion);
        Ok(Clip { source, motion, performance_frames, found_feet: feet.clone(), feet, bvh, text })
    }

    /// The clip cut to the frames of `selection`, the file's values as they are; contact joints
    /// chosen by hand stay chosen.
    pub fn trimmed(&self, selection: Selection) -> Result<Clip, String> {
        let n = self.bvh.channels_per_frame;
        let frames = self.bvh.frames();
        if selection.frames() == 0 || selection.end > frames {
            return Err(format!("cannot trim to {}: the clip has {frames} frames", selection.describe()));
        }
        let bvh = Bvh {
            joints: self.bvh.joints.clone(),
            frame_time: self.bvh.frame_time,
            channels_per_frame: n,
            values: self.bvh.values[selection.start * n..selection.end * n].to_vec(),
            warnings: Vec::new(),
        };
        let mut clip = Clip::parse(self.source.clone(), bvh::write(&bvh).as_bytes())?;
        if self.feet != self.found_feet {
            clip.feet = self.feet.clone();
        }
        Ok(clip)
    }

    pub fn toggle_foot(&mut self, joint: usize) {
        match self.feet.binary_search(&joint) {
            Ok(at) => _ = self.feet.remove(at),
            Err(at) => self.feet.insert(at, joint),
        }
    }

    /// The contact joints by name for training, where they are not those found.
    pub fn chosen_feet(&self) -> Option<Vec<String>> {
        let names = self.feet.iter().map(|&j| self.motion.skeleton.joints[j].name.clone());
        (self.feet != self.found_feet).then(|| names.collect())
    }

    /// The joints with these names, in skeleton order (a model's feet, on this clip's skeleton).
    pub fn joints_named(&self, names: &[String]) -> Vec<usize> {
        let mut joints: Vec<usize> = names.iter().filter_map(|name| self.motion.skeleton.find(name)).collect();
        joints.sort_unstable();
        joints
    }

    pub fn fps(&self) -> f64 {
        if self.bvh.frame_time > 0.0 { 1.0 / self.bvh.frame_time } else { 0.0 }
    }

    /// The `motif inspect` facts, as label/value rows.
    pub fn summary(&self) -> Vec<(&'static str, String)> {
        let b = &self.bvh;
        let positions = b.joints.iter().filter(|j| j.channels.iter().any(|c| !c.is_rotation())).count();
        vec![
            ("joints", b.joints.len().to_string()),
            ("channels", format!("{} per frame; positions on {positions} joint{}", b.channels_per_frame, plural(positions))),
            ("frames", b.frames().to_string()),
            ("frame rate", format!("{:.2} fps", self.fps())),
            ("duration", format!("{:.2} s", motif_motion::length::duration(b.frames(), b.frame_time))),
            ("root", b.joints.first().map(|j| j.name.clone()).unwrap_or_default()),
        ]
    }
}

pub fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
