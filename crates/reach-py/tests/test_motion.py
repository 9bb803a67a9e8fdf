"""Trajectories and the smooth animation: documented arrays that agree with the plan."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest
import reachbot
from conftest import run_reach
from PIL import Image

PER_SAMPLE = {"t": np.float64, "action": np.int64, "held": np.bool_}
PAIRS = ["body", "body_rate"]
PER_BOOM = ["length", "angle", "rate", "swivel_rate", "tension"]
PHASES = {"release", "retract", "swivel", "extend", "grasp", "translate"}


@pytest.fixture(scope="module")
def greedy() -> reachbot.Plan:
    return reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="greedy")


def cli_knows(*args: str) -> bool:
    """Whether this checkout's `reach` takes the command or flag (the motion commands)."""
    done = run_reach(*args[:-1], "--help", check_code=(0, 2))
    return done.returncode == 0 and args[-1] in done.stdout


def test_trajectory_arrays_have_the_documented_shapes(greedy: reachbot.Plan) -> None:
    tr = greedy.trajectory()
    n = len(tr["t"])
    assert n > 2 * greedy.actions  # each action's start and end at least
    for key, dtype in PER_SAMPLE.items():
        assert tr[key].dtype == dtype and tr[key].shape == (n,), key
    assert tr["phase"].shape == (n,) and set(tr["phase"].tolist()) <= PHASES
    for key in PAIRS:
        assert tr[key].dtype == np.float64 and tr[key].shape == (n, 2), key
    for key in PER_BOOM:
        assert tr[key].dtype == np.float64 and tr[key].shape == (n, 4), key
    assert tr["contact"].dtype == np.bool_ and tr["contact"].shape == (n, 4)
    assert isinstance(tr["total_s"], float) and isinstance(tr["violations"], list)


def test_trajectory_follows_the_plan(greedy: reachbot.Plan) -> None:
    tr = greedy.trajectory(rate_hz=5.0)
    t, action, states = tr["t"], tr["action"], greedy.states
    assert t[0] == 0.0 and t[-1] == tr["total_s"] > 0
    assert (np.diff(t) >= 0).all(), "time runs forward"
    assert action.min() == 1 and action.max() == greedy.actions
    assert (np.diff(action) >= 0).all()
    for k in range(1, greedy.actions + 1):
        rows = np.flatnonzero(action == k)
        first, last = rows[0], rows[-1]
        # At rest on the configurations the action joins: the body on its cell.
        assert tr["body"][first].tolist() == states[k - 1][4].tolist(), f"action {k} start"
        assert tr["body"][last].tolist() == states[k][4].tolist(), f"action {k} end"
        part = greedy.steps[k - 1][0]
        if part != "body":
            # Only the moving boom lets go.
            boom = int(part[-1]) - 1
            still = [b for b in range(4) if b != boom]
            assert tr["contact"][rows][:, still].all(), f"action {k}"
            assert not tr["contact"][rows, boom].all(), f"action {k}"
    # Samples at 5 Hz, plus both ends of each action.
    assert len(t) >= tr["total_s"] * 5
    lengths = tr["length"]
    assert (lengths >= 0.5 - 1e-6).all()  # the default model's boom_min
    assert (tr["tension"][~tr["contact"]] == 0).all(), "a boom in the air pulls nothing"


def test_a_strict_plan_breaks_no_limit_of_the_default_model() -> None:
    plan = reachbot.Scenario.load("scenarios/cluttered-strict.ron").plan(planner="greedy-recover")
    assert plan.reached_goal
    tr = plan.trajectory()
    assert tr["violations"] == []
    assert tr["held"].all()


def test_a_bad_rate_raises_value_error(greedy: reachbot.Plan) -> None:
    with pytest.raises(ValueError, match="it must be above 0 and at most 1000"):
        greedy.trajectory(rate_hz=0.0)


def test_a_plan_file_moving_two_parts_has_no_trajectory(tmp_path: Path, greedy) -> None:
    d = greedy.to_dict()
    d["steps"][0]["state"]["body"] = [0, 0]  # step 1 moves foot2 and, now, the body
    path = tmp_path / "two.json"
    path.write_text(json.dumps(d))
    with pytest.raises(reachbot.PlanError, match=r"^step 1: 2 parts move") as caught:
        reachbot.Plan.load(path).trajectory()
    assert (caught.value.step, caught.value.part, caught.value.rule) == (1, None, "plan")


def test_trajectory_is_the_cli_trajectory_file(tmp_path: Path, greedy) -> None:
    if not cli_knows("trajectory"):
        pytest.skip("this checkout's `reach` has no `trajectory` command")
    greedy.save(tmp_path / "plan.json")
    # The paper-profile greedy plan breaks the default physical model in places (tensions):
    # the CLI then exits 1 and still writes the whole trajectory.
    run_reach(
        "trajectory", tmp_path / "plan.json", "-o", tmp_path / "t.json", "--rate", "10",
        check_code=(1,),
    )
    cli = json.loads((tmp_path / "t.json").read_text())
    tr = greedy.trajectory(rate_hz=10.0)
    assert len(tr["violations"]) == len(cli["violations"]) > 0
    assert tr["total_s"] == cli["total_s"]
    assert tr["t"].tolist() == [s["t"] for s in cli["samples"]]
    assert tr["length"].tolist() == [[b["length"] for b in s["booms"]] for s in cli["samples"]]
    assert tr["tension"].tolist() == [[b["tension"] for b in s["booms"]] for s in cli["samples"]]


