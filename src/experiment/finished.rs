//! A finished (variant, case) pair as the outputs need it, however it was obtained:
//! solved by this run, read back from the record an earlier run left (`clamp run
//! --resume`), or from a shard's files (`clamp merge`). Its entry of `metrics.json`
//! with the start, goal and marks the figures show, and its trajectories.

use serde::Deserialize;
use serde_json::{json, Value};

use super::figures::DrawnCase;
use super::outcome::CaseOutcome;
use crate::api::certificate::ClosestPoint;
use crate::api::{Error, InputKind, Location, Result, Trajectory};
use crate::plot::Marks;

/// One finished pair.
#[derive(Debug, Clone)]
pub struct FinishedCase {
    /// Its entry of `metrics.json` (with the case's 0-based `index`).
    pub entry: Value,
    /// The start used.
    pub start: Vec<f64>,
    /// The goal used.
    pub goal: Vec<f64>,
    /// The certified closest point and the via-points.
    pub marks: Marks,
    /// The reproduced trajectory (joint space for a whole arm).
    pub trajectory: Trajectory,
    /// The end-effector path of a whole arm.
    pub end_effector: Option<Trajectory>,
}

/// The fields of a certified closest point in `metrics.json` (a clearance written as
/// `null` was not finite: −∞).
#[derive(Deserialize)]
struct Closest {
    clearance: Option<f64>,
    interval: usize,
    fraction: f64,
    time: f64,
    sphere: usize,
    obstacle: usize,
    obstacle_label: String,
    centre: [f64; 3],
}

/// The value at `key` of a case entry as a `T`.
fn parse<T: serde::de::DeserializeOwned>(
    v: Value,
    origin: &str,
    field: &str,
    key: &str,
) -> Result<T> {
    serde_json::from_value(v).map_err(|e| {
        Error::input(
            origin,
            Location::Field(format!("{field}.{key}")),
            InputKind::WrongType,
            e.to_string(),
        )
    })
}

impl FinishedCase {
    /// The pair as this run solved it: case `index` (0-based) of the experiment.
    pub fn solved(index: usize, c: &CaseOutcome) -> FinishedCase {
        let mut entry = serde_json::to_value(c).expect("case outcome serialises");
        entry["index"] = json!(index);
        FinishedCase {
            entry,
            start: c.start.clone(),
            goal: c.goal.clone(),
            marks: Marks {
                closest: c.assessment.clearance.as_ref().map(|x| x.closest.clone()),
                via: c.via.clone(),
            },
            trajectory: c.trajectory.clone(),
            end_effector: c.end_effector.clone(),
        }
    }

    /// The pair from its `metrics.json` entry `entry` (at `field` of `origin`, for
    /// errors) and its trajectories.
    pub fn read(
        entry: Value,
        trajectory: Trajectory,
        end_effector: Option<Trajectory>,
        origin: &str,
        field: &str,
    ) -> Result<FinishedCase> {
        let get = |key: &str| -> Result<Value> {
            entry.get(key).cloned().ok_or_else(|| {
                Error::input(
                    origin,
                    Location::Field(format!("{field}.{key}")),
                    InputKind::MissingField,
                    format!("expected `{key}`"),
                )
            })
        };
        let start: Vec<f64> = parse(get("start")?, origin, field, "start")?;
        let goal: Vec<f64> = parse(get("goal")?, origin, field, "goal")?;
        let via: Vec<(f64, Vec<f64>)> = parse(get("via")?, origin, field, "via")?;
        let closest = match entry.pointer("/assessment/clearance/closest") {
            None | Some(Value::Null) => None,
            Some(v) => {
                let p: Closest = parse(v.clone(), origin, field, "assessment.clearance.closest")?;
                Some(ClosestPoint {
                    clearance: p.clearance.unwrap_or(f64::NEG_INFINITY),
                    interval: p.interval,
                    fraction: p.fraction,
                    time: p.time,
                    sphere: p.sphere,
                    obstacle: p.obstacle,
                    obstacle_label: p.obstacle_label,
                    centre: p.centre,
                })
            }
        };
        Ok(FinishedCase {
            entry,
            start,
            goal,
            marks: Marks { closest, via },
            trajectory,
            end_effector,
        })
    }

    /// The figures' view of it.
    pub fn drawn(&self) -> DrawnCase<'_> {
        DrawnCase {
            start: &self.start,
            goal: &self.goal,
            marks: self.marks.clone(),
            trajectory: &self.trajectory,
            end_effector: self.end_effector.as_ref(),
        }
    }
}
