//! Worlds read from ROS map_server occupancy grids (`world: (map: ...)`, docs/maps.md): a
//! map drawn from a rectangle world plans exactly like that world, byte for byte, at one
//! pixel a cell and at 20, as PGM (text and binary) and PNG; unknown pixels, coarse cells,
//! anchor images and the scenario's folder as the base of relative paths.

use crate::support;

use crate::support::{reach_in, text};
use std::path::Path;

/// A rectangle of cells as its corners: `((min.x, min.y), (max.x, max.y))`.
type Corners = ((i32, i32), (i32, i32));

/// The paper's cluttered obstacles, listed as a map's rectangles come back: by lowest row.
const CLUTTERED: [Corners; 4] = [
    ((8, 8), (16, 12)),
    ((24, 12), (32, 20)),
    ((8, 20), (16, 28)),
    ((24, 28), (32, 32)),
];

fn scenario(world: &str) -> String {
    format!(
        "Scenario(name: \"m\", world: {world}, robot: (max_reach: 5.0),\n\
         start: (body: (4, 4)), goal: (body: (36, 36)), constraints: paper,\n\
         planner: (name: \"greedy\", inflate: 2))\n"
    )
}

fn rect_world(w: i32, h: i32, rects: &[Corners], anchors: &str) -> String {
    let obstacles: Vec<String> = rects
        .iter()
        .map(|((a, b), (c, d))| format!("(min: ({a}, {b}), max: ({c}, {d}))"))
        .collect();
    format!(
        "(width: {w}, height: {h}, obstacles: [{}]{anchors})",
        obstacles.join(", ")
    )
}

/// Gray pixels, the top row first, of a `w x h` cell world at `k` pixels a cell: `value`
/// of each cell (x, y up).
fn pixels(w: u32, h: u32, k: u32, value: impl Fn(i32, i32) -> u8) -> Vec<u8> {
    let (pw, ph) = (w * k, h * k);
    let mut px = Vec::with_capacity((pw * ph) as usize);
    for row in 0..ph {
        for col in 0..pw {
            px.push(value((col / k) as i32, ((ph - 1 - row) / k) as i32));
        }
    }
    px
}

fn blocked(rects: &[Corners], x: i32, y: i32) -> bool {
    rects
        .iter()
        .any(|&((a, b), (c, d))| x >= a && x < c && y >= b && y < d)
}

fn pgm_binary(w: u32, h: u32, px: &[u8]) -> Vec<u8> {
    let mut b = format!("P5\n# drawn by tests/maps.rs\n{w} {h}\n255\n").into_bytes();
    b.extend_from_slice(px);
    b
}

fn pgm_text(w: u32, h: u32, px: &[u8]) -> Vec<u8> {
    let mut s = format!("P2\n{w} {h}\n255\n");
    for row in px.chunks(w as usize) {
        let row: Vec<String> = row.iter().map(u8::to_string).collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    s.into_bytes()
}

fn png_gray(w: u32, h: u32, px: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, w, h);
    e.set_color(png::ColorType::Grayscale);
    e.set_depth(png::BitDepth::Eight);
    let mut wr = e.write_header().unwrap();
    wr.write_image_data(px).unwrap();
    wr.finish().unwrap();
    out
}

fn yaml(image: &str, resolution: f64) -> String {
    format!(
        "image: {image}\nresolution: {resolution}\norigin: [-2.0, -3.5, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
}

/// Plans `scenario` (written to `dir/name`) with the binary; the plan file's bytes.
fn plan(dir: &Path, name: &str, scenario: &str) -> Vec<u8> {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&path, scenario).unwrap();
    let out = format!("{name}.plan.json");
    let o = reach_in(dir, &["plan", name, "-o", &out, "--no-timing"]);
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "{name}: {}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    std::fs::read(dir.join(out)).unwrap()
}

#[test]
fn a_map_drawn_from_a_rectangle_world_plans_byte_for_byte_like_it() {
    let d = tempfile::tempdir().unwrap();
    let want = plan(
        d.path(),
        "rects.ron",
        &scenario(&rect_world(40, 40, &CLUTTERED, "")),
    );
    let shade = |x, y| if blocked(&CLUTTERED, x, y) { 0 } else { 254 };
    // One pixel a cell (resolution = cell_m = 1 m), and 20 (0.05 m pixels, 1 m cells).
    for (k, resolution) in [(1u32, 1.0), (20, 0.05)] {
        let px = pixels(40, 40, k, shade);
        let (pw, ph) = (40 * k, 40 * k);
        for (ext, bytes) in [
            ("pgm", pgm_binary(pw, ph, &px)),
            ("txt.pgm", pgm_text(pw, ph, &px)),
            ("png", png_gray(pw, ph, &px)),
        ] {
            let stem = format!("lab{k}");
            std::fs::write(d.path().join(format!("{stem}.{ext}")), bytes).unwrap();
            std::fs::write(
                d.path().join(format!("{stem}.{ext}.yaml")),
                yaml(&format!("{stem}.{ext}"), resolution),
            )
            .unwrap();
            let got = plan(
                d.path(),
                &format!("map-{k}-{ext}.ron"),
                &scenario(&format!("(map: \"{stem}.{ext}.yaml\")")),
            );
            assert_eq!(
                text(&got),
                text(&want),
                "{k} pixels a cell, {ext}: the plan differs"
            );
        }
    }
}

