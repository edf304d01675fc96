//! What `calib` prints: readable tables, and the core's results as JSON (the shapes the wasm
//! module returns, declared in `crates/imucal-wasm/src/types.d.ts`).

use std::io::Write;
use std::path::Path;

use imucal::experiment::{
    AttitudeSeries, CaptureSummary, Comparison, Inspection, Outcome, PointSource, Recording,
};
use imucal::io::roles;
use imucal::Samples;

use crate::hint;
use crate::messages::CliMessage;

/// Above this many points `fit --json` is a summary: the per-point arrays would be most of
/// its size and of its time (129 MB at 1e6 points); `--per-point FILE.csv` writes them.
pub const JSON_POINTS_MAX: usize = 10_000;

/// The outcome `fit --json` prints: the core's, without its per-point data above
/// [`JSON_POINTS_MAX`] points (and a note that says how to get them).
fn printed(outcome: Outcome) -> Outcome {
    let n = outcome.report.points;
    if n <= JSON_POINTS_MAX {
        return outcome;
    }
    let mut summary = outcome.without_per_point();
    let note = CliMessage::PerPointOmitted { points: n, max: JSON_POINTS_MAX };
    summary.warnings.push(imucal::Note::of(&note));
    summary
}

/// Writes the `fit --json` object for `outcome` to `out` (compact, one line), streamed: the
/// per-point residuals never become an intermediate JSON tree.
pub fn write_fit_json(out: &mut impl Write, outcome: Outcome) -> serde_json::Result<()> {
    serde_json::to_writer(&mut *out, &printed(outcome))?;
    out.write_all(b"\n").map_err(serde_json::Error::io)
}

/// Writes the `compare-g --json` object: the core's comparison, each fit as `fit --json`
/// prints it.
pub fn write_compare_json(out: &mut impl Write, mut c: Comparison) -> serde_json::Result<()> {
    c.g98 = printed(c.g98);
    c.g1 = printed(c.g1);
    serde_json::to_writer(&mut *out, &c)?;
    out.write_all(b"\n").map_err(serde_json::Error::io)
}

/// `calib compare-g` as a table.
pub fn compare(file: &Path, c: &Comparison, attitude_file: Option<&Path>) {
    outln!("{}: {} points fitted to g = 9.8 and to g = 1", file.display(), c.g98.report.points);
    outln!();
    outln!("  axis   K (g = 9.8)  K (g = 1)    K(9.8)/K(1)  b (g = 9.8)   b (g = 9.8) − b (g = 1)");
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        outln!(
            "  {axis}      {:<12.6} {:<12.6} {:<12.6} {:<+13.6} {:+.3e}",
            c.g98.report.scale[i],
            c.g1.report.scale[i],
            c.scale_ratio[i],
            c.g98.report.bias[i],
            c.bias_difference[i]
        );
    }
    outln!(
        "cost  g = 9.8: {:.6e} → {:.6e};  g = 1: {:.6e} → {:.6e}",
        c.g98.report.cost_before,
        c.g98.report.cost_after,
        c.g1.report.cost_before,
        c.g1.report.cost_after
    );
    outln!("verdict g = 9.8: {:?}: {}", c.g98.report.verdict.level, hint::en(&c.g98.report.verdict.reason));
    outln!("verdict g = 1:   {:?}: {}", c.g1.report.verdict.level, hint::en(&c.g1.report.verdict.reason));
    if let Some((path, a)) = attitude_file.zip(c.attitude.as_ref()) {
        outln!();
        outln!("attitude of {} ({} records) under both fits:", path.display(), a.g98.records);
        outln!("  max |pitch(9.8) − pitch(1)| = {:.3e}°", a.max_pitch_difference_deg);
        outln!("  max |roll(9.8) − roll(1)|   = {:.3e}°", a.max_roll_difference_deg);
        if a.g98.flagged > 0 {
            outln!("  {} record(s) had no gravity direction or were clamped", a.g98.flagged);
        }
    }
}

fn sigma(s: Option<f64>) -> String {
    s.map_or_else(|| "—".to_string(), |v| format!("{v:.2e}"))
}

