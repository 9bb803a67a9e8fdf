//! Worlds read from ROS map_server occupancy grids: `world: (map: "lab.yaml", ...)` in a
//! scenario. The YAML and image are decoded by the `reach-map` crate (plain data); here the
//! pixels become cells and the blocked cells rectangles (`docs/maps.md`).

use super::files::read_capped;
use super::limits::{MAX_FILE_BYTES, MAX_GRID_SIDE, MAX_OBSTACLES};
use crate::{Cell, Rect, World};
use reach_map::{Caps, Image, MapYaml, Mode, Occupancy, FREE, OCCUPIED};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a cell the map calls unknown (or, in scale and raw modes, neither free nor occupied)
/// becomes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnknownCells {
    /// An obstacle: the robot never plans through what the map has not seen (the default).
    #[default]
    Obstacle,
    /// Free space.
    Free,
}

/// The `world:` of a scenario that names a map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapSource {
    /// The map's YAML, relative to the scenario's folder.
    pub map: String,
    /// The side of one grid cell in metres; a whole number of map pixels (default 1.0).
    pub cell_m: Option<f64>,
    /// What unknown pixels become.
    pub unknown: UnknownCells,
    /// An image of the map's size whose occupied pixels (by the map's own `negate` and
    /// thresholds, trinary) mark graspable cells; relative to the scenario's folder.
    pub anchor_image: Option<String>,
}

/// The side of a grid cell when a scenario gives none: one metre, the cell of
/// `docs/motion.md`'s default physical model.
pub const DEFAULT_CELL_M: f64 = 1.0;

