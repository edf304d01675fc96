//! Writing parameters to a component: PARAM_SET one at a time, each confirmed by the
//! PARAM_VALUE the board echoes (<https://mavlink.io/en/services/parameter.html#write>),
//! pure like [`ParamDownload`](super::ParamDownload): the caller feeds it frames and the
//! time, and sends the messages it returns.
//!
//! ```text
//! start ──PARAM_SET(item 0)──▶ board stores it, echoes PARAM_VALUE(name, stored value)
//!   echo equal (as the float32 the board stores; integers per the encoding) → Written, next item
//!   echo different, or no echo for `timeout_ms` → PARAM_SET again, at most `max_tries` in all
//!   tries used up → that item Failed, and the write stops there (the rest are not sent)
//!   stop() (a pulled cable, the student) → the item in flight and the rest are not written
//! ```
//!
//! The write stops at the first failure rather than carrying on, so that a board is never
//! left with a calibration mixed from two fits beyond the one parameter in doubt; the
//! report says exactly which were written, and the old values can be written back. An echo
//! of a parameter other than the one in flight (a late echo of an earlier item, another
//! ground station's change) is ignored.
//!
//! ```
//! use imucal::mavlink::{decode_all, Encoder, Message, ParamEncoding, ParamType, ParamValue, ParamWrite, WriteItem, WriteOptions};
//!
//! let items = vec![WriteItem::new("CAL_ACC0_XOFF", -0.0168, ParamType::Real32)];
//! let mut write = ParamWrite::new(1, 1, ParamEncoding::Bytewise, items, WriteOptions::default()).unwrap();
//! let sent = write.start(0);
//! let Message::ParamSet(set) = sent[0] else { unreachable!() };
//! // The board stores the float32 and echoes it.
//! let echo = ParamValue { param_value: set.param_value, param_count: 900, param_index: 12, param_id: set.param_id, param_type: 9 };
//! let mut board = Encoder { seq: 0, sysid: 1, compid: 1 };
//! let frame = decode_all(&board.encode(&Message::ParamValue(echo))).0.remove(0);
//! assert!(write.push_frame(&frame, 40).is_empty(), "nothing more to send");
//! assert!(write.is_finished());
//! assert_eq!(write.report().written, ["CAL_ACC0_XOFF"]);
//! assert_eq!(write.report().note.en, "1 of 1 parameters written");
//! ```

use serde::Serialize;
use ts_rs::TS;

use super::decoder::Frame;
use super::messages::{Message, ParamId, ParamSet, ParamValue};
use super::param::{decode_value, encode_value, ParamEncoding, ParamType, ParamValueError};
use crate::lang::Note;

/// How patient the write is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct WriteOptions {
    /// Time to wait for each echo (ms): 1000.
    pub timeout_ms: u64,
    /// PARAM_SETs per parameter, the first included: 3.
    pub max_tries: u32,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions { timeout_ms: 1000, max_tries: 3 }
    }
}

/// One parameter to set.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct WriteItem {
    /// The name (at most 16 characters).
    pub name: String,
    /// The value to store.
    pub value: f64,
    /// Its MAV_PARAM_TYPE (the type the board reported for it).
    pub param_type: ParamType,
}

impl WriteItem {
    /// `name` = `value` of type `param_type`.
    pub fn new(name: &str, value: f64, param_type: ParamType) -> Self {
        WriteItem { name: name.to_string(), value, param_type }
    }
}

/// Where one parameter of the write is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum ItemState {
    /// Not sent yet (or never will be: the write stopped before it).
    Pending,
    /// PARAM_SET sent `tries` times, no equal echo yet.
    Sending { tries: u32 },
    /// The board echoed the value: what it stores, decoded.
    Written { stored: f64 },
    /// No equal echo after `tries` PARAM_SETs: `echo` is the last value the board sent back
    /// for it (`None`: no echo at all).
    Failed { tries: u32, echo: Option<f64> },
    /// Sent, but the write was stopped before its echo: the board may or may not hold it.
    Unconfirmed { tries: u32 },
}

