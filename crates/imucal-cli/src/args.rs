//! The command line of `calib`: a stable contract, since teachers script it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Calibrate a Pixhawk's accelerometer and magnetometer from the course's logs.
#[derive(Debug, Parser)]
#[command(name = "calib", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Describe a file: format, fields, type, records, timestamps, feature points, warnings.
    Info {
        file: PathBuf,
        /// One JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Print every record and every logged point, not only the first and the last.
        #[arg(long)]
        all: bool,
        /// The fields of the sensor, e.g. 1-3 (default: from the fields' roles).
        #[arg(long, value_parser = field_group)]
        fields: Option<usize>,
        /// The fields of the logged feature points, e.g. 4-6 (default: from the roles).
        #[arg(long, value_parser = field_group)]
        points_fields: Option<usize>,
        #[command(flatten)]
        ulog: UlogArgs,
    },
    /// Fit the error model h = T K (x + b) to a log.
    Fit {
        #[command(subcommand)]
        sensor: FitSensor,
    },
    /// Pitch and roll of every sample under a calibration: the diagonal K (x + b) from
    /// --scale and --bias, or a fitted model's parameters (--model with --parameters, in the
    /// order of `fit --json`'s param_names).
    Attitude(AttitudeArgs),
    /// The analysis experiment: the accelerometer's points fitted to g = 9.8 and to g = 1,
    /// K(9.8)/K(1) (9.8 in theory) and b(9.8) − b(1) (0); with --attitude, both fits applied
    /// to an attitude recording and the largest pitch and roll differences in degrees.
    CompareG {
        #[command(flatten)]
        fit: FitArgs,
        /// An attitude recording (e.g. accdata.mat) to apply both fits to.
        #[arg(long)]
        attitude: Option<PathBuf>,
        /// Apply the bias to the attitude recording as the course's script does, M (x − b).
        #[arg(long)]
        course_sign: bool,
    },
    /// Write a synthetic Pixhawk log with known truth, in the course logger's layout.
    Simulate(SimulateArgs),
    /// Print the board's parameters in a MAVLink recording (.tlog or raw bytes: its
    /// PARAM_VALUE messages) as a QGroundControl .params file.
    Params { recording: PathBuf },
    /// Exercises for a course website: the built-in ones, each student's data, a class's
    /// answers checked (EXERCISE is a built-in id or the path of an exercise's JSON file).
    Exercise {
        #[command(subcommand)]
        command: ExerciseCommand,
    },
    /// The noise of a still recording: each axis's overlapping Allan deviation and the white
    /// noise, bias instability and random walk fitted to it.
    Allan(AllanArgs),
    /// The Earth's field a magnetometer should read at a place and date (NOAA's World
    /// Magnetic Model): north, east and down components, intensity, declination, inclination.
    Field {
        /// WGS 84 latitude and longitude in degrees (north and east positive), and optionally
        /// the height above the ellipsoid in metres: LAT,LON[,HEIGHT].
        #[arg(long, value_parser = location, allow_hyphen_values = true)]
        location: [f64; 3],
        /// The UTC date, YYYY-MM-DD.
        #[arg(long, value_parser = date)]
        date: (u16, u8, u8),
        /// One JSON object instead of lines.
        #[arg(long)]
        json: bool,
    },
    /// Run the capture state machine over a MAVLink recording (.tlog or raw bytes); `gyro`
    /// writes the recorded session as the table `fit gyro` reads.
    Capture {
        sensor: SensorArg,
        recording: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Print a JSON summary.
        #[arg(long)]
        json: bool,
    },
}

/// `calib attitude`'s arguments.
#[derive(Debug, Args)]
pub struct AttitudeArgs {
    pub file: PathBuf,
    /// K, the diagonal scale: X,Y,Z.
    #[arg(long, value_parser = triple, allow_hyphen_values = true, required_unless_present = "parameters", requires = "bias")]
    pub scale: Option<[f64; 3]>,
    /// b, the bias: X,Y,Z.
    #[arg(long, value_parser = triple, allow_hyphen_values = true, requires = "scale")]
    pub bias: Option<[f64; 3]>,
    /// The fitted model's parameters, comma-separated (e.g. fit --json's params).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, conflicts_with_all = ["scale", "bias"])]
    pub parameters: Option<Vec<f64>>,
    /// The model the parameters belong to.
    #[arg(long, value_enum, default_value_t = ModelArg::Diag)]
    pub model: ModelArg,
    /// Apply the bias as the course's attitude script does, M (x − b).
    #[arg(long)]
    pub course_sign: bool,
    /// CSV (index,pitch_rad,roll_rad) instead of a table.
    #[arg(long)]
    pub csv: bool,
}

