//! The folder diff: differing, missing, extra, wrongly sized and unreadable frames.

use crate::common;

use reach_render::diff::{compare_dirs, count_differing, FrameStatus};
use reach_render::output::write_png;
use reach_render::{png, Frame};
use std::path::Path;

fn frame(w: u32, h: u32, grey: u8) -> Frame {
    Frame {
        width: w,
        height: h,
        rgb: vec![grey; (w * h * 3) as usize],
    }
}

fn put(dir: &Path, name: &str, f: &Frame) {
    write_png(&dir.join(name), f).unwrap();
}

#[test]
fn identical_folders_compare_equal() {
    let d = common::scratch("diff-same");
    for side in ["a", "b"] {
        put(&d.join(side), "0000.png", &frame(4, 3, 200));
        put(&d.join(side), "0001.png", &frame(4, 3, 10));
    }
    let r = compare_dirs(&d.join("a"), &d.join("b"), 0, Some(&d.join("out"))).unwrap();
    assert_eq!(r.frames.len(), 2);
    assert!(r.frames.iter().all(|f| f.status == FrameStatus::Same));
    assert_eq!(r.exit_code(), 0);
    assert!(!d.join("out").exists());
}

#[test]
fn a_changed_pixel_is_counted_and_drawn_unless_within_tolerance() {
    let d = common::scratch("diff-pixel");
    let a = frame(4, 3, 200);
    let mut b = a.clone();
    b.rgb[(4 + 2) * 3 + 1] = 190; // pixel (2, 1), green channel, off by 10
    put(&d.join("a"), "0000.png", &a);
    put(&d.join("b"), "0000.png", &b);
    assert_eq!(count_differing(&a, &b, 0), 1);
    let r = compare_dirs(&d.join("a"), &d.join("b"), 0, Some(&d.join("out"))).unwrap();
    assert_eq!(r.frames[0].status, FrameStatus::Differs { pixels: 1 });
    assert_eq!(r.exit_code(), 1);
    let img = png::read(r.frames[0].diff_image.as_ref().unwrap()).unwrap();
    assert_eq!((img.width, img.height), (12, 3));
    assert_eq!(img.pixel(2, 1), [200, 200, 200]); // expected panel
    assert_eq!(img.pixel(4 + 2, 1), [200, 190, 200]); // actual panel
    assert_eq!(img.pixel(8 + 2, 1), [255, 0, 0]); // changed, highlighted
    assert_ne!(img.pixel(8, 0), [255, 0, 0]);
    assert!(r.table().contains("0000.png") && r.table().contains("1 pixels differ"));

    let r = compare_dirs(&d.join("a"), &d.join("b"), 10, None).unwrap();
    assert_eq!(r.exit_code(), 0);
    let r = compare_dirs(&d.join("a"), &d.join("b"), 9, None).unwrap();
    assert_eq!(r.exit_code(), 1);
}

#[test]
fn missing_extra_size_and_unreadable_frames_are_told_apart() {
    let d = common::scratch("diff-structural");
    let (a, b) = (d.join("a"), d.join("b"));
    put(&a, "0000.png", &frame(4, 3, 200));
    put(&b, "0000.png", &frame(5, 3, 200));
    put(&a, "0001.png", &frame(4, 3, 200));
    put(&b, "0002.png", &frame(4, 3, 200));
    put(&a, "0003.png", &frame(4, 3, 200));
    std::fs::write(b.join("0003.png"), b"not a png").unwrap();
    std::fs::write(b.join("notes.txt"), b"ignored").unwrap();
    let r = compare_dirs(&a, &b, 0, Some(&d.join("out"))).unwrap();
    let st: Vec<_> = r
        .frames
        .iter()
        .map(|f| (f.name.as_str(), &f.status))
        .collect();
    assert_eq!(st.len(), 4, "{st:?}");
    assert_eq!(
        st[0],
        (
            "0000.png",
            &FrameStatus::SizeMismatch {
                expected: (4, 3),
                actual: (5, 3)
            }
        )
    );
    assert_eq!(st[1], ("0001.png", &FrameStatus::Missing));
    assert_eq!(st[2], ("0002.png", &FrameStatus::Extra));
    assert!(
        matches!(st[3], ("0003.png", FrameStatus::Unreadable { message }) if message.contains("0003.png"))
    );
    assert_eq!(r.exit_code(), 2);
}

#[test]
fn a_missing_folder_is_an_error_naming_it() {
    let d = common::scratch("diff-nofolder");
    let err = compare_dirs(&d.join("nope"), &d, 0, None).unwrap_err();
    assert!(err.to_string().contains("nope"), "{err}");
}
