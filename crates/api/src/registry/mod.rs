//! The plugin registry, on `inventory`: every crate linked into the program can
//! `inventory::submit!` a [`Plugin`]; [`Registry::global`] collects them once, refusing a
//! name registered twice for the same kind.

mod defaults;
mod listing;
mod params;
mod plugin;
mod spec;
mod word;

use std::collections::BTreeMap;
use std::sync::OnceLock;

pub use defaults::default_mismatches;
pub use listing::{ParamListing, PluginListing};
pub use params::{ParamValue, Params};
pub use plugin::{Builder, ParamDefault, ParamSpec, ParamType, Plugin, PluginKind};
pub use spec::PluginSpec;
pub use word::spec_word;

use crate::body::{Body, BodyContext};
use crate::error::{Error, InputKind, Location, Result};
use crate::learner::PriorLearner;
use crate::likelihood::Likelihood;
use crate::solver::MapSolver;
use crate::weight::WeightFunction;

/// All registered plugins, by kind and name.
pub struct Registry {
    plugins: BTreeMap<(PluginKind, &'static str), &'static Plugin>,
}

static GLOBAL: OnceLock<std::result::Result<Registry, String>> = OnceLock::new();

impl Registry {
    /// Collect the registered plugins (once per process). Two plugins of one kind with one
    /// name are an error, never a silent overwrite.
    pub fn from_plugins(
        plugins: impl IntoIterator<Item = &'static Plugin>,
    ) -> std::result::Result<Registry, String> {
        let mut map = BTreeMap::new();
        let mut dups = Vec::new();
        for p in plugins {
            if map.insert((p.kind(), p.name), p).is_some() {
                dups.push(format!("{} `{}`", p.kind(), p.name));
            }
        }
        if dups.is_empty() {
            Ok(Registry { plugins: map })
        } else {
            Err(format!("registered more than once: {}", dups.join(", ")))
        }
    }

    /// The process-wide registry of everything submitted with `inventory::submit!`.
    pub fn global() -> Result<&'static Registry> {
        GLOBAL
            .get_or_init(|| Registry::from_plugins(inventory::iter::<Plugin>))
            .as_ref()
            .map_err(|e| Error::Registry(e.clone()))
    }

    /// Every plugin, ordered by kind then name.
    pub fn plugins(&self) -> impl Iterator<Item = &'static Plugin> + '_ {
        self.plugins.values().copied()
    }

    /// The plugins of one kind, by name.
    pub fn of_kind(&self, kind: PluginKind) -> impl Iterator<Item = &'static Plugin> + '_ {
        self.plugins().filter(move |p| p.kind() == kind)
    }

    /// Names of the plugins of one kind.
    pub fn names(&self, kind: PluginKind) -> Vec<&'static str> {
        self.of_kind(kind).map(|p| p.name).collect()
    }

    /// Look a plugin up; an unknown name is an error that lists the known ones.
    pub fn find(&self, kind: PluginKind, name: &str) -> Result<&'static Plugin> {
        self.plugins.get(&(kind, name)).copied().ok_or_else(|| {
            Error::input(
                "plugin",
                Location::Whole,
                InputKind::UnknownPlugin,
                format!(
                    "no {kind} named `{name}`; known: {}",
                    self.names(kind).join(", ")
                ),
            )
        })
    }

    fn resolve(&self, kind: PluginKind, spec: &PluginSpec) -> Result<(Builder, Params)> {
        let plugin = self.find(kind, &spec.name).map_err(|e| {
            let loc = if spec.prefix.is_empty() {
                Location::Whole
            } else {
                Location::Field(spec.prefix.clone())
            };
            match e.as_input() {
                Some(i) => Error::input(spec.origin.clone(), loc, i.kind, i.message.clone()),
                None => e,
            }
        })?;
        Ok((plugin.builder, Params::resolve(plugin, spec)?))
    }

    /// Check a plugin choice without building it: known name, known and well-typed
    /// parameters.
    pub fn check(&self, kind: PluginKind, spec: &PluginSpec) -> Result<Params> {
        self.resolve(kind, spec).map(|(_, p)| p)
    }

    /// Build a learner.
    pub fn learner(&self, spec: &PluginSpec) -> Result<Box<dyn PriorLearner>> {
        match self.resolve(PluginKind::Learner, spec)? {
            (Builder::Learner(b), p) => b(&p),
            _ => unreachable!("the kind selects the builder"),
        }
    }

    /// Build a weighting function.
    pub fn weight(&self, spec: &PluginSpec) -> Result<Box<dyn WeightFunction>> {
        match self.resolve(PluginKind::Weight, spec)? {
            (Builder::Weight(b), p) => b(&p),
            _ => unreachable!("the kind selects the builder"),
        }
    }

    /// Build an event likelihood.
    pub fn likelihood(&self, spec: &PluginSpec) -> Result<Box<dyn Likelihood>> {
        match self.resolve(PluginKind::Likelihood, spec)? {
            (Builder::Likelihood(b), p) => b(&p),
            _ => unreachable!("the kind selects the builder"),
        }
    }

    /// Build a MAP solver.
    pub fn solver(&self, spec: &PluginSpec) -> Result<Box<dyn MapSolver>> {
        match self.resolve(PluginKind::Solver, spec)? {
            (Builder::Solver(b), p) => b(&p),
            _ => unreachable!("the kind selects the builder"),
        }
    }

    /// Build a body for the prior `ctx` describes.
    pub fn body(&self, spec: &PluginSpec, ctx: &BodyContext) -> Result<Box<dyn Body>> {
        match self.resolve(PluginKind::Body, spec)? {
            (Builder::Body(b), p) => b(&p, ctx),
            _ => unreachable!("the kind selects the builder"),
        }
    }

    /// A listing of every plugin (for `clamp plugins` and its JSON form).
    pub fn listing(&self) -> Vec<PluginListing> {
        self.plugins().map(PluginListing::of).collect()
    }
}
