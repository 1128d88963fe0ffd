//! The events of `clamp reproduce` as the command line gives them: start and goal,
//! `--event` words, an `--events` file, and the collision hinge a scene with obstacles
//! gets by default; each recorded as the word of its resolved parameters, for the line
//! that says what was used.

use std::path::Path;

use clamp::api::registry::{spec_word, PluginKind, PluginSpec, Registry};
use clamp::api::{io, Error, InputKind, Likelihood, Location, Result, Scene};
use clamp::reproduction::{End, EndValue};
use clamp::solvers::events::{GoalEvent, StartEvent, Target};

use super::Args;

/// The events of a reproduction and the words they were resolved to.
pub struct Events<'r> {
    registry: &'r Registry,
    /// The events, in the order given.
    pub list: Vec<Box<dyn Likelihood>>,
    used: Vec<String>,
}

impl<'r> Events<'r> {
    /// No events yet.
    pub fn new(registry: &'r Registry) -> Self {
        Events {
            registry,
            list: Vec::new(),
            used: Vec::new(),
        }
    }

    /// Build the event of `spec` and record its resolved word.
    pub fn push(&mut self, spec: &PluginSpec) -> Result<()> {
        let params = self.registry.check(PluginKind::Likelihood, spec)?;
        self.list.push(self.registry.likelihood(spec)?);
        self.used.push(spec_word(&params));
        Ok(())
    }

    /// Record the words of the start and goal events a reproduction will have at `start`
    /// and `goal` (task-space positions; the reproduction builds the events itself).
    pub fn note_ends(&mut self, start: Option<&End>, goal: Option<&End>) -> Result<()> {
        for (end, is_start) in [(start, true), (goal, false)] {
            let Some(End {
                value: EndValue::Position(p),
                origin,
                ..
            }) = end
            else {
                continue;
            };
            let target = Target::State(p.clone());
            let params = if is_start {
                StartEvent::at(&target, origin, "")?.params().clone()
            } else {
                GoalEvent::at(&target, origin, "")?.params().clone()
            };
            self.used.push(spec_word(&params));
        }
        Ok(())
    }

    /// The `--event` words and the `--events` file of `args`.
    pub fn extend_from(&mut self, args: &Args) -> Result<()> {
        for word in &args.events {
            self.push(&PluginSpec::parse_word(word, "--event")?)?;
        }
        if let Some(path) = &args.events_file {
            for spec in specs_from_file(path)? {
                self.push(&spec)?;
            }
        }
        Ok(())
    }

    /// Add the `collision-hinge` event with its defaults when `scene` has obstacles, no
    /// event keeps the body clear and `--no-collision` is not given; whether it did.
    pub fn collision_default(&mut self, scene: &Scene, args: &Args) -> Result<bool> {
        let clear = self.list.iter().any(|e| e.clearance_checks().is_some());
        if args.no_collision || scene.is_empty() || clear {
            return Ok(false);
        }
        self.push(&PluginSpec::named("collision-hinge", "--event"))?;
        Ok(true)
    }

    /// The events as resolved words, `none` without any.
    pub fn words(&self) -> String {
        if self.used.is_empty() {
            "none".into()
        } else {
            self.used.join(", ")
        }
    }
}

/// The `[[event]]` tables of a TOML file.
fn specs_from_file(path: &Path) -> Result<Vec<PluginSpec>> {
    let origin = path.display().to_string();
    let table = io::parse_toml(&io::read_text(path)?, &origin)?;
    if let Some(k) = table.keys().find(|k| k.as_str() != "event") {
        return Err(Error::input(
            &origin,
            Location::Field(k.clone()),
            InputKind::UnknownField,
            "expected only `[[event]]` tables",
        ));
    }
    let Some(list) = table.get("event") else {
        return Ok(Vec::new());
    };
    let Some(list) = list.as_array() else {
        return Err(Error::input(
            &origin,
            Location::Field("event".into()),
            InputKind::WrongType,
            "expected `[[event]]` tables",
        ));
    };
    list.iter()
        .enumerate()
        .map(|(i, v)| PluginSpec::from_toml(v, &origin, &format!("event[{i}]")))
        .collect()
}
