//! No damage to a recording's metadata or frames makes opening it panic: every file of a valid
//! recording, its bytes deleted, inserted or replaced at random, or every numeric field of its
//! JSON set to a random value, gives a recording or an error that names the damaged file.

mod common;

use std::path::Path;

use proptest::prelude::*;
use rgbd::{ColourFormat, Recording};
use serde_json::Value;

/// The files of a recording a damage may hit, relative to its directory.
const FILES: [&str; 4] = [
    "recording.json",
    "camera_intrinsic.json",
    "color/000001.png",
    "depth/000001.png",
];

/// A damage to a file's bytes: delete, insert or replace one at a position (as a fraction).
#[derive(Clone, Debug)]
enum Damage {
    Delete(f64),
    Insert(f64, u8),
    Replace(f64, u8),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        (0.0..1.0).prop_map(Damage::Delete),
        (0.0..1.0, any::<u8>()).prop_map(|(at, b)| Damage::Insert(at, b)),
        (0.0..1.0, any::<u8>()).prop_map(|(at, b)| Damage::Replace(at, b)),
    ]
}

fn apply(bytes: &mut Vec<u8>, damage: &Damage) {
    let at = |f: f64, len: usize| ((f * len as f64) as usize).min(len.saturating_sub(1));
    match *damage {
        Damage::Delete(f) if !bytes.is_empty() => {
            bytes.remove(at(f, bytes.len()));
        }
        Damage::Insert(f, b) => {
            let i = at(f, bytes.len() + 1);
            bytes.insert(i, b);
        }
        Damage::Replace(f, b) if !bytes.is_empty() => {
            let i = at(f, bytes.len());
            bytes[i] = b;
        }
        _ => {}
    }
}

/// Every numeric leaf of `doc`, as a JSON pointer.
fn numeric_pointers(doc: &Value, at: String, out: &mut Vec<String>) {
    match doc {
        Value::Number(_) => out.push(at),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                numeric_pointers(item, format!("{at}/{i}"), out);
            }
        }
        Value::Object(fields) => {
            for (key, value) in fields {
                numeric_pointers(value, format!("{at}/{key}"), out);
            }
        }
        _ => {}
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn damaged_bytes_never_panic(file in prop::sample::select(FILES.to_vec()),
                                 damages in proptest::collection::vec(damage(), 1..6)) {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("rec");
        common::write_recording(&dir, ColourFormat::Png, 2);
        let path = dir.join(file);
        let mut bytes = std::fs::read(&path).unwrap();
        for d in &damages {
            apply(&mut bytes, d);
        }
        std::fs::write(&path, &bytes).unwrap();
        if let Err(error) = Recording::open(&dir) {
            let said = error.to_string();
            let name = Path::new(file).file_name().unwrap().to_str().unwrap();
            prop_assert!(said.contains(name), "{file}: {said}");
        }
    }

    #[test]
    fn any_number_in_the_metadata_never_panics(
        file in prop::sample::select(vec!["recording.json", "camera_intrinsic.json"]),
        pick in any::<prop::sample::Index>(),
        value in prop_oneof![any::<f64>(), -1e6..1e6f64, Just(0.0), Just(-1.0)],
    ) {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("rec");
        common::write_recording(&dir, ColourFormat::Png, 2);
        let path = dir.join(file);
        let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let mut pointers = Vec::new();
        numeric_pointers(&doc, String::new(), &mut pointers);
        let pointer = pick.get(&pointers).clone();
        *doc.pointer_mut(&pointer).unwrap() = serde_json::json!(value);
        std::fs::write(&path, serde_json::to_string(&doc).unwrap()).unwrap();
        if let Err(error) = Recording::open(&dir) {
            prop_assert!(error.to_string().contains(file), "{pointer} = {value}: {error}");
        }
    }
}
