//! The learning report renders in a real browser: headless Chromium (Debian's `chromium`)
//! screenshots a page that is not blank and its DOM holds the keyframes, the steps and the plan.
//! Skips with a message when Chromium is not installed.

use std::path::Path;
use std::process::Command;

use learn::{LearnOptions, Learner};
use learn::{Method, report};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::RecordingInfo;
use twin::{DemoOptions, Demonstration};

const CHROMIUM: &str = "/usr/bin/chromium";

fn chromium(args: &[&str], profile: &Path) -> std::process::Output {
    Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .expect("chromium runs")
}

#[test]
fn the_report_renders_in_headless_chromium() {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: {CHROMIUM} is not installed (apt-get install -y chromium)");
        return;
    }
    let plan = Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
            Brick::new(
                BrickKind::B1x4,
                Colour::Blue,
                23,
                21,
                1,
                Orientation::AlongY,
            ),
        ],
    );
    let demo = Demonstration::new(
        &plan,
        DemoOptions {
            seed: 11,
            ..DemoOptions::new(plan.plate)
        },
    );
    let info = RecordingInfo::new(*demo.calibration(), 10.0, demo.len(), plan.plate);
    let mut learner = Learner::baseline(&info, LearnOptions::new(Method::Baseline)).unwrap();
    for frame in demo.frames() {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    let learned = learner.finish().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let page = report::write(&learned, dir.path()).unwrap();
    let url = format!("file://{}", page.display());

    let profile = tempfile::tempdir().unwrap();
    let dom = chromium(&["--dump-dom", &url], profile.path());
    let dom = String::from_utf8_lossy(&dom.stdout);
    for needle in [
        "id=\"keyframes\"",
        "class=\"keyframe\"",
        "id=\"step-1\"",
        "id=\"step-2\"",
        "id=\"plan-render\"",
        "data:image/png;base64,",
    ] {
        assert!(dom.contains(needle), "the DOM lacks {needle}");
    }
    assert_eq!(
        dom.matches("class=\"keyframe\"").count(),
        learned.keyframes.len()
    );

    let shot = dir.path().join("shot.png");
    let profile = tempfile::tempdir().unwrap();
    let out = chromium(
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1200,1600",
            &url,
        ],
        profile.path(),
    );
    assert!(
        shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let image = image::open(&shot).unwrap().into_rgb8();
    let mut distinct = std::collections::HashSet::new();
    let mut dark = 0usize;
    for p in image.pixels() {
        distinct.insert(p.0);
        dark += usize::from(p.0.iter().map(|&c| u32::from(c)).sum::<u32>() < 300);
    }
    assert!(
        distinct.len() > 200,
        "a blank page: {} colours",
        distinct.len()
    );
    assert!(dark > 1000, "no images or text drawn: {dark} dark pixels");
}