/// `calib simulate`'s arguments.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    pub sensor: SensorArg,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, required_unless_present = "board_serve")]
    pub out: Option<PathBuf>,
    /// Also write the truth as JSON here.
    #[arg(long)]
    pub truth: Option<PathBuf>,
    /// Write a MAVLink capture session (.tlog of HIGHRES_IMU at 250 Hz) instead of the
    /// logger's .bin: the input of `calib capture`.
    #[arg(long)]
    pub tlog: bool,
    /// The same session as the bytes a serial port carries (MAVLink frames back to back,
    /// no tlog stamps): what a stand-in serial port replays.
    #[arg(long, conflicts_with = "tlog")]
    pub serial: bool,
    /// Be the board instead: read a ground station's MAVLink bytes on stdin and write the
    /// board's on stdout (the session's HIGHRES_IMU with the board's current CAL_*
    /// applied, HEARTBEAT, AUTOPILOT_VERSION, the parameter protocol), on a clock that
    /// runs `--speed` times the wall clock from the start; ends when stdin closes or the
    /// cable is pulled (`--pull-after-sets`).
    #[arg(long, conflicts_with_all = ["tlog", "serial", "out"])]
    pub board_serve: bool,
    /// The board's clock against the wall clock (1).
    #[arg(long, requires = "board_serve")]
    pub speed: Option<f64>,
    /// Probability that a parameter reply (or a write's echo) is lost (0).
    #[arg(long, requires = "board_serve")]
    pub lose: Option<f64>,
    /// Parameter list replies in a shuffled order.
    #[arg(long, requires = "board_serve")]
    pub reorder: bool,
    /// Probability that a list reply is sent twice (0).
    #[arg(long, requires = "board_serve")]
    pub repeat: Option<f64>,
    /// Never answer parameter requests.
    #[arg(long, requires = "board_serve")]
    pub silent: bool,
    /// Pull the cable when this many PARAM_SETs have arrived (the last is stored, not echoed).
    #[arg(long, requires = "board_serve")]
    pub pull_after_sets: Option<usize>,
    /// Write the board's parameters here as a .params file, at the start and after every PARAM_SET.
    #[arg(long, requires = "board_serve")]
    pub params_out: Option<PathBuf>,
}

impl SimulateArgs {
    /// An option of `--board-serve` is given (clap's `requires` counts a flag's default
    /// `false` as given, so these are checked by hand).
    pub fn board_option(&self) -> bool {
        self.speed.is_some()
            || self.lose.is_some()
            || self.repeat.is_some()
            || self.reorder
            || self.silent
            || self.pull_after_sets.is_some()
            || self.params_out.is_some()
    }
}

