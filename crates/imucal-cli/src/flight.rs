//! `calib fit flight`: a flight log's compass against the World Magnetic Model
//! ([`imucal::inflight`]), or the norm fit when the log cannot give the expected field.

use clap::Parser;
use imucal::experiment::{self, FlightFileError};
use imucal::fit::Level;
use imucal::inflight::{FlightCalibration, FlightError, FlightOptions, Place};
use imucal::lang::Note;

use crate::args::{Cli, FlightArgs};
use crate::messages::CliMessage;
use crate::{hint, json, read, run, write, Failure};

/// Samples the figures are drawn from (each figure thins them further).
const FIGURE_POINTS: usize = 20_000;

/// The fit's name as the table shows it.
fn variant_name(f: &imucal::inflight::vector::VectorFit) -> String {
    use imucal::inflight::vector::Stage;
    let stage = match f.variant.stage {
        Stage::Offsets => "offsets",
        Stage::Scale => "offsets + scale",
        Stage::Diagonal => "offsets + axis scales",
        Stage::SoftIron => "offsets + soft iron",
    };
    if f.variant.interference {
        format!("{stage} + interference")
    } else {
        stage.to_string()
    }
}

pub fn fit_flight(args: &FlightArgs) -> Result<(), Failure> {
    let bytes = read(&args.file)?;
    let place = match (args.location, args.date) {
        (Some([lat, lon, h]), Some((year, month, day))) => {
            Some(Place { latitude_deg: lat, longitude_deg: lon, height_m: h, year, month, day })
        }
        _ => None,
    };
    let options = FlightOptions {
        place,
        keep_orientation: args.keep_orientation,
        no_interference: args.no_interference,
    };
    let (cal, data) = match experiment::calibrate_flight_file(&bytes, args.instance, &options) {
        Ok(v) => v,
        Err(FlightFileError::Flight(e @ (FlightError::NoAttitude { .. } | FlightError::NoFix))) => {
            eprintln!("calib: {}", hint::text(&Note::of(&e)));
            eprintln!("calib: {}", hint::text(&Note::of(&CliMessage::NormFitInstead)));
            return norm_fit(args);
        }
        Err(e) => return Err(Failure(Note::of(&e))),
    };
    if let Some(dir) = &args.plot {
        let figures = experiment::flight_figures(&cal, &data, FIGURE_POINTS);
        crate::plot::write_flight(dir, &figures, &cal, crate::chinese())?;
    }
    if let Some(path) = &args.per_point {
        write(path, experiment::flight_per_point_csv(&cal, &data).as_bytes())?;
    }
    if let Some(path) = &args.ardupilot {
        match &cal.withheld {
            Some(why) => eprintln!("calib: nothing written to {}: {}", path.display(), hint::text(why)),
            None => write(path, imucal::ardupilot::param_file(&cal.ardupilot_params).as_bytes())?,
        }
    }
    if args.json {
        return json(&cal);
    }
    print(args, &cal);
    Ok(())
}

/// `calib fit mag FILE` with the flight command's output options.
fn norm_fit(args: &FlightArgs) -> Result<(), Failure> {
    let mut argv = vec!["calib".into(), "fit".into(), "mag".into(), args.file.clone().into_os_string()];
    if args.json {
        argv.push("--json".into());
    }
    if let Some(i) = args.instance {
        argv.extend(["--instance".into(), i.to_string().into()]);
    }
    run(Cli::parse_from(argv).command)
}

