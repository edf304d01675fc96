//! MATLAB Level 5 MAT-files (`save -v7`, the default), numeric matrices only.
//!
//! Reference: MathWorks, *MAT-File Format* (R2019a), chapter "Level 5 MAT-File Format".
//!
//! A file is a 128-byte header (116 bytes of text starting `MATLAB 5.0 MAT-file`, 8 bytes
//! subsystem-data offset, `u16` version 0x0100, 2 bytes endian indicator: `IM` when
//! written little-endian) followed by data elements. Each element has an 8-byte tag
//! (`u32` data type, `u32` byte count) and its data padded to 8 bytes; in the *small data
//! element* format a tag whose upper 16 bits are non-zero packs the count (upper half) and
//! type (lower half) into 4 bytes, followed by at most 4 data bytes. A variable is a
//! `miMATRIX` (14) element — or a `miCOMPRESSED` (15) one holding a zlib stream of a
//! `miMATRIX`, without padding after it — made of subelements: array flags (`miUINT32`,
//! class in the low byte, complex flag 0x0800, logical 0x0200), dimensions (`miINT32`),
//! name (`miINT8`), real part. MATLAB stores the real part in the smallest type that holds
//! the values exactly (a double matrix of small integers as `miUINT8`), so every numeric
//! data type is converted to `f64`; the class says what MATLAB had.
//!
//! Numeric classes (double, single, int8…uint64, logical) with two dimensions (or more,
//! all trailing ones) are read. Cells, structs, objects, char, sparse, function handles,
//! complex and N-dimensional arrays are skipped, each noted in [`MatFile::skipped`] by
//! name and class; a file with no readable variable is an error that lists them.
//! Big-endian files (`MI`) and v7.3 (HDF5) files are refused with a message saying how
//! to re-save them.
//!
//! The [`matfile` crate](https://crates.io/crates/matfile) reads the course's files too,
//! but prints to stdout/stderr from the parser, skips structs and cells silently and has
//! only a generic parse error; this reader is small and says what it found.

use crate::lang::Bilingual;
use crate::io::mwlog::printable;
use crate::samples::Samples;
use serde::Serialize;
use std::fmt;

/// The text every Level 5 file starts with (after `MATLAB `, the version varies).
const TEXT_PREFIX: &[u8] = b"MATLAB ";
const TEXT_MARK: &[u8] = b"MAT-file";
const HEADER_LEN: usize = 128;
const TEXT_LEN: usize = 116;
const VERSION: usize = 124;
const ENDIAN: usize = 126;
const VERSION_HDF5: u16 = 0x0200;

const TAG_LEN: usize = 8;
const SMALL_DATA_MAX: usize = 4;

// Data types (table "MAT-File Data Types").
const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
const MI_UTF8: u32 = 16;

const FLAG_COMPLEX: u32 = 0x0800;
const FLAG_LOGICAL: u32 = 0x0200;
const CLASS_MASK: u32 = 0xff;

/// A compressed variable may not inflate to more than this: a few kilobytes of zlib can
/// claim gigabytes, and a browser tab should not try.
pub const MAX_INFLATED: usize = 256 << 20;

/// MATLAB class of a numeric matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum NumericClass {
    /// `double` (class 6)
    Double,
    /// `single` (7)
    Single,
    /// `int8` (8)
    Int8,
    /// `uint8` (9)
    Uint8,
    /// `int16` (10)
    Int16,
    /// `uint16` (11)
    Uint16,
    /// `int32` (12)
    Int32,
    /// `uint32` (13)
    Uint32,
    /// `int64` (14)
    Int64,
    /// `uint64` (15)
    Uint64,
    /// `logical` (class uint8 with the logical flag)
    Logical,
}

impl NumericClass {
    fn from_class(class: u32, logical: bool) -> Option<NumericClass> {
        use NumericClass::*;
        Some(match class {
            6 => Double,
            7 => Single,
            8 => Int8,
            9 if logical => Logical,
            9 => Uint8,
            10 => Int16,
            11 => Uint16,
            12 => Int32,
            13 => Uint32,
            14 => Int64,
            15 => Uint64,
            _ => return None,
        })
    }

    /// MATLAB's name for the class.
    pub fn name(self) -> &'static str {
        use NumericClass::*;
        match self {
            Double => "double",
            Single => "single",
            Int8 => "int8",
            Uint8 => "uint8",
            Int16 => "int16",
            Uint16 => "uint16",
            Int32 => "int32",
            Uint32 => "uint32",
            Int64 => "int64",
            Uint64 => "uint64",
            Logical => "logical",
        }
    }
}

