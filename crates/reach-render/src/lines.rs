//! A figure of line series against one x axis, in panels stacked one above the other
//! (the benchmark's design study draws solve rate, median actions and median success
//! against a varied field, one series per planner). It takes plain numbers, no benchmark
//! types; a missing value breaks its series' line. Drawn with plotters' bitmap backend and
//! the bundled font, like [`crate::bars`]; written atomically.

use crate::bars::{GRID, INK};
use crate::font::{self, FAMILY};
use crate::{output, png, Frame, RenderError};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One panel of a [`LineChart`]: its caption and y range.
#[derive(Clone, Copy, Debug)]
pub struct LinePanel<'a> {
    /// The caption above the panel.
    pub caption: &'a str,
    /// The y axis from, to; `None`: from 0 to a little above the largest value.
    pub range: Option<(f64, f64)>,
}

/// One series: a label and, per panel, a value per x position (`None` where it has none).
#[derive(Clone, Debug, PartialEq)]
pub struct LineSeries {
    /// The label in the legend.
    pub label: String,
    /// `values[panel][x]`.
    pub values: Vec<Vec<Option<f64>>>,
}

/// What a line chart shows.
#[derive(Clone, Copy, Debug)]
pub struct LineChart<'a> {
    /// The title above the panels.
    pub title: &'a str,
    /// The caption under the x axis.
    pub x_caption: &'a str,
    /// The x positions' labels, in order.
    pub x_labels: &'a [String],
    /// Where each x position lies (numbers, increasing or not; equal spacing for
    /// categories).
    pub x_at: &'a [f64],
    /// The panels, top first.
    pub panels: &'a [LinePanel<'a>],
    /// The series, in legend order.
    pub series: &'a [LineSeries],
}

const WIDTH: u32 = 960;
const TOP: i32 = 44;
const LEFT: i32 = 90;
const RIGHT: i32 = 40;
/// One panel: its caption, plot area and x labels.
const PANEL_H: i32 = 230;
const PLOT_H: i32 = 170;
const LEGEND_ROW: i32 = 22;
const COLOURS: [RGBColor; 8] = [
    RGBColor(70, 110, 170),
    RGBColor(200, 140, 60),
    RGBColor(80, 150, 90),
    RGBColor(170, 70, 80),
    RGBColor(120, 90, 160),
    RGBColor(60, 160, 170),
    RGBColor(150, 120, 70),
    RGBColor(110, 110, 110),
];

/// A y axis label: whole numbers from a span of 10 up, else as many decimals as quarters
/// of the span need.
fn tick_label(v: f64, span: f64) -> String {
    if span >= 10.0 {
        format!("{v:.0}")
    } else if span > 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// The top of an axis from 0 with four gridline steps of a round size (1, 1.5, 2, 2.5, 3,
/// 4, 5, 6 or 7.5 times a power of ten), at or above `max`.
fn nice_top(max: f64) -> f64 {
    let raw = max / 4.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.5, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * decade);
    4.0 * step
}

