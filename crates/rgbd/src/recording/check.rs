//! Cheap checks of a frame image without decoding its pixels: its header (size and colour type)
//! and its last bytes (a PNG ends with the IEND chunk, a JPEG with the EOI marker FF D9), so that
//! a damaged frame is reported even when a reader never decodes it (the learner decodes depth for
//! keyframes only).

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;

use image::{ColorType, ImageDecoder, ImageFormat, ImageReader};

use crate::camera::Intrinsics;
use crate::error::RgbdError;

/// What a frame image holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FrameKind {
    /// 8-bit colour: RGB or RGBA (the alpha is dropped).
    Colour,
    /// 16-bit greyscale depth counts.
    Depth,
}

impl FrameKind {
    /// Refuses a colour type this kind of frame cannot be.
    pub(super) fn check_colour_type(self, path: &Path, colour: ColorType) -> Result<(), RgbdError> {
        let (accepted, wanted) = match self {
            FrameKind::Colour => (
                matches!(colour, ColorType::Rgb8 | ColorType::Rgba8),
                "colour must be 8-bit RGB or RGBA",
            ),
            FrameKind::Depth => (
                colour == ColorType::L16,
                "depth must be a 16-bit greyscale PNG",
            ),
        };
        if accepted {
            return Ok(());
        }
        Err(RgbdError::malformed(
            path,
            format!("{wanted}, this is {colour:?}"),
        ))
    }
}

/// Refuses an image of another size than the calibration's.
pub(super) fn check_size(path: &Path, size: (u32, u32), k: &Intrinsics) -> Result<(), RgbdError> {
    if size == (k.width, k.height) {
        return Ok(());
    }
    Err(RgbdError::malformed(
        path,
        format!(
            "is {}x{} but camera_intrinsic.json says {}x{}",
            size.0, size.1, k.width, k.height
        ),
    ))
}

/// Checks the frame image at `path` from its header and its end: a PNG or JPEG, complete, of
/// `kind`'s colour type and of the calibration's size.
pub(super) fn check_frame(path: &Path, kind: FrameKind, k: &Intrinsics) -> Result<(), RgbdError> {
    let io = |e| RgbdError::io(path, e);
    let mut file = File::open(path).map_err(io)?;
    let format = sniff(&mut file)
        .map_err(io)?
        .ok_or_else(|| RgbdError::malformed(path, "is neither a PNG nor a JPEG image"))?;
    check_complete(path, &mut file, format)?;
    file.rewind().map_err(io)?;
    let decoder = ImageReader::with_format(BufReader::new(file), format)
        .into_decoder()
        .map_err(|e| RgbdError::malformed(path, e.to_string()))?;
    kind.check_colour_type(path, decoder.color_type())?;
    check_size(path, decoder.dimensions(), k)
}

/// The signature a PNG begins with.
const PNG_START: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
/// The start-of-image marker a JPEG begins with, and the first byte of the next marker.
const JPEG_START: [u8; 3] = [0xFF, 0xD8, 0xFF];
/// The trailer a complete PNG ends with: the empty IEND chunk and its CRC.
const PNG_END: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];
/// JPEG's end-of-image marker. It cannot occur inside the compressed data (a 0xFF byte there is
/// followed by 0x00 or a restart marker), so finding it near the end means the image is whole;
/// some cameras pad after it.
const JPEG_END: [u8; 2] = [0xFF, 0xD9];
/// How far from the end of a JPEG its end marker may lie.
const JPEG_TAIL: u64 = 64;

/// The format `file` is by its first bytes: PNG, JPEG or neither.
fn sniff(file: &mut File) -> std::io::Result<Option<ImageFormat>> {
    let mut head = Vec::with_capacity(PNG_START.len());
    file.by_ref()
        .take(PNG_START.len() as u64)
        .read_to_end(&mut head)?;
    Ok(if head.starts_with(&PNG_START) {
        Some(ImageFormat::Png)
    } else if head.starts_with(&JPEG_START) {
        Some(ImageFormat::Jpeg)
    } else {
        None
    })
}

/// Refuses a PNG or JPEG that stops before its end (a truncated copy or an unfinished write).
fn check_complete(path: &Path, file: &mut File, format: ImageFormat) -> Result<(), RgbdError> {
    let (tail_len, whole) = match format {
        ImageFormat::Png => (PNG_END.len() as u64, "the IEND chunk"),
        _ => (JPEG_TAIL, "the end-of-image marker FF D9"),
    };
    let io = |e| RgbdError::io(path, e);
    let len = file.seek(SeekFrom::End(0)).map_err(io)?;
    file.seek(SeekFrom::Start(len.saturating_sub(tail_len)))
        .map_err(io)?;
    let mut tail = Vec::new();
    file.read_to_end(&mut tail).map_err(io)?;
    let complete = match format {
        ImageFormat::Png => tail == PNG_END,
        _ => tail.windows(2).any(|w| w == JPEG_END),
    };
    if complete {
        return Ok(());
    }
    Err(RgbdError::malformed(
        path,
        format!("is truncated: the file ends ({len} bytes) before {whole}"),
    ))
}
