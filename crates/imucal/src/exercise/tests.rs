use std::collections::BTreeMap;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::*;
use crate::lang::Bilingual;

fn parse_text(text: &str) -> Result<Exercise, ExerciseError> {
    let tree: json::Json = serde_json::from_str(text).unwrap();
    Exercise::from_json(&tree)
}

pub(super) fn builtin_exercise(id: &str) -> Exercise {
    parse_text(builtin(id).unwrap()).unwrap()
}

/// The built-in exercise with one member replaced (or removed with `null`).
fn altered(id: &str, path: &[&str], value: serde_json::Value) -> Result<Exercise, ExerciseError> {
    let mut tree: serde_json::Value = serde_json::from_str(builtin(id).unwrap()).unwrap();
    let mut node = &mut tree;
    for key in &path[..path.len() - 1] {
        node = match key.parse::<usize>() {
            Ok(i) => &mut node[i],
            Err(_) => &mut node[*key],
        };
    }
    let last = path[path.len() - 1];
    if value.is_null() {
        node.as_object_mut().unwrap().remove(last);
    } else {
        node[last] = value;
    }
    parse_text(&tree.to_string())
}

#[test]
fn the_built_in_exercises_are_valid() {
    for (id, _) in BUILTIN {
        let e = builtin_exercise(id);
        assert_eq!(e.id, id);
        assert_eq!(e.experiment.id(), id);
        assert!(!e.quantities.is_empty());
    }
}

#[test]
fn a_malformed_exercise_names_its_field() {
    use serde_json::json;
    let cases: Vec<(Vec<&str>, serde_json::Value, &str, &str)> = vec![
        (vec!["title"], serde_json::Value::Null, "exercise.missing_field", "title"),
        (vec!["title", "zh"], serde_json::Value::Null, "exercise.missing_field", "title.zh"),
        (vec!["experiment"], json!("acc-fancy"), "exercise.bad_value", "experiment"),
        (
            vec!["quantities", "1", "tolerance"],
            json!("0.1"),
            "exercise.wrong_type",
            "quantities[1].tolerance",
        ),
        (vec!["quantities", "2", "tolerance"], json!(-1), "exercise.bad_value", "quantities[2].tolerance"),
        (vec!["quantities", "0", "name"], json!("K_w"), "exercise.bad_value", "quantities[0].name"),
        (
            vec!["quantities", "0", "tolerence"],
            json!(0.1),
            "exercise.unknown_field",
            "quantities[0].tolerence",
        ),
        (vec!["data", "source"], json!("dropbox"), "exercise.bad_value", "data.source"),
        (vec!["data"], json!({"source": "recording", "cal": {}}), "exercise.unknown_field", "data.cal"),
        (vec!["origin"], json!("*"), "exercise.bad_value", "origin"),
        (vec!["origin"], json!("https://course.example.edu/lab"), "exercise.bad_value", "origin"),
        (vec!["hints"], json!("read the slides"), "exercise.wrong_type", "hints"),
        (vec!["quantities"], json!([]), "exercise.bad_value", "quantities"),
    ];
    for (path, value, code, field) in cases {
        let e = altered("acc-basic", &path, value).expect_err(field);
        assert_eq!((e.code(), e.field()), (code, field), "{e}");
        assert!(e.to_string().contains(field) && e.zh().contains(field), "{e} / {}", e.zh());
    }
    // The student's own recording: the logger's .bin of an accelerometer or magnetometer.
    let own = altered("mag-design", &["data"], json!({"source": "recording"})).unwrap();
    assert_eq!(own.data, DataSource::Recording);
    let e = altered("gyro-basic", &["data"], json!({"source": "recording"})).unwrap_err();
    assert_eq!((e.code(), e.field()), ("exercise.bad_value", "data.source"), "{e}");
    // pitch needs its record, and nothing else takes one.
    let e = altered("acc-g", &["quantities", "12", "record"], serde_json::Value::Null).unwrap_err();
    assert_eq!(e.field(), "quantities[12].record");
    let e = altered("acc-basic", &["quantities", "0", "record"], json!(3)).unwrap_err();
    assert_eq!(e.field(), "quantities[0].record");
    let e = parse_text("[1, 2]").unwrap_err();
    assert_eq!(e.code(), "exercise.wrong_type");
    for good in
        ["http://127.0.0.1:8080", "https://course.example.edu", "http://[::1]:3000", "https://localhost"]
    {
        let ok = altered("acc-basic", &["origin"], json!(good)).unwrap();
        assert_eq!(ok.origin.as_deref(), Some(good));
    }
    for bad in [
        "https://",
        "https://:",
        "https://[",
        "https://a..b",
        "https://a:99999x",
        "ftp://a",
        "https://a/",
        "https://a:",
    ] {
        let e = altered("acc-basic", &["origin"], json!(bad)).unwrap_err();
        assert_eq!(e.field(), "origin", "{bad}");
    }
}

