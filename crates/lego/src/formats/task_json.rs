//! The authors' construction-plan ("task") JSON.
//!
//! An object keyed by step number (`"1"`, `"2"`, …, executed in numeric order); each step has
//! integer `x`, `y` (stud index of the minimum corner), `z` (layer, 1-based unless the file uses
//! StableLego's 0-based layers: [`ReadOptions::z_base`]), `brick_id` (or `id`, as their
//! learning-from-demonstration code writes), `ori` (0 or 1) and optionally `color`, either an LDraw
//! code or `[r, g, b]` mapped to the nearest palette colour. `brick_seq` and `press_side` are read
//! into [`StepMeta`]; every other key is kept as it was and written back. A step number given
//! twice (`"01"` beside `"1"` too), a key given twice in one step, or `id` beside `brick_id` is
//! refused, as JSON readers differ on which of the two they keep.

mod keys;

use serde_json::{Map, Value};

use super::error::{FormatError, Location};
use super::format::{MAX_INDEX, ReadOptions, WriteOptions};
use crate::{Brick, BrickKind, Colour, Orientation, PressSide, StepMeta, Structure};

/// Keys the reader interprets; all others go to [`StepMeta::extra`].
const KNOWN_KEYS: [&str; 9] = [
    "x",
    "y",
    "z",
    "brick_id",
    "id",
    "ori",
    "color",
    "brick_seq",
    "press_side",
];

/// Reads a task JSON text; `file` names it in errors.
pub fn read(text: &str, file: &str, options: &ReadOptions) -> Result<Structure, FormatError> {
    let whole = |msg: String| FormatError::new(file, Location::File, msg);
    let value = keys::parse(text).map_err(|e| match e {
        keys::ParseError::Duplicate { line, message } => {
            FormatError::new(file, Location::Line(line), message)
        }
        keys::ParseError::Malformed(e) => FormatError::new(
            file,
            Location::Line(e.line()),
            format!("malformed JSON: {e}"),
        ),
    })?;
    let Value::Object(steps) = value else {
        return Err(whole(
            "a task file is a JSON object keyed by step number".into(),
        ));
    };
    let mut numbered = Vec::with_capacity(steps.len());
    for (key, step) in &steps {
        let number: u64 = key
            .parse()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| whole(format!("key \"{key}\" is not a step number (1, 2, …)")))?;
        numbered.push((number, key, step));
    }
    numbered.sort_by_key(|&(n, _, _)| n);
    let bricks = numbered
        .into_iter()
        .map(|(_, key, step)| {
            read_step(step, options)
                .map_err(|m| FormatError::new(file, Location::Step(key.clone()), m))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Structure::new(options.plate, bricks))
}

fn read_step(step: &Value, options: &ReadOptions) -> Result<Brick, String> {
    let Value::Object(fields) = step else {
        return Err("a step is a JSON object".into());
    };
    let id_key = if fields.contains_key("brick_id") {
        "brick_id"
    } else {
        "id"
    };
    let id = uint(fields, id_key).map_err(|e| e.replace("\"id\"", "\"brick_id\" (or \"id\")"))?;
    let kind = u32::try_from(id)
        .ok()
        .and_then(BrickKind::from_authors_id)
        .ok_or_else(|| format!("unknown brick id {id}"))?;
    let ori_value = uint(fields, "ori")?;
    let ori = Orientation::from_ori(ori_value)
        .ok_or_else(|| format!("\"ori\" is {ori_value}; it must be 0 or 1"))?;
    let z_read = uint(fields, "z")?;
    let z_base = u64::from(options.z_base);
    if z_read < z_base {
        return Err(format!(
            "\"z\" is {z_read} but layers start at {z_base}{}",
            if z_base == 1 {
                " (a file with 0-based layers needs --z-base 0)"
            } else {
                ""
            }
        ));
    }
    let colour = match fields.get("color") {
        None => Colour::default(),
        Some(v) => read_colour(v)?,
    };
    let brick_seq = match fields.get("brick_seq") {
        None => None,
        Some(_) => Some(small("brick_seq", uint(fields, "brick_seq")?)?),
    };
    let press_side = match fields.get("press_side") {
        None => None,
        Some(_) => {
            let code = uint(fields, "press_side")?;
            Some(
                PressSide::from_code(code)
                    .ok_or_else(|| format!("\"press_side\" is {code}; it must be 1, 2, 3 or 4"))?,
            )
        }
    };
    let extra: Map<String, Value> = fields
        .iter()
        .filter(|(k, _)| !KNOWN_KEYS.contains(&k.as_str()))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    Ok(Brick {
        kind,
        colour,
        x: small("x", uint(fields, "x")?)?,
        y: small("y", uint(fields, "y")?)?,
        z: small("z", z_read - z_base + 1)?,
        ori,
        meta: StepMeta {
            brick_seq,
            press_side,
            extra,
        },
    })
}

