//! The mounting search ([module docs](super::calibrate), step 3): the offsets and one scale
//! fitted under every rotation of the autopilot's table, the best used when it beats the
//! next by ArduPilot's margins (4× among all rotations, 2× among the right-angle ones).

use serde::Serialize;
use ts_rs::TS;

use crate::inflight::notes::FlightNote;
use crate::inflight::rotation::Mounting;
use crate::inflight::vector::{self, Moments, Stage, Variant};
use crate::io::flight::Autopilot;
use crate::lang::Note;

/// The mounting search: each rotation tried, the best, its margin over the next, the one used.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct OrientationSearch {
    pub configured: u8,
    pub configured_name: String,
    pub best: u8,
    pub best_name: String,
    pub second: u8,
    pub second_name: String,
    /// The next rotation's cost over the best's.
    pub ratio: f64,
    /// The best right-angle rotation's margin over the next right-angle one.
    pub right_angle_ratio: f64,
    /// The best beats the others by ArduPilot's margins.
    pub confident: bool,
    /// The rotation the fits use.
    pub used: u8,
    pub used_name: String,
    /// Each rotation tried and the RMS of its fit (gauss), best first.
    pub tried: Vec<(u8, f64)>,
}

/// Mounting search ([the steps](super::calibrate), step 3).
pub(super) fn search(
    autopilot: Autopilot,
    moments: &Moments,
    configured: Mounting,
) -> (OrientationSearch, Mounting) {
    let scale = Variant { stage: Stage::Scale, interference: false };
    let mut tried: Vec<(Mounting, f64)> = Mounting::searched(autopilot)
        .into_iter()
        .map(|m| {
            let f = vector::fit(&moments.in_sensor_frame(&m.matrix()), scale, None);
            // A negative scale is a reflection, not a mounting.
            let k = f.params[3];
            (m, if k > 0.0 { f.rms_gauss } else { f64::INFINITY })
        })
        .collect();
    tried.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (best, second) = (tried[0], tried[1]);
    let cost = |rms: f64| rms * rms;
    let ratio = cost(second.1) / cost(best.1).max(f64::MIN_POSITIVE);
    let right: Vec<&(Mounting, f64)> = tried.iter().filter(|t| t.0.is_right_angle()).collect();
    let right_angle_ratio = match (right.first(), right.get(1)) {
        (Some(a), Some(b)) => cost(b.1) / cost(a.1).max(f64::MIN_POSITIVE),
        _ => f64::NAN,
    };
    let confident = ratio > 4.0 || (best.0.is_right_angle() && right_angle_ratio > 2.0);
    let used = if confident { best.0 } else { configured };
    let name = |m: &Mounting| format!("{} ({})", m.id, m.describe());
    let search = OrientationSearch {
        configured: configured.id,
        configured_name: name(&configured),
        best: best.0.id,
        best_name: name(&best.0),
        second: second.0.id,
        second_name: name(&second.0),
        ratio,
        right_angle_ratio,
        confident,
        used: used.id,
        used_name: name(&used),
        tried: tried.iter().map(|(m, rms)| (m.id, *rms)).collect(),
    };
    (search, used)
}

/// What the mounting search says when its best is not the configured rotation.
pub(super) fn orientation_note(
    orientation: &OrientationSearch,
    configured: u8,
    internal: bool,
) -> Option<Note> {
    if orientation.best == configured {
        return None;
    }
    let (configured, best, ratio) =
        (orientation.configured_name.clone(), orientation.best_name.clone(), orientation.ratio);
    Some(if internal && orientation.confident {
        Note::of(&FlightNote::InternalRotation { best })
    } else if orientation.used == orientation.best {
        Note::of(&FlightNote::OrientationWrong { configured, best, ratio })
    } else {
        Note::of(&FlightNote::OrientationKept { configured, best, ratio })
    })
}
