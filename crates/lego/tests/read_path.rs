//! Reading plan files: every format refuses a plan with no bricks, and a file too large to be a
//! plan is refused without being read to its end.

use std::path::Path;

use lego::formats::{self, Format, ReadOptions};

#[test]
fn every_format_refuses_a_plan_with_no_bricks() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("empty.json", "{}"),
        ("empty.ldr", ""),
        ("comments.ldr", "0 just a comment\n"),
        ("empty.mpd", "0 FILE main.ldr\n0 NOFILE\n"),
        ("empty.txt", ""),
        ("blank.txt", "\n  \n"),
    ];
    for (name, text) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let err = formats::read_path(&path, &ReadOptions::default()).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("{}: the plan has no bricks", path.display()),
            "{name}"
        );
    }
}

#[cfg(unix)]
#[test]
fn a_file_that_never_ends_is_refused_at_the_size_limit() {
    let options = ReadOptions {
        format: Some(Format::TaskJson),
        ..ReadOptions::default()
    };
    let err = formats::read_path(Path::new("/dev/zero"), &options).unwrap_err();
    assert_eq!(
        err.to_string(),
        "/dev/zero: larger than 64 MiB; a plan of 100,000 bricks takes about 10 MiB"
    );
}
