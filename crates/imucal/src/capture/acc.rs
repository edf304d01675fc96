//! The accelerometer's capture state machine ([`AccCapture`]), fed one sample at a time.
//! The page (from a serial stream), `calib capture` and the tests all drive it, and
//! [`detect`](super::detect()) runs it over a recorded stream.
//!
//! The rule is the course logger's (in full below): still (gyro, or the accelerometer's
//! tilt rate) for more than 1 s, then 100 samples whose norms have a standard deviation
//! below 0.005 g, at least 0.1 g from every earlier point, 10 points.
//!
//! ```text
//!            still                  still for > still_seconds        window samples
//! Moving ──────────► Settling ───────────────────────────► Averaging ─────────────► evaluate
//!   ▲   ◄── not still ──┘                                   ▲  │ not still → Moving     │
//!   │                                                       └──┴─ not steady: slide ◄───┤
//!   └── not still ── AwaitingMove ◄──────────── captured / too close ───────────────────┘
//!                                                                   (max_points → Done)
//! ```
//!
//! [`AccCapture::new`] keeps every pushed sample so that [`AccCapture::log`] can write the
//! course logger's 6-field layout (24 bytes a sample); [`AccCapture::without_log`] keeps
//! only the machine's state.
//!
//! # The capture rule ([`DetectorOptions`], course defaults)
//! 1. *Still*: with a gyro, the board is still while `‖ω‖ < gyro_threshold` (0.1 rad/s).
//!    It must stay still for more than `still_seconds` (1 s, i.e. `⌊rate·still_seconds⌋ + 1`
//!    samples).
//! 2. *Averaging*: the next `window` (100) samples, still throughout, are averaged. The
//!    standard deviation of their norms (MATLAB's `std`, `n − 1`) must be below
//!    `norm_std_factor · g` (0.005 g), else the attempt is rejected as not steady and, while
//!    the board stays still, judged again half a window (50 samples) later on a window
//!    slid by half. (The capture records of `e_acc1_A.bin` all fall on one 50-sample grid,
//!    372 + 50 k, which suggests the logger also decides every 50 samples.)
//! 3. *Distance*: the mean must be at least `min_distance_factor · g` (0.1 g) from every
//!    earlier point, else it is rejected as too close.
//! 4. After a capture or a too-close rejection the board must move (one sample not still)
//!    before the next attempt, so a board left lying does not produce a rejection every
//!    second. Capture stops after `max_points` (10).
//!
//! *Without a gyro* the rate is estimated from the accelerometer itself: over the last
//! `tilt_seconds` (0.2 s) of samples, the tilt rate is
//! `‖ā_late − ā_early‖ / (‖ā‖ · tilt_seconds / 2)` (rad/s), where `ā_early`, `ā_late` are the
//! means of the two halves of the window and `ā` of all of it: the angular speed at which
//! the gravity direction turns. It is compared with the same `gyro_threshold`. Rotation
//! about the vertical is invisible to it, which does not matter here: a feature point only
//! needs the gravity direction to be constant. With the course's noise (σ ≈ 0.03 m/s²) the
//! estimate's own noise is about 0.01 rad/s, well below the threshold.

use std::collections::VecDeque;
use ts_rs::TS;

use nalgebra::Vector3;
use serde::Serialize;

use crate::capture::error::{count, non_negative, positive, CaptureError};
use crate::capture::points::{FeaturePoint, LOGGED_POINT_FIELD};
use crate::samples::Samples;

/// Fields of the course accelerometer log: the stream, then the captured point.
const ACC_LOG_FIELDS: usize = LOGGED_POINT_FIELD + 3;

/// The thresholds of the capture rule (see the module docs); `Default` is the course's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize, TS)]
#[serde(default)]
pub struct DetectorOptions {
    /// Sample rate (Hz): 250 for the course logger.
    pub rate_hz: f64,
    /// Angular rate below which the board is still (rad/s): 0.1.
    pub gyro_threshold: f64,
    /// The board must be still for more than this long before averaging (s): 1.
    pub still_seconds: f64,
    /// Samples averaged into one point: 100.
    pub window: usize,
    /// The norms in the window must have a standard deviation below this times `g`: 0.005.
    pub norm_std_factor: f64,
    /// A new point must be at least this times `g` from every earlier one: 0.1.
    pub min_distance_factor: f64,
    /// Capture stops after this many points: 10.
    pub max_points: usize,
    /// Gravity in the stream's unit: 9.8 (m/s²), or 1 for a stream in g.
    pub g: f64,
    /// Without a gyro: the window over which the tilt rate is estimated (s): 0.2.
    pub tilt_seconds: f64,
}

