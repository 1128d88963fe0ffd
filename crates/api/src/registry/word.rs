//! [`spec_word`]: a plugin with its checked parameters, written back as the command-line
//! word that chooses it, `NAME:key=value,key=value` (a list inside a value separated by
//! `;`), so a program can say exactly what it used, defaults included.

use super::params::{ParamValue, Params};

/// A float as people write it (`0.3`, `50`, `1e10`, `1e-6`), in shortest round-trip form:
/// parsing the text gives the same `f64` back.
fn float(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn value(v: &ParamValue) -> String {
    match v {
        ParamValue::Float(x) => float(*x),
        ParamValue::Int(i) => i.to_string(),
        ParamValue::Bool(b) => b.to_string(),
        ParamValue::Str(s) => s.clone(),
        ParamValue::FloatList(l) => l.iter().map(|x| float(*x)).collect::<Vec<_>>().join(";"),
        ParamValue::StrList(l) => l.join(";"),
    }
}

/// The word `NAME:key=value,...` of a plugin with every parameter that has a value (given
/// or default) in declaration order; unset parameters are left out, a plugin without
/// values is just `NAME`. [`super::PluginSpec::parse_word`] reads it back to the same
/// parameters, except for a string that holds `,` or `=` or starts or ends with blanks,
/// an empty list, and a list of strings with an empty one or one that holds `;`, which
/// a word cannot spell.
///
/// ```
/// use clamp_api::registry::{
///     spec_word, Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin, PluginKind,
///     PluginSpec, Registry,
/// };
/// use clamp_api::{Weight, WeightContext, WeightFunction};
///
/// struct Hinge;
/// impl WeightFunction for Hinge {
///     fn weight(&self, _x: &[f64], _ctx: &WeightContext<'_>) -> Weight {
///         Weight { clearance: 0.0, weight: 1.0 }
///     }
/// }
/// fn build(_: &Params) -> clamp_api::Result<Box<dyn WeightFunction>> {
///     Ok(Box::new(Hinge))
/// }
/// inventory::submit! {
///     Plugin::new("hinge", "an example", &[
///         ParamSpec::new("epsilon", ParamType::Float, ParamDefault::Float(0.3), "m"),
///         ParamSpec::new("sigma", ParamType::Float, ParamDefault::Float(0.01), "m"),
///     ], Builder::Weight(build))
/// }
/// # fn main() -> clamp_api::Result<()> {
/// let spec = PluginSpec::parse_word("hinge:sigma=0.02", "--weight")?;
/// let params = Registry::global()?.check(PluginKind::Weight, &spec)?;
/// assert_eq!(spec_word(&params), "hinge:epsilon=0.3,sigma=0.02");
/// # Ok(())
/// # }
/// ```
pub fn spec_word(params: &Params) -> String {
    let pairs: Vec<String> = params
        .values()
        .iter()
        .filter_map(|(k, v)| v.as_ref().map(|v| format!("{k}={}", value(v))))
        .collect();
    if pairs.is_empty() {
        params.plugin().to_string()
    } else {
        format!("{}:{}", params.plugin(), pairs.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::{Builder, ParamDefault, ParamSpec, ParamType, Plugin, PluginSpec};
    use crate::{Result, WeightFunction};

    fn build(_: &Params) -> Result<Box<dyn WeightFunction>> {
        unreachable!("the test only checks parameters")
    }

    static EVERY_TYPE: Plugin = Plugin::new(
        "every-type",
        "a parameter of every type",
        &[
            ParamSpec::new("f", ParamType::Float, ParamDefault::Float(1e-6), "a float"),
            ParamSpec::new("i", ParamType::Int, ParamDefault::Int(-3), "an integer"),
            ParamSpec::new("b", ParamType::Bool, ParamDefault::Bool(true), "a bool"),
            ParamSpec::new("s", ParamType::Str, ParamDefault::Str("a b"), "a string"),
            ParamSpec::new(
                "c",
                ParamType::Choice(&["full", "per-axis"]),
                ParamDefault::Str("per-axis"),
                "a choice",
            ),
            ParamSpec::new(
                "l",
                ParamType::FloatList,
                ParamDefault::FloatList(&[0.1, -2.0]),
                "a list",
            ),
            ParamSpec::new("u", ParamType::Float, ParamDefault::Unset, "may be unset"),
            ParamSpec::new(
                "r",
                ParamType::Float,
                ParamDefault::Required,
                "must be given",
            ),
        ],
        Builder::Weight(build),
    );

    static NO_PARAMS: Plugin = Plugin::new("bare", "no parameters", &[], Builder::Weight(build));

    fn resolve(spec: &PluginSpec) -> Params {
        Params::resolve(&EVERY_TYPE, spec).unwrap()
    }

    fn round_trip(given: &str) -> (String, Params, Params) {
        let v: toml::Table = toml::from_str(given).unwrap();
        let spec = PluginSpec::from_toml(&toml::Value::Table(v), "test.toml", "weight").unwrap();
        let params = resolve(&spec);
        let word = spec_word(&params);
        let back = resolve(&PluginSpec::parse_word(&word, "--weight").unwrap());
        (word, params, back)
    }

    #[test]
    fn defaults_are_spelled_out_and_read_back() {
        let (word, params, back) = round_trip("name = \"every-type\"\nr = 0.3");
        assert_eq!(
            word,
            "every-type:f=1e-6,i=-3,b=true,s=a b,c=per-axis,l=0.1;-2,r=0.3"
        );
        assert_eq!(back.values(), params.values());
        assert_eq!(back.get("u"), None);
    }

    #[test]
    fn awkward_values_read_back_to_the_same_bits() {
        let (word, params, back) = round_trip(
            "name = \"every-type\"\nf = 0.30000000000000004\ni = 123456789\nb = false\n\
             s = \"x;y\"\nc = \"full\"\nl = [1e150, 5e-324, 123456789.5, 0.0]\nu = -0.0\n\
             r = 1e10",
        );
        assert_eq!(back.values(), params.values(), "{word}");
        let bits = |p: &Params| match p.get("u") {
            Some(ParamValue::Float(x)) => x.to_bits(),
            other => panic!("{other:?}"),
        };
        assert_eq!(bits(&back), bits(&params), "{word}");
        assert!(
            word.contains("f=0.30000000000000004") && word.contains("r=1e10"),
            "{word}"
        );
    }

    #[test]
    fn a_plugin_without_values_is_its_name() {
        let params = Params::resolve(&NO_PARAMS, &PluginSpec::named("bare", "--weight")).unwrap();
        assert_eq!(spec_word(&params), "bare");
    }
}
