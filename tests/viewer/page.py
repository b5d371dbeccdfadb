"""The viewer's page as a test sees it in chromium: its sliders and its picture."""

from __future__ import annotations

import time
from typing import Any

from .browser import Browser
from .pictures import Blob, yellow_blobs

# The track rectangles of the sliders in the folder whose legend reads `arm <label>`, in order.
SLIDERS_OF_ARM = """
((label) => {
  const headers = [];
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    const text = node.data.trim();
    if (/^arm \\S+$/.test(text)) headers.push([text, node.parentElement.getBoundingClientRect().y]);
  }
  const mine = headers.find(h => h[0] === 'arm ' + label);
  if (!mine) return [];
  const below = headers.map(h => h[1]).filter(y => y > mine[1]);
  const bottom = below.length ? Math.min(...below) : Infinity;
  return [...document.querySelectorAll('.mantine-Slider-root')].map(e => {
    const r = e.getBoundingClientRect();
    return {x: r.x, y: r.y, width: r.width, height: r.height};
  }).filter(r => r.y > mine[1] && r.y < bottom);
})(%r)
"""


def arm_sliders(browser: Browser, label: str) -> list[dict[str, float]]:
    """Return the slider tracks of an arm's panel (joint_1 first), once the layout is still.

    The panel grows when the controllers' table arrives, moving the sliders down: the tracks
    are read until two reads a moment apart agree.
    """
    deadline = time.monotonic() + 20.0
    last: list[dict[str, float]] = []
    while time.monotonic() < deadline:
        tracks: list[dict[str, float]] = browser.evaluate(SLIDERS_OF_ARM % label)
        if tracks and tracks == last:
            return tracks
        last = tracks
        time.sleep(0.3)
    raise AssertionError(f"the page shows no still sliders for arm {label}")


def click_slider(browser: Browser, track: dict[str, float], fraction: float) -> None:
    """Click a slider's track at `fraction` of its length (0 = minimum, 1 = maximum)."""
    browser.click(track["x"] + fraction * track["width"], track["y"] + track["height"] / 2)


def scene_blobs(browser: Browser, until: Any = None, timeout_s: float = 20.0) -> list[Blob]:
    """Return the yellow blobs of the 3D view, left of the panel, once `until(blobs)` holds."""
    deadline = time.monotonic() + timeout_s
    while True:
        picture = browser.screenshot()
        blobs = yellow_blobs(picture[:, : int(picture.shape[1] * 0.72)])
        if until is None or until(blobs) or time.monotonic() > deadline:
            return blobs
        time.sleep(0.2)


def settled_picture(browser: Browser, timeout_s: float = 20.0) -> Any:
    """Return a screenshot once the arms stopped changing (viser fades new objects in)."""
    from .pictures import yellow_mask

    deadline = time.monotonic() + timeout_s
    last = browser.screenshot()
    while True:
        time.sleep(0.3)
        picture = browser.screenshot()
        if (yellow_mask(picture) ^ yellow_mask(last)).sum() < 50:
            return picture
        if time.monotonic() > deadline:
            raise AssertionError(f"the picture kept changing for {timeout_s} s")
        last = picture
