//! Decoding a map's image: PGM (P2 text, P5 binary; 8 or 16 bits) by hand, PNG with the
//! `png` crate (any colour type and depth, palettes and transparency expanded). The size
//! is checked against [`Caps`] from the header, before any pixel buffer is allocated.

use crate::MapError;

/// The largest image read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Caps {
    /// Most pixels on a side.
    pub max_side: u32,
    /// Most pixels in all.
    pub max_pixels: u64,
}

impl Default for Caps {
    /// 16384 on a side, 2^26 (67,108,864) in all: an 8192 x 8192 map, a 5 km square at
    /// map_server's usual 0.05 m, is read, and a corrupt header cannot ask for gigabytes.
    fn default() -> Self {
        Self {
            max_side: 16_384,
            max_pixels: 1 << 26,
        }
    }
}

/// A decoded image: samples row by row from the top row, `channels` per pixel (gray,
/// gray + alpha, RGB or RGBA), each at most `maxval`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Samples per pixel: 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA.
    pub channels: u8,
    /// The largest sample value (white, and opaque): 255 for 8-bit images.
    pub maxval: u16,
    /// `width * height * channels` samples.
    pub samples: Vec<u16>,
}

fn bad(message: String) -> MapError {
    MapError::Image(message)
}

fn check_size(width: u64, height: u64, caps: &Caps) -> Result<(), MapError> {
    if width == 0 || height == 0 {
        return Err(bad(format!(
            "the image is {width} x {height} pixels: it is empty"
        )));
    }
    let side = u64::from(caps.max_side);
    if width > side || height > side || width * height > caps.max_pixels {
        return Err(bad(format!(
            "the image is {width} x {height} pixels; at most {} on a side and {} in all are read",
            caps.max_side, caps.max_pixels
        )));
    }
    Ok(())
}

impl Image {
    /// Decodes a PGM (`P2`, `P5`) or PNG image, by its first bytes.
    pub fn decode(bytes: &[u8], caps: &Caps) -> Result<Self, MapError> {
        match bytes {
            [b'P', b'2', ..] => pgm(bytes, false, caps),
            [b'P', b'5', ..] => pgm(bytes, true, caps),
            [0x89, b'P', b'N', b'G', ..] => png_image(bytes, caps),
            [b'P', b'1' | b'3' | b'4' | b'6', ..] => Err(bad(
                "a PBM or PPM image; map images are gray PGM (P2, P5) or PNG".into(),
            )),
            _ => Err(bad(
                "neither a PGM (P2, P5) nor a PNG image (by its first bytes)".into(),
            )),
        }
    }

    /// Pixel `(col, row)`'s samples, row 0 at the top.
    pub fn pixel(&self, col: u32, row: u32) -> &[u16] {
        let c = usize::from(self.channels);
        let i = (row as usize * self.width as usize + col as usize) * c;
        &self.samples[i..i + c]
    }
}

/// The header's tokens and comments of a PGM, from byte `at`.
struct Tokens<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Tokens<'a> {
    /// Skips blanks and `#` comments, then returns the next run of non-blank bytes.
    fn next(&mut self) -> Option<&'a [u8]> {
        loop {
            match self.bytes.get(self.at)? {
                b if b.is_ascii_whitespace() => self.at += 1,
                b'#' => {
                    while self.bytes.get(self.at).is_some_and(|&b| b != b'\n') {
                        self.at += 1;
                    }
                }
                _ => break,
            }
        }
        let start = self.at;
        while self
            .bytes
            .get(self.at)
            .is_some_and(|b| !b.is_ascii_whitespace() && *b != b'#')
        {
            self.at += 1;
        }
        Some(&self.bytes[start..self.at])
    }

    fn number(&mut self, what: &str, max: u64) -> Result<u64, MapError> {
        let tok = self
            .next()
            .ok_or_else(|| bad(format!("the PGM header ends before its {what}")))?;
        let text = String::from_utf8_lossy(tok);
        match text.parse::<u64>() {
            Ok(v) if v <= max => Ok(v),
            Ok(v) => Err(bad(format!("the PGM's {what} {v} is more than {max}"))),
            Err(_) => Err(bad(format!(
                "the PGM's {what} is {text:?}, not a whole number"
            ))),
        }
    }
}

