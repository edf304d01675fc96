//! A live capture session: bytes from the serial port in, the course's feature points or
//! magnetometer samples or the gyroscope's turns out. One [`LiveSession`] joins the MAVLink
//! [`FrameDecoder`], the choice of IMU stream and the capture state machines ([`AccCapture`],
//! [`MagCapture`], [`GyroCapture`]), so the page's
//! "Connect Pixhawk" and `calib capture` over a recording run the same code.
//!
//! The session is a pure function of what was done to it: the bytes pushed and the redos,
//! in order. Replaying them into a fresh session restores the same state. The page relies
//! on that to survive a reload or a pulled cable: it keeps the raw bytes and the redos in
//! IndexedDB and replays them.
//!
//! The IMU stream is chosen by [`StreamChoice`]; the session's `.bin` is written by
//! [`write_log`], the one writer of the page's download and `calib capture`. Beside the
//! stream, the board's parameters are read and written by a [`BoardLink`] (the calibration
//! the stream was taken with, old → new, the write with its echoes): the caller sends what
//! [`LiveSession::start_params`], [`LiveSession::begin_write`] and [`LiveSession::poll`]
//! return, and gives them the time, which only decides when to ask again.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::acc::{AccCapture, CaptureEvent, CaptureState, DetectorOptions};
use crate::capture::error::CaptureError;
use crate::capture::guide::{acc_coverage, link_healthy, mag_coverage, match_poses, Coverage, PoseMatch};
use crate::capture::gyro::{GyroCapture, GyroCaptureOptions, GyroEvent, GyroProgress};
use crate::capture::link::{BoardError, BoardLink, BoardStatus, PlanRow};
use crate::capture::mag::{MagCapture, MagCaptureOptions, MagEvent};
use crate::capture::points::FeaturePoint;
use crate::capture::stream::{StreamChoice, StreamStep};
use crate::capture::write::{imu_table, write_log};
use crate::io::mwlog::MwlogError;
use crate::mavlink::{
    Calibration, DecoderStats, Encoder, Frame, FrameDecoder, ImuSample, Message, STANDARD_GRAVITY,
};
use crate::samples::Samples;

/// Which sensor the session captures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "lowercase")]
pub enum Sensor {
    /// The course's 10 static poses.
    Acc,
    /// 40 samples on each of 6 faces.
    Mag,
    /// Both sensors through an initial still period and turns between holds (the whole IMU).
    Gyro,
}

/// HIGHRES_IMU's message id, the stream the session asks for.
const HIGHRES_IMU: u32 = 105;

