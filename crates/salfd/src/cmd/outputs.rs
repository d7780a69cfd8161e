//! Output paths checked before the work starts, so that a command that cannot write its outputs
//! says so at once and leaves nothing behind.

use std::path::Path;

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
}
