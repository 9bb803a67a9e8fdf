"""Parity: each `reach` command and its Python twin, on the same inputs, give the same bytes
(the wall-clock figure aside: both plan with `--no-timing` / `no_timing=True`). Both call
reach-core's front door (read, override, solve and re-check, build the plan file, time it
under the scenario's own motion model), so they are equal by construction; this pins it.

Scenarios: the paper's empty10 and cluttered, and empty10 under the strict profile with a
robot of its own motion model (slow booms, long grasps)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import reachbot
from conftest import run_reach

#: A robot with its own motion model: the trajectory, the smooth GIF and the viewer time
#: the plan under it, not the default model.
SLOW_ROBOT = "robot: (max_reach: 5.0, extend_speed: 0.2, grasp_s: 5.0)"


#: The planner each scenario is planned with: deterministic and fast (greedy gets stuck
#: under strict; greedy-recover reaches the goal there).
PLANNER = {"empty10": "greedy", "cluttered": "greedy", "strict-slow": "greedy-recover"}


def scenario_file(name: str, tmp: Path) -> Path:
    """The scenario file: a paper scenario as it is, or the strict one with SLOW_ROBOT."""
    if name != "strict-slow":
        return Path(f"scenarios/{name}.ron")
    text = Path("scenarios/empty10-strict.ron").read_text()
    assert "robot: (max_reach: 5.0)" in text
    path = tmp / "strict-slow.ron"
    path.write_text(text.replace("robot: (max_reach: 5.0)", SLOW_ROBOT))
    return path


@pytest.fixture(scope="module", params=["empty10", "cluttered", "strict-slow"])
def pair(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    """The scenario, planned by `reach plan` (its plan file) and by `Scenario.plan`."""
    tmp = tmp_path_factory.mktemp(request.param)
    scenario = scenario_file(request.param, tmp)
    cli_plan = tmp / "cli.plan.json"
    run_reach(
        "plan", scenario, "--planner", PLANNER[request.param], "--no-timing", "--timed",
        "-o", cli_plan,
    )
    plan = reachbot.Scenario.load(scenario).plan(
        planner=PLANNER[request.param], no_timing=True, timed=True
    )
    assert plan.reached_goal, plan.message
    return tmp, cli_plan, plan


def test_plan_files_are_the_same_bytes(pair) -> None:
    tmp, cli_plan, plan = pair
    plan.save(tmp / "py.plan.json")
    assert (tmp / "py.plan.json").read_bytes() == cli_plan.read_bytes()
    plan.save(tmp / "py.plan.ron")
    # The CLI's file read back by Python writes the same RON.
    again = reachbot.Plan.load(cli_plan)
    again.save(tmp / "again.plan.ron")
    assert (tmp / "again.plan.ron").read_bytes() == (tmp / "py.plan.ron").read_bytes()


def test_check_gives_the_same_verdict(pair) -> None:
    _, cli_plan, plan = pair
    done = run_reach("check", cli_plan, check_code=(0, 1))
    if done.returncode == 0:
        assert plan.check() is None
    else:
        with pytest.raises(reachbot.PlanError):
            plan.check()


def test_trajectory_files_are_the_same_bytes(pair) -> None:
    tmp, cli_plan, plan = pair
    if plan.actions == 0:
        pytest.skip("no actions to time")
    for ext in ["json", "csv"]:
        run_reach("trajectory", cli_plan, "-o", tmp / f"cli.t.{ext}", check_code=(0, 1))
        plan.write_trajectory(tmp / f"py.t.{ext}")
        assert (tmp / f"py.t.{ext}").read_bytes() == (tmp / f"cli.t.{ext}").read_bytes()


def test_frames_are_the_same_pixels(pair) -> None:
    tmp, cli_plan, plan = pair
    run_reach("render", cli_plan, "--frames", tmp / "frames")
    frames = plan.frames()
    pngs = sorted((tmp / "frames").glob("*.png"))
    assert len(pngs) == frames.shape[0] == plan.actions + 1
    for i in sorted({0, len(pngs) // 2, len(pngs) - 1}):
        assert np.array_equal(np.asarray(Image.open(pngs[i]).convert("RGB")), frames[i])


def test_gifs_are_the_same_bytes(pair) -> None:
    tmp, cli_plan, plan = pair
    run_reach("render", cli_plan, "-o", tmp / "cli.gif")
    assert plan.gif_bytes() == (tmp / "cli.gif").read_bytes()


def test_smooth_gifs_are_the_same_bytes(pair) -> None:
    tmp, cli_plan, plan = pair
    if plan.actions == 0:
        pytest.skip("no actions to time")
    run_reach("render", cli_plan, "--smooth", "--speed", "200", "-o", tmp / "cli.smooth.gif")
    assert plan.gif_bytes(smooth=True, speed=200.0) == (tmp / "cli.smooth.gif").read_bytes()


def test_viewer_pages_are_the_same_bytes(pair) -> None:
    tmp, cli_plan, plan = pair
    if plan.actions == 0:
        pytest.skip("no actions to view")
    done = run_reach("check", cli_plan, check_code=(0, 1))
    if done.returncode != 0:
        pytest.skip("an invalid plan is not viewed")
    run_reach("view", cli_plan, "-o", tmp / "cli.html")
    plan.view(tmp / "py.html")
    assert (tmp / "py.html").read_bytes() == (tmp / "cli.html").read_bytes()


def test_the_strict_robot_is_timed_under_its_own_model(pair) -> None:
    tmp, cli_plan, plan = pair
    if "strict" not in str(tmp) or plan.actions == 0:
        pytest.skip("the strict scenario with its own motion model only")
    default = reachbot.Scenario.load("scenarios/empty10-strict.ron").plan(
        planner="greedy-recover"
    )
    assert plan.actions == default.actions
    assert plan.trajectory()["total_s"] > default.trajectory()["total_s"]


def test_every_planner_flag_of_the_cli_is_a_python_option() -> None:
    # `reach plan --help` lists the flags; each is a keyword of Scenario.plan (`output`
    # aside: Python saves with Plan.save).
    import inspect

    text = run_reach("plan", "--help").stdout
    flags = {
        w[2:].split("=")[0].replace("-", "_")
        for w in text.split()
        if w.startswith("--") and w not in ("--help", "--output")
    }
    params = set(inspect.signature(reachbot.Scenario.plan).parameters)
    assert flags - {"help", "output"} <= params, sorted(flags - params)


@pytest.mark.parametrize("name", ["empty10", "cluttered", "strict-slow"])
@pytest.mark.parametrize("constraints", [None, "strict"])
def test_bench_rows_are_the_same_bytes(name: str, constraints, tmp_path: Path) -> None:
    # `reach bench` on a folder holding the one scenario, and `Scenario.bench_row`.
    suite = tmp_path / "suite"
    suite.mkdir()
    source = scenario_file(name, tmp_path)
    (suite / source.name).write_bytes(source.read_bytes())
    args = ["bench", suite, "--planners", PLANNER[name], "--no-timing", "--jobs", "1"]
    options = {}
    if constraints:
        args += ["--constraints", constraints]
        options["constraints"] = constraints
    run_reach(*args, "--out", tmp_path / "out")
    header, row = (tmp_path / "out" / "bench.csv").read_text().splitlines()
    assert header.startswith("scenario,planner,status,")
    py = reachbot.Scenario.load(source).bench_row(PLANNER[name], no_timing=True, **options)
    assert py == row


def test_bench_row_refuses_what_bench_refuses() -> None:
    scenario = reachbot.Scenario.load("scenarios/empty10.ron")
    with pytest.raises(ValueError, match="max_seconds -1 must be a positive number"):
        scenario.bench_row("greedy", max_seconds=-1.0)
    with pytest.raises(ValueError, match="planner: "):
        scenario.bench_row("no-such-planner")
