//! Action elimination: shortening a plan by dropping actions it does not need.

use super::{Problem, Step};

/// Action elimination (Nakhost and Mueller 2010, as Fast Downward's `action_elimination`):
/// for each action in turn, drop it and replay the rest from the state before it, dropping
/// every later action that became illegal or a no-op; keep the shorter plan when it still
/// ends on the goal. Every kept plan is legal by construction (each kept move is checked by
/// the profile, from the state the kept moves before it reach), and never longer than
/// `steps`.
pub(crate) fn eliminate_actions(problem: &Problem, steps: &[Step]) -> Vec<Step> {
    let mut plan: Vec<Step> = steps.to_vec();
    let mut prefix = problem.start;
    let mut i = 0;
    while i < plan.len() {
        let mut cur = prefix;
        let mut kept = Vec::with_capacity(plan.len());
        for s in &plan[i + 1..] {
            if cur.get(s.limb) == s.to {
                continue;
            }
            if problem
                .profile
                .check_move(&problem.env, &cur, s.limb, s.to)
                .is_ok()
            {
                cur = cur.with(s.limb, s.to);
                kept.push(Step::new(s.limb, s.to, cur));
            }
        }
        if cur == problem.goal && kept.len() < plan.len() - i {
            plan.truncate(i);
            plan.extend(kept);
        } else {
            prefix = plan[i].state;
            i += 1;
        }
    }
    plan
}
