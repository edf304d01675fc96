//! Each student's own data ([`student_data`]): a board drawn from the student's seed
//! ([`student_seed`]), recorded by the simulator, written as the course's `.bin` with the
//! CAL_* the board applied beside it as a QGroundControl `.params` file (the whole IMU: a
//! still-and-turn session of raw readings as a `.csv` table, no CAL_*); or a course file
//! every student loads ([`course_data`]).

use serde::Serialize;
use ts_rs::TS;

use crate::exercise::spec::{DataSource, Exercise, ExerciseError, Experiment};
use crate::experiment::ExperimentError;
use crate::fit::gyro::{GyroError, GyroModel};
use crate::io::{input, mwlog, params};
use crate::px4::{AccCal, MagCal};
use crate::samples::Samples;
use crate::simulate::{self, board_params, ImuSimTruth, Px4Cal, Rng, Truth};

crate::messages! {
    /// Why a student's data cannot be made, or their answers not checked.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ExerciseRunError about Exercise impl Error {
        Exercise(ExerciseError),
        Experiment(ExperimentError),
        Gyro(GyroError),
        Load(input::LoadError),
        NoStudent => "exercise.no_student",
            en: "the student id is empty: give the id the course site knows the student by",
            zh: "学号为空：请填写课程网站上学生的编号";
        CourseFileNeeded { file: String } => "exercise.course_file_needed",
            en: "this exercise uses the course file {file}, which is not shipped with the lab: load it (the course's data folder) and try again",
            zh: "本练习使用课程文件 {file}，实验页面不附带该文件：请载入它（课程的数据文件夹）后重试";
        Log(mwlog::MwlogError),
        Params(params::ParamsError),
        RecordingNeeded => "exercise.recording_needed",
            en: "this exercise grades your own recording: load the .bin the course logger wrote, and the board's .params beside it",
            zh: "本练习评判你自己的记录：请载入课程记录器写下的 .bin 文件，以及飞控的 .params 文件";
        NotLoggerFile { found: String } => "exercise.not_logger_file",
            en: "this is not the course logger's .bin (it starts with {found}): the exercise grades the MWLOGV01 log the logger wrote on the board's SD card; load that file",
            zh: "这不是课程记录器的 .bin 文件（开头为 {found}）：本练习评判记录器在飞控 SD 卡上写下的 MWLOGV01 日志；请载入该文件";
        TruncatedRecording { offset: usize, bytes: usize, record_len: usize } => "exercise.truncated_recording",
            en: "the recording ends inside a record (at byte {offset}, {bytes} of its {record_len} bytes): the file was cut short while copying or uploading; load the whole file as the logger wrote it",
            zh: "记录在某条记录中途结束（第 {offset} 字节处，只有 {bytes}/{record_len} 字节）：文件在复制或上传时被截断；请载入记录器写下的完整文件";
        RecordOutOfRange { record: usize, records: usize } => "exercise.record_out_of_range",
            en: "the exercise asks for record {record}, but the recording has {records} records: correct the exercise's \"record\"",
            zh: "练习要求第 {record} 条记录，但数据只有 {records} 条记录：请修改练习文件中的 \"record\"";
    }
}

/// A student's recording and what goes with it.
#[derive(Debug, Clone, Serialize, TS)]
pub struct StudentData {
    pub exercise: String,
    /// The student id as used (surrounding white space removed).
    pub student: String,
    /// [`student_seed`] (simulated data; 0 for a course file); in JSON 16 hexadecimal
    /// digits (a JavaScript number cannot hold 64 bits).
    #[serde(with = "hex")]
    #[ts(type = "string")]
    pub seed: u64,
    /// The `.bin` (the course logger's MWLOGV01, float32), the whole IMU's `.csv` table, or
    /// the course file as loaded.
    #[serde(skip)]
    pub bin: Vec<u8>,
    /// The recording's file extension: `"bin"`, or `"csv"` (the whole IMU).
    pub extension: &'static str,
    /// The QGroundControl `.params` file of the board (its CAL_* and IDs); empty for the
    /// whole IMU, whose session is raw.
    pub params: String,
    /// The CAL_* of the experiment's sensor the board applied (what the tab's fields take).
    pub cal: Vec<(String, f64)>,
    /// The simulated board's truth (none for a course file or the whole IMU).
    pub truth: Option<Truth>,
    /// The whole IMU's simulated truth (`gyro-basic`).
    pub imu_truth: Option<ImuSimTruth>,
    /// The recording, read.
    #[serde(skip)]
    pub samples: Samples,
}

