//! [`Plugin`]: what a plugin declares when it registers with `inventory::submit!`.

use serde::Serialize;

use super::params::Params;
use crate::body::{Body, BodyContext};
use crate::error::Result;
use crate::learner::PriorLearner;
use crate::likelihood::Likelihood;
use crate::solver::MapSolver;
use crate::weight::WeightFunction;

/// The kinds of plugin clamp knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PluginKind {
    /// A prior learner ([`PriorLearner`]).
    Learner,
    /// An importance weighting function ([`WeightFunction`]).
    Weight,
    /// An event likelihood ([`Likelihood`]).
    Likelihood,
    /// A MAP solver ([`MapSolver`]).
    Solver,
    /// A robot body ([`Body`]).
    Body,
}

impl PluginKind {
    /// Every kind, in listing order.
    pub const ALL: [PluginKind; 5] = [
        PluginKind::Learner,
        PluginKind::Weight,
        PluginKind::Likelihood,
        PluginKind::Solver,
        PluginKind::Body,
    ];

    /// The kind's name as written in listings and errors.
    pub fn as_str(&self) -> &'static str {
        match self {
            PluginKind::Learner => "learner",
            PluginKind::Weight => "weight",
            PluginKind::Likelihood => "likelihood",
            PluginKind::Solver => "solver",
            PluginKind::Body => "body",
        }
    }
}

impl std::fmt::Display for PluginKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The type of a plugin parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamType {
    /// A finite floating-point number (TOML integers are accepted).
    Float,
    /// An integer.
    Int,
    /// `true` or `false`.
    Bool,
    /// Any string.
    Str,
    /// One of the given strings.
    Choice(&'static [&'static str]),
    /// A list of finite numbers (TOML array; on the command line separated by `;`).
    FloatList,
    /// A list of strings (TOML array of strings; on the command line separated by `;`),
    /// e.g. folders to search.
    StrList,
}

impl ParamType {
    /// A description for listings and errors, e.g. `float` or `one of full, per-axis`.
    pub fn describe(&self) -> String {
        match self {
            ParamType::Float => "float".into(),
            ParamType::Int => "integer".into(),
            ParamType::Bool => "bool".into(),
            ParamType::Str => "string".into(),
            ParamType::Choice(c) => format!("one of {}", c.join(", ")),
            ParamType::FloatList => "list of floats".into(),
            ParamType::StrList => "list of strings".into(),
        }
    }
}

/// The default of a plugin parameter, written as a `const`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamDefault {
    /// The parameter must be given.
    Required,
    /// The parameter may be left out and then has no value.
    Unset,
    /// A float default.
    Float(f64),
    /// An integer default.
    Int(i64),
    /// A bool default.
    Bool(bool),
    /// A string (or choice) default.
    Str(&'static str),
    /// A list default.
    FloatList(&'static [f64]),
}

impl ParamDefault {
    /// The default as text for listings (`required`, `unset`, or the value).
    pub fn describe(&self) -> String {
        match self {
            ParamDefault::Required => "required".into(),
            ParamDefault::Unset => "unset".into(),
            ParamDefault::Float(v) => format_float(*v),
            ParamDefault::Int(v) => v.to_string(),
            ParamDefault::Bool(v) => v.to_string(),
            ParamDefault::Str(v) => v.to_string(),
            ParamDefault::FloatList(v) => v
                .iter()
                .map(|x| format_float(*x))
                .collect::<Vec<_>>()
                .join(";"),
        }
    }
}

/// A float as people write it: `0.3`, `50`, `1e10`, `1e-6`.
fn format_float(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// One declared parameter of a plugin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Name, as written in TOML tables and `key=value` words.
    pub name: &'static str,
    /// Type.
    pub ty: ParamType,
    /// Default.
    pub default: ParamDefault,
    /// What it means, with its unit.
    pub doc: &'static str,
}

impl ParamSpec {
    /// A parameter declaration (usable in `const` and `inventory::submit!`).
    pub const fn new(
        name: &'static str,
        ty: ParamType,
        default: ParamDefault,
        doc: &'static str,
    ) -> Self {
        ParamSpec {
            name,
            ty,
            default,
            doc,
        }
    }
}

/// The builder of a plugin: validated parameters in, the plugin object out. The variant
/// is the plugin's kind.
#[derive(Clone, Copy)]
pub enum Builder {
    /// Builds a learner.
    Learner(fn(&Params) -> Result<Box<dyn PriorLearner>>),
    /// Builds a weighting function.
    Weight(fn(&Params) -> Result<Box<dyn WeightFunction>>),
    /// Builds an event likelihood.
    Likelihood(fn(&Params) -> Result<Box<dyn Likelihood>>),
    /// Builds a MAP solver.
    Solver(fn(&Params) -> Result<Box<dyn MapSolver>>),
    /// Builds a body for the prior its context describes.
    Body(fn(&Params, &BodyContext) -> Result<Box<dyn Body>>),
}

impl Builder {
    /// The kind of plugin this builder makes.
    pub fn kind(&self) -> PluginKind {
        match self {
            Builder::Learner(_) => PluginKind::Learner,
            Builder::Weight(_) => PluginKind::Weight,
            Builder::Likelihood(_) => PluginKind::Likelihood,
            Builder::Solver(_) => PluginKind::Solver,
            Builder::Body(_) => PluginKind::Body,
        }
    }
}

/// A registered plugin: name, one-line summary, parameters and builder. Register one from
/// any crate with
///
/// ```
/// use clamp_api::registry::{Builder, Params, ParamDefault, ParamSpec, ParamType, Plugin};
/// use clamp_api::{Weight, WeightContext, WeightFunction};
///
/// struct Half;
/// impl WeightFunction for Half {
///     fn weight(&self, _x: &[f64], _ctx: &WeightContext<'_>) -> Weight {
///         Weight { clearance: 0.0, weight: 0.5 }
///     }
/// }
/// fn build(_: &Params) -> clamp_api::Result<Box<dyn WeightFunction>> {
///     Ok(Box::new(Half))
/// }
/// inventory::submit! {
///     Plugin::new("half", "every state weighs one half", &[], Builder::Weight(build))
/// }
/// # fn main() {
/// assert!(clamp_api::registry::Registry::global().unwrap()
///     .find(clamp_api::registry::PluginKind::Weight, "half").is_ok());
/// # }
/// ```
pub struct Plugin {
    /// Name, unique within its kind (kebab-case).
    pub name: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// Declared parameters.
    pub params: &'static [ParamSpec],
    /// Builder; its variant is the plugin's kind.
    pub builder: Builder,
}

impl Plugin {
    /// A plugin declaration (usable in `inventory::submit!`).
    pub const fn new(
        name: &'static str,
        summary: &'static str,
        params: &'static [ParamSpec],
        builder: Builder,
    ) -> Self {
        Plugin {
            name,
            summary,
            params,
            builder,
        }
    }

    /// The plugin's kind.
    pub fn kind(&self) -> PluginKind {
        self.builder.kind()
    }
}

inventory::collect!(Plugin);
