//! `reach view`: the self-contained HTML viewer, as written and as a browser draws it.
//!
//! The browser test opens the page in the system's headless Chromium (driven over the
//! DevTools pipe, `support/cdp.rs`): a screenshot at step 24 of the golden cluttered plan
//! (`tests/golden/cluttered/plan.json`, not a fresh solve) must match
//! `tests/golden/view/cluttered-step24.png` within the tolerance below, and a real key
//! press must move the robot. Without Chromium the test fails when `CI=true` (`.ci/run`
//! installs it) and is skipped, saying so, elsewhere. On a difference the screenshot and a
//! diff image (expected | actual | changed in red) are written to
//! `tests/golden-diff/view/`; to accept a change on purpose:
//!
//! ```text
//! REACH_UPDATE_GOLDEN=1 cargo test --test all view::
//! ```

#[path = "support/cdp.rs"]
mod cdp;

use crate::support::{reach_in as reach, root, text};
use reach_render::diff::{count_differing, diff_image};
use reach_render::png;
use std::path::{Path, PathBuf};

/// The step the golden screenshot shows.
const STEP: u64 = 24;
/// The viewport the screenshot is taken in (CSS pixels, device scale 1).
const VIEWPORT: (u32, u32) = (1024, 1100);
/// A pixel differs when a channel differs by more than this (anti-aliasing, font hinting).
const CHANNEL_TOLERANCE: u8 = 48;
/// At most this share of the pixels may differ (text rendered by another font build).
const MAX_DIFFERING: f64 = 0.005;
/// The size target of the cluttered viewer.
const MAX_BYTES: usize = 2 << 20;

fn golden_plan() -> PathBuf {
    root().join("tests/golden/cluttered/plan.json")
}

/// Writes the viewer of the golden cluttered plan into `dir` and returns its path.
fn write_view(dir: &Path, name: &str) -> PathBuf {
    let out = dir.join(name);
    let o = reach(
        dir,
        &[
            "view",
            golden_plan().to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).starts_with("cluttered: viewer: 98 actions, "),
        "{}",
        text(&o.stdout)
    );
    out
}

#[test]
fn the_page_is_one_deterministic_self_contained_file() {
    let d = tempfile::tempdir().unwrap();
    let a = std::fs::read(write_view(d.path(), "a.html")).unwrap();
    let b = std::fs::read(write_view(d.path(), "b.html")).unwrap();
    assert!(a == b, "the same plan gives the same bytes");
    assert!(a.len() <= MAX_BYTES, "{} bytes", a.len());
    let page = String::from_utf8(a).unwrap();
    // Nothing is fetched: no URL, no external script, style sheet, image or font.
    for banned in [
        "http:", "https:", "//cdn", "<link", " src=", "@import", "url(",
    ] {
        assert!(!page.contains(banned), "the page contains {banned:?}");
    }
    assert_eq!(page.matches("<script").count(), 2, "data and code, inline");
    // Given the same trajectory as a file, the page is the same.
    let traj = d.path().join("t.json");
    let o = reach(
        d.path(),
        &[
            "trajectory",
            golden_plan().to_str().unwrap(),
            "-o",
            traj.to_str().unwrap(),
        ],
    );
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        text(&o.stderr)
    );
    let c = d.path().join("c.html");
    let o = reach(
        d.path(),
        &[
            "view",
            golden_plan().to_str().unwrap(),
            "--trajectory",
            traj.to_str().unwrap(),
            "-o",
            c.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(std::fs::read(&c).unwrap() == page.as_bytes());
}

#[test]
fn a_trajectory_of_another_plan_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let traj = d.path().join("t.json");
    let empty10 = root().join("tests/golden/empty10/plan.json");
    let o = reach(
        d.path(),
        &[
            "trajectory",
            empty10.to_str().unwrap(),
            "-o",
            traj.to_str().unwrap(),
        ],
    );
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        text(&o.stderr)
    );
    let o = reach(
        d.path(),
        &[
            "view",
            golden_plan().to_str().unwrap(),
            "--trajectory",
            traj.to_str().unwrap(),
            "-o",
            "v.html",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("the trajectory is not of plan") && e.contains("another start"),
        "{e}"
    );
    assert!(!d.path().join("v.html").exists());
}

