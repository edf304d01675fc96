//! The shapes the page and `calib` read (issue 10): one message shape, σ per K and b,
//! attitude from the fitted model, refused empty signals, one capture path, PX4 names.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use std::ops::ControlFlow;

use imucal::capture::{LiveSession, Sensor};
use imucal::experiment::{self, ExperimentError, Request};
use imucal::fit::model::ModelKind;
use imucal::fit::{fit, FitOptions, Level};
use imucal::io::{input, params};
use imucal::lang::{Bilingual, Value};
use imucal::mavlink::{Encoder, Message, ScaledImu};
use imucal::simulate;
use imucal::Samples;
use nalgebra::Vector3;

fn no_progress() -> impl FnMut(&imucal::fit::lm::Iteration) -> ControlFlow<()> {
    |_| ControlFlow::Continue(())
}

fn course_cal() -> imucal::px4::Calibration {
    let mut cal = std::collections::BTreeMap::new();
    for (name, v) in [
        ("XOFF", -0.006),
        ("YOFF", -0.265),
        ("ZOFF", -0.136),
        ("XSCALE", 0.992),
        ("YSCALE", 0.999),
        ("ZSCALE", 0.994),
    ] {
        cal.insert(format!("CAL_ACC0_{name}"), v);
    }
    imucal::px4::Calibration::from_params(&cal).unwrap()
}

/// Points on an ellipsoid with an off-diagonal gain, on all six faces.
fn ellipsoid_points() -> Vec<Vector3<f64>> {
    (0..60)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / 60.0;
            let phi = i as f64 * 2.399_963_229_728_653;
            let r = (1.0 - z * z).sqrt();
            let h = 9.8 * Vector3::new(r * phi.cos(), r * phi.sin(), z);
            Vector3::new(h.x * 1.01 + 0.02 * h.y, h.y * 0.99, h.z * 1.02)
                + Vector3::new(0.1, -0.2, 0.05)
                + Vector3::repeat(1e-3 * ((i * 7919) % 13) as f64)
        })
        .collect()
}

#[test]
fn sigma_of_k_and_b_is_named_for_every_model() {
    let pts = ellipsoid_points();
    for kind in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym, ModelKind::Tri] {
        let r = fit(&pts, &FitOptions::new(kind, 9.8)).unwrap();
        let b0 = kind.bias_index();
        for i in 0..3 {
            // sym: σ of S's diagonal (sxx, syy, szz); diag/seed/tri: σ of K's entries.
            assert_eq!(r.scale_sigma[i], r.sigma[i], "{kind}");
            assert_eq!(r.bias_sigma[i], r.sigma[b0 + i], "{kind}");
            assert!(r.scale_sigma[i].is_some() && r.bias_sigma[i].is_some(), "{kind}: {:?}", r.sigma);
        }
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["scale_sigma"].as_array().unwrap().len(), 3);
        assert!(json["bias_sigma"][2].is_number(), "{kind}");
    }
}

#[test]
fn every_message_has_one_shape() {
    let pts = ellipsoid_points();
    let r = fit(&pts, &FitOptions::new(ModelKind::Seed, 9.8)).unwrap();
    let json = serde_json::to_value(&r).unwrap();
    let shape = |n: &serde_json::Value| {
        let o = n.as_object().unwrap();
        assert!(
            o["code"].is_string() && o["en"].is_string() && o["zh"].is_string() && o["params"].is_object(),
            "{n}"
        );
    };
    shape(&json["verdict"]["reason"]);
    let angles = &json["unidentifiable"][0];
    shape(&angles["reason"]);
    assert_eq!(angles["indices"], serde_json::json!([6, 7, 8]));
    assert_eq!(angles["reason"]["code"], "fit.seed_angles");
    assert!(angles["reason"]["params"]["relative_eigenvalue"].is_number());
    // Errors carry the values they quote.
    let e = fit(&pts[..3], &FitOptions::new(ModelKind::Diag, 9.8)).unwrap_err();
    let note = imucal::Note::of(&e);
    assert_eq!(note.params["points"], Value::Number(3.0));
    assert_eq!(note.params["params"], Value::Number(6.0));
}

fn refused(samples: &Samples) -> ExperimentError {
    let req = Request::default();
    let acc = experiment::calibrate_acc(samples, &req, &mut no_progress()).unwrap_err();
    let mag = experiment::calibrate_mag(samples, &req, &mut no_progress()).unwrap_err();
    assert_eq!(acc, mag);
    acc
}

