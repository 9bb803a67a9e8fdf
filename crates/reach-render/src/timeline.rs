//! The timeline figure of a trajectory: boom lengths (top) and boom tensions (bottom) over
//! time, on one time axis, with every action shaded over its span (a foot move in a tint of
//! its foot's colour, a body move grey) and the actions that break the physical model
//! marked red; where no tensions hold the body, the tension curves have a gap. Drawn with plotters' bitmap backend and the bundled font; the command line
//! writes it beside the GIF as `NAME.timeline.png`.

use crate::font::{self, FAMILY};
use crate::style::FEET;
use crate::{output, png, Frame, RenderError};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use reach_core::{ActionMotion, RobotState, Trajectory};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Figure width in pixels (7 inches at about 170 dpi: a paper's text width).
pub const WIDTH: u32 = 1200;
/// Figure height in pixels.
pub const HEIGHT: u32 = 760;
/// Samples per pixel column of the time axis (each action's phase boundaries are sampled
/// too, so no switch of a profile is missed).
const PER_PIXEL: f64 = 2.0;
/// Left edge of the plot area: room for the y tick labels and the axis description.
const Y_LABELS: u32 = 92;
const RIGHT: u32 = 28;

const INK: RGBColor = RGBColor(30, 30, 30);
const AXIS_GRID: RGBColor = RGBColor(205, 205, 205);
/// A body move's span.
pub(crate) const BODY_SPAN: RGBColor = RGBColor(226, 226, 226);
/// The strip over actions that break the physical model.
pub const VIOLATION: RGBColor = RGBColor(214, 39, 40);

/// The boom colours: the frames' foot colours, yellow darkened so a line of it reads on
/// white.
pub(crate) const BOOMS: [RGBColor; 4] = [FEET[0], FEET[1], FEET[2], RGBColor(200, 165, 0)];

/// `c` blended with white (`w` of white).
pub(crate) fn tint(c: RGBColor, w: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * w).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// How much white a foot move's span colour has.
pub(crate) const SPAN_TINT: f64 = 0.82;

/// The span colour of an action: its foot's colour, light, or grey for a body move.
fn span_colour(a: &ActionMotion) -> RGBColor {
    match a.moving_boom() {
        Some(i) => tint(FEET[i], SPAN_TINT),
        None => BODY_SPAN,
    }
}

/// The path `NAME.timeline.png` beside `NAME.gif` (any extension is replaced).
pub fn path_beside(gif: &Path) -> PathBuf {
    let stem = gif.file_stem().map(|s| s.to_string_lossy().into_owned());
    gif.with_file_name(format!("{}.timeline.png", stem.unwrap_or_default()))
}

/// The states plotted: each action from its start to its end at every phase boundary and
/// at least [`PER_PIXEL`] times per pixel column of `plot_px`. A foot move's foot grips
/// again only at its very end, an instant at rest shared with the next action: that
/// instant is a stance ([`stances`]), so a foot move's curve ends on the state just before
/// it (its grasp phase holds still, so that is the limit from inside).
fn samples(traj: &Trajectory, plot_px: u32) -> Vec<RobotState> {
    let total = traj.total_s();
    if traj.actions.is_empty() || total <= 0.0 {
        return vec![traj.state_at(0.0)];
    }
    let dt = total / (f64::from(plot_px) * PER_PIXEL);
    let mut out = Vec::new();
    for a in &traj.actions {
        let mut ts: Vec<f64> = a.phases.iter().map(|p| p.start_s).collect();
        let n = (a.duration_s / dt).ceil() as usize;
        ts.extend((1..n).map(|k| a.start_s + a.duration_s * k as f64 / n as f64));
        ts.sort_by(f64::total_cmp);
        ts.dedup();
        let first = out.len();
        out.extend(ts.into_iter().map(|t| traj.state_in(a, t)));
        let last = match a.moving_boom() {
            Some(_) => RobotState {
                t: a.end_s(),
                ..out[out.len() - 1]
            },
            None => traj.state_in(a, a.end_s()),
        };
        if out.len() > first {
            out.push(last);
        }
    }
    out
}

/// The stances at rest: the start and the end of every action, all four feet gripping.
fn stances(traj: &Trajectory) -> Vec<RobotState> {
    let mut out = vec![traj.state_at(0.0)];
    out.extend(traj.actions.iter().map(|a| traj.state_in(a, a.end_s())));
    out
}

/// Draws a polyline of pixel points as separate segments, skipping repeated points and
/// breaking at `None`: plotters joins a wide polyline with mitres, which at a spike (a
/// line that turns back) or a repeated point reach far off the line.
fn polyline<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pts: impl IntoIterator<Item = Option<(i32, i32)>>,
    style: ShapeStyle,
) -> Result<(), RenderError> {
    let mut prev: Option<(i32, i32)> = None;
    for p in pts {
        if let (Some(q), Some(p)) = (prev, p) {
            if q != p {
                root.draw(&PathElement::new(vec![q, p], style))
                    .map_err(RenderError::draw)?;
            }
        }
        prev = p;
    }
    Ok(())
}

