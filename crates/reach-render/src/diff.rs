//! Pixel comparison of two folders of frame PNGs, matched by file name.
//!
//! A frame *differs* when at least one pixel has a channel that differs by more than the
//! tolerance. Missing, extra, unreadable and wrongly sized frames are kept apart from
//! differing ones: they mean the two folders are not comparable, not that a picture changed
//! (the CLI exits 2 for them and 1 for differences).

use crate::output::write_png;
use crate::{png, Frame, RenderError};
use std::fmt;
use std::path::{Path, PathBuf};

/// Colour of changed pixels in the third panel of a diff image.
const CHANGED: [u8; 3] = [255, 0, 0];

/// How one frame compares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FrameStatus {
    /// No pixel differs beyond the tolerance.
    Same,
    /// This many pixels differ beyond the tolerance.
    Differs {
        /// Number of differing pixels.
        pixels: u64,
    },
    /// In the expected folder only.
    Missing,
    /// In the actual folder only.
    Extra,
    /// Both decode, but their sizes differ.
    SizeMismatch {
        /// Expected width and height.
        expected: (u32, u32),
        /// Actual width and height.
        actual: (u32, u32),
    },
    /// One side could not be read or decoded.
    Unreadable {
        /// The codec's or file system's message.
        message: String,
    },
}

impl FrameStatus {
    /// Whether this status makes the folders incomparable (exit 2 rather than 1).
    pub fn is_structural(&self) -> bool {
        !matches!(self, Self::Same | Self::Differs { .. })
    }
}

impl fmt::Display for FrameStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Same => write!(f, "same"),
            Self::Differs { pixels } => write!(f, "{pixels} pixels differ"),
            Self::Missing => write!(f, "missing from the actual folder"),
            Self::Extra => write!(f, "not in the expected folder"),
            Self::SizeMismatch { expected, actual } => write!(
                f,
                "size {}x{}, expected {}x{}",
                actual.0, actual.1, expected.0, expected.1
            ),
            Self::Unreadable { message } => write!(f, "unreadable: {message}"),
        }
    }
}

/// One row of a diff report.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameDiff {
    /// File name, e.g. `0012.png`.
    pub name: String,
    /// How it compares.
    pub status: FrameStatus,
    /// The diff image written for it, if it differs and an output folder was given.
    pub diff_image: Option<PathBuf>,
}

/// The comparison of two folders, rows sorted by name.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DiffReport {
    /// One row per name found in either folder.
    pub frames: Vec<FrameDiff>,
}

impl DiffReport {
    /// Rows that are not [`FrameStatus::Same`].
    pub fn problems(&self) -> impl Iterator<Item = &FrameDiff> {
        self.frames.iter().filter(|f| f.status != FrameStatus::Same)
    }

    /// Whether any frame is missing, extra, of another size or unreadable.
    pub fn any_structural(&self) -> bool {
        self.frames.iter().any(|f| f.status.is_structural())
    }

    /// Whether any frame differs beyond the tolerance.
    pub fn any_differs(&self) -> bool {
        self.frames
            .iter()
            .any(|f| matches!(f.status, FrameStatus::Differs { .. }))
    }

    /// The process exit code: 0 equal, 1 some frame differs, 2 not comparable.
    pub fn exit_code(&self) -> u8 {
        if self.any_structural() {
            2
        } else if self.any_differs() {
            1
        } else {
            0
        }
    }

    /// A plain-text table, one line per frame that is not the same, then a total line.
    pub fn table(&self) -> String {
        let mut s = String::new();
        for f in self.problems() {
            s.push_str(&format!("{:<16} {}", f.name, f.status));
            if let Some(p) = &f.diff_image {
                s.push_str(&format!("  (diff: {})", p.display()));
            }
            s.push('\n');
        }
        let bad = self.problems().count();
        s.push_str(&format!(
            "{} frames compared, {} same, {} not\n",
            self.frames.len(),
            self.frames.len() - bad,
            bad
        ));
        s
    }
}

