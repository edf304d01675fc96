//! What the whole IMU's calibration says of a recording beyond the fit, and PX4's offsets in
//! PX4's unit.
//!
//! - **Units.** The fit works in any unit (the scale is read off the turns), so the scale
//!   tells the unit: about 1 is rad/s, as PX4 logs its rates; about π/180 is deg/s; anything
//!   else is raw counts. PX4's `CAL_GYRO0_*OFF` are in rad/s and subtracted from its own raw
//!   rad/s, so they are `−b` for rad/s, `−b · π/180` for deg/s and `−K b` (the bias in rad/s)
//!   for counts, each with a note but rad/s.
//! - **Saturation.** A rate stuck at the recording's extreme on an axis for
//!   [`SATURATED_RUN`] records or more within a turn is the sensor's range: the turn's
//!   integrated angle is short of the real one.
//! - **Too fast.** Above [`MAX_STEP_DEG`] between two records the integration's error grows
//!   (imu_tk's RK4 assumes the rate changes little within a step).

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::capture::StillInterval;
use crate::fit::gyro::GyroFit;
use crate::lang::Note;

/// Records in a row at an axis's extreme that make a turn saturated.
pub const SATURATED_RUN: usize = 3;
/// The most a turn may rotate between two records (°), the live capture's rule too.
pub use crate::capture::MAX_STEP_DEG;
/// How close the scale must be to 1 or π/180 (relative) to name the unit.
const UNIT_TOLERANCE: f64 = 0.1;

crate::messages! {
    /// What the whole IMU's checks say (module docs).
    #[derive(Debug, Clone, PartialEq)]
    pub enum ImuNote about File {
        /// The rates were logged in deg/s.
        Degrees { scale: f64 } => "gyro.degrees",
            en: "the gyroscope's scale is {scale:.5} ≈ π/180: its rates were in deg/s, not rad/s. The fit holds either way; the PX4 offsets are converted to rad/s, PX4's unit",
            zh: "陀螺仪的比例因子为 {scale:.5} ≈ π/180：角速度单位是 deg/s 而不是 rad/s。拟合不受影响；PX4 偏置已换算为 PX4 使用的 rad/s";
        /// The rates are raw counts.
        Counts { scale: f64 } => "gyro.counts",
            en: "the gyroscope's scale is {scale:.4e} rad/s per unit: its rates are raw counts, not rad/s. The PX4 offsets are the bias in rad/s (K b); PX4 applies them to its own rad/s rates",
            zh: "陀螺仪的比例因子为每单位 {scale:.4e} rad/s：角速度是原始计数而不是 rad/s。PX4 偏置为换算到 rad/s 的零偏（K b）；PX4 将其用于自身以 rad/s 为单位的角速度";
        /// Rates stuck at the sensor's range during turns.
        Saturated { turns: String, value: f64 } => "gyro.saturated",
            let list = turns;
            en: "turns {list} hold rates stuck at {value}, the recording's extreme, for {SATURATED_RUN} records or more: the gyroscope saturated and those turns' angles are too small. Turn more slowly",
            zh: "第 {list} 次转动中角速度连续 {SATURATED_RUN} 条以上停在 {value}（整个记录的极值）：陀螺仪已饱和，这些转动的角度偏小。请转得慢一些";
        /// A turn too fast for the sample rate.
        TooFast { turn: usize, degrees: f64 } => "gyro.too_fast",
            en: "turn {turn} rotates up to {degrees:.1}° between two records, more than {MAX_STEP_DEG}°: too fast for the sample rate, and the integration loses accuracy. Turn more slowly or log faster",
            zh: "第 {turn} 次转动在相邻两条记录之间最多转过 {degrees:.1}°，超过 {MAX_STEP_DEG}°：相对采样率太快，积分精度下降。请转得慢一些或提高采样率";
    }
}

/// The unit of the rates, from the fitted scale.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RateUnit {
    RadPerS,
    DegPerS,
    Counts,
}

fn rate_unit(scale: f64) -> RateUnit {
    let near = |unit: f64| (scale / unit - 1.0).abs() < UNIT_TOLERANCE;
    if near(1.0) {
        RateUnit::RadPerS
    } else if near(PI / 180.0) {
        RateUnit::DegPerS
    } else {
        RateUnit::Counts
    }
}

/// PX4's `CAL_GYRO0_{X,Y,Z}OFF` (rad/s, subtracted) and the note on the rates' unit.
pub(super) fn px4_offsets(fit: &GyroFit) -> (Vec<(String, f64)>, Option<Note>) {
    let (k, b) = (fit.model.scale, fit.model.bias);
    let mean_scale = k.iter().sum::<f64>() / 3.0;
    let unit = rate_unit(mean_scale);
    let offset = |i: usize| match unit {
        RateUnit::RadPerS => -b[i],
        RateUnit::DegPerS => -b[i] * PI / 180.0,
        RateUnit::Counts => -k[i] * b[i],
    };
    let params =
        ["X", "Y", "Z"].iter().enumerate().map(|(i, a)| (format!("CAL_GYRO0_{a}OFF"), offset(i))).collect();
    let note = match unit {
        RateUnit::RadPerS => None,
        RateUnit::DegPerS => Some(Note::of(&ImuNote::Degrees { scale: mean_scale })),
        RateUnit::Counts => Some(Note::of(&ImuNote::Counts { scale: mean_scale })),
    };
    (params, note)
}

