//! The basic experiment simulated ([`simulate_acc`]): the course's 10 poses held and turned
//! between, with a gyro, and rows 4–6 from the capture machine run on the stream.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::{AccCapture, CaptureState, DetectorOptions};
use crate::simulate::rng::{Rng, NORMAL_BOUND};
use crate::simulate::truth::{
    perpendicular, positive, steps, to_f32, SimulateError, Simulated, Truth, MAX_SIMULATED_SAMPLES,
};

/// Options of [`simulate_acc`].
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct AccSimOptions {
    /// The truth; its `cal` must be [`Px4Cal::Acc`](super::Px4Cal::Acc) (a `Mag` one is applied as given).
    pub truth: Truth,
    /// The logger's capture rule; its `rate_hz` is the simulation's sample rate.
    pub detector: DetectorOptions,
    /// Still time in each pose (s): 2.
    pub hold_seconds: f64,
    /// Time of each turn between poses (s): 2.
    pub turn_seconds: f64,
    /// σ of the gyro noise (rad/s): 0.003.
    pub gyro_noise: f64,
}

impl Default for AccSimOptions {
    fn default() -> Self {
        AccSimOptions {
            truth: Truth::course_acc(),
            detector: DetectorOptions::default(),
            hold_seconds: 2.0,
            turn_seconds: 2.0,
            gyro_noise: 0.003,
        }
    }
}

/// The course's poses, which the live capture's guide shows too.
pub use crate::capture::COURSE_POSES;

/// Simulates the basic accelerometer experiment (see the module docs).
pub fn simulate_acc(seed: u64, options: &AccSimOptions) -> Result<Simulated, SimulateError> {
    run(seed, options, Noise::Everywhere)
}

/// [`simulate_acc`]'s log as grading reads it, several times faster: the same records and,
/// bit for bit, the same feature points in rows 4–6 and the same readings at the records
/// `drawn` names (0-based); `truth_vectors` and `gyro` are left empty.
///
/// A reading's noise is drawn only where something reads it: a record in `drawn`, a window
/// the capture averages, or a gyro reading whose noise could decide whether the board is
/// still. Elsewhere the capture's next state is the same whatever the noise (no normal
/// exceeds [`NORMAL_BOUND`]), so the reading is logged without noise and the generator moves
/// on past its six normals: every later draw is the one [`simulate_acc`] makes.
pub fn simulate_acc_to_grade(
    seed: u64,
    options: &AccSimOptions,
    drawn: &[usize],
) -> Result<Simulated, SimulateError> {
    run(seed, options, Noise::WhereRead(drawn))
}

/// Where [`run`] draws the readings' noise.
#[derive(Clone, Copy)]
enum Noise<'a> {
    Everywhere,
    /// Where the capture reads it and at these records.
    WhereRead(&'a [usize]),
}

fn run(seed: u64, options: &AccSimOptions, noise: Noise) -> Result<Simulated, SimulateError> {
    let rate = options.detector.rate_hz;
    let hold = steps("hold_seconds", options.hold_seconds, rate)?;
    let turn = steps("turn_seconds", options.turn_seconds, rate)?;
    positive("noise", options.truth.noise, true)?;
    positive("gyro_noise", options.gyro_noise, true)?;
    positive("magnitude", options.truth.magnitude, false)?;
    if (hold + turn) as f64 * COURSE_POSES.len() as f64 > MAX_SIMULATED_SAMPLES {
        return Err(SimulateError::InvalidOption { name: "hold_seconds", value: options.hold_seconds });
    }
    let truth = &options.truth;
    let inverse = truth.inverse_gain()?;
    let bias = Vector3::from(truth.bias);
    let mut capture = AccCapture::new(options.detector)?;
    let mut rng = Rng::new(seed);
    let (mut gyro, mut truth_vectors) = (Vec::new(), Vec::new());
    let threshold = options.detector.gyro_threshold;
    // The most the gyro's noise moves its norm, with room for the float32 rounding.
    let gyro_reach = 3f64.sqrt() * NORMAL_BOUND * options.gyro_noise;
    let mut record = 0;
    let mut quiet: Option<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> = None;
    let mut emit = |d: Vector3<f64>, w: Vector3<f64>, rng: &mut Rng| {
        let v = d * truth.magnitude;
        let read = match noise {
            Noise::Everywhere => true,
            Noise::WhereRead(drawn) => {
                drawn.contains(&record)
                    || match capture.state() {
                        CaptureState::Done => false,
                        CaptureState::Averaging { .. } => true,
                        _ => {
                            let speed = w.norm();
                            (speed - threshold).abs() <= gyro_reach + 1e-6 * (speed + 1.0)
                        }
                    }
            }
        };
        record += 1;
        let (logged, w) = if read {
            let x = inverse * v - bias + rng.normal3() * truth.noise;
            (to_f32(truth.px4(x)), to_f32(w + rng.normal3() * options.gyro_noise))
        } else {
            rng.skip_normals(6);
            // A pose held: the same reading as the last one, without working it out again.
            let logged = match quiet {
                Some((d0, w0, logged)) if (d0, w0) == (d, w) => logged,
                _ => to_f32(truth.px4(inverse * v - bias)),
            };
            quiet = Some((d, w, logged));
            (logged, to_f32(w))
        };
        capture.push(logged, Some(w));
        if let Noise::Everywhere = noise {
            gyro.push(w);
            truth_vectors.push(v);
        }
    };

    let poses: Vec<Vector3<f64>> = COURSE_POSES.iter().map(|p| Vector3::from(*p).normalize()).collect();
    for (i, &pose) in poses.iter().enumerate() {
        for _ in 0..hold {
            emit(pose, Vector3::zeros(), &mut rng);
        }
        let Some(&next) = poses.get(i + 1) else { break };
        for k in 0..turn {
            let (d, w) = turn_step(pose, next, (k as f64 + 0.5) / turn as f64, turn as f64 / rate);
            emit(d, w, &mut rng);
        }
    }
    // A last still stretch so the final pose's capture has settled, as a student waits.
    for _ in 0..hold {
        emit(poses.last().copied().unwrap_or_else(Vector3::z), Vector3::zeros(), &mut rng);
    }
    Ok(Simulated {
        samples: capture.log(),
        truth: truth.clone(),
        truth_vectors,
        gyro,
        points: capture.points().to_vec(),
        stream: Vec::new(),
    })
}

