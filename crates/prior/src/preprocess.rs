//! Preprocessing: recorded [`Demonstration`]s in, time-aligned [`Trajectory`]s on one
//! common time grid out (DESIGN.md, "The pipeline").
//!
//! 0. **Ranges** ([`crate::magnitude`]): a demo whose time steps square to zero or
//!    infinity, or whose values (positions, given velocities) square and sum to more
//!    than the learners can hold, is refused naming the demo and the column; after the
//!    steps below, the preprocessed states are checked the same way, per demo and summed
//!    over all demos (a spline velocity that overflows names `d<name>`).
//! 1. **Velocities** (`velocity`): `given` takes the file's `d<name>` columns (an error if
//!    a demo has none), `spline` the slopes of the not-a-knot cubic spline through each
//!    demo's own positions at its own samples, `auto` (default) `given` when a demo has
//!    the columns and `spline` otherwise.
//! 2. **Reference and grid.** The first demo is the reference: its sample times, scaled
//!    to the grid's duration (`duration`: `mean` of the demos' durations by default,
//!    `first` the reference's, or seconds), are the common grid, or, with `steps = N`,
//!    `N+1` evenly spaced times over that duration. (The first rather than the longest, so
//!    that the user chooses it by the order of the files and the grid does not change
//!    when a longer demo is added.)
//! 3. **Alignment** (`align`): every demo `k` gets a warp `τ_k(t)` from grid time to its
//!    own time. `none` (default): the linear map of the reference's span onto demo `k`'s
//!    span. `dtw`: dynamic time warping of the demo's positions against the reference's
//!    (optional Sakoe-Chiba `band`), `τ_k(t_j)` = mean time of the demo samples paired with
//!    reference sample `j`, linear between reference samples.
//! 4. **Resampling.** The aligned state at grid time `t` is the demo's cubic Hermite curve
//!    (positions and velocities) at `τ_k(t)`; velocities are multiplied by `T_k/T_ref` so
//!    they are in the grid's time base (exactly 1 for demos as long as the reference).
//!
//! With `align = none`, no `steps` and a demo of the reference's sample count, under
//! `duration = first` or when the demo's duration is the grid's (demos of one duration,
//! under `mean` too), the demo's states are used as they are, index by index, without any
//! arithmetic: with `velocity = given` the learner sees the numbers of the files bit for
//! bit.

use serde::{Deserialize, Serialize};

use crate::dtw::{dtw, matched_times};
use crate::magnitude::{
    check_learned_together, check_square_sums, check_time_steps, MAX_TIME_SPAN, MIN_TIME_STEP,
};
use crate::memory::{dtw_bytes, prior_bytes, trajectories_bytes};
use crate::resample::state_at;
use crate::smooth::smooth_slopes;
use crate::spline::SplineSlopes;
use clamp_api::budget::require;
use clamp_api::nalgebra::DMatrix;
use clamp_api::{Demonstration, Error, InputKind, Location, Result, Trajectory};

/// Time alignment of the demos.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Align {
    /// Linear time scaling onto the reference's span (default).
    #[default]
    None,
    /// Dynamic time warping against the reference.
    Dtw,
}

/// Where the velocities come from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VelocitySource {
    /// The `d<name>` columns when a demo has them, the spline otherwise (default).
    #[default]
    Auto,
    /// The `d<name>` columns; a demo without them is an error.
    Given,
    /// Cubic spline slopes through the positions (not-a-knot ends).
    Spline,
    /// Slopes of local quadratic fits over `smooth_window` seconds ([`crate::smooth`]):
    /// for noisy recordings; a demo at rest stays (nearly) at rest.
    Smooth,
}

/// Default `smooth_window` (s) of `velocity = smooth`.
pub const DEFAULT_SMOOTH_WINDOW: f64 = 0.25;

/// The duration of the common grid: every demo is mapped onto it (time normalisation).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DurationRepr", into = "DurationRepr")]
pub enum Duration {
    /// The first demo's (the reference's) duration.
    First,
    /// The mean duration of the demos (default): demos of uneven durations meet halfway,
    /// and the grid does not depend on which demo is first.
    #[default]
    Mean,
    /// A chosen duration (s, > 0).
    Seconds(f64),
}