impl Default for DetectorOptions {
    fn default() -> Self {
        DetectorOptions {
            rate_hz: 250.0,
            gyro_threshold: 0.1,
            still_seconds: 1.0,
            window: 100,
            norm_std_factor: 0.005,
            min_distance_factor: 0.1,
            max_points: 10,
            g: 9.8,
            tilt_seconds: 0.2,
        }
    }
}

crate::messages! {
    /// Why an attempt at a point was not kept.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    pub enum RejectReason about Fit {
        /// The mean is closer than the minimum distance to point `nearest` (0-based).
        TooClose { nearest: usize, distance: f64, limit: f64 } => "capture.too_close",
            let point = nearest + 1;
            en: "only {distance:.3} from point {point} (needs {limit:.3}); turn the board to a new pose",
            zh: "与第 {point} 个点仅相距 {distance:.3}（至少需要 {limit:.3}）；请把板子转到新的姿态",
            params { "nearest" => point, "distance" => *distance, "limit" => *limit };
        /// The norms in the window scatter too much (vibration, a hand on the board).
        NotSteady { norm_std: f64, limit: f64 } => "capture.not_steady",
            en: "the readings scatter by {norm_std:.4} (limit {limit:.4}); put the board down and let go",
            zh: "读数波动 {norm_std:.4}（上限 {limit:.4}）；请把板子放稳后松手";
    }
}

/// What one accelerometer sample caused.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CaptureEvent {
    /// Point `index` (0-based) was captured at `sample` with the window mean `value`.
    PointCaptured {
        index: usize,
        #[ts(as = "[f64; 3]")]
        value: Vector3<f64>,
        sample: usize,
    },
    /// The attempt ending at `sample` (window mean `value`) was rejected.
    Rejected {
        reason: RejectReason,
        #[ts(as = "[f64; 3]")]
        value: Vector3<f64>,
        sample: usize,
    },
    /// All points are captured. Reported once, on the sample after the last capture.
    Done,
}

/// Where the accelerometer machine is, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum CaptureState {
    /// Waiting for the board to be still.
    Moving,
    /// A point was just captured (or the pose was too close): move to the next pose.
    AwaitingMove,
    /// Still; `progress` runs from 0 to 1 over the still period.
    Settling { progress: f64 },
    /// Averaging; `n` samples of the window so far.
    Averaging { n: usize },
    /// All points captured.
    Done,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Moving,
    AwaitingMove,
    Settling(usize),
    Averaging,
}

/// The accelerometer capture machine (see the module docs).
#[derive(Debug, Clone)]
pub struct AccCapture {
    options: DetectorOptions,
    /// Still samples needed before averaging: more than `still_seconds`.
    settle_needed: usize,
    window_len: usize,
    tilt_len: usize,
    /// The last `tilt_len` samples, for the gyro-free stillness rule.
    tilt: VecDeque<Vector3<f64>>,
    phase: Phase,
    window: Vec<Vector3<f64>>,
    points: Vec<FeaturePoint>,
    /// Every pushed sample, when logging.
    stream: Option<Vec<Vector3<f64>>>,
    pushed: usize,
    done_reported: bool,
}

impl AccCapture {
    /// A machine that also keeps the stream, for [`AccCapture::log`].
    pub fn new(options: DetectorOptions) -> Result<Self, CaptureError> {
        let mut c = Self::without_log(options)?;
        c.stream = Some(Vec::new());
        Ok(c)
    }

    /// A machine that keeps only its state (what [`crate::capture::detect`] uses).
    pub fn without_log(options: DetectorOptions) -> Result<Self, CaptureError> {
        let rate = positive("rate_hz", options.rate_hz)?;
        positive("gyro_threshold", options.gyro_threshold)?;
        let still = non_negative("still_seconds", options.still_seconds)?;
        positive("norm_std_factor", options.norm_std_factor)?;
        non_negative("min_distance_factor", options.min_distance_factor)?;
        positive("g", options.g)?;
        let tilt = positive("tilt_seconds", options.tilt_seconds)?;
        let settle_needed = count("still_seconds", (rate * still).floor() + 1.0, 1)?;
        // Two halves of at least one sample each.
        let tilt_len = count("tilt_seconds", ((rate * tilt / 2.0).round() * 2.0).max(2.0), 2)?;
        let window_len = count("window", options.window as f64, 2)?;
        count("max_points", options.max_points as f64, 1)?;
        Ok(AccCapture {
            options,
            settle_needed,
            window_len,
            tilt_len,
            tilt: VecDeque::with_capacity(tilt_len),
            phase: Phase::Moving,
            window: Vec::with_capacity(window_len),
            points: Vec::new(),
            stream: None,
            pushed: 0,
            done_reported: false,
        })
    }