/// A y range `0..top` covering `max` with a little headroom, `top` a multiple of `unit`.
fn y_range(max: f64, unit: f64) -> Range<f64> {
    let top = ((max * 1.08) / unit).ceil().max(1.0) * unit;
    0.0..top
}

/// Draws the timeline of `traj` under `title` into a new frame.
pub fn plot(traj: &Trajectory, title: &str) -> Result<Frame, RenderError> {
    font::register()?;
    let mut frame = Frame::blank(WIDTH, HEIGHT)?;
    {
        let root = BitMapBackend::with_buffer(&mut frame.rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(RenderError::draw)?;
        draw(&root, traj, title)?;
        root.present().map_err(RenderError::draw)?;
    }
    Ok(frame)
}

/// Draws the timeline and writes it as a PNG, atomically.
pub fn write(path: &Path, traj: &Trajectory, title: &str) -> Result<(), RenderError> {
    output::write_file(path, &png::encode(&plot(traj, title)?)?)
}

/// The default title: the scenario, its number of actions and execution time.
pub fn title(scenario: &str, traj: &Trajectory) -> String {
    format!(
        "{scenario}: boom lengths and tensions over time ({} actions, {:.1} s)",
        traj.actions.len(),
        traj.total_s()
    )
}

fn label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    size: f64,
    at: (i32, i32),
    h: HPos,
) -> Result<(), RenderError> {
    let style = TextStyle::from((FAMILY, size).into_font())
        .color(&INK)
        .pos(Pos::new(h, VPos::Center));
    area.draw_text(s, &style, at).map_err(RenderError::draw)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    traj: &Trajectory,
    title: &str,
) -> Result<(), RenderError> {
    let plot_px = WIDTH - Y_LABELS - RIGHT;
    let states = samples(traj, plot_px);
    let rests = stances(traj);
    let total = traj.total_s().max(1e-9);
    let max_len = states
        .iter()
        .flat_map(|s| s.kin.booms.iter().map(|b| b.length))
        .fold(traj.limits.boom_min, f64::max);
    let max_t = states
        .iter()
        .chain(&rests)
        .flat_map(|s| s.tensions)
        .fold(traj.limits.tension_min, f64::max);

    label(root, title, 24.0, (WIDTH as i32 / 2, 22), HPos::Center)?;
    legend(root, 56)?;

    let (upper, lower) = root.split_vertically(80 + (HEIGHT - 80) * 9 / 20);
    let (_, upper) = upper.split_vertically(80);
    let panels = [
        (&upper, "boom length (cells)", y_range(max_len, 1.0), false),
        (&lower, "tension (N)", y_range(max_t, 0.5), true),
    ];
    for (area, desc, yr, bottom) in panels {
        let ytop = yr.end;
        let mut chart = ChartBuilder::on(area)
            .margin_right(RIGHT)
            .margin_top(8)
            .x_label_area_size(if bottom { 62 } else { 6 })
            .y_label_area_size(Y_LABELS)
            .build_cartesian_2d(0.0..total, yr)
            .map_err(RenderError::draw)?;
        chart
            .draw_series(traj.actions.iter().map(|a| {
                Rectangle::new(
                    [(a.start_s, 0.0), (a.end_s(), ytop)],
                    span_colour(a).filled(),
                )
            }))
            .map_err(RenderError::draw)?;
        // A hairline of white between actions, so that two of the same kind stay apart.
        chart
            .draw_series(
                traj.actions
                    .iter()
                    .skip(1)
                    .map(|a| PathElement::new(vec![(a.start_s, 0.0), (a.start_s, ytop)], WHITE)),
            )
            .map_err(RenderError::draw)?;
        let fmt_none = |_: &f64| String::new();
        let fmt_y = |v: &f64| format!("{v}");
        let fmt_x = |v: &f64| format!("{v}");
        let mut mesh = chart.configure_mesh();
        mesh.disable_x_mesh()
            .bold_line_style(AXIS_GRID)
            .light_line_style(TRANSPARENT)
            .axis_style(INK)
            .label_style((FAMILY, 17.0).into_font().color(&INK))
            .y_labels(6)
            .x_labels(12)
            .y_label_formatter(&fmt_y);
        if bottom {
            mesh.x_desc("time (s)")
                .axis_desc_style((FAMILY, 19.0).into_font().color(&INK))
                .x_label_formatter(&fmt_x);
        } else {
            mesh.x_label_formatter(&fmt_none);
        }
        mesh.draw().map_err(RenderError::draw)?;
        // The axis description by hand: plotters clips rotated text to a box measured
        // before the rotation.
        let plot = chart.plotting_area().clone();
        let (_, y0) = plot.map_coordinate(&(0.0, ytop));
        let (_, y1) = plot.map_coordinate(&(0.0, 0.0));
        let style = TextStyle::from((FAMILY, 19.0).into_font())
            .color(&INK)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(desc, &style, (20, (y0 + y1) / 2))
            .map_err(RenderError::draw)?;
        if bottom {
            // Actions that break the model: a red strip along the top of the panel.
            let strip = ytop * 0.035;
            chart
                .draw_series(
                    traj.violations
                        .iter()
                        .filter_map(|v| traj.actions.get(v.step.checked_sub(1)?))
                        .map(|a| {
                            Rectangle::new(
                                [(a.start_s, ytop - strip), (a.end_s(), ytop)],
                                VIOLATION.filled(),
                            )
                        }),
                )
                .map_err(RenderError::draw)?;
        }
        // Where no tensions hold the body there are none to draw: the curve has a gap.
        let value = |s: &RobotState, i: usize| match (bottom, s.unheld) {
            (false, _) => Some(s.kin.booms[i].length),
            (true, None) => Some(s.tensions[i]),
            (true, Some(_)) => None,
        };
        for (i, colour) in BOOMS.iter().enumerate() {
            let pts = states
                .iter()
                .map(|s| value(s, i).map(|v| plot.map_coordinate(&(s.t, v))));
            polyline(root, pts, colour.stroke_width(2))?;
        }
        if bottom {
            // The stances between actions (all four feet gripping, for an instant).
            for s in &rests {
                for (i, colour) in BOOMS.iter().enumerate() {
                    if let Some(v) = value(s, i) {
                        let p = plot.map_coordinate(&(s.t, v));
                        root.draw(&Circle::new(p, 3, colour.filled()))
                            .map_err(RenderError::draw)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// One row under the title: the four booms' line colours, the span colours, the red mark.
fn legend<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, y: i32) -> Result<(), RenderError> {
    let size = 16.0;
    let style = TextStyle::from((FAMILY, size).into_font());
    let width = |s: &str| -> Result<i32, RenderError> {
        let (w, _) = root
            .estimate_text_size(s, &style)
            .map_err(RenderError::draw)?;
        Ok(w as i32)
    };
    enum Key {
        Line(RGBColor),
        Box(RGBColor),
        Dots,
    }
    let mut entries: Vec<(Key, String)> = BOOMS
        .iter()
        .enumerate()
        .map(|(i, c)| (Key::Line(*c), format!("boom {}", i + 1)))
        .collect();
    entries.push((
        Key::Box(tint(FEET[0], SPAN_TINT)),
        "foot move (its tint)".into(),
    ));
    entries.push((Key::Box(BODY_SPAN), "body move".into()));
    entries.push((Key::Dots, "at rest".into()));
    entries.push((Key::Box(VIOLATION), "breaks the model".into()));
    let (key_w, gap, pad) = (26, 24, 7);
    let mut total = 0;
    for (_, s) in &entries {
        total += key_w + pad + width(s)? + gap;
    }
    let mut x = (WIDTH as i32 - (total - gap)) / 2;
    for (key, s) in &entries {
        match key {
            Key::Line(c) => root.draw(&PathElement::new(
                vec![(x, y), (x + key_w, y)],
                c.stroke_width(3),
            )),
            Key::Box(c) => root.draw(&Rectangle::new(
                [(x, y - 8), (x + key_w, y + 8)],
                c.filled(),
            )),
            Key::Dots => (0..4).try_for_each(|i| {
                root.draw(&Circle::new(
                    (x + 3 + 6 * i, y),
                    3,
                    BOOMS[i as usize].filled(),
                ))
            }),
        }
        .map_err(RenderError::draw)?;
        x += key_w + pad;
        label(root, s, size, (x, y), HPos::Left)?;
        x += width(s)? + gap;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timeline_goes_beside_the_gif() {
        assert_eq!(
            path_beside(Path::new("out/cluttered.gif")),
            PathBuf::from("out/cluttered.timeline.png")
        );
        assert_eq!(path_beside(Path::new("x")), PathBuf::from("x.timeline.png"));
    }

    #[test]
    fn y_ranges_have_headroom_in_whole_units() {
        assert_eq!(y_range(4.2, 1.0), 0.0..5.0);
        assert_eq!(y_range(0.4, 0.5), 0.0..0.5);
        assert_eq!(y_range(0.0, 0.5), 0.0..0.5);
    }
}
