//! MAVLink 2 encoding for what a ground station sends: its HEARTBEAT, COMMAND_LONG with
//! MAV_CMD_SET_MESSAGE_INTERVAL to ask for a stream at a rate and MAV_CMD_REQUEST_MESSAGE
//! to ask for one message (AUTOPILOT_VERSION), and the parameter protocol's requests:
//! PARAM_REQUEST_LIST, PARAM_REQUEST_READ and PARAM_SET.

use super::crc::Crc16;
use super::decoder::{HEADER_V2, MAGIC_V2};
use super::messages::{
    message_info, CommandLong, Heartbeat, Message, ParamId, ParamRequestList, ParamRequestRead, ParamSet,
    MAV_CMD_REQUEST_MESSAGE, MAV_CMD_SET_MESSAGE_INTERVAL,
};
use super::param::{encode_value, ParamEncoding, ParamType, ParamValueError};

/// The largest message id MAVLink 2 can carry (24 bits).
pub const MAX_MESSAGE_ID: u32 = 0x00FF_FFFF;
/// The largest payload.
pub const MAX_PAYLOAD: usize = 255;

/// A MAVLink 2 sender: its ids and the sequence number of the next frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Encoder {
    /// Sequence number of the next frame (wraps after 255).
    pub seq: u8,
    /// Our system id.
    pub sysid: u8,
    /// Our component id.
    pub compid: u8,
}

impl Encoder {
    /// System id of a ground station.
    pub const GCS_SYSID: u8 = 255;
    /// Component id of a ground station (MAV_COMP_ID_MISSIONPLANNER).
    pub const GCS_COMPID: u8 = 190;

    /// A ground station's sender (sysid 255, compid 190), starting at sequence 0.
    pub const fn ground_station() -> Self {
        Encoder { seq: 0, sysid: Self::GCS_SYSID, compid: Self::GCS_COMPID }
    }

    /// Encodes `message` as one MAVLink 2 frame and advances the sequence.
    pub fn encode(&mut self, message: &Message) -> Vec<u8> {
        let info = message.info();
        self.frame(info.id, info.crc_extra, &message.payload())
    }

    /// Encodes a raw payload of message `id` seeded with `crc_extra`: for messages the
    /// core has no struct for. The payload's trailing zeros are cut off as MAVLink 2 asks.
    pub fn encode_payload(
        &mut self,
        id: u32,
        crc_extra: u8,
        payload: &[u8],
    ) -> Result<Vec<u8>, MavlinkError> {
        if id > MAX_MESSAGE_ID {
            return Err(MavlinkError::MessageIdOutOfRange { id });
        }
        if payload.len() > MAX_PAYLOAD {
            return Err(MavlinkError::PayloadTooLong { len: payload.len(), max: MAX_PAYLOAD });
        }
        Ok(self.frame(id, crc_extra, payload))
    }

    /// Like [`encode_payload`](Self::encode_payload) with the CRC_EXTRA of a known message.
    pub fn encode_known(&mut self, id: u32, payload: &[u8]) -> Result<Vec<u8>, MavlinkError> {
        let info = message_info(id).ok_or(MavlinkError::UnknownMessage { id })?;
        self.encode_payload(id, info.crc_extra, payload)
    }

    /// The ground station's HEARTBEAT ([`Heartbeat::ground_station`]).
    pub fn heartbeat(&mut self) -> Vec<u8> {
        self.encode(&Message::Heartbeat(Heartbeat::ground_station()))
    }

    /// COMMAND_LONG(MAV_CMD_SET_MESSAGE_INTERVAL): stream `message_id` every
    /// `interval_us` µs (−1 stops it, 0 restores the default).
    pub fn set_message_interval(
        &mut self,
        target_system: u8,
        target_component: u8,
        message_id: u32,
        interval_us: f32,
    ) -> Vec<u8> {
        let cmd = CommandLong {
            // A float carries ids up to 2^24 exactly, the whole MAVLink 2 range.
            param1: message_id as f32,
            param2: interval_us,
            param3: 0.0,
            param4: 0.0,
            param5: 0.0,
            param6: 0.0,
            param7: 0.0,
            command: MAV_CMD_SET_MESSAGE_INTERVAL,
            target_system,
            target_component,
            confirmation: 0,
        };
        self.encode(&Message::CommandLong(cmd))
    }

