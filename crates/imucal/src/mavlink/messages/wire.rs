//! The messages' wire form: decoding a payload (MAVLink 2 truncation read as zeros) and
//! writing the full one, in the field order the module docs describe.

use super::*;

/// Reads little-endian fields one after another; past the end it reads zeros, which is
/// exactly MAVLink 2's rule for a payload whose trailing zeros were cut off.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.bytes.get(self.pos + i).copied().unwrap_or(0);
        }
        self.pos += N;
        out
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn i16(&mut self) -> i16 {
        i16::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    fn param_id(&mut self) -> ParamId {
        ParamId(self.take())
    }
}

fn scaled_imu(r: &mut Reader<'_>) -> ScaledImu {
    ScaledImu {
        time_boot_ms: r.u32(),
        xacc: r.i16(),
        yacc: r.i16(),
        zacc: r.i16(),
        xgyro: r.i16(),
        ygyro: r.i16(),
        zgyro: r.i16(),
        xmag: r.i16(),
        ymag: r.i16(),
        zmag: r.i16(),
        temperature: r.i16(),
    }
}

fn put_scaled_imu(w: &mut Vec<u8>, m: &ScaledImu) {
    w.extend(m.time_boot_ms.to_le_bytes());
    for v in [m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag] {
        w.extend(v.to_le_bytes());
    }
    w.extend(m.temperature.to_le_bytes());
}

// The largest messages read (Message::decode) and written (Message::payload), field by field
// in wire order.

fn command_long(r: &mut Reader<'_>) -> CommandLong {
    CommandLong {
        param1: r.f32(),
        param2: r.f32(),
        param3: r.f32(),
        param4: r.f32(),
        param5: r.f32(),
        param6: r.f32(),
        param7: r.f32(),
        command: r.u16(),
        target_system: r.u8(),
        target_component: r.u8(),
        confirmation: r.u8(),
    }
}

fn put_command_long(w: &mut Vec<u8>, m: &CommandLong) {
    for p in [m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7] {
        w.extend(p.to_le_bytes());
    }
    w.extend(m.command.to_le_bytes());
    w.extend([m.target_system, m.target_component, m.confirmation]);
}

fn highres_imu(r: &mut Reader<'_>) -> HighresImu {
    HighresImu {
        time_usec: r.u64(),
        xacc: r.f32(),
        yacc: r.f32(),
        zacc: r.f32(),
        xgyro: r.f32(),
        ygyro: r.f32(),
        zgyro: r.f32(),
        xmag: r.f32(),
        ymag: r.f32(),
        zmag: r.f32(),
        abs_pressure: r.f32(),
        diff_pressure: r.f32(),
        pressure_alt: r.f32(),
        temperature: r.f32(),
        fields_updated: r.u16(),
        id: r.u8(),
    }
}

fn put_highres_imu(w: &mut Vec<u8>, m: &HighresImu) {
    w.extend(m.time_usec.to_le_bytes());
    for v in [
        m.xacc,
        m.yacc,
        m.zacc,
        m.xgyro,
        m.ygyro,
        m.zgyro,
        m.xmag,
        m.ymag,
        m.zmag,
        m.abs_pressure,
        m.diff_pressure,
        m.pressure_alt,
        m.temperature,
    ] {
        w.extend(v.to_le_bytes());
    }
    w.extend(m.fields_updated.to_le_bytes());
    w.push(m.id);
}

fn autopilot_version(r: &mut Reader<'_>) -> AutopilotVersion {
    AutopilotVersion {
        capabilities: r.u64(),
        uid: r.u64(),
        flight_sw_version: r.u32(),
        middleware_sw_version: r.u32(),
        os_sw_version: r.u32(),
        board_version: r.u32(),
        vendor_id: r.u16(),
        product_id: r.u16(),
        flight_custom_version: r.take(),
        middleware_custom_version: r.take(),
        os_custom_version: r.take(),
        uid2: r.take(),
    }
}

fn put_autopilot_version(w: &mut Vec<u8>, m: &AutopilotVersion) {
    w.extend(m.capabilities.to_le_bytes());
    w.extend(m.uid.to_le_bytes());
    for v in [m.flight_sw_version, m.middleware_sw_version, m.os_sw_version, m.board_version] {
        w.extend(v.to_le_bytes());
    }
    w.extend(m.vendor_id.to_le_bytes());
    w.extend(m.product_id.to_le_bytes());
    w.extend(m.flight_custom_version);
    w.extend(m.middleware_custom_version);
    w.extend(m.os_custom_version);
    w.extend(m.uid2);
}

