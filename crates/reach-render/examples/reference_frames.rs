//! Reads what the paper's animation frames show (robot configuration, ghost cells) and finds
//! the frames of our plan that show the same:
//! `cargo run --release -p reach-render --example reference_frames -- REFERENCE_DIR`.
//!
//! REFERENCE_DIR holds the paper's frames as `cluttered_frame_N.png` and
//! `empty10_frame_N.png`. Both pictures are read the same way: each cell of the grid is
//! sampled at 5 x 5 points, each sample taking the scene colour (foot, body, ghost, obstacle,
//! page) it is near, if any (lines, legs and text count for nothing). A robot part is the
//! cell with most samples of its colour (at least 6); a ghost cell one with at least 8
//! ghost-grey samples and more of them than of page or obstacle. Feet are read by colour, so on the 10x10 figure, whose feet the paper numbers
//! differently (`docs/rendering.md`), the robot is also compared as a set of cells.

use reach_core::planner_by_name;
use reach_core::Cell;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_render::frame::render_frame;
use reach_render::style::{BODY, FEET, GHOST, OBSTACLE, PAPER};
use reach_render::{png, Frame, Scene, Viewport};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Class {
    Foot(usize),
    Body,
    Ghost,
    Obstacle,
    Page,
}

/// What a frame shows, cell by cell.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Seen {
    feet: [Vec<Cell>; 4],
    body: Vec<Cell>,
    ghosts: BTreeSet<Cell>,
}

impl Seen {
    fn robot(&self) -> String {
        let cells = |v: &Vec<Cell>| {
            v.iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join("+")
        };
        format!(
            "feet {} {} {} {}, body {}",
            cells(&self.feet[0]),
            cells(&self.feet[1]),
            cells(&self.feet[2]),
            cells(&self.feet[3]),
            cells(&self.body)
        )
    }

    /// The robot's cells whatever their colour.
    fn cells(&self) -> BTreeSet<Cell> {
        self.feet
            .iter()
            .flatten()
            .chain(&self.body)
            .copied()
            .collect()
    }
}

fn classify(p: [u8; 3]) -> Option<Class> {
    let palette = [
        (FEET[0], Class::Foot(0)),
        (FEET[1], Class::Foot(1)),
        (FEET[2], Class::Foot(2)),
        (FEET[3], Class::Foot(3)),
        (BODY, Class::Body),
        (GHOST, Class::Ghost),
        (OBSTACLE, Class::Obstacle),
        (PAPER, Class::Page),
    ];
    let d = |c: plotters::style::RGBColor| {
        let e = |a: u8, b: u8| (i32::from(a) - i32::from(b)).pow(2);
        e(p[0], c.0) + e(p[1], c.1) + e(p[2], c.2)
    };
    palette
        .iter()
        .map(|&(c, k)| (d(c), k))
        .filter(|&(dist, _)| dist <= 30 * 30)
        .min_by_key(|&(dist, _)| dist)
        .map(|(_, k)| k)
}

