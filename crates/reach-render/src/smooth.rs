//! The smooth animation: frames sampled in time from a plan's trajectory
//! ([`reach_core::Trajectory`]), so booms retract, swivel and extend and the body
//! glides, instead of one frame per action.
//!
//! Frame `j` shows the robot at `t = j * speed / fps` seconds of motion, and the last frame
//! the end of the plan exactly (`t = total_s`), held for the scene's `hold_last_ms`. Every
//! frame is the stepwise animation's picture ([`crate::draw::draw_pose`]): same world,
//! palette, grid, body path and title, with the subgoals still ahead as ghosts (a subgoal
//! clears when the action that reaches it ends).

use crate::gif_anim::Timing;
use crate::output::{self, Rendered, Targets};
use crate::pose::Pose;
use crate::{draw, Frame, RenderError, Scene};
use plotters::prelude::*;
use reach_core::Config;
use reach_core::PlanFile;
use reach_core::Trajectory;
use reach_core::MAX_FRAMES;

/// Default frame rate (frames per second of animation).
pub const DEFAULT_FPS: u32 = 15;
/// Default playback speed: seconds of motion per second of animation. The paper's
/// cluttered climb (about 1,470 s of motion under the default model) plays in about 30 s.
pub const DEFAULT_SPEED: f64 = 50.0;
/// Highest frame rate: GIF delays are whole hundredths of a second, and viewers replace
/// delays under 2 by 10.
pub const MAX_FPS: u32 = 50;
/// Highest playback speed accepted.
pub const MAX_SPEED: f64 = 1e6;

/// How the smooth animation samples time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothOptions {
    /// Frames per second of animation (1..=[`MAX_FPS`]).
    pub fps: u32,
    /// Seconds of motion per second of animation (above 0, at most [`MAX_SPEED`]).
    pub speed: f64,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        Self {
            fps: DEFAULT_FPS,
            speed: DEFAULT_SPEED,
        }
    }
}

impl SmoothOptions {
    /// Checks the ranges.
    pub fn check(&self) -> Result<(), RenderError> {
        if !(1..=MAX_FPS).contains(&self.fps) {
            return Err(RenderError::SmoothOption {
                option: "fps",
                value: self.fps.to_string(),
                rule: "the frame rate must be 1 to 50 frames per second (GIF delays are whole \
                       hundredths of a second, at least 2)",
            });
        }
        // `!(x > 0)` also refuses NaN.
        if !(self.speed > 0.0 && self.speed <= MAX_SPEED) {
            return Err(RenderError::SmoothOption {
                option: "speed",
                value: self.speed.to_string(),
                rule: "the speed (seconds of motion per second of animation) must be above 0 \
                       and at most 1000000",
            });
        }
        Ok(())
    }

    /// Seconds of motion between consecutive frames: `speed / fps`.
    pub fn frame_step_s(&self) -> f64 {
        self.speed / f64::from(self.fps)
    }

    /// The GIF delay of a frame, in hundredths of a second: `100 / fps`, rounded (GIF
    /// stores no finer delay, so 15 fps plays at 100/7 = 14.3 frames a second; 10, 20, 25
    /// and 50 fps are exact).
    pub fn delay_centis(&self) -> u32 {
        let f = self.fps.max(1);
        ((200 + f) / (2 * f)).max(2)
    }

    /// The GIF timing: every frame [`Self::delay_centis`], the last held `hold_last_ms`.
    pub fn timing(&self, hold_last_ms: u32) -> Timing {
        Timing {
            frame_ms: 10 * self.delay_centis(),
            hold_last_ms,
        }
    }

    /// The times (s of motion) of the frames of a `total_s`-second plan: `0, step, 2 step,
    /// ...` while below `total_s`, then `total_s` itself; so `ceil(total_s / step) + 1`
    /// frames. Refuses more than [`MAX_FRAMES`], naming the least speed that fits.
    pub fn frame_times(&self, total_s: f64) -> Result<Vec<f64>, RenderError> {
        self.check()?;
        let step = self.frame_step_s();
        let intervals = (total_s.max(0.0) / step).ceil();
        if intervals + 1.0 > MAX_FRAMES as f64 {
            let least = total_s * f64::from(self.fps) / (MAX_FRAMES - 1) as f64;
            return Err(RenderError::SmoothTooLong {
                frames: (intervals + 1.0).min(u64::MAX as f64) as u64,
                max: MAX_FRAMES,
                total_s,
                speed: self.speed,
                fps: self.fps,
                min_speed: (least * 10.0).ceil() / 10.0,
            });
        }
        let n = intervals as usize;
        let mut times: Vec<f64> = (0..n).map(|j| j as f64 * step).collect();
        times.push(total_s.max(0.0));
        Ok(times)
    }
}

