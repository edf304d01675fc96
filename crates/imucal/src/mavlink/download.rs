//! Reading every parameter of a component: the download state machine of MAVLink's
//! parameter protocol (<https://mavlink.io/en/services/parameter.html#read_all>), pure: the
//! caller feeds it frames and the time, and sends the requests it returns.
//!
//! ```text
//! start ──PARAM_REQUEST_LIST──▶ board streams PARAM_VALUE(index i of count n)
//!   no answer for `timeout_ms`: the list is asked for again, at most `max_tries` times
//!   a silence of `timeout_ms` with indices missing: PARAM_REQUEST_READ for up to `batch`
//!     of them (fewest tries first), each index at most `max_tries` times
//!   all n received → Complete;  tries used up → Incomplete { missing }
//! ```
//!
//! Values are kept as received (the float and its type) and decoded with the encoding the
//! board announced ([`ParamEncoding`]): AUTOPILOT_VERSION's capabilities when a frame of it
//! has been seen, else the HEARTBEAT's autopilot, else the one given at the start. A
//! duplicate reply (the same index again, e.g. after a re-request that crossed the answer)
//! replaces the earlier one and is counted; replies in any order are filed by index; a
//! PARAM_VALUE with index 65535 (a parameter outside the list, or an answer by name) is
//! kept by name beside the list.
//!
//! ```
//! use imucal::mavlink::{DownloadOptions, Encoder, Message, ParamDownload, ParamEncoding, ParamId, ParamValue};
//!
//! let mut download = ParamDownload::new(1, 1, ParamEncoding::Bytewise, DownloadOptions::default());
//! let first = download.start(0);
//! assert!(matches!(first.as_slice(), [Message::ParamRequestList(_)]));
//! let mut board = Encoder { seq: 0, sysid: 1, compid: 1 };
//! for (index, name, value) in [(0u16, "CAL_ACC0_XOFF", -0.006f32), (1, "CAL_ACC0_YOFF", 0.2)] {
//!     if index == 1 {
//!         // The reply to index 1 is lost: after a second of silence it is asked for by index.
//!         let again = download.poll(1_500);
//!         assert!(matches!(again.as_slice(), [Message::ParamRequestRead(r)] if r.param_index == 1));
//!     }
//!     let reply = ParamValue {
//!         param_value: value,
//!         param_count: 2,
//!         param_index: index,
//!         param_id: ParamId::new(name).unwrap(),
//!         param_type: 9,
//!     };
//!     let frame = imucal::mavlink::decode_all(&board.encode(&Message::ParamValue(reply))).0.remove(0);
//!     download.push_frame(&frame, 100 + 1_500 * u64::from(index));
//! }
//! assert!(download.is_complete());
//! assert_eq!(download.progress().note().en, "2 of 2 parameters");
//! let params = download.params();
//! assert_eq!((params[0].name.as_str(), params[0].value), ("CAL_ACC0_XOFF", -0.006));
//! ```

use std::collections::BTreeMap;

use serde::Serialize;
use ts_rs::TS;

use super::decoder::Frame;
use super::messages::{Message, ParamId, ParamRequestList, ParamRequestRead, ParamValue};
use super::param::{decode_value, ParamEncoding, ParamType};
use crate::lang::Note;

/// PARAM_VALUE's `param_index` for a parameter that is not in the list.
pub const PARAM_INDEX_NONE: u16 = u16::MAX;

/// How patient the download is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct DownloadOptions {
    /// Silence after which the list, or the missing indices, are asked for again (ms): 1000.
    pub timeout_ms: u64,
    /// Requests per index (and for the list), the first one included: 3.
    pub max_tries: u32,
    /// PARAM_REQUEST_READs sent at once: 10, so a slow link is not flooded.
    pub batch: usize,
}

impl Default for DownloadOptions {
    fn default() -> Self {
        DownloadOptions { timeout_ms: 1000, max_tries: 3, batch: 10 }
    }
}

/// One parameter as the board sent it, decoded.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct BoardParam {
    /// The name.
    pub name: String,
    /// The value ([`decode_value`] with the download's encoding).
    pub value: f64,
    /// MAV_PARAM_TYPE code as received (outside 1–10 the value is read as a REAL32).
    pub param_type: u8,
    /// Index in the board's list ([`PARAM_INDEX_NONE`] for one outside it).
    pub index: u16,
    /// The float as received.
    pub raw: f32,
}

