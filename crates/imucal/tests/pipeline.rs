//! The pipeline around the fit, through the public API: simulate → log layout → feature
//! points (logged and detected) → undo PX4 → attitude; and the same steps on the course's
//! real accelerometer log.
// Clippy's test allowances (clippy.toml) do not see wasm32's #[wasm_bindgen_test] as a test.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::attitude::{attitude, BiasSign};
use imucal::capture::{detect, logged_points, DetectWarning, DetectorOptions};
use imucal::capture::{Face, MagCapture, MagCaptureOptions};
use imucal::fit::model::{ErrorModel, ModelKind};
use imucal::px4::{undo_acc, undo_mag, AccCal, MagCal, Undo};
use imucal::simulate::{
    simulate_acc, simulate_mag, simulate_stream, AccSimOptions, MagSimOptions, Px4Cal, Simulated, Truth,
    COURSE_POSES,
};
use imucal::Samples;
use nalgebra::Vector3;

const SEED: u64 = 20240607;

fn acc_sim(seed: u64) -> Simulated {
    simulate_acc(seed, &AccSimOptions::default()).expect("default options are valid")
}

fn acc_cal(truth: &Truth) -> AccCal {
    match truth.cal {
        Px4Cal::Acc(cal) => cal,
        Px4Cal::Mag(_) => AccCal::default(),
    }
}

/// The sensor output x = (T K)⁻¹ v − b the truth implies for true vector v, found by
/// solving the truth's forward map (independent of the simulator's own inversion).
fn sensor(truth: &Truth, v: &Vector3<f64>) -> Vector3<f64> {
    let gain = truth.gain();
    gain.lu().solve(v).unwrap_or_else(Vector3::zeros) - Vector3::from(truth.bias)
}

#[test]
fn simulated_log_carries_the_captured_points_in_rows_4_to_6() {
    let sim = acc_sim(SEED);
    assert_eq!(sim.samples.fields, 6);
    assert_eq!(sim.samples.len(), sim.gyro.len());
    assert_eq!(sim.samples.len(), sim.truth_vectors.len());
    let logged = logged_points(&sim.samples);
    assert_eq!(logged, sim.points);
    assert_eq!(logged.len(), 10);
    // Well spread: every pair at least 0.1 g apart, and one point per course pose.
    let g = 9.8;
    for (i, p) in logged.iter().enumerate() {
        for q in &logged[..i] {
            assert!((p.value - q.value).norm() >= 0.1 * g);
        }
    }
    let cal = acc_cal(&sim.truth);
    for (p, pose) in logged.iter().zip(COURSE_POSES) {
        let x = undo_acc(&[p.value], &cal, Undo::Px4)[0];
        let direction = sim.truth.calibrate(&x).normalize();
        assert!((direction - Vector3::from(pose).normalize()).norm() < 0.01, "{direction} vs {pose:?}");
    }
    // Rows 1–3 of the capture record are part of the window the point averages.
    let last = logged[9].index;
    let window: Vector3<f64> = sim.samples.vectors(0)[last - 99..=last].iter().sum::<Vector3<f64>>() / 100.0;
    assert!((window - logged[9].value).norm() < 1e-12);
}

#[test]
fn detection_on_rows_1_to_3_finds_the_same_points() {
    let sim = acc_sim(SEED);
    let stream = sim.samples.vectors(0);
    let options = DetectorOptions::default();
    let with_gyro = detect(&stream, Some(&sim.gyro), &options).expect("valid options");
    assert_eq!(with_gyro.points, sim.points);
    assert!(with_gyro.warnings.is_empty(), "{:?}", with_gyro.warnings);

    // Without the gyro the tilt-rate rule finds the same poses; the windows start a little
    // later, so the means differ by noise only: σ/√100 per axis, 0.002 m/s².
    let blind = detect(&stream, None, &options).expect("valid options");
    assert_eq!(blind.points.len(), 10);
    assert!(blind.warnings.contains(&DetectWarning::NoGyro));
    for (b, p) in blind.points.iter().zip(&sim.points) {
        assert!((b.value - p.value).norm() < 5.0 * 0.02 / 10.0 * 3f64.sqrt(), "{} vs {}", b.value, p.value);
        assert!(b.index >= p.index && b.index < p.index + 100, "{} vs {}", b.index, p.index);
    }
}

