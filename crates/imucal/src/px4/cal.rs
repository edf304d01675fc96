//! PX4's calibration parameters as types: what each sensor's `CAL_*` hold, their names,
//! reading them from a parameter set and writing a fit as them.

use std::collections::BTreeMap;
use std::str::FromStr;
use ts_rs::TS;

use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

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

    pub(super) fn check_scale(&self, instance: u8) -> Result<(), Px4Error> {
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

pub(super) fn check_scale(scale: &[f64; 3], names: &[String]) -> Result<(), Px4Error> {
    for (s, name) in scale.iter().zip(names) {
        if *s == 0.0 {
            return Err(Px4Error::ZeroScale { name: name.clone() });
        }
    }
    Ok(())
}
