//! The native side of the benchmark harness (`make bench`, `benches/run.sh`).
//!
//! ```text
//! bench gen-mag N SEED OUT         a synthetic magnetometer log (MWLOGV01, float32, 3 fields)
//! bench read FILE REPEATS          MB/s of mwlog::read, median of REPEATS
//! bench inspect FILE REPEATS       MB/s of load + inspect + decimate (the page's file drop)
//! bench fit FILE MODEL REPEATS     calibrate_mag on FILE, as `calib fit mag` and fitMag do
//! bench fit-memory N MODEL         peak memory of fit::fit over N points, beyond the points
//! ```
//!
//! Every command prints one JSON object on stdout. Times are wall clock, in seconds.
//! The logs come from the core's simulator: `simulate_stream` with the course's
//! magnetometer (its published K and b, PX4's `CAL_MAG0_*OFF` applied before logging) and
//! a slightly non-orthogonal gain, so `sym` has something to find.

use std::ops::ControlFlow;
use std::process::ExitCode;
use std::time::Instant;

use imucal::experiment::{self, Request};
use imucal::fit::model::ModelKind;
use imucal::fit::{self, FitOptions};
use imucal::io::mwlog::{self, Layout, ValueType};
use imucal::px4::{apply_mag, Calibration, MagCal};
use imucal::simulate::{simulate_stream, Px4Cal, Truth};
use imucal::Samples;
use serde_json::json;

/// The course's `CAL_MAG0_*OFF` (its `CAL_MAG_SCALE` is 1).
const CAL_MAG_OFF: [f64; 3] = [0.064, 0.014, -0.053];

fn truth() -> Truth {
    Truth {
        // Axes 1–2° off orthogonal, like a board whose magnetometer is soldered askew.
        transform: Some([[1.0, 0.02, -0.01], [0.015, 1.0, 0.025], [-0.01, 0.02, 1.0]]),
        cal: Px4Cal::Mag(MagCal { off: CAL_MAG_OFF, ..MagCal::default() }),
        ..Truth::course_mag()
    }
}

/// CPU time of this thread so far (Linux `schedstat`, ns), to see through a loaded machine.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

fn model(name: &str) -> Result<ModelKind, String> {
    name.parse::<ModelKind>().map_err(|e| e.to_string())
}

fn number<T: std::str::FromStr>(s: Option<&String>, what: &str) -> Result<T, String> {
    s.and_then(|s| s.parse().ok()).ok_or_else(|| format!("{what}: expected a number"))
}

fn gen_mag(n: usize, seed: u64, out: &str) -> Result<serde_json::Value, String> {
    let t = truth();
    let raw = simulate_stream(seed, n, &t);
    let logged = match &t.cal {
        Px4Cal::Mag(cal) => apply_mag(&raw, cal),
        Px4Cal::Acc(_) => raw,
    };
    let bytes = mwlog::write(Layout::V01, 0, ValueType::Single, &Samples::from_vectors(&logged))
        .map_err(|e| e.to_string())?;
    std::fs::write(out, &bytes).map_err(|e| format!("{out}: {e}"))?;
    Ok(json!({ "file": out, "samples": n, "bytes": bytes.len(), "truth": t }))
}

fn read(file: &str, repeats: usize) -> Result<serde_json::Value, String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{file}: {e}"))?;
    let (mut times, mut cpu) = (Vec::new(), Vec::new());
    let mut records = 0;
    for _ in 0..repeats.max(1) {
        let (t0, c0) = (Instant::now(), cpu_seconds());
        let log = mwlog::read(&bytes).map_err(|e| e.to_string())?;
        times.push(t0.elapsed().as_secs_f64());
        cpu.push(cpu_seconds() - c0);
        records = log.samples.len();
    }
    let (seconds, cpu_s) = (median(times), median(cpu));
    let mb = bytes.len() as f64 / 1e6;
    Ok(
        json!({ "file": file, "mb": mb, "records": records, "seconds": seconds, "cpu_s": cpu_s, "mb_per_s": mb / seconds }),
    )
}

/// What the page does when a file is dropped (the adapter's `inspect`): load, describe,
/// thin the series for the plot.
fn inspect(file: &str, repeats: usize) -> Result<serde_json::Value, String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{file}: {e}"))?;
    let once = || -> Result<usize, String> {
        let loaded = imucal::io::input::load(&bytes).map_err(|e| e.to_string())?;
        let inspection = experiment::inspect_loaded(&loaded);
        std::hint::black_box(experiment::decimate(&loaded.samples, 4000));
        Ok(inspection.records)
    };
    let mut records = once()?;
    let mut times = Vec::new();
    for _ in 0..repeats.max(1) {
        let t0 = Instant::now();
        records = once()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    let seconds = median(times);
    let mb = bytes.len() as f64 / 1e6;
    Ok(json!({ "file": file, "mb": mb, "records": records, "seconds": seconds, "mb_per_s": mb / seconds }))
}

