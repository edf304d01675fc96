//! The ULog message stream: the 16-byte header, the definitions section (`FLAG_BITS` first,
//! then `INFO`, `INFO_MULTIPLE`, `FORMAT`, `PARAMETER`, `PARAMETER_DEFAULT`) and the data
//! section (`ADD_LOGGED_MSG`, `REMOVE_LOGGED_MSG`, `DATA`, `LOGGING`, `LOGGING_TAGGED`,
//! `SYNC`, `DROPOUT`, and `PARAMETER` changes), read in one pass from `&[u8]`.
//!
//! What it does with damage follows pyulog: a file cut inside the header or the definitions
//! is an error; a data section cut inside its last message is read up to it (a log whose
//! board lost power), with a warning; a data message of a size its format does not allow, or
//! for an id never subscribed, is skipped and counted; a message of a type ULog does not
//! define is skipped (newer loggers may add types), unless its header is impossible (type 0,
//! size 0 or above 10,000 bytes), where the reader looks for the next `SYNC` magic and goes
//! on from there, or stops when there is none. The appended-data offsets of `FLAG_BITS` are
//! not needed: the appended part follows the log and is read in order.

use std::collections::BTreeMap;
use ts_rs::TS;

use serde::Serialize;

use crate::io::ulog::error::{UlogError, UlogWarning};
use crate::io::ulog::format::{parse_format, Formats, Leaf, Scalar, Sizes};

/// The first seven bytes of every ULog file.
pub const MAGIC: [u8; 7] = *b"ULog\x01\x12\x35";

/// True when `bytes` start like a ULog file.
pub fn looks_like(bytes: &[u8]) -> bool {
    bytes.starts_with(&MAGIC)
}

/// A subscribed topic instance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subscription<'a> {
    /// The format (topic) name.
    pub name: String,
    /// The instance (`multi_id`).
    pub multi_id: u8,
    pub msg_id: u16,
    pub sizes: Sizes,
    /// Its data messages: the payload after the `msg_id`, as slices of the input.
    pub messages: Vec<&'a [u8]>,
}

/// A `LOGGING` or `LOGGING_TAGGED` message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogLine {
    /// `'0'` (emergency) … `'7'` (debug).
    pub level: u8,
    pub tag: Option<u16>,
    pub timestamp_us: u64,
    pub text: String,
}

/// A `DROPOUT`: the logger lost `duration_ms` of data after `timestamp_us` (the latest data
/// timestamp before it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct Dropout {
    pub timestamp_us: u64,
    pub duration_ms: u16,
}

/// A ULog file, read: its definitions, and each subscription's data messages as slices of
/// the input (payload after the `msg_id`).
#[derive(Debug, Clone)]
pub struct Ulog<'a> {
    pub version: u8,
    /// The header's start time (µs).
    pub start_us: u64,
    pub formats: Formats,
    /// `INFO`, `INFO_MULTIPLE`, `PARAMETER_DEFAULT`, `LOGGING` and `LOGGING_TAGGED` messages
    /// as (type, offset, body): the lab needs none of them to fit, so they are decoded on
    /// request ([`Ulog::info`], [`Ulog::info_multiple`], [`Ulog::default_parameters`],
    /// [`Ulog::logging`]; `calib` and the tests), which keeps their code out of the page's
    /// module.
    pub other: Vec<(u8, usize, &'a [u8])>,
    /// `PARAMETER` values of the definitions section (at the start of the log).
    pub parameters: BTreeMap<String, f64>,
    /// `PARAMETER` messages of the data section: (latest data timestamp, name, value).
    pub changed_parameters: Vec<(u64, String, f64)>,
    /// In the order subscribed.
    pub subscriptions: Vec<Subscription<'a>>,
    /// `msg_id` → 1 + its index in `subscriptions` (0: none).
    by_id: Vec<u16>,
    pub dropouts: Vec<Dropout>,
    pub syncs: usize,
    /// `FLAG_BITS` says data were appended.
    pub appended: bool,
    pub warnings: Vec<UlogWarning>,
}

