//! `calib fit gyro` and `calib allan`: the whole IMU and its noise.

use std::path::Path;

use imucal::capture::StillRule;
use imucal::experiment::{self, GyroOutcome, GyroRequest};
use imucal::io::input;
use imucal::noise::{self, AxisNoise};
use imucal::Samples;

use crate::args::{AllanArgs, GyroArgs};
use crate::{json, read, Failure};

fn table(path: &Path) -> Result<Samples, Failure> {
    Ok(input::load(&read(path)?)?.samples)
}

/// `calib fit gyro`.
pub fn fit_gyro(args: &GyroArgs) -> Result<(), Failure> {
    let acc = table(&args.acc)?;
    let gyro = args.gyro.as_deref().map(table).transpose()?;
    let request = GyroRequest {
        g: args.g,
        still: StillRule { window: args.window, initial_s: args.initial },
        fit_bias: args.fit_bias,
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
    outln!("accelerometer, h = K (x + b) fitted to ‖h‖ = {} on the intervals:", o.acc.target);
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        outln!("  {axis}   K = {:<14.8}  b = {:+.6}", o.acc.scale[i], o.acc.bias[i]);
    }
    outln!();
    outln!("gyroscope, ω = T K (x + b), {} iterations ({:?}):", g.iterations, g.termination);
    for (i, name) in g.param_names.iter().enumerate() {
        let sigma = g.sigma[i].map_or("—".to_string(), |s| format!("{s:.2e}"));
        outln!("  {name:<5} {:<+14.8e}  σ {sigma}", g.params[i]);
    }
    let b = g.model.bias;
    outln!("  b     {:+.8e}, {:+.8e}, {:+.8e} (from the still records)", b[0], b[1], b[2]);
    let worst = |a: &[f64]| a.iter().copied().fold(0.0, f64::max);
    outln!(
        "  gravity carried through each turn: worst {:.3}° after the fit ({:.3}° at the start)",
        worst(&g.angles_after_deg),
        worst(&g.angles_before_deg)
    );
    outln!();
    outln!("PX4 stores the gyroscope's offsets only; K and T are for the report:");
    for (name, value) in &o.px4_params {
        outln!("  {name} = {value:.6}");
    }
}

/// `calib allan`.
pub fn allan(args: &AllanArgs) -> Result<(), Failure> {
    let samples = table(&args.file)?;
    let vectors = samples.vectors(args.fields.unwrap_or(0));
    let rate = args.rate.or_else(|| samples.rate_hz()).ok_or(imucal::fit::gyro::GyroError::NoRate)?;
    let axes = noise::vector_noise(&vectors, rate)?;
    if args.json {
        json(&axes)
    } else {
        print_allan(&args.file, vectors.len(), rate, &axes);
        Ok(())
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
