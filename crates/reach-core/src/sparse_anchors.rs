//! Sparse anchor points (the paper's future work): generating them, and standing on them.
//!
//! A world may list its graspable cells (`world.anchors`); feet may then stand only there
//! (the [`OnAnchors`](crate::rules::OnAnchors) rule, in every profile).

use crate::rng::SplitMix64;
use crate::{Cell, Config, Env, Profile, World, STANCE_OFFSETS};

/// Anchor cells drawn at random: every free (unblocked) cell of the world, visited row by
/// row from the bottom (y, then x, ascending), is an anchor with probability `density`,
/// one [`SplitMix64::chance`] draw per free cell. The same world, density and generator
/// state give the same anchors on every machine.
pub fn generate_anchors(world: &World, density: f64, rng: &mut SplitMix64) -> Vec<Cell> {
    let mut anchors = Vec::new();
    for y in 0..world.height {
        for x in 0..world.width {
            let c = Cell::new(x, y);
            if world.obstacles.iter().any(|o| o.blocks(c)) {
                continue;
            }
            if rng.chance(density) {
                anchors.push(c);
            }
        }
    }
    anchors
}

/// How many candidate cells per foot [`stance_around`] tries.
pub const CANDIDATES_PER_FOOT: usize = 5;

/// A legal configuration with its body on `body`: the default stance when it is legal,
/// otherwise (typically because its cells are not anchors) the first legal combination of
/// each foot's nearest graspable cells on its own side of the body (foot1 up-left, foot2
/// up-right, foot3 down-left, foot4 down-right), the [`CANDIDATES_PER_FOOT`] nearest to
/// its default cell per foot, tried in order (nearest first, ties by x then y).
pub fn stance_around(env: &Env, profile: &Profile, body: Cell) -> Option<Config> {
    let default = Config::default_stance(body);
    if profile.is_legal(env, &default) {
        return Some(default);
    }
    let side = |i: usize| -> Vec<Cell> {
        let (ox, oy) = STANCE_OFFSETS[i];
        let home = default.feet[i];
        let mut cells: Vec<Cell> = env
            .cells_within_reach(body)
            .filter(|&c| c != body && (c.x - body.x) * ox >= 0 && (c.y - body.y) * oy >= 0)
            .filter(|&c| env.graspable(c) && !env.blocked(c))
            .collect();
        cells.sort_by_key(|&c| (c.dist_sq(home), c.x, c.y));
        cells.truncate(CANDIDATES_PER_FOOT);
        cells
    };
    let sides = [side(0), side(1), side(2), side(3)];
    for &a in &sides[0] {
        for &b in &sides[1] {
            for &c in &sides[2] {
                for &d in &sides[3] {
                    let cfg = Config::new([a, b, c, d], body);
                    if profile.is_legal(env, &cfg) {
                        return Some(cfg);
                    }
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ProfileName, Rect, Robot};

    #[test]
    fn anchors_are_deterministic_free_and_about_dense_enough() {
        let mut w = World::empty(40, 40);
        w.obstacles
            .push(Rect::new(Cell::new(8, 8), Cell::new(16, 12)));
        let a = generate_anchors(&w, 0.3, &mut SplitMix64::new(1));
        let b = generate_anchors(&w, 0.3, &mut SplitMix64::new(1));
        assert_eq!(a, b);
        assert_ne!(a, generate_anchors(&w, 0.3, &mut SplitMix64::new(2)));
        assert!(a.iter().all(|c| !w.obstacles[0].blocks(*c)));
        // 1568 free cells at 0.3: 470 +- 18 expected. Pinned exactly; an independent
        // Python transcription of SplitMix64 and this rule gives the same cells.
        assert_eq!(a.len(), 501);
        assert_eq!(
            &a[..3],
            &[Cell::new(8, 0), Cell::new(15, 0), Cell::new(20, 0)]
        );
    }

    #[test]
    fn stances_stand_on_anchors() {
        let profile = Profile::new(ProfileName::Strict);
        let body = Cell::new(10, 10);
        let mut w = World::empty(20, 20);
        // No default-stance cell is an anchor; one cell per side further out is.
        w.anchors = Some(vec![
            Cell::new(8, 12),
            Cell::new(12, 13),
            Cell::new(7, 8),
            Cell::new(12, 8),
        ]);
        let env = Env::new(w, Robot { max_reach: 5.0 });
        let cfg = stance_around(&env, &profile, body).expect("a stance");
        assert_eq!(
            cfg.feet,
            [
                Cell::new(8, 12),
                Cell::new(12, 13),
                Cell::new(7, 8),
                Cell::new(12, 8)
            ]
        );
        assert!(profile.is_legal(&env, &cfg));
        // Without an anchor down-right there is none.
        let mut w = env.world().clone();
        w.anchors.as_mut().expect("anchors").pop();
        let env = Env::new(w, Robot { max_reach: 5.0 });
        assert_eq!(stance_around(&env, &profile, body), None);
    }
}