SLOW_ROBOT = "robot: (max_reach: 5.0, extend_speed: 0.2, grasp_s: 5.0)"


def test_trajectory_times_the_plan_under_the_scenarios_own_motion_model(tmp_path: Path) -> None:
    # empty10 with a slow robot: the CLI times its greedy plan at 551.5 s; under the
    # default model (what Python once used) it takes 316.0 s.
    text = Path("scenarios/empty10.ron").read_text()
    assert "robot: (max_reach: 5.0)" in text
    (tmp_path / "slow.ron").write_text(text.replace("robot: (max_reach: 5.0)", SLOW_ROBOT))
    plan = reachbot.Scenario.load(tmp_path / "slow.ron").plan(planner="greedy")
    default = reachbot.Scenario.load("scenarios/empty10.ron").plan(planner="greedy")
    assert plan.actions == default.actions
    plan.save(tmp_path / "plan.json")
    run_reach(
        "trajectory", tmp_path / "plan.json", "-o", tmp_path / "t.json", check_code=(0, 1)
    )
    cli = json.loads((tmp_path / "t.json").read_text())
    tr = plan.trajectory()
    assert tr["total_s"] == cli["total_s"] == pytest.approx(551.5, abs=0.05)
    assert default.trajectory()["total_s"] == pytest.approx(316.0, abs=0.05)
    assert tr["t"].tolist() == [s["t"] for s in cli["samples"]]
    # Read back from the plan file, the model comes with it.
    assert reachbot.Plan.load(tmp_path / "plan.json").trajectory()["total_s"] == tr["total_s"]


def test_a_plan_with_no_actions_has_nothing_to_time(tmp_path: Path, greedy) -> None:
    greedy.save(tmp_path / "plan.json")
    v = json.loads((tmp_path / "plan.json").read_text())
    v.update(steps=[], reached_goal=False, status="budget_exhausted")
    (tmp_path / "empty.json").write_text(json.dumps(v))
    done = run_reach("trajectory", tmp_path / "empty.json", check_code=(1,))
    with pytest.raises(reachbot.PlanError) as e:
        reachbot.Plan.load(tmp_path / "empty.json").trajectory()
    assert str(e.value) in done.stdout
    assert "nothing to time" in str(e.value) and e.value.step == 0


def gif_frames(data: bytes) -> tuple[int, list[int]]:
    """Frame count and per-frame durations (ms) of a GIF."""
    with Image.open(io.BytesIO(data)) as im:
        durations = []
        for i in range(im.n_frames):
            im.seek(i)
            durations.append(im.info["duration"])
        return im.n_frames, durations


def test_smooth_frames_start_and_end_on_the_plan(greedy: reachbot.Plan) -> None:
    opts = dict(fps=10, speed=200.0)
    smooth = greedy.frames(smooth=True, **opts)
    stepwise = greedy.frames()
    assert smooth.dtype == np.uint8 and smooth.shape[1:] == stepwise.shape[1:]
    # Frame j at j * speed / fps seconds of motion, the last at the end exactly.
    total = greedy.trajectory()["total_s"]
    assert len(smooth) == int(np.ceil(total * 10 / 200.0 - 1e-9)) + 1
    # At rest at both ends: the pictures of the start and of the last configuration.
    assert (smooth[0] == stepwise[0]).all()
    assert (smooth[-1] == stepwise[-1]).all()
    assert not (smooth[1] == stepwise[0]).all(), "the robot moves between the ends"


def test_smooth_gif_has_one_delay_a_frame(greedy: reachbot.Plan, tmp_path: Path) -> None:
    data = greedy.gif_bytes(smooth=True, fps=20, speed=400.0)
    count, durations = gif_frames(data)
    assert count == len(greedy.frames(smooth=True, fps=20, speed=400.0))
    assert set(durations[:-1]) == {50}, "1 / fps"
    greedy.render_gif(tmp_path / "s.gif", smooth=True, fps=20, speed=400.0)
    assert (tmp_path / "s.gif").read_bytes() == data
    # The defaults: 15 fps (delays of 7 hundredths), 50 s of motion a second.
    count, durations = gif_frames(greedy.gif_bytes(smooth=True))
    assert set(durations[:-1]) == {70}
    assert count == int(np.ceil(greedy.trajectory()["total_s"] * 15 / 50.0 - 1e-9)) + 1


def test_smooth_gif_is_the_cli_smooth_gif(greedy: reachbot.Plan, tmp_path: Path) -> None:
    if not cli_knows("render", "--smooth"):
        pytest.skip("this checkout's `reach render` has no --smooth")
    greedy.save(tmp_path / "plan.json")
    run_reach("render", tmp_path / "plan.json", "--smooth", "--fps", "10", "--speed", "200",
              "-o", tmp_path / "cli.gif")
    assert greedy.gif_bytes(smooth=True, fps=10, speed=200.0) == (tmp_path / "cli.gif").read_bytes()


def test_bad_smooth_options_raise(greedy: reachbot.Plan) -> None:
    with pytest.raises(reachbot.RenderError, match=r"^smooth animation: fps 0: "):
        greedy.gif_bytes(smooth=True, fps=0)
    with pytest.raises(ValueError, match="pass smooth=True"):
        greedy.gif_bytes(fps=10)
