//! Drawing a scene onto any plotters backend: the bitmap frames and the SVG figure share
//! this code, so a figure in a paper and a frame of the animation cannot drift apart.

use crate::font::{self, FAMILY};
use crate::pose::{FootPose, Pose};
use crate::style::*;
use crate::{RenderError, Scene, Viewport};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use reach_core::Config;

/// Draws frame `index` of the scene: the robot in that frame's configuration and the
/// subgoals it has still to reach.
pub fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    index: usize,
) -> Result<(), RenderError> {
    let count = scene.frame_count();
    if index >= count {
        return Err(RenderError::NoSuchFrame { index, count });
    }
    draw_pose(
        root,
        scene,
        &Pose::of_config(&scene.configs[index]),
        scene.ghosts(index),
    )
}

/// Draws the overview figure (the paper's Figures 10 and 11): world, body path, every
/// subgoal as a ghost, and the robot at the start.
pub fn draw_overview<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
) -> Result<(), RenderError> {
    draw_pose(root, scene, &Pose::of_config(&scene.start), &scene.subgoals)
}

/// Draws the scene's world, body path and axes with the robot at `robot` (any pose: a
/// configuration, or a state between two) and the subgoals `ghosts` still ahead. Every
/// frame and figure is this picture.
pub fn draw_pose<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    robot: &Pose,
    ghosts: &[Config],
) -> Result<(), RenderError> {
    font::register()?;
    let (w, h) = root.dim_in_pixel();
    let vp = Viewport::fit(
        w,
        h,
        scene.world.width.max(1) as u32,
        scene.world.height.max(1) as u32,
        scene.settings.y_down,
    );
    root.fill(&PAPER).map_err(RenderError::draw)?;
    let area = root.apply_coord_spec(vp);
    let d = Painter {
        area: &area,
        vp,
        swivels: scene.swivels(),
    };

    for r in &scene.world.obstacles {
        d.rect(
            (f64::from(r.min.x), f64::from(r.min.y)),
            (f64::from(r.max.x), f64::from(r.max.y)),
            OBSTACLE,
        )?;
    }
    if let Some(anchors) = &scene.world.anchors {
        let r = ((vp.scale * 0.12).round() as u32).max(2);
        for a in anchors {
            d.dot((f64::from(a.x) + 0.5, f64::from(a.y) + 0.5), r, ANCHOR)?;
        }
    }
    for g in ghosts {
        d.robot(&Pose::of_config(g), &[GHOST; 4], GHOST, GHOST_LEG)?;
    }
    d.grid(scene)?;
    d.robot(robot, &FEET, BODY, INK)?;
    // The path and its labels on top of the robot, as in the paper's frames.
    if scene.settings.show_body_path {
        d.body_path(scene)?;
    }
    axes(root, &vp, scene)
}

/// Drawing in world coordinates.
struct Painter<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Viewport>,
    vp: Viewport,
    swivels: bool,
}

impl<DB: DrawingBackend> Painter<'_, DB> {
    fn rect(&self, a: (f64, f64), b: (f64, f64), colour: RGBColor) -> Result<(), RenderError> {
        self.area
            .draw(&Rectangle::new([a, b], colour.filled()))
            .map_err(RenderError::draw)
    }

    fn line(&self, pts: Vec<(f64, f64)>, colour: RGBColor, width: u32) -> Result<(), RenderError> {
        self.area
            .draw(&PathElement::new(pts, colour.stroke_width(width)))
            .map_err(RenderError::draw)
    }

    fn dot(&self, p: (f64, f64), radius: u32, colour: RGBColor) -> Result<(), RenderError> {
        self.area
            .draw(&Circle::new(p, radius, colour.filled()))
            .map_err(RenderError::draw)
    }

    /// Leg width and swivel radius grow with the cell size (1 px on the 40x40 world,
    /// 2 px with 5 px dots on the 10x10 one, as in the paper).
    fn leg_width(&self) -> u32 {
        ((self.vp.scale / 15.0).round() as u32).max(1)
    }

    fn swivel_radius(&self) -> u32 {
        ((self.vp.scale * 0.135).round() as u32).max(2)
    }

    /// Gripping feet fill their cells under the body and legs; a lifted foot is drawn
    /// last, outlined, so it shows over the body it swings past.
    fn robot(
        &self,
        p: &Pose,
        feet: &[RGBColor; 4],
        body: RGBColor,
        ink: RGBColor,
    ) -> Result<(), RenderError> {
        for (f, colour) in p.feet.iter().zip(feet).filter(|(f, _)| !f.lifted) {
            self.foot(f, *colour)?;
        }
        let (bx, by) = p.body;
        self.rect((bx, by), (bx + 1.0, by + 1.0), body)?;
        let width = self.leg_width();
        for (i, f) in p.feet.iter().enumerate() {
            let shoulder = p.shoulder(i);
            self.line(vec![shoulder, f.tip], ink, width)?;
            if self.swivels {
                self.dot(shoulder, self.swivel_radius(), ink)?;
                self.dot(f.tip, self.swivel_radius(), ink)?;
            }
        }
        for (f, colour) in p.feet.iter().zip(feet).filter(|(f, _)| f.lifted) {
            self.foot(f, *colour)?;
            let h = f.side / 2.0;
            let (x, y) = f.tip;
            self.line(
                vec![
                    (x - h, y - h),
                    (x + h, y - h),
                    (x + h, y + h),
                    (x - h, y + h),
                    (x - h, y - h),
                ],
                ink,
                1,
            )?;
        }
        Ok(())
    }

    /// A foot square of its side centred on its tip (a gripping foot: exactly its cell).
    fn foot(&self, f: &FootPose, colour: RGBColor) -> Result<(), RenderError> {
        let h = f.side / 2.0;
        let (x, y) = f.tip;
        self.rect((x - h, y - h), (x + h, y + h), colour)
    }

    fn grid(&self, scene: &Scene) -> Result<(), RenderError> {
        let step = scene.tick_step() as usize;
        let (ww, wh) = (self.vp.world_w, self.vp.world_h);
        for x in (0..scene.world.width.max(1)).step_by(step) {
            let x = f64::from(x);
            self.line(vec![(x, 0.0), (x, wh)], GRID, 1)?;
        }
        for y in (0..scene.world.height.max(1)).step_by(step) {
            let y = f64::from(y);
            self.line(vec![(0.0, y), (ww, y)], GRID, 1)?;
        }
        Ok(())
    }

    fn body_path(&self, scene: &Scene) -> Result<(), RenderError> {
        let pts: Vec<(f64, f64)> = scene
            .body_path
            .iter()
            .map(|&(x, y)| (f64::from(x), f64::from(y)))
            .collect();
        if pts.len() > 1 {
            self.line(pts, PATH, PATH_WIDTH)?;
        }
        for (cell, label) in [(scene.start.body, "init"), (scene.goal.body, "goal")] {
            let p = (f64::from(cell.x), f64::from(cell.y));
            self.dot(p, DOT_RADIUS, PATH)?;
            // matplotlib's `$x_{init}$` at the dot: an x, then a smaller lowered subscript.
            let (px, py) = self.vp.pixel(p.0, p.1);
            let x_w = styled_text(
                self.area,
                "x",
                LABEL_EM,
                (px + 2, py - 1),
                HPos::Left,
                FontStyle::Italic,
            )?;
            styled_text(
                self.area,
                label,
                LABEL_EM * 0.7,
                (px + 2 + x_w, py + (LABEL_EM * 0.1).round() as i32),
                HPos::Left,
                FontStyle::Italic,
            )?;
        }
        Ok(())
    }
}

