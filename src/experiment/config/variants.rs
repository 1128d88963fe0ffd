//! The variants of an experiment file: the explicit `[[variant]]` tables, each crossed
//! with every point of the `[sweep]` (the sweep's values applied over the variant's), or
//! the base choices alone under the name `base`.

use std::path::Path;

use super::sweep::{axes, overrides, point_name, points};
use super::{err, Choices, Variant, VARIANT_KEYS};
use crate::api::io::{deny_unknown, string, table};
use crate::api::{InputKind, Result};

/// The explicit variants of `t`: `(name, 1-based index, choices)`, or the base choices
/// as `base` when there is no `[[variant]]`.
fn explicit(
    t: &toml::Table,
    origin: &str,
    base: &Path,
    base_choices: &Choices,
) -> Result<Vec<(String, Option<usize>, Choices)>> {
    let Some(v) = t.get("variant") else {
        return Ok(vec![("base".into(), None, base_choices.clone())]);
    };
    let arr = v.as_array().ok_or_else(|| {
        err(
            origin,
            "variant",
            InputKind::WrongType,
            "expected [[variant]] tables",
        )
    })?;
    let mut out = Vec::new();
    for (k, item) in arr.iter().enumerate() {
        let field = format!("variant[{}]", k + 1);
        let vt = table(item, origin, &field)?;
        let mut accepted = vec!["name"];
        accepted.extend_from_slice(VARIANT_KEYS);
        deny_unknown(vt, &accepted, origin, &field)?;
        let name = match vt.get("name") {
            Some(n) => string(n, origin, &format!("{field}.name"))?,
            None => format!("variant-{}", k + 1),
        };
        let mut choices = base_choices.clone();
        choices.apply(vt, origin, &field)?;
        choices.body = crate::body::with_paths_from(&choices.body, base);
        out.push((name, Some(k + 1), choices));
    }
    if out.is_empty() {
        out.push(("base".into(), None, base_choices.clone()));
    }
    Ok(out)
}

/// Every variant of the experiment table `t` (module docs), in order: the explicit
/// variants in file order, each with the sweep's points in sweep order. A sweep point's
/// name is its values (`solver=clarabel-sqp,weight.sigma=0.01`), after the explicit
/// variant's name and a `,` when the file has `[[variant]]` tables.
pub(super) fn variants(
    t: &toml::Table,
    origin: &str,
    base: &Path,
    base_choices: &Choices,
) -> Result<Vec<Variant>> {
    let explicit = explicit(t, origin, base, base_choices)?;
    let Some(sweep) = t.get("sweep") else {
        return Ok(explicit
            .into_iter()
            .map(|(name, index, choices)| Variant {
                name,
                index,
                choices,
            })
            .collect());
    };
    let axes = axes(table(sweep, origin, "sweep")?, origin)?;
    let points = points(&axes);
    let named = t.get("variant").is_some();
    let mut out = Vec::with_capacity(explicit.len() * points.len());
    for (name, index, choices) in &explicit {
        for p in &points {
            let mut c = choices.clone();
            c.apply(&overrides(&axes, p), origin, "sweep")?;
            c.body = crate::body::with_paths_from(&c.body, base);
            let label = point_name(&axes, p);
            out.push(Variant {
                name: match (named, label.is_empty()) {
                    (true, false) => format!("{name},{label}"),
                    (false, false) => label,
                    (_, true) => name.clone(),
                },
                index: *index,
                choices: c,
            });
        }
    }
    Ok(out)
}
