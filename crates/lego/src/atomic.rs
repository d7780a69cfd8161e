//! Atomic file writes: a temporary file in the destination's folder (made if missing), then a
//! rename, so a reader never sees a half-written file.

use std::io::{self, Write};
use std::path::Path;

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
}