impl Ulog<'_> {
    /// The instances of `topic` that hold data, by multi_id: (multi_id, index in
    /// `subscriptions`, messages).
    pub fn instances(&self, topic: &str) -> Vec<(u8, usize, usize)> {
        let mut out: Vec<(u8, usize, usize)> = Vec::new();
        for (k, s) in self.subscriptions.iter().enumerate().filter(|(_, s)| s.name == topic) {
            let n = s.messages.len();
            if n > 0 {
                // A handful of instances: an insertion keeps the order without a sort's code.
                let at = out.iter().position(|i| (i.0, i.1) > (s.multi_id, k)).unwrap_or(out.len());
                out.insert(at, (s.multi_id, k, n));
            }
        }
        out
    }

    /// The subscription of `msg_id`.
    pub fn subscription(&self, msg_id: u16) -> Option<&Subscription<'_>> {
        let k = usize::from(*self.by_id.get(usize::from(msg_id))?);
        self.subscriptions.get(k.checked_sub(1)?)
    }

    fn decoded<T>(
        &self,
        kinds: &[u8],
        mut f: impl FnMut(u8, usize, &[u8]) -> Result<T, UlogError>,
    ) -> Result<Vec<T>, UlogError> {
        self.other.iter().filter(|(k, _, _)| kinds.contains(k)).map(|&(k, at, body)| f(k, at, body)).collect()
    }

    /// The `INFO` values by key (the last of a key wins, as in pyulog).
    pub fn info(&self) -> Result<BTreeMap<String, InfoValue>, UlogError> {
        let pairs = self.decoded(b"I", |_, at, body| {
            let (ty, name, value) = key_value(body, at)?;
            Ok((name, info_value(&ty, value, at)?))
        })?;
        Ok(pairs.into_iter().collect())
    }

    /// `INFO_MULTIPLE` values by key: a list of lists (a continued message appends to the last).
    pub fn info_multiple(&self) -> Result<BTreeMap<String, Vec<Vec<InfoValue>>>, UlogError> {
        let mut out: BTreeMap<String, Vec<Vec<InfoValue>>> = BTreeMap::new();
        for (continued, name, value) in self.decoded(b"M", |_, at, body| {
            let (&continued, rest) =
                body.split_first().ok_or(UlogError::BadMessage { offset: at, kind: "INFO_MULTIPLE" })?;
            let (ty, name, value) = key_value(rest, at)?;
            Ok((continued, name, info_value(&ty, value, at)?))
        })? {
            let entry = out.entry(name).or_default();
            match entry.last_mut() {
                Some(last) if continued != 0 => last.push(value),
                _ => entry.push(vec![value]),
            }
        }
        Ok(out)
    }

    /// `PARAMETER_DEFAULT`: (default-type bits, name, value).
    pub fn default_parameters(&self) -> Result<Vec<(u8, String, f64)>, UlogError> {
        self.decoded(b"Q", |_, at, body| {
            let (&types, rest) =
                body.split_first().ok_or(UlogError::BadMessage { offset: at, kind: "PARAMETER_DEFAULT" })?;
            let (name, value) = parameter(rest, at)?;
            Ok((types, name, value))
        })
    }

    /// The `LOGGING` and `LOGGING_TAGGED` messages, in order.
    pub fn logging(&self) -> Result<Vec<LogLine>, UlogError> {
        self.decoded(b"LC", |kind, at, body| {
            let tagged = kind == b'C';
            let head = if tagged { 11 } else { 9 };
            if body.len() < head {
                return Err(UlogError::BadMessage {
                    offset: at,
                    kind: if tagged { "LOGGING_TAGGED" } else { "LOGGING" },
                });
            }
            Ok(LogLine {
                level: body[0],
                tag: if tagged { u16_at(body, 1) } else { None },
                timestamp_us: Scalar::read_u64(body, if tagged { 3 } else { 1 }).unwrap_or(0),
                text: String::from_utf8_lossy(&body[head..]).into_owned(),
            })
        })
    }

    /// Every topic with data, with its message count summed over instances, by name.
    pub fn topics(&self) -> Vec<(String, usize)> {
        let mut out: Vec<(String, usize)> = Vec::new();
        for s in self.subscriptions.iter().filter(|s| !s.messages.is_empty()) {
            match out.iter().position(|(t, _)| *t >= s.name) {
                Some(i) if out[i].0 == s.name => out[i].1 += s.messages.len(),
                Some(i) => out.insert(i, (s.name.clone(), s.messages.len())),
                None => out.push((s.name.clone(), s.messages.len())),
            }
        }
        out
    }

    /// The flattened scalars of a format (pyulog's field list).
    pub fn leaves(&mut self, format: &str) -> Result<Vec<Leaf>, UlogError> {
        self.formats.flatten(format)
    }
}

