//! `calib fit gyro` and `calib allan`: the whole IMU and its noise.

use std::path::Path;

use imucal::capture::StillRule;
use imucal::experiment::{self, GyroOutcome, GyroRequest};
use imucal::io::input;
use imucal::noise::{self, AxisNoise, ImuNoise};
use imucal::Samples;

use crate::args::{AllanArgs, GyroArgs};
use crate::{json, read, write, Failure};

fn table(path: &Path) -> Result<Samples, Failure> {
    Ok(input::load(&read(path)?)?.samples)
}

/// A table of both sensors when the file holds them: a ULog's two raw topics paired.
fn imu_table(path: &Path) -> Result<Samples, Failure> {
    Ok(input::load_imu(&read(path)?)?.samples)
}

/// `calib fit gyro`.
pub fn fit_gyro(args: &GyroArgs) -> Result<(), Failure> {
    let gyro = args.gyro.as_deref().map(table).transpose()?;
    let acc = if gyro.is_some() { table(&args.acc)? } else { imu_table(&args.acc)? };
    let request = GyroRequest {
        g: args.g,
        still: StillRule { window: args.window, initial_s: args.initial },
        fit_bias: args.fit_bias,
        model: crate::model_kind(args.model),
        ..GyroRequest::default()
    };
    let outcome = experiment::calibrate_imu_tables(&acc, gyro.as_ref(), args.rate, &request)?;
    if let Some(dir) = &args.plot {
        let series = experiment::imu_series(&acc, gyro.as_ref(), imucal_plot::thin::MAX_CURVE)?;
        // The noise figure is an extra: a session without a long enough still start has none.
        let noise = experiment::imu_noise(&acc, gyro.as_ref(), args.rate, args.initial).ok();
        crate::plot::write_imu(dir, &outcome, &series, noise.as_ref(), crate::chinese())?;
    }
    if args.json {
        json(&outcome)
    } else {
        print_imu(&args.acc, &outcome);
        Ok(())
    }
}

fn print_imu(file: &Path, o: &GyroOutcome) {
    let g = &o.gyro;
    outln!(
        "{}: {} still intervals (threshold {} × the initial period's variance), {} turns",
        file.display(),
        o.intervals.len(),
        o.multiple,
        o.intervals.len().saturating_sub(1)
    );
    outln!();
    let a = &o.acc;
    outln!("accelerometer, model {}, fitted to ‖h‖ = {} on the intervals:", a.model, a.target);
    print_params(&a.param_names, &a.params, &a.sigma);
    for u in &a.unidentifiable {
        outln!("  {}", u.reason.en);
    }
    outln!();
    outln!("gyroscope, ω = T K (x + b), {} iterations ({:?}):", g.iterations, g.termination);
    print_params(&g.param_names, &g.params, &g.sigma);
    let b = g.model.bias;
    outln!("  b     {:+.8e}, {:+.8e}, {:+.8e} (from the still records)", b[0], b[1], b[2]);
    let worst = |a: &[f64]| a.iter().copied().fold(0.0, f64::max);
    outln!(
        "  gravity carried through each turn: worst {:.3}° after the fit ({:.3}° at the start)",
        worst(&g.angles_after_deg),
        worst(&g.angles_before_deg)
    );
    outln!();
    outln!("PX4 stores the gyroscope's offsets only (rad/s); K and T are for the report:");
    for (name, value) in &o.px4_params {
        outln!("  {name} = {value:.6}");
    }
    outln!("ArduPilot, the same offsets:");
    for (name, value) in &o.ardupilot_params {
        outln!("  {name} = {value:.6}");
    }
    for note in &o.notes {
        outln!();
        outln!("note: {}", if crate::chinese() { &note.zh } else { &note.en });
    }
}

