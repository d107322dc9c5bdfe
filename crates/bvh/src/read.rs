//! BVH text → [`Bvh`].
//!
//! The header is read token by token with an explicit stack of open joints (no recursion, so
//! deep nesting cannot overflow the stack); the frames are read by one byte loop that slices
//! numbers out of the text and hands them to std's float parser. Nothing is allocated per token.

use super::{Bvh, Channel, Joint, ParseError, Warning};
use glam::Vec3;

pub fn read(text: &str) -> Result<Bvh, ParseError> {
    // Some Windows exporters start the file with a UTF-8 byte order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut cursor = Cursor { text, pos: 0, line: 1, line_start: 0 };
    let (joints, channels_per_frame) = hierarchy(&mut cursor)?;
    let (frame_time, declared, frames_line) = motion_header(&mut cursor)?;
    let mut bvh = Bvh { joints, frame_time, channels_per_frame, values: Vec::new(), warnings: Vec::new() };
    frames(&mut cursor, &mut bvh, declared)?;
    let present = bvh.frames() as u64;
    if present != declared {
        let message = format!("Frames: says {declared}, but {present} complete data lines follow; using {present}");
        bvh.warnings.push(Warning { line: frames_line, message });
    }
    Ok(bvh)
}

/// A joint whose `{` has been read and whose `}` has not.
struct Open {
    joint: usize,
    line: usize,
    has_offset: bool,
    has_channels: bool,
}

fn hierarchy(c: &mut Cursor) -> Result<(Vec<Joint>, usize), ParseError> {
    c.keyword("HIERARCHY")?;
    let mut joints: Vec<Joint> = Vec::new();
    let mut open: Vec<Open> = Vec::new();
    let mut channels = 0;
    loop {
        let Some(token) = c.token() else {
            return Err(match open.last() {
                Some(o) => c.eof(&format!("missing '}}' for joint '{}' (opened on line {})", joints[o.joint].name, o.line)),
                None => c.eof("expected MOTION"),
            });
        };
        let word = token.text;
        let Some(top) = open.last_mut() else {
            if is(word, "ROOT") {
                open.push(start_joint(c, &mut joints, None, channels)?);
            } else if is(word, "MOTION") && !joints.is_empty() {
                return Ok((joints, channels));
            } else {
                let expected = if joints.is_empty() { "ROOT" } else { "ROOT or MOTION" };
                return Err(c.unexpected(&token, expected));
            }
            continue;
        };
        let joint = &mut joints[top.joint];
        if is(word, "JOINT") {
            let parent = Some(top.joint);
            open.push(start_joint(c, &mut joints, parent, channels)?);
        } else if is(word, "OFFSET") && !top.has_offset {
            top.has_offset = true;
            joint.offset = c.vec3("OFFSET")?;
        } else if is(word, "CHANNELS") && !top.has_channels {
            top.has_channels = true;
            joint.first_channel = channels;
            joint.channels = c.channel_list()?;
            channels += joint.channels.len();
        } else if is(word, "End") && joint.end_site.is_none() {
            joint.end_site = Some(c.end_site()?);
        } else if word == "}" {
            if !top.has_offset {
                return Err(c.error_at_line(top.line, format!("joint '{}' has no OFFSET", joint.name)));
            }
            open.pop();
        } else if is(word, "MOTION") {
            let message = format!("missing '}}' for joint '{}' (opened on line {}) before MOTION", joint.name, top.line);
            return Err(c.error(&token, message));
        } else {
            let repeated = ["OFFSET", "CHANNELS", "End"].iter().any(|k| is(word, k));
            let message = if repeated {
                format!("{} given twice for joint '{}'", if is(word, "End") { "End Site" } else { word }, joint.name)
            } else {
                format!(
                    "unexpected {} in joint '{}' (expected OFFSET, CHANNELS, JOINT, End Site or '}}')",
                    quote(word),
                    joint.name
                )
            };
            return Err(c.error(&token, message));
        }
    }
}

