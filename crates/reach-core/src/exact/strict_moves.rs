//! The strict back end of [`super::moves::MoveGen`] (which chooses it for the `strict`
//! profile where `MoveGen::fast_backend_sound` holds), with its contract: exactly the moves `Profile::strict().check_move`
//! accepts (verified move by move on random walks in worlds with obstacles by the test at
//! the end of this file).
//!
//! Where the generic path calls the whole profile on every candidate cell (about 300 calls
//! an expansion, most of the time in the equilibrium test and the exact sweep), this one
//! - decides the translation-invariant rules (distinct cells, reach, legs clear of the
//!   body, legs uncrossed) from the paper fast path's offset tables ([`ShapeTables`]);
//! - tests `support` once per foot (it depends only on the three other legs, not on where
//!   the lifted foot goes) and positive spanning on the tabulated leg directions, with the
//!   statics' own tests (`model::statics`); under a load, the load rules of `rules::load`
//!   instead (the same calls the rules make);
//! - tabulates "leg i at offset o clears every obstacle" per body cell, lazily;
//! - decides a body move's sweep with the rule's own verdict-only entry
//!   (`rules::translation_legal`, in `i64`: the rule reports the earliest failure and its
//!   cause, a planner only needs the verdict).
//!
//! All of its geometry is the model's one exact geometry (`model::geometry`).

use super::moves::{moved_offsets, skip_bit, MoveGen};
use super::offset_tables::ShapeTables;
use super::packing::{Node, Packing};
use crate::model::geometry::{centre, corner, segment_enters_open_rect, shoulder, Segment, P2};
use crate::model::statics::{admit_equilibrium, positively_span};
use crate::model::CORNER_OFFSETS;
use crate::problem::Problem;
use crate::rules::load::{unit, F2};
use crate::rules::{translation_legal, Loading};
use crate::{Cell, Limb};
use std::cell::OnceCell;

/// The strict generator of one problem.
#[derive(Debug)]
pub struct StrictMoves<'a> {
    _problem: &'a Problem,
    pk: Packing,
    t: ShapeTables,
    /// Doubled leg direction per foot and offset index.
    dir: [Vec<P2>; 4],
    /// Its unit vector, for the four-boom tension check (`rules::load`): tabulated, the
    /// check at reach 7 spent 40% of its time in `hypot`.
    unit: [Vec<F2>; 4],
    /// Per foot, the offsets within reach whose leg clears the body.
    cands: [Vec<u32>; 4],
    width: i32,
    height: i32,
    body_free: Vec<bool>,
    foot_free: Vec<bool>,
    /// Doubled obstacle corners.
    obstacles: Vec<(P2, P2)>,
    /// Per body cell, the offsets a foot may stand on (lazy): its cell in the grid and
    /// graspable, its leg clear of the body and of every obstacle. A bit set over the
    /// offsets per foot, foot `f`'s in words `f * words..(f + 1) * words`.
    leg_clear: Vec<OnceCell<Box<[u64]>>>,
    /// Words of one foot's bit set over the offsets.
    words: usize,
    window: Option<(Cell, Cell)>,
    /// The load on the body, when there is one: then the tension rules are the load's
    /// (`rules::load`), decided on the configuration itself, not force closure.
    load: Option<Loading>,
    /// What four gripping booms must hold (stances, body moves): the load, or zero within
    /// the tension limits ([`Loading::four_booms`]).
    four: Option<Loading>,
    /// Its safety margin ([`Loading::eps`]), kept.
    four_eps: f64,
}

fn strict_profile(problem: &Problem) -> bool {
    let s: Vec<&str> = problem.profile.state_rules().map(|r| r.name()).collect();
    let m: Vec<&str> = problem.profile.motion_rules().map(|r| r.name()).collect();
    s == [
        "in_grid",
        "not_blocked",
        "on_anchors",
        "distinct_cells",
        "reach",
        "tension_equilibrium",
        "legs_clear_of_body",
        "legs_do_not_cross",
        "legs_clear_of_obstacles",
    ] && m == ["support", "body_translation"]
}

