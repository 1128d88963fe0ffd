//! [`MapCache`]: the task state (and Jacobian) of the last joint state each key was mapped
//! at, shared by the factors that read the same states. The prior's transition factors
//! `i − 1` and `i` both map state `i` through forward kinematics; with the cache each
//! linearisation maps every state once.

use std::sync::Mutex;

use clamp_api::TaskMap;
use nalgebra::DMatrix;

/// One key's last mapping.
#[derive(Default)]
struct Entry {
    /// The joint state it was mapped at (empty: nothing yet).
    joint: Vec<f64>,
    /// Its task state.
    task: Vec<f64>,
    /// Its Jacobian, when it was asked for.
    jacobian: Option<DMatrix<f64>>,
}

/// Per-key memo of [`TaskMap::map`]: a hit returns the very numbers a fresh call would
/// (the map is a pure function of the joint state, compared bit for bit).
pub struct MapCache {
    entries: Vec<Mutex<Entry>>,
}

impl MapCache {
    /// A cache for keys `0..keys` (other keys are mapped uncached).
    pub fn new(keys: usize) -> Self {
        MapCache {
            entries: (0..keys).map(|_| Mutex::new(Entry::default())).collect(),
        }
    }

    /// `map.map(joint, task, jacobian)`, reusing the last result for `key` when `joint`
    /// equals its last joint state (and, if a Jacobian is wanted, one was computed).
    pub fn map(
        &self,
        map: &dyn TaskMap,
        key: usize,
        joint: &[f64],
        task: &mut [f64],
        jacobian: Option<&mut DMatrix<f64>>,
    ) {
        let Some(slot) = self.entries.get(key) else {
            return map.map(joint, task, jacobian);
        };
        let mut e = slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let same = e.joint.len() == joint.len()
            && e.joint
                .iter()
                .zip(joint)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        let hit = same && (jacobian.is_none() || e.jacobian.is_some());
        if !hit {
            let Entry {
                joint: j,
                task: t,
                jacobian: m,
            } = &mut *e;
            j.clear();
            j.extend_from_slice(joint);
            t.resize(task.len(), 0.0);
            match (&jacobian, m.as_mut()) {
                (Some(want), Some(m)) if m.shape() == want.shape() => {}
                (Some(want), _) => *m = Some(DMatrix::zeros(want.nrows(), want.ncols())),
                (None, _) => *m = None,
            }
            map.map(joint, t, m.as_mut());
        }
        task.copy_from_slice(&e.task);
        if let (Some(out), Some(m)) = (jacobian, e.jacobian.as_ref()) {
            out.copy_from(m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A map `x ↦ [x0², x0 x1, 0, 0]` counting its calls.
    struct Counting(AtomicUsize);

    impl TaskMap for Counting {
        fn joint_position_dim(&self) -> usize {
            1
        }
        fn task_position_dim(&self) -> usize {
            2
        }
        fn map(&self, x: &[f64], y: &mut [f64], j: Option<&mut DMatrix<f64>>) {
            self.0.fetch_add(1, Ordering::Relaxed);
            y.copy_from_slice(&[x[0] * x[0], x[0] * x[1], 0.0, 0.0]);
            if let Some(j) = j {
                j.fill(0.0);
                j[(0, 0)] = 2.0 * x[0];
                j[(1, 0)] = x[1];
                j[(1, 1)] = x[0];
            }
        }
    }

    #[test]
    fn a_repeated_state_is_mapped_once_and_a_changed_one_again() {
        let f = Counting(AtomicUsize::new(0));
        let cache = MapCache::new(2);
        let (mut y, mut j) = ([0.0; 4], DMatrix::zeros(4, 2));
        cache.map(&f, 0, &[2.0, 3.0], &mut y, Some(&mut j));
        cache.map(&f, 0, &[2.0, 3.0], &mut y, Some(&mut j));
        cache.map(&f, 0, &[2.0, 3.0], &mut y, None);
        assert_eq!(f.0.load(Ordering::Relaxed), 1);
        assert_eq!(y, [4.0, 6.0, 0.0, 0.0]);
        assert_eq!((j[(0, 0)], j[(1, 0)], j[(1, 1)]), (4.0, 3.0, 2.0));
        // Without a Jacobian first, then with one: mapped again.
        cache.map(&f, 1, &[1.0, 1.0], &mut y, None);
        cache.map(&f, 1, &[1.0, 1.0], &mut y, Some(&mut j));
        assert_eq!(f.0.load(Ordering::Relaxed), 3);
        assert_eq!((j[(0, 0)], j[(1, 0)], j[(1, 1)]), (2.0, 1.0, 1.0));
        // A changed state, and a key beyond the cache.
        cache.map(&f, 0, &[2.0, 3.5], &mut y, None);
        cache.map(&f, 5, &[2.0, 3.5], &mut y, None);
        assert_eq!(f.0.load(Ordering::Relaxed), 5);
        assert_eq!(y, [4.0, 7.0, 0.0, 0.0]);
    }
}
