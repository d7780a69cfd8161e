//! Output paths checked before the work starts, so that a command that cannot write its outputs
//! says so at once and leaves nothing behind, and folders of outputs staged beside their
//! destination until all are written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Checks that files can be written into the folder `dir`, or into the folder that would hold it
/// where it does not exist yet (it is made when written). Creates nothing that stays.
pub fn writable_dir(dir: &Path, what: &str) -> Result<()> {
    let existing = dir
        .ancestors()
        .map(|a| {
            if a.as_os_str().is_empty() {
                Path::new(".")
            } else {
                a
            }
        })
        .find(|a| a.exists())
        .unwrap_or(Path::new("."));
    if !existing.is_dir() {
        bail!(
            "cannot write the {what} into {}: {} is not a folder",
            dir.display(),
            existing.display()
        );
    }
    // A probe file of this process's own, removed at once; the system's error names no path.
    let probe = existing.join(format!(".salfd-probe-{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .with_context(|| {
            format!(
                "cannot write the {what} into {}: {} does not take new files",
                dir.display(),
                existing.display()
            )
        })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Checks that the file `path` can be written: [`writable_dir`] of the folder it goes in.
pub fn writable_parent(path: &Path, what: &str) -> Result<()> {
    writable_dir(path.parent().unwrap_or(Path::new("")), what)
}

/// A folder of outputs written first into a hidden folder beside their destination, then moved
/// into it together ([`Staged::commit`]); dropped before that, it removes what was written.
pub struct Staged {
    staging: PathBuf,
    destination: PathBuf,
}

impl Staged {
    /// Makes the hidden folder beside `destination` (its parent made if missing).
    pub fn beside(destination: &Path) -> Result<Staged> {
        let parent = match destination.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = destination
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        std::fs::create_dir_all(&staging)
            .with_context(|| format!("cannot write into {}", parent.display()))?;
        Ok(Staged {
            staging,
            destination: destination.to_path_buf(),
        })
    }

    /// Where to write the outputs for now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Moves every file written into the destination folder (made if missing).
    pub fn commit(self) -> Result<()> {
        let destination = &self.destination;
        let cannot = || format!("cannot write into {}", destination.display());
        std::fs::create_dir_all(destination).with_context(cannot)?;
        for entry in std::fs::read_dir(&self.staging).with_context(cannot)? {
            let entry = entry.with_context(cannot)?;
            std::fs::rename(entry.path(), destination.join(entry.file_name())).with_context(
                || {
                    format!(
                        "cannot write {}",
                        destination.join(entry.file_name()).display()
                    )
                },
            )?;
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.staging);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_to_be_made_is_checked_where_it_would_go() {
        let root = tempfile::tempdir().unwrap();
        writable_dir(&root.path().join("a/b"), "frames").unwrap();
        assert!(!root.path().join("a").exists(), "nothing is made");
        let file = root.path().join("file");
        std::fs::write(&file, b"").unwrap();
        let error = writable_dir(&file.join("frames"), "frames").unwrap_err();
        assert!(error.to_string().contains("is not a folder"), "{error}");
    }

    #[test]
    fn staged_outputs_appear_together_or_not_at_all() {
        let root = tempfile::tempdir().unwrap();
        let destination = root.path().join("frames");
        let staged = Staged::beside(&destination).unwrap();
        std::fs::write(staged.path().join("a.png"), b"a").unwrap();
        std::fs::write(staged.path().join("b.png"), b"b").unwrap();
        assert!(!destination.exists());
        staged.commit().unwrap();
        assert_eq!(std::fs::read(destination.join("b.png")).unwrap(), b"b");
        let dropped = Staged::beside(&root.path().join("other")).unwrap();
        std::fs::write(dropped.path().join("a.png"), b"a").unwrap();
        drop(dropped);
        let names: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("frames")]);
    }
}
