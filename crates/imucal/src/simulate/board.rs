//! A simulated PX4 board that answers a ground station ([`SimBoard`]): the capture
//! session's HIGHRES_IMU at 250 Hz with the board's *current* CAL_ACC0_* and CAL_MAG0_*
//! applied (so a write changes the stream as it would on a Pixhawk), a HEARTBEAT each
//! second, AUTOPILOT_VERSION on MAV_CMD_REQUEST_MESSAGE, and the parameter protocol:
//! PARAM_REQUEST_LIST (every parameter of [`board_params`]), PARAM_REQUEST_READ by index
//! or name, PARAM_SET (stored as the float32 PX4 keeps, echoed as PARAM_VALUE), byte-wise
//! as PX4 encodes integers.
//!
//! Its faults ([`BoardOptions`]) are seeded: replies lost, list replies reordered and
//! repeated, a board that never answers parameter requests, and the cable pulled after a
//! number of PARAM_SETs (nothing comes out afterwards).
//!
//! The clock is the caller's: [`SimBoard::run_until`] emits everything the board sends up
//! to a time on its own clock (µs since it was switched on): the IMU samples due by then,
//! and at most one queued reply per IMU sample, as a real link interleaves them. After the
//! session's last reading the board lies still in its last pose. `calib simulate
//! --board-serve` runs it on stdin and stdout in real time (or faster).

use nalgebra::Vector3;

use crate::mavlink::param::{decode_value, encode_value};
use crate::mavlink::{
    Encoder, FrameDecoder, Heartbeat, Message, ParamEncoding, ParamId, ParamType, ParamValue,
    MAV_CMD_REQUEST_MESSAGE,
};
use crate::px4::{apply_acc, apply_mag, undo_acc, undo_mag, AccCal, MagCal, Undo};
use crate::simulate::rng::Rng;
use crate::simulate::session::{autopilot_version, board_params, highres_imu, readings};
use crate::simulate::truth::{Px4Cal, SimulateError, Truth};

/// The board's faults.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoardOptions {
    /// Probability that a PARAM_VALUE (a list reply, a read's answer, a write's echo) is lost.
    pub lose: f64,
    /// List replies in a shuffled order.
    pub reorder: bool,
    /// Probability that a list reply is sent twice.
    pub repeat: f64,
    /// Parameter requests are never answered (the IMU stream still runs).
    pub silent: bool,
    /// The cable is pulled once this many PARAM_SETs have been received: the last one is
    /// stored but not echoed, and nothing more comes out.
    pub pull_after_sets: Option<usize>,
}

/// Period of the IMU stream (µs): 250 Hz.
const PERIOD_US: u64 = 4_000;

/// The simulated board (module docs).
#[derive(Debug, Clone)]
pub struct SimBoard {
    truth: Truth,
    mag: bool,
    /// The sensors' raw readings (before PX4's calibration), per sample.
    raw: Vec<[Vector3<f64>; 3]>,
    /// Name, value as stored, type: in index order.
    params: Vec<(String, f64, ParamType)>,
    options: BoardOptions,
    rng: Rng,
    decoder: FrameDecoder,
    encoder: Encoder,
    queue: std::collections::VecDeque<Message>,
    next_sample: u64,
    sets: usize,
    pulled: bool,
}

/// `params` with PX4's power compensation of the magnetometer, off, as a board lists it
/// since PX4 1.11 (CAL_MAG_COMP_TYP 0, CAL_MAG0_*COMP 0): what a flight log's calibration
/// writes. The students' `.params` files keep [`board_params`]'s list.
fn with_compensation(mut params: Vec<(String, f64, ParamType)>) -> Vec<(String, f64, ParamType)> {
    params.push(("CAL_MAG_COMP_TYP".to_string(), 0.0, ParamType::Int32));
    for axis in ["X", "Y", "Z"] {
        params.push((format!("CAL_MAG0_{axis}COMP"), 0.0, ParamType::Real32));
    }
    params.sort_by(|a, b| a.0.cmp(&b.0));
    params
}

impl SimBoard {
    /// The board of the capture session with `seed` (accelerometer or magnetometer poses).
    pub fn new(seed: u64, mag: bool, options: BoardOptions) -> Result<Self, SimulateError> {
        let (readings, truth) = readings(seed, mag)?;
        let (acc_cal, mag_cal) = cals(&truth);
        let acc: Vec<Vector3<f64>> = readings.iter().map(|r| r[0]).collect();
        let field: Vec<Vector3<f64>> = readings.iter().map(|r| r[2]).collect();
        let acc_raw = undo_acc(&acc, &acc_cal, Undo::Px4);
        let mag_raw = if mag { undo_mag(&field, &mag_cal, Undo::Px4).unwrap_or(field) } else { field };
        let raw = readings.iter().zip(acc_raw).zip(mag_raw).map(|((r, a), m)| [a, r[1], m]).collect();
        Ok(SimBoard {
            params: with_compensation(board_params(&truth)),
            truth,
            mag,
            raw,
            options,
            rng: Rng::new(seed ^ 0x0042_4F41_5244),
            decoder: FrameDecoder::new(),
            encoder: Encoder { seq: 0, sysid: 1, compid: 1 },
            queue: Default::default(),
            next_sample: 0,
            sets: 0,
            pulled: false,
        })
    }