/// How a [`Duration`] is written: `"first"`, `"mean"` or a number of seconds.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum DurationRepr {
    Name(String),
    Seconds(f64),
}

impl TryFrom<DurationRepr> for Duration {
    type Error = String;
    fn try_from(r: DurationRepr) -> std::result::Result<Self, String> {
        match r {
            DurationRepr::Name(n) => Duration::parse_name(&n),
            DurationRepr::Seconds(s) => Duration::seconds(s),
        }
    }
}

impl From<Duration> for DurationRepr {
    fn from(d: Duration) -> Self {
        match d {
            Duration::First => DurationRepr::Name("first".into()),
            Duration::Mean => DurationRepr::Name("mean".into()),
            Duration::Seconds(s) => DurationRepr::Seconds(s),
        }
    }
}

impl Duration {
    const EXPECTED: &'static str = "expected first, mean or a duration in seconds (finite, > 0)";

    fn seconds(s: f64) -> std::result::Result<Self, String> {
        if s.is_finite() && s > 0.0 && (1.0 / s).is_finite() {
            Ok(Duration::Seconds(s))
        } else {
            Err(format!("found {s}, {}", Self::EXPECTED))
        }
    }

    fn parse_name(n: &str) -> std::result::Result<Self, String> {
        match n {
            "first" => Ok(Duration::First),
            "mean" => Ok(Duration::Mean),
            _ => match n.parse::<f64>() {
                Ok(s) => Duration::seconds(s),
                Err(_) => Err(format!("found `{n}`, {}", Self::EXPECTED)),
            },
        }
    }

    /// [`Duration::parse`] of a word when given, the default (`mean`) without one.
    pub fn parse_or_default(word: Option<&str>, origin: &str) -> Result<Self> {
        word.map_or(Ok(Duration::default()), |s| Duration::parse(s, origin))
    }

    /// Parse `first`, `mean` or a number of seconds; `origin` names the flag or file.
    pub fn parse(s: &str, origin: &str) -> Result<Self> {
        Duration::parse_name(s).map_err(|m| {
            Error::input(
                origin,
                Location::Field("duration".into()),
                InputKind::InvalidValue,
                m,
            )
        })
    }

    /// The grid duration for demos of durations `spans` (the first is the reference's).
    pub fn of(&self, spans: impl Iterator<Item = f64>) -> f64 {
        let spans: Vec<f64> = spans.collect();
        match self {
            Duration::First => spans[0],
            // Demos of one duration keep it exactly (the mean could round it).
            Duration::Mean if spans.iter().all(|&s| s == spans[0]) => spans[0],
            Duration::Mean => spans.iter().sum::<f64>() / spans.len() as f64,
            Duration::Seconds(s) => *s,
        }
    }

    /// How it is written in a report: `first`, `mean` or the seconds.
    pub fn word(&self) -> String {
        match self {
            Duration::First => "first".into(),
            Duration::Mean => "mean".into(),
            Duration::Seconds(s) => format!("{s}"),
        }
    }
}

impl Align {
    /// Parse `none` or `dtw`; `origin` names the flag or file in errors.
    pub fn parse(s: &str, origin: &str) -> Result<Self> {
        match s {
            "none" => Ok(Align::None),
            "dtw" => Ok(Align::Dtw),
            _ => Err(Error::input(
                origin,
                Location::Field("align".into()),
                InputKind::InvalidValue,
                format!("found `{s}`, expected none or dtw"),
            )),
        }
    }
}

impl VelocitySource {
    /// [`VelocitySource::parse`] of a word when given, `auto` without one.
    pub fn parse_or_auto(word: Option<&str>, origin: &str) -> Result<Self> {
        word.map_or(Ok(VelocitySource::Auto), |s| {
            VelocitySource::parse(s, origin)
        })
    }

