//! `calib`: the IMU calibration lab on the command line, for teachers who batch a class's
//! files. Every number comes from the same core functions the page calls.
//!
//! Exit codes: 0 success, 1 the input could not be used (one plain sentence on stderr,
//! in Chinese when `LANG` starts with `zh`), 2 a usage error. A reader that closes the pipe
//! early (`calib … | head`) ends calib quietly with 0.

/// `println!` for calib's output, without its panic when the reader has gone (`calib … |
/// head`): see [`stdout_failed`].
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e);
        }
    }};
}

/// `print!` for calib's output (see [`outln!`]).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = write!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e);
        }
    }};
}

/// A write to standard output failed: a closed pipe (the reader, such as `head`, has what it
/// wanted) ends calib quietly and successfully, as a Unix tool killed by SIGPIPE would end;
/// any other failure is said, in the user's language, with exit status 1.
pub(crate) fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    if chinese() {
        eprintln!("calib: 无法写出结果：{e}");
    } else {
        eprintln!("calib: cannot write the output: {e}");
    }
    std::process::exit(1);
}

mod args;
mod class_report;
mod exercise;
mod flight;
mod hint;
mod imu;
mod messages;
mod plot;
mod report;
mod serve;

use std::collections::BTreeMap;
use std::io::Write as _;
use std::ops::ControlFlow;
use std::path::Path;
use std::process::ExitCode;

use clap::Parser;
use imucal::attitude::BiasSign;
use imucal::capture::DetectorOptions;
use imucal::experiment::{self, PointSource, Request};
use imucal::fit::model::{ErrorModel, ModelKind};
use imucal::fit::Start;
use imucal::io::input;
use imucal::lang::{Bilingual, Note};
use imucal::px4::{self, Calibration, Undo};
use imucal::simulate;
use messages::CliMessage;

use args::{
    AttitudeArgs, Cli, Command, FitArgs, FitSensor, ModelArg, SensorArg, SimulateArgs, UlogArgs, UndoArg,
};
use imucal::io::ulog::{Sensor, TopicChoice};

/// A failure to report: the message in both languages.
#[derive(Debug)]
pub(crate) struct Failure(pub(crate) Note);

impl<E: Bilingual> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure(Note::of(&e))
    }
}

pub(crate) fn io_failure(path: &Path, e: std::io::Error, writing: bool) -> Failure {
    let (path, error) = (path.display().to_string(), e.to_string());
    Failure::from(if writing { CliMessage::Write { path, error } } else { CliMessage::Read { path, error } })
}

pub(crate) fn read(path: &Path) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| io_failure(path, e, false))
}

pub(crate) fn write(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    std::fs::write(path, bytes).map_err(|e| io_failure(path, e, true))
}

pub(crate) fn chinese() -> bool {
    ["LC_ALL", "LC_MESSAGES", "LANG"]
        .iter()
        .find_map(|k| std::env::var(k).ok().filter(|v| !v.is_empty()))
        .is_some_and(|v| v.to_ascii_lowercase().starts_with("zh"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(note)) => {
            eprintln!("calib: {}", hint::text(&note));
            ExitCode::from(1)
        }
    }
}

pub(crate) fn json(value: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).map_err(json_failure)?;
    outln!("{text}");
    Ok(())
}

pub(crate) fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Info { file, json: as_json, all, fields, points_fields, ulog } => {
            info(&file, as_json, all, fields, points_fields, &ulog)
        }
        Command::Fit { sensor } => fit(sensor),
        Command::Attitude(args) => attitude(args),
        Command::CompareG { fit, attitude, course_sign } => compare_g(&fit, attitude.as_deref(), course_sign),
        Command::Simulate(args) => simulate(&args),
        Command::Exercise { command } => exercise::run(command),
        Command::Params { recording } => params(&recording),
        Command::Allan(args) => imu::allan(&args),
        Command::Field { location, date, json: as_json } => field(location, date, as_json),
        Command::Capture { sensor, recording, out, json: as_json } => {
            capture(sensor, &recording, &out, as_json)
        }
    }
}