/// One line per parameter: its name, value and σ (`—` where there is none).
fn print_params(names: &[impl AsRef<str>], values: &[f64], sigma: &[Option<f64>]) {
    for (i, name) in names.iter().enumerate() {
        let sigma = sigma.get(i).copied().flatten().map_or("—".to_string(), |s| format!("{s:.2e}"));
        outln!("  {:<6} {:<+14.8e}  σ {sigma}", name.as_ref(), values.get(i).copied().unwrap_or(f64::NAN));
    }
}

/// `calib allan`: one vector's noise, or both sensors' and what they suggest for EKF2 and
/// Kalibr (a table of six fields or more, or two tables, as `calib fit gyro` reads them).
pub fn allan(args: &AllanArgs) -> Result<(), Failure> {
    let gyro = args.gyro.as_deref().map(table).transpose()?;
    let samples =
        if gyro.is_some() || args.fields.is_some() { table(&args.file)? } else { imu_table(&args.file)? };
    let rate = args.rate.or_else(|| samples.rate_hz()).ok_or(imucal::fit::gyro::GyroError::NoRate)?;
    let both = match (&gyro, args.fields) {
        (Some(g), _) => Some((samples.vectors(0), g.vectors(0))),
        (None, None) if samples.fields >= 6 => Some((samples.vectors(0), samples.vectors(3))),
        _ => None,
    };
    let Some((acc, gyro)) = both else {
        if args.kalibr.is_some() {
            return Err(imucal::fit::gyro::GyroError::NoGyroscope { fields: samples.fields }.into());
        }
        let vectors = samples.vectors(args.fields.unwrap_or(0));
        let axes = noise::vector_noise(&vectors, rate)?;
        if args.json {
            return json(&axes);
        }
        print_allan(&args.file, vectors.len(), rate, &axes);
        return Ok(());
    };
    let imu = noise::imu_noise(&acc, &gyro, rate)?;
    if let Some(path) = &args.kalibr {
        write(path, imu.kalibr.yaml(&args.topic).as_bytes())?;
    }
    if args.json {
        return json(&imu);
    }
    outln!("accelerometer (m/s²):");
    print_allan(&args.file, acc.len(), rate, &imu.acc);
    outln!();
    outln!("gyroscope (rad/s):");
    print_allan(args.gyro.as_deref().unwrap_or(&args.file), gyro.len(), rate, &imu.gyro);
    print_suggestions(&imu);
    Ok(())
}

fn print_suggestions(imu: &ImuNoise) {
    outln!();
    outln!(
        "EKF2, the sensor's own noise at its {} ms prediction step (the largest axis; PX4's defaults are larger on purpose, to cover vibration):",
        noise::EKF2_PREDICT_S * 1e3
    );
    for p in &imu.ekf2 {
        let value = p
            .value
            .map_or("— (not shown: record a longer still period)".to_string(), |v| format!("{v:.3e}"));
        outln!("  {:<17} {value} {}   (PX4 default {})", p.name, p.unit, p.px4_default);
    }
}

fn print_allan(file: &Path, records: usize, rate: f64, axes: &[AxisNoise]) {
    outln!(
        "{}: {records} records at {rate:.1} Hz; units are the input's (per √Hz: per √(1/s))",
        file.display()
    );
    outln!();
    outln!("  axis   white N (/√Hz)   bias instability B   random walk K (/s/√Hz)");
    let show = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4e}"));
    for a in axes {
        let f = &a.figures;
        outln!(
            "  {:<6} {:<16} {:<20} {}",
            a.axis,
            show(f.white),
            show(f.bias_instability),
            show(f.random_walk)
        );
    }
    outln!();
    outln!("  τ (s)        σ(τ) x        σ(τ) y        σ(τ) z");
    if let Some(first) = axes.first() {
        for (i, tau) in first.curve.tau_s.iter().enumerate() {
            let dev = |a: &AxisNoise| a.curve.deviation.get(i).copied().unwrap_or(f64::NAN);
            outln!("  {tau:<12.4} {:<13.4e} {:<13.4e} {:.4e}", dev(&axes[0]), dev(&axes[1]), dev(&axes[2]));
        }
    }
}
