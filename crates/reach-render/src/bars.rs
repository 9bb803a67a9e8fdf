//! A figure of labelled rows, each with two horizontal bars: a share (0 to 1) on a linear
//! axis in percent, and a median and a 95th-percentile time on a log axis in seconds (the
//! benchmark suite draws one bar row per planner). It takes plain numbers, no benchmark
//! types. Drawn with plotters' bitmap backend and the bundled font; written atomically.

use crate::font::{self, FAMILY};
use crate::{output, png, Frame, RenderError};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One row of a [`BarChart`].
#[derive(Clone, Debug, PartialEq)]
pub struct BarRow {
    /// The row's label, drawn left of its bars.
    pub label: String,
    /// The left bar, from 0 to 1 (drawn in percent).
    pub share: f64,
    /// The right panel's lower bar, in seconds.
    pub median_seconds: f64,
    /// The right panel's upper bar, in seconds.
    pub p95_seconds: f64,
}

/// What a bar chart shows.
#[derive(Clone, Copy, Debug)]
pub struct BarChart<'a> {
    /// The title above both panels.
    pub title: &'a str,
    /// The caption of the left panel (the shares).
    pub share_caption: &'a str,
    /// The caption of the right panel (the times).
    pub time_caption: &'a str,
    /// The rows, top first.
    pub rows: &'a [BarRow],
}

const WIDTH: u32 = 960;
const ROW: u32 = 44;
const TOP: u32 = 70;
const LEFT: i32 = 170;
const PANEL: i32 = 360;
const GAP: i32 = 40;
const BAR: RGBColor = RGBColor(70, 110, 170);
const P95: RGBColor = RGBColor(200, 140, 60);
/// Text and axes (the line charts' too, `crate::lines`).
pub(crate) const INK: RGBColor = RGBColor(30, 30, 30);
/// Gridlines.
pub(crate) const GRID: RGBColor = RGBColor(215, 215, 215);
/// Times below this are drawn at it (the log axis starts here).
const T_MIN: f64 = 1e-5;

/// Draws the chart into a new frame.
pub fn plot(chart: &BarChart<'_>) -> Result<Frame, RenderError> {
    font::register()?;
    let n = chart.rows.len().max(1) as u32;
    let height = TOP + n * ROW + 50;
    let mut frame = Frame::blank(WIDTH, height)?;
    {
        let root = BitMapBackend::with_buffer(&mut frame.rgb, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(RenderError::draw)?;
        let text = |s: &str, size: f64, at: (i32, i32), h: HPos| -> Result<(), RenderError> {
            let style = TextStyle::from((FAMILY, size).into_font())
                .color(&INK)
                .pos(Pos::new(h, VPos::Center));
            root.draw_text(s, &style, at).map_err(RenderError::draw)
        };
        text(chart.title, 20.0, (WIDTH as i32 / 2, 18), HPos::Center)?;
        let x0 = LEFT;
        let x1 = LEFT + PANEL + GAP;
        text(
            chart.share_caption,
            14.0,
            (x0 + PANEL / 2, 46),
            HPos::Center,
        )?;
        text(chart.time_caption, 14.0, (x1 + PANEL / 2, 46), HPos::Center)?;
        // Time axis: whole decades covering every p95.
        let t_max = chart
            .rows
            .iter()
            .map(|p| p.p95_seconds)
            .fold(T_MIN * 10.0, f64::max);
        let (lo, hi) = (T_MIN.log10(), t_max.log10().ceil().max(T_MIN.log10() + 1.0));
        let tx = |t: f64| x1 + ((t.max(T_MIN).log10() - lo) / (hi - lo) * f64::from(PANEL)) as i32;
        let bottom = (TOP + n * ROW) as i32;
        for k in 0..=4 {
            let x = x0 + PANEL * k / 4;
            root.draw(&PathElement::new(
                vec![(x, TOP as i32 - 6), (x, bottom)],
                GRID,
            ))
            .map_err(RenderError::draw)?;
            text(
                &format!("{}%", 25 * k),
                12.0,
                (x, bottom + 14),
                HPos::Center,
            )?;
        }
        let mut d = lo.ceil() as i32;
        while f64::from(d) <= hi {
            let x = tx(10f64.powi(d));
            root.draw(&PathElement::new(
                vec![(x, TOP as i32 - 6), (x, bottom)],
                GRID,
            ))
            .map_err(RenderError::draw)?;
            text(&format!("1e{d}"), 12.0, (x, bottom + 14), HPos::Center)?;
            d += 1;
        }
        for (i, p) in chart.rows.iter().enumerate() {
            let y = TOP as i32 + i as i32 * ROW as i32;
            let mid = y + ROW as i32 / 2;
            text(&p.label, 15.0, (LEFT - 12, mid), HPos::Right)?;
            let frac = p.share;
            let w = (frac * f64::from(PANEL)).round() as i32;
            root.draw(&Rectangle::new(
                [(x0, y + 8), (x0 + w, y + ROW as i32 - 8)],
                BAR.filled(),
            ))
            .map_err(RenderError::draw)?;
            text(
                &format!("{:.1}%", 100.0 * frac),
                12.0,
                (x0 + w + 4, mid),
                HPos::Left,
            )?;
            let (m, q) = (tx(p.median_seconds), tx(p.p95_seconds));
            root.draw(&Rectangle::new([(x1, y + 8), (q, mid)], P95.filled()))
                .map_err(RenderError::draw)?;
            root.draw(&Rectangle::new(
                [(x1, mid), (m, y + ROW as i32 - 8)],
                BAR.filled(),
            ))
            .map_err(RenderError::draw)?;
        }
        root.present().map_err(RenderError::draw)?;
    }
    Ok(frame)
}

/// Draws the chart and writes it as a PNG, atomically.
pub fn write_plot(path: &Path, chart: &BarChart<'_>) -> Result<(), RenderError> {
    let frame = plot(chart)?;
    output::write_file(path, &png::encode(&frame)?)
}
