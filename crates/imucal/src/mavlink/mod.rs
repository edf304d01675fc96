//! MAVLink 1 and 2 for live capture: a push-style frame decoder, the IMU messages as typed
//! structs, the frames a ground station sends to get them streamed, and the parameter
//! protocol: its messages, both encodings of integer values ([`param`]) and the download
//! of a board's whole parameter list ([`ParamDownload`]) and the write of new values, each
//! confirmed by the board's echo ([`ParamWrite`]).
//!
//! # Frames (<https://mavlink.io/en/guide/serialization.html>)
//!
//! ```text
//! v1: FE len seq sys comp id                      payload[len] crc_lo crc_hi
//! v2: FD len incompat compat seq sys comp id0 id1 id2 payload[len] crc_lo crc_hi [signature 13]
//! ```
//!
//! The checksum is CRC-16/MCRF4XX ([`crc`]) over everything after the start byte up to
//! the end of the payload, then over the message's CRC_EXTRA byte, so a receiver can only
//! check a message it knows. MAVLink 2 drops trailing zero bytes of the payload (never the
//! first byte); the receiver zero-fills it back to the full length. Incompatibility flag
//! 0x01 means a 13-byte signature follows the checksum; a frame with any other
//! incompatibility flag must be dropped.
//!
//! # Decoding
//!
//! [`FrameDecoder`] scans for a start byte, reads the header, checks the flags, the message
//! id and the checksum, and emits a [`Frame`]. Anything that fails is not an error: it is
//! counted in [`DecoderStats`] and scanning resumes at the byte after the failed start
//! byte, so a frame embedded in a bad candidate is never lost (as rust-mavlink's
//! `mavlink-core` frame decoder does).
//!
//! ```
//! use imucal::mavlink::{Encoder, FrameDecoder, Message};
//!
//! // What the page sends to the autopilot: a heartbeat, then "HIGHRES_IMU at 200 Hz".
//! let mut gcs = Encoder::ground_station();
//! let bytes = [gcs.heartbeat(), gcs.request_rate(1, 1, 105, 200.0)].concat();
//!
//! // Decoded in two arbitrary chunks, with garbage in front.
//! let mut decoder = FrameDecoder::new();
//! decoder.push(&[0x00, 0xFD, 0x42]);
//! decoder.push(&bytes[..7]);
//! assert!(decoder.next_frame().is_none()); // the heartbeat is not complete yet
//! decoder.push(&bytes[7..]);
//! let heartbeat = decoder.next_frame().expect("a heartbeat");
//! assert_eq!((heartbeat.sysid, heartbeat.compid), (255, 190));
//! let Some(frame) = decoder.next_frame() else { unreachable!() };
//! let Message::CommandLong(cmd) = frame.message else { unreachable!() };
//! assert_eq!((cmd.command, cmd.param1, cmd.param2), (511, 105.0, 5000.0));
//! assert_eq!(decoder.stats().dropped_bytes, 3);
//! ```
//!
//! # Why not the `mavlink` crate
//!
//! The crates.io `mavlink` crate (0.21) generates every message of a dialect; the lab needs
//! thirteen from `common`. Its `common` dialect is 1.7 MB of Rust that a build script
//! generates (an XML parser and a code generator in every build), and a wasm32 release
//! build (`opt-level = "s"`, LTO) of nothing but its `MavMessage::parse` matched on the IMU
//! messages was 116 KB when measured once (a scratch crate, not kept). The same build of
//! this module's whole path (framer, counters, IMU conversion) was 27 KB. So the framer and the messages are written here, with the
//! CRC_EXTRA values of pymavlink's `common` dialect, which `tests/fixtures/gen_mavlink.py`
//! writes out and `tests/mavlink.rs` checks.

pub mod crc;
mod decoder;
mod download;
mod encoder;
mod imu;
mod messages;
pub mod param;
mod upload;

pub use decoder::{
    decode_all, DecoderStats, Frame, FrameDecoder, Version, CRC_LEN, HEADER_V1, HEADER_V2, IFLAG_SIGNED,
    MAGIC_V1, MAGIC_V2, MAX_FRAME, SIGNATURE_LEN,
};
pub use download::{BoardParam, DownloadOptions, DownloadState, ParamDownload, Progress, PARAM_INDEX_NONE};
pub use encoder::{Encoder, MavlinkError, MAX_MESSAGE_ID, MAX_PAYLOAD};
pub use imu::{Calibration, ImuSample, STANDARD_GRAVITY};
pub use messages::{
    message_info, AutopilotVersion, CommandAck, CommandLong, Heartbeat, HighresImu, Message, MessageInfo,
    ParamId, ParamRequestList, ParamRequestRead, ParamSet, ParamValue, RawImu, ScaledImu,
    MAV_AUTOPILOT_INVALID, MAV_AUTOPILOT_PX4, MAV_CMD_REQUEST_MESSAGE, MAV_CMD_SET_MESSAGE_INTERVAL,
    MAV_STATE_ACTIVE, MAV_TYPE_GCS, MESSAGES,
};
pub use param::{ParamEncoding, ParamType};
pub use upload::{ItemState, ParamWrite, WriteItem, WriteOptions, WriteReport};
