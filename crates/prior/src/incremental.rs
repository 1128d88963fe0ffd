//! The `incremental` learner: a matrix-normal inverse-Wishart posterior per step and
//! block ([`crate::mniw`]), one weighted demo at a time (paper §IV-B).
//!
//! Its memory does not grow with the number of demos: per step and block it keeps the
//! posterior, and, only once a weight other than 1 has been seen there, a second posterior
//! with uniform weights. That one is used when the weights at that step sum (over the
//! demos so far) to less than `min_weight` (default `1e-6`; all weights zero always
//! counts), the same fallback as the batch learner's, reported: obstacle-hinge weights
//! such as `e^-200` are not zero, but next to `R⁰ = I/α` they would shrink `M` to 0 and
//! collapse the prior's mean where every demo so far was near an obstacle. The decision
//! is taken when the prior is built, so a later demo with real weight at that step
//! switches back to the weighted posterior. `min_weight = 0` falls back only when all
//! weights are zero. Besides, it keeps running moments of the first states (for `Σ0`,
//! with the same fallback) and of all states (the data scale of the variance floor). Its
//! state serialises to JSON ([`crate::state`]) so learning can stop and resume, with
//! exactly the same result as learning in one go.

use clamp_api::nalgebra::DMatrix;
use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{
    Error, IncrementalLearner, InputKind, Learned, Location, PriorLearner, Result, Trajectory,
};

use crate::conjugate::{
    combine, cv_mean, cv_noise, qc_from, scatter_about, second_moment, Combine, DynamicsPrior,
};
use crate::floor::{apply_floor_with, Floor, FloorScratch};
use crate::magnitude::check_learned_together;
use crate::memory::posterior_bytes;
use crate::mniw::{Mniw, MniwScratch};
use crate::moments::Moments;
use crate::options::{
    floor_from, min_weight_from, prior_from, strength_problem, structure_from, weak_weights,
    DEFAULT_MIN_WEIGHT, DEFAULT_VARIANCE_FLOOR, KAPPA_PARAM, MIN_WEIGHT_PARAM, PRIOR_PARAM,
    STRUCTURE_PARAM, VARIANCE_FLOOR_ABS_PARAM, VARIANCE_FLOOR_PARAM,
};
use crate::report::{
    check_inputs, finish, initial_gaussian, report_uniform, scatter_block, what, zero_transition,
    Report,
};
use crate::scale::CoordinateScale;
use crate::state_check::{computed_problem, unassimilable, unassimilable_at, Scratch};
use crate::structure::Structure;
use clamp_api::budget::require;

/// Parameters of the incremental learner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IncrementalParams {
    /// `α` of `R⁰ = I/α`; default `1e10` (paper).
    pub alpha: f64,
    /// `β` of `V⁰ = I/β`, `ν⁰ = 1/β`; default `1e10` (paper).
    pub beta: f64,
    /// Structure; default `per-axis` (see [`crate::BatchLearner`] for why).
    pub structure: Structure,
    /// Variance floor; default relative `1e-8`, absolute `0`.
    pub floor: Floor,
    /// Steps whose weights sum to less use the uniform posterior; default `1e-6`.
    pub min_weight: f64,
    /// The prior combined with the posterior when the prior is built: constant velocity
    /// (default, [`crate::conjugate`]) or the paper's (`α`, `β` alone,
    /// [`IncrementalParams::paper`]).
    pub prior: DynamicsPrior,
}

impl Default for IncrementalParams {
    fn default() -> Self {
        IncrementalParams {
            alpha: 1e10,
            beta: 1e10,
            structure: Structure::PerAxis,
            floor: Floor {
                relative: DEFAULT_VARIANCE_FLOOR,
                absolute: 0.0,
            },
            min_weight: DEFAULT_MIN_WEIGHT,
            prior: DynamicsPrior::default(),
        }
    }
}

impl IncrementalParams {
    /// The paper's learner (§IV-B): `α = β = 1e10` alone, everything else default.
    pub fn paper() -> Self {
        IncrementalParams {
            prior: DynamicsPrior::Paper,
            ..Default::default()
        }
    }
}

/// The posterior of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPosterior {
    /// `Σw` of the step's input states so far.
    pub sum_w: f64,
    /// One posterior per block.
    pub blocks: Vec<Mniw>,
    /// The uniform-weight posterior, once it differs from `blocks` (a weight ≠ 1 seen).
    pub uniform: Option<Vec<Mniw>>,
}