#[test]
fn an_empty_key_is_named() {
    // The fuzzer's finding (fuzz/fuzz_targets/exercise.rs): a key "" gave an empty field.
    let e = parse_text(r#"{"id": "week8", "": {}, "quatities": []}"#).unwrap_err();
    assert_eq!((e.code(), e.field()), ("exercise.unknown_field", "(empty)"));
    let e = altered("acc-basic", &["title", ""], serde_json::json!("x")).unwrap_err();
    assert_eq!(e.field(), "title.(empty)");
}

#[test]
fn the_seed_is_fnv1a_of_the_exercise_and_the_student() {
    // FNV-1a 64 of "acc-basic\n2024001", by the reference definition (Python: h ^= b;
    // h = h * 0x100000001b3 mod 2^64 from 0xcbf29ce484222325).
    assert_eq!(student_seed("acc-basic", "2024001"), 0xc1d4_c697_472c_d9f0);
    assert_eq!(student_seed("acc-basic", "  2024001 "), student_seed("acc-basic", "2024001"));
    assert_ne!(student_seed("acc-g", "2024001"), student_seed("acc-basic", "2024001"));
}

fn answers_of(values: &BTreeMap<String, f64>, exercise: &Exercise) -> BTreeMap<String, String> {
    exercise
        .quantities
        .iter()
        .filter_map(|q| Some((q.name.clone(), format!("{}", values.get(&q.name)?))))
        .collect()
}

fn causes(grade: &Grade) -> Vec<(String, Option<Cause>, bool)> {
    grade.answers.iter().map(|v| (v.quantity.clone(), v.cause, v.correct)).collect()
}

#[test]
fn right_answers_pass_and_each_known_mistake_is_named() {
    for (id, _) in BUILTIN {
        let exercise = builtin_exercise(id);
        // The whole IMU's fits take seconds in a debug build: one student (more below).
        let students: &[&str] =
            if id == "gyro-basic" { &["2024001"] } else { &["2024001", "li.wei", "学生7"] };
        for &student in students {
            let data = student_data(&exercise, student).unwrap();
            let expected = expected(&exercise, &data).unwrap();
            // The lab's own numbers, rounded as a student would write them.
            let right: BTreeMap<String, String> =
                expected.values.iter().map(|(k, v)| (k.clone(), format!("{v:.5e}"))).collect();
            let g = grade_with(&exercise, &data, &expected, &right);
            assert_eq!(g.score, g.total, "{id} {student}: {:?}", causes(&g));
            for (cause, values) in &expected.mistakes {
                let g = grade_with(&exercise, &data, &expected, &answers_of(values, &exercise));
                let answered: Vec<_> = g.answers.iter().filter(|v| v.value.is_some()).collect();
                // Every answer this mistake gives is right (it changes nothing there) or put down to it.
                // Two mistakes can give the same number within the tolerance (the attitude's
                // K (x − b) and the data not undone move an angle alike): the first is named.
                let alike = |v: &&Verdict| {
                    expected.mistakes.iter().any(|(c, m)| {
                        Some(*c) == v.cause
                            && m.get(&v.quantity)
                                .is_some_and(|a| (a - values[&v.quantity]).abs() <= 2.0 * v.tolerance)
                    })
                };
                assert!(
                    answered.iter().all(|v| v.correct || v.cause == Some(*cause) || alike(v)),
                    "{id} {student} {cause:?}: {:?}",
                    causes(&g)
                );
                assert!(
                    answered.iter().any(|v| v.cause.is_some()),
                    "{id} {student} {cause:?}: {:?}",
                    causes(&g)
                );
                for v in answered.iter().filter(|v| !v.correct) {
                    assert!(v.note.code.starts_with("exercise.cause.") && !v.note.zh.is_empty());
                }
            }
        }
    }
}

#[test]
fn the_mistakes_the_course_names_are_all_recognised() {
    let exercise = builtin_exercise("acc-basic");
    let data = student_data(&exercise, "2024001").unwrap();
    let expected = expected(&exercise, &data).unwrap();
    let e = |k: &str| expected.values[k];
    let mut answers = BTreeMap::new();
    answers.insert("b_x".to_string(), format!("{:.4}", -e("b_x")));
    answers.insert("b_y".to_string(), format!("{:.4}", e("K_y")));
    answers.insert("K_x".to_string(), format!("{:.5}", e("K_x") / 9.8));
    answers.insert("K_y".to_string(), "0,99".to_string());
    let g = grade_with(&exercise, &data, &expected, &answers);
    let by = |q: &str| g.answers.iter().find(|v| v.quantity == q).unwrap();
    assert_eq!(by("b_x").cause, Some(Cause::Sign));
    assert_eq!(by("b_y").cause, Some(Cause::Swapped));
    assert_eq!(by("K_x").cause, Some(Cause::GOne));
    assert_eq!(by("K_y").note.code, "exercise.not_a_number");
    assert_eq!(by("K_z").note.code, "exercise.no_answer");
    assert_eq!(g.score, 0);
    // Not undone: the fit of the data as logged differs by more than the tolerances.
    let (_, logged) = expected.mistakes.iter().find(|(c, _)| *c == Cause::NotUndone).unwrap();
    let g = grade_with(&exercise, &data, &expected, &answers_of(logged, &exercise));
    assert!(g
        .answers
        .iter()
        .filter(|v| v.quantity.starts_with('b'))
        .all(|v| v.cause == Some(Cause::NotUndone)));
    // The magnetometer's b in gauss.
    let mag = builtin_exercise("mag-design");
    let data = student_data(&mag, "2024001").unwrap();
    let expected = super::expected(&mag, &data).unwrap();
    let answers: BTreeMap<String, String> =
        [("b_z".to_string(), format!("{:.4}", expected.values["b_gauss_z"]))].into_iter().collect();
    let g = grade_with(&mag, &data, &expected, &answers);
    assert_eq!(g.answers.iter().find(|v| v.quantity == "b_z").unwrap().cause, Some(Cause::Gauss));
}

#[test]
fn each_student_has_a_board_of_their_own() {
    let exercise = builtin_exercise("acc-basic");
    let a = student_data(&exercise, "2024001").unwrap();
    let b = student_data(&exercise, "2024002").unwrap();
    assert_ne!(a.bin, b.bin);
    assert_eq!(a.bin, student_data(&exercise, "2024001").unwrap().bin);
    assert!(a.params.contains("CAL_ACC0_XOFF") && a.params.starts_with("# Onboard parameters"));
    assert_eq!(a.cal.len(), 6);
    // The logger kept the course's 10 feature points.
    assert_eq!(crate::capture::logged_points(&a.samples).len(), 10);
    assert_eq!(student_data(&exercise, "  ").unwrap_err().code(), "exercise.no_student");
}

/// The gyroscope's σ of the bias: the still records' noise over their number (the session's
/// σ = 0.003 rad/s, about 7000 still records), which the fit does not report (the bias is
/// not fitted but averaged).
const GYRO_BIAS_SIGMA: f64 = 0.003 / 80.0;

#[test]
fn a_students_session_gives_back_their_own_gyroscope_and_each_mistake_is_named() {
    let exercise = builtin_exercise("gyro-basic");
    let data = student_data(&exercise, "li.wei").unwrap();
    assert_eq!((data.extension, data.params.as_str(), data.cal.len()), ("csv", "", 0));
    // The table tab 5 and `calib fit gyro` read: time and both sensors, at 100 Hz.
    let loaded = crate::io::input::load(&data.bin).unwrap();
    assert_eq!((loaded.samples.fields, loaded.samples.rate_hz()), (6, Some(100.0)));
    let truth = data.imu_truth.unwrap().gyro;
    let out =
        crate::experiment::calibrate_imu_tables(&loaded.samples, None, None, &Default::default()).unwrap();
    let fit = &out.gyro;
    let want = truth.values();
    for (i, name) in fit.param_names.iter().enumerate() {
        let s = fit.sigma[i].unwrap();
        assert!(
            (fit.params[i] - want[i]).abs() < 3.0 * s,
            "{name}: {} ± {s} against {}",
            fit.params[i],
            want[i]
        );
    }
    for i in 0..3 {
        let b = fit.model.bias[i];
        assert!((b - truth.bias[i]).abs() < 3.0 * GYRO_BIAS_SIGMA, "b{i}: {b} against {}", truth.bias[i]);
    }
    // The tolerances hold the fit's own scatter several times over (documented in the file's
    // module docs): K's σ is 1–4·10⁻⁴.
    for q in &exercise.quantities {
        let sigma = if q.name.starts_with("bg_") {
            GYRO_BIAS_SIGMA
        } else {
            let k = fit.param_names.iter().position(|n| *n == format!("k{}", &q.name[3..])).unwrap();
            fit.sigma[k].unwrap()
        };
        assert!(q.tolerance >= 3.0 * sigma, "{}: ±{} against σ {sigma}", q.name, q.tolerance);
    }

    let expected = expected(&exercise, &data).unwrap();
    for (i, a) in ["x", "y", "z"].iter().enumerate() {
        assert_eq!(expected.values[&format!("bg_{a}")], fit.model.bias[i]);
        assert_eq!(expected.values[&format!("Kg_{a}")], fit.model.scale[i]);
    }
    let e = |k: &str| expected.values[k];
    let raw = &expected.mistakes.iter().find(|(c, _)| *c == Cause::AccNotCalibrated).unwrap().1;
    // The raw accelerometer's directions move K by far more than the tolerance on some axis.
    let moved = ["Kg_x", "Kg_y", "Kg_z"]
        .into_iter()
        .max_by(|a, b| (raw[*a] - e(a)).abs().total_cmp(&(raw[*b] - e(b)).abs()))
        .unwrap();
    assert!((raw[moved] - e(moved)).abs() > 2.0 * exercise.quantity(moved).unwrap().tolerance);
    let mut answers = BTreeMap::new();
    answers.insert("bg_x".to_string(), format!("{:.5}", e("bg_x").to_degrees()));
    answers.insert("bg_y".to_string(), format!("{:.6}", -e("bg_y")));
    answers.insert("bg_z".to_string(), format!("{:.6}", e("bg_z")));
    answers.insert(moved.to_string(), format!("{:.5}", raw[moved]));
    let g = grade_with(&exercise, &data, &expected, &answers);
    let by = |q: &str| g.answers.iter().find(|v| v.quantity == q).unwrap();
    assert_eq!(by("bg_x").cause, Some(Cause::Degrees), "{:?}", by("bg_x").note);
    assert_eq!(by("bg_y").cause, Some(Cause::Sign));
    assert_eq!(by("bg_y").note.code, "exercise.cause.gyro_sign");
    assert!(by("bg_y").note.en.contains("CAL_GYRO0_*OFF is −b") && by("bg_y").note.zh.contains("符号相反"));
    assert!(by("bg_x").correct.eq(&false) && by("bg_x").note.en.contains("rad/s"));
    assert!(by("bg_z").correct);
    assert_eq!(by(moved).cause, Some(Cause::AccNotCalibrated), "{:?}", by(moved).note);
    assert!(
        by(moved).note.en.contains("calibrate the accelerometer first")
            && by(moved).note.zh.contains("先标定加速度计")
    );
    assert_eq!(g.score, 1);
}

#[test]
fn each_student_has_an_imu_of_their_own() {
    let exercise = builtin_exercise("gyro-basic");
    let a = student_data(&exercise, "2024001").unwrap();
    let b = student_data(&exercise, "2024002").unwrap();
    let (ta, tb) = (a.imu_truth.unwrap(), b.imu_truth.unwrap());
    assert_ne!(ta, tb);
    assert_ne!(a.bin, b.bin);
    assert_eq!(a.bin, student_data(&exercise, "2024001").unwrap().bin);
    // Within the documented ranges.
    for t in [ta, tb] {
        for i in 0..3 {
            let (k, bias) = ((t.gyro.scale[i] - 1.0).abs(), t.gyro.bias[i].abs());
            assert!((0.005..=0.03).contains(&k) && (0.005..=0.03).contains(&bias), "{t:?}");
            assert!(
                (0.01..=0.04).contains(&(t.acc_scale[i] - 1.0).abs())
                    && (0.05..=0.35).contains(&t.acc_bias[i].abs())
            );
            assert!(t.acc_misalignment[i].abs() <= 0.01);
            for j in (0..3).filter(|j| *j != i) {
                assert!(t.gyro.transform[i][j].abs() <= 0.015);
            }
        }
    }
    // The built-in session keeps its fixed truth.
    assert_eq!(crate::simulate::ImuSimOptions::default().truth.gyro, crate::simulate::gyro_truth());
}

/// acc-basic with the exercise's own mistakes: K fitted to g = 10, b_x in mm/s².
fn with_own_mistakes() -> Exercise {
    let mut tree: serde_json::Value = serde_json::from_str(builtin("acc-basic").unwrap()).unwrap();
    tree["mistakes"] = serde_json::json!([
        {"id": "g_ten", "text": {"en": "the fit to g = 10: use 9.8", "zh": "以 g = 10 拟合：请用 9.8"}, "g": 10, "quantities": ["K_x", "K_y", "K_z"]},
        {"id": "milli", "text": {"en": "b in mm/s²", "zh": "b 的单位是 mm/s²"}, "factor": 1000, "quantities": ["b_x"]},
        {"id": "px4_way", "text": {"en": "undone as PX4 does", "zh": "按 PX4 的方式撤销"}, "undo": "px4"}
    ]);
    parse_text(&tree.to_string()).unwrap()
}

#[test]
fn an_exercise_names_its_own_mistakes() {
    let ex = with_own_mistakes();
    assert_eq!(ex.mistakes.len(), 3);
    assert_eq!(ex.mistakes[0].rule, MistakeRule::G(10.0));
    assert_eq!(ex.mistakes[2].quantities.len(), ex.quantities.len());
    let data = student_data(&ex, "2024001").unwrap();
    let e = expected(&ex, &data).unwrap();
    let mut answers: BTreeMap<String, String> = ["K_x", "K_y", "K_z", "b_x", "b_y", "b_z"]
        .iter()
        .map(|q| (q.to_string(), format!("{}", e.values[*q])))
        .collect();
    answers.insert("K_x".into(), format!("{}", e.values["K_x"] * 10.0 / 9.8));
    answers.insert("b_x".into(), format!("{}", e.values["b_x"] * 1000.0));
    let g = grade_with(&ex, &data, &e, &answers);
    let by = |q: &str| g.answers.iter().find(|v| v.quantity == q).unwrap();
    assert_eq!((by("K_x").cause, by("K_x").mistake.as_deref()), (Some(Cause::Exercise), Some("g_ten")));
    assert!(by("K_x").note.en.ends_with(": the fit to g = 10: use 9.8"), "{}", by("K_x").note.en);
    assert!(by("K_x").note.zh.ends_with("：以 g = 10 拟合：请用 9.8"));
    assert_eq!(by("K_x").note.code, "exercise.cause.declared");
    assert_eq!(by("b_x").mistake.as_deref(), Some("milli"));
    assert!(by("K_y").correct && by("b_y").correct);
    // The class counts them by name.
    let report = ClassReport::new(&ex, vec![(2, g)]);
    let k_x = &report.per_quantity[0];
    assert_eq!((k_x.mistakes[0].name(), k_x.mistakes[0].count), ("g_ten", 1));
}

#[test]
fn a_bad_own_mistake_is_named_by_its_field() {
    use serde_json::json;
    let cases = [
        (json!([{"id": "sign", "text": {"en": "a", "zh": "b"}, "factor": 2}]), "mistakes[0].id"),
        (json!([{"id": "m", "text": {"en": "a", "zh": "b"}, "factor": 2, "g": 9}]), "mistakes[0]"),
        (
            json!([{"id": "m", "text": {"en": "a", "zh": "b"}, "factor": 2, "quantities": ["pitch"]}]),
            "mistakes[0].quantities[0]",
        ),
        (json!([{"id": "m", "text": {"en": "a"}, "factor": 2}]), "mistakes[0].text.zh"),
        (json!([{"id": "m", "text": {"en": "a", "zh": "b"}, "undo": "later"}]), "mistakes[0].undo"),
        (
            json!([{"id": "m", "text": {"en": "a", "zh": "b"}, "factor": 2}, {"id": "m", "text": {"en": "a", "zh": "b"}, "factor": 3}]),
            "mistakes[1].id",
        ),
    ];
    for (mistakes, field) in cases {
        let e = altered("acc-basic", &["mistakes"], mistakes).unwrap_err();
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().contains(field) && e.zh().contains(field), "{e}");
    }
    let e =
        altered("mag-design", &["mistakes"], json!([{"id": "m", "text": {"en": "a", "zh": "b"}, "g": 10}]))
            .unwrap_err();
    assert_eq!(e.field(), "mistakes[0].g");
}

