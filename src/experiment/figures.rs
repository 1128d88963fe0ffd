//! The figures of a run (`plots/` in the output folder), in the paper's order: the
//! demonstrations with their weights (Fig. 3), the priors of the variants side by side
//! (Fig. 4), the reproductions of every case (Fig. 5), the incremental priors after each
//! update (Figs. 7–8), and the weights along each demonstration.

use std::path::Path;

use super::data::Data;
use super::outputs::slug;
use super::pipeline::{CaseOutcome, PreparedCase, VariantOutcome};
use crate::api::{Error, Result, Scene};
use crate::plot;

fn xyz(v: &[f64]) -> [f64; 3] {
    let p = crate::api::PointBody::point(v);
    [p.x, p.y, p.z]
}

/// The figures of a case reproduced with the whole arm (none for a task-space case): the
/// arm along the path with its certified closest sphere, and the joints over time
/// against their limits.
fn arm_figures(
    plots: &Path,
    name: &str,
    variant: &str,
    c: &CaseOutcome,
    scene: &Scene,
) -> Result<()> {
    if c.end_effector.is_none() || c.trajectory.position_dim() != 7 {
        return Ok(());
    }
    let q: Vec<[f64; 7]> = (0..c.trajectory.len())
        .map(|i| {
            let mut a = [0.0; 7];
            a.copy_from_slice(c.trajectory.position(i));
            a
        })
        .collect();
    let stem = format!("{}_{}", slug(variant), slug(&c.case));
    plot::arm_with(
        &plots.join(format!("arm_{stem}")),
        &format!(
            "{name}: {variant} / {}, the arm along the reproduction",
            c.case
        ),
        scene,
        &q,
        (q.len() / 6).max(1),
        &marks(c),
    )?;
    plot::joints(
        &plots.join(format!("joints_{stem}")),
        &format!("{name}: {variant} / {}, joints over time", c.case),
        &c.trajectory,
        &plot::JointLimits::of(&crate::jaco2::jaco2()),
    )
}

/// The certified closest point and the via-points of a case, for its figures.
fn marks(c: &CaseOutcome) -> plot::Marks {
    plot::Marks {
        closest: c.assessment.clearance.as_ref().map(|x| x.closest.clone()),
        via: c.via.clone(),
    }
}

/// Write every figure of a run into `dir/plots`.
pub fn write_figures(
    dir: &Path,
    name: &str,
    data: &Data,
    outcomes: &[VariantOutcome],
    cases: &[PreparedCase<'_>],
) -> Result<()> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| Error::io(&plots, &e))?;
    let empty = Scene::empty();
    let room = data
        .demos
        .first()
        .and_then(|d| d.scene())
        .map_or(&empty, |s| s.as_ref());
    let Some(first) = outcomes.first() else {
        return Ok(());
    };
    // Demonstrations coloured by the weights of the first variant that weighs them, one
    // figure per room they were recorded in (placing: with and without the crate).
    let weighted = outcomes
        .iter()
        .find(|v| v.weights.iter().flatten().any(|w| *w < 1.0))
        .unwrap_or(first);
    let mut rooms: Vec<(&Scene, Vec<usize>)> = Vec::new();
    for (k, d) in data.demos.iter().enumerate() {
        let scene = d.scene().map_or(&empty, |s| s.as_ref());
        match rooms.iter_mut().find(|(s, _)| std::ptr::eq(*s, scene)) {
            Some((_, ks)) => ks.push(k),
            None => rooms.push((scene, vec![k])),
        }
    }
    for (r, (scene, ks)) in rooms.iter().enumerate() {
        let trajs: Vec<_> = ks
            .iter()
            .map(|&k| weighted.trajectories[k].clone())
            .collect();
        let weights: Vec<_> = ks.iter().map(|&k| weighted.weights[k].clone()).collect();
        let stem = if rooms.len() == 1 {
            "demos".to_string()
        } else {
            format!("demos_room{}", r + 1)
        };
        plot::demos(
            &plots.join(stem),
            &format!(
                "{name}: demonstrations {}, coloured by weight ({})",
                if rooms.len() == 1 {
                    String::new()
                } else {
                    format!("in room {} of {}", r + 1, rooms.len())
                },
                weighted.name
            ),
            &trajs,
            Some(&weights),
            scene,
        )?;
    }
    let priors: Vec<(&str, &crate::api::GaussMarkovPrior)> = outcomes
        .iter()
        .map(|v| (v.name.as_str(), v.priors.last().expect("a prior")))
        .collect();
    plot::priors(
        &plots.join("priors"),
        &format!("{name}: prior mean ± 1σ"),
        &priors,
        room,
        &first.trajectories,
    )?;
    for (k, pc) in cases.iter().enumerate() {
        let paths: Vec<(&str, &crate::api::Trajectory)> = outcomes
            .iter()
            .map(|v| {
                let c = &v.cases[k];
                (
                    v.name.as_str(),
                    c.end_effector.as_ref().unwrap_or(&c.trajectory),
                )
            })
            .collect();
        let marks: Vec<plot::Marks> = outcomes.iter().map(|v| marks(&v.cases[k])).collect();
        let c = &first.cases[k];
        plot::reproductions_with(
            &plots.join(format!("reproduction_{}", slug(&pc.case.name))),
            &format!("{name}: {}", pc.case.name),
            &pc.scene,
            &paths,
            Some((xyz(&c.start), xyz(&c.goal))),
            &plot::ReproductionOptions {
                marks: &marks,
                demos: &first.trajectories,
            },
        )?;
    }
    for v in outcomes {
        for c in &v.cases {
            let scene = cases
                .iter()
                .find(|pc| pc.case.name == c.case)
                .map_or(&empty, |pc| pc.scene.as_ref());
            arm_figures(&plots, name, &v.name, c, scene)?;
        }
        if v.priors.len() > 1 {
            let scenes: Vec<&Scene> = data
                .demos
                .iter()
                .map(|d| d.scene().map_or(&empty, |s| s.as_ref()))
                .collect();
            plot::incremental(
                &plots.join(format!("incremental_{}", slug(&v.name))),
                &format!("{name}: {} prior after each update", v.name),
                &v.priors,
                &scenes,
            )?;
        }
        if let Some(t) = v.trajectories.first() {
            plot::weights(
                &plots.join(format!("weights_{}", slug(&v.name))),
                &format!("{name}: weights ({})", v.name),
                t.times(),
                &v.weights,
            )?;
        }
    }
    Ok(())
}
