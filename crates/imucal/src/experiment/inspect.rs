//! What a file holds ([`inspect_loaded`]), and a long log thinned for a plot ([`decimate`]).

use serde::Serialize;
use ts_rs::TS;

use crate::capture::{self, FeaturePoint};
use crate::experiment::fields::{self, FieldChoice};
use crate::experiment::outcome::{signal_problem, ExperimentError, SHORTEST_STREAM};
use crate::io::input::{self, Format};
use crate::io::roles::{self, FieldRole};
use crate::lang::Note;
use crate::samples::Samples;

/// What a file holds, for `calib info` and the page's header panel.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Inspection {
    pub format: Format,
    pub fields: usize,
    /// The logger's element type (`single`, …) for `.bin` files.
    pub value_type: Option<String>,
    pub records: usize,
    /// The board's wall clock in the `.bin` header (seconds; often 2000-01-01, unset).
    pub wall_clock_s: Option<u32>,
    pub first_timestamp_us: Option<u64>,
    pub last_timestamp_us: Option<u64>,
    /// The `.mat` variable read.
    pub variable: Option<String>,
    /// The ULog topic read: which instance, the others, the rate, the log's `CAL_*`.
    pub ulog: Option<crate::io::ulog::TopicRead>,
    /// Whether the format carries a timestamp per record (the timestamped MWLOG layout).
    pub has_timestamps: bool,
    /// Feature points in rows 4–6 (or the chosen or recognised fields), when they are zero
    /// except at a few records.
    pub logged_points: Vec<FeaturePoint>,
    /// What each field is, with the reason ([`crate::io::roles`]).
    pub roles: Vec<FieldRole>,
    /// The fields an accelerometer fit would use (`None` with fewer than 3 fields).
    pub fields_used: Option<FieldChoice>,
    /// The first and the last record, as read.
    pub first_record: Vec<f64>,
    pub last_record: Vec<f64>,
    /// A guess of what the file is: `acc` (a log with points), `points`, `mag`, `stream`.
    pub kind: &'static str,
    /// Mean norm of the fields used (rows 1–3 unless the roles or the choice say otherwise;
    /// m/s² or gauss).
    pub mean_norm: f64,
    pub warnings: Vec<Note>,
    /// The log thinned for its time-series figure ([`Inspection::with_series`]); empty
    /// unless asked for.
    pub series: Decimated,
}

impl Inspection {
    /// The inspection with at most `max` records of `samples` for its time-series figure.
    pub fn with_series(mut self, samples: &Samples, max: usize) -> Inspection {
        self.series = decimate(samples, max);
        self.series.marks = self.logged_points.iter().map(|p| p.index as f64).collect();
        self
    }
}

/// Describes a loaded file, its fields read from their roles.
pub fn inspect_loaded(loaded: &input::Loaded) -> Inspection {
    // Without a choice, only a table narrower than 3 fields fails to choose: no choice then.
    inspect_with(loaded, None, None).unwrap_or_else(|_| inspect_fields(loaded, None))
}

/// Describes a loaded file with the fields chosen (`--fields`, `--points-fields`, 0-based
/// first fields), or from their roles where `None`.
pub fn inspect_with(
    loaded: &input::Loaded,
    fields: Option<usize>,
    points_fields: Option<usize>,
) -> Result<Inspection, ExperimentError> {
    let roles = roles::classify(&loaded.samples);
    let choice = fields::choose(&loaded.samples, &roles, fields, points_fields, false)?;
    Ok(inspect_fields(loaded, Some(choice)))
}

fn inspect_fields(loaded: &input::Loaded, choice: Option<FieldChoice>) -> Inspection {
    let samples = &loaded.samples;
    let roles = roles::classify(samples);
    let logged_points = match choice.as_ref().and_then(|c| c.points_fields.map(|p| (p, c.chosen))) {
        Some((p, true)) => capture::nonzero_records(samples, p),
        Some((p, false)) if p != capture::LOGGED_POINT_FIELD => capture::nonzero_records(samples, p),
        _ => capture::logged_points(samples),
    };
    let first = choice.as_ref().map_or(0, |c| c.fields);
    let norms: Vec<f64> = samples.vectors(first).iter().map(|v| v.norm()).filter(|n| n.is_finite()).collect();
    let mean_norm = if norms.is_empty() { f64::NAN } else { norms.iter().sum::<f64>() / norms.len() as f64 };
    let kind = if !logged_points.is_empty() {
        "acc"
    } else if mean_norm < 3.0 {
        "mag"
    } else if samples.len() < SHORTEST_STREAM {
        "points"
    } else {
        "stream"
    };
    let stamps = samples.timestamps_us.as_deref().unwrap_or(&[]);
    let mut warnings = loaded.warnings.clone();
    // A fit of this log would be refused: say so beside the file already.
    warnings.extend(signal_problem(samples).map(|e| Note::of(&e)));
    Inspection {
        format: loaded.format,
        fields: samples.fields,
        value_type: loaded.header.as_ref().map(|h| h.value_type.name().to_string()),
        records: samples.len(),
        wall_clock_s: loaded.header.as_ref().map(|h| h.wall_clock_s),
        first_timestamp_us: stamps.first().copied(),
        last_timestamp_us: stamps.last().copied(),
        variable: loaded.variable.clone(),
        ulog: loaded.ulog.clone(),
        has_timestamps: samples.timestamps_us.is_some(),
        logged_points,
        roles,
        fields_used: choice,
        first_record: samples.record(0).map(<[f64]>::to_vec).unwrap_or_default(),
        last_record: samples
            .len()
            .checked_sub(1)
            .and_then(|k| samples.record(k))
            .map(<[f64]>::to_vec)
            .unwrap_or_default(),
        kind,
        mean_norm,
        warnings,
        series: Decimated::default(),
    }
}

/// Every `step`-th record's first three rows, at most `max` records, for plotting.
#[derive(Debug, Clone, Default, Serialize, TS)]
pub struct Decimated {
    /// The record number of each value.
    #[ts(type = "Float64Array")]
    pub index: Vec<f64>,
    /// Fields 1–3 (as many as the log has), one array each.
    #[ts(type = "Float64Array[]")]
    pub rows: Vec<Vec<f64>>,
    /// The record numbers of the logged feature points, marked on the figure.
    #[ts(type = "Float64Array")]
    pub marks: Vec<f64>,
}

/// Thins a long log to at most `max` records for a time-series plot.
pub fn decimate(samples: &Samples, max: usize) -> Decimated {
    let n = samples.len();
    let step = n.div_ceil(max.max(1)).max(1);
    let rows_shown = samples.fields.min(3);
    let mut out = Decimated { rows: vec![Vec::new(); rows_shown], ..Decimated::default() };
    for k in (0..n).step_by(step) {
        if let Some(record) = samples.record(k) {
            out.index.push(k as f64);
            for (row, value) in out.rows.iter_mut().zip(record) {
                row.push(*value);
            }
        }
    }
    out
}
