//! `calib fit … --plot DIR`: the SVG files exist and their markers are the fit's points,
//! read back against `--json`'s residuals and history. The course recordings come from
//! `../shared/course-data` or `$COURSE_DATA` (loudly skipped when absent; a failure under CI).
#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

mod common;
use common::{course, nums};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("calib-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `calib` with `args` and `--json`, returning the report.
fn fit_json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(args)
        .arg("--json")
        .env_remove("LANG")
        .output()
        .unwrap();
    assert!(out.status.success(), "calib failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The `cx`, `cy` of every `<circle>` whose `key` attribute is `color`.
fn circles(svg: &str, key: &str, color: &str) -> Vec<(f64, f64)> {
    let field = |tag: &str, name: &str| -> String {
        let tag = format!(" {tag}");
        let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[start..start + tag[start..].find('"').unwrap()].to_string()
    };
    svg.split("<circle ")
        .skip(1)
        .map(|rest| &rest[..rest.find("/>").unwrap()])
        .filter(|tag| field(tag, key) == color)
        .map(|tag| (field(tag, "cx").parse().unwrap(), field(tag, "cy").parse().unwrap()))
        .collect()
}

/// The largest miss in pixels of the least-squares line `pixel = a value + c`, and `a`.
fn affine(values: &[f64], pixels: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let (mv, mp) = (values.iter().sum::<f64>() / n, pixels.iter().sum::<f64>() / n);
    let cov: f64 = values.iter().zip(pixels).map(|(v, p)| (v - mv) * (p - mp)).sum();
    let var: f64 = values.iter().map(|v| (v - mv).powi(2)).sum();
    let a = cov / var;
    (a, values.iter().zip(pixels).map(|(v, p)| (mp + a * (v - mv) - p).abs()).fold(0.0, f64::max))
}

#[test]
fn fit_acc_plot_writes_the_fits_residuals_and_iterations() {
    let Some(file) = course("e_acc1_A.bin") else { return };
    let dir = out_dir("acc");
    let args = [
        "fit",
        "acc",
        file.to_str().unwrap(),
        "--cal-off=-0.006,-0.265,-0.136",
        "--cal-scale",
        "0.992,0.999,0.994",
        "--plot",
        dir.to_str().unwrap(),
    ];
    let v = fit_json(&args);
    for name in ["residuals.svg", "index.svg", "series.svg"] {
        assert!(dir.join(name).exists(), "{name} not written");
    }
    assert!(!dir.join("sphere.svg").exists(), "no sphere for the accelerometer");

    // Residuals: 10 hollow markers before, 10 filled after, and their rows are the JSON's
    // residuals through one linear axis.
    let svg = std::fs::read_to_string(dir.join("residuals.svg")).unwrap();
    let before = circles(&svg, "stroke", "#D6604D");
    let after = circles(&svg, "fill", "#2166AC");
    assert_eq!((before.len(), after.len()), (10, 10));
    let values: Vec<f64> = nums(&v["report"]["residuals_before"])
        .into_iter()
        .chain(nums(&v["report"]["residuals_after"]))
        .collect();
    assert_eq!(values.len(), 20);
    let rows: Vec<f64> = before.iter().chain(&after).map(|p| p.1).collect();
    let (slope, miss) = affine(&values, &rows);
    assert!(slope < 0.0 && miss <= 1.0, "rows are not the residuals: slope {slope}, miss {miss} px");
    assert!(svg.contains("‖h‖ − g (m/s²)"));

    // Index: a point per LM iteration, on a log axis of the JSON's costs.
    let svg = std::fs::read_to_string(dir.join("index.svg")).unwrap();
    let costs: Vec<f64> =
        v["report"]["history"].as_array().unwrap().iter().map(|it| it["cost"].as_f64().unwrap()).collect();
    let points = circles(&svg, "fill", "#2166AC");
    assert_eq!(points.len(), costs.len());
    let logs: Vec<f64> = costs.iter().map(|c| c.log10()).collect();
    let (slope, miss) = affine(&logs, &points.iter().map(|p| p.1).collect::<Vec<_>>());
    assert!(slope < 0.0 && miss <= 1.0, "index rows: slope {slope}, miss {miss} px");
    assert!(svg.contains("LM iteration") && svg.contains("cost ((m/s²)²)"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fit_mag_plot_adds_the_sphere_and_px4s_residuals() {
    let Some(file) = course("e3_m_A.bin") else { return };
    let dir = out_dir("mag");
    let v = fit_json(&["fit", "mag", file.to_str().unwrap(), "--plot", dir.to_str().unwrap()]);
    for name in ["residuals.svg", "index.svg", "sphere.svg", "series.svg"] {
        assert!(dir.join(name).exists(), "{name} not written");
    }
    let points = v["report"]["points"].as_u64().unwrap() as usize;
    let svg = std::fs::read_to_string(dir.join("sphere.svg")).unwrap();
    let shown = circles(&svg, "fill", "#2166AC").len();
    assert_eq!(shown, points.min(imucal_plot::thin::MAX_CLOUD), "one marker per point after the fit");
    let svg = std::fs::read_to_string(dir.join("residuals.svg")).unwrap();
    assert!(svg.contains("gauss, normalised") && svg.contains("PX4"));
    std::fs::remove_dir_all(&dir).ok();
}