/// Number of pixels where some channel differs by more than `tolerance`. Frames must be
/// the same size.
pub fn count_differing(a: &Frame, b: &Frame, tolerance: u8) -> u64 {
    a.rgb
        .chunks_exact(3)
        .zip(b.rgb.chunks_exact(3))
        .filter(|(p, q)| differs(p, q, tolerance))
        .count() as u64
}

fn differs(p: &[u8], q: &[u8], tolerance: u8) -> bool {
    p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > tolerance)
}

/// The diff picture: expected | actual | the expected faded, with changed pixels in red.
/// Frames must be the same size.
pub fn diff_image(expected: &Frame, actual: &Frame, tolerance: u8) -> Frame {
    let (w, h) = (expected.width as usize, expected.height as usize);
    let mut out = Frame {
        width: expected.width * 3,
        height: expected.height,
        rgb: vec![255; w * 3 * h * 3],
    };
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) * 3;
            let (p, q) = (&expected.rgb[i..i + 3], &actual.rgb[i..i + 3]);
            let row = y * w * 3 * 3;
            out.rgb[row + x * 3..row + x * 3 + 3].copy_from_slice(p);
            out.rgb[row + (w + x) * 3..row + (w + x) * 3 + 3].copy_from_slice(q);
            let third = row + (2 * w + x) * 3;
            if differs(p, q, tolerance) {
                out.rgb[third..third + 3].copy_from_slice(&CHANGED);
            } else {
                for (o, v) in out.rgb[third..third + 3].iter_mut().zip(p) {
                    *o = 255 - (255 - v) / 4;
                }
            }
        }
    }
    out
}

/// The `.png` file names in a folder, sorted.
fn png_names(dir: &Path) -> Result<Vec<String>, RenderError> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| RenderError::io(dir, e))? {
        let entry = entry.map_err(|e| RenderError::io(dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.to_ascii_lowercase().ends_with(".png") && entry.path().is_file() {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

/// The frame names two folders' comparison has a row for (the union of their `.png`
/// names, sorted): the names a diff image may be written under.
pub fn compared_names(expected: &Path, actual: &Path) -> Result<Vec<String>, RenderError> {
    let mut names = png_names(expected)?;
    names.extend(png_names(actual)?);
    names.sort();
    names.dedup();
    Ok(names)
}

/// Compares the frame PNGs of two folders by name. With `out`, writes a diff image
/// `NAME` (expected | actual | changed) there for each frame that differs. Errors only
/// when a folder cannot be listed or a diff image cannot be written; unreadable frames
/// are rows of the report.
pub fn compare_dirs(
    expected: &Path,
    actual: &Path,
    tolerance: u8,
    out: Option<&Path>,
) -> Result<DiffReport, RenderError> {
    let (exp, act) = (png_names(expected)?, png_names(actual)?);
    let mut names: Vec<&String> = exp.iter().chain(&act).collect();
    names.sort();
    names.dedup();
    let mut report = DiffReport::default();
    for name in names {
        let (in_e, in_a) = (exp.contains(name), act.contains(name));
        let mut diff_image_path = None;
        let status = if !in_a {
            FrameStatus::Missing
        } else if !in_e {
            FrameStatus::Extra
        } else {
            match (
                png::read(&expected.join(name)),
                png::read(&actual.join(name)),
            ) {
                (Err(e), _) | (_, Err(e)) => FrameStatus::Unreadable {
                    message: e.to_string(),
                },
                (Ok(e), Ok(a)) if (e.width, e.height) != (a.width, a.height) => {
                    FrameStatus::SizeMismatch {
                        expected: (e.width, e.height),
                        actual: (a.width, a.height),
                    }
                }
                (Ok(e), Ok(a)) => match count_differing(&e, &a, tolerance) {
                    0 => FrameStatus::Same,
                    pixels => {
                        if let Some(dir) = out {
                            let path = dir.join(name);
                            write_png(&path, &diff_image(&e, &a, tolerance))?;
                            diff_image_path = Some(path);
                        }
                        FrameStatus::Differs { pixels }
                    }
                },
            }
        };
        report.frames.push(FrameDiff {
            name: name.clone(),
            status,
            diff_image: diff_image_path,
        });
    }
    Ok(report)
}
