//! The certified clearance of a continuous path: the minimum signed distance (minus the
//! sphere radius) of every body sphere along the cubic Hermite curve between
//! consecutive states, to a stated tolerance, by conservative advancement.
//!
//! The signed distance is 1-Lipschitz, and over the interval `i` the centre of sphere
//! `k` moves no faster than `V_k = Body::centre_speed_bound(k, r)` per unit of the
//! fraction `s`, with `r_j = max_s |dp_j/ds|` exact for the cubic. So a clearance `g`
//! measured at `s` holds `g(s') ≥ g − V_k |s' − s|`: the next sample is placed where
//! that bound reaches the best clearance found so far less the tolerance. The reported
//! minimum is attained by the path; the true minimum lies within the tolerance below it
//! (or at the reported lower bound, when a sample budget ran out).

use nalgebra::{DMatrix, Vector3};
use serde::Serialize;

use crate::body::Body;
use crate::error::{Error, InputKind, Location, Result};
use crate::hermite::{hermite_position, hermite_weights, HermiteCubic};
use crate::scene::Scene;

/// The default tolerance of the certified clearance (m).
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// The most samples one interval may take before the rest of it is bounded from the
/// samples it has (a path whose speed bound is huge against the tolerance).
const INTERVAL_BUDGET: usize = 200_000;

/// A point of a path and its clearance to the nearest obstacle there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosestPoint {
    /// Signed distance minus the sphere's radius (m), attained at this point.
    pub clearance: f64,
    /// The curve from state `interval` to state `interval + 1` holds the point.
    pub interval: usize,
    /// The fraction `s ∈ [0, 1]` of that interval.
    pub fraction: f64,
    /// The time of the point (s).
    pub time: f64,
    /// The body sphere (0 for a point body).
    pub sphere: usize,
    /// The obstacle, as an index into the scene.
    pub obstacle: usize,
    /// The obstacle's label (its name, or its shape's name).
    pub obstacle_label: String,
    /// The sphere's centre there (world, m).
    pub centre: [f64; 3],
}

/// The certified minimum clearance of a continuous path in a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClearanceCertificate {
    /// Where the path comes closest: its clearance is attained by the path.
    pub closest: ClosestPoint,
    /// The continuous path's clearance is at least this (m): `closest.clearance −
    /// tolerance`, or less where an interval ran out of samples.
    pub lower_bound: f64,
    /// The tolerance the minimum is certified to (m).
    pub tolerance: f64,
    /// Distance evaluations made (spheres × points).
    pub evaluations: usize,
}

/// The certified clearance of the path `states` (`D × (N+1)`, positions first, at
/// `times`) of `body` in `scene`, to `tolerance` (m, > 0): every sphere's centre along
/// the cubic Hermite curve of every interval. `None` for a scene without obstacles or a
/// body without spheres.
pub fn certify_clearance(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    tolerance: f64,
) -> Result<Option<ClearanceCertificate>> {
    let path = Path::new(body, states, times, tolerance)?;
    if scene.is_empty() || body.sphere_count() == 0 {
        return Ok(None);
    }
    let nearest = |c: &Vector3<f64>, limit: f64| scene.nearest_below(c, limit);
    Ok(Some(path.certify(&nearest, scene)))
}

/// [`certify_clearance`] to each obstacle of `scene` on its own, in scene order (none
/// for a body without spheres).
pub fn certify_clearance_per_obstacle(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    tolerance: f64,
) -> Result<Vec<ClearanceCertificate>> {
    let path = Path::new(body, states, times, tolerance)?;
    if body.sphere_count() == 0 {
        return Ok(Vec::new());
    }
    Ok(scene
        .obstacles()
        .iter()
        .enumerate()
        .map(|(index, o)| {
            let nearest = |c: &Vector3<f64>, limit: f64| {
                let d = o.signed_distance(c);
                (d < limit).then_some((index, d))
            };
            path.certify(&nearest, scene)
        })
        .collect())
}

/// Every interval and sphere whose clearance along the continuous path falls below
/// `level` (m): the closest point of each, certified to `tolerance`, the states
/// themselves included (fraction 0 or 1). Lets a solver add checks where the path came
/// closer than its margin between the points it checked.
pub fn clearance_below(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    level: f64,
    tolerance: f64,
) -> Result<Vec<ClosestPoint>> {
    let path = Path::new(body, states, times, tolerance)?;
    if scene.is_empty() || body.sphere_count() == 0 {
        return Ok(Vec::new());
    }
    let nearest = |c: &Vector3<f64>, limit: f64| scene.nearest_below(c, limit);
    let mut run = Advance::new(&path, &nearest);
    Ok(run
        .below(level)
        .into_iter()
        .map(|s| path.point(s, scene))
        .collect())
}