fn print(args: &FlightArgs, cal: &FlightCalibration) {
    let p = &cal.place;
    let f = &cal.field;
    outln!(
        "{}: {} log, {} instance {}, {} of {} samples with an attitude ({})",
        args.file.display(),
        if cal.autopilot == "px4" { "PX4" } else { "ArduPilot" },
        cal.topic,
        cal.instance,
        cal.samples_used,
        cal.samples_total,
        cal.attitude_source
    );
    outln!(
        "place: {:.5}°, {:.5}°, {:.0} m on {}-{:02}-{:02} ({}); WMM: north {:.4}, east {:.4}, down {:.4} gauss, |B| {:.4} gauss, declination {:.2}°, inclination {:.2}°",
        p.latitude_deg,
        p.longitude_deg,
        p.height_m,
        p.year,
        p.month,
        p.day,
        if cal.place_source == "gps" { "the log's GPS" } else { "given" },
        f.ned_gauss[0],
        f.ned_gauss[1],
        f.ned_gauss[2],
        f.intensity_gauss,
        f.declination_deg,
        f.inclination_deg
    );
    let o = &cal.orientation;
    outln!(
        "mounting: configured {}; best {}, {:.1}× better than {}{}; the fits use {}",
        o.configured_name,
        o.best_name,
        o.ratio,
        o.second_name,
        if o.confident { " (confident)" } else { " (not confident)" },
        o.used_name
    );
    match (&cal.interference_source, &cal.interference_unit) {
        (Some(s), Some(u)) => outln!("interference: against {s} ({u})"),
        _ => outln!("interference: none logged"),
    }
    print_fits(cal);
    print_checks(cal);
    print_params(cal);
}

/// The fits side by side, and the proposed one's parameters.
fn print_fits(cal: &FlightCalibration) {
    outln!();
    outln!("  fit                                      params   RMS (mG)   undetermined");
    for (k, fit) in cal.fits.iter().enumerate() {
        let mark = if k == cal.proposed { "→" } else { " " };
        outln!(
            "{mark} {:<40} {:<8} {:<10.2} {}",
            variant_name(fit),
            fit.params.len(),
            1000.0 * fit.rms_gauss,
            if fit.undetermined.is_empty() { "-".to_string() } else { fit.undetermined.join(" ") }
        );
    }
    let fit = &cal.fits[cal.proposed];
    outln!();
    outln!("proposed: {}", variant_name(fit));
    for (name, (v, s)) in fit.param_names.iter().zip(fit.params.iter().zip(&fit.sigma)) {
        let sigma = s.map_or("undetermined".to_string(), |s| format!("± {s:.2e}"));
        outln!("  {name:<5} {v:<+12.6} {sigma}");
    }
}

/// The verdict's numbers, the notes and the verdict.
fn print_checks(cal: &FlightCalibration) {
    let c = &cal.checks;
    outln!();
    outln!("checks:");
    match c.field_ratio {
        Some(r) => outln!("  field strength      {r:.3} × WMM's (ArduPilot accepts 1/1.5 … 1.5)"),
        None => outln!("  field strength      not determined (the one-scale fit is not)"),
    }
    outln!(
        "  inclination error   {:+.2}° before, {:+.2}° after",
        c.inclination_error_before_deg,
        c.inclination_error_after_deg
    );
    outln!(
        "  heading − log's yaw {:.2}° RMS before, {:.2}° RMS after",
        c.heading_rms_before_deg,
        c.heading_rms_after_deg
    );
    outln!(
        "  field error         {:.2} mG RMS before, {:.2} mG RMS after",
        1000.0 * c.rms_before_gauss,
        1000.0 * c.rms_after_gauss
    );
    outln!("  coverage            {:.0}% of 80 attitude bins", 100.0 * c.coverage);
    if let Some(r) = c.interference_correlation {
        outln!("  error vs current    |r| = {r:.2}");
    }
    for note in &cal.notes {
        outln!("note: {}", hint::text(note));
    }
    let level = match cal.verdict.level {
        Level::Pass => "PASS",
        Level::Warn => "WARN",
        Level::Fail => "FAIL",
    };
    outln!();
    outln!("verdict: {level} — {}", hint::text(&cal.verdict.reason));
}

/// The board's parameters, or why there are none.
fn print_params(cal: &FlightCalibration) {
    if let Some(why) = &cal.withheld {
        outln!("PX4 parameters: none, {}", hint::text(why));
        return;
    }
    outln!();
    outln!("PX4 parameters:");
    for (n, v) in &cal.px4_params {
        outln!("  {n} = {v:.6}");
    }
    outln!("ArduPilot parameters:");
    for (n, v) in &cal.ardupilot_params {
        outln!("  {n} = {v:.3}");
    }
}
