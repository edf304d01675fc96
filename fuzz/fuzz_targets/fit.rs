//! The fit on arbitrary finite point sets, all four models, both starts. At most 48 points
//! and 60 iterations, so a run is bounded; it must return Ok or Err, never panic or hang.
#![no_main]
use imucal::fit::{fit, FitOptions, Start};
use imucal::fit::model::ModelKind;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

const MAX_POINTS: usize = 48;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let model = match mode % 4 {
        0 => ModelKind::Diag,
        1 => ModelKind::Seed,
        2 => ModelKind::Sym,
        _ => ModelKind::Tri,
    };
    let target = if mode & 0x04 != 0 { 1.0 } else { 9.8 };
    // Coordinates as f64 (any finite value) or as i16 scaled to a plausible sensor range, so
    // both wild and realistic sets are explored.
    let coords: Vec<f64> = if mode & 0x08 != 0 {
        rest.chunks_exact(8)
            .filter_map(|c| c.try_into().ok().map(f64::from_le_bytes))
            .filter(|v| v.is_finite())
            .collect()
    } else {
        rest.chunks_exact(2)
            .filter_map(|c| c.try_into().ok().map(i16::from_le_bytes))
            .map(|v| f64::from(v) / 1000.0)
            .collect()
    };
    let points: Vec<Vector3<f64>> =
        coords.chunks_exact(3).take(MAX_POINTS).map(|c| Vector3::new(c[0], c[1], c[2])).collect();
    let mut options = FitOptions::new(model, target);
    options.start = if mode & 0x10 != 0 { Start::ClosedForm } else { Start::Given };
    options.lm.max_iterations = 60;
    if let Ok(report) = fit(&points, &options) {
        // A report is only returned with numbers in it.
        assert!(report.params.iter().all(|p| p.is_finite()), "non-finite parameters {:?}", report.params);
    }
});
