//! The board's side of a live session beside the IMU stream ([`BoardLink`]): its
//! parameters read on connect (AUTOPILOT_VERSION for the integer encoding, then the whole
//! list by [`ParamDownload`]), the calibration it applied to the stream (CAL_ACC0_*,
//! CAL_MAG0_* with ODIAG, ID and ROT, SENS_BOARD_ROT), and the write of new values
//! ([`ParamWrite`]), each shown as old → new first ([`PlanRow`]).
//!
//! The values the capture was taken with are frozen ([`BoardStatus::applied`]) the moment
//! the list is complete, when the download gives up, or at the first write, so that the echoes of a later
//! write never change what the capture must undo. Everything the board sent is in the
//! session's bytes, so a replay of them gathers the same values.

use serde::Serialize;
use ts_rs::TS;

use crate::lang::Note;
use crate::mavlink::param::ParamValueError;
use crate::mavlink::{
    BoardParam, DownloadOptions, DownloadState, Frame, Message, ParamDownload, ParamEncoding, ParamType,
    ParamWrite, Progress, WriteItem, WriteOptions, WriteReport,
};

/// The parameters the lab reads from a board: the calibration PX4 applies to the IMU
/// stream, the sensors' ids and rotations, the board's rotation.
pub fn calibration_names() -> Vec<String> {
    // PX4's names (`px4::acc_param_names`, which comes after this folder), instance 0.
    let axes = |sensor: &str, kinds: &[&str]| -> Vec<String> {
        kinds.iter().flat_map(|k| ["X", "Y", "Z"].map(|a| format!("CAL_{sensor}0_{a}{k}"))).collect()
    };
    let mut names = axes("ACC", &["OFF", "SCALE"]);
    names.push("CAL_ACC0_ID".into());
    names.extend(axes("MAG", &["OFF", "SCALE", "ODIAG"]));
    names.extend(["CAL_MAG0_ID".into(), "CAL_MAG0_ROT".into(), "SENS_BOARD_ROT".into()]);
    names
}

/// One row of a write, shown before it is confirmed.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct PlanRow {
    pub name: String,
    /// What the board holds now.
    pub old: f64,
    /// What it will hold: the value as the float32 (or integer) it stores.
    pub new: f64,
    /// MAV_PARAM_TYPE code.
    pub param_type: u8,
}

crate::messages! {
    /// Why a write cannot be made.
    #[derive(Debug, Clone, PartialEq)]
    pub enum BoardError about Link impl Error {
        /// The board has not reported this parameter (its list is not read yet, or it has none).
        Unknown { name: String } => "board.unknown_param",
            en: "the board has not reported {name}; read its parameters first (connect, and wait for the list)",
            zh: "飞控尚未报告 {name}；请先读取其参数（连接并等待参数列表）";
        /// A write is still running.
        Busy => "board.busy",
            en: "a write to the board is still running; wait for it to end",
            zh: "正在向飞控写入；请等待其结束";
        /// The value cannot travel as its type.
        Value(ParamValueError),
    }
}

/// The board's parameters, for the page's panel.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct BoardStatus {
    /// Where the download is.
    pub state: DownloadState,
    pub progress: Progress,
    /// "137 of 1,024 parameters", or what to do when the board never answered.
    pub note: Note,
    pub encoding: ParamEncoding,
    /// The [`calibration_names`] the board holds now, in that order, with their types.
    pub values: Vec<BoardParam>,
    /// The calibration the capture was taken with, frozen when the list was complete (or
    /// the download gave up); `None` before.
    pub applied: Option<Vec<BoardParam>>,
    /// The write in progress or the last one.
    pub write: Option<WriteReport>,
}

/// The parameter side of a live session (module docs).
#[derive(Debug, Clone)]
pub struct BoardLink {
    download: ParamDownload,
    applied: Option<Vec<BoardParam>>,
    write: Option<ParamWrite>,
    /// Messages to send that a received frame caused (the next PARAM_SET of a write).
    outbox: Vec<Message>,
    /// The time of the last call that gave one.
    now_ms: u64,
}

impl BoardLink {
    /// The link to system `sysid`, component `compid`.
    pub fn new(sysid: u8, compid: u8) -> Self {
        BoardLink {
            download: ParamDownload::new(sysid, compid, ParamEncoding::Bytewise, DownloadOptions::default()),
            applied: None,
            write: None,
            outbox: Vec::new(),
            now_ms: 0,
        }
    }

    /// The requests that start the download at `now_ms`.
    pub fn start(&mut self, now_ms: u64) -> Vec<Message> {
        self.now_ms = now_ms;
        self.download.start(now_ms)
    }

    /// Feeds a received frame (any: the download and the write pick theirs).
    pub fn push_frame(&mut self, frame: &Frame) {
        self.download.push_frame(frame, self.now_ms);
        if let Some(w) = &mut self.write {
            let next = w.push_frame(frame, self.now_ms);
            self.outbox.extend(next);
        }
        self.freeze();
    }

