//! The gyroscope's live capture: imu_tk's session (Tedaldi, Pretto and Menegatti, ICRA 2014)
//! recorded sample by sample. The student holds the board still for the initial period
//! ([`StillRule::initial_s`]), then turns it to a new pose and holds it, again and again;
//! [`GyroCapture`] records both sensors at the stream's rate and says when a turn is
//! recorded, so the whole-IMU fit (`experiment::calibrate_imu`) finds what it needs.
//!
//! - **The initial period.** A reading that leaves the period's running mean by more than
//!   [`MOTION_RAD_S`] (gyroscope) or [`MOTION_M_S2`] (accelerometer) restarts it, and the
//!   recording with it: the fit reads the noise scale from the recording's first seconds.
//! - **Still or moving.** As [`still_intervals`](super::still_intervals) decides it: the
//!   accelerometer's variance norm over a window of [`StillRule::window`] records against
//!   [`GyroCaptureOptions::multiple`] times the initial period's. The window is kept as
//!   running sums, so a record's verdict is the offline one, `window / 2` records late.
//! - **A turn** is the motion between two holds of at least
//!   [`GyroCaptureOptions::hold_s`]. It is recorded when the second hold is long enough,
//!   unless it turned more than [`MAX_STEP_DEG`] between two records (too fast for the
//!   integration) or moved the gravity direction less than
//!   [`GyroCaptureOptions::min_turn_deg`] (a turn about the vertical, or a bump: the fit's
//!   cost, the angle between gravity directions, cannot see it).
//!
//! Rejected turns stay in the recording; they just do not count towards
//! [`GyroCaptureOptions::turns`].

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::error::{count, non_negative, positive, CaptureError};
use crate::capture::points::FeaturePoint;
use crate::capture::still::{variance_norm, StillRule, WindowSums};
use crate::samples::Samples;

/// Turns the capture asks for: imu_tk asks for at least 12 poses (11 turns); one more turn
/// spares the fit a turn it leaves out.
pub const TURNS_WANTED: usize = 12;
/// The most a turn may rotate between two records (°): above it the RK4 integration of the
/// whole-IMU fit loses accuracy.
pub const MAX_STEP_DEG: f64 = 5.0;
/// A rate this far from the initial period's mean (rad/s, about 6°/s) is motion.
pub const MOTION_RAD_S: f64 = 0.1;
/// An acceleration this far from the initial period's mean (m/s²) is motion.
pub const MOTION_M_S2: f64 = 0.5;
/// Records of the initial period before its mean is trusted for the motion check.
const SETTLE_RECORDS: usize = 10;
/// A restarted initial period is reported when it had been held this long (s): moving on
/// purpose before starting is not news.
const REPORT_RESTART_S: f64 = 1.0;

/// How the live gyroscope capture tells holds and turns apart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct GyroCaptureOptions {
    /// The variance window and the initial still period (imu_tk's: 101 records, 30 s).
    pub still: StillRule,
    /// The still threshold as a multiple of the initial period's variance norm.
    pub multiple: f64,
    /// The shortest hold that ends a turn (s).
    pub hold_s: f64,
    /// The least change of the gravity direction a turn must make (°).
    pub min_turn_deg: f64,
    /// Turns to record.
    pub turns: usize,
}

impl Default for GyroCaptureOptions {
    fn default() -> Self {
        GyroCaptureOptions {
            still: StillRule::default(),
            multiple: 4.0,
            hold_s: 2.0,
            min_turn_deg: 30.0,
            turns: TURNS_WANTED,
        }
    }
}

/// What one sample caused.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GyroEvent {
    /// The initial still period is recorded (`seconds`, at `rate_hz`): turn to a new pose.
    InitialDone { seconds: f64, rate_hz: f64 },
    /// The board moved after `seconds` of the initial period: it starts again.
    InitialRestarted { seconds: f64 },
    /// Turn `turn` (1-based) of `wanted` is recorded; it moved gravity by `degrees`.
    TurnRecorded { turn: usize, wanted: usize, degrees: f64 },
    /// The turn rotated up to `degrees` between two records, more than `max`.
    TurnTooFast { degrees: f64, max: f64 },
    /// The turn moved the gravity direction by `degrees` only, less than `min`.
    TurnTooSmall { degrees: f64, min: f64 },
    /// A hold of `seconds` ended before `wanted_s`: the turn goes on to the next hold.
    HoldTooShort { seconds: f64, wanted_s: f64 },
    /// All turns are recorded. Reported once.
    Done,
}

