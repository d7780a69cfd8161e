//! Properties of every plan format: a random structure survives a write and read as far as the
//! format holds it, and no reader panics on random bytes or on damaged plan text — each gives an
//! error or a structure that itself survives a round trip.

use lego::formats::{self, Format, ReadOptions, WriteOptions};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, PressSide, StepMeta, Structure};
use proptest::prelude::*;
use serde_json::{Map, Value};

fn brick() -> impl Strategy<Value = Brick> {
    let extra = proptest::collection::vec(
        (
            prop::sample::select(vec!["robot_id", "sup_robot_id", "press_offset", "note"]),
            prop_oneof![
                any::<i32>().prop_map(Value::from),
                "[a-z ]{0,8}".prop_map(Value::from),
                Just(Value::Null),
            ],
        ),
        0..3,
    );
    (
        prop::sample::select(BrickKind::ALL.to_vec()),
        prop::sample::select(Colour::ALL.to_vec()),
        (0u32..80, 0u32..80, 1u32..40),
        prop_oneof![Just(Orientation::AlongX), Just(Orientation::AlongY)],
        proptest::option::of(0u32..50),
        proptest::option::of(prop::sample::select(PressSide::ALL.to_vec())),
        extra,
    )
        .prop_map(
            |(kind, colour, (x, y, z), ori, brick_seq, press_side, extra)| Brick {
                meta: StepMeta {
                    brick_seq,
                    press_side,
                    extra: extra
                        .into_iter()
                        .map(|(k, v)| (k.to_owned(), v))
                        .collect::<Map<_, _>>(),
                },
                ..Brick::new(kind, colour, x, y, z, ori)
            },
        )
}

fn structure() -> impl Strategy<Value = Structure> {
    proptest::collection::vec(brick(), 0..40).prop_map(|b| Structure::new(Plate::STANDARD, b))
}

fn format() -> impl Strategy<Value = Format> {
    prop::sample::select(Format::ALL.to_vec())
}

/// A damage to plan text: delete, insert or replace a character at a position (as a fraction).
#[derive(Clone, Debug)]
enum Damage {
    Delete(f64),
    Insert(f64, char),
    Replace(f64, char),
}

fn damage() -> impl Strategy<Value = Damage> {
    let at = 0.0..1.0f64;
    let glyph = prop_oneof![
        prop::sample::select(" \n,.-x()0123456789{}[]:\"e".chars().collect::<Vec<_>>()),
        any::<char>(),
    ];
    prop_oneof![
        at.clone().prop_map(Damage::Delete),
        (at.clone(), glyph.clone()).prop_map(|(a, c)| Damage::Insert(a, c)),
        (at, glyph).prop_map(|(a, c)| Damage::Replace(a, c)),
    ]
}

fn apply(text: &str, damage: &Damage) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    let index = |at: f64, len: usize| ((at * len as f64) as usize).min(len.saturating_sub(1));
    match *damage {
        Damage::Delete(at) if !chars.is_empty() => {
            chars.remove(index(at, chars.len()));
        }
        Damage::Insert(at, c) => chars.insert(index(at, chars.len() + 1), c),
        Damage::Replace(at, c) if !chars.is_empty() => {
            let i = index(at, chars.len());
            chars[i] = c;
        }
        _ => {}
    }
    chars.into_iter().collect()
}

/// Reads `text` as `format`; when that gives a structure, it must survive a round trip itself.
fn read_is_sound(text: &str, format: Format) -> Result<(), TestCaseError> {
    let options = ReadOptions::default();
    if let Ok(read) = formats::read_str(text, format, "input", &options) {
        prop_assert!(read.bricks.iter().all(|b| b.z >= 1));
        let again = formats::write_string(&read, format, &WriteOptions::default());
        let reread = formats::read_str(&again, format, "again", &options);
        prop_assert_eq!(reread.as_ref(), Ok(&format.kept(&read)));
    }
    Ok(())
}

proptest! {
    #[test]
    fn every_format_gives_back_what_it_holds(s in structure(), format in format()) {
        let text = formats::write_string(&s, format, &WriteOptions::default());
        let read = formats::read_str(&text, format, "round trip", &ReadOptions::default());
        prop_assert_eq!(read, Ok(format.kept(&s)));
    }

    #[test]
    fn zero_based_task_json_round_trips(s in structure()) {
        let write = WriteOptions { z_base: 0, ..WriteOptions::default() };
        let read = ReadOptions { z_base: 0, ..ReadOptions::default() };
        let text = formats::write_string(&s, Format::TaskJson, &write);
        prop_assert_eq!(formats::read_str(&text, Format::TaskJson, "t", &read), Ok(s));
    }

    #[test]
    fn random_bytes_give_an_error_or_a_sound_structure(
        bytes in proptest::collection::vec(any::<u8>(), 0..400),
    ) {
        let text = String::from_utf8_lossy(&bytes);
        for format in Format::ALL {
            read_is_sound(&text, format)?;
        }
    }

    #[test]
    fn damaged_plans_give_an_error_or_a_sound_structure(
        s in structure(),
        written_as in format(),
        damages in proptest::collection::vec(damage(), 1..4),
    ) {
        let mut text = formats::write_string(&s, written_as, &WriteOptions::default());
        for d in &damages {
            text = apply(&text, d);
        }
        for format in Format::ALL {
            read_is_sound(&text, format)?;
        }
    }
}
