//! Drawing a plan in memory: every frame as RGB pixels, or the animated GIF's bytes,
//! exactly as `reach render` draws and encodes them (same scene, frames, palette, timing).

use crate::interrupt::Cancel;
use reach_core::plan::PlanFile;
use reach_render::gif_anim::GifWriter;
use reach_render::{frame, output, Frame, RenderError, Scene};

/// What a drawing returns when the caller cancelled it: nothing.
pub enum Drawn<T> {
    /// The finished drawing.
    Done(T),
    /// Cancelled before the last frame.
    Cancelled,
}

/// Draws every frame of the plan in order, handing each to `each`; stops early when
/// `cancel` is set. Returns the frame size.
fn for_each_frame(
    scene: &Scene,
    cancel: &Cancel,
    mut each: impl FnMut(&Frame) -> Result<(), RenderError>,
) -> Result<Drawn<(u32, u32)>, RenderError> {
    let total = scene.frame_count();
    let max = reach_core::scenario::limits::MAX_FRAMES;
    if total > max {
        return Err(RenderError::TooManyFrames { count: total, max });
    }
    let mut buf = Frame::blank(scene.settings.width, scene.settings.height)?;
    for i in 0..total {
        if cancel.is_set() {
            return Ok(Drawn::Cancelled);
        }
        frame::render_frame_into(scene, i, &mut buf)?;
        each(&buf)?;
    }
    Ok(Drawn::Done((buf.width, buf.height)))
}

/// Every frame's pixels, one after another (frame, row, column, RGB), and the frame size.
pub fn frames(plan: &PlanFile, cancel: &Cancel) -> Result<Drawn<(Vec<u8>, u32, u32)>, RenderError> {
    let scene = Scene::from_plan(plan);
    let (w, h) = (
        scene.settings.width as usize,
        scene.settings.height as usize,
    );
    let mut rgb = Vec::with_capacity(scene.frame_count() * w * h * 3);
    Ok(
        match for_each_frame(&scene, cancel, |f| {
            rgb.extend_from_slice(&f.rgb);
            Ok(())
        })? {
            Drawn::Done((w, h)) => Drawn::Done((rgb, w, h)),
            Drawn::Cancelled => Drawn::Cancelled,
        },
    )
}

/// One frame's pixels (0 is the start configuration).
pub fn one_frame(plan: &PlanFile, index: usize) -> Result<Frame, RenderError> {
    let scene = Scene::from_plan(plan);
    let count = scene.frame_count();
    if index >= count {
        return Err(RenderError::NoSuchFrame { index, count });
    }
    frame::render_frame(&scene, index)
}

/// The animated GIF's bytes, as `reach render -o FILE.gif` writes them.
pub fn gif(plan: &PlanFile, cancel: &Cancel) -> Result<Drawn<Vec<u8>>, RenderError> {
    let scene = Scene::from_plan(plan);
    let (w, h) = (scene.settings.width, scene.settings.height);
    let mut writer = GifWriter::new(Vec::new(), w, h, output::timing(&scene))?;
    Ok(match for_each_frame(&scene, cancel, |f| writer.push(f))? {
        Drawn::Done(_) => Drawn::Done(writer.finish()?),
        Drawn::Cancelled => Drawn::Cancelled,
    })
}