/// MATLAB's name for an array class code, for messages about skipped variables.
fn class_name(class: u32) -> &'static str {
    match class {
        1 => "cell",
        2 => "struct",
        3 => "object",
        4 => "char",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8 => "int8",
        9 => "uint8",
        10 => "int16",
        11 => "uint16",
        12 => "int32",
        13 => "uint32",
        14 => "int64",
        15 => "uint64",
        16 => "function_handle",
        17 => "opaque",
        _ => "unknown class",
    }
}

/// A real numeric matrix from a MAT-file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Matrix {
    /// The variable's name.
    pub name: String,
    /// MATLAB class it had.
    pub class: NumericClass,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// `rows × cols` values, column-major as MATLAB stores them.
    pub values: Vec<f64>,
}

impl Matrix {
    /// Element `(r, c)`, 0-based.
    pub fn get(&self, r: usize, c: usize) -> Option<f64> {
        if r >= self.rows || c >= self.cols {
            return None;
        }
        self.values.get(c * self.rows + r).copied()
    }

    /// True when the records run along the rows (an `N × 3` or `N × 6` matrix) rather than
    /// the columns (`3 × N`, `6 × N`, MATLAB's habit for these logs).
    pub fn records_are_rows(&self) -> bool {
        !matches!(self.rows, 3 | 6) && matches!(self.cols, 3 | 6)
    }

    /// True when one orientation has 3 or 6 fields, i.e. the matrix is a table of vectors.
    pub fn is_vector_table(&self) -> bool {
        matches!(self.rows, 3 | 6) || matches!(self.cols, 3 | 6)
    }

    /// The matrix as samples: a `3 × N` or `6 × N` matrix gives N records of 3 or 6 (its
    /// columns); an `N × 3` or `N × 6` one (rows not 3 or 6) is transposed; any other shape
    /// keeps columns as records.
    pub fn to_samples(&self) -> Samples {
        if self.records_are_rows() {
            let values = (0..self.rows)
                .flat_map(|r| (0..self.cols).map(move |c| (r, c)))
                .filter_map(|(r, c)| self.get(r, c))
                .collect();
            Samples { fields: self.cols, values, timestamps_us: None }
        } else {
            // Column-major with columns as records is exactly record-major.
            Samples { fields: self.rows, values: self.values.clone(), timestamps_us: None }
        }
    }
}

/// Why a variable was not read.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SkipReason {
    /// Not a numeric class (cell, struct, object, char, sparse, function handle…).
    NotNumeric,
    /// Complex numbers.
    Complex,
    /// More than two dimensions that are not 1.
    NDimensional {
        /// The dimensions.
        dims: Vec<usize>,
    },
    /// No name (MATLAB's subsystem data for objects).
    Unnamed,
}

/// A variable that was found but not read.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SkippedVariable {
    /// Its name.
    pub name: String,
    /// Its MATLAB class.
    pub class: &'static str,
    /// Why it was skipped.
    pub reason: SkipReason,
}

impl SkippedVariable {
    // A complex or N-dimensional double must not be described as just "double": the
    // student would look for nothing wrong.
    fn what_en(&self) -> String {
        let (name, class) = (&self.name, &self.class);
        match &self.reason {
            SkipReason::Complex => format!("'{name}' is complex {class}: save real({name})"),
            SkipReason::NDimensional { dims } => {
                format!("'{name}' is {class} with {} dimensions", dims.len())
            }
            SkipReason::NotNumeric | SkipReason::Unnamed => format!("'{name}' is {class}"),
        }
    }

    fn what_zh(&self) -> String {
        let (name, class) = (&self.name, &self.class);
        match &self.reason {
            SkipReason::Complex => format!("'{name}' 是复数 {class}：请保存 real({name})"),
            SkipReason::NDimensional { dims } => format!("'{name}' 是 {} 维的 {class}", dims.len()),
            SkipReason::NotNumeric | SkipReason::Unnamed => format!("'{name}' 是 {class}"),
        }
    }
}

impl fmt::Display for SkippedVariable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, class) = (&self.name, self.class);
        match &self.reason {
            SkipReason::NotNumeric => write!(
                f,
                "variable '{name}' is a {class}, not a numeric matrix; it was skipped \
                 (save the numbers themselves, e.g. a 3×N double)"
            ),
            SkipReason::Complex => {
                write!(f, "variable '{name}' is complex {class}; it was skipped (save real(x))")
            }
            SkipReason::NDimensional { dims } => write!(
                f,
                "variable '{name}' is a {} {class} array, not a matrix; it was skipped \
                 (reshape it to 3×N)",
                dims_text(dims)
            ),
            SkipReason::Unnamed => {
                write!(f, "an unnamed {class} element (MATLAB's internal data) was skipped")
            }
        }
    }
}

