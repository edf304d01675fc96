//! The handful of MAVLink `common` messages the calibration lab uses (the IMU streams, the
//! commands that start them, the parameter protocol and AUTOPILOT_VERSION), with their wire
//! layout. On the wire a payload holds the base fields sorted by type size (8-byte types
//! first, stable within a size), then the MAVLink 2 extension fields in XML order, all
//! little-endian (<https://mavlink.io/en/guide/serialization.html#field_reordering>).
//! CRC_EXTRA is derived from the base fields' names and types; the values below are
//! pymavlink's (`pymavlink.dialects.v20.common`), and `tests/mavlink.rs` checks them, the
//! full lengths and the MAVLink 1 lengths against the table `gen_mavlink.py` writes.

use serde::Serialize;
use ts_rs::TS;

mod wire;

/// What the core knows about a message id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct MessageInfo {
    /// Message id.
    pub id: u32,
    /// Name as in the MAVLink XML (`"HIGHRES_IMU"`).
    pub name: &'static str,
    /// The CRC_EXTRA seed byte.
    pub crc_extra: u8,
    /// Full payload length with all extension fields.
    pub len: usize,
    /// Payload length without extensions (what MAVLink 1 carries).
    pub v1_len: usize,
}

/// The known messages, by id.
pub const MESSAGES: [MessageInfo; 13] = [
    MessageInfo { id: 0, name: "HEARTBEAT", crc_extra: 50, len: 9, v1_len: 9 },
    MessageInfo { id: 20, name: "PARAM_REQUEST_READ", crc_extra: 214, len: 20, v1_len: 20 },
    MessageInfo { id: 21, name: "PARAM_REQUEST_LIST", crc_extra: 159, len: 2, v1_len: 2 },
    MessageInfo { id: 22, name: "PARAM_VALUE", crc_extra: 220, len: 25, v1_len: 25 },
    MessageInfo { id: 23, name: "PARAM_SET", crc_extra: 168, len: 23, v1_len: 23 },
    MessageInfo { id: 26, name: "SCALED_IMU", crc_extra: 170, len: 24, v1_len: 22 },
    MessageInfo { id: 27, name: "RAW_IMU", crc_extra: 144, len: 29, v1_len: 26 },
    MessageInfo { id: 76, name: "COMMAND_LONG", crc_extra: 152, len: 33, v1_len: 33 },
    MessageInfo { id: 77, name: "COMMAND_ACK", crc_extra: 143, len: 10, v1_len: 3 },
    MessageInfo { id: 105, name: "HIGHRES_IMU", crc_extra: 93, len: 63, v1_len: 62 },
    MessageInfo { id: 116, name: "SCALED_IMU2", crc_extra: 76, len: 24, v1_len: 22 },
    MessageInfo { id: 129, name: "SCALED_IMU3", crc_extra: 46, len: 24, v1_len: 22 },
    MessageInfo { id: 148, name: "AUTOPILOT_VERSION", crc_extra: 178, len: 78, v1_len: 60 },
];

/// The entry for `id`, or `None` for a message the core does not know.
pub fn message_info(id: u32) -> Option<&'static MessageInfo> {
    MESSAGES.iter().find(|m| m.id == id)
}

/// MAV_CMD_SET_MESSAGE_INTERVAL: param1 message id, param2 interval in µs (−1 stops the
/// stream, 0 restores the default rate).
pub const MAV_CMD_SET_MESSAGE_INTERVAL: u16 = 511;
/// MAV_CMD_REQUEST_MESSAGE: param1 the id of the message the receiver should send once.
pub const MAV_CMD_REQUEST_MESSAGE: u16 = 512;
/// MAV_AUTOPILOT_PX4.
pub const MAV_AUTOPILOT_PX4: u8 = 12;
/// MAV_TYPE_GCS.
pub const MAV_TYPE_GCS: u8 = 6;
/// MAV_AUTOPILOT_INVALID: the sender is not a flight controller.
pub const MAV_AUTOPILOT_INVALID: u8 = 8;
/// MAV_STATE_ACTIVE.
pub const MAV_STATE_ACTIVE: u8 = 4;