    /// The options in use.
    pub fn options(&self) -> &DetectorOptions {
        &self.options
    }

    /// Feeds one accelerometer sample and, if there is one, the gyro (rad/s) at the same
    /// instant. Without a gyro, stillness comes from the tilt rate (see [`crate::capture`]).
    pub fn push(&mut self, acc: Vector3<f64>, gyro: Option<Vector3<f64>>) -> Option<CaptureEvent> {
        let sample = self.pushed;
        self.pushed += 1;
        if let Some(stream) = &mut self.stream {
            stream.push(acc);
        }
        if self.tilt.len() == self.tilt_len {
            self.tilt.pop_front();
        }
        self.tilt.push_back(acc);

        if self.is_done() {
            if self.done_reported {
                return None;
            }
            self.done_reported = true;
            return Some(CaptureEvent::Done);
        }
        let still = acc.iter().all(|x| x.is_finite())
            && match gyro {
                // NaN compares false: a broken gyro sample counts as moving.
                Some(w) => w.norm() < self.options.gyro_threshold,
                None => self.tilt_rate().is_some_and(|r| r < self.options.gyro_threshold),
            };

        match self.phase {
            Phase::AwaitingMove => {
                if !still {
                    self.phase = Phase::Moving;
                }
                None
            }
            Phase::Moving | Phase::Settling(_) if !still => {
                self.phase = Phase::Moving;
                None
            }
            Phase::Moving | Phase::Settling(_) => {
                let n = match self.phase {
                    Phase::Settling(n) => n + 1,
                    _ => 1,
                };
                self.phase = if n >= self.settle_needed { Phase::Averaging } else { Phase::Settling(n) };
                self.window.clear();
                None
            }
            Phase::Averaging if !still => {
                self.phase = Phase::Moving;
                None
            }
            Phase::Averaging => {
                self.window.push(acc);
                if self.window.len() < self.window_len {
                    return None;
                }
                Some(self.evaluate(sample))
            }
        }
    }