    /// [`set_message_interval`](Self::set_message_interval) for a rate in Hz; a rate that is
    /// not positive and finite stops the stream.
    pub fn request_rate(
        &mut self,
        target_system: u8,
        target_component: u8,
        message_id: u32,
        hz: f64,
    ) -> Vec<u8> {
        let interval = if hz.is_finite() && hz > 0.0 { (1e6 / hz) as f32 } else { -1.0 };
        self.set_message_interval(target_system, target_component, message_id, interval)
    }

    /// COMMAND_LONG(MAV_CMD_REQUEST_MESSAGE): send message `message_id` once (148 for
    /// AUTOPILOT_VERSION, whose capabilities say how parameter values are encoded).
    pub fn request_message(&mut self, target_system: u8, target_component: u8, message_id: u32) -> Vec<u8> {
        let cmd = CommandLong {
            param1: message_id as f32,
            param2: 0.0,
            param3: 0.0,
            param4: 0.0,
            param5: 0.0,
            param6: 0.0,
            param7: 0.0,
            command: MAV_CMD_REQUEST_MESSAGE,
            target_system,
            target_component,
            confirmation: 0,
        };
        self.encode(&Message::CommandLong(cmd))
    }

    /// PARAM_REQUEST_LIST: "send me every parameter".
    pub fn param_request_list(&mut self, target_system: u8, target_component: u8) -> Vec<u8> {
        self.encode(&Message::ParamRequestList(ParamRequestList { target_system, target_component }))
    }

    /// PARAM_REQUEST_READ of the parameter at `index`.
    pub fn param_request_index(&mut self, target_system: u8, target_component: u8, index: u16) -> Vec<u8> {
        // The field is an int16 whose −1 means "by name": indices above 32767 cannot be asked for.
        let param_index = i16::try_from(index).unwrap_or(i16::MAX);
        self.encode(&Message::ParamRequestRead(ParamRequestRead {
            param_index,
            target_system,
            target_component,
            param_id: ParamId::default(),
        }))
    }

    /// PARAM_REQUEST_READ of the parameter called `name` (index −1).
    pub fn param_request_name(
        &mut self,
        target_system: u8,
        target_component: u8,
        name: &str,
    ) -> Result<Vec<u8>, MavlinkError> {
        let param_id = param_id(name)?;
        Ok(self.encode(&Message::ParamRequestRead(ParamRequestRead {
            param_index: -1,
            target_system,
            target_component,
            param_id,
        })))
    }

    /// PARAM_SET of `name` to `value` of type `param_type`, encoded as the autopilot's
    /// `encoding` asks ([`encode_value`]). The board answers with a PARAM_VALUE holding what
    /// it stored.
    pub fn param_set(
        &mut self,
        target_system: u8,
        target_component: u8,
        name: &str,
        value: f64,
        param_type: ParamType,
        encoding: ParamEncoding,
    ) -> Result<Vec<u8>, MavlinkError> {
        let param_id = param_id(name)?;
        let param_value = encode_value(value, param_type, encoding)?;
        Ok(self.encode(&Message::ParamSet(ParamSet {
            param_value,
            target_system,
            target_component,
            param_id,
            param_type: param_type.code(),
        })))
    }

    fn frame(&mut self, id: u32, crc_extra: u8, payload: &[u8]) -> Vec<u8> {
        let payload = payload.get(..MAX_PAYLOAD).unwrap_or(payload);
        // MAVLink 2 drops trailing zero bytes, but never the first byte.
        let mut n = payload.len();
        while n > 1 && payload.get(n - 1) == Some(&0) {
            n -= 1;
        }
        let payload = payload.get(..n).unwrap_or_default();
        let id = id.to_le_bytes();
        let mut out = Vec::with_capacity(HEADER_V2 + n + 2);
        out.extend([MAGIC_V2, n as u8, 0, 0, self.seq, self.sysid, self.compid]);
        out.extend(&id[..3]);
        out.extend(payload);
        let mut crc = Crc16::new();
        crc.extend(out.get(1..).unwrap_or_default());
        crc.push(crc_extra);
        out.extend(crc.value().to_le_bytes());
        self.seq = self.seq.wrapping_add(1);
        out
    }
}

fn param_id(name: &str) -> Result<ParamId, MavlinkError> {
    ParamId::new(name).ok_or_else(|| MavlinkError::BadParamName { name: crate::lang::excerpt(name, 32) })
}