/// The grid and statistics, present once a demo has been assimilated.
#[derive(Debug, Clone, PartialEq)]
pub struct Posterior {
    /// Coordinate names.
    pub names: Vec<String>,
    /// The common time grid.
    pub times: Vec<f64>,
    /// Running scale of all states.
    pub scale: CoordinateScale,
    /// Running moments of the first states.
    pub initial: Moments,
    /// One posterior per step.
    pub steps: Vec<StepPosterior>,
}

/// An incremental learner in progress.
#[derive(Debug, Clone)]
pub struct Incremental {
    /// Its parameters.
    pub params: IncrementalParams,
    /// Demos assimilated.
    pub count: usize,
    /// `None` before the first demo.
    pub posterior: Option<Posterior>,
    /// Scratch: the steps before the demo being assimilated, to restore them when the
    /// demo is refused (kept between calls, so that saving them allocates nothing).
    undo: Vec<StepPosterior>,
}

/// The incremental learner plugin (module docs).
#[derive(Debug, Clone, Default)]
pub struct IncrementalLearnerPlugin {
    params: IncrementalParams,
}

impl IncrementalLearnerPlugin {
    /// The learner with the given parameters.
    pub fn new(params: IncrementalParams) -> Self {
        IncrementalLearnerPlugin { params }
    }

    /// A fresh learner.
    pub fn start(&self) -> Incremental {
        Incremental::new(self.params, 0, None)
    }
}

impl Incremental {
    /// A learner with `params` that has assimilated `count` demos into `posterior`.
    pub fn new(params: IncrementalParams, count: usize, posterior: Option<Posterior>) -> Self {
        Incremental {
            params,
            count,
            posterior,
            undo: Vec::new(),
        }
    }

    /// A fresh posterior on the grid of `demo`, once its size fits the memory budget.
    fn new_posterior(&self, demo: &Trajectory) -> Result<Posterior> {
        let dim = demo.state_dim();
        let blocks = self.params.structure.blocks(demo.position_dim());
        let sizes: Vec<usize> = blocks.iter().map(Vec::len).collect();
        let steps = demo.len() - 1;
        require(
            posterior_bytes(steps, &sizes),
            "demonstration",
            Location::Whole,
            &format!(
                "an incremental posterior of {steps} steps of state dimension {dim} ({} structure)",
                self.params.structure.name()
            ),
        )?;
        let fresh: Vec<Mniw> = blocks
            .iter()
            .map(|b| Mniw::prior(b.len(), self.params.alpha, self.params.beta))
            .collect();
        Ok(Posterior {
            names: demo.names().to_vec(),
            times: demo.times().to_vec(),
            scale: CoordinateScale::new(dim),
            initial: Moments::new(dim),
            steps: (1..demo.len())
                .map(|_| StepPosterior {
                    sum_w: 0.0,
                    blocks: fresh.clone(),
                    uniform: None,
                })
                .collect(),
        })
    }

    fn check_grid(post: &Posterior, demo: &Trajectory) -> Result<()> {
        let span = post.times[post.times.len() - 1] - post.times[0];
        let same = demo.names() == post.names.as_slice()
            && demo.len() == post.times.len()
            && demo
                .times()
                .iter()
                .zip(&post.times)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * span.max(1.0));
        if same {
            Ok(())
        } else {
            Err(Error::input(
                "demonstration",
                Location::Whole,
                InputKind::DimensionMismatch,
                format!(
                    "{} states of [{}] on t = {} .. {}; the learner's grid has {} states of [{}] on t = {} .. {} (preprocess onto its grid)",
                    demo.len(),
                    demo.names().join(", "),
                    demo.times()[0],
                    demo.times()[demo.len() - 1],
                    post.times.len(),
                    post.names.join(", "),
                    post.times[0],
                    post.times[post.times.len() - 1]
                ),
            ))
        }
    }
}

