//! [`Bvh`] → BVH text: tab-indented, LF line ends, numbers in the shortest form that reads back
//! to the same `f32`.

use super::Bvh;
use std::fmt::Write;

/// Writes `bvh` as BVH text.
///
/// Joints must be in file order: each parent before its children and each subtree contiguous,
/// as [`read`](super::read) returns them.
pub fn write(bvh: &Bvh) -> String {
    // About 10 bytes a value; the header is small next to the frames.
    let mut out = String::with_capacity(bvh.values.len() * 10 + bvh.joints.len() * 120 + 64);
    out.push_str("HIERARCHY\n");
    let mut open: Vec<usize> = Vec::new();
    for (index, joint) in bvh.joints.iter().enumerate() {
        close_until(&mut out, &mut open, bvh, joint.parent);
        let depth = open.len();
        let kind = if joint.parent.is_none() { "ROOT" } else { "JOINT" };
        line(&mut out, depth, format_args!("{kind} {}", joint.name));
        line(&mut out, depth, format_args!("{{"));
        offset(&mut out, depth + 1, joint.offset);
        indent(&mut out, depth + 1);
        let _ = write!(out, "CHANNELS {}", joint.channels.len());
        for channel in &joint.channels {
            out.push(' ');
            out.push_str(channel.name());
        }
        out.push('\n');
        open.push(index);
    }
    close_until(&mut out, &mut open, bvh, None);

    let frames = bvh.frames();
    let _ = write!(out, "MOTION\nFrames: {frames}\nFrame Time: {}\n", bvh.frame_time);
    for frame in 0..frames {
        let values = bvh.frame(frame);
        let mut first = true;
        for joint in &bvh.joints {
            let start = joint.first_channel;
            for &value in &values[start..start + joint.channels.len()] {
                if !first {
                    out.push(' ');
                }
                first = false;
                number(&mut out, value);
            }
        }
        out.push('\n');
    }
    out
}

/// Closes the open blocks down to `parent` (exclusive), writing End Sites as they close.
fn close_until(out: &mut String, open: &mut Vec<usize>, bvh: &Bvh, parent: Option<usize>) {
    let keep = parent.and_then(|p| open.iter().rposition(|&j| j == p)).map_or(0, |i| i + 1);
    for (depth, joint) in open.drain(keep..).enumerate().rev() {
        let depth = keep + depth;
        if let Some(end) = bvh.joints[joint].end_site {
            line(out, depth + 1, format_args!("End Site"));
            line(out, depth + 1, format_args!("{{"));
            offset(out, depth + 2, end);
            line(out, depth + 1, format_args!("}}"));
        }
        line(out, depth, format_args!("}}"));
    }
}

fn offset(out: &mut String, depth: usize, v: glam::Vec3) {
    indent(out, depth);
    out.push_str("OFFSET");
    for c in v.to_array() {
        out.push(' ');
        number(out, c);
    }
    out.push('\n');
}

fn line(out: &mut String, depth: usize, text: std::fmt::Arguments) {
    indent(out, depth);
    let _ = out.write_fmt(text);
    out.push('\n');
}

fn indent(out: &mut String, depth: usize) {
    out.extend(std::iter::repeat_n('\t', depth));
}