#[test]
fn all_zero_and_constant_logs_are_refused_with_their_own_messages() {
    let zero = Samples { fields: 6, values: vec![0.0; 6 * 400], timestamps_us: None };
    let e = refused(&zero);
    assert_eq!(e.code(), "experiment.all_zero");
    assert!(e.to_string().starts_with("every sample is zero: the sensor recorded nothing"), "{e}");
    assert!(e.zh().starts_with("所有样本都是零：传感器什么也没有记录"), "{}", e.zh());
    let constant = Samples::from_vectors(&vec![Vector3::new(0.25, -0.5, 9.75); 300]);
    let e = refused(&constant);
    assert_eq!(e.code(), "experiment.constant");
    assert!(e.to_string().contains("(0.25, -0.5, 9.75)"), "{e}");
    assert!(e.zh().contains("（0.25, -0.5, 9.75）"), "{}", e.zh());
    // inspect reports the same as a warning, so the page shows it beside the file.
    let bytes = imucal::io::mwlog::write(
        imucal::io::mwlog::Layout::V01,
        0,
        imucal::io::mwlog::ValueType::Single,
        &zero,
    )
    .unwrap();
    let info = experiment::inspect_loaded(&input::load(&bytes).unwrap());
    assert!(info.warnings.iter().any(|n| n.code == "experiment.all_zero"), "{:?}", info.warnings);
    assert!(!info.has_timestamps);
}

#[test]
fn a_binary_log_given_as_parameters_is_named_not_quoted() {
    let log = experiment::sample(false, 1).unwrap().bytes;
    let e = params::read(&log).unwrap_err();
    assert_eq!(e.code(), "params.binary_log");
    assert!(e.to_string().starts_with("this is a binary log (MWLOGV01)"), "{e}");
    assert!(e.zh().starts_with("这是二进制日志（MWLOGV01）"), "{}", e.zh());
    let (tlog, _) = simulate::session_tlog(1, false).unwrap();
    assert!(params::read(&tlog).unwrap_err().to_string().contains("(tlog)"));
    assert_eq!(params::read(b"\x00\x01\x02garbage").unwrap_err().code(), "params.not_text");
    // A malformed text line is quoted short and printable.
    let long = format!("CAL_ACC0_XOFF\u{1b}[31m {}\n", "x".repeat(200));
    let e = params::read(long.as_bytes()).unwrap_err().to_string();
    assert!(!e.contains('\u{1b}') && e.len() < 300, "{e}");
}

#[test]
fn the_simulators_truth_names_its_cal_values_as_px4_does() {
    let truth = experiment::sample(false, 1).unwrap().truth;
    let json = serde_json::to_value(&truth).unwrap();
    assert_eq!(json["cal"]["CAL_ACC0_XOFF"], -0.006);
    assert_eq!(json["cal"]["CAL_ACC0_ZSCALE"], 0.994);
    let mag = serde_json::to_value(experiment::sample(true, 1).unwrap().truth).unwrap();
    assert!(mag["cal"]["CAL_MAG0_XODIAG"].is_number(), "{mag}");
}

/// A session whose first `k` IMU messages are SCALED_IMU, then HIGHRES_IMU: the stream
/// choice matters.
fn mixed_session() -> Vec<u8> {
    let (tlog, _) = simulate::session_tlog(3, false).unwrap();
    let read = imucal::io::tlog::read(&tlog);
    let mut autopilot = Encoder { seq: 0, sysid: 1, compid: 1 };
    let mut out = Vec::new();
    let mut n = 0;
    for f in &read.frames {
        let message = match f.frame.message {
            Message::HighresImu(m) if n < 3000 => {
                n += 1;
                let milli_g =
                    |a: f32| (f64::from(a) / imucal::mavlink::STANDARD_GRAVITY * 1000.0).round() as i16;
                let milli = |w: f32| (f64::from(w) * 1000.0).round() as i16;
                Message::ScaledImu(ScaledImu {
                    time_boot_ms: (m.time_usec / 1000) as u32,
                    xacc: milli_g(m.xacc),
                    yacc: milli_g(m.yacc),
                    zacc: milli_g(m.zacc),
                    xgyro: milli(m.xgyro),
                    ygyro: milli(m.ygyro),
                    zgyro: milli(m.zgyro),
                    xmag: 0,
                    ymag: 0,
                    zmag: 0,
                    temperature: 0,
                })
            }
            other => other,
        };
        out.extend_from_slice(&f.timestamp_us.unwrap_or(0).to_be_bytes());
        out.extend(autopilot.encode(&message));
    }
    out
}

