//! The error every plan reader gives: which file, where in it, and what is wrong.

use std::fmt;

/// Where in a plan file a problem was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// The file as a whole (it could not be opened, or is not of the expected shape).
    File,
    /// A step of a task JSON file, by its key.
    Step(String),
    /// A line of a text file, 1-based.
    Line(usize),
}

/// A plan that could not be read or written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct FormatError {
    /// The file (or `<input>` for text not read from a file).
    pub file: String,
    /// Where in the file.
    pub location: Location,
    /// What is wrong.
    pub message: String,
}

impl FormatError {
    /// An error at `location` of `file`.
    pub fn new(file: &str, location: Location, message: impl Into<String>) -> Self {
        FormatError {
            file: file.to_owned(),
            location,
            message: message.into(),
        }
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Location::File => write!(f, "{}: {}", self.file, self.message),
            Location::Step(key) => write!(f, "{}: step \"{}\": {}", self.file, key, self.message),
            Location::Line(line) => write!(f, "{}:{}: {}", self.file, line, self.message),
        }
    }
}
