//! What the reader skips and why it refuses a file, in both languages.

use ts_rs::TS;

use serde::Serialize;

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

impl SkippedVariable {
    /// What the reader says about the variable, a warning of the file it was in.
    pub fn message(&self) -> SkippedMessage {
        let (name, class) = (self.name.clone(), self.class);
        match &self.reason {
            SkipReason::NotNumeric => SkippedMessage::NotNumeric { name, class },
            SkipReason::Complex => SkippedMessage::Complex { name, class },
            SkipReason::NDimensional { dims } => {
                SkippedMessage::NDimensional { name, class, dims: dims_text(dims) }
            }
            SkipReason::Unnamed => SkippedMessage::Unnamed { class },
        }
    }
}

crate::messages! {
    /// Why a variable was skipped, for the student ([`SkippedVariable::message`]).
    #[derive(Debug, Clone, PartialEq)]
    pub enum SkippedMessage about File {
        /// Not a numeric class.
        NotNumeric { name: String, class: &'static str } => "mat.skipped_not_numeric",
            en: "variable '{name}' is a {class}, not a numeric matrix; it was skipped \
                (save the numbers themselves, e.g. a 3×N double)",
            zh: "变量 '{name}' 是 {class} 类型，不是数值矩阵，已跳过（请直接保存数值，例如 3×N 的 double 矩阵）",
            params {};
        /// Complex numbers.
        Complex { name: String, class: &'static str } => "mat.skipped_complex",
            en: "variable '{name}' is complex {class}; it was skipped (save real(x))",
            zh: "变量 '{name}' 是复数 {class}，已跳过（请保存 real(x)）",
            params {};
        /// More than two dimensions; `dims` as written in the sentence (`2×3×4`).
        NDimensional { name: String, class: &'static str, dims: String } => "mat.skipped_n_dimensional",
            en: "variable '{name}' is a {dims} {class} array, not a matrix; it was skipped \
                (reshape it to 3×N)",
            zh: "变量 '{name}' 是 {dims} 的 {class} 数组，不是矩阵，已跳过（请 reshape 为 3×N）",
            params {};
        /// No name (MATLAB's subsystem data).
        Unnamed { class: &'static str } => "mat.skipped_unnamed",
            en: "an unnamed {class} element (MATLAB's internal data) was skipped",
            zh: "已跳过一个无名的 {class} 元素（MATLAB 内部数据）",
            params {};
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

crate::messages! {
    /// Why a MAT-file cannot be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum MatError about File impl Error {
        /// Not a Level 5 MAT-file.
        NotMat {
            /// The first bytes, escaped.
            found: String,
        } => "mat.not_mat",
            en: "the file starts with {found:?}, not \"MATLAB 5.0 MAT-file\": it is not a MATLAB v5 \
                .mat file (Level 4 files are not read either; save with save(..., '-v7'))",
            zh: "文件以 {found:?} 开头，而不是 \"MATLAB 5.0 MAT-file\"：它不是 MATLAB v5 的 .mat 文件\
                （也不读取 Level 4 文件；请用 save(..., '-v7') 保存）",
            params {};
        /// A v7.3 file, which is HDF5 inside.
        Hdf5 => "mat.hdf5",
            en: "this is a MATLAB v7.3 (HDF5) file, which is not read; re-save it with save(name, vars, '-v7')",
            zh: "这是 MATLAB v7.3（HDF5）文件，无法读取；请用 save(name, vars, '-v7') 重新保存";
        /// Written big-endian (`MI` endian indicator).
        BigEndian => "mat.big_endian",
            en: "this .mat file was written big-endian, which is not read; load and save it again \
                in MATLAB or Octave on a PC (save(..., '-v7'))",
            zh: "此 .mat 文件为大端字节序，无法读取；请在 PC 上用 MATLAB 或 Octave \
                载入后重新保存（save(..., '-v7')）";
        /// The file ends inside an element.
        Truncated {
            /// Where the element starts (in the inflated stream for compressed variables).
            offset: usize,
            /// Bytes missing.
            needed: usize,
        } => "mat.truncated",
            en: "the file ends inside a data element at byte {offset} ({needed} more bytes needed): \
                it was cut short; copy it again",
            zh: "文件在第 {offset} 字节处的数据元素内部结束（还缺 {needed} 字节）：文件被截断，请重新复制",
            params {};
        /// A subelement has a data type the format does not allow there.
        BadElement {
            /// Where the element starts.
            offset: usize,
            /// Which subelement ("array flags", "dimensions", "array name", "real part", "variable").
            part: &'static str,
            /// The data type found.
            code: u32,
        } => "mat.bad_element",
            en: "damaged .mat file: at byte {offset} the {part} has data type {code}; \
                re-save the file in MATLAB",
            zh: ".mat 文件已损坏：第 {offset} 字节处的 {part} 数据类型为 {code}；请在 MATLAB 中重新保存",
            params {};
        /// A compressed variable cannot be inflated.
        Inflate {
            /// Where the compressed element starts.
            offset: usize,
            /// What went wrong.
            failure: InflateFailure,
        } => "mat.inflate",
            en: "the compressed variable at byte {offset} cannot be decompressed ({failure:?}); \
                the file is damaged, or too large for the browser (limit 256 MiB); re-save it",
            zh: "第 {offset} 字节处的压缩变量无法解压（{failure:?}）：文件已损坏，或对浏览器来说太大\
                （上限 256 MiB）；请重新保存",
            params {};
        /// The real part does not hold `rows × cols` values.
        DataLength {
            /// The variable.
            name: String,
            /// `rows × cols` (saturating).
            expected: usize,
            /// Bytes of data present.
            found: usize,
        } => "mat.data_length",
            en: "variable '{name}' claims {expected} values but holds {found} bytes of data: \
                the file is damaged; re-save it",
            zh: "变量 '{name}' 声称有 {expected} 个数值，但只有 {found} 字节数据：文件已损坏，请重新保存",
            params {};
        /// No variables at all.
        NoVariables => "mat.no_variables",
            en: "the .mat file holds no variables: save the data, e.g. save('acc.mat', 'acc')",
            zh: ".mat 文件中没有变量：请保存数据，例如 save('acc.mat', 'acc')";
        /// Variables, but none numeric.
        NoNumericVariable {
            /// What was found instead.
            skipped: Vec<SkippedVariable>,
        } => "mat.no_numeric_variable",
            let what_en = skipped.iter().map(SkippedVariable::what_en).collect::<Vec<_>>().join(", ");
            let what_zh = skipped.iter().map(SkippedVariable::what_zh).collect::<Vec<_>>().join("，");
            en: "the .mat file holds no numeric matrix ({what_en}); save the samples as a 3×N or 6×N double",
            zh: ".mat 文件中没有数值矩阵（{what_zh}）；请将样本保存为 3×N 或 6×N 的 double 矩阵",
            params {};
    }
}