    /// Parse `auto`, `given`, `spline` or `smooth`; `origin` names the flag or file.
    pub fn parse(s: &str, origin: &str) -> Result<Self> {
        match s {
            "auto" => Ok(VelocitySource::Auto),
            "given" => Ok(VelocitySource::Given),
            "spline" => Ok(VelocitySource::Spline),
            "smooth" => Ok(VelocitySource::Smooth),
            _ => Err(Error::input(
                origin,
                Location::Field("velocity".into()),
                InputKind::InvalidValue,
                format!("found `{s}`, expected auto, given, spline or smooth"),
            )),
        }
    }
}

/// The preprocessing options (module docs for what each does).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preprocessing {
    /// Time alignment; default `none`.
    #[serde(default)]
    pub align: Align,
    /// Velocity source; default `auto`.
    #[serde(default)]
    pub velocity: VelocitySource,
    /// Number of steps `N` of the common grid (`N+1` states); default: the reference
    /// demo's own samples.
    #[serde(default)]
    pub steps: Option<usize>,
    /// Sakoe-Chiba band radius of `dtw`, in samples; default: no band.
    #[serde(default)]
    pub band: Option<usize>,
    /// Window (s) of `velocity = smooth`; default [`DEFAULT_SMOOTH_WINDOW`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smooth_window: Option<f64>,
    /// Duration of the common grid; default `mean`.
    #[serde(default, skip_serializing_if = "is_mean")]
    pub duration: Duration,
}

impl Preprocessing {
    /// The velocity source as a report says it: `auto`, `given`, `spline` or `smooth
    /// (window 0.25 s)`.
    pub fn velocity_word(&self) -> String {
        match self.velocity {
            VelocitySource::Auto => "auto".into(),
            VelocitySource::Given => "given".into(),
            VelocitySource::Spline => "spline".into(),
            VelocitySource::Smooth => format!(
                "smooth (window {} s)",
                self.smooth_window.unwrap_or(DEFAULT_SMOOTH_WINDOW)
            ),
        }
    }
}

fn is_mean(d: &Duration) -> bool {
    *d == Duration::Mean
}

/// The demo as a trajectory in its own time, with velocities from `source` (`smooth`
/// with the default window; [`with_velocities_from`] takes the options).
pub fn with_velocities(demo: &Demonstration, source: VelocitySource) -> Result<Trajectory> {
    with_velocities_from(
        demo,
        &Preprocessing {
            velocity: source,
            ..Default::default()
        },
    )
}