fn pgm(bytes: &[u8], binary: bool, caps: &Caps) -> Result<Image, MapError> {
    let mut t = Tokens { bytes, at: 2 };
    let width = t.number("width", u64::from(u32::MAX))?;
    let height = t.number("height", u64::from(u32::MAX))?;
    let maxval = t.number("maximum value", 65_535)?;
    if maxval == 0 {
        return Err(bad(
            "the PGM's maximum value is 0; it must be 1 to 65535".into()
        ));
    }
    check_size(width, height, caps)?;
    let n = (width * height) as usize;
    let mut samples = Vec::with_capacity(n);
    if binary {
        // One blank after the maximum value, then the raster.
        let data = bytes.get(t.at + 1..).unwrap_or_default();
        let wide = maxval > 255;
        let need = if wide { 2 * n } else { n };
        if data.len() != need {
            return Err(bad(format!(
                "wrong size: the PGM header says {width} x {height} pixels ({need} bytes), the data has {} bytes",
                data.len()
            )));
        }
        if wide {
            samples.extend(
                data.chunks_exact(2)
                    .map(|b| u16::from_be_bytes([b[0], b[1]])),
            );
        } else {
            samples.extend(data.iter().map(|&b| u16::from(b)));
        }
    } else {
        for i in 0..n {
            let tok = t.next().ok_or_else(|| {
                bad(format!(
                    "wrong size: the PGM header says {width} x {height} pixels ({n} values), the data has {i}"
                ))
            })?;
            let text = String::from_utf8_lossy(tok);
            match text.parse::<u64>() {
                Ok(v) if v <= maxval => samples.push(v as u16),
                _ => {
                    return Err(bad(format!(
                        "PGM value #{i} is {text:?}, not a whole number from 0 to {maxval}"
                    )))
                }
            }
        }
        if t.next().is_some() {
            return Err(bad(format!(
                "wrong size: the PGM has more values than its header's {width} x {height} pixels"
            )));
        }
    }
    if samples.iter().any(|&s| u64::from(s) > maxval) {
        return Err(bad(format!(
            "a PGM sample is above the header's maximum value {maxval}"
        )));
    }
    Ok(Image {
        width: width as u32,
        height: height as u32,
        channels: 1,
        maxval: maxval as u16,
        samples,
    })
}

fn png_image(bytes: &[u8], caps: &Caps) -> Result<Image, MapError> {
    let why = |e: png::DecodingError| bad(format!("not a readable PNG: {e}"));
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    // RGBA at 16 bits is 8 bytes a pixel; the decoder's own buffers come on top.
    decoder.set_limits(png::Limits {
        bytes: usize::try_from(caps.max_pixels.saturating_mul(8))
            .unwrap_or(usize::MAX)
            .saturating_add(64 << 20),
    });
    let (w, h) = {
        let info = decoder.read_header_info().map_err(why)?;
        (info.width, info.height)
    };
    check_size(u64::from(w), u64::from(h), caps)?;
    let mut reader = decoder.read_info().map_err(why)?;
    let (colour, depth) = reader.output_color_type();
    let channels = match colour {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err(bad("a palette PNG that did not expand".into())),
    };
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| bad("a PNG too large to decode".into()))?;
    let mut buf = vec![0; size];
    let out = reader.next_frame(&mut buf).map_err(why)?;
    let row_bytes = out.line_size;
    let wide = depth == png::BitDepth::Sixteen;
    let mut samples = Vec::with_capacity(w as usize * h as usize * channels);
    for row in buf.chunks_exact(row_bytes).take(h as usize) {
        if wide {
            samples.extend(
                row.chunks_exact(2)
                    .take(w as usize * channels)
                    .map(|b| u16::from_be_bytes([b[0], b[1]])),
            );
        } else {
            samples.extend(
                row.iter()
                    .take(w as usize * channels)
                    .map(|&b| u16::from(b)),
            );
        }
    }
    Ok(Image {
        width: w,
        height: h,
        channels: channels as u8,
        maxval: if wide { 65_535 } else { 255 },
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_binary_pgm_with_comments_read_alike() {
        let caps = Caps::default();
        let a = Image::decode(
            b"P2\n# by hand\n3 2\n255\n0 128 255\n# row 2\n1 2 3\n",
            &caps,
        )
        .unwrap();
        let mut p5 = b"P5 3 2 255\n".to_vec();
        p5.extend_from_slice(&[0, 128, 255, 1, 2, 3]);
        let b = Image::decode(&p5, &caps).unwrap();
        assert_eq!(a, b);
        assert_eq!((a.width, a.height, a.channels, a.maxval), (3, 2, 1, 255));
        assert_eq!(a.pixel(1, 0), &[128]);
        let mut wide = b"P5 1 1 1000\n".to_vec();
        wide.extend_from_slice(&999u16.to_be_bytes());
        assert_eq!(Image::decode(&wide, &caps).unwrap().samples, vec![999]);
    }

    #[test]
    fn bad_images_are_refused_before_allocating() {
        let caps = Caps::default();
        let e = |b: &[u8]| Image::decode(b, &caps).unwrap_err().to_string();
        assert_eq!(
            e(b"P5 100000 100000 255\n"),
            "the image is 100000 x 100000 pixels; at most 16384 on a side and 67108864 in all are read"
        );
        assert_eq!(
            e(b"P5 2 2 255\n\x00\x00\x00"),
            "wrong size: the PGM header says 2 x 2 pixels (4 bytes), the data has 3 bytes"
        );
        assert_eq!(
            e(b"P2 2 2 255 0 0 0"),
            "wrong size: the PGM header says 2 x 2 pixels (4 values), the data has 3"
        );
        assert_eq!(
            e(b"P2 two 2 255"),
            "the PGM's width is \"two\", not a whole number"
        );
        assert_eq!(
            e(b"P2 1 1 255 300"),
            "PGM value #0 is \"300\", not a whole number from 0 to 255"
        );
        assert_eq!(
            e(b"GIF89a"),
            "neither a PGM (P2, P5) nor a PNG image (by its first bytes)"
        );
    }
}
