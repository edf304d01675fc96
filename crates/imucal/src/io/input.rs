//! One entry point for a file of samples: the format is recognised from the content, never
//! from the file name (students rename files, browsers drop extensions).
//!
//! | first bytes | format |
//! |---|---|
//! | `MWLOGV01` | [`mwlog`] old layout |
//! | `MWLOG` | [`mwlog`] timestamped layout |
//! | `ULog` 01 12 35 | [`ulog`]: a sensor topic ([`ulog::sensor_samples`]) |
//! | `0xA3 0x95 0x80` (a DataFlash `FMT`) | [`dataflash`]: `IMU` or `MAG` ([`dataflash::sensor_samples`]) |
//! | `MATLAB 5.0 MAT-file` | [`matfile`]: the first numeric variable with 3 or 6 rows or columns |
//! | text (no control bytes) | [`csv`] |
//! | UTF-16 byte-order mark | refused: save as CSV UTF-8 |
//!
//! Anything else is refused with the list of accepted formats.

use crate::io::{csv, dataflash, matfile, mwlog, ulog};
pub use crate::lang::Note;
use crate::samples::Samples;
use serde::Serialize;
use std::fmt;
use ts_rs::TS;

/// How many leading bytes decide whether a file is text.
const TEXT_PROBE: usize = 4096;
/// How many leading bytes an "unrecognised" message shows.
const SHOWN_BYTES: usize = 16;

/// The format a file was read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub enum Format {
    /// Binary logger, `MWLOGV01` layout.
    #[serde(rename = "MWLOGV01")]
    MwlogV01,
    /// Binary logger, timestamped `MWLOG` layout.
    #[serde(rename = "MWLOG")]
    MwlogTimestamped,
    /// MATLAB v5 MAT-file.
    #[serde(rename = "MAT")]
    Mat,
    /// Text table.
    #[serde(rename = "CSV")]
    Csv,
    /// PX4 ULog.
    #[serde(rename = "ULOG")]
    Ulog,
    /// ArduPilot DataFlash.
    #[serde(rename = "DATAFLASH")]
    DataFlash,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::MwlogV01 => "MWLOGV01",
            Format::MwlogTimestamped => "MWLOG",
            Format::Mat => "MAT",
            Format::Csv => "CSV",
            Format::Ulog => "ULOG",
            Format::DataFlash => "DATAFLASH",
        })
    }
}

/// A file of samples, read.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Loaded {
    /// The format recognised.
    pub format: Format,
    /// The samples.
    pub samples: Samples,
    /// The log header, for MWLOG files.
    pub header: Option<mwlog::Header>,
    /// The variable used, for MAT-files.
    pub variable: Option<String>,
    /// The topic read, for ULog and DataFlash files (its samples are `samples`).
    pub ulog: Option<ulog::TopicRead>,
    /// What the reader noticed but worked around.
    pub warnings: Vec<Note>,
}

/// Shape of a MAT-file variable, for the message when none fits.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
pub struct VariableShape {
    /// Name.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
}

crate::messages! {
    /// Why a file of samples cannot be loaded.
    #[derive(Debug, Clone, PartialEq)]
    pub enum LoadError about File impl Error {
        /// The binary logger's reader failed.
        Mwlog(mwlog::MwlogError),
        /// The MAT-file reader failed.
        Mat(matfile::MatError),
        /// The text reader failed.
        Csv(csv::CsvError),
        /// The ULog reader failed.
        #[cfg(feature = "logs")]
        Ulog(ulog::UlogError),
        /// The DataFlash reader failed.
        #[cfg(feature = "logs")]
        DataFlash(dataflash::DataFlashError),
        /// A flight log whose reader is not in this build (the page's first module): the caller
        /// loads the build that has it.
        #[cfg(not(feature = "logs"))]
        ReaderNotIncluded {
            /// "PX4 ULog" or "ArduPilot DataFlash".
            format: &'static str,
        } => "input.reader_not_included",
            en: "{format} logs are read by the lab's second module, which is not loaded here",
            zh: "{format} 日志由实验室的第二个模块读取，此处未载入该模块";
        /// Zero bytes.
        Empty => "input.empty",
            en: "the file is empty (0 bytes): choose the log file again, or copy it from the SD card again",
            zh: "文件为空（0 字节）：请重新选择日志文件，或从 SD 卡重新复制";
        /// Binary, but none of the accepted formats.
        Unrecognised {
            /// The first bytes in hex.
            first_bytes: String,
        } => "input.unrecognised",
            en: "the file's format is not recognised (it starts with {first_bytes}); accepted are the \
                Pixhawk binary logger's .bin (MWLOGV01 or MWLOG), PX4 ULog (.ulg), ArduPilot DataFlash \
                (.bin), MATLAB .mat (v5/v7) \
                and text tables (.csv, .txt) with 3, 6 or 9 columns, optionally after a time column",
            zh: "无法识别文件格式（开头为 {first_bytes}）；支持的格式有 Pixhawk 二进制记录器的 .bin\
                （MWLOGV01 或 MWLOG）、PX4 ULog（.ulg）、ArduPilot DataFlash（.bin）、MATLAB .mat（v5/v7）以及 3、6 或 9 列（前面可再有一列时间）的文本表格（.csv, .txt）";
        /// UTF-16 text (Excel's "Unicode text"), recognised by its byte-order mark.
        Utf16Text => "input.utf16_text",
            en: "the file is UTF-16 text (Excel's \"Unicode text\"); save it as \"CSV UTF-8\" or plain CSV and load that",
            zh: "文件是 UTF-16 文本（Excel 的“Unicode 文本”）；请另存为“CSV UTF-8”或普通 CSV 后再载入";
        /// A MAT-file whose numeric variables are none 3×N, 6×N, N×3 or N×6.
        NoVectorVariable {
            /// The numeric variables found.
            variables: Vec<VariableShape>,
        } => "input.no_vector_variable",
            let shapes = |is: &str, sep: &str| {
                variables.iter().map(|v| format!("{}{is}{}×{}", v.name, v.rows, v.cols)).collect::<Vec<_>>().join(sep)
            };
            let shapes_en = shapes(" is ", ", ");
            let shapes_zh = shapes(" 为 ", "，");
            en: "the .mat file has no variable with 3 or 6 rows or columns ({shapes_en}): save the samples as a 3×N matrix",
            zh: ".mat 文件中没有 3 行/列或 6 行/列的变量（{shapes_zh}）：请将样本保存为 3×N 矩阵",
            params { "variables" => shapes(" ", ", ") };
    }
}