/// The demo as a trajectory in its own time, with velocities as `opts` say.
pub fn with_velocities_from(demo: &Demonstration, opts: &Preprocessing) -> Result<Trajectory> {
    let source = opts.velocity;
    let d = demo.position_dim();
    let n = demo.len();
    let mut states = DMatrix::zeros(2 * d, n);
    states.rows_mut(0, d).copy_from(demo.positions());
    match (source, demo.velocities()) {
        (VelocitySource::Given | VelocitySource::Auto, Some(v)) => {
            states.rows_mut(d, d).copy_from(v);
        }
        (VelocitySource::Given, None) => {
            return Err(Error::input(
                demo.source(),
                Location::Line(1),
                InputKind::MissingField,
                format!(
                "velocity = given needs velocity columns {}; none found (use velocity = spline)",
                demo.names()
                    .iter()
                    .map(|n| format!("d{n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ))
        }
        (VelocitySource::Smooth, _) => {
            let window = opts.smooth_window.unwrap_or(DEFAULT_SMOOTH_WINDOW);
            let mut s = vec![0.0; n];
            for j in 0..d {
                let y: Vec<f64> = demo.positions().row(j).iter().copied().collect();
                smooth_slopes(demo.times(), &y, window, &mut s);
                for (i, si) in s.iter().enumerate() {
                    states[(d + j, i)] = *si;
                }
            }
        }
        _ => {
            let spline = SplineSlopes::new(demo.times());
            let mut y = vec![0.0; n];
            let mut s = vec![0.0; n];
            for j in 0..d {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = demo.positions()[(j, i)];
                }
                spline.slopes(&y, &mut s);
                for (i, si) in s.iter().enumerate() {
                    states[(d + j, i)] = *si;
                }
            }
        }
    }
    Trajectory::new(demo.names().to_vec(), demo.times().to_vec(), states)
        .map_err(|e| e.with_origin(demo.source()))
}

/// Preprocess `demos` into trajectories on one common grid (module docs). The demos must
/// share their coordinates; errors name the demo or the option at fault.
pub fn preprocess(demos: &[Demonstration], opts: &Preprocessing) -> Result<Vec<Trajectory>> {
    Demonstration::check_consistent(demos)?;
    check_steps(opts)?;
    demos.iter().try_for_each(check_ranges)?;
    let grid_states = opts.steps.map_or(demos[0].len(), |n| n.saturating_add(1));
    check_memory(demos, opts, grid_states, true)?;
    let own = demos
        .iter()
        .map(|d| with_velocities_from(d, opts))
        .collect::<Result<Vec<_>>>()?;
    let reference = &own[0];
    let (t0, first) = (reference.times()[0], reference.duration());
    let span = opts.duration.of(own.iter().map(Trajectory::duration));
    let grid: Vec<f64> = match opts.steps {
        None if span == first => reference.times().to_vec(),
        None => reference
            .times()
            .iter()
            .map(|t| t0 + (t - t0) * (span / first))
            .collect(),
        Some(n) => (0..=n)
            .map(|i| {
                if i == n {
                    t0 + span
                } else {
                    t0 + span * i as f64 / n as f64
                }
            })
            .collect(),
    };
    check_grid(&grid, span)?;
    let itself = Preprocessing {
        align: Align::None,
        ..*opts
    };
    let out = own
        .iter()
        .zip(demos)
        .enumerate()
        .map(|(k, (traj, demo))| {
            let o = if k == 0 { &itself } else { opts };
            align_one(reference, &grid, traj, o).map_err(|e| e.with_origin(demo.source()))
        })
        .collect::<Result<Vec<_>>>()?;
    check_preprocessed(demos, &out)?;
    Ok(out)
}

/// Preprocess more demos onto the grid of an already preprocessed `reference` (its times
/// are the grid; with `dtw` its positions are the reference curve), with the options the
/// reference was made with. Used to assimilate new demos into a saved incremental learner.
pub fn preprocess_onto(
    reference: &Trajectory,
    demos: &[Demonstration],
    opts: &Preprocessing,
) -> Result<Vec<Trajectory>> {
    Demonstration::check_consistent(demos)?;
    check_steps(opts)?;
    if let Some(d) = demos.iter().find(|d| d.names() != reference.names()) {
        return Err(Error::input(
            d.source(),
            Location::Line(1),
            InputKind::DimensionMismatch,
            format!(
                "coordinates [{}] differ from the learner's [{}]",
                d.names().join(", "),
                reference.names().join(", ")
            ),
        ));
    }
    demos.iter().try_for_each(check_ranges)?;
    check_memory(demos, opts, reference.len(), false)?;
    let out = demos
        .iter()
        .map(|d| {
            let traj = with_velocities_from(d, opts)?;
            align_one(reference, reference.times(), &traj, opts)
                .map_err(|e| e.with_origin(d.source()))
        })
        .collect::<Result<Vec<_>>>()?;
    check_preprocessed(demos, &out)?;
    Ok(out)
}

/// Refuse preprocessing `demos` onto a grid of `grid_states` states (and, `with_prior`,
/// learning a prior on it) when it needs more memory than the budget allows
/// ([`crate::memory`]), naming `steps` when it was given and the first demo otherwise.
fn check_memory(
    demos: &[Demonstration],
    opts: &Preprocessing,
    grid_states: usize,
    with_prior: bool,
) -> Result<()> {
    let (k, d) = (demos.len(), demos[0].position_dim());
    let dim = 2 * d;
    let samples: usize = demos.iter().map(Demonstration::len).sum();
    let steps = grid_states.saturating_sub(1);
    let prior = if with_prior {
        prior_bytes(steps, dim)
    } else {
        0
    };
    let bytes = trajectories_bytes(1, samples, dim)
        .saturating_add(trajectories_bytes(k, grid_states, dim))
        .saturating_add(prior);
    let learned = if with_prior {
        format!(", and a prior of {steps} steps of {dim}×{dim} blocks")
    } else {
        String::new()
    };
    match opts.steps {
        Some(n) => require(
            bytes,
            "preprocessing",
            Location::Field("steps".into()),
            &format!(
                "steps = {n} ({grid_states} states of dimension {dim} for {k} demos{learned})"
            ),
        ),
        None => require(
            bytes,
            demos[0].source(),
            Location::Whole,
            &format!(
                "{grid_states} states (the grid of the first demo's samples) × {d} coordinates \
                 (state dimension {dim}) for {k} demos{learned}"
            ),
        ),
    }
}

/// Refuse a demo whose time steps or values the preprocessing and the learners cannot
/// square ([`crate::magnitude`]), naming the demo and the column.
fn check_ranges(demo: &Demonstration) -> Result<()> {
    let origin = demo.source();
    check_time_steps(origin, demo.times())?;
    check_square_sums(
        origin,
        demo.names(),
        demo.times(),
        demo.positions(),
        "sample",
        None,
    )?;
    if let Some(v) = demo.velocities() {
        let names: Vec<String> = demo.names().iter().map(|n| format!("d{n}")).collect();
        check_square_sums(origin, &names, demo.times(), v, "sample", None)?;
    }
    Ok(())
}

/// Refuse preprocessed states (spline velocities, alignment) whose squares, or sums of
/// squares over a demo or over all of them, overflow, naming the demo and the column.
fn check_preprocessed(demos: &[Demonstration], out: &[Trajectory]) -> Result<()> {
    let dim = out.first().map_or(0, Trajectory::state_dim);
    check_learned_together(
        out,
        &|k| demos[k].source().to_string(),
        "state (after preprocessing: spline velocities, alignment)",
        &mut vec![0.0; dim],
    )
}

fn check_steps(opts: &Preprocessing) -> Result<()> {
    if let Some(w) = opts.smooth_window.filter(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(Error::input(
            "preprocessing",
            Location::Field("smooth_window".into()),
            InputKind::InvalidValue,
            format!("found {w}, expected a window in seconds (finite, > 0)"),
        ));
    }
    if let Duration::Seconds(s) = opts.duration {
        // A duration built in code rather than parsed is checked as a parsed one is.
        Duration::seconds(s).map_err(|m| {
            Error::input(
                "preprocessing",
                Location::Field("duration".into()),
                InputKind::InvalidValue,
                m,
            )
        })?;
    }
    if opts.steps == Some(0) {
        return Err(Error::input(
            "preprocessing",
            Location::Field("steps".into()),
            InputKind::InvalidValue,
            "found 0, expected at least 1 step",
        ));
    }
    Ok(())
}

/// The common grid's steps as the time column's must be ([`check_time_steps`]): a chosen
/// duration so short next to the start time that its steps round away (or under the
/// smallest step) is refused naming `duration`.
fn check_grid(grid: &[f64], span: f64) -> Result<()> {
    let steps_ok = grid.windows(2).all(|w| w[1] - w[0] >= MIN_TIME_STEP);
    let span_ok = grid[grid.len() - 1] - grid[0] <= MAX_TIME_SPAN;
    if steps_ok && span_ok {
        return Ok(());
    }
    Err(Error::input(
        "preprocessing",
        Location::Field("duration".into()),
        InputKind::InvalidValue,
        format!(
            "found a grid of {} steps over {span} s from t = {} s, whose steps round to less \
             than {MIN_TIME_STEP:.3e} s (or whose span exceeds {MAX_TIME_SPAN:.3e} s); \
             expected a duration the grid resolves at that time",
            grid.len() - 1,
            grid[0]
        ),
    ))
}

/// One demo (in its own time) onto `grid`, aligned against `reference` (module docs).
fn align_one(
    reference: &Trajectory,
    grid: &[f64],
    traj: &Trajectory,
    opts: &Preprocessing,
) -> Result<Trajectory> {
    let (t0, span) = (grid[0], grid[grid.len() - 1] - grid[0]);
    let same_grid = opts.steps.is_none()
        && traj.len() == grid.len()
        && (opts.duration == Duration::First || traj.duration() == span);
    if same_grid && opts.align == Align::None {
        return Trajectory::new(traj.names().to_vec(), grid.to_vec(), traj.states().clone());
    }
    // Grid time to the reference's own time (the DTW match is in the latter).
    let to_reference = reference.duration() / span;
    let warp: Vec<f64> = if opts.align == Align::Dtw {
        let d = reference.position_dim();
        let band = opts.band.map_or(String::new(), |b| format!(" (band {b})"));
        require(
            dtw_bytes(reference.len(), traj.len(), opts.band),
            "demonstration",
            Location::Whole,
            &format!(
                "DTW of {} reference samples against {} samples{band}",
                reference.len(),
                traj.len()
            ),
        )?;
        let w = dtw(
            reference.states().rows(0, d).clone_owned().as_slice(),
            traj.states().rows(0, d).clone_owned().as_slice(),
            d,
            opts.band,
        );
        if !w.cost.is_finite() {
            return Err(Error::input(
                "demonstration",
                Location::Whole,
                InputKind::InvalidValue,
                "found a DTW alignment cost against the reference that overflows, expected \
                 positions whose distances sum to a finite number (rescale the coordinates)",
            ));
        }
        let matched = matched_times(&w.path, traj.times(), reference.len());
        let r0 = reference.times()[0];
        grid.iter()
            .map(|&t| interpolate(reference.times(), &matched, r0 + (t - t0) * to_reference))
            .collect()
    } else {
        let (s0, ratio) = (traj.times()[0], traj.duration() / span);
        grid.iter().map(|&t| s0 + (t - t0) * ratio).collect()
    };
    let scale = traj.duration() / span;
    let dim = traj.state_dim();
    let d = traj.position_dim();
    let mut states = DMatrix::zeros(dim, grid.len());
    let mut x = vec![0.0; dim];
    for (i, &tau) in warp.iter().enumerate() {
        state_at(traj, tau, &mut x);
        for v in &mut x[d..] {
            *v *= scale;
        }
        states.column_mut(i).copy_from_slice(&x);
    }
    Trajectory::new(traj.names().to_vec(), grid.to_vec(), states)
}

/// What the preprocessing did to the time base and the velocities, for the learner's
/// report: `velocity smooth (window 0.25 s); durations 2.01–3.98 s onto 3.02 s (mean)`.
pub fn note(opts: &Preprocessing, demos: &[Demonstration], grid: &Trajectory) -> String {
    let spans = demos.iter().map(|d| d.times()[d.len() - 1] - d.times()[0]);
    let (lo, hi) = spans.fold((f64::INFINITY, 0.0f64), |(a, b), s| (a.min(s), b.max(s)));
    format!(
        "preprocessing: velocity {}; durations {lo:.3}–{hi:.3} s onto {:.3} s ({}), {} states",
        opts.velocity_word(),
        grid.duration(),
        opts.duration.word(),
        grid.len()
    )
}

/// Piecewise-linear interpolation of `(xs, ys)` at `x`, clamped to the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs.partition_point(|&s| s <= x) - 1;
    if xs[k] == x {
        return ys[k];
    }
    let f = (x - xs[k]) / (xs[k + 1] - xs[k]);
    ys[k] + f * (ys[k + 1] - ys[k])
}

/// An error a learner gave about `demonstrations[k]` (the k-th of the trajectories it was
/// given), renamed after the file of `demos[k]`, whose preprocessed trajectory that was;
/// any other error as it is.
pub fn name_demo(e: Error, demos: &[Demonstration]) -> Error {
    let k = e.as_input().and_then(|i| {
        let index = i
            .origin
            .strip_prefix("demonstrations[")?
            .strip_suffix(']')?;
        index.parse::<usize>().ok()
    });
    match k.and_then(|k| demos.get(k)) {
        Some(demo) => e.with_origin(demo.source()),
        None => e,
    }
}
