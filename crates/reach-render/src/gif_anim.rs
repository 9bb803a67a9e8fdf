//! Animated GIF: one global fixed palette, and per frame only the rectangle that changed
//! since the previous one (drawn over it: `DisposalMethod::Keep`). Loops forever.

use crate::palette::Palette;
use crate::{Frame, RenderError};
use gif::{DisposalMethod, Encoder, Repeat};
use std::borrow::Cow;
use std::io::Write;

/// Timing of an animation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// Delay of each frame, in milliseconds (GIF stores hundredths of a second).
    pub frame_ms: u32,
    /// Delay of the last frame, in milliseconds.
    pub hold_last_ms: u32,
}

impl Default for Timing {
    fn default() -> Self {
        let d = reach_core::RenderSettings::default();
        Self {
            frame_ms: d.frame_ms,
            hold_last_ms: d.hold_last_ms,
        }
    }
}

/// GIF delay units (1/100 s) for `ms`, at least 2: browsers replace 0 and 1 by 10.
fn centis(ms: u32) -> u16 {
    (ms.div_ceil(10)).clamp(2, u32::from(u16::MAX)) as u16
}

/// Streams frames into a GIF. Call [`GifWriter::finish`]: dropping it without finishing
/// leaves the GIF without its trailer.
pub struct GifWriter<W: Write> {
    encoder: Encoder<W>,
    palette: Palette,
    previous: Option<Frame>,
    /// The last frame, held back until we know whether it is the last one.
    pending: Option<gif::Frame<'static>>,
    timing: Timing,
    width: u32,
    height: u32,
}

impl<W: Write> GifWriter<W> {
    /// A GIF of `width` x `height` frames written to `out`.
    pub fn new(out: W, width: u32, height: u32, timing: Timing) -> Result<Self, RenderError> {
        let too_big = |_| RenderError::FrameSize {
            width,
            height,
            max: u32::from(u16::MAX),
        };
        let w = u16::try_from(width).map_err(too_big)?;
        let h = u16::try_from(height).map_err(too_big)?;
        let palette = Palette::new();
        let mut encoder = Encoder::new(out, w, h, &palette.rgb_bytes())?;
        encoder.set_repeat(Repeat::Infinite)?;
        Ok(Self {
            encoder,
            palette,
            previous: None,
            pending: None,
            timing,
            width,
            height,
        })
    }

    /// Adds a frame (the same size as the GIF).
    pub fn push(&mut self, frame: &Frame) -> Result<(), RenderError> {
        if frame.width != self.width || frame.height != self.height {
            return Err(RenderError::FrameSize {
                width: frame.width,
                height: frame.height,
                max: self.width.max(self.height),
            });
        }
        let (x0, y0, x1, y1) = match &self.previous {
            None => (0, 0, self.width, self.height),
            // An unchanged frame still takes its time: one pixel, redrawn.
            Some(prev) => changed_rect(prev, frame).unwrap_or((0, 0, 1, 1)),
        };
        let mut indices = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
        for y in y0..y1 {
            let row = (y * self.width) as usize * 3;
            for x in x0..x1 {
                let i = row + x as usize * 3;
                let px = [frame.rgb[i], frame.rgb[i + 1], frame.rgb[i + 2]];
                indices.push(self.palette.index_of(px));
            }
        }
        let next = gif::Frame {
            delay: centis(self.timing.frame_ms),
            dispose: DisposalMethod::Keep,
            left: x0 as u16,
            top: y0 as u16,
            width: (x1 - x0) as u16,
            height: (y1 - y0) as u16,
            buffer: Cow::Owned(indices),
            ..gif::Frame::default()
        };
        if let Some(f) = self.pending.replace(next) {
            self.encoder.write_frame(&f)?;
        }
        match &mut self.previous {
            Some(p) => p.rgb.copy_from_slice(&frame.rgb),
            None => self.previous = Some(frame.clone()),
        }
        Ok(())
    }

    /// Writes the last frame (held longer) and the trailer, returning the writer. Errors
    /// of the trailer are returned, not swallowed.
    pub fn finish(mut self) -> Result<W, RenderError> {
        if let Some(mut f) = self.pending.take() {
            f.delay = centis(self.timing.hold_last_ms);
            self.encoder.write_frame(&f)?;
        }
        self.encoder
            .into_inner()
            .map_err(|e| RenderError::Gif(e.into()))
    }
}

/// The smallest rectangle `(x0, y0, x1, y1)` (exclusive ends) holding every pixel that
/// differs, or `None` when the frames are equal.
pub fn changed_rect(a: &Frame, b: &Frame) -> Option<(u32, u32, u32, u32)> {
    let stride = a.width as usize * 3;
    let rows: Vec<usize> = (0..a.height as usize)
        .filter(|&y| a.rgb[y * stride..(y + 1) * stride] != b.rgb[y * stride..(y + 1) * stride])
        .collect();
    let (&y0, &y1) = (rows.first()?, rows.last()?);
    let (mut x0, mut x1) = (a.width as usize, 0usize);
    for &y in &rows {
        let (ra, rb) = (
            &a.rgb[y * stride..(y + 1) * stride],
            &b.rgb[y * stride..(y + 1) * stride],
        );
        let first = ra.iter().zip(rb).position(|(p, q)| p != q).unwrap_or(0) / 3;
        let last = (stride
            - 1
            - ra.iter()
                .rev()
                .zip(rb.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0))
            / 3;
        x0 = x0.min(first);
        x1 = x1.max(last + 1);
    }
    Some((x0 as u32, y0 as u32, x1 as u32, y1 as u32 + 1))
}

/// Encodes frames into GIF bytes.
pub fn encode<'a>(
    frames: impl IntoIterator<Item = &'a Frame>,
    timing: Timing,
) -> Result<Vec<u8>, RenderError> {
    let mut frames = frames.into_iter().peekable();
    let Some(first) = frames.peek() else {
        return Err(RenderError::NoSuchFrame { index: 0, count: 0 });
    };
    let mut w = GifWriter::new(Vec::new(), first.width, first.height, timing)?;
    for f in frames {
        w.push(f)?;
    }
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changed_rect_is_tight() {
        let a = Frame::blank(10, 8).unwrap();
        let mut b = a.clone();
        assert_eq!(changed_rect(&a, &b), None);
        b.rgb[(3 * 10 + 2) * 3] = 0; // (2, 3)
        b.rgb[(5 * 10 + 6) * 3 + 2] = 0; // (6, 5)
        assert_eq!(changed_rect(&a, &b), Some((2, 3, 7, 6)));
    }

    #[test]
    fn delays_are_never_zero() {
        assert_eq!(centis(0), 2);
        assert_eq!(centis(100), 10);
        assert_eq!(centis(1505), 151);
    }
}
