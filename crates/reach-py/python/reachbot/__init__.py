"""`reachbot`: plan, check and render ReachBot plans from Python.

ReachBot is a climbing robot with four extendable booms on a 2D grid. This module is the
`reach` planner (Rust) as Python objects::

    import reachbot
    scenario = reachbot.Scenario.load("scenarios/cluttered.ron")
    plan = scenario.plan()         # the planner reachbot.DEFAULT_PLANNER names
    plan.status, plan.actions      # e.g. ('bounded', 48) with auto
    plan.states.shape              # (99, 5, 2): four feet then the body, (x, y) cells
    plan.check()                   # raises reachbot.PlanError on a broken rule
    plan.save("cluttered.plan.json")
    plan.render_gif("cluttered.gif")
    plan.render_gif("smooth.gif", smooth=True)  # frames sampled in time
    plan.trajectory()["length"]    # (samples, 4): each boom's length over time
    plan                           # in Jupyter: the animation, inline

Planning and drawing run on a worker thread with the GIL released; Ctrl-C (a notebook's
"interrupt") stops them and raises KeyboardInterrupt. Errors are the `reach` command line's
messages, as `reachbot.ReachError` subclasses.
"""

from ._errors import (
    LibraryError,
    PlanError,
    PlanFileError,
    ReachError,
    RenderError,
    ScenarioError,
)
from ._native import PLANNERS, PROFILES, Library, Plan, Scenario, __version__
from ._types import Trajectory

#: The planner `Scenario.plan()` runs when given none (read at each call, so a session may
#: change it). `planner=scenario.planner` runs the scenario's own instead.
DEFAULT_PLANNER: str = "auto"

__all__ = [
    "DEFAULT_PLANNER",
    "PLANNERS",
    "PROFILES",
    "Library",
    "LibraryError",
    "Plan",
    "PlanError",
    "PlanFileError",
    "ReachError",
    "RenderError",
    "Scenario",
    "ScenarioError",
    "Trajectory",
    "__version__",
]
