//! World joint positions per frame as CSV, in glTF's space (metres, +Y up) so clips compare
//! whatever their files' units: `frame,time,<joint>_x,<joint>_y,<joint>_z,…`, then the End Sites'
//! as `<joint>_end_x,…` (the skeleton's [`points`](crate::points)).

use crate::{Conversion, points};
use motif_motion::Motion;
use std::fmt::Write;

/// One header line, then one line per frame; times in seconds, positions in metres (6 decimals:
/// micrometres, below any capture's noise).
pub fn csv(motion: &Motion, conversion: Conversion) -> String {
    let mut out = String::from("frame,time");
    let points = points(&motion.skeleton);
    for point in &points {
        let name = point.name(&motion.skeleton);
        for axis in ["x", "y", "z"] {
            out.push(',');
            out.push_str(&field(&format!("{name}_{axis}")));
        }
    }
    out.push('\n');
    let positions = conversion.world_points(motion);
    let n = points.len();
    for frame in 0..motion.frames() {
        let _ = write!(out, "{frame},{:.6}", frame as f64 * motion.frame_time);
        for p in &positions[frame * n..(frame + 1) * n] {
            let _ = write!(out, ",{:.6},{:.6},{:.6}", p.x, p.y, p.z);
        }
        out.push('\n');
    }
    out
}

/// A header field, quoted (RFC 4180) where a joint name holds a comma or a quote.
fn field(text: &str) -> String {
    if text.contains([',', '"']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}
