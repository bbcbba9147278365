"""lc.show's HTML output in a real browser (Debian's Chromium through Playwright, as in
test_web_browser.py): the page inside the iframe draws what the PNG fallback shows, starts at
the asked time and fits its iframe. Skipped, saying why, without Playwright or Chromium."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

import luciole as lc
import test_web_browser
from conftest import assert_images_close

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
TOLERANCE = test_web_browser.TOLERANCE
browser = test_web_browser.browser  # its Chromium fixture (skips, saying why, without one)


def open_output(browser, view, folder: Path):
    """A tab showing ``view``'s HTML output as a notebook would; returns (tab, iframe frame)
    once the page in the iframe has its first frame on screen."""
    path = folder / "output.html"
    path.write_text(f"<!DOCTYPE html><html><body>{view._repr_html_()}</body></html>")
    tab = browser.new_page(viewport={"width": 400, "height": 400})
    errors: list[str] = []
    tab.on("pageerror", lambda error: errors.append(str(error)))
    tab.goto(path.as_uri())
    tab.wait_for_function("document.querySelector('iframe') !== null")
    frame = tab.frames[1]
    frame.wait_for_function("document.body && document.body.dataset.ready === '1'", timeout=60000)
    assert not errors, errors
    return tab, frame


@pytest.mark.filterwarnings("ignore::luciole.web.export.WebExportWarning")
def test_the_inline_page_draws_the_fallback_image(browser, tmp_path):
    from PIL import Image

    loaded = lc.load_scene(EXAMPLES / "practical6.toml")  # every light casts shadows
    view = lc.show(loaded, size=(160, 90))
    tab, frame = open_output(browser, view, tmp_path)
    try:  # a playing page keeps drawing: closed before the next test's page
        canvas = np.asarray(Image.open(io.BytesIO(frame.locator("#luciole").screenshot())))
        iframe = tab.locator("iframe").bounding_box()
        image = tab.locator("img").bounding_box()
        height = frame.evaluate("document.documentElement.scrollHeight")
    finally:
        tab.close()
    assert_images_close("notebook_inline_page", canvas[..., :3], view.image, **TOLERANCE)
    assert (iframe["x"], iframe["y"]) == (image["x"], image["y"])  # the page covers the still
    assert height <= iframe["height"]


@pytest.mark.filterwarnings("ignore::luciole.web.export.WebExportWarning")
def test_the_inline_page_starts_at_the_asked_time(browser, tmp_path):
    view = lc.show(EXAMPLES / "exercise5.toml", size=(160, 90), time=1.3)
    tab, frame = open_output(browser, view, tmp_path)
    try:
        search = frame.evaluate("location.search")
        started = frame.evaluate("window.luciole.time")
        iframe = tab.locator("iframe").bounding_box()
        height = frame.evaluate("document.documentElement.scrollHeight")
    finally:
        tab.close()
    assert search == "?time=1.3"
    assert 1.3 <= started < 3.0  # playing on from 1.3 s
    # The listed warnings and the time bar fit in the iframe (no scroll bar, nothing cut).
    assert height <= iframe["height"]
