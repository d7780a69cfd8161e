//! Parsing task JSON text into a [`Value`] while refusing keys given twice, which a plain
//! [`serde_json::Map`] would silently keep only the last of: a step number given twice (`"1"`
//! twice, or `"01"` beside `"1"`), a key given twice in one step, or `"id"` beside `"brick_id"`.

use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

/// Why task JSON text could not be parsed.
pub(super) enum ParseError {
    /// A key given twice (or `id` beside `brick_id`): what is wrong and the line it was found on.
    Duplicate { line: usize, message: String },
    /// The text is not JSON: serde_json's error.
    Malformed(serde_json::Error),
}

/// Parses `text` as JSON, refusing duplicate keys in the top-level object and in each step's.
pub(super) fn parse(text: &str) -> Result<Value, ParseError> {
    let problem = RefCell::new(None);
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let parsed = Level {
        step: None,
        problem: &problem,
    }
    .deserialize(&mut deserializer)
    .and_then(|value| deserializer.end().map(|()| value));
    parsed.map_err(|e| match problem.into_inner() {
        Some(message) => ParseError::Duplicate {
            line: e.line(),
            message,
        },
        None => ParseError::Malformed(e),
    })
}

/// A JSON value at the top level (`step` is `None`) or as the value of the step `step`.
#[derive(Clone, Copy)]
struct Level<'a> {
    step: Option<&'a str>,
    /// Where a refusal's words are kept: serde_json's error carries the line but would add its
    /// own words to ours.
    problem: &'a RefCell<Option<String>>,
}

impl Level<'_> {
    fn refuse<E: de::Error>(&self, message: String) -> E {
        let error = E::custom(&message);
        *self.problem.borrow_mut() = Some(message);
        error
    }
}

impl<'de> DeserializeSeed<'de> for Level<'_> {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(self)
    }
}

/// What a key of the top level is compared by: its step number when it has one, so that `"01"`
/// and `"1"` are the same step.
#[derive(PartialEq, Eq, Hash)]
enum Identity {
    Number(u64),
    Text(String),
}

impl<'de> Visitor<'de> for Level<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut fields = Map::new();
        let mut seen: HashMap<Identity, String> = HashMap::new();
        while let Some(key) = map.next_key::<String>()? {
            let identity = match (self.step, key.parse::<u64>()) {
                (None, Ok(number)) => Identity::Number(number),
                _ => Identity::Text(key.clone()),
            };
            if let Some(first) = seen.insert(identity, key.clone()) {
                return Err(self.refuse(match self.step {
                    None if first == key => format!("step \"{key}\" is given twice"),
                    None => format!("step \"{key}\" is given twice (also as \"{first}\")"),
                    Some(step) => format!("step \"{step}\": key \"{key}\" is given twice"),
                }));
            }
            if let Some(step) = self.step {
                let other = match key.as_str() {
                    "id" => Some("brick_id"),
                    "brick_id" => Some("id"),
                    _ => None,
                };
                if other.is_some_and(|other| fields.contains_key(other)) {
                    return Err(self.refuse(format!(
                        "step \"{step}\" has both \"brick_id\" and \"id\"; give one"
                    )));
                }
            }
            let value = match self.step {
                None => map.next_value_seed(Level {
                    step: Some(&key),
                    problem: self.problem,
                })?,
                Some(_) => map.next_value()?,
            };
            fields.insert(key, value);
        }
        Ok(Value::Object(fields))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
}