impl BoardParam {
    /// The parameter in a PARAM_VALUE, decoded with `encoding`.
    pub fn of(m: &ParamValue, encoding: ParamEncoding) -> BoardParam {
        let param_type = ParamType::from_code(m.param_type).unwrap_or(ParamType::Real32);
        BoardParam {
            name: m.param_id.name(),
            value: decode_value(m.param_value, param_type, encoding),
            param_type: m.param_type,
            index: m.param_index,
            raw: m.param_value,
        }
    }
}

/// Where the download is.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum DownloadState {
    /// Not started.
    Idle,
    /// The list was asked for; nothing came back yet.
    Listing,
    /// Values are coming in (or missing ones are being asked for again).
    Receiving,
    /// Every index arrived.
    Complete,
    /// The tries are used up with these indices still missing.
    Incomplete {
        /// The missing indices, ascending.
        missing: Vec<u16>,
    },
    /// No PARAM_VALUE came back to any PARAM_REQUEST_LIST.
    NoAnswer,
}

/// How far the download is: "137 of 1,024 parameters".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct Progress {
    /// Distinct indices received.
    pub received: usize,
    /// The board's count (`None` before the first PARAM_VALUE).
    pub count: Option<u16>,
    /// Replies for an index already received.
    pub duplicates: usize,
    /// PARAM_REQUEST_READs sent.
    pub rereads: usize,
}

impl Progress {
    /// The line the page shows: `{code: "params.progress", en: "137 of 1,024 parameters", …}`.
    pub fn note(&self) -> Note {
        let received = self.received;
        Note::of(&match self.count {
            Some(count) => DownloadNote::Progress { received, count },
            None => DownloadNote::Waiting { received },
        })
    }
}

/// `1024` as `1,024`.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The download of one component's parameters (module docs).
#[derive(Debug, Clone)]
pub struct ParamDownload {
    target: (u8, u8),
    options: DownloadOptions,
    /// Encoding given at the start, from HEARTBEAT, from AUTOPILOT_VERSION: the last known wins.
    given: ParamEncoding,
    from_heartbeat: Option<ParamEncoding>,
    from_capabilities: Option<ParamEncoding>,
    started: bool,
    count: Option<u16>,
    /// By index: the last reply.
    values: Vec<Option<ParamValue>>,
    /// Replies outside the list, the last one per name.
    extra: BTreeMap<[u8; 16], ParamValue>,
    received: usize,
    duplicates: usize,
    rereads: usize,
    list_tries: u32,
    /// Read requests sent per index.
    tries: Vec<u32>,
    /// Time of the last request or reply.
    last_activity_ms: u64,
    gave_up: bool,
}

impl ParamDownload {
    /// A download from system `target_system`, component `target_component`, decoding
    /// integers with `encoding` until the board says otherwise.
    pub fn new(
        target_system: u8,
        target_component: u8,
        encoding: ParamEncoding,
        options: DownloadOptions,
    ) -> Self {
        ParamDownload {
            target: (target_system, target_component),
            options: DownloadOptions {
                max_tries: options.max_tries.max(1),
                batch: options.batch.max(1),
                ..options
            },
            given: encoding,
            from_heartbeat: None,
            from_capabilities: None,
            started: false,
            count: None,
            values: Vec::new(),
            extra: BTreeMap::new(),
            received: 0,
            duplicates: 0,
            rereads: 0,
            list_tries: 0,
            tries: Vec::new(),
            last_activity_ms: 0,
            gave_up: false,
        }
    }

    /// Starts at time `now_ms`: the PARAM_REQUEST_LIST to send.
    pub fn start(&mut self, now_ms: u64) -> Vec<Message> {
        self.started = true;
        self.list_tries = 1;
        self.last_activity_ms = now_ms;
        vec![self.request_list()]
    }

    fn request_list(&self) -> Message {
        let (target_system, target_component) = self.target;
        Message::ParamRequestList(ParamRequestList { target_system, target_component })
    }

    /// The system and component whose parameters these are.
    pub fn target(&self) -> (u8, u8) {
        self.target
    }

    /// The encoding values are decoded with.
    pub fn encoding(&self) -> ParamEncoding {
        self.from_capabilities.or(self.from_heartbeat).unwrap_or(self.given)
    }

