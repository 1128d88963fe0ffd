//! The plugin registry: listing, lookup, defaults, unknown names and parameters, wrong
//! types, and a plugin registered from outside the workspace crates (this test crate),
//! with `inventory::submit!` and nothing else.

use clamp::api::registry::{
    Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin, PluginKind, PluginSpec, Registry,
};
use clamp::api::{InputKind, Result, Weight, WeightContext, WeightFunction};

/// A weight plugin defined outside clamp's crates: a constant weight.
struct Constant(f64);

impl WeightFunction for Constant {
    fn weight(&self, _state: &[f64], _ctx: &WeightContext<'_>) -> Weight {
        Weight {
            clearance: 0.0,
            weight: self.0,
        }
    }
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "value",
        ParamType::Float,
        ParamDefault::Float(0.5),
        "the weight",
    ),
    ParamSpec::new(
        "mode",
        ParamType::Choice(&["a", "b"]),
        ParamDefault::Str("a"),
        "a mode",
    ),
    ParamSpec::new("count", ParamType::Int, ParamDefault::Int(3), "a count"),
    ParamSpec::new("flag", ParamType::Bool, ParamDefault::Bool(false), "a flag"),
    ParamSpec::new(
        "point",
        ParamType::FloatList,
        ParamDefault::Unset,
        "a point",
    ),
];

fn build(p: &Params) -> Result<Box<dyn WeightFunction>> {
    let v = p.f64("value")?;
    if !(0.0..=1.0).contains(&v) {
        return Err(p.invalid("value", format!("found {v}, expected a weight in [0, 1]")));
    }
    Ok(Box::new(Constant(v)))
}

inventory::submit! {
    Plugin::new("test-constant", "a constant weight, from a test crate", PARAMS, Builder::Weight(build))
}

fn needs_value(_: &Params) -> Result<Box<dyn WeightFunction>> {
    Ok(Box::new(Constant(1.0)))
}

const REQUIRED: &[ParamSpec] = &[ParamSpec::new(
    "value",
    ParamType::Float,
    ParamDefault::Required,
    "the weight",
)];

inventory::submit! {
    Plugin::new("test-required", "needs its value", REQUIRED, Builder::Weight(needs_value))
}

fn weigh(w: &dyn WeightFunction) -> f64 {
    let scene = clamp::api::Scene::empty();
    let body = clamp::api::PointBody::new(3, 0.0);
    let ctx = WeightContext {
        sdf: &scene,
        body: &body,
    };
    w.weight(&[0.0; 6], &ctx).weight
}

#[test]
fn outside_plugin_is_listed_and_built() {
    let reg = clamp::registry().unwrap();
    let p = reg.find(PluginKind::Weight, "test-constant").unwrap();
    assert_eq!(p.kind(), PluginKind::Weight);
    assert!(reg.names(PluginKind::Weight).contains(&"test-constant"));
    let listing = reg.listing();
    let entry = listing.iter().find(|l| l.name == "test-constant").unwrap();
    assert_eq!(entry.params.len(), 5);
    assert_eq!(entry.params[0].default, "0.5");
    assert_eq!(entry.params[1].ty, "one of a, b");
    let w = reg
        .weight(&PluginSpec::parse_word("test-constant:value=0.25", "--weight").unwrap())
        .unwrap();
    assert_eq!(weigh(w.as_ref()), 0.25);
}

#[test]
fn defaults_fill_in() {
    let reg = clamp::registry().unwrap();
    let spec = PluginSpec::parse_word("test-constant", "--weight").unwrap();
    let params = reg.check(PluginKind::Weight, &spec).unwrap();
    assert_eq!(params.f64("value").unwrap(), 0.5);
    assert_eq!(params.str("mode").unwrap(), "a");
    assert_eq!(params.i64("count").unwrap(), 3);
    assert!(!params.bool("flag").unwrap());
    assert_eq!(params.opt_list("point").unwrap(), None);
    assert_eq!(weigh(reg.weight(&spec).unwrap().as_ref()), 0.5);
}

#[test]
fn command_line_values_are_typed_by_the_declaration() {
    let reg = clamp::registry().unwrap();
    let spec = PluginSpec::parse_word(
        "test-constant:mode=b,count=7,flag=true,point=1;2.5;-3",
        "--w",
    )
    .unwrap();
    let params = reg.check(PluginKind::Weight, &spec).unwrap();
    assert_eq!(params.str("mode").unwrap(), "b");
    assert_eq!(params.i64("count").unwrap(), 7);
    assert!(params.bool("flag").unwrap());
    assert_eq!(params.list("point").unwrap(), &[1.0, 2.5, -3.0]);
}

