"""Types of `reachbot` values that are plain Python containers."""

from __future__ import annotations

from typing import List, TypedDict

import numpy as np
import numpy.typing as npt


class Trajectory(TypedDict):
    """`Plan.trajectory()`: the plan's timed trajectory, one row per sample (each action's
    start, the multiples of 1 / rate_hz inside it, its end), values rounded to 1e-6; boom
    columns are booms 1..4 (the feet foot1..foot4). Units: cells, seconds, radians, newtons."""

    t: npt.NDArray[np.float64]
    """(samples,): seconds from the start of the plan."""
    action: npt.NDArray[np.int64]
    """(samples,): the action in progress, 1-based as plan steps."""
    phase: npt.NDArray[np.str_]
    """(samples,): `release`, `retract`, `swivel`, `extend`, `grasp` or `translate`."""
    held: npt.NDArray[np.bool_]
    """(samples,): whether tensions within the limits hold the body."""
    p_hold: npt.NDArray[np.float64]
    """(samples,): the probability that the gripping booms' grasps hold their tensions at
    that instant (0 when not held; docs/motion.md)."""
    body: npt.NDArray[np.float64]
    """(samples, 2): the body cell's lower-left corner (x, y); the cell itself at rest."""
    body_rate: npt.NDArray[np.float64]
    """(samples, 2): the body's velocity (cells/s)."""
    length: npt.NDArray[np.float64]
    """(samples, 4): each boom's length (cells)."""
    angle: npt.NDArray[np.float64]
    """(samples, 4): each boom's direction at its shoulder, counter-clockwise from +x, in
    (-pi, pi]."""
    rate: npt.NDArray[np.float64]
    """(samples, 4): each boom's length rate (cells/s)."""
    swivel_rate: npt.NDArray[np.float64]
    """(samples, 4): each boom's swivel rate (rad/s)."""
    tension: npt.NDArray[np.float64]
    """(samples, 4): each boom's tension (N; 0 for a boom not gripping)."""
    contact: npt.NDArray[np.bool_]
    """(samples, 4): whether each boom grips its anchor."""
    total_s: float
    """The plan's execution time (s)."""
    success: float
    """The probability that every grasp holds through the whole plan (independent
    normal pull-out strengths per cell, each against the largest tension it carries;
    docs/motion.md)."""
    violations: List[str]
    """Where the plan breaks the physical model (step, time, limit), in words; empty when
    it breaks none."""


Trajectory.__module__ = "reachbot"
