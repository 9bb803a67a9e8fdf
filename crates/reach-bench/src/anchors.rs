//! Sparse anchor points (the paper's future work): generating them.
//!
//! A world may list its graspable cells (`world.anchors`); feet may then stand only there
//! (the [`OnAnchors`](reach_core::OnAnchors) rule, in every profile, and
//! [`stance_around`](reach_core::stance_around) finds a stance on them).

use crate::rng::SplitMix64;
use reach_core::{Cell, World};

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

#[cfg(test)]
mod tests {
    use super::*;
    use reach_core::Rect;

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
}
