//! The check of commands that act on a plan only when it can be built: its verdict
//! ([`lego::validate`]) in words when it cannot.

use anyhow::{Context, Result};
use lego::Structure;

/// Why `structure` cannot be built as written or does not stand in every state, one line each
/// prefixed by `name` (the verdict's findings, its first fall and its summary); `None` when it
/// can be built and stands. A stability analysis that could not run is an error.
pub fn objections(structure: &Structure, name: &str) -> Result<Option<Vec<String>>> {
    let verdict = lego::validate(structure);
    verdict
        .stability()
        .map_err(Clone::clone)
        .with_context(|| format!("{name}: cannot analyse the plan's stability"))?;
    if verdict.is_ok() {
        return Ok(None);
    }
    let lines = verdict
        .to_string()
        .lines()
        .map(|line| format!("{name}: {line}"))
        .collect();
    Ok(Some(lines))
}
