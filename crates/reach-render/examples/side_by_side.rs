//! Builds `docs/side-by-side.png`: for each scenario, our first and last frame next to the
//! paper's (`cargo run --release -p reach-render --example side_by_side -- REFERENCE_DIR OUT`).
//! REFERENCE_DIR holds the paper's `cluttered_frame_{0,107}.png` and `empty10_frame_{0,24}.png`.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use reach_core::planner_by_name;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_render::{frame::render_frame, output::write_png, png, Frame, Scene};
use std::path::{Path, PathBuf};

/// A white strip with a caption centred over each column.
fn header(width: u32, columns: &[(u32, u32, &str)]) -> Frame {
    reach_render::font::register().expect("font");
    let mut f = Frame::blank(width, 36).unwrap();
    {
        let root = BitMapBackend::with_buffer(&mut f.rgb, (width, 36)).into_drawing_area();
        let style = TextStyle::from((reach_render::font::FAMILY, 22.0).into_font())
            .pos(Pos::new(HPos::Center, VPos::Top));
        // plotters puts the baseline of top-anchored text half a size (11 px) below.
        for &(x, w, caption) in columns {
            root.draw_text(caption, &style, ((x + w / 2) as i32, 26 - 11))
                .expect("text");
        }
        root.present().expect("present");
    }
    f
}

fn plan(name: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join(format!("scenarios/{name}.ron"))).expect("scenario");
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    Scene::from_plan(&PlanFile::from_outcome(&sc, planner.name(), &outcome))
}

/// Pastes `src` into `dst` at `(x, y)`.
fn paste(dst: &mut Frame, src: &Frame, x: u32, y: u32) {
    for row in 0..src.height.min(dst.height.saturating_sub(y)) {
        for col in 0..src.width.min(dst.width.saturating_sub(x)) {
            let s = ((row * src.width + col) * 3) as usize;
            let d = (((y + row) * dst.width + x + col) * 3) as usize;
            dst.rgb[d..d + 3].copy_from_slice(&src.rgb[s..s + 3]);
        }
    }
}

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let (refs, out) = (&args[0], &args[1]);
    // Rows: (ours, theirs) for first and last frame of each scenario.
    let mut rows: Vec<(Frame, Frame)> = Vec::new();
    for (name, last_ref) in [("cluttered", 107), ("empty10", 24)] {
        let scene = plan(name);
        let last = scene.frame_count() - 1;
        for (ours, theirs) in [(0, 0), (last, last_ref)] {
            let a = render_frame(&scene, ours).expect("frame");
            let b = png::read(&refs.join(format!("{name}_frame_{theirs}.png"))).expect("reference");
            rows.push((a, b));
        }
    }
    let w = rows.iter().map(|(a, b)| a.width + b.width).max().unwrap();
    let h: u32 = rows.iter().map(|(a, b)| a.height.max(b.height)).sum();
    let mut sheet = Frame::blank(w, h + 36).unwrap();
    let (ow, tw) = (rows[0].0.width, rows[0].1.width);
    let head = header(
        w,
        &[
            (0, ow, "reach (this renderer)"),
            (ow, tw, "the paper's animation"),
        ],
    );
    paste(&mut sheet, &head, 0, 0);
    let mut y = 36;
    for (a, b) in &rows {
        paste(&mut sheet, a, 0, y);
        paste(&mut sheet, b, a.width, y);
        y += a.height.max(b.height);
    }
    write_png(out, &sheet).expect("write");
}