    /// The simulation's truth (its `cal` is what the board held when switched on).
    pub fn truth(&self) -> &Truth {
        &self.truth
    }

    /// The value the board stores for `name`.
    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|p| p.0 == name).map(|p| p.1)
    }

    /// Every parameter, in index order, with its type.
    pub fn params(&self) -> &[(String, f64, ParamType)] {
        &self.params
    }

    /// True once the cable was pulled.
    pub fn is_pulled(&self) -> bool {
        self.pulled
    }

    /// PARAM_SETs received.
    pub fn sets(&self) -> usize {
        self.sets
    }

    /// Bytes from the ground station, in any chunking; the answers are queued.
    pub fn push(&mut self, bytes: &[u8]) {
        if self.pulled {
            return;
        }
        self.decoder.push(bytes);
        while let Some(frame) = self.decoder.next_frame() {
            self.answer(&frame.message);
        }
    }

    fn lost(&mut self, p: f64) -> bool {
        p > 0.0 && (self.rng.next_u64() as f64 / u64::MAX as f64) < p
    }

    fn value(&self, index: usize) -> Option<Message> {
        let (name, value, t) = self.params.get(index)?;
        Some(Message::ParamValue(ParamValue {
            param_value: encode_value(*value, *t, ParamEncoding::Bytewise).ok()?,
            param_count: self.params.len() as u16,
            param_index: index as u16,
            param_id: ParamId::new(name)?,
            param_type: t.code(),
        }))
    }

    fn reply(&mut self, index: usize) {
        if !self.lost(self.options.lose) {
            if let Some(m) = self.value(index) {
                self.queue.push_back(m);
            }
        }
    }

    fn answer(&mut self, message: &Message) {
        match message {
            Message::CommandLong(c) if c.command == MAV_CMD_REQUEST_MESSAGE && c.param1 == 148.0 => {
                self.queue.push_back(Message::AutopilotVersion(autopilot_version()));
            }
            _ if self.options.silent => {}
            Message::ParamRequestList(_) => {
                let mut order: Vec<usize> = (0..self.params.len()).collect();
                if self.options.reorder {
                    for i in (1..order.len()).rev() {
                        order.swap(i, (self.rng.next_u64() % (i as u64 + 1)) as usize);
                    }
                }
                for i in order {
                    self.reply(i);
                    if self.lost(self.options.repeat) {
                        self.reply(i);
                    }
                }
            }
            Message::ParamRequestRead(r) => {
                let index = if r.param_index >= 0 {
                    Some(r.param_index as usize)
                } else {
                    let name = r.param_id.name();
                    self.params.iter().position(|p| p.0 == name)
                };
                if let Some(i) = index.filter(|&i| i < self.params.len()) {
                    self.reply(i);
                }
            }
            Message::ParamSet(s) => {
                let name = s.param_id.name();
                let Some(i) = self.params.iter().position(|p| p.0 == name) else { return };
                self.sets += 1;
                // PX4 stores the value as its own type (the one it lists), whatever the set said.
                let t = self.params.get(i).map(|p| p.2).unwrap_or(ParamType::Real32);
                if let Some(p) = self.params.get_mut(i) {
                    p.1 = decode_value(s.param_value, t, ParamEncoding::Bytewise);
                }
                if self.options.pull_after_sets.is_some_and(|n| self.sets >= n) {
                    self.pulled = true;
                    self.queue.clear();
                    return;
                }
                self.reply(i);
            }
            _ => {}
        }
    }

    fn cal(&self) -> (AccCal, MagCal) {
        let map = self.params.iter().map(|(n, v, _)| (n.clone(), *v)).collect();
        (AccCal::from_params(&map, 0).unwrap_or_default(), MagCal::from_params(&map, 0).unwrap_or_default())
    }

    /// Everything the board sends up to `board_us` on its clock (module docs).
    pub fn run_until(&mut self, board_us: u64) -> Vec<u8> {
        let mut out = Vec::new();
        if self.pulled {
            return out;
        }
        let (acc_cal, mag_cal) = self.cal();
        while self.next_sample * PERIOD_US <= board_us {
            let k = self.next_sample;
            self.next_sample += 1;
            if k % 250 == 0 {
                out.extend(self.encoder.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor())));
            }
            if let Some(m) = self.queue.pop_front() {
                out.extend(self.encoder.encode(&m));
            }
            let last = self.raw.len().saturating_sub(1);
            let Some([a, w, m]) = self.raw.get((k as usize).min(last)).copied() else { break };
            let still = k as usize > last;
            let a = apply_acc(&[a], &acc_cal)[0];
            let m = if self.mag { apply_mag(&[m], &mag_cal)[0] } else { m };
            let w = if still { Vector3::zeros() } else { w };
            let imu = highres_imu(k * PERIOD_US, &a, &w, &m, self.mag);
            out.extend(self.encoder.encode(&Message::HighresImu(imu)));
        }
        out
    }

    /// Samples in the session (after them the board lies still).
    pub fn session_samples(&self) -> usize {
        self.raw.len()
    }
}

