//! A simulated flight as a PX4 ULog ([`simulate_flight`]), for the flight tab's built-in
//! sample and `calib simulate flight`: a known compass in the air over a known place.
//!
//! Two minutes of turns, banks and climbs; the magnetometer (raw `sensor_mag`, 50 Hz) sees
//! the World Magnetic Model's field turned by the attitude (`vehicle_attitude`, 100 Hz) as
//! `m = M⁻¹ Rᵀ e − b + c u + n`, with the mounting `R` a rotation PX4's `CAL_MAG0_ROT` does
//! not name (the log says 0), offsets `b`, soft iron `M` and an interference `c` per ampere of
//! the battery current (`battery_status`, 10 Hz); a GPS fix with the UTC time
//! (`vehicle_gps_position`, 5 Hz). The seed draws the truth ([`FlightTruth`]) and the noise.
//! The ULog is written as PX4's logger writes it (its formats, parameters, subscriptions
//! and data messages, trailing padding left out).

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::inflight::{earth_field, Mounting, Place};
use crate::io::flight::Autopilot;
use crate::simulate::Rng;

/// What the simulated compass is.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FlightTruth {
    /// PX4's rotation id of the real mounting.
    pub mounting: u8,
    /// Offsets (gauss), soft iron (rows), interference (gauss per ampere).
    pub b: [f64; 3],
    pub m: [[f64; 3]; 3],
    pub c: [f64; 3],
    pub noise_gauss: f64,
    pub place: Place,
}

/// The place and date of every simulated flight (Trondheim, 2025-06-01).
pub const FLIGHT_PLACE: Place =
    Place { latitude_deg: 63.43, longitude_deg: 10.40, height_m: 50.0, year: 2025, month: 6, day: 1 };
/// 2025-06-01 12:00 UTC, µs since 1970.
const UTC_START_US: u64 = 1_748_779_200_000_000;
const SECONDS: u64 = 120;

/// Formats as PX4's logger writes them (uORB's fields, padding named as it names it).
const FORMATS: [(&str, &str); 4] = [
    ("sensor_mag", "uint64_t timestamp;uint64_t timestamp_sample;uint32_t device_id;float x;float y;float z;float temperature;uint32_t error_count;bool is_external;uint8_t[7] _padding0;"),
    ("vehicle_attitude", "uint64_t timestamp;uint64_t timestamp_sample;float[4] q;float[4] delta_q_reset;uint8_t quat_reset_counter;uint8_t[7] _padding0;"),
    ("vehicle_gps_position", "uint64_t timestamp;uint64_t time_utc_usec;int32_t lat;int32_t lon;int32_t alt;uint8_t fix_type;uint8_t[3] _padding0;"),
    ("battery_status", "uint64_t timestamp;float voltage_v;float current_a;uint8_t connected;uint8_t[7] _padding0;"),
];

/// A ULog being written: the header, then messages of `u16 size, u8 type, body`.
struct UlogWriter(Vec<u8>);

impl UlogWriter {
    fn new(start_us: u64) -> Self {
        let mut out = b"ULog\x01\x12\x35\x01".to_vec();
        out.extend(start_us.to_le_bytes());
        let mut w = UlogWriter(out);
        // FLAG_BITS: no compatible or incompatible flags, no appended data.
        w.message(b'B', &[0; 40]);
        w
    }

    fn message(&mut self, kind: u8, body: &[u8]) {
        self.0.extend((body.len() as u16).to_le_bytes());
        self.0.push(kind);
        self.0.extend(body);
    }

    fn parameter(&mut self, name: &str, value: i32) {
        let key = format!("int32_t {name}");
        let mut body = vec![key.len() as u8];
        body.extend(key.as_bytes());
        body.extend(value.to_le_bytes());
        self.message(b'P', &body);
    }

    fn data(&mut self, msg_id: u16, fields: &[u8]) {
        let mut body = msg_id.to_le_bytes().to_vec();
        body.extend(fields);
        self.message(b'D', &body);
    }
}

/// Little-endian fields of one data message.
#[derive(Default)]
struct Fields(Vec<u8>);

impl Fields {
    fn u64(mut self, v: u64) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn u32(mut self, v: u32) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn i32(mut self, v: i32) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn f32(mut self, v: f64) -> Self {
        self.0.extend((v as f32).to_le_bytes());
        self
    }
    fn u8(mut self, v: u8) -> Self {
        self.0.push(v);
        self
    }
}

/// The attitude at `t` seconds (body → NED, `w, x, y, z`): yawing at 0.4 rad/s, banking
/// up to 57° and pitching up to 40°.
fn attitude(t: f64) -> [f64; 4] {
    let (roll, pitch, yaw) = (1.0 * libm::sin(0.31 * t), 0.7 * libm::cos(0.17 * t), 0.4 * t);
    let (sr, cr) = libm::sincos(roll / 2.0);
    let (sp, cp) = libm::sincos(pitch / 2.0);
    let (sy, cy) = libm::sincos(yaw / 2.0);
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

/// NED → body by the unit quaternion `q` (`qᵀ v`).
fn to_body(q: [f64; 4], v: Vector3<f64>) -> Vector3<f64> {
    let [w, x, y, z] = q;
    let r = Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    );
    r.transpose() * v
}

fn current(t: f64) -> f64 {
    16.0 + 10.0 * libm::sin(0.23 * t)
}