impl Bilingual for SkippedVariable {
    fn zh(&self) -> String {
        let (name, class) = (&self.name, self.class);
        match &self.reason {
            SkipReason::NotNumeric => format!(
                "变量 '{name}' 是 {class} 类型，不是数值矩阵，已跳过（请直接保存数值，例如 3×N 的 double 矩阵）"
            ),
            SkipReason::Complex => format!("变量 '{name}' 是复数 {class}，已跳过（请保存 real(x)）"),
            SkipReason::NDimensional { dims } => format!(
                "变量 '{name}' 是 {} 的 {class} 数组，不是矩阵，已跳过（请 reshape 为 3×N）",
                dims_text(dims)
            ),
            SkipReason::Unnamed => format!("已跳过一个无名的 {class} 元素（MATLAB 内部数据）"),
        }
    }

    fn code(&self) -> &'static str {
        match self.reason {
            SkipReason::NotNumeric => "mat.skipped_not_numeric",
            SkipReason::Complex => "mat.skipped_complex",
            SkipReason::NDimensional { .. } => "mat.skipped_n_dimensional",
            SkipReason::Unnamed => "mat.skipped_unnamed",
        }
    }
}

fn dims_text(dims: &[usize]) -> String {
    dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("×")
}

/// The numeric matrices of a file and what was skipped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatFile {
    /// Numeric variables in file order.
    pub matrices: Vec<Matrix>,
    /// Variables that were present but not numeric matrices.
    pub skipped: Vec<SkippedVariable>,
}

impl MatFile {
    /// The matrix called `name`.
    pub fn get(&self, name: &str) -> Option<&Matrix> {
        self.matrices.iter().find(|m| m.name == name)
    }
}

/// How a compressed variable failed to inflate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InflateFailure {
    /// The zlib stream ends early.
    Truncated,
    /// The stream is damaged (bad header, bad code, checksum mismatch).
    Corrupt,
    /// It inflates to more than [`MAX_INFLATED`] bytes.
    TooLarge,
}

/// Why a MAT-file cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MatError {
    /// Not a Level 5 MAT-file.
    #[error(
        "the file starts with {found:?}, not \"MATLAB 5.0 MAT-file\": it is not a MATLAB v5 \
         .mat file (Level 4 files are not read either; save with save(..., '-v7'))"
    )]
    NotMat {
        /// The first bytes, escaped.
        found: String,
    },
    /// A v7.3 file, which is HDF5 inside.
    #[error("this is a MATLAB v7.3 (HDF5) file, which is not read; re-save it with save(name, vars, '-v7')")]
    Hdf5,
    /// Written big-endian (`MI` endian indicator).
    #[error(
        "this .mat file was written big-endian, which is not read; load and save it again \
         in MATLAB or Octave on a PC (save(..., '-v7'))"
    )]
    BigEndian,
    /// The file ends inside an element.
    #[error(
        "the file ends inside a data element at byte {offset} ({needed} more bytes needed): \
         it was cut short; copy it again"
    )]
    Truncated {
        /// Where the element starts (in the inflated stream for compressed variables).
        offset: usize,
        /// Bytes missing.
        needed: usize,
    },
    /// A subelement has a data type the format does not allow there.
    #[error(
        "damaged .mat file: at byte {offset} the {part} has data type {code}; \
         re-save the file in MATLAB"
    )]
    BadElement {
        /// Where the element starts.
        offset: usize,
        /// Which subelement ("array flags", "dimensions", "array name", "real part", "variable").
        part: &'static str,
        /// The data type found.
        code: u32,
    },
    /// A compressed variable cannot be inflated.
    #[error(
        "the compressed variable at byte {offset} cannot be decompressed ({failure:?}); \
         the file is damaged, or too large for the browser (limit 256 MiB); re-save it"
    )]
    Inflate {
        /// Where the compressed element starts.
        offset: usize,
        /// What went wrong.
        failure: InflateFailure,
    },
    /// The real part does not hold `rows × cols` values.
    #[error(
        "variable '{name}' claims {expected} values but holds {found} bytes of data: \
         the file is damaged; re-save it"
    )]
    DataLength {
        /// The variable.
        name: String,
        /// `rows × cols` (saturating).
        expected: usize,
        /// Bytes of data present.
        found: usize,
    },
    /// No variables at all.
    #[error("the .mat file holds no variables: save the data, e.g. save('acc.mat', 'acc')")]
    NoVariables,
    /// Variables, but none numeric.
    #[error(
        "the .mat file holds no numeric matrix ({}); save the samples as a 3×N or 6×N double",
        skipped.iter().map(SkippedVariable::what_en).collect::<Vec<_>>().join(", ")
    )]
    NoNumericVariable {
        /// What was found instead.
        skipped: Vec<SkippedVariable>,
    },
}