/// The frame, ticks, tick labels and title, in pixel coordinates.
fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    vp: &Viewport,
    scene: &Scene,
) -> Result<(), RenderError> {
    let ((x0, y0), (x1, y1)) = vp.frame_box();
    let ink = INK.stroke_width(1);
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], ink))
        .map_err(RenderError::draw)?;
    let step = scene.tick_step() as usize;
    let len = TICK_LEN.round() as i32;
    let pad = (TICK_LEN + TICK_PAD).round() as i32;
    // Digits' cap height is 0.73 em: centre them on the tick.
    let half_cap = (0.73 * TICK_EM / 2.0).round() as i32;
    for x in (0..scene.world.width.max(1)).step_by(step) {
        let (px, _) = vp.pixel(f64::from(x), 0.0);
        root.draw(&PathElement::new(vec![(px, y1), (px, y1 + len)], ink))
            .map_err(RenderError::draw)?;
        let cap = (0.73 * TICK_EM).round() as i32;
        text(
            root,
            &x.to_string(),
            TICK_EM,
            (px, y1 + pad + cap),
            HPos::Center,
        )?;
    }
    for y in (0..scene.world.height.max(1)).step_by(step) {
        let (_, py) = vp.pixel(0.0, f64::from(y));
        root.draw(&PathElement::new(vec![(x0 - len, py), (x0, py)], ink))
            .map_err(RenderError::draw)?;
        text(
            root,
            &y.to_string(),
            TICK_EM,
            (x0 - pad, py + half_cap),
            HPos::Right,
        )?;
    }
    let mid = (x0 + x1) / 2;
    text(
        root,
        scene.title(),
        TITLE_EM,
        (mid, y0 - TITLE_PAD.round() as i32),
        HPos::Center,
    )?;
    Ok(())
}

/// Draws `s` with its baseline at `at.1`, anchored horizontally at `at.0`; returns its
/// advance width in pixels.
fn text<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    s: &str,
    em: f64,
    at: (i32, i32),
    h: HPos,
) -> Result<i32, RenderError> {
    styled_text(area, s, em, at, h, FontStyle::Normal)
}

/// [`text`] in a font style. Only the regular face is bundled, so bitmaps draw every
/// style upright; the SVG keeps the style (`font-style="italic"`) for its viewer's font.
fn styled_text<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    s: &str,
    em: f64,
    at: (i32, i32),
    h: HPos,
    style: FontStyle,
) -> Result<i32, RenderError> {
    let size = font::size_for_em(em);
    let style = TextStyle::from((FAMILY, size, style).into_font())
        .color(&INK)
        .pos(Pos::new(h, VPos::Top));
    // plotters puts the baseline of top-anchored text half a size below the anchor.
    let top = at.1 - (size / 2.0).round() as i32;
    let (tw, _) = area
        .estimate_text_size(s, &style)
        .map_err(RenderError::draw)?;
    let root = area.strip_coord_spec();
    root.draw_text(s, &style, (at.0, top))
        .map_err(RenderError::draw)?;
    Ok(tw as i32)
}