/// True when the start of the file looks like text: no control bytes other than tab,
/// line breaks and form feed (bytes ≥ 0x80 are allowed: UTF-8 or a local code page).
fn looks_like_text(bytes: &[u8]) -> bool {
    bytes.iter().take(TEXT_PROBE).all(|&b| b >= 0x20 || matches!(b, b'\t' | b'\n' | b'\r' | 0x0c))
}

/// Reads a file of samples in any accepted format.
///
/// ```
/// use imucal::io::input::{load, Format};
///
/// let loaded = load(b"ax,ay,az\n0.1,-0.2,9.8\n0.0,9.8,0.3\n")?;
/// assert_eq!(loaded.format, Format::Csv);
/// assert_eq!(loaded.samples.vectors(0)[1].y, 9.8);
/// # Ok::<(), imucal::io::input::LoadError>(())
/// ```
pub fn load(bytes: &[u8]) -> Result<Loaded, LoadError> {
    load_with(bytes, &ulog::TopicChoice::default())
}

/// Reads a file of both inertial sensors, for the whole IMU: a ULog's accelerometer and
/// gyroscope as six fields ([`ulog::imu_samples`]); any other format as [`load`] reads it (a
/// DataFlash log's `IMU` messages and the course's 9-field log hold both already).
pub fn load_imu(bytes: &[u8]) -> Result<Loaded, LoadError> {
    if ulog::looks_like(bytes) {
        return load_ulog_imu(bytes);
    }
    load(bytes)
}

/// Reads a file of samples; a ULog's topic is chosen by `topic` (the sensor, and the topic
/// and instance when given), other formats ignore it.
pub fn load_with(bytes: &[u8], topic: &ulog::TopicChoice) -> Result<Loaded, LoadError> {
    if bytes.is_empty() {
        return Err(LoadError::Empty);
    }
    if ulog::looks_like(bytes) {
        return load_ulog(bytes, topic);
    }
    if dataflash::looks_like(bytes) {
        return load_dataflash(bytes, topic);
    }
    if mwlog::looks_like(bytes) {
        let log = mwlog::read(bytes)?;
        let format = match log.header.layout {
            mwlog::Layout::V01 => Format::MwlogV01,
            mwlog::Layout::Timestamped => Format::MwlogTimestamped,
        };
        return Ok(Loaded {
            format,
            samples: log.samples,
            header: Some(log.header),
            variable: None,
            ulog: None,
            warnings: log.warnings.iter().map(|w| Note::of(w)).collect(),
        });
    }
    if matfile::looks_like(bytes) {
        let file = matfile::read(bytes)?;
        let warnings = file.skipped.iter().map(|s| Note::of(&s.message())).collect();
        let Some(m) = file.matrices.iter().find(|m| m.is_vector_table()) else {
            let variables = file
                .matrices
                .iter()
                .map(|m| VariableShape { name: m.name.clone(), rows: m.rows, cols: m.cols })
                .collect();
            return Err(LoadError::NoVectorVariable { variables });
        };
        return Ok(Loaded {
            format: Format::Mat,
            samples: m.to_samples(),
            header: None,
            variable: Some(m.name.clone()),
            ulog: None,
            warnings,
        });
    }
    if bytes.starts_with(b"\xff\xfe") || bytes.starts_with(b"\xfe\xff") {
        return Err(LoadError::Utf16Text);
    }
    if looks_like_text(bytes) {
        let table = csv::read_table(bytes)?;
        return Ok(Loaded {
            format: Format::Csv,
            samples: table.samples,
            header: None,
            variable: None,
            ulog: None,
            warnings: table.notes,
        });
    }
    let first_bytes =
        bytes.iter().take(SHOWN_BYTES).map(|b| format!("{b:02x}")).collect::<Vec<_>>().join(" ");
    Err(LoadError::Unrecognised { first_bytes })
}

