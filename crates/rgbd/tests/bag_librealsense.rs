//! Bags written by salfd play in librealsense, the RealSense SDK's own reader: pyrealsense2
//! (PyPI) plays a bag with colour from an offset sensor at another resolution, LZ4-compressed,
//! and delivers every frame's depth and colour byte for byte, with the depth scale, the
//! intrinsics and the extrinsics written. Skips with a message when pyrealsense2 is not
//! installed (`pip install pyrealsense2`; `.ci/run` installs it); `SALFD_PYTHON` names the
//! interpreter (default `python3`).

use std::path::Path;
use std::process::Command;

use glam::{DMat3, DVec3};
use rgbd::Intrinsics;
use rgbd::bag::{BagStreams, ColourSensor, Compression, Distortion, RealSenseWriter};

const PLAYBACK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/realsense/playback.py");

fn python() -> String {
    std::env::var("SALFD_PYTHON").unwrap_or_else(|_| "python3".into())
}

fn has_pyrealsense2() -> bool {
    Command::new(python())
        .args(["-c", "import pyrealsense2"])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn pixels(seed: usize, n: usize, f: impl Fn(usize) -> u8) -> Vec<u8> {
    (0..n)
        .map(|i| f(i.wrapping_mul(31).wrapping_add(seed)))
        .collect()
}

#[test]
fn librealsense_plays_a_written_bag_frame_for_frame() {
    if !has_pyrealsense2() {
        println!(
            "skipped: {} cannot import pyrealsense2 (pip install pyrealsense2), so librealsense's \
             playback of salfd's bags is not checked",
            python()
        );
        return;
    }
    let root = tempfile::tempdir().unwrap();
    let depth_k = Intrinsics::l515(320, 240);
    let colour_k = Intrinsics {
        cx: 318.5,
        ..Intrinsics::from_fov(640, 360, 69.0, 42.0)
    };
    let rotation = DMat3::from_rotation_z(0.0174) * DMat3::from_rotation_y(-0.003);
    let translation = DVec3::new(0.0146, 0.0002, -0.0003);
    let coefficients = [0.12, -0.3, 0.001, -0.0005, 0.1];
    let streams = BagStreams {
        depth: depth_k,
        colour: ColourSensor {
            intrinsics: colour_k,
            distortion: Distortion::BrownConrady(coefficients),
            rotation,
            translation,
        },
        fps: 30.0,
    };
    let bag = root.path().join("demo.bag");
    let frames: Vec<(Vec<u16>, Vec<u8>)> = (0..6)
        .map(|seed| {
            let depth = (0..320 * 240)
                .map(|i: usize| {
                    if i % 13 == seed {
                        0
                    } else {
                        2000 + ((i * 7 + seed) % 900) as u16
                    }
                })
                .collect();
            (depth, pixels(seed, 3 * 640 * 360, |v| (v % 251) as u8))
        })
        .collect();
    let mut writer = RealSenseWriter::create(&bag, streams, Compression::Lz4).unwrap();
    for (depth, colour) in &frames {
        writer.push(depth, colour).unwrap();
    }
    writer.finish().unwrap();

    let out = root.path().join("played");
    let run = Command::new(python())
        .args([Path::new(PLAYBACK), &bag, &out])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "librealsense could not play the bag:\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("streams.json")).unwrap()).unwrap();
    let framesets = report["framesets"].as_array().unwrap();
    assert_eq!(framesets.len(), frames.len(), "framesets: {framesets:?}");
    for (i, (depth, colour)) in frames.iter().enumerate() {
        let played_depth = std::fs::read(out.join(format!("{i:06}.depth"))).unwrap();
        let written: Vec<u8> = depth.iter().flat_map(|d| d.to_le_bytes()).collect();
        assert!(played_depth == written, "frame {i}: depth differs");
        let played_colour = std::fs::read(out.join(format!("{i:06}.colour"))).unwrap();
        assert!(&played_colour == colour, "frame {i}: colour differs");
    }
    let close = |a: &serde_json::Value, b: f64, what: &str| {
        let a = a.as_f64().unwrap();
        assert!(
            (a - b).abs() < 1e-4 * b.abs().max(1.0),
            "{what}: played {a}, written {b}"
        );
    };
    close(
        &report["depth_scale"],
        rgbd::camera::DEPTH_UNIT_M,
        "depth scale",
    );
    for (name, k) in [("depth", depth_k), ("colour", colour_k)] {
        let played = &report[name];
        assert_eq!(
            played["width"].as_u64(),
            Some(u64::from(k.width)),
            "{name} width"
        );
        assert_eq!(
            played["height"].as_u64(),
            Some(u64::from(k.height)),
            "{name} height"
        );
        close(&played["fx"], k.fx, "fx");
        close(&played["fy"], k.fy, "fy");
        close(&played["ppx"], k.cx, "ppx");
        close(&played["ppy"], k.cy, "ppy");
    }
    assert!(
        report["colour"]["model"]
            .as_str()
            .unwrap()
            .contains("brown_conrady")
    );
    for (c, &v) in coefficients.iter().enumerate() {
        close(&report["colour"]["coeffs"][c], v, "distortion coefficient");
    }
    // librealsense's rotation is column-major.
    let played: Vec<f64> = report["rotation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let columns = rotation.to_cols_array();
    for (a, b) in played.iter().zip(columns) {
        assert!((a - b).abs() < 1e-6, "rotation {played:?} vs {columns:?}");
    }
    for (axis, &t) in translation.to_array().iter().enumerate() {
        close(&report["translation"][axis], t, "translation");
    }
}
