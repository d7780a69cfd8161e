//! `--world NAME|FILE`: a named world or a world's TOML.

use std::path::Path;

use anyhow::{Context, Result, bail};
use twin::World;
use twin::world::WORLD_NAMES;

/// The world `arg` names: `default`, `randomized`, `heldout`, or a TOML file.
pub fn read_world(arg: &str) -> Result<World> {
    if let Some(world) = World::named(arg) {
        return Ok(world);
    }
    let path = Path::new(arg);
    if !path.exists() {
        bail!(
            "{arg}: no such world file, and no named world is called that (the named worlds: {})",
            WORLD_NAMES.join(", ")
        );
    }
    World::read(path).context("cannot read the world")
}