crate::messages! {
    /// What the encoder refuses. Decoding never fails: bad bytes are counted in
    /// [`DecoderStats`](super::DecoderStats).
    #[derive(Debug, Clone, PartialEq)]
    pub enum MavlinkError about Link impl Error {
        /// A parameter name MAVLink cannot carry.
        BadParamName {
            /// The name given, shortened.
            name: String,
        } => "mavlink.bad_param_name",
            en: "{name:?} is not a MAVLink parameter name: 1 to 16 printable ASCII characters (like CAL_ACC0_XOFF)",
            zh: "{name:?} 不是 MAVLink 参数名：应为 1 到 16 个可打印 ASCII 字符（如 CAL_ACC0_XOFF）";
        /// A value its type or the autopilot's encoding cannot carry.
        ParamValue(ParamValueError),
        /// The payload is longer than a frame can carry.
        PayloadTooLong {
            /// Bytes given.
            len: usize,
            /// The limit.
            max: usize,
        } => "mavlink.payload_too_long",
            en: "a MAVLink payload holds at most {max} bytes, this one has {len}: split the data or send a shorter message",
            zh: "MAVLink 载荷最多 {max} 字节，此载荷有 {len} 字节：请拆分数据或发送更短的消息";
        /// The message id needs more than 24 bits.
        MessageIdOutOfRange {
            /// The id given.
            id: u32,
        } => "mavlink.message_id_out_of_range",
            en: "message id {id} does not fit MAVLink 2's 24 bits: check the id",
            zh: "消息 ID {id} 超出 MAVLink 2 的 24 位范围：请检查 ID";
        /// No CRC_EXTRA is known for this id.
        UnknownMessage {
            /// The id given.
            id: u32,
        } => "mavlink.unknown_message",
            en: "message id {id} is not one this program knows, so its CRC_EXTRA is unknown: pass the CRC_EXTRA from the dialect's XML",
            zh: "本程序不认识消息 ID {id}，不知道它的 CRC_EXTRA：请从方言 XML 中给出 CRC_EXTRA";
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mavlink::decoder::decode_all;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn truncates_trailing_zeros_but_keeps_one_byte() {
        let mut e = Encoder::ground_station();
        let f = e.encode_payload(1000, 7, &[0, 0, 0]).expect("small payload");
        assert_eq!(f[1], 1);
        assert_eq!(f.len(), HEADER_V2 + 1 + 2);
        let g = e.encode_payload(1000, 7, &[5, 0, 9, 0, 0]).expect("small payload");
        assert_eq!(g[1], 3);
        assert_eq!((f[4], g[4], e.seq), (0, 1, 2));
    }

    #[test]
    fn decoder_reads_what_the_encoder_writes() {
        let mut e = Encoder { seq: 254, sysid: 7, compid: 9 };
        let bytes = [e.heartbeat(), e.set_message_interval(1, 1, 105, 4000.0), e.heartbeat()].concat();
        let (frames, stats) = decode_all(&bytes);
        assert_eq!(frames.len(), 3);
        assert_eq!(stats.dropped_bytes, 0);
        assert_eq!(frames.iter().map(|f| f.seq).collect::<Vec<_>>(), [254, 255, 0]);
        let m = frames[1].message;
        assert!(
            matches!(m, Message::CommandLong(c) if (c.command, c.param1, c.param2) == (511, 105.0, 4000.0)),
            "{m:?}"
        );
    }

    #[test]
    fn refuses_what_mavlink_cannot_carry() {
        let mut e = Encoder::ground_station();
        assert_eq!(
            e.encode_payload(0, 50, &[1; 256]),
            Err(MavlinkError::PayloadTooLong { len: 256, max: 255 })
        );
        assert_eq!(
            e.encode_payload(1 << 24, 0, &[1]),
            Err(MavlinkError::MessageIdOutOfRange { id: 1 << 24 })
        );
        assert_eq!(e.encode_known(30, &[1]), Err(MavlinkError::UnknownMessage { id: 30 }));
        assert_eq!(e.seq, 0, "a refused frame uses no sequence number");
        assert_eq!(e.request_rate(1, 1, 26, 50.0), e_rate(20000.0));
        assert_eq!(e.request_rate(1, 1, 26, 0.0), e_rate_seq(1, -1.0));
    }

    fn e_rate(interval: f32) -> Vec<u8> {
        e_rate_seq(0, interval)
    }

    fn e_rate_seq(seq: u8, interval: f32) -> Vec<u8> {
        Encoder { seq, ..Encoder::ground_station() }.set_message_interval(1, 1, 26, interval)
    }
}
