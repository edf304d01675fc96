//! PX4's accelerometer and magnetometer calibration parameters, undoing them, and
//! exporting a fitted model back to them.
//!
//! # What PX4 applies
//! PX4 (`src/lib/sensor_calibration/Accelerometer.cpp`, `Magnetometer.cpp`) corrects a raw
//! sensor vector before the board rotation as
//!
//! ```text
//! accelerometer:  corrected = (raw − OFF) ∘ SCALE            (m/s²)
//! magnetometer:   corrected = S (raw − OFF)                  (gauss)
//!                 S = [ XSCALE  XODIAG  YODIAG ]
//!                     [ XODIAG  YSCALE  ZODIAG ]
//!                     [ YODIAG  ZODIAG  ZSCALE ]
//! ```
//!
//! with `OFF = CAL_ACC0_{X,Y,Z}OFF`, `SCALE = CAL_ACC0_{X,Y,Z}SCALE` (and `CAL_MAG0_*`,
//! plus `CAL_MAG0_{X,Y,Z}ODIAG` for the off-diagonals of the symmetric `S`).
//!
//! # Undoing it: two conventions ([`Undo`])
//! * [`Undo::Px4`], the exact inverse: `raw = corrected ⊘ SCALE + OFF` and
//!   `raw = S⁻¹ corrected + OFF`.
//! * [`Undo::Course`], what the course scripts do: `raw = (corrected + OFF) ⊘ SCALE` for
//!   both sensors; the scripts know no `ODIAG`, so this convention ignores it.
//!
//! The two differ by `OFF ∘ (1 − 1/SCALE)`: with the course's `CAL_ACC_OFF` and
//! `CAL_ACC_SCALE` that is below 1e-3 m/s², the fourth decimal of the fitted bias. The
//! course's `AccRaw.mat` is the course convention applied to the feature points of
//! `e_acc1_A.bin`.
//!
//! # Exporting a fit
//! The fit's model is `h = K (x + b)`; PX4's is `(raw − OFF) ∘ SCALE`, so `OFF = −b` and
//! `SCALE = diag K`; for a symmetric gain `S`, `SCALE = diag S` and `ODIAG` its
//! off-diagonals ([`AccCal::from_fit`], [`MagCal::from_fit`], [`MagCal::from_fit_symmetric`]).
//! [`AccCal::to_params`] and [`MagCal::to_params`] give the parameters by name, and
//! [`crate::io::params::write_entries`] writes them as QGroundControl `.params` lines, each
//! the float32 a board stores: the text of the page's export, of `calib params`, and of the
//! values written to a board (the page's "Write to the board", which refuses the models this
//! export cannot represent exactly: see `experiment::board`).

use std::collections::BTreeMap;
use std::str::FromStr;
use ts_rs::TS;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::par;

/// Relative tolerance for accepting a "symmetric" gain: fitted matrices are symmetric to
/// rounding only.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

crate::messages! {
    /// Errors reading or using PX4 calibration parameters.
    #[derive(Debug, Clone, PartialEq)]
    pub enum Px4Error about Calibration impl Error {
        /// None of the instance's parameters is in the set.
        NoParameters { prefix: String } => "px4.no_parameters",
            en: "no {prefix}* parameters in the parameter set; load the vehicle's .params file or enter the calibration by hand",
            zh: "参数集中没有 {prefix}* 参数；请加载飞控的 .params 文件或手动输入校准参数";
        /// Some of the instance's parameters are present, this one is not.
        Missing { name: String } => "px4.missing",
            en: "parameter {name} is missing while other calibration parameters are present; add it (a parameter file from QGroundControl has all of them)",
            zh: "缺少参数 {name}，而其他校准参数存在；请补上（QGroundControl 导出的参数文件包含全部参数）";
        /// A parameter is NaN or infinite.
        NotFinite { name: String, value: f64 } => "px4.not_finite",
            en: "parameter {name} is not a finite number ({value}); correct it in the parameter file",
            zh: "参数 {name} 不是有限数（{value}）；请在参数文件中改正";
        /// A scale is zero, so the calibration cannot be undone.
        ZeroScale { name: String } => "px4.zero_scale",
            en: "scale {name} is zero, so PX4's calibration cannot be undone; check the parameter",
            zh: "比例参数 {name} 为零，无法撤销 PX4 的校准；请检查该参数";
        /// The magnetometer matrix S (SCALE diagonal, ODIAG off-diagonals) has no inverse.
        SingularScale { determinant: f64 } => "px4.singular_scale",
            en: "the magnetometer matrix from CAL_MAG*_SCALE and *_ODIAG is singular (determinant {determinant:e}); check those parameters",
            zh: "由 CAL_MAG*_SCALE 和 *_ODIAG 组成的磁力计矩阵奇异（行列式 {determinant:e}）；请检查这些参数";
        /// A fitted gain passed for export is not symmetric; PX4 can store only symmetric ones.
        NotSymmetric { row: usize, col: usize } => "px4.not_symmetric",
            en: "the gain matrix is not symmetric (entries [{row}][{col}] differ); PX4 stores only a symmetric matrix, fit the symmetric model",
            zh: "增益矩阵不对称（第 [{row}][{col}] 项不相等）；PX4 只能存储对称矩阵，请拟合对称模型";
        /// An undo convention other than `course` or `px4`.
        UnknownUndo { found: String } => "px4.unknown_undo",
            en: "unknown convention {found:?} for undoing PX4's calibration; use \"course\" or \"px4\"",
            zh: "未知的撤销校准方式 {found:?}；请使用 \"course\" 或 \"px4\"";
    }
}

