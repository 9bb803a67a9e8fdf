//! A configuration packed in one `u64`: the body's cell index and the four feet as offsets
//! from the body.

use crate::search::Keys;
use crate::{Cell, Config, Env, Limb};
use std::hash::{Hash, Hasher};

/// Bits of a [`Node`] that hold the configuration; the top three hold the last part moved.
pub const KEY_BITS: u32 = 61;
const KEY_MASK: u64 = (1 << KEY_BITS) - 1;

/// How configurations of one world are packed.
///
/// The body is stored as its cell index `y * width + x`; each foot as the index of its
/// offset from the body in the `(2R+1) x (2R+1)` square around it (`R` = whole cells of
/// reach), which every legal configuration keeps its feet in. On the cluttered 40x40 world
/// with reach 5 that is 11 + 4 x 7 = 39 bits. Worlds that need more than 61 bits
/// (more than about 2^20 cells together with a reach above 22) cannot be packed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Packing {
    width: i32,
    height: i32,
    r: i32,
    side: i32,
    body_bits: u32,
    off_bits: u32,
}

fn bits_for(n: u64) -> u32 {
    (64 - n.saturating_sub(1).leading_zeros()).max(1)
}

impl Packing {
    /// The packing for a world and robot, or `None` when configurations do not fit.
    pub fn new(env: &Env) -> Option<Self> {
        let (w, h) = (env.world().width, env.world().height);
        let r = env.robot().reach_cells();
        if w <= 0 || h <= 0 || r < 1 {
            return None;
        }
        let side = 2 * r + 1;
        let body_bits = bits_for(w as u64 * h as u64);
        let off_bits = bits_for((side * side) as u64);
        (body_bits + 4 * off_bits <= KEY_BITS).then_some(Self {
            width: w,
            height: h,
            r,
            side,
            body_bits,
            off_bits,
        })
    }

    /// Bits of a key: the body's, then four feet's.
    pub fn key_bits(&self) -> u32 {
        self.body_bits + 4 * self.off_bits
    }

    /// Whole cells of reach `R`.
    pub fn reach_cells(&self) -> i32 {
        self.r
    }

    /// Side `2R+1` of the offset square.
    pub fn side(&self) -> i32 {
        self.side
    }

    /// Number of offsets in the square.
    pub fn offsets(&self) -> usize {
        (self.side * self.side) as usize
    }

    /// The index of offset `(dx, dy)`, which must lie in the square.
    pub fn offset_index(&self, dx: i32, dy: i32) -> u32 {
        ((dy + self.r) * self.side + dx + self.r) as u32
    }

    /// The offset with index `i`.
    pub fn offset(&self, i: u32) -> (i32, i32) {
        let i = i as i32;
        (i % self.side - self.r, i / self.side - self.r)
    }

    /// Whether `(dx, dy)` lies in the square.
    pub fn in_square(&self, dx: i32, dy: i32) -> bool {
        dx.abs() <= self.r && dy.abs() <= self.r
    }

    /// The index of a cell inside the grid.
    pub fn cell_index(&self, c: Cell) -> u32 {
        (c.y * self.width + c.x) as u32
    }

    /// The cell with index `i`.
    pub fn cell(&self, i: u32) -> Cell {
        Cell::new(i as i32 % self.width, i as i32 / self.width)
    }

    /// Number of cells of the grid.
    pub fn cells(&self) -> usize {
        (self.width * self.height) as usize
    }

    /// Packs body index and foot offset indices.
    pub fn pack(&self, body: u32, offs: [u32; 4]) -> u64 {
        let mut k = u64::from(body);
        let mut shift = self.body_bits;
        for o in offs {
            k |= u64::from(o) << shift;
            shift += self.off_bits;
        }
        k
    }

    /// The bits of foot `i`'s offset (0..4) in a key.
    pub fn foot_mask(&self, i: usize) -> u64 {
        ((1u64 << self.off_bits) - 1) << (self.body_bits + i as u32 * self.off_bits)
    }

    /// Body index and foot offset indices of a key.
    pub fn unpack(&self, key: u64) -> (u32, [u32; 4]) {
        let key = key & KEY_MASK;
        let body = (key & ((1 << self.body_bits) - 1)) as u32;
        let m = (1u64 << self.off_bits) - 1;
        let o = |i: u32| ((key >> (self.body_bits + i * self.off_bits)) & m) as u32;
        (body, [o(0), o(1), o(2), o(3)])
    }

