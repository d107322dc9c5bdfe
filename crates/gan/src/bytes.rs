//! A small own binary format: little-endian scalars, length-prefixed arrays and strings, framed
//! by a magic, a format version and an FNV-1a checksum so that a wrong or damaged file is named
//! as such instead of producing garbage.

use std::fmt;

pub const MAGIC: &[u8; 8] = b"MOTIFGAN";
/// 2: noise maps are one row repeated on every channel (version-1 models were trained on
/// independent per-channel noise and would sample collapsed motion from the new noise).
/// 3: z* is stored at the scale it is used (it may be drawn unlike a sample's noise).
pub const VERSION: u32 = 3;

#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    NotAModel,
    Version { found: u32, expected: u32 },
    Corrupt(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NotAModel => f.write_str("not a Motif model file (bad magic)"),
            ModelError::Version { found, expected } => {
                write!(f, "model format version {found}, but this build reads version {expected}; retrain the model")
            }
            ModelError::Corrupt(m) => write!(f, "corrupt model file: {m}"),
        }
    }
}

impl std::error::Error for ModelError {}

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

#[derive(Default)]
pub struct Writer(Vec<u8>);

impl Writer {
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    pub fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    pub fn usizes(&mut self, v: &[usize]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.u64(x as u64));
    }

    pub fn f32s(&mut self, v: &[f32]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|x| self.0.extend_from_slice(&x.to_le_bytes()));
    }

    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }

    /// The framed file: magic, version, payload length, payload, checksum.
    pub fn finish(self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.0.len() + 28);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(self.0.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.0);
        out.extend_from_slice(&fnv1a(&self.0).to_le_bytes());
        out
    }
}

pub struct Reader<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// Checks the frame and returns a reader over the payload.
    pub fn open(bytes: &'a [u8]) -> Result<Self, ModelError> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(ModelError::NotAModel);
        }
        let found = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
        if found != VERSION {
            return Err(ModelError::Version { found, expected: VERSION });
        }
        let corrupt = |m: &str| ModelError::Corrupt(m.to_string());
        let len = bytes.get(12..20).ok_or_else(|| corrupt("truncated header"))?;
        let len = u64::from_le_bytes(len.try_into().unwrap()) as usize;
        let payload =
            bytes.get(20..20usize.saturating_add(len)).ok_or_else(|| corrupt("truncated (payload shorter than declared)"))?;
        let sum = bytes.get(20 + len..28 + len).ok_or_else(|| corrupt("truncated (checksum missing)"))?;
        if bytes.len() != 28 + len {
            return Err(corrupt("trailing bytes after the checksum"));
        }
        if u64::from_le_bytes(sum.try_into().unwrap()) != fnv1a(payload) {
            return Err(corrupt("checksum mismatch"));
        }
        Ok(Reader { data: payload, at: 0 })
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], ModelError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.data.len());
        let end = end.ok_or_else(|| ModelError::Corrupt(format!("{what} runs past the end")))?;
        let s = &self.data[self.at..end];
        self.at = end;
        Ok(s)
    }

    pub fn u64(&mut self, what: &str) -> Result<u64, ModelError> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }

    pub fn f64(&mut self, what: &str) -> Result<f64, ModelError> {
        Ok(f64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }

    fn len(&mut self, what: &str, item: usize) -> Result<usize, ModelError> {
        let n = self.u64(what)? as usize;
        if n.saturating_mul(item) > self.data.len() - self.at {
            return Err(ModelError::Corrupt(format!("{what}: {n} items cannot fit")));
        }
        Ok(n)
    }

    pub fn usizes(&mut self, what: &str) -> Result<Vec<usize>, ModelError> {
        let n = self.len(what, 8)?;
        (0..n).map(|_| self.u64(what).map(|v| v as usize)).collect()
    }

    pub fn f32s(&mut self, what: &str) -> Result<Vec<f32>, ModelError> {
        let n = self.len(what, 4)?;
        let raw = self.take(n * 4, what)?;
        Ok(raw.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect())
    }

    pub fn str(&mut self, what: &str) -> Result<String, ModelError> {
        let n = self.len(what, 1)?;
        String::from_utf8(self.take(n, what)?.to_vec()).map_err(|_| ModelError::Corrupt(format!("{what} is not UTF-8")))
    }

    pub fn end(&self) -> Result<(), ModelError> {
        if self.at == self.data.len() { Ok(()) } else { Err(ModelError::Corrupt("unexpected data after the model".into())) }
    }
}
