//! Drawing a plan in memory: every frame as RGB pixels, or the animated GIF's bytes,
//! exactly as `reach render` draws and encodes them (same scene, frames, palette, timing):
//! the stepwise animation (one frame per configuration) or the smooth one (frames sampled
//! in time from the plan's trajectory, `reach_render::smooth`).

use crate::interrupt::Cancel;
use reach_core::Trajectory;
use reach_core::{PlanFile, PlanTimingError};
use reach_render::gif_anim::{GifWriter, Timing};
use reach_render::smooth::{self, SmoothOptions, SmoothScene};
use reach_render::{frame, output, Frame, RenderError, Scene};

/// What a drawing returns when the caller cancelled it: nothing.
pub enum Drawn<T> {
    /// The finished drawing.
    Done(T),
    /// Cancelled before the last frame.
    Cancelled,
}

/// Which animation to draw.
#[derive(Clone, Copy, Debug)]
pub enum Style {
    /// One frame per configuration (`reach render`'s default).
    Stepwise,
    /// Frames sampled in time from the trajectory.
    Smooth(SmoothOptions),
}

/// Why a plan could not be drawn.
pub enum DrawError {
    /// The renderer refused (frame size or count, options, encoder).
    Render(RenderError),
    /// The plan has no trajectory (a step moves other than one part).
    Motion(PlanTimingError),
}

impl From<RenderError> for DrawError {
    fn from(e: RenderError) -> Self {
        DrawError::Render(e)
    }
}

/// The plan's timed trajectory under its robot's own physical model, as `reach` times it
/// ([`PlanFile::trajectory`]; plan files carry the scenario's motion model).
pub fn trajectory(plan: &PlanFile) -> Result<Trajectory, PlanTimingError> {
    plan.trajectory()
}

/// How one animation's frames are drawn: their number, size and GIF timing, and frame `i`
/// drawn into a buffer.
trait Frames {
    fn count(&self) -> usize;
    fn size(&self) -> (u32, u32);
    fn timing(&self) -> Timing;
    fn draw(&self, i: usize, buf: &mut Frame) -> Result<(), RenderError>;
}

impl Frames for Scene {
    fn count(&self) -> usize {
        self.frame_count()
    }
    fn size(&self) -> (u32, u32) {
        (self.settings.width, self.settings.height)
    }
    fn timing(&self) -> Timing {
        output::timing(self)
    }
    fn draw(&self, i: usize, buf: &mut Frame) -> Result<(), RenderError> {
        frame::render_frame_into(self, i, buf)
    }
}

impl Frames for SmoothScene<'_> {
    fn count(&self) -> usize {
        self.frame_count()
    }
    fn size(&self) -> (u32, u32) {
        (self.scene.settings.width, self.scene.settings.height)
    }
    fn timing(&self) -> Timing {
        SmoothScene::timing(self)
    }
    fn draw(&self, i: usize, buf: &mut Frame) -> Result<(), RenderError> {
        smooth::render_frame_into(self, i, buf)
    }
}

/// What a drawing does with the frames: told the count, size and timing first, then handed
/// each frame in order, then asked for the result.
pub trait Sink {
    /// The result.
    type Out;
    /// Before the first frame.
    fn start(&mut self, count: usize, size: (u32, u32), timing: Timing) -> Result<(), RenderError>;
    /// Each frame, in order.
    fn push(&mut self, frame: &Frame) -> Result<(), RenderError>;
    /// After the last frame.
    fn finish(self) -> Result<Self::Out, RenderError>;
}

/// Draws every frame of `frames` into `sink`; stops early when `cancel` is set.
fn run<S: Sink>(
    frames: &dyn Frames,
    mut sink: S,
    cancel: &Cancel,
) -> Result<Drawn<S::Out>, RenderError> {
    let total = frames.count();
    let max = reach_core::MAX_FRAMES;
    if total > max {
        return Err(RenderError::TooManyFrames { count: total, max });
    }
    let (w, h) = frames.size();
    sink.start(total, (w, h), frames.timing())?;
    let mut buf = Frame::blank(w, h)?;
    for i in 0..total {
        if cancel.is_set() {
            return Ok(Drawn::Cancelled);
        }
        frames.draw(i, &mut buf)?;
        sink.push(&buf)?;
    }
    Ok(Drawn::Done(sink.finish()?))
}

/// Draws the plan's animation of `style` into `sink`.
pub fn draw<S: Sink>(
    plan: &PlanFile,
    style: Style,
    sink: S,
    cancel: &Cancel,
) -> Result<Drawn<S::Out>, DrawError> {
    match style {
        Style::Stepwise => Ok(run(&Scene::from_plan(plan), sink, cancel)?),
        Style::Smooth(options) => {
            options.check()?;
            let traj = trajectory(plan).map_err(DrawError::Motion)?;
            let scene = SmoothScene::new(plan, &traj, options)?;
            Ok(run(&scene, sink, cancel)?)
        }
    }
}

/// Every frame's pixels, one after another (frame, row, column, RGB), and the frame size.
#[derive(Default)]
pub struct Pixels {
    rgb: Vec<u8>,
    size: (u32, u32),
}

impl Sink for Pixels {
    type Out = (Vec<u8>, u32, u32);
    fn start(&mut self, count: usize, size: (u32, u32), _: Timing) -> Result<(), RenderError> {
        self.size = size;
        self.rgb = Vec::with_capacity(count * size.0 as usize * size.1 as usize * 3);
        Ok(())
    }
    fn push(&mut self, frame: &Frame) -> Result<(), RenderError> {
        self.rgb.extend_from_slice(&frame.rgb);
        Ok(())
    }
    fn finish(self) -> Result<Self::Out, RenderError> {
        Ok((self.rgb, self.size.0, self.size.1))
    }
}

/// The animated GIF's bytes, as `reach render -o FILE.gif` writes them (both animations
/// go through the same `GifWriter` with the same timing there).
#[derive(Default)]
pub struct Gif(Option<GifWriter<Vec<u8>>>);

impl Sink for Gif {
    type Out = Vec<u8>;
    fn start(&mut self, _: usize, (w, h): (u32, u32), timing: Timing) -> Result<(), RenderError> {
        self.0 = Some(GifWriter::new(Vec::new(), w, h, timing)?);
        Ok(())
    }
    fn push(&mut self, frame: &Frame) -> Result<(), RenderError> {
        self.0.as_mut().expect("started").push(frame)
    }
    fn finish(self) -> Result<Self::Out, RenderError> {
        self.0.expect("started").finish()
    }
}

/// One frame of the stepwise animation (0 is the start configuration).
pub fn one_frame(plan: &PlanFile, index: usize) -> Result<Frame, RenderError> {
    let scene = Scene::from_plan(plan);
    let count = scene.frame_count();
    if index >= count {
        return Err(RenderError::NoSuchFrame { index, count });
    }
    frame::render_frame(&scene, index)
}
