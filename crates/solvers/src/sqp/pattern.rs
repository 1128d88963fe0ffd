//! [`QpPattern`]: the part of the cost Hessian's block pattern that the SQP's
//! subproblems store. The normal equations keep dense `D × D` blocks; Clarabel's
//! interior-point iterations cost in proportion to the stored entries (quadratic forms
//! with `P`, the KKT factorisation's fill), so the subproblem keeps only the entries that
//! can be nonzero: those of the affine cost factors that are (their Jacobians are
//! constant), the diagonal, and whole blocks for the nonlinear cost factors and for the
//! constraint factors whose curvature or augmented term the subproblem carries.

use std::collections::BTreeSet;

/// A sub-pattern of an upper-triangular CSC pattern with `D × D` blocks.
pub struct QpPattern {
    d: usize,
    /// Blocks `(a, b)`, `a ≤ b`, stored whole.
    dense: BTreeSet<(usize, usize)>,
    /// Entries of the full pattern stored besides the dense blocks (nonzeros of the
    /// affine cost factors and the diagonal).
    sparse: Vec<bool>,
    /// The sub-pattern: column pointers and row indices.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// For every entry of the sub-pattern, its slot in the full pattern.
    map: Vec<usize>,
    /// Slots of the full pattern left out.
    dropped: Vec<usize>,
    /// Slots of the diagonal in the sub-pattern.
    diagonal: Vec<usize>,
}

impl QpPattern {
    /// From the full pattern (`col_ptr`, `row_idx`), values `h` of the Hessian in it
    /// with every nonlinear factor's blocks in `dense` (its entries are kept whatever
    /// their values), and the block size `d`.
    pub fn new(
        col_ptr: &[usize],
        row_idx: &[usize],
        h: &[f64],
        dense: BTreeSet<(usize, usize)>,
        d: usize,
    ) -> Self {
        let n = col_ptr.len() - 1;
        let mut sparse = vec![false; row_idx.len()];
        for c in 0..n {
            for idx in col_ptr[c]..col_ptr[c + 1] {
                sparse[idx] = h[idx] != 0.0 || row_idx[idx] == c;
            }
        }
        let mut pattern = QpPattern {
            d,
            dense,
            sparse,
            col_ptr: Vec::new(),
            row_idx: Vec::new(),
            map: Vec::new(),
            dropped: Vec::new(),
            diagonal: Vec::new(),
        };
        pattern.build(col_ptr, row_idx);
        pattern
    }

    /// A placeholder with no entries.
    pub fn empty() -> Self {
        QpPattern {
            d: 1,
            dense: BTreeSet::new(),
            sparse: Vec::new(),
            col_ptr: vec![0],
            row_idx: Vec::new(),
            map: Vec::new(),
            dropped: Vec::new(),
            diagonal: Vec::new(),
        }
    }

    fn build(&mut self, col_ptr: &[usize], row_idx: &[usize]) {
        let n = col_ptr.len() - 1;
        let d = self.d;
        self.col_ptr.clear();
        self.row_idx.clear();
        self.map.clear();
        self.dropped.clear();
        self.diagonal.clear();
        self.col_ptr.push(0);
        for c in 0..n {
            let (lo, hi) = (col_ptr[c], col_ptr[c + 1]);
            for (idx, &r) in (lo..hi).zip(&row_idx[lo..hi]) {
                if self.sparse[idx] || self.dense.contains(&(r / d, c / d)) {
                    if r == c {
                        self.diagonal.push(self.row_idx.len());
                    }
                    self.row_idx.push(r);
                    self.map.push(idx);
                } else {
                    self.dropped.push(idx);
                }
            }
            self.col_ptr.push(self.row_idx.len());
        }
    }

    /// Store the blocks `(a, b)` whole too (rebuilding the sub-pattern); whether any
    /// was new.
    pub fn add_dense(
        &mut self,
        blocks: impl IntoIterator<Item = (usize, usize)>,
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> bool {
        let mut new = false;
        for b in blocks {
            new |= self.dense.insert(b);
        }
        if new {
            self.build(col_ptr, row_idx);
        }
        new
    }

    /// The blocks of the full pattern holding a left-out nonzero of `h`: the cost was
    /// not affine where it was taken to be (none for the factors `clamp` builds).
    pub fn dropped_nonzero_blocks(
        &self,
        col_ptr: &[usize],
        row_idx: &[usize],
        h: &[f64],
    ) -> Vec<(usize, usize)> {
        let mut blocks = Vec::new();
        for &idx in &self.dropped {
            if h[idx] != 0.0 {
                let c = col_ptr.partition_point(|&p| p <= idx) - 1;
                blocks.push((row_idx[idx] / self.d, c / self.d));
            }
        }
        blocks
    }

    /// The sub-pattern's column pointers and row indices.
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        (&self.col_ptr, &self.row_idx)
    }

    /// Slots of the diagonal in the sub-pattern.
    pub fn diagonal_slots(&self) -> &[usize] {
        &self.diagonal
    }

    /// The values of the full pattern's `h` in the sub-pattern, into `out`.
    pub fn gather(&self, h: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.map.iter().map(|&idx| h[idx]));
    }

    /// Number of stored entries.
    pub fn len(&self) -> usize {
        self.row_idx.len()
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::QpPattern;

    #[test]
    fn keeps_nonzeros_the_diagonal_and_dense_blocks() {
        // Two blocks of 2, full upper pattern (block (0, 1) present).
        let col_ptr = vec![0, 1, 3, 6, 10];
        let row_idx = vec![0, 0, 1, 0, 1, 2, 0, 1, 2, 3];
        // Nonzero: (0,0), (1,1), (0,2) (block (0,1)), (3,3); zero elsewhere.
        let h = vec![1.0, 0.0, 2.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0];
        let mut p = QpPattern::new(&col_ptr, &row_idx, &h, BTreeSet::new(), 2);
        assert_eq!(p.pattern().0, &[0, 1, 2, 4, 5]);
        assert_eq!(p.pattern().1, &[0, 1, 0, 2, 3]);
        assert_eq!(p.diagonal_slots(), &[0, 1, 3, 4]);
        let mut out = Vec::new();
        p.gather(&h, &mut out);
        assert_eq!(out, vec![1.0, 2.0, 5.0, 0.0, 3.0]);
        assert!(p.dropped_nonzero_blocks(&col_ptr, &row_idx, &h).is_empty());
        let mut h2 = h.clone();
        h2[8] = 4.0; // entry (2, 3): block (1, 1)
        assert_eq!(
            p.dropped_nonzero_blocks(&col_ptr, &row_idx, &h2),
            vec![(1, 1)]
        );
        assert!(p.add_dense([(1, 1)], &col_ptr, &row_idx));
        assert!(!p.add_dense([(1, 1)], &col_ptr, &row_idx));
        assert_eq!(p.len(), 6);
        p.gather(&h2, &mut out);
        assert_eq!(out, vec![1.0, 2.0, 5.0, 0.0, 4.0, 3.0]);
    }
}
