//! Which shard a Slurm job-array task runs, from the variables Slurm sets in each task:
//! `SLURM_ARRAY_TASK_ID` (this task's index), `SLURM_ARRAY_TASK_COUNT`,
//! `SLURM_ARRAY_TASK_MIN`, `SLURM_ARRAY_TASK_MAX` and `SLURM_ARRAY_TASK_STEP` (the array's).
//!
//! Array index `MIN` is shard 1 of `COUNT`, so `--array=1-100` and `--array=0-99` both give
//! shards 1..100. An array whose indices are not consecutive (a step, `--array=0-9:2`, or a
//! list with gaps, `--array=17,63`) is refused: its indices are not a study's shards. A
//! rerun of some tasks in a new array says the study's shape instead
//! ([`StudyShape`]: `N` shards, index `B` is shard 1), and then only the task's own index is
//! read.

use crate::shard::{Shard, StudyShape};
use crate::BenchError;
use serde::{Deserialize, Serialize};

/// The array task a shard ran as (recorded in its manifest, so that a merge can say which
/// array index to resubmit for a missing shard).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArrayTask {
    /// `SLURM_ARRAY_JOB_ID`, when set.
    pub job: Option<String>,
    /// `SLURM_ARRAY_TASK_ID`.
    pub task: u64,
    /// The array index of shard 1.
    pub base: u64,
}

fn number(var: &impl Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>, BenchError> {
    match var(name) {
        None => Ok(None),
        Some(v) => v
            .trim()
            .parse()
            .map(Some)
            .map_err(|_| BenchError::Slurm(format!("{name} is `{v}`, not a whole number"))),
    }
}

fn required(var: &impl Fn(&str) -> Option<String>, name: &str) -> Result<u64, BenchError> {
    number(var, name)?.ok_or_else(|| BenchError::Slurm(format!("{name} is not set")))
}

/// The shard of this array task: `var` reads an environment variable (`std::env::var(..).ok()`
/// in a real task). With `study`, only `SLURM_ARRAY_TASK_ID` is read.
pub fn shard_of_task(
    study: Option<StudyShape>,
    var: impl Fn(&str) -> Option<String>,
) -> Result<(Shard, ArrayTask), BenchError> {
    let Some(id) = number(&var, "SLURM_ARRAY_TASK_ID")? else {
        return Err(BenchError::Slurm(
            "SLURM_ARRAY_TASK_ID is not set: this is not a task of a Slurm job array \
             (submit with sbatch --array=1-N)"
                .into(),
        ));
    };
    let shape = match study {
        Some(shape) => shape,
        None => {
            let count = required(&var, "SLURM_ARRAY_TASK_COUNT")?;
            let min = required(&var, "SLURM_ARRAY_TASK_MIN")?;
            let step = number(&var, "SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
            let max = number(&var, "SLURM_ARRAY_TASK_MAX")?;
            if step != 1 {
                return Err(BenchError::Slurm(format!(
                    "the job array steps by {step} (SLURM_ARRAY_TASK_STEP={step}, as from \
                     --array=0-9:2), so its indices are not a study's shards: submit \
                     consecutive indices (--array=1-N), or give the study's shape as slurm/N@B"
                )));
            }
            if let Some(max) = max {
                if max < min || max - min + 1 != count {
                    return Err(BenchError::Slurm(format!(
                        "the job array's {count} tasks do not fill its indices {min}..{max} \
                         (SLURM_ARRAY_TASK_COUNT={count}, SLURM_ARRAY_TASK_MIN={min}, \
                         SLURM_ARRAY_TASK_MAX={max}), as in a rerun of some tasks \
                         (--array=17,63): give the study's shape as slurm/N@B"
                    )));
                }
            }
            if count == 0 {
                return Err(BenchError::Slurm("SLURM_ARRAY_TASK_COUNT is 0".into()));
            }
            StudyShape {
                shards: usize::try_from(count).unwrap_or(usize::MAX),
                base: min,
            }
        }
    };
    let StudyShape { shards, base } = shape;
    let index = id
        .checked_sub(base)
        .and_then(|k| usize::try_from(k).ok())
        .and_then(|k| k.checked_add(1));
    match index {
        Some(index) if index <= shards => Ok((
            Shard {
                index,
                count: shards,
            },
            ArrayTask {
                job: var("SLURM_ARRAY_JOB_ID"),
                task: id,
                base,
            },
        )),
        _ => Err(BenchError::Slurm(format!(
            "array index {id} (SLURM_ARRAY_TASK_ID) is not one of the study's shards: \
             indices {base}..{} are shards 1..{shards}",
            base.saturating_add(shards as u64 - 1)
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    fn shard(index: usize, count: usize) -> Shard {
        Shard { index, count }
    }

    #[test]
    fn the_lowest_index_is_shard_one() {
        let zero_based = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "10"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "9"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
            ("SLURM_ARRAY_JOB_ID", "77"),
        ];
        let (s, task) = shard_of_task(None, env(&zero_based)).unwrap();
        assert_eq!(s, shard(4, 10));
        assert_eq!(
            task,
            ArrayTask {
                job: Some("77".into()),
                task: 3,
                base: 0
            }
        );
        // MAX and STEP are optional.
        let short = [
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ];
        assert_eq!(shard_of_task(None, env(&short)).unwrap().0, shard(4, 4));
    }

    #[test]
    fn a_given_study_shape_reads_only_the_task_index() {
        let rerun = [
            ("SLURM_ARRAY_TASK_ID", "63"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SLURM_ARRAY_TASK_MIN", "17"),
            ("SLURM_ARRAY_TASK_MAX", "63"),
            ("SLURM_ARRAY_TASK_STEP", "46"),
        ];
        let study = StudyShape {
            shards: 100,
            base: 1,
        };
        assert_eq!(
            shard_of_task(Some(study), env(&rerun)).unwrap().0,
            shard(63, 100)
        );
        assert!(shard_of_task(None, env(&rerun)).is_err());
        let outside = [("SLURM_ARRAY_TASK_ID", "101")];
        assert_eq!(
            shard_of_task(Some(study), env(&outside)),
            Err(BenchError::Slurm(
                "array index 101 (SLURM_ARRAY_TASK_ID) is not one of the study's shards: \
                 indices 1..100 are shards 1..100"
                    .into()
            ))
        );
        let below = [("SLURM_ARRAY_TASK_ID", "0")];
        assert!(shard_of_task(Some(study), env(&below)).is_err());
    }

    #[test]
    fn bad_variables_are_named() {
        assert_eq!(
            shard_of_task(None, env(&[("SLURM_ARRAY_TASK_ID", "1")])),
            Err(BenchError::Slurm(
                "SLURM_ARRAY_TASK_COUNT is not set".into()
            ))
        );
        let bad = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "four"),
        ];
        assert_eq!(
            shard_of_task(None, env(&bad)),
            Err(BenchError::Slurm(
                "SLURM_ARRAY_TASK_COUNT is `four`, not a whole number".into()
            ))
        );
    }
}