/// Bytes of the file header: magic (7), version (1), start timestamp (8).
pub const HEADER_SIZE: usize = 16;
/// Offset of the version byte.
const VERSION_OFFSET: usize = 7;
/// Offset of the start timestamp.
const START_OFFSET: usize = 8;
/// Bytes of a message header: size (u16), type (u8).
const MESSAGE_HEADER: usize = 3;
/// The smallest `FLAG_BITS` payload: compat (8), incompat (8), appended offsets (3 × 8).
const FLAG_BITS_SIZE: usize = 40;
/// Incompatible flag 0, bit 0: data appended (the only one defined).
const DATA_APPENDED: u8 = 1;
/// A message header above this size or of type 0 or size 0 is damage, not a new type
/// (pyulog's rule).
const MAX_PLAUSIBLE_SIZE: usize = 10_000;
/// `SYNC`'s magic.
pub const SYNC_MAGIC: [u8; 8] = [0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12];

/// A value of an `INFO` or `PARAMETER` message.
#[derive(Debug, Clone, PartialEq, serde::Serialize, TS)]
#[serde(untagged)]
pub enum InfoValue {
    Number(f64),
    Text(String),
    /// Arrays and other types, as bytes.
    Bytes(Vec<u8>),
}

fn text(bytes: &[u8], offset: usize) -> Result<&str, UlogError> {
    std::str::from_utf8(bytes).map_err(|_| UlogError::BadMessage { offset, kind: "text (not UTF-8)" })
}

/// `key_len`, `"type name"`, value: an `INFO` or `PARAMETER` body.
fn key_value(body: &[u8], offset: usize) -> Result<(String, String, &[u8]), UlogError> {
    let bad = || UlogError::BadMessage { offset, kind: "INFO" };
    let (&len, rest) = body.split_first().ok_or_else(bad)?;
    let key = rest.get(..usize::from(len)).ok_or_else(bad)?;
    let value = &rest[usize::from(len)..];
    let (ty, name) = text(key, offset)?.split_once(' ').ok_or_else(bad)?;
    Ok((ty.to_string(), name.to_string(), value))
}

fn info_value(ty: &str, value: &[u8], offset: usize) -> Result<InfoValue, UlogError> {
    if ty.starts_with("char[") {
        return Ok(InfoValue::Text(text(value, offset)?.to_string()));
    }
    match Scalar::from_name(ty) {
        Some(s) if s.size() == value.len() => Ok(InfoValue::Number(s.read(value, 0).unwrap_or(f64::NAN))),
        Some(_) => Err(UlogError::BadMessage { offset, kind: "INFO" }),
        None => Ok(InfoValue::Bytes(value.to_vec())),
    }
}

fn parameter(body: &[u8], offset: usize) -> Result<(String, f64), UlogError> {
    let (ty, name, value) = key_value(body, offset)?;
    match Scalar::from_name(&ty) {
        Some(s) if s.size() == value.len() => Ok((name, s.read(value, 0).unwrap_or(f64::NAN))),
        _ => Err(UlogError::BadMessage { offset, kind: "PARAMETER" }),
    }
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes([*b.get(at)?, *b.get(at + 1)?]))
}

/// Reads a whole ULog file.
pub fn read(bytes: &[u8]) -> Result<Ulog<'_>, UlogError> {
    let (version, start_us) = parse_header(bytes)?;
    let mut reader = Reader {
        bytes,
        log: Ulog::empty(version, start_us),
        at: HEADER_SIZE,
        definitions: true,
        last_timestamp: start_us,
        skipped_unknown_id: 0,
        skipped_size: 0,
    };
    while let Some(message) = reader.next_message()? {
        if reader.definitions && matches!(message.kind, b'A' | b'L' | b'C') {
            reader.definitions = false;
        }
        let known = reader.message(&message)?;
        let size = message.body.len();
        if !known && (message.kind == 0 || size == 0 || size > MAX_PLAUSIBLE_SIZE) {
            // Damage: go on after the next SYNC, or stop.
            if reader.resync()? {
                continue;
            }
            break;
        }
        reader.at = message.at + MESSAGE_HEADER + size;
    }
    Ok(reader.finish())
}

/// The version and start time of the 16-byte file header.
fn parse_header(bytes: &[u8]) -> Result<(u8, u64), UlogError> {
    if bytes.len() < HEADER_SIZE {
        if !MAGIC.starts_with(&bytes[..bytes.len().min(MAGIC.len())]) {
            return Err(UlogError::BadMagic);
        }
        return Err(UlogError::Truncated { offset: bytes.len(), needed: HEADER_SIZE });
    }
    if bytes[..MAGIC.len()] != MAGIC {
        return Err(UlogError::BadMagic);
    }
    let version = bytes[VERSION_OFFSET];
    if version > 1 {
        return Err(UlogError::UnsupportedVersion { version });
    }
    Ok((version, Scalar::read_u64(bytes, START_OFFSET).unwrap_or(0)))
}

