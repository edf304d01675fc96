use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};

use super::*;
use crate::lang::Bilingual;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The course's values for `e_acc1_A.bin` (course-data README).
fn course_acc() -> AccCal {
    AccCal { off: [-0.006, -0.265, -0.136], scale: [0.992, 0.999, 0.994] }
}

fn spread_points() -> Vec<Vector3<f64>> {
    vec![Vector3::new(0.07, -0.04, -9.76), Vector3::new(9.72, -0.07, -1.2), Vector3::new(-6.0, 0.25, -7.7)]
}

fn close(a: &[Vector3<f64>], b: &[Vector3<f64>], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).amax() <= tol)
}

#[test]
fn a_calibration_is_read_by_sensor_from_pxs_names_all_or_none() {
    let acc: BTreeMap<String, f64> = course_acc().to_params(0).into_iter().collect();
    let cal = Calibration::from_params(&acc).unwrap();
    assert_eq!(cal, Calibration { acc: Some(course_acc()), mag: None });
    let mut partial = acc.clone();
    partial.insert("CAL_MAG0_XOFF".into(), 0.1);
    let e = Calibration::from_params(&partial).unwrap_err();
    assert_eq!(e, Px4Error::Missing { name: "CAL_MAG0_YOFF".into() });
    assert!(AccCal::default().is_identity() && !course_acc().is_identity());
    let nan = AccCal { scale: [1.0, f64::NAN, 1.0], ..AccCal::default() };
    assert_eq!(nan.check_finite().unwrap_err().code(), "px4.not_finite");
}

#[test]
fn the_form_fields_are_pxs_names_in_order_with_their_identity() {
    let acc = cal_fields(false);
    let names: Vec<&str> = acc.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, acc_param_names(0).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!((acc[4].part, acc[4].axis, acc[4].identity, acc[4].positive), ("scale", 1, 1.0, true));
    let mag = cal_fields(true);
    assert_eq!(mag.len(), 9);
    assert_eq!((mag[8].name.as_str(), mag[8].part, mag[8].identity), ("CAL_MAG0_ZODIAG", "odiag", 0.0));
}

#[test]
fn px4_undo_inverts_px4_apply() {
    let raw = spread_points();
    let cal = course_acc();
    assert!(close(&undo_acc(&apply_acc(&raw, &cal), &cal, Undo::Px4), &raw, 1e-12));
    let mag = MagCal { off: [0.06, 0.01, -0.05], scale: [1.02, 0.97, 1.01], odiag: [0.02, -0.01, 0.03] };
    let raw: Vec<_> = raw.iter().map(|v| v * 0.05).collect();
    assert!(close(&undo_mag(&apply_mag(&raw, &mag), &mag, Undo::Px4).unwrap_or_default(), &raw, 1e-14));
}

#[test]
fn course_undo_inverts_its_own_forward_model() {
    // The course formula is the exact inverse of corrected = raw ∘ SCALE − OFF.
    let cal = course_acc();
    let raw = spread_points();
    let forward: Vec<_> =
        raw.iter().map(|x| x.component_mul(&Vector3::from(cal.scale)) - Vector3::from(cal.off)).collect();
    assert!(close(&undo_acc(&forward, &cal, Undo::Course), &raw, 1e-12));
}

#[test]
fn conventions_differ_by_off_times_one_minus_inverse_scale() {
    let cal = course_acc();
    let p = spread_points();
    let course = undo_acc(&p, &cal, Undo::Course);
    let exact = undo_acc(&p, &cal, Undo::Px4);
    for (c, e) in course.iter().zip(&exact) {
        for i in 0..3 {
            let expected = cal.off[i] * (1.0 - 1.0 / cal.scale[i]);
            assert!((e[i] - c[i] - expected).abs() < 1e-12);
            // README: the difference is in the fourth decimal, below 1e-3 m/s².
            assert!((e[i] - c[i]).abs() < 1e-3);
        }
    }
    // The z axis (OFF −0.136, SCALE 0.994) differs by 8.2e-4.
    assert!(((exact[0].z - course[0].z) - 8.209e-4).abs() < 1e-6);
}

#[test]
fn mag_course_convention_ignores_odiag_and_matches_px4_without_it() {
    let p: Vec<_> = spread_points().iter().map(|v| v * 0.05).collect();
    let plain = MagCal { off: [0.064, 0.014, -0.053], ..MagCal::default() };
    let course = undo_mag(&p, &plain, Undo::Course).unwrap_or_default();
    let exact = undo_mag(&p, &plain, Undo::Px4).unwrap_or_default();
    assert!(close(&course, &exact, 1e-15));
    let skew = MagCal { odiag: [0.1, 0.0, 0.0], ..plain };
    assert_eq!(undo_mag(&p, &skew, Undo::Course), Ok(course));
}