/// `calib field`: the World Magnetic Model's field at a place and date.
fn field(
    [lat, lon, height]: [f64; 3],
    (year, month, day): (u16, u8, u8),
    as_json: bool,
) -> Result<(), Failure> {
    let place =
        imucal::inflight::Place { latitude_deg: lat, longitude_deg: lon, height_m: height, year, month, day };
    let f = imucal::inflight::earth_field(&place).map_err(|e| Failure(Note::of(&e)))?;
    if as_json {
        return json(&f);
    }
    let [n, e, d] = f.ned_gauss;
    outln!("WMM at {lat}°, {lon}°, {height} m on {year}-{month:02}-{day:02}:");
    outln!("  north {n:.5} gauss, east {e:.5} gauss, down {d:.5} gauss");
    outln!(
        "  intensity {:.5} ± {:.5} gauss (1σ, NOAA's error model)",
        f.intensity_gauss,
        f.intensity_sigma_gauss
    );
    outln!("  declination {:.2}°, inclination {:.2}°", f.declination_deg, f.inclination_deg);
    Ok(())
}

/// Says the reader's warnings on stderr.
fn print_warnings(notes: &[Note]) {
    for note in notes {
        eprintln!("calib: {}", hint::text(note));
    }
}

fn bias_sign(course_sign: bool) -> BiasSign {
    if course_sign {
        BiasSign::CourseScript
    } else {
        BiasSign::Fit
    }
}

fn attitude(args: AttitudeArgs) -> Result<(), Failure> {
    let loaded = input::load(&read(&args.file)?)?;
    let (kind, params) = match (args.scale, args.bias, args.parameters) {
        (Some(k), Some(b), _) => (ModelKind::Diag, [k, b].concat()),
        (_, _, Some(p)) => (model_kind(args.model), p),
        // clap requires one of the two forms.
        _ => (ModelKind::Diag, ErrorModel::identity_params(ModelKind::Diag)),
    };
    let model = ErrorModel::new(kind, params)?;
    let series = experiment::attitude(&loaded.samples, &model, bias_sign(args.course_sign), None)?;
    report::attitude(&series, args.csv);
    Ok(())
}

fn simulate(args: &SimulateArgs) -> Result<(), Failure> {
    if args.board_option() && !args.board_serve {
        // clap's `requires` counts a flag's default `false` as given; say it here.
        use clap::CommandFactory;
        Cli::command()
            .error(
                clap::error::ErrorKind::MissingRequiredArgument,
                "--speed, --lose, --reorder, --repeat, --silent, --pull-after-sets and --params-out need --board-serve",
            )
            .exit();
    }
    if matches!(args.sensor, SensorArg::Gyro | SensorArg::Flight)
        && (args.board_serve || args.tlog || args.serial)
    {
        use clap::CommandFactory;
        let flag = if args.board_serve { "--board-serve" } else { "--tlog and --serial" };
        let message = if matches!(args.sensor, SensorArg::Flight) {
            format!("{flag}: a simulated flight is a ULog only")
        } else {
            "--board-serve simulates an acc or mag session, not gyro".to_string()
        };
        if matches!(args.sensor, SensorArg::Flight) || args.board_serve {
            Cli::command().error(clap::error::ErrorKind::ArgumentConflict, message).exit();
        }
    }
    if args.board_serve {
        serve_board(args)
    } else {
        write_session(args)
    }
}

/// `simulate --board-serve`: the simulated board, on stdin and stdout.
fn serve_board(args: &SimulateArgs) -> Result<(), Failure> {
    let options = simulate::BoardOptions {
        lose: args.lose.unwrap_or(0.0),
        reorder: args.reorder,
        repeat: args.repeat.unwrap_or(0.0),
        silent: args.silent,
        pull_after_sets: args.pull_after_sets,
    };
    let board = simulate::SimBoard::new(args.seed, matches!(args.sensor, SensorArg::Mag), options)?;
    write_truth(args.truth.as_deref(), board.truth())?;
    serve::board(board, args.speed.unwrap_or(1.0), args.params_out.as_deref())
}

