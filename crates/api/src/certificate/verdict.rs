//! The verdict on a reproduction: `valid`, or `invalid` with every reason, from its
//! certificate ([`Assessment`]) and documented thresholds ([`Thresholds`]).

use std::fmt;

use serde::{Deserialize, Serialize};

use super::clearance::{ClearanceCertificate, ClosestPoint};
use super::motion::MotionCheck;
use crate::error::{Error, InputKind, Location, Result};
use crate::solver::Termination;

/// What a reproduction must hold to be valid; defaults in the field docs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Thresholds {
    /// The certified lower bound of the clearance must be at least this (m). Default 0:
    /// no point of the continuous path may be inside an obstacle.
    pub min_clearance: f64,
    /// Every event (start, goal, via-point, ...) must be met within this many standard
    /// deviations (the whitened residual's norm). Default 3.
    pub max_event_sigmas: f64,
    /// Velocity limits (a robot's) are scaled by this before they are checked (> 0).
    /// Default 1.
    pub velocity_scale: f64,
    /// Position limits may be exceeded by at most this (rad or m, ≥ 0). Default 1e-6.
    pub limit_tolerance: f64,
    /// Velocity limits may be exceeded by at most this fraction of the limit (≥ 0): the
    /// solvers hinge velocities at the states, softly, and the curve between states can
    /// overshoot a little. Default 0.01.
    pub velocity_tolerance: f64,
    /// Largest speed `‖dp/dt‖` allowed (units/s); `None` (the default): no limit.
    pub max_speed: Option<f64>,
    /// Largest acceleration `‖d²p/dt²‖` allowed (units/s²); `None` (the default): no
    /// limit.
    pub max_acceleration: Option<f64>,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            min_clearance: 0.0,
            max_event_sigmas: 3.0,
            velocity_scale: 1.0,
            limit_tolerance: 1e-6,
            velocity_tolerance: 0.01,
            max_speed: None,
            max_acceleration: None,
        }
    }
}

impl Thresholds {
    /// Refuse thresholds that cannot be met or are not numbers; `origin` names the input.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let bad = |field: &str, found: f64, expected: &str| {
            Err(Error::input(
                origin,
                Location::Field(field.into()),
                InputKind::InvalidValue,
                format!("found {found}, expected {expected}"),
            ))
        };
        if !self.min_clearance.is_finite() {
            return bad(
                "min_clearance",
                self.min_clearance,
                "a finite clearance (m)",
            );
        }
        if !(self.max_event_sigmas.is_finite() && self.max_event_sigmas > 0.0) {
            return bad("max_event_sigmas", self.max_event_sigmas, "> 0");
        }
        if !(self.velocity_scale.is_finite() && self.velocity_scale > 0.0) {
            return bad("velocity_scale", self.velocity_scale, "> 0");
        }
        if !(self.limit_tolerance.is_finite() && self.limit_tolerance >= 0.0) {
            return bad("limit_tolerance", self.limit_tolerance, "≥ 0");
        }
        if !(self.velocity_tolerance.is_finite() && self.velocity_tolerance >= 0.0) {
            return bad("velocity_tolerance", self.velocity_tolerance, "≥ 0");
        }
        for (field, v) in [
            ("max_speed", self.max_speed),
            ("max_acceleration", self.max_acceleration),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return bad(field, v, "> 0");
                }
            }
        }
        Ok(())
    }
}

/// How well one event's factor is met at the solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventResidual {
    /// The factor's kind (`start`, `goal`, `via-point`, ...).
    pub kind: String,
    /// The first state it reads.
    pub state: usize,
    /// The norm of its whitened residual: how many standard deviations it is missed by.
    pub sigmas: f64,
    /// The norm of its unwhitened residual (m for positions).
    pub residual: f64,
}

