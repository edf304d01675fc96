//! `calib exercise list | check | data | grade | recording`: the same exercise files, student data and checking
//! as the page (`imucal::exercise`).

use std::path::{Path, PathBuf};

use crate::messages::CliMessage;
use imucal::exercise::{
    self, json::Json, Bound, ClassReport, DataSource, Exercise, Grade, RecordingCheck, StudentAnswers,
    BUILTIN,
};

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
    Ok(load_text(name)?.0)
}

/// The exercise and its file's text.
fn load_text(name: &str) -> Result<(Exercise, String), Failure> {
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
    Ok((Exercise::from_json(&tree)?, text))
}

/// `check`: the exercise read as the page reads it, then what it asks, or its canonical text.
fn check(name: &str, print: bool) -> Result<(), Failure> {
    let (ex, text) = load_text(name)?;
    let canonical = ex.to_json_text();
    if print {
        out!("{canonical}");
        return Ok(());
    }
    let names: Vec<&str> = ex.quantities.iter().map(|q| q.name.as_str()).collect();
    outln!(
        "{}: {} {} ({}), {}: {}",
        ex.id,
        say("a valid exercise of", "有效的练习，实验"),
        ex.experiment.id(),
        if chinese() { &ex.title.zh } else { &ex.title.en },
        say("asks", "要求"),
        names.join(" ")
    );
    outln!(
        "{}",
        if text == canonical {
            say("its text is the canonical layout", "其文本为规范格式")
        } else {
            say(
                "its text is not the canonical layout: calib exercise check --print writes it",
                "其文本不是规范格式：calib exercise check --print 可输出规范格式",
            )
        }
    );
    Ok(())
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

/// The class's answers: the answers file (`student,K_x,…`), or the results students
/// downloaded (a `.json` file: one result or a list).
fn class_answers(path: &Path, ex: &Exercise) -> Result<Vec<StudentAnswers>, Failure> {
    let text = String::from_utf8_lossy(&read(path)?).into_owned();
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        let tree: Json = serde_json::from_str(&text).map_err(|e| {
            Failure::from(CliMessage::BadJson { line: e.line(), column: e.column(), error: e.to_string() })
        })?;
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        return Ok(exercise::answers_results(&[(name, tree)], ex)?);
    }
    Ok(exercise::answers_csv(&text, ex)?)
}

fn print_grade(g: &Grade) {
    outln!("{}: {}/{}", g.student, g.score, g.total);
    for v in &g.answers {
        let mark = if v.correct { say("correct", "正确") } else { say("wrong", "错误") };
        let cause =
            v.cause.map(|c| format!(" ({})", v.mistake.as_deref().unwrap_or(c.id()))).unwrap_or_default();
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

/// The class in a few lines: the histogram, the mean, the copies.
fn print_class(r: &ClassReport) {
    let counts: Vec<String> = r.histogram.iter().enumerate().map(|(s, n)| format!("{s}: {n}")).collect();
    outln!(
        "{} {} · {} {:.2}/{}",
        r.students.len(),
        say("students", "名学生"),
        say("mean", "平均"),
        r.mean,
        r.total
    );
    outln!("{} {}", say("scores", "得分分布"), counts.join(", "));
    for s in r.students.iter().filter(|s| s.copy.is_some()) {
        if let Some(c) = &s.copy {
            let of = &c.of;
            outln!(
                "{}",
                if chinese() {
                    format!("疑似抄袭：{}（第 {} 行）有 {} 个答案与 {of}（第 {} 行）相符，与自己的数据相符的只有 {} 个", s.grade.student, s.row, c.matches, c.of_row, c.own)
                } else {
                    format!(
                        "copy? {} (row {}): {} answers fit {of} (row {}), {} their own data",
                        s.grade.student, s.row, c.matches, c.of_row, c.own
                    )
                }
            );
        }
    }
}

/// A count as an integer, a measurement with at most 4 decimals.
fn figure(x: f64) -> String {
    let text = format!("{x:.4}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The recording's check as a table: number, rule, measured, limit, verdict, then the
/// reasons of the rules that failed.
fn print_recording(check: &RecordingCheck) {
    outln!(
        "sha256 {}  ({} {}, {} {})",
        check.sha256,
        check.bytes,
        say("bytes", "字节"),
        check.records,
        say("records", "条记录")
    );
    for f in &check.findings {
        let bound = match f.bound {
            Bound::AtLeast => "≥",
            Bound::AtMost => "≤",
            Bound::Exactly => "=",
        };
        let measured = f.measured.map_or_else(|| "–".to_string(), figure);
        let mark = if f.passed { say("pass", "通过") } else { say("fail", "未通过") };
        let name = if chinese() { &f.name.zh } else { &f.name.en };
        outln!(
            "{:>2}. {name:<42} {measured:>10} {bound} {:<8} {:<6} {mark}",
            f.number,
            figure(f.limit),
            f.unit
        );
    }
    for f in check.findings.iter().filter(|f| !f.passed) {
        outln!("{}. {}", f.number, if chinese() { &f.note.zh } else { &f.note.en });
    }
    let verdict = if check.accepted { say("accepted", "合格") } else { say("graded down", "不合格") };
    outln!("{}{verdict} ({}/{})", say("recording: ", "记录："), check.passed, check.total);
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
        ExerciseCommand::Check { exercise, print } => check(&exercise, print),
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
        ExerciseCommand::Grade { exercise, answers: path, json: as_json, data, report: dir } => {
            let ex = load(&exercise)?;
            let course = data.as_deref().map(read).transpose()?;
            let class = class_answers(&path, &ex)?;
            let report = exercise::grade_class(&ex, &class, |student| match (&ex.data, &course) {
                (DataSource::Course { .. }, Some(bytes)) => exercise::course_data(&ex, student, bytes),
                _ => exercise::student_data_to_grade(&ex, student),
            })?;
            if let Some(dir) = &dir {
                crate::class_report::write_report(dir, &ex, &report, chinese())?;
            }
            if as_json {
                json(&report)
            } else {
                for s in &report.students {
                    print_grade(&s.grade);
                }
                print_class(&report);
                Ok(())
            }
        }
        ExerciseCommand::Recording { exercise, bin, params, json: as_json } => {
            let ex = load(&exercise)?;
            let bytes = read(&bin)?;
            let params = params.as_deref().map(read).transpose()?;
            let check = exercise::check_recording(&ex, &bytes, params.as_deref())?;
            if as_json {
                json(&check)
            } else {
                print_recording(&check);
                Ok(())
            }
        }
    }
}