/// `simulate --out`: the logger's .bin, or the session as a .tlog (`--tlog`) or as serial
/// bytes (`--serial`); `gyro`: the whole IMU's session as a table, a .tlog or serial bytes.
fn write_session(args: &SimulateArgs) -> Result<(), Failure> {
    let Some(out) = &args.out else { unreachable!("clap requires --out without --board-serve") };
    if matches!(args.sensor, SensorArg::Gyro) {
        return write_imu_session(args, out);
    }
    if matches!(args.sensor, SensorArg::Flight) {
        let (bytes, truth) = simulate::simulate_flight(args.seed);
        write(out, &bytes)?;
        if let Some(path) = &args.truth {
            let text = serde_json::to_string_pretty(&truth).map_err(json_failure)?;
            write(path, text.as_bytes())?;
        }
        eprintln!("wrote {} ({} bytes)", out.display(), bytes.len());
        return Ok(());
    }
    let (seed, mag) = (args.seed, matches!(args.sensor, SensorArg::Mag));
    let (bytes, known) = if args.tlog {
        simulate::session_tlog(seed, mag)?
    } else if args.serial {
        let (recording, known) = simulate::session_tlog(seed, mag)?;
        (imucal::io::tlog::serial_bytes(&imucal::io::tlog::decode(&recording)), known)
    } else {
        let sample = experiment::sample(mag, seed)?;
        (sample.bytes, sample.truth)
    };
    write(out, &bytes)?;
    write_truth(args.truth.as_deref(), &known)?;
    eprintln!("wrote {} ({} bytes)", out.display(), bytes.len());
    Ok(())
}

/// `simulate gyro --out`: [`experiment::imu_sample`]'s table, or its session as a .tlog or
/// serial bytes; `--truth` is the session's truth.
fn write_imu_session(args: &SimulateArgs, out: &Path) -> Result<(), Failure> {
    let sample = experiment::imu_sample(args.seed);
    let bytes = if args.tlog || args.serial {
        let (recording, _) = simulate::imu_session_tlog(args.seed);
        if args.tlog {
            recording
        } else {
            imucal::io::tlog::serial_bytes(&imucal::io::tlog::decode(&recording))
        }
    } else {
        sample.bytes
    };
    write(out, &bytes)?;
    if let Some(path) = &args.truth {
        write(path, serde_json::to_string_pretty(&sample.truth).unwrap_or_default().as_bytes())?;
    }
    eprintln!("wrote {} ({} bytes)", out.display(), bytes.len());
    Ok(())
}

/// `--truth`: the simulation's truth as JSON.
fn write_truth(path: Option<&Path>, truth: &simulate::Truth) -> Result<(), Failure> {
    match path {
        Some(path) => write(path, serde_json::to_string_pretty(truth).unwrap_or_default().as_bytes()),
        None => Ok(()),
    }
}

fn params(recording: &Path) -> Result<(), Failure> {
    let bytes = read(recording)?;
    let read = imucal::io::tlog::decode(&bytes);
    let found = imucal::capture::recording_params(&read).ok_or_else(|| {
        Failure::from(imucal::capture::BoardParamsError::NoParamValues { frames: read.stats.good_frames })
    })?;
    print_warnings(&found.warnings);
    out!("{}", imucal::io::params::write(&found.params));
    Ok(())
}

fn capture(sensor: SensorArg, recording: &Path, out: &Path, as_json: bool) -> Result<(), Failure> {
    let sensor = match sensor {
        SensorArg::Acc => imucal::capture::Sensor::Acc,
        SensorArg::Mag => imucal::capture::Sensor::Mag,
        SensorArg::Gyro => imucal::capture::Sensor::Gyro,
        SensorArg::Flight => {
            use clap::CommandFactory;
            let message = "capture takes acc, mag or gyro: a flight is simulated, not captured";
            Cli::command().error(clap::error::ErrorKind::InvalidValue, message).exit()
        }
    };
    let summary = experiment::capture_session(&read(recording)?, sensor)?;
    write(out, &experiment::capture_bytes(&summary)?)?;
    if as_json {
        json(&summary)
    } else {
        report::capture(&summary, out);
        Ok(())
    }
}