/// Something the student should see. In JSON `source` names the variant; the capture
/// machines' events keep their own `kind` beside it (`{"source": "acc", "kind": "done"}`).
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum LiveEvent {
    /// The autopilot answered (first HEARTBEAT from it).
    Autopilot { sysid: u8, compid: u8, autopilot: u8 },
    /// The IMU stream in use changed.
    Stream { name: &'static str, calibration: Calibration },
    /// The accelerometer machine's event.
    Acc(CaptureEvent),
    /// The magnetometer machine's event.
    Mag(MagEvent),
    /// The gyroscope capture's event.
    Gyro(GyroEvent),
}

/// Where the session is, for the page's panel.
#[derive(Debug, Clone, Serialize, TS)]
pub struct LiveStatus {
    pub sensor: Sensor,
    /// The IMU message in use and what the autopilot applied to it.
    pub stream: Option<(&'static str, Calibration)>,
    pub autopilot: Option<(u8, u8)>,
    /// IMU samples fed to the machine.
    pub samples: usize,
    /// Message rate of the stream, from the messages' own clocks (Hz).
    pub rate_hz: Option<f64>,
    /// Frames, CRC errors and bytes skipped.
    pub link: DecoderStats,
    /// The link's health from those counts ([`link_healthy`]).
    pub link_healthy: bool,
    /// Accelerometer: where the machine is.
    pub state: Option<CaptureState>,
    /// Accelerometer: the points so far; gyroscope: the mean accelerometer of each hold.
    pub points: Vec<FeaturePoint>,
    /// Accelerometer: the points in units of standard gravity, for the 3D view.
    pub points_g: Vec<[f64; 3]>,
    /// Accelerometer: which point stands for which course pose ([`match_poses`]).
    pub poses: PoseMatch,
    /// Points (accelerometer), accepted samples (magnetometer) or turns recorded (gyroscope)
    /// so far.
    pub captured: usize,
    /// The axis directions reached ([`acc_coverage`], [`mag_coverage`]).
    pub coverage: Coverage,
    /// Magnetometer: accepted samples per face (+x, −x, +y, −y, +z, −z).
    pub faces: Option<[usize; 6]>,
    /// Magnetometer: the accepted samples (gauss).
    pub mag_samples: Vec<[f64; 3]>,
    /// The latest accelerometer reading (m/s²).
    pub latest_acc: Option<[f64; 3]>,
    /// The same in units of standard gravity, for the 3D view's trail.
    pub latest_acc_g: Option<[f64; 3]>,
    pub done: bool,
    /// The board's parameters (`None` before its first HEARTBEAT).
    pub board: Option<BoardStatus>,
    /// Gyroscope: where the capture is and its counts.
    pub gyro: Option<GyroProgress>,
}

/// A capture over a MAVLink byte stream.
#[derive(Debug, Clone)]
pub struct LiveSession {
    sensor: Sensor,
    decoder: FrameDecoder,
    ground_station: Encoder,
    autopilot: Option<(u8, u8)>,
    stream: StreamChoice,
    acc: AccCapture,
    mag: MagCapture,
    gyro: GyroCapture,
    samples: usize,
    /// Message times of the last samples, µs, for the rate.
    recent_us: Vec<u64>,
    latest_acc: Option<Vector3<f64>>,
    board: Option<BoardLink>,
    /// `start_params` was called (at this time) before the autopilot answered: the requests
    /// go out with the first `poll` after its HEARTBEAT.
    params_wanted: Option<u64>,
    /// Messages to send that arrived with received bytes.
    outbox: Vec<Message>,
}

/// AUTOPILOT_VERSION's message id: its capabilities say how parameter integers travel.
const AUTOPILOT_VERSION: u32 = 148;

/// Timestamps kept for the rate estimate.
const RATE_WINDOW: usize = 64;

impl LiveSession {
    /// A session with the course's capture rules.
    pub fn new(sensor: Sensor) -> Result<Self, CaptureError> {
        Ok(LiveSession {
            sensor,
            decoder: FrameDecoder::new(),
            ground_station: Encoder::ground_station(),
            autopilot: None,
            stream: StreamChoice::default(),
            acc: AccCapture::new(DetectorOptions::default())?,
            mag: MagCapture::new(MagCaptureOptions::default())?,
            gyro: GyroCapture::new(GyroCaptureOptions::default())?,
            samples: 0,
            recent_us: Vec::with_capacity(RATE_WINDOW),
            latest_acc: None,
            board: None,
            params_wanted: None,
            outbox: Vec::new(),
        })
    }

    /// Feeds bytes as they arrive (any chunking) and returns what happened.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<LiveEvent> {
        self.decoder.push(bytes);
        let mut events = Vec::new();
        while let Some(frame) = self.decoder.next_frame() {
            self.handle(&frame, &mut events);
        }
        events
    }

    /// Feeds one decoded frame (from a recording read by [`crate::io::tlog`]): what `push`
    /// does with each frame it decodes.
    pub fn push_frame(&mut self, frame: &Frame) -> Vec<LiveEvent> {
        let mut events = Vec::new();
        self.handle(frame, &mut events);
        events
    }

    fn handle(&mut self, frame: &Frame, events: &mut Vec<LiveEvent>) {
        if let Some(b) = &mut self.board {
            b.push_frame(frame);
        }
        if let Message::Heartbeat(h) = &frame.message {
            if self.autopilot.is_none() && h.mav_type != crate::mavlink::MAV_TYPE_GCS {
                self.autopilot = Some((frame.sysid, frame.compid));
                let mut board = BoardLink::new(frame.sysid, frame.compid);
                board.push_frame(frame);
                self.board = Some(board);
                events.push(LiveEvent::Autopilot {
                    sysid: frame.sysid,
                    compid: frame.compid,
                    autopilot: h.autopilot,
                });
            }
            return;
        }
        let Some(sample) = ImuSample::from_message(&frame.message) else { return };
        let name = frame.message.name();
        match self.stream.accept(name, &sample) {
            StreamStep::Skip => return,
            StreamStep::Same => {}
            StreamStep::Switched => {
                self.recent_us.clear();
                events.push(LiveEvent::Stream { name, calibration: sample.calibrated });
            }
        }
        self.feed(&sample, events);
    }

    fn feed(&mut self, s: &ImuSample, events: &mut Vec<LiveEvent>) {
        self.samples += 1;
        self.latest_acc = Some(s.acc);
        if self.recent_us.len() == RATE_WINDOW {
            self.recent_us.remove(0);
        }
        self.recent_us.push(s.time_us);
        // The machines report `Done` on the sample after the last capture, which may never
        // come when the stream ends; the session reports it at once, exactly once.
        match self.sensor {
            Sensor::Acc => {
                let was_done = self.acc.is_done();
                match self.acc.push(s.acc, Some(s.gyro)) {
                    Some(CaptureEvent::Done) | None => {}
                    Some(e) => events.push(LiveEvent::Acc(e)),
                }
                if !was_done && self.acc.is_done() {
                    events.push(LiveEvent::Acc(CaptureEvent::Done));
                }
            }
            Sensor::Mag => {
                let was_done = self.mag.is_done();
                match self.mag.push(s.mag, s.acc) {
                    Some(MagEvent::Done) | None => {}
                    Some(e) => events.push(LiveEvent::Mag(e)),
                }
                if !was_done && self.mag.is_done() {
                    events.push(LiveEvent::Mag(MagEvent::Done));
                }
            }
            Sensor::Gyro => {
                let was_done = self.gyro.is_done();
                if let Some(e) = self.gyro.push(s.time_us, s.acc, s.gyro) {
                    events.push(LiveEvent::Gyro(e));
                }
                if !was_done && self.gyro.is_done() {
                    events.push(LiveEvent::Gyro(GyroEvent::Done));
                }
            }
        }
    }

    /// The ground station's HEARTBEAT, to send once a second.
    pub fn heartbeat(&mut self) -> Vec<u8> {
        self.ground_station.heartbeat()
    }

    /// SET_MESSAGE_INTERVAL asking the autopilot (or system 1 before it has answered) for
    /// HIGHRES_IMU at `hz`.
    pub fn request_stream(&mut self, hz: f64) -> Vec<u8> {
        let (sysid, compid) = self.autopilot.unwrap_or((1, 1));
        self.ground_station.request_rate(sysid, compid, HIGHRES_IMU, hz)
    }

    fn version_request(&self) -> Vec<Message> {
        let (sysid, compid) = self.autopilot.unwrap_or((1, 1));
        vec![Message::CommandLong(crate::mavlink::CommandLong {
            param1: AUTOPILOT_VERSION as f32,
            param2: 0.0,
            param3: 0.0,
            param4: 0.0,
            param5: 0.0,
            param6: 0.0,
            param7: 0.0,
            command: crate::mavlink::MAV_CMD_REQUEST_MESSAGE,
            target_system: sysid,
            target_component: compid,
            confirmation: 0,
        })]
    }

    fn encode(&mut self, messages: &[Message]) -> Vec<u8> {
        messages.iter().flat_map(|m| self.ground_station.encode(m)).collect()
    }

    /// Starts reading the board's parameters at `now_ms`: the bytes of MAV_CMD_REQUEST_MESSAGE
    /// (AUTOPILOT_VERSION, for the integer encoding) and PARAM_REQUEST_LIST; before the
    /// autopilot's first HEARTBEAT nothing yet (they go out with the next `poll`).
    pub fn start_params(&mut self, now_ms: u64) -> Vec<u8> {
        let messages = match self.board.as_mut() {
            Some(b) => {
                let mut m = b.start(now_ms);
                m.splice(0..0, self.version_request());
                m
            }
            None => {
                self.params_wanted = Some(now_ms);
                Vec::new()
            }
        };
        self.encode(&messages)
    }

    /// What to send at `now_ms` (call it every 100 ms or so, and after each `push`): the
    /// parameter re-requests and the write's PARAM_SETs.
    pub fn poll(&mut self, now_ms: u64) -> Vec<u8> {
        let mut messages = std::mem::take(&mut self.outbox);
        if self.board.is_some() && self.params_wanted.take().is_some() {
            // Asked for before the autopilot answered: it has now.
            messages.extend(self.version_request());
            messages.extend(self.board.as_mut().map(|b| b.start(now_ms)).unwrap_or_default());
        }
        if let Some(b) = &mut self.board {
            messages.extend(b.poll(now_ms));
        }
        self.encode(&messages)
    }

    /// Old → new for writing `values` to the board.
    pub fn write_plan(&self, values: &[(String, f64)]) -> Result<Vec<PlanRow>, BoardError> {
        let first = values.first().map(|(n, _)| n.clone()).unwrap_or_default();
        self.board.as_ref().ok_or(BoardError::Unknown { name: first })?.plan(values)
    }

    /// Starts writing `values` at `now_ms`: the bytes of the first PARAM_SET (the rest go
    /// out with `poll` as the board confirms each).
    pub fn begin_write(&mut self, values: &[(String, f64)], now_ms: u64) -> Result<Vec<u8>, BoardError> {
        let first = values.first().map(|(n, _)| n.clone()).unwrap_or_default();
        let messages =
            self.board.as_mut().ok_or(BoardError::Unknown { name: first })?.begin_write(values, now_ms)?;
        Ok(self.encode(&messages))
    }

    /// Ends a running write (the link was lost or closed).
    pub fn stop_write(&mut self) {
        if let Some(b) = &mut self.board {
            b.stop_write();
        }
    }

    /// The board's parameters received so far as a QGroundControl `.params` text, in the
    /// board's order.
    pub fn params_text(&self) -> String {
        let params = self.board.as_ref().map(BoardLink::params).unwrap_or_default();
        crate::io::params::write_entries(params.iter().map(|p| (p.name.as_str(), p.value, p.param_type)))
    }

    /// Drops accelerometer point `index` so the student can redo that pose.
    pub fn redo(&mut self, index: usize) -> Option<FeaturePoint> {
        self.acc.redo(index)
    }

    /// The session's state.
    pub fn status(&self) -> LiveStatus {
        let rate_hz = match (self.recent_us.first(), self.recent_us.last()) {
            (Some(&a), Some(&b)) if b > a => Some((self.recent_us.len() - 1) as f64 * 1e6 / (b - a) as f64),
            _ => None,
        };
        let acc = self.sensor == Sensor::Acc;
        let gyro = self.sensor == Sensor::Gyro;
        let in_g = |v: &Vector3<f64>| [v.x, v.y, v.z].map(|x| x / STANDARD_GRAVITY);
        let points: Vec<FeaturePoint> = match self.sensor {
            Sensor::Acc => self.acc.points().to_vec(),
            Sensor::Gyro => self.gyro.holds().to_vec(),
            Sensor::Mag => Vec::new(),
        };
        let progress = gyro.then(|| self.gyro.progress());
        let counts = self.mag.counts();
        let link = self.decoder.stats().clone();
        LiveStatus {
            sensor: self.sensor,
            stream: self.stream.current(),
            autopilot: self.autopilot,
            samples: self.samples,
            rate_hz,
            link_healthy: link_healthy(&link),
            link,
            state: acc.then(|| self.acc.state()),
            points_g: points.iter().map(|p| in_g(&p.value)).collect(),
            poses: if acc { match_poses(&points) } else { PoseMatch::default() },
            captured: match (self.sensor, progress) {
                (Sensor::Acc, _) => points.len(),
                (_, Some(p)) => p.turns,
                _ => self.mag.samples().len(),
            },
            coverage: if acc || gyro {
                acc_coverage(&points)
            } else {
                mag_coverage(&counts, self.mag.per_face())
            },
            points,
            faces: (self.sensor == Sensor::Mag).then_some(counts),
            mag_samples: if self.sensor == Sensor::Mag {
                self.mag.samples().iter().map(|s| [s.value.x, s.value.y, s.value.z]).collect()
            } else {
                Vec::new()
            },
            latest_acc: self.latest_acc.map(|v| [v.x, v.y, v.z]),
            latest_acc_g: self.latest_acc.as_ref().map(in_g),
            done: match self.sensor {
                Sensor::Acc => self.acc.is_done(),
                Sensor::Mag => self.mag.is_done(),
                Sensor::Gyro => self.gyro.is_done(),
            },
            board: self.board.as_ref().map(BoardLink::status),
            gyro: progress,
        }
    }

    /// The capture in the course logger's layout: 6 fields with the points in rows 4–6
    /// (accelerometer), one 3-field record per accepted sample (magnetometer), or every
    /// reading of both sensors with its time (gyroscope: the whole-IMU tab's table).
    pub fn log(&self) -> Samples {
        match self.sensor {
            Sensor::Acc => self.acc.log(),
            Sensor::Mag => self.mag.log(),
            Sensor::Gyro => self.gyro.log(),
        }
    }

    /// [`LiveSession::log`] as a CSV table; the gyroscope's with its header and times
    /// ([`imu_table`]), the table the whole-IMU tab and `calib fit gyro` read.
    pub fn log_csv(&self) -> String {
        match self.sensor {
            Sensor::Gyro => imu_table(&self.gyro.log()),
            _ => crate::io::csv::write(&self.log(), None),
        }
    }

    /// [`LiveSession::log`] as the `.bin` file ([`write_log`]).
    pub fn log_bytes(&self) -> Result<Vec<u8>, MwlogError> {
        write_log(&self.log())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_session_replayed_in_any_chunking_captures_the_same_points() {
        let (tlog, _) = crate::simulate::session_tlog(2, false).unwrap();
        let raw = crate::io::tlog::read(&tlog);
        assert!(raw.frames.len() > 1000);
        // Live bytes have no tlog stamps: strip them to the plain stream.
        let stream = crate::io::tlog::serial_bytes(&raw);
        let mut whole = LiveSession::new(Sensor::Acc).unwrap();
        let events = whole.push(&stream);
        assert!(matches!(events.first(), Some(LiveEvent::Autopilot { sysid: 1, .. })));
        assert!(events.iter().any(|e| matches!(e, LiveEvent::Stream { name: "HIGHRES_IMU", .. })));
        let status = whole.status();
        assert_eq!(status.points.len(), 10);
        assert!(status.done);
        // The simulated session holds the course's ten poses, one point each.
        assert!(status.poses.by_pose.iter().all(Option::is_some), "{:?}", status.poses);
        assert!(status.poses.others.is_empty());
        assert_eq!(status.coverage.reached, [true; 6]);
        assert_eq!(status.coverage.tilted, 4);
        assert!(status.link_healthy);
        assert_eq!(status.captured, 10);
        let n = nalgebra::Vector3::from(status.points_g[0]).norm();
        assert!((n - 1.0).abs() < 0.05, "{n}");
        assert!((status.rate_hz.unwrap_or(0.0) - 250.0).abs() < 1.0, "{:?}", status.rate_hz);

        for chunk in [1, 7, 64, 1000] {
            let mut s = LiveSession::new(Sensor::Acc).unwrap();
            for c in stream.chunks(chunk) {
                s.push(c);
            }
            assert_eq!(s.status().points, status.points, "chunk {chunk}");
            assert_eq!(s.log(), whole.log());
        }
    }

    #[test]
    fn garbage_and_a_cut_stream_lose_nothing_already_captured() {
        let (tlog, _) = crate::simulate::session_tlog(5, false).unwrap();
        let raw = crate::io::tlog::read(&tlog);
        let mut e = Encoder { seq: 0, sysid: 1, compid: 1 };
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        let half = raw.frames.len() / 2;
        for (k, f) in raw.frames[..half].iter().enumerate() {
            s.push(&e.encode(&f.frame.message));
            if k % 97 == 0 {
                s.push(b"\xfe\x09garbage\xfd\xff");
            }
        }
        let before = s.status().points;
        assert!(!before.is_empty() && before.len() < 10);
        // The cable is pulled mid-frame: the partial frame is simply pending.
        let next = e.encode(&raw.frames[half].frame.message);
        s.push(&next[..next.len() / 2]);
        assert_eq!(s.status().points, before);
        assert!(s.status().link.dropped_bytes > 0);
    }

    #[test]
    fn a_magnetometer_session_fills_all_six_faces() {
        let (tlog, _) = crate::simulate::session_tlog(4, true).unwrap();
        let mut s = LiveSession::new(Sensor::Mag).unwrap();
        let mut e = Encoder { seq: 0, sysid: 1, compid: 1 };
        let mut events = Vec::new();
        for f in &crate::io::tlog::read(&tlog).frames {
            events.extend(s.push(&e.encode(&f.frame.message)));
        }
        // The stream ends on the last accepted sample: Done is still reported, once.
        let done = events.iter().filter(|e| matches!(e, LiveEvent::Mag(MagEvent::Done))).count();
        assert_eq!(done, 1);
        let status = s.status();
        assert_eq!(status.faces, Some([40; 6]));
        assert_eq!(status.mag_samples.len(), 240);
        assert_eq!((status.captured, status.coverage.full), (240, [true; 6]));
        assert!(status.done);
        assert_eq!(s.log().len(), 240);
    }

    #[test]
    fn a_gyroscope_session_counts_its_turns_through_garbage_and_any_chunking() {
        let (tlog, _) = crate::simulate::imu_session_tlog(2);
        let mut stream = crate::io::tlog::serial_bytes(&crate::io::tlog::read(&tlog));
        let mut whole = LiveSession::new(Sensor::Gyro).unwrap();
        let events = whole.push(&stream);
        let turns: Vec<usize> = events
            .iter()
            .filter_map(|e| match e {
                LiveEvent::Gyro(GyroEvent::TurnRecorded { turn, .. }) => Some(*turn),
                _ => None,
            })
            .collect();
        assert_eq!(turns, (1..=crate::capture::TURNS_WANTED).collect::<Vec<_>>(), "{events:?}");
        let done = events.iter().filter(|e| matches!(e, LiveEvent::Gyro(GyroEvent::Done))).count();
        assert_eq!(done, 1);
        let status = whole.status();
        let progress = status.gyro.unwrap();
        assert_eq!((status.captured, progress.turns, progress.wanted), (12, 12, 12));
        assert_eq!(progress.state, crate::capture::GyroState::Done);
        assert!(status.done && status.faces.is_none() && status.mag_samples.is_empty());
        // The initial hold and one per turn but the last's, which the capture ends in.
        assert_eq!(status.points.len(), 13);
        assert!(whole.log_csv().starts_with("time,ax,ay,az,gx,gy,gz\n0.000000,"));
        // Garbage between frames changes nothing.
        let at = stream.len() / 3;
        stream.splice(at..at, b"\xfe\x09garbage\xfd\xff".iter().copied());
        for chunk in [7, 1000] {
            let mut s = LiveSession::new(Sensor::Gyro).unwrap();
            for c in stream.chunks(chunk) {
                s.push(c);
            }
            assert_eq!(s.status().gyro.map(|p| p.turns), Some(12), "chunk {chunk}");
        }
    }

    #[test]
    fn events_name_their_source_beside_the_machines_kind() {
        let json = serde_json::to_string(&LiveEvent::Acc(CaptureEvent::Done)).unwrap();
        assert_eq!(json, r#"{"source":"acc","kind":"done"}"#);
        let json = serde_json::to_string(&LiveEvent::Mag(MagEvent::Done)).unwrap();
        assert_eq!(json, r#"{"source":"mag","kind":"done"}"#);
        let json = serde_json::to_string(&LiveEvent::Gyro(GyroEvent::Done)).unwrap();
        assert_eq!(json, r#"{"source":"gyro","kind":"done"}"#);
    }

    #[test]
    fn parameters_asked_for_before_the_heartbeat_are_requested_from_the_autopilot_once_it_answers() {
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        assert!(s.start_params(0).is_empty(), "nobody to ask yet");
        assert!(s.poll(50).is_empty());
        assert!(s.status().board.is_none());
        let mut autopilot = Encoder { seq: 0, sysid: 7, compid: 1 };
        s.push(&autopilot.encode(&Message::Heartbeat(crate::mavlink::Heartbeat::px4_quadrotor())));
        let (frames, _) = crate::mavlink::decode_all(&s.poll(2_000));
        let sent: Vec<_> = frames.iter().map(|f| f.message).collect();
        assert!(
            matches!(sent.as_slice(), [Message::CommandLong(c), Message::ParamRequestList(l)]
                if c.command == 512 && c.param1 == 148.0 && c.target_system == 7 && l.target_system == 7),
            "{sent:?}"
        );
        // Not again before the download's own timeout.
        assert!(s.poll(2_500).is_empty());
        assert_eq!(s.status().board.map(|b| b.state), Some(crate::mavlink::DownloadState::Listing));
    }

    #[test]
    fn requests_go_to_the_autopilot_that_answered() {
        let mut s = LiveSession::new(Sensor::Mag).unwrap();
        let mut autopilot = Encoder { seq: 0, sysid: 7, compid: 1 };
        let hb = crate::mavlink::Heartbeat::px4_quadrotor();
        s.push(&autopilot.encode(&Message::Heartbeat(hb)));
        let (frames, _) = crate::mavlink::decode_all(&s.request_stream(100.0));
        let Some(Message::CommandLong(c)) = frames.first().map(|f| f.message) else {
            panic!("no COMMAND_LONG")
        };
        assert_eq!((c.target_system, c.command, c.param1, c.param2), (7, 511, 105.0, 10_000.0));
        assert_eq!(frames[0].sysid, 255);
    }
}
