//! What the twin expects the calibrated camera to see: the plan rendered clean (nominal light,
//! no sensor noise, the plate as the recording shows it: [`Surroundings`]) through the
//! recording's calibration, whole or only the part of the image
//! that sees one window, and that part as a [`PlateView`]. Verification renders each candidate
//! this way, and training renders its positives and negatives the same way.

use lego::Structure;
use rgbd::{Camera, RgbdFrame};
use twin::{GBuffer, RenderOptions, Renderer};

use super::surroundings::Surroundings;
use super::view::{Crop, PlateView, window};
use super::{PATCH_STUDS, PIXELS_PER_STUD};

/// Renders `structure` in `surroundings` as the twin sees it: the calibrated camera, nominal
/// light, no noise.
pub fn render_twin(
    structure: &Structure,
    calibration: &Camera,
    surroundings: &Surroundings,
    renderer: &mut Renderer,
) -> RgbdFrame {
    let mut frame = RgbdFrame::default();
    renderer.render_clean(
        &surroundings.scene(structure),
        calibration,
        &mut GBuffer::default(),
        &mut frame,
        RenderOptions { parallel: false },
    );
    frame
}

/// The twin's patch of `structure` in `surroundings` at `origin` through `calibration`: only the
/// part of the image that sees the window is rendered.
pub fn twin_patch(
    structure: &Structure,
    calibration: &Camera,
    surroundings: &Surroundings,
    origin: [u32; 2],
    renderer: &mut Renderer,
) -> PlateView {
    let (frame, crop) = twin_crop(structure, calibration, surroundings, origin, renderer);
    PlateView::of_crop(
        &frame,
        crop,
        calibration,
        origin,
        PATCH_STUDS,
        PIXELS_PER_STUD,
    )
}

/// The twin's clean render of `structure` in `surroundings`, of the part of `calibration`'s
/// image that sees the window at `origin` ([`window`]), and where that part lies in the image.
pub fn twin_crop(
    structure: &Structure,
    calibration: &Camera,
    surroundings: &Surroundings,
    origin: [u32; 2],
    renderer: &mut Renderer,
) -> (RgbdFrame, Crop) {
    let [u0, v0, u1, v1] = window(calibration, origin, PATCH_STUDS);
    let crop = Camera {
        intrinsics: calibration
            .intrinsics
            .cropped(u0, v0, (u1 - u0).max(1), (v1 - v0).max(1)),
        pose: calibration.pose,
    };
    (
        render_twin(structure, &crop, surroundings, renderer),
        Crop { offset: [u0, v0] },
    )
}