impl<'a> Ulog<'a> {
    /// A log of no messages yet.
    fn empty(version: u8, start_us: u64) -> Self {
        Ulog {
            version,
            start_us,
            formats: Formats::default(),
            other: Vec::new(),
            parameters: BTreeMap::new(),
            changed_parameters: Vec::new(),
            subscriptions: Vec::new(),
            by_id: Vec::new(),
            dropouts: Vec::new(),
            syncs: 0,
            appended: false,
            warnings: Vec::new(),
        }
    }

    /// An `ADD_LOGGED_MSG` at offset `at`: a new subscription, under an id not yet taken.
    fn subscribe(&mut self, at: usize, body: &'a [u8]) -> Result<(), UlogError> {
        let bad = UlogError::BadMessage { offset: at, kind: "ADD_LOGGED_MSG" };
        let (Some(&multi_id), Some(msg_id)) = (body.first(), u16_at(body, 1)) else {
            return Err(bad);
        };
        let name = text(&body[3..], at)?.to_string();
        if self.subscription(msg_id).is_some() || self.subscriptions.len() >= usize::from(u16::MAX) {
            return Err(bad);
        }
        let sizes = self.formats.sizes(&name)?;
        self.subscriptions.push(Subscription { name, multi_id, msg_id, sizes, messages: Vec::new() });
        let id = usize::from(msg_id);
        if self.by_id.len() <= id {
            self.by_id.resize(id + 1, 0);
        }
        self.by_id[id] = self.subscriptions.len() as u16;
        Ok(())
    }
}

/// A message's type, its offset in the file and its body (the `size` bytes after its header).
#[derive(Debug, Clone, Copy)]
struct Message<'a> {
    kind: u8,
    at: usize,
    body: &'a [u8],
}

/// The one pass over the messages: where it is, which section, and what it skipped.
#[derive(Debug)]
struct Reader<'a> {
    bytes: &'a [u8],
    log: Ulog<'a>,
    /// The offset of the next message.
    at: usize,
    /// Still in the definitions section.
    definitions: bool,
    /// The latest data timestamp, for the `DROPOUT`s and `PARAMETER` changes after it.
    last_timestamp: u64,
    skipped_unknown_id: usize,
    skipped_size: usize,
}