/// A path checked for certification: body, states, times, tolerance.
struct Path<'a> {
    body: &'a dyn Body,
    states: &'a DMatrix<f64>,
    times: &'a [f64],
    tolerance: f64,
    d: usize,
}

/// A sample: sphere `sphere` at fraction `s` of interval `interval`, nearest obstacle
/// `obstacle`.
#[derive(Debug, Clone, Copy)]
struct Sample {
    clearance: f64,
    interval: usize,
    s: f64,
    sphere: usize,
    obstacle: usize,
}

impl<'a> Path<'a> {
    fn new(
        body: &'a dyn Body,
        states: &'a DMatrix<f64>,
        times: &'a [f64],
        tolerance: f64,
    ) -> Result<Self> {
        let d = body.position_dim();
        let bad = |field: &str, what: String| {
            Err(Error::input(
                "certified clearance",
                Location::Field(field.into()),
                InputKind::InvalidValue,
                what,
            ))
        };
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return bad("tolerance", format!("found {tolerance}, expected > 0 (m)"));
        }
        if states.nrows() < 2 * d || states.ncols() != times.len() || times.is_empty() {
            return bad(
                "states",
                format!(
                    "found {}×{} states and {} times, expected at least {} rows and one time per state",
                    states.nrows(),
                    states.ncols(),
                    times.len(),
                    2 * d
                ),
            );
        }
        if states.iter().chain(times).any(|v| !v.is_finite())
            || times.windows(2).any(|w| w[1] <= w[0])
        {
            return bad(
                "states",
                "expected finite states at strictly increasing times".into(),
            );
        }
        Ok(Path {
            body,
            states,
            times,
            tolerance,
            d,
        })
    }

    fn intervals(&self) -> usize {
        self.states.ncols().saturating_sub(1)
    }

    /// The state `i`'s positions and velocities (`2d` of the column).
    fn state(&self, i: usize) -> &[f64] {
        let rows = self.states.nrows();
        &self.states.as_slice()[i * rows..i * rows + 2 * self.d]
    }

    /// The position at fraction `s` of interval `i` (state `i` itself at `s = 0`, and
    /// the last state for a path of one state).
    fn position(&self, i: usize, s: f64, out: &mut [f64]) {
        if i >= self.intervals() {
            out.copy_from_slice(&self.state(i.min(self.states.ncols() - 1))[..self.d]);
            return;
        }
        let w = hermite_weights(s, self.times[i + 1] - self.times[i]);
        hermite_position(self.state(i), self.state(i + 1), &w, out);
    }

    /// The certificate of this path to the obstacles `nearest` finds (indices into
    /// `scene`).
    fn certify(&self, nearest: &Nearest<'_>, scene: &Scene) -> ClearanceCertificate {
        let mut run = Advance::new(self, nearest);
        let best = run.global();
        ClearanceCertificate {
            closest: self.point(best, scene),
            lower_bound: run.lower_bound.min(best.clearance - self.tolerance),
            tolerance: self.tolerance,
            evaluations: run.evaluations,
        }
    }

    fn point(&self, s: Sample, scene: &Scene) -> ClosestPoint {
        let mut p = vec![0.0; self.d];
        self.position(s.interval, s.s, &mut p);
        let mut centres = vec![Vector3::zeros(); self.body.sphere_count()];
        self.body.centres(&p, &mut centres, None);
        let c = centres[s.sphere];
        let time = match self.intervals() {
            0 => self.times[0],
            _ => {
                let i = s.interval.min(self.intervals() - 1);
                self.times[i] + s.s * (self.times[i + 1] - self.times[i])
            }
        };
        ClosestPoint {
            clearance: s.clearance,
            interval: s.interval,
            fraction: s.s,
            time,
            sphere: s.sphere,
            obstacle: s.obstacle,
            obstacle_label: scene.obstacles()[s.obstacle].label().to_string(),
            centre: [c.x, c.y, c.z],
        }
    }
}

/// The nearest obstacle closer than a limit: `(index, signed distance)`.
type Nearest<'n> = dyn Fn(&Vector3<f64>, f64) -> Option<(usize, f64)> + 'n;

/// One run of conservative advancement over a path, with its buffers.
struct Advance<'p, 'n> {
    path: &'p Path<'p>,
    nearest: &'n Nearest<'n>,
    centres: Vec<Vector3<f64>>,
    p: Vec<f64>,
    rates: Vec<f64>,
    /// Per sphere of the interval in work: certified up to `reach` from the start and
    /// from `back` to the end; speed bound; the last sample's fraction, clearance and
    /// obstacle.
    reach: Vec<f64>,
    back: Vec<f64>,
    speed: Vec<f64>,
    last: Vec<(f64, f64, usize)>,
    /// The clearance of every sphere at every state, `(clearance, obstacle)`.
    at_states: Vec<(f64, usize)>,
    lower_bound: f64,
    evaluations: usize,
}

