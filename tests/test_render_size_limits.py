"""How large a render may be is the driver's to say, not a fixed 16384."""

from __future__ import annotations

import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.gl import context
from luciole.render.image_size import check_size


def test_the_size_check_leaves_the_limit_to_the_driver():
    assert check_size(20000, 24) == (20000, 24)  # a GPU allowing 32768 may render it
    for size in [(0, 10), (-1, 5), (2.5, 4)]:
        with pytest.raises(ValidationError, match="render size"):
            check_size(*size)


def test_a_resize_past_the_drivers_limit_names_it(make_renderer):
    renderer = make_renderer(16, 16)
    limit = int(renderer.ctx.info["GL_MAX_TEXTURE_SIZE"])
    with pytest.raises(ValidationError, match=rf"larger than this OpenGL driver allows "
                                              rf"\(GL_MAX_\w+ = {limit}\)"):  # fmt: skip
        renderer.resize(limit + 1, 16)
    assert renderer.size == (16, 16)


def test_a_driver_with_a_larger_limit_allows_more(monkeypatch):
    class Large:
        info = {"GL_MAX_TEXTURE_SIZE": 32768, "GL_MAX_RENDERBUFFER_SIZE": 32768,
                "GL_MAX_VIEWPORT_DIMS": (32768, 32768), "GL_RENDERER": "a GPU"}  # fmt: skip

    context.check_target(Large(), 20000, 20000, 4)  # 16384 was refused before asking
    with pytest.raises(ValidationError, match="GL_MAX_TEXTURE_SIZE = 32768"):
        context.check_target(Large(), 40000, 20, 0)


def test_a_web_page_keeps_a_bound_since_no_driver_is_there_to_ask(tmp_path):
    scene = lc.Scene()
    camera = lc.PerspectiveCamera()
    with pytest.raises(ValidationError, match="at most 16384 x 16384 for a web page"):
        lc.export_html(scene, camera, tmp_path / "p.html", size=(20000, 100))