/// What happened to every parameter, for the page and `calib`.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct WriteReport {
    /// Confirmed by the board's echo, in the order written.
    pub written: Vec<String>,
    /// Everything else: failed, unconfirmed, not sent.
    pub not_written: Vec<String>,
    /// Each item's state, in the order given.
    pub items: Vec<(String, ItemState)>,
    /// True when nothing more will be sent.
    pub finished: bool,
    /// True when every item was written.
    pub complete: bool,
    /// "3 of 9 parameters written", or why the write ended early.
    pub note: Note,
}

/// The write of a list of parameters (module docs).
#[derive(Debug, Clone)]
pub struct ParamWrite {
    target: (u8, u8),
    encoding: ParamEncoding,
    options: WriteOptions,
    items: Vec<WriteItem>,
    /// The float each PARAM_SET carries and the echo must carry back.
    wire: Vec<f32>,
    states: Vec<ItemState>,
    current: usize,
    sent_ms: u64,
    stopped: bool,
    failed: bool,
}

impl ParamWrite {
    /// A write of `items` to system `target_system`, component `target_component`, integers
    /// encoded as `encoding`. A value its type cannot carry is refused here, before anything
    /// is sent; a name MAVLink cannot carry fails its item when its turn comes.
    pub fn new(
        target_system: u8,
        target_component: u8,
        encoding: ParamEncoding,
        items: Vec<WriteItem>,
        options: WriteOptions,
    ) -> Result<Self, ParamValueError> {
        let wire = items
            .iter()
            .map(|i| encode_value(i.value, i.param_type, encoding))
            .collect::<Result<Vec<f32>, _>>()?;
        Ok(ParamWrite {
            target: (target_system, target_component),
            encoding,
            options: WriteOptions { max_tries: options.max_tries.max(1), ..options },
            states: vec![ItemState::Pending; items.len()],
            items,
            wire,
            current: 0,
            sent_ms: 0,
            stopped: false,
            failed: false,
        })
    }

    /// The first PARAM_SET, at `now_ms`.
    pub fn start(&mut self, now_ms: u64) -> Vec<Message> {
        self.send_current(now_ms)
    }

    fn send_current(&mut self, now_ms: u64) -> Vec<Message> {
        let Some(item) = self.items.get(self.current) else { return Vec::new() };
        let tries = match self.states.get(self.current) {
            Some(ItemState::Sending { tries }) => tries + 1,
            _ => 1,
        };
        let Some(param_id) = ParamId::new(&item.name) else {
            // A name MAVLink cannot carry: nothing can be sent for it.
            self.fail(None, 0);
            return Vec::new();
        };
        if let Some(s) = self.states.get_mut(self.current) {
            *s = ItemState::Sending { tries };
        }
        self.sent_ms = now_ms;
        let (target_system, target_component) = self.target;
        vec![Message::ParamSet(ParamSet {
            param_value: self.wire.get(self.current).copied().unwrap_or(0.0),
            target_system,
            target_component,
            param_id,
            param_type: item.param_type.code(),
        })]
    }

    fn fail(&mut self, echo: Option<f64>, tries: u32) {
        if let Some(s) = self.states.get_mut(self.current) {
            *s = ItemState::Failed { tries, echo };
        }
        self.failed = true;
    }

    /// True when `echo` carries what item `k` was set to, as the board stores it.
    fn matches(&self, k: usize, echo: &ParamValue) -> bool {
        let (Some(item), Some(&wire)) = (self.items.get(k), self.wire.get(k)) else { return false };
        if item.param_type.is_integer() {
            decode_value(echo.param_value, item.param_type, self.encoding) == item.value
        } else {
            echo.param_value == wire
        }
    }

    /// Feeds a frame received at `now_ms`; returns what to send next (the next PARAM_SET,
    /// or the same one again after an echo that differs).
    pub fn push_frame(&mut self, frame: &Frame, now_ms: u64) -> Vec<Message> {
        if (frame.sysid, frame.compid) != self.target {
            return Vec::new();
        }
        match &frame.message {
            Message::ParamValue(v) => self.push_value(v, now_ms),
            _ => Vec::new(),
        }
    }