/// HEARTBEAT (0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct Heartbeat {
    /// Autopilot-specific mode.
    pub custom_mode: u32,
    /// MAV_TYPE (`type` in the XML).
    #[serde(rename = "type")]
    pub mav_type: u8,
    /// MAV_AUTOPILOT.
    pub autopilot: u8,
    /// MAV_MODE_FLAG bits.
    pub base_mode: u8,
    /// MAV_STATE.
    pub system_status: u8,
    /// MAVLink version the sender speaks (3 for 1.0 and 2.0).
    pub mavlink_version: u8,
}

impl Heartbeat {
    /// The heartbeat a ground station sends so that the autopilot streams to it:
    /// MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, MAV_STATE_ACTIVE.
    pub const fn ground_station() -> Self {
        Heartbeat {
            custom_mode: 0,
            mav_type: MAV_TYPE_GCS,
            autopilot: MAV_AUTOPILOT_INVALID,
            base_mode: 0,
            system_status: MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }
    }

    /// The heartbeat of a PX4 quadrotor on the bench (MAV_TYPE_QUADROTOR = 2,
    /// MAV_AUTOPILOT_PX4 = 12, MAV_STATE_ACTIVE): what simulated sessions send.
    pub const fn px4_quadrotor() -> Self {
        Heartbeat {
            custom_mode: 0,
            mav_type: 2,
            autopilot: 12,
            base_mode: 0,
            system_status: MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }
    }
}

/// HIGHRES_IMU (105): SI units; on PX4 accelerometer, gyro and magnetometer are all
/// calibrated and rotated into the body frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, TS)]
pub struct HighresImu {
    /// µs (since boot or Unix epoch).
    pub time_usec: u64,
    /// m/s².
    pub xacc: f32,
    /// m/s².
    pub yacc: f32,
    /// m/s².
    pub zacc: f32,
    /// rad/s.
    pub xgyro: f32,
    /// rad/s.
    pub ygyro: f32,
    /// rad/s.
    pub zgyro: f32,
    /// gauss.
    pub xmag: f32,
    /// gauss.
    pub ymag: f32,
    /// gauss.
    pub zmag: f32,
    /// hPa.
    pub abs_pressure: f32,
    /// hPa.
    pub diff_pressure: f32,
    /// m.
    pub pressure_alt: f32,
    /// °C.
    pub temperature: f32,
    /// Bitmask of the fields updated since the last message.
    pub fields_updated: u16,
    /// Sensor instance (extension).
    pub id: u8,
}

/// SCALED_IMU (26), SCALED_IMU2 (116), SCALED_IMU3 (129): one layout, three instances.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ScaledImu {
    /// ms since boot.
    pub time_boot_ms: u32,
    /// mG.
    pub xacc: i16,
    /// mG.
    pub yacc: i16,
    /// mG.
    pub zacc: i16,
    /// mrad/s.
    pub xgyro: i16,
    /// mrad/s.
    pub ygyro: i16,
    /// mrad/s.
    pub zgyro: i16,
    /// mgauss.
    pub xmag: i16,
    /// mgauss.
    pub ymag: i16,
    /// mgauss.
    pub zmag: i16,
    /// c°C (extension; 0 means not sent).
    pub temperature: i16,
}

/// RAW_IMU (27): the sensors' raw readings, no scaling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct RawImu {
    /// µs.
    pub time_usec: u64,
    /// Raw accelerometer x.
    pub xacc: i16,
    /// Raw accelerometer y.
    pub yacc: i16,
    /// Raw accelerometer z.
    pub zacc: i16,
    /// Raw gyro x.
    pub xgyro: i16,
    /// Raw gyro y.
    pub ygyro: i16,
    /// Raw gyro z.
    pub zgyro: i16,
    /// Raw magnetometer x.
    pub xmag: i16,
    /// Raw magnetometer y.
    pub ymag: i16,
    /// Raw magnetometer z.
    pub zmag: i16,
    /// Sensor instance (extension).
    pub id: u8,
    /// c°C (extension).
    pub temperature: i16,
}

