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
//!   the lifted foot goes) and positive spanning with small integer cross products; under
//!   a load, the load rules of `rules::load` instead (the same calls the rules make);
//! - tabulates "leg i at offset o clears every obstacle" per body cell, lazily;
//! - decides a body move's sweep with one pass over the union of the critical parameters
//!   of every condition, in `i64` body-relative coordinates (the same exact method as
//!   `sweep.rs`, which decides each condition on its own to report the earliest failure;
//!   a planner only needs the verdict).

use super::moves::MoveGen;
use super::offset_tables::ShapeTables;
use super::packing::{Node, Packing};
use crate::model::geometry::{segment_enters_open_rect, Segment, P2};
use crate::model::CORNER_OFFSETS;
use crate::problem::Problem;
use crate::rules::Loading;
use crate::{Cell, Limb};
use std::cell::OnceCell;

type V = [i64; 2];

fn cross(a: V, b: V) -> i64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1]]
}

fn orient(a: V, b: V, c: V) -> i64 {
    cross(sub(b, a), sub(c, a))
}

/// Positive spanning (every leg pulling holds the body), as `statics::positively_span`.
fn span4(u: &[V; 4]) -> bool {
    u.iter().all(|&a| {
        let (mut l, mut r) = (false, false);
        for &b in u {
            let c = cross(a, b);
            l |= c > 0;
            r |= c < 0;
        }
        l && r
    })
}

/// Some non-negative tensions hold the body, as `statics::admit_equilibrium` (no zero
/// vectors occur: leg directions have odd components).
fn admit3(u: &[V; 3]) -> bool {
    !u.iter().any(|&a| {
        u.iter().all(|&b| {
            let c = cross(a, b);
            c > 0 || (c == 0 && a[0] * b[0] + a[1] * b[1] > 0)
        })
    })
}

fn on_box(a: V, b: V, p: V) -> bool {
    (0..2).all(|k| p[k] >= a[k].min(b[k]) && p[k] <= a[k].max(b[k]))
}

fn seg_cross(a: V, b: V, c: V, d: V) -> bool {
    let d1 = orient(c, d, a).signum();
    let d2 = orient(c, d, b).signum();
    let d3 = orient(a, b, c).signum();
    let d4 = orient(a, b, d).signum();
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return true;
    }
    (d1 == 0 && on_box(c, d, a))
        || (d2 == 0 && on_box(c, d, b))
        || (d3 == 0 && on_box(a, b, c))
        || (d4 == 0 && on_box(a, b, d))
}

/// The separating-axis test of `sweep.rs`: the closed segment meets the open box.
fn seg_enters_box(a: V, b: V, lo: V, hi: V) -> bool {
    for k in 0..2 {
        if a[k].max(b[k]) <= lo[k] || a[k].min(b[k]) >= hi[k] {
            return false;
        }
    }
    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    let o = corners.map(|c| orient(a, b, c).signum());
    !(o.iter().all(|&s| s >= 0) || o.iter().all(|&s| s <= 0))
}