/// The non-negative integer under `key`.
fn uint(fields: &Map<String, Value>, key: &str) -> Result<u64, String> {
    let value = fields
        .get(key)
        .ok_or_else(|| format!("missing key \"{key}\""))?;
    as_uint(value).ok_or_else(|| format!("\"{key}\" is {value}; it must be a non-negative integer"))
}

fn as_uint(value: &Value) -> Option<u64> {
    match value {
        Value::Number(n) => n.as_u64().or_else(|| {
            n.as_f64()
                .filter(|f| f.fract() == 0.0 && *f >= 0.0 && *f < 1e15)
                .map(|f| f as u64)
        }),
        _ => None,
    }
}

fn small(key: &str, value: u64) -> Result<u32, String> {
    u32::try_from(value)
        .ok()
        .filter(|&v| v < MAX_INDEX)
        .ok_or_else(|| format!("\"{key}\" is {value}, far beyond any plate"))
}

fn read_colour(value: &Value) -> Result<Colour, String> {
    if let Some(code) = as_uint(value) {
        return u32::try_from(code)
            .ok()
            .and_then(Colour::from_ldraw_code)
            .ok_or_else(|| format!("\"color\" {code} is not an LDraw code of the palette"));
    }
    let rgb = value
        .as_array()
        .filter(|a| a.len() == 3)
        .and_then(|a| {
            a.iter()
                .map(|c| as_uint(c).and_then(|c| u8::try_from(c).ok()))
                .collect::<Option<Vec<u8>>>()
        })
        .ok_or_else(|| {
            format!("\"color\" is {value}; it must be an LDraw code or [r, g, b] with 0–255 values")
        })?;
    Ok(Colour::nearest([rgb[0], rgb[1], rgb[2]]))
}

/// Writes a structure as task JSON (colour as the LDraw code), pretty-printed.
pub fn write(structure: &Structure, options: &WriteOptions) -> String {
    let steps: Map<String, Value> = structure
        .bricks
        .iter()
        .enumerate()
        .map(|(i, brick)| {
            (
                (i + 1).to_string(),
                Value::Object(step_object(brick, options)),
            )
        })
        .collect();
    let mut text = serde_json::to_string_pretty(&Value::Object(steps)).expect("JSON values print");
    text.push('\n');
    text
}