/// A ULog's topic choice: the sensor, and `--topic`/`--instance` (the topic's own sensor
/// when it names one).
fn topic_choice(ulog: &UlogArgs, mag: bool) -> TopicChoice {
    let topic_sensor = ulog
        .topic
        .as_deref()
        .and_then(|t| imucal::io::ulog::TOPICS.iter().find(|k| k.name == t))
        .map(|k| k.sensor);
    TopicChoice {
        sensor: topic_sensor.unwrap_or(if mag { Sensor::Mag } else { Sensor::Acc }),
        topic: ulog.topic.clone(),
        instance: ulog.instance,
    }
}

/// Loads a log; a ULog's topic as `ulog` says, for the magnetometer when `mag`.
fn load(path: &Path, ulog: &UlogArgs, mag: bool) -> Result<input::Loaded, Failure> {
    Ok(input::load_with(&read(path)?, &topic_choice(ulog, mag))?)
}

fn info(
    file: &Path,
    as_json: bool,
    all: bool,
    fields: Option<usize>,
    points_fields: Option<usize>,
    ulog: &UlogArgs,
) -> Result<(), Failure> {
    let bytes = read(file)?;
    let mut loaded = input::load_with(&bytes, &topic_choice(ulog, false));
    // A ULog with a magnetometer and no accelerometer topic is described by its magnetometer.
    if ulog.topic.is_none()
        && matches!(loaded, Err(input::LoadError::Ulog(imucal::io::ulog::UlogError::TopicMissing { .. })))
    {
        loaded = input::load_with(&bytes, &topic_choice(ulog, true)).or(loaded);
    }
    match loaded {
        Ok(loaded) => {
            let inspection = if fields.is_some() || points_fields.is_some() {
                experiment::inspect_with(&loaded, fields, points_fields)?
            } else {
                experiment::inspect_loaded(&loaded)
            };
            if as_json {
                json(&inspection)
            } else {
                report::inspection(file, &inspection, all.then_some(&loaded.samples));
                Ok(())
            }
        }
        // Not a log: perhaps a MAVLink recording.
        Err(e @ input::LoadError::Unrecognised { .. }) => {
            let recording = experiment::read_recording(&bytes);
            if recording.stats.good_frames == 0 {
                return Err(e.into());
            }
            if as_json {
                json(&recording)
            } else {
                report::recording(file, &recording);
                Ok(())
            }
        }
        Err(e) => Err(e.into()),
    }
}

/// The calibration to undo: a `.params` file's CAL_* with `--cal-off`/`--cal-scale`/`--cal-odiag` over it.
fn calibration(args: &FitArgs, mag: bool, odiag: Option<[f64; 3]>) -> Result<Calibration, Failure> {
    let mut cal = BTreeMap::new();
    if let Some(path) = &args.params {
        let found = imucal::capture::read_param_file(&read(path)?)?;
        print_warnings(&found.warnings);
        cal.extend(found.params.0.into_iter().map(|(name, p)| (name, p.value)));
    }
    // PX4's names in their order: X, Y, Z of OFF, then SCALE, then (magnetometer) ODIAG.
    let names: Vec<String> =
        if mag { px4::mag_param_names(0).to_vec() } else { px4::acc_param_names(0).to_vec() };
    let mut put = |group: usize, values: Option<[f64; 3]>, default: f64| {
        let triple = &names[3 * group..3 * group + 3];
        if values.is_some() || !triple.iter().any(|name| cal.contains_key(name)) {
            for (name, value) in triple.iter().zip(values.unwrap_or([default; 3])) {
                cal.insert(name.clone(), value);
            }
        }
    };
    if args.cal_off.is_some() || args.cal_scale.is_some() || odiag.is_some() {
        put(0, args.cal_off, 0.0);
        put(1, args.cal_scale, 1.0);
        if mag {
            put(2, odiag, 0.0);
        }
    }
    Ok(Calibration::from_params(&cal)?)
}

