//! Successor generation: every legal single-part move from a packed configuration.
//!
//! One generator, a back end per profile chosen inside it, one contract: "exactly the
//! moves `Profile::check_move` accepts" (tested against each other move by move on small
//! worlds):
//! - the fast path, for the paper profile as built by `Profile::paper()` (with or without
//!   anchor points). Every paper rule except "inside the grid" and "not blocked" is invariant under
//!   translation, so it is a property of the four foot offsets from the body alone. Tables
//!   over offsets ([`super::offset_tables`]) answer "leg i clear of the body" and "legs i and j cross" by lookup, and a
//!   foot move re-checks only the moved foot's pairs;
//! - the strict back end (`strict_moves.rs`) for the `strict` profile as built by
//!   `Profile::strict()`, where [`MoveGen::fast_backend_sound`] holds;
//! - the generic path for any other profile: candidate cells within reach, then
//!   `Profile::check_move`.

use super::foot_masks::{FootMasks, MAX_WORDS};
use super::offset_tables::{ShapeTables, MAX_OFFSETS, PAIRS};
use super::packing::{Node, Packing};
use super::strict_moves::StrictMoves;
use crate::problem::Problem;
use crate::search::{Budget, Limit, Reservation, Termination};
use crate::{Cell, Limb};

/// The bit of `limb` in a set of parts whose moves [`MoveGen::successors_skipping`] skips
/// (bit `i` for foot `i`, bit 4 for the body).
#[inline]
pub fn skip_bit(limb: Limb) -> u8 {
    1 << limb as u8
}

/// The back end a [`MoveGen`] chose for its problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The paper profile's offset tables.
    PaperTables,
    /// The strict profile's fast generator.
    Strict,
    /// Every candidate through `Profile::check_move`.
    Generic,
}

/// The successor generator of one problem.
#[derive(Debug)]
pub struct MoveGen<'a> {
    problem: &'a Problem,
    pk: Packing,
    shapes: Option<ShapeTables>,
    /// The fast path's foot moves as offset sets (with `shapes`).
    masks: Option<FootMasks>,
    free: Vec<bool>,
    /// Cells a foot may stand on: free, and an anchor when the profile asks for anchors.
    foot_free: Vec<bool>,
    padded_foot: Vec<bool>,
    /// Free cells of the grid padded by `2R` on every side (padding is not free), so the
    /// fast path looks a foot's or body's cell up without bounds checks.
    padded: Vec<bool>,
    pad_w: i32,
    window: Option<(Cell, Cell)>,
    /// The strict back end, where it applies.
    strict: Option<Box<StrictMoves<'a>>>,
    /// The tables' bytes in the memory ledger of the solve that built them.
    _held: Option<Reservation>,
}

/// Whether the profile is the paper's (the rules the fast path implements), and whether it
/// holds feet to anchor points.
fn paper_profile(problem: &Problem) -> Option<bool> {
    let names: Vec<&str> = problem.profile.state_rules().map(|r| r.name()).collect();
    let anchors = names.contains(&"on_anchors");
    let rest: Vec<&str> = names.into_iter().filter(|&n| n != "on_anchors").collect();
    let paper = problem.profile.name() == crate::ProfileName::Paper
        && !problem.profile.has_motion_rules()
        && rest
            == [
                "in_grid",
                "not_blocked",
                "distinct_cells",
                "reach",
                "tension_box",
                "legs_clear_of_body",
                "legs_do_not_cross",
            ];
    paper.then_some(anchors)
}

