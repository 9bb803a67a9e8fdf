//! The catalogue of bad inputs: every case runs the binary in a fresh folder, and its exit
//! code and exact message must match `docs/errors.md`, which this test writes when run with
//! `REACH_UPDATE_DOCS=1` (look at the diff before committing it).

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// One bad input: files to lay out (and symbolic links, `name -> target`), the command's
/// arguments, its environment, and the exit code it must get.
struct Case {
    what: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    links: Vec<(&'static str, &'static str)>,
    env: Vec<(&'static str, &'static str)>,
    args: &'static [&'static str],
    code: i32,
}

impl Case {
    fn link(mut self, name: &'static str, target: &'static str) -> Self {
        self.links.push((name, target));
        self
    }

    /// An environment variable set for the command (shown in the catalogue).
    fn env(mut self, name: &'static str, value: &'static str) -> Self {
        self.env.push((name, value));
        self
    }

    /// A fault injected on purpose (`crates/reach-cli/fault.rs`; `fault-injection` builds only), to
    /// show what a bug looks like to a user.
    fn fault(mut self, name: &'static str) -> Self {
        self.env.push(("REACH_DEBUG_FAULT", name));
        self
    }
}

const GOOD: &str = r#"Scenario(
    name: "t",
    world: (width: 10, height: 10, obstacles: [(min: (4, 4), max: (6, 6))]),
    robot: (max_reach: 5.0),
    start: (body: (1, 1)),
    goal: (body: (8, 8)),
)
"#;

fn scenario(from: &str, to: &str) -> Vec<(&'static str, Vec<u8>)> {
    assert!(GOOD.contains(from), "{from}");
    vec![("s.ron", GOOD.replacen(from, to, 1).into_bytes())]
}

/// The map's YAML of [`map_world`]'s cases: a 1 m pixel per 1 m cell.
const MAP_YAML: &str = "image: m.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
    occupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// A binary PGM, all free (white), `w x h`.
fn pgm(w: usize, h: usize) -> Vec<u8> {
    let mut b = format!("P5\n{w} {h}\n255\n").into_bytes();
    b.resize(b.len() + w * h, 254);
    b
}

/// [`GOOD`] with its world read from a map: `world` in place of the rectangles, then the
/// map's files.
fn map_world(world: &str, files: Vec<(&'static str, Vec<u8>)>) -> Vec<(&'static str, Vec<u8>)> {
    let mut out = scenario(
        "(width: 10, height: 10, obstacles: [(min: (4, 4), max: (6, 6))])",
        world,
    );
    out.extend(files);
    out
}

fn good_plan() -> String {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("s.ron"),
        GOOD.replace("obstacles: [(min: (4, 4), max: (6, 6))]", "obstacles: []")
            .replace(
                "goal: (body: (8, 8)),",
                // greedy: deterministic (an anytime planner's plan depends on the clock).
                "goal: (body: (8, 8)), planner: (name: \"greedy\", inflate: 0),",
            ),
    )
    .unwrap();
    let o = run_in(d.path(), &["plan", "s.ron", "-o", "p.json"]);
    assert_eq!(o.0, 0, "{}", o.1);
    std::fs::read_to_string(d.path().join("p.json")).unwrap()
}

fn plan_edit(edit: impl Fn(&mut serde_json::Value)) -> Vec<(&'static str, Vec<u8>)> {
    let mut v: serde_json::Value = serde_json::from_str(&good_plan()).unwrap();
    // The timing varies from run to run; fix it so that error columns do not.
    v["stats"]["seconds"] = 0.into();
    edit(&mut v);
    vec![("p.json", v.to_string().into_bytes())]
}

