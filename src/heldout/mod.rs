//! The held-out benchmark (`clamp heldout`): for every synthetic skill ([`skills`]) and
//! every demonstration `k` of it, learn from the other `K − 1` (each weighed in the room it
//! was recorded in), reproduce from demo `k`'s start to its goal in demo `k`'s room, and
//! score the reproduction against demo `k` ([`score`]). Learned priors are compared with
//! two [`baselines`] that know the same start and goal.
//!
//! A reproduction uses the `start` and `goal` events at the held-out demo's first and
//! last positions, and, when its room has obstacles, the `collision-hinge` with its
//! defaults; the solver is Gauss-Newton. The demo is put on the training grid by the same
//! preprocessing as the training demos (`preprocess_onto`).

pub mod baselines;
pub mod score;
pub mod skills;

use std::sync::Arc;

use crate::api::registry::{PluginSpec, Registry};
use crate::api::{
    Demonstration, FactorGraph, GaussMarkovPrior, Likelihood, PointBody, Result, Scene,
};
use crate::experiment::weigh_in_rooms;
use crate::prior::{preprocess, preprocess_onto, Preprocessing};
use crate::reproduction::{solve_task, Checks};
use crate::solvers::events::{GoalEvent, StartEvent, Target};
use crate::solvers::problem::assemble;
use crate::solvers::problem::coarse::Coarsening;
use score::Score;

/// One way of producing a trajectory from training demos, a start and a goal.
#[derive(Debug, Clone)]
pub enum Method {
    /// Learn a prior with `learner` from demos weighed by `weight`, reproduce by MAP.
    Learned {
        /// Its label in the tables.
        label: String,
        /// The learner.
        learner: Box<PluginSpec>,
        /// The weight function.
        weight: Box<PluginSpec>,
    },
    /// [`baselines::straight_line`].
    StraightLine,
    /// [`baselines::blended_mean`].
    BlendedMean,
}

impl Method {
    /// A learned method from its label and the words of its learner and weight.
    pub fn learned(label: &str, learner: &str, weight: &str) -> Result<Method> {
        Ok(Method::Learned {
            label: label.into(),
            learner: Box::new(PluginSpec::parse_word(learner, "--method")?),
            weight: Box::new(PluginSpec::parse_word(weight, "--method")?),
        })
    }

    /// Its label.
    pub fn label(&self) -> &str {
        match self {
            Method::Learned { label, .. } => label,
            Method::StraightLine => "straight line",
            Method::BlendedMean => "mean demo, blended",
        }
    }
}

/// The score of one method on one held-out demonstration.
#[derive(Debug, Clone)]
pub struct Row {
    /// The skill.
    pub skill: String,
    /// The method's label.
    pub method: String,
    /// The held-out demonstration's name.
    pub held_out: String,
    /// Its distances.
    pub score: Score,
}

/// Leave each of `demos` out in turn and score every method on it.
pub fn leave_one_out(
    skill: &str,
    demos: &[Demonstration],
    methods: &[Method],
    preprocessing: &Preprocessing,
    registry: &Registry,
) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for k in 0..demos.len() {
        let training: Vec<Demonstration> = demos
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, d)| d.clone())
            .collect();
        let trajectories = preprocess(&training, preprocessing)?;
        let held = preprocess_onto(&trajectories[0], &demos[k..=k], preprocessing)?
            .pop()
            .expect("one demo in, one out");
        let n = held.len();
        let (start, goal) = (held.position(0).to_vec(), held.position(n - 1).to_vec());
        let empty = Arc::new(Scene::empty());
        let room = demos[k].scene().unwrap_or(&empty).clone();
        for method in methods {
            let states = match method {
                Method::StraightLine => baselines::straight_line(&start, &goal, held.times()),
                Method::BlendedMean => baselines::blended_mean(&trajectories, &start, &goal),
                Method::Learned {
                    learner, weight, ..
                } => {
                    let weight = registry.weight(weight)?;
                    let weights = weigh_in_rooms(weight.as_ref(), &trajectories, &training)?;
                    let learned = registry.learner(learner)?.learn(&trajectories, &weights)?;
                    reproduce(&learned.prior, &room, &start, &goal, registry)?
                }
            };
            rows.push(Row {
                skill: skill.into(),
                method: method.label().into(),
                held_out: demos[k].source().into(),
                score: score::score(&states, held.states()),
            });
        }
    }
    Ok(rows)
}

