//! The learning report: one self-contained HTML page (images embedded as PNG `data:` URIs) with
//! the keyframes and their scores, every step's ranked candidates with their confidences and
//! verification scores, the twin's render beside the observation, and the final plan rendered.
//! Steps no candidate passed δ_s for are marked unsure.

mod png;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::DVec3;
use lego::Structure;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use rgbd::{Camera, RgbdFrame};
use twin::{GBuffer, RenderOptions, Renderer, Scene};

use crate::error::LearnError;
use crate::learned::{Learned, Skip};

pub use png::{base64, data_uri};

/// The page's file name inside the report directory.
pub const PAGE: &str = "index.html";

/// Escapes text for HTML.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The plan seen from the front-left, noise-free, `width` x `height` pixels.
pub fn plan_render(structure: &Structure, width: u32, height: u32) -> image::RgbImage {
    let (min, max) = match structure.extent() {
        Some((x0, y0, x1, y1)) => (
            DVec3::new(f64::from(x0) * STUD_PITCH, f64::from(y0) * STUD_PITCH, 0.0),
            DVec3::new(
                f64::from(x1) * STUD_PITCH,
                f64::from(y1) * STUD_PITCH,
                f64::from(structure.top_layer()) * BRICK_HEIGHT,
            ),
        ),
        None => (DVec3::new(0.15, 0.15, 0.0), DVec3::new(0.23, 0.23, 0.01)),
    };
    let camera = Camera::oblique(min, max, width, height);
    let (mut g, mut frame) = (GBuffer::default(), RgbdFrame::default());
    Renderer::new().render_clean(
        &Scene::of_structure(structure),
        &camera,
        &mut g,
        &mut frame,
        RenderOptions::default(),
    );
    frame.colour_image()
}

/// The page's HTML.
pub fn html(learned: &Learned) -> String {
    let mut h = String::new();
    let method = learned.method.name();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>salfd learn report ({method})</title><style>\
         body{{font-family:sans-serif;margin:1.5em;background:#fafafa;color:#222}}\
         h1{{font-size:1.4em}} figure{{display:inline-block;margin:4px;text-align:center;font-size:0.8em}}\
         img{{border:1px solid #999;image-rendering:pixelated}} .step{{background:#fff;border:1px solid #ccc;\
         margin:0.6em 0;padding:0.6em}} .unsure{{border:3px solid #d33;background:#fff0f0}}\
         table{{border-collapse:collapse;font-size:0.85em}} td,th{{border:1px solid #ccc;padding:2px 6px}}\
         .chosen{{background:#dfd}} .skipped{{color:#999}}</style></head><body>\n\
         <h1>salfd learn: {n} bricks, method {method}</h1>\n\
         <p id=\"summary\">{frames} frames, {k} keyframes, {n} steps learned, {u} unsure, {f} not learned.</p>\n",
        n = learned.structure.len(),
        frames = learned.frames,
        k = learned.keyframes.len(),
        u = learned.steps.iter().filter(|s| s.unsure).count(),
        f = learned.unlearned.len(),
    );
    if !learned.unlearned.is_empty() {
        h += "<ul id=\"unlearned\">";
        for reason in &learned.unlearned {
            let _ = write!(h, "<li>not learned: {}</li>", escape(reason));
        }
        h += "</ul>\n";
    }
    h += "<h2>Keyframes</h2>\n<section id=\"keyframes\">\n";
    for (i, k) in learned.keyframes.iter().enumerate() {
        let _ = writeln!(
            h,
            "<figure class=\"keyframe\"><img src=\"{}\" width=\"160\" alt=\"keyframe {i}\">\
             <figcaption>#{i} frame {} (still {}–{})<br>score {:.3}</figcaption></figure>",
            data_uri(&k.thumbnail.to_image()),
            k.frame,
            k.stretch.start,
            k.stretch.end - 1,
            k.confidence
        );
    }
    h += "</section>\n<h2>Steps</h2>\n<section id=\"steps\">\n";
    for (i, step) in learned.steps.iter().enumerate() {
        let class = if step.unsure { "step unsure" } else { "step" };
        let _ = write!(
            h,
            "<div class=\"{class}\" id=\"step-{n}\"><h3>step {n}: {}{}</h3>\
             <p>keyframes #{} → #{}{}</p>",
            escape(&step.brick.to_string()),
            if step.unsure {
                " — UNSURE (no candidate above δ_s)"
            } else {
                ""
            },
            step.keyframes.0,
            step.keyframes.1,
            step.score
                .map_or(String::new(), |s| format!("; verification score {s:.3}")),
            n = i + 1,
        );
        if let Some((observed, twin)) = &step.views {
            let _ = write!(
                h,
                "<figure><img class=\"observed\" src=\"{}\" width=\"240\" alt=\"observation\">\
                 <figcaption>observed</figcaption></figure>\
                 <figure><img class=\"twin\" src=\"{}\" width=\"240\" alt=\"twin render\">\
                 <figcaption>twin</figcaption></figure>",
                data_uri(&observed.to_image()),
                data_uri(&twin.to_image())
            );
        }
        if !step.candidates.is_empty() {
            h += "<table class=\"candidates\"><tr><th>rank</th><th>candidate</th>\
                  <th>confidence</th><th>fit</th><th>verification</th><th>note</th></tr>";
            for (r, c) in step.candidates.iter().enumerate() {
                let chosen = c.brick == step.brick && c.skipped.is_none();
                let class = if chosen {
                    "chosen"
                } else if c.skipped.is_some() {
                    "skipped"
                } else {
                    ""
                };
                let _ = write!(
                    h,
                    "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{:.4}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    r + 1,
                    escape(&c.brick.to_string()),
                    c.confidence,
                    c.fit.map_or("–".into(), |f| format!("{f:.2}")),
                    c.score.map_or("–".into(), |s| format!("{s:.3}")),
                    c.skipped
                        .map_or(if chosen { "taken" } else { "" }, Skip::reason)
                );
            }
            h += "</table>";
        }
        h += "</div>\n";
    }
    let _ = write!(
        h,
        "</section>\n<h2>Plan</h2>\n<section id=\"plan\"><img id=\"plan-render\" src=\"{}\" \
         alt=\"the learned plan\"></section>\n</body></html>\n",
        data_uri(&plan_render(&learned.structure, 480, 360))
    );
    h
}

/// Writes the report into `dir` (created if needed, the page written atomically); returns the
/// page's path.
pub fn write(learned: &Learned, dir: &Path) -> Result<PathBuf, LearnError> {
    let fail = |path: &Path, e: std::io::Error| LearnError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let page = dir.join(PAGE);
    let tmp = dir.join(format!(".{PAGE}.tmp"));
    std::fs::write(&tmp, html(learned)).map_err(|e| fail(&tmp, e))?;
    std::fs::rename(&tmp, &page).map_err(|e| fail(&page, e))?;
    Ok(page)
}