    /// Judges a full window.
    fn evaluate(&mut self, sample: usize) -> CaptureEvent {
        let n = self.window.len() as f64;
        let mean = self.window.iter().sum::<Vector3<f64>>() / n;
        let norms = self.window.iter().map(|v| v.norm());
        let norm_mean = norms.clone().sum::<f64>() / n;
        let norm_std = (norms.map(|x| (x - norm_mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();

        let limit = self.options.norm_std_factor * self.options.g;
        if norm_std.is_nan() || norm_std >= limit {
            // Still, but noisy: slide the window by half and judge again.
            self.window.drain(..self.window_len / 2);
            let reason = RejectReason::NotSteady { norm_std, limit };
            return CaptureEvent::Rejected { reason, value: mean, sample };
        }
        self.window.clear();
        let limit = self.options.min_distance_factor * self.options.g;
        let nearest = self
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p.value - mean).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((nearest, distance)) = nearest.filter(|(_, d)| *d < limit) {
            self.phase = Phase::AwaitingMove;
            let reason = RejectReason::TooClose { nearest, distance, limit };
            return CaptureEvent::Rejected { reason, value: mean, sample };
        }
        self.points.push(FeaturePoint { index: sample, value: mean });
        self.phase = Phase::AwaitingMove;
        CaptureEvent::PointCaptured { index: self.points.len() - 1, value: mean, sample }
    }

    /// Angular speed of the gravity direction over the tilt window, once it is full.
    fn tilt_rate(&self) -> Option<f64> {
        if self.tilt.len() < self.tilt_len {
            return None;
        }
        let half = self.tilt_len / 2;
        let early = self.tilt.iter().take(half).sum::<Vector3<f64>>() / half as f64;
        let late = self.tilt.iter().skip(half).sum::<Vector3<f64>>() / (self.tilt_len - half) as f64;
        let norm = ((early + late) / 2.0).norm();
        let dt = half as f64 / self.options.rate_hz;
        (norm > 0.0).then(|| (late - early).norm() / (norm * dt))
    }

    /// The points captured so far, in order.
    pub fn points(&self) -> &[FeaturePoint] {
        &self.points
    }

    /// True once `max_points` points are captured.
    pub fn is_done(&self) -> bool {
        self.points.len() >= self.options.max_points
    }

    /// Samples pushed so far.
    pub fn samples_seen(&self) -> usize {
        self.pushed
    }

    /// Drops point `index` (0-based) so the student can redo that pose; the machine starts
    /// afresh from `Moving` (a board still held in place is captured again). Returns the
    /// dropped point, or `None` if there is no such point.
    pub fn redo(&mut self, index: usize) -> Option<FeaturePoint> {
        if index >= self.points.len() {
            return None;
        }
        let dropped = self.points.remove(index);
        self.phase = Phase::Moving;
        self.window.clear();
        self.done_reported = false;
        Some(dropped)
    }

    /// Where the machine is, for a progress display.
    pub fn state(&self) -> CaptureState {
        if self.is_done() {
            return CaptureState::Done;
        }
        match self.phase {
            Phase::Moving => CaptureState::Moving,
            Phase::AwaitingMove => CaptureState::AwaitingMove,
            Phase::Settling(n) => CaptureState::Settling { progress: n as f64 / self.settle_needed as f64 },
            Phase::Averaging => CaptureState::Averaging { n: self.window.len() },
        }
    }

    /// The course logger's layout: 6 fields per pushed sample, the sample in fields 0..3,
    /// fields 3..6 zero except at the record where a (kept) point was captured, which holds
    /// its mean. Empty for a machine made with [`AccCapture::without_log`].
    pub fn log(&self) -> Samples {
        let mut out = Samples::new(ACC_LOG_FIELDS);
        let Some(stream) = &self.stream else { return out };
        out.values = stream.iter().flat_map(|a| [a.x, a.y, a.z, 0.0, 0.0, 0.0]).collect();
        for p in &self.points {
            let start = p.index * ACC_LOG_FIELDS + LOGGED_POINT_FIELD;
            if let Some(slot) = out.values.get_mut(start..start + 3) {
                slot.copy_from_slice(p.value.as_slice());
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::mag::{Face, MagCapture, MagCaptureOptions};
    use crate::lang::Bilingual;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn run(capture: &mut AccCapture, a: Vector3<f64>, w: Vector3<f64>, n: usize) -> Vec<CaptureEvent> {
        (0..n).filter_map(|_| capture.push(a, Some(w))).collect()
    }

    #[test]
    fn states_progress_through_settling_and_averaging() {
        let mut c = AccCapture::new(DetectorOptions { max_points: 1, ..DetectorOptions::default() })
            .expect("valid options");
        let (a, still) = (Vector3::new(0.0, 0.0, -9.75), Vector3::zeros());
        assert_eq!(c.state(), CaptureState::Moving);
        run(&mut c, a, still, 125);
        assert!(
            matches!(c.state(), CaptureState::Settling { progress } if (progress - 125.0 / 251.0).abs() < 1e-12)
        );
        run(&mut c, a, still, 126 + 40);
        assert_eq!(c.state(), CaptureState::Averaging { n: 40 });
        let events = run(&mut c, a, still, 60);
        assert_eq!(events, vec![CaptureEvent::PointCaptured { index: 0, value: a, sample: 350 }]);
        assert_eq!(c.state(), CaptureState::Done);
        assert_eq!(run(&mut c, a, still, 5), vec![CaptureEvent::Done]);
        assert_eq!(c.log().len(), 356);
        assert_eq!(c.log().record(350), Some(&[0.0, 0.0, -9.75, 0.0, 0.0, -9.75][..]));
        assert_eq!(c.log().record(349), Some(&[0.0, 0.0, -9.75, 0.0, 0.0, 0.0][..]));
    }

    #[test]
    fn events_serialise_for_the_page() {
        let e = CaptureEvent::PointCaptured { index: 2, value: Vector3::new(1.0, 2.0, 3.0), sample: 9 };
        let json = serde_json::to_string(&e).unwrap_or_default();
        assert_eq!(json, r#"{"kind":"point_captured","index":2,"value":[1.0,2.0,3.0],"sample":9}"#);
        let face = serde_json::to_string(&Face::MinusY).unwrap_or_default();
        assert_eq!(face, r#""-y""#);
    }

    #[test]
    fn motion_during_averaging_abandons_the_attempt() {
        let mut c = AccCapture::new(DetectorOptions::default()).expect("valid options");
        let a = Vector3::new(0.0, 0.0, -9.75);
        run(&mut c, a, Vector3::zeros(), 300);
        assert!(run(&mut c, a, Vector3::new(0.2, 0.0, 0.0), 1).is_empty());
        assert_eq!(c.state(), CaptureState::Moving);
        // A full new still period and window are needed: 351 more samples, not 51.
        assert!(run(&mut c, a, Vector3::zeros(), 350).is_empty());
        assert_eq!(run(&mut c, a, Vector3::zeros(), 1).len(), 1);
    }

    #[test]
    fn scattered_norms_are_not_steady() {
        let mut c = AccCapture::new(DetectorOptions::default()).expect("valid options");
        let mut events = Vec::new();
        for k in 0..351 {
            // Norm alternating 9.8 ± 0.1: std ≈ 0.1 > 0.049.
            let a = Vector3::new(0.0, 0.0, if k % 2 == 0 { -9.7 } else { -9.9 });
            events.extend(c.push(a, Some(Vector3::zeros())));
        }
        assert_eq!(events.len(), 1, "{events:?}");
        let rejected = events.iter().find_map(|e| match e {
            CaptureEvent::Rejected {
                reason: RejectReason::NotSteady { norm_std, limit }, sample, ..
            } => Some((*norm_std, *limit, *sample)),
            _ => None,
        });
        let (norm_std, limit, sample) = rejected.expect("a not-steady rejection");
        assert_eq!(sample, 350);
        // Sample std (n − 1) of 100 alternating ±0.1 values.
        assert!((norm_std - 0.1 * (100.0f64 / 99.0).sqrt()).abs() < 1e-9);
        assert!((limit - 0.049).abs() < 1e-12);
        // Still, so it tries again half a window later.
        assert_eq!(c.state(), CaptureState::Averaging { n: 50 });
        let again: Vec<_> =
            (0..50).filter_map(|_| c.push(Vector3::new(0.0, 0.0, -9.8), Some(Vector3::zeros()))).collect();
        assert!(matches!(again.as_slice(), [CaptureEvent::Rejected { sample: 400, .. }]), "{again:?}");
    }

    #[test]
    fn redo_drops_a_point_and_captures_again() {
        let mut c = AccCapture::new(DetectorOptions { max_points: 2, ..DetectorOptions::default() })
            .expect("valid options");
        let up = Vector3::new(0.0, 0.0, -9.75);
        let side = Vector3::new(0.0, 9.75, 0.0);
        run(&mut c, up, Vector3::zeros(), 400);
        run(&mut c, up, Vector3::new(1.0, 0.0, 0.0), 10);
        run(&mut c, side, Vector3::zeros(), 400);
        assert!(c.is_done());
        assert_eq!(c.redo(0).map(|p| p.value), Some(up));
        assert_eq!(c.redo(5), None);
        assert!(!c.is_done());
        assert_eq!(c.points().len(), 1);
        // The dropped point's record no longer carries it.
        assert_eq!(crate::capture::logged_points(&c.log()).len(), 1);
        // Still held on the side: the same pose is too close to the kept point.
        let events = run(&mut c, side, Vector3::zeros(), 351);
        assert!(matches!(
            events.as_slice(),
            [CaptureEvent::Rejected { reason: RejectReason::TooClose { .. }, .. }]
        ));
        assert_eq!(c.state(), CaptureState::AwaitingMove);
    }

    #[test]
    fn tilt_rate_measures_the_turning_speed_of_gravity() {
        let mut c = AccCapture::without_log(DetectorOptions::default()).expect("valid options");
        // Gravity turning at 0.3 rad/s about x, sampled at 250 Hz.
        for k in 0..60 {
            let t = k as f64 / 250.0;
            c.push(Vector3::new(0.0, 9.8 * (0.3 * t).sin(), -9.8 * (0.3 * t).cos()), None);
        }
        // The chord of two half-window means is shorter than the arc by under 1e-4.
        assert!(c.tilt_rate().is_some_and(|r| (r - 0.3).abs() < 1e-4), "{:?}", c.tilt_rate());
    }

    #[test]
    fn invalid_options_are_refused() {
        let bad = DetectorOptions { rate_hz: f64::NAN, ..DetectorOptions::default() };
        assert_eq!(AccCapture::new(bad).err().map(|e| e.code()), Some("capture.invalid_option"));
        let huge = DetectorOptions { window: usize::MAX, ..DetectorOptions::default() };
        assert!(AccCapture::new(huge).is_err());
        let long = DetectorOptions { still_seconds: 1e12, ..DetectorOptions::default() };
        assert!(AccCapture::new(long).is_err());
        assert!(MagCapture::new(MagCaptureOptions { per_face: 0, ..MagCaptureOptions::default() }).is_err());
    }
}