fn step_object(brick: &Brick, options: &WriteOptions) -> Map<String, Value> {
    let mut step = Map::new();
    step.insert("x".into(), brick.x.into());
    step.insert("y".into(), brick.y.into());
    step.insert("z".into(), (brick.z - 1 + options.z_base).into());
    step.insert("brick_id".into(), brick.kind.authors_id().into());
    step.insert("ori".into(), brick.ori.ori().into());
    step.insert("color".into(), brick.colour.ldraw_code().into());
    if let Some(seq) = brick.meta.brick_seq {
        step.insert("brick_seq".into(), seq.into());
    }
    if let Some(side) = brick.meta.press_side {
        step.insert("press_side".into(), side.code().into());
    }
    for (k, v) in &brick.meta.extra {
        step.insert(k.clone(), v.clone());
    }
    step
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_default(text: &str) -> Result<Structure, FormatError> {
        read(text, "t.json", &ReadOptions::default())
    }

    #[test]
    fn reads_steps_in_numeric_order_with_variants() {
        let text = r#"{
            "10": {"x": 1, "y": 2, "z": 2, "id": 11, "ori": 1, "color": [250, 10, 5]},
            "2": {"x": 0, "y": 0, "z": 1, "brick_id": 2, "ori": 0, "brick_seq": 3,
                  "press_side": 4, "robot_id": 1, "press_offset": 0}
        }"#;
        let s = read_default(text).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s.bricks[0].kind, BrickKind::B2x4);
        assert_eq!(s.bricks[0].meta.brick_seq, Some(3));
        assert_eq!(s.bricks[0].meta.press_side, Some(PressSide::PlusX));
        assert_eq!(s.bricks[0].meta.extra.len(), 2);
        assert_eq!(s.bricks[1].kind, BrickKind::B1x2);
        assert_eq!(s.bricks[1].colour, Colour::Red);
        assert_eq!(s.bricks[1].ori, Orientation::AlongX);
        let again = read_default(&write(&s, &WriteOptions::default())).unwrap();
        assert_eq!(again, s);
    }

    #[test]
    fn zero_based_layers_need_the_option() {
        let text = r#"{"1": {"x": 0, "y": 0, "z": 0, "brick_id": 9, "ori": 0}}"#;
        let err = read_default(text).unwrap_err();
        assert_eq!(err.location, Location::Step("1".into()));
        assert!(err.to_string().contains("--z-base 0"), "{err}");
        let opts = ReadOptions {
            z_base: 0,
            ..ReadOptions::default()
        };
        assert_eq!(read(text, "t.json", &opts).unwrap().bricks[0].z, 1);
    }

    #[test]
    fn bad_steps_name_the_step_and_the_problem() {
        let cases = [
            (
                r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 99, "ori": 0}}"#,
                "unknown brick id 99",
            ),
            (
                r#"{"1": {"x": -1, "y": 0, "z": 1, "brick_id": 9, "ori": 0}}"#,
                "\"x\" is -1",
            ),
            (
                r#"{"1": {"x": 1.5, "y": 0, "z": 1, "brick_id": 9, "ori": 0}}"#,
                "\"x\" is 1.5",
            ),
            (
                r#"{"1": {"x": 0, "z": 1, "brick_id": 9, "ori": 0}}"#,
                "missing key \"y\"",
            ),
            (
                r#"{"1": {"x": 0, "y": 0, "z": 1, "ori": 0}}"#,
                "missing key \"brick_id\" (or \"id\")",
            ),
            (
                r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 9, "ori": 2}}"#,
                "must be 0 or 1",
            ),
            (
                r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 9, "ori": 0, "color": 3}}"#,
                "not an LDraw code",
            ),
        ];
        for (text, expected) in cases {
            let err = read_default(text).unwrap_err();
            assert_eq!(err.location, Location::Step("1".into()), "{err}");
            assert!(err.to_string().contains(expected), "{err} lacks {expected}");
        }
        let err = read_default("{\"1\": {\"x\": 0,,}}").unwrap_err();
        assert!(
            err.to_string().starts_with("t.json:1: malformed JSON"),
            "{err}"
        );
        let err = read_default(r#"{"one": {}}"#).unwrap_err();
        assert!(err.to_string().contains("not a step number"), "{err}");
        assert!(read_default("[1, 2]").is_err());
    }

    #[test]
    fn keys_given_twice_are_refused_with_their_line() {
        let step = r#"{"x": 0, "y": 0, "z": 1, "brick_id": 9, "ori": 0}"#;
        let cases = [
            (
                format!("{{\"1\": {step},\n \"1\": {step}}}"),
                "t.json:2: step \"1\" is given twice",
            ),
            (
                format!("{{\"1\": {step},\n\n \"01\": {step}}}"),
                "t.json:3: step \"01\" is given twice (also as \"1\")",
            ),
            (
                "{\"1\": {\"x\": 0, \"y\": 0, \"z\": 1, \"brick_id\": 9, \"ori\": 0,\n \"x\": 3}}"
                    .to_owned(),
                "t.json:2: step \"1\": key \"x\" is given twice",
            ),
            (
                r#"{"7": {"x": 0, "y": 0, "z": 1, "brick_id": 9, "id": 2, "ori": 0}}"#.to_owned(),
                "t.json:1: step \"7\" has both \"brick_id\" and \"id\"; give one",
            ),
        ];
        for (text, expected) in cases {
            let err = read_default(&text).unwrap_err();
            assert_eq!(err.to_string(), expected, "{text}");
        }
        // Keys deeper than a step's are the step's own business, kept as they are.
        let nested =
            r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 9, "ori": 0, "note": {"a": 1}}}"#;
        assert!(read_default(nested).is_ok());
    }
}
