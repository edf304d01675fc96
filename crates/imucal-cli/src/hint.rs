//! What `calib` adds to the core's messages: the core never names a command-line flag, so
//! where a message asks for another topic, instance, fields or sensor, the command line says
//! which flag does it. The JSON keeps the core's messages as they are, as the page gets them.

use imucal::Note;

use crate::chinese;

/// The flag that does what the message with `code` asks, in English and Chinese.
fn flag(code: &str) -> Option<(&'static str, &'static str)> {
    Some(match code {
        "ulog.topic_missing" | "ulog.missing_field" | "ulog.no_calibration" | "ulog.not_undone" => {
            ("--topic TOPIC", "--topic 主题")
        }
        "ulog.instance_missing" | "dataflash.instance_missing" => ("--instance N", "--instance N"),
        "experiment.fields_out_of_range" => ("--fields 1-3", "--fields 1-3"),
        "check.acc_looks_like_mag" | "flight.no_attitude" | "flight.not_flight_log" => {
            ("calib fit mag", "calib fit mag")
        }
        "flight.no_fix" => ("--location LAT,LON --date YYYY-MM-DD", "--location 纬度,经度 --date YYYY-MM-DD"),
        "check.mag_looks_like_acc" => ("calib fit acc", "calib fit acc"),
        "gyro.no_rate" => ("--rate HZ", "--rate HZ"),
        "gyro.no_gyroscope" | "gyro.not_gyroscope" => ("calib fit gyro ACC GYRO", "calib fit gyro ACC GYRO"),
        _ => return None,
    })
}

/// The note in English, with the flag that does what it asks.
pub(crate) fn en(note: &Note) -> String {
    match flag(note.code) {
        Some((en, _)) => format!("{} ({en})", note.en),
        None => note.en.clone(),
    }
}

/// The note in Chinese, with the flag that does what it asks.
pub(crate) fn zh(note: &Note) -> String {
    match flag(note.code) {
        Some((_, zh)) => format!("{}（{zh}）", note.zh),
        None => note.zh.clone(),
    }
}

/// The note in the terminal's language, with the flag that does what it asks.
pub(crate) fn text(note: &Note) -> String {
    if chinese() {
        zh(note)
    } else {
        en(note)
    }
}