/// The truth the seed draws: offsets ±(0.03–0.15) G, soft iron 1 ± 0.05 with off-diagonals
/// ±0.03, interference ±(0.5–3) mG/A, mounted yaw 90°, 180° or 270°.
fn truth(rng: &mut Rng) -> FlightTruth {
    let mut signed = |lo: f64, hi: f64| {
        let v = lo + (hi - lo) * rng.uniform();
        if rng.uniform() < 0.5 {
            -v
        } else {
            v
        }
    };
    let b = [0; 3].map(|_| signed(0.03, 0.15));
    let d = [0; 3].map(|_| 1.0 + signed(0.0, 0.05));
    let o = [0; 3].map(|_| signed(0.0, 0.03));
    let c = [0; 3].map(|_| signed(0.5e-3, 3e-3));
    let mounting = [2, 4, 6][(rng.uniform() * 3.0) as usize % 3];
    FlightTruth {
        mounting,
        b,
        m: [[d[0], o[0], o[1]], [o[0], d[1], o[2]], [o[1], o[2], d[2]]],
        c,
        noise_gauss: 0.002,
        place: FLIGHT_PLACE,
    }
}

/// A simulated flight's ULog and its truth ([module docs](self)).
pub fn simulate_flight(seed: u64) -> (Vec<u8>, FlightTruth) {
    let mut rng = Rng::new(seed);
    let truth = truth(&mut rng);
    let field = earth_field(&FLIGHT_PLACE).map(|f| Vector3::from(f.ned_gauss)).unwrap_or_default();
    let r =
        Mounting::of(Autopilot::Px4, truth.mounting).map(|m| m.matrix()).unwrap_or_else(Matrix3::identity);
    let m = Matrix3::from(truth.m).transpose();
    let inverse = m.try_inverse().unwrap_or_else(Matrix3::identity);
    let (b, c) = (Vector3::from(truth.b), Vector3::from(truth.c));

    let t0 = 1_000_000u64;
    let mut w = UlogWriter::new(t0);
    for (name, fields) in FORMATS {
        w.message(b'F', format!("{name}:{fields}").as_bytes());
    }
    w.parameter("CAL_MAG0_ID", 12_666_890);
    w.parameter("CAL_MAG0_ROT", 0);
    w.parameter("SENS_BOARD_ROT", 0);
    w.parameter("CAL_MAG_COMP_TYP", 0);
    for (id, (name, _)) in FORMATS.iter().enumerate() {
        let mut body = vec![0u8];
        body.extend((id as u16).to_le_bytes());
        body.extend(name.as_bytes());
        w.message(b'A', &body);
    }
    // Every stream on its own grid of µs, the messages in time order.
    let mut events: Vec<(u64, u16)> = Vec::new();
    for (stream, period_us, offset) in
        [(1u16, 10_000u64, 0u64), (0, 20_000, 7_000), (2, 200_000, 0), (3, 100_000, 0)]
    {
        events.extend((0..SECONDS * 1_000_000 / period_us).map(|k| (t0 + offset + k * period_us, stream)));
    }
    events.sort_unstable();
    for (t, stream) in events {
        let s = (t - t0) as f64 / 1e6;
        let fields = match stream {
            0 => {
                let e = r.transpose() * to_body(attitude(s), field);
                let x = inverse * e - b + c * current(s) + rng.normal3() * truth.noise_gauss;
                let f = Fields::default().u64(t).u64(t).u32(12_666_890).f32(x.x).f32(x.y).f32(x.z);
                // temperature, error_count, is_external; the padding left out.
                f.f32(30.0).u32(0).u8(1)
            }
            1 => {
                let q = attitude(s);
                let f = Fields::default().u64(t).u64(t).f32(q[0]).f32(q[1]).f32(q[2]).f32(q[3]);
                f.f32(0.0).f32(0.0).f32(0.0).f32(0.0).u8(0)
            }
            2 => Fields::default()
                .u64(t)
                .u64(UTC_START_US + t)
                .i32((FLIGHT_PLACE.latitude_deg * 1e7).round() as i32)
                .i32((FLIGHT_PLACE.longitude_deg * 1e7).round() as i32)
                .i32((FLIGHT_PLACE.height_m * 1e3).round() as i32)
                .u8(3),
            _ => Fields::default().u64(t).f32(22.2).f32(current(s)).u8(1),
        };
        w.data(stream, &fields.0);
    }
    (w.0, truth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::calibrate_flight_file;
    use crate::inflight::vector::{Stage, Variant};
    use crate::inflight::FlightOptions;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_simulated_flight_is_calibrated_back_to_its_truth() {
        let (bytes, truth) = simulate_flight(3);
        assert_eq!(simulate_flight(3).0, bytes, "a seed gives the same log");
        let (cal, _) = calibrate_flight_file(&bytes, None, &FlightOptions::default()).unwrap();
        assert_eq!(cal.orientation.used, truth.mounting);
        assert_eq!((cal.place.year, cal.place.month, cal.place.day), (2025, 6, 1));
        let fit = &cal.fits[cal.proposed];
        assert_eq!(fit.variant, Variant { stage: Stage::SoftIron, interference: true });
        for (k, t) in truth.b.iter().chain(&truth.c).enumerate() {
            let j = if k < 3 { k } else { 9 + k - 3 };
            let sigma = fit.sigma[j].unwrap();
            assert!(
                (fit.params[j] - t).abs() < 5.0 * sigma,
                "{}: {} ± {sigma} against {t}",
                fit.param_names[j],
                fit.params[j]
            );
        }
        assert!(cal.checks.heading_rms_after_deg < 1.0);
    }
}
