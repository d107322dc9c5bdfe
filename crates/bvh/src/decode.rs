//! From a file's bytes to its text. BVH is ASCII, but exporters write joint names in their
//! system's 8-bit code page, and a file picked by mistake may be anything.

use super::{Bvh, ParseError, Warning, read};
use std::borrow::Cow;

/// How far into a file [`sniff`] looks: a BVH header is ASCII from the start.
pub const SNIFF_BYTES: usize = 1024;

/// Reads a BVH file from its bytes, as [`decode`] takes them; its warning comes first.
pub fn read_bytes(bytes: &[u8]) -> Result<Bvh, ParseError> {
    let decoded = decode(bytes)?;
    let mut bvh = read(&decoded.text)?;
    bvh.warnings.splice(0..0, decoded.warning);
    Ok(bvh)
}

/// A file's text, and why it may not be exactly what the file says.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded<'a> {
    pub text: Cow<'a, str>,
    pub warning: Option<Warning>,
}

/// A BVH file's text from its bytes: UTF-8 (with or without a byte order mark), UTF-16 with a
/// byte order mark, or text in an 8-bit code page, read as Latin-1 with a warning naming the first
/// line that is not UTF-8. Binary data is refused on line 1.
pub fn decode(bytes: &[u8]) -> Result<Decoded<'_>, ParseError> {
    if let Some(text) = utf16(bytes) {
        return Ok(Decoded { text: Cow::Owned(text), warning: None });
    }
    sniff(bytes)?;
    let error = match std::str::from_utf8(bytes) {
        Ok(text) => return Ok(Decoded { text: Cow::Borrowed(text), warning: None }),
        Err(error) => error,
    };
    let line = line_of(bytes, error.valid_up_to());
    let lines = bytes.split(|&b| b == b'\n').filter(|line| std::str::from_utf8(line).is_err()).count();
    let more = if lines > 1 { format!(" (and {} more lines)", lines - 1) } else { String::new() };
    let message = format!("not UTF-8: read as Latin-1, so names may show the wrong letters{more}");
    Ok(Decoded { text: Cow::Owned(latin1(bytes)), warning: Some(Warning { line, message }) })
}

fn line_of(bytes: &[u8], offset: usize) -> usize {
    1 + bytes[..offset].iter().filter(|&&b| b == b'\n').count()
}

/// Valid UTF-8 as it is, every other byte as the Latin-1 letter of that code (C1 controls, which no
/// name holds, as U+FFFD).
fn latin1(bytes: &[u8]) -> String {
    let mut text = String::with_capacity(bytes.len());
    for chunk in bytes.utf8_chunks() {
        text.push_str(chunk.valid());
        text.extend(chunk.invalid().iter().map(|&b| if b >= 0xa0 { char::from(b) } else { char::REPLACEMENT_CHARACTER }));
    }
    text
}

/// The text of a UTF-16 file with a byte order mark (Windows editors save such files).
fn utf16(bytes: &[u8]) -> Option<String> {
    let little = match bytes.get(..2)? {
        [0xff, 0xfe] => true,
        [0xfe, 0xff] => false,
        _ => return None,
    };
    let units = bytes[2..]
        .chunks_exact(2)
        .map(|p| if little { u16::from_le_bytes([p[0], p[1]]) } else { u16::from_be_bytes([p[0], p[1]]) });
    Some(char::decode_utf16(units).map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER)).collect())
}

/// Refuses a file whose first [`SNIFF_BYTES`] bytes are not text (so a reader can stop before
/// reading a device or a huge binary to its end).
pub fn sniff(head: &[u8]) -> Result<(), ParseError> {
    let not_bvh = |why: String| Err(ParseError { line: 1, column: None, message: format!("not a BVH file ({why})") });
    if utf16(&head[..head.len().min(2)]).is_some() {
        return Ok(());
    }
    if head.starts_with(&[0x1f, 0x8b]) {
        return not_bvh("gzip-compressed: unpack it first".into());
    }
    let head = &head[..head.len().min(SNIFF_BYTES)];
    match head.iter().position(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)) {
        Some(at) => not_bvh(format!("binary data: byte 0x{:02x} at offset {at}", head[at])),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n";
    const REST: &str = "  {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0 0 0 0\n";

    fn with_joint_name(name: &[u8]) -> Vec<u8> {
        [HEADER.as_bytes(), b"  JOINT ", name, b"\n", REST.as_bytes()].concat()
    }

    #[test]
    fn a_latin1_joint_name_is_read_with_a_warning_naming_its_line() {
        let bvh = read_bytes(&with_joint_name(b"Cuisse_\xe9paule")).unwrap();
        assert_eq!(bvh.joints[1].name, "Cuisse_épaule");
        assert_eq!(bvh.warnings.len(), 1);
        assert_eq!(bvh.warnings[0].line, 6);
        assert!(bvh.warnings[0].message.starts_with("not UTF-8"), "{}", bvh.warnings[0].message);
    }

    #[test]
    fn decoding_gives_the_text_that_reads_as_the_bytes_do() {
        // The app decodes once and sends the text on to its engine worker, which reads it again.
        let bytes = with_joint_name(b"Cuisse_\xe9paule");
        let decoded = decode(&bytes).unwrap();
        assert!(decoded.text.contains("JOINT Cuisse_épaule\n"));
        assert_eq!(decoded.warning.as_ref().map(|w| w.line), Some(6));
        let mut bvh = read(&decoded.text).unwrap();
        bvh.warnings.insert(0, decoded.warning.unwrap());
        assert_eq!(bvh, read_bytes(&bytes).unwrap());
        assert!(matches!(decode(HEADER.as_bytes()).unwrap().text, Cow::Borrowed(_)), "UTF-8 is not copied");
    }

    #[test]
    fn utf8_names_are_read_as_they_are_without_a_warning() {
        let bvh = read_bytes(&with_joint_name("Épaule".as_bytes())).unwrap();
        assert_eq!(bvh.joints[1].name, "Épaule");
        assert!(bvh.warnings.is_empty());
    }

    #[test]
    fn utf16_with_a_byte_order_mark_is_read() {
        let text = String::from_utf8(with_joint_name(b"Spine")).unwrap();
        let bytes: Vec<u8> = [0xff, 0xfe].into_iter().chain(text.encode_utf16().flat_map(u16::to_le_bytes)).collect();
        assert_eq!(read_bytes(&bytes).unwrap().joints[1].name, "Spine");
    }

    #[test]
    fn binary_data_is_not_a_bvh_file_on_line_1() {
        let error = read_bytes(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR").unwrap_err();
        assert_eq!(error.line, 1);
        assert_eq!(error.message, "not a BVH file (binary data: byte 0x1a at offset 6)");
    }

    #[test]
    fn gzip_is_named() {
        let error = read_bytes(&[0x1f, 0x8b, 8, 0, 0, 0]).unwrap_err();
        assert_eq!((error.line, error.message.as_str()), (1, "not a BVH file (gzip-compressed: unpack it first)"));
    }
}
