//! What the data cannot determine: the null directions of the unit-diagonal `JᵀJ`, weakly
//! determined parameters, one-face geometry and the seed's angles; and σ and the
//! correlations of the rest (module docs of [`crate::fit`]).

use nalgebra::{DMatrix, SymmetricEigen};

use crate::fit::coverage::{pose_hint, Coverage, CoverageNote, FACE_NAMES};
use crate::fit::model::ModelKind;
use crate::fit::report::Unidentifiable;
use crate::lang::{Bilingual, Note, Params};
use crate::params;

crate::messages! {
    /// Why parameters are not determined; all but the seed's angles end in the pose hint,
    /// whose values they quote too (its code as `hint`).
    #[derive(Debug, Clone, PartialEq)]
    enum IdentifiabilityNote about Fit {
        /// A null direction of `JᵀJ`.
        Undetermined { parameters: String, relative_eigenvalue: f64, hint: CoverageNote } => "fit.undetermined",
            let hint_zh = hint.zh();
            en: "the points do not determine {parameters} (relative eigenvalue of JᵀJ {relative_eigenvalue:.1e}): {hint}",
            zh: "这些点无法确定 {parameters}（JᵀJ 的相对特征值 {relative_eigenvalue:.1e}）：{hint_zh}",
            params = hint_params(
                hint,
                params! {"parameters" => parameters.as_str(), "relative_eigenvalue" => *relative_eigenvalue},
            );
        /// σ large against the parameter's scale.
        Weak { parameters: String, sigma_percent: f64, limit_percent: f64, hint: CoverageNote } => "fit.weakly_determined",
            let hint_zh = hint.zh();
            en: "the points determine {parameters} only poorly (σ up to {sigma_percent:.1}% of the parameter's scale, more than {limit_percent:.0}%): {hint}",
            zh: "这些点对 {parameters} 的约束很弱（σ 最大为参数量级的 {sigma_percent:.1}%，超过 {limit_percent:.0}%）：{hint_zh}",
            params = hint_params(hint, params! {
                "parameters" => parameters.as_str(),
                "sigma_percent" => *sigma_percent,
                "limit_percent" => *limit_percent,
            });
        /// All points on one face: a scale and its bias trade off.
        OneFace { face: &'static str, scale: &'static str, bias: &'static str, hint: CoverageNote } => "fit.one_face",
            let (f, k, b) = (face, scale, bias);
            let hint_zh = hint.zh();
            en: "all points are on the {f} face: along that axis a larger {k} with a smaller {b} fits them equally well, so {k} and {b} cannot be separated: {hint}",
            zh: "所有点都在 {f} 面上：沿该轴增大 {k} 并减小 {b} 拟合得同样好，因此无法区分 {k} 和 {b}：{hint_zh}",
            params = hint_params(hint, params! {"face" => *face, "scale" => *scale, "bias" => *bias});
        /// The seed's misalignment angles.
        SeedAngles { relative_eigenvalue: f64 } => "fit.seed_angles",
            en: "misalignment Δφ/Δθ/Δψ: to first order T is a rotation, and a rotation does not change the norm ‖h‖ that the cost compares with g, so the angles enter the cost only at second order (relative eigenvalue of JᵀJ {relative_eigenvalue:.1e}); their values mean nothing. Use the sym model to see non-orthogonal axes, or a reference attitude to find the rotation",
            zh: "安装误差角 Δφ/Δθ/Δψ：一阶近似下 T 是旋转，旋转不改变与 g 比较的模长 ‖h‖，所以这些角只以二阶量进入代价函数（JᵀJ 的相对特征值 {relative_eigenvalue:.1e}），其数值没有意义。要看轴的非正交性请用 sym 模型，要求旋转需参考姿态";
    }
}

/// Relative eigenvalue below which a direction counts as undetermined.
const NULL_THRESHOLD: f64 = 1e-10;
/// Squared eigenvector component from which a parameter is named as loading on it.
const LOADING: f64 = 0.1;

/// Unit-diagonal form of `JᵀJ` and its eigen-decomposition. A column that is zero up to
/// rounding (the seed's angle columns at zero angles) stays exactly zero: scaling it to
/// unit length would turn rounding noise into a spurious direction. "Zero" is judged in
/// the parameters' units: `Aⱼⱼ uⱼ² < 1e-20 · maxᵢ Aᵢᵢ uᵢ²`.
fn normalised_eigen(jtj: &DMatrix<f64>, unit: &[f64]) -> SymmetricEigen<f64, nalgebra::Dyn> {
    let n = jtj.nrows();
    let natural = |j: usize| jtj[(j, j)] * unit.get(j).map_or(1.0, |u| u * u);
    let max = (0..n).map(natural).fold(0.0, f64::max);
    let d: Vec<f64> = (0..n)
        .map(|j| if jtj[(j, j)] > 0.0 && natural(j) >= 1e-20 * max { 1.0 / jtj[(j, j)].sqrt() } else { 0.0 })
        .collect();
    SymmetricEigen::new(DMatrix::from_fn(n, n, |a, b| jtj[(a, b)] * d[a] * d[b]))
}

/// Whether `jtj` has a null direction (by [`null_directions`]' rule) that loads on a
/// parameter other than the seed's angles: the fit's verdict would be a Fail.
pub(super) fn leaves_undetermined(kind: ModelKind, jtj: &DMatrix<f64>, unit: &[f64]) -> bool {
    let eig = normalised_eigen(jtj, unit);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(*v));
    eig.eigenvalues.iter().enumerate().any(|(k, &l)| {
        let rel = if max > 0.0 { l / max } else { 0.0 };
        let v = eig.eigenvectors.column(k);
        rel < NULL_THRESHOLD && (0..jtj.nrows()).any(|j| v[j] * v[j] >= LOADING && !kind.is_angle(j))
    })
}