impl Bilingual for MatError {
    fn zh(&self) -> String {
        match self {
            MatError::NotMat { found } => format!(
                "文件以 {found:?} 开头，而不是 \"MATLAB 5.0 MAT-file\"：它不是 MATLAB v5 的 .mat 文件\
                 （也不读取 Level 4 文件；请用 save(..., '-v7') 保存）"
            ),
            MatError::Hdf5 => {
                "这是 MATLAB v7.3（HDF5）文件，无法读取；请用 save(name, vars, '-v7') 重新保存".to_string()
            }
            MatError::BigEndian => "此 .mat 文件为大端字节序，无法读取；请在 PC 上用 MATLAB 或 Octave \
                                    载入后重新保存（save(..., '-v7')）"
                .to_string(),
            MatError::Truncated { offset, needed } => format!(
                "文件在第 {offset} 字节处的数据元素内部结束（还缺 {needed} 字节）：文件被截断，请重新复制"
            ),
            MatError::BadElement { offset, part, code } => {
                format!(
                    ".mat 文件已损坏：第 {offset} 字节处的 {part} 数据类型为 {code}；请在 MATLAB 中重新保存"
                )
            }
            MatError::Inflate { offset, failure } => format!(
                "第 {offset} 字节处的压缩变量无法解压（{failure:?}）：文件已损坏，或对浏览器来说太大\
                 （上限 256 MiB）；请重新保存"
            ),
            MatError::DataLength { name, expected, found } => format!(
                "变量 '{name}' 声称有 {expected} 个数值，但只有 {found} 字节数据：文件已损坏，请重新保存"
            ),
            MatError::NoVariables => {
                ".mat 文件中没有变量：请保存数据，例如 save('acc.mat', 'acc')".to_string()
            }
            MatError::NoNumericVariable { skipped } => format!(
                ".mat 文件中没有数值矩阵（{}）；请将样本保存为 3×N 或 6×N 的 double 矩阵",
                skipped.iter().map(SkippedVariable::what_zh).collect::<Vec<_>>().join("，")
            ),
        }
    }

    fn code(&self) -> &'static str {
        match self {
            MatError::NotMat { .. } => "mat.not_mat",
            MatError::Hdf5 => "mat.hdf5",
            MatError::BigEndian => "mat.big_endian",
            MatError::Truncated { .. } => "mat.truncated",
            MatError::BadElement { .. } => "mat.bad_element",
            MatError::Inflate { .. } => "mat.inflate",
            MatError::DataLength { .. } => "mat.data_length",
            MatError::NoVariables => "mat.no_variables",
            MatError::NoNumericVariable { .. } => "mat.no_numeric_variable",
        }
    }
}

/// True when `bytes` start with a MAT-file text header (`MATLAB 5.0 MAT-file…`, or the
/// v7.3 one, which [`read`] then refuses with its own message).
pub fn looks_like(bytes: &[u8]) -> bool {
    let text = bytes.get(..TEXT_LEN).unwrap_or(bytes);
    text.starts_with(TEXT_PREFIX) && text.windows(TEXT_MARK.len()).take(32).any(|w| w == TEXT_MARK)
}

/// Reads every numeric matrix of a Level 5 MAT-file. Non-numeric variables are listed in
/// [`MatFile::skipped`]; a file with no numeric matrix at all is an error.
pub fn read(bytes: &[u8]) -> Result<MatFile, MatError> {
    read_limited(bytes, MAX_INFLATED)
}

