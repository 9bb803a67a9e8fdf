"""`reachbot.Library`: built, saved, read and answered from by the same reach-core code as
`reach library build` and `reach plan --library`, so the bytes are the CLI's."""

from __future__ import annotations

from pathlib import Path

import pytest

import reachbot
from conftest import run_reach

STATION = "scenarios/station.ron"


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory):
    """The station library written by `reach library build` and by `Library.build`."""
    tmp = tmp_path_factory.mktemp("library")
    run_reach("library", "build", STATION, "-o", tmp / "cli.lib")
    lib = reachbot.Library.build(reachbot.Scenario.load(STATION))
    return tmp, lib


def test_a_built_library_is_the_cli_library_byte_for_byte(built) -> None:
    tmp, lib = built
    lib.save(tmp / "py.lib")
    assert (tmp / "py.lib").read_bytes() == (tmp / "cli.lib").read_bytes()
    assert lib.to_bytes() == (tmp / "cli.lib").read_bytes()
    assert len(lib) == len(lib.stations) * (len(lib.stations) - 1)
    assert lib.scenario == "station"


def test_a_loaded_library_answers_as_the_cli_does(built) -> None:
    tmp, _ = built
    lib = reachbot.Library.load(tmp / "cli.lib")
    run_reach("plan", STATION, "--library", tmp / "cli.lib", "-o", tmp / "cli.plan.json")
    plan = reachbot.Scenario.load(STATION).plan(library=lib)
    plan.check()
    assert plan.planner == "library" and plan.reached_goal
    plan.save(tmp / "py.plan.json")
    assert (tmp / "py.plan.json").read_bytes() == (tmp / "cli.plan.json").read_bytes()


def test_a_library_of_another_profile_is_refused(built) -> None:
    _, lib = built
    # The station scenario under another profile: the library names what differs.
    s = reachbot.Scenario.load(STATION)
    with pytest.raises(reachbot.LibraryError, match="built for another"):
        s.plan(library=lib, constraints="strict" if s.constraints != "strict" else "paper")


def test_a_damaged_library_is_refused(built, tmp_path: Path) -> None:
    tmp, _ = built
    data = (tmp / "cli.lib").read_bytes()
    (tmp_path / "cut.lib").write_bytes(data[: len(data) // 2])
    with pytest.raises(reachbot.LibraryError):
        reachbot.Library.load(tmp_path / "cut.lib")
