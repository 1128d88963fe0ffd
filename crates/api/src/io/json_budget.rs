//! A JSON document read into a `serde_json::Value` within the memory budget
//! ([`crate::budget`]). A `Value` takes far more memory than its text: 4× for a prior,
//! 40× for `[[0],[0],…]` and 90× for `[{"a":0},…]` (a B-tree node per object), so a
//! 50 MB hostile file would take gigabytes. The reader charges every value, string,
//! array slot and object node as it builds them and stops at the budget.

use std::cell::Cell;
use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

/// Bytes of one `Value` (its slot in an array or object).
const VALUE: u128 = std::mem::size_of::<Value>() as u128;
/// Bytes of one object entry besides its key's text and its value: the key `String` and
/// its share of B-tree nodes (at worst one node of 11 slots for a single entry).
const ENTRY: u128 = 24 + VALUE;
/// Bytes of one B-tree node (11 keys and values, links), charged once per object.
const NODE: u128 = 11 * ENTRY + 96;

/// Memory charged so far, and whether the limit was passed.
pub(super) struct Budget {
    used: Cell<u128>,
    limit: u128,
    exceeded: Cell<bool>,
}

impl Budget {
    /// A budget of `limit` bytes, `text_bytes` of them taken by the text itself.
    pub(super) fn new(limit: u128, text_bytes: u128) -> Self {
        Budget {
            used: Cell::new(text_bytes),
            limit,
            exceeded: Cell::new(false),
        }
    }

    /// Bytes charged so far.
    #[cfg(test)]
    pub(super) fn used(&self) -> u128 {
        self.used.get()
    }

    /// Whether reading stopped at the limit.
    pub(super) fn exceeded(&self) -> bool {
        self.exceeded.get()
    }

    fn charge<E: de::Error>(&self, bytes: u128) -> Result<(), E> {
        let used = self.used.get().saturating_add(bytes);
        self.used.set(used);
        if used > self.limit {
            self.exceeded.set(true);
            return Err(E::custom("the memory budget is used up"));
        }
        Ok(())
    }
}

/// The seed that reads one value, charging it to the budget.
pub(super) struct Seed<'a>(pub(super) &'a Budget);

impl<'de> DeserializeSeed<'de> for Seed<'_> {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seed<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Ok(Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        self.0.charge(v.len() as u128)?;
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<Value, E> {
        self.0.charge(v.len() as u128)?;
        Ok(Value::String(v))
    }

    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Seed(self.0).deserialize(d)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut values = Vec::new();
        // A slot per value, twice over: a growing `Vec` holds up to twice its length.
        while let Some(v) = seq.next_element_seed(Seed(self.0))? {
            self.0.charge(2 * VALUE)?;
            values.push(v);
        }
        Ok(Value::Array(values))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut entries = Map::new();
        let mut first = true;
        while let Some(key) = map.next_key::<String>()? {
            let node = if first { NODE } else { 0 };
            first = false;
            self.0.charge(node + ENTRY + key.len() as u128)?;
            let value = map.next_value_seed(Seed(self.0))?;
            entries.insert(key, value);
        }
        Ok(Value::Object(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, limit: u128) -> (Result<Value, serde_json::Error>, Budget) {
        let budget = Budget::new(limit, text.len() as u128);
        let mut d = serde_json::Deserializer::from_str(text);
        let v = Seed(&budget)
            .deserialize(&mut d)
            .and_then(|v| d.end().map(|_| v));
        (v, budget)
    }

    #[test]
    fn reads_what_serde_json_reads() {
        let text = r#"{"a": [1, -2, 3.5, 1e300, "s", null, true, {"b": []}], "c": {}, "d": 18446744073709551615}"#;
        let (v, _) = read(text, u128::MAX);
        assert_eq!(v.unwrap(), serde_json::from_str::<Value>(text).unwrap());
    }

    #[test]
    fn stops_at_the_budget_and_charges_objects_most() {
        let objects = format!("[{}]", vec![r#"{"a":0}"#; 1000].join(","));
        let arrays = format!("[{}]", vec!["[0]"; 1000].join(","));
        let (_, o) = read(&objects, u128::MAX);
        let (_, a) = read(&arrays, u128::MAX);
        // At least what the values take: an object node each, two slots per array entry.
        assert!(o.used() >= 1000 * NODE, "{}", o.used());
        assert!(a.used() >= 1000 * 2 * VALUE, "{}", a.used());
        let (v, b) = read(&objects, 100 * NODE);
        assert!(v.is_err() && b.exceeded());
        let (v, b) = read(&objects, o.used());
        assert!(v.is_ok() && !b.exceeded());
    }
}