/// Reads `NAME {` after ROOT or JOINT and adds the joint.
fn start_joint(c: &mut Cursor, joints: &mut Vec<Joint>, parent: Option<usize>, channels: usize) -> Result<Open, ParseError> {
    let line = c.line;
    let rest = c.rest_of_line();
    // Names run to the end of the line (a few exporters use spaces); some put the `{` there too.
    let (name, brace) = match rest.strip_suffix('{') {
        Some(name) => (name.trim_end_matches(|c: char| c.is_ascii_whitespace()), true),
        None => (rest, false),
    };
    if name.is_empty() {
        return Err(
            c.error_at_line(line, format!("expected a joint name after {}", if parent.is_some() { "JOINT" } else { "ROOT" }))
        );
    }
    if name.contains(['{', '}']) {
        return Err(c.error_at_line(line, format!("joint name {} contains a brace", quote(name))));
    }
    if !brace {
        c.keyword("{")?;
    }
    joints.push(Joint {
        name: name.to_string(),
        parent,
        offset: Vec3::ZERO,
        channels: Vec::new(),
        first_channel: channels,
        end_site: None,
    });
    Ok(Open { joint: joints.len() - 1, line, has_offset: false, has_channels: false })
}

/// Reads `Frames: N`, `Frame Time: T` and the end of that line.
fn motion_header(c: &mut Cursor) -> Result<(f64, u64, usize), ParseError> {
    let frames_line = c.line_after_space();
    let token = c.labelled("Frames:")?;
    let declared = token
        .text
        .parse::<u64>()
        .map_err(|_| c.error(&token, format!("Frames: expects a whole number, found {}", quote(token.text))))?;
    c.keyword("Frame")?;
    let token = c.labelled("Time:")?;
    let frame_time = match token.text.parse::<f64>() {
        Ok(t) if crate::FRAME_TIME.contains(&t) => t,
        Ok(t) if t.is_finite() && t > 0.0 => {
            let (least, most) = (crate::FRAME_TIME.start(), crate::FRAME_TIME.end());
            return Err(c.error(
                &token,
                format!(
                    "Frame Time: {} is outside {least} s to {most} s ({} to {} frames per second)",
                    quote(token.text),
                    1.0 / least,
                    1.0 / most
                ),
            ));
        }
        _ => {
            return Err(c.error(&token, format!("Frame Time: expects a positive number of seconds, found {}", quote(token.text))));
        }
    };
    let rest = c.rest_of_line();
    if !rest.is_empty() {
        return Err(c.error_at_line(token.line, format!("unexpected {} after Frame Time", quote(rest))));
    }
    Ok((frame_time, declared, frames_line))
}

/// Reads every data line after the header into `bvh.values`.
fn frames(c: &mut Cursor, bvh: &mut Bvh, declared: u64) -> Result<(), ParseError> {
    let text = c.text;
    let bytes = text.as_bytes();
    let expected = bvh.channels_per_frame;
    // A value takes at least two bytes (digit and separator): a header that claims 10^9 frames
    // cannot make us reserve more than the text could hold.
    let declared = usize::try_from(declared).unwrap_or(usize::MAX).saturating_mul(expected);
    bvh.values.reserve(declared.min((bytes.len() - c.pos) / 2 + 1));
    let mut pos = c.pos;
    let mut line = c.line;
    loop {
        let line_start = pos;
        let first_value = bvh.values.len();
        let mut count = 0;
        loop {
            while pos < bytes.len() && bytes[pos] != b'\n' && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if pos == bytes.len() || bytes[pos] == b'\n' {
                break;
            }
            let start = pos;
            while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            // Splitting at ASCII bytes always lands on char boundaries.
            let token = &text[start..pos];
            match token.parse::<f32>() {
                Ok(v) if v.is_finite() => bvh.values.push(v),
                // A file cut inside its last number ("1.2e") is a truncated last line, not an error.
                Err(_) if count < expected && is_number_prefix(token) && only_space(&bytes[pos..]) => {
                    truncated(bvh, first_value, line, expected);
                    return Ok(());
                }
                parsed => {
                    let what = if parsed.is_ok() { "is not a finite number" } else { "is not a number" };
                    let message = format!("value {} of the frame, {}, {what}", count + 1, quote(token));
                    let column = text[line_start..start].chars().count() + 1;
                    return Err(ParseError { line, column: Some(column), message });
                }
            }
            count += 1;
        }
        if count != 0 && count != expected {
            if count < expected && only_space(&bytes[pos..]) {
                truncated(bvh, first_value, line, expected);
            } else {
                return Err(ParseError { line, column: None, message: format!("expected {expected} values, found {count}") });
            }
        }
        if pos == bytes.len() {
            return Ok(());
        }
        pos += 1;
        line += 1;
    }
}