/// Why a reproduction is not fit to run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Reason {
    /// The certified clearance is below the threshold.
    Collision {
        /// The certified lower bound of the clearance (m).
        lower_bound: f64,
        /// Where the path comes closest.
        closest: ClosestPoint,
    },
    /// A coordinate leaves its position limits.
    PositionLimit {
        /// The coordinate.
        coordinate: String,
        /// By how much.
        excess: f64,
    },
    /// A coordinate exceeds its (scaled) velocity limit.
    VelocityLimit {
        /// The coordinate.
        coordinate: String,
        /// By how much (units/s).
        excess: f64,
    },
    /// The speed exceeds the threshold.
    Speed {
        /// The largest speed.
        max_speed: f64,
    },
    /// The acceleration exceeds the threshold.
    Acceleration {
        /// The largest acceleration.
        max_acceleration: f64,
    },
    /// An event is missed by more than the threshold.
    EventMissed {
        /// The event's factor.
        event: EventResidual,
    },
    /// The solver did not converge.
    NotConverged {
        /// Why it stopped.
        termination: Termination,
    },
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Collision {
                lower_bound,
                closest,
            } => {
                write!(
                f,
                "collision: clearance {:.4} m (certified ≥ {:.4} m) at t = {:.3} s, {} (sphere {})",
                closest.clearance, lower_bound, closest.time, closest.obstacle_label, closest.sphere
            )
            }
            Reason::PositionLimit { coordinate, excess } => {
                write!(f, "{coordinate} leaves its position limits by {excess:.4}")
            }
            Reason::VelocityLimit { coordinate, excess } => {
                write!(
                    f,
                    "{coordinate} exceeds its velocity limit by {excess:.4}/s"
                )
            }
            Reason::Speed { max_speed } => write!(f, "speed {max_speed:.4}/s above the limit"),
            Reason::Acceleration { max_acceleration } => {
                write!(f, "acceleration {max_acceleration:.4}/s² above the limit")
            }
            Reason::EventMissed { event } => write!(
                f,
                "{} at state {} missed by {:.1}σ ({:.4})",
                event.kind, event.state, event.sigmas, event.residual
            ),
            Reason::NotConverged { termination } => write!(f, "not converged ({termination:?})"),
        }
    }
}

/// `valid`, or `invalid` with every reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether the reproduction is fit to run.
    pub valid: bool,
    /// Every reason it is not (empty when valid).
    pub reasons: Vec<Reason>,
    /// The reasons in words, as the command line prints them.
    pub why: Vec<String>,
}

impl Verdict {
    /// `valid`, or `invalid: reason; reason; ...`.
    pub fn summary(&self) -> String {
        if self.valid {
            "valid".into()
        } else {
            format!("invalid: {}", self.why.join("; "))
        }
    }
}

/// A reproduction's certificate and verdict: what every report shows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// The certified clearance (`None` in a room without obstacles).
    pub clearance: Option<ClearanceCertificate>,
    /// The motion of the path.
    pub motion: MotionCheck,
    /// Every event's residual.
    pub events: Vec<EventResidual>,
    /// The thresholds the verdict applied.
    pub thresholds: Thresholds,
    /// The verdict.
    pub verdict: Verdict,
}