/// The foot offsets after a body move by `d` that puts foot1 at offset `e` (`rel` are the
/// feet's offsets before, as `(dx, dy)`), when every foot stays within reach with its leg
/// clear of the body's centre lines: the translation-invariant part of a body move both
/// fast back ends decide first.
#[inline]
pub(super) fn moved_offsets(
    pk: &Packing,
    t: &ShapeTables,
    rel: &[(i32, i32); 4],
    e: u32,
    d: (i32, i32),
) -> Option<[u32; 4]> {
    if !t.plus_ok(0, e) {
        return None;
    }
    let mut next = [e, 0, 0, 0];
    for k in 1..4 {
        let (nx, ny) = (rel[k].0 - d.0, rel[k].1 - d.1);
        if !pk.in_square(nx, ny) {
            return None;
        }
        next[k] = pk.offset_index(nx, ny);
        if !(t.in_reach(next[k]) && t.plus_ok(k, next[k])) {
            return None;
        }
    }
    Some(next)
}

impl<'a> MoveGen<'a> {
    /// The generator for a problem, using the fast path where it applies.
    pub fn new(problem: &'a Problem, pk: Packing) -> Self {
        let unlimited = Termination::start(Budget::default());
        Self::budgeted(problem, pk, &unlimited)
            .unwrap_or_else(|_| Self::with_tables(problem, pk, None))
    }

    /// [`new`](Self::new) within a solve's budget: the tables' bytes are reserved in its
    /// memory ledger (and held until the generator is dropped) and the clock is checked
    /// while they are built.
    pub fn budgeted(problem: &'a Problem, pk: Packing, term: &Termination) -> Result<Self, Limit> {
        let paper = paper_profile(problem);
        let r = 2 * pk.reach_cells() as usize;
        let (w, h) = (
            problem.env.world().width as usize,
            problem.env.world().height as usize,
        );
        let grids = 2 * pk.cells() + 2 * (w + 2 * r) * (h + 2 * r) + 8 * pk.offsets();
        let tables = if paper.is_some() && pk.offsets() <= MAX_OFFSETS {
            ShapeTables::bytes_for(pk.offsets())
                + FootMasks::bytes_for(pk.offsets(), w + 2 * r, h + 2 * r)
        } else {
            0
        };
        let held = term.reserve(grids as u64 + tables)?;
        let mut m = match paper {
            Some(anchors) => {
                let shapes = ShapeTables::budgeted(pk, problem.env.reach_sq(), term)?;
                let mut m = Self::with_tables(problem, pk, shapes);
                if anchors {
                    m.hold_feet_to_anchors();
                }
                if let Some(t) = &m.shapes {
                    let pad_w = m.pad_w as usize;
                    m.masks = Some(FootMasks::new(t, &pk, &m.padded_foot, pad_w, term)?);
                }
                m
            }
            None => {
                let mut m = Self::with_tables(problem, pk, None);
                if problem
                    .profile
                    .state_rules()
                    .any(|r| r.name() == "on_anchors")
                {
                    // The generic path checks every rule anyway; the anchors narrow the
                    // cells the pattern tables let a foot use.
                    m.hold_feet_to_anchors();
                }
                if Self::fast_backend_sound(problem) {
                    m.strict = StrictMoves::new(problem, pk).map(Box::new);
                }
                m
            }
        };
        m._held = Some(held);
        Ok(m)
    }

    /// Whether the strict back end may generate this problem's moves: it implements the
    /// `strict` rules, with force closure when nothing loads the body and the load rules
    /// of `rules::load` (stance, foot move, body move with its inertia) when something
    /// does. The one gate between the back end and the rules: a rule the back end does not
    /// implement must turn it off here.
    pub fn fast_backend_sound(problem: &Problem) -> bool {
        problem.profile.name() == crate::ProfileName::Strict
    }

