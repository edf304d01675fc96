//! Undoing PX4's calibration (the two conventions of [`Undo`]) and applying it.

use nalgebra::{Matrix3, Vector3};

use super::cal::{check_scale, mag_param_names, AccCal, MagCal, Px4Error, Undo};
use crate::par;

/// Undoes PX4's accelerometer calibration (see [`Undo`]). A zero scale gives infinities;
/// use [`try_undo_acc_in_place`] to have it refused.
pub fn undo_acc(points: &[Vector3<f64>], cal: &AccCal, undo: Undo) -> Vec<Vector3<f64>> {
    let mut raw = points.to_vec();
    undo_acc_in_place(&mut raw, cal, undo);
    raw
}

/// [`undo_acc`] over the points' own buffer (a 1e6-sample log's is 24 MB).
pub fn undo_acc_in_place(points: &mut [Vector3<f64>], cal: &AccCal, undo: Undo) {
    let off = Vector3::from(cal.off);
    let scale = Vector3::from(cal.scale);
    match undo {
        Undo::Course => par::update(points, |c| (*c + off).component_div(&scale)),
        Undo::Px4 => par::update(points, |c| c.component_div(&scale) + off),
    }
}

/// [`undo_acc_in_place`], refusing a zero scale.
pub fn try_undo_acc_in_place(points: &mut [Vector3<f64>], cal: &AccCal, undo: Undo) -> Result<(), Px4Error> {
    cal.check_scale(0)?;
    undo_acc_in_place(points, cal, undo);
    Ok(())
}

/// PX4's accelerometer correction, `(raw − OFF) ∘ SCALE`.
pub fn apply_acc(raw: &[Vector3<f64>], cal: &AccCal) -> Vec<Vector3<f64>> {
    let off = Vector3::from(cal.off);
    let scale = Vector3::from(cal.scale);
    raw.iter().map(|x| (x - off).component_mul(&scale)).collect()
}

/// Undoes PX4's magnetometer calibration. [`Undo::Px4`] inverts `S` (singular → error);
/// [`Undo::Course`] divides by `SCALE` and ignores `ODIAG`, as the course scripts do
/// (zero scale → error).
pub fn undo_mag(points: &[Vector3<f64>], cal: &MagCal, undo: Undo) -> Result<Vec<Vector3<f64>>, Px4Error> {
    let mut raw = points.to_vec();
    undo_mag_in_place(&mut raw, cal, undo)?;
    Ok(raw)
}

/// [`undo_mag`] over the points' own buffer; on an error the points are unchanged.
pub fn undo_mag_in_place(points: &mut [Vector3<f64>], cal: &MagCal, undo: Undo) -> Result<(), Px4Error> {
    let undo = MagUndo::new(cal, undo)?;
    par::update(points, |c| undo.apply(c));
    Ok(())
}

/// PX4's magnetometer calibration undone one vector at a time ([`undo_mag`]), checked once.
#[derive(Debug, Clone, Copy)]
pub enum MagUndo {
    /// `(c + OFF) / SCALE`, the course scripts' way.
    Course { off: Vector3<f64>, scale: Vector3<f64> },
    /// `S⁻¹ c + OFF`, PX4's exact inverse.
    Px4 { inverse: Matrix3<f64>, off: Vector3<f64> },
}

impl MagUndo {
    /// The undo of `cal`; a zero scale ([`Undo::Course`]) or a singular `S` ([`Undo::Px4`])
    /// is refused.
    pub fn new(cal: &MagCal, undo: Undo) -> Result<MagUndo, Px4Error> {
        let off = Vector3::from(cal.off);
        match undo {
            Undo::Course => {
                check_scale(&cal.scale, &mag_param_names(0)[3..6])?;
                Ok(MagUndo::Course { off, scale: Vector3::from(cal.scale) })
            }
            Undo::Px4 => {
                let s = cal.matrix();
                let determinant = s.determinant();
                // Relative to the scale of S, so a tiny but well-conditioned S is still accepted.
                let size = s.norm().max(f64::MIN_POSITIVE);
                let inverse = s.try_inverse().filter(|_| determinant.abs() > 1e-12 * size.powi(3));
                let inverse = inverse.ok_or(Px4Error::SingularScale { determinant })?;
                Ok(MagUndo::Px4 { inverse, off })
            }
        }
    }

    /// The raw vector behind the calibrated `c`.
    #[inline]
    pub fn apply(&self, c: &Vector3<f64>) -> Vector3<f64> {
        match self {
            MagUndo::Course { off, scale } => (c + off).component_div(scale),
            MagUndo::Px4 { inverse, off } => inverse * c + off,
        }
    }
}

/// PX4's magnetometer correction, `S (raw − OFF)`.
pub fn apply_mag(raw: &[Vector3<f64>], cal: &MagCal) -> Vec<Vector3<f64>> {
    let off = Vector3::from(cal.off);
    let s = cal.matrix();
    raw.iter().map(|x| s * (x - off)).collect()
}