/// Shortest round-trip digits; exponent form only where plain decimals would get long.
fn number(out: &mut String, v: f32) {
    let magnitude = v.abs();
    let _ = if magnitude == 0.0 || (1e-5..1e16).contains(&magnitude) { write!(out, "{v}") } else { write!(out, "{v:e}") };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Channel, Joint, read};
    use glam::Vec3;
    use motif_testdata::all as shared_files;

    /// Same hierarchy and frame time; values within 1e-4 relative (in practice they are exact).
    fn assert_same(a: &Bvh, b: &Bvh, name: &str) {
        assert_eq!(a.joints, b.joints, "{name}");
        assert_eq!(
            (a.frame_time, a.channels_per_frame, a.values.len()),
            (b.frame_time, b.channels_per_frame, b.values.len()),
            "{name}"
        );
        for (i, (x, y)) in a.values.iter().zip(&b.values).enumerate() {
            assert!((x - y).abs() <= 1e-4 * x.abs().max(y.abs()), "{name}: value {i}: {x} vs {y}");
        }
    }

    #[test]
    fn every_real_file_round_trips() {
        for (name, text) in shared_files() {
            let first = read(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            let written = write(&first);
            let second = read(&written).unwrap_or_else(|e| panic!("{name} as written: {e}"));
            assert_same(&first, &second, &name);
            assert!(second.warnings.is_empty(), "{name}: {:?}", second.warnings);
            assert_eq!(first.values, second.values, "{name}: shortest digits read back exactly");
        }
    }

    fn joint(name: &str, parent: Option<usize>, channels: &[Channel], first_channel: usize, end_site: Option<Vec3>) -> Joint {
        Joint {
            name: name.into(),
            parent,
            offset: Vec3::new(1.5, -2.0, 1e-7),
            channels: channels.to_vec(),
            first_channel,
            end_site,
        }
    }

    #[test]
    fn writes_tabs_lf_original_channel_order_and_short_numbers() {
        use Channel::*;
        let bvh = Bvh {
            joints: vec![
                joint("Hips", None, &[Zposition, Xposition, Yposition, Yrotation, Zrotation, Xrotation], 0, None),
                joint("mixamorig:Leg.L", Some(0), &[Zrotation, Xrotation, Yrotation], 6, Some(Vec3::new(0.0, -3.25, 0.0))),
                joint("Chest", Some(0), &[], 9, None),
            ],
            frame_time: 0.0083333,
            channels_per_frame: 9,
            values: vec![1.0, -0.5, 0.1, 123456.79, 1e-7, -0.0, 3e20, 7.0, 8.25],
            warnings: Vec::new(),
        };
        let text = write(&bvh);
        let expected = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 1.5 -2 1e-7\n\tCHANNELS 6 Zposition Xposition Yposition Yrotation Zrotation Xrotation\n\tJOINT mixamorig:Leg.L\n\t{\n\t\tOFFSET 1.5 -2 1e-7\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -3.25 0\n\t\t}\n\t}\n\tJOINT Chest\n\t{\n\t\tOFFSET 1.5 -2 1e-7\n\t\tCHANNELS 0\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.0083333\n1 -0.5 0.1 123456.79 1e-7 -0 3e20 7 8.25\n";
        assert_eq!(text, expected);
        assert_same(&bvh, &read(&text).unwrap(), "synthetic");
    }

    #[test]
    fn writes_values_in_each_joints_own_slots() {
        // first_channel need not follow joint order (a file may list a parent's CHANNELS after a
        // child block); the writer puts every joint's values after its own CHANNELS line.
        let bvh = Bvh {
            joints: vec![joint("a", None, &[Channel::Xrotation], 1, None), joint("b", Some(0), &[Channel::Yrotation], 0, None)],
            frame_time: 0.5,
            channels_per_frame: 2,
            values: vec![10.0, 20.0],
            warnings: Vec::new(),
        };
        let back = read(&write(&bvh)).unwrap();
        assert_eq!(back.values, [20.0, 10.0]);
        assert_eq!((back.joints[0].first_channel, back.joints[1].first_channel), (0, 1));
    }

    #[test]
    fn deep_and_branching_hierarchies_close_their_blocks() {
        // Two roots, a chain of 200 joints and a sibling of the chain's first joint.
        let mut joints = vec![joint("r0", None, &[Channel::Xrotation], 0, None)];
        joints.extend((1..=200).map(|i| joint(&format!("c{i}"), Some(i - 1), &[], 1, Some(Vec3::ONE))));
        joints.push(joint("sibling", Some(0), &[], 1, None));
        joints.push(joint("r1", None, &[], 1, Some(Vec3::X)));
        let bvh = Bvh { joints, frame_time: 0.25, channels_per_frame: 1, values: vec![3.0; 4], warnings: Vec::new() };
        let text = write(&bvh);
        assert_same(&bvh, &read(&text).unwrap(), "deep");
        assert_eq!(text.matches('{').count(), text.matches('}').count());
    }
}
