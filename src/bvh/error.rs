/// Why a BVH file could not be read, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// 1-based line number.
    pub line: usize,
    /// 1-based column, where it helps.
    pub column: Option<usize>,
    pub message: String,
}

/// An exporter quirk that was read through (the file is still usable).
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub line: usize,
    pub message: String,
}