impl IncrementalLearner for Incremental {
    fn assimilate(&mut self, demo: &Trajectory, weights: &[f64]) -> Result<()> {
        check_inputs(std::slice::from_ref(demo), &[weights.to_vec()])?;
        // A refused demo leaves the learner as it was.
        let fresh = match &self.posterior {
            Some(post) => {
                Self::check_grid(post, demo)?;
                // The sums of squares so far plus this demo's must stay within range.
                check_learned_together(
                    std::slice::from_ref(demo),
                    &|_| "demonstration".to_string(),
                    "state (with the demos assimilated before)",
                    &mut post.scale.sq.clone(),
                )?;
                None
            }
            None => Some(self.new_posterior(demo)?),
        };
        let was_empty = fresh.is_some();
        if let Some(f) = fresh {
            self.posterior = Some(f);
        }
        let post = self.posterior.as_mut().expect("set above");
        // The demo goes in in place; its blocks must keep numbers a state file may hold
        // (so that every state the learner writes reads back), or everything is restored.
        let (scale, initial) = (post.scale.clone(), post.initial.clone());
        save_steps(&post.steps, &mut self.undo);
        add_demo(post, self.params.structure, demo, weights);
        if let Err(e) = check_blocks(post, &self.params) {
            if was_empty {
                self.posterior = None;
            } else {
                (post.scale, post.initial) = (scale, initial);
                save_steps(&self.undo, &mut post.steps);
            }
            return Err(e);
        }
        self.count += 1;
        Ok(())
    }

    fn count(&self) -> usize {
        self.count
    }

    fn prior(&self) -> Result<Learned> {
        let Some(post) = self.posterior.as_ref() else {
            return Err(Error::input(
                "incremental learner",
                Location::Whole,
                InputKind::TooFewRows,
                "no demonstration assimilated yet",
            ));
        };
        let dim = 2 * post.names.len();
        let floor = self.params.floor.values(&post.scale.variances())?;
        let mut report = Report::default();
        let min_weight = self.params.min_weight;
        let (mean, cov) = initial_gaussian(&post.initial, &floor, min_weight, &mut report);
        let blocks = self.params.structure.blocks(post.names.len());
        let block_floors: Vec<Vec<f64>> = blocks
            .iter()
            .map(|b| b.iter().map(|&g| floor[g]).collect())
            .collect();
        let mut scratch = FloorScratch::new(blocks[0].len());
        let scales = post.scale.variances();
        let cv = match self.params.prior {
            DynamicsPrior::Paper => None,
            DynamicsPrior::ConstantVelocity { kappa } => Some(CvBuild {
                qc: self.white_acceleration(post, &blocks),
                scales: &scales,
                kappa,
            }),
        };
        let mut transitions = Vec::with_capacity(post.steps.len());
        for (i, step) in post.steps.iter().enumerate() {
            let chosen = if weak_weights(step.sum_w, min_weight) {
                report_uniform(&mut report, Some(i), step.sum_w, self.count as f64);
                // Without a uniform posterior every weight was 1: the same thing.
                step.uniform.as_ref().unwrap_or(&step.blocks)
            } else {
                &step.blocks
            };
            let mut tr = zero_transition(dim);
            let sum_w = if std::ptr::eq(chosen, &step.blocks) {
                step.sum_w
            } else {
                self.count as f64
            };
            let uniform = step.uniform.as_ref().unwrap_or(&step.blocks);
            for (b, ((idx, post_b), f)) in blocks.iter().zip(chosen).zip(&block_floors).enumerate()
            {
                let (m, mut q) = match &cv {
                    None => (post_b.mean(), post_b.q()),
                    Some(c) => self.cv_block(post, i, idx, post_b, sum_w, &uniform[b], c)?,
                };
                if let Some(a) = apply_floor_with(&mut q, f, &mut scratch) {
                    report.add(Some(i), what::FLOOR_Q, a);
                }
                scatter_block(&mut tr, idx, &m, &q);
            }
            transitions.push(tr);
        }
        let template = Trajectory::new(
            post.names.clone(),
            post.times.clone(),
            clamp_api::nalgebra::DMatrix::zeros(dim, post.times.len()),
        )?;
        finish(
            &template,
            mean,
            cov,
            transitions,
            report.finish("incremental", self.count),
        )
    }

    fn state(&self) -> serde_json::Value {
        crate::state::to_json(self)
    }
}

/// What building a constant-velocity prior needs at every step.
struct CvBuild<'a> {
    /// `Q_c` per position coordinate.
    qc: Vec<f64>,
    /// Variances of every state coordinate over the whole data.
    scales: &'a [f64],
    /// `κ`.
    kappa: f64,
}

