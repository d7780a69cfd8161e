//! A damaged frame image is refused when the recording is opened, naming the file and what is
//! wrong with it, though its pixels are not decoded (a learner decodes few depth frames).

mod common;

use std::path::{Path, PathBuf};

use image::{GrayImage, ImageBuffer, Luma, RgbImage};
use rgbd::{ColourFormat, Recording};

/// A valid three-frame 64x48 recording in a fresh directory under `root`.
fn write_recording(root: &Path, format: ColourFormat) -> PathBuf {
    let dir = root.join("rec");
    common::write_recording(&dir, format, 3);
    dir
}

/// Opens a fresh recording after `damage` changed it; the error names `file` (relative to the
/// recording) and says `says`.
fn assert_refused(format: ColourFormat, file: &str, damage: impl Fn(&Path), says: &str) {
    let root = tempfile::tempdir().unwrap();
    let dir = write_recording(root.path(), format);
    damage(&dir.join(file));
    let said = match Recording::open(&dir) {
        Ok(_) => "opened".to_string(),
        Err(e) => e.to_string(),
    };
    assert!(said.contains(file), "{file}: {said}");
    assert!(said.contains(says), "{file}: {said}");
}

/// Cuts the file at `path` to half its length.
fn truncate(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    std::fs::write(path, &bytes[..bytes.len() / 2]).unwrap();
}

#[test]
fn a_written_recording_opens_with_png_or_jpeg_colour() {
    for format in [ColourFormat::Png, ColourFormat::Jpeg] {
        let root = tempfile::tempdir().unwrap();
        let dir = write_recording(root.path(), format);
        assert_eq!(Recording::open(&dir).unwrap().len(), 3);
    }
}

#[test]
fn a_damaged_depth_frame_is_refused_at_open() {
    let png = ColourFormat::Png;
    let depth = "depth/000001.png";
    let eight_bit = |p: &Path| GrayImage::new(64, 48).save(p).unwrap();
    assert_refused(
        png,
        depth,
        eight_bit,
        "depth must be a 16-bit greyscale PNG, this is L8",
    );
    let rgb = |p: &Path| RgbImage::new(64, 48).save(p).unwrap();
    assert_refused(png, depth, rgb, "this is Rgb8");
    assert_refused(png, depth, truncate, "is truncated");
    let small = |p: &Path| {
        ImageBuffer::<Luma<u16>, Vec<u16>>::new(32, 24)
            .save(p)
            .unwrap()
    };
    assert_refused(
        png,
        depth,
        small,
        "is 32x24 but camera_intrinsic.json says 64x48",
    );
    let not_an_image = |p: &Path| std::fs::write(p, "not a PNG").unwrap();
    assert_refused(png, depth, not_an_image, "neither a PNG nor a JPEG");
}

#[test]
fn a_damaged_colour_frame_is_refused_at_open() {
    let colour = "color/000002.png";
    let sixteen_bit = |p: &Path| {
        ImageBuffer::<Luma<u16>, Vec<u16>>::new(64, 48)
            .save(p)
            .unwrap()
    };
    assert_refused(
        ColourFormat::Png,
        colour,
        sixteen_bit,
        "colour must be 8-bit RGB or RGBA, this is L16",
    );
    assert_refused(ColourFormat::Png, colour, truncate, "is truncated");
    assert_refused(
        ColourFormat::Jpeg,
        "color/000002.jpg",
        truncate,
        "is truncated",
    );
}