    /// Feeds a frame received at `now_ms`: PARAM_VALUE from the target, and its HEARTBEAT
    /// and AUTOPILOT_VERSION for the encoding; anything else is ignored. True when the frame
    /// was a PARAM_VALUE of the target.
    pub fn push_frame(&mut self, frame: &Frame, now_ms: u64) -> bool {
        if (frame.sysid, frame.compid) != self.target {
            return false;
        }
        match &frame.message {
            Message::Heartbeat(h) => {
                self.from_heartbeat = Some(ParamEncoding::for_autopilot(h.autopilot));
                false
            }
            Message::AutopilotVersion(v) => {
                if let Some(e) = ParamEncoding::from_capabilities(v.capabilities) {
                    self.from_capabilities = Some(e);
                }
                false
            }
            Message::ParamValue(v) => {
                self.push_value(v, now_ms);
                true
            }
            _ => false,
        }
    }

    /// Feeds one PARAM_VALUE of the target received at `now_ms`.
    pub fn push_value(&mut self, v: &ParamValue, now_ms: u64) {
        self.last_activity_ms = now_ms;
        if v.param_index == PARAM_INDEX_NONE || v.param_index >= v.param_count {
            self.keep_extra(v);
            return;
        }
        if self.count.is_none() {
            self.count = Some(v.param_count);
            self.values = vec![None; usize::from(v.param_count)];
            self.tries = vec![0; usize::from(v.param_count)];
        }
        let Some(slot) = self.values.get_mut(usize::from(v.param_index)) else {
            // A count that changed under way: keep the value by name.
            self.keep_extra(v);
            return;
        };
        if slot.is_some() {
            self.duplicates += 1;
        } else {
            self.received += 1;
        }
        *slot = Some(*v);
    }

    fn keep_extra(&mut self, v: &ParamValue) {
        self.extra.insert(v.param_id.0, *v);
    }

    /// What to send at time `now_ms` (call it often, e.g. every 100 ms): nothing while
    /// replies keep coming, the list or a batch of PARAM_REQUEST_READs after a silence of
    /// `timeout_ms`.
    pub fn poll(&mut self, now_ms: u64) -> Vec<Message> {
        if !self.started || self.gave_up || self.is_complete() {
            return Vec::new();
        }
        if now_ms.saturating_sub(self.last_activity_ms) < self.options.timeout_ms {
            return Vec::new();
        }
        if self.count.is_none() {
            if self.list_tries >= self.options.max_tries {
                self.gave_up = true;
                return Vec::new();
            }
            self.list_tries += 1;
            self.last_activity_ms = now_ms;
            return vec![self.request_list()];
        }
        // Fewest tries first, then by index: every index gets its turn (one pass per try
        // count rather than a sort, whose code the module would carry for this alone).
        let mut missing: Vec<usize> = Vec::new();
        for tries in 0..self.options.max_tries {
            for i in 0..self.values.len() {
                if missing.len() < self.options.batch
                    && self.values.get(i).is_some_and(Option::is_none)
                    && self.tries.get(i) == Some(&tries)
                {
                    missing.push(i);
                }
            }
        }
        if missing.is_empty() {
            self.gave_up = true;
            return Vec::new();
        }
        self.last_activity_ms = now_ms;
        let (target_system, target_component) = self.target;
        missing
            .into_iter()
            .map(|i| {
                if let Some(t) = self.tries.get_mut(i) {
                    *t += 1;
                }
                self.rereads += 1;
                Message::ParamRequestRead(ParamRequestRead {
                    param_index: i16::try_from(i).unwrap_or(i16::MAX),
                    target_system,
                    target_component,
                    param_id: ParamId::default(),
                })
            })
            .collect()
    }

    /// True when every index of the board's list arrived.
    pub fn is_complete(&self) -> bool {
        self.count.is_some() && self.received == self.values.len()
    }

    /// Where the download is.
    pub fn state(&self) -> DownloadState {
        if !self.started {
            DownloadState::Idle
        } else if self.is_complete() {
            DownloadState::Complete
        } else if self.count.is_none() {
            if self.gave_up {
                DownloadState::NoAnswer
            } else {
                DownloadState::Listing
            }
        } else if self.gave_up {
            DownloadState::Incomplete { missing: self.missing() }
        } else {
            DownloadState::Receiving
        }
    }

    /// True when nothing more will be asked for (complete, incomplete, or no answer).
    pub fn is_finished(&self) -> bool {
        self.is_complete() || self.gave_up
    }