#[derive(Debug, Subcommand)]
pub enum ExerciseCommand {
    /// The built-in exercises: id, experiment, title and the quantities asked.
    List,
    /// Read and check an exercise as the page does: its problem named by its field path
    /// (exit 1), or what it asks; and whether its text is the canonical layout (the one the
    /// page's exercise form downloads).
    Check {
        exercise: String,
        /// Print the exercise's canonical text instead (the bytes the page's form downloads).
        #[arg(long)]
        print: bool,
    },
    /// A student's recording: FILE.bin (the course logger's layout) and FILE.params (the
    /// board's CAL_*), or for gyro-basic FILE.csv (time, accelerometer, gyroscope; no
    /// .params), the same bytes the page downloads for that student.
    Data {
        exercise: String,
        #[arg(long)]
        student: String,
        #[arg(long)]
        out: PathBuf,
    },
    /// Check a class's answers: ANSWERS.csv has the header student,K_x,… (the quantities'
    /// names), or ANSWERS.json holds the results students downloaded; each student's
    /// verdict per quantity and score, with what the page says, then the class.
    Grade {
        exercise: String,
        answers: PathBuf,
        /// The class's report: {exercise, quantities, total, students: [{row, student, score,
        /// answers: [{quantity, value, expected, correct, cause, …}], copy}], histogram,
        /// mean, per_quantity, copies}.
        #[arg(long)]
        json: bool,
        /// The course file of an exercise whose data are a course file.
        #[arg(long)]
        data: Option<PathBuf>,
        /// Writes the class's report into DIR: index.html (the table, the figures as SVG,
        /// the copies; no script), scores.svg, mistakes.svg, moodle.csv, canvas.csv and
        /// report.json.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
    },
    /// Check a student's own recording for an exercise whose data are the student's
    /// recording: FILE.bin (the course logger's log) against the logger's rules and the
    /// experiment's needs, FILE.params for PX4's calibration; each rule's finding (measured,
    /// limit, verdict) and the file's SHA-256, as the page shows them.
    Recording {
        exercise: String,
        bin: PathBuf,
        params: Option<PathBuf>,
        /// The check: {sha256, bytes, records, findings: [{number, rule, name, passed,
        /// measured, bound, limit, unit, note}], passed, total, accepted, reason}.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SensorArg {
    Acc,
    Mag,
    /// The whole IMU: an initial still period, then turns between holds (the gyroscope
    /// mode; its capture is the table `fit gyro` reads; no logger .bin, no --board-serve).
    Gyro,
    /// `simulate` only: a two-minute flight as a PX4 ULog (.ulg) with a known compass
    /// (mounting, offsets, soft iron, interference), the input of `fit flight`.
    Flight,
}

#[derive(Debug, Subcommand)]
pub enum FitSensor {
    /// The accelerometer: static feature points, target ‖h‖ = g.
    Acc {
        #[command(flatten)]
        fit: FitArgs,
        /// The target norm g (m/s², or 1 for the analysis experiment).
        #[arg(long, default_value_t = 9.8)]
        g: f64,
    },
    /// The whole IMU from a recording of still poses and turns between them (imu_tk's
    /// procedure): the still intervals found, the accelerometer fitted on them, the
    /// gyroscope's T, K and b fitted to the turns.
    Gyro(GyroArgs),
    /// The compass from a flight log (PX4 .ulg, ArduPilot DataFlash .bin) against the World
    /// Magnetic Model: the attitude turns the Earth's field into the body frame at every
    /// sample; the mounting rotation is searched, the offsets, scale, soft iron and the
    /// current's interference fitted side by side. A log without attitude falls back to the
    /// norm fit, saying why.
    Flight(FlightArgs),
    /// The magnetometer: normalised by the mean norm, target ‖h‖ = 1.
    Mag {
        #[command(flatten)]
        fit: FitArgs,
        /// CAL_MAG0_XODIAG,YODIAG,ZODIAG.
        #[arg(long, value_parser = triple, allow_hyphen_values = true)]
        cal_odiag: Option<[f64; 3]>,
    },
}

/// `calib fit flight`'s arguments.
#[derive(Debug, Args)]
pub struct FlightArgs {
    pub file: PathBuf,
    /// Where the log was flown, when it has no GPS fix: LAT,LON[,HEIGHT] (degrees, metres).
    #[arg(long, value_parser = location, allow_hyphen_values = true, requires = "date")]
    pub location: Option<[f64; 3]>,
    /// The UTC date of the flight, YYYY-MM-DD (with --location).
    #[arg(long, value_parser = date, requires = "location")]
    pub date: Option<(u16, u8, u8)>,
    /// The magnetometer's instance; default: the first with data.
    #[arg(long)]
    pub instance: Option<u8>,
    /// Keep the configured mounting rotation even when the data say otherwise.
    #[arg(long)]
    pub keep_orientation: bool,
    /// Do not fit the current's (or throttle's) interference.
    #[arg(long)]
    pub no_interference: bool,
    /// One JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write each sample's expected and calibrated field (body frame, gauss) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub per_point: Option<PathBuf>,
    /// Also write ArduPilot's parameters for the proposed fit (NAME,VALUE).
    #[arg(long, value_name = "FILE.parm")]
    pub ardupilot: Option<PathBuf>,
    /// Also write the figures as SVG into this folder: field-error.svg, heading.svg,
    /// field-current.svg (with a current or throttle), coverage.svg.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// `calib fit gyro`'s arguments.
#[derive(Debug, Args)]
pub struct GyroArgs {
    /// The accelerometer's table (time and x, y, z), or one with the gyroscope in fields 4–6.
    pub acc: PathBuf,
    /// The gyroscope's table, one record at each of the accelerometer's times.
    pub gyro: Option<PathBuf>,
    /// The accelerometer's target norm g (m/s²).
    #[arg(long, default_value_t = 9.80665)]
    pub g: f64,
    /// The sample rate (Hz); default: from the timestamps.
    #[arg(long)]
    pub rate: Option<f64>,
    /// The first still period, whose variance scales the threshold (s).
    #[arg(long, default_value_t = 30.0)]
    pub initial: f64,
    /// Records in the variance window.
    #[arg(long, default_value_t = 101)]
    pub window: usize,
    /// Also fit a correction of the bias measured while still.
    #[arg(long)]
    pub fit_bias: bool,
    /// The accelerometer's model (tri: imu_tk's, with its misalignments).
    #[arg(long, value_enum, default_value_t = ModelArg::Tri)]
    pub model: ModelArg,
    /// One JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write the figures as SVG into this folder: series.svg (both sensors, the still
    /// intervals shaded), turns.svg (the angle left after each turn), and allan.svg (the
    /// gyroscope's Allan deviation over the initial still period, when it is long enough).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// `calib allan`'s arguments.
#[derive(Debug, Args)]
pub struct AllanArgs {
    /// A still recording: time and one vector (fields 1–3, or --fields), or the accelerometer
    /// (m/s², fields 1–3) and the gyroscope (rad/s, fields 4–6) of an IMU.
    pub file: PathBuf,
    /// The gyroscope's still recording (rad/s), when FILE holds the accelerometer alone.
    pub gyro: Option<PathBuf>,
    /// One vector only: the fields to read, e.g. 4-6.
    #[arg(long, value_parser = field_group, conflicts_with_all = ["gyro", "kalibr"])]
    pub fields: Option<usize>,
    /// The sample rate (Hz); default: from the timestamps.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Write Kalibr's imu.yaml here (both sensors).
    #[arg(long)]
    pub kalibr: Option<PathBuf>,
    /// The ROS topic named in imu.yaml.
    #[arg(long, default_value = "/imu0")]
    pub topic: String,
    /// One JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct FitArgs {
    pub file: PathBuf,
    /// PX4's CAL_*_XOFF,YOFF,ZOFF that the log was calibrated with.
    #[arg(long, value_parser = triple, allow_hyphen_values = true)]
    pub cal_off: Option<[f64; 3]>,
    /// PX4's CAL_*_XSCALE,YSCALE,ZSCALE.
    #[arg(long, value_parser = triple, allow_hyphen_values = true)]
    pub cal_scale: Option<[f64; 3]>,
    /// A QGroundControl .params file to read the CAL_* values from, or a MAVLink recording
    /// (.tlog or raw bytes) holding the board's PARAM_VALUE messages.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// How to undo PX4's calibration: the course scripts' (x + OFF) ./ SCALE, or PX4's exact inverse.
    #[arg(long, value_enum, default_value_t = UndoArg::Course)]
    pub undo: UndoArg,
    /// diag (T = I), seed (small-angle T), sym (PX4's symmetric matrix), tri (imu_tk's triangular T).
    #[arg(long, value_enum, default_value_t = ModelArg::Diag)]
    pub model: ModelArg,
    /// Initial parameters, comma-separated, in the model's order.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub init: Option<Vec<f64>>,
    /// Start LM from the closed-form ellipsoid fit instead of the identity.
    #[arg(long)]
    pub closed_form: bool,
    /// The input already is a set of points (like AccRaw.mat): fit it as it is.
    #[arg(long)]
    pub points: bool,
    /// Iteration limit.
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// Sample rate of the log for detecting still periods (Hz); default: from the
    /// timestamps, else 250.
    #[arg(long)]
    pub rate: Option<f64>,
    /// The fields to fit, e.g. 1-3 (default: from the fields' roles).
    #[arg(long, value_parser = field_group)]
    pub fields: Option<usize>,
    /// The fields of the logged feature points, e.g. 4-6 (default: from the roles).
    #[arg(long, value_parser = field_group)]
    pub points_fields: Option<usize>,
    #[command(flatten)]
    pub ulog: UlogArgs,
    /// Stop detection after this many feature points.
    #[arg(long, default_value_t = 10)]
    pub max_points: usize,
    /// One JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write the figures as SVG into this folder: residuals.svg, index.svg, and
    /// sphere.svg (magnetometer), series.svg (a log with a series).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Also write every fitted point as CSV: record index, x, y, z, its norm and its
    /// residuals (`--json` holds them only up to 10,000 points).
    #[arg(long, value_name = "FILE.csv")]
    pub per_point: Option<PathBuf>,
    /// Also write ArduPilot's parameters for the fit as a Mission Planner / MAVProxy
    /// parameter file (NAME,VALUE): INS_ACCOFFS_*/INS_ACCSCAL_* (m/s², OFFS = PX4's OFF), or
    /// COMPASS_OFS_* (milligauss, the opposite sign of PX4's OFF), COMPASS_DIA_*, COMPASS_ODI_*.
    #[arg(long, value_name = "FILE.parm")]
    pub ardupilot: Option<PathBuf>,
}

/// Which topic of a PX4 ULog (.ulg) to read; other formats ignore these.
#[derive(Debug, Clone, Default, Args)]
pub struct UlogArgs {
    /// The ULog topic: sensor_accel or sensor_combined (accelerometer), sensor_mag or
    /// vehicle_magnetometer (magnetometer). Default: the raw topic when logged at 5 Hz or
    /// more, else the calibrated one (its CAL_* are read from the log and undone).
    #[arg(long)]
    pub topic: Option<String>,
    /// The topic's instance (multi_id); default: the first with data.
    #[arg(long)]
    pub instance: Option<u8>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum UndoArg {
    Course,
    Px4,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    Diag,
    Seed,
    Sym,
    Tri,
}

/// `X,Y,Z` as three finite numbers.
fn triple(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("expected three comma-separated numbers X,Y,Z, got {s:?}"));
    };
    let num = |p: &str| -> Result<f64, String> {
        p.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("{p:?} is not a finite number"))
    };
    Ok([num(x)?, num(y)?, num(z)?])
}

/// `LAT,LON` or `LAT,LON,HEIGHT` (height 0 when absent).
fn location(s: &str) -> Result<[f64; 3], String> {
    match s.split(',').count() {
        2 => triple(&format!("{s},0")),
        3 => triple(s),
        _ => Err(format!("expected LAT,LON or LAT,LON,HEIGHT, got {s:?}")),
    }
}

/// `YYYY-MM-DD`, checked as a calendar date by the model.
fn date(s: &str) -> Result<(u16, u8, u8), String> {
    let parts: Vec<&str> = s.trim().split('-').collect();
    let bad = || format!("expected a date YYYY-MM-DD, got {s:?}");
    let [y, m, d] = parts.as_slice() else { return Err(bad()) };
    Ok((y.parse().map_err(|_| bad())?, m.parse().map_err(|_| bad())?, d.parse().map_err(|_| bad())?))
}

/// `A-B` (1-based, three fields: `1-3`, `4-6`) or just `A`, as the 0-based first field.
fn field_group(s: &str) -> Result<usize, String> {
    let parts: Vec<&str> = s.split(['-', '–']).map(str::trim).collect();
    let num = |p: &str| {
        p.parse::<usize>()
            .ok()
            .filter(|&v| v >= 1)
            .ok_or_else(|| format!("{p:?} is not a field number (1, 2, …)"))
    };
    match parts.as_slice() {
        [a] => Ok(num(a)? - 1),
        [a, b] => {
            let (a, b) = (num(a)?, num(b)?);
            if b != a + 2 {
                return Err(format!("{s:?} is not three fields: give a group like 1-3 or 4-6"));
            }
            Ok(a - 1)
        }
        _ => Err(format!("expected a group of three fields like 1-3, got {s:?}")),
    }
}
