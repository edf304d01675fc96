//! What an experiment is asked to do ([`Request`]): where the points come from, the
//! calibration to undo, the model and the solver's options.

use ts_rs::TS;

use serde::{Deserialize, Serialize};

use crate::capture::DetectorOptions;
use crate::fit::lm::LmOptions;
use crate::fit::model::ModelKind;
use crate::fit::{FitOptions, JacobianKind, Start};
use crate::io::input::Loaded;
use crate::io::ulog::Sensor;
use crate::lang::Note;
use crate::px4::{Calibration, Px4Error, Undo};
use crate::simulate::Truth;

/// Where the accelerometer's points come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum PointSource {
    /// Logged rows 4–6 when the log has them; the input itself when it is too short to hold
    /// a still period; otherwise detection.
    #[default]
    Auto,
    /// Rows 4–6 of the log (as in `e_acc1_A.bin`).
    Logged,
    /// The logger's rule run over rows 1–3.
    Detect,
    /// Every record is a point (as in `AccRaw.mat`).
    AsIs,
}

/// How the Jacobian is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum JacobianChoice {
    #[default]
    Analytic,
    FiniteDifference,
}

/// What a fit is compared with for a simulated sample: the [`Truth`]'s `K`, `b` and
/// magnitude (a whole `Truth` reads as one, its other fields ignored).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct KnownAnswer {
    pub scale: [f64; 3],
    pub bias: [f64; 3],
    /// `‖v‖`: g (m/s²) or the field strength (gauss).
    pub magnitude: f64,
}

impl From<&Truth> for KnownAnswer {
    fn from(t: &Truth) -> Self {
        KnownAnswer { scale: t.scale, bias: t.bias, magnitude: t.magnitude }
    }
}

/// What the student set on the page, or the teacher on the command line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct Request {
    /// Target norm for the accelerometer (m/s², or 1). The magnetometer always fits to 1.
    pub g: f64,
    /// PX4's calibration the log was recorded with, by sensor; `None` for a sensor means
    /// none was applied.
    pub cal: Calibration,
    /// How to undo them.
    pub undo: Undo,
    pub model: ModelKind,
    pub start: Start,
    pub init: Option<Vec<f64>>,
    pub p_min: Option<Vec<f64>>,
    pub p_max: Option<Vec<f64>>,
    pub jacobian: JacobianChoice,
    /// Relative finite-difference step (`lm.m`'s `dp`).
    pub dp: f64,
    pub max_iterations: Option<usize>,
    /// Gradient tolerance (`lm.m`'s `epsilon_1`).
    pub tol_gradient: Option<f64>,
    /// Step tolerance (`lm.m`'s `epsilon_2`).
    pub tol_step: Option<f64>,
    pub points: PointSource,
    /// First field (0-based) of the vector to fit; `None`: from the fields' roles
    /// (`calib --fields 1-3` is `Some(0)`).
    pub fields: Option<usize>,
    /// First field (0-based) of the logged feature points; `None`: from the roles.
    pub points_fields: Option<usize>,
    /// Sample rate for detection (Hz); `None`: from the timestamps when the input has
    /// them, else `detector.rate_hz`.
    pub rate_hz: Option<f64>,
    /// The logger's capture rule, for detection in a stream (the course's by default).
    pub detector: DetectorOptions,
    /// Per-point data in the outcome (each point's norm, the calibrated points, the
    /// residuals, the record indices) for at most this many points; `None`: for any number
    /// (the page plots them). Above it the outcome is a summary with the fitted points
    /// alone: at 1e6 points those vectors are most of the time after LM.
    pub per_point_max: Option<usize>,
    /// A simulated sample's known answer: the outcome then holds the fit beside it
    /// ([`Outcome::truth`](crate::experiment::Outcome::truth)).
    pub truth: Option<KnownAnswer>,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            g: 9.8,
            cal: Calibration::default(),
            undo: Undo::Course,
            model: ModelKind::Diag,
            start: Start::Given,
            init: None,
            p_min: None,
            p_max: None,
            jacobian: JacobianChoice::Analytic,
            dp: -0.001,
            max_iterations: None,
            tol_gradient: None,
            tol_step: None,
            points: PointSource::Auto,
            fields: None,
            points_fields: None,
            rate_hz: None,
            detector: DetectorOptions::default(),
            per_point_max: None,
            truth: None,
        }
    }
}

