//! `salfd render PLAN -o FILE.png|FILE.jpg`: a picture of a structure for people — an oblique,
//! supersampled view without sensor noise — or the recording camera's clean view.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use glam::DVec3;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use rgbd::{Camera, RgbdFrame};
use twin::render::Renderer;
use twin::{GBuffer, RenderOptions, Scene};

use super::plan_args::PlanArgs;
use super::wxh::{WxhError, parse_wxh};

/// Which camera draws the picture.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum View {
    /// From the front-left at 40° elevation, framing the structure.
    Oblique,
    /// The recording camera's default set-up (about 0.5 m above, tilted), without noise.
    Overhead,
}

/// What the picture shows.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Show {
    /// The shaded colour.
    Colour,
    /// The depth, near yellow to far blue, over the range the view spans.
    Depth,
}

/// Arguments of `salfd render`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// The picture to write: PNG (.png) or JPEG (.jpg, .jpeg), by its extension.
    #[arg(short, long)]
    output: PathBuf,
    /// Which camera draws the picture.
    #[arg(long, value_enum, default_value_t = View::Oblique)]
    camera: View,
    /// Image size, WxH.
    #[arg(long, default_value = "1024x768", value_parser = parse_size)]
    size: (u32, u32),
    /// Draw only the first N steps.
    #[arg(long)]
    steps: Option<usize>,
    /// What the picture shows.
    #[arg(long, value_enum, default_value_t = Show::Colour)]
    show: Show,
    /// Colour each brick by its stability score (green relaxed, yellow, red at capacity), like
    /// the StableLego figures.
    #[arg(long)]
    stability: bool,
    /// Samples per pixel along each axis (antialiasing; colour only).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=8))]
    supersample: u32,
}

/// Parses an image size such as `640x480`.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    parse_wxh(text, 8..=8192).map_err(|e| match e {
        WxhError::Malformed => format!("'{text}' is not an image size such as 640x480"),
        WxhError::OutOfRange => format!("image size {text} must be 8 to 8192 pixels each way"),
    })
}

/// Runs `salfd render`.
pub fn run(args: Args) -> Result<ExitCode> {
    let picture = picture_format(&args.output)?;
    let structure = args.plan.read()?;
    let structure = match args.steps {
        Some(n) => structure.prefix(n),
        None => structure,
    };
    let (w, h) = args.size;
    let s = match args.show {
        Show::Colour => args.supersample,
        Show::Depth => 1,
    };
    let camera = match args.camera {
        View::Oblique => {
            let (x0, y0, x1, y1) =
                structure
                    .extent()
                    .unwrap_or((0, 0, structure.plate.width, structure.plate.depth));
            let min = DVec3::new(f64::from(x0) * STUD_PITCH, f64::from(y0) * STUD_PITCH, 0.0);
            let top = f64::from(structure.top_layer()) * BRICK_HEIGHT;
            let max = DVec3::new(f64::from(x1) * STUD_PITCH, f64::from(y1) * STUD_PITCH, top);
            Camera::oblique(min, max, w * s, h * s)
        }
        View::Overhead => Camera::overhead(structure.plate, w * s, h * s),
    };
    let mut scene = Scene::of_structure(&structure);
    if args.stability {
        let analysis = lego::stability::analyse(&structure)
            .context("cannot analyse the structure's stability")?;
        for (brick, stability) in scene.bricks.iter_mut().zip(&analysis.bricks) {
            brick.set_colour(lego::stability::score_colour(stability.score));
        }
        println!(
            "stability: {} (peak utilisation {:.3})",
            if analysis.stands() { "stands" } else { "falls" },
            analysis.peak_utilisation
        );
    }
    let (mut g, mut frame) = (GBuffer::default(), RgbdFrame::default());
    Renderer::new().render_clean(
        &scene,
        &camera,
        &mut g,
        &mut frame,
        RenderOptions::default(),
    );
    let image = match args.show {
        Show::Colour => g.downsampled(s),
        Show::Depth => {
            let depths = g
                .samples
                .iter()
                .map(|p| f64::from(p.depth))
                .filter(|&d| d > 0.0);
            let (near, far) = depths.fold((f64::MAX, 0.0f64), |(lo, hi), d| (lo.min(d), hi.max(d)));
            frame.depth_preview(near, far)
        }
    };
    lego::atomic::write(&args.output, &encoded(&image, picture)?)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "wrote {} ({w}x{h}, {} bricks)",
        args.output.display(),
        structure.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// The picture format the output's extension names: PNG or JPEG.
fn picture_format(path: &Path) -> Result<image::ImageFormat> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("png") => Ok(image::ImageFormat::Png),
        Some("jpg" | "jpeg") => Ok(image::ImageFormat::Jpeg),
        _ => bail!(
            "{}: a picture is written as PNG (.png) or JPEG (.jpg, .jpeg); give one of those extensions",
            path.display()
        ),
    }
}

/// `image` encoded in `format`.
fn encoded(image: &image::RgbImage, format: image::ImageFormat) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut bytes), format)?;
    Ok(bytes)
}