/// The MAP trajectory of `prior` from `start` to `goal` in `room`.
fn reproduce(
    prior: &GaussMarkovPrior,
    room: &Arc<Scene>,
    start: &[f64],
    goal: &[f64],
    registry: &Registry,
) -> Result<crate::api::nalgebra::DMatrix<f64>> {
    let mut events: Vec<Box<dyn Likelihood>> = vec![
        Box::new(StartEvent::at(
            &Target::State(start.to_vec()),
            "heldout",
            "",
        )?),
        Box::new(GoalEvent::at(&Target::State(goal.to_vec()), "heldout", "")?),
    ];
    if !room.is_empty() {
        events.push(registry.likelihood(&PluginSpec::named("collision-hinge", "heldout"))?);
    }
    let body: Arc<dyn crate::api::Body> = Arc::new(PointBody::new(prior.position_dim(), 0.0));
    let graph: FactorGraph = assemble(prior, room.clone(), body.clone(), &events)?;
    let solver = registry.solver(&PluginSpec::named("gauss-newton", "heldout"))?;
    let done = solve_task(
        graph,
        prior,
        room.clone(),
        body,
        &events,
        solver.as_ref(),
        Coarsening::Auto,
        &Checks::default(),
    )?;
    Ok(done.solution.states)
}

/// The median of `values` (NaN-free; empty gives NaN).
pub fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The median RMSE and DTW distance of `method` over `rows` (of `skill`, or all skills).
pub fn medians(rows: &[Row], method: &str, skill: Option<&str>) -> Score {
    let pick = |f: fn(&Score) -> f64| {
        median(
            rows.iter()
                .filter(|r| r.method == method && skill.is_none_or(|s| r.skill == s))
                .map(|r| f(&r.score))
                .collect(),
        )
    };
    Score {
        rmse: pick(|s| s.rmse),
        dtw: pick(|s| s.dtw),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The benchmark the default κ was chosen by (`clamp heldout`, seed 1): the
    /// constant-velocity prior beats both baselines on the median over every skill, in
    /// RMSE and in DTW distance; the paper's prior does not beat the blended mean in RMSE.
    #[test]
    fn the_constant_velocity_prior_beats_both_baselines_on_held_out_demos() {
        let registry = crate::registry().unwrap();
        let methods = [
            Method::learned("cv", "batch", "obstacle-hinge").unwrap(),
            Method::learned("paper", "batch:prior=paper", "obstacle-hinge").unwrap(),
            Method::StraightLine,
            Method::BlendedMean,
        ];
        let mut rows = Vec::new();
        for name in skills::SKILLS {
            let demos = skills::skill(name, 8, 1).unwrap();
            rows.extend(
                leave_one_out(name, &demos, &methods, &Preprocessing::default(), registry).unwrap(),
            );
        }
        assert_eq!(rows.len(), 3 * 8 * 4);
        let cv = medians(&rows, "cv", None);
        let paper = medians(&rows, "paper", None);
        for baseline in ["straight line", "mean demo, blended"] {
            let b = medians(&rows, baseline, None);
            assert!(
                cv.rmse < b.rmse && cv.dtw < b.dtw,
                "{cv:?} vs {baseline} {b:?}"
            );
        }
        assert!(paper.rmse > medians(&rows, "mean demo, blended", None).rmse);
        // The reach skill, half of whose demos detour around a box, gains the most.
        let (c, p) = (
            medians(&rows, "cv", Some("reach")),
            medians(&rows, "paper", Some("reach")),
        );
        assert!(
            c.rmse < 0.8 * p.rmse && c.dtw < 0.8 * p.dtw,
            "{c:?} vs {p:?}"
        );
    }
}