impl Message {
    /// Decodes the payload of message `id`; bytes missing at the end read as zero (MAVLink 2
    /// truncation, or MAVLink 1 without extensions), bytes beyond the known fields (a newer
    /// dialect's extensions) are ignored. `None` for an id the core does not know.
    pub fn decode(id: u32, payload: &[u8]) -> Option<Message> {
        let r = &mut Reader { bytes: payload, pos: 0 };
        Some(match id {
            0 => Message::Heartbeat(Heartbeat {
                custom_mode: r.u32(),
                mav_type: r.u8(),
                autopilot: r.u8(),
                base_mode: r.u8(),
                system_status: r.u8(),
                mavlink_version: r.u8(),
            }),
            20 => Message::ParamRequestRead(ParamRequestRead {
                param_index: r.i16(),
                target_system: r.u8(),
                target_component: r.u8(),
                param_id: r.param_id(),
            }),
            21 => Message::ParamRequestList(ParamRequestList {
                target_system: r.u8(),
                target_component: r.u8(),
            }),
            22 => Message::ParamValue(ParamValue {
                param_value: r.f32(),
                param_count: r.u16(),
                param_index: r.u16(),
                param_id: r.param_id(),
                param_type: r.u8(),
            }),
            23 => Message::ParamSet(ParamSet {
                param_value: r.f32(),
                target_system: r.u8(),
                target_component: r.u8(),
                param_id: r.param_id(),
                param_type: r.u8(),
            }),
            26 => Message::ScaledImu(scaled_imu(r)),
            27 => Message::RawImu(RawImu {
                time_usec: r.u64(),
                xacc: r.i16(),
                yacc: r.i16(),
                zacc: r.i16(),
                xgyro: r.i16(),
                ygyro: r.i16(),
                zgyro: r.i16(),
                xmag: r.i16(),
                ymag: r.i16(),
                zmag: r.i16(),
                id: r.u8(),
                temperature: r.i16(),
            }),
            76 => Message::CommandLong(command_long(r)),
            77 => Message::CommandAck(CommandAck {
                command: r.u16(),
                result: r.u8(),
                progress: r.u8(),
                result_param2: r.i32(),
                target_system: r.u8(),
                target_component: r.u8(),
            }),
            105 => Message::HighresImu(highres_imu(r)),
            116 => Message::ScaledImu2(scaled_imu(r)),
            129 => Message::ScaledImu3(scaled_imu(r)),
            148 => Message::AutopilotVersion(autopilot_version(r)),
            _ => return None,
        })
    }

    /// The full payload (all extension fields, no truncation).
    pub fn payload(&self) -> Vec<u8> {
        let mut w = Vec::with_capacity(self.info().len);
        match self {
            Message::Heartbeat(m) => {
                w.extend(m.custom_mode.to_le_bytes());
                w.extend([m.mav_type, m.autopilot, m.base_mode, m.system_status]);
                w.push(m.mavlink_version);
            }
            Message::ParamRequestRead(m) => {
                w.extend(m.param_index.to_le_bytes());
                w.extend([m.target_system, m.target_component]);
                w.extend(m.param_id.0);
            }
            Message::ParamRequestList(m) => w.extend([m.target_system, m.target_component]),
            Message::ParamValue(m) => {
                w.extend(m.param_value.to_le_bytes());
                w.extend(m.param_count.to_le_bytes());
                w.extend(m.param_index.to_le_bytes());
                w.extend(m.param_id.0);
                w.push(m.param_type);
            }
            Message::ParamSet(m) => {
                w.extend(m.param_value.to_le_bytes());
                w.extend([m.target_system, m.target_component]);
                w.extend(m.param_id.0);
                w.push(m.param_type);
            }
            Message::ScaledImu(m) | Message::ScaledImu2(m) | Message::ScaledImu3(m) => {
                put_scaled_imu(&mut w, m)
            }
            Message::AutopilotVersion(m) => put_autopilot_version(&mut w, m),
            Message::RawImu(m) => {
                w.extend(m.time_usec.to_le_bytes());
                for v in [m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag] {
                    w.extend(v.to_le_bytes());
                }
                w.push(m.id);
                w.extend(m.temperature.to_le_bytes());
            }
            Message::CommandLong(m) => put_command_long(&mut w, m),
            Message::CommandAck(m) => {
                w.extend(m.command.to_le_bytes());
                w.extend([m.result, m.progress]);
                w.extend(m.result_param2.to_le_bytes());
                w.extend([m.target_system, m.target_component]);
            }
            Message::HighresImu(m) => put_highres_imu(&mut w, m),
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn payload_lengths_match_the_table_and_round_trip() {
        let mut rng = crate::simulate::Rng::new(0x9E37_79B9_7F4A_7C15);
        for info in MESSAGES {
            let bytes: Vec<u8> = (0..info.len).map(|_| rng.next_u64() as u8).collect();
            let m = Message::decode(info.id, &bytes).expect("known id");
            assert_eq!(m.id(), info.id);
            assert_eq!(m.name(), info.name);
            let p = m.payload();
            assert_eq!(p.len(), info.len, "{}", info.name);
            // Floats with NaN bit patterns still round-trip bit for bit through to/from_le_bytes.
            assert_eq!(p, bytes, "{}", info.name);
        }
        assert!(Message::decode(30, &[0; 28]).is_none());
    }

    #[test]
    fn missing_trailing_bytes_read_as_zero() {
        let full = Message::CommandAck(CommandAck {
            command: 511,
            result: 0,
            progress: 0,
            result_param2: 0,
            target_system: 0,
            target_component: 0,
        });
        assert_eq!(Message::decode(77, &[0xFF, 0x01]), Some(full));
        assert_eq!(Message::decode(77, &[]).map(|m| m.payload()), Some(vec![0; 10]));
    }
}
