//! [`PluginListing`]: the serialisable description of a plugin, for `clamp plugins`.

use serde::Serialize;

use super::plugin::{Plugin, PluginKind};

/// One parameter as listed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamListing {
    /// Name.
    pub name: &'static str,
    /// Type, e.g. `float` or `one of full, per-axis`.
    #[serde(rename = "type")]
    pub ty: String,
    /// Default (`required`, `unset`, or the value).
    pub default: String,
    /// Meaning.
    pub doc: &'static str,
}

/// One plugin as listed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PluginListing {
    /// Kind.
    pub kind: PluginKind,
    /// Name.
    pub name: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// Parameters.
    pub params: Vec<ParamListing>,
}

impl PluginListing {
    /// The listing of a plugin.
    pub fn of(p: &Plugin) -> Self {
        PluginListing {
            kind: p.kind(),
            name: p.name,
            summary: p.summary,
            params: p
                .params
                .iter()
                .map(|s| ParamListing {
                    name: s.name,
                    ty: s.ty.describe(),
                    default: s.default.describe(),
                    doc: s.doc,
                })
                .collect(),
        }
    }
}