    /// The indices not received yet.
    pub fn missing(&self) -> Vec<u16> {
        self.values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_none())
            .filter_map(|(i, _)| u16::try_from(i).ok())
            .collect()
    }

    /// Counts so far.
    pub fn progress(&self) -> Progress {
        Progress {
            received: self.received,
            count: self.count,
            duplicates: self.duplicates,
            rereads: self.rereads,
        }
    }

    /// The parameters received, decoded with [`encoding`](Self::encoding): the list in
    /// index order, then those outside it by name.
    pub fn params(&self) -> Vec<BoardParam> {
        let encoding = self.encoding();
        self.values.iter().flatten().chain(self.extra.values()).map(|v| BoardParam::of(v, encoding)).collect()
    }
}

crate::messages! {
    /// How far a parameter download is.
    #[derive(Debug, Clone, PartialEq)]
    enum DownloadNote about Link {
        /// Some of the board's `count` parameters received.
        Progress { received: usize, count: u16 } => "params.progress",
            let (received, total) = (thousands(*received as u64), thousands(u64::from(*count)));
            en: "{received} of {total} parameters",
            zh: "已读取 {received} / {total} 个参数";
        /// No answer yet.
        Waiting { received: usize } => "params.waiting",
            en: "asking the board for its parameters…",
            zh: "正在向飞控请求参数…";
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mavlink::{decode_all, Encoder, Heartbeat};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A board with `n` parameters: P0 … P{n−1}, an INT32 −k for index k.
    fn value(k: u16, n: u16) -> ParamValue {
        ParamValue {
            param_value: f32::from_bits((-i32::from(k)) as u32),
            param_count: n,
            param_index: k,
            param_id: ParamId::new(&format!("P{k}")).expect("short name"),
            param_type: ParamType::Int32.code(),
        }
    }

    fn reads(messages: &[Message]) -> Vec<i16> {
        messages
            .iter()
            .map(|m| match m {
                Message::ParamRequestRead(r) => r.param_index,
                other => panic!("not a read: {other:?}"),
            })
            .collect()
    }

    fn check_values(d: &ParamDownload, n: u16) {
        let params = d.params();
        assert_eq!(params.len(), usize::from(n));
        for (k, p) in params.iter().enumerate() {
            assert_eq!((p.name.clone(), p.value, p.index as usize), (format!("P{k}"), -(k as f64), k));
        }
    }

    #[test]
    fn out_of_order_and_duplicated_replies_complete_the_list() {
        let n = 40;
        let mut d = ParamDownload::new(1, 1, ParamEncoding::Bytewise, DownloadOptions::default());
        assert_eq!(d.state(), DownloadState::Idle);
        assert!(d.poll(5_000).is_empty(), "nothing before the start");
        d.start(0);
        assert_eq!(d.state(), DownloadState::Listing);
        let mut order: Vec<u16> = (0..n).collect();
        let mut rng = crate::simulate::Rng::new(13);
        for i in (1..order.len()).rev() {
            order.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        for (t, &k) in order.iter().enumerate() {
            d.push_value(&value(k, n), 10 * t as u64);
            if t % 7 == 0 {
                d.push_value(&value(k, n), 10 * t as u64 + 1);
            }
            assert!(d.poll(10 * t as u64 + 5).is_empty(), "no re-request while replies keep coming");
        }
        assert!(d.is_complete());
        assert_eq!(d.state(), DownloadState::Complete);
        let p = d.progress();
        assert_eq!((p.received, p.count, p.duplicates, p.rereads), (40, Some(40), 6, 0));
        check_values(&d, n);
        assert!(d.poll(1_000_000).is_empty());
    }

    #[test]
    fn lost_replies_are_asked_for_by_index_in_batches() {
        let n = 30;
        let options = DownloadOptions { timeout_ms: 500, max_tries: 3, batch: 4 };
        let mut d = ParamDownload::new(1, 1, ParamEncoding::Bytewise, options);
        d.start(0);
        let lost: Vec<u16> = vec![0, 3, 4, 5, 9, 17, 29];
        for k in (0..n).filter(|k| !lost.contains(k)) {
            d.push_value(&value(k, n), 100);
        }
        assert_eq!(d.progress().note().en, "23 of 30 parameters");
        assert!(d.poll(599).is_empty(), "not before the timeout");
        assert_eq!(reads(&d.poll(600)), [0, 3, 4, 5]);
        assert!(d.poll(1_000).is_empty());
        // Two of the four answer; then the next batch, fewest tries first.
        d.push_value(&value(3, n), 1_050);
        d.push_value(&value(5, n), 1_060);
        assert_eq!(reads(&d.poll(1_560)), [9, 17, 29, 0]);
        for k in [9, 17, 29, 0, 4] {
            d.push_value(&value(k, n), 1_600);
        }
        assert_eq!(d.state(), DownloadState::Complete);
        check_values(&d, n);
        assert_eq!(d.progress().rereads, 8);
    }

    #[test]
    fn the_tries_are_bounded_and_the_missing_indices_named() {
        let n = 10;
        let options = DownloadOptions { timeout_ms: 100, max_tries: 3, batch: 10 };
        let mut d = ParamDownload::new(1, 1, ParamEncoding::Bytewise, options);
        d.start(0);
        for k in (0..n).filter(|&k| k != 2 && k != 7) {
            d.push_value(&value(k, n), 10);
        }
        let mut sent = Vec::new();
        let mut t = 10;
        while !d.is_finished() {
            t += 100;
            sent.extend(reads(&d.poll(t)));
            assert!(t < 10_000, "the download must end");
        }
        // Each missing index asked for exactly max_tries times, then given up.
        assert_eq!(sent, [2, 7, 2, 7, 2, 7]);
        assert_eq!(d.state(), DownloadState::Incomplete { missing: vec![2, 7] });
        assert_eq!(d.params().len(), 8);
        assert!(d.poll(t + 1_000).is_empty());
    }

    #[test]
    fn a_silent_board_gets_the_list_request_max_tries_times() {
        let mut d = ParamDownload::new(1, 1, ParamEncoding::Bytewise, DownloadOptions::default());
        let mut lists = d.start(0).len();
        for t in (100..10_000).step_by(100) {
            lists += d.poll(t).iter().filter(|m| matches!(m, Message::ParamRequestList(_))).count();
        }
        assert_eq!(lists, 3);
        assert_eq!(d.state(), DownloadState::NoAnswer);
        assert_eq!(d.progress().note().code, "params.waiting");
    }

    #[test]
    fn frames_of_other_components_are_ignored_and_the_board_sets_the_encoding() {
        let mut d = ParamDownload::new(1, 1, ParamEncoding::CCast, DownloadOptions::default());
        d.start(0);
        let mut board = Encoder { seq: 0, sysid: 1, compid: 1 };
        let mut camera = Encoder { seq: 0, sysid: 1, compid: 100 };
        let bytes = [
            camera.encode(&Message::ParamValue(value(0, 1))),
            board.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor())),
            board.encode(&Message::ParamValue(value(0, 1))),
        ]
        .concat();
        let frames = decode_all(&bytes).0;
        let taken: Vec<bool> = frames.iter().map(|f| d.push_frame(f, 5)).collect();
        assert_eq!(taken, [false, false, true]);
        // PX4's heartbeat: byte-wise, so the INT32 0 is 0 (it would be 0 C-cast too).
        assert_eq!(d.encoding(), ParamEncoding::Bytewise);
        assert!(d.is_complete());
        assert_eq!(thousands(1024), "1,024");
        assert_eq!(thousands(1_234_567), "1,234,567");
        assert_eq!(thousands(999), "999");
        let note = Progress { received: 137, count: Some(1024), duplicates: 0, rereads: 0 }.note();
        assert_eq!(
            (note.en.as_str(), note.zh.as_str()),
            ("137 of 1,024 parameters", "已读取 137 / 1,024 个参数")
        );
    }

    #[test]
    fn answers_outside_the_list_are_kept_by_name() {
        let mut d = ParamDownload::new(1, 1, ParamEncoding::Bytewise, DownloadOptions::default());
        d.start(0);
        let mut v = value(0, 2);
        v.param_index = PARAM_INDEX_NONE;
        v.param_id = ParamId::new("SENS_BOARD_ROT").expect("short name");
        d.push_value(&v, 1);
        assert_eq!(d.progress().count, None);
        d.push_value(&value(0, 2), 2);
        d.push_value(&value(1, 2), 3);
        let names: Vec<String> = d.params().into_iter().map(|p| p.name).collect();
        assert_eq!(names, ["P0", "P1", "SENS_BOARD_ROT"]);
    }
}