impl<'p, 'n> Advance<'p, 'n> {
    fn new(path: &'p Path<'p>, nearest: &'n Nearest<'n>) -> Self {
        let spheres = path.body.sphere_count();
        let mut run = Advance {
            path,
            nearest,
            centres: vec![Vector3::zeros(); spheres],
            p: vec![0.0; path.d],
            rates: vec![0.0; path.d],
            reach: vec![0.0; spheres],
            back: vec![1.0; spheres],
            speed: vec![0.0; spheres],
            last: vec![(0.0, 0.0, 0); spheres],
            at_states: Vec::with_capacity(spheres * path.states.ncols()),
            lower_bound: f64::INFINITY,
            evaluations: 0,
        };
        for i in 0..path.states.ncols() {
            run.place(i, 0.0);
            for k in 0..spheres {
                let g = run.clearance(k, f64::INFINITY);
                run.at_states.push(g.unwrap_or((f64::INFINITY, 0)));
            }
        }
        run
    }

    /// Sphere centres at fraction `s` of interval `i`.
    fn place(&mut self, i: usize, s: f64) {
        self.path.position(i, s, &mut self.p);
        self.path.body.centres(&self.p, &mut self.centres, None);
    }

    /// Sphere `k`'s clearance at the placed point and its obstacle, when its distance is
    /// below `limit` (plus its radius).
    fn clearance(&mut self, k: usize, limit: f64) -> Option<(f64, usize)> {
        self.evaluations += 1;
        let r = self.path.body.radius(k);
        // A distance that is not a number certifies nothing: it counts as −∞.
        let d = (self.nearest)(&self.centres[k], limit + r).map(|(o, d)| (d - r, o));
        match d {
            Some((g, o)) if g.is_nan() => Some((f64::NEG_INFINITY, o)),
            other => other,
        }
    }

    fn state_sample(&self, i: usize, k: usize) -> Sample {
        let spheres = self.centres.len();
        let (clearance, obstacle) = self.at_states[i * spheres + k];
        let n = self.path.intervals();
        let (interval, s) = if i < n || n == 0 {
            (i, 0.0)
        } else {
            (n - 1, 1.0)
        };
        Sample {
            clearance,
            interval,
            s,
            sphere: k,
            obstacle,
        }
    }

