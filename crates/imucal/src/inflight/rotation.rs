//! The mounting rotations the autopilots offer for a magnetometer: PX4's `CAL_MAGn_ROT` and
//! `SENS_BOARD_ROT` (`src/lib/conversion/rotation.h`, 0–47) and ArduPilot's
//! `COMPASS_ORIENT` (`AP_Math/rotations.h`, 0–43). Both tables agree up to 40; each id is a
//! roll, pitch and yaw in degrees, and the matrix rotates sensor vectors into the body frame,
//! `Rz(yaw) Ry(pitch) Rx(roll)` (PX4's `Dcmf(Eulerf)`, ArduPilot's `from_euler`).

use nalgebra::{Matrix3, Rotation3};

use crate::io::flight::Autopilot;

/// Roll, pitch, yaw (degrees) of ids 0–40, shared by both autopilots.
const SHARED: [(f64, f64, f64); 41] = [
    (0.0, 0.0, 0.0),
    (0.0, 0.0, 45.0),
    (0.0, 0.0, 90.0),
    (0.0, 0.0, 135.0),
    (0.0, 0.0, 180.0),
    (0.0, 0.0, 225.0),
    (0.0, 0.0, 270.0),
    (0.0, 0.0, 315.0),
    (180.0, 0.0, 0.0),
    (180.0, 0.0, 45.0),
    (180.0, 0.0, 90.0),
    (180.0, 0.0, 135.0),
    (0.0, 180.0, 0.0),
    (180.0, 0.0, 225.0),
    (180.0, 0.0, 270.0),
    (180.0, 0.0, 315.0),
    (90.0, 0.0, 0.0),
    (90.0, 0.0, 45.0),
    (90.0, 0.0, 90.0),
    (90.0, 0.0, 135.0),
    (270.0, 0.0, 0.0),
    (270.0, 0.0, 45.0),
    (270.0, 0.0, 90.0),
    (270.0, 0.0, 135.0),
    (0.0, 90.0, 0.0),
    (0.0, 270.0, 0.0),
    (0.0, 180.0, 90.0),
    (0.0, 180.0, 270.0),
    (90.0, 90.0, 0.0),
    (180.0, 90.0, 0.0),
    (270.0, 90.0, 0.0),
    (90.0, 180.0, 0.0),
    (270.0, 180.0, 0.0),
    (90.0, 270.0, 0.0),
    (180.0, 270.0, 0.0),
    (270.0, 270.0, 0.0),
    (90.0, 180.0, 90.0),
    (90.0, 0.0, 270.0),
    (90.0, 68.0, 293.0),
    (0.0, 315.0, 0.0),
    (90.0, 315.0, 0.0),
];

/// PX4's ids 41–47.
const PX4_MORE: [(f64, f64, f64); 7] = [
    (270.0, 0.0, 180.0),
    (270.0, 0.0, 270.0),
    (0.0, 90.0, 180.0),
    (0.0, 9.0, 180.0),
    (0.0, 45.0, 0.0),
    (270.0, 0.0, 225.0),
    (270.0, 0.0, 315.0),
];

/// ArduPilot's ids 41–43.
const ARDUPILOT_MORE: [(f64, f64, f64); 3] = [(0.0, 7.0, 0.0), (45.0, 0.0, 0.0), (315.0, 0.0, 0.0)];

/// The ids left out of the search, as MAGFit leaves them out: an odd mounting (38, roll 90
/// pitch 68 yaw 293) and a few degrees' tilt of another id (PX4's 44, ArduPilot's 41), which
/// no flight can tell from it.
fn searched(autopilot: Autopilot, id: u8) -> bool {
    match autopilot {
        Autopilot::Px4 => !matches!(id, 38 | 44),
        Autopilot::ArduPilot => !matches!(id, 38 | 41),
    }
}

/// A mounting rotation of one autopilot's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    pub id: u8,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
}