/// COMMAND_LONG (76).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct CommandLong {
    /// Parameter 1.
    pub param1: f32,
    /// Parameter 2.
    pub param2: f32,
    /// Parameter 3.
    pub param3: f32,
    /// Parameter 4.
    pub param4: f32,
    /// Parameter 5.
    pub param5: f32,
    /// Parameter 6.
    pub param6: f32,
    /// Parameter 7.
    pub param7: f32,
    /// MAV_CMD.
    pub command: u16,
    /// System that should execute the command.
    pub target_system: u8,
    /// Component that should execute the command (0 for all).
    pub target_component: u8,
    /// 0 for the first transmission, then incremented on each retry.
    pub confirmation: u8,
}

/// COMMAND_ACK (77).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct CommandAck {
    /// MAV_CMD being acknowledged.
    pub command: u16,
    /// MAV_RESULT (0 accepted).
    pub result: u8,
    /// Progress in percent (extension).
    pub progress: u8,
    /// Additional result (extension).
    pub result_param2: i32,
    /// System that sent the command (extension).
    pub target_system: u8,
    /// Component that sent the command (extension).
    pub target_component: u8,
}

/// A parameter's name as MAVLink carries it: 16 bytes, null-padded when shorter, without a
/// terminating null when exactly 16 characters long. The bytes are kept as received, so a
/// payload decodes and encodes back bit for bit; it serialises as the name ([`ParamId::name`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct ParamId(pub [u8; 16]);

impl ParamId {
    /// Length of the field.
    pub const LEN: usize = 16;

    /// The field for `name`: `None` when the name is longer than 16 bytes, empty, or holds
    /// a null byte or anything but printable ASCII.
    pub fn new(name: &str) -> Option<ParamId> {
        let bytes = name.as_bytes();
        if bytes.is_empty() || bytes.len() > Self::LEN || !bytes.iter().all(|b| b.is_ascii_graphic()) {
            return None;
        }
        let mut id = [0u8; 16];
        id[..bytes.len()].copy_from_slice(bytes);
        Some(ParamId(id))
    }

    /// The name: the bytes up to the first null (all 16 when there is none), with any byte
    /// that is not ASCII shown as U+FFFD.
    pub fn name(&self) -> String {
        let end = self.0.iter().position(|&b| b == 0).unwrap_or(Self::LEN);
        String::from_utf8_lossy(self.0.get(..end).unwrap_or_default()).into_owned()
    }
}

impl Serialize for ParamId {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.name())
    }
}

/// PARAM_REQUEST_READ (20): ask for one parameter, by index or (index −1) by name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ParamRequestRead {
    /// Index of the parameter, or −1 to use `param_id`.
    pub param_index: i16,
    /// System id.
    pub target_system: u8,
    /// Component id.
    pub target_component: u8,
    /// The name (ignored unless `param_index` is −1).
    #[ts(as = "String")]
    pub param_id: ParamId,
}

/// PARAM_REQUEST_LIST (21): ask for every parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ParamRequestList {
    /// System id.
    pub target_system: u8,
    /// Component id.
    pub target_component: u8,
}

/// PARAM_VALUE (22): one parameter, with its index and the total count. How `param_value`
/// carries an integer depends on the autopilot ([`ParamEncoding`](super::ParamEncoding)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ParamValue {
    /// The value, as the four bytes of a float (byte-wise) or the float of the value (C-cast).
    pub param_value: f32,
    /// Number of parameters on the component.
    pub param_count: u16,
    /// Index of this one (65535 for a parameter not in the list).
    pub param_index: u16,
    /// The name.
    #[ts(as = "String")]
    pub param_id: ParamId,
    /// MAV_PARAM_TYPE.
    pub param_type: u8,
}

/// PARAM_SET (23): set one parameter; the component answers with PARAM_VALUE.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ParamSet {
    /// The value, encoded as for PARAM_VALUE.
    pub param_value: f32,
    /// System id.
    pub target_system: u8,
    /// Component id.
    pub target_component: u8,
    /// The name.
    #[ts(as = "String")]
    pub param_id: ParamId,
    /// MAV_PARAM_TYPE.
    pub param_type: u8,
}

