"""The exceptions of `reachbot`. Their messages are the `reach` command line's."""

from __future__ import annotations

from typing import Optional, Tuple


class ReachError(Exception):
    """Base class of every error `reachbot` raises (files that cannot be read or written
    raise the built-in `OSError` kinds instead, with the same messages as `reach`)."""


class ScenarioError(ReachError, ValueError):
    """A scenario that cannot be parsed, is out of range, or has an illegal start or goal,
    or planner options that are out of range."""


class PlanFileError(ReachError, ValueError):
    """A plan file that cannot be parsed or is out of range."""


class LibraryError(ReachError, ValueError):
    """A plan library that cannot be parsed or is damaged, or that was built for another
    world, robot or profile than the scenario asked of it (the message names what
    differs)."""


class PlanError(ReachError):
    """A plan the checker rejects: the first broken rule.

    Attributes:
        step: 1-based step number; 0 is the start configuration.
        part: the part concerned (``"foot1"`` .. ``"foot4"``, ``"body"``), or None.
        rule: the rule broken (a constraint name, or ``"plan"`` for an inconsistent plan).
    """

    def __init__(self, message: str, step: int, part: Optional[str], rule: str) -> None:
        super().__init__(message)
        self.step = step
        self.part = part
        self.rule = rule

    def __reduce__(self) -> Tuple[type, Tuple[str, int, Optional[str], str]]:
        # Keeps the attributes through pickling (multiprocessing, concurrent.futures).
        return (type(self), (str(self), self.step, self.part, self.rule))


class RenderError(ReachError):
    """A plan that cannot be drawn (frame size, frame count, encoder)."""


for _cls in (ReachError, ScenarioError, PlanFileError, PlanError, RenderError):
    _cls.__module__ = "reachbot"