fn read_limited(bytes: &[u8], max_inflated: usize) -> Result<MatFile, MatError> {
    if !looks_like(bytes) {
        return Err(MatError::NotMat { found: printable(bytes.get(..20).unwrap_or(bytes)) });
    }
    if bytes.get(..TEXT_LEN).is_some_and(|t| t.starts_with(b"MATLAB 7.3")) {
        return Err(MatError::Hdf5);
    }
    let header = bytes
        .get(..HEADER_LEN)
        .ok_or_else(|| MatError::Truncated { offset: 0, needed: HEADER_LEN.saturating_sub(bytes.len()) })?;
    match &header[ENDIAN..HEADER_LEN] {
        b"IM" => {}
        b"MI" => return Err(MatError::BigEndian),
        _ => return Err(MatError::NotMat { found: printable(&header[..20]) }),
    }
    if u16::from_le_bytes([header[VERSION], header[VERSION + 1]]) == VERSION_HDF5 {
        return Err(MatError::Hdf5);
    }
    let mut out = MatFile { matrices: Vec::new(), skipped: Vec::new() };
    let mut pos = HEADER_LEN;
    while pos < bytes.len() {
        // Some writers pad the end of the file with zeros.
        if bytes[pos..].iter().all(|&b| b == 0) {
            break;
        }
        let (el, next) = element(bytes, pos)?;
        match el.ty {
            MI_MATRIX => variable(el.data, pos, &mut out)?,
            MI_COMPRESSED => {
                let inflated = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(el.data, max_inflated)
                    .map_err(|e| {
                        use miniz_oxide::inflate::TINFLStatus as S;
                        let failure = match e.status {
                            S::HasMoreOutput => InflateFailure::TooLarge,
                            S::FailedCannotMakeProgress | S::NeedsMoreInput => InflateFailure::Truncated,
                            _ => InflateFailure::Corrupt,
                        };
                        MatError::Inflate { offset: pos, failure }
                    })?;
                let mut p = 0;
                while p < inflated.len() {
                    let (inner, n) = element(&inflated, p)?;
                    if inner.ty != MI_MATRIX {
                        return Err(MatError::BadElement { offset: p, part: "variable", code: inner.ty });
                    }
                    variable(inner.data, p, &mut out)?;
                    p = n;
                }
            }
            code => return Err(MatError::BadElement { offset: pos, part: "variable", code }),
        }
        pos = next;
    }
    if out.matrices.is_empty() {
        return Err(if out.skipped.is_empty() {
            MatError::NoVariables
        } else {
            MatError::NoNumericVariable { skipped: out.skipped }
        });
    }
    Ok(out)
}

struct Element<'a> {
    ty: u32,
    data: &'a [u8],
}

fn u32_at(buf: &[u8], pos: usize) -> Option<u32> {
    let b = buf.get(pos..pos.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// The element at `pos` and the position after it (padding included).
fn element(buf: &[u8], pos: usize) -> Result<(Element<'_>, usize), MatError> {
    let missing =
        |end: usize| MatError::Truncated { offset: pos, needed: end.saturating_sub(buf.len()).max(1) };
    let first = u32_at(buf, pos).ok_or_else(|| missing(pos + 4))?;
    if first >> 16 != 0 {
        // Small data element: count and type share the first four bytes.
        let (ty, n) = (first & 0xffff, (first >> 16) as usize);
        if n > SMALL_DATA_MAX {
            return Err(MatError::BadElement { offset: pos, part: "small element", code: ty });
        }
        let data = buf.get(pos + 4..pos + 4 + n).ok_or_else(|| missing(pos + 4 + n))?;
        return Ok((Element { ty: first & 0xffff, data }, (pos + TAG_LEN).min(buf.len())));
    }
    let n = u32_at(buf, pos + 4).ok_or_else(|| missing(pos + TAG_LEN))? as usize;
    let start = pos + TAG_LEN;
    let end = start.checked_add(n).ok_or_else(|| missing(usize::MAX))?;
    let data = buf.get(start..end).ok_or_else(|| missing(end))?;
    // Compressed elements are not padded; everything else is, to 8 bytes.
    let next = if first == MI_COMPRESSED { end } else { end.saturating_add(7) & !7 };
    Ok((Element { ty: first, data }, next.min(buf.len())))
}

/// Parses one `miMATRIX` body (starting at `offset`) into `out`.
fn variable(body: &[u8], offset: usize, out: &mut MatFile) -> Result<(), MatError> {
    let sub = |p: usize| element(body, p).map_err(|e| shift(e, offset + TAG_LEN));
    let (flags, p) = sub(0)?;
    if flags.ty != MI_UINT32 || flags.data.len() < 4 {
        return Err(MatError::BadElement { offset, part: "array flags", code: flags.ty });
    }
    let word = u32_at(flags.data, 0).unwrap_or(0);
    let class = word & CLASS_MASK;
    let (dims_el, p) = sub(p)?;
    if dims_el.ty != MI_INT32 || dims_el.data.len() < 8 {
        return Err(MatError::BadElement { offset, part: "dimensions", code: dims_el.ty });
    }
    let dims: Vec<usize> = dims_el
        .data
        .chunks_exact(4)
        .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]).max(0) as usize)
        .collect();
    let (name_el, p) = sub(p)?;
    if !matches!(name_el.ty, MI_INT8 | MI_UINT8 | MI_UTF8) {
        return Err(MatError::BadElement { offset, part: "array name", code: name_el.ty });
    }
    let name = String::from_utf8_lossy(name_el.data).into_owned();
    let skip = |reason| SkippedVariable { name: name.clone(), class: class_name(class), reason };
    let Some(numeric) = NumericClass::from_class(class, word & FLAG_LOGICAL != 0) else {
        out.skipped.push(skip(SkipReason::NotNumeric));
        return Ok(());
    };
    if name.is_empty() {
        out.skipped.push(skip(SkipReason::Unnamed));
        return Ok(());
    }
    if dims.iter().skip(2).any(|&d| d != 1) {
        out.skipped.push(skip(SkipReason::NDimensional { dims }));
        return Ok(());
    }
    if word & FLAG_COMPLEX != 0 {
        out.skipped.push(skip(SkipReason::Complex));
        return Ok(());
    }
    let (rows, cols) = (dims[0], dims[1]);
    let expected = rows.saturating_mul(cols);
    let (real, _) = sub(p)?;
    let size = match real.ty {
        MI_INT8 | MI_UINT8 => 1,
        MI_INT16 | MI_UINT16 => 2,
        MI_INT32 | MI_UINT32 | MI_SINGLE => 4,
        MI_DOUBLE | MI_INT64 | MI_UINT64 => 8,
        code => return Err(MatError::BadElement { offset, part: "real part", code }),
    };
    // Checked against the bytes present before anything is allocated.
    if real.data.len() % size != 0 || real.data.len() / size != expected {
        return Err(MatError::DataLength { name, expected, found: real.data.len() });
    }
    let values = real.data.chunks_exact(size).map(|b| number(real.ty, b)).collect();
    out.matrices.push(Matrix { name, class: numeric, rows, cols, values });
    Ok(())
}

