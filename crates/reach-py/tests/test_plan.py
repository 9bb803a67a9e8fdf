"""Plans: the same plans as the CLI, the documented arrays, the checker, plan files."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Optional

import numpy as np
import pytest
import reachbot
from conftest import SCENARIOS, cli_error, run_reach

PARTS = ["foot1", "foot2", "foot3", "foot4", "body"]

# (scenario, planner or None for the scenario's own): every planner that solves the paper
# scenarios in about a second, on both.
CASES = [(s, None) for s in SCENARIOS] + [
    (s, p) for s in ("empty10", "cluttered") for p in ("greedy-recover", "wastar", "hybrid")
] + [("empty10", "astar")]


def cli_plan(tmp_path: Path, scenario: str, *flags: object) -> tuple[dict, str, int]:
    """`reach plan --no-timing -o FILE`: the plan file as a dict and as text, and the exit code."""
    out = tmp_path / "cli.json"
    done = run_reach("plan", f"scenarios/{scenario}.ron", "--no-timing", "-o", out, *flags,
                     check_code=(0, 1, 3))
    text = out.read_text()
    return json.loads(text), text, done.returncode


def untimed(text: str) -> str:
    """Plan file text with the wall-clock figure zeroed, as `--no-timing` writes it."""
    return re.sub(r'"seconds": [0-9.eE+-]+', '"seconds": 0.0', text)


@pytest.mark.parametrize("scenario,planner", CASES, ids=[f"{s}-{p or 'own'}" for s, p in CASES])
def test_same_plan_as_the_cli(tmp_path: Path, scenario: str, planner: Optional[str]) -> None:
    flags = ["--planner", planner] if planner else []
    cli, cli_text, code = cli_plan(tmp_path, scenario, *flags)
    s = reachbot.Scenario.load(f"scenarios/{scenario}.ron")
    plan = s.plan(planner=planner or s.planner)
    assert plan.steps == [(s["limb"], tuple(s["to"])) for s in cli["steps"]]
    assert plan.actions == len(cli["steps"]) == cli["stats"]["actions"]
    assert (plan.status, plan.message, plan.planner) == (cli["status"], cli["message"], cli["planner"])
    assert plan.reached_goal == cli["reached_goal"]
    assert code == (0 if plan.reached_goal else 1)  # exit 1: stuck (empty10-strict's greedy)
    # The whole file, byte for byte, once the clock is zeroed.
    plan.save(tmp_path / "py.json")
    assert untimed((tmp_path / "py.json").read_text()) == cli_text


def test_budget_overrides_match_the_cli(tmp_path: Path) -> None:
    # An expansion budget makes the outcome deterministic: the same stop, the same bound.
    cli, _, code = cli_plan(tmp_path, "cluttered", "--planner", "bfs", "--max-expansions", "2000")
    assert code == 3
    plan = reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="bfs", max_expansions=2000)
    assert plan.status == cli["status"] == "budget_exhausted"
    assert plan.message == cli["message"]
    bound = re.search(r"at least (\d+) actions", plan.message)
    assert bound is not None and plan.lower_bound == int(bound.group(1))
    assert plan.actions == 0 and not plan.reached_goal
    assert plan.stats["expanded"] == cli["stats"]["expanded"]


def test_objective_time_is_the_cli_plan_byte_for_byte(tmp_path: Path) -> None:
    # `objective` goes through the same reach-core function as `reach plan --objective`.
    # auto under an expansion budget (and a clock that never fires) is deterministic and
    # fast; a time-optimal astar on empty10 takes minutes.
    budget = ("--max-expansions", "20000", "--max-seconds", "600")
    _, cli_text, code = cli_plan(
        tmp_path, "empty10", "--planner", "auto", "--objective", "time", *budget
    )
    assert code == 0
    plan = reachbot.Scenario.load("scenarios/empty10.ron").plan(
        planner="auto", objective="time", max_expansions=20000, max_seconds=600
    )
    actions = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="astar")
    plan.save(tmp_path / "py.json")
    assert untimed((tmp_path / "py.json").read_text()) == cli_text
    assert plan.trajectory()["total_s"] <= actions.trajectory()["total_s"]


@pytest.mark.parametrize("min_success", [None, 0.0, 0.5])
def test_objective_risk_and_min_success_are_the_cli_plan_byte_for_byte(
    tmp_path: Path, min_success: Optional[float]
) -> None:
    # `objective="risk"` and `min_success` go through the same reach-core function as
    # `reach plan --objective risk --min-success P`; an expansion budget keeps auto
    # deterministic. empty10's paper plans break the statics, so P 0.5 is refused.
    budget = ("--max-expansions", "20000", "--max-seconds", "600")
    extra = () if min_success is None else ("--min-success", str(min_success))
    cli, cli_text, code = cli_plan(
        tmp_path, "empty10", "--planner", "auto", "--objective", "risk", *extra, *budget
    )
    plan = reachbot.Scenario.load("scenarios/empty10.ron").plan(
        planner="auto", objective="risk", min_success=min_success,
        max_expansions=20000, max_seconds=600,
    )
    plan.save(tmp_path / "py.json")
    assert untimed((tmp_path / "py.json").read_text()) == cli_text
    assert cli["objective"] == "risk"
    assert code == (3 if min_success == 0.5 else 0)


def test_optimal_plan_is_its_own_lower_bound() -> None:
    plan = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="astar")
    assert plan.status == "optimal"
    assert plan.lower_bound == plan.actions
    greedy = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="greedy")
    assert greedy.lower_bound is None  # greedy proves nothing about the shortest plan


@pytest.mark.parametrize("scenario", ["empty10", "cluttered"])
def test_states_have_the_documented_shape_and_meaning(scenario: str) -> None:
    plan = reachbot.Scenario.load(f"scenarios/{scenario}.ron").plan(planner="greedy")
    states = plan.states
    assert isinstance(states, np.ndarray)
    assert states.dtype == np.int32
    assert states.shape == (plan.actions + 1, 5, 2)
    d = plan.to_dict()
    assert states[0].tolist() == d["start"]["feet"] + [d["start"]["body"]]
    assert states[-1].tolist() == d["goal"]["feet"] + [d["goal"]["body"]]
    # Each step moves exactly its part to its cell.
    for i, (part, cell) in enumerate(plan.steps):
        k = PARTS.index(part)
        expected = states[i].copy()
        expected[k] = cell
        assert (states[i + 1] == expected).all(), f"step {i + 1}"
        assert states[i + 1].tolist() == d["steps"][i]["state"]["feet"] + [d["steps"][i]["state"]["body"]]


def test_steps_are_parts_and_cells() -> None:
    plan = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="greedy")
    assert plan.steps, "the greedy plan of empty10 has actions"
    for part, (x, y) in plan.steps:
        assert part in PARTS and isinstance(x, int) and isinstance(y, int)


@pytest.mark.parametrize("ext", ["json", "ron"])
def test_plan_file_round_trips_through_reach_check(tmp_path: Path, ext: str) -> None:
    plan = reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="greedy")
    path = tmp_path / f"cluttered.plan.{ext}"
    plan.save(path)
    done = run_reach("check", path)
    assert done.stdout == (
        f"{path}: valid: {plan.actions} actions, {plan.actions + 1} configurations legal "
        "under `paper`, reaches the goal\n"
    )
    again = reachbot.Plan.load(path)
    assert again.to_dict() == plan.to_dict()
    assert again.steps == plan.steps and (again.states == plan.states).all()
    again.check()


def tampered(tmp_path: Path, edit) -> Path:
    """The cluttered greedy plan, saved, edited as JSON by `edit(dict)`."""
    plan = reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="greedy")
    d = plan.to_dict()
    edit(d)
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(d, indent=2))
    return path


def test_checker_violation_names_step_part_and_rule_as_the_cli(tmp_path: Path) -> None:
    # Step 1 moves foot2; send it far out of reach (and record the state it gives).
    def far_foot(d: dict) -> None:
        step = d["steps"][0]
        assert step["limb"] == "foot2"
        step["to"] = [30, 30]
        step["state"]["feet"][1] = [30, 30]

    path = tampered(tmp_path, far_foot)
    done = run_reach("check", path, check_code=(1,))
    prefix = f"{path}: invalid: "
    assert done.stdout.startswith(prefix)
    with pytest.raises(reachbot.PlanError) as caught:
        reachbot.Plan.load(path).check()
    e = caught.value
    assert str(e) == done.stdout[len(prefix) : -1]
    assert (e.step, e.part) == (1, "foot2")
    assert e.rule not in ("", "plan")  # a rule of the profile, not a malformed file
    assert str(e).startswith("step 1 (foot2): ")


def test_inconsistent_plan_is_a_plan_rule_violation(tmp_path: Path) -> None:
    def wrong_state(d: dict) -> None:
        d["steps"][2]["state"]["body"] = [0, 0]

    path = tampered(tmp_path, wrong_state)
    done = run_reach("check", path, check_code=(1,))
    with pytest.raises(reachbot.PlanError) as caught:
        reachbot.Plan.load(path).check()
    assert str(caught.value) == done.stdout.split(": invalid: ", 1)[1].rstrip("\n")
    assert (caught.value.step, caught.value.rule) == (3, "plan")


@pytest.mark.parametrize(
    "name,text",
    [
        ("not-json.json", "{\"format\": "),
        ("other-format.json", None),
        ("plan.txt", "{}"),
    ],
)
def test_bad_plan_file_raises_the_cli_message(tmp_path: Path, name: str, text: Optional[str]) -> None:
    path = tmp_path / name
    if text is None:
        d = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="greedy").to_dict()
        d["format"] = "reachbot-plan/99"
        text = json.dumps(d)
    path.write_text(text)
    expected = cli_error("check", path)
    with pytest.raises(reachbot.PlanFileError) as caught:
        reachbot.Plan.load(path)
    assert str(caught.value) == expected


def test_saving_into_a_missing_folder_is_an_os_error(tmp_path: Path) -> None:
    plan = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="greedy")
    with pytest.raises(FileNotFoundError, match=re.escape(str(tmp_path / "no" / "p.json"))):
        plan.save(tmp_path / "no" / "p.json")


def test_plan_error_keeps_its_attributes_through_pickling() -> None:
    # multiprocessing and concurrent.futures send exceptions between processes pickled.
    import pickle

    e = pickle.loads(pickle.dumps(reachbot.PlanError("step 2 (body): ...", 2, "body", "reach")))
    assert (str(e), e.step, e.part, e.rule) == ("step 2 (body): ...", 2, "body", "reach")


def test_bounded_plans_give_their_length_over_the_factor() -> None:
    s = reachbot.Scenario.load("scenarios/empty10.ron")
    optimal = s.plan(planner="astar").actions
    plan = s.plan(planner="wastar", weight=2.0)
    assert plan.reached_goal
    if plan.status == "bounded":
        factor = float(re.search(r"within ([0-9.]+) x optimal", plan.message).group(1))
        assert plan.lower_bound == int(np.ceil(plan.actions / factor - 1e-9))
    else:  # wastar proved its plan optimal
        assert plan.status == "optimal" and plan.lower_bound == plan.actions
    assert plan.lower_bound is not None and 0 < plan.lower_bound <= optimal <= plan.actions


def test_a_kept_seed_gives_its_length_over_the_factor() -> None:
    # wastar out of budget at once keeps its greedy seed, with the factor it can prove.
    plan = reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="wastar", max_expansions=1)
    assert plan.status == "budget_exhausted" and plan.reached_goal, plan.message
    m = re.search(r"at most ([0-9.]+) x optimal", plan.message)
    if m is None:
        assert plan.lower_bound is None, plan.message
    else:
        assert plan.lower_bound == int(np.ceil(plan.actions / float(m.group(1)) - 1e-9))
        assert plan.lower_bound <= plan.actions


def test_a_loaded_plan_file_knows_only_an_optimal_length(tmp_path: Path) -> None:
    s = reachbot.Scenario.load("scenarios/empty10.ron")
    for planner, bound in [("astar", True), ("greedy", False)]:
        plan = s.plan(planner=planner)
        plan.save(tmp_path / "p.json")
        again = reachbot.Plan.load(tmp_path / "p.json")
        assert again.lower_bound == (plan.actions if bound else None)


def test_the_default_planner_is_the_module_constant(monkeypatch: pytest.MonkeyPatch) -> None:
    # The default names a planner the module has; `plan()` runs it, read at each call.
    assert reachbot.DEFAULT_PLANNER in reachbot.PLANNERS
    s = reachbot.Scenario.load("scenarios/empty10.ron")
    plan = s.plan()
    assert plan.planner == reachbot.DEFAULT_PLANNER and plan.reached_goal
    plan.check()
    other = "astar" if reachbot.DEFAULT_PLANNER != "astar" else "greedy"
    monkeypatch.setattr(reachbot, "DEFAULT_PLANNER", other)
    assert s.plan().planner == other
    # The scenario's own planner, by name.
    assert s.plan(planner=s.planner).planner == s.planner
