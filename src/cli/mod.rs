//! Command-line verbs. Each verb lives in its own file with its clap `Args` and `run`.

mod chain;
mod fk;
mod heldout;
mod ik;
mod inspect;
mod learn;
mod merge;
mod plugins;
mod reproduce;
mod run;
mod spheres;
mod synth;
mod update;
mod weights;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Learn robot skills from demonstrations in cluttered rooms and reproduce them in new
/// rooms (importance-weighted CLAMP).
#[derive(Parser)]
#[command(name = "clamp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Memory budget in GiB: any input that would need more (columns, states, steps,
    /// clearance checks) is refused before allocating [default: 4, or CLAMP_MEMORY_GB].
    #[arg(long, global = true, value_name = "GIB")]
    memory_gb: Option<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Run an experiment (without a file: the built-in reaching experiment) and write
    /// priors, trajectories, metrics, a summary and plots.
    Run(run::Args),
    /// Join the outputs of `clamp run --shard` jobs into one summary.
    Merge(merge::Args),
    /// List every registered plugin by kind, with its summary and parameters.
    Plugins(plugins::Args),
    /// Read any file clamp reads or writes and summarise it (its kind told from the
    /// content), or report the first error in it.
    Inspect(inspect::Args),
    /// Forward kinematics of a joint-space CSV: end-effector (and link) positions.
    Fk(fk::Args),
    /// Inverse kinematics of a task-space path: joint angles, continuous along the path.
    Ik(ik::Args),
    /// Collision spheres of a robot's chain, fitted to its URDF's collision geometry.
    Spheres(spheres::Args),
    /// Leave-one-out benchmark on synthetic skills: learn from K−1 demos, reproduce the
    /// held-out one's start and goal, score RMSE and DTW against it, beside two baselines.
    Heldout(heldout::Args),
    /// Write the demonstrations and scenes of a built-in scenario (reaching, placing).
    Synth(synth::Args),
    /// Learn a prior from demonstrations (batch, or incremental with a resumable state).
    Learn(learn::Args),
    /// Assimilate more demonstrations into a saved incremental learner state.
    Update(update::Args),
    /// Reproduce a skill: MAP trajectory of a prior under start, goal and other events in
    /// a scene, certified and judged; writes the trajectory CSV and a JSON report (exit 0
    /// only for a valid verdict; 1 for an invalid one, outputs written and the report
    /// marked `valid: false`, as for any other failure, which writes nothing).
    Reproduce(Box<reproduce::Args>),
    /// Importance weight of every state of every demonstration in its scene (CSV
    /// `demo,i,t,d,w`), with a summary per demonstration.
    Weights(weights::Args),
}

/// On SIGINT, SIGTERM or SIGHUP remove the temporary files of the writes in flight, then
/// die of the signal as without a handler (the targets are never touched before the
/// commit, so an interrupted command leaves every file as it was).
fn clean_up_on_signal() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            clamp_api::io::remove_temporaries();
            let _ = signal_hook::low_level::emulate_default_handler(sig);
            std::process::exit(128 + sig);
        }
    });
}

/// Set the memory budget from `--memory-gb` (else the environment's, else the default).
fn set_budget(gib: Option<&str>) -> clamp_api::Result<()> {
    if let Some(text) = gib {
        clamp_api::budget::set_limit_bytes(clamp_api::budget::parse_gib(text, "--memory-gb")?);
    }
    Ok(())
}

/// Run the command line; exit code 0 on success, 2 on bad input, 1 otherwise.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    clean_up_on_signal();
    let result = set_budget(cli.memory_gb.as_deref()).and_then(|()| match cli.command {
        Command::Run(a) => run::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Plugins(a) => plugins::run(a),
        Command::Inspect(a) => inspect::run(a),
        Command::Fk(a) => fk::run(a),
        Command::Ik(a) => ik::run(a),
        Command::Spheres(a) => spheres::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Heldout(a) => heldout::run(a),
        Command::Learn(a) => learn::run(a),
        Command::Update(a) => update::run(a),
        Command::Reproduce(a) => reproduce::run(*a),
        Command::Weights(a) => weights::run(a),
    });
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("clamp: error: {e}");
            if e.is_bad_input() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