impl<'a> Reader<'a> {
    /// The message at `at`, or `None` at the end of the data section (with a warning when
    /// it ends inside a message); the definitions section may not end.
    fn next_message(&mut self) -> Result<Option<Message<'a>>, UlogError> {
        let (bytes, at) = (self.bytes, self.at);
        if at == bytes.len() {
            if self.definitions {
                return Err(UlogError::Truncated { offset: at, needed: MESSAGE_HEADER });
            }
            return Ok(None);
        }
        let (Some(size), Some(&kind)) = (u16_at(bytes, at), bytes.get(at + 2)) else {
            return self.cut_off(UlogError::Truncated { offset: bytes.len(), needed: at + MESSAGE_HEADER });
        };
        let start = at + MESSAGE_HEADER;
        let Some(body) = bytes.get(start..start + usize::from(size)) else {
            return self
                .cut_off(UlogError::Truncated { offset: bytes.len(), needed: start + usize::from(size) });
        };
        Ok(Some(Message { kind, at, body }))
    }

    /// The file ends inside the message at `at`: `error` in the definitions section, the end
    /// of the log with a warning in the data section.
    fn cut_off(&mut self, error: UlogError) -> Result<Option<Message<'a>>, UlogError> {
        if self.definitions {
            return Err(error);
        }
        self.log.warnings.push(UlogWarning::CutOff { offset: self.at, bytes: self.bytes.len() - self.at });
        Ok(None)
    }

    /// Reads one message into the log; false for a type this section does not define.
    fn message(&mut self, m: &Message<'a>) -> Result<bool, UlogError> {
        let Message { kind, at, body } = *m;
        let log = &mut self.log;
        match (kind, self.definitions) {
            (b'B', true) => log.appended = flag_bits(at, body)?,
            (b'F', true) => {
                let def = parse_format(text(body, at)?)?;
                log.formats.insert(def);
            }
            (b'I' | b'M' | b'Q', _) | (b'L' | b'C', false) => log.other.push((kind, at, body)),
            (b'P', true) => {
                let (name, value) = parameter(body, at)?;
                log.parameters.insert(name, value);
            }
            (b'P', false) => {
                let (name, value) = parameter(body, at)?;
                log.changed_parameters.push((self.last_timestamp, name, value));
            }
            (b'A', false) => log.subscribe(at, body)?,
            (b'R', false) => {
                // The id's data stay: a topic may stop being logged, its samples are kept.
                if body.len() != 2 {
                    return Err(UlogError::BadMessage { offset: at, kind: "REMOVE_LOGGED_MSG" });
                }
            }
            (b'D', false) => self.data(at, body)?,
            (b'S', false) => log.syncs += 1,
            (b'O', false) => {
                let duration_ms = u16_at(body, 0)
                    .filter(|_| body.len() == 2)
                    .ok_or(UlogError::BadMessage { offset: at, kind: "DROPOUT" })?;
                log.dropouts.push(Dropout { timestamp_us: self.last_timestamp, duration_ms });
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// A `DATA` message: kept by its subscription when its size fits the format, else
    /// counted as skipped.
    fn data(&mut self, at: usize, body: &'a [u8]) -> Result<(), UlogError> {
        let msg_id = u16_at(body, 0).ok_or(UlogError::BadMessage { offset: at, kind: "DATA" })?;
        let k = self.log.by_id.get(usize::from(msg_id)).map_or(0, |&k| usize::from(k));
        let payload = &body[2..];
        match self.log.subscriptions.get_mut(k.wrapping_sub(1)) {
            Some(sub) if (sub.sizes.min..=sub.sizes.full).contains(&payload.len()) => {
                if let Some(t) = Scalar::read_u64(payload, sub.sizes.timestamp) {
                    self.last_timestamp = self.last_timestamp.max(t);
                }
                sub.messages.push(payload);
            }
            Some(_) => self.skipped_size += 1,
            None => self.skipped_unknown_id += 1,
        }
        Ok(())
    }

    /// After an impossible message header at `at`: true to go on after the next `SYNC`,
    /// false to stop (the data section ends there with a warning; the definitions may not).
    fn resync(&mut self) -> Result<bool, UlogError> {
        let at = self.at;
        match find_sync(self.bytes, at + 1) {
            Some(next) => {
                self.log.warnings.push(UlogWarning::Resynced { offset: at, skipped: next - at });
                self.at = next;
                Ok(true)
            }
            None if self.definitions => Err(UlogError::BadMessage { offset: at, kind: "header" }),
            None => {
                self.log.warnings.push(UlogWarning::Damaged { offset: at, bytes: self.bytes.len() - at });
                Ok(false)
            }
        }
    }

    /// The log, with a warning for each kind of `DATA` message skipped.
    fn finish(mut self) -> Ulog<'a> {
        if self.skipped_unknown_id > 0 {
            self.log.warnings.push(UlogWarning::UnknownIds { messages: self.skipped_unknown_id });
        }
        if self.skipped_size > 0 {
            self.log.warnings.push(UlogWarning::WrongSize { messages: self.skipped_size });
        }
        self.log
    }
}

/// A `FLAG_BITS` message at offset `at`, which must be the first: whether data were
/// appended. An incompatible flag other than that one refuses the file.
fn flag_bits(at: usize, body: &[u8]) -> Result<bool, UlogError> {
    if at != HEADER_SIZE {
        return Err(UlogError::BadMessage { offset: at, kind: "FLAG_BITS" });
    }
    if body.len() < FLAG_BITS_SIZE {
        return Err(UlogError::BadMessage { offset: at, kind: "FLAG_BITS" });
    }
    let incompat = &body[8..16];
    if incompat[0] & !DATA_APPENDED != 0 || incompat[1..].iter().any(|&b| b != 0) {
        let flags = u64::from_le_bytes(incompat.try_into().unwrap_or([0; 8]));
        return Err(UlogError::IncompatibleFlags { flags });
    }
    Ok(incompat[0] & DATA_APPENDED != 0)
}

/// The offset just after the next `SYNC` magic at or after `from`.
fn find_sync(bytes: &[u8], from: usize) -> Option<usize> {
    let rest = bytes.get(from..)?;
    rest.windows(SYNC_MAGIC.len()).position(|w| w == SYNC_MAGIC).map(|p| from + p + SYNC_MAGIC.len())
}
