//! Errors of the twin: every one names the file it concerns.

use std::path::{Path, PathBuf};

/// What went wrong reading or writing twin files.
#[derive(Debug, thiserror::Error)]
pub enum TwinError {
    /// A file or directory could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file was read but its content is wrong.
    #[error("{}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl TwinError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> TwinError {
        TwinError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A content error in `path`.
    pub fn malformed(path: &Path, message: impl Into<String>) -> TwinError {
        TwinError::Malformed {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
