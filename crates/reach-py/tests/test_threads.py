"""The GIL is released while planning and drawing; Ctrl-C stops a long search or drawing."""

from __future__ import annotations

import _thread
import os
import signal
import threading
import time
from typing import Callable

import pytest
import reachbot

MAIN_ONLY = pytest.mark.skipif(
    threading.current_thread() is not threading.main_thread(), reason="signals"
)


def test_other_threads_run_while_a_search_runs() -> None:
    s = reachbot.Scenario.load("scenarios/cluttered.ron")
    ticks = []
    stop = threading.Event()

    def tick() -> None:
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        started = time.monotonic()
        plan = s.plan(planner="bfs", max_seconds=1.0, max_memory_mb=256)
        ended = time.monotonic()
    finally:
        stop.set()
        t.join()
    assert plan.status == "budget_exhausted"
    during = [x for x in ticks if started < x < ended]
    # Holding the GIL for the whole search would leave no tick inside it; ~200 fit.
    assert len(during) >= 20, f"{len(during)} ticks during a {ended - started:.2f} s search"


def sigint() -> None:
    """A real SIGINT to this process, as a terminal's Ctrl-C sends."""
    os.kill(os.getpid(), signal.SIGINT)


def interrupt_main() -> None:
    """What Jupyter's "interrupt" amounts to in the kernel: SIGINT's handler, tripped."""
    _thread.interrupt_main()


def cpu_seconds_over(seconds: float) -> float:
    """CPU time this process (all its threads) spends while the caller sleeps `seconds`."""
    before = time.process_time()
    time.sleep(seconds)
    return time.process_time() - before


def interrupted(work: Callable[[], object], how: Callable[[], None], delay: float) -> float:
    """Runs `work`, interrupted by `how` after `delay` s from another thread; asserts that it
    raised KeyboardInterrupt; returns how long after the interrupt it returned."""
    timer = threading.Timer(delay, how)
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            work()
    finally:
        timer.cancel()
    return time.monotonic() - started - delay


# A search that runs for its whole budget (60 s) without the interrupt: breadth-first over
# the 40 x 40 cluttered world, its millions of configurations.
LONG_SEARCH = dict(planner="bfs", max_seconds=60.0, max_memory_mb=1024)


@MAIN_ONLY
@pytest.mark.parametrize("how", [sigint, interrupt_main], ids=["sigint", "interrupt_main"])
def test_ctrl_c_stops_a_long_search(how: Callable[[], None]) -> None:
    s = reachbot.Scenario.load("scenarios/cluttered.ron")
    late = interrupted(lambda: s.plan(**LONG_SEARCH), how, delay=0.5)
    # The waiting thread polls every 50 ms, and the search reads the cancel flag at every
    # budget check (every expansion).
    assert late < 1.0, f"returned {late:.2f} s after the interrupt"
    # The search itself stopped: it is not left running in the background on its budget.
    spent = cpu_seconds_over(0.5)
    assert spent < 0.2, f"{spent:.2f} CPU seconds in 0.5 s after the interrupt"
    # The module still works after an interrupt.
    assert s.plan(planner="greedy").reached_goal


@MAIN_ONLY
def test_ctrl_c_stops_a_long_drawing() -> None:
    plan = reachbot.Scenario.load("scenarios/cluttered.ron").plan(planner="greedy")
    # Hundreds of frames at 600 x 600: seconds of drawing.
    late = interrupted(lambda: plan.frames(smooth=True), sigint, delay=0.3)
    assert late < 1.0, f"returned {late:.2f} s after the interrupt"
    spent = cpu_seconds_over(0.5)
    assert spent < 0.2, f"{spent:.2f} CPU seconds in 0.5 s after the interrupt"
    assert plan.frame(0).shape == (600, 600, 3)
