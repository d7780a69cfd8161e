//! A world on disk: reading and checking its TOML, and printing it with every key's meaning.

use std::path::Path;

use rgbd::RgbdError;
use toml::Value;

use super::World;
use super::sections::{BrickLook, CameraPlacement, Capture, Lights, People, PlateLook, TableLook};

/// A key's name and documentation.
type Field = (&'static str, &'static str);

/// Each section's key in the TOML, its documentation and its fields' documentation.
const SECTIONS: [(&str, &str, &[Field]); 7] = [
    ("plate", "The baseplate.", PlateLook::FIELDS),
    ("table", "The table under the plate.", TableLook::FIELDS),
    (
        "light",
        "The room's lights (absent: the twin's nominal light).",
        Lights::FIELDS,
    ),
    (
        "camera",
        "Where the camera stands (absent: where the calibration puts it).",
        CameraPlacement::FIELDS,
    ),
    ("bricks", "The bricks' plastic.", BrickLook::FIELDS),
    ("people", "The person building.", People::FIELDS),
    (
        "capture",
        "What the camera's optics and image pipeline do to colour.",
        Capture::FIELDS,
    ),
];

impl World {
    /// Reads a world's TOML; missing keys keep the `default` world's values, unknown keys are
    /// errors naming the file.
    pub fn read(path: &Path) -> Result<World, RgbdError> {
        let text = std::fs::read_to_string(path).map_err(|e| RgbdError::io(path, e))?;
        let mut world: World =
            toml::from_str(&text).map_err(|e| RgbdError::malformed(path, e.to_string()))?;
        if world.name == World::default().name {
            world.name = path
                .file_stem()
                .map_or_else(|| "file".into(), |s| s.to_string_lossy().into_owned());
        }
        world
            .validate()
            .map_err(|message| RgbdError::malformed(path, message))?;
        Ok(world)
    }

    /// Checks that every range is finite and ordered and every value in its bounds.
    pub fn validate(&self) -> Result<(), String> {
        let value = Value::try_from(self).map_err(|e| e.to_string())?;
        let table = value.as_table().ok_or("a world is a table")?;
        for (section, v) in table {
            let Some(fields) = v.as_table() else { continue };
            for (key, v) in fields {
                check_value(&format!("{section}.{key}"), v)?;
            }
        }
        let lists = [
            ("plate.colours", self.plate.colours.is_empty()),
            ("table.colours", self.table.colours.is_empty()),
            ("table.textures", self.table.textures.is_empty()),
            ("people.sides", self.people.sides.is_empty()),
        ];
        if let Some((key, _)) = lists.iter().find(|(_, empty)| *empty) {
            return Err(format!("`{key}` must list at least one value"));
        }
        if let Some(light) = &self.light
            && (light.count[0] < 1 || light.count[1] > 3)
        {
            return Err("`light.count` must lie within 1 to 3".into());
        }
        let quality = self.capture.jpeg_quality;
        if quality[0] < 1 || quality[1] > 100 {
            return Err("`capture.jpeg_quality` must lie within 1 to 100".into());
        }
        if let Some(camera) = &self.camera
            && camera.distance_m[0] < 0.1
        {
            return Err("`camera.distance_m` must be at least 0.1 m".into());
        }
        Ok(())
    }

    /// The world as TOML with each key's documentation as comments above it.
    pub fn documented_toml(&self) -> String {
        let value = Value::try_from(self).expect("a world serialises");
        let table = value.as_table().expect("a world is a table");
        let mut out = format!(
            "# salfd world `{}`: the ranges each demonstration's set-up is drawn from.\n\
             # Ranges are [low, high], drawn uniformly; lists are drawn from with equal chances.\n\
             # Every key is optional; missing keys keep the `default` world's values.\n\n\
             # The world's name, as reports show it.\nname = {}\n\
             # Drawn for evaluation only: training refuses it.\nevaluation_only = {}\n",
            self.name, table["name"], table["evaluation_only"]
        );
        for (section, doc, fields) in SECTIONS {
            out.push_str(&format!("\n# {doc}\n"));
            let Some(values) = table.get(section).and_then(Value::as_table) else {
                out.push_str(&format!("# [{section}] is absent in this world.\n"));
                continue;
            };
            out.push_str(&format!("[{section}]\n"));
            for (name, doc) in fields {
                for line in doc.lines() {
                    out.push_str(&format!("#{line}\n"));
                }
                out.push_str(&format!("{name} = {}\n", values[*name]));
            }
        }
        out
    }
}

/// Checks one key's value: numbers finite and at least 0 unless the key allows a sign,
/// probabilities at most 1, ranges ordered.
fn check_value(key: &str, v: &Value) -> Result<(), String> {
    let signed = ["distortion", "roll", "white_balance", "azimuth"]
        .iter()
        .any(|k| key.contains(k));
    let number = |x: &Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
    let check = |x: f64| {
        if !x.is_finite() || (!signed && x < 0.0) {
            return Err(format!(
                "`{key}` must hold finite numbers{}, got {v}",
                if signed { "" } else { " ≥ 0" }
            ));
        }
        if key.ends_with("probability") && x > 1.0 {
            return Err(format!("`{key}` is a probability, got {x}"));
        }
        Ok(())
    };
    match v {
        Value::Array(items) if items.iter().all(|x| number(x).is_some()) => {
            let xs: Vec<f64> = items.iter().filter_map(number).collect();
            xs.iter().try_for_each(|&x| check(x))?;
            if xs.len() == 2 && xs[0] > xs[1] {
                return Err(format!("`{key}` is a range [low, high], got {v}"));
            }
            Ok(())
        }
        _ => number(v).map_or(Ok(()), check),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WORLD_NAMES;

    #[test]
    fn every_named_world_prints_every_key_and_reads_back() {
        for name in WORLD_NAMES {
            let world = World::named(name).unwrap();
            world.validate().unwrap();
            let text = world.documented_toml();
            let back: World = toml::from_str(&text).unwrap();
            assert_eq!(back, world, "{name}");
        }
        let text = World::named("randomized").unwrap().documented_toml();
        let keys = text
            .lines()
            .filter(|l| !l.starts_with('#') && l.contains(" = "));
        let documented: usize = SECTIONS.iter().map(|(_, _, f)| f.len()).sum();
        assert_eq!(keys.count(), documented + 2);
    }

    #[test]
    fn bad_worlds_are_reported_with_the_file_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("w.toml");
        let cases = [
            ("[camera]\ndistance_m = [0.8, 0.4]\n", "camera.distance_m"),
            ("[people]\nglove_probability = 2.0\n", "glove_probability"),
            ("[plate]\ncolours = [\"green\"]\n", "#RRGGBB"),
            ("[table]\nshine = 3\n", "shine"),
            ("[light]\ncount = [0, 2]\n", "light.count"),
        ];
        for (text, expected) in cases {
            std::fs::write(&path, text).unwrap();
            let err = World::read(&path).unwrap_err().to_string();
            assert!(
                err.contains("w.toml") && err.contains(expected),
                "{text}: {err}"
            );
        }
        std::fs::write(&path, "[plate]\ncolours = [\"#237841\"]\n").unwrap();
        let world = World::read(&path).unwrap();
        assert_eq!(world.name, "w");
        assert_eq!(world.plate.colours[0].to_string(), "#237841");
    }
}
