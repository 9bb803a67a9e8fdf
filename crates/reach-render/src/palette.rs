//! The fixed GIF palette: white plus, for each scene colour, a ramp from white towards it
//! (anti-aliased text and circle edges are blends of a colour with white). Pixels map to
//! the nearest entry; the palette never depends on the frames, so every GIF of every plan
//! uses the same one and no per-frame quantiser (NeuQuant) is needed.

use crate::style::SCENE_COLOURS;
use std::collections::HashMap;

/// Entries per ramp (white excluded, the pure colour included).
const RAMP: usize = 20;

/// A 256-entry RGB palette with a memo of nearest-entry look-ups.
#[derive(Clone, Debug)]
pub struct Palette {
    colours: Vec<[u8; 3]>,
    memo: HashMap<[u8; 3], u8>,
}

impl Default for Palette {
    fn default() -> Self {
        Self::new()
    }
}

impl Palette {
    /// The renderer's palette.
    pub fn new() -> Self {
        let mut colours = vec![[255u8; 3]];
        for c in SCENE_COLOURS {
            let c = [c.0, c.1, c.2];
            for k in 1..=RAMP {
                let t = k as f64 / RAMP as f64;
                let mix = |ch: u8| (255.0 + (f64::from(ch) - 255.0) * t).round() as u8;
                let e = [mix(c[0]), mix(c[1]), mix(c[2])];
                if !colours.contains(&e) {
                    colours.push(e);
                }
            }
        }
        // Dark greys (blends of black with grey) fill what is left.
        let mut g = 0u8;
        while colours.len() < 256 {
            if !colours.contains(&[g; 3]) {
                colours.push([g; 3]);
            }
            g = g.wrapping_add(7);
        }
        colours.truncate(256);
        Self {
            colours,
            memo: HashMap::new(),
        }
    }

    /// The palette as `r, g, b` bytes, 256 entries.
    pub fn rgb_bytes(&self) -> Vec<u8> {
        self.colours.iter().flatten().copied().collect()
    }

    /// The entries.
    pub fn colours(&self) -> &[[u8; 3]] {
        &self.colours
    }

    /// Index of the nearest entry (squared RGB distance; ties go to the lower index).
    pub fn index_of(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&i) = self.memo.get(&c) {
            return i;
        }
        let d = |e: &[u8; 3]| -> u32 {
            (0..3)
                .map(|k| {
                    let v = i32::from(e[k]) - i32::from(c[k]);
                    (v * v) as u32
                })
                .sum()
        };
        let mut best = 0usize;
        let mut best_d = u32::MAX;
        for (i, e) in self.colours.iter().enumerate() {
            let de = d(e);
            if de < best_d {
                best = i;
                best_d = de;
            }
        }
        let i = best as u8;
        self.memo.insert(c, i);
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_colours_map_exactly() {
        let mut p = Palette::new();
        assert_eq!(p.colours().len(), 256);
        assert_eq!(p.index_of([255, 255, 255]), 0);
        for c in SCENE_COLOURS {
            let i = p.index_of([c.0, c.1, c.2]);
            assert_eq!(p.colours()[usize::from(i)], [c.0, c.1, c.2]);
        }
    }

    #[test]
    fn a_blend_maps_to_its_ramp() {
        let mut p = Palette::new();
        // Half-way between white and black.
        let i = p.index_of([128, 128, 128]);
        let e = p.colours()[usize::from(i)];
        assert!(e.iter().all(|&v| (120..=136).contains(&v)), "{e:?}");
    }
}
