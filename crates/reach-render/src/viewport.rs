//! World-to-pixel mapping: the square grid of the world fitted, with equal aspect, into the
//! axes box matplotlib's default figure layout gives (left 12.5 %, right 90 %, bottom 11 %,
//! top 88 % of the figure), so our frames line up with the paper's.

use plotters::coord::CoordTranslate;
use plotters_backend::BackendCoord;

/// Maps world coordinates (cells are unit squares, `x` right, `y` up or down) to pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// World width in cells.
    pub world_w: f64,
    /// World height in cells.
    pub world_h: f64,
    /// Pixel x of world x = 0.
    pub left: f64,
    /// Pixel y of the top edge of the world.
    pub top: f64,
    /// Pixels per cell.
    pub scale: f64,
    /// World y runs downwards on screen.
    pub y_down: bool,
}

impl Viewport {
    /// The viewport of a `world_w` x `world_h` world in a `width` x `height` pixel figure.
    pub fn fit(width: u32, height: u32, world_w: u32, world_h: u32, y_down: bool) -> Self {
        let (fw, fh) = (f64::from(width), f64::from(height));
        let (ww, wh) = (f64::from(world_w.max(1)), f64::from(world_h.max(1)));
        let (bx0, bx1) = (0.125 * fw, 0.9 * fw);
        let (by0, by1) = (0.12 * fh, 0.89 * fh);
        let scale = ((bx1 - bx0) / ww).min((by1 - by0) / wh);
        let left = (bx0 + bx1) / 2.0 - scale * ww / 2.0;
        let top = (by0 + by1) / 2.0 - scale * wh / 2.0;
        Self {
            world_w: ww,
            world_h: wh,
            left,
            top,
            scale,
            y_down,
        }
    }

    /// Pixel position (unrounded) of a world point.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        let sy = if self.y_down { y } else { self.world_h - y };
        (self.left + x * self.scale, self.top + sy * self.scale)
    }

    /// Pixel position of a world point, rounded to the nearest pixel.
    pub fn pixel(&self, x: f64, y: f64) -> BackendCoord {
        let (px, py) = self.px(x, y);
        (px.round() as i32, py.round() as i32)
    }

    /// Pixel corners (top-left, bottom-right) of the whole world.
    pub fn frame_box(&self) -> (BackendCoord, BackendCoord) {
        let a = self.pixel(0.0, 0.0);
        let b = self.pixel(self.world_w, self.world_h);
        ((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)))
    }
}

impl CoordTranslate for Viewport {
    type From = (f64, f64);

    fn translate(&self, from: &Self::From) -> BackendCoord {
        self.pixel(from.0, from.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_matplotlib_axes_of_the_reference_frames() {
        // The paper's 600x600 frame has its axes at x 77..540, y 72..534 (measured).
        let v = Viewport::fit(600, 600, 40, 40, false);
        assert_eq!(v.frame_box(), ((77, 72), (539, 534)));
        // 640x480, 10x10: x 143..513, y 58..427.
        let v = Viewport::fit(640, 480, 10, 10, true);
        assert_eq!(v.frame_box(), ((143, 58), (513, 427)));
    }

    #[test]
    fn y_down_flips_only_y() {
        let up = Viewport::fit(600, 600, 40, 40, false);
        let down = Viewport::fit(600, 600, 40, 40, true);
        assert_eq!(up.pixel(3.0, 0.0).0, down.pixel(3.0, 0.0).0);
        assert_eq!(up.pixel(0.0, 0.0).1, down.pixel(0.0, 40.0).1);
    }
}
