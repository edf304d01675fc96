//! The fit as a least-squares problem: one pass over the points accumulates the cost, `JᵀJ`
//! and `Jᵀr` (analytic, or `lm.m`'s forward differences), by chunks ([`par::by_chunks`]) so
//! native builds use every core and every target gets the same bits.

use nalgebra::{DMatrix, Vector3};

use crate::fit::identifiability::leaves_undetermined;
use crate::fit::lm::{self, LeastSquares, Normal};
use crate::fit::model::{ErrorModel, Evaluator, ModelKind, MAX_PARAMS};
use crate::fit::options::JacobianKind;
use crate::par::{self, by_chunks};

/// The fit as a [`LeastSquares`] problem over borrowed points.
#[derive(Debug, Clone, Copy)]
pub(super) struct Problem<'a> {
    pub(super) points: &'a [Vector3<f64>],
    pub(super) kind: ModelKind,
    pub(super) target: f64,
    pub(super) jacobian: JacobianKind,
    /// Each parameter's natural size, for judging a null direction of `JᵀJ`.
    pub(super) unit: &'a [f64],
}

impl Problem<'_> {
    fn evaluator(&self, p: &[f64]) -> Evaluator {
        let model =
            ErrorModel::new(self.kind, p.to_vec()).unwrap_or_else(|_| ErrorModel::identity(self.kind));
        Evaluator::new(&model)
    }

    /// The one pass: cost, and `JᵀJ`, `Jᵀr` in fixed-size matrices (no allocation per point),
    /// summed per chunk of points (`by_chunks`).
    fn pass(&self, p: &[f64], want: bool) -> Normal {
        let ev = self.evaluator(p);
        let g = self.target;
        if !want {
            let costs =
                by_chunks(self.points, |chunk| chunk.iter().map(|x| ev.residual(x, g).powi(2)).sum::<f64>());
            return Normal::cost_only(costs.into_iter().sum());
        }
        let partial = by_chunks(self.points, |chunk| {
            let mut sums = Sums::default();
            let mut block = Block::default();
            let mut row = [0.0; MAX_PARAMS];
            for points in chunk.chunks(BLOCK) {
                for (k, x) in points.iter().enumerate() {
                    let r = ev.residual_gradient(x, g, &mut row);
                    block.set(k, &row, r);
                }
                // A short last block: its empty places add exact zeros.
                for k in points.len()..BLOCK {
                    block.set(k, &[0.0; MAX_PARAMS], 0.0);
                }
                sums.add_block(&block);
            }
            sums
        });
        Sums::total(&partial).into_normal(p.len())
    }

    /// A pass with lm.m's forward differences (`p.len() + 1` residuals per point).
    fn pass_differences(&self, p: &[f64], dp: f64) -> Normal {
        let ev = self.evaluator(p);
        let g = self.target;
        let steps: Vec<f64> = p.iter().map(|&v| lm::difference_step(v, dp)).collect();
        let shifted: Vec<Evaluator> = (0..p.len())
            .map(|i| {
                let mut q = p.to_vec();
                q[i] += steps[i];
                self.evaluator(&q)
            })
            .collect();
        let partial = by_chunks(self.points, |chunk| {
            let mut sums = Sums::default();
            let mut row = [0.0; MAX_PARAMS];
            for x in chunk {
                let r = ev.residual(x, g);
                for (j, (shifted, step)) in row.iter_mut().zip(shifted.iter().zip(&steps)) {
                    *j = (shifted.residual(x, g) - r) / step;
                }
                sums.add(&row, r);
            }
            sums
        });
        Sums::total(&partial).into_normal(p.len())
    }
}

/// Points whose Jacobian rows are summed together into `JᵀJ`. Summed point by point, each
/// of its 45 entries is loaded and stored once per point, which was most of a pass's
/// instructions; by blocks, once per `BLOCK` points, with the block's products added in a
/// fixed tree (the same bits on every target and any number of threads).
const BLOCK: usize = 16;

/// The Jacobian rows (stored by column) and residuals of `BLOCK` points.
struct Block {
    columns: [[f64; BLOCK]; MAX_PARAMS],
    residuals: [f64; BLOCK],
}

impl Default for Block {
    fn default() -> Self {
        Block { columns: [[0.0; BLOCK]; MAX_PARAMS], residuals: [0.0; BLOCK] }
    }
}

impl Block {
    #[inline(always)]
    fn set(&mut self, k: usize, row: &[f64; MAX_PARAMS], r: f64) {
        for (column, &v) in self.columns.iter_mut().zip(row) {
            column[k] = v;
        }
        self.residuals[k] = r;
    }
}