/// Makes a subelement's offset relative to the file (or inflated stream).
fn shift(e: MatError, by: usize) -> MatError {
    match e {
        MatError::Truncated { offset, needed } => MatError::Truncated { offset: offset + by, needed },
        MatError::BadElement { offset, part, code } => {
            MatError::BadElement { offset: offset + by, part, code }
        }
        other => other,
    }
}

/// One value of data type `ty`; `b` has exactly its size.
fn number(ty: u32, b: &[u8]) -> f64 {
    fn arr<const N: usize>(b: &[u8]) -> [u8; N] {
        let mut a = [0u8; N];
        a.copy_from_slice(&b[..N]);
        a
    }
    match ty {
        MI_INT8 => f64::from(i8::from_le_bytes(arr(b))),
        MI_UINT8 => f64::from(b[0]),
        MI_INT16 => f64::from(i16::from_le_bytes(arr(b))),
        MI_UINT16 => f64::from(u16::from_le_bytes(arr(b))),
        MI_INT32 => f64::from(i32::from_le_bytes(arr(b))),
        MI_UINT32 => f64::from(u32::from_le_bytes(arr(b))),
        MI_SINGLE => f64::from(f32::from_le_bytes(arr(b))),
        // 64-bit integers beyond 2^53 round; calibration data never gets there.
        MI_INT64 => i64::from_le_bytes(arr(b)) as f64,
        MI_UINT64 => u64::from_le_bytes(arr(b)) as f64,
        _ => f64::from_le_bytes(arr(b)),
    }
}

#[cfg(test)]
#[allow(clippy::panic)]
pub(crate) mod tests {
    use super::*;

    /// A data element with padding (the writer side of the format, for tests).
    pub(crate) fn el(ty: u32, data: &[u8]) -> Vec<u8> {
        let mut b = ty.to_le_bytes().to_vec();
        b.extend_from_slice(&(data.len() as u32).to_le_bytes());
        b.extend_from_slice(data);
        while b.len() % 8 != 0 {
            b.push(0);
        }
        b
    }

    /// A small data element (≤ 4 bytes).
    fn small(ty: u32, data: &[u8]) -> Vec<u8> {
        let mut b = (ty | ((data.len() as u32) << 16)).to_le_bytes().to_vec();
        b.extend_from_slice(data);
        b.resize(8, 0);
        b
    }

    pub(crate) fn header(endian: &[u8; 2]) -> Vec<u8> {
        let mut h = b"MATLAB 5.0 MAT-file, Platform: test".to_vec();
        h.resize(TEXT_LEN, b' ');
        h.extend_from_slice(&[0; 8]);
        h.extend_from_slice(&0x0100u16.to_le_bytes());
        h.extend_from_slice(endian);
        h
    }