/// The readable fit report.
pub fn fit(file: &Path, o: &Outcome, mag: bool) {
    let r = &o.report;
    let (unit, target) = if mag {
        ("normalised", "1 (normalised)".to_string())
    } else if o.fields.raw_counts {
        ("counts", format!("{} m/s²", r.target))
    } else {
        ("m/s²", format!("{} m/s²", r.target))
    };
    let source = match o.source {
        PointSource::Logged => "feature points logged in rows 4–6",
        PointSource::Detect => "feature points detected (still periods)",
        PointSource::AsIs | PointSource::Auto => "each record taken as a point",
    };
    outln!("{}: {} {}, model {}, target ‖h‖ = {target}", file.display(), r.points, source, r.model);
    outln!("{}", o.fields.note.en);
    if let Some(m) = o.mean_norm {
        outln!("mean norm of the undone samples: {m:.5} gauss (the samples are divided by it)");
    }
    outln!();
    let k_unit = if o.fields.raw_counts { " ((m/s²)/count)" } else { "" };
    outln!("  axis   K{k_unit:<12} σ(K)       b ({unit})   σ(b)");
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        outln!(
            "  {axis}      {:<12.6} {:<10} {:<+13.6} {}",
            r.scale[i],
            sigma(r.scale_sigma[i]),
            r.bias[i],
            sigma(r.bias_sigma[i])
        );
    }
    if let Some(g) = o.bias_gauss {
        outln!("  b in gauss: {:+.6}, {:+.6}, {:+.6}", g[0], g[1], g[2]);
    }
    if r.model != imucal::fit::model::ModelKind::Diag {
        outln!("\n  matrix:");
        for row in &r.matrix {
            outln!("    [{:>10.6} {:>10.6} {:>10.6}]", row[0], row[1], row[2]);
        }
    }
    if let Some(m) = r.misalignment {
        if r.model == imucal::fit::model::ModelKind::Tri {
            outln!("  misalignment mis_yz, mis_zy, mis_zx: {:+.6}, {:+.6}, {:+.6}", m[0], m[1], m[2]);
        } else {
            outln!("  misalignment Δφ, Δθ, Δψ: {:+.6}, {:+.6}, {:+.6} rad", m[0], m[1], m[2]);
        }
    }
    outln!();
    outln!(
        "cost  {:.6e} → {:.6e}   (RMS {:.5} → {:.5} {unit})",
        r.cost_before,
        r.cost_after,
        r.rms_before,
        r.rms_after
    );
    if let Some(c) = o.cost_px4 {
        outln!("cost with PX4's own calibration: {c:.6e}");
    }
    outln!("iterations {}, termination: {:?}", r.iterations, r.termination);
    outln!("verdict: {:?}: {}", r.verdict.level, hint::en(&r.verdict.reason));
    for u in &r.unidentifiable {
        outln!("unidentifiable {}: {}", u.parameters.join(", "), u.reason.en);
    }
    for w in o.warnings.iter().chain(&r.warnings) {
        outln!("warning: {}", hint::en(w));
    }
    match (&o.px4_unwritable, o.px4_params.is_empty()) {
        (Some(why), true) => outln!("\nPX4 parameters: none, {}", hint::en(why)),
        _ => {
            outln!("\nPX4 parameters (PX4's convention, corrected = (raw − OFF) ∘ SCALE):");
            for (name, value) in &o.px4_params {
                outln!("  {name} = {value:.6}");
            }
        }
    }
}