/// The browser, or `None` (with the reason printed) when it is absent outside CI.
fn browser_or_skip() -> Option<PathBuf> {
    match cdp::chromium() {
        Some(p) => Some(p),
        None if std::env::var("CI").is_ok_and(|v| v == "true") => panic!(
            "CI=true and no Chromium: .ci/run installs it (apt-get install chromium); \
             REACH_CHROMIUM names another binary"
        ),
        None => {
            eprintln!(
                "SKIPPED: the viewer's browser test needs Chromium (/usr/bin/chromium, \
                 `chromium` on the PATH, or REACH_CHROMIUM); install it with \
                 `apt-get install chromium`"
            );
            None
        }
    }
}

#[test]
fn headless_chromium_draws_the_page_and_a_key_press_moves_the_robot() {
    let Some(exe) = browser_or_skip() else {
        return;
    };
    let d = tempfile::tempdir().unwrap();
    let page = write_view(d.path(), "cluttered.html");
    let profile = d.path().join("profile");
    std::fs::create_dir_all(&profile).unwrap();
    let mut b = cdp::Browser::start(&exe, &profile, VIEWPORT.0, VIEWPORT.1);
    let started = std::time::Instant::now();
    b.navigate(&format!("file://{}", page.display()));
    assert_eq!(b.eval("document.documentElement.dataset.ready"), "1");
    let loaded = started.elapsed();
    let drawn_ms = b.eval("reachView.drawnMs").as_f64().unwrap();
    // A measured figure, not an assert (timings depend on the machine's load).
    eprintln!(
        "viewer of cluttered ({} bytes): load event after {:.0} ms; drawn {drawn_ms:.0} ms \
         after navigation start",
        std::fs::metadata(&page).unwrap().len(),
        loaded.as_secs_f64() * 1e3,
    );

    b.eval(&format!("reachView.step({STEP})"));
    let before = b.eval("reachView.state()");
    assert_eq!(before["step"], STEP);
    assert_eq!(before["atRest"], true);
    let shot = png::decode(&b.screenshot(), "screenshot").unwrap();
    compare_with_golden(&shot);

    // A real key press (the DevTools input domain, as a keyboard sends it).
    b.press("ArrowRight", 39);
    let after = b.eval("reachView.state()");
    assert_eq!(after["step"], STEP + 1, "{after}");
    assert_ne!(
        (&before["body"], &before["feet"]),
        (&after["body"], &after["feet"]),
        "the pose moved"
    );
    b.press("ArrowLeft", 37);
    assert_eq!(b.eval("reachView.state()"), before);
}

fn compare_with_golden(shot: &reach_render::Frame) {
    let golden = root().join("tests/golden/view/cluttered-step24.png");
    if std::env::var_os("REACH_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        std::fs::write(&golden, png::encode(shot).unwrap()).unwrap();
        return;
    }
    let expected = png::read(&golden).unwrap_or_else(|e| {
        panic!("{e}: no golden screenshot; make it with REACH_UPDATE_GOLDEN=1")
    });
    let same_size = (expected.width, expected.height) == (shot.width, shot.height);
    let differing = if same_size {
        count_differing(&expected, shot, CHANNEL_TOLERANCE)
    } else {
        u64::MAX
    };
    let total = u64::from(shot.width) * u64::from(shot.height);
    if same_size && differing as f64 <= MAX_DIFFERING * total as f64 {
        return;
    }
    let out = root().join("tests/golden-diff/view");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("cluttered-step24.png"), png::encode(shot).unwrap()).unwrap();
    if same_size {
        let diff = diff_image(&expected, shot, CHANNEL_TOLERANCE);
        std::fs::write(out.join("diff.png"), png::encode(&diff).unwrap()).unwrap();
    }
    panic!(
        "the viewer at step {STEP} differs from {}: {} (at most {:.1} % of pixels may differ by \
         more than {CHANNEL_TOLERANCE} in a channel); screenshot and diff in {}",
        golden.display(),
        if same_size {
            format!(
                "{differing} of {total} pixels ({:.2} %)",
                100.0 * differing as f64 / total as f64
            )
        } else {
            format!(
                "{}x{} drawn, {}x{} expected",
                shot.width, shot.height, expected.width, expected.height
            )
        },
        100.0 * MAX_DIFFERING,
        out.display()
    );
}