#[test]
fn grading_data_give_every_expected_value_and_mistake_bit_for_bit() {
    for id in ["acc-basic", "acc-g"] {
        let exercise = builtin_exercise(id);
        for k in 0..10 {
            let student = format!("2024{k:03}");
            let full = expected(&exercise, &student_data(&exercise, &student).unwrap()).unwrap();
            let light = expected(&exercise, &student_data_to_grade(&exercise, &student).unwrap()).unwrap();
            assert_eq!(format!("{full:?}"), format!("{light:?}"), "{id} {student}");
        }
    }
}

#[test]
fn grading_works_out_only_what_the_answers_need_and_says_the_same() {
    let exercise = builtin_exercise("acc-basic");
    let data = student_data(&exercise, "2024007").unwrap();
    // Grading writes no .bin, and draws only the noise the answers depend on.
    let light = student_data_to_grade(&exercise, "2024007").unwrap();
    assert!(light.bin.is_empty() && !data.bin.is_empty());
    assert_eq!(light.samples.len(), data.samples.len());
    assert_ne!(light.samples, data.samples);
    let full = expected(&exercise, &data).unwrap();
    let text = |v: f64| format!("{v}");
    let right: BTreeMap<String, String> = full.values.iter().map(|(k, &v)| (k.clone(), text(v))).collect();
    let mut not_undone = right.clone();
    let logged = &full.mistakes.iter().find(|(c, _)| *c == Cause::NotUndone).unwrap().1;
    not_undone.insert("b_x".to_string(), text(logged["b_x"]));
    let mut blank = BTreeMap::new();
    blank.insert("K_x".to_string(), "abc".to_string());
    for answers in [right.clone(), not_undone, blank] {
        let lazy = expected_for(&exercise, &light, &answers).unwrap();
        let (a, b) =
            (grade_with(&exercise, &data, &full, &answers), grade_with(&exercise, &light, &lazy, &answers));
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        if answers.get("b_x") != right.get("b_x") && answers.len() > 1 {
            assert_eq!(b.answers.iter().find(|v| v.quantity == "b_x").unwrap().cause, Some(Cause::NotUndone));
        }
    }
    // A right sheet (or one with no numbers) needs no mistake's fit.
    assert!(expected_for(&exercise, &light, &right).unwrap().mistakes.is_empty());
    assert_eq!(grade_with(&exercise, &data, &full, &right).score, exercise.quantities.len());
}