#[test]
fn unknown_pixels_block_unless_the_scenario_frees_them() {
    let d = tempfile::tempdir().unwrap();
    // A band of unknown (map_saver's 205) over rows 15..18, columns 0..30.
    let unknown = [((0, 15), (30, 18))];
    let px = pixels(40, 40, 1, |x, y| {
        if blocked(&CLUTTERED, x, y) {
            0
        } else if blocked(&unknown, x, y) {
            205
        } else {
            254
        }
    });
    std::fs::write(d.path().join("u.pgm"), pgm_binary(40, 40, &px)).unwrap();
    std::fs::write(d.path().join("u.yaml"), yaml("u.pgm", 1.0)).unwrap();
    let blocked_world = [
        ((8, 8), (16, 12)),
        ((24, 12), (32, 15)),
        ((0, 15), (32, 18)),
        ((24, 18), (32, 20)),
        ((8, 20), (16, 28)),
        ((24, 28), (32, 32)),
    ];
    assert_eq!(
        text(&plan(d.path(), "u.ron", &scenario("(map: \"u.yaml\")"))),
        text(&plan(
            d.path(),
            "r.ron",
            &scenario(&rect_world(40, 40, &blocked_world, ""))
        ))
    );
    assert_eq!(
        text(&plan(
            d.path(),
            "f.ron",
            &scenario("(map: \"u.yaml\", unknown: free)")
        )),
        text(&plan(
            d.path(),
            "c.ron",
            &scenario(&rect_world(40, 40, &CLUTTERED, ""))
        ))
    );
}

#[test]
fn one_occupied_pixel_blocks_a_coarse_cell_and_edge_cells_take_what_pixels_they_have() {
    let d = tempfile::tempdir().unwrap();
    // 81 x 81 pixels of 0.5 m in 1 m cells: 41 x 41 cells, the last row and column of one
    // pixel each. Black: one pixel of cell (10, 10), the lone top-right pixel (cell 40, 40).
    let (pw, ph) = (81u32, 81u32);
    let mut px = vec![254u8; (pw * ph) as usize];
    let mut set = |col: u32, y_up: u32| px[((ph - 1 - y_up) * pw + col) as usize] = 0;
    set(21, 20);
    set(80, 80);
    std::fs::write(d.path().join("c.pgm"), pgm_binary(pw, ph, &px)).unwrap();
    std::fs::write(d.path().join("c.yaml"), yaml("c.pgm", 0.5)).unwrap();
    let want = [((10, 10), (11, 11)), ((40, 40), (41, 41))];
    assert_eq!(
        text(&plan(d.path(), "m.ron", &scenario("(map: \"c.yaml\")"))),
        text(&plan(
            d.path(),
            "r.ron",
            &scenario(&rect_world(41, 41, &want, ""))
        ))
    );
}

#[test]
fn an_anchor_image_marks_the_graspable_cells_and_paths_resolve_against_the_scenario() {
    let d = tempfile::tempdir().unwrap();
    // Graspable: every cell whose x + y is even, outside the obstacles.
    let grasp = |x: i32, y: i32| (x + y) % 2 == 0 && !blocked(&CLUTTERED, x, y);
    let mut anchors = Vec::new();
    for y in 0..40 {
        for x in 0..40 {
            if grasp(x, y) {
                anchors.push(format!("({x}, {y})"));
            }
        }
    }
    let want = plan(
        d.path(),
        "rects.ron",
        &scenario(&rect_world(
            40,
            40,
            &CLUTTERED,
            &format!(", anchors: [{}]", anchors.join(", ")),
        )),
    );
    // The scenario in a folder of its own, the map and its image beside it in maps/.
    std::fs::create_dir_all(d.path().join("maps")).unwrap();
    let map = pixels(
        40,
        40,
        2,
        |x, y| if blocked(&CLUTTERED, x, y) { 0 } else { 254 },
    );
    std::fs::write(d.path().join("maps/a.pgm"), pgm_binary(80, 80, &map)).unwrap();
    std::fs::write(d.path().join("maps/a.yaml"), yaml("a.pgm", 0.5)).unwrap();
    let holds = pixels(40, 40, 2, |x, y| if grasp(x, y) { 0 } else { 254 });
    std::fs::write(d.path().join("maps/holds.pgm"), pgm_binary(80, 80, &holds)).unwrap();
    let got = plan(
        d.path(),
        "sc/anchored.ron",
        &scenario("(map: \"../maps/a.yaml\", anchor_image: \"../maps/holds.pgm\")"),
    );
    assert_eq!(text(&got), text(&want));
}

#[test]
fn the_example_lab_map_plans_and_its_plan_carries_the_world_not_the_path() {
    let d = tempfile::tempdir().unwrap();
    let lab = support::scenario("lab");
    let o = reach_in(d.path(), &["plan", &lab, "-o", "lab.json", "--no-timing"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let plan = std::fs::read_to_string(d.path().join("lab.json")).unwrap();
    assert!(!plan.contains("lab.yaml") && !plan.contains("lab.pgm"));
    let v: serde_json::Value = serde_json::from_str(&plan).unwrap();
    assert!(!v["world"]["obstacles"].as_array().unwrap().is_empty());
    let o = reach_in(d.path(), &["check", "lab.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
}
