//! What the reader skips and why it refuses a file, in both languages.

use std::fmt;
use ts_rs::TS;

use serde::Serialize;

use crate::lang::Bilingual;

/// Why a variable was not read.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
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
#[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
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

/// How a compressed variable failed to inflate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum InflateFailure {
    /// The zlib stream ends early.
    Truncated,
    /// The stream is damaged (bad header, bad code, checksum mismatch).
    Corrupt,
    /// It inflates to more than [`MAX_INFLATED`](super::MAX_INFLATED) bytes.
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