#[test]
fn undoing_the_truths_cal_recovers_the_sensor_output() {
    let sim = acc_sim(SEED);
    let cal = acc_cal(&sim.truth);
    let logged = sim.samples.vectors(0);
    let raw = undo_acc(&logged, &cal, Undo::Px4);
    let sigma = sim.truth.noise;
    let residuals: Vec<f64> = raw
        .iter()
        .zip(&sim.truth_vectors)
        .flat_map(|(x, v)| {
            let e = x - sensor(&sim.truth, v);
            [e.x, e.y, e.z]
        })
        .collect();
    let n = residuals.len() as f64;
    let mean = residuals.iter().sum::<f64>() / n;
    let rms = (residuals.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    // The residual is the sensor noise (plus float32 rounding, < 1e-6): RMS σ within 2 %
    // (n ≈ 90 000, the RMS's standard error is σ/√(2n) = 0.24 %), mean within 5 σ/√n.
    assert!((rms / sigma - 1.0).abs() < 0.02, "rms {rms}");
    assert!(mean.abs() < 5.0 * sigma / n.sqrt(), "mean {mean}");
    assert!(residuals.iter().all(|e| e.abs() < 6.0 * sigma));

    // The course convention is off by OFF ∘ (1 − 1/SCALE) on every sample.
    let course = undo_acc(&logged, &cal, Undo::Course);
    for (c, x) in course.iter().zip(&raw).take(1000) {
        for i in 0..3 {
            let expected = cal.off[i] * (1.0 / cal.scale[i] - 1.0);
            assert!((c[i] - x[i] - expected).abs() < 1e-12);
        }
    }

    // The captured points, undone and calibrated with the truth, have norm g to within
    // the noise of a 100-sample mean (σ/10).
    for p in &sim.points {
        let h = sim.truth.calibrate(&undo_acc(&[p.value], &cal, Undo::Px4)[0]);
        assert!((h.norm() - 9.8).abs() < 4.0 * sigma / 10.0, "{}", h.norm());
    }
}

#[test]
fn attitude_of_the_simulated_poses_is_the_poses_angles() {
    let sim = acc_sim(SEED);
    let cal = acc_cal(&sim.truth);
    let points: Vec<Vector3<f64>> = sim.points.iter().map(|p| p.value).collect();
    let raw = undo_acc(&points, &cal, Undo::Px4);
    let model = ErrorModel::new(ModelKind::Diag, [sim.truth.scale, sim.truth.bias].concat()).unwrap();
    let angles = attitude(&raw, &model, BiasSign::Fit);
    // Pose 1 is level; pose 8 is (0.6, 0, −0.8): pitch asin 0.6; pose 7 (0, −0.6, −0.8):
    // roll asin 0.6. Noise of a 100-sample mean: 0.002/9.8 rad.
    let tol = 5.0 * 0.002 / 9.8;
    assert!(angles[0].pitch.abs() < tol && angles[0].roll.abs() < tol);
    assert!((angles[7].pitch - 0.6f64.asin()).abs() < tol && angles[7].roll.abs() < tol);
    assert!((angles[6].roll - 0.6f64.asin()).abs() < tol && angles[6].pitch.abs() < tol);
}

#[test]
fn mag_capture_keeps_40_spaced_samples_per_face() {
    let options = MagCaptureOptions::default();
    let mut capture = MagCapture::new(options).expect("valid options");
    let truth = Truth::course_mag();
    let mags = simulate_stream(3, 6 * 2000, &truth);
    for (k, m) in mags.iter().enumerate() {
        let face = k / 2000;
        let mut acc = Vector3::new(0.3, -0.2, 0.1);
        acc[face / 2] = if face % 2 == 0 { 9.7 } else { -9.7 };
        capture.push(*m, acc);
    }
    assert_eq!(capture.counts(), [40; 6]);
    assert!(capture.is_done());
    let kept = capture.samples();
    assert_eq!(kept.len(), 240);
    for (i, s) in kept.iter().enumerate() {
        assert_eq!(s.face, Face::ALL[s.sample / 2000]);
        for t in &kept[..i] {
            assert!((s.value - t.value).norm() >= 0.04);
        }
    }
    assert_eq!(capture.log().len(), 240);
}

#[test]
fn simulated_mag_log_is_like_the_course_file() {
    let sim = simulate_mag(SEED, &MagSimOptions::default()).expect("default options are valid");
    assert_eq!(sim.samples.fields, 3);
    assert_eq!(sim.samples.len(), 240);
    let logged = sim.samples.vectors(0);
    for (i, m) in logged.iter().enumerate() {
        for other in &logged[..i] {
            assert!((m - other).norm() >= 0.04);
        }
    }
    assert!(matches!(sim.truth.cal, Px4Cal::Mag(_)));
    let cal = match sim.truth.cal {
        Px4Cal::Mag(cal) => cal,
        Px4Cal::Acc(_) => MagCal::default(),
    };
    let raw = undo_mag(&logged, &cal, Undo::Px4).expect("S = I");
    // Calibrated with the truth, every sample has the field strength to within the noise.
    let sigma = sim.truth.noise;
    for (x, v) in raw.iter().zip(&sim.truth_vectors) {
        assert!((x - sensor(&sim.truth, v)).amax() < 6.0 * sigma);
        assert!((sim.truth.calibrate(x).norm() - sim.truth.magnitude).abs() < 6.0 * sigma);
    }
    assert_eq!(sim.truth_vectors.len(), 240);
}

#[test]
fn simulations_are_deterministic_in_the_seed() {
    assert_eq!(acc_sim(5).samples, acc_sim(5).samples);
    assert_ne!(acc_sim(5).samples, acc_sim(6).samples);
    let mag = |seed| simulate_mag(seed, &MagSimOptions::default()).map(|s| s.samples).ok();
    assert_eq!(mag(5), mag(5));
    assert_ne!(mag(5), mag(6));
    let truth = Truth::course_acc();
    assert_eq!(simulate_stream(9, 1000, &truth), simulate_stream(9, 1000, &truth));
    assert_ne!(simulate_stream(9, 1000, &truth), simulate_stream(10, 1000, &truth));
}

#[test]
fn stream_has_the_truths_geometry() {
    let truth = Truth::course_acc();
    let xs = simulate_stream(11, 20_000, &truth);
    // Calibrated, the norms scatter around g by about σ; directions cover the sphere.
    let norms: Vec<f64> = xs.iter().map(|x| truth.calibrate(x).norm()).collect();
    let mean = norms.iter().sum::<f64>() / norms.len() as f64;
    assert!((mean - 9.8).abs() < 5.0 * truth.noise / (norms.len() as f64).sqrt());
    let centroid = xs.iter().map(|x| truth.calibrate(x)).sum::<Vector3<f64>>() / xs.len() as f64;
    // Uniform directions: the centroid's axes have σ = g/√(3n) = 0.04.
    assert!(centroid.amax() < 0.2, "{centroid}");
}

/// The course's old-format float32 log, read directly (fixed 16-byte header).
fn read_course_log(bytes: &[u8]) -> Option<Samples> {
    const HEADER: usize = 16;
    const FIELDS_AT: usize = 12;
    const TYPE_AT: usize = 13;
    const SINGLE: u8 = 2;
    if bytes.get(..8)? != b"MWLOGV01" || *bytes.get(TYPE_AT)? != SINGLE {
        return None;
    }
    let fields = usize::from(*bytes.get(FIELDS_AT)?);
    let values = bytes
        .get(HEADER..)?
        .chunks_exact(4)
        .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
        .collect();
    Some(Samples { fields, values, timestamps_us: None })
}

#[test]
fn course_log_feature_points_and_detection() {
    let Some(bytes) = common::course_file("e_acc1_A.bin") else { return };
    let log = read_course_log(&bytes).expect("the course file is MWLOGV01 float32");
    assert_eq!((log.fields, log.len()), (6, 18353));
    let points = logged_points(&log);
    // Records found with NumPy (nonzero rows 4–6 of the file).
    let at: Vec<usize> = points.iter().map(|p| p.index).collect();
    assert_eq!(at, [372, 2622, 4122, 5722, 7122, 9472, 10872, 13122, 14622, 16122]);
    // Each is the mean of the 100 records ending at it, to float32 precision.
    let stream = log.vectors(0);
    for p in &points {
        let mean = stream[p.index - 99..=p.index].iter().sum::<Vector3<f64>>() / 100.0;
        assert!((mean - p.value).amax() < 1e-5, "{}", p.index);
    }

    // Undone in the course convention with the course's CAL_ACC, the first point is the
    // first column of AccRaw.mat (0.06614386, -0.3012888, -9.95864075; README: exact).
    let cal = AccCal { off: [-0.006, -0.265, -0.136], scale: [0.992, 0.999, 0.994] };
    let first = undo_acc(&[points[0].value], &cal, Undo::Course)[0];
    assert!((first - Vector3::new(0.06614386, -0.3012888, -9.95864075)).amax() < 1e-8);

    // Without a gyro, detection with the course's thresholds finds the ten logged poses,
    // in order, each within 0.01 g of the logger's point (its windows lie elsewhere in the
    // same still periods; the board creeps by up to 0.05 m/s² within some of them).
    let detection = detect(&stream, None, &DetectorOptions::default()).expect("valid options");
    let matched: Vec<Option<usize>> = detection
        .points
        .iter()
        .map(|d| points.iter().position(|p| (p.value - d.value).norm() < 0.098))
        .collect();
    assert_eq!(matched, (0..10).map(Some).collect::<Vec<_>>());
    // The logger itself broke its distance rule: its 7th point is 0.925 m/s² from its 2nd,
    // less than 0.1 g.
    assert!((points[1].value - points[6].value).norm() < 0.1 * 9.8);
}