    /// Feeds one PARAM_VALUE of the target received at `now_ms`.
    pub fn push_value(&mut self, v: &ParamValue, now_ms: u64) -> Vec<Message> {
        if self.is_finished() {
            return Vec::new();
        }
        let Some(item) = self.items.get(self.current) else { return Vec::new() };
        if v.param_id.name() != item.name {
            return Vec::new();
        }
        let tries = match self.states.get(self.current) {
            Some(ItemState::Sending { tries }) => *tries,
            _ => return Vec::new(),
        };
        if self.matches(self.current, v) {
            let stored = decode_value(
                v.param_value,
                ParamType::from_code(v.param_type).unwrap_or(item.param_type),
                self.encoding,
            );
            if let Some(s) = self.states.get_mut(self.current) {
                *s = ItemState::Written { stored };
            }
            self.current += 1;
            return self.send_current(now_ms);
        }
        if tries >= self.options.max_tries {
            let echo = decode_value(v.param_value, item.param_type, self.encoding);
            self.fail(Some(echo), tries);
            return Vec::new();
        }
        self.send_current(now_ms)
    }

    /// What to send at `now_ms` (call it often): the PARAM_SET again after `timeout_ms`
    /// without its echo; nothing otherwise.
    pub fn poll(&mut self, now_ms: u64) -> Vec<Message> {
        if self.is_finished() || now_ms.saturating_sub(self.sent_ms) < self.options.timeout_ms {
            return Vec::new();
        }
        match self.states.get(self.current) {
            Some(&ItemState::Sending { tries }) if tries >= self.options.max_tries => {
                self.fail(None, tries);
                Vec::new()
            }
            Some(ItemState::Sending { .. }) => self.send_current(now_ms),
            _ => Vec::new(),
        }
    }

    /// Ends the write now (the cable was pulled, the student stopped it): the item in flight
    /// is unconfirmed, the rest not written.
    pub fn stop(&mut self) {
        if self.is_finished() {
            return;
        }
        if let Some(s) = self.states.get_mut(self.current) {
            if let ItemState::Sending { tries } = *s {
                *s = ItemState::Unconfirmed { tries };
            }
        }
        self.stopped = true;
    }

    /// True when nothing more will be sent.
    pub fn is_finished(&self) -> bool {
        self.stopped || self.failed || self.current >= self.items.len()
    }

    /// The items, as given.
    pub fn items(&self) -> &[WriteItem] {
        &self.items
    }

    /// What was written and what not.
    pub fn report(&self) -> WriteReport {
        let mut written = Vec::new();
        let mut not_written = Vec::new();
        for (item, state) in self.items.iter().zip(&self.states) {
            match state {
                ItemState::Written { .. } => written.push(item.name.clone()),
                _ => not_written.push(item.name.clone()),
            }
        }
        let (count, n) = (self.items.len(), written.len());
        let note = Note::of(&if self.failed {
            let name = self.items.get(self.current).map(|i| i.name.clone()).unwrap_or_default();
            WriteNote::Failed { written: n, count, name }
        } else if self.stopped {
            WriteNote::Stopped { written: n, count }
        } else {
            WriteNote::Progress { written: n, count }
        });
        WriteReport {
            written,
            not_written,
            items: self.items.iter().map(|i| i.name.clone()).zip(self.states.iter().copied()).collect(),
            finished: self.is_finished(),
            complete: n == count,
            note,
        }
    }
}

