//! Atomic file writes: a temporary file in the destination's folder (made if missing), then a
//! rename, so a reader never sees a half-written file; and folders of outputs staged beside
//! their destination until all are written ([`StagedDir`]).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically, replacing any existing file and making its folder if
/// it is missing (`salfd learn --demo -o out/plan.json` on a fresh clone).
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file path"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::create_dir_all(dir)?;
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A folder of outputs written first into a hidden folder beside their destination, then moved
/// into it together ([`StagedDir::commit`]); dropped before that, it removes what was written,
/// so that a command that fails half-way leaves its destination as it was.
pub struct StagedDir {
    staging: PathBuf,
    destination: PathBuf,
}

impl StagedDir {
    /// Makes the hidden folder beside `destination` (its parent made if missing).
    pub fn beside(destination: &Path) -> io::Result<StagedDir> {
        let parent = match destination.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = destination
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        std::fs::create_dir_all(&staging)?;
        Ok(StagedDir {
            staging,
            destination: destination.to_path_buf(),
        })
    }

    /// Where to write the outputs for now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Moves every file written into the destination folder (made if missing), replacing files
    /// of the same names there.
    pub fn commit(self) -> io::Result<()> {
        std::fs::create_dir_all(&self.destination)?;
        for entry in std::fs::read_dir(&self.staging)? {
            let entry = entry?;
            std::fs::rename(entry.path(), self.destination.join(entry.file_name()))?;
        }
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.staging);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_folder_is_made_and_no_temporary_file_is_left() {
        let root = std::env::temp_dir().join(format!("lego-atomic-{}", std::process::id()));
        let path = root.join("out").join("plan.json");
        write(&path, b"{}").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"{}");
        let names: Vec<_> = std::fs::read_dir(root.join("out")).unwrap().collect();
        assert_eq!(names.len(), 1);
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn staged_outputs_appear_together_or_not_at_all() {
        let root = std::env::temp_dir().join(format!("lego-staged-{}", std::process::id()));
        let destination = root.join("frames");
        let staged = StagedDir::beside(&destination).unwrap();
        std::fs::write(staged.path().join("a.png"), b"a").unwrap();
        std::fs::write(staged.path().join("b.png"), b"b").unwrap();
        assert!(!destination.exists());
        staged.commit().unwrap();
        assert_eq!(std::fs::read(destination.join("b.png")).unwrap(), b"b");
        let dropped = StagedDir::beside(&root.join("other")).unwrap();
        std::fs::write(dropped.path().join("a.png"), b"a").unwrap();
        drop(dropped);
        let names: Vec<_> = std::fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("frames")]);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
