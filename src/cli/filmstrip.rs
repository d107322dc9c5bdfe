//! `motif filmstrip CLIP... -o strip.svg`: each clip as a row of stick figures, one every
//! `--every` seconds, seen from the side, on one time axis and at one figure height, so a reader
//! can see at a glance whether two clips move alike or one replays the other.

use super::Failure;
use super::eval::read_motion;
use glam::Vec3;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The clips, one row each (the first is usually the original).
    #[arg(required = true)]
    pub clips: Vec<PathBuf>,
    #[arg(short, long)]
    pub output: PathBuf,
    /// Seconds between two figures of a row.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub every: f64,
}

const CELL: f64 = 56.0;
const LABEL: f64 = 150.0;

pub fn run(args: Args) -> Result<(), Failure> {
    if !(args.every.is_finite() && args.every >= 0.01) {
        return Err(Failure::flag("every", format!("{} is not a number of seconds from 0.01 up", args.every)));
    }
    let mut rows = Vec::with_capacity(args.clips.len());
    for path in &args.clips {
        let motion = read_motion(path)?;
        if motion.frames() == 0 {
            return Err(Failure(format!("{}: no frames to draw", path.display())));
        }
        let name = path.file_name().unwrap_or_default().to_string_lossy().into_owned();
        rows.push((name, motion));
    }
    let longest = rows.iter().map(|(_, m)| m.duration()).fold(0.0, f64::max);
    let cells = (longest / args.every).floor() as usize + 1;
    if cells > 2000 {
        return Err(Failure(format!("motif: --every: {cells} figures per row; use a larger step")));
    }
    let row_height = CELL * 2.0;
    let (width, total) = (LABEL + cells as f64 * CELL + 10.0, row_height * rows.len() as f64 + 24.0);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{total:.0}" viewBox="0 0 {width:.0} {total:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    for k in 0..cells {
        let x = LABEL + (k as f64 + 0.5) * CELL;
        let _ =
            writeln!(svg, r##"<text x="{x:.1}" y="14" text-anchor="middle" fill="#666">{:.2} s</text>"##, k as f64 * args.every);
    }
    for (r, (name, motion)) in rows.iter().enumerate() {
        let base = 24.0 + row_height * (r as f64 + 1.0) - 8.0;
        let _ = writeln!(svg, r##"<text x="4" y="{:.1}" fill="#000">{}</text>"##, base - row_height / 2.0, escape(name));
        let _ = writeln!(svg, r##"<line x1="{LABEL}" y1="{base:.1}" x2="{width:.1}" y2="{base:.1}" stroke="#bbb"/>"##);
        let up = motion.up_axis();
        let side = if up == 2 { 0 } else { 2 };
        let positions = motion.world_positions();
        let n = motion.skeleton.len();
        let ground = positions.iter().map(|p| p[up]).fold(f32::INFINITY, f32::min) as f64;
        // Each skeleton fills its row: clips of one skeleton share a scale, and another tool's
        // output at another scale (GANimator writes the CMU walk at 0.14×) reads beside its clip.
        let scale = CELL * 1.6 / (motion.skeleton.height() as f64).max(1e-6);
        for k in 0..cells {
            let frame = (k as f64 * args.every / motion.frame_time).round() as usize;
            if frame >= motion.frames() {
                break;
            }
            let pose = &positions[frame * n..(frame + 1) * n];
            let centre = LABEL + (k as f64 + 0.5) * CELL;
            let point = |p: Vec3| (centre + (p[side] - pose[0][side]) as f64 * scale, base - (p[up] as f64 - ground) * scale);
            let _ = write!(svg, r##"<path stroke="#1f5fa8" stroke-width="1.3" fill="none" d=""##);
            for (j, joint) in motion.skeleton.joints.iter().enumerate() {
                if let Some(parent) = joint.parent {
                    let ((x0, y0), (x1, y1)) = (point(pose[parent]), point(pose[j]));
                    let _ = write!(svg, "M{x0:.1} {y0:.1}L{x1:.1} {y1:.1}");
                }
            }
            let _ = writeln!(svg, r#""/>"#);
        }
    }
    svg.push_str("</svg>\n");
    std::fs::write(&args.output, svg).map_err(|e| Failure::io(&args.output, e))?;
    println!("{}: {} rows × {cells} figures, one every {} s", args.output.display(), rows.len(), args.every);
    Ok(())
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