/// The turns (numbered from 1) whose rates stay at an axis's extreme over the whole
/// recording for [`SATURATED_RUN`] records or more, and the first such value.
pub(super) fn saturation(gyro: &[Vector3<f64>], intervals: &[StillInterval]) -> Option<Note> {
    let extreme: [f64; 3] = [0, 1, 2].map(|i| gyro.iter().map(|x| x[i].abs()).fold(0.0, f64::max));
    let mut turns = Vec::new();
    let mut value = None;
    for (n, w) in intervals.windows(2).enumerate() {
        let rates = &gyro[w[0].end..w[1].start];
        let stuck = (0..3).find_map(|i| {
            let at = |x: &Vector3<f64>| extreme[i] > 0.0 && x[i].abs() == extreme[i];
            let longest = rates.iter().fold((0, 0), |(run, best), x| {
                let run = if at(x) { run + 1 } else { 0 };
                (run, best.max(run))
            });
            (longest.1 >= SATURATED_RUN).then_some(extreme[i])
        });
        if let Some(v) = stuck {
            turns.push((n + 1).to_string());
            value.get_or_insert(v);
        }
    }
    let value = value?;
    Some(Note::of(&ImuNote::Saturated { turns: turns.join(", "), value }))
}

/// The first turn that rotates more than [`MAX_STEP_DEG`] between two records under the
/// fitted model.
pub(super) fn too_fast(
    gyro: &[Vector3<f64>],
    intervals: &[StillInterval],
    fit: &GyroFit,
    rate_hz: f64,
) -> Option<Note> {
    intervals.windows(2).enumerate().find_map(|(n, w)| {
        let fastest =
            gyro[w[0].end..w[1].start].iter().map(|x| fit.model.apply(x).norm()).fold(0.0, f64::max);
        let degrees = (fastest / rate_hz).to_degrees();
        (degrees > MAX_STEP_DEG).then(|| Note::of(&ImuNote::TooFast { turn: n + 1, degrees }))
    })
}

#[cfg(test)]
mod tests {
    use crate::experiment::{calibrate_imu, GyroRequest};
    use crate::simulate::{simulate_imu, ImuSimOptions};
    use nalgebra::Vector3;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn codes(notes: &[crate::lang::Note]) -> Vec<&'static str> {
        notes.iter().map(|n| n.code).collect()
    }

    #[test]
    fn rates_in_rad_per_s_need_no_note() {
        let s = simulate_imu(31, &ImuSimOptions::default());
        let out = calibrate_imu(&s.acc, &s.gyro, s.rate_hz, &GyroRequest::default()).unwrap();
        assert_eq!(codes(&out.notes), Vec::<&str>::new());
    }

    #[test]
    fn rates_in_degrees_are_named_and_px4_gets_rad_per_s() {
        let s = simulate_imu(32, &ImuSimOptions::default());
        let degrees: Vec<Vector3<f64>> = s.gyro.iter().map(|x| x * 180.0 / std::f64::consts::PI).collect();
        let out = calibrate_imu(&s.acc, &degrees, s.rate_hz, &GyroRequest::default()).unwrap();
        assert_eq!(codes(&out.notes), ["gyro.degrees"]);
        for (i, (name, value)) in out.px4_params.iter().enumerate() {
            assert!(
                (value + s.gyro_truth.bias[i]).abs() < 1e-3,
                "{name} = {value} against {}",
                -s.gyro_truth.bias[i]
            );
        }
        assert!(out.notes[0].zh.contains("deg/s"));
    }

    #[test]
    fn rates_clipped_at_the_sensors_range_are_named() {
        let s = simulate_imu(33, &ImuSimOptions::default());
        let peak = s.gyro.iter().map(|x| x.amax()).fold(0.0, f64::max);
        let range = 0.6 * peak;
        let clipped: Vec<Vector3<f64>> = s.gyro.iter().map(|x| x.map(|v| v.clamp(-range, range))).collect();
        let out = calibrate_imu(&s.acc, &clipped, s.rate_hz, &GyroRequest::default()).unwrap();
        let saturated = out.notes.iter().find(|n| n.code == "gyro.saturated").expect("a saturation note");
        assert!(saturated.en.contains(&format!("{range}")), "{}", saturated.en);
    }

    #[test]
    fn turns_too_fast_for_the_rate_are_named() {
        // Each turn in a tenth of a second: ten records for up to 180°.
        let s = simulate_imu(34, &ImuSimOptions { turn_s: 0.1, ..ImuSimOptions::default() });
        let out = calibrate_imu(&s.acc, &s.gyro, s.rate_hz, &GyroRequest::default()).unwrap();
        let fast = out.notes.iter().find(|n| n.code == "gyro.too_fast").expect("a too-fast note");
        assert!(fast.en.contains("between two records"), "{}", fast.en);
    }
}
