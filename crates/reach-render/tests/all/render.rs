//! Behaviour of the renderer: determinism, the GIF's structure, atomic output, errors.

use crate::common;

use gif::DisposalMethod;
use reach_render::frame::{render_frame, MAX_SIDE};
use reach_render::output::{render_animation, Targets};
use reach_render::palette::Palette;
use reach_render::{gif_anim, png, svg, Frame, RenderError, Scene};

fn all_frames(scene: &Scene) -> Vec<Frame> {
    (0..scene.frame_count())
        .map(|i| render_frame(scene, i).expect("render"))
        .collect()
}

#[test]
fn rendering_twice_gives_identical_bytes() {
    let scene = common::scene("cluttered");
    let a = all_frames(&scene);
    let b = all_frames(&scene);
    assert_eq!(a.len(), 99);
    for (i, (fa, fb)) in a.iter().zip(&b).enumerate() {
        assert_eq!(
            png::encode(fa).unwrap(),
            png::encode(fb).unwrap(),
            "frame {i}"
        );
    }
    let t = gif_anim::Timing::default();
    assert_eq!(
        gif_anim::encode(&a, t).unwrap(),
        gif_anim::encode(&b, t).unwrap()
    );
    assert_eq!(
        svg::overview_svg(&scene).unwrap(),
        svg::overview_svg(&scene).unwrap()
    );
}

#[test]
fn consecutive_frames_differ_only_where_the_robot_moved() {
    let scene = common::scene("empty10");
    let a = render_frame(&scene, 0).unwrap();
    let b = render_frame(&scene, 1).unwrap();
    let (x0, y0, x1, y1) = gif_anim::changed_rect(&a, &b).expect("frame 1 moves a part");
    assert!(
        x1 - x0 < a.width / 2 && y1 - y0 < a.height / 2,
        "{x0} {y0} {x1} {y1}"
    );
}

/// Decodes a GIF and composites its frames (all `Keep`), giving the full picture after
/// each frame, and the delays.
fn decode(bytes: &[u8]) -> (Vec<Vec<u8>>, Vec<u16>, u16, u16) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(bytes).expect("gif header");
    let (w, h) = (dec.width(), dec.height());
    let mut canvas = vec![0u8; usize::from(w) * usize::from(h) * 4];
    let (mut pictures, mut delays) = (Vec::new(), Vec::new());
    while let Some(f) = dec.read_next_frame().expect("gif frame") {
        assert_eq!(f.dispose, DisposalMethod::Keep);
        for y in 0..usize::from(f.height) {
            for x in 0..usize::from(f.width) {
                let s = (y * usize::from(f.width) + x) * 4;
                let d = ((y + usize::from(f.top)) * usize::from(w) + x + usize::from(f.left)) * 4;
                canvas[d..d + 4].copy_from_slice(&f.buffer[s..s + 4]);
            }
        }
        pictures.push(
            canvas
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        );
        delays.push(f.delay);
    }
    (pictures, delays, w, h)
}

#[test]
fn the_gif_shows_every_frame_in_the_fixed_palette_and_holds_the_last() {
    let scene = common::scene("empty10");
    let frames = all_frames(&scene);
    let timing = gif_anim::Timing {
        frame_ms: 120,
        hold_last_ms: 2000,
    };
    let bytes = gif_anim::encode(&frames, timing).unwrap();
    let (pictures, delays, w, h) = decode(&bytes);
    assert_eq!((u32::from(w), u32::from(h)), (640, 480));
    assert_eq!(pictures.len(), frames.len());
    assert!(delays[..delays.len() - 1].iter().all(|&d| d == 12));
    assert_eq!(*delays.last().unwrap(), 200);
    // Each composited picture is its frame mapped to the nearest palette entry.
    let mut palette = Palette::new();
    let last = frames.len() - 1;
    for i in [0, 1, last / 2, last] {
        let (pic, f) = (&pictures[i], &frames[i]);
        let mapped: Vec<u8> = f
            .rgb
            .chunks_exact(3)
            .flat_map(|p| {
                let i = usize::from(palette.index_of([p[0], p[1], p[2]]));
                palette.colours()[i]
            })
            .collect();
        assert!(*pic == mapped, "frame {i} differs after compositing");
    }
    // Loops forever: the NETSCAPE2.0 application extension with a count of 0.
    let pos = bytes
        .windows(11)
        .position(|w| w == b"NETSCAPE2.0")
        .expect("loop extension");
    assert_eq!(&bytes[pos + 11..pos + 15], &[3, 1, 0, 0]);
}

