//! `clamp update --state learner.json NEW.csv... --scene ROOM.toml -o prior.json`:
//! assimilate more demos into a saved incremental learner, preprocessed and weighed as the
//! state's `pipeline` says, and write the new state (over `--state`, or to
//! `--state-out`) and the new prior. Everything is checked before anything is written.
//! One line on stderr says what is used, every parameter resolved: `update: learner
//! incremental:alpha=1e10,... (from the state); weight obstacle-hinge:epsilon=0.3,sigma=0.01
//! (from the state); align none; velocity auto; steps 50 (the state's grid)`.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::io;
use clamp::api::registry::{PluginKind, PluginSpec};
use clamp::api::Result;
use clamp::learner_state::{assimilate, resume, state_text, Resumed};

use super::learn::{print_report, read_demos, read_scene, used_plugin, used_preprocessing};

/// The learner as the state records it: its name and its `params` section, as a spec
/// (`params` is read as written; a state without it names the learner's defaults).
fn learner_spec(state: &serde_json::Value, name: &str, origin: &str) -> PluginSpec {
    let mut spec = PluginSpec::named(name, origin);
    spec.prefix = "params".into();
    spec.textual = false;
    if let Some(toml::Value::Table(t)) = state
        .get("params")
        .and_then(|p| toml::Value::try_from(p).ok())
    {
        spec.table = t;
    }
    spec
}

/// Arguments of `clamp update`.
#[derive(clap::Args)]
pub struct Args {
    /// The learner state written by `clamp learn --state` or `clamp update`.
    #[arg(long)]
    state: PathBuf,
    /// New demonstration CSV files.
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// The scene the new demonstrations were recorded in; none: an empty room.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Output prior JSON.
    #[arg(long, short)]
    output: PathBuf,
    /// Write the new state here instead of over `--state`.
    #[arg(long)]
    state_out: Option<PathBuf>,
}

/// Update and write.
pub fn run(args: Args) -> Result<ExitCode> {
    let origin = args.state.display().to_string();
    let state_out = args.state_out.clone().unwrap_or_else(|| args.state.clone());
    let mut plan = io::FilePlan::new();
    plan.inputs("demo", &args.demos);
    if let Some(scene) = &args.scene {
        plan.input("--scene", scene);
    }
    plan.output("-o", &args.output);
    if args.state_out.is_some() {
        // Written elsewhere: the state read must survive, so it is an input.
        plan.input("--state", &args.state);
    }
    plan.output(
        if args.state_out.is_some() {
            "--state-out"
        } else {
            "--state"
        },
        &state_out,
    );
    plan.check()?;
    let Resumed {
        name,
        learner,
        mut inc,
        pipeline,
        reference,
    } = resume(&io::read_text(&args.state)?, &origin)?;
    let weight = pipeline.weight(&origin)?;
    let demos = read_demos(&args.demos)?;
    let scene = read_scene(args.scene.as_deref())?;
    let trajectories = clamp::prior::preprocess_onto(&reference, &demos, &pipeline.preprocessing)?;
    eprintln!(
        "update: learner {}; weight {}; {}",
        used_plugin(
            PluginKind::Learner,
            // The parameters as the learner read them (a state of an older version
            // leaves out some, which read as that version's values).
            &learner_spec(&inc.state(), &name, &origin),
            Some("from the state"),
        )
        .unwrap_or_else(|_| format!("{name} (from the state)")),
        used_plugin(
            PluginKind::Weight,
            &pipeline.weight_spec(&origin),
            Some("from the state"),
        )?,
        used_preprocessing(
            &pipeline.preprocessing,
            reference.len() - 1,
            Some("the state's grid"),
        ),
    );
    let weights =
        clamp::weights::weigh_preprocessed(weight.as_ref(), &demos, &trajectories, &scene)?;
    assimilate(inc.as_mut(), &demos, &trajectories, &weights)?;
    let learned = inc.prior()?;
    let state = state_text(learner.as_ref(), inc.as_ref(), &pipeline)?;
    // Both or neither: a failed write of the prior must not advance the state.
    let mut outputs = io::Transaction::new();
    outputs.stage(&args.output, io::format_prior(&learned.prior).as_bytes())?;
    outputs.stage(&state_out, state.as_bytes())?;
    outputs.commit()?;
    print_report(
        &learned.report,
        learned.prior.steps(),
        learned.prior.state_dim(),
        &[args.output.as_path(), state_out.as_path()],
    );
    Ok(ExitCode::SUCCESS)
}