/// `Σ x_k y_k` over a block, added pairwise in a fixed order (which also lets the compiler
/// use SIMD lanes).
#[inline(always)]
fn block_dot(x: &[f64; BLOCK], y: &[f64; BLOCK]) -> f64 {
    // Four running sums of lanes i mod 4 (two SIMD pairs), then one fixed tree.
    let mut s = [0.0; 4];
    for i in (0..BLOCK).step_by(4) {
        for (l, acc) in s.iter_mut().enumerate() {
            *acc += x[i + l] * y[i + l];
        }
    }
    (s[0] + s[2]) + (s[1] + s[3])
}

/// `Σ r²`, `Jᵀr` and the upper triangle of `JᵀJ` in fixed-size storage: the per-point work
/// is `P(P + 3)/2` multiply-adds for `P = MAX_PARAMS` and no allocation.
///
/// Every model is summed at that size, a smaller one (the 6 parameters of `diag`) with its
/// missing columns zero, and the normal equations are cut to its size: the same bits as
/// sums of its own size, since the real entries see the same operations in the same
/// order. One copy of the hot loop instead of one per parameter count is 1.4 KB less of
/// the wasm module gzipped; it costs a 1e6-sample `diag` fit about a fifth more time.
struct Sums {
    cost: f64,
    jtr: [f64; MAX_PARAMS],
    /// Row `a`, columns `a..` are summed; the lower triangle is mirrored once at the end.
    jtj: [[f64; MAX_PARAMS]; MAX_PARAMS],
}

impl Default for Sums {
    fn default() -> Self {
        Sums { cost: 0.0, jtr: [0.0; MAX_PARAMS], jtj: [[0.0; MAX_PARAMS]; MAX_PARAMS] }
    }
}

impl Sums {
    /// Adds one point: its Jacobian row `j` and residual `r`.
    #[inline(always)]
    fn add(&mut self, j: &[f64; MAX_PARAMS], r: f64) {
        self.cost += r * r;
        for a in 0..MAX_PARAMS {
            self.jtr[a] += j[a] * r;
            for b in a..MAX_PARAMS {
                self.jtj[a][b] += j[a] * j[b];
            }
        }
    }

    /// Adds a block of points (see [`BLOCK`]).
    #[inline(always)]
    fn add_block(&mut self, block: &Block) {
        self.cost += block_dot(&block.residuals, &block.residuals);
        for a in 0..MAX_PARAMS {
            self.jtr[a] += block_dot(&block.columns[a], &block.residuals);
            for b in a..MAX_PARAMS {
                self.jtj[a][b] += block_dot(&block.columns[a], &block.columns[b]);
            }
        }
    }

    fn merge(&mut self, other: &Sums) {
        self.cost += other.cost;
        for a in 0..MAX_PARAMS {
            self.jtr[a] += other.jtr[a];
            for b in a..MAX_PARAMS {
                self.jtj[a][b] += other.jtj[a][b];
            }
        }
    }

    /// The partial sums added in order.
    fn total(partial: &[Sums]) -> Sums {
        let mut total = Sums::default();
        for part in partial {
            total.merge(part);
        }
        total
    }

    /// The normal equations of the first `n` parameters.
    fn into_normal(self, n: usize) -> Normal {
        let upper = |a: usize, b: usize| if a <= b { self.jtj[a][b] } else { self.jtj[b][a] };
        Normal {
            cost: self.cost,
            jtj: DMatrix::from_fn(n, n, upper),
            jtr: nalgebra::DVector::from_fn(n, |a, _| self.jtr[a]),
        }
    }
}

impl LeastSquares for Problem<'_> {
    fn params(&self) -> usize {
        self.kind.param_count()
    }

    fn residual_count(&self) -> usize {
        self.points.len()
    }

    fn accumulate(&self, p: &[f64], want_jacobian: bool) -> Normal {
        match self.jacobian {
            JacobianKind::FiniteDifference { dp } if want_jacobian => self.pass_differences(p, dp),
            _ => self.pass(p, want_jacobian),
        }
    }

    /// The directions that make the fit fail (the seed's angles never do; the report names
    /// them instead).
    fn undetermined(&self, normal: &Normal) -> bool {
        leaves_undetermined(self.kind, &normal.jtj, self.unit)
    }
}

/// `‖h(xₖ)‖ − target` for every point.
pub fn residuals(points: &[Vector3<f64>], model: &ErrorModel, target: f64) -> Vec<f64> {
    let ev = Evaluator::new(model);
    par::map(points, |x| ev.residual(x, target))
}