    pub(crate) fn matrix(name: &str, flags: u32, dims: &[i32], real: Option<(u32, &[u8])>) -> Vec<u8> {
        let mut body = el(MI_UINT32, &[flags.to_le_bytes(), [0; 4]].concat());
        body.extend(el(MI_INT32, &dims.iter().flat_map(|d| d.to_le_bytes()).collect::<Vec<_>>()));
        body.extend(if name.len() <= 4 {
            small(MI_INT8, name.as_bytes())
        } else {
            el(MI_INT8, name.as_bytes())
        });
        if let Some((ty, data)) = real {
            body.extend(el(ty, data));
        }
        el(MI_MATRIX, &body)
    }

    fn compressed(element: &[u8]) -> Vec<u8> {
        let z = miniz_oxide::deflate::compress_to_vec_zlib(element, 6);
        let mut b = MI_COMPRESSED.to_le_bytes().to_vec();
        b.extend_from_slice(&(z.len() as u32).to_le_bytes());
        b.extend(z);
        b
    }

    #[test]
    fn reads_a_double_stored_as_uint8_and_keeps_column_major_order() {
        let mut f = header(b"IM");
        // [1 2 3; 4 5 6] stored compactly as miUINT8, class double (the spec's own example).
        f.extend(matrix("arr", 6, &[2, 3], Some((MI_UINT8, &[1, 4, 2, 5, 3, 6]))));
        let m = read(&f).expect("valid");
        let a = &m.matrices[0];
        assert_eq!((a.name.as_str(), a.class, a.rows, a.cols), ("arr", NumericClass::Double, 2, 3));
        assert_eq!(a.get(0, 1), Some(2.0));
        assert_eq!(a.get(1, 2), Some(6.0));
        assert_eq!(a.get(2, 0), None);
    }

    #[test]
    fn every_numeric_data_type_converts_to_f64() {
        let cases: [(u32, Vec<u8>); 10] = [
            (MI_INT8, (-3i8).to_le_bytes().to_vec()),
            (MI_UINT8, 250u8.to_le_bytes().to_vec()),
            (MI_INT16, (-300i16).to_le_bytes().to_vec()),
            (MI_UINT16, 60000u16.to_le_bytes().to_vec()),
            (MI_INT32, (-70000i32).to_le_bytes().to_vec()),
            (MI_UINT32, 4_000_000_000u32.to_le_bytes().to_vec()),
            (MI_SINGLE, 0.25f32.to_le_bytes().to_vec()),
            (MI_DOUBLE, (-1.5f64).to_le_bytes().to_vec()),
            (MI_INT64, (-(1i64 << 40)).to_le_bytes().to_vec()),
            (MI_UINT64, (1u64 << 50).to_le_bytes().to_vec()),
        ];
        let want = [-3.0, 250.0, -300.0, 60000.0, -70000.0, 4e9, 0.25, -1.5, -(2f64.powi(40)), 2f64.powi(50)];
        for ((ty, data), want) in cases.iter().zip(want) {
            let mut f = header(b"IM");
            f.extend(compressed(&matrix("x", 6, &[1, 1], Some((*ty, data)))));
            assert_eq!(read(&f).expect("valid").matrices[0].values, vec![want], "type {ty}");
        }
    }

    #[test]
    fn skips_non_numeric_variables_by_name_and_fails_when_nothing_is_left() {
        let mut f = header(b"IM");
        f.extend(matrix("st", 2, &[1, 1], None));
        f.extend(matrix("z", 6 | FLAG_COMPLEX, &[1, 1], None));
        f.extend(matrix("cube", 6, &[2, 2, 2], None));
        let err = read(&f).expect_err("no numeric variable");
        let MatError::NoNumericVariable { skipped } = &err else { panic!("{err:?}") };
        let kinds: Vec<_> = skipped.iter().map(|s| (s.name.as_str(), s.class, s.reason.clone())).collect();
        assert_eq!(
            kinds,
            vec![
                ("st", "struct", SkipReason::NotNumeric),
                ("z", "double", SkipReason::Complex),
                ("cube", "double", SkipReason::NDimensional { dims: vec![2, 2, 2] }),
            ]
        );
        assert!(err.to_string().contains("'st' is struct"));
        f.extend(matrix("ok", 9 | FLAG_LOGICAL, &[1, 2], Some((MI_UINT8, &[1, 0]))));
        let m = read(&f).expect("one numeric");
        assert_eq!(m.matrices[0].class, NumericClass::Logical);
        assert_eq!(m.skipped.len(), 3);
    }

