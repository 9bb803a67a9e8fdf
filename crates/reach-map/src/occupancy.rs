//! The occupancy value of every pixel, as map_server computes it (ROS 2's `map_io`, which
//! keeps ROS 1's `image_loader` behaviour): the pixel's shade is the mean of its red,
//! green and blue (a gray pixel counts three times; in trinary mode the alpha joins the
//! mean), `occ = 1 - shade` (`shade` when `negate`), then by mode:
//!
//! - trinary: occupied (100) when `occ > occupied_thresh`, free (0) when
//!   `occ < free_thresh`, else unknown (-1);
//! - scale: unknown for a pixel that is not opaque; occupied and free as in trinary; in
//!   between, `rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100)`;
//! - raw: `round(shade * 255)` itself when it is 0..=100, else unknown.

use crate::{Image, MapYaml, Mode};

/// map_server's value of an occupied cell.
pub const OCCUPIED: i8 = 100;
/// map_server's value of a free cell.
pub const FREE: i8 = 0;
/// map_server's value of an unknown cell.
pub const UNKNOWN: i8 = -1;

/// A map's occupancy grid as map_server publishes it: `width x height` values, row 0 the
/// image's bottom row (the map's y grows up), each [`FREE`], [`OCCUPIED`], [`UNKNOWN`] or
/// (scale and raw modes) an occupancy in between.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Occupancy {
    /// Cells per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width * height` values, row by row from the bottom.
    pub values: Vec<i8>,
}

/// One pixel's value under `meta`.
fn value(px: &[u16], maxval: u16, meta: &MapYaml) -> i8 {
    let max = f64::from(maxval);
    let (colour, alpha) = match *px {
        [g] => (3.0 * f64::from(g), None),
        [g, a] => (3.0 * f64::from(g), Some(a)),
        [r, g, b] => (f64::from(r) + f64::from(g) + f64::from(b), None),
        [r, g, b, a, ..] => (f64::from(r) + f64::from(g) + f64::from(b), Some(a)),
        [] => return UNKNOWN,
    };
    let shade = match (meta.mode, alpha) {
        (Mode::Trinary, Some(a)) => (colour + f64::from(a)) / 4.0 / max,
        _ => colour / 3.0 / max,
    };
    let occ = if meta.negate { shade } else { 1.0 - shade };
    match meta.mode {
        Mode::Trinary | Mode::Scale => {
            if meta.mode == Mode::Scale && alpha.is_some_and(|a| a != maxval) {
                UNKNOWN
            } else if meta.occupied_thresh < occ {
                OCCUPIED
            } else if occ < meta.free_thresh {
                FREE
            } else if meta.mode == Mode::Trinary {
                UNKNOWN
            } else {
                let t = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
                (t * 100.0).round_ties_even() as i8
            }
        }
        Mode::Raw => {
            let v = (shade * 255.0).round();
            if (0.0..=100.0).contains(&v) {
                v as i8
            } else {
                UNKNOWN
            }
        }
    }
}

impl Occupancy {
    /// The occupancy grid of `image` under `meta`'s `negate`, thresholds and mode.
    pub fn of(image: &Image, meta: &MapYaml) -> Self {
        let (w, h) = (image.width, image.height);
        let mut values = Vec::with_capacity(w as usize * h as usize);
        for y in 0..h {
            let row = h - 1 - y;
            values.extend((0..w).map(|x| value(image.pixel(x, row), image.maxval, meta)));
        }
        Self {
            width: w,
            height: h,
            values,
        }
    }

    /// The value at `(x, y)`, y up from the bottom row.
    pub fn at(&self, x: u32, y: u32) -> i8 {
        self.values[y as usize * self.width as usize + x as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Caps;

    fn meta(mode: Mode, negate: bool) -> MapYaml {
        MapYaml {
            image: String::new(),
            resolution: 0.05,
            origin: [0.0; 3],
            negate,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode,
        }
    }

    #[test]
    fn trinary_thresholds_are_strict_as_map_servers() {
        // occ = (255 - v) / 255: 0 -> 1 (occupied), 254 -> 0.004 (free), 205 -> 0.196
        // (not below free_thresh: unknown), 89 -> 0.651 (occupied), 90 -> 0.647 (unknown).
        let img = Image::decode(b"P2 5 1 255 0 254 205 89 90", &Caps::default()).unwrap();
        let occ = Occupancy::of(&img, &meta(Mode::Trinary, false));
        assert_eq!(occ.values, vec![100, 0, -1, 100, -1]);
        let neg = Occupancy::of(&img, &meta(Mode::Trinary, true));
        assert_eq!(neg.values, vec![0, 100, 100, -1, -1]);
    }

    #[test]
    fn row_0_is_the_bottom_of_the_image() {
        let img = Image::decode(b"P2 1 2 255 0 255", &Caps::default()).unwrap();
        let occ = Occupancy::of(&img, &meta(Mode::Trinary, false));
        assert_eq!((occ.at(0, 0), occ.at(0, 1)), (FREE, OCCUPIED));
    }

    #[test]
    fn scale_and_raw_modes() {
        // 128: occ = 0.498, (0.498 - 0.196) / 0.454 * 100 = 66.5 -> 67 (rint).
        let img = Image::decode(b"P2 3 1 255 0 128 255", &Caps::default()).unwrap();
        assert_eq!(
            Occupancy::of(&img, &meta(Mode::Scale, false)).values,
            vec![100, 67, 0]
        );
        let img = Image::decode(b"P2 4 1 255 0 50 100 101", &Caps::default()).unwrap();
        assert_eq!(
            Occupancy::of(&img, &meta(Mode::Raw, false)).values,
            vec![0, 50, 100, -1]
        );
    }

    #[test]
    fn alpha_joins_the_mean_in_trinary_and_makes_scale_unknown() {
        let img = Image {
            width: 1,
            height: 1,
            channels: 2,
            maxval: 255,
            samples: vec![255, 0],
        };
        // Trinary: shade = (3 * 255 + 0) / 4 / 255 = 0.75, occ = 0.25: unknown.
        assert_eq!(
            Occupancy::of(&img, &meta(Mode::Trinary, false)).values,
            vec![-1]
        );
        assert_eq!(
            Occupancy::of(&img, &meta(Mode::Scale, false)).values,
            vec![-1]
        );
    }
}