#[cfg(feature = "logs")]
fn load_ulog(bytes: &[u8], topic: &ulog::TopicChoice) -> Result<Loaded, LoadError> {
    let mut log = ulog::read(bytes)?;
    Ok(ulog_loaded(ulog::sensor_samples(&mut log, topic)?))
}

#[cfg(feature = "logs")]
fn load_ulog_imu(bytes: &[u8]) -> Result<Loaded, LoadError> {
    let mut log = ulog::read(bytes)?;
    Ok(ulog_loaded(ulog::imu_samples(&mut log, None)?))
}

#[cfg(feature = "logs")]
fn ulog_loaded(mut read: ulog::TopicRead) -> Loaded {
    let samples = std::mem::replace(&mut read.samples, Samples::new(0));
    Loaded {
        format: Format::Ulog,
        samples,
        header: None,
        variable: None,
        warnings: read.notes.clone(),
        ulog: Some(read),
    }
}

#[cfg(feature = "logs")]
fn load_dataflash(bytes: &[u8], topic: &ulog::TopicChoice) -> Result<Loaded, LoadError> {
    let log = dataflash::read(bytes)?;
    let mut read = dataflash::sensor_samples(&log, topic.sensor, topic.instance)?;
    let samples = std::mem::replace(&mut read.samples, Samples::new(0));
    Ok(Loaded {
        format: Format::DataFlash,
        samples,
        header: None,
        variable: None,
        warnings: read.notes.clone(),
        ulog: Some(read),
    })
}

#[cfg(not(feature = "logs"))]
fn load_ulog(_: &[u8], _: &ulog::TopicChoice) -> Result<Loaded, LoadError> {
    Err(LoadError::ReaderNotIncluded { format: "PX4 ULog" })
}

#[cfg(not(feature = "logs"))]
fn load_ulog_imu(_: &[u8]) -> Result<Loaded, LoadError> {
    Err(LoadError::ReaderNotIncluded { format: "PX4 ULog" })
}

#[cfg(not(feature = "logs"))]
fn load_dataflash(_: &[u8], _: &ulog::TopicChoice) -> Result<Loaded, LoadError> {
    Err(LoadError::ReaderNotIncluded { format: "ArduPilot DataFlash" })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn detects_by_content_and_delegates_errors() {
        assert_eq!(load(b""), Err(LoadError::Empty));
        let e = load(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR").expect_err("png");
        assert_eq!(e.code(), "input.unrecognised");
        assert!(e.to_string().contains("89 50 4e 47"), "{e}");
        assert!(e.to_string().contains(".mat"), "{e}");
        let csv = load(b"1 2 3\n4 5 6\n").expect("text");
        assert_eq!((csv.format, csv.samples.len()), (Format::Csv, 2));
        let bad = load(b"1 2 3\n4 x 6\n").expect_err("bad text");
        assert_eq!(bad.code(), "csv.not_a_number");
        assert_eq!(bad.zh(), csv::read(b"1 2 3\n4 x 6\n").expect_err("same").zh());
        assert_eq!(load(b"\xff\xfe1\x00,\x00"), Err(LoadError::Utf16Text));
        assert_eq!(load(b"MWLOGV01\x01").expect_err("short").code(), "mwlog.truncated");
        assert_eq!(Format::MwlogV01.to_string(), "MWLOGV01");
    }

    #[test]
    fn a_mat_file_without_vectors_names_its_variables() {
        use crate::io::matfile::tests::{header, matrix};
        let mut f = header(b"IM");
        f.extend(matrix("k", 6, &[1, 2], Some((9, &[0; 16]))));
        let e = load(&f).expect_err("1×2 only");
        assert_eq!(
            e,
            LoadError::NoVectorVariable {
                variables: vec![VariableShape { name: "k".into(), rows: 1, cols: 2 }]
            }
        );
        f.extend(matrix("st", 2, &[1, 1], None));
        f.extend(matrix("acc", 6, &[3, 1], Some((9, &[0; 24]))));
        let l = load(&f).expect("acc is 3×1");
        assert_eq!((l.format, l.variable.as_deref(), l.samples.fields), (Format::Mat, Some("acc"), 3));
        assert_eq!(l.warnings.len(), 1);
        assert_eq!(l.warnings[0].code, "mat.skipped_not_numeric");
        assert!(l.warnings[0].zh.contains("st"));
    }
}
