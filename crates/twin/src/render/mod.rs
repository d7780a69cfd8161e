//! The renderer: one exact ray per pixel through the camera's pinhole, shaded colour and metric
//! depth in one pass.
//!
//! Speed comes from binning: every brick and shape is projected once into screen tiles
//! (`tiles`), so a pixel tests only the few things whose screen bounds cover it; the baseplate
//! (with its 2,304 studs) and the table are intersected analytically per pixel; shadow rays test
//! only the occluders binned into the light-space cell their receiver projects to
//! (`shadow`). Tiles are shaded in parallel with rayon.

mod gbuffer;
mod ground;
mod items;
mod shadow;
mod tiles;
mod trace;

pub use gbuffer::{GBuffer, Sample};

use gbuffer::encode_clean;

use glam::{Mat3, Vec3};
use rayon::prelude::*;

use crate::geometry::Ray;
use crate::scene::Scene;
use ground::{GroundHit, GroundKey, ground_hit};
use items::Items;
use rgbd::camera::Camera;
use rgbd::frame::RgbdFrame;
use shadow::ShadowGrid;
use tiles::TileBins;
use trace::Tracer;

/// How a frame is rendered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Shade rows of tiles on rayon's thread pool (`false`: the calling thread only, for callers
    /// that render many frames in parallel themselves).
    pub parallel: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { parallel: true }
    }
}

/// Renders `scene` as seen by `camera` into a new buffer.
pub fn render(scene: &Scene, camera: &Camera) -> GBuffer {
    let mut out = GBuffer::new(camera.intrinsics.width, camera.intrinsics.height);
    Renderer::default().render_into(scene, camera, &mut out, RenderOptions::default());
    out
}

/// A renderer that keeps what does not change between frames of a fixed camera (the ground's
/// hits: the baseplate with its studs and the table). Reuse one per camera stream; one per
/// thread when rendering in parallel.
#[derive(Clone, Debug, Default)]
pub struct Renderer {
    ground_key: Option<GroundKey>,
    ground: Vec<GroundHit>,
}

impl Renderer {
    /// A renderer with nothing cached.
    pub fn new() -> Renderer {
        Renderer::default()
    }

    /// Renders `scene` as seen by `camera` into `out`, resizing it to the camera's image size.
    pub fn render_into(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        out: &mut GBuffer,
        options: RenderOptions,
    ) {
        self.render_bands(scene, camera, out, None, options);
    }

    /// Renders into `out` and writes the noise-free RGB-D frame into `frame` in the same pass
    /// (faster than [`GBuffer::write_clean`] afterwards: each band is encoded while in cache).
    pub fn render_clean(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        out: &mut GBuffer,
        frame: &mut RgbdFrame,
        options: RenderOptions,
    ) {
        self.render_bands(scene, camera, out, Some(frame), options);
    }

    fn render_bands(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        out: &mut GBuffer,
        frame: Option<&mut RgbdFrame>,
        options: RenderOptions,
    ) {
        let k = camera.intrinsics;
        out.resize(k.width, k.height);
        let view = View::of(camera);
        self.update_ground(scene, camera, &view, options);
        let items = Items::of(scene);
        let bins = TileBins::build(&view, &items);
        let shadows = scene
            .lighting
            .shadows
            .then(|| ShadowGrid::build(&items, scene.lighting.sun_direction));
        let tracer = Tracer {
            scene,
            items: &items,
            shadows: shadows.as_ref(),
        };
        let width = k.width as usize;
        let band = width * bins.tile as usize;
        let ground = &self.ground;
        let shade_band = |row: usize, samples: &mut [Sample]| {
            let y0 = row * bins.tile as usize;
            for tx in 0..bins.tiles_x {
                let list = bins.list(tx, row as u32);
                let x0 = (tx * bins.tile) as usize;
                let x1 = (x0 + bins.tile as usize).min(width);
                for (dy, line) in samples.chunks_mut(width).enumerate() {
                    let v = (y0 + dy) as f32;
                    let base = (y0 + dy) * width;
                    for (x, sample) in (x0..x1).zip(&mut line[x0..x1]) {
                        let dir = view.direction(x as f32, v);
                        *sample = tracer.sample(view.origin, dir, list, &ground[base + x]);
                    }
                }
            }
        };
        let samples = &mut out.samples;
        match (frame, options.parallel) {
            (None, true) => samples
                .par_chunks_mut(band)
                .enumerate()
                .for_each(|(row, s)| shade_band(row, s)),
            (None, false) => samples
                .chunks_mut(band)
                .enumerate()
                .for_each(|(row, s)| shade_band(row, s)),
            (Some(frame), parallel) => {
                frame.resize(k.width, k.height);
                let both = |(row, (s, (c, d))): (usize, Band<'_>)| {
                    shade_band(row, s);
                    encode_clean(s, c, d);
                };
                if parallel {
                    samples
                        .par_chunks_mut(band)
                        .zip(
                            frame
                                .colour
                                .par_chunks_mut(3 * band)
                                .zip(frame.depth.par_chunks_mut(band)),
                        )
                        .enumerate()
                        .for_each(both);
                } else {
                    samples
                        .chunks_mut(band)
                        .zip(
                            frame
                                .colour
                                .chunks_mut(3 * band)
                                .zip(frame.depth.chunks_mut(band)),
                        )
                        .enumerate()
                        .for_each(both);
                }
            }
        }
    }

