//! Dynamic time warping of two sampled curves, with an optional Sakoe-Chiba band.
//!
//! The local cost of pairing sample `i` of `a` with sample `j` of `b` is their Euclidean
//! distance; the accumulated cost obeys
//! `D(i,j) = c(i,j) + min(D(i−1,j−1), D(i−1,j), D(i,j−1))`, `D(0,0) = c(0,0)`, and the path
//! runs from `(0,0)` to `(n−1,m−1)`. Ties prefer the diagonal, then a step in `a`. With a
//! band of radius `r`, only cells with `|j − round(i(m−1)/(n−1))| ≤ r` are visited; `r` is
//! widened to `⌈(m−1)/(n−1)⌉` when smaller, so that a path always exists. Memory is one
//! direction byte per visited cell plus two rows of costs.
//!
//! Only cells that exist compete as predecessors (never a cell left of column 0, above
//! row 0 or outside the band), so the path is a warping path even when distances
//! overflow to infinity and every cost ties; such a cost is `+∞`, which the caller
//! refuses ([`crate::preprocess`] does).
//!
//! The local cost stays the Euclidean distance, not its square: measured on 1000 × 1000
//! 3-D samples, dropping the square root does not make this loop faster (the recurrence
//! along the row bounds it), and a squared cost would change which path is optimal.

/// A warping path and its accumulated cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Warp {
    /// Accumulated cost `D(n−1, m−1)`.
    pub cost: f64,
    /// Index pairs `(i, j)` from `(0,0)` to `(n−1,m−1)`, each step advancing `i`, `j` or both.
    pub path: Vec<(usize, usize)>,
}