    #[test]
    fn refuses_big_endian_v73_and_damaged_files_without_panicking() {
        assert_eq!(read(&header(b"MI")), Err(MatError::BigEndian));
        let mut v73 = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, HDF5 schema 1.00".to_vec();
        v73.resize(128, b' ');
        assert_eq!(read(&v73), Err(MatError::Hdf5));
        assert!(matches!(read(b"MATLAB 5.0 MAT-file"), Err(MatError::Truncated { offset: 0, .. })));
        assert_eq!(read(&header(b"IM")), Err(MatError::NoVariables));

        let mut f = header(b"IM");
        f.extend(matrix("x", 6, &[3, 1], Some((MI_DOUBLE, &[0; 24]))));
        for cut in HEADER_LEN + 1..f.len() {
            assert!(read(&f[..cut]).is_err(), "cut at {cut}");
        }
        // A claim of 2^31 × 2^31 values with 24 bytes present is refused before allocating.
        let mut huge = header(b"IM");
        huge.extend(matrix("x", 6, &[i32::MAX, i32::MAX], Some((MI_DOUBLE, &[0; 24]))));
        assert!(matches!(read(&huge), Err(MatError::DataLength { found: 24, .. })));
        // An element claiming 4 GiB in a short file.
        let mut claim = header(b"IM");
        claim.extend_from_slice(&MI_MATRIX.to_le_bytes());
        claim.extend_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(read(&claim), Err(MatError::Truncated { offset: 128, .. })));
        // A compressed variable that inflates beyond the limit, and one with a bad checksum.
        let mut bomb = header(b"IM");
        bomb.extend(compressed(&el(MI_MATRIX, &[0; 4096])));
        let failure = |r| match r {
            Err(MatError::Inflate { offset: 128, failure }) => Some(failure),
            _ => None,
        };
        assert_eq!(failure(read_limited(&bomb, 1000)), Some(InflateFailure::TooLarge));
        let n = bomb.len();
        bomb[n - 1] ^= 0xff;
        assert_eq!(failure(read(&bomb)), Some(InflateFailure::Corrupt));
        let mut z = miniz_oxide::deflate::compress_to_vec_zlib(&el(MI_MATRIX, &[7; 4096]), 6);
        z.truncate(z.len() / 2);
        let mut cut = header(b"IM");
        cut.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
        cut.extend_from_slice(&(z.len() as u32).to_le_bytes());
        cut.extend(z);
        assert_eq!(failure(read(&cut)), Some(InflateFailure::Truncated));
    }

    #[test]
    fn mutated_uncompressed_files_never_panic() {
        // Inside a compressed stream the checksum catches mutations; here they reach the parser.
        let mut f = header(b"IM");
        f.extend(matrix("acc", 6, &[3, 2], Some((MI_DOUBLE, &[0x40; 48]))));
        f.extend(matrix("st", 2, &[1, 1], None));
        f.extend(matrix("i", 12, &[1, 3], Some((MI_INT16, &[1, 0, 2, 0, 3, 0]))));
        let mut rng = crate::simulate::Rng::new(0x1234_5678);
        let mut next = || rng.next_u64();
        for _ in 0..20_000 {
            let mut g = f.clone();
            let at = HEADER_LEN + (next() as usize) % (g.len() - HEADER_LEN);
            g[at] = next() as u8;
            let _ = read(&g);
            let cut = (next() as usize) % g.len();
            let _ = read(&g[..cut]);
        }
    }

    #[test]
    fn to_samples_takes_columns_of_3xn_and_rows_of_nx3() {
        let m = |rows, cols| Matrix {
            name: "m".into(),
            class: NumericClass::Double,
            rows,
            cols,
            values: (0..rows * cols).map(|v| v as f64).collect(),
        };
        let s = m(3, 4).to_samples();
        assert_eq!((s.fields, s.len()), (3, 4));
        assert_eq!(s.record(1), Some(&[3.0, 4.0, 5.0][..]));
        let t = m(10, 3).to_samples();
        assert_eq!((t.fields, t.len()), (3, 10));
        // Row 1 of a column-major 10×3 matrix: elements 1, 11, 21.
        assert_eq!(t.record(1), Some(&[1.0, 11.0, 21.0][..]));
        let sq = m(6, 3).to_samples();
        assert_eq!((sq.fields, sq.len()), (6, 3));
        assert!(!m(2, 5).is_vector_table());
    }
}
