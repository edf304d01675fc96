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

use serde::Serialize;
use ts_rs::TS;

use crate::io::mwlog::printable;
use crate::samples::Samples;

mod error;

pub use error::{InflateFailure, MatError, SkipReason, SkippedVariable};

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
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
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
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

/// The numeric matrices of a file and what was skipped.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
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
pub(crate) mod tests;
