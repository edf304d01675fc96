//! The catalogue of failures (FAILURES.md): `calib` on every committed fixture, in English
//! and in Chinese, with the exit code, the exact message and what is kept. The expected
//! values live in `crates/imucal/tests/fixtures/catalogue/cases.json`, from which
//! FAILURES.md is rendered; the last test checks that the table says the same. A row marked
//! `stderr` gives its message on stderr and another command's JSON on stdout (calib fit
//! flight falling back to the norm fit).
#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../imucal/tests/fixtures/catalogue")
}

fn cases() -> Vec<Value> {
    let text = std::fs::read_to_string(dir().join("cases.json")).unwrap();
    serde_json::from_str::<Value>(&text).unwrap().as_array().unwrap().clone()
}

fn s<'a>(case: &'a Value, key: &str) -> &'a str {
    case[key].as_str().unwrap_or_else(|| panic!("{key} missing in {case}"))
}

fn run(args: &[String], lang: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_calib"))
        .current_dir(dir())
        .args(args)
        .env_remove("LC_ALL")
        .env_remove("LC_MESSAGES")
        .env("LANG", lang)
        .output()
        .unwrap()
}

/// Every note-like object (`code`, `en`, `zh`) anywhere in the JSON.
fn notes<'a>(v: &'a Value, out: &mut Vec<&'a Value>) {
    match v {
        Value::Object(map) => {
            if map.contains_key("code") && map.contains_key("en") {
                out.push(v);
            }
            map.values().for_each(|x| notes(x, out));
        }
        Value::Array(items) => items.iter().for_each(|x| notes(x, out)),
        _ => {}
    }
}

fn check(case: &Value, out_path: &Path) {
    let name = s(case, "case");
    let fixture = dir().join(s(case, "fixture"));
    let before = std::fs::read(&fixture).unwrap();
    let out = out_path.display().to_string();
    let args: Vec<String> = case["args"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap().replace("{out}", &out).replace("{}", s(case, "fixture")))
        .collect();
    let expected_exit = case["exit"].as_i64().unwrap() as i32;
    for (lang, key) in [("C.UTF-8", "en"), ("zh_CN.UTF-8", "zh")] {
        let o = run(&args, lang);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(expected_exit), "{name} ({lang}): {stderr}");
        let want = s(case, key);
        if expected_exit == 1 {
            // One sentence, nothing on stdout, no half-written output file.
            assert_eq!(stderr, format!("calib: {want}\n"), "{name} ({lang})");
            assert!(o.stdout.is_empty(), "{name}: stdout on failure");
            assert!(!out_path.exists(), "{name}: an output file was written on failure");
            continue;
        }
        let json: Value = serde_json::from_slice(&o.stdout).unwrap();
        if case["stderr"] == true {
            // A reason on stderr, then another command's report (calib fit flight's norm fit).
            assert!(stderr.starts_with(&format!("calib: {want}\n")), "{name} ({lang}): {stderr}");
        } else {
            check_json_message(case, &json, want, key);
        }
        for (pointer, value) in case["keep"].as_object().unwrap() {
            assert_eq!(json.pointer(pointer), Some(value), "{name}: {pointer}");
        }
        if let Some(names) = case.get("unidentifiable") {
            let mut got: Vec<&str> = json["report"]["unidentifiable"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|u| u["parameters"].as_array().unwrap().iter().map(|p| p.as_str().unwrap()))
                .collect();
            got.sort_unstable();
            got.dedup();
            let want: Vec<&str> = names.as_array().unwrap().iter().map(|p| p.as_str().unwrap()).collect();
            assert_eq!(got, want, "{name}: unidentifiable");
            // A failed or doubtful fit is never presented as a pass.
            assert_ne!(json["report"]["verdict"]["level"], "pass", "{name}");
        }
    }
    assert_eq!(std::fs::read(&fixture).unwrap(), before, "{name}: the input file was changed");
}

/// The verdict (`code` "verdict LEVEL", in `report` or, for calib fit flight, at the top) or
/// a note with `code` in the JSON says `want` in the language `key`.
fn check_json_message(case: &Value, json: &Value, want: &str, key: &str) {
    let (name, code) = (s(case, "case"), s(case, "code"));
    if let Some(level) = code.strip_prefix("verdict ") {
        let verdict = json.get("report").map_or(&json["verdict"], |r| &r["verdict"]);
        assert_eq!(verdict["level"], level, "{name}");
        assert_eq!(verdict["reason"][key], want, "{name} ({key})");
        assert!(verdict["reason"]["params"].is_object(), "{name}: a verdict is a note");
    } else {
        let mut found = Vec::new();
        notes(json, &mut found);
        assert!(
            found.iter().any(|n| n["code"] == code && n[key] == want),
            "{name} ({key}): no note {code} saying {want:?} in {found:?}"
        );
    }
}

#[test]
fn every_row_runs_as_the_catalogue_says() {
    let cases = cases();
    assert!(cases.len() >= 25, "{} rows", cases.len());
    let tmp = std::env::temp_dir().join(format!("imucal-catalogue-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    for (i, case) in cases.iter().enumerate() {
        if case["surface"] == "page" {
            continue;
        }
        check(case, &tmp.join(format!("out-{i}.bin")));
    }
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn failures_md_is_the_catalogue() {
    let table =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../FAILURES.md")).unwrap();
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| # ")).collect();
    let cases = cases();
    assert_eq!(rows.len(), cases.len(), "FAILURES.md has {} rows, cases.json {}", rows.len(), cases.len());
    let cell = |t: &str| t.replace('|', "\\|");
    for (i, (row, case)) in rows.iter().zip(&cases).enumerate() {
        let name = s(case, "case");
        assert!(row.starts_with(&format!("| {} | {} | ", i + 1, cell(name))), "row {}: {row}", i + 1);
        for key in ["en", "zh", "kept"] {
            assert!(row.contains(&cell(s(case, key))), "row {} ({name}) lacks its {key} text", i + 1);
        }
        if case["surface"] == "page" {
            assert!(row.contains("*page*"), "row {}: {row}", i + 1);
        } else {
            assert!(row.contains(&format!(" | {} | ", case["exit"])), "row {}: exit code", i + 1);
            assert!(row.contains(&format!("`{}`", s(case, "fixture"))), "row {}: fixture", i + 1);
        }
    }
}
