"""Type stub of `reachbot._native`, the Rust half of `reachbot` (checked against the built
module by `mypy.stubtest` in scripts/ci/python-test.sh)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

from ._types import Trajectory

_Path = Union[str, "PathLike[str]"]

PLANNERS: List[str]
"""Names of the built-in planners (`Scenario.plan(planner=...)`)."""
PROFILES: List[str]
"""Names of the constraint profiles (`Scenario.plan(constraints=...)`)."""
__version__: str
__all__ = ["PLANNERS", "PROFILES", "Library", "Plan", "Scenario", "__version__"]

@final
class Scenario:
    """A planning scenario: world, robot, start, goal, rules, planner and render options."""

    @staticmethod
    def load(path: _Path) -> "Scenario":
        """Reads and validates a scenario file (`.ron`). Raises `ScenarioError`, or
        `OSError` when the file cannot be read, with `reach`'s message."""
    @staticmethod
    def from_ron(text: str, origin: str = "<string>") -> "Scenario":
        """Parses and validates scenario text in RON; `origin` names it in errors."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Scenario":
        """A scenario from a dict of the scenario file's fields (as `to_dict` gives)."""
    def to_dict(self) -> Dict[str, Any]:
        """The scenario as a dict of plain values (lists for cells)."""
    @property
    def name(self) -> str: ...
    @property
    def planner(self) -> str:
        """The planner the scenario names (used when `plan` is given none)."""
    @property
    def constraints(self) -> str:
        """The constraint profile (`paper`, `strict`)."""
    def plan(
        self,
        planner: Optional[str] = None,
        constraints: Optional[str] = None,
        max_seconds: Optional[float] = None,
        *,
        objective: Optional[str] = None,
        max_expansions: Optional[int] = None,
        max_memory_mb: Optional[int] = None,
        inflate: Optional[int] = None,
        weight: Optional[float] = None,
        max_depth: Optional[int] = None,
        no_timing: bool = False,
        timed: bool = False,
        library: Optional["Library"] = None,
        min_success: Optional[float] = None,
    ) -> "Plan":
        """Plans the scenario and re-checks the plan with the checker.

        `planner` None runs `reachbot.DEFAULT_PLANNER` (`planner=scenario.planner` runs the
        scenario's own); the other options left None keep the scenario's values. They are
        `reach plan`'s flags, applied by the same function: `objective` is `actions`,
        `time` (minimise execution time under the scenario's motion model) or `risk`
        (maximise the success probability); `min_success` refuses plans below it
        (`--min-success`); `no_timing`
        writes 0 for the wall-clock figure (`--no-timing`), `timed` records each step's
        start and duration (`--timed`), `library` answers from a plan library
        (`--library`; `LibraryError` when it was built for another world, robot or
        profile). The search runs on a worker thread with the GIL released; Ctrl-C
        stops it and raises `KeyboardInterrupt`. A search that ends without a plan returns
        a `Plan` whose `status` says why (`stuck`, `infeasible`, `budget_exhausted`, ...)."""
    def bench_row(
        self,
        planner: str,
        constraints: Optional[str] = None,
        max_seconds: float = 10.0,
        *,
        max_expansions: Optional[int] = None,
        max_memory_mb: int = 1024,
        no_timing: bool = False,
    ) -> str:
        """One row of `reach bench`'s bench.csv (no header, no line break) for this scenario
        and `planner` (`NAME` or `NAME:STANCE`), made by the functions `reach bench` runs:
        bench's budget (10 s, 1024 MiB by default), `constraints` instead of the scenario's
        profile, the plan re-checked; `no_timing` writes 0 for the seconds (`--no-timing`).
        Bad options raise `ValueError`."""
    def __eq__(self, other: object, /) -> bool: ...

@final
class Library:
    """The proven-optimal plan between every ordered pair of a world's stations, for one
    world, robot and profile (a `reachbot-library/1` file, as `reach library build`
    writes it)."""

    @staticmethod
    def build(scenario: Scenario) -> "Library":
        """Plans every ordered pair of the scenario's stations (astar, each plan re-checked),
        as `reach library build` does. Raises `LibraryError`."""
    @staticmethod
    def load(path: _Path) -> "Library":
        """Reads a library file. Raises `LibraryError` (damaged, truncated), or `OSError`."""
    def save(self, path: _Path) -> None:
        """Writes the library file atomically (the bytes `reach library build -o` writes)."""
    def to_bytes(self) -> bytes:
        """The library file's bytes."""
    @property
    def scenario(self) -> str:
        """Name of the scenario it was built from."""
    @property
    def stations(self) -> List[str]:
        """The stations' names, in the world's order."""
    def __len__(self) -> int: ...