mod hex {
    pub fn serialize<S: serde::Serializer>(seed: &u64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{seed:016x}"))
    }
}

/// The student's seed: FNV-1a (64-bit; offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3) of the UTF-8 bytes of `exercise id`, a line feed, and the student id
/// without surrounding white space. It seeds the one [`Rng`] (SplitMix64) that draws the
/// board and then the simulator's seed, so an id gives the same bytes on every machine.
pub fn student_seed(exercise: &str, student: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in exercise.as_bytes().iter().chain(b"\n").chain(student.trim().as_bytes()) {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// `lo..hi` in magnitude with a random sign.
fn signed(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    let m = lo + (hi - lo) * rng.uniform();
    if rng.next_u64() & 1 == 0 {
        m
    } else {
        -m
    }
}

fn within(rng: &mut Rng, half: f64) -> f64 {
    half * (2.0 * rng.uniform() - 1.0)
}

/// Rounded to 4 decimals, as a CAL_* value in a `.params` file reads.
fn cal_value(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// A board like a real Pixhawk's (the ranges are in the module docs of [`crate::exercise`]),
/// with the CAL_* of an earlier calibration applied: close to the truth, not equal to it.
fn draw_truth(rng: &mut Rng, mag: bool) -> Truth {
    let scale: [f64; 3] =
        std::array::from_fn(|_| 1.0 + if mag { signed(rng, 0.01, 0.05) } else { signed(rng, 0.01, 0.04) });
    if mag {
        let field = 0.45 + 0.1 * rng.uniform();
        let bias: [f64; 3] = std::array::from_fn(|_| signed(rng, 0.03, 0.15));
        let off = bias.map(|b| cal_value(-b + within(rng, 0.02)));
        Truth {
            scale,
            bias,
            transform: None,
            cal: Px4Cal::Mag(MagCal { off, ..MagCal::default() }),
            magnitude: field,
            noise: 0.002,
        }
    } else {
        let bias: [f64; 3] = std::array::from_fn(|_| signed(rng, 0.05, 0.35));
        let off = bias.map(|b| cal_value(-b + within(rng, 0.03)));
        let cal_scale = scale.map(|k| cal_value(k + within(rng, 0.003)));
        Truth {
            scale,
            bias,
            transform: None,
            cal: Px4Cal::Acc(AccCal { off, scale: cal_scale }),
            magnitude: 9.8,
            noise: 0.02,
        }
    }
}

/// A whole IMU (the ranges are in the module docs of [`crate::exercise`]): the
/// accelerometer's `tri` model and the gyroscope's full `T K (x + b)`.
fn draw_imu_truth(rng: &mut Rng) -> ImuSimTruth {
    let acc_scale: [f64; 3] = std::array::from_fn(|_| 1.0 + signed(rng, 0.01, 0.04));
    let acc_bias: [f64; 3] = std::array::from_fn(|_| signed(rng, 0.05, 0.35));
    let acc_misalignment: [f64; 3] = std::array::from_fn(|_| within(rng, 0.01));
    let scale: [f64; 3] = std::array::from_fn(|_| 1.0 + signed(rng, 0.005, 0.03));
    let bias: [f64; 3] = std::array::from_fn(|_| signed(rng, 0.005, 0.03));
    let mut transform = [[1.0; 3]; 3];
    for (r, row) in transform.iter_mut().enumerate() {
        for (c, t) in row.iter_mut().enumerate() {
            if r != c {
                *t = within(rng, 0.015);
            }
        }
    }
    ImuSimTruth { acc_scale, acc_bias, acc_misalignment, gyro: GyroModel { transform, scale, bias } }
}

/// The whole IMU's data: the session of [`draw_imu_truth`]'s truth, as a table.
fn imu_data(
    exercise: &Exercise,
    student: &str,
    seed: u64,
    rng: &mut Rng,
) -> Result<StudentData, ExerciseRunError> {
    let truth = draw_imu_truth(rng);
    let session =
        simulate::simulate_imu(rng.next_u64(), &simulate::ImuSimOptions { truth, ..Default::default() });
    let bin = simulate::imu_table(&session);
    Ok(StudentData {
        exercise: exercise.id.clone(),
        student: student.to_string(),
        seed,
        extension: "csv",
        params: String::new(),
        cal: Vec::new(),
        truth: None,
        imu_truth: Some(truth),
        samples: input::load(&bin)?.samples,
        bin,
    })
}

/// The board's parameters as a QGroundControl `.params` file.
fn params_text(truth: &Truth) -> String {
    let mut set = params::ParamSet::new();
    for (name, value, t) in board_params(truth) {
        set.insert_typed(&name, value, t.code());
    }
    params::write(&set)
}

/// The student's own recording for a simulated exercise: the board drawn from
/// [`student_seed`], the course's 10 poses (accelerometer) or six faces (magnetometer),
/// PX4's CAL_* applied, noise; the `.bin` and `.params`. The whole IMU: a still-and-turn
/// session ([`simulate::simulate_imu`]) of raw readings, the `.csv` tab 5 reads. A course-file exercise is
/// [`ExerciseRunError::CourseFileNeeded`], one on the student's own recording
/// [`ExerciseRunError::RecordingNeeded`] ([`super::recording_data`]).
pub fn student_data(exercise: &Exercise, student: &str) -> Result<StudentData, ExerciseRunError> {
    simulated_data(exercise, student, true)
}

/// [`student_data`] as grading reads it, without writing the `.bin` (`bin` is empty), which
/// only a download needs. An accelerometer's `samples` come from
/// [`simulate::simulate_acc_to_grade`]: the same feature points and the same records the
/// quantities name, bit for bit, so every answer is the same; the readings between them
/// are logged without their noise. The whole IMU's samples are read from its `.csv`, so
/// that one is still written.
pub fn student_data_to_grade(exercise: &Exercise, student: &str) -> Result<StudentData, ExerciseRunError> {
    simulated_data(exercise, student, false)
}

fn simulated_data(exercise: &Exercise, student: &str, file: bool) -> Result<StudentData, ExerciseRunError> {
    let student = student.trim();
    if student.is_empty() {
        return Err(ExerciseRunError::NoStudent);
    }
    match &exercise.data {
        DataSource::Course { file, .. } => {
            return Err(ExerciseRunError::CourseFileNeeded { file: file.clone() })
        }
        DataSource::Recording => return Err(ExerciseRunError::RecordingNeeded),
        DataSource::Simulator => {}
    }
    let seed = student_seed(&exercise.id, student);
    let mut rng = Rng::new(seed);
    if exercise.experiment == Experiment::GyroBasic {
        return imu_data(exercise, student, seed, &mut rng);
    }
    let mag = exercise.experiment.is_mag();
    let truth = draw_truth(&mut rng, mag);
    let sim_seed = rng.next_u64();
    let simulated = if mag {
        simulate::simulate_mag(
            sim_seed,
            &simulate::MagSimOptions { truth, ..simulate::MagSimOptions::default() },
        )
    } else {
        let options = simulate::AccSimOptions { truth, ..simulate::AccSimOptions::default() };
        if file {
            simulate::simulate_acc(sim_seed, &options)
        } else {
            let named: Vec<usize> =
                exercise.quantities.iter().filter_map(|q| q.record?.checked_sub(1)).collect();
            simulate::simulate_acc_to_grade(sim_seed, &options, &named)
        }
    }
    .map_err(ExperimentError::from)?;
    let bin = if file {
        mwlog::write(mwlog::Layout::V01, mwlog::UNSET_CLOCK_S, mwlog::ValueType::Single, &simulated.samples)
            .map_err(ExperimentError::from)?
    } else {
        Vec::new()
    };
    Ok(StudentData {
        exercise: exercise.id.clone(),
        student: student.to_string(),
        seed,
        extension: "bin",
        params: params_text(&simulated.truth),
        cal: simulated.truth.cal.to_params(),
        truth: Some(simulated.truth),
        imu_truth: None,
        samples: simulated.samples,
        bin,
    })
}

/// A course-file exercise's data: the file's bytes as the student loaded them, with the
/// exercise's CAL_*.
pub fn course_data(
    exercise: &Exercise,
    student: &str,
    bytes: &[u8],
) -> Result<StudentData, ExerciseRunError> {
    let student = student.trim();
    if student.is_empty() {
        return Err(ExerciseRunError::NoStudent);
    }
    let cal: Vec<(String, f64)> = match &exercise.data {
        DataSource::Course { cal, .. } => cal.iter().map(|(k, v)| (k.clone(), *v)).collect(),
        DataSource::Simulator | DataSource::Recording => Vec::new(),
    };
    let mut set = params::ParamSet::new();
    for (name, value) in &cal {
        set.insert(name, *value);
    }
    Ok(StudentData {
        exercise: exercise.id.clone(),
        student: student.to_string(),
        seed: 0,
        extension: "bin",
        params: params::write(&set),
        cal,
        truth: None,
        imu_truth: None,
        samples: input::load(bytes)?.samples,
        bin: bytes.to_vec(),
    })
}