/// The strict generator of one problem.
#[derive(Debug)]
pub struct StrictMoves<'a> {
    _problem: &'a Problem,
    pk: Packing,
    t: ShapeTables,
    /// Doubled leg direction per foot and offset index.
    dir: [Vec<V>; 4],
    /// Per foot, the offsets within reach whose leg clears the body.
    cands: [Vec<u32>; 4],
    width: i32,
    height: i32,
    body_free: Vec<bool>,
    foot_free: Vec<bool>,
    /// Doubled obstacle corners.
    obstacles: Vec<(V, V)>,
    /// Per body cell and foot, the offsets whose leg clears every obstacle (lazy).
    leg_clear: Vec<OnceCell<[u128; 4]>>,
    window: Option<(Cell, Cell)>,
    /// The load on the body, when there is one: then the tension rules are the load's
    /// (`rules::load`), decided on the configuration itself, not force closure.
    load: Option<Loading>,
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
    /// reach is above 5 cells (the per-cell masks are `u128`).
    pub fn new(problem: &'a Problem, pk: Packing) -> Option<Self> {
        if !strict_profile(problem) || pk.offsets() > 128 || !MoveGen::fast_backend_sound(problem) {
            return None;
        }
        let env = &problem.env;
        let t = ShapeTables::new(pk, env.reach_sq())?;
        let n = pk.offsets();
        let dir = std::array::from_fn(|f| {
            let (cx, cy) = CORNER_OFFSETS[f];
            (0..n as u32)
                .map(|o| {
                    let (dx, dy) = pk.offset(o);
                    [
                        i64::from(2 * dx + 1 - 2 * cx),
                        i64::from(2 * dy + 1 - 2 * cy),
                    ]
                })
                .collect()
        });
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
            .map(|o| {
                let (l, h) = (o.lo2(), o.hi2());
                ([l.x, l.y], [h.x, h.y])
            })
            .collect();
        Some(Self {
            _problem: problem,
            pk,
            t,
            dir,
            cands,
            width: w,
            height: h,
            body_free,
            foot_free,
            obstacles,
            leg_clear: (0..w * h).map(|_| OnceCell::new()).collect(),
            window: None,
            load: Loading::of(env),
        })
    }

    /// The `tension_equilibrium` rule on the stance `key` whose doubled leg directions are
    /// `v`: positive spanning without a load, the load held with one.
    fn stance_holds(&self, v: &[V; 4], key: u64) -> bool {
        match &self.load {
            None => span4(v),
            Some(ld) => ld.hold_stance(&self.pk.decode(key)).is_ok(),
        }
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

    fn leg_clear(&self, b: Cell) -> &[u128; 4] {
        self.leg_clear[self.idx(b)].get_or_init(|| {
            std::array::from_fn(|f| {
                let (cx, cy) = CORNER_OFFSETS[f];
                let s = P2::new(2 * i64::from(b.x + cx), 2 * i64::from(b.y + cy));
                let mut m = 0u128;
                for &o in &self.t.disc {
                    let (dx, dy) = self.pk.offset(o);
                    let e = P2::new(2 * i64::from(b.x + dx) + 1, 2 * i64::from(b.y + dy) + 1);
                    let seg = Segment::new(s, e);
                    let hit = self.obstacles.iter().any(|&(lo, hi)| {
                        segment_enters_open_rect(seg, P2::new(lo[0], lo[1]), P2::new(hi[0], hi[1]))
                    });
                    if !hit {
                        m |= 1 << o;
                    }
                }
                m
            })
        })
    }

    /// Appends every configuration one legal strict move away from `key`, skipping moves
    /// of `skip`. Order: foot1..foot4, then the body (as `MoveGen`).
    pub fn successors(&self, key: u64, skip: Option<Limb>, out: &mut Vec<Node>) {
        let pk = &self.pk;
        let t = &self.t;
        let (body, offs) = pk.unpack(key);
        let b = pk.cell(body);
        let clear = *self.leg_clear(b);
        let u: [V; 4] = std::array::from_fn(|f| self.dir[f][offs[f] as usize]);
        for i in 0..4 {
            let limb = Limb::foot(i);
            if skip == Some(limb) {
                continue;
            }
            let mut three = [[0i64; 2]; 3];
            for (slot, j) in (0..4).filter(|&j| j != i).enumerate() {
                three[slot] = u[j];
            }
            let holds = match &self.load {
                None => admit3(&three),
                Some(ld) => ld.hold_lifted(&pk.decode(key), i).is_ok(),
            };
            if !holds {
                continue;
            }
            for &o in &self.cands[i] {
                if offs.contains(&o) || clear[i] >> o & 1 == 0 {
                    continue;
                }
                let (dx, dy) = pk.offset(o);
                let c = b.offset(dx, dy);
                if !self.inside(c) || !self.foot_free[self.idx(c)] {
                    continue;
                }
                if (0..4).any(|j| j != i && t.crosses(i, o, j, offs[j])) {
                    continue;
                }
                let mut next = offs;
                next[i] = o;
                let mut v = u;
                v[i] = self.dir[i][o as usize];
                if !self.stance_holds(&v, pk.pack(body, next)) {
                    continue;
                }
                out.push(Node::new(pk.pack(body, next), Some(limb)));
            }
        }
        if skip == Some(Limb::Body) {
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
            let mut next = [e, 0, 0, 0];
            let mut ok = t.plus_ok(0, e);
            for k in 1..4 {
                if !ok {
                    break;
                }
                let (nx, ny) = (rel[k].0 - ddx, rel[k].1 - ddy);
                if !pk.in_square(nx, ny) {
                    ok = false;
                    break;
                }
                next[k] = pk.offset_index(nx, ny);
                ok = t.in_reach(next[k]) && t.plus_ok(k, next[k]);
            }
            if !ok
                || super::offset_tables::PAIRS
                    .iter()
                    .any(|&(i, j)| t.crosses(i, next[i], j, next[j]))
            {
                continue;
            }
            let to = pk.pack(pk.cell_index(nb), next);
            let v: [V; 4] = std::array::from_fn(|f| self.dir[f][next[f] as usize]);
            if !self.stance_holds(&v, to) {
                continue;
            }
            let lc = self.leg_clear(nb);
            if (0..4).any(|f| lc[f] >> next[f] & 1 == 0) {
                continue;
            }
            if !self.sweep_ok(b, &offs, ddx, ddy) {
                continue;
            }
            // Under a load the legs must also hold it (and the body's inertia) all along.
            if let Some(ld) = &self.load {
                if ld.body_move_failure(&pk.decode(key), nb).is_some() {
                    continue;
                }
            }
            out.push(Node::new(to, Some(Limb::Body)));
        }
    }

    /// Whether every configuration strictly between body `b` and `b + d` (feet fixed at
    /// offsets `offs` from `b`) is legal: the `body_translation` rule, decided exactly.
    fn sweep_ok(&self, b: Cell, offs: &[u32; 4], ddx: i32, ddy: i32) -> bool {
        // Doubled coordinates relative to the body's lower-left corner at t = 0.
        let feet: [V; 4] = std::array::from_fn(|f| {
            let (dx, dy) = self.pk.offset(offs[f]);
            [i64::from(2 * dx + 1), i64::from(2 * dy + 1)]
        });
        let dd: V = [i64::from(2 * ddx), i64::from(2 * ddy)];
        let corner: [V; 4] = CORNER_OFFSETS.map(|(x, y)| [i64::from(2 * x), i64::from(2 * y)]);
        // Every leg stays at least boom_min long (the rule's `first_too_short`, same
        // doubled coordinates): the shoulder runs along w + tD, t in [0, 1], w = corner -
        // foot; the leg is too short somewhere exactly when the closest approach lies inside
        // the move and is below boom_min.
        let boom_min = self._problem.env.robot().motion.boom_min_or_default();
        let limit = 4.0 * boom_min * boom_min;
        let d2 = dd[0] * dd[0] + dd[1] * dd[1];
        for f in 0..4 {
            let w = sub(corner[f], feet[f]);
            let wd = w[0] * dd[0] + w[1] * dd[1];
            let ww = w[0] * w[0] + w[1] * w[1];
            if d2 > 0 && 0 < -wd && -wd < d2 && ((ww * d2 - wd * wd) as f64) < limit * d2 as f64 {
                return false;
            }
        }
        // The geometry's bounding box, grown by 2; obstacles are clipped to it (an open box
        // meets geometry strictly inside the clip box exactly when its clipped part does).
        let mut lo = [0.min(dd[0]) - 2, 0.min(dd[1]) - 2];
        let mut hi = [0.max(dd[0]) + 4, 0.max(dd[1]) + 4];
        for f in &feet {
            for k in 0..2 {
                lo[k] = lo[k].min(f[k] - 2);
                hi[k] = hi[k].max(f[k] + 2);
            }
        }
        let (bx, by) = (2 * i64::from(b.x), 2 * i64::from(b.y));
        let mut obs: Vec<(V, V)> = Vec::new();
        for &(ol, oh) in &self.obstacles {
            let (l, h) = ([ol[0] - bx, ol[1] - by], [oh[0] - bx, oh[1] - by]);
            let (l, h) = (
                [l[0].max(lo[0]), l[1].max(lo[1])],
                [h[0].min(hi[0]), h[1].min(hi[1])],
            );
            if l[0] < h[0] && l[1] < h[1] {
                obs.push((l, h));
            }
        }
        // Scene at t = n / d, every coordinate scaled by d.
        struct Scene {
            body: V,
            side: i64,
            s: [V; 4],
            f: [V; 4],
            d: i64,
        }
        let scene = |n: i64, d: i64| {
            let body = [dd[0] * n, dd[1] * n];
            Scene {
                body,
                side: 2 * d,
                s: corner.map(|c| [body[0] + c[0] * d, body[1] + c[1] * d]),
                f: feet.map(|p| [p[0] * d, p[1] * d]),
                d,
            }
        };
        let quantities = |sc: &Scene, out: &mut Vec<i64>, degenerate: &mut [bool; 6]| {
            for f in 0..4 {
                let u = sub(sc.f[f], sc.s[f]);
                out.extend_from_slice(&u);
            }
            for (p, &(i, j)) in super::offset_tables::PAIRS.iter().enumerate() {
                let (a, f) = (&sc.s, &sc.f);
                let q = [
                    orient(a[i], f[i], a[j]),
                    orient(a[i], f[i], f[j]),
                    orient(a[j], f[j], a[i]),
                    orient(a[j], f[j], f[i]),
                ];
                out.extend_from_slice(&q);
                if degenerate[p] {
                    for v in [
                        sub(f[i], a[j]),
                        sub(f[j], a[i]),
                        sub(f[i], a[i]),
                        sub(f[j], a[j]),
                    ] {
                        out.extend_from_slice(&v);
                    }
                }
            }
            for &(l, h) in &obs {
                let (l, h) = ([l[0] * sc.d, l[1] * sc.d], [h[0] * sc.d, h[1] * sc.d]);
                for k in 0..2 {
                    out.push(sc.body[k] - h[k]);
                    out.push(sc.body[k] + sc.side - l[k]);
                }
                let cs = [l, [h[0], l[1]], h, [l[0], h[1]]];
                for f in 0..4 {
                    for k in 0..2 {
                        out.push(sc.s[f][k] - l[k]);
                        out.push(sc.s[f][k] - h[k]);
                    }
                    for c in cs {
                        out.push(orient(sc.s[f], sc.f[f], c));
                    }
                }
            }
            let u: [V; 4] = std::array::from_fn(|f| sub(sc.f[f], sc.s[f]));
            for i in 0..4 {
                for j in i + 1..4 {
                    out.push(cross(u[i], u[j]));
                }
            }
        };
        let legal = |sc: &Scene| -> bool {
            for (f, &(ox, oy)) in CORNER_OFFSETS.iter().enumerate() {
                let u = sub(sc.f[f], sc.s[f]);
                let ix = if ox == 0 { u[0] > 0 } else { u[0] < 0 };
                let iy = if oy == 0 { u[1] > 0 } else { u[1] < 0 };
                if ix && iy {
                    return false;
                }
            }
            for &(i, j) in &super::offset_tables::PAIRS {
                if seg_cross(sc.s[i], sc.f[i], sc.s[j], sc.f[j]) {
                    return false;
                }
            }
            for &(l, h) in &obs {
                let (l, h) = ([l[0] * sc.d, l[1] * sc.d], [h[0] * sc.d, h[1] * sc.d]);
                if (0..2).all(|k| sc.body[k] < h[k] && sc.body[k] + sc.side > l[k]) {
                    return false;
                }
                for f in 0..4 {
                    if seg_enters_box(sc.s[f], sc.f[f], l, h) {
                        return false;
                    }
                }
            }
            let u: [V; 4] = std::array::from_fn(|f| sub(sc.f[f], sc.s[f]));
            span4(&u)
        };
        let (s0, s1) = (scene(0, 1), scene(1, 1));
        // Collinear legs (a crossing orientation zero at both ends) bring in the
        // coordinate differences their overlap tests read.
        let mut degenerate = [false; 6];
        for (p, &(i, j)) in super::offset_tables::PAIRS.iter().enumerate() {
            let z = |sc: &Scene| {
                let (a, f) = (&sc.s, &sc.f);
                [
                    orient(a[i], f[i], a[j]),
                    orient(a[i], f[i], f[j]),
                    orient(a[j], f[j], a[i]),
                    orient(a[j], f[j], f[i]),
                ]
            };
            let (z0, z1) = (z(&s0), z(&s1));
            degenerate[p] = (0..4).any(|k| z0[k] == 0 && z1[k] == 0);
        }
        let (mut q0, mut q1) = (Vec::with_capacity(64), Vec::with_capacity(64));
        quantities(&s0, &mut q0, &mut degenerate);
        quantities(&s1, &mut q1, &mut degenerate);
        let mut roots: Vec<(i64, i64)> = q0
            .iter()
            .zip(&q1)
            .filter_map(|(&a, &c)| {
                // a + (c - a) t = 0 at t = a / (a - c).
                let (mut n, mut d) = (a, a - c);
                if d == 0 {
                    return None;
                }
                if d < 0 {
                    (n, d) = (-n, -d);
                }
                (n > 0 && n < d).then(|| {
                    let g = gcd(n, d);
                    (n / g, d / g)
                })
            })
            .collect();
        roots.sort_by(|x, y| (x.0 * y.1).cmp(&(y.0 * x.1)));
        roots.dedup();
        let mut prev = (0i64, 1i64);
        for r in roots.iter().copied().chain(std::iter::once((1, 1))) {
            let mid = (prev.0 + r.0, prev.1 + r.1);
            if !legal(&scene(mid.0, mid.1)) {
                return false;
            }
            if r != (1, 1) && !legal(&scene(r.0, r.1)) {
                return false;
            }
            prev = r;
        }
        true
    }
}

fn gcd(mut a: i64, mut b: i64) -> i64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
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
        let worlds: [(i32, f64, Rects); 3] = [
            (14, 3.0, &[((6, 6), (7, 7)), ((9, 2), (12, 4))]),
            (16, 4.0, &[((6, 7), (7, 8)), ((2, 11), (5, 14))]),
            (12, 5.0, &[((5, 2), (6, 4))]),
        ];
        let mut moves_seen = 0usize;
        // The default boom_min, and the longest the legal stances allow (sqrt(2)/2 cells),
        // which refuses many more body moves whose legs shorten half-way.
        let booms = [None, Some(0.7)];
        // No load; 10.4 kg at 1 m/s^2 downwards with the body's inertia; and a sideways
        // external load the booms hold only at some stances.
        let loads: [(f64, [f64; 2], Option<[f64; 2]>); 3] = [
            (0.0, [0.0, 0.0], None),
            (10.4, [0.0, -1.0], None),
            (0.0, [0.0, 0.0], Some([6.0, -2.0])),
        ];
        for (((size, reach, rects), boom_min), (mass, gravity, load)) in booms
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
            let env = Env::new(w, robot);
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