/// Where the capture is, for the panel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum GyroState {
    /// Holding still for the initial period; `progress` from 0 to 1.
    Initial { progress: f64 },
    /// Still after a turn, not yet long enough; `progress` from 0 to 1.
    Holding { progress: f64 },
    /// The hold is long enough: turn to the next pose.
    Held,
    /// Turning.
    Moving,
    /// All turns recorded.
    Done,
}

/// The capture's counts, for the panel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct GyroProgress {
    pub state: GyroState,
    /// Turns recorded and turns wanted.
    pub turns: usize,
    pub wanted: usize,
    /// Turns rejected (too fast or too small); they stay in the recording.
    pub rejected: usize,
    /// Records kept and their length (s).
    pub records: usize,
    pub seconds: f64,
    /// The shortest hold (s) and the initial period (s) asked for.
    pub hold_s: f64,
    pub initial_s: f64,
}

/// A still run of centre records `start..` (`held`: long enough to end a turn).
#[derive(Debug, Clone, Copy)]
struct Run {
    start: usize,
    held: bool,
}

#[derive(Debug, Clone, Copy)]
enum Phase {
    /// The initial period: sums of the readings since it began.
    Initial {
        acc: Vector3<f64>,
        gyro: Vector3<f64>,
    },
    Running {
        threshold: f64,
        rate_hz: f64,
        hold_records: usize,
    },
}

/// The live gyroscope capture (module docs).
#[derive(Debug, Clone)]
pub struct GyroCapture {
    options: GyroCaptureOptions,
    window: usize,
    times_us: Vec<u64>,
    acc: Vec<Vector3<f64>>,
    gyro: Vec<Vector3<f64>>,
    phase: Phase,
    sums: WindowSums,
    run: Option<Run>,
    /// Records `start..=end` of the last hold long enough to end a turn.
    last_hold: Option<(usize, usize)>,
    /// The mean accelerometer of each such hold, ending at its record.
    holds: Vec<FeaturePoint>,
    turns: usize,
    rejected: usize,
    done: bool,
}

impl GyroCapture {
    /// A capture with `options`, checked.
    pub fn new(options: GyroCaptureOptions) -> Result<Self, CaptureError> {
        positive("still.initial_s", options.still.initial_s)?;
        count("still.window", options.still.window as f64, 1)?;
        positive("multiple", options.multiple)?;
        positive("hold_s", options.hold_s)?;
        non_negative("min_turn_deg", options.min_turn_deg)?;
        count("turns", options.turns as f64, 1)?;
        Ok(GyroCapture {
            options,
            window: options.still.window.max(11) | 1,
            times_us: Vec::new(),
            acc: Vec::new(),
            gyro: Vec::new(),
            phase: Phase::Initial { acc: Vector3::zeros(), gyro: Vector3::zeros() },
            sums: WindowSums::new(Vector3::zeros()),
            run: None,
            last_hold: None,
            holds: Vec::new(),
            turns: 0,
            rejected: 0,
            done: false,
        })
    }

    /// Feeds one reading (µs, m/s², rad/s); what it caused. Nothing once done.
    pub fn push(&mut self, time_us: u64, acc: Vector3<f64>, gyro: Vector3<f64>) -> Option<GyroEvent> {
        if self.done || !(acc.iter().chain(gyro.iter()).all(|v| v.is_finite())) {
            return None;
        }
        self.times_us.push(time_us);
        self.acc.push(acc);
        self.gyro.push(gyro);
        match self.phase {
            Phase::Initial { .. } => self.initial(acc, gyro),
            Phase::Running { threshold, rate_hz, hold_records } => {
                self.running(threshold, rate_hz, hold_records)
            }
        }
    }

    fn seconds(&self) -> f64 {
        match (self.times_us.first(), self.times_us.last()) {
            (Some(&a), Some(&b)) => b.saturating_sub(a) as f64 * 1e-6,
            _ => 0.0,
        }
    }