/// How to undo PX4's calibration (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "lowercase")]
pub enum Undo {
    /// The course scripts: `raw = (corrected + OFF) ⊘ SCALE`.
    #[default]
    Course,
    /// PX4's exact inverse: `raw = corrected ⊘ SCALE + OFF`, `raw = S⁻¹ corrected + OFF`.
    Px4,
}

impl FromStr for Undo {
    type Err = Px4Error;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "course" => Ok(Undo::Course),
            "px4" => Ok(Undo::Px4),
            _ => Err(Px4Error::UnknownUndo { found: s.to_owned() }),
        }
    }
}

const AXES: [char; 3] = ['X', 'Y', 'Z'];

/// `CAL_ACC{instance}_XOFF, YOFF, ZOFF, XSCALE, YSCALE, ZSCALE`, in that order.
pub fn acc_param_names(instance: u8) -> [String; 6] {
    names("ACC", instance, &["OFF", "SCALE"])
}

/// `CAL_MAG{instance}_XOFF.., XSCALE.., XODIAG, YODIAG, ZODIAG`, in that order.
pub fn mag_param_names(instance: u8) -> [String; 9] {
    names("MAG", instance, &["OFF", "SCALE", "ODIAG"])
}

fn names<const N: usize>(sensor: &str, instance: u8, kinds: &[&str]) -> [String; N] {
    let mut all = kinds
        .iter()
        .flat_map(|kind| AXES.iter().map(move |axis| format!("CAL_{sensor}{instance}_{axis}{kind}")));
    std::array::from_fn(|_| all.next().unwrap_or_default())
}

/// Looks up all `names`: all present → values; none present → `NoParameters`; some → `Missing`.
fn lookup<const N: usize>(
    map: &BTreeMap<String, f64>,
    names: &[String; N],
    prefix: String,
) -> Result<[f64; N], Px4Error> {
    if names.iter().all(|n| !map.contains_key(n)) {
        return Err(Px4Error::NoParameters { prefix });
    }
    let mut values = [0.0; N];
    for (value, name) in values.iter_mut().zip(names) {
        let v = *map.get(name).ok_or_else(|| Px4Error::Missing { name: name.clone() })?;
        if !v.is_finite() {
            return Err(Px4Error::NotFinite { name: name.clone(), value: v });
        }
        *value = v;
    }
    Ok(values)
}

fn triple(values: &[f64], start: usize) -> [f64; 3] {
    std::array::from_fn(|i| values.get(start + i).copied().unwrap_or(0.0))
}

/// The calibration PX4 applied before a log was recorded, by sensor: what an experiment
/// undoes. `None` for a sensor: PX4 applied none (its defaults).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct Calibration {
    /// `CAL_ACC0_*`.
    pub acc: Option<AccCal>,
    /// `CAL_MAG0_*`.
    pub mag: Option<MagCal>,
}

impl Calibration {
    /// Instance 0's `CAL_ACC0_*` and `CAL_MAG0_*` from a parameter set (a `.params` file, a
    /// log's parameters, the page's fields): each sensor's all or none
    /// ([`AccCal::from_params`], [`MagCal::from_params`]).
    pub fn from_params(map: &BTreeMap<String, f64>) -> Result<Calibration, Px4Error> {
        Ok(Calibration {
            acc: present(AccCal::from_params(map, 0))?,
            mag: present(MagCal::from_params(map, 0))?,
        })
    }
}