pub(super) fn null_directions(
    kind: ModelKind,
    jtj: &DMatrix<f64>,
    unit: &[f64],
    coverage: &Coverage,
) -> Vec<Unidentifiable> {
    let eig = normalised_eigen(jtj, unit);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(*v));
    // Groups of parameter indices with their smallest relative eigenvalue.
    let mut groups: Vec<(Vec<usize>, f64)> = Vec::new();
    for (k, &l) in eig.eigenvalues.iter().enumerate() {
        let rel = if max > 0.0 { l / max } else { 0.0 };
        if rel >= NULL_THRESHOLD {
            continue;
        }
        let v = eig.eigenvectors.column(k);
        let loading: Vec<usize> = (0..jtj.nrows()).filter(|&j| v[j] * v[j] >= LOADING).collect();
        // A zero column gives an exact unit eigenvector; keep one entry per parameter set,
        // and join sets that share a parameter.
        let joins = |g: &Vec<usize>| loading.iter().any(|j| g.contains(j)) || loading.is_empty();
        if let Some((group, r)) = groups.iter_mut().find(|(g, _)| joins(g)) {
            for j in loading {
                if !group.contains(&j) {
                    group.push(j);
                }
            }
            *r = r.min(rel);
            continue;
        }
        groups.push((loading, rel));
    }
    let hint = pose_hint(coverage);
    groups
        .into_iter()
        .map(|(indices, rel)| {
            let u = Unidentifiable::new(kind, indices, rel, Note::of(&hint));
            let parameters = u.parameters.join(", ");
            let reason = Note::of(&IdentifiabilityNote::Undetermined {
                parameters,
                relative_eigenvalue: rel,
                hint: hint.clone(),
            });
            Unidentifiable { reason, ..u }
        })
        .collect()
}

/// `extra` with the pose hint's own values.
fn hint_params(hint: &CoverageNote, mut extra: Params) -> Params {
    extra.extend(hint.params());
    extra.insert("hint", hint.code().into());
    extra
}

/// σ above this fraction of a parameter's unit (module docs) counts as undetermined.
const WEAK: f64 = 0.01;

