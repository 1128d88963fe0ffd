//! The whole `clamp learn` → `clamp reproduce` path on arbitrary small inputs, through the
//! library calls the CLI makes: 1–3 demonstration CSVs (4–8 rows, 1–3 coordinates, maybe
//! velocity columns, maybe weird numbers), maybe a recording room and a reproduction
//! room, preprocessing, a weight, a learner (batch or incremental), then a reproduction
//! with start, goal, via-point and collision events by gauss-newton or clarabel-sqp with
//! small iteration limits. Every `Err` is fine; a panic, an abort, a NaN in an `Ok`
//! prior or trajectory, or a hang (libFuzzer's `-timeout`) is a bug.
#![no_main]
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use std::fmt::Write as _;
use std::sync::Arc;

use clamp::reproduction::{obstacle_clearances, solve_task, Checks};
use clamp_api::io::{
    check_readable, format_prior, format_trajectory, parse_demonstration, parse_prior, parse_scene,
    parse_trajectory,
};
use clamp_api::registry::PluginSpec;
use clamp_api::{Body, Likelihood, PointBody, Scene, Trajectory};
use clamp_prior::{Align, Duration, Preprocessing, VelocitySource};
use clamp_solvers::problem::assemble;
use clamp_solvers::problem::coarse::Coarsening;
use clamp_solvers::refine::RefineParams;

/// A number: mostly small and ordinary, sometimes anything.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum V {
    Small(i8),
    Unit(u8),
    Special(u8),
    Raw(f64),
}

const SPECIALS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    0.3,
    0.01,
    1e-300,
    -1e-300,
    5e-324,
    1e-12,
    1e12,
    1e150,
    -1e150,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    1e-6,
    1e6,
    0.05,
    -1.0,
];