/// A sensor's calibration read from a parameter set: `None` when it holds none of them.
fn present<T>(read: Result<T, Px4Error>) -> Result<Option<T>, Px4Error> {
    match read {
        Err(Px4Error::NoParameters { .. }) => Ok(None),
        other => other.map(Some),
    }
}

/// One of PX4's calibration parameters as a form shows it: its name, which of the
/// calibration's triples it belongs to, its axis, and the value that changes nothing.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct CalField {
    /// `CAL_ACC0_XOFF`, …
    pub name: String,
    /// `"off"`, `"scale"` or `"odiag"`: the field of [`AccCal`] or [`MagCal`].
    pub part: &'static str,
    /// 0, 1, 2 for X, Y, Z.
    pub axis: usize,
    /// PX4's default (0 for OFF and ODIAG, 1 for SCALE).
    pub identity: f64,
    /// Whether only a positive value makes sense (a scale).
    pub positive: bool,
}

/// The fields of instance 0's calibration, for the accelerometer or the magnetometer, in
/// PX4's order.
pub fn cal_fields(mag: bool) -> Vec<CalField> {
    let parts: &[(&'static str, f64)] =
        if mag { &[("off", 0.0), ("scale", 1.0), ("odiag", 0.0)] } else { &[("off", 0.0), ("scale", 1.0)] };
    let names: Vec<String> = if mag { mag_param_names(0).to_vec() } else { acc_param_names(0).to_vec() };
    names
        .into_iter()
        .enumerate()
        .map(|(k, name)| {
            let (part, identity) = parts[k / 3];
            CalField { name, part, axis: k % 3, identity, positive: part == "scale" }
        })
        .collect()
}

/// The accelerometer calibration of one instance (`CAL_ACC0_*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct AccCal {
    /// `CAL_ACC0_XOFF, YOFF, ZOFF` (m/s²).
    pub off: [f64; 3],
    /// `CAL_ACC0_XSCALE, YSCALE, ZSCALE`.
    pub scale: [f64; 3],
}

impl Default for AccCal {
    /// PX4's defaults: no offset, unit scale.
    fn default() -> Self {
        AccCal { off: [0.0; 3], scale: [1.0; 3] }
    }
}

impl AccCal {
    /// Reads `CAL_ACC{instance}_*` from a parameter set. Either all six are present, or none
    /// ([`Px4Error::NoParameters`]); a partial set is an error naming the first missing one,
    /// since silently using a default for it would mis-undo the data.
    pub fn from_params(map: &BTreeMap<String, f64>, instance: u8) -> Result<Self, Px4Error> {
        let v = lookup(map, &acc_param_names(instance), format!("CAL_ACC{instance}_"))?;
        Ok(AccCal { off: triple(&v, 0), scale: triple(&v, 3) })
    }

    /// The six parameters, named as in [`acc_param_names`].
    pub fn to_params(&self, instance: u8) -> Vec<(String, f64)> {
        acc_param_names(instance).into_iter().zip(self.off.iter().chain(&self.scale).copied()).collect()
    }

    /// Whether this is PX4's default, which changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == AccCal::default()
    }

    /// Every value finite ([`Px4Error::NotFinite`] names the first that is not).
    pub fn check_finite(&self) -> Result<(), Px4Error> {
        finite(self.off.iter().chain(&self.scale), &acc_param_names(0))
    }

    /// PX4's parameters for a fitted `h = K (x + b)` with diagonal `K = diag(scale)`:
    /// `OFF = −b`, `SCALE = diag K`.
    pub fn from_fit(scale: [f64; 3], bias: [f64; 3]) -> Self {
        AccCal { off: bias.map(|b| -b), scale }
    }

    fn check_scale(&self, instance: u8) -> Result<(), Px4Error> {
        check_scale(&self.scale, &acc_param_names(instance)[3..])
    }
}

/// The magnetometer calibration of one instance (`CAL_MAG0_*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct MagCal {
    /// `CAL_MAG0_XOFF, YOFF, ZOFF` (gauss).
    pub off: [f64; 3],
    /// `CAL_MAG0_XSCALE, YSCALE, ZSCALE`: the diagonal of `S`.
    pub scale: [f64; 3],
    /// `CAL_MAG0_XODIAG = S[0][1]`, `YODIAG = S[0][2]`, `ZODIAG = S[1][2]`.
    pub odiag: [f64; 3],
}

impl Default for MagCal {
    /// PX4's defaults: no offset, `S = I`.
    fn default() -> Self {
        MagCal { off: [0.0; 3], scale: [1.0; 3], odiag: [0.0; 3] }
    }
}

