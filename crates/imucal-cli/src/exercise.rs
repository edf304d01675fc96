//! `calib exercise list | data | grade`: the same exercise files, student data and checking
//! as the page (`imucal::exercise`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::messages::CliMessage;
use imucal::exercise::{self, json::Json, DataSource, Exercise, Grade, StudentData, BUILTIN};

use crate::args::ExerciseCommand;
use crate::{chinese, json, read, write, Failure};

fn say<'a>(en: &'a str, zh: &'a str) -> &'a str {
    if chinese() {
        zh
    } else {
        en
    }
}

/// A built-in id, or the path of an exercise's JSON file.
fn load(name: &str) -> Result<Exercise, Failure> {
    let text = match exercise::builtin(name) {
        Some(text) => text.to_string(),
        None => {
            let path = Path::new(name);
            if !path.exists() && !name.contains(['/', '\\', '.']) {
                let ids: Vec<&str> = BUILTIN.iter().map(|(id, _)| *id).collect();
                let list = ids.join(", ");
                return Err(Failure::from(CliMessage::UnknownExercise { exercise: name.to_string(), list }));
            }
            String::from_utf8_lossy(&read(path)?).into_owned()
        }
    };
    let tree: Json = serde_json::from_str(&text).map_err(|e| {
        Failure::from(CliMessage::BadJson { line: e.line(), column: e.column(), error: e.to_string() })
    })?;
    Ok(Exercise::from_json(&tree)?)
}

fn data_for(ex: &Exercise, student: &str, course: Option<&Path>) -> Result<StudentData, Failure> {
    match (&ex.data, course) {
        (DataSource::Course { .. }, Some(path)) => Ok(exercise::course_data(ex, student, &read(path)?)?),
        _ => Ok(exercise::student_data(ex, student)?),
    }
}

/// FILE.bin → FILE.params (any other name: `.params` appended).
fn params_path(out: &Path) -> PathBuf {
    if out.extension().is_some_and(|e| e.eq_ignore_ascii_case("bin")) {
        out.with_extension("params")
    } else {
        let mut name = out.as_os_str().to_owned();
        name.push(".params");
        PathBuf::from(name)
    }
}

/// One CSV cell: surrounding spaces and one pair of double quotes removed.
fn cell(text: &str) -> String {
    let t = text.trim();
    t.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(t).replace("\"\"", "\"")
}

/// A student's id and answers by quantity name.
type Answers = (String, BTreeMap<String, String>);

/// ANSWERS.csv: `student,K_x,…`, one row per student.
fn answers(text: &str, ex: &Exercise) -> Result<Vec<Answers>, Failure> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines.next().unwrap_or("").split(',').map(cell).collect();
    if header.first().map(String::as_str) != Some("student") {
        return Err(Failure::from(CliMessage::AnswersHeader));
    }
    if let Some(unknown) = header.iter().skip(1).find(|h| ex.quantity(h).is_none()) {
        let names: Vec<&str> = ex.quantities.iter().map(|q| q.name.as_str()).collect();
        let list = names.join(", ");
        let (column, exercise) = (unknown.clone(), ex.id.clone());
        return Err(Failure::from(CliMessage::AnswersColumn { column, exercise, list }));
    }
    Ok(lines
        .map(|line| {
            let cells: Vec<String> = line.split(',').map(cell).collect();
            let student = cells.first().cloned().unwrap_or_default();
            let given = header.iter().skip(1).cloned().zip(cells.into_iter().skip(1)).collect();
            (student, given)
        })
        .collect())
}

fn print_grade(g: &Grade) {
    outln!("{}: {}/{}", g.student, g.score, g.total);
    for v in &g.answers {
        let mark = if v.correct { say("correct", "正确") } else { say("wrong", "错误") };
        let cause = v
            .cause
            .map(|c| {
                format!(
                    " ({})",
                    serde_json::to_value(c)
                        .ok()
                        .and_then(|s| s.as_str().map(String::from))
                        .unwrap_or_default()
                )
            })
            .unwrap_or_default();
        outln!(
            "  {:<12} {:>14}  {} {:<14.6} {mark}{cause}: {}",
            v.quantity,
            if v.text.trim().is_empty() { "–" } else { v.text.trim() },
            say("lab", "实验"),
            v.expected,
            if chinese() { &v.note.zh } else { &v.note.en }
        );
    }
}

pub fn run(command: ExerciseCommand) -> Result<(), Failure> {
    match command {
        ExerciseCommand::List => {
            for (id, _) in BUILTIN {
                let ex = load(id)?;
                let names: Vec<&str> = ex.quantities.iter().map(|q| q.name.as_str()).collect();
                let title = if chinese() { &ex.title.zh } else { &ex.title.en };
                outln!("{:<11} {:<11} {title}", ex.id, ex.experiment.id());
                outln!("{:<11} {}", "", names.join(" "));
            }
            Ok(())
        }
        ExerciseCommand::Data { exercise, student, out } => {
            let ex = load(&exercise)?;
            let data = exercise::student_data(&ex, &student)?;
            write(&out, &data.bin)?;
            // The whole IMU's session is raw readings: no CAL_*, no .params.
            if data.params.is_empty() {
                eprintln!("wrote {} ({} bytes)", out.display(), data.bin.len());
                return Ok(());
            }
            let params = params_path(&out);
            write(&params, data.params.as_bytes())?;
            eprintln!("wrote {} ({} bytes) and {}", out.display(), data.bin.len(), params.display());
            Ok(())
        }
        ExerciseCommand::Grade { exercise, answers: path, json: as_json, data } => {
            let ex = load(&exercise)?;
            let text = String::from_utf8_lossy(&read(&path)?).into_owned();
            let mut grades = Vec::new();
            for (student, given) in answers(&text, &ex)? {
                let student_data = data_for(&ex, &student, data.as_deref())?;
                grades.push(exercise::grade(&ex, &student_data, &given)?);
            }
            if as_json {
                json(&grades)
            } else {
                for g in &grades {
                    print_grade(g);
                }
                Ok(())
            }
        }
    }
}