/// The trajectory file of [`good_plan`], edited.
fn trajectory_edit(edit: impl Fn(&mut serde_json::Value)) -> Vec<(&'static str, Vec<u8>)> {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("p.json"), good_plan()).unwrap();
    let o = run_in(d.path(), &["trajectory", "p.json", "-o", "t.json"]);
    assert!(o.0 <= 1, "{}", o.1);
    let text = std::fs::read_to_string(d.path().join("t.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    edit(&mut v);
    vec![("t.json", v.to_string().into_bytes())]
}

/// A plan as a person or another tool might write it: limbs and targets only. Its second
/// step puts foot2 on the obstacle.
fn hand_written_plan() -> String {
    r#"{"format": "reachbot-plan/1", "scenario": "by-hand", "planner": "a pencil",
 "world": {"width": 10, "height": 10, "obstacles": [{"min": [4, 4], "max": [6, 6]}]},
 "robot": {"max_reach": 5.0}, "constraints": "paper",
 "start": {"feet": [[1, 3], [3, 3], [1, 1], [3, 1]], "body": [2, 2]},
 "goal": {"feet": [[1, 3], [3, 3], [1, 1], [3, 1]], "body": [2, 2]},
 "steps": [{"limb": "foot3", "to": [1, 2]}, {"limb": "foot2", "to": [4, 4]}],
 "reached_goal": false}
"#
    .to_string()
}

fn png_chunk(kind: &[u8], data: &[u8]) -> Vec<u8> {
    let mut c = (data.len() as u32).to_be_bytes().to_vec();
    c.extend_from_slice(kind);
    c.extend_from_slice(data);
    c.extend_from_slice(&crc32(&[kind, data].concat()).to_be_bytes());
    c
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A PNG whose header claims `w x h` RGB pixels, with `raw` as its (stored, uncompressed)
/// image data.
fn png(w: u32, h: u32, raw: &[u8]) -> Vec<u8> {
    let mut ihdr = w.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    // zlib stream with one stored block: header, block header, data, Adler-32.
    let mut z = vec![0x78, 0x01, 0x01];
    z.extend_from_slice(&(raw.len() as u16).to_le_bytes());
    z.extend_from_slice(&(!(raw.len() as u16)).to_le_bytes());
    z.extend_from_slice(raw);
    let (mut a, mut b) = (1u32, 0u32);
    for &x in raw {
        a = (a + u32::from(x)) % 65521;
        b = (b + a) % 65521;
    }
    z.extend_from_slice(&((b << 16) | a).to_be_bytes());
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    out.extend(png_chunk(b"IHDR", &ihdr));
    out.extend(png_chunk(b"IDAT", &z));
    out.extend(png_chunk(b"IEND", &[]));
    out
}

fn tiny_png_color(w: u32, h: u32, rgb: [u8; 3]) -> Vec<u8> {
    let row: Vec<u8> = std::iter::once(0).chain((0..w).flat_map(|_| rgb)).collect();
    png(w, h, &row.repeat(h as usize))
}

fn tiny_png(w: u32, h: u32) -> Vec<u8> {
    tiny_png_color(w, h, [255, 255, 255])
}

fn huge_png() -> Vec<u8> {
    png(100_000, 100_000, &[0; 16])
}

/// The manifests and CSVs of shards `shards` of 3 of a small suite run with `planners`,
/// laid out in folder `dir`.
fn shard_files(planners: &str, shards: &[usize], dir: &str) -> Vec<(&'static str, Vec<u8>)> {
    let d = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for i in shards {
        let shard = format!("{i}/3");
        let args = [
            "bench",
            "--gen",
            "0,3",
            "--planners",
            planners,
            "--max-expansions",
            "50000",
            "--no-timing",
            "--shard",
            &shard,
            "--out",
            "o",
        ];
        let (code, msg) = run_in(d.path(), &args);
        assert_eq!(code, 0, "{msg}");
        for ext in ["ron", "csv"] {
            let name = format!("bench.shard-{i}-of-3.{ext}");
            let bytes = std::fs::read(d.path().join("o").join(&name)).unwrap();
            files.push((&*Box::leak(format!("{dir}/{name}").into_boxed_str()), bytes));
        }
    }
    files
}

fn cases() -> Vec<Case> {
    let c = |what, files, args, code| Case {
        what,
        files,
        links: Vec::new(),
        env: Vec::new(),
        args,
        code,
    };
    let many_obstacles = {
        let list = vec!["(min: (1, 1), max: (2, 2))"; 10_001].join(", ");
        vec![(
            "s.ron",
            GOOD.replace(
                "obstacles: [(min: (4, 4), max: (6, 6))]",
                &format!("obstacles: [{list}]"),
            )
            .into_bytes(),
        )]
    };
    vec![
        c("scenario file missing", vec![], &["plan", "missing.ron"], 2),
        c(
            "scenario syntax error",
            scenario("max_reach: 5.0),", "max_reach: 5.0,"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "scenario truncated",
            vec![("s.ron", GOOD.as_bytes()[..60].to_vec())],
            &["plan", "s.ron"],
            2,
        ),
        c(
            "scenario not UTF-8",
            vec![("s.ron", vec![0xff, 0xfe, 0x00])],
            &["plan", "s.ron"],
            2,
        ),
        c(
            "scenario that is a device reporting no size (read up to the 64 MiB cap)",
            vec![],
            &["plan", "s.ron"],
            2,
        )
        .link("s.ron", "/dev/zero"),
        c(
            "scenario unknown field",
            scenario("max_reach: 5.0", "max_reach: 5.0, speed: 2"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "scenario missing field",
            scenario("    robot: (max_reach: 5.0),\n", ""),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "wrong type",
            scenario("width: 10", "width: \"ten\""),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "negative width",
            scenario("width: 10", "width: -3"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "zero height",
            scenario("height: 10", "height: 0"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "grid over the size cap",
            scenario("width: 10", "width: 100000"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "obstacle outside the grid",
            scenario("max: (6, 6)", "max: (6, 11)"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "obstacle with negative corner",
            scenario("min: (4, 4)", "min: (-2, 4)"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "empty obstacle",
            scenario("max: (6, 6)", "max: (4, 6)"),
            &["plan", "s.ron"],
            2,
        ),
        c("too many obstacles", many_obstacles, &["plan", "s.ron"], 2),
        c(
            "anchor outside the grid",
            scenario("obstacles: [", "anchors: [(20, 20)], obstacles: ["),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "zero max_reach",
            scenario("max_reach: 5.0", "max_reach: 0.0"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "negative max_reach",
            scenario("max_reach: 5.0", "max_reach: -1.5"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "huge max_reach",
            scenario("max_reach: 5.0", "max_reach: 1e9"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "NaN max_reach",
            scenario("max_reach: 5.0", "max_reach: NaN"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "wrong number of feet",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(1, 3), (3, 3)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start outside the grid (in_grid)",
            scenario("start: (body: (1, 1))", "start: (body: (0, 1))"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start on an obstacle (not_blocked)",
            scenario("start: (body: (1, 1))", "start: (body: (5, 6))"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start feet share a cell (distinct_cells)",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(1, 3), (1, 3), (1, 1), (3, 1)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start foot out of reach (reach)",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(1, 3), (9, 3), (1, 1), (3, 1)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start without tension (tension_box)",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(3, 3), (4, 3), (3, 1), (4, 1)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start leg across the body (legs_clear_of_body)",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(3, 1), (3, 3), (1, 1), (1, 3)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "start legs crossing (legs_do_not_cross)",
            scenario(
                "start: (body: (1, 1))",
                "start: (body: (2, 2), feet: [(3, 3), (1, 3), (1, 1), (3, 1)])",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "goal outside the grid (9, 9) as in the reference comment",
            scenario("goal: (body: (8, 8))", "goal: (body: (9, 9))"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "goal on an obstacle",
            scenario("goal: (body: (8, 8))", "goal: (body: (5, 6))"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "unknown planner in the file",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (name: \"magic\"),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "unknown constraint profile in the file",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), constraints: lax,",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "inflate over its cap",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (inflate: 1000),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "negative time budget",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (budget: (max_seconds: -1.0)),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "zero expansion budget",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (budget: (max_expansions: 0)),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "unknown planner flag value",
            scenario("x", "x"),
            &["plan", "s.ron", "--planner", "magic"],
            2,
        ),
        c(
            "unknown profile flag value",
            scenario("x", "x"),
            &["plan", "s.ron", "--constraints", "lax"],
            2,
        ),
        c(
            "non-numeric flag value",
            scenario("x", "x"),
            &["plan", "s.ron", "--max-expansions", "many"],
            2,
        ),
        c("unknown subcommand", vec![], &["frobnicate"], 2),
        c("missing argument", vec![], &["plan"], 2),
        c(
            "plan output with an unknown extension",
            scenario("x", "x"),
            &["plan", "s.ron", "-o", "plan.txt"],
            2,
        ),
        c(
            "plan output under a file, not a folder",
            {
                let mut f = scenario("x", "x");
                f.push(("file", b"x".to_vec()));
                f
            },
            &["plan", "s.ron", "-o", "file/plan.json"],
            2,
        ),
        c(
            "plan output folder missing",
            scenario("x", "x"),
            &["plan", "s.ron", "-o", "nowhere/plan.json"],
            2,
        ),
        c(
            "unreachable goal (no body path: a wall wider than a body move can jump)",
            scenario(
                "obstacles: [(min: (4, 4), max: (6, 6))]",
                "obstacles: [(min: (3, 0), max: (7, 10))]",
            ),
            &["plan", "s.ron"],
            1,
        ),
        c(
            "given subgoal outside the grid",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (subgoals: [(body: (2, 7)), (body: (12, 7))]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given subgoal on an obstacle",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (subgoals: [(body: (5, 5))]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given subgoal configuration breaks a rule",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (subgoals: [(body: (2, 7), feet: [(1, 8), (1, 8), (1, 6), (3, 6)])]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given subgoals end on the goal body with other feet",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (subgoals: [(body: (8, 8), feet: [(7, 9), (9, 9), (7, 7), (9, 6)])]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given subgoal with an unknown field",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (subgoals: [(body: (2, 7), stance: tailored)]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given body path not from the start",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (body_path: [(2, 2), (2, 8), (8, 8)]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given body path through an obstacle",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (body_path: [(1, 1), (5, 5), (8, 8)]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "given body path empty",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (body_path: []),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "unknown hind-foot measure",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (hind_distance: middle),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c("plan file missing", vec![], &["check", "missing.json"], 2),
        c(
            "plan file with another extension",
            vec![("p.txt", b"{}".to_vec())],
            &["check", "p.txt"],
            2,
        ),
        c(
            "plan file truncated",
            vec![(
                "p.json",
                b"{\"format\": \"reachbot-plan/1\", \"steps\": [".to_vec(),
            )],
            &["check", "p.json"],
            2,
        ),
        c(
            "plan file not JSON",
            vec![("p.json", b"GIF89a".to_vec())],
            &["check", "p.json"],
            2,
        ),
        c(
            "plan file RON syntax error",
            vec![("p.ron", b"(format: \"reachbot-plan/1\",".to_vec())],
            &["check", "p.ron"],
            2,
        ),
        c(
            "plan file that is a device reporting no size (read up to the 64 MiB cap)",
            vec![],
            &["check", "p.json"],
            2,
        )
        .link("p.json", "/dev/zero"),
        c(
            "plan file of another format",
            plan_edit(|v| v["format"] = "reachbot-plan/9".into()),
            &["check", "p.json"],
            2,
        ),
        c(
            "plan file with a wrong type",
            plan_edit(|v| v["world"]["width"] = "wide".into()),
            &["check", "p.json"],
            2,
        ),
        c(
            "plan file claiming a huge grid",
            plan_edit(|v| v["world"]["width"] = 1_000_000_000.into()),
            &["check", "p.json"],
            2,
        ),
        c(
            "plan file with an unknown limb",
            plan_edit(|v| v["steps"][0]["limb"] = "tail".into()),
            &["check", "p.json"],
            2,
        ),
        c(
            "plan with an illegal step",
            plan_edit(|v| {
                v["steps"][0]["to"] = serde_json::json!([1, 1]);
                let l = v["steps"][0]["limb"].as_str().unwrap().to_string();
                let i = ["foot1", "foot2", "foot3", "foot4"]
                    .iter()
                    .position(|f| *f == l);
                match i {
                    Some(i) => v["steps"][0]["state"]["feet"][i] = serde_json::json!([1, 1]),
                    None => v["steps"][0]["state"]["body"] = serde_json::json!([1, 1]),
                }
            }),
            &["check", "p.json"],
            1,
        ),
        c(
            "plan file with a step that has no target",
            plan_edit(|v| {
                v["steps"][0].as_object_mut().unwrap().remove("to");
            }),
            &["check", "p.json"],
            2,
        ),
        c(
            "plan without recorded states (as written by hand) with a step into an obstacle",
            vec![("p.json", hand_written_plan().into_bytes())],
            &["check", "p.json"],
            1,
        ),
        c(
            "plan with a recorded state that does not follow",
            plan_edit(|v| v["steps"][1]["state"]["body"] = serde_json::json!([0, 0])),
            &["check", "p.json"],
            1,
        ),
        c(
            "plan claiming to reach the goal when it does not",
            plan_edit(|v| {
                v["steps"].as_array_mut().unwrap().pop();
            }),
            &["check", "p.json"],
            1,
        ),
        c(
            "render: output that is not a GIF",
            scenario("x", "x"),
            &["render", "s.ron", "-o", "anim.mp4"],
            2,
        ),
        c(
            "render: frames folder under a file",
            {
                let mut f = scenario(
                    "goal: (body: (8, 8)),",
                    // greedy: deterministic (an anytime planner's plan depends on the clock).
                "goal: (body: (8, 8)), planner: (name: \"greedy\", inflate: 0),",
                );
                f.push(("file", b"x".to_vec()));
                f
            },
            &["render", "s.ron", "--frames", "file/frames"],
            2,
        ),
        c(
            "render: input that is neither plan nor scenario",
            vec![("notes.txt", b"hello".to_vec())],
            &["render", "notes.txt"],
            2,
        ),
        c(
            "render: corrupt plan file",
            vec![("p.json", b"{\"format\": 1}".to_vec())],
            &["render", "p.json"],
            2,
        ),
        c(
            "render: a .ron input that is a device reporting no size",
            vec![],
            &["render", "in.ron"],
            2,
        )
        .link("in.ron", "/dev/zero"),
        c(
            "render: frame delay out of range",
            scenario("x", "x"),
            &["render", "s.ron", "--frame-ms", "0"],
            2,
        ),
        c(
            "render: frame size over the cap",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), render: (width: 100000),",
            ),
            &["render", "s.ron"],
            2,
        ),
        c(
            "render: plan file asking for a 1 x 1 image",
            plan_edit(|v| v["render"]["height"] = 1.into()),
            &["render", "p.json", "-o", "a.gif"],
            2,
        ),
        c(
            "render: a plan with more frames than the cap",
            plan_edit(|v| {
                let s = v["steps"][0].clone();
                v["steps"] = serde_json::Value::Array(vec![s; 25_000]);
                v["reached_goal"] = false.into();
            }),
            &["render", "p.json", "-o", "a.gif"],
            2,
        ),
        c(
            "run: scenario with an illegal goal",
            scenario("goal: (body: (8, 8))", "goal: (body: (9, 9))"),
            &["run", "s.ron"],
            2,
        ),
        c(
            "internal error: a planner's plan that the checker rejects (injected fault)",
            scenario("x", "x"),
            // Time enough for `auto` to prove its plan whatever the load: the plan, and so
            // the step named, is then the same on every run.
            &["plan", "s.ron", "-o", "p.json", "--max-seconds", "60"],
            4,
        )
        .fault("reject-plan"),
        c(
            "internal error: a plan the checker rejects in a benchmark (injected fault)",
            vec![("b/.keep", Vec::new())],
            &[
                "bench",
                "--gen",
                "0,2",
                "--planners",
                "greedy",
                "--out",
                "b",
                "--no-timing",
            ],
            4,
        )
        .fault("reject-plan"),
        c(
            "internal error: a panic (injected fault)",
            scenario("x", "x"),
            &["plan", "s.ron"],
            4,
        )
        .fault("panic"),
        c(
            "diff: expected folder missing",
            vec![("a.png", tiny_png(2, 2))],
            &["diff", "nothere", "."],
            2,
        ),
        c(
            "diff: a frame missing, one extra",
            vec![
                ("e/0000.png", tiny_png(2, 2)),
                ("a/0001.png", tiny_png(2, 2)),
            ],
            &["diff", "e", "a"],
            2,
        ),
        c(
            "diff: frames of another size",
            vec![
                ("e/0000.png", tiny_png(2, 2)),
                ("a/0000.png", tiny_png(3, 2)),
            ],
            &["diff", "e", "a"],
            2,
        ),
        c(
            "diff: an unreadable frame",
            vec![
                ("e/0000.png", tiny_png(2, 2)),
                ("a/0000.png", b"not a png".to_vec()),
            ],
            &["diff", "e", "a"],
            2,
        ),
        c(
            "diff: a frame claiming a 100000 x 100000 image",
            vec![("e/0000.png", tiny_png(2, 2)), ("a/0000.png", huge_png())],
            &["diff", "e", "a"],
            2,
        ),
        c(
            "diff: pixels differ beyond the tolerance",
            vec![
                ("e/0000.png", tiny_png(2, 2)),
                ("a/0000.png", tiny_png_color(2, 2, [0, 0, 255])),
            ],
            &["diff", "e", "a"],
            1,
        ),
        c(
            "gen: non-numeric seed",
            vec![],
            &["gen", "--seed", "x", "--out", "maps"],
            2,
        ),
        c(
            "gen: output folder under a file",
            vec![("file", b"x".to_vec())],
            &["gen", "--seed", "1", "--out", "file/maps"],
            2,
        ),
        c(
            "gen: obstacle sizes the wrong way round",
            vec![],
            &[
                "gen",
                "--seed",
                "1",
                "--out",
                "maps",
                "--min-size",
                "9",
                "--max-size",
                "3",
            ],
            2,
        ),
        c(
            "gen: anchor density above 1",
            vec![],
            &[
                "gen",
                "--seed",
                "1",
                "--out",
                "maps",
                "--anchor-density",
                "1.5",
            ],
            2,
        ),
        c(
            "bench: --shard slurm outside a Slurm job array",
            vec![],
            &["bench", "--gen", "0,4", "--shard", "slurm"],
            2,
        ),
        c(
            "bench: --shard slurm in a stepped job array (sbatch --array=0-9:2)",
            vec![],
            &["bench", "--gen", "0,4", "--shard", "slurm"],
            2,
        )
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "5")
        .env("SLURM_ARRAY_TASK_MIN", "0")
        .env("SLURM_ARRAY_TASK_MAX", "8")
        .env("SLURM_ARRAY_TASK_STEP", "2"),
        c(
            "bench: --shard slurm in a job array with gaps (a rerun, sbatch --array=17,63)",
            vec![],
            &["bench", "--gen", "0,4", "--shard", "slurm"],
            2,
        )
        .env("SLURM_ARRAY_TASK_ID", "17")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .env("SLURM_ARRAY_TASK_MIN", "17")
        .env("SLURM_ARRAY_TASK_MAX", "63"),
        c(
            "bench: --shard slurm/N@B with an array index outside the study",
            vec![],
            &["bench", "--gen", "0,4", "--shard", "slurm/4@1"],
            2,
        )
        .env("SLURM_ARRAY_TASK_ID", "5"),
        c(
            "bench merge: a shard missing",
            shard_files("greedy", &[1, 3], "s"),
            &["bench", "merge", "s", "--out", "m"],
            2,
        ),
        c(
            "bench merge: a shard there twice",
            [shard_files("greedy", &[1, 2, 3], "a"), shard_files("greedy", &[2], "b")].concat(),
            &["bench", "merge", "a", "b", "--out", "m"],
            2,
        ),
        c(
            "bench merge: shards of suites run with other settings",
            [shard_files("greedy", &[1, 2], "a"), shard_files("greedy-recover", &[3], "b")].concat(),
            &["bench", "merge", "a", "b", "--out", "m"],
            2,
        ),
        c(
            "bench --vary: a field the robot does not have",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "robot.masss=5,10.4"],
            2,
        ),
        c(
            "bench --vary: a value the field does not take (a negative mass)",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "robot.mass=5,-10.4"],
            2,
        ),
        c(
            "bench --vary: a value of the wrong type",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "robot.gravity=-3.71"],
            2,
        ),
        c(
            "bench --vary: tuple values with a bracket not closed",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "robot.gravity=(0.0,-1.0),(0.0,-3.71"],
            2,
        ),
        c(
            "bench --vary: a field outside the robot and the world",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "planner.name=astar"],
            2,
        ),
        c(
            "bench --vary: more scenario runs than a suite holds",
            vec![],
            &["bench", "--gen", "0,60000", "--vary", "robot.mass=1,2"],
            2,
        ),
        c(
            "bench --vary: one field varied twice",
            vec![],
            &["bench", "--gen", "0,1", "--vary", "robot.mass=5", "--vary", "robot.mass=10"],
            2,
        ),
        c(
            "bench merge: a folder without shards",
            vec![("a/bench.csv", b"scenario\n".to_vec())],
            &["bench", "merge", "a", "--out", "m"],
            2,
        ),
        c(
            "robot: boom_max shorter than the longest leg within reach",
            scenario("max_reach: 5.0", "max_reach: 5.0, boom_max: 4.0"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: boom_min of 0",
            scenario("max_reach: 5.0", "max_reach: 5.0, boom_min: 0.0"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: negative extension speed",
            scenario("max_reach: 5.0", "max_reach: 5.0, extend_speed: -0.5"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: tension_max below tension_min",
            scenario(
                "max_reach: 5.0",
                "max_reach: 5.0, tension_min: 2.0, tension_max: 1.0",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: a load that is not finite",
            scenario("max_reach: 5.0", "max_reach: 5.0, load: (0.0, inf)"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: a negative mass",
            scenario("max_reach: 5.0", "max_reach: 5.0, mass: -10.4"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: gravity that is not a number",
            scenario("max_reach: 5.0", "max_reach: 5.0, mass: 10.4, gravity: (0.0, NaN)"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: gravity beyond 100 m/s^2",
            scenario("max_reach: 5.0", "max_reach: 5.0, gravity: (0.0, -371.0)"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "world: a grasp strength with a standard deviation of 0",
            scenario("width: 10, height: 10,", "width: 10, height: 10, grasp: (sd: 0.0),"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "world: a negative mean grasp strength",
            scenario("width: 10, height: 10,", "width: 10, height: 10, grasp: (mean: -5.0),"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "world: a grasp override outside the grid",
            scenario(
                "width: 10, height: 10,",
                "width: 10, height: 10, grasp: (cells: [(cell: (12, 3), mean: 20.0, sd: 4.0)]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "world: a cell's grasp given twice",
            scenario(
                "width: 10, height: 10,",
                "width: 10, height: 10, grasp: (cells: [(cell: (2, 3), mean: 20.0, sd: 4.0), (cell: (2, 3), mean: 9.0, sd: 1.0)]),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "robot: a misspelt field",
            scenario("max_reach: 5.0", "max_reach: 5.0, extend_sped: 0.4"),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "plan file: a robot whose grasp takes negative time",
            plan_edit(|v| v["robot"]["grasp_s"] = (-1.0).into()),
            &["check", "p.json"],
            2,
        ),
        c(
            "render: smooth animation at 0 fps",
            scenario("x", "x"),
            &["render", "s.ron", "--smooth", "--fps", "0"],
            2,
        ),
        c(
            "run: smooth animation at 51 fps",
            scenario("x", "x"),
            &["run", "s.ron", "--smooth", "--fps", "51"],
            2,
        ),
        c(
            "render: smooth animation at a negative speed",
            scenario("x", "x"),
            &["render", "s.ron", "--smooth", "--speed", "-2"],
            2,
        ),
        c(
            "render: --fps without --smooth",
            scenario("x", "x"),
            &["render", "s.ron", "--fps", "10"],
            2,
        ),
        c(
            "render: --frame-ms with --smooth",
            scenario("x", "x"),
            &["render", "s.ron", "--smooth", "--frame-ms", "40"],
            2,
        ),
        c(
            "render: smooth animation with more frames than the cap",
            scenario("x", "x"),
            &["render", "s.ron", "--smooth", "--speed", "0.001", "--max-seconds", "60"],
            2,
        ),
        c(
            "map: the map's YAML missing",
            map_world("(map: \"m.yaml\")", vec![]),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: the map's image missing",
            map_world("(map: \"m.yaml\")", vec![("m.yaml", MAP_YAML.into())]),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: image data shorter than its header says",
            map_world(
                "(map: \"m.yaml\")",
                vec![("m.yaml", MAP_YAML.into()), ("m.pgm", {
                    let mut p = pgm(10, 10);
                    p.truncate(p.len() - 7);
                    p
                })],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: a 100,000 x 100,000 image header",
            map_world(
                "(map: \"m.yaml\")",
                vec![
                    ("m.yaml", MAP_YAML.into()),
                    ("m.pgm", b"P5\n100000 100000\n255\n".to_vec()),
                ],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: thresholds out of order",
            map_world(
                "(map: \"m.yaml\")",
                vec![
                    ("m.yaml", MAP_YAML.replace("0.196", "0.7").into()),
                    ("m.pgm", pgm(10, 10)),
                ],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: a resolution that is not a number",
            map_world(
                "(map: \"m.yaml\")",
                vec![
                    ("m.yaml", MAP_YAML.replace("1.0\n", "fine\n").into()),
                    ("m.pgm", pgm(10, 10)),
                ],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: an unknown key in the map's YAML",
            map_world(
                "(map: \"m.yaml\")",
                vec![
                    ("m.yaml", format!("{MAP_YAML}colour: red\n").into()),
                    ("m.pgm", pgm(10, 10)),
                ],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: a cell that is not a whole number of pixels",
            map_world(
                "(map: \"m.yaml\", cell_m: 1.5)",
                vec![("m.yaml", MAP_YAML.into()), ("m.pgm", pgm(10, 10))],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: more cells a side than the grid cap",
            map_world(
                "(map: \"m.yaml\")",
                vec![
                    ("m.yaml", MAP_YAML.replace("1.0\n", "0.5\n").into()),
                    ("m.pgm", pgm(2100, 10)),
                ],
            ),
            &["plan", "s.ron", "--planner", "greedy"],
            2,
        ),
        c(
            "map: a map and rectangles in one world",
            map_world(
                "(map: \"m.yaml\", width: 10)",
                vec![("m.yaml", MAP_YAML.into()), ("m.pgm", pgm(10, 10))],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "map: an anchor image of another size than the map's",
            map_world(
                "(map: \"m.yaml\", anchor_image: \"a.pgm\")",
                vec![
                    ("m.yaml", MAP_YAML.into()),
                    ("m.pgm", pgm(10, 10)),
                    ("a.pgm", pgm(10, 9)),
                ],
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "trajectory: output neither .json nor .csv",
            plan_edit(|_| {}),
            &["trajectory", "p.json", "-o", "t.txt"],
            2,
        ),
        c(
            "trajectory: sampling rate 0",
            plan_edit(|_| {}),
            &["trajectory", "p.json", "--rate", "0"],
            2,
        ),
        c(
            "trajectory: negative sampling rate",
            plan_edit(|_| {}),
            &["trajectory", "p.json", "--rate", "-10"],
            2,
        ),
        c(
            "trajectory: a plan with no actions (a planner out of budget before its first move)",
            plan_edit(|v| {
                v["steps"] = serde_json::json!([]);
                v["reached_goal"] = false.into();
                v["status"] = "budget_exhausted".into();
            }),
            &["trajectory", "p.json"],
            1,
        ),
        c(
            "trajectory: plan file missing",
            vec![],
            &["trajectory", "missing.json"],
            2,
        ),
        c(
            "check: trajectory file missing",
            vec![],
            &["check", "--trajectory", "missing.json"],
            2,
        ),
        c(
            "check: trajectory file that is not JSON",
            vec![("t.json", b"samples: []".to_vec())],
            &["check", "--trajectory", "t.json"],
            2,
        ),
        c(
            "check: trajectory file of another format version",
            trajectory_edit(|v| v["format"] = "reachbot-trajectory/0".into()),
            &["check", "--trajectory", "t.json"],
            2,
        ),
        c(
            "view: a trajectory of another plan",
            [
                plan_edit(|_| {}),
                trajectory_edit(|v| v["start"]["body"] = serde_json::json!([0, 0])),
            ]
            .concat(),
            &["view", "p.json", "--trajectory", "t.json", "-o", "v.html"],
            2,
        ),
        c(
            "view: trajectory file missing",
            plan_edit(|_| {}),
            &["view", "p.json", "--trajectory", "missing.json", "-o", "v.html"],
            2,
        ),
        c(
            "check: neither a plan nor a trajectory",
            vec![],
            &["check"],
            2,
        ),
        c(
            "objective time for a planner that cannot minimise it",
            scenario("x", "x"),
            &["plan", "s.ron", "--planner", "greedy", "--objective", "time"],
            2,
        ),
        c(
            "objective time in the file for bfs",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (name: \"bfs\", objective: time),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "objective time with a depth limit",
            scenario("x", "x"),
            &["plan", "s.ron", "--planner", "astar", "--objective", "time", "--max-depth", "5"],
            2,
        ),
        c(
            "objective risk for a planner that cannot maximise success",
            scenario("x", "x"),
            &["plan", "s.ron", "--planner", "bfs", "--objective", "risk"],
            2,
        ),
        c(
            "min-success above 1",
            scenario("x", "x"),
            &["plan", "s.ron", "--min-success", "1.5"],
            2,
        ),
        c(
            "min-success below 0",
            scenario("x", "x"),
            &["plan", "s.ron", "--min-success=-0.1"],
            2,
        ),
        c(
            "min-success NaN",
            scenario("x", "x"),
            &["plan", "s.ron", "--min-success", "NaN"],
            2,
        ),
        c(
            "min_success in the file above 1",
            scenario(
                "goal: (body: (8, 8)),",
                "goal: (body: (8, 8)), planner: (min_success: 2.0),",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "unknown objective flag value",
            scenario("x", "x"),
            &["plan", "s.ron", "--objective", "speed"],
            2,
        ),
        c(
            "two stations of one name",
            scenario(
                "obstacles: [(min: (4, 4), max: (6, 6))]",
                "obstacles: [(min: (4, 4), max: (6, 6))], stations: [(name: \"a\", body: (1, 1)), (name: \"a\", body: (8, 8))]",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "a station the robot cannot stand at",
            scenario(
                "obstacles: [(min: (4, 4), max: (6, 6))]",
                "obstacles: [(min: (4, 4), max: (6, 6))], stations: [(name: \"rack\", body: (5, 5))]",
            ),
            &["plan", "s.ron"],
            2,
        ),
        c(
            "library build with fewer than two stations",
            scenario("x", "x"),
            &["library", "build", "s.ron", "-o", "s.lib"],
            2,
        ),
        c(
            "library file truncated",
            {
                let mut f = scenario("x", "x");
                f.push((
                    "s.lib",
                    b"reachbot-library/1 bytes=100 fnv1a64=0000000000000000\n{}".to_vec(),
                ));
                f
            },
            &["plan", "s.ron", "--library", "s.lib"],
            2,
        ),
        c(
            "library file of another format",
            {
                let mut f = scenario("x", "x");
                f.push(("s.lib", b"reachbot-plan/1\n{}".to_vec()));
                f
            },
            &["plan", "s.ron", "--library", "s.lib"],
            2,
        ),
        c(
            "simulate a plan that does not reach its goal",
            vec![(
                "p.json",
                good_plan()
                    .replace("\"reached_goal\": true", "\"reached_goal\": false")
                    .into_bytes(),
            )],
            &["simulate", "p.json", "--trials", "5", "--out", "sim"],
            2,
        ),
    ]
}

fn run_in(dir: &Path, args: &[&str]) -> (i32, String) {
    run_with(dir, args, &[])
}

fn run_with(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> (i32, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_reach"));
    // Only the case's own Slurm variables (a test run inside a Slurm job has others).
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") {
            command.env_remove(k);
        }
    }
    let o = command
        .args(args)
        .envs(env.iter().copied())
        .current_dir(dir)
        .output()
        .unwrap();
    let mut msg = String::from_utf8_lossy(&o.stderr).into_owned();
    if msg.is_empty() {
        msg = String::from_utf8_lossy(&o.stdout).into_owned();
    }
    (
        o.status.code().unwrap_or(-1),
        without_timing(msg.trim_end()),
    )
}

/// Summary lines end in ", T ms": the one figure that changes from run to run.
fn without_timing(msg: &str) -> String {
    match msg
        .strip_suffix(" ms")
        .and_then(|m| m.rfind(", ").map(|i| &m[..i]))
    {
        Some(head) if !msg.contains('\n') => format!("{head}, T ms"),
        _ => msg.to_string(),
    }
}

fn render(rows: &[(usize, &Case, i32, String)]) -> String {
    let mut s = String::from(
        "# Bad inputs and what they get\n\n\
         Generated by `tests/all/errors.rs` (`REACH_UPDATE_DOCS=1 cargo test --test all errors::` rewrites it);\n\
         the test fails when any message or exit code here changes. Each command runs in a folder\n\
         holding only the files the case lays out. Exit codes: 0 success, 1 no plan or invalid plan,\n\
         2 bad input or usage, 3 budget exhausted, 4 internal error (a bug in `reach`: a plan the\n\
         checker rejects, or a panic), 5 the machine refused (disk or quota full, permission\n\
         denied, a read-only folder, the output set locked by another run: the outputs under their\n\
         final names are left as they were; `tests/all/faults.rs`). The internal errors below are injected on purpose with\n\
         `REACH_DEBUG_FAULT`, which only builds with the `fault-injection` feature obey. Ctrl-C (SIGINT) while planning is not\n\
         an error: the search stops and the best plan so far is written; the exit code is the one\n\
         a budget gives (`auto` with its plan 0, a planner with none 3, limit `cancelled`, and\n\
         then `-o` writes nothing and leaves an earlier plan as it was); a second\n\
         Ctrl-C, or one outside planning, ends the process with 130 (`tests/all/auto_cli.rs`).\n\n",
    );
    for (i, case, code, msg) in rows {
        let _ = writeln!(
            s,
            "## {i}. {}\n\n`{}reach {}` exits {code}:\n\n```\n{msg}\n```\n",
            case.what,
            case.env
                .iter()
                .filter(|(k, _)| *k != "REACH_DEBUG_FAULT")
                .map(|(k, v)| format!("{k}={v} "))
                .collect::<String>(),
            case.args.join(" ")
        );
    }
    s
}

// The catalogue shows injected faults, which only `fault-injection` builds of the binary obey.
#[cfg_attr(
    not(feature = "fault-injection"),
    ignore = "the internal-error cases need --features fault-injection"
)]
#[cfg(unix)]
#[test]
fn catalogue_of_bad_inputs_matches_the_docs() {
    let cases = cases();
    assert!(cases.len() >= 30);
    let mut rows = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let d = tempfile::tempdir().unwrap();
        for (name, body) in &case.files {
            let p = d.path().join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, body).unwrap();
        }
        for (name, target) in &case.links {
            std::os::unix::fs::symlink(target, d.path().join(name)).unwrap();
        }
        let (code, msg) = run_with(d.path(), case.args, &case.env);
        assert_eq!(
            code,
            case.code,
            "case {} ({}): exit {code}: {msg}",
            i + 1,
            case.what
        );
        assert!(
            !msg.contains("panicked") && !msg.contains("RUST_BACKTRACE"),
            "case {}: {msg}",
            i + 1
        );
        // Nothing but the laid-out files and an explicitly valid output may be left behind.
        let left: Vec<_> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        for f in &left {
            assert!(
                case.files
                    .iter()
                    .any(|(n, _)| n == f || n.starts_with(&format!("{f}/")))
                    || case.links.iter().any(|(n, _)| n == f),
                "case {}: left {f} behind",
                i + 1
            );
        }
        rows.push((i + 1, case, code, msg));
    }
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/errors.md");
    let doc = render(&rows);
    if std::env::var_os("REACH_UPDATE_DOCS").is_some() {
        std::fs::write(&doc_path, &doc).unwrap();
    }
    let committed = std::fs::read_to_string(&doc_path).unwrap_or_default();
    assert!(
        committed == doc,
        "docs/errors.md is out of date: run with REACH_UPDATE_DOCS=1 and review the diff"
    );
}