impl Mounting {
    /// Id `id` of `autopilot`'s table (`None` beyond it). ArduPilot's id 38 is really roll
    /// 90, pitch 68.8, yaw 293.3 (its own comment); PX4 rounds it.
    pub fn of(autopilot: Autopilot, id: u8) -> Option<Mounting> {
        let more: &[(f64, f64, f64)] = match autopilot {
            Autopilot::Px4 => &PX4_MORE,
            Autopilot::ArduPilot => &ARDUPILOT_MORE,
        };
        let k = usize::from(id);
        let (roll, pitch, yaw) = match (autopilot, id) {
            (Autopilot::ArduPilot, 38) => (90.0, 68.8, 293.3),
            _ => *SHARED.get(k).or_else(|| more.get(k - SHARED.len()))?,
        };
        Some(Mounting { id, roll_deg: roll, pitch_deg: pitch, yaw_deg: yaw })
    }

    /// Every id the search tries ([`searched`]).
    pub fn searched(autopilot: Autopilot) -> Vec<Mounting> {
        (0..=u8::MAX)
            .map_while(|id| Mounting::of(autopilot, id))
            .filter(|m| searched(autopilot, m.id))
            .collect()
    }

    /// Sensor → body.
    pub fn matrix(&self) -> Matrix3<f64> {
        let r = Rotation3::from_euler_angles(
            self.roll_deg.to_radians(),
            self.pitch_deg.to_radians(),
            self.yaw_deg.to_radians(),
        );
        // Right angles give exact zeros and ones, not 6e-17.
        r.matrix().map(|v| if v.abs() < 1e-12 { 0.0 } else { v })
    }

    /// Every angle a multiple of 90°.
    pub fn is_right_angle(&self) -> bool {
        [self.roll_deg, self.pitch_deg, self.yaw_deg].iter().all(|a| a % 90.0 == 0.0)
    }

    /// `roll 180° yaw 90°`, `none`.
    pub fn describe(&self) -> String {
        let parts: Vec<String> = [("roll", self.roll_deg), ("pitch", self.pitch_deg), ("yaw", self.yaw_deg)]
            .iter()
            .filter(|(_, a)| *a != 0.0)
            .map(|(n, a)| format!("{n} {a}°"))
            .collect();
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join(" ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn yaw_90_turns_the_sensors_x_into_the_bodys_y() {
        // rotation.cpp's ROTATION_YAW_90 case: x' = −y, y' = x.
        let m = Mounting::of(Autopilot::Px4, 2).unwrap().matrix();
        assert_eq!(m * Vector3::new(1.0, 2.0, 3.0), Vector3::new(-2.0, 1.0, 3.0));
        // ROTATION_ROLL_180: y' = −y, z' = −z.
        let m = Mounting::of(Autopilot::Px4, 8).unwrap().matrix();
        assert_eq!(m * Vector3::new(1.0, 2.0, 3.0), Vector3::new(1.0, -2.0, -3.0));
        // ROTATION_PITCH_90: x' = z, z' = −x.
        let m = Mounting::of(Autopilot::Px4, 24).unwrap().matrix();
        assert_eq!(m * Vector3::new(1.0, 2.0, 3.0), Vector3::new(3.0, 2.0, -1.0));
    }

    #[test]
    fn the_tables_differ_only_after_40() {
        for id in 0..=40 {
            let (p, a) =
                (Mounting::of(Autopilot::Px4, id).unwrap(), Mounting::of(Autopilot::ArduPilot, id).unwrap());
            if id != 38 {
                assert_eq!(p, a);
            }
        }
        assert_eq!(Mounting::of(Autopilot::Px4, 47).unwrap().yaw_deg, 315.0);
        assert!(Mounting::of(Autopilot::Px4, 48).is_none());
        assert_eq!(Mounting::of(Autopilot::ArduPilot, 43).unwrap().roll_deg, 315.0);
        assert!(Mounting::of(Autopilot::ArduPilot, 44).is_none());
        assert_eq!(Mounting::searched(Autopilot::Px4).len(), 46);
        assert_eq!(Mounting::searched(Autopilot::ArduPilot).len(), 42);
    }
}