fn cals(truth: &Truth) -> (AccCal, MagCal) {
    match truth.cal {
        Px4Cal::Acc(c) => (c, MagCal::default()),
        Px4Cal::Mag(c) => (AccCal::default(), c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::{LiveSession, Sensor};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// What the board stores for `v`: its float32, read as the shortest decimal.
    fn stored(v: f64) -> Option<f64> {
        Some(decode_value(v as f32, ParamType::Real32, ParamEncoding::Bytewise))
    }

    /// Runs a live session against the board for `seconds`, 20 ms steps on one clock.
    fn run(board: &mut SimBoard, session: &mut LiveSession, from_ms: u64, seconds: u64) -> u64 {
        let mut t = from_ms;
        while t < from_ms + seconds * 1000 {
            t += 20;
            let bytes = board.run_until(t * 1000);
            session.push(&bytes);
            board.push(&session.poll(t));
        }
        t
    }

    #[test]
    fn a_session_reads_the_parameters_through_lost_reordered_and_repeated_replies() {
        let options = BoardOptions { lose: 0.3, reorder: true, repeat: 0.3, ..BoardOptions::default() };
        let mut board = SimBoard::new(3, false, options).unwrap();
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        board.push(&s.start_params(0));
        let t = run(&mut board, &mut s, 0, 8);
        let status = s.status().board.unwrap();
        assert_eq!(status.state, crate::mavlink::DownloadState::Complete, "{:?}", status.note);
        assert!(status.progress.rereads > 0, "lost replies were asked for again");
        let applied = status.applied.unwrap();
        for (name, value) in board.truth().cal.to_params() {
            let got = applied.iter().find(|p| p.name == name).map(|p| p.value);
            assert_eq!(got, stored(value), "{name}");
        }
        assert!(applied.iter().any(|p| p.name == "SENS_BOARD_ROT"));
        assert!(
            s.status().samples >= 1990,
            "the IMU stream ran meanwhile: {} samples at {t} ms",
            s.status().samples
        );
    }

    #[test]
    fn a_write_sets_the_values_and_a_pulled_cable_leaves_the_rest() {
        let mut board =
            SimBoard::new(4, false, BoardOptions { lose: 0.2, ..BoardOptions::default() }).unwrap();
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        board.push(&s.start_params(0));
        let t = run(&mut board, &mut s, 0, 6);
        let values: Vec<(String, f64)> =
            AccCal { off: [-0.0168, -0.2691, -0.1253], scale: [0.9912, 0.9974, 0.9947] }.to_params(0);
        let plan = s.write_plan(&values).unwrap();
        assert_eq!(plan[0].old, board.truth().cal.to_params()[0].1);
        assert_eq!(plan[0].new, -0.0168);
        board.push(&s.begin_write(&values, t).unwrap());
        let _ = run(&mut board, &mut s, t, 15);
        let report = s.status().board.unwrap().write.unwrap();
        assert!(report.complete, "{:?}", report.note);
        for (name, value) in &values {
            assert_eq!(board.param(name), stored(*value), "{name}");
        }
        // The stream now carries the new calibration; the frozen one is still the old.
        let applied = s.status().board.unwrap().applied.unwrap();
        assert_eq!(applied[0].value, board.truth().cal.to_params()[0].1);

        // A cable pulled at the fourth PARAM_SET: three written, the rest not.
        let mut board =
            SimBoard::new(4, false, BoardOptions { pull_after_sets: Some(4), ..BoardOptions::default() })
                .unwrap();
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        board.push(&s.start_params(0));
        let t = run(&mut board, &mut s, 0, 4);
        board.push(&s.begin_write(&values, t).unwrap());
        run(&mut board, &mut s, t, 1);
        assert!(board.is_pulled());
        s.stop_write();
        let report = s.status().board.unwrap().write.unwrap();
        assert_eq!(report.written.len(), 3, "{:?}", report);
        assert_eq!(report.not_written, ["CAL_ACC0_XSCALE", "CAL_ACC0_YSCALE", "CAL_ACC0_ZSCALE"]);
        assert_eq!(report.note.code, "board.write_stopped");
    }

    #[test]
    fn a_silent_board_still_streams_and_the_page_is_told_to_enter_the_values() {
        let mut board =
            SimBoard::new(5, false, BoardOptions { silent: true, ..BoardOptions::default() }).unwrap();
        let mut s = LiveSession::new(Sensor::Acc).unwrap();
        board.push(&s.start_params(0));
        run(&mut board, &mut s, 0, 5);
        let status = s.status().board.unwrap();
        assert_eq!(status.state, crate::mavlink::DownloadState::NoAnswer);
        assert_eq!(status.note.code, "board.no_answer");
        assert!(status.note.en.contains("entered by hand"));
        assert!(s.status().samples > 1000);
    }
}