crate::messages! {
    /// How a write of parameters went: `written` of `count`.
    #[derive(Debug, Clone, PartialEq)]
    enum WriteNote about Link {
        /// The board did not confirm `name`.
        Failed { written: usize, count: usize, name: String } => "board.write_failed",
            let (n, total) = (written, count);
            en: "{n} of {total} parameters written; the board did not confirm {name}, so the write stopped there: write the old values back (Restore) or try again",
            zh: "已写入 {n} / {total} 个参数；飞控没有确认 {name}，写入就此停止：请写回旧值（恢复）或重试";
        /// The link went away.
        Stopped { written: usize, count: usize } => "board.write_stopped",
            let (n, total) = (written, count);
            en: "the write was interrupted: {n} of {total} parameters written; connect the board again and write the old values back (Restore) or write again",
            zh: "写入被中断：已写入 {n} / {total} 个参数；请重新连接飞控，写回旧值（恢复）或重新写入";
        /// Still writing, or done.
        Progress { written: usize, count: usize } => "board.write_progress",
            let (n, total) = (written, count);
            en: "{n} of {total} parameters written",
            zh: "已写入 {n} / {total} 个参数";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn items() -> Vec<WriteItem> {
        vec![
            WriteItem::new("CAL_ACC0_XOFF", -0.016807, ParamType::Real32),
            WriteItem::new("CAL_ACC0_YOFF", -0.269107, ParamType::Real32),
            WriteItem::new("CAL_ACC0_XSCALE", 0.991169, ParamType::Real32),
            WriteItem::new("CAL_MAG0_ROT", -1.0, ParamType::Int32),
        ]
    }

    /// The board's echo of a PARAM_SET: what it stores.
    fn echo(m: &Message) -> ParamValue {
        let Message::ParamSet(s) = m else { panic!("not a PARAM_SET: {m:?}") };
        ParamValue {
            param_value: s.param_value,
            param_count: 50,
            param_index: 7,
            param_id: s.param_id,
            param_type: s.param_type,
        }
    }

    fn names(m: &[Message]) -> Vec<String> {
        m.iter()
            .map(|m| match m {
                Message::ParamSet(s) => s.param_id.name(),
                other => panic!("not a PARAM_SET: {other:?}"),
            })
            .collect()
    }

    #[test]
    fn each_parameter_waits_for_its_echo_and_the_values_travel_as_stored() {
        let mut w = ParamWrite::new(1, 1, ParamEncoding::Bytewise, items(), WriteOptions::default()).unwrap();
        let mut out = w.start(0);
        let mut t = 0;
        let mut sent = Vec::new();
        while let Some(m) = out.first().copied() {
            sent.push(m);
            t += 30;
            assert!(w.poll(t).is_empty(), "no resend before the timeout");
            // A repeated echo of the previous item is ignored.
            if sent.len() > 1 {
                assert!(w.push_value(&echo(&sent[sent.len() - 2]), t).is_empty());
            }
            out = w.push_value(&echo(&m), t);
        }
        assert_eq!(names(&sent), ["CAL_ACC0_XOFF", "CAL_ACC0_YOFF", "CAL_ACC0_XSCALE", "CAL_MAG0_ROT"]);
        let Message::ParamSet(rot) = sent[3] else { unreachable!() };
        assert_eq!(rot.param_value.to_bits(), u32::MAX, "−1 byte-wise");
        let Message::ParamSet(x) = sent[0] else { unreachable!() };
        assert_eq!(x.param_value, -0.016807f32);
        let r = w.report();
        assert!(r.finished && r.complete && r.not_written.is_empty());
        assert_eq!(r.items[3].1, ItemState::Written { stored: -1.0 });
        assert_eq!(r.items[0].1, ItemState::Written { stored: -0.016807 });
        assert_eq!(r.note.en, "4 of 4 parameters written");
    }

    #[test]
    fn a_lost_echo_is_resent_and_a_silent_board_fails_after_the_tries() {
        let options = WriteOptions { timeout_ms: 500, max_tries: 3 };
        let mut w = ParamWrite::new(1, 1, ParamEncoding::CCast, items(), options).unwrap();
        let first = w.start(0);
        assert!(w.poll(499).is_empty());
        let again = w.poll(500);
        assert_eq!(names(&again), ["CAL_ACC0_XOFF"], "resent after the timeout");
        // The echo of the resend arrives: written, on to the next.
        assert_eq!(names(&w.push_value(&echo(&first[0]), 600)), ["CAL_ACC0_YOFF"]);
        // The next never answers: two more tries, then it fails and nothing more is sent.
        assert_eq!(names(&w.poll(1_100)), ["CAL_ACC0_YOFF"]);
        assert_eq!(names(&w.poll(1_600)), ["CAL_ACC0_YOFF"]);
        assert!(w.poll(2_100).is_empty());
        assert!(w.is_finished());
        let r = w.report();
        assert_eq!(r.written, ["CAL_ACC0_XOFF"]);
        assert_eq!(r.not_written, ["CAL_ACC0_YOFF", "CAL_ACC0_XSCALE", "CAL_MAG0_ROT"]);
        assert_eq!(r.items[1].1, ItemState::Failed { tries: 3, echo: None });
        assert_eq!(r.items[2].1, ItemState::Pending);
        assert_eq!(r.note.code, "board.write_failed");
        assert!(
            r.note.en.starts_with("1 of 4 parameters written") && r.note.en.contains("CAL_ACC0_YOFF"),
            "{}",
            r.note.en
        );
        assert!(w.poll(10_000).is_empty());
    }

    #[test]
    fn an_echo_that_differs_is_retried_then_reported_with_what_the_board_holds() {
        let options = WriteOptions { timeout_ms: 500, max_tries: 2 };
        let mut w = ParamWrite::new(1, 1, ParamEncoding::Bytewise, items(), options).unwrap();
        let first = w.start(0);
        let mut wrong = echo(&first[0]);
        wrong.param_value = -0.0168;
        assert_eq!(names(&w.push_value(&wrong, 10)), ["CAL_ACC0_XOFF"], "a different value: sent again");
        assert!(w.push_value(&wrong, 20).is_empty());
        let r = w.report();
        assert_eq!(r.items[0].1, ItemState::Failed { tries: 2, echo: Some(-0.0168) });
        assert!(r.written.is_empty());
        // One bit away is not equal: the comparison is the float32's.
        let mut w = ParamWrite::new(1, 1, ParamEncoding::Bytewise, items(), options).unwrap();
        let first = w.start(0);
        let mut near = echo(&first[0]);
        near.param_value = f32::from_bits(near.param_value.to_bits() + 1);
        assert_eq!(names(&w.push_value(&near, 10)), ["CAL_ACC0_XOFF"]);
    }

    #[test]
    fn a_pulled_cable_says_which_were_written_and_other_frames_are_ignored() {
        let mut w = ParamWrite::new(1, 1, ParamEncoding::Bytewise, items(), WriteOptions::default()).unwrap();
        let first = w.start(0);
        let mut board = crate::mavlink::Encoder { seq: 0, sysid: 1, compid: 1 };
        let mut other = crate::mavlink::Encoder { seq: 0, sysid: 2, compid: 1 };
        let bytes = [
            other.encode(&Message::ParamValue(echo(&first[0]))),
            board.encode(&Message::Heartbeat(crate::mavlink::Heartbeat::px4_quadrotor())),
            board.encode(&Message::ParamValue(echo(&first[0]))),
        ]
        .concat();
        let frames = crate::mavlink::decode_all(&bytes).0;
        assert!(w.push_frame(&frames[0], 5).is_empty(), "another system's echo");
        assert!(w.push_frame(&frames[1], 5).is_empty());
        let second = w.push_frame(&frames[2], 6);
        assert_eq!(names(&second), ["CAL_ACC0_YOFF"]);
        w.stop();
        assert!(w.is_finished() && w.poll(100_000).is_empty());
        assert!(w.push_value(&echo(&second[0]), 7).is_empty(), "nothing after the stop");
        let r = w.report();
        assert_eq!(r.written, ["CAL_ACC0_XOFF"]);
        assert_eq!(r.items[1].1, ItemState::Unconfirmed { tries: 1 });
        assert_eq!(r.note.code, "board.write_stopped");
        assert!(r.note.zh.contains("1 / 4"));
    }

    #[test]
    fn values_a_type_cannot_carry_are_refused_before_anything_is_sent() {
        let bad = vec![WriteItem::new("CAL_MAG0_ROT", 1.5, ParamType::Int32)];
        assert!(ParamWrite::new(1, 1, ParamEncoding::Bytewise, bad, WriteOptions::default()).is_err());
        let nan = vec![WriteItem::new("CAL_ACC0_XOFF", f64::NAN, ParamType::Real32)];
        assert!(ParamWrite::new(1, 1, ParamEncoding::Bytewise, nan, WriteOptions::default()).is_err());
        let mut empty =
            ParamWrite::new(1, 1, ParamEncoding::Bytewise, Vec::new(), WriteOptions::default()).unwrap();
        assert!(empty.start(0).is_empty() && empty.is_finished() && empty.report().complete);
    }
}
