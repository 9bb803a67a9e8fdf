"""Drawing: the CLI's frames pixel for pixel, the CLI's GIF byte for byte, Jupyter display."""

from __future__ import annotations

import base64
from pathlib import Path

import numpy as np
import pytest
import reachbot
from conftest import run_reach
from PIL import Image


def png_pixels(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        assert im.mode == "RGB", f"{path}: {im.mode}"
        return np.asarray(im)


@pytest.fixture(scope="module", params=["empty10", "cluttered"])
def drawn(request, tmp_path_factory) -> tuple[reachbot.Plan, Path]:
    """A plan, and its plan file drawn by `reach render --frames DIR -o FILE.gif`."""
    root = tmp_path_factory.mktemp(request.param)
    plan = reachbot.Scenario.load(f"scenarios/{request.param}.ron").plan(planner="greedy")
    plan.save(root / "plan.json")
    run_reach("render", root / "plan.json", "--frames", root / "frames", "-o", root / "cli.gif")
    return plan, root


def test_frames_have_the_documented_shape(drawn) -> None:
    plan, _ = drawn
    frames = plan.frames()
    render = plan.to_dict()["render"]
    assert frames.dtype == np.uint8
    assert frames.shape == (plan.actions + 1, render["height"], render["width"], 3)


def test_first_frame_is_the_cli_frame_0000_pixel_for_pixel(drawn) -> None:
    plan, root = drawn
    cli = png_pixels(root / "frames" / "0000.png")
    mine = plan.frames()[0]
    assert mine.shape == cli.shape
    assert (mine == cli).all(), f"{int((mine != cli).any(axis=2).sum())} pixels differ"


def test_every_frame_is_the_cli_frame(drawn) -> None:
    plan, root = drawn
    frames = plan.frames()
    files = sorted((root / "frames").glob("*.png"))
    assert len(files) == len(frames)
    for i, f in enumerate(files):
        assert f.name == f"{i:04}.png"
        assert (frames[i] == png_pixels(f)).all(), f.name


def test_one_frame_is_that_frame_of_all(drawn) -> None:
    plan, _ = drawn
    frames = plan.frames()
    for i in (0, len(frames) // 2, len(frames) - 1):
        one = plan.frame(i)
        assert one.shape == frames.shape[1:] and one.dtype == np.uint8
        assert (one == frames[i]).all()
    with pytest.raises(reachbot.RenderError, match=rf"^frame {len(frames)} does not exist"):
        plan.frame(len(frames))


def test_gif_is_the_cli_gif_byte_for_byte(drawn, tmp_path: Path) -> None:
    plan, root = drawn
    plan.render_gif(tmp_path / "py.gif")
    cli = (root / "cli.gif").read_bytes()
    assert (tmp_path / "py.gif").read_bytes() == cli
    assert plan.gif_bytes() == cli


def test_jupyter_shows_the_animation_inline(drawn) -> None:
    plan, _ = drawn
    html = plan._repr_html_()
    b64 = base64.b64encode(plan.gif_bytes()).decode("ascii")
    assert f'src="data:image/gif;base64,{b64}"' in html
    assert f"{plan.actions} actions" in html
    assert "reachbot.Plan" in repr(plan) and plan.scenario in repr(plan)


def test_view_writes_the_cli_viewer_byte_for_byte(drawn, tmp_path: Path) -> None:
    plan, root = drawn
    plan.view(tmp_path / "py.html")
    run_reach("view", root / "plan.json", "-o", tmp_path / "cli.html")
    page = (tmp_path / "py.html").read_bytes()
    assert page == (tmp_path / "cli.html").read_bytes()
    assert page.startswith(b"<!DOCTYPE html>") and b"http" not in page