/// AUTOPILOT_VERSION (148, in `standard.xml`): versions, ids and the capability bits,
/// among them how parameter values are encoded.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct AutopilotVersion {
    /// MAV_PROTOCOL_CAPABILITY bits.
    pub capabilities: u64,
    /// Hardware UID (superseded by `uid2`).
    pub uid: u64,
    /// Firmware version (major, minor, patch, type from the most significant byte).
    pub flight_sw_version: u32,
    /// Middleware version.
    pub middleware_sw_version: u32,
    /// Operating system version.
    pub os_sw_version: u32,
    /// Board version.
    pub board_version: u32,
    /// Board vendor id.
    pub vendor_id: u16,
    /// Product id.
    pub product_id: u16,
    /// First bytes of the firmware's git hash.
    pub flight_custom_version: [u8; 8],
    /// First bytes of the middleware's git hash.
    pub middleware_custom_version: [u8; 8],
    /// First bytes of the operating system's git hash.
    pub os_custom_version: [u8; 8],
    /// Hardware UID (extension).
    pub uid2: [u8; 18],
}

/// A decoded message. Serialises as `{"name": "HIGHRES_IMU", "fields": {…}}` with the
/// XML's field names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
#[serde(tag = "name", content = "fields")]
pub enum Message {
    /// HEARTBEAT (0).
    #[serde(rename = "HEARTBEAT")]
    Heartbeat(Heartbeat),
    /// PARAM_REQUEST_READ (20).
    #[serde(rename = "PARAM_REQUEST_READ")]
    ParamRequestRead(ParamRequestRead),
    /// PARAM_REQUEST_LIST (21).
    #[serde(rename = "PARAM_REQUEST_LIST")]
    ParamRequestList(ParamRequestList),
    /// PARAM_VALUE (22).
    #[serde(rename = "PARAM_VALUE")]
    ParamValue(ParamValue),
    /// PARAM_SET (23).
    #[serde(rename = "PARAM_SET")]
    ParamSet(ParamSet),
    /// SCALED_IMU (26).
    #[serde(rename = "SCALED_IMU")]
    ScaledImu(ScaledImu),
    /// RAW_IMU (27).
    #[serde(rename = "RAW_IMU")]
    RawImu(RawImu),
    /// COMMAND_LONG (76).
    #[serde(rename = "COMMAND_LONG")]
    CommandLong(CommandLong),
    /// COMMAND_ACK (77).
    #[serde(rename = "COMMAND_ACK")]
    CommandAck(CommandAck),
    /// HIGHRES_IMU (105).
    #[serde(rename = "HIGHRES_IMU")]
    HighresImu(HighresImu),
    /// SCALED_IMU2 (116).
    #[serde(rename = "SCALED_IMU2")]
    ScaledImu2(ScaledImu),
    /// SCALED_IMU3 (129).
    #[serde(rename = "SCALED_IMU3")]
    ScaledImu3(ScaledImu),
    /// AUTOPILOT_VERSION (148).
    #[serde(rename = "AUTOPILOT_VERSION")]
    AutopilotVersion(AutopilotVersion),
}

impl Message {
    /// The message id.
    pub fn id(&self) -> u32 {
        match self {
            Message::Heartbeat(_) => 0,
            Message::ParamRequestRead(_) => 20,
            Message::ParamRequestList(_) => 21,
            Message::ParamValue(_) => 22,
            Message::ParamSet(_) => 23,
            Message::ScaledImu(_) => 26,
            Message::RawImu(_) => 27,
            Message::CommandLong(_) => 76,
            Message::CommandAck(_) => 77,
            Message::HighresImu(_) => 105,
            Message::ScaledImu2(_) => 116,
            Message::ScaledImu3(_) => 129,
            Message::AutopilotVersion(_) => 148,
        }
    }

    /// The table entry (name, CRC_EXTRA, lengths).
    pub fn info(&self) -> &'static MessageInfo {
        // Every variant has an entry; the fallback only keeps this total.
        message_info(self.id()).unwrap_or(&MESSAGES[0])
    }

    /// The XML name (`"SCALED_IMU2"`).
    pub fn name(&self) -> &'static str {
        self.info().name
    }
}