#[test]
fn singular_and_zero_scales_are_errors() {
    let flat = MagCal { scale: [1.0, 1.0, 0.0], ..MagCal::default() };
    let p = spread_points();
    assert!(matches!(undo_mag(&p, &flat, Undo::Px4), Err(Px4Error::SingularScale { .. })));
    assert!(matches!(undo_mag(&p, &flat, Undo::Course), Err(Px4Error::ZeroScale { .. })));
    // Rank 2 through the off-diagonals: rows (1,1,0), (1,1,0), (0,0,1).
    let rank2 = MagCal { scale: [1.0, 1.0, 1.0], odiag: [1.0, 0.0, 0.0], ..MagCal::default() };
    assert!(matches!(undo_mag(&p, &rank2, Undo::Px4), Err(Px4Error::SingularScale { .. })));
    let zero = AccCal { scale: [1.0, 0.0, 1.0], ..AccCal::default() };
    let mut undone = p.clone();
    let err = try_undo_acc_in_place(&mut undone, &zero, Undo::Px4).err();
    assert_eq!(undone, p, "refused before any point changes");
    assert_eq!(err.as_ref().map(|e| e.code()), Some("px4.zero_scale"));
    assert!(err.map(|e| e.to_string().contains("CAL_ACC0_YSCALE")).unwrap_or(false));
}

#[test]
fn params_round_trip_and_partial_sets_are_refused() {
    let cal = MagCal { off: [0.064, 0.014, -0.053], scale: [0.98, 1.02, 1.0], odiag: [0.01, -0.02, 0.03] };
    let map: BTreeMap<String, f64> = cal.to_params(1).into_iter().collect();
    assert_eq!(map.get("CAL_MAG1_ZODIAG"), Some(&0.03));
    assert_eq!(map.get("CAL_MAG1_YSCALE"), Some(&1.02));
    assert_eq!(MagCal::from_params(&map, 1), Ok(cal));
    assert_eq!(MagCal::from_params(&map, 0), Err(Px4Error::NoParameters { prefix: "CAL_MAG0_".into() }));
    let mut partial = map.clone();
    partial.remove("CAL_MAG1_YOFF");
    assert_eq!(MagCal::from_params(&partial, 1), Err(Px4Error::Missing { name: "CAL_MAG1_YOFF".into() }));
    partial.insert("CAL_MAG1_YOFF".into(), f64::NAN);
    assert_eq!(MagCal::from_params(&partial, 1).err().map(|e| e.code()), Some("px4.not_finite"));

    let acc: BTreeMap<String, f64> = course_acc().to_params(0).into_iter().collect();
    assert_eq!(AccCal::from_params(&acc, 0), Ok(course_acc()));
    assert_eq!(acc_param_names(2)[4], "CAL_ACC2_YSCALE");
}

#[test]
fn export_negates_the_bias_and_undoes_what_the_fit_applies() {
    // A fit h = K (x + b) exported to PX4 must make PX4's correction equal h.
    let (k, b) = ([0.9912, 0.9974, 0.9947], [0.0168, 0.2691, 0.1253]);
    let cal = AccCal::from_fit(k, b);
    let raw = spread_points();
    let h: Vec<_> =
        raw.iter().map(|x| Matrix3::from_diagonal(&Vector3::from(k)) * (x + Vector3::from(b))).collect();
    assert!(close(&apply_acc(&raw, &cal), &h, 1e-12));

    let s = [[1.01, 0.02, -0.01], [0.02, 0.98, 0.03], [-0.01, 0.03, 1.0]];
    let mag = MagCal::from_fit_symmetric(s, [-0.14, -0.03, 0.09]).unwrap_or_default();
    assert_eq!(mag.odiag, [0.02, -0.01, 0.03]);
    let raw: Vec<_> = raw.iter().map(|v| v * 0.05).collect();
    let m = Matrix3::from_fn(|r, c| s[r][c]);
    let h: Vec<_> = raw.iter().map(|x| m * (x + Vector3::new(-0.14, -0.03, 0.09))).collect();
    assert!(close(&apply_mag(&raw, &mag), &h, 1e-12));
    let mut bad = s;
    bad[2][1] = 0.5;
    assert_eq!(MagCal::from_fit_symmetric(bad, [0.0; 3]), Err(Px4Error::NotSymmetric { row: 1, col: 2 }));
}

#[test]
fn undo_parses_and_serialises_lowercase() {
    assert_eq!("px4".parse::<Undo>(), Ok(Undo::Px4));
    assert_eq!(" Course ".parse::<Undo>(), Ok(Undo::Course));
    assert_eq!("matlab".parse::<Undo>().err().map(|e| e.code()), Some("px4.unknown_undo"));
    assert_eq!(serde_json::to_string(&Undo::Px4).ok().as_deref(), Some("\"px4\""));
}