impl Request {
    /// The default request with the solver's own limits written out (`max_iterations`,
    /// `tol_gradient`, `tol_step` from [`LmOptions::default`]): what a form shows before
    /// anyone types, and fits exactly as [`Request::default`] does.
    pub fn explicit_default() -> Self {
        let lm = LmOptions::default();
        Request {
            max_iterations: Some(lm.max_iterations),
            tol_gradient: Some(lm.epsilon_1),
            tol_step: Some(lm.epsilon_2),
            ..Request::default()
        }
    }

    /// The request for a loaded file, and the file's notes for the fit's warnings. A ULog
    /// gives its notes (the topic read, then what the reader noticed); a calibrated ULog
    /// topic also gives its own calibration ([`TopicRead::calibration`], `CAL_ACC0_*` or
    /// `CAL_MAG0_*`) to undo, unless the request already holds another calibration of that
    /// sensor (not the identity, which the page's fields hold for a new log, nor the log's own
    /// values, which the page fills in from the inspection and marks as the log's). PX4 applied that
    /// calibration itself, so it is undone by PX4's exact inverse ([`Undo::Px4`]), whatever
    /// the request's convention. Any other file: the request as it is, no notes.
    ///
    /// [`TopicRead::calibration`]: crate::io::ulog::TopicRead::calibration
    pub fn with_file(mut self, loaded: &Loaded) -> Result<(Request, Vec<Note>), Px4Error> {
        let Some(read) = loaded.ulog.as_ref() else {
            return Ok((self, Vec::new()));
        };
        let mut notes = vec![read.note.clone()];
        let mag = read.sensor == Sensor::Mag;
        let calibrated = read.calibrated && !read.calibration.is_empty();
        let log = calibrated.then(|| Calibration::from_params(&read.calibration)).transpose()?;
        let given = if mag {
            self.cal.mag.is_some_and(|c| !c.is_identity() && Some(c) != log.and_then(|l| l.mag))
        } else {
            self.cal.acc.is_some_and(|c| !c.is_identity() && Some(c) != log.and_then(|l| l.acc))
        };
        let undone = log.is_some() && !given;
        if let Some(log) = log.filter(|_| undone) {
            if mag {
                self.cal.mag = log.mag;
            } else {
                self.cal.acc = log.acc;
            }
            self.undo = Undo::Px4;
        }
        notes.extend(read.notes.iter().filter(|n| undone || n.code != "ulog.calibration").cloned());
        Ok((self, notes))
    }

    /// Whether an outcome of `points` points keeps its per-point data (`per_point_max`).
    pub(super) fn per_point(&self, points: usize) -> bool {
        self.per_point_max.is_none_or(|max| points <= max)
    }

    /// The fit's options for `points` points fitted to `target`.
    pub(super) fn fit_options(&self, target: f64, points: usize) -> FitOptions {
        let defaults = LmOptions::default();
        let lm = LmOptions {
            max_iterations: self.max_iterations.unwrap_or(defaults.max_iterations),
            epsilon_1: self.tol_gradient.unwrap_or(defaults.epsilon_1),
            epsilon_2: self.tol_step.unwrap_or(defaults.epsilon_2),
            ..defaults
        };
        FitOptions {
            model: self.model,
            target,
            init: self.init.clone(),
            p_min: self.p_min.clone(),
            p_max: self.p_max.clone(),
            jacobian: match self.jacobian {
                JacobianChoice::Analytic => JacobianKind::Analytic,
                JacobianChoice::FiniteDifference => JacobianKind::FiniteDifference { dp: self.dp },
            },
            lm,
            start: self.start,
            per_point: self.per_point(points),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_explicit_default_fits_as_the_default_does() {
        let explicit = Request::explicit_default();
        assert!(
            explicit.max_iterations.is_some()
                && explicit.tol_gradient.is_some()
                && explicit.tol_step.is_some()
        );
        assert_eq!(explicit.fit_options(9.8, 10).lm, Request::default().fit_options(9.8, 10).lm);
        assert_eq!(
            Request { max_iterations: None, tol_gradient: None, tol_step: None, ..explicit },
            Request::default()
        );
    }
}
