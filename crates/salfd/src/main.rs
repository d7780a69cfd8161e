//! The `salfd` command line (subcommands arrive with the foundation issue).

fn main() {}