/// A plan and its trajectory prepared for the smooth animation.
#[derive(Clone, Debug)]
pub struct SmoothScene<'a> {
    /// The stepwise scene: world, path, subgoals, settings, and which subgoals each
    /// configuration has reached.
    pub scene: Scene,
    /// The plan's trajectory.
    pub trajectory: &'a Trajectory,
    /// How time is sampled.
    pub options: SmoothOptions,
    times: Vec<f64>,
}

impl<'a> SmoothScene<'a> {
    /// The smooth animation of `plan` moving along `trajectory` (which must be the plan's:
    /// `Trajectory::new(limits, plan.start, &states)`), drawn with the plan's settings.
    pub fn new(
        plan: &PlanFile,
        trajectory: &'a Trajectory,
        options: SmoothOptions,
    ) -> Result<Self, RenderError> {
        Self::with_scene(Scene::from_plan(plan), trajectory, options)
    }

    /// The same from a prepared scene (for settings changed on the command line).
    pub fn with_scene(
        scene: Scene,
        trajectory: &'a Trajectory,
        options: SmoothOptions,
    ) -> Result<Self, RenderError> {
        let actions = &trajectory.actions;
        if scene.configs.first() != Some(&trajectory.start)
            || scene.configs.len() != actions.len() + 1
        {
            return Err(RenderError::TrajectoryMismatch { step: 0 });
        }
        if let Some(a) = actions
            .iter()
            .zip(&scene.configs[1..])
            .find_map(|(a, c)| (a.to != *c).then_some(a))
        {
            return Err(RenderError::TrajectoryMismatch { step: a.step });
        }
        let times = options.frame_times(trajectory.total_s())?;
        Ok(Self {
            scene,
            trajectory,
            options,
            times,
        })
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.times.len()
    }

    /// The time (s of motion) each frame shows.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The GIF timing: `1 / fps` a frame, the last held the scene's `hold_last_ms`.
    pub fn timing(&self) -> Timing {
        self.options.timing(self.scene.settings.hold_last_ms)
    }

    /// Actions finished at time `t` (an action ends exactly at its end time).
    pub fn finished_at(&self, t: f64) -> usize {
        self.trajectory.actions.partition_point(|a| a.end_s() <= t)
    }

    /// The robot at time `t` (clamped to the plan).
    pub fn pose_at(&self, t: f64) -> Pose {
        match self.trajectory.action_at(t) {
            Some(a) => Pose::during(a, t),
            None => Pose::of_config(&self.trajectory.start),
        }
    }

    /// The subgoals still ahead at time `t`: those the configuration after the last
    /// finished action has not reached.
    pub fn ghosts_at(&self, t: f64) -> &[Config] {
        self.scene.ghosts(self.finished_at(t))
    }
}

/// Draws the robot at time `t` into `frame` (whose size it keeps).
pub fn render_at(scene: &SmoothScene, t: f64, frame: &mut Frame) -> Result<(), RenderError> {
    let (w, h) = (frame.width, frame.height);
    let root = BitMapBackend::with_buffer(&mut frame.rgb, (w, h)).into_drawing_area();
    draw::draw_pose(&root, &scene.scene, &scene.pose_at(t), scene.ghosts_at(t))?;
    root.present().map_err(RenderError::draw)
}

/// Draws frame `index` into `frame`.
pub fn render_frame_into(
    scene: &SmoothScene,
    index: usize,
    frame: &mut Frame,
) -> Result<(), RenderError> {
    let count = scene.frame_count();
    let &t = scene
        .times
        .get(index)
        .ok_or(RenderError::NoSuchFrame { index, count })?;
    render_at(scene, t, frame)
}

/// Draws frame `index` at the scene's frame size.
pub fn render_frame(scene: &SmoothScene, index: usize) -> Result<Frame, RenderError> {
    let s = &scene.scene.settings;
    let mut frame = Frame::blank(s.width, s.height)?;
    render_frame_into(scene, index, &mut frame)?;
    Ok(frame)
}