impl Assessment {
    /// Judge the certificate parts against `thresholds`, with the solver's `termination`.
    pub fn new(
        clearance: Option<ClearanceCertificate>,
        motion: MotionCheck,
        events: Vec<EventResidual>,
        termination: &Termination,
        thresholds: Thresholds,
    ) -> Self {
        let mut reasons = Vec::new();
        if let Some(c) = &clearance {
            if c.lower_bound.is_nan() || c.lower_bound < thresholds.min_clearance {
                reasons.push(Reason::Collision {
                    lower_bound: c.lower_bound,
                    closest: c.closest.clone(),
                });
            }
        }
        for m in &motion.coordinates {
            if let Some(e) = m
                .position_excess
                .filter(|e| *e > thresholds.limit_tolerance)
            {
                reasons.push(Reason::PositionLimit {
                    coordinate: m.name.clone(),
                    excess: e,
                });
            }
            let allowed = thresholds.velocity_tolerance * m.velocity_limit.unwrap_or(0.0);
            if let Some(e) = m.velocity_excess.filter(|e| *e > allowed) {
                reasons.push(Reason::VelocityLimit {
                    coordinate: m.name.clone(),
                    excess: e,
                });
            }
        }
        if thresholds.max_speed.is_some_and(|v| motion.max_speed > v) {
            reasons.push(Reason::Speed {
                max_speed: motion.max_speed,
            });
        }
        if thresholds
            .max_acceleration
            .is_some_and(|a| motion.max_acceleration > a)
        {
            reasons.push(Reason::Acceleration {
                max_acceleration: motion.max_acceleration,
            });
        }
        for e in &events {
            if e.sigmas.is_nan() || e.sigmas > thresholds.max_event_sigmas {
                reasons.push(Reason::EventMissed { event: e.clone() });
            }
        }
        if !termination.converged() {
            reasons.push(Reason::NotConverged {
                termination: termination.clone(),
            });
        }
        Assessment {
            clearance,
            motion,
            events,
            thresholds,
            verdict: Verdict {
                valid: reasons.is_empty(),
                why: reasons.iter().map(|r| r.to_string()).collect(),
                reasons,
            },
        }
    }

    /// Whether the path certainly stays clear by the threshold (`true` in a room
    /// without obstacles).
    pub fn collision_free(&self) -> bool {
        !self
            .verdict
            .reasons
            .iter()
            .any(|r| matches!(r, Reason::Collision { .. }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::motion::{check_motion, Limits};
    use nalgebra::DMatrix;

    /// One coordinate at rest at 0.5 then moving at 1/s, against `limits`.
    fn motion(limits: &Limits) -> MotionCheck {
        let s = DMatrix::from_column_slice(2, 2, &[0.5, 1.0, 1.5, 1.0]);
        check_motion(&["q1".to_string()], &s, &[0.0, 1.0], Some(limits), 1.0)
    }

    fn limits(upper: f64, velocity: f64) -> Limits {
        Limits {
            lower: vec![0.0],
            upper: vec![upper],
            velocity: vec![velocity],
        }
    }

    #[test]
    fn each_limit_is_its_own_reason() {
        let ok = Assessment::new(
            None,
            motion(&limits(2.0, 2.0)),
            vec![],
            &Termination::RelativeDecrease,
            Thresholds::default(),
        );
        assert!(ok.verdict.valid && ok.collision_free(), "{:?}", ok.verdict);
        let a = Assessment::new(
            None,
            motion(&limits(1.0, 0.9)),
            vec![],
            &Termination::MaxIterations,
            Thresholds::default(),
        );
        let kinds: Vec<String> = a
            .verdict
            .reasons
            .iter()
            .map(|r| {
                serde_json::to_value(r).unwrap()["reason"]
                    .as_str()
                    .unwrap()
                    .to_string()
            })
            .collect();
        assert_eq!(kinds, ["position-limit", "velocity-limit", "not-converged"]);
        assert!(a
            .verdict
            .summary()
            .contains("q1 leaves its position limits by 0.5000"));
        // Within the velocity tolerance (1 % of 0.995): not a reason.
        let a = Assessment::new(
            None,
            motion(&limits(2.0, 0.995)),
            vec![],
            &Termination::SmallStep,
            Thresholds::default(),
        );
        assert!(a.verdict.valid, "{:?}", a.verdict);
    }

    #[test]
    fn thresholds_are_checked() {
        assert!(Thresholds::default().validate("t").is_ok());
        for bad in [
            Thresholds {
                max_event_sigmas: 0.0,
                ..Default::default()
            },
            Thresholds {
                velocity_scale: -1.0,
                ..Default::default()
            },
            Thresholds {
                min_clearance: f64::NAN,
                ..Default::default()
            },
            Thresholds {
                max_speed: Some(0.0),
                ..Default::default()
            },
        ] {
            assert!(bad.validate("t").is_err(), "{bad:?}");
        }
    }
}