/// Draws the chart into a new frame.
pub fn plot(chart: &LineChart<'_>) -> Result<Frame, RenderError> {
    font::register()?;
    let legend_rows = chart.series.len().max(1) as i32;
    let height =
        (TOP + chart.panels.len() as i32 * PANEL_H + 20 + legend_rows * LEGEND_ROW + 10) as u32;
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
        let line = |pts: Vec<(i32, i32)>, colour: RGBColor, width: u32| {
            root.draw(&PathElement::new(pts, colour.stroke_width(width)))
                .map_err(RenderError::draw)
        };
        text(chart.title, 20.0, (WIDTH as i32 / 2, 18), HPos::Center)?;
        let (x0, x1) = (LEFT, WIDTH as i32 - RIGHT);
        let (lo, hi) = chart
            .x_at
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        // A margin of 4% each side so end points are not on the frame.
        let px = |x: f64| -> i32 {
            let t = if hi > lo { (x - lo) / (hi - lo) } else { 0.5 };
            x0 + ((0.04 + 0.92 * t) * f64::from(x1 - x0)).round() as i32
        };
        for (k, panel) in chart.panels.iter().enumerate() {
            let top = TOP + k as i32 * PANEL_H + 26;
            let bottom = top + PLOT_H;
            text(panel.caption, 14.0, ((x0 + x1) / 2, top - 14), HPos::Center)?;
            let (y_lo, y_hi) = panel.range.unwrap_or_else(|| {
                let max = chart
                    .series
                    .iter()
                    .filter_map(|s| s.values.get(k))
                    .flatten()
                    .flatten()
                    .fold(0.0f64, |a, &b| a.max(b));
                (0.0, if max > 0.0 { nice_top(max * 1.05) } else { 1.0 })
            });
            let py = |y: f64| -> i32 {
                let t = ((y - y_lo) / (y_hi - y_lo)).clamp(0.0, 1.0);
                bottom - (t * f64::from(PLOT_H)).round() as i32
            };
            for g in 0..=4 {
                let v = y_lo + (y_hi - y_lo) * f64::from(g) / 4.0;
                let y = py(v);
                line(vec![(x0, y), (x1, y)], GRID, 1)?;
                text(&tick_label(v, y_hi - y_lo), 12.0, (x0 - 8, y), HPos::Right)?;
            }
            line(vec![(x0, top), (x0, bottom), (x1, bottom)], INK, 1)?;
            for (label, &x) in chart.x_labels.iter().zip(chart.x_at) {
                let at = px(x);
                line(vec![(at, bottom), (at, bottom + 4)], INK, 1)?;
                text(label, 12.0, (at, bottom + 14), HPos::Center)?;
            }
            for (i, s) in chart.series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                let Some(values) = s.values.get(k) else {
                    continue;
                };
                let pts: Vec<Option<(i32, i32)>> = values
                    .iter()
                    .zip(chart.x_at)
                    .map(|(v, &x)| v.map(|v| (px(x), py(v))))
                    .collect();
                for pair in pts.windows(2) {
                    if let [Some(a), Some(b)] = pair {
                        line(vec![*a, *b], colour, 2)?;
                    }
                }
                for p in pts.iter().flatten() {
                    root.draw(&Circle::new(*p, 4, colour.filled()))
                        .map_err(RenderError::draw)?;
                }
            }
        }
        let legend_top = TOP + chart.panels.len() as i32 * PANEL_H;
        text(
            chart.x_caption,
            14.0,
            ((x0 + x1) / 2, legend_top),
            HPos::Center,
        )?;
        for (i, s) in chart.series.iter().enumerate() {
            let y = legend_top + 26 + i as i32 * LEGEND_ROW;
            let colour = COLOURS[i % COLOURS.len()];
            line(vec![(x0, y), (x0 + 28, y)], colour, 2)?;
            root.draw(&Circle::new((x0 + 14, y), 4, colour.filled()))
                .map_err(RenderError::draw)?;
            text(&s.label, 13.0, (x0 + 36, y), HPos::Left)?;
        }
        root.present().map_err(RenderError::draw)?;
    }
    Ok(frame)
}

/// Draws the chart and writes it as a PNG, atomically.
pub fn write_plot(path: &Path, chart: &LineChart<'_>) -> Result<(), RenderError> {
    let frame = plot(chart)?;
    output::write_file(path, &png::encode(&frame)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chart_has_a_panel_per_measure_and_a_legend_row_per_series() {
        let labels: Vec<String> = ["2", "5", "10.4"].map(String::from).to_vec();
        let series = [
            LineSeries {
                label: "greedy".into(),
                values: vec![
                    vec![Some(100.0), Some(50.0), Some(0.0)],
                    vec![Some(30.0), None, None],
                ],
            },
            LineSeries {
                label: "auto".into(),
                values: vec![
                    vec![Some(100.0), Some(100.0), Some(50.0)],
                    vec![Some(20.0), Some(25.0), Some(40.0)],
                ],
            },
        ];
        let panels = [
            LinePanel {
                caption: "solved, %",
                range: Some((0.0, 100.0)),
            },
            LinePanel {
                caption: "median actions",
                range: None,
            },
        ];
        let chart = LineChart {
            title: "t",
            x_caption: "robot.mass",
            x_labels: &labels,
            x_at: &[2.0, 5.0, 10.4],
            panels: &panels,
            series: &series,
        };
        let a = plot(&chart).unwrap();
        assert_eq!((a.width, a.height), (960, 44 + 2 * 230 + 20 + 2 * 22 + 10));
        for (max, top) in [(51.975, 60.0), (9.0, 10.0), (0.7, 0.8), (223.0, 240.0)] {
            assert!(
                (nice_top(max) - top).abs() < 1e-9,
                "{max}: {}",
                nice_top(max)
            );
        }
        // The same numbers, the same pixels.
        assert_eq!(a.rgb, plot(&chart).unwrap().rgb);
        // Something of the first series' colour is drawn.
        assert!(a.rgb.chunks(3).any(|p| p == [70, 110, 170]));
    }
}