    fn freeze(&mut self) {
        if self.applied.is_none() && self.download.is_finished() {
            self.applied = Some(self.calibration());
        }
    }

    /// What to send at `now_ms`: re-requests of the download, the write's next or repeated
    /// PARAM_SET.
    pub fn poll(&mut self, now_ms: u64) -> Vec<Message> {
        self.now_ms = now_ms;
        let mut out = std::mem::take(&mut self.outbox);
        out.extend(self.download.poll(now_ms));
        if let Some(w) = &mut self.write {
            out.extend(w.poll(now_ms));
        }
        self.freeze();
        out
    }

    /// The [`calibration_names`] the board holds now.
    pub fn calibration(&self) -> Vec<BoardParam> {
        let params = self.download.params();
        calibration_names()
            .into_iter()
            .filter_map(|name| params.iter().rev().find(|p| p.name == name).cloned())
            .collect()
    }

    /// Every parameter received: the list in index order, then those outside it by name.
    pub fn params(&self) -> Vec<BoardParam> {
        self.download.params()
    }

    /// Old → new for each `(name, value)`, the value as the board will store it. Every name
    /// must be one the board reported.
    pub fn plan(&self, values: &[(String, f64)]) -> Result<Vec<PlanRow>, BoardError> {
        let params = self.download.params();
        let encoding = self.download.encoding();
        values
            .iter()
            .map(|(name, value)| {
                let p = params
                    .iter()
                    .rev()
                    .find(|p| &p.name == name)
                    .ok_or_else(|| BoardError::Unknown { name: name.clone() })?;
                let t = ParamType::from_code(p.param_type).unwrap_or(ParamType::Real32);
                let wire = crate::mavlink::param::encode_value(*value, t, encoding)?;
                let new = crate::mavlink::param::decode_value(wire, t, encoding);
                Ok(PlanRow { name: name.clone(), old: p.value, new, param_type: t.code() })
            })
            .collect()
    }

    /// Starts writing `values` (see [`plan`](Self::plan)) at `now_ms`: the first PARAM_SET.
    pub fn begin_write(&mut self, values: &[(String, f64)], now_ms: u64) -> Result<Vec<Message>, BoardError> {
        if self.write.as_ref().is_some_and(|w| !w.is_finished()) {
            return Err(BoardError::Busy);
        }
        let items = self
            .plan(values)?
            .into_iter()
            .map(|r| {
                WriteItem::new(
                    &r.name,
                    r.new,
                    ParamType::from_code(r.param_type).unwrap_or(ParamType::Real32),
                )
            })
            .collect();
        let (sysid, compid) = self.download.target();
        let mut w = ParamWrite::new(sysid, compid, self.download.encoding(), items, WriteOptions::default())?;
        // A write before the list was complete: what the capture was taken with is what the
        // board holds now, before the first PARAM_SET changes it.
        if self.applied.is_none() {
            self.applied = Some(self.calibration());
        }
        self.now_ms = now_ms;
        let first = w.start(now_ms);
        self.write = Some(w);
        Ok(first)
    }

    /// Ends a running write (the cable was pulled).
    pub fn stop_write(&mut self) {
        if let Some(w) = &mut self.write {
            w.stop();
        }
    }

    /// The panel's view.
    pub fn status(&self) -> BoardStatus {
        let state = self.download.state();
        let progress = self.download.progress();
        let note = match &state {
            DownloadState::NoAnswer => Note::of(&LinkNote::NoAnswer),
            DownloadState::Incomplete { missing } => {
                Note::of(&LinkNote::ParamsIncomplete { progress: progress.note(), missing: missing.len() })
            }
            _ => progress.note(),
        };
        BoardStatus {
            state,
            progress,
            note,
            encoding: self.download.encoding(),
            values: self.calibration(),
            applied: self.applied.clone(),
            write: self.write.as_ref().map(ParamWrite::report),
        }
    }
}

crate::messages! {
    /// How the board's parameters arrived.
    #[derive(Debug, Clone, PartialEq)]
    enum LinkNote about Link {
        /// No answer to the parameter requests.
        NoAnswer => "board.no_answer",
            en: "the board did not answer the parameter requests (3 tries): the capture works, but its CAL values must be entered by hand (from QGroundControl's parameter list)",
            zh: "飞控没有回应参数请求（已尝试 3 次）：采集照常进行，但 CAL 参数需要手动输入（取自 QGroundControl 的参数列表）";
        /// The download's `progress`, and `missing` parameters that never came.
        ParamsIncomplete { progress: Note, missing: usize } => "board.params_incomplete",
            let (progress_en, progress_zh) = (&progress.en, &progress.zh);
            en: "{progress_en}; {missing} did not arrive after 3 requests each: check the CAL values beside the fit",
            zh: "{progress_zh}；另有 {missing} 个参数请求 3 次仍未收到：请核对拟合旁的 CAL 参数",
            params { "missing" => *missing };
    }
}