    /// The key of a configuration, or `None` when its body is outside the grid or a foot
    /// lies outside the offset square (such a configuration breaks the reach rule).
    pub fn encode(&self, cfg: &Config) -> Option<u64> {
        let b = cfg.body;
        if b.x < 0 || b.y < 0 || b.x >= self.width || b.y >= self.height {
            return None;
        }
        let mut offs = [0u32; 4];
        for (o, f) in offs.iter_mut().zip(cfg.feet) {
            let (dx, dy) = (f.x - b.x, f.y - b.y);
            if !self.in_square(dx, dy) {
                return None;
            }
            *o = self.offset_index(dx, dy);
        }
        Some(self.pack(self.cell_index(b), offs))
    }

    /// The configuration of a key.
    pub fn decode(&self, key: u64) -> Config {
        let (body, offs) = self.unpack(key);
        let b = self.cell(body);
        let f = |i: usize| {
            let (dx, dy) = self.offset(offs[i]);
            b.offset(dx, dy)
        };
        Config::new([f(0), f(1), f(2), f(3)], b)
    }
}

/// A search node: a packed configuration plus the part moved last (not part of its
/// identity: equality and hashing look at the configuration only).
#[derive(Clone, Copy, Debug)]
pub struct Node(u64);

impl Node {
    /// A node for `key` reached by moving `last` (`None` for the start).
    pub fn new(key: u64, last: Option<Limb>) -> Self {
        let tag = last.map_or(0, |l| l as u64 + 1);
        Self((key & KEY_MASK) | (tag << KEY_BITS))
    }

    /// The packed configuration.
    pub fn key(self) -> u64 {
        self.0 & KEY_MASK
    }

    /// The part moved last, if any.
    pub fn last(self) -> Option<Limb> {
        match self.0 >> KEY_BITS {
            0 => None,
            t => Limb::ALL.get(t as usize - 1).copied(),
        }
    }
}

/// The search's visited set keys a node by its packed configuration, which is the node's
/// identity: a slot there decides a duplicate without reading the node.
impl Keys<Node> for Packing {
    #[inline]
    fn key(&self, node: &Node) -> u64 {
        debug_assert!(node.key() >> self.key_bits() == 0, "a key of another packing");
        node.key()
    }

    fn bits(&self) -> u32 {
        self.key_bits()
    }

    fn identity(&self) -> bool {
        true
    }
}

/// The visited set's keys of [`Packing`] with the four feet as fibers (`search/fibers.rs`;
/// bit `i` of the kernel's skip set is foot `i`), for searches whose foot moves do not
/// depend on the foot's own cell (`Profile::moves_ignore_own_cell`), or without them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FootFibers {
    pk: Packing,
    masks: [u64; 4],
    n: usize,
}

impl FootFibers {
    /// The keys of `pk`, with the feet as fibers when `on`.
    pub(crate) fn new(pk: Packing, on: bool) -> Self {
        let masks = std::array::from_fn(|i| pk.foot_mask(i));
        let n = if on { 4 } else { 0 };
        Self { pk, masks, n }
    }

    /// Whether the feet are fibers.
    #[cfg(test)]
    pub(crate) fn fibers_on(&self) -> bool {
        self.n > 0
    }
}

impl Keys<Node> for FootFibers {
    #[inline]
    fn key(&self, node: &Node) -> u64 {
        self.pk.key(node)
    }

    fn bits(&self) -> u32 {
        self.pk.bits()
    }

    fn identity(&self) -> bool {
        true
    }

    fn fibers(&self) -> &[u64] {
        &self.masks[..self.n]
    }
}

impl PartialEq for Node {
    fn eq(&self, o: &Self) -> bool {
        self.key() == o.key()
    }
}

impl Eq for Node {}

impl Hash for Node {
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(self.key());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Robot, World};

    #[test]
    fn round_trip_and_width() {
        let env = Env::new(World::empty(40, 40), Robot::new(5.0));
        let p = Packing::new(&env).expect("fits");
        assert_eq!((p.body_bits, p.off_bits, p.key_bits()), (11, 7, 39));
        let cfg = Config::new(
            [
                Cell::new(0, 9),
                Cell::new(9, 9),
                Cell::new(0, 0),
                Cell::new(9, 4),
            ],
            Cell::new(5, 5),
        );
        let key = p.encode(&cfg).expect("encodes");
        assert!(key < 1 << 39);
        assert_eq!(p.decode(key), cfg);
        let n = Node::new(key, Some(Limb::Body));
        assert_eq!((n.key(), n.last()), (key, Some(Limb::Body)));
        assert_eq!(n, Node::new(key, None));
        let far = cfg.with(Limb::Foot1, Cell::new(11, 5));
        assert_eq!(p.encode(&far), None);
    }

    #[test]
    fn too_wide_worlds_are_refused() {
        let env = Env::new(World::empty(1024, 1024), Robot::new(30.0));
        assert_eq!(Packing::new(&env), None);
    }
}
