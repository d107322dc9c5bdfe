//! `motif inspect` and `motif convert`.

use super::{Failure, read_bvh};
use motif_bvh::Channel;
use motif_motion::Motion;
use motif_motion::contacts::{find_feet_in, legs_of};
use motif_motion::features::{FeatureOptions, static_joints};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    pub file: PathBuf,
}

#[derive(clap::Args)]
pub struct ConvertArgs {
    pub input: PathBuf,
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output frame rate (default: the input's).
    #[arg(long, allow_negative_numbers = true)]
    pub fps: Option<f64>,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let bvh = read_bvh(&args.file)?;
    let motion = Motion::from_bvh(&bvh);
    let skeleton = &motion.skeleton;
    let names = |joints: &mut dyn Iterator<Item = usize>| {
        let list: Vec<&str> = joints.map(|j| skeleton.joints[j].name.as_str()).collect();
        if list.is_empty() { "none".to_string() } else { list.join(", ") }
    };
    let end_sites = skeleton.joints.iter().filter(|j| j.end_site.is_some()).count();
    println!("file:       {}", args.file.display());
    println!("joints:     {} (+{end_sites} end sites), root {}", skeleton.len(), skeleton.joints[0].name);
    println!("channels:   {} per frame ({})", bvh.channels_per_frame, channel_layout(&bvh));
    println!("frames:     {}", motion.frames());
    println!("fps:        {:.3} (frame time {})", motion.fps(), bvh.frame_time);
    println!("duration:   {:.3} s", motion.duration());
    println!("height:     {:.3} units", skeleton.height());
    let feet = find_feet_in(&motion);
    let legs = legs_of(skeleton, &feet).len();
    let plural = if legs == 1 { "" } else { "s" };
    println!("feet:       {} ({legs} leg{plural})", names(&mut feet.into_iter()));
    let statics = static_joints(&motion, FeatureOptions::default().static_epsilon);
    let count = statics.iter().filter(|&&s| s).count();
    println!("static:     {count} joints: {}", names(&mut (0..statics.len()).filter(|&j| statics[j])));
    if motion.performance_start() > 0 {
        println!("reference:  frame 0 is a T-pose reference frame; engines start at frame 1");
    }
    println!("warnings:   {}", bvh.warnings.len());
    for warning in &bvh.warnings {
        println!("  line {}: {}", warning.line, warning.message);
    }
    Ok(())
}

/// Counts of each distinct channel list, e.g. `30× ZYX, 1× XYZ+ZYX`.
fn channel_layout(bvh: &motif_bvh::Bvh) -> String {
    let axes = |channels: &[Channel], rotation: bool| -> String {
        channels.iter().filter(|c| c.is_rotation() == rotation).map(|c| ["X", "Y", "Z"][c.axis()]).collect()
    };
    let mut groups: Vec<(String, usize)> = Vec::new();
    for joint in &bvh.joints {
        let positions = axes(&joint.channels, false);
        let rotations = axes(&joint.channels, true);
        let key = if positions.is_empty() { format!("rot {rotations}") } else { format!("pos {positions} rot {rotations}") };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, n)) => *n += 1,
            None => groups.push((key, 1)),
        }
    }
    groups.iter().map(|(key, n)| format!("{n}× {key}")).collect::<Vec<_>>().join(", ")
}

pub fn convert(args: ConvertArgs) -> Result<(), Failure> {
    let bvh = read_bvh(&args.input)?;
    let output = match args.fps {
        None => bvh,
        Some(fps) => {
            let motion = Motion::from_bvh(&bvh);
            motion.check_fps(fps).map_err(|why| Failure::flag("fps", why))?;
            motion.resample_fps(fps).to_bvh()
        }
    };
    std::fs::write(&args.output, motif_bvh::write(&output)).map_err(|e| Failure::io(&args.output, e))
}