fn read(path: &Path) -> Result<Vec<u8>, String> {
    read_capped(path, MAX_FILE_BYTES).map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

fn image(path: &Path) -> Result<Image, String> {
    Image::decode(&read(path)?, &Caps::default()).map_err(|e| format!("{}: {e}", path.display()))
}

/// How many map pixels make a cell's side: `cell_m / resolution`, which must be a whole
/// number.
fn pixels_per_cell(cell_m: f64, resolution: f64) -> Result<u32, String> {
    if !cell_m.is_finite() || cell_m <= 0.0 {
        return Err(format!("`world.cell_m` is {cell_m}; it must be above 0"));
    }
    let k = cell_m / resolution;
    let whole = k.round();
    if whole < 1.0 || (k - whole).abs() > 1e-6 * whole || whole > f64::from(u32::MAX) {
        return Err(format!(
            "`world.cell_m` {cell_m} m is {k:.4} map pixels of {resolution} m; a cell must be a whole number of pixels (1 or more)"
        ));
    }
    Ok(whole as u32)
}

/// The blocked cells as rectangles: runs of blocked cells in each row (bottom row first),
/// a run continuing the same columns of the row below extending that rectangle. Ordered by
/// their lowest row, then column: a world of disjoint rectangles that share no row span
/// comes back as those rectangles.
fn rectangles(width: u32, height: u32, blocked: &[bool]) -> Vec<Rect> {
    // Open rectangles by their column span: (x0, x1, y0).
    let mut open: Vec<(u32, u32, u32)> = Vec::new();
    let mut done: Vec<(u32, u32, u32, u32)> = Vec::new();
    let mut runs = Vec::new();
    for y in 0..=height {
        runs.clear();
        if y < height {
            let row = &blocked[(y * width) as usize..((y + 1) * width) as usize];
            let mut x = 0;
            while x < width {
                if row[x as usize] {
                    let x0 = x;
                    while x < width && row[x as usize] {
                        x += 1;
                    }
                    runs.push((x0, x));
                } else {
                    x += 1;
                }
            }
        }
        // Both lists run left to right and their spans are disjoint: one merge pass.
        let mut next = Vec::with_capacity(runs.len());
        let mut i = 0;
        for &(x0, x1) in &runs {
            while i < open.len() && open[i].0 < x0 {
                done.push((open[i].2, open[i].0, open[i].1, y));
                i += 1;
            }
            if i < open.len() && (open[i].0, open[i].1) == (x0, x1) {
                next.push(open[i]);
                i += 1;
            } else {
                next.push((x0, x1, y));
            }
        }
        for &(x0, x1, y0) in &open[i..] {
            done.push((y0, x0, x1, y));
        }
        open = next;
    }
    done.sort_unstable();
    done.into_iter()
        .map(|(y0, x0, x1, y1)| {
            Rect::new(
                Cell::new(x0 as i32, y0 as i32),
                Cell::new(x1 as i32, y1 as i32),
            )
        })
        .collect()
}

impl MapSource {
    /// The world the map describes, its paths resolved against `base` (the scenario's
    /// folder). Errors are one sentence naming the file.
    pub fn world(&self, base: &Path) -> Result<World, String> {
        let yaml_path = base.join(&self.map);
        let at = |e: String| format!("`world.map` {e}");
        let text = String::from_utf8(read(&yaml_path).map_err(at)?).map_err(|e| {
            at(format!(
                "{}: not UTF-8 text (byte {})",
                yaml_path.display(),
                e.utf8_error().valid_up_to()
            ))
        })?;
        let meta =
            MapYaml::parse(&text).map_err(|e| at(format!("{}: {e}", yaml_path.display())))?;
        if meta.origin[2] != 0.0 {
            return Err(at(format!(
                "{}: `origin` has yaw {}; reach's grid is not rotated, so the map's yaw must be 0",
                yaml_path.display(),
                meta.origin[2]
            )));
        }
        // map_server resolves the image against the YAML's folder.
        let folder = yaml_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let image_path: PathBuf = folder.join(&meta.image);
        let img = image(&image_path).map_err(at)?;
        let k = pixels_per_cell(self.cell_m.unwrap_or(DEFAULT_CELL_M), meta.resolution)?;
        let (w, h) = (img.width.div_ceil(k), img.height.div_ceil(k));
        if w > MAX_GRID_SIDE as u32 || h > MAX_GRID_SIDE as u32 {
            let fits = f64::from(img.width.max(img.height)) / f64::from(MAX_GRID_SIDE as u32);
            return Err(format!(
                "`world.map` {}: {} x {} pixels at {} cell pixels a side make a {w} x {h} grid; at most {MAX_GRID_SIDE} cells a side are planned: set `world.cell_m` to at least {} m",
                image_path.display(),
                img.width,
                img.height,
                k,
                (fits.ceil() * meta.resolution * 1e6).round() / 1e6
            ));
        }
        let occ = Occupancy::of(&img, &meta);
        let unknown_blocks = self.unknown == UnknownCells::Obstacle;
        let mut blocked = vec![false; (w * h) as usize];
        for (i, &v) in occ.values.iter().enumerate() {
            let (px, py) = (i as u32 % occ.width, i as u32 / occ.width);
            let blocks = v == OCCUPIED || (v != FREE && unknown_blocks);
            if blocks {
                blocked[((py / k) * w + px / k) as usize] = true;
            }
        }
        let obstacles = rectangles(w, h, &blocked);
        if obstacles.len() > MAX_OBSTACLES {
            return Err(format!(
                "`world.map` {}: its blocked cells make {} rectangles; at most {MAX_OBSTACLES} obstacles are allowed (a larger `world.cell_m` merges them)",
                image_path.display(),
                obstacles.len()
            ));
        }
        let anchors = match &self.anchor_image {
            None => None,
            Some(name) => {
                let path = base.join(name);
                let marks = image(&path).map_err(|e| format!("`world.anchor_image` {e}"))?;
                if (marks.width, marks.height) != (img.width, img.height) {
                    return Err(format!(
                        "`world.anchor_image` {}: wrong size: it is {} x {} pixels, the map's image {} x {}",
                        path.display(),
                        marks.width,
                        marks.height,
                        img.width,
                        img.height
                    ));
                }
                let marked = Occupancy::of(
                    &marks,
                    &MapYaml {
                        mode: Mode::Trinary,
                        ..meta.clone()
                    },
                );
                let mut graspable = vec![false; (w * h) as usize];
                for (i, &v) in marked.values.iter().enumerate() {
                    if v == OCCUPIED {
                        let (px, py) = (i as u32 % marked.width, i as u32 / marked.width);
                        graspable[((py / k) * w + px / k) as usize] = true;
                    }
                }
                Some(
                    (0..w * h)
                        .filter(|&i| graspable[i as usize])
                        .map(|i| Cell::new((i % w) as i32, (i / w) as i32))
                        .collect(),
                )
            }
        };
        Ok(World {
            width: w as i32,
            height: h as i32,
            obstacles,
            anchors,
            stations: Vec::new(),
            grasp: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_merge_runs_of_the_same_columns() {
        // Rows from the bottom: ##.#, ##.#, ....
        let b = [
            true, true, false, true, //
            true, true, false, true, //
            false, false, false, false,
        ];
        let r = rectangles(4, 3, &b);
        assert_eq!(
            r,
            vec![
                Rect::new(Cell::new(0, 0), Cell::new(2, 2)),
                Rect::new(Cell::new(3, 0), Cell::new(4, 2)),
            ]
        );
    }

    #[test]
    fn a_cell_is_a_whole_number_of_pixels() {
        assert_eq!(pixels_per_cell(1.0, 0.05), Ok(20));
        assert_eq!(pixels_per_cell(0.05, 0.05), Ok(1));
        assert_eq!(
            pixels_per_cell(1.0, 0.3),
            Err("`world.cell_m` 1 m is 3.3333 map pixels of 0.3 m; a cell must be a whole number of pixels (1 or more)".into())
        );
    }
}
