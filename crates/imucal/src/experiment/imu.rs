//! What the page's whole-IMU tab shows beside [`calibrate_imu_tables`]' outcome: the
//! sensors' noise over the session's initial still period (the Allan deviation of each axis,
//! [`crate::noise`]), both sensors thinned for the time-series figure, and the built-in
//! session the tab opens with ([`imu_sample`]), written as the table `calib fit gyro` reads.

use serde::Serialize;
use ts_rs::TS;

use crate::experiment::gyro::{imu_vectors, ImuVectors};
use crate::experiment::inspect::decimate;
use crate::fit::gyro::{GyroError, GyroModel};
use crate::noise::{self, ImuNoise, NoiseError};
use crate::samples::Samples;
use crate::simulate::{imu_table, simulate_imu, ImuSimOptions};

crate::messages! {
    /// Why a session's noise cannot be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ImuError about File impl Error {
        Gyro(GyroError),
        Noise(NoiseError),
    }
}

/// The noise of both sensors over the first `initial_s` seconds of a session (tables as
/// [`calibrate_imu_tables`] takes them), and what it suggests for EKF2 and Kalibr
/// ([`crate::noise::imu_noise`]).
///
/// [`calibrate_imu_tables`]: crate::experiment::calibrate_imu_tables
pub fn imu_noise(
    acc: &Samples,
    gyro: Option<&Samples>,
    rate_hz: Option<f64>,
    initial_s: f64,
) -> Result<ImuNoise, ImuError> {
    let ImuVectors { acc, gyro, rate_hz } = imu_vectors(acc, gyro, rate_hz)?;
    let records = acc.len().min(gyro.len()).min((initial_s.max(0.0) * rate_hz).round() as usize);
    Ok(noise::imu_noise(&acc[..records], &gyro[..records], rate_hz)?)
}

/// Both sensors of a session, every `step`-th record, for the time-series figure.
#[derive(Debug, Clone, Default, Serialize, TS)]
pub struct ImuSeries {
    /// The record number of each value.
    #[ts(type = "Float64Array")]
    pub index: Vec<f64>,
    /// Each sensor's x of every record kept, then its y, then its z.
    #[ts(type = "Float64Array")]
    pub acc: Vec<f64>,
    #[ts(type = "Float64Array")]
    pub gyro: Vec<f64>,
}

/// A session thinned to at most `max` records.
pub fn imu_series(acc: &Samples, gyro: Option<&Samples>, max: usize) -> Result<ImuSeries, GyroError> {
    // The rate plays no part in thinning: any positive one passes.
    let ImuVectors { acc, gyro, .. } = imu_vectors(acc, gyro, Some(1.0))?;
    let records = acc.len().min(gyro.len());
    let a = decimate(&Samples::from_vectors(&acc[..records]), max);
    let g = decimate(&Samples::from_vectors(&gyro[..records]), max);
    Ok(ImuSeries { index: a.index, acc: a.rows.concat(), gyro: g.rows.concat() })
}

/// What the built-in session was simulated with.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct ImuTruth {
    /// The accelerometer's `K` (diagonal) and `b` (m/s²).
    pub acc_scale: [f64; 3],
    pub acc_bias: [f64; 3],
    /// The gyroscope's `T`, `K` and `b` (rad/s).
    pub gyro: GyroModel,
    pub rate_hz: f64,
    /// The first still period (s).
    pub initial_s: f64,
}

/// The built-in whole-IMU session with its known answer.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct ImuSample {
    /// `time,ax,ay,az,gx,gy,gz` (s, m/s², rad/s), one record a line after the header.
    /// Set as a `Uint8Array` beside the rest.
    #[ts(type = "Uint8Array")]
    #[serde(skip_serializing)]
    pub bytes: Vec<u8>,
    pub truth: ImuTruth,
}

/// The simulated session of `seed` ([`simulate_imu`]'s defaults) as a table.
pub fn imu_sample(seed: u64) -> ImuSample {
    let options = ImuSimOptions::default();
    let session = simulate_imu(seed, &options);
    ImuSample {
        bytes: imu_table(&session),
        truth: ImuTruth {
            acc_scale: session.acc_scale,
            acc_bias: session.acc_bias,
            gyro: session.gyro_truth,
            rate_hz: session.rate_hz,
            initial_s: options.initial_s,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{calibrate_imu_tables, GyroRequest};
    use crate::io::input;
    use crate::lang::Bilingual;
    use nalgebra::Vector3;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_sample_reads_back_as_a_session_with_its_rate() {
        let sample = imu_sample(1);
        let loaded = input::load(&sample.bytes).unwrap();
        assert_eq!(loaded.samples.fields, 6);
        assert_eq!(loaded.samples.rate_hz(), Some(100.0));
        let out = calibrate_imu_tables(&loaded.samples, None, None, &GyroRequest::default()).unwrap();
        let (fit, truth) = (&out.gyro, sample.truth.gyro.values());
        for (i, name) in fit.param_names.iter().enumerate() {
            let s = fit.sigma[i].unwrap();
            assert!((fit.params[i] - truth[i]).abs() < 3.0 * s.max(1e-4), "{name}: {} ± {s}", fit.params[i]);
        }
    }

    #[test]
    fn the_noise_is_the_initial_still_period_s() {
        let sample = imu_sample(2);
        let loaded = input::load(&sample.bytes).unwrap();
        let noise = imu_noise(&loaded.samples, None, None, 30.0).unwrap();
        assert_eq!((noise.records, noise.rate_hz), (3000, 100.0));
        // White noise of σ per sample at 100 Hz: N = σ / √100.
        for (axes, sigma) in [(&noise.gyro, 0.003), (&noise.acc, 0.01)] {
            for a in axes.iter() {
                let n = a.figures.white.unwrap();
                assert!((n / (sigma / 10.0) - 1.0).abs() < 0.15, "{}: N {n}", a.axis);
            }
        }
        let e = imu_noise(&loaded.samples, None, None, 0.1).unwrap_err();
        assert_eq!(e.code(), "noise.too_few");
    }

    #[test]
    fn an_accelerometer_alone_has_no_gyroscope() {
        let acc = Samples::from_vectors(&[Vector3::z(); 20]);
        assert_eq!(imu_series(&acc, None, 10).unwrap_err(), GyroError::NoGyroscope { fields: 3 });
        assert_eq!(imu_noise(&acc, None, Some(100.0), 1.0).unwrap_err().code(), "gyro.no_gyroscope");
    }
}
