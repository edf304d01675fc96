//! The board's parameters as a recording carries them: the PARAM_VALUE messages of a
//! `.tlog` or raw MAVLink dump, gathered by the same [`ParamDownload`] a live link uses
//! (filed by index, the last value of each name kept, integers decoded as the board's
//! AUTOPILOT_VERSION or HEARTBEAT says), as the [`ParamSet`] a `.params` file gives.
//! `calib params` prints it as a QGroundControl file, and `calib fit --params` takes a
//! recording where it takes a `.params` file ([`read_param_file`]).

use serde::Serialize;
use ts_rs::TS;

use crate::io::params::{self, ParamSet, ParamsError, MAV_PARAM_TYPE_REAL32};
use crate::io::tlog::{self, TlogRead};
use crate::lang::Note;
use crate::mavlink::{DownloadOptions, Message, ParamDownload, ParamEncoding};

/// The parameters found in a recording.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct RecordingParams {
    /// By name, with their MAV_PARAM_TYPE.
    pub params: ParamSet,
    /// The component that sent them.
    pub sysid: u8,
    /// Its component id.
    pub compid: u8,
    /// How its integers were decoded.
    pub encoding: ParamEncoding,
    /// The board's parameter count (`None` when only answers outside the list were seen).
    pub count: Option<u16>,
    /// Indices of the board's list the recording does not hold.
    pub missing: Vec<u16>,
    /// What the student should know (an incomplete list, values that are not numbers).
    pub warnings: Vec<Note>,
}

/// The PARAM_VALUE messages of a decoded recording, from the first component that sent
/// one; `None` when there is none. Without AUTOPILOT_VERSION or HEARTBEAT from that
/// component, integers are read byte-wise, as PX4 sends them.
pub fn recording_params(read: &TlogRead) -> Option<RecordingParams> {
    let first = read.frames.iter().find(|f| matches!(f.frame.message, Message::ParamValue(_)))?;
    let (sysid, compid) = (first.frame.sysid, first.frame.compid);
    let mut download = ParamDownload::new(sysid, compid, ParamEncoding::Bytewise, DownloadOptions::default());
    for (k, timed) in read.frames.iter().enumerate() {
        download.push_frame(&timed.frame, k as u64);
    }
    let mut set = ParamSet::new();
    let mut warnings = Vec::new();
    for p in download.params() {
        if !p.value.is_finite() {
            warnings.push(Note::of(&RecordingNote::NotANumber { name: p.name.clone(), value: p.value }));
            continue;
        }
        let mav_type = if (1..=10).contains(&p.param_type) { p.param_type } else { MAV_PARAM_TYPE_REAL32 };
        set.insert_typed(&p.name, p.value, mav_type);
    }
    let progress = download.progress();
    let missing = download.missing();
    if let (Some(count), false) = (progress.count, missing.is_empty()) {
        let list: Vec<String> = missing.iter().take(20).map(u16::to_string).collect();
        let missing = list.join(", ") + if missing.len() > 20 { ", …" } else { "" };
        warnings.push(Note::of(&RecordingNote::Incomplete { received: progress.received, count, missing }));
    }
    Some(RecordingParams {
        params: set,
        sysid,
        compid,
        encoding: download.encoding(),
        count: progress.count,
        missing,
        warnings,
    })
}

crate::messages! {
    /// Why no parameters could be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum BoardParamsError about Link impl Error {
        /// A MAVLink recording without a single PARAM_VALUE.
        NoParamValues {
            /// Good frames in it.
            frames: u64,
        } => "board.no_param_values",
            en: "the recording holds {frames} MAVLink frames but no PARAM_VALUE: record the link while \
                QGroundControl or the lab reads the board's parameters, or give a .params file",
            zh: "该记录有 {frames} 个 MAVLink 帧，但没有 PARAM_VALUE：请在 QGroundControl 或本实验读取飞控参数时记录链路，\
                或给出 .params 文件";
        /// Neither a recording nor a parameter file.
        Params(ParamsError),
    }
}

/// The parameters in a `.params` file (any layout [`params::read`] accepts) or in the
/// PARAM_VALUE messages of a `.tlog` or raw MAVLink recording.
pub fn read_param_file(bytes: &[u8]) -> Result<RecordingParams, BoardParamsError> {
    match params::read(bytes) {
        Ok(set) => Ok(RecordingParams {
            params: set,
            sysid: 1,
            compid: 1,
            encoding: ParamEncoding::Bytewise,
            count: None,
            missing: Vec::new(),
            warnings: Vec::new(),
        }),
        Err(e @ (ParamsError::BinaryLog { format: "tlog" } | ParamsError::NotText)) => {
            let read = tlog::decode(bytes);
            if read.stats.good_frames == 0 {
                return Err(e.into());
            }
            recording_params(&read).ok_or(BoardParamsError::NoParamValues { frames: read.stats.good_frames })
        }
        Err(e) => Err(e.into()),
    }
}

