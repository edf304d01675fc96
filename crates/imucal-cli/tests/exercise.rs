//! `calib exercise`: a student's data are the core's bytes, and `grade` recognises right
//! answers and each named mistake, the answers taken from `calib fit` on the student's own
//! files (the tabs' computation) and changed as each mistake changes them.
#![allow(clippy::unwrap_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{calib, json_of, nums};
use serde_json::Value;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("calib-exercise-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The student's files by `calib exercise data`.
fn data(exercise: &str, student: &str, d: &Path) -> PathBuf {
    let bin = d.join(format!("{exercise}-{student}.bin"));
    let out = calib(&["exercise", "data", exercise, "--student", student, "--out", s(&bin)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    bin
}

fn csv_row(student: &str, values: &[(&str, f64)]) -> (String, String) {
    let header = std::iter::once("student".to_string()).chain(values.iter().map(|(k, _)| k.to_string()));
    let row = std::iter::once(student.to_string()).chain(values.iter().map(|(_, v)| format!("{v:.6}")));
    (header.collect::<Vec<_>>().join(","), row.collect::<Vec<_>>().join(","))
}

fn grade_json(exercise: &str, csv: &Path) -> Vec<Value> {
    json_of(&calib(&["exercise", "grade", exercise, s(csv), "--json"]))["students"]
        .as_array()
        .unwrap()
        .clone()
}

fn causes(g: &Value) -> Vec<(String, bool, Value)> {
    g["answers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            (a["quantity"].as_str().unwrap().to_string(), a["correct"].as_bool().unwrap(), a["cause"].clone())
        })
        .collect()
}

#[test]
fn list_names_the_built_in_exercises() {
    let out = calib(&["exercise", "list"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for id in ["acc-basic", "acc-g", "mag-design", "gyro-basic"] {
        assert!(text.contains(id), "{text}");
    }
    assert!(text.contains("K_x K_y K_z b_x b_y b_z"));
}

#[test]
fn data_writes_the_cores_bin_and_params() {
    let d = dir("data");
    let bin = data("acc-basic", "2024001", &d);
    let written = std::fs::read(&bin).unwrap();
    let tree: imucal::exercise::json::Json =
        serde_json::from_str(imucal::exercise::builtin("acc-basic").unwrap()).unwrap();
    let ex = imucal::exercise::Exercise::from_json(&tree).unwrap();
    let core = imucal::exercise::student_data(&ex, "2024001").unwrap();
    assert_eq!(written, core.bin);
    assert_eq!(std::fs::read_to_string(bin.with_extension("params")).unwrap(), core.params);
    // calib reads the .params back, and fits the recording with it.
    let fit =
        json_of(&calib(&["fit", "acc", s(&bin), "--params", s(&bin.with_extension("params")), "--json"]));
    assert_eq!(fit["report"]["points"], 10);
}

#[test]
fn grade_passes_right_answers_and_names_each_mistake() {
    let d = dir("grade");
    let mut lines = Vec::new();
    let mut header = String::new();
    let cases = ["right", "sign", "swapped", "g1", "not_undone"];
    for (i, case) in cases.iter().enumerate() {
        let student = format!("s{i}");
        let bin = data("acc-basic", &student, &d);
        let params = bin.with_extension("params");
        let fit = |extra: &[&str]| {
            let mut args = vec!["fit", "acc", s(&bin), "--json"];
            args.extend_from_slice(extra);
            json_of(&calib(&args))
        };
        let with_params = ["--params", s(&params)];
        let f = match *case {
            "g1" => fit(&[&with_params[..], &["--g", "1"]].concat()),
            "not_undone" => fit(&[]),
            _ => fit(&with_params),
        };
        let (k, mut b) = (nums(&f["report"]["scale"]), nums(&f["report"]["bias"]));
        let mut k2 = k.clone();
        if *case == "sign" {
            b = b.iter().map(|x| -x).collect();
        }
        if *case == "swapped" {
            (k2, b) = (b.clone(), k.clone());
        }
        let values: Vec<(&str, f64)> =
            vec![("K_x", k2[0]), ("K_y", k2[1]), ("K_z", k2[2]), ("b_x", b[0]), ("b_y", b[1]), ("b_z", b[2])];
        let (h, row) = csv_row(&student, &values);
        header = h;
        lines.push(row);
    }
    let csv = d.join("answers.csv");
    std::fs::write(&csv, format!("{header}\n{}\n", lines.join("\n"))).unwrap();
    let grades = grade_json("acc-basic", &csv);
    assert_eq!(grades.len(), cases.len());
    let want = [Value::Null, "sign".into(), "swapped".into(), "g_one".into(), "not_undone".into()];
    for ((g, case), cause) in grades.iter().zip(cases).zip(want) {
        let mut c = causes(g);
        c.retain(|(q, ..)| q != "cost_after");
        match case {
            "right" => assert_eq!(g["score"], 6, "{c:?}"),
            // The sign of b changes b only; g = 1 changes K only.
            "sign" => assert!(
                c.iter().all(|(q, ok, why)| if q.starts_with('b') { *why == cause } else { *ok }),
                "{c:?}"
            ),
            "g1" => assert!(
                c.iter().all(|(q, ok, why)| if q.starts_with('K') { *why == cause } else { *ok }),
                "{c:?}"
            ),
            "swapped" => assert!(c.iter().all(|(_, _, why)| *why == cause), "{c:?}"),
            // Not undone: b is off (K may stay within its tolerance).
            _ => assert!(
                c.iter().filter(|(q, ..)| q.starts_with('b')).all(|(_, _, why)| *why == cause),
                "{c:?}"
            ),
        }
        // cost_after was not answered.
        let cost = &g["answers"].as_array().unwrap()[6];
        assert_eq!((cost["quantity"].as_str(), cost["value"].is_null()), (Some("cost_after"), true));
        assert!(cost["expected"].as_f64().unwrap() > 0.0);
    }
    // The text report says what the page says, in both languages.
    let out = calib(&["exercise", "grade", "acc-basic", s(&csv)]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("s0: 6/7") && text.contains("opposite sign") && text.contains("PX4's CAL_*OFF is −b"),
        "{text}"
    );
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "grade", "acc-basic", s(&csv)])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&zh.stdout);
    assert!(text.contains("符号相反") && text.contains("正确"), "{text}");
}

#[test]
fn grade_names_the_magnetometers_bias_in_gauss() {
    let d = dir("mag");
    let bin = data("mag-design", "2024001", &d);
    let f = json_of(&calib(&["fit", "mag", s(&bin), "--params", s(&bin.with_extension("params")), "--json"]));
    let (b, gauss) = (nums(&f["report"]["bias"]), nums(&f["bias_gauss"]));
    let csv = d.join("answers.csv");
    let (header, right) = csv_row("2024001", &[("b_x", b[0]), ("b_y", b[1]), ("b_z", gauss[2])]);
    std::fs::write(&csv, format!("{header}\n{right}\n")).unwrap();
    let g = &grade_json("mag-design", &csv)[0];
    let c = causes(g);
    assert_eq!(
        c[4..7].iter().map(|x| x.2.clone()).collect::<Vec<_>>(),
        [Value::Null, Value::Null, "gauss".into()],
        "{c:?}"
    );
    assert_eq!(g["score"], 2);
}

#[test]
fn a_malformed_exercise_file_is_refused_naming_its_field() {
    let d = dir("bad");
    let mut tree: Value = serde_json::from_str(imucal::exercise::builtin("acc-basic").unwrap()).unwrap();
    tree["quantities"][3]["tolerance"] = Value::String("small".into());
    let path = d.join("bad.json");
    std::fs::write(&path, tree.to_string()).unwrap();
    let out = calib(&["exercise", "data", s(&path), "--student", "1", "--out", s(&d.join("x.bin"))]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("quantities[3].tolerance") && err.contains("must be a number"), "{err}");
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "list"])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&zh.stdout).contains("标定你的加速度计"));
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "grade", s(&path), s(&path)])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&zh.stderr).contains("字段“quantities[3].tolerance”应为数字"));
    std::fs::write(&path, "{\"id\": \"x\",").unwrap();
    let out = calib(&["exercise", "list"]);
    assert!(out.status.success());
    let out = calib(&["exercise", "grade", s(&path), s(&path)]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not valid JSON (line 1"));
    let out = calib(&["exercise", "data", "acc-fancy", "--student", "1", "--out", "x.bin"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("neither a built-in exercise"));
}

#[test]
fn a_course_file_exercise_is_graded_against_the_courses_published_fit() {
    let Some(log) = common::course("e_acc1_A.bin") else { return };
    let d = dir("course");
    let mut tree: Value = serde_json::from_str(imucal::exercise::builtin("acc-basic").unwrap()).unwrap();
    tree["id"] = "course-acc".into();
    tree["data"] = serde_json::json!({"source": "course", "file": "e_acc1_A.bin", "cal": {
        "CAL_ACC0_XOFF": -0.006, "CAL_ACC0_YOFF": -0.265, "CAL_ACC0_ZOFF": -0.136,
        "CAL_ACC0_XSCALE": 0.992, "CAL_ACC0_YSCALE": 0.999, "CAL_ACC0_ZSCALE": 0.994}});
    let path = d.join("course-acc.json");
    std::fs::write(&path, tree.to_string()).unwrap();
    // The course's published table (4 decimals), and the same with b's sign flipped.
    let csv = d.join("answers.csv");
    std::fs::write(
        &csv,
        "student,K_x,K_y,K_z,b_x,b_y,b_z,cost_after\n\
         a,0.9912,0.9974,0.9947,0.0168,0.2691,0.1253,0.001049\n\
         b,0.9912,0.9974,0.9947,-0.0168,-0.2691,-0.1253,0.001049\n",
    )
    .unwrap();
    let out = calib(&["exercise", "grade", s(&path), s(&csv), "--json", "--data", s(&log)]);
    let grades = &json_of(&out)["students"];
    assert_eq!(grades[0]["score"], 7, "{:?}", causes(&grades[0]));
    assert_eq!(grades[1]["score"], 4);
    assert!(causes(&grades[1]).iter().filter(|c| c.0.starts_with('b')).all(|c| c.2 == "sign"));
    // Without the file, the teacher is told which one to give.
    let out = calib(&["exercise", "grade", s(&path), s(&csv)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("uses the course file e_acc1_A.bin"));
}

#[test]
fn the_gyroscope_exercise_writes_the_table_fit_gyro_reads_and_names_its_mistakes() {
    let d = dir("gyro");
    let csv = d.join("gyro-basic-2024001.csv");
    let out = calib(&["exercise", "data", "gyro-basic", "--student", "2024001", "--out", s(&csv)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let tree: imucal::exercise::json::Json =
        serde_json::from_str(imucal::exercise::builtin("gyro-basic").unwrap()).unwrap();
    let ex = imucal::exercise::Exercise::from_json(&tree).unwrap();
    assert_eq!(std::fs::read(&csv).unwrap(), imucal::exercise::student_data(&ex, "2024001").unwrap().bin);
    // A raw session: no .params beside it.
    assert!(!csv.with_extension("params").exists() && !d.join("gyro-basic-2024001.csv.params").exists());
    // The student's answers from `calib fit gyro` on their own file: right, then b in °/s and
    // with its sign flipped.
    let f = json_of(&calib(&["fit", "gyro", s(&csv), "--json"]));
    let (k, b) = (nums(&f["gyro"]["model"]["scale"]), nums(&f["gyro"]["model"]["bias"]));
    let answers = d.join("answers.csv");
    let values = |bx: f64, by: f64| {
        csv_row(
            "2024001",
            &[("bg_x", bx), ("bg_y", by), ("bg_z", b[2]), ("Kg_x", k[0]), ("Kg_y", k[1]), ("Kg_z", k[2])],
        )
    };
    let (header, right) = values(b[0], b[1]);
    let (_, wrong) = values(b[0].to_degrees(), -b[1]);
    // One row per student: the two attempts are two files.
    std::fs::write(&answers, format!("{header}\n{right}\n")).unwrap();
    let grades = grade_json("gyro-basic", &answers);
    assert_eq!(grades[0]["score"], 6, "{:?}", causes(&grades[0]));
    std::fs::write(&answers, format!("{header}\n{wrong}\n")).unwrap();
    let grades = grade_json("gyro-basic", &answers);
    let c = causes(&grades[0]);
    assert_eq!((c[0].2.clone(), c[1].2.clone()), ("degrees".into(), "sign".into()), "{c:?}");
    assert_eq!(grades[0]["score"], 4);
    let text = String::from_utf8_lossy(&calib(&["exercise", "grade", "gyro-basic", s(&answers)]).stdout)
        .into_owned();
    assert!(text.contains("degrees per second") && text.contains("CAL_GYRO0_*OFF is −b"), "{text}");
}

/// The lab's values for a student (`calib fit` on their files): K and b, then cost_after.
fn right_row(student: &str, d: &Path) -> Vec<(&'static str, f64)> {
    let bin = data("acc-basic", student, d);
    let params = bin.with_extension("params");
    let f = json_of(&calib(&["fit", "acc", s(&bin), "--params", s(&params), "--json"]));
    let (k, b) = (nums(&f["report"]["scale"]), nums(&f["report"]["bias"]));
    let cost = f["report"]["cost_after"].as_f64().unwrap();
    vec![
        ("K_x", k[0]),
        ("K_y", k[1]),
        ("K_z", k[2]),
        ("b_x", b[0]),
        ("b_y", b[1]),
        ("b_z", b[2]),
        ("cost_after", cost),
    ]
}

#[test]
fn grade_report_writes_the_class_page_the_figures_and_the_gradebooks() {
    let d = dir("report");
    let (header, a) = csv_row("a", &right_row("a", &d));
    // b hands in a's answers; c the sign of b wrong; d nothing.
    let (_, b) = csv_row("b", &right_row("a", &d));
    let mut sign = right_row("c", &d);
    for v in &mut sign[3..6] {
        v.1 = -v.1;
    }
    let (_, c) = csv_row("c", &sign);
    let csv = d.join("answers.csv");
    std::fs::write(&csv, format!("{header}\n{a}\n{b}\n{c}\nd,,,,,,,\n")).unwrap();
    let out_dir = d.join("report");
    let out = calib(&["exercise", "grade", "acc-basic", s(&csv), "--report", s(&out_dir), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report = json_of(&out);
    assert_eq!(report["copies"], serde_json::json!(["b"]));
    assert_eq!(report["students"][1]["copy"]["of"], "a");
    let scores: Vec<u64> =
        report["students"].as_array().unwrap().iter().map(|s| s["score"].as_u64().unwrap()).collect();
    assert_eq!((scores[0], scores[2], scores[3]), (7, 4, 0));
    for name in ["index.html", "scores.svg", "mistakes.svg", "moodle.csv", "canvas.csv", "report.json"] {
        assert!(out_dir.join(name).exists(), "{name}");
    }
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(saved, report);
    // The page's table holds the numbers of the JSON, with no script.
    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    assert!(!html.contains("<script"));
    assert!(html.contains("<span id=\"count\">4</span>") && html.contains("<span id=\"copies\">1</span>"));
    assert!(html.contains(&format!("<span id=\"mean\">{:.2}</span>", report["mean"].as_f64().unwrap())));
    for (student, score) in ["a", "b", "c", "d"].iter().zip(&scores) {
        let row = html
            .split(&format!("<tr data-student=\"{student}\">"))
            .nth(1)
            .or_else(|| html.split(&format!("<tr class=\"copy\" data-student=\"{student}\">")).nth(1));
        let row = row.unwrap().split("</tr>").next().unwrap();
        assert!(row.contains(&format!("<td class=\"score\">{score}</td>")), "{row}");
    }
    assert!(html.contains("<tr class=\"copy\" data-student=\"b\">"));
    let b_x = &report["per_quantity"][3];
    assert_eq!((b_x["quantity"].as_str(), b_x["mistakes"][0]["cause"].as_str()), (Some("b_x"), Some("sign")));
    assert!(html.contains(&format!(
        "<tr data-quantity=\"b_x\"><td>b_x</td><td>{}</td><td>{}</td><td>{}</td><td>sign × 1</td></tr>",
        b_x["right"], b_x["wrong"], b_x["unanswered"]
    )));
    assert!(html.matches("<svg").count() == 2 && html.contains("quantity"));
    assert!(std::fs::read_to_string(out_dir.join("mistakes.svg")).unwrap().contains("sign"));
    // In Chinese.
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "grade", "acc-basic", s(&csv), "--report", s(&d.join("zh"))])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert!(zh.status.success());
    let html = std::fs::read_to_string(d.join("zh/index.html")).unwrap();
    assert!(html.contains("<html lang=\"zh\">") && html.contains("疑似抄袭") && html.contains("得分"));
    assert!(String::from_utf8_lossy(&zh.stdout).contains("疑似抄袭：b（第 3 行）"));
}

#[test]
fn a_bad_answers_file_is_refused_naming_the_row() {
    let d = dir("bad-answers");
    let csv = d.join("answers.csv");
    for (text, en, zh) in [
        (
            "student,K_x\na,1\na,2\n",
            "row 3 of the answers file is the student \"a\" again (first in row 2)",
            "第 3 行的学生 \"a\" 重复出现",
        ),
        (
            "student,K_x\na,one\n",
            "row 2 of the answers file has \"one\" in the column K_x",
            "第 2 行 K_x 列的 \"one\" 不是数字",
        ),
        (
            "student,K_x,b_x\na,1\n",
            "row 2 of the answers file has 2 cells, the header 3",
            "第 2 行有 2 个单元格",
        ),
    ] {
        std::fs::write(&csv, text).unwrap();
        let out = calib(&["exercise", "grade", "acc-basic", s(&csv)]);
        assert_eq!(out.status.code(), Some(1));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(en),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = Command::new(env!("CARGO_BIN_EXE_calib"))
            .args(["exercise", "grade", "acc-basic", s(&csv)])
            .env("LANG", "zh_CN.UTF-8")
            .output()
            .unwrap();
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(zh),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn the_gradebooks_are_read_back_as_moodle_and_canvas_read_them() {
    let d = dir("gradebooks");
    let (header, a) = csv_row("x", &right_row("2024,001", &d));
    let csv = d.join("answers.csv");
    // A student id with a comma and one with a quote: their cells are quoted.
    let a = a.replacen('x', "\"2024,001\"", 1);
    std::fs::write(&csv, format!("{header}\n{a}\n\"b\"\"q\",1,1,1,,,,\nc,,,,,,,\n")).unwrap();
    let out_dir = d.join("report");
    let report =
        json_of(&calib(&["exercise", "grade", "acc-basic", s(&csv), "--report", s(&out_dir), "--json"]));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gradebook.py");
    let out = Command::new("python3")
        .arg(&script)
        .args([s(&out_dir.join("moodle.csv")), s(&out_dir.join("canvas.csv")), "acc-basic"])
        .output()
        .expect("python3 reads the gradebooks");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let read: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(read["points"], 7.0);
    let students = report["students"].as_array().unwrap();
    assert_eq!(students.len(), 3);
    for st in students {
        let (id, score) = (st["student"].as_str().unwrap(), st["score"].as_f64().unwrap());
        assert_eq!(read["moodle"][id].as_f64(), Some(score), "{id}");
        assert_eq!(read["canvas"][id].as_f64(), Some(score), "{id}");
    }
    assert_eq!(read["moodle"]["2024,001"], 7.0);
    assert!(read["canvas"].get("b\"q").is_some());
}

#[test]
fn grade_reads_the_results_students_downloaded() {
    let d = dir("results");
    let right = right_row("r1", &d);
    let answers: serde_json::Map<String, Value> =
        right.iter().map(|(q, v)| (q.to_string(), Value::String(format!("{v}")))).collect();
    let result = |student: &str| {
        serde_json::json!({"type": "imucal-exercise-result", "exercise": "acc-basic", "student": student,
            "answers": answers, "verdicts": [], "score": 7, "total": 7})
    };
    // r2 hands in r1's result as their own.
    let path = d.join("results.json");
    std::fs::write(&path, Value::Array(vec![result("r1"), result("r2")]).to_string()).unwrap();
    let report = json_of(&calib(&["exercise", "grade", "acc-basic", s(&path), "--json"]));
    assert_eq!(report["students"][0]["score"], 7);
    assert_eq!(report["copies"], serde_json::json!(["r2"]));
    std::fs::write(&path, Value::Array(vec![result("r1"), result("r1")]).to_string()).unwrap();
    let out = calib(&["exercise", "grade", "acc-basic", s(&path)]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("results.json[1] is the student \"r1\" again (first in results.json[0])"), "{err}");
}

#[test]
fn check_reads_an_exercise_as_the_page_does_and_prints_its_canonical_text() {
    let d = dir("check");
    // Each built-in file is the canonical text: check says so, and --print gives its bytes.
    for (id, text) in imucal::exercise::BUILTIN {
        let out = calib(&["exercise", "check", id]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(said.starts_with(&format!("{id}: a valid exercise of {id}")), "{said}");
        assert!(said.contains("its text is the canonical layout"), "{said}");
        assert_eq!(calib(&["exercise", "check", id, "--print"]).stdout, text.as_bytes(), "{id}");
    }
    // The same exercise in another layout (compact, keys sorted): valid, not canonical, and
    // --print writes the built-in file's bytes again.
    let mut tree: Value = serde_json::from_str(imucal::exercise::builtin("acc-g").unwrap()).unwrap();
    let path = d.join("compact.json");
    std::fs::write(&path, tree.to_string()).unwrap();
    let out = calib(&["exercise", "check", s(&path)]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout)
        .contains("not the canonical layout: calib exercise check --print"));
    let printed = calib(&["exercise", "check", s(&path), "--print"]).stdout;
    assert_eq!(printed, imucal::exercise::builtin("acc-g").unwrap().as_bytes());
    // A problem is named by its field path, in both languages, with exit status 1.
    tree["quantities"][0]["tolerance"] = serde_json::json!(-1);
    std::fs::write(&path, tree.to_string()).unwrap();
    for args in [vec!["exercise", "check", s(&path)], vec!["exercise", "check", s(&path), "--print"]] {
        let out = calib(&args);
        assert_eq!(out.status.code(), Some(1));
        assert!(out.stdout.is_empty());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("field \"quantities[0].tolerance\" is invalid: -1 is not a tolerance"), "{err}");
    }
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "check", s(&path)])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&zh.stderr).contains("字段“quantities[0].tolerance”无效：-1 不是有效的容差")
    );
}

/// The example exercise on the student's own recording.
fn recording_exercise() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../imucal/tests/fixtures/exercise-recording.json")
}

/// The course's CAL_* of `e_acc1_A.bin` (the course data README) as a `.params` file.
fn course_params(d: &Path) -> PathBuf {
    let names = ["XOFF", "YOFF", "ZOFF", "XSCALE", "YSCALE", "ZSCALE"];
    let values = ["-0.006", "-0.265", "-0.136", "0.992", "0.999", "0.994"];
    let text: String =
        names.iter().zip(values).map(|(n, v)| format!("1\t1\tCAL_ACC0_{n}\t{v}\t9\n")).collect();
    let path = d.join("e_acc1_A.params");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn recording_checks_the_students_own_file_as_the_page_does() {
    let Some(bin) = common::course("e_acc1_A.bin") else { return };
    let d = dir("recording");
    let (ex, params) = (recording_exercise(), course_params(&d));
    let check = json_of(&calib(&["exercise", "recording", s(&ex), s(&bin), s(&params), "--json"]));
    assert_eq!(check["sha256"], "7c46edaf32c1da6d45469d9ebbbeee0d2b3efbe5fb08c823993a5504df69380e");
    assert_eq!(
        (check["accepted"].as_bool(), check["passed"].as_u64(), check["total"].as_u64()),
        (Some(true), Some(7), Some(7))
    );
    let rules: Vec<&str> =
        check["findings"].as_array().unwrap().iter().map(|f| f["rule"].as_str().unwrap()).collect();
    assert_eq!(rules, ["layout", "points", "point_means", "distinct", "stillness", "faces", "params"]);
    // The text: the hash, one line per rule, the verdict; in Chinese too.
    let out = calib(&["exercise", "recording", s(&ex), s(&bin), s(&params)]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("sha256 7c46edaf"), "{text}");
    assert!(text.contains(" 4. distinct poses (closest two)") && text.contains("5.3993 ≥ 3"), "{text}");
    assert!(text.ends_with("recording: accepted (7/7)\n"), "{text}");
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["exercise", "recording", s(&ex), s(&bin)])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    let zh = String::from_utf8_lossy(&zh.stdout);
    assert!(zh.contains("7. 没有 .params 文件") && zh.ends_with("记录：不合格 (6/7)\n"), "{zh}");

    // Pose 8 recorded again as pose 1: graded down, the reason named.
    let mut bytes = std::fs::read(&bin).unwrap();
    let points: Vec<usize> = (0..(bytes.len() - 16) / 24)
        .filter(|k| bytes[16 + k * 24 + 12..16 + k * 24 + 24].iter().any(|&b| b != 0))
        .collect();
    let span = 100 * 24;
    let (src, dst) = (16 + (points[0] + 1) * 24 - span, 16 + (points[7] + 1) * 24 - span);
    let copy = bytes[src..src + span].to_vec();
    bytes[dst..dst + span].copy_from_slice(&copy);
    let same = d.join("same.bin");
    std::fs::write(&same, &bytes).unwrap();
    let check = json_of(&calib(&["exercise", "recording", s(&ex), s(&same), s(&params), "--json"]));
    assert_eq!(check["accepted"], false);
    assert_eq!(check["reason"]["code"], "recording.same_pose");
    assert!(check["reason"]["en"].as_str().unwrap().starts_with("points 1 and 8"), "{}", check["reason"]);

    // Cut short: refused with one sentence.
    let cut = d.join("cut.bin");
    std::fs::write(&cut, &bytes[..bytes.len() - 7]).unwrap();
    let out = calib(&["exercise", "recording", s(&ex), s(&cut), s(&params)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("calib: the recording ends inside a record"));
    // A class's answers file cannot be graded: each student's data are their own upload.
    let csv = d.join("answers.csv");
    std::fs::write(&csv, "student,K_x\n2024001,1\n").unwrap();
    let out = calib(&["exercise", "grade", s(&ex), s(&csv)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("this exercise grades your own recording"));
}