#[test]
fn live_capture_and_calib_capture_write_the_same_bin() {
    let tlog = mixed_session();
    let summary = experiment::capture_recording(&tlog, false).unwrap();
    let from_recording = experiment::capture_bytes(&summary).unwrap();
    let mut live = LiveSession::new(Sensor::Acc).unwrap();
    let serial = imucal::io::tlog::serial_bytes(&imucal::io::tlog::read(&tlog));
    for chunk in serial.chunks(977) {
        live.push(chunk);
    }
    assert_eq!(live.status().stream.map(|s| s.0), Some("HIGHRES_IMU"));
    assert!(summary.kept >= 1 && summary.kept == live.status().points.len());
    assert_eq!(live.log_bytes().unwrap(), from_recording);
    assert_eq!(&from_recording[8..12], &imucal::io::mwlog::UNSET_CLOCK_S.to_le_bytes());
    assert_eq!(summary.recording.stream.map(|s| s.0), Some("HIGHRES_IMU"));
}

#[test]
fn wrong_sensor_is_named_first_on_the_course_files() {
    let (Some(acc), Some(mag)) = (common::course_file("AccRaw.mat"), common::course_file("MagRaw.mat"))
    else {
        return;
    };
    let acc = input::load(&acc).unwrap();
    let mag = input::load(&mag).unwrap();
    let as_mag = experiment::calibrate_mag(&acc.samples, &Request::default(), &mut no_progress()).unwrap();
    let v = &as_mag.report.verdict;
    assert_eq!((v.level, v.reason.code), (Level::Fail, "check.mag_looks_like_acc"));
    assert!(
        v.reason.en.starts_with("these look like accelerometer data (mean norm 9.90 m/s² ≈ g)"),
        "{}",
        v.reason.en
    );
    assert!(v.reason.en.ends_with("fit them as accelerometer data") && v.reason.zh.contains("加速度计"));
    assert_eq!(as_mag.warnings[0].code, "check.mag_looks_like_acc");
    let as_acc = experiment::calibrate_acc(&mag.samples, &Request::default(), &mut no_progress()).unwrap();
    let v = &as_acc.report.verdict;
    assert_eq!((v.level, v.reason.code), (Level::Fail, "check.acc_looks_like_mag"));
    assert!(v.reason.en.starts_with("these look like magnetometer data (mean norm 0.470"), "{}", v.reason.en);
    assert!(v.reason.en.ends_with("fit them as magnetometer data"));
}

#[test]
fn the_course_log_gives_what_the_page_shows() {
    let Some(bin) = common::course_file("e_acc1_A.bin") else { return };
    let loaded = input::load(&bin).unwrap();
    let req = Request { cal: course_cal(), ..Request::default() };
    let o = experiment::calibrate_acc(&loaded.samples, &req, &mut no_progress()).unwrap();
    assert_eq!(o.points.len(), 10);
    assert_eq!(o.point_norms.len(), 10);
    for (p, n) in o.points.iter().zip(&o.point_norms) {
        assert_eq!(*n, Vector3::from(*p).norm());
        assert!((n - 9.8).abs() < 0.5, "{n}");
    }
    // A sym fit is applied whole to the attitude recording, matrix and bias.
    let Some(rotation) = common::course_file("accdata.mat") else { return };
    let rotation = input::load(&rotation).unwrap();
    let sym = experiment::calibrate_acc(
        &loaded.samples,
        &Request { model: ModelKind::Sym, ..req.clone() },
        &mut no_progress(),
    )
    .unwrap();
    let sign = imucal::attitude::BiasSign::Fit;
    let a = experiment::attitude(&rotation.samples, &sym.report.error_model(), sign, None).unwrap();
    let want = imucal::attitude::attitude(&rotation.samples.vectors(0), &sym.report.error_model(), sign);
    assert_eq!(a.pitch[100], want[100].pitch);
    assert_eq!(a.records, 1501);
}

#[test]
fn every_error_says_which_input_it_is_about() {
    use imucal::lang::{About, Note};
    let about = |e: &dyn Bilingual| Note::of(e).about;
    let empty = input::load(b"").unwrap_err();
    assert_eq!(about(&empty), About::File);
    // A wrapped error is about what its inner one is about.
    assert_eq!(about(&ExperimentError::from(empty)), About::File);
    assert_eq!(about(&ExperimentError::Cancelled), About::Fit);
    let cal = imucal::px4::Px4Error::Missing { name: "CAL_ACC0_XOFF".into() };
    assert_eq!(about(&ExperimentError::from(cal)), About::Calibration);
    let lm = imucal::fit::lm::LmError::BadOption {
        option: "p_min",
        problem: imucal::fit::lm::OptionProblem::WrongLength { expected: 6, found: 2 },
    };
    assert_eq!(about(&lm), About::Options);
    let json = serde_json::to_value(Note::of(&input::load(b"").unwrap_err())).unwrap();
    assert_eq!(json["about"], "file");
}
