//! [`PluginSpec`]: a plugin chosen by name with its parameters, from a command-line word
//! `NAME:key=value,key=value` or from a TOML value.

use crate::error::{Error, InputKind, Location, Result};

/// A plugin name with its (unchecked) parameters and where they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct PluginSpec {
    /// The plugin's name.
    pub name: String,
    /// Parameters as given.
    pub table: toml::Table,
    /// Where they came from: a file path, or a flag such as `--weight`.
    pub origin: String,
    /// Field path of the plugin within its origin (`weight`, `variant[2].solver`), or empty.
    pub prefix: String,
    /// Whether values are text to be parsed by type (command-line words).
    pub textual: bool,
}

impl PluginSpec {
    /// A plugin by name with no parameters.
    pub fn named(name: &str, origin: &str) -> Self {
        PluginSpec {
            name: name.to_string(),
            table: toml::Table::new(),
            origin: origin.to_string(),
            prefix: String::new(),
            textual: true,
        }
    }

    /// Parse a command-line word `NAME` or `NAME:key=value,key=value` (a list inside a
    /// value is separated by `;`). `origin` names the flag in errors.
    pub fn parse_word(word: &str, origin: &str) -> Result<Self> {
        let (name, rest) = match word.split_once(':') {
            Some((n, r)) => (n.trim(), Some(r)),
            None => (word.trim(), None),
        };
        if name.is_empty() {
            return Err(Error::input(
                origin,
                Location::Whole,
                InputKind::MissingField,
                format!("`{word}`: expected NAME or NAME:key=value,key=value"),
            ));
        }
        let mut spec = PluginSpec::named(name, origin);
        for pair in rest.into_iter().flat_map(|r| r.split(',')) {
            if pair.trim().is_empty() {
                continue;
            }
            let Some((k, v)) = pair.split_once('=') else {
                return Err(Error::input(
                    origin,
                    Location::Whole,
                    InputKind::Syntax,
                    format!("`{pair}` in `{word}`: expected key=value"),
                ));
            };
            let k = k.trim();
            if spec
                .table
                .insert(k.to_string(), toml::Value::String(v.trim().to_string()))
                .is_some()
            {
                return Err(Error::input(
                    origin,
                    Location::Field(k.to_string()),
                    InputKind::InvalidValue,
                    format!("`{k}` is given twice in `{word}`"),
                ));
            }
        }
        Ok(spec)
    }

    /// Read a plugin from a TOML value: either a string (a command-line word) or a table
    /// with `name = "..."` and the parameters beside it. `prefix` is its field path.
    pub fn from_toml(value: &toml::Value, origin: &str, prefix: &str) -> Result<Self> {
        match value {
            toml::Value::String(word) => {
                let mut s = PluginSpec::parse_word(word, origin)?;
                s.prefix = prefix.to_string();
                Ok(s)
            }
            toml::Value::Table(t) => {
                let mut table = t.clone();
                let name = match table.remove("name") {
                    Some(toml::Value::String(n)) => n,
                    Some(other) => {
                        return Err(Error::input(
                            origin,
                            Location::Field(format!("{prefix}.name")),
                            InputKind::WrongType,
                            format!("found `{other}`, expected a plugin name (string)"),
                        ))
                    }
                    None => {
                        return Err(Error::input(
                            origin,
                            Location::Field(prefix.to_string()),
                            InputKind::MissingField,
                            "expected `name = \"...\"` naming the plugin",
                        ))
                    }
                };
                Ok(PluginSpec {
                    name,
                    table,
                    origin: origin.to_string(),
                    prefix: prefix.to_string(),
                    textual: false,
                })
            }
            other => Err(Error::input(
                origin,
                Location::Field(prefix.to_string()),
                InputKind::WrongType,
                format!("found `{other}`, expected a plugin name or a table with `name`"),
            )),
        }
    }

    /// The field path of parameter `key`.
    pub fn field(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.prefix)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn word_with_list_and_numbers() {
        let s = PluginSpec::parse_word("via-point:t=1.5,position=0.1;0.2;0.3", "--event").unwrap();
        assert_eq!(s.name, "via-point");
        assert_eq!(s.table["t"].as_str(), Some("1.5"));
        assert_eq!(s.table["position"].as_str(), Some("0.1;0.2;0.3"));
    }

    #[test]
    fn bad_words() {
        let e = PluginSpec::parse_word(":a=1", "--weight").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::MissingField));
        let e = PluginSpec::parse_word("x:a", "--weight").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::Syntax));
        let e = PluginSpec::parse_word("x:a=1,a=2", "--weight").unwrap_err();
        assert!(e.to_string().contains("twice"));
    }

    #[test]
    fn toml_table_form() {
        let v: toml::Value = toml::from_str("w = { name = \"obstacle-hinge\", epsilon = 0.3 }")
            .map(|t: toml::Table| t["w"].clone())
            .unwrap();
        let s = PluginSpec::from_toml(&v, "exp.toml", "weight").unwrap();
        assert_eq!(s.name, "obstacle-hinge");
        assert_eq!(s.field("epsilon"), "weight.epsilon");
        assert!(!s.textual);
    }
}