impl V {
    fn get(self) -> f64 {
        match self {
            V::Small(i) => i as f64 / 8.0,
            V::Unit(u) => u as f64 / 255.0,
            V::Special(k) => SPECIALS[k as usize % SPECIALS.len()],
            V::Raw(x) => x,
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Row {
    dt: V,
    p: [V; 3],
    v: [V; 3],
}

#[derive(Arbitrary, Debug)]
struct Demo {
    rows: Vec<Row>,
}

#[derive(Arbitrary, Debug)]
struct Obstacle {
    shape: u8,
    size: [V; 3],
    position: [V; 3],
    rpy: Option<[V; 3]>,
}

#[derive(Arbitrary, Debug)]
struct Input {
    dims: u8,
    demos: Vec<Demo>,
    velocities: bool,
    dtw: bool,
    band: Option<u8>,
    velocity: u8,
    steps: Option<u8>,
    incremental: bool,
    full: bool,
    lambda: Option<V>,
    variance_floor: Option<V>,
    weight: u8,
    epsilon: V,
    sigma: V,
    recording_room: Vec<Obstacle>,
    reproduction_room: Option<Vec<Obstacle>>,
    start: Option<[V; 3]>,
    goal: Option<[V; 3]>,
    via: Option<(V, [V; 3])>,
    event_sigma: Option<V>,
    clarabel: bool,
    iterations: u8,
    collision: Option<(V, V, u8)>,
    coarse: u8,
    radius: V,
    refine: u8,
    // Last, so that the older corpus inputs decode as before.
    prior: u8,
    kappa: V,
    duration: u8,
    duration_seconds: V,
    smooth_window: Option<V>,
}

const NAMES: [&str; 3] = ["x", "y", "z"];

fn num(x: f64) -> String {
    format!("{x:?}")
}

fn demo_csv(demo: &Demo, d: usize, velocities: bool) -> String {
    let mut s = String::from("t");
    for n in &NAMES[..d] {
        write!(s, ",{n}").unwrap();
    }
    if velocities {
        for n in &NAMES[..d] {
            write!(s, ",d{n}").unwrap();
        }
    }
    s.push('\n');
    let mut t = 0.0;
    for r in demo.rows.iter().take(8) {
        t += r.dt.get();
        s.push_str(&num(t));
        for p in &r.p[..d] {
            write!(s, ",{}", num(p.get())).unwrap();
        }
        if velocities {
            for v in &r.v[..d] {
                write!(s, ",{}", num(v.get())).unwrap();
            }
        }
        s.push('\n');
    }
    s
}

fn list(v: &[V]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(x.get())).collect();
    format!("[{}]", items.join(", "))
}

fn scene_toml(obstacles: &[Obstacle]) -> String {
    let mut s = String::new();
    for o in obstacles.iter().take(2) {
        s.push_str("[[obstacle]]\n");
        match o.shape % 4 {
            0 => write!(s, "shape = \"sphere\"\nradius = {}\n", num(o.size[0].get())),
            1 => write!(s, "shape = \"box\"\nsize = {}\n", list(&o.size)),
            2 => write!(
                s,
                "shape = \"cylinder\"\nradius = {}\nlength = {}\n",
                num(o.size[0].get()),
                num(o.size[1].get())
            ),
            _ => write!(
                s,
                "shape = \"capsule\"\nradius = {}\nlength = {}\n",
                num(o.size[0].get()),
                num(o.size[1].get())
            ),
        }
        .unwrap();
        writeln!(s, "position = {}", list(&o.position)).unwrap();
        if let Some(r) = &o.rpy {
            writeln!(s, "rpy = {}", list(r)).unwrap();
        }
    }
    s
}

/// An endpoint event as `clamp reproduce --start/--goal` makes it.
fn endpoint(name: &str, position: &[f64], sigma: Option<f64>) -> PluginSpec {
    let mut spec = PluginSpec::named(name, "--fuzz");
    spec.textual = false;
    spec.table.insert(
        "position".into(),
        toml::Value::Array(position.iter().map(|v| toml::Value::Float(*v)).collect()),
    );
    if let Some(s) = sigma {
        spec.table.insert("sigma".into(), toml::Value::Float(s));
    }
    spec
}

fn word(w: &str) -> PluginSpec {
    PluginSpec::parse_word(w, "--fuzz").expect("a word of the harness parses")
}

/// `CLAMP_FUZZ_SHOW=1`: say on stderr what an input makes (files and words), to turn a
/// reproducer into a command line.
fn show(what: &str, text: &str) {
    if std::env::var_os("CLAMP_FUZZ_SHOW").is_some() {
        eprintln!("--- {what}\n{text}");
    }
}

fn run(input: &Input) -> clamp_api::Result<()> {
    let registry = clamp::registry()?;
    let d = 1 + input.dims as usize % 3;
    for (k, demo) in input.demos.iter().take(3).enumerate() {
        show(
            &format!("demo{k}.csv"),
            &demo_csv(demo, d, input.velocities),
        );
    }
    show("room.toml", &scene_toml(&input.recording_room));
    if let Some(o) = &input.reproduction_room {
        show("scene.toml", &scene_toml(o));
    }
    // Demonstrations, read as `clamp learn` reads the files.
    let demos = input
        .demos
        .iter()
        .take(3)
        .enumerate()
        .map(|(k, demo)| {
            parse_demonstration(
                &demo_csv(demo, d, input.velocities),
                &format!("demo{k}.csv"),
            )
        })
        .collect::<clamp_api::Result<Vec<_>>>()?;
    if demos.is_empty() {
        return Ok(());
    }
    let room = parse_scene(&scene_toml(&input.recording_room), "room.toml")?;
    let opts = Preprocessing {
        align: if input.dtw { Align::Dtw } else { Align::None },
        velocity: match input.velocity % 4 {
            0 => VelocitySource::Auto,
            1 => VelocitySource::Given,
            2 => VelocitySource::Spline,
            _ => VelocitySource::Smooth,
        },
        steps: input.steps.map(|s| s as usize % 17),
        band: input.band.map(|b| b as usize % 8),
        smooth_window: input.smooth_window.map(|w| w.get()),
        duration: match input.duration % 3 {
            0 => Duration::Mean,
            1 => Duration::First,
            _ => Duration::Seconds(input.duration_seconds.get()),
        },
    };
    show("preprocessing", &format!("{opts:?}"));
    let trajectories = clamp_prior::preprocess(&demos, &opts)?;
    for t in &trajectories {
        common::finite_matrix("preprocessed", t.states());
        common::finite("grid", t.times().iter().copied());
    }
    // Weights, as `clamp learn` weighs.
    let weight_word = match input.weight % 3 {
        0 => "uniform".to_string(),
        _ => format!(
            "obstacle-hinge:epsilon={},sigma={}",
            num(input.epsilon.get()),
            num(input.sigma.get())
        ),
    };
    show("--weight", &weight_word);
    let weight = registry.weight(&PluginSpec::parse_word(&weight_word, "--weight")?)?;
    let weights = trajectories
        .iter()
        .map(|t| {
            Ok(clamp::weights::weigh_trajectory(weight.as_ref(), t, &room)?
                .iter()
                .map(|w| w.weight)
                .collect::<Vec<f64>>())
        })
        .collect::<clamp_api::Result<Vec<_>>>()?;
    for w in weights.iter().flatten() {
        assert!((0.0..=1.0).contains(w), "weight {w} of `{weight_word}`");
    }
    // The learner.
    let mut learner_word = format!(
        "{}:structure={}",
        if input.incremental {
            "incremental"
        } else {
            "batch"
        },
        if input.full { "full" } else { "per-axis" }
    );
    if let Some(l) = input.lambda {
        let key = if input.incremental { "alpha" } else { "lambda" };
        write!(learner_word, ",{key}={}", num(l.get())).unwrap();
    }
    if let Some(f) = input.variance_floor {
        write!(learner_word, ",variance_floor={}", num(f.get())).unwrap();
    }
    match input.prior % 3 {
        0 => {}
        1 => learner_word.push_str(",prior=paper"),
        _ => write!(
            learner_word,
            ",prior=constant-velocity,kappa={}",
            num(input.kappa.get())
        )
        .unwrap(),
    }
    show("--learner", &learner_word);
    let learner = registry.learner(&PluginSpec::parse_word(&learner_word, "--learner")?)?;
    let learned = learner.learn(&trajectories, &weights)?;
    let prior = learned.prior;
    common::finite_prior(&prior);
    let text = format_prior(&prior);
    let back = parse_prior(&text, "prior.json")
        .unwrap_or_else(|e| panic!("the learned prior does not re-parse: {e}\n{text}"));
    assert_eq!(back, prior, "the learned prior changes on a round trip");
    if let Some(mut inc) = learner.incremental() {
        // `clamp learn --state`: the state reads back and resumes.
        for (t, w) in trajectories.iter().zip(&weights) {
            inc.assimilate(t, w)?;
        }
        let state = inc.state();
        // Every state the learner reaches reads back (a demo that would break it is
        // refused: artifacts-found/learn_reproduce/state-*).
        match clamp_prior::state::from_json(&state, "state.json") {
            Ok(resumed) => assert_eq!(clamp_prior::state::to_json(&resumed), state),
            Err(e) => panic!("the learner's state does not read back: {e}\n{state:#}"),
        }
        if let Ok(l) = inc.prior() {
            common::finite_prior(&l.prior);
        }
    }
    // The reproduction, as `clamp reproduce` does it.
    let scene = Arc::new(match &input.reproduction_room {
        None => Scene::empty(),
        Some(o) => parse_scene(&scene_toml(o), "scene.toml")?,
    });
    let radius = input.radius.get();
    if !(radius.is_finite() && radius >= 0.0) {
        return Ok(());
    }
    let body: Arc<dyn Body> = Arc::new(PointBody::new(prior.position_dim(), radius));
    let sigma = input.event_sigma.map(V::get);
    let mut specs = Vec::new();
    if let Some(p) = &input.start {
        specs.push(endpoint(
            "start",
            &p[..d].iter().map(|v| v.get()).collect::<Vec<_>>(),
            sigma,
        ));
    }
    if let Some(p) = &input.goal {
        specs.push(endpoint(
            "goal",
            &p[..d].iter().map(|v| v.get()).collect::<Vec<_>>(),
            sigma,
        ));
    }
    if let Some((t, p)) = &input.via {
        let pos: Vec<String> = p[..d].iter().map(|v| num(v.get())).collect();
        specs.push(PluginSpec::parse_word(
            &format!("via-point:t={},position={}", num(t.get()), pos.join(";")),
            "--event",
        )?);
    }
    match &input.collision {
        Some((eps, sig, between)) => specs.push(PluginSpec::parse_word(
            &format!(
                "collision-hinge:epsilon={},sigma={},checks_between={}",
                num(eps.get()),
                num(sig.get()),
                between % 4
            ),
            "--event",
        )?),
        None if !scene.is_empty() => specs.push(word("collision-hinge")),
        None => {}
    }
    show("radius", &num(radius));
    for s in &specs {
        show("--event", &format!("{} {:?}", s.name, s.table));
    }
    show(
        "--coarse / refine passes / solver",
        &format!(
            "{} / {} / {} {}",
            input.coarse % 3,
            input.refine % 3,
            input.clarabel,
            1 + input.iterations % 20
        ),
    );
    let events = specs
        .iter()
        .map(|s| registry.likelihood(s))
        .collect::<clamp_api::Result<Vec<Box<dyn Likelihood>>>>()?;
    let iterations = 1 + input.iterations % 20;
    let solver = registry.solver(&word(&format!(
        "{}:max_iterations={iterations}",
        if input.clarabel {
            "clarabel-sqp"
        } else {
            "gauss-newton"
        }
    )))?;
    let coarsening = match input.coarse % 3 {
        0 => Coarsening::Off,
        1 => Coarsening::Auto,
        _ => Coarsening::Stride(2),
    };
    let checks = Checks {
        refine: RefineParams {
            passes: input.refine as usize % 3,
            ..Default::default()
        },
        ..Default::default()
    };
    let graph = assemble(&prior, scene.clone(), body.clone(), &events)?;
    let done = solve_task(
        graph,
        &prior,
        scene.clone(),
        body.clone(),
        &events,
        solver.as_ref(),
        coarsening,
        &checks,
    )?;
    common::finite_matrix("solution", &done.solution.states);
    if let Some(c) = &done.assessment.clearance {
        assert!(!c.closest.clearance.is_nan(), "certified clearance is NaN");
        assert!(!c.lower_bound.is_nan(), "certified lower bound is NaN");
    }
    for (kind, cost) in &done.cost_by_kind {
        assert!(!cost.is_nan(), "cost of {kind} is NaN");
    }
    let traj = Trajectory::new(
        prior.names().to_vec(),
        prior.times().to_vec(),
        done.solution.states.clone(),
    )
    .expect("a finite solution on the prior's grid is a trajectory");
    // A solution beyond ±1e150 (from an unstable prior) is refused, as `clamp reproduce`
    // refuses to write it (artifacts-found/learn_reproduce/beyond-1e150-*).
    if check_readable(&traj).is_err() {
        return Ok(());
    }
    let text = format_trajectory(&traj);
    let back = parse_trajectory(&text, "out.csv")
        .unwrap_or_else(|e| panic!("the reproduced trajectory does not re-parse: {e}\n{text}"));
    assert_eq!(back, traj);
    for c in obstacle_clearances(&scene, body.as_ref(), &done.solution.states, prior.times())? {
        assert!(!c.clearance.is_nan(), "clearance to {} is NaN", c.obstacle);
    }
    Ok(())
}

fuzz_target!(|input: Input| {
    let r = run(&input);
    if let Err(e) = &r {
        show("error", &e.to_string());
    }
});