/// Drops the values of a last line that the file ends in the middle of.
fn truncated(bvh: &mut Bvh, first_value: usize, line: usize, expected: usize) {
    let found = bvh.values.len() - first_value;
    bvh.values.truncate(first_value);
    let message = format!("the last data line is cut short ({found} of {expected} values); it was dropped");
    bvh.warnings.push(Warning { line, message });
}

fn only_space(bytes: &[u8]) -> bool {
    bytes.iter().all(u8::is_ascii_whitespace)
}

fn is_number_prefix(token: &str) -> bool {
    token.bytes().all(|b| b.is_ascii_digit() || b"+-.eE".contains(&b))
}

fn is(word: &str, keyword: &str) -> bool {
    word.eq_ignore_ascii_case(keyword)
}

/// A token for a message: quoted, and shortened so that a huge garbage token stays readable.
fn quote(token: &str) -> String {
    match token.char_indices().nth(40) {
        Some((end, _)) => format!("'{}…'", &token[..end]),
        None => format!("'{token}'"),
    }
}

struct Token<'a> {
    text: &'a str,
    line: usize,
    /// Byte offsets of the token and of its line, for the column of an error.
    pos: usize,
    line_start: usize,
}

/// The header tokenizer: whitespace-separated words, with `{` and `}` always words of their own.
struct Cursor<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    line_start: usize,
}

impl<'a> Cursor<'a> {
    fn skip_space(&mut self) {
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len() && bytes[self.pos].is_ascii_whitespace() {
            if bytes[self.pos] == b'\n' {
                self.line += 1;
                self.line_start = self.pos + 1;
            }
            self.pos += 1;
        }
    }

    fn line_after_space(&mut self) -> usize {
        self.skip_space();
        self.line
    }