#[test]
fn outputs_are_written_whole_and_leave_no_temporary_files() {
    let scene = common::scene("empty10");
    let dir = common::scratch("outputs");
    let targets = Targets {
        frames_dir: Some(dir.join("frames")),
        gif: Some(dir.join("anim.gif")),
    };
    let mut calls = 0;
    let r = render_animation(&scene, &targets, |done, total| {
        calls += 1;
        assert_eq!(total, scene.frame_count());
        assert_eq!(done, calls);
    })
    .unwrap();
    assert_eq!(r.frames, scene.frame_count());
    assert_eq!(r.frame_files.len(), r.frames);
    assert_eq!(
        std::fs::metadata(dir.join("anim.gif")).unwrap().len(),
        r.gif_bytes
    );
    let first = png::read(&dir.join("frames/0000.png")).unwrap();
    assert_eq!(first, render_frame(&scene, 0).unwrap());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .chain(std::fs::read_dir(dir.join("frames")).unwrap())
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn an_unwritable_target_is_an_io_error_naming_the_file() {
    let scene = common::scene("empty10");
    let dir = common::scratch("unwritable");
    // A file where the frames folder should be.
    std::fs::write(dir.join("frames"), b"").unwrap();
    let targets = Targets {
        frames_dir: Some(dir.join("frames")),
        gif: None,
    };
    let err = render_animation(&scene, &targets, |_, _| {}).unwrap_err();
    assert!(matches!(err, RenderError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("frames"), "{err}");
}

#[test]
fn bad_sizes_and_frame_indices_are_typed_errors() {
    let mut scene = common::scene("empty10");
    let n = scene.frame_count();
    let err = render_frame(&scene, n).unwrap_err();
    assert!(matches!(err, RenderError::NoSuchFrame { index, count } if index == n && count == n));
    scene.settings.width = 0;
    assert!(matches!(
        render_frame(&scene, 0).unwrap_err(),
        RenderError::FrameSize { width: 0, .. }
    ));
    scene.settings.width = MAX_SIDE + 1;
    assert!(svg::overview_svg(&scene).is_err());
}

#[test]
fn ghosts_are_the_subgoals_still_ahead() {
    let scene = common::scene("cluttered");
    assert_eq!(scene.ghosts(0), &scene.subgoals[..]);
    assert!(scene.ghosts(scene.frame_count() - 1).is_empty());
    assert!(scene.next_subgoal.windows(2).all(|w| w[0] <= w[1]));
    // Every subgoal is passed, in order, at a frame showing exactly that configuration.
    for (k, g) in scene.subgoals.iter().enumerate() {
        let at = scene
            .next_subgoal
            .iter()
            .position(|&n| n > k)
            .expect("reached");
        assert_eq!(scene.configs[at], *g);
    }
}

#[test]
fn the_overview_svg_shows_title_world_and_labels() {
    let scene = common::scene("cluttered");
    let s = svg::overview_svg(&scene).unwrap();
    assert!(s.starts_with("<svg"));
    assert!(s.contains("ReachBot Task Planning Solution"));
    assert!(s.contains("init") && s.contains("goal"));
    // Four obstacles in tab:blue.
    assert_eq!(s.matches("#1F77B4").count(), 4, "{}", &s[..400]);
}

#[test]
fn frames_use_the_scene_colours() {
    let scene = common::scene("cluttered");
    let f = render_frame(&scene, 0).unwrap();
    assert_eq!((f.width, f.height), (600, 600));
    assert_eq!(f.pixel(10, 10), [255, 255, 255]);
    // Inside obstacle (8,20)-(16,28), between grid lines.
    let vp = reach_render::Viewport::fit(600, 600, 40, 40, false);
    let (x, y) = vp.pixel(9.5, 21.5);
    assert_eq!(f.pixel(x as u32, y as u32), [31, 119, 180]);
    // Foot 1 of the start, cell (3, 5), in blue (away from its leg).
    let (x, y) = vp.pixel(3.2, 5.8);
    assert_eq!(f.pixel(x as u32, y as u32), [0, 0, 255]);
}

#[test]
fn anchors_of_a_sparse_world_are_dots() {
    let mut scene = common::scene("empty10");
    let f0 = render_frame(&scene, 0).unwrap();
    scene.world.anchors = Some(vec![
        reach_core::Cell::new(4, 5),
        reach_core::Cell::new(6, 2),
    ]);
    let f = render_frame(&scene, 0).unwrap();
    let vp = reach_render::Viewport::fit(640, 480, 10, 10, true);
    for (x, y) in [(4.5, 5.5), (6.5, 2.5)] {
        let (px, py) = vp.pixel(x, y);
        assert_eq!(f.pixel(px as u32, py as u32), [90, 90, 90]);
        assert_eq!(f0.pixel(px as u32, py as u32), [255, 255, 255]);
    }
}