#[test]
fn toml_tables_work_too() {
    let reg = clamp::registry().unwrap();
    let t: toml::Table =
        toml::from_str("weight = { name = \"test-constant\", value = 1, point = [0.1, 2] }")
            .unwrap();
    let spec = PluginSpec::from_toml(&t["weight"], "exp.toml", "weight").unwrap();
    let params = reg.check(PluginKind::Weight, &spec).unwrap();
    assert_eq!(params.f64("value").unwrap(), 1.0);
    assert_eq!(params.list("point").unwrap(), &[0.1, 2.0]);
    // A string in TOML where a number is declared is a wrong type, not parsed text.
    let t: toml::Table =
        toml::from_str("weight = { name = \"test-constant\", value = \"0.3\" }").unwrap();
    let spec = PluginSpec::from_toml(&t["weight"], "exp.toml", "weight").unwrap();
    let e = reg.check(PluginKind::Weight, &spec).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::WrongType));
    assert!(
        e.to_string().contains("exp.toml: field `weight.value`"),
        "{e}"
    );
}

#[test]
fn unknown_plugin_lists_the_known_ones() {
    let reg = clamp::registry().unwrap();
    let e = reg
        .weight(&PluginSpec::parse_word("no-such-weight", "--weight").unwrap())
        .err()
        .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownPlugin));
    let msg = e.to_string();
    assert!(msg.starts_with("--weight"), "{msg}");
    assert!(
        msg.contains("no-such-weight") && msg.contains("test-constant"),
        "{msg}"
    );
}

#[test]
fn unknown_parameter_lists_the_accepted_ones() {
    let reg = clamp::registry().unwrap();
    let e = reg
        .weight(&PluginSpec::parse_word("test-constant:valeu=0.3", "--weight").unwrap())
        .err()
        .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownParameter));
    let msg = e.to_string();
    assert!(
        msg.contains("`valeu`") && msg.contains("value (float)"),
        "{msg}"
    );
    assert!(msg.contains("mode (one of a, b)"), "{msg}");
}

#[test]
fn wrong_types_are_named() {
    let reg = clamp::registry().unwrap();
    for word in [
        "test-constant:value=abc",
        "test-constant:count=1.5",
        "test-constant:flag=yes",
        "test-constant:point=1;x",
    ] {
        let e = reg
            .weight(&PluginSpec::parse_word(word, "--weight").unwrap())
            .err()
            .unwrap();
        assert_eq!(e.input_kind(), Some(InputKind::WrongType), "{word}");
        assert!(e.to_string().starts_with("--weight: field `"), "{e}");
    }
}

#[test]
fn builders_validate_ranges() {
    let reg = clamp::registry().unwrap();
    let e = reg
        .weight(&PluginSpec::parse_word("test-constant:value=2", "--weight").unwrap())
        .err()
        .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
    assert!(e.to_string().contains("field `value`") && e.to_string().contains("[0, 1]"));
}

#[test]
fn required_parameter_must_be_given() {
    let reg = clamp::registry().unwrap();
    let e = reg
        .weight(&PluginSpec::parse_word("test-required", "--weight").unwrap())
        .err()
        .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::MissingField));
    assert!(e.to_string().contains("needs `value`"), "{e}");
    assert!(reg
        .weight(&PluginSpec::parse_word("test-required:value=1", "--weight").unwrap())
        .is_ok());
}

static DUP_A: Plugin = Plugin::new("dup", "first", &[], Builder::Weight(needs_value));
static DUP_B: Plugin = Plugin::new("dup", "second", &[], Builder::Weight(needs_value));
static OTHER_KIND: Plugin = Plugin::new(
    "dup",
    "same name, other kind",
    &[],
    Builder::Learner(|_| Err(clamp::api::Error::Numerical("not a real learner".into()))),
);

#[test]
fn duplicate_names_are_reported_not_overwritten() {
    let e = Registry::from_plugins([&DUP_A, &DUP_B]).err().unwrap();
    assert!(e.contains("weight `dup`"), "{e}");
    // The same name in another kind is fine.
    let r = Registry::from_plugins([&DUP_A, &OTHER_KIND]).unwrap();
    assert_eq!(r.plugins().count(), 2);
}

#[test]
fn out_of_range_values_say_why_not_wrong_type() {
    let reg = clamp::registry().unwrap();
    for (word, kind, why) in [
        (
            "test-constant:count=99999999999999999999",
            InputKind::InvalidValue,
            "64-bit",
        ),
        (
            "test-constant:value=1e400",
            InputKind::NonFinite,
            "not a finite",
        ),
        (
            "test-constant:point=1;inf",
            InputKind::NonFinite,
            "not a finite",
        ),
        (
            "test-constant:mode=c",
            InputKind::InvalidValue,
            "not one of",
        ),
        ("test-constant:count=x", InputKind::WrongType, "expected"),
    ] {
        let spec = PluginSpec::parse_word(word, "--w").unwrap();
        let e = reg.check(PluginKind::Weight, &spec).unwrap_err();
        let clamp::api::Error::Input(i) = &e else {
            panic!("{word}: {e}")
        };
        assert_eq!(i.kind, kind, "{word}: {e}");
        assert!(e.to_string().contains(why), "{word}: {e}");
    }
}