/// Samples per cell that fall on a class's colour, for every cell.
fn read(frame: &Frame, vp: &Viewport, w: i32, h: i32) -> Seen {
    let fracs = [0.2, 0.35, 0.5, 0.65, 0.8];
    // Best (count, cell) of each robot part; ghost cells by majority.
    let mut best: [(usize, Option<Cell>); 5] = [(0, None); 5];
    let mut ghosts = BTreeSet::new();
    for y in 0..h {
        for x in 0..w {
            let mut counts = [0usize; 8];
            for fx in fracs {
                for fy in fracs {
                    let (px, py) = vp.px(f64::from(x) + fx, f64::from(y) + fy);
                    let (px, py) = (px.floor() as u32, py.floor() as u32);
                    if px >= frame.width || py >= frame.height {
                        continue;
                    }
                    let slot = match classify(frame.pixel(px, py)) {
                        Some(Class::Foot(i)) => i,
                        Some(Class::Body) => 4,
                        Some(Class::Ghost) => 5,
                        Some(Class::Obstacle) => 6,
                        Some(Class::Page) => 7,
                        None => continue,
                    };
                    counts[slot] += 1;
                }
            }
            let c = Cell::new(x, y);
            for part in 0..5 {
                if counts[part] > best[part].0 {
                    best[part] = (counts[part], Some(c));
                }
            }
            // A ghost cell: more ghost grey than page or obstacle, whatever lines cross it
            // (the paper's thicker path line covers up to half of a cell it crosses
            // diagonally).
            if counts[5] >= 8 && counts[5] > counts[6] && counts[5] > counts[7] {
                ghosts.insert(c);
            }
        }
    }
    // A part is where most of its colour is; a text label or the path over it leaves
    // fewer samples, but lines alone never reach 6 of 25.
    let at = |part: usize| -> Vec<Cell> {
        match best[part] {
            (n, Some(c)) if n >= 6 => vec![c],
            _ => Vec::new(),
        }
    };
    Seen {
        feet: [at(0), at(1), at(2), at(3)],
        body: at(4),
        ghosts,
    }
}

fn scene(root: &Path, name: &str) -> Scene {
    let sc = Scenario::load(&root.join(format!("scenarios/{name}.ron"))).expect("scenario");
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    Scene::from_plan(&PlanFile::from_outcome(&sc, planner.name(), &outcome))
}

fn main() {
    let refs = PathBuf::from(std::env::args_os().nth(1).expect("REFERENCE_DIR"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for name in ["cluttered", "empty10"] {
        let scene = scene(&root, name);
        let (w, h) = (scene.world.width, scene.world.height);
        let vp = Viewport::fit(
            scene.settings.width,
            scene.settings.height,
            w as u32,
            h as u32,
            scene.settings.y_down,
        );
        let ours: Vec<Seen> = (0..scene.frame_count())
            .map(|i| read(&render_frame(&scene, i).expect("frame"), &vp, w, h))
            .collect();
        println!("{name}: our plan has {} frames", ours.len());
        let mut files: Vec<(u32, PathBuf)> = std::fs::read_dir(&refs)
            .expect("reference dir")
            .flatten()
            .filter_map(|e| {
                let f = e.file_name().into_string().ok()?;
                let n = f
                    .strip_prefix(&format!("{name}_frame_"))?
                    .strip_suffix(".png")?;
                Some((n.parse().ok()?, e.path()))
            })
            .collect();
        files.sort();
        for (n, path) in files {
            let theirs = read(&png::read(&path).expect("png"), &vp, w, h);
            println!(
                "  paper frame {n}: {}; {} ghost cells",
                theirs.robot(),
                theirs.ghosts.len()
            );
            let same_robot: Vec<usize> = (0..ours.len())
                .filter(|&i| ours[i].feet == theirs.feet && ours[i].body == theirs.body)
                .collect();
            let same_cells: Vec<usize> = (0..ours.len())
                .filter(|&i| ours[i].cells() == theirs.cells())
                .collect();
            let same_all: Vec<usize> = same_robot
                .iter()
                .copied()
                .filter(|&i| ours[i].ghosts == theirs.ghosts)
                .collect();
            println!(
                "    ours: same robot in frames {same_robot:?}, same cells in any colour {same_cells:?}, same robot and ghosts {same_all:?}"
            );
            if let Some(&i) = same_robot.first().or(same_cells.first()) {
                let (a, b) = (&ours[i].ghosts, &theirs.ghosts);
                let only_ours: Vec<String> = a.difference(b).map(|c| c.to_string()).collect();
                let only_theirs: Vec<String> = b.difference(a).map(|c| c.to_string()).collect();
                println!(
                    "    frame {i}: ghost cells only ours [{}], only the paper's [{}]",
                    only_ours.join(" "),
                    only_theirs.join(" ")
                );
            } else if let Some(i) = (n as usize).checked_sub(0).filter(|&i| i < ours.len()) {
                println!("    our frame {i}: {}", ours[i].robot());
            }
        }
    }
}