impl MagCal {
    /// Reads `CAL_MAG{instance}_*`: OFF and SCALE all six or none (see
    /// [`AccCal::from_params`]); the three ODIAG all or none, none meaning 0, since older
    /// PX4 versions and the course's parameter lists have no ODIAG.
    pub fn from_params(map: &BTreeMap<String, f64>, instance: u8) -> Result<Self, Px4Error> {
        let names = mag_param_names(instance);
        let prefix = format!("CAL_MAG{instance}_");
        let head: [String; 6] = std::array::from_fn(|i| names[i].clone());
        let odiag: [String; 3] = std::array::from_fn(|i| names[6 + i].clone());
        let v = lookup(map, &head, prefix.clone())?;
        let odiag = match lookup(map, &odiag, prefix) {
            Err(Px4Error::NoParameters { .. }) => [0.0; 3],
            other => other?,
        };
        Ok(MagCal { off: triple(&v, 0), scale: triple(&v, 3), odiag })
    }

    /// The nine parameters, named as in [`mag_param_names`].
    pub fn to_params(&self, instance: u8) -> Vec<(String, f64)> {
        let values = self.off.iter().chain(&self.scale).chain(&self.odiag).copied();
        mag_param_names(instance).into_iter().zip(values).collect()
    }

    /// Whether this is PX4's default, which changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == MagCal::default()
    }

    /// Every value finite ([`Px4Error::NotFinite`] names the first that is not).
    pub fn check_finite(&self) -> Result<(), Px4Error> {
        finite(self.off.iter().chain(&self.scale).chain(&self.odiag), &mag_param_names(0))
    }

    /// The symmetric matrix `S` PX4 multiplies by.
    pub fn matrix(&self) -> Matrix3<f64> {
        let [sx, sy, sz] = self.scale;
        let [xo, yo, zo] = self.odiag;
        Matrix3::new(sx, xo, yo, xo, sy, zo, yo, zo, sz)
    }

    /// PX4's parameters for a fitted `h = K (x + b)` with diagonal `K = diag(scale)`.
    pub fn from_fit(scale: [f64; 3], bias: [f64; 3]) -> Self {
        MagCal { off: bias.map(|b| -b), scale, odiag: [0.0; 3] }
    }

    /// PX4's parameters for a fitted `h = S (x + b)` with a symmetric `S` (`gain[row][col]`):
    /// `SCALE = diag S`, `ODIAG = (S[0][1], S[0][2], S[1][2])`. A gain that is not symmetric
    /// (beyond rounding) is refused: PX4 cannot store it.
    pub fn from_fit_symmetric(gain: [[f64; 3]; 3], bias: [f64; 3]) -> Result<Self, Px4Error> {
        for (row, col) in [(0, 1), (0, 2), (1, 2)] {
            let (a, b) = (gain[row][col], gain[col][row]);
            if (a - b).abs() > SYMMETRY_TOLERANCE * a.abs().max(b.abs()).max(1.0) {
                return Err(Px4Error::NotSymmetric { row, col });
            }
        }
        Ok(MagCal {
            off: bias.map(|b| -b),
            scale: [gain[0][0], gain[1][1], gain[2][2]],
            odiag: [gain[0][1], gain[0][2], gain[1][2]],
        })
    }
}

fn finite<'a>(values: impl Iterator<Item = &'a f64>, names: &[String]) -> Result<(), Px4Error> {
    match values.zip(names).find(|(v, _)| !v.is_finite()) {
        Some((&value, name)) => Err(Px4Error::NotFinite { name: name.clone(), value }),
        None => Ok(()),
    }
}

fn check_scale(scale: &[f64; 3], names: &[String]) -> Result<(), Px4Error> {
    for (s, name) in scale.iter().zip(names) {
        if *s == 0.0 {
            return Err(Px4Error::ZeroScale { name: name.clone() });
        }
    }
    Ok(())
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The course's values for `e_acc1_A.bin` (course-data README).
    fn course_acc() -> AccCal {
        AccCal { off: [-0.006, -0.265, -0.136], scale: [0.992, 0.999, 0.994] }
    }

    fn spread_points() -> Vec<Vector3<f64>> {
        vec![
            Vector3::new(0.07, -0.04, -9.76),
            Vector3::new(9.72, -0.07, -1.2),
            Vector3::new(-6.0, 0.25, -7.7),
        ]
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
        let cal =
            MagCal { off: [0.064, 0.014, -0.053], scale: [0.98, 1.02, 1.0], odiag: [0.01, -0.02, 0.03] };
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
}
