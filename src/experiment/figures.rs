//! The figures of a run (`plots/` in the output folder), in the paper's order: the
//! demonstrations with their weights (Fig. 3), the priors of the variants side by side
//! (Fig. 4), the reproductions of every case (Fig. 5), the incremental priors after each
//! update (Figs. 7–8), and the weights along each demonstration. They are drawn from
//! [`Drawn`] views, which a run makes from its outcomes and `clamp merge` from the files
//! of its shards, at the paths of the run's [`PlotFiles`].

use super::data::Data;
use super::finished::FinishedCase;
use super::layout::PlotFiles;
use super::outcome::VariantOutcome;
use crate::api::{Error, GaussMarkovPrior, Result, Scene, Trajectory};
use crate::jaco2::Robot;
use crate::plot;

/// What the figures show of one case of one variant.
pub struct DrawnCase<'a> {
    /// The start used (a position, or a configuration of a whole arm).
    pub start: &'a [f64],
    /// The goal used.
    pub goal: &'a [f64],
    /// The certified closest point and the via-points.
    pub marks: plot::Marks,
    /// The reproduced trajectory (joint space for a whole arm).
    pub trajectory: &'a Trajectory,
    /// The end-effector path of a whole arm.
    pub end_effector: Option<&'a Trajectory>,
}

/// What the figures show of one variant.
pub struct Drawn<'a> {
    /// The variant's name.
    pub name: &'a str,
    /// Its preprocessed demos.
    pub demos: &'a [Trajectory],
    /// The weight of every state of every demo.
    pub weights: &'a [Vec<f64>],
    /// The prior after each update, or the one prior.
    pub priors: &'a [GaussMarkovPrior],
    /// Per case of the run, in case order.
    pub cases: Vec<DrawnCase<'a>>,
    /// The chain of a robot body, whose arm figures show it; `None` in task space.
    pub robot: Option<&'a Robot>,
}

impl<'a> Drawn<'a> {
    /// The view of a run's learned variant `v` and its finished cases `cases`.
    pub fn of(v: &'a VariantOutcome, cases: &'a [FinishedCase]) -> Drawn<'a> {
        Drawn {
            name: &v.name,
            demos: &v.trajectories,
            weights: &v.weights,
            priors: &v.priors,
            cases: cases.iter().map(FinishedCase::drawn).collect(),
            robot: v.robot.as_ref(),
        }
    }
}

fn xyz(v: &[f64]) -> [f64; 3] {
    let p = crate::api::PointBody::point(v);
    [p.x, p.y, p.z]
}

/// The arm of `robot` along the path with its certified closest sphere, and the joints
/// over time against their limits, into `stems`.
fn arm_figures(
    stems: &(std::path::PathBuf, std::path::PathBuf),
    title: &str,
    robot: &Robot,
    c: &DrawnCase<'_>,
    scene: &Scene,
) -> Result<()> {
    let q: Vec<&[f64]> = (0..c.trajectory.len())
        .map(|i| c.trajectory.position(i))
        .collect();
    plot::chain_with(
        &stems.0,
        &format!("{title}, the arm along the reproduction"),
        robot,
        scene,
        &q,
        (q.len() / 6).max(1),
        &c.marks,
    )?;
    plot::joints(
        &stems.1,
        &format!("{title}, joints over time"),
        c.trajectory,
        &plot::JointLimits::of(robot),
    )
}

/// The demonstrations coloured by the weights of the first variant that weighs them, one
/// figure per room they were recorded in (placing: with and without the crate).
fn demo_figures(files: &PlotFiles, name: &str, data: &Data, drawn: &[Drawn<'_>]) -> Result<()> {
    let empty = Scene::empty();
    let weighted = drawn
        .iter()
        .find(|v| v.weights.iter().flatten().any(|w| *w < 1.0))
        .unwrap_or(&drawn[0]);
    let rooms = data.rooms();
    for (r, ((scene, ks), stem)) in rooms.iter().zip(&files.demos).enumerate() {
        let trajs: Vec<_> = ks.iter().map(|&k| weighted.demos[k].clone()).collect();
        let weights: Vec<_> = ks.iter().map(|&k| weighted.weights[k].clone()).collect();
        let which = if rooms.len() == 1 {
            String::new()
        } else {
            format!("in room {} of {}", r + 1, rooms.len())
        };
        plot::demos(
            stem,
            &format!(
                "{name}: demonstrations {which}, coloured by weight ({})",
                weighted.name
            ),
            &trajs,
            Some(&weights),
            scene.unwrap_or(&empty),
        )?;
    }
    Ok(())
}

/// Write every figure of a run to the stems of `files`: `cases` are the run's cases in
/// order, each with its name and scene; every [`Drawn`] holds one entry per case.
pub fn write_figures(
    files: &PlotFiles,
    name: &str,
    data: &Data,
    drawn: &[Drawn<'_>],
    cases: &[(&str, &Scene)],
) -> Result<()> {
    std::fs::create_dir_all(&files.dir).map_err(|e| Error::io(&files.dir, &e))?;
    let Some(first) = drawn.first() else {
        return Ok(());
    };
    demo_figures(files, name, data, drawn)?;
    let empty = Scene::empty();
    let room = data
        .demos
        .first()
        .and_then(|d| d.scene())
        .map_or(&empty, |s| s.as_ref());
    let priors: Vec<(&str, &GaussMarkovPrior)> = drawn
        .iter()
        .map(|v| (v.name, v.priors.last().expect("a prior")))
        .collect();
    plot::priors(
        &files.priors,
        &format!("{name}: prior mean ± 1σ"),
        &priors,
        room,
        first.demos,
    )?;
    for (k, ((case, scene), stem)) in cases.iter().zip(&files.reproductions).enumerate() {
        let paths: Vec<(&str, &Trajectory)> = drawn
            .iter()
            .map(|v| {
                let c = &v.cases[k];
                (v.name, c.end_effector.unwrap_or(c.trajectory))
            })
            .collect();
        let marks: Vec<plot::Marks> = drawn.iter().map(|v| v.cases[k].marks.clone()).collect();
        let c = &first.cases[k];
        plot::reproductions_with(
            stem,
            &format!("{name}: {case}"),
            scene,
            &paths,
            Some((xyz(c.start), xyz(c.goal))),
            &plot::ReproductionOptions {
                marks: &marks,
                demos: first.demos,
            },
        )?;
    }
    for (v, vp) in drawn.iter().zip(&files.variants) {
        for ((c, stems), (case, scene)) in v.cases.iter().zip(&vp.arm).zip(cases) {
            if let (Some(stems), Some(robot)) = (stems, v.robot) {
                let title = format!("{name}: {} / {case}", v.name);
                arm_figures(stems, &title, robot, c, scene)?;
            }
        }
        if let Some(stem) = &vp.incremental {
            let scenes: Vec<&Scene> = data
                .demos
                .iter()
                .map(|d| d.scene().map_or(&empty, |s| s.as_ref()))
                .collect();
            plot::incremental(
                stem,
                &format!("{name}: {} prior after each update", v.name),
                v.priors,
                &scenes,
            )?;
        }
        if let Some(t) = v.demos.first() {
            plot::weights(
                &vp.weights,
                &format!("{name}: weights ({})", v.name),
                t.times(),
                v.weights,
            )?;
        }
    }
    Ok(())
}