pub(super) fn weakly_determined(
    kind: ModelKind,
    sigma: &[Option<f64>],
    unit: &[f64],
    coverage: &Coverage,
) -> Option<Unidentifiable> {
    let weak: Vec<usize> = (0..kind.param_count())
        .filter(|&j| matches!((sigma.get(j), unit.get(j)), (Some(Some(s)), Some(u)) if *s > WEAK * u))
        .collect();
    if weak.is_empty() {
        return None;
    }
    let worst = 100.0 * weak.iter().filter_map(|&j| Some(sigma[j]? / unit[j])).fold(0.0, f64::max);
    let hint = pose_hint(coverage);
    let u = Unidentifiable::new(kind, weak, f64::NAN, Note::of(&hint));
    let reason = Note::of(&IdentifiabilityNote::Weak {
        parameters: u.parameters.join(", "),
        sigma_percent: worst,
        limit_percent: 100.0 * WEAK,
        hint,
    });
    Some(Unidentifiable { reason, ..u })
}

/// All directions on one face: along that axis a longer scale and a shorter bias give the
/// same norms to first order, so the two cannot be separated. With exact data σ is ~0 and
/// `JᵀJ` is merely ill-conditioned, so neither test above sees it; the geometry does.
pub(super) fn one_face(
    kind: ModelKind,
    coverage: &Coverage,
    found: &[Unidentifiable],
) -> Option<Unidentifiable> {
    let occupied: Vec<usize> = (0..6).filter(|&f| coverage.faces[f] > 0).collect();
    let [face] = occupied.as_slice() else { return None };
    let axis = face / 2;
    let pair = vec![axis, kind.bias_index() + axis];
    if found.iter().any(|u| pair.iter().all(|j| u.indices.contains(j))) {
        return None;
    }
    let names = kind.param_names();
    let (k, b) = (*names.get(axis)?, *names.get(kind.bias_index() + axis)?);
    let hint = pose_hint(coverage);
    let reason = Note::of(&IdentifiabilityNote::OneFace { face: FACE_NAMES[*face], scale: k, bias: b, hint });
    Some(Unidentifiable::new(kind, pair, f64::NAN, reason))
}

pub(super) fn seed_angles(jtj: &DMatrix<f64>, unit: &[f64]) -> Unidentifiable {
    // Evidence: the smallest relative eigenvalue among directions loading on the angles.
    let kind = ModelKind::Seed;
    let angles: Vec<usize> = (0..kind.param_count()).filter(|&j| kind.is_angle(j)).collect();
    let eig = normalised_eigen(jtj, unit);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(*v));
    let mut rel = f64::INFINITY;
    for (k, &l) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(k);
        if angles.iter().map(|&j| v[j] * v[j]).sum::<f64>() >= LOADING {
            rel = rel.min(if max > 0.0 { l / max } else { 0.0 });
        }
    }
    let rel = if rel.is_finite() { rel } else { 0.0 };
    let reason = Note::of(&IdentifiabilityNote::SeedAngles { relative_eigenvalue: rel });
    Unidentifiable::new(kind, angles, rel, reason)
}

pub(super) fn uncertainty(
    jtj: &DMatrix<f64>,
    undetermined: &[bool],
    cost: f64,
    dof: usize,
) -> (Vec<Option<f64>>, Vec<Vec<Option<f64>>>) {
    let n = jtj.nrows();
    let keep: Vec<usize> = (0..n).filter(|&j| !undetermined.get(j).copied().unwrap_or(true)).collect();
    let sub = DMatrix::from_fn(keep.len(), keep.len(), |a, b| jtj[(keep[a], keep[b])]);
    let inv = sub.cholesky().map(|c| c.inverse());
    let mut sigma = vec![None; n];
    let mut corr = vec![vec![None; n]; n];
    let Some(inv) = inv else {
        return (sigma, corr);
    };
    let s2 = if dof > 0 { Some(cost / dof as f64) } else { None };
    for (a, &ja) in keep.iter().enumerate() {
        if let Some(s2) = s2 {
            sigma[ja] = Some((inv[(a, a)] * s2).sqrt());
        }
        for (b, &jb) in keep.iter().enumerate() {
            corr[ja][jb] = Some(inv[(a, b)] / (inv[(a, a)] * inv[(b, b)]).sqrt());
        }
    }
    (sigma, corr)
}