const DIAG: u8 = 0;
const UP: u8 = 1; // from (i-1, j)
const LEFT: u8 = 2; // from (i, j-1)

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Warp `a` (`n` samples) against `b` (`m` samples), both column-major with `dim`
/// coordinates per sample (`a.len() = dim·n`). `band`: Sakoe-Chiba radius in samples of
/// `b`, or `None` for the full grid.
///
/// # Panics
/// If `dim` is zero, a sequence is empty, or a length is not a multiple of `dim`.
pub fn dtw(a: &[f64], b: &[f64], dim: usize, band: Option<usize>) -> Warp {
    assert!(dim > 0 && a.len() % dim == 0 && b.len() % dim == 0);
    let n = a.len() / dim;
    let m = b.len() / dim;
    assert!(n > 0 && m > 0, "dtw of an empty sequence");
    let (lo, hi) = band_limits(n, m, band);
    let mut offset = Vec::with_capacity(n + 1);
    offset.push(0usize);
    for i in 0..n {
        offset.push(offset[i] + hi[i] + 1 - lo[i]);
    }
    let mut dir = vec![DIAG; offset[n]];
    let mut prev = vec![f64::INFINITY; m];
    let mut cur = vec![f64::INFINITY; m];
    for i in 0..n {
        let ai = &a[i * dim..(i + 1) * dim];
        let row = &mut dir[offset[i]..offset[i + 1]];
        let (l, h) = (lo[i], hi[i]);
        // The columns of the previous row: `up` reads them, `diag` reads one to the left.
        let (pl, ph) = if i > 0 {
            (lo[i - 1], hi[i - 1])
        } else {
            (1, 0)
        };
        let bs = &b[l * dim..(h + 1) * dim];
        let mut left = f64::INFINITY;
        for (jj, bj) in bs.chunks_exact(dim).enumerate() {
            let j = l + jj;
            let c = distance(ai, bj);
            let (best, d) = if i == 0 && j == 0 {
                (0.0, DIAG)
            } else {
                best_predecessor(
                    (j > pl && j <= ph + 1).then(|| prev[j - 1]),
                    (j >= pl && j <= ph).then(|| prev[j]),
                    (jj > 0).then_some(left),
                )
            };
            let v = best + c;
            cur[j] = v;
            left = v;
            row[jj] = d;
        }
        if i > 0 {
            for p in &mut prev[lo[i - 1]..=hi[i - 1]] {
                *p = f64::INFINITY;
            }
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let cost = prev[m - 1];
    // Backtrack.
    let mut path = Vec::with_capacity(n + m);
    let (mut i, mut j) = (n - 1, m - 1);
    path.push((i, j));
    while i > 0 || j > 0 {
        match dir[offset[i] + j - lo[i]] {
            DIAG => {
                i -= 1;
                j -= 1;
            }
            UP => i -= 1,
            _ => j -= 1,
        }
        path.push((i, j));
    }
    path.reverse();
    Warp { cost, path }
}

/// The cheapest of the predecessors that exist (`None`: outside the grid or the band),
/// ties preferring the diagonal, then a step in `a`. Only cells that exist compete, so
/// the backtrack never leaves the band even when every cost is infinite (an overflowing
/// distance). Every cell but `(0, 0)` has one (the band is wide enough for a path).
#[inline]
fn best_predecessor(diag: Option<f64>, up: Option<f64>, left: Option<f64>) -> (f64, u8) {
    let mut best = (f64::INFINITY, LEFT);
    let mut found = false;
    for (cost, dir) in [(diag, DIAG), (up, UP), (left, LEFT)] {
        if let Some(c) = cost {
            if !found || c < best.0 {
                best = (c, dir);
                found = true;
            }
        }
    }
    debug_assert!(found, "a DTW cell without a predecessor");
    best
}

/// Visited columns `lo[i]..=hi[i]` of every row.
fn band_limits(n: usize, m: usize, band: Option<usize>) -> (Vec<usize>, Vec<usize>) {
    match band {
        None => (vec![0; n], vec![m - 1; n]),
        Some(r) => {
            let slope = if n > 1 {
                ((m - 1) as f64 / (n - 1) as f64).ceil() as usize
            } else {
                m
            };
            let r = r.max(slope);
            let centre = |i: usize| {
                if n > 1 {
                    ((i * (m - 1)) as f64 / (n - 1) as f64).round() as usize
                } else {
                    0
                }
            };
            let lo = (0..n).map(|i| centre(i).saturating_sub(r)).collect();
            let hi = (0..n)
                .map(|i| centre(i).saturating_add(r).min(m - 1))
                .collect();
            (lo, hi)
        }
    }
}

/// For a path between a reference of `n` samples and a demo with sample `times`, the demo
/// time matched to each reference sample: the mean time of the demo samples paired with
/// it, except that the first and last reference samples are pinned to the demo's first and
/// last time (so every aligned demo starts and ends where it really does). Non-decreasing.
pub fn matched_times(path: &[(usize, usize)], times: &[f64], n: usize) -> Vec<f64> {
    let mut sum = vec![0.0; n];
    let mut count = vec![0usize; n];
    for &(i, j) in path {
        sum[i] += times[j];
        count[i] += 1;
    }
    let mut out: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| s / c.max(1) as f64)
        .collect();
    out[0] = times[0];
    out[n - 1] = times[times.len() - 1];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute(a: &[f64], b: &[f64], dim: usize, i: usize, j: usize) -> f64 {
        let c = distance(&a[i * dim..(i + 1) * dim], &b[j * dim..(j + 1) * dim]);
        if i == 0 && j == 0 {
            return c;
        }
        let mut best = f64::INFINITY;
        if i > 0 && j > 0 {
            best = best.min(brute(a, b, dim, i - 1, j - 1));
        }
        if i > 0 {
            best = best.min(brute(a, b, dim, i - 1, j));
        }
        if j > 0 {
            best = best.min(brute(a, b, dim, i, j - 1));
        }
        c + best
    }

    fn path_cost(a: &[f64], b: &[f64], dim: usize, path: &[(usize, usize)]) -> f64 {
        path.iter()
            .map(|&(i, j)| distance(&a[i * dim..(i + 1) * dim], &b[j * dim..(j + 1) * dim]))
            .sum()
    }

    #[test]
    fn matches_brute_force_recursion() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        for trial in 0..40 {
            let dim = 1 + trial % 3;
            let n = rng.random_range(1..7);
            let m = rng.random_range(1..7);
            let a: Vec<f64> = (0..n * dim).map(|_| rng.random_range(-1.0..1.0)).collect();
            let b: Vec<f64> = (0..m * dim).map(|_| rng.random_range(-1.0..1.0)).collect();
            let w = dtw(&a, &b, dim, None);
            let want = brute(&a, &b, dim, n - 1, m - 1);
            assert!((w.cost - want).abs() < 1e-12, "{} vs {want}", w.cost);
            assert!((path_cost(&a, &b, dim, &w.path) - want).abs() < 1e-12);
            assert_eq!(w.path[0], (0, 0));
            assert_eq!(*w.path.last().unwrap(), (n - 1, m - 1));
            for s in w.path.windows(2) {
                let (di, dj) = (s[1].0 - s[0].0, s[1].1 - s[0].1);
                assert!(di <= 1 && dj <= 1 && di + dj >= 1);
            }
        }
    }

    /// The textbook dynamic program on the whole grid (cells outside the band infinite).
    fn plain(a: &[f64], b: &[f64], dim: usize, band: Option<usize>) -> Warp {
        let (n, m) = (a.len() / dim, b.len() / dim);
        let (lo, hi) = band_limits(n, m, band);
        // `None`: a cell outside the band, which no path may use.
        let mut d: Vec<Vec<Option<f64>>> = vec![vec![None; m]; n];
        let mut from = vec![vec![DIAG; m]; n];
        for i in 0..n {
            for j in lo[i]..=hi[i] {
                let c = distance(&a[i * dim..(i + 1) * dim], &b[j * dim..(j + 1) * dim]);
                let get = |i: Option<usize>, j: Option<usize>| match (i, j) {
                    (Some(i), Some(j)) => d[i][j],
                    _ => None,
                };
                let candidates = [
                    (get(i.checked_sub(1), j.checked_sub(1)), DIAG),
                    (get(i.checked_sub(1), Some(j)), UP),
                    (get(Some(i), j.checked_sub(1)), LEFT),
                ];
                let (best, f) = if i == 0 && j == 0 {
                    (0.0, DIAG)
                } else {
                    let mut best: Option<(f64, u8)> = None;
                    for (c, f) in candidates {
                        if let Some(c) = c {
                            if best.is_none_or(|(b, _)| c < b) {
                                best = Some((c, f));
                            }
                        }
                    }
                    best.expect("every cell but the first has a predecessor")
                };
                d[i][j] = Some(best + c);
                from[i][j] = f;
            }
        }
        let (mut i, mut j) = (n - 1, m - 1);
        let mut path = vec![(i, j)];
        while i > 0 || j > 0 {
            match from[i][j] {
                DIAG => (i, j) = (i - 1, j - 1),
                UP => i -= 1,
                _ => j -= 1,
            }
            path.push((i, j));
        }
        path.reverse();
        Warp {
            cost: d[n - 1][m - 1].expect("the last cell is in the band"),
            path,
        }
    }

    #[test]
    fn matches_the_plain_dynamic_program_exactly() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(13);
        for trial in 0..30 {
            let dim = 1 + trial % 3;
            let n = rng.random_range(1..60);
            let m = rng.random_range(1..60);
            // Coarse values make ties common.
            let a: Vec<f64> = (0..n * dim)
                .map(|_| rng.random_range(0..3) as f64)
                .collect();
            let b: Vec<f64> = (0..m * dim)
                .map(|_| rng.random_range(0..3) as f64)
                .collect();
            for band in [None, Some(0), Some(3)] {
                assert_eq!(
                    dtw(&a, &b, dim, band),
                    plain(&a, &b, dim, band),
                    "{trial} {band:?}"
                );
            }
        }
    }

    #[test]
    fn a_wide_band_equals_the_full_grid_and_a_narrow_one_is_no_better() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let a: Vec<f64> = (0..30).map(|_| rng.random_range(-1.0..1.0)).collect();
        let b: Vec<f64> = (0..40).map(|_| rng.random_range(-1.0..1.0)).collect();
        let full = dtw(&a, &b, 1, None);
        assert_eq!(dtw(&a, &b, 1, Some(100)).cost, full.cost);
        let narrow = dtw(&a, &b, 1, Some(0));
        assert!(narrow.cost >= full.cost);
        assert_eq!(*narrow.path.last().unwrap(), (29, 39));
    }

    /// Distances that overflow to infinity make every cost infinite; the path must still
    /// be a warping path inside the grid (it used to step left of column 0 and panic).
    #[test]
    fn overflowing_distances_give_a_path_inside_the_grid() {
        let a = [0.0, 1.0, 2.0, 3.0];
        let b = [1e200, 2e200, 3e200, 4e200, 5e200];
        for band in [None, Some(0), Some(1)] {
            let w = dtw(&a, &b, 1, band);
            assert_eq!(w.cost, f64::INFINITY);
            assert_eq!(w.path[0], (0, 0));
            assert_eq!(*w.path.last().unwrap(), (3, 4));
            for s in w.path.windows(2) {
                let (di, dj) = (s[1].0 - s[0].0, s[1].1 - s[0].1);
                assert!(di <= 1 && dj <= 1 && di + dj >= 1, "{band:?}: {:?}", w.path);
            }
            assert_eq!(w, plain(&a, &b, 1, band), "{band:?}");
        }
        let w = dtw(&[f64::MAX, -f64::MAX], &[-f64::MAX, f64::MAX, 0.0], 1, None);
        assert_eq!(*w.path.last().unwrap(), (1, 2));
    }

    #[test]
    fn a_shifted_copy_is_aligned_to_its_original() {
        let a: Vec<f64> = (0..50).map(|i| (i as f64 * 0.1).sin()).collect();
        let b: Vec<f64> = (0..50)
            .map(|i| ((i as f64 - 5.0).max(0.0) * 0.1).sin())
            .collect();
        let w = dtw(&a, &b, 1, None);
        assert!(w.path.contains(&(20, 25)));
        let t: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let mt = matched_times(&w.path, &t, 50);
        assert_eq!(mt[0], 0.0);
        assert_eq!(mt[1], 6.0);
        assert_eq!(mt[49], 49.0);
        assert!(mt.windows(2).all(|p| p[1] >= p[0]));
    }
}