    fn update_ground(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        view: &View,
        options: RenderOptions,
    ) {
        let key = GroundKey::of(scene, camera);
        if self.ground_key == Some(key) {
            return;
        }
        let (w, h) = (
            camera.intrinsics.width as usize,
            camera.intrinsics.height as usize,
        );
        self.ground.resize(w * h, GroundHit::MISS);
        let row = |(y, line): (usize, &mut [GroundHit])| {
            for (x, g) in line.iter_mut().enumerate() {
                let ray = Ray::new(view.origin, view.direction(x as f32, y as f32));
                *g = ground_hit(scene, &ray);
            }
        };
        if options.parallel {
            self.ground.par_chunks_mut(w).enumerate().for_each(row);
        } else {
            self.ground.chunks_mut(w).enumerate().for_each(row);
        }
        self.ground_key = Some(key);
    }
}

/// One band of tile rows: its samples, colour bytes and depth counts.
type Band<'a> = (&'a mut [Sample], (&'a mut [u8], &'a mut [u16]));

/// The camera in single precision: pixel `(u, v)` looks along `d00 + u · du + v · dv`.
#[derive(Clone, Copy, Debug)]
struct View {
    origin: Vec3,
    to_camera: Mat3,
    d00: Vec3,
    du: Vec3,
    dv: Vec3,
    fx: f32,
    fy: f32,
    cx: f32,
    cy: f32,
    width: u32,
    height: u32,
}

impl View {
    fn of(camera: &Camera) -> View {
        let k = camera.intrinsics;
        let r = camera.pose.rotation.as_mat3();
        View {
            origin: camera.pose.translation.as_vec3(),
            to_camera: r.transpose(),
            d00: r * Vec3::new((-k.cx / k.fx) as f32, (-k.cy / k.fy) as f32, 1.0),
            du: r.x_axis / k.fx as f32,
            dv: r.y_axis / k.fy as f32,
            fx: k.fx as f32,
            fy: k.fy as f32,
            cx: k.cx as f32,
            cy: k.cy as f32,
            width: k.width,
            height: k.height,
        }
    }

    #[inline]
    fn direction(&self, u: f32, v: f32) -> Vec3 {
        self.d00 + self.du * u + self.dv * v
    }

    /// Pixel coordinates and depth of a plate-frame point.
    fn project(&self, p: Vec3) -> (f32, f32, f32) {
        let c = self.to_camera * (p - self.origin);
        (
            self.fx * c.x / c.z + self.cx,
            self.fy * c.y / c.z + self.cy,
            c.z,
        )
    }
}

/// What a single ray from `origin` along `dir` hits first, testing every item (no binning):
/// for picking and for tests.
pub fn cast(
    scene: &Scene,
    origin: Vec3,
    dir: Vec3,
) -> Option<(crate::geometry::Hit, crate::scene::Surface)> {
    let items = Items::of(scene);
    let tracer = Tracer {
        scene,
        items: &items,
        shadows: None,
    };
    let all: Vec<u32> = (0..items.list.len() as u32).collect();
    tracer.nearest(&Ray::new(origin, dir), &all)
}