fn request(args: &FitArgs, g: f64, cal: Calibration) -> Request {
    Request {
        g,
        cal,
        undo: match args.undo {
            UndoArg::Course => Undo::Course,
            UndoArg::Px4 => Undo::Px4,
        },
        model: model_kind(args.model),
        start: if args.closed_form { Start::ClosedForm } else { Start::Given },
        init: args.init.clone(),
        max_iterations: args.max_iterations,
        points: if args.points { PointSource::AsIs } else { PointSource::Auto },
        fields: args.fields,
        points_fields: args.points_fields,
        rate_hz: args.rate,
        detector: DetectorOptions { max_points: args.max_points, ..DetectorOptions::default() },
        // Figures and the CSV need every point; the JSON holds per-point arrays up to its limit.
        per_point_max: if args.plot.is_some() || args.per_point.is_some() {
            None
        } else {
            Some(report::JSON_POINTS_MAX)
        },
        ..Request::default()
    }
}

fn model_kind(model: ModelArg) -> ModelKind {
    match model {
        ModelArg::Diag => ModelKind::Diag,
        ModelArg::Seed => ModelKind::Seed,
        ModelArg::Sym => ModelKind::Sym,
        ModelArg::Tri => ModelKind::Tri,
    }
}

pub(crate) fn json_failure(e: serde_json::Error) -> Failure {
    Failure::from(CliMessage::Json { error: e.to_string() })
}

fn compare_g(args: &FitArgs, attitude: Option<&Path>, course_sign: bool) -> Result<(), Failure> {
    let loaded = load(&args.file, &args.ulog, false)?;
    let req = request(args, 9.8, calibration(args, false, None)?);
    let mut comparison = experiment::compare_g_file(&loaded, &req)?;
    let sign = bias_sign(course_sign);
    if let Some(path) = attitude {
        let recording = input::load(&read(path)?)?;
        // The figure's points: at most 4000 records, each with its record number.
        comparison.attitude =
            Some(experiment::compare_attitude(&comparison, &recording.samples, sign, Some(4000))?);
    }
    if args.json {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        report::write_compare_json(&mut out, comparison)
            .and_then(|()| out.flush().map_err(serde_json::Error::io))
            .map_err(json_failure)
    } else {
        report::compare(&args.file, &comparison, attitude);
        Ok(())
    }
}

fn fit(sensor: FitSensor) -> Result<(), Failure> {
    let no_progress = &mut |_: &imucal::fit::lm::Iteration| ControlFlow::Continue(());
    let (args, outcome, mag, loaded) = match sensor {
        FitSensor::Gyro(args) => return imu::fit_gyro(&args),
        FitSensor::Flight(args) => return flight::fit_flight(&args),
        FitSensor::Acc { fit, g } => {
            let loaded = load(&fit.file, &fit.ulog, false)?;
            let req = request(&fit, g, calibration(&fit, false, None)?);
            let outcome = experiment::calibrate_acc_file(&loaded, &req, no_progress)?;
            (fit, outcome, false, loaded)
        }
        FitSensor::Mag { fit, cal_odiag } => {
            let loaded = load(&fit.file, &fit.ulog, true)?;
            let req = request(&fit, 1.0, calibration(&fit, true, cal_odiag)?);
            let outcome = experiment::calibrate_mag_file(&loaded, &req, no_progress)?;
            (fit, outcome, true, loaded)
        }
    };
    if let Some(dir) = &args.plot {
        plot::write(dir, &outcome, &loaded.samples, mag, chinese())?;
    }
    if let Some(path) = &args.per_point {
        write(path, outcome.per_point_csv().as_bytes())?;
    }
    if let Some(path) = &args.ardupilot {
        match (&outcome.px4_unwritable, outcome.px4_params.is_empty()) {
            (Some(why), true) => {
                eprintln!("calib: nothing written to {}: {}", path.display(), hint::text(why))
            }
            _ => {
                let params = imucal::ardupilot::from_px4(&outcome.px4_params);
                write(path, imucal::ardupilot::param_file(&params).as_bytes())?;
            }
        }
    }
    if args.json {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        report::write_fit_json(&mut out, outcome)
            .and_then(|()| out.flush().map_err(serde_json::Error::io))
            .map_err(json_failure)
    } else {
        report::fit(&args.file, &outcome, mag);
        Ok(())
    }
}