impl Incremental {
    /// `Q_c` from the uniform posteriors: per position coordinate, the mean over demos and
    /// steps of `(Δv)²/Δt` ([`scatter_about`] of each velocity output about `M₀`).
    fn white_acceleration(&self, post: &Posterior, blocks: &[Vec<usize>]) -> Vec<f64> {
        let d = post.names.len();
        let mut sums = vec![0.0; d];
        for (i, step) in post.steps.iter().enumerate() {
            let dt = post.times[i + 1] - post.times[i];
            let uniform = step.uniform.as_ref().unwrap_or(&step.blocks);
            for (idx, m) in blocks.iter().zip(uniform) {
                let m0 = cv_mean(idx, d, dt);
                let scatter = scatter_about(m, &m0, self.params.alpha, self.params.beta);
                for (&g, s) in idx.iter().zip(scatter) {
                    if g >= d {
                        sums[g - d] += s / dt;
                    }
                }
            }
        }
        qc_from(&sums, (self.count * post.steps.len()) as f64)
    }

    /// The constant-velocity posterior `(M, Q)` of block `idx` at step `i` from its
    /// chosen posterior `chosen` (weights summing to `sum_w`) and its uniform one.
    #[allow(clippy::too_many_arguments)]
    fn cv_block(
        &self,
        post: &Posterior,
        i: usize,
        idx: &[usize],
        chosen: &Mniw,
        sum_w: f64,
        uniform: &Mniw,
        cv: &CvBuild<'_>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let d = post.names.len();
        let dt = post.times[i + 1] - post.times[i];
        let m0 = cv_mean(idx, d, dt);
        let q_cv = cv_noise(idx, d, dt, &cv.qc);
        let s2: Vec<f64> = idx.iter().map(|&g| cv.scales[g]).collect();
        let c_hat = second_moment(uniform, self.count as f64, self.params.alpha);
        let c = Combine {
            m0: &m0,
            q_cv: &q_cv,
            s2: &s2,
            kappa: cv.kappa,
            alpha: self.params.alpha,
            beta: self.params.beta,
        };
        combine(chosen, sum_w, &c_hat, &c).ok_or_else(|| {
            Error::Numerical(format!(
                "step {i}: the constant-velocity posterior's precision does not factor"
            ))
        })
    }
}

/// The pair `(x̃, x⁺)` of block `idx` from states `x`, `x1`: `x̃ = [1, x_idx]`, `x⁺ = x1_idx`.
fn block_pair(x: &[f64], x1: &[f64], idx: &[usize], xt: &mut [f64], y: &mut [f64]) {
    xt[0] = 1.0;
    for (j, &g) in idx.iter().enumerate() {
        xt[j + 1] = x[g];
        y[j] = x1[g];
    }
}

/// Check that every block of `post` holds numbers a state file may hold: after an update
/// what can go wrong is what [`computed_problem`] checks (the rest of
/// [`numbers_problem`](crate::state_check::numbers_problem) holds by construction), and
/// the running moments of the first states and of the scale staying finite (a state whose
/// sums are already near the largest float, read from a file, overflows).
fn check_blocks(post: &Posterior, params: &IncrementalParams) -> Result<()> {
    let (im, sc) = (&post.initial, &post.scale);
    let running: [(&str, &[f64]); 7] = [
        ("initial.mean", &im.mean),
        ("initial.scatter", &im.scatter),
        ("initial.plain_mean", &im.plain_mean),
        ("initial.plain_scatter", &im.plain_scatter),
        ("scale.mean", &sc.mean),
        ("scale.m2", &sc.m2),
        ("scale.sq", &sc.sq),
    ];
    for (field, v) in running {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(unassimilable_at(
                &format!("posterior.{field}[{i}]"),
                "would overflow",
            ));
        }
    }
    let mut scratch = Scratch::default();
    for (i, step) in post.steps.iter().enumerate() {
        let uniform = step.uniform.iter().flatten().enumerate();
        let all = step
            .blocks
            .iter()
            .enumerate()
            .map(|(b, m)| ("blocks", b, m));
        for (part, b, m) in all.chain(uniform.map(|(b, m)| ("uniform", b, m))) {
            if let Some(problem) = computed_problem(m, params.beta, &mut scratch) {
                return Err(unassimilable(i, part, b, problem));
            }
        }
    }
    Ok(())
}