/// `calib info` as a table: a summary (the roles, counts, the first and last records and
/// points); with `all`, every record and every logged point.
pub fn inspection(file: &Path, i: &Inspection, all: Option<&Samples>) {
    outln!("{}", file.display());
    outln!("  format        {}", i.format);
    outln!("  fields        {}", i.fields);
    if let Some(t) = &i.value_type {
        outln!("  type          {t}");
    }
    outln!("  records       {}", i.records);
    if let Some(v) = &i.variable {
        outln!("  variable      {v}");
    }
    if let Some(c) = i.wall_clock_s {
        outln!("  board clock   {c} s since 1970");
    }
    if let Some(u) = &i.ulog {
        outln!("  topic         {}", u.note.en);
        let topics = u.topics.iter().map(|(t, n)| format!("{t} ({n})")).collect::<Vec<_>>().join(", ");
        outln!("  topics        {topics}");
        let params = u.parameters.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ");
        outln!("  parameters    {}", if params.is_empty() { "none" } else { &params });
    }
    if let (Some(a), Some(b)) = (i.first_timestamp_us, i.last_timestamp_us) {
        outln!("  timestamps    {a} … {b} µs");
    }
    outln!("  field roles:");
    for r in &i.roles {
        let role = serde_json::to_value(r.role)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        outln!("    {:<6} {:<14} {}", roles::label(r.first, r.count), role, r.reason.en);
    }
    if let Some(c) = &i.fields_used {
        outln!("  {}", c.note.en);
    }
    outln!("  mean norm     {:.5} (the fields used)", i.mean_norm);
    outln!("  looks like    {}", i.kind);
    let cells = |r: &[f64]| r.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(", ");
    if !i.first_record.is_empty() {
        outln!("  first record  {}", cells(&i.first_record));
        outln!("  last record   {}", cells(&i.last_record));
    }
    let n = i.logged_points.len();
    outln!("  logged feature points: {n}");
    let point = |p: &imucal::capture::FeaturePoint| {
        outln!("    record {:>6}: {:>10.5} {:>10.5} {:>10.5}", p.index, p.value.x, p.value.y, p.value.z);
    };
    match (all.is_some(), i.logged_points.as_slice()) {
        (true, points) => points.iter().for_each(point),
        (false, [first, .., last]) => {
            point(first);
            if n > 2 {
                outln!("    … {} more (--all prints every one)", n - 2);
            }
            point(last);
        }
        (false, points) => points.iter().for_each(point),
    }
    if let Some(samples) = all {
        outln!("  records:");
        for (k, r) in samples.records().enumerate() {
            outln!("    {k:>7}: {}", cells(r));
        }
    }
    for w in &i.warnings {
        outln!("  warning: {}", hint::en(w));
    }
}

/// `calib info` on a MAVLink recording.
pub fn recording(file: &Path, r: &Recording) {
    let s = &r.stats;
    outln!("{}: MAVLink {:?} recording", file.display(), r.kind);
    outln!(
        "  intact frames {} (v1 {}, v2 {}, signed {})",
        s.good_frames,
        s.v1_frames,
        s.v2_frames,
        s.signed_frames
    );
    for (name, n) in &s.frames {
        outln!("    {name:<14} {n}");
    }
    outln!("  CRC failures  {}", s.crc_errors);
    outln!("  unknown ids   {}", s.unknown_ids);
    outln!("  bytes skipped {}", s.dropped_bytes);
    if let Some((name, cal)) = r.stream {
        outln!("  IMU stream    {name} ({cal:?})");
    }
    for w in &r.warnings {
        outln!("  warning: {}", hint::en(w));
    }
}

/// `calib capture` summary.
pub fn capture(s: &CaptureSummary, out: &Path) {
    let what = match s.sensor {
        imucal::capture::Sensor::Mag => "magnetometer samples",
        imucal::capture::Sensor::Gyro => "turns",
        imucal::capture::Sensor::Acc => "feature points",
    };
    outln!(
        "{} {what} captured{}; wrote {}",
        s.kept,
        if s.done { " (complete)" } else { " (incomplete)" },
        out.display()
    );
    if let Some(f) = s.faces {
        outln!("  per face +x {} −x {} +y {} −y {} +z {} −z {}", f[0], f[1], f[2], f[3], f[4], f[5]);
    }
    if let Some((name, cal)) = s.recording.stream {
        outln!("  from {name} ({cal:?})");
    }
}

/// `calib attitude`: one line per record.
pub fn attitude(a: &AttitudeSeries, csv: bool) {
    let rows = a.index.iter().zip(a.pitch.iter().zip(&a.roll));
    if csv {
        outln!("index,pitch_rad,roll_rad");
        for (k, (p, r)) in rows {
            outln!("{k},{p},{r}");
        }
        return;
    }
    outln!("  index   pitch (°)   roll (°)");
    for (k, (p, r)) in rows {
        outln!("  {k:>5}   {:>9.3}   {:>8.3}", p.to_degrees(), r.to_degrees());
    }
    if a.flagged > 0 {
        outln!("  {} record(s) had no gravity direction or were clamped", a.flagged);
    }
}