impl<'a> StrictMoves<'a> {
    /// The generator, or `None` when the problem's profile is not exactly `strict` or the
    /// offset tables do not fit ([`ShapeTables::new`]: up to 4,096 offsets, a reach of 31
    /// cells; the packing stops first on large grids).
    pub fn new(problem: &'a Problem, pk: Packing) -> Option<Self> {
        if !strict_profile(problem) || !MoveGen::fast_backend_sound(problem) {
            return None;
        }
        let env = &problem.env;
        let t = ShapeTables::new(pk, env.reach_sq())?;
        let n = pk.offsets();
        let dir: [Vec<P2>; 4] = std::array::from_fn(|f| {
            let (cx, cy) = CORNER_OFFSETS[f];
            (0..n as u32)
                .map(|o| {
                    let (dx, dy) = pk.offset(o);
                    P2::new(
                        i64::from(2 * dx + 1 - 2 * cx),
                        i64::from(2 * dy + 1 - 2 * cy),
                    )
                })
                .collect()
        });
        let unit = std::array::from_fn(|f| dir[f].iter().map(|&d| unit(d)).collect());
        let cands = std::array::from_fn(|f| {
            t.disc
                .iter()
                .copied()
                .filter(|&o| t.plus_ok(f, o))
                .collect()
        });
        let (w, h) = (env.world().width, env.world().height);
        let mut body_free = Vec::with_capacity((w * h) as usize);
        let mut foot_free = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let c = Cell::new(x, y);
                body_free.push(!env.blocked(c));
                foot_free.push(!env.blocked(c) && env.graspable(c));
            }
        }
        let obstacles = env
            .world()
            .obstacles
            .iter()
            .map(|o| (o.lo2(), o.hi2()))
            .collect();
        Some(Self {
            _problem: problem,
            pk,
            t,
            dir,
            unit,
            cands,
            width: w,
            height: h,
            body_free,
            foot_free,
            obstacles,
            leg_clear: (0..w * h).map(|_| OnceCell::new()).collect(),
            words: n.div_ceil(64),
            window: None,
            load: Loading::of(env),
            four: Loading::four_booms(env),
            four_eps: Loading::four_booms(env).map_or(0.0, |ld| ld.eps()),
        })
    }

    /// The `tension_equilibrium` rule on the stance with feet at offsets `o`, whose doubled
    /// leg directions are `v`: positive spanning without a load, the load held with one.
    fn stance_holds(&self, v: &[P2; 4], o: &[u32; 4]) -> bool {
        (self.load.is_some() || positively_span(v))
            && self.four.is_none_or(|ld| {
                let u = std::array::from_fn(|f| self.unit[f][o[f] as usize]);
                ld.holds_units(&u, self.four_eps)
            })
    }

    /// Keeps the body inside the closed rectangle `lo..=hi`.
    pub fn set_window(&mut self, window: Option<(Cell, Cell)>) {
        self.window = window;
    }

    fn inside(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && c.x < self.width && c.y < self.height
    }

    fn idx(&self, c: Cell) -> usize {
        (c.y * self.width + c.x) as usize
    }

    fn leg_clear(&self, b: Cell) -> &[u64] {
        self.leg_clear[self.idx(b)].get_or_init(|| {
            let mut m = vec![0u64; 4 * self.words];
            for f in 0..4 {
                for &o in &self.cands[f] {
                    let (dx, dy) = self.pk.offset(o);
                    let c = b.offset(dx, dy);
                    if !self.inside(c) || !self.foot_free[self.idx(c)] {
                        continue;
                    }
                    let seg = Segment::new(shoulder(b, f), centre(c));
                    let hit = self
                        .obstacles
                        .iter()
                        .any(|&(lo, hi)| segment_enters_open_rect(seg, lo, hi));
                    if !hit {
                        m[f * self.words + (o / 64) as usize] |= 1 << (o % 64);
                    }
                }
            }
            m.into_boxed_slice()
        })
    }

    /// Whether foot `f` may stand on offset `o`, in a body cell's [`Self::leg_clear`].
    fn clears(&self, clear: &[u64], f: usize, o: u32) -> bool {
        clear[f * self.words + (o / 64) as usize] >> (o % 64) & 1 == 1
    }

    /// Appends every configuration one legal strict move away from `key`, skipping moves
    /// of the parts set in `skip` (`moves::skip_bit`). Order: foot1..foot4, then the body (as
    /// `MoveGen`).
    pub fn successors(&self, key: u64, skip: u8, out: &mut Vec<Node>) {
        let pk = &self.pk;
        let t = &self.t;
        let (body, offs) = pk.unpack(key);
        let b = pk.cell(body);
        let clear = self.leg_clear(b);
        let u: [P2; 4] = std::array::from_fn(|f| self.dir[f][offs[f] as usize]);
        for i in 0..4 {
            let limb = Limb::foot(i);
            if skip & skip_bit(limb) != 0 {
                continue;
            }
            let mut three = [P2::zeros(); 3];
            for (slot, j) in (0..4).filter(|&j| j != i).enumerate() {
                three[slot] = u[j];
            }
            let holds = match &self.load {
                None => admit_equilibrium(&three),
                Some(ld) => ld.hold_lifted(&pk.decode(key), i).is_ok(),
            };
            if !holds {
                continue;
            }
            // The offsets foot `i` may stand on, but no foot's own, lowest first.
            let set = &clear[i * self.words..(i + 1) * self.words];
            for (k, &word) in set.iter().enumerate() {
                let mut w = word;
                for &o in &offs {
                    if (o / 64) as usize == k {
                        w &= !(1u64 << (o % 64));
                    }
                }
                while w != 0 {
                    let o = k as u32 * 64 + w.trailing_zeros();
                    w &= w - 1;
                    if (0..4).any(|j| j != i && t.crosses(i, o, j, offs[j])) {
                        continue;
                    }
                    let mut next = offs;
                    next[i] = o;
                    let mut v = u;
                    v[i] = self.dir[i][o as usize];
                    if !self.stance_holds(&v, &next) {
                        continue;
                    }
                    out.push(Node::new(pk.pack(body, next), Some(limb)));
                }
            }
        }
        if skip & skip_bit(Limb::Body) != 0 {
            return;
        }
        let rel = offs.map(|o| t.dxy(o));
        for &e in &t.disc {
            let (ex, ey) = t.dxy(e);
            let (ddx, ddy) = (rel[0].0 - ex, rel[0].1 - ey);
            if (ddx, ddy) == (0, 0) {
                continue;
            }
            let nb = b.offset(ddx, ddy);
            if !self.inside(nb) || !self.body_free[self.idx(nb)] {
                continue;
            }
            if let Some((lo, hi)) = self.window {
                if nb.x < lo.x || nb.x > hi.x || nb.y < lo.y || nb.y > hi.y {
                    continue;
                }
            }
            let Some(next) = moved_offsets(pk, t, &rel, e, (ddx, ddy)) else {
                continue;
            };
            if super::offset_tables::PAIRS
                .iter()
                .any(|&(i, j)| t.crosses(i, next[i], j, next[j]))
            {
                continue;
            }
            let to = pk.pack(pk.cell_index(nb), next);
            let v: [P2; 4] = std::array::from_fn(|f| self.dir[f][next[f] as usize]);
            if !self.stance_holds(&v, &next) {
                continue;
            }
            let lc = self.leg_clear(nb);
            if (0..4).any(|f| !self.clears(lc, f, next[f])) {
                continue;
            }
            if !self.sweep_ok(b, &offs, nb) {
                continue;
            }
            // The legs must also hold the load (and the body's inertia) all along, or
            // with none, balance within the tension limits.
            if let Some(ld) = &self.four {
                if ld.body_move_failure(&pk.decode(key), nb).is_some() {
                    continue;
                }
            }
            out.push(Node::new(to, Some(Limb::Body)));
        }
    }

    /// Whether every configuration strictly between body `b` and `nb` (feet fixed at
    /// offsets `offs` from `b`) is legal: the `body_translation` rule's verdict, in `i64`.
    fn sweep_ok(&self, b: Cell, offs: &[u32; 4], nb: Cell) -> bool {
        let feet = offs.map(|o| {
            let (dx, dy) = self.pk.offset(o);
            centre(b.offset(dx, dy))
        });
        let boom_min = self._problem.env.robot().motion.boom_min_or_default();
        translation_legal::<i64>(
            corner(b),
            feet,
            corner(nb),
            self.obstacles.iter().copied(),
            boom_min,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::moves::Backend;
    use crate::{Config, Env, Profile, Rect, Robot, World};
    use reach_bench::rng::SplitMix64;

    /// Obstacle rectangles as corner pairs.
    type Rects = &'static [((i32, i32), (i32, i32))];

    /// The one generator's strict back end gives exactly the moves `Profile::check_move`
    /// accepts, on random walks in worlds with
    /// obstacles near the robot (legs, body and sweeps meet them).
    #[test]
    fn strict_moves_equal_check_move() {
        let mut rng = SplitMix64::new(7);
        // Reaches 3 to 7: above 5 the offsets outgrow a 128-bit mask.
        let worlds: [(i32, f64, Rects); 4] = [
            (14, 3.0, &[((6, 6), (7, 7)), ((9, 2), (12, 4))]),
            (16, 4.0, &[((6, 7), (7, 8)), ((2, 11), (5, 14))]),
            (12, 5.0, &[((5, 2), (6, 4))]),
            (
                18,
                7.0,
                &[((8, 9), (9, 10)), ((3, 13), (6, 16)), ((12, 3), (14, 5))],
            ),
        ];
        let mut moves_seen = 0usize;
        // The default boom_min, and the longest the legal stances allow (sqrt(2)/2 cells),
        // which refuses many more body moves whose legs shorten half-way.
        let booms = [None, Some(0.7)];
        // No load; no load with booms of 4 N (a tension ratio of 10, which many stances
        // and body moves need more than); 10.4 kg at 1 m/s^2 downwards with the body's
        // inertia; and a sideways external load the booms hold only at some stances.
        type Loads = (f64, [f64; 2], Option<[f64; 2]>, Option<f64>);
        let loads: [Loads; 4] = [
            (0.0, [0.0, 0.0], None, None),
            (0.0, [0.0, 0.0], None, Some(4.0)),
            (10.4, [0.0, -1.0], None, None),
            (0.0, [0.0, 0.0], Some([6.0, -2.0]), None),
        ];
        for (((size, reach, rects), boom_min), (mass, gravity, load, tension_max)) in booms
            .iter()
            .flat_map(|&m| worlds.iter().map(move |&w| (w, m)))
            .flat_map(|wm| loads.iter().map(move |&l| (wm, l)))
        {
            let mut w = World::empty(size, size);
            w.obstacles = rects
                .iter()
                .map(|&(a, b)| Rect::new(Cell::from(a), Cell::from(b)))
                .collect();
            let mut robot = Robot::new(reach);
            robot.motion.boom_min = boom_min;
            robot.motion.mass = Some(mass).filter(|&m| m > 0.0);
            robot.motion.gravity = Some(gravity).filter(|g| *g != [0.0, 0.0]);
            robot.motion.load = load;
            robot.motion.tension_max = tension_max;
            let env = Env::new(w, robot);
            assert!(Loading::four_booms(&env).is_some(), "a valid model");
            let start = (1..size - 1)
                .flat_map(|x| (1..size - 1).map(move |y| Cell::new(x, y)))
                .map(Config::default_stance)
                .find(|c| Profile::strict().is_legal(&env, c))
                .expect("a legal stance");
            let problem = Problem::new(env, Profile::strict(), start, start);
            let pk = Packing::new(&problem.env).expect("packs");
            // The one generator picks the strict back end by itself.
            let fast = MoveGen::new(&problem, pk);
            assert_eq!(fast.backend(), Backend::Strict);
            let slow = MoveGen::generic(&problem, pk);
            let mut key = pk.encode(&start).expect("start");
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for _ in 0..150 {
                a.clear();
                b.clear();
                fast.successors(key, None, &mut a);
                slow.successors(key, None, &mut b);
                let mut ka: Vec<u64> = a.iter().map(|n| n.key()).collect();
                let mut kb: Vec<u64> = b.iter().map(|n| n.key()).collect();
                ka.sort_unstable();
                kb.sort_unstable();
                assert_eq!(ka, kb, "at {}", pk.decode(key));
                moves_seen += kb.len();
                if kb.is_empty() {
                    break;
                }
                key = kb[rng.below(kb.len() as u64) as usize];
            }
        }
        assert!(moves_seen > 30_000, "{moves_seen} moves compared");
    }
}
