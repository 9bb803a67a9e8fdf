//! The plan checker: replays a plan against its world and profile, independently of the
//! planners (it applies the constraint checks to each configuration, never a planner's
//! candidate filtering).

use super::PlanFile;
use crate::{Env, Limb, Profile};
use std::fmt;

/// What a successful check saw.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckReport {
    /// Number of actions replayed.
    pub steps: usize,
    /// Number of configurations judged (the start and one per action).
    pub configurations: usize,
    /// Whether the plan ends on its goal.
    pub reached_goal: bool,
}

/// The first thing wrong with a plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanViolation {
    /// Step number, 1-based; 0 is the start configuration.
    pub step: usize,
    /// The part concerned, if one.
    pub limb: Option<Limb>,
    /// The rule broken (a constraint name, or `plan` for an inconsistent file).
    pub rule: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for PlanViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.step == 0 {
            write!(f, "start")?;
        } else {
            write!(f, "step {}", self.step)?;
        }
        if let Some(l) = self.limb {
            write!(f, " ({l})")?;
        }
        write!(f, ": {}", self.message)
    }
}

fn plan_error(step: usize, limb: Option<Limb>, message: String) -> PlanViolation {
    PlanViolation {
        step,
        limb,
        rule: "plan".into(),
        message,
    }
}

/// Replays every action of `plan`: each step must move exactly its named part to its `to`
/// cell, the recorded state must be that result (a plan file that leaves a step's state out
/// gets that result when read, see [`super`]), every configuration must obey every state
/// rule and every action every motion rule of the plan's profile, and `reached_goal` must
/// tell the truth.
pub fn check_plan(plan: &PlanFile) -> Result<CheckReport, PlanViolation> {
    let env = Env::new(plan.world.clone(), plan.robot);
    let profile = Profile::new(plan.constraints);
    let rule_err = |step: usize, limb: Option<Limb>, v: crate::Violation| PlanViolation {
        step,
        limb: limb.or_else(|| v.limbs().first().copied()),
        rule: v.rule.to_string(),
        message: v.to_string(),
    };
    profile
        .check(&env, &plan.start)
        .map_err(|v| rule_err(0, None, v))?;
    let mut cur = plan.start;
    for (i, step) in plan.steps.iter().enumerate() {
        let n = i + 1;
        if step.to == cur.get(step.limb) {
            return Err(plan_error(
                n,
                Some(step.limb),
                format!("{} does not move (no-op action)", step.limb),
            ));
        }
        let next = cur.with(step.limb, step.to);
        if next != step.state {
            return Err(plan_error(
                n,
                Some(step.limb),
                format!(
                    "recorded state ({}) is not the result of moving {} to {} ({next})",
                    step.state, step.limb, step.to
                ),
            ));
        }
        profile
            .check(&env, &next)
            .map_err(|v| rule_err(n, Some(step.limb), v))?;
        for m in profile.motion_rules() {
            m.check_motion(&env, &cur, step.limb, step.to)
                .map_err(|v| rule_err(n, Some(step.limb), v))?;
        }
        cur = next;
    }
    let reached = cur == plan.goal;
    if reached != plan.reached_goal {
        return Err(plan_error(
            plan.steps.len(),
            None,
            format!(
                "the file says reached_goal = {} but the last configuration ({cur}) {} the goal ({})",
                plan.reached_goal,
                if reached { "is" } else { "is not" },
                plan.goal
            ),
        ));
    }
    Ok(CheckReport {
        steps: plan.steps.len(),
        configurations: plan.steps.len() + 1,
        reached_goal: reached,
    })
}