@final
class Plan:
    """A plan with everything needed to check or draw it (a `reachbot-plan/1` file)."""

    @staticmethod
    def load(path: _Path) -> "Plan":
        """Reads a plan file (`.json` or `.ron`). Raises `PlanFileError`, or `OSError`."""
    def save(self, path: _Path) -> None:
        """Writes the plan file atomically, `.json` or `.ron` by extension."""
    def to_dict(self) -> Dict[str, Any]:
        """The plan file as a dict of plain values."""
    def check(self) -> None:
        """Replays the plan with the independent checker; raises `PlanError`."""
    @property
    def scenario(self) -> str: ...
    @property
    def planner(self) -> str: ...
    @property
    def status(self) -> str:
        """`optimal`, `bounded`, `feasible`, `stuck`, `infeasible`, `budget_exhausted`, ..."""
    @property
    def message(self) -> str:
        """The status in words, as `reach plan` prints it."""
    @property
    def reached_goal(self) -> bool: ...
    @property
    def actions(self) -> int: ...
    @property
    def lower_bound(self) -> Optional[int]:
        """The fewest actions any plan needs, as far as the planner proved it, or None: an
        optimal plan's length; a `bounded` plan's (or a kept seed's) length over its factor,
        rounded up; the bound of a search that ran out. A loaded plan file gives only an
        optimal plan's length."""
    @property
    def states(self) -> npt.NDArray[np.int32]:
        """int32, shape (actions + 1, 5, 2): per configuration, foot1..foot4 then the body,
        each an (x, y) cell; the start first."""
    @property
    def steps(self) -> List[Tuple[str, Tuple[int, int]]]:
        """The actions: (part, (x, y)), part one of `foot1` .. `foot4`, `body`."""
    @property
    def stats(self) -> Dict[str, Any]:
        """What the planner did: actions, subgoals, expanded, generated, ..., seconds."""
    def frames(
        self, smooth: bool = False, *, fps: Optional[int] = None, speed: Optional[float] = None
    ) -> npt.NDArray[np.uint8]:
        """uint8, shape (frames, height, width, 3): every frame, RGB, rows top down.
        Stepwise, one frame per configuration (`frames()[i]` is `reach render --frames`'s
        frame i); with `smooth=True`, sampled in time from the trajectory: frame j shows
        j * speed / fps seconds of motion, the last the end (`fps` default 15, `speed`
        default 50). All frames at once take frames x height x width x 3 bytes (100 MB for
        the cluttered greedy plan at 600 x 600): `frame(i)` draws one. Ctrl-C stops it."""
    def frame(self, index: int) -> npt.NDArray[np.uint8]:
        """uint8, shape (height, width, 3): stepwise frame `index` (0 is the start)."""
    def render_gif(
        self,
        path: _Path,
        smooth: bool = False,
        *,
        fps: Optional[int] = None,
        speed: Optional[float] = None,
    ) -> None:
        """Writes the animated GIF (the bytes `reach render -o FILE.gif` writes): stepwise,
        or the smooth animation with `smooth=True` (`fps`, `speed` as in `frames`)."""
    def view(self, path: _Path) -> None:
        """Writes the viewer: one self-contained HTML file (the bytes `reach view PLAN -o
        FILE.html` writes) with the plan animated along its trajectory under the plan's own
        physical model, play/pause, a scrubber, arrow-key steps, and the boom lengths and
        tensions under it. Show it in Jupyter with `IPython.display.IFrame(path, 1040, 1120)`.
        Raises `PlanError` for an invalid plan."""
    def gif_bytes(
        self, smooth: bool = False, *, fps: Optional[int] = None, speed: Optional[float] = None
    ) -> bytes:
        """The animated GIF's bytes (what `render_gif` writes)."""
    def write_trajectory(self, path: _Path, rate_hz: float = 10.0) -> None:
        """Writes the trajectory file `reach trajectory PLAN -o FILE` writes (the same
        bytes), `.json` or `.csv` by extension. Raises `PlanError` for a plan with no
        actions, `ValueError` for a bad rate or extension."""
    def trajectory(self, rate_hz: float = 10.0) -> Trajectory:
        """The plan's timed trajectory under its robot's physical model (the scenario's
        `robot:` fields, which plan files carry; docs/motion.md), exactly as `reach
        trajectory` times it, sampled at `rate_hz` (above 0, at most 1000): numpy arrays per
        sample, see `Trajectory`. Raises `PlanError` for a plan file whose step moves other
        than one part or a plan with no actions (step 0), `ValueError` for a bad rate."""
    def _repr_html_(self) -> str: ...
