//! Logs beyond the course's two layouts, through the public API: the field roles of the
//! course's 9-field log (accelerometer, gyroscope, two angles, a time counter) and of an
//! imu_tk-like table of raw counts with a time column, and the fits that follow from them.
#![allow(clippy::unwrap_used, clippy::panic)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use std::ops::ControlFlow;

use imucal::experiment::{calibrate_acc, inspect_loaded, inspect_with, PointSource, Request};
use imucal::io::input::{self, Format};
use imucal::io::mwlog::{self, Layout, ValueType};
use imucal::io::roles::Role;
use imucal::px4::Undo;
use imucal::simulate::{counts_table, nine_field_log, Px4Cal, Truth, COUNTS_ROWS};

fn roles_of(i: &imucal::experiment::Inspection) -> Vec<(usize, Role)> {
    i.roles.iter().map(|r| (r.first, r.role)).collect()
}

#[test]
fn the_nine_field_log_is_read_by_its_roles_and_fits_its_accelerometer() {
    let log = nine_field_log(7).unwrap();
    let bytes = mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, &log).unwrap();
    let loaded = input::load(&bytes).unwrap();
    assert_eq!((loaded.format, loaded.samples.fields), (Format::MwlogV01, 9));
    let info = inspect_loaded(&loaded);
    assert_eq!(
        roles_of(&info),
        [(0, Role::Accelerometer), (3, Role::Gyroscope), (6, Role::Other), (7, Role::Other), (8, Role::Time)]
    );
    // The gyroscope is not taken for logged points.
    assert!(info.logged_points.is_empty(), "{} points", info.logged_points.len());
    assert_eq!(info.fields_used.as_ref().map(|c| (c.fields, c.gyro_fields)), Some((0, Some(3))));

    // The fit: fields 1–3, points detected with the gyroscope, PX4's calibration undone.
    let truth = Truth::course_acc();
    let Px4Cal::Acc(_) = truth.cal else { panic!("an accelerometer truth") };
    let request = Request { cal: truth.cal.calibration(), undo: Undo::Px4, ..Request::default() };
    let o = calibrate_acc(&loaded.samples, &request, &mut |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(o.source, PointSource::Detect);
    assert_eq!((o.fields.fields, o.fields.gyro_fields, o.fields.points_fields), (0, Some(3), None));
    assert!(o.fields.note.en.contains("gyroscope in fields 4–6"), "{}", o.fields.note.en);
    assert!(!o.warnings.iter().any(|w| w.code == "features.no_gyro"));
    assert_eq!(o.report.points, 10);
    // σ = 0.02 m/s² averaged over 100 samples and 10 poses: K within 2e-3, b within 0.02.
    for a in 0..3 {
        assert!((o.report.scale[a] - truth.scale[a]).abs() < 2e-3, "K {:?}", o.report.scale);
        assert!((o.report.bias[a] - truth.bias[a]).abs() < 0.02, "b {:?}", o.report.bias);
    }

    // Choosing the gyroscope's fields as points takes them, as asked.
    let chosen = inspect_with(&loaded, Some(0), Some(3)).unwrap();
    assert_eq!(chosen.logged_points.len(), loaded.samples.len());
    let e = inspect_with(&loaded, Some(7), None).unwrap_err();
    assert_eq!(imucal::lang::Bilingual::code(&e), "experiment.fields_out_of_range");
}

#[test]
fn an_imu_tk_like_table_of_counts_is_fitted_in_counts() {
    let t = counts_table(3);
    let loaded = input::load(t.text.as_bytes()).unwrap();
    assert_eq!((loaded.samples.fields, loaded.samples.len()), (3, COUNTS_ROWS));
    assert_eq!(loaded.samples.timestamps_us.as_ref().map(|s| s[1]), Some(10_000));
    assert!(loaded.warnings.iter().any(|w| w.code == "csv.time_column"));
    let info = inspect_loaded(&loaded);
    assert_eq!(roles_of(&info), [(0, Role::Counts)]);

    let o = calibrate_acc(&loaded.samples, &Request { g: t.g, ..Request::default() }, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    assert!(o.fields.raw_counts);
    assert!(o.report.closed_form_start);
    assert_eq!(o.source, PointSource::Detect);
    assert_eq!(o.report.points, 10);
    let note = o.warnings.iter().find(|w| w.code == "check.acc_counts").expect("the counts are named");
    assert!(note.en.contains("(m/s²)/count"), "{}", note.en);
    assert!(!o.warnings.iter().any(|w| w.code == "check.acc_raw_counts"), "{:?}", o.warnings);
    // σ = 3 counts per sample, averaged over 100: 0.3 counts per axis of a ≈ 4,000-count
    // signal, ≈ 1e-4 relative; stated tolerances 10× that: K within 0.1 %, b within 5 counts.
    for a in 0..3 {
        let k = o.report.scale[a];
        assert!((k / t.scale[a] - 1.0).abs() < 1e-3, "K {:?} vs {:?}", o.report.scale, t.scale);
        assert!((o.report.bias[a] - t.bias[a]).abs() < 5.0, "b {:?} vs {:?}", o.report.bias, t.bias);
    }
    assert_ne!(o.report.verdict.level, imucal::fit::Level::Fail, "{:?}", o.report.verdict);
}
