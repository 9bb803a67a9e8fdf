//! Writing frames, GIFs and figures to disk, each file atomically
//! ([`reach_core::write_atomic`]): an interrupted run never leaves a truncated
//! file where a good one was.

use crate::gif_anim::{GifWriter, Timing};
use crate::{frame, png, svg, Frame, RenderError, Scene};
use reach_core::write_atomic;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// File name of frame `i` in a frames folder: `0000.png`, `0001.png`, ...
pub fn frame_name(i: usize) -> String {
    format!("{i:04}.png")
}

/// Writes `bytes` to `path` atomically, creating its folder.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))?;
    }
    write_atomic(path, bytes).map_err(|e| RenderError::io(path, e))
}

/// Writes a frame as a PNG file.
pub fn write_png(path: &Path, frame: &Frame) -> Result<(), RenderError> {
    write_file(path, &png::encode(frame)?)
}

/// Writes the scene's overview figure as an SVG file.
pub fn write_svg(path: &Path, scene: &Scene) -> Result<(), RenderError> {
    write_file(path, svg::overview_svg(scene)?.as_bytes())
}

/// The GIF timing a scene's settings ask for.
pub fn timing(scene: &Scene) -> Timing {
    Timing {
        frame_ms: scene.settings.frame_ms,
        hold_last_ms: scene.settings.hold_last_ms,
    }
}

/// What to write for an animation; `None` skips that output.
#[derive(Clone, Debug, Default)]
pub struct Targets {
    /// Folder for `0000.png ...`.
    pub frames_dir: Option<PathBuf>,
    /// The animated GIF.
    pub gif: Option<PathBuf>,
}

/// What [`render_animation`] made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rendered {
    /// Number of frames drawn.
    pub frames: usize,
    /// Size of the GIF in bytes (0 when none was asked for).
    pub gif_bytes: u64,
    /// Frame PNGs written, in order.
    pub frame_files: Vec<PathBuf>,
}

/// Threads encoding and writing frame PNGs: each atomic write waits for its `fsync`, so a
/// few writers overlap those waits while the calling thread draws.
const WRITERS: usize = 3;

/// Draws every frame of the scene once, writing the PNGs and the GIF asked for.
/// `progress(done, total)` is called after each frame is drawn.
///
/// Frames are drawn and added to the GIF on the calling thread while three threads
/// encode and write the PNGs, so both cores of a small machine are used and the disk
/// flushes overlap. The first error of any thread is returned.
pub fn render_animation(
    scene: &Scene,
    targets: &Targets,
    progress: impl FnMut(usize, usize),
) -> Result<Rendered, RenderError> {
    let total = scene.frame_count();
    let max = reach_core::MAX_FRAMES;
    if total > max {
        return Err(RenderError::TooManyFrames { count: total, max });
    }
    let size = (scene.settings.width, scene.settings.height);
    render_frames(
        total,
        size,
        timing(scene),
        targets,
        |i, buf| frame::render_frame_into(scene, i, buf),
        progress,
    )
}

/// Draws `total` frames of `size` pixels with `draw(i, buffer)`, writing the PNGs and the
/// GIF asked for, as [`render_animation`] describes; every animation goes through here.
pub(crate) fn render_frames(
    total: usize,
    size: (u32, u32),
    timing: Timing,
    targets: &Targets,
    mut draw: impl FnMut(usize, &mut Frame) -> Result<(), RenderError>,
    mut progress: impl FnMut(usize, usize),
) -> Result<Rendered, RenderError> {
    let mut buf = Frame::blank(size.0, size.1)?;
    let mut gif = match &targets.gif {
        Some(_) => Some(GifWriter::new(Vec::new(), buf.width, buf.height, timing)?),
        None => None,
    };
    if let Some(dir) = &targets.frames_dir {
        std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))?;
    }
    let frames_dir = targets.frames_dir.as_deref();
    let failed = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::sync_channel::<(usize, Frame)>(2 * WRITERS);
    let rx = Mutex::new(rx);
    let (drawn, written) = std::thread::scope(|s| {
        let writers: Vec<_> = match frames_dir {
            None => Vec::new(),
            Some(dir) => (0..WRITERS)
                .map(|_| {
                    let (rx, failed) = (&rx, &failed);
                    s.spawn(move || -> Result<Vec<(usize, PathBuf)>, RenderError> {
                        let mut files = Vec::new();
                        loop {
                            // The lock is held only while taking the next frame.
                            let next = rx.lock().map(|r| r.recv());
                            let Ok(Ok((i, frame))) = next else {
                                return Ok(files);
                            };
                            let path = dir.join(frame_name(i));
                            let written = png::encode(&frame).and_then(|bytes| {
                                write_atomic(&path, &bytes).map_err(|e| RenderError::io(&path, e))
                            });
                            if let Err(e) = written {
                                failed.store(true, Ordering::Relaxed);
                                return Err(e);
                            }
                            files.push((i, path));
                        }
                    })
                })
                .collect(),
        };
        let drawn = (|| -> Result<(), RenderError> {
            for i in 0..total {
                // A writer failed: stop; its error is reported below.
                if failed.load(Ordering::Relaxed) {
                    break;
                }
                draw(i, &mut buf)?;
                if !writers.is_empty() && tx.send((i, buf.clone())).is_err() {
                    break;
                }
                if let Some(g) = &mut gif {
                    g.push(&buf)?;
                }
                progress(i + 1, total);
            }
            Ok(())
        })();
        drop(tx);
        let mut written: Result<Vec<(usize, PathBuf)>, RenderError> = Ok(Vec::new());
        for w in writers {
            let r = w.join().unwrap_or_else(|_| {
                Err(RenderError::Draw("a frame writer thread panicked".into()))
            });
            match (&mut written, r) {
                (Ok(all), Ok(files)) => all.extend(files),
                (Ok(_), Err(e)) => written = Err(e),
                (Err(_), _) => {}
            }
        }
        (drawn, written)
    });
    let mut written = written?;
    written.sort();
    let frame_files = written.into_iter().map(|(_, p)| p).collect();
    drawn?;
    let mut gif_bytes = 0;
    if let (Some(g), Some(path)) = (gif, &targets.gif) {
        let bytes = g.finish()?;
        gif_bytes = bytes.len() as u64;
        write_file(path, &bytes)?;
    }
    Ok(Rendered {
        frames: total,
        gif_bytes,
        frame_files,
    })
}