    fn token(&mut self) -> Option<Token<'a>> {
        self.skip_space();
        let bytes = self.text.as_bytes();
        let start = self.pos;
        if start == bytes.len() {
            return None;
        }
        if matches!(bytes[start], b'{' | b'}') {
            self.pos += 1;
        } else {
            while self.pos < bytes.len() && !bytes[self.pos].is_ascii_whitespace() && !matches!(bytes[self.pos], b'{' | b'}') {
                self.pos += 1;
            }
        }
        Some(Token { text: &self.text[start..self.pos], line: self.line, pos: start, line_start: self.line_start })
    }

    /// The rest of the current line without surrounding whitespace; the cursor moves past it
    /// (but not past its line break, so line numbers stay right).
    fn rest_of_line(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        rest[..end].trim_matches(|c: char| c.is_ascii_whitespace())
    }

    fn expect(&mut self, what: &str) -> Result<Token<'a>, ParseError> {
        self.token().ok_or_else(|| self.eof(&format!("expected {what}")))
    }

    fn keyword(&mut self, keyword: &str) -> Result<(), ParseError> {
        let token = self.expect(&format!("'{keyword}'"))?;
        if is(token.text, keyword) { Ok(()) } else { Err(self.unexpected(&token, &format!("'{keyword}'"))) }
    }

    /// The value after a label such as `Frames:`, also when written without a space (`Frames:60`).
    fn labelled(&mut self, label: &str) -> Result<Token<'a>, ParseError> {
        let token = self.expect(&format!("'{label}'"))?;
        let split = token.text.get(..label.len()).filter(|head| is(head, label)).map(|_| label.len());
        match split {
            Some(n) if n == token.text.len() => self.expect(&format!("a value after '{label}'")),
            Some(n) => Ok(Token { text: &token.text[n..], pos: token.pos + n, ..token }),
            None => Err(self.unexpected(&token, &format!("'{label}'"))),
        }
    }

    fn number(&mut self, what: &str) -> Result<f32, ParseError> {
        let token = self.expect(&format!("a number for {what}"))?;
        match token.text.parse::<f32>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.error(&token, format!("{} in {what} is not a finite number", quote(token.text)))),
            Err(_) => Err(self.error(&token, format!("expected a number for {what}, found {}", quote(token.text)))),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<Vec3, ParseError> {
        Ok(Vec3::new(self.number(what)?, self.number(what)?, self.number(what)?))
    }

    /// `N name…` after CHANNELS.
    fn channel_list(&mut self) -> Result<Vec<Channel>, ParseError> {
        let token = self.expect("a channel count after CHANNELS")?;
        let count = match token.text.parse::<usize>() {
            Ok(n) if n <= 6 => n,
            _ => {
                return Err(self
                    .error(&token, format!("expected a channel count from 0 to 6 after CHANNELS, found {}", quote(token.text))));
            }
        };
        let mut channels = Vec::with_capacity(count);
        for _ in 0..count {
            let token = self.expect("a channel name")?;
            let Some(channel) = Channel::from_name(token.text) else {
                let message = format!(
                    "unknown channel name {} (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)",
                    quote(token.text)
                );
                return Err(self.error(&token, message));
            };
            if channels.contains(&channel) {
                return Err(self.error(&token, format!("channel {} is listed twice", channel.name())));
            }
            channels.push(channel);
        }
        Ok(channels)
    }

    /// `Site { OFFSET x y z }` after `End`.
    fn end_site(&mut self) -> Result<Vec3, ParseError> {
        self.keyword("Site")?;
        self.keyword("{")?;
        self.keyword("OFFSET")?;
        let offset = self.vec3("End Site OFFSET")?;
        self.keyword("}")?;
        Ok(offset)
    }

    fn error(&self, token: &Token, message: String) -> ParseError {
        let column = self.text[token.line_start..token.pos].chars().count() + 1;
        ParseError { line: token.line, column: Some(column), message }
    }

    fn unexpected(&self, token: &Token, expected: &str) -> ParseError {
        self.error(token, format!("unexpected {} (expected {expected})", quote(token.text)))
    }

    fn error_at_line(&self, line: usize, message: String) -> ParseError {
        ParseError { line, column: None, message }
    }

    /// Reported on the last line that has any text, where the reader would look for the cut.
    fn eof(&self, what: &str) -> ParseError {
        let text = self.text.trim_end();
        let line = 1 + text.bytes().filter(|&b| b == b'\n').count();
        ParseError { line, column: None, message: format!("unexpected end of file: {what}") }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_testdata::all as shared_files;

    /// A two-joint file exercising most quirks: positions on a child joint, CHANNELS in an odd
    /// order, scientific notation, a name with `: . - #`, `.0083333`, tabs and spaces.
    const SAMPLE: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 94 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n  JOINT mixamorig:Spine.001-#1\n\t{\n\t\tOFFSET 1.2e-05 -5.35E-015 3\n \t\tCHANNELS 3 Yrotation Xposition Zrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: .0083333\n1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 1e-3\n";

    fn error(text: &str) -> ParseError {
        read(text).expect_err("this input must not parse")
    }

    fn messages(bvh: &Bvh) -> Vec<(usize, String)> {
        bvh.warnings.iter().map(|w| (w.line, w.message.clone())).collect()
    }

    #[test]
    fn reads_every_real_file_with_the_documented_counts() {
        // From ../shared/bvh/SOURCES.md: joints, End Sites, channels per frame, frames, frame time.
        let expected = [
            ("cmu_01_01_fairmotion.bvh", 31, 7, 96, 2752, 0.0083333),
            ("cmu_12_01_walk_pybvh.bvh", 31, 7, 96, 524, 0.0083333),
            ("cmu_131_03_3dsmax_friendly.bvh", 31, 7, 96, 1102, 0.0083333),
            ("fair1_jumping.bvh", 27, 7, 84, 654, 0.008342),
            ("makehuman_benchmark_pose.bvh", 163, 49, 891, 1, 0.041667),
            ("makehuman_face-poseunits.bvh", 163, 49, 492, 60, 0.041667),
            ("pybvh_bvh_example_mixed_orders.bvh", 24, 5, 75, 75, 0.033333),
            ("rokoko_jesse_dance.bvh", 60, 13, 183, 1007, 0.010000),
        ];
        let files = shared_files();
        if files.is_empty() {
            return;
        }
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, expected.iter().map(|e| e.0).collect::<Vec<_>>());
        for ((name, text), &(_, joints, end_sites, channels, frames, frame_time)) in files.iter().zip(&expected) {
            let bvh = read(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(bvh.joints.len(), joints, "{name}");
            assert_eq!(bvh.joints.iter().filter(|j| j.end_site.is_some()).count(), end_sites, "{name}");
            assert_eq!(bvh.channels_per_frame, channels, "{name}");
            assert_eq!(bvh.joints.iter().map(|j| j.channels.len()).sum::<usize>(), channels, "{name}");
            assert_eq!(bvh.frames(), frames, "{name}");
            assert_eq!(bvh.values.len(), frames * channels, "{name}");
            assert_eq!(bvh.frame_time, frame_time, "{name}");
            assert!(bvh.warnings.is_empty(), "{name}: {:?}", bvh.warnings);
        }
    }

    #[test]
    fn real_files_keep_their_channel_orders_and_names() {
        let files = shared_files();
        let Some((_, text)) = files.iter().find(|(n, _)| n == "cmu_131_03_3dsmax_friendly.bvh") else { return };
        let bvh = read(text).unwrap();
        use Channel::*;
        assert_eq!(bvh.joints[0].channels, [Xposition, Yposition, Zposition, Zrotation, Yrotation, Xrotation]);
        let zxy = bvh.joints.iter().filter(|j| j.channels == [Zrotation, Xrotation, Yrotation]).count();
        assert_eq!(zxy, 12);
        let Some((_, text)) = files.iter().find(|(n, _)| n == "makehuman_face-poseunits.bvh") else { return };
        assert!(read(text).unwrap().joints.iter().any(|j| j.name == "toe1-1.L"));
    }

    #[test]
    fn reads_the_quirks_of_the_sample() {
        let bvh = read(SAMPLE).unwrap();
        assert_eq!(bvh.joints.len(), 2);
        let (hips, spine) = (&bvh.joints[0], &bvh.joints[1]);
        assert_eq!(
            (hips.name.as_str(), hips.parent, hips.offset, hips.first_channel),
            ("Hips", None, Vec3::new(0.0, 94.0, 0.0), 0)
        );
        assert_eq!(spine.name, "mixamorig:Spine.001-#1");
        assert_eq!((spine.parent, spine.first_channel), (Some(0), 6));
        assert_eq!(spine.offset, Vec3::new(1.2e-05, -5.35e-15, 3.0));
        assert_eq!(spine.channels, [Channel::Yrotation, Channel::Xposition, Channel::Zrotation]);
        assert_eq!((hips.end_site, spine.end_site), (None, Some(Vec3::Y)));
        assert_eq!(bvh.frame_time, 0.0083333);
        assert_eq!(bvh.frames(), 2);
        assert_eq!(bvh.frame(1), [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0, -8.0, 1e-3]);
        assert!(bvh.warnings.is_empty());
    }

    #[test]
    fn line_endings_and_whitespace_do_not_matter() {
        let reference = read(SAMPLE).unwrap();
        let crlf = SAMPLE.replace('\n', "\r\n");
        let mixed: String = SAMPLE
            .split_inclusive('\n')
            .enumerate()
            .map(|(i, l)| if i % 3 == 0 { l.replace('\n', "\r\n") } else { l.to_string() })
            .collect();
        let padded = SAMPLE.replace('\n', " \t\n").replace(' ', "  \t");
        let bom = format!("\u{feff}{SAMPLE}\n\n");
        for text in [crlf, mixed, padded, bom] {
            let bvh = read(&text).unwrap_or_else(|e| panic!("{e}: {text:?}"));
            assert_eq!((&bvh.joints, bvh.frame_time, &bvh.values), (&reference.joints, reference.frame_time, &reference.values));
        }
    }

    #[test]
    fn reads_zero_channel_joints_braces_on_the_name_line_and_any_keyword_case() {
        let text = "hierarchy\nROOT root {\n offset 0 0 0\n channels 3 XPOSITION yposition Zposition\n JOINT a b {\n  OFFSET 1 2 3\n  CHANNELS 0\n }\n}\nmotion\nframes:1\nframe time:0.5\n1 2 3";
        let bvh = read(text).unwrap();
        assert_eq!(bvh.joints[0].name, "root");
        assert_eq!(bvh.joints[1].name, "a b");
        assert!(bvh.joints[1].channels.is_empty());
        assert_eq!((bvh.channels_per_frame, bvh.frame_time, bvh.values.as_slice()), (3, 0.5, [1.0, 2.0, 3.0].as_slice()));
    }

    #[test]
    fn reads_several_roots() {
        let text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\nROOT b\n{\nOFFSET 1 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n5 6\n";
        let bvh = read(text).unwrap();
        assert_eq!(bvh.joints.iter().map(|j| (j.parent, j.first_channel)).collect::<Vec<_>>(), [(None, 0), (None, 1)]);
    }

    #[test]
    fn errors_name_the_line_column_and_problem() {
        let cases: &[(String, usize, Option<usize>, &str)] = &[
            ("".into(), 1, None, "unexpected end of file: expected 'HIERARCHY'"),
            ("HIERARCHY\nJOINT a\n".into(), 2, Some(1), "unexpected 'JOINT' (expected ROOT)"),
            (
                SAMPLE.replace("\tCHANNELS 6", "\tCHANELS 6"),
                5,
                Some(2),
                "unexpected 'CHANELS' in joint 'Hips' (expected OFFSET, CHANNELS, JOINT, End Site or '}')",
            ),
            (
                SAMPLE.replace("Zrotation Yrotation Xrotation", "Zrotation Wrotation Xrotation"),
                5,
                Some(53),
                "unknown channel name 'Wrotation' (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)",
            ),
            (
                SAMPLE.replace("CHANNELS 3", "CHANNELS 7"),
                9,
                Some(13),
                "expected a channel count from 0 to 6 after CHANNELS, found '7'",
            ),
            (
                SAMPLE.replace("CHANNELS 3 Yrotation Xposition", "CHANNELS 3 Yrotation Yrotation"),
                9,
                Some(25),
                "channel Yrotation is listed twice",
            ),
            (SAMPLE.replace("OFFSET 0 94 0", "OFFSET 0 x94 0"), 4, Some(11), "expected a number for OFFSET, found 'x94'"),
            (SAMPLE.replace("OFFSET 0 94 0", "OFFSET 0 94 NaN"), 4, Some(14), "'NaN' in OFFSET is not a finite number"),
            (SAMPLE.replace("OFFSET 0 94 0", "OFFSET 0 94 1e39"), 4, Some(14), "'1e39' in OFFSET is not a finite number"),
            (
                SAMPLE.replace("\tOFFSET 0 94 0\n", "\tOFFSET 0 94 0\n\tOFFSET 0 94 0\n"),
                5,
                Some(2),
                "OFFSET given twice for joint 'Hips'",
            ),
            (SAMPLE.replace("\tOFFSET 0 94 0\n", "\n"), 2, None, "joint 'Hips' has no OFFSET"),
            (
                SAMPLE.replace("\t}\n}\nMOTION", "\t}\nMOTION"),
                15,
                Some(1),
                "missing '}' for joint 'Hips' (opened on line 2) before MOTION",
            ),
            (
                SAMPLE.replace("  JOINT mixamorig:Spine.001-#1\n\t{", "  JOINT mixamorig:Spine.001-#1\n\tOFFSET"),
                7,
                Some(2),
                "unexpected 'OFFSET' (expected '{')",
            ),
            (
                "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tJOINT b\n\t{\n\t\tOFFSET 0 0 0\n\t}\n".into(),
                8,
                None,
                "unexpected end of file: missing '}' for joint 'a' (opened on line 2)",
            ),
            (SAMPLE.replace("}\nMOTION", "}\n}\nMOTION"), 16, Some(1), "unexpected '}' (expected ROOT or MOTION)"),
            ("HIERARCHY\nROOT\n{\n".into(), 2, None, "expected a joint name after ROOT"),
            ("HIERARCHY\nROOT a{b {\n".into(), 2, None, "joint name 'a{b' contains a brace"),
            (SAMPLE.replace("Frames: 2", "Frames: two"), 17, Some(9), "Frames: expects a whole number, found 'two'"),
            (SAMPLE.replace("Frames: 2", "Frame: 2"), 17, Some(1), "unexpected 'Frame:' (expected 'Frames:')"),
            (
                SAMPLE.replace("Frame Time: .0083333", "Frame Time: 0"),
                18,
                Some(13),
                "Frame Time: expects a positive number of seconds, found '0'",
            ),
            (SAMPLE.replace(".0083333\n", ".0083333 30 fps\n"), 18, None, "unexpected '30 fps' after Frame Time"),
            (SAMPLE.replace("1 2 3 4 5 6 7 8 9", "1 2 3 4 5 6 7 8"), 19, None, "expected 9 values, found 8"),
            (
                SAMPLE.replace("-1 -2 -3 -4 -5 -6 -7 -8 1e-3", "-1 -2 -3 -4 -5 -6 -7 -8 1e-3 0"),
                20,
                None,
                "expected 9 values, found 10",
            ),
            (SAMPLE.replace("4 5 6", "4 five 6"), 19, Some(9), "value 5 of the frame, 'five', is not a number"),
            (SAMPLE.replace("-8 1e-3", "-8 inf"), 20, Some(25), "value 9 of the frame, 'inf', is not a finite number"),
            (SAMPLE.replace("-8 1e-3\n", "-8 1e-3\nend\n"), 21, Some(1), "value 1 of the frame, 'end', is not a number"),
        ];
        for (text, line, column, message) in cases {
            let e = error(text);
            assert_eq!((e.line, e.column, e.message.as_str()), (*line, *column, *message), "{text:?}");
        }
    }

    #[test]
    fn frame_times_outside_the_bounds_are_refused() {
        for (text, seconds) in [("0.0001", 1e-4), ("10", 10.0), ("1e-4", 1e-4)] {
            let bvh = read(&SAMPLE.replace(".0083333", text)).unwrap();
            assert_eq!(bvh.frame_time, seconds, "{text}");
        }
        let outside = "is outside 0.0001 s to 10 s (10000 to 0.1 frames per second)";
        for text in ["1e-300", "0.00009", "10.5", "1e300"] {
            let e = error(&SAMPLE.replace(".0083333", text));
            assert_eq!((e.line, e.column, e.message), (18, Some(13), format!("Frame Time: '{text}' {outside}")));
        }
        for text in ["-0.04", "NaN", "inf"] {
            let e = error(&SAMPLE.replace(".0083333", text));
            let message = format!("Frame Time: expects a positive number of seconds, found '{text}'");
            assert_eq!((e.line, e.column, e.message), (18, Some(13), message));
        }
    }

    #[test]
    fn errors_display_as_line_and_message() {
        let e = error(&SAMPLE.replace("1 2 3 4 5 6 7 8 9", "1 2 3 4 5 6 7 8"));
        assert_eq!(e.to_string(), "line 19: expected 9 values, found 8");
        let _: &dyn std::error::Error = &e;
    }

    #[test]
    fn long_garbage_tokens_are_shortened_in_messages() {
        let e = error(&format!("HIERARCHY\nROOT a\n{{\n{}\n", "x".repeat(10_000)));
        assert!(e.message.len() < 200, "{}", e.message);
        assert!(e.message.starts_with("unexpected 'xxxx"));
    }

    #[test]
    fn declared_frame_count_mismatches_are_warnings() {
        let more = read(&SAMPLE.replace("Frames: 2", "Frames: 3")).unwrap();
        assert_eq!(more.frames(), 2);
        assert_eq!(messages(&more), [(17, "Frames: says 3, but 2 complete data lines follow; using 2".to_string())]);
        // Rokoko writes one fewer than it exports.
        let fewer = read(&SAMPLE.replace("Frames: 2", "Frames: 1")).unwrap();
        assert_eq!(fewer.frames(), 2);
        assert_eq!(messages(&fewer), [(17, "Frames: says 1, but 2 complete data lines follow; using 2".to_string())]);
    }

    #[test]
    fn a_truncated_last_line_is_dropped_with_a_warning() {
        let cut = "\n-1 -2 -3 -4 -5 -6 -7 -8 1e-3\n";
        for (ending, found) in [
            ("\n-1 -2 -3 -4 -5", 5),
            ("\n-1 -2 -3 -4 -5 -6 -7 -8 1e", 8),
            ("\n-1 -2 -3 -4 -5 -6 -7 -8 1e-\n\n", 8),
            ("\n-1 -2 -3 \r\n  \n", 3),
        ] {
            let bvh = read(&SAMPLE.replace(cut, ending)).unwrap_or_else(|e| panic!("{ending:?}: {e}"));
            assert_eq!(bvh.frames(), 1, "{ending:?}");
            assert_eq!(bvh.values.len(), 9, "{ending:?}");
            assert_eq!(
                messages(&bvh),
                [
                    (20, format!("the last data line is cut short ({found} of 9 values); it was dropped")),
                    (17, "Frames: says 2, but 1 complete data lines follow; using 1".to_string()),
                ],
                "{ending:?}"
            );
        }
        // Garbage at the end is an error, not a truncation.
        let e = error(&SAMPLE.replace(cut, "\n-1 -2 -3 x"));
        assert_eq!((e.line, e.message.as_str()), (20, "value 4 of the frame, 'x', is not a number"));
    }

    #[test]
    fn a_billion_declared_frames_reserve_nothing_from_that_number() {
        let bvh = read(&SAMPLE.replace("Frames: 2", "Frames: 1000000000")).unwrap();
        assert_eq!(bvh.frames(), 2);
        assert!(bvh.values.capacity() < 1000, "reserved {} values", bvh.values.capacity());
        assert_eq!(bvh.warnings.len(), 1);
        let huge = read(&SAMPLE.replace("Frames: 2", "Frames: 18446744073709551615")).unwrap();
        assert!(huge.values.capacity() < 1000);
    }

    #[test]
    fn no_prefix_or_byte_change_of_a_file_panics() {
        // A small deterministic fuzz run; the cargo-fuzz target in fuzz/ goes much further.
        for end in 0..=SAMPLE.len() {
            let _ = read(&SAMPLE[..end]);
        }
        for (i, replacement) in (0..SAMPLE.len()).flat_map(|i| ["", "{", "}", "\n", "9", "-", "é", " "].map(|r| (i, r))) {
            let mut text = SAMPLE.to_string();
            text.replace_range(i..i + 1, replacement);
            if let Ok(bvh) = read(&text) {
                assert_eq!(bvh.values.len(), bvh.frames() * bvh.channels_per_frame);
            }
        }
    }
}