    /// The smallest clearance of the whole path.
    fn global(&mut self) -> Sample {
        let spheres = self.centres.len();
        let mut best = self.state_sample(0, 0);
        for i in 0..self.path.states.ncols() {
            for k in 0..spheres {
                let s = self.state_sample(i, k);
                if s.clearance < best.clearance {
                    best = s;
                }
            }
        }
        // Intervals whose ends come closest first, so the best prunes the rest early.
        let mut order: Vec<(f64, usize)> = (0..self.path.intervals())
            .map(|i| {
                let lo = (0..spheres)
                    .map(|k| {
                        let a = self.at_states[i * spheres + k].0;
                        a.min(self.at_states[(i + 1) * spheres + k].0)
                    })
                    .fold(f64::INFINITY, f64::min);
                (lo, i)
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut goal = Goal::Smallest(best);
        for (_, i) in order {
            self.interval(i, &mut goal);
        }
        match goal {
            Goal::Smallest(best) => best,
            Goal::Below { .. } => unreachable!("the goal stays the smallest"),
        }
    }

    /// The closest point of every interval and sphere below `level`.
    fn below(&mut self, level: f64) -> Vec<Sample> {
        let spheres = self.centres.len();
        let mut out = Vec::new();
        if self.path.intervals() == 0 {
            for k in 0..spheres {
                let s = self.state_sample(0, k);
                if s.clearance < level {
                    out.push(s);
                }
            }
        }
        for i in 0..self.path.intervals() {
            let per: Vec<Option<Sample>> = (0..spheres)
                .map(|k| {
                    let a = self.state_sample(i, k);
                    let mut b = self.state_sample(i + 1, k);
                    (b.interval, b.s) = (i, 1.0);
                    let m = if a.clearance <= b.clearance { a } else { b };
                    (m.clearance < level).then_some(m)
                })
                .collect();
            let mut goal = Goal::Below { level, per };
            self.interval(i, &mut goal);
            if let Goal::Below { per, .. } = goal {
                out.extend(per.into_iter().flatten());
            }
        }
        out
    }

    /// Conservative advancement over interval `i`, for `goal`.
    fn interval(&mut self, i: usize, goal: &mut Goal) {
        let spheres = self.centres.len();
        let (a, b) = (self.path.state(i), self.path.state(i + 1));
        let dt = self.path.times[i + 1] - self.path.times[i];
        for j in 0..self.path.d {
            self.rates[j] = HermiteCubic::new(a, b, j, dt).max_abs_ds();
        }
        let tol = self.path.tolerance;
        let mut active = 0;
        for k in 0..spheres {
            let v = self.path.body.centre_speed_bound(k, &self.rates);
            let (g0, o0) = self.at_states[i * spheres + k];
            let g1 = self.at_states[(i + 1) * spheres + k].0;
            let m = goal.level(k);
            self.speed[k] = v;
            self.last[k] = (0.0, g0, o0);
            if !v.is_finite() {
                // No bound on how fast the sphere moves: nothing between the states is
                // certified.
                self.lower_bound = f64::NEG_INFINITY;
                (self.reach[k], self.back[k]) = (1.0, 0.0);
                continue;
            }
            if v > 0.0 {
                self.reach[k] = (g0 - m + tol) / v;
                self.back[k] = 1.0 - (g1 - m + tol) / v;
            } else {
                (self.reach[k], self.back[k]) = (1.0, 0.0);
            }
            if self.reach[k] < self.back[k] {
                active += 1;
            }
        }
        let mut samples = 0;
        while active > 0 {
            if samples == INTERVAL_BUDGET {
                self.bound_the_rest(i, goal);
                return;
            }
            samples += 1;
            // The next point: where the least certified sphere's reach ends.
            let s = (0..spheres)
                .filter(|&k| self.reach[k] < self.back[k])
                .map(|k| self.reach[k])
                .fold(f64::INFINITY, f64::min);
            self.place(i, s);
            active = 0;
            for k in 0..spheres {
                if self.reach[k] >= self.back[k] {
                    continue;
                }
                if self.reach[k] > s {
                    // Certified past this point already: sampled where its reach ends.
                    active += 1;
                    continue;
                }
                let v = self.speed[k];
                // A distance beyond this limit certifies the rest of the interval at once.
                let limit = goal.level(k) - tol + v * (self.back[k] - s);
                match self.clearance(k, limit) {
                    None => self.reach[k] = 1.0,
                    Some((g, obstacle)) => {
                        goal.record(Sample {
                            clearance: g,
                            interval: i,
                            s,
                            sphere: k,
                            obstacle,
                        });
                        self.last[k] = (s, g, obstacle);
                        let step = (g - goal.level(k) + tol) / v;
                        self.reach[k] = self.reach[k].max(s + step);
                    }
                }
                if self.reach[k] < self.back[k] {
                    active += 1;
                }
            }
        }
    }

    /// The budget ran out in interval `i`: bound every sphere's uncertified rest from its
    /// last sample (for [`Goal::Below`], a sample at that bound marks the place).
    fn bound_the_rest(&mut self, i: usize, goal: &mut Goal) {
        for k in 0..self.centres.len() {
            if self.reach[k] < self.back[k] {
                let (s, g, obstacle) = self.last[k];
                let bound = g - self.speed[k] * (self.back[k] - s);
                self.lower_bound = self.lower_bound.min(bound);
                if let Goal::Below { .. } = goal {
                    goal.record(Sample {
                        clearance: bound,
                        interval: i,
                        s,
                        sphere: k,
                        obstacle,
                    });
                }
            }
        }
    }
}

/// What an advancement looks for.
enum Goal {
    /// The smallest clearance of all: every sphere is certified above the best so far.
    Smallest(Sample),
    /// Each sphere's smallest clearance where it is below `level`.
    Below {
        /// The clearance of interest.
        level: f64,
        /// Per sphere, its smallest sample below `level` so far.
        per: Vec<Option<Sample>>,
    },
}

impl Goal {
    /// The clearance sphere `k` must be certified above (less the tolerance).
    fn level(&self, k: usize) -> f64 {
        match self {
            Goal::Smallest(best) => best.clearance,
            Goal::Below { level, per } => per[k].map_or(*level, |s| s.clearance.min(*level)),
        }
    }

    fn record(&mut self, sample: Sample) {
        match self {
            Goal::Smallest(best) => {
                if sample.clearance < best.clearance {
                    *best = sample;
                }
            }
            Goal::Below { level, per } => {
                let k = sample.sphere;
                if sample.clearance < *level
                    && per[k].is_none_or(|b| sample.clearance < b.clearance)
                {
                    per[k] = Some(sample);
                }
            }
        }
    }
}