    /// Feet may stand only on the world's anchor cells (the `on_anchors` rule).
    fn hold_feet_to_anchors(&mut self) {
        let env = &self.problem.env;
        let (w, h) = (env.world().width, env.world().height);
        let p = 2 * self.pk.reach_cells();
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                self.foot_free[i] = self.free[i] && env.graspable(Cell::new(x, y));
                self.padded_foot[((y + p) * self.pad_w + x + p) as usize] = self.foot_free[i];
            }
        }
    }

    /// The generic generator (every move checked by the profile), for tests and benches.
    pub fn generic(problem: &'a Problem, pk: Packing) -> Self {
        Self::with_tables(problem, pk, None)
    }

    fn with_tables(problem: &'a Problem, pk: Packing, shapes: Option<ShapeTables>) -> Self {
        let env = &problem.env;
        let free: Vec<bool> = (0..pk.cells() as u32)
            .map(|i| !env.blocked(pk.cell(i)))
            .collect();
        let (w, h) = (env.world().width, env.world().height);
        let p = 2 * pk.reach_cells();
        let pad_w = w + 2 * p;
        let mut padded = vec![false; (pad_w * (h + 2 * p)) as usize];
        for y in 0..h {
            for x in 0..w {
                padded[((y + p) * pad_w + x + p) as usize] = free[(y * w + x) as usize];
            }
        }
        Self {
            problem,
            pk,
            shapes,
            masks: None,
            foot_free: free.clone(),
            free,
            padded_foot: padded.clone(),
            padded,
            pad_w,
            window: None,
            strict: None,
            _held: None,
        }
    }

    /// Keeps the body inside the closed rectangle `lo..=hi` (the hybrid planner's segment
    /// window): body moves leaving it are not generated.
    pub fn set_window(&mut self, window: Option<(Cell, Cell)>) {
        self.window = window;
        if let Some(s) = self.strict.as_mut() {
            s.set_window(window);
        }
    }

    /// Which back end generates the moves.
    pub fn backend(&self) -> Backend {
        match (&self.strict, &self.shapes) {
            (Some(_), _) => Backend::Strict,
            (None, Some(_)) => Backend::PaperTables,
            (None, None) => Backend::Generic,
        }
    }

    /// The problem whose moves these are.
    pub fn problem(&self) -> &'a Problem {
        self.problem
    }

    /// The packing.
    pub fn packing(&self) -> Packing {
        self.pk
    }

    /// `floor(max_reach^2)` of the problem's robot.
    pub fn reach_sq(&self) -> i64 {
        self.problem.env.reach_sq()
    }

    /// Width and height of the grid.
    pub fn world_size(&self) -> (i32, i32) {
        (
            self.problem.env.world().width,
            self.problem.env.world().height,
        )
    }

    /// The shape tables, when the fast path is in use.
    pub fn shapes(&self) -> Option<&ShapeTables> {
        self.shapes.as_ref()
    }

    /// Whether a cell inside the grid is free (not blocked): the body may stand there.
    pub fn free_index(&self, i: u32) -> bool {
        self.free[i as usize]
    }

    /// Whether a foot may stand on a cell inside the grid (free, and an anchor where the
    /// profile holds feet to anchors).
    pub fn foot_free_index(&self, i: u32) -> bool {
        self.foot_free[i as usize]
    }

    fn in_window(&self, c: Cell) -> bool {
        self.window
            .is_none_or(|(lo, hi)| c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y)
    }

    /// Appends to `out` every configuration one legal move away from `key`, skipping moves
    /// of `skip`; each node carries the part moved. Order: foot1..foot4, then the body.
    pub fn successors(&self, key: u64, skip: Option<Limb>, out: &mut Vec<Node>) {
        self.successors_skipping(key, skip.map_or(0, skip_bit), out);
    }

    /// [`successors`](Self::successors) skipping the moves of every part whose bit
    /// ([`skip_bit`]) is set in `skip`.
    pub fn successors_skipping(&self, key: u64, skip: u8, out: &mut Vec<Node>) {
        if let Some(s) = &self.strict {
            return s.successors(key, skip, out);
        }
        match (&self.shapes, &self.masks) {
            (Some(t), Some(m)) => self.fast(t, m, key, skip, out),
            _ => self.slow(key, skip, out),
        }
    }

    fn fast(
        &self,
        t: &ShapeTables,
        masks: &FootMasks,
        key: u64,
        skip: u8,
        out: &mut Vec<Node>,
    ) {
        let pk = &self.pk;
        let (body, offs) = pk.unpack(key);
        let b = pk.cell(body);
        let r = pk.reach_cells();
        let p = 2 * r;
        let base = ((b.y + p) * self.pad_w + b.x + p) as isize;
        let mut free = [0u64; MAX_WORDS];
        masks.free_around((b.x + p - r) as usize, (b.y + p - r) as usize, &mut free);
        for i in 0..4 {
            let limb = Limb::foot(i);
            if skip & skip_bit(limb) != 0 {
                continue;
            }
            // Sides of the body the other three feet leave uncovered: foot i must cover them.
            let have = (0..4)
                .filter(|&j| j != i)
                .fold(0u8, |m, j| m | t.dirs[offs[j] as usize]);
            let need = 0b1111 & !have;
            // In ascending offset order, as the candidates are listed.
            for w in 0..masks.words() {
                let mut m = masks.targets(i, need, &offs, &free, w);
                while m != 0 {
                    let o = (w * 64) as u32 + m.trailing_zeros();
                    m &= m - 1;
                    let mut next = offs;
                    next[i] = o;
                    out.push(Node::new(pk.pack(body, next), Some(limb)));
                }
            }
        }
        if skip & skip_bit(Limb::Body) != 0 {
            return;
        }
        let (f0x, f0y) = t.dxy(offs[0]);
        let rel = offs.map(|o| t.dxy(o));
        // Foot1's offsets after the move that keep every foot within reach and clear of the
        // body (what `moved_offsets` decides one translation at a time), ascending.
        let mut moves = [0u64; MAX_WORDS];
        masks.body_targets(&offs, &rel, &mut moves);
        for (w, &word) in moves[..masks.words()].iter().enumerate() {
            let mut m = word;
            while m != 0 {
                let e = (w * 64) as u32 + m.trailing_zeros();
                m &= m - 1;
                // New body at foot1's cell minus e, so foot1's new offset is e and the body
                // moves by d = offset(foot1) - e.
                let (ex, ey) = t.dxy(e);
                let (ddx, ddy) = (f0x - ex, f0y - ey);
                let nb = b.offset(ddx, ddy);
                if !self.padded[(base + (ddy * self.pad_w + ddx) as isize) as usize]
                    || !self.in_window(nb)
                {
                    continue;
                }
                // Foot k keeps its offset from foot1 (all inside the square).
                let next = offs.map(|o| (o + e).wrapping_sub(offs[0]));
                if !t.tension_ok(&next) {
                    continue;
                }
                if PAIRS
                    .iter()
                    .any(|&(i, j)| t.crosses(i, next[i], j, next[j]))
                {
                    continue;
                }
                out.push(Node::new(
                    pk.pack(pk.cell_index(nb), next),
                    Some(Limb::Body),
                ));
            }
        }
    }

    fn slow(&self, key: u64, skip: u8, out: &mut Vec<Node>) {
        let env = &self.problem.env;
        let profile = &self.problem.profile;
        let cur = self.pk.decode(key);
        for limb in Limb::ALL {
            if skip & skip_bit(limb) != 0 {
                continue;
            }
            let here = cur.get(limb);
            let mut consider = |c: Cell| {
                if c == here || (limb == Limb::Body && !self.in_window(c)) {
                    return;
                }
                if profile.check_move(env, &cur, limb, c).is_ok() {
                    if let Some(k) = self.pk.encode(&cur.with(limb, c)) {
                        out.push(Node::new(k, Some(limb)));
                    }
                }
            };
            match limb {
                Limb::Body => env
                    .cells_within_reach(cur.feet[0])
                    .filter(|&c| cur.feet[1..].iter().all(|&f| env.within_reach(c, f)))
                    .for_each(&mut consider),
                _ => env.cells_within_reach(cur.body).for_each(&mut consider),
            }
        }
    }
}