/// Draws every frame once, writing the PNGs (`0000.png ...`) and the GIF asked for, as
/// [`output::render_animation`] does for the stepwise animation (same threads, same
/// atomic writes). `progress(done, total)` is called after each frame is drawn.
pub fn render_animation(
    scene: &SmoothScene,
    targets: &Targets,
    progress: impl FnMut(usize, usize),
) -> Result<Rendered, RenderError> {
    let s = &scene.scene.settings;
    output::render_frames(
        scene.frame_count(),
        (s.width, s.height),
        scene.timing(),
        targets,
        |i, buf| render_frame_into(scene, i, buf),
        progress,
    )
}

/// What [`render_plan`] made.
#[derive(Clone, Debug)]
pub struct SmoothRendered {
    /// The frames and GIF written.
    pub rendered: Rendered,
    /// The plan's trajectory the frames were sampled from.
    pub trajectory: Trajectory,
    /// The timeline figure written beside the GIF, when a GIF was asked for.
    pub timeline: Option<std::path::PathBuf>,
}

/// The whole smooth animation of a plan file in one call, as `reach render --smooth` makes
/// it: the plan's trajectory under its robot's physical model
/// ([`PlanFile::trajectory`]), the frames and GIF asked for ([`render_animation`]), and,
/// with a GIF, the timeline figure beside it ([`crate::timeline::path_beside`]). Options
/// are checked before anything is drawn.
pub fn render_plan(
    plan: &PlanFile,
    options: SmoothOptions,
    targets: &Targets,
    progress: impl FnMut(usize, usize),
) -> Result<SmoothRendered, RenderError> {
    options.check()?;
    let trajectory = plan.trajectory()?;
    let scene = SmoothScene::new(plan, &trajectory, options)?;
    let rendered = render_animation(&scene, targets, progress)?;
    let timeline = match &targets.gif {
        Some(gif) => {
            let path = crate::timeline::path_beside(gif);
            let title = crate::timeline::title(&plan.scenario, &trajectory);
            crate::timeline::write(&path, &trajectory, &title)?;
            Some(path)
        }
        None => None,
    };
    Ok(SmoothRendered {
        rendered,
        trajectory,
        timeline,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_times_end_exactly_at_the_total() {
        let o = SmoothOptions {
            fps: 10,
            speed: 5.0,
        };
        assert_eq!(o.frame_times(2.0).unwrap(), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(
            o.frame_times(2.2).unwrap(),
            vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.2]
        );
        assert_eq!(o.frame_times(0.0).unwrap(), vec![0.0]);
    }

    #[test]
    fn gif_delays_are_the_nearest_hundredth() {
        let d = |fps| SmoothOptions { fps, speed: 1.0 }.delay_centis();
        assert_eq!(
            (d(1), d(10), d(15), d(20), d(25), d(30), d(50)),
            (100, 10, 7, 5, 4, 3, 2)
        );
    }

    #[test]
    fn too_many_frames_name_a_speed_that_fits() {
        let o = SmoothOptions {
            fps: 15,
            speed: 1.0,
        };
        let Err(RenderError::SmoothTooLong {
            frames, min_speed, ..
        }) = o.frame_times(4000.0)
        else {
            panic!("60,001 frames accepted");
        };
        assert_eq!(frames, 60_001);
        assert_eq!(min_speed, 3.1);
        let fits = SmoothOptions {
            speed: min_speed,
            ..o
        };
        assert!(fits.frame_times(4000.0).unwrap().len() <= MAX_FRAMES);
        let under = SmoothOptions { speed: 3.0, ..o };
        assert!(under.frame_times(4000.0).is_err());
    }

    #[test]
    fn bad_options_are_refused() {
        for (fps, speed) in [(0, 1.0), (51, 1.0), (15, 0.0), (15, -1.0), (15, f64::NAN)] {
            let e = SmoothOptions { fps, speed }.check().unwrap_err();
            assert!(matches!(e, RenderError::SmoothOption { .. }), "{e}");
        }
        assert_eq!(
            SmoothOptions { fps: 0, speed: 1.0 }
                .check()
                .unwrap_err()
                .to_string(),
            "smooth animation: fps 0: the frame rate must be 1 to 50 frames per second (GIF \
             delays are whole hundredths of a second, at least 2)"
        );
    }
}
