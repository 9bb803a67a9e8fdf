"""Scenarios: loading, dicts, and bad input raising the CLI's messages."""

from __future__ import annotations

from pathlib import Path

import pytest
import reachbot
from conftest import SCENARIOS, cli_error

GOOD = """Scenario(
    name: "tiny",
    world: (width: 12, height: 12, obstacles: [(min: (5, 5), max: (7, 7))]),
    robot: (max_reach: 5.0),
    start: (body: (2, 2)),
    goal: (body: (9, 9)),
)
"""

# (file name, contents, exception class): each is refused by `reach plan` with exit 2.
BAD = [
    ("syntax.ron", GOOD.replace("width: 12,", "width: 12"), reachbot.ScenarioError),
    ("unknown-field.ron", GOOD.replace("robot: (", "robot: (speed: 2.0, "), reachbot.ScenarioError),
    ("zero-width.ron", GOOD.replace("width: 12", "width: 0"), reachbot.ScenarioError),
    ("illegal-start.ron", GOOD.replace("body: (2, 2)", "body: (0, 0)"), reachbot.ScenarioError),
    ("illegal-goal.ron", GOOD.replace("body: (9, 9)", "body: (6, 6)"), reachbot.ScenarioError),
    (
        "unknown-planner.ron",
        GOOD.replace("goal: (body: (9, 9)),", 'goal: (body: (9, 9)), planner: (name: "fast"),'),
        reachbot.ScenarioError,
    ),
    ("not-utf8.ron", b"Scenario(name: \"\xff\")", reachbot.ScenarioError),
]


def test_the_good_example_is_good(tmp_path: Path) -> None:
    # The bad files below differ from this one in one place each.
    path = tmp_path / "tiny.ron"
    path.write_text(GOOD)
    s = reachbot.Scenario.load(path)
    assert (s.name, s.planner, s.constraints) == ("tiny", "auto", "paper")
    assert reachbot.Scenario.from_ron(GOOD) == s


@pytest.mark.parametrize("name,text,exc", BAD, ids=[b[0] for b in BAD])
def test_bad_scenario_raises_the_cli_message(tmp_path: Path, name: str, text, exc) -> None:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    expected = cli_error("plan", path)
    with pytest.raises(exc) as caught:
        reachbot.Scenario.load(path)
    assert str(caught.value) == expected
    assert isinstance(caught.value, reachbot.ReachError)


def test_missing_file_is_file_not_found_with_the_cli_message(tmp_path: Path) -> None:
    path = tmp_path / "absent.ron"
    expected = cli_error("plan", path)
    with pytest.raises(FileNotFoundError) as caught:
        reachbot.Scenario.load(path)
    assert str(caught.value) == expected


@pytest.mark.parametrize("name", SCENARIOS)
def test_dict_round_trip(name: str) -> None:
    s = reachbot.Scenario.load(f"scenarios/{name}.ron")
    d = s.to_dict()
    assert d["name"] == s.name
    assert isinstance(d["start"]["body"], list)
    again = reachbot.Scenario.from_dict(d)
    assert again == s
    assert again.to_dict() == d


def test_from_dict_gives_the_validation_message_of_the_file(tmp_path: Path) -> None:
    # The same mistake in a file and in a dict: the same message after the origin.
    path = tmp_path / "zero-width.ron"
    path.write_text(GOOD.replace("width: 12", "width: 0"))
    from_file = cli_error("plan", path)
    d = reachbot.Scenario.from_ron(GOOD).to_dict()
    d["world"]["width"] = 0
    with pytest.raises(reachbot.ScenarioError) as caught:
        reachbot.Scenario.from_dict(d)
    assert str(caught.value) == "<dict>" + from_file[len(str(path)) :]


def test_from_dict_refuses_unknown_keys() -> None:
    d = reachbot.Scenario.from_ron(GOOD).to_dict()
    d["robot"]["speed"] = 2.0
    with pytest.raises(reachbot.ScenarioError, match=r"^<dict>: unknown field `speed`"):
        reachbot.Scenario.from_dict(d)


@pytest.mark.parametrize(
    "flag,value,keyword",
    [
        ("--planner", "fast", "planner"),
        ("--constraints", "loose", "constraints"),
        ("--objective", "speed", "objective"),
    ],
)
def test_bad_planner_options_raise_the_cli_message(flag: str, value: str, keyword: str) -> None:
    # The CLI names its flag before the message; the message itself is the same.
    expected = cli_error("plan", "scenarios/cluttered.ron", flag, value)
    s = reachbot.Scenario.load("scenarios/cluttered.ron")
    with pytest.raises(reachbot.ScenarioError) as caught:
        s.plan(**{keyword: value})
    assert f"{flag}: {caught.value}" == expected


def test_out_of_range_option_raises_the_cli_message() -> None:
    expected = cli_error("plan", "scenarios/cluttered.ron", "--planner", "wastar", "--weight", "0.5")
    s = reachbot.Scenario.load("scenarios/cluttered.ron")
    with pytest.raises(reachbot.ScenarioError) as caught:
        s.plan(planner="wastar", weight=0.5)
    assert str(caught.value) == expected


def test_module_lists_planners_and_profiles() -> None:
    assert "greedy" in reachbot.PLANNERS and "astar" in reachbot.PLANNERS
    assert {"paper", "strict"} <= set(reachbot.PROFILES)
    assert reachbot.__version__.count(".") == 2