/// Make `to` a copy of the steps `from` (of the same grid and blocks), copying into the
/// matrices it has rather than allocating new ones.
fn save_steps(from: &[StepPosterior], to: &mut Vec<StepPosterior>) {
    if to.len() != from.len() {
        *to = from.to_vec();
        return;
    }
    for (t, f) in to.iter_mut().zip(from) {
        t.sum_w = f.sum_w;
        for (tb, fb) in t.blocks.iter_mut().zip(&f.blocks) {
            tb.copy_from(fb);
        }
        match (&mut t.uniform, &f.uniform) {
            (Some(tu), Some(fu)) => tu.iter_mut().zip(fu).for_each(|(a, b)| a.copy_from(b)),
            (tu, fu) => tu.clone_from(fu),
        }
    }
}

/// Assimilate `demo` with `weights` into `post` (on its grid, checked before).
fn add_demo(post: &mut Posterior, structure: Structure, demo: &Trajectory, weights: &[f64]) {
    for i in 0..demo.len() {
        post.scale.add(demo.state(i));
    }
    post.initial.add(demo.state(0), weights[0]);
    let blocks = structure.blocks(demo.position_dim());
    let p = blocks[0].len();
    let mut scratch = MniwScratch::new(p);
    let (mut xt, mut y) = (vec![0.0; p + 1], vec![0.0; p]);
    for (i, step) in post.steps.iter_mut().enumerate() {
        let w = weights[i];
        step.sum_w += w;
        if step.uniform.is_none() && w != 1.0 {
            step.uniform = Some(step.blocks.clone());
        }
        for (b, idx) in blocks.iter().enumerate() {
            block_pair(demo.state(i), demo.state(i + 1), idx, &mut xt, &mut y);
            step.blocks[b].assimilate(&xt, &y, w, &mut scratch);
            if let Some(u) = step.uniform.as_mut() {
                u[b].assimilate(&xt, &y, 1.0, &mut scratch);
            }
        }
    }
}

impl PriorLearner for IncrementalLearnerPlugin {
    fn learn(&self, demos: &[Trajectory], weights: &[Vec<f64>]) -> Result<Learned> {
        check_inputs(demos, weights)?;
        let mut l = self.start();
        for (k, (d, w)) in demos.iter().zip(weights).enumerate() {
            l.assimilate(d, w)
                .map_err(|e| e.with_origin(format!("demonstrations[{k}]")))?;
        }
        l.prior()
    }

    fn incremental(&self) -> Option<Box<dyn IncrementalLearner>> {
        Some(Box::new(self.start()))
    }

    fn resume(
        &self,
        state: &serde_json::Value,
        origin: &str,
    ) -> Option<Result<Box<dyn IncrementalLearner>>> {
        Some(
            crate::state::from_json(state, origin)
                .map(|l| Box::new(l) as Box<dyn IncrementalLearner>),
        )
    }
}

/// The parameters of the `incremental` plugin.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "alpha",
        ParamType::Float,
        ParamDefault::Float(1e10),
        "α > 0 of the matrix-normal prior R⁰ = I/α (paper: 1e10; equals batch with λ = 1/α)",
    ),
    ParamSpec::new(
        "beta",
        ParamType::Float,
        ParamDefault::Float(1e10),
        "β > 0 of the inverse-Wishart prior V⁰ = I/β, ν⁰ = 1/β (paper: 1e10)",
    ),
    STRUCTURE_PARAM,
    VARIANCE_FLOOR_PARAM,
    VARIANCE_FLOOR_ABS_PARAM,
    MIN_WEIGHT_PARAM,
    PRIOR_PARAM,
    KAPPA_PARAM,
];

/// Read and check the parameters of the `incremental` plugin.
pub fn params_from(params: &Params) -> Result<IncrementalParams> {
    let strength = |name: &str| {
        let v = params.positive(name)?;
        match strength_problem(v) {
            None => Ok(v),
            Some(msg) => Err(params.invalid(name, msg)),
        }
    };
    Ok(IncrementalParams {
        alpha: strength("alpha")?,
        beta: strength("beta")?,
        structure: structure_from(params)?,
        floor: floor_from(params)?,
        min_weight: min_weight_from(params)?,
        prior: prior_from(params)?,
    })
}

fn build(params: &Params) -> Result<Box<dyn PriorLearner>> {
    Ok(Box::new(IncrementalLearnerPlugin::new(params_from(
        params,
    )?)))
}

inventory::submit! {
    Plugin::new(
        "incremental",
        "matrix-normal inverse-Wishart updates, one weighted demo at a time; resumable state (paper §IV-B)",
        PARAMS,
        Builder::Learner(build),
    )
}
