//! The storage of the SQP's subproblem ([`Subproblem`]): the stored part of the
//! Hessian's pattern, the Clarabel problem and the Lagrangian's terms in it, and which
//! blocks a factor brings into the pattern.

use clamp_api::FactorGraph;

use super::lagrangian::LagrangianModel;
use super::pattern::QpPattern;
use super::qp::QpModel;

/// Reach (in states) of the band of blocks stored around an active clearance factor.
const NEIGHBOURS: usize = 2;

/// The blocks `(a, b)`, `a ≤ b`, of a factor on `keys`.
pub(super) fn blocks_of(keys: &[usize]) -> impl Iterator<Item = (usize, usize)> + '_ {
    keys.iter()
        .flat_map(move |&a| keys.iter().map(move |&b| (a.min(b), a.max(b))))
}

/// The blocks of a clearance factor on `keys` and the band of states within
/// [`NEIGHBOURS`] of them, for a factor that became active while not stored: the contact
/// is sliding along the path, so the factors next to it are the likely next ones (stored
/// ahead, they need no new Clarabel problem).
pub(super) fn clearance_blocks(keys: &[usize]) -> impl Iterator<Item = (usize, usize)> + '_ {
    let lo = keys
        .iter()
        .min()
        .map_or(0, |k| k.saturating_sub(NEIGHBOURS));
    let hi = keys.iter().max().map_or(0, |k| k + NEIGHBOURS);
    blocks_of(keys).chain((lo..=hi).flat_map(move |a| [(a, a), (a, a + 1)]))
}

/// The equality and the clearance factors, each with its first row.
pub(super) type FactorRows = (Vec<(usize, usize)>, Vec<(usize, usize)>);

/// The subproblem's storage: the stored part of the Hessian's pattern, the Clarabel
/// problem and the Lagrangian's terms in it, and the values of `H`, `P` and `q`.
pub(super) struct Subproblem {
    pub(super) pattern: QpPattern,
    pub(super) qp: QpModel,
    pub(super) lagrangian: LagrangianModel,
    pub(super) h: Vec<f64>,
    pub(super) p: Vec<f64>,
    pub(super) q: Vec<f64>,
}

impl Subproblem {
    /// For `pattern`, the columns of the equality and inequality rows, and the
    /// equality and clearance factors with their first rows.
    pub(super) fn new(
        graph: &FactorGraph,
        pattern: QpPattern,
        eq_cols: &[Vec<usize>],
        ineq_cols: &[Vec<usize>],
        rows: &FactorRows,
    ) -> Self {
        let (col_ptr, row_idx) = pattern.pattern();
        let qp = QpModel::new(col_ptr, row_idx, eq_cols, ineq_cols);
        let lagrangian = LagrangianModel::new(graph, &rows.0, &rows.1, col_ptr, row_idx);
        let n = col_ptr.len() - 1;
        Subproblem {
            h: vec![0.0; pattern.len()],
            p: vec![0.0; pattern.len()],
            q: vec![0.0; n],
            pattern,
            qp,
            lagrangian,
        }
    }
}
