//! The project's example plans (`examples/*.json`), built into the library so that every command
//! finds them wherever it runs: the paper's eight prompts and three stacks, as task JSON.

use std::path::Path;

use crate::Structure;
use crate::formats::{Format, ReadOptions, read_str};

/// One example plan: its name (the file stem) and its task JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Example {
    /// The name, as `examples/NAME.json` is called.
    pub name: &'static str,
    /// The task JSON.
    pub text: &'static str,
}

macro_rules! examples {
    ($($name:literal),* $(,)?) => {
        [$(Example {
            name: $name,
            text: include_str!(concat!("../../../examples/", $name, ".json")),
        }),*]
    };
}

/// Every example, in name order.
pub const ALL: [Example; 11] = examples![
    "ai",
    "bridge",
    "chair",
    "human",
    "pyramid",
    "ri",
    "spiral",
    "stack_1x6_yellow",
    "stack_1x8_red",
    "stack_2x6_red",
    "temple",
];

/// The example called `name`, if there is one.
pub fn find(name: &str) -> Option<Example> {
    ALL.into_iter().find(|example| example.name == name)
}

/// The example a command's path argument names: the one called `path` when no such file or
/// folder exists (a file of that name is the user's and wins).
pub fn named(path: &Path) -> Option<Example> {
    if path.exists() {
        return None;
    }
    path.to_str().and_then(find)
}

impl Example {
    /// The file name it has in `examples/`.
    pub fn file_name(&self) -> String {
        format!("{}.json", self.name)
    }

    /// The plan.
    pub fn structure(&self) -> Structure {
        read_str(
            self.text,
            Format::TaskJson,
            &format!("examples/{} (built in)", self.file_name()),
            &ReadOptions::default(),
        )
        .expect("the built-in examples are valid task JSON (tests/examples.rs)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_of_the_examples_folder_is_built_in_as_it_is() {
        let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
        let mut names: Vec<String> = std::fs::read_dir(folder)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter_map(|n| n.strip_suffix(".json").map(str::to_owned))
            .collect();
        names.sort();
        let built_in: Vec<&str> = ALL.iter().map(|e| e.name).collect();
        assert_eq!(names, built_in);
        for example in ALL {
            assert!(!example.structure().bricks.is_empty(), "{}", example.name);
            assert_eq!(find(example.name), Some(example));
        }
        assert_eq!(find("nothing"), None);
        assert_eq!(named(Path::new("temple")), find("temple"));
        assert_eq!(named(Path::new(folder)), None);
    }
}