    fn initial(&mut self, acc: Vector3<f64>, gyro: Vector3<f64>) -> Option<GyroEvent> {
        let Phase::Initial { acc: acc_sum, gyro: gyro_sum } = &mut self.phase else { return None };
        let before = (self.acc.len() - 1) as f64;
        if before >= SETTLE_RECORDS as f64
            && ((gyro - *gyro_sum / before).norm() > MOTION_RAD_S
                || (acc - *acc_sum / before).norm() > MOTION_M_S2)
        {
            let seconds = self.seconds();
            self.phase = Phase::Initial { acc, gyro };
            let keep = self.acc.len() - 1;
            self.times_us.drain(..keep);
            self.acc.drain(..keep);
            self.gyro.drain(..keep);
            return (seconds >= REPORT_RESTART_S).then_some(GyroEvent::InitialRestarted { seconds });
        }
        *acc_sum += acc;
        *gyro_sum += gyro;
        let seconds = self.seconds();
        let n = self.acc.len();
        if seconds < self.options.still.initial_s || n <= self.window {
            return None;
        }
        let rate_hz = (n - 1) as f64 / seconds;
        let threshold = self.options.multiple * variance_norm(&self.acc);
        let hold_records = ((self.options.hold_s * rate_hz).ceil() as usize).max(self.window);
        self.phase = Phase::Running { threshold, rate_hz, hold_records };
        self.sums = WindowSums::new(self.acc[0]);
        self.acc[n - self.window..].iter().for_each(|v| self.sums.add(v));
        // The initial period is the first hold.
        self.run = Some(Run { start: self.window / 2, held: true });
        Some(GyroEvent::InitialDone { seconds, rate_hz })
    }

    fn running(&mut self, threshold: f64, rate_hz: f64, hold_records: usize) -> Option<GyroEvent> {
        let i = self.acc.len() - 1;
        self.sums.add(&self.acc[i]);
        self.sums.remove(&self.acc[i - self.window]);
        let centre = i - self.window / 2;
        let still = self.sums.variance_norm() < threshold;
        match (self.run, still) {
            (None, true) => {
                self.run = Some(Run { start: centre, held: false });
                None
            }
            (Some(run), true) if !run.held && centre + 1 - run.start >= hold_records => {
                self.run = Some(Run { held: true, ..run });
                self.turn(run.start, centre, rate_hz)
            }
            (Some(run), false) => {
                self.run = None;
                let records = centre - run.start;
                if run.held {
                    self.last_hold = Some((run.start, centre - 1));
                    self.holds.push(FeaturePoint {
                        index: centre - 1,
                        value: self.mean_acc(run.start, centre - 1),
                    });
                    None
                } else {
                    (records >= self.window).then(|| GyroEvent::HoldTooShort {
                        seconds: records as f64 / rate_hz,
                        wanted_s: hold_records as f64 / rate_hz,
                    })
                }
            }
            _ => None,
        }
    }

    fn mean_acc(&self, start: usize, end: usize) -> Vector3<f64> {
        self.acc[start..=end].iter().sum::<Vector3<f64>>() / (end + 1 - start) as f64
    }

    /// The hold `start..=end` is long enough: the turn since the last hold, judged.
    fn turn(&mut self, start: usize, end: usize, rate_hz: f64) -> Option<GyroEvent> {
        let (from, to) = self.last_hold?;
        let bias = self.gyro[from..=to].iter().sum::<Vector3<f64>>() / (to + 1 - from) as f64;
        let step = self.gyro[to + 1..start].iter().map(|w| (w - bias).norm()).fold(0.0, f64::max) / rate_hz;
        let step_deg = step.to_degrees();
        let degrees = self.mean_acc(from, to).angle(&self.mean_acc(start, end)).to_degrees();
        if step_deg > MAX_STEP_DEG {
            self.rejected += 1;
            return Some(GyroEvent::TurnTooFast { degrees: step_deg, max: MAX_STEP_DEG });
        }
        if degrees < self.options.min_turn_deg {
            self.rejected += 1;
            return Some(GyroEvent::TurnTooSmall { degrees, min: self.options.min_turn_deg });
        }
        self.turns += 1;
        if self.turns >= self.options.turns {
            self.done = true;
            self.holds.push(FeaturePoint { index: end, value: self.mean_acc(start, end) });
        }
        Some(GyroEvent::TurnRecorded { turn: self.turns, wanted: self.options.turns, degrees })
    }