crate::messages! {
    /// What was wrong with the parameters of a recording.
    #[derive(Debug, Clone, PartialEq)]
    enum RecordingNote about Link {
        /// A parameter whose value is NaN or infinite.
        NotANumber { name: String, value: f64 } => "board.not_a_number",
            en: "{name} is not a number in the recording ({value}); it is left out",
            zh: "记录中的 {name} 不是数值（{value}）；已略去",
            params { "name" => name.as_str() };
        /// Some of the board's parameters are not in the recording; `missing` lists the
        /// first indices.
        Incomplete { received: usize, count: u16, missing: String } => "board.incomplete",
            let (received, list) = (received, missing);
            en: "the recording holds {received} of the board's {count} parameters (missing indices {list}): \
                the values it has are used",
            zh: "记录中只有飞控 {count} 个参数中的 {received} 个（缺少索引 {list}）：使用已有的数值",
            params { "received" => *received, "count" => *count };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;
    use crate::mavlink::{Encoder, Heartbeat, ParamId, ParamType, ParamValue};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn value(name: &str, v: f32, t: ParamType, index: u16, count: u16) -> Message {
        Message::ParamValue(ParamValue {
            param_value: v,
            param_count: count,
            param_index: index,
            param_id: ParamId::new(name).unwrap(),
            param_type: t.code(),
        })
    }

    #[test]
    fn a_raw_dump_gives_the_last_value_of_each_parameter_and_names_what_is_missing() {
        let mut board = Encoder { seq: 0, sysid: 1, compid: 1 };
        let minus_one = f32::from_bits(u32::MAX);
        let bytes = [
            board.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor())),
            board.encode(&value("CAL_MAG0_ROT", minus_one, ParamType::Int32, 1, 4)),
            board.encode(&value("CAL_ACC0_XOFF", -0.006, ParamType::Real32, 0, 4)),
            board.encode(&value("CAL_ACC0_XOFF", -0.25, ParamType::Real32, 0, 4)),
            board.encode(&value("SENS_BOARD_ROT", f32::from_bits(2), ParamType::Int32, 3, 4)),
        ]
        .concat();
        let p = read_param_file(&bytes).unwrap();
        assert_eq!(p.encoding, ParamEncoding::Bytewise);
        assert_eq!(p.params.get("CAL_ACC0_XOFF"), Some(-0.25), "a later echo wins");
        assert_eq!(p.params.param("CAL_MAG0_ROT").map(|q| (q.value, q.mav_type)), Some((-1.0, 6)));
        assert_eq!(p.params.get("SENS_BOARD_ROT"), Some(2.0));
        assert_eq!(p.missing, [2]);
        assert_eq!(p.warnings.len(), 1);
        assert_eq!(p.warnings[0].code, "board.incomplete");
        assert!(p.warnings[0].en.contains("3 of the board's 4"), "{}", p.warnings[0].en);
        // Written as QGroundControl's file, it reads back the same.
        let text = params::write(&p.params);
        assert!(text.contains("1\t1\tCAL_MAG0_ROT\t-1\t6\n"), "{text}");
        assert_eq!(params::read(text.as_bytes()), Ok(p.params.clone()));
    }

    #[test]
    fn a_recording_without_parameters_and_a_text_file_say_so() {
        let mut board = Encoder { seq: 0, sysid: 1, compid: 1 };
        let hb = board.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor()));
        assert_eq!(read_param_file(&hb), Err(BoardParamsError::NoParamValues { frames: 1 }));
        let e = read_param_file(&hb).unwrap_err();
        assert_eq!(e.code(), "board.no_param_values");
        assert!(e.zh().contains("PARAM_VALUE"));
        let p = read_param_file(b"1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n").unwrap();
        assert_eq!(p.params.get("CAL_ACC0_XOFF"), Some(-0.006));
        assert_eq!(read_param_file(b"\x00\x01garbage").unwrap_err().code(), "params.not_text");
    }

    #[test]
    fn a_simulated_session_carries_the_cal_values_its_board_applied() {
        for mag in [false, true] {
            let (recording, truth) = crate::simulate::session_tlog(7, mag).unwrap();
            let p = read_param_file(&recording).unwrap();
            assert!(p.warnings.is_empty() && p.missing.is_empty(), "{:?}", p.warnings);
            assert_eq!((p.sysid, p.compid, p.encoding), (1, 1, ParamEncoding::Bytewise));
            let board = crate::simulate::board_params(&truth);
            assert_eq!(p.count, Some(board.len() as u16));
            assert_eq!(p.params.len(), board.len());
            for (name, value, _) in board {
                // What the board stores is the float32, read as its shortest decimal.
                assert_eq!(p.params.get(&name), Some(value), "{name}");
            }
            for (name, value) in truth.cal.to_params() {
                assert_eq!(p.params.get(&name), Some(value), "{name}");
            }
            assert_eq!(p.params.param("CAL_MAG0_ROT").map(|q| (q.value, q.mav_type)), Some((-1.0, 6)));
        }
    }
}
