//! Errors reading and writing files of the camera's world (recordings, and the twin's own files
//! beside them): every one names the file it concerns.

use std::path::{Path, PathBuf};

/// What went wrong reading or writing a file.
#[derive(Debug, thiserror::Error)]
pub enum RgbdError {
    /// A file or directory could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's reason, part of the message (not a separate cause, so it prints once).
        error: std::io::Error,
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

impl RgbdError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, error: std::io::Error) -> RgbdError {
        RgbdError::Io {
            path: path.to_path_buf(),
            error,
        }
    }

    /// A content error in `path`.
    pub fn malformed(path: &Path, message: impl Into<String>) -> RgbdError {
        RgbdError::Malformed {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