    /// All turns are recorded.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// Where the capture is.
    pub fn progress(&self) -> GyroProgress {
        let state = match (self.phase, self.run) {
            _ if self.done => GyroState::Done,
            (Phase::Initial { .. }, _) => {
                GyroState::Initial { progress: (self.seconds() / self.options.still.initial_s).min(1.0) }
            }
            (Phase::Running { .. }, None) => GyroState::Moving,
            (Phase::Running { .. }, Some(Run { held: true, .. })) => GyroState::Held,
            (Phase::Running { hold_records, .. }, Some(run)) => {
                let centre = (self.acc.len() - 1).saturating_sub(self.window / 2);
                GyroState::Holding {
                    progress: ((centre + 1 - run.start) as f64 / hold_records as f64).min(1.0),
                }
            }
        };
        GyroProgress {
            state,
            turns: self.turns,
            wanted: self.options.turns,
            rejected: self.rejected,
            records: self.acc.len(),
            seconds: self.seconds(),
            hold_s: self.options.hold_s,
            initial_s: self.options.still.initial_s,
        }
    }

    /// The mean accelerometer of each hold that ended a turn, or the initial one.
    pub fn holds(&self) -> &[FeaturePoint] {
        &self.holds
    }

    /// The recording: one record per reading, the accelerometer in fields 1–3 and the
    /// gyroscope in 4–6, with the readings' times (the table the whole-IMU fit reads).
    pub fn log(&self) -> Samples {
        Samples {
            fields: 6,
            values: self
                .acc
                .iter()
                .zip(&self.gyro)
                .flat_map(|(a, w)| [a.x, a.y, a.z, w.x, w.y, w.z])
                .collect(),
            timestamps_us: Some(self.times_us.clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::{simulate_imu, ImuSimOptions};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn feed(
        c: &mut GyroCapture,
        acc: &[Vector3<f64>],
        gyro: &[Vector3<f64>],
        rate_hz: f64,
    ) -> Vec<GyroEvent> {
        let period_us = (1e6 / rate_hz) as u64;
        let t0 = c.times_us.last().map_or(0, |t| t + period_us);
        acc.iter()
            .zip(gyro)
            .enumerate()
            .filter_map(|(k, (a, w))| c.push(t0 + k as u64 * period_us, *a, *w))
            .collect()
    }

    #[test]
    fn a_simulated_session_records_each_turn_once() {
        let options = ImuSimOptions { turns: 14, ..ImuSimOptions::default() };
        let s = simulate_imu(3, &options);
        let mut c = GyroCapture::new(GyroCaptureOptions::default()).unwrap();
        let events = feed(&mut c, &s.acc, &s.gyro, s.rate_hz);
        assert!(
            matches!(events.first(), Some(GyroEvent::InitialDone { seconds, .. }) if (*seconds - 30.0).abs() < 0.1)
        );
        let recorded: Vec<usize> = events
            .iter()
            .filter_map(|e| match e {
                GyroEvent::TurnRecorded { turn, degrees, .. } if *degrees >= 30.0 => Some(*turn),
                _ => None,
            })
            .collect();
        let small = events.iter().filter(|e| matches!(e, GyroEvent::TurnTooSmall { .. })).count();
        // The simulator turns 60–150° about random axes: a few may move gravity little.
        assert_eq!(recorded, (1..=recorded.len()).collect::<Vec<_>>(), "{events:?}");
        assert!(small <= 2 && recorded.len() == 12.min(14 - small), "{events:?}");
        assert!(!events
            .iter()
            .any(|e| matches!(e, GyroEvent::HoldTooShort { .. } | GyroEvent::TurnTooFast { .. })));
        let p = c.progress();
        assert_eq!((p.turns, p.rejected), (recorded.len(), small));
        let log = c.log();
        assert_eq!(log.fields, 6);
        assert_eq!(log.rate_hz(), Some(100.0));
    }

    #[test]
    fn moving_during_the_initial_period_restarts_it() {
        let mut c = GyroCapture::new(GyroCaptureOptions::default()).unwrap();
        let still = vec![Vector3::new(0.0, 0.0, 9.81); 500];
        let zero = vec![Vector3::zeros(); 500];
        assert!(feed(&mut c, &still, &zero, 100.0).is_empty());
        assert!(matches!(c.progress().state, GyroState::Initial { progress } if progress > 0.15));
        let spin = vec![Vector3::new(0.0, 0.0, 0.5); 1];
        let events = feed(&mut c, &still[..1], &spin, 100.0);
        assert!(
            matches!(events.as_slice(), [GyroEvent::InitialRestarted { seconds }] if *seconds > 4.9),
            "{events:?}"
        );
        assert_eq!(c.log().len(), 1);
        assert!(matches!(c.progress().state, GyroState::Initial { progress } if progress == 0.0));
    }

    #[test]
    fn a_fast_turn_a_small_turn_and_a_short_hold_are_named() {
        let rate = 100.0;
        let options =
            GyroCaptureOptions { still: StillRule { window: 51, initial_s: 5.0 }, ..Default::default() };
        let mut c = GyroCapture::new(options).unwrap();
        let mut rng = crate::simulate::Rng::new(7);
        let mut events = Vec::new();
        let mut direction = Vector3::new(0.0, 0.0, 9.81);
        // Hold `s` seconds, then turn gravity by `deg` about x in `turn_s` seconds.
        let mut segment = |c: &mut GyroCapture, hold_s: f64, deg: f64, turn_s: f64| {
            let n = (hold_s * rate) as usize;
            let acc: Vec<_> = (0..n).map(|_| direction + 0.01 * rng.normal3()).collect();
            let gyro: Vec<_> = (0..n).map(|_| 0.003 * rng.normal3()).collect();
            events.extend(feed(c, &acc, &gyro, rate));
            let m = (turn_s * rate) as usize;
            let w = deg.to_radians() / turn_s;
            let (mut acc, mut gyro) = (Vec::new(), Vec::new());
            for k in 0..m {
                let r = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), w * (k + 1) as f64 / rate);
                acc.push(r.inverse() * direction + 0.01 * rng.normal3());
                gyro.push(Vector3::new(w, 0.0, 0.0) + 0.003 * rng.normal3());
            }
            events.extend(feed(c, &acc, &gyro, rate));
            direction = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), deg.to_radians()).inverse()
                * direction;
        };
        // Each hold ends the turn before it.
        segment(&mut c, 5.5, 90.0, 1.0); // the initial period; a good turn
        segment(&mut c, 3.0, 10.0, 1.0); // a small turn
        segment(&mut c, 3.0, 90.0, 0.1); // too fast: 9° a record
        segment(&mut c, 3.0, 90.0, 1.0);
        segment(&mut c, 1.5, 90.0, 1.0); // too short a hold: the turn goes on
        segment(&mut c, 3.0, 0.0, 0.0);
        let kinds: Vec<&str> = events
            .iter()
            .map(|e| match e {
                GyroEvent::InitialDone { .. } => "initial",
                GyroEvent::TurnRecorded { .. } => "turn",
                GyroEvent::TurnTooSmall { .. } => "small",
                GyroEvent::TurnTooFast { .. } => "fast",
                GyroEvent::HoldTooShort { .. } => "short",
                _ => "other",
            })
            .collect();
        assert_eq!(kinds, ["initial", "turn", "small", "fast", "short", "turn"], "{events:?}");
        let p = c.progress();
        assert_eq!((p.turns, p.rejected), (2, 2));
        assert_eq!(c.holds().len(), 4);
    }

    #[test]
    fn bad_options_and_bad_readings_are_refused() {
        let bad = GyroCaptureOptions { hold_s: f64::NAN, ..Default::default() };
        assert!(GyroCapture::new(bad).is_err());
        let mut c = GyroCapture::new(GyroCaptureOptions::default()).unwrap();
        assert_eq!(c.push(0, Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()), None);
        assert!(c.log().is_empty());
    }
}