/// One `calibrate_mag` run, split as the page sees it: loading, then until LM's last
/// iteration is shown, then the rest (σ, identifiability, residuals, the outcome).
fn fit_once(bytes: &[u8], request: &Request) -> Result<(f64, f64, f64, imucal::experiment::Outcome), String> {
    let t0 = Instant::now();
    let loaded = imucal::io::input::load(bytes).map_err(|e| e.to_string())?;
    let loaded_at = t0.elapsed().as_secs_f64();
    let mut last_iteration = loaded_at;
    let outcome = experiment::calibrate_mag(&loaded.samples, request, &mut |_| {
        last_iteration = t0.elapsed().as_secs_f64();
        ControlFlow::Continue(())
    })
    .map_err(|e| e.to_string())?;
    Ok((loaded_at, last_iteration, t0.elapsed().as_secs_f64(), outcome))
}

fn fit_file(
    file: &str,
    kind: ModelKind,
    repeats: usize,
    closed_form: bool,
) -> Result<serde_json::Value, String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{file}: {e}"))?;
    let cal = Calibration { mag: Some(MagCal { off: CAL_MAG_OFF, ..MagCal::default() }), acc: None };
    let request = Request {
        model: kind,
        cal,
        start: if closed_form { fit::Start::ClosedForm } else { fit::Start::Given },
        ..Request::default()
    };
    let (mut load, mut lm, mut total, mut cpu) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // One untimed run first, as the Node script does for V8's tiers: here it only warms
    // the page cache and the allocator.
    let mut last = Some(fit_once(&bytes, &request)?.3);
    for _ in 0..repeats.max(1) {
        let c0 = cpu_seconds();
        let (a, b, c, outcome) = fit_once(&bytes, &request)?;
        cpu.push(cpu_seconds() - c0);
        load.push(a);
        lm.push(b);
        total.push(c);
        last = Some(outcome);
    }
    let outcome = last.ok_or("no run")?;
    let r = &outcome.report;
    Ok(json!({
        "file": file,
        "model": kind,
        "closed_form": closed_form,
        "points": r.points,
        "load_s": median(load),
        "until_last_iteration_s": median(lm),
        "total_s": median(total),
        "total_cpu_s": median(cpu),
        "iterations": r.iterations,
        "termination": r.termination,
        "cost_after": r.cost_after,
        "params": r.params,
    }))
}

/// Peak resident memory so far, and resets the peak to the current size (Linux).
fn peak_rss_reset() -> Option<(u64, u64)> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        line.split_whitespace().nth(1)?.parse::<u64>().ok().map(|kb| kb * 1024)
    };
    let (hwm, rss) = (field("VmHWM:")?, field("VmRSS:")?);
    // Writing 5 resets VmHWM to the current RSS.
    std::fs::write("/proc/self/clear_refs", "5").ok()?;
    Some((hwm, rss))
}

fn fit_memory(n: usize, kind: ModelKind) -> Result<serde_json::Value, String> {
    let t = truth();
    let raw = simulate_stream(7, n, &t);
    let unit = raw.iter().map(|v| v.norm()).sum::<f64>() / n.max(1) as f64;
    let points: Vec<_> = raw.iter().map(|v| v / unit).collect();
    drop(raw);
    let points_bytes = std::mem::size_of_val(points.as_slice());
    let (_, before) = peak_rss_reset().ok_or("needs /proc/self/status and clear_refs (Linux)")?;
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let report = fit::fit(&points, &FitOptions::new(kind, 1.0)).map_err(|e| e.to_string())?;
    let (seconds, cpu_s) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    let (peak, _) = peak_rss_reset().ok_or("cannot read the peak")?;
    let extra = peak.saturating_sub(before);
    Ok(json!({
        "points": n,
        "model": kind,
        "points_bytes": points_bytes,
        "fit_extra_peak_bytes": extra,
        "extra_over_points": extra as f64 / points_bytes as f64,
        "report_residuals_bytes": 16 * n,
        "seconds": seconds,
        "cpu_s": cpu_s,
        "iterations": report.iterations,
    }))
}

fn run(args: &[String]) -> Result<serde_json::Value, String> {
    let usage = "usage: bench gen-mag N SEED OUT | read FILE REPEATS | inspect FILE REPEATS | fit FILE MODEL REPEATS [closed-form] | fit-memory N MODEL";
    match args.first().map(String::as_str) {
        Some("gen-mag") => {
            let out = args.get(3).ok_or(usage)?;
            gen_mag(number(args.get(1), "N")?, number(args.get(2), "SEED")?, out)
        }
        Some("read") => read(args.get(1).ok_or(usage)?, number(args.get(2), "REPEATS")?),
        Some("inspect") => inspect(args.get(1).ok_or(usage)?, number(args.get(2), "REPEATS")?),
        Some("fit") => fit_file(
            args.get(1).ok_or(usage)?,
            model(args.get(2).ok_or(usage)?)?,
            number(args.get(3), "REPEATS")?,
            args.get(4).is_some_and(|a| a == "closed-form"),
        ),
        Some("fit-memory") => fit_memory(number(args.get(1), "N")?, model(args.get(2).ok_or(usage)?)?),
        _ => Err(usage.to_string()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(v) => {
            println!("{v}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bench: {e}");
            ExitCode::from(1)
        }
    }
}