/// Direction and body rate at fraction `s` of a smoothstep turn from `from` to `to` lasting
/// `duration` seconds. The path is the normalised chord interpolation (a great circle); a
/// world-fixed vector seen in the body moves as `ḋ = d × ω`, so `ω = −|ḋ| n` about the
/// body-fixed axis `n = from × to / |from × to|`.
fn turn_step(from: Vector3<f64>, to: Vector3<f64>, s: f64, duration: f64) -> (Vector3<f64>, Vector3<f64>) {
    let w = s * s * (3.0 - 2.0 * s);
    let w_dot = 6.0 * s * (1.0 - s) / duration;
    let p = from * (1.0 - w) + to * w;
    let norm = p.norm();
    let d = p / norm;
    let dp = (to - from) * w_dot;
    let d_dot = (dp - d * d.dot(&dp)) / norm;
    let axis = from.cross(&to);
    let n = if axis.norm() > 1e-9 { axis.normalize() } else { perpendicular(from) };
    (d, -n * d_dot.norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;
    use crate::simulate::truth::{simulate_stream, Truth};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_turn_moves_the_direction_at_the_reported_rate() {
        let (from, to) = (Vector3::new(0.0, 0.0, -1.0), Vector3::new(0.0, -1.0, 0.0));
        let duration = 2.0;
        let h = 1e-6;
        for s in [0.1, 0.5, 0.9] {
            let (d0, w) = turn_step(from, to, s, duration);
            let (d1, _) = turn_step(from, to, s + h / duration, duration);
            // ḋ = d × ω, checked against a finite difference.
            let numeric = (d1 - d0) / h;
            assert!((numeric - d0.cross(&w)).norm() < 1e-5, "{s}");
        }
        // The whole turn integrates to the angle between the poses (90°).
        let n = 10_000;
        let total: f64 =
            (0..n).map(|k| turn_step(from, to, (k as f64 + 0.5) / n as f64, duration).1.norm()).sum();
        assert!((total * duration / n as f64 - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    }

    #[test]
    fn the_log_to_grade_has_the_same_points_and_the_named_records() {
        let noisy_gyro = AccSimOptions { gyro_noise: 0.01, ..AccSimOptions::default() };
        for (seed, options) in (0..40).map(|s| (s, AccSimOptions::default())).chain([(7, noisy_gyro)]) {
            let full = simulate_acc(seed, &options).unwrap();
            let drawn = [6250, 7250];
            let light = simulate_acc_to_grade(seed, &options, &drawn).unwrap();
            assert_eq!(full.points, light.points, "seed {seed}");
            assert_eq!(full.points.len(), 10);
            let (f, l) = (&full.samples, &light.samples);
            assert_eq!((f.len(), f.fields), (l.len(), l.fields));
            for r in 0..f.len() {
                assert_eq!(
                    f.record(r).map(|v| &v[3..]),
                    l.record(r).map(|v| &v[3..]),
                    "seed {seed}, record {r}"
                );
            }
            for r in drawn {
                assert_eq!(f.record(r), l.record(r), "seed {seed}, record {r}");
            }
            // With the course's gyro most readings are not drawn; with one 3× noisier, whose
            // noise could make even a still board move, every still reading is.
            let differ = (0..f.len()).filter(|&r| f.record(r) != l.record(r)).count();
            let noisy = options.gyro_noise > 0.005;
            assert!(
                if noisy { differ < f.len() / 2 } else { differ > f.len() * 3 / 4 },
                "{differ} of {}",
                f.len()
            );
        }
    }

    #[test]
    fn invalid_options_are_refused() {
        let bad = AccSimOptions { hold_seconds: -1.0, ..AccSimOptions::default() };
        assert_eq!(simulate_acc(1, &bad).err().map(|e| e.code()), Some("simulate.invalid_option"));
        let huge = AccSimOptions { hold_seconds: 1e9, ..AccSimOptions::default() };
        assert!(simulate_acc(1, &huge).is_err());
        let flat = Truth { scale: [1.0, 0.0, 1.0], ..Truth::course_acc() };
        let singular = AccSimOptions { truth: flat.clone(), ..AccSimOptions::default() };
        assert_eq!(simulate_acc(1, &singular).err().map(|e| e.code()), Some("simulate.singular_gain"));
        assert!(simulate_stream(1, 10, &flat).is_empty());
    }
}
