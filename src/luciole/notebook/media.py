"""The pieces of a notebook output: PNG and MP4 bytes, and the HTML that holds them.

Every piece is self-contained (base64 data URIs, an iframe's ``srcdoc``): a saved notebook
shows the same thing without a kernel, and nothing is fetched from a network when viewed.
"""

from __future__ import annotations

import base64
import html
import tempfile
from pathlib import Path

from luciole.io.images import encode_png


def png_bytes(image) -> bytes:
    """``image`` ((H, W, 3) uint8) as PNG file bytes."""
    return encode_png(image, compress_level=6)


def data_uri(payload: bytes, mime: str) -> str:
    """``data:MIME;base64,...`` for ``payload``."""
    return f"data:{mime};base64,{base64.b64encode(payload).decode('ascii')}"


def image_tag(png: bytes, width: int, height: int, alt: str) -> str:
    """An ``<img>`` of ``png`` at ``width`` x ``height`` CSS pixels."""
    return (f'<img src="{data_uri(png, "image/png")}" width="{width}" height="{height}" '
            f'alt="{html.escape(alt)}" style="display:block">')  # fmt: skip


def video_tag(mp4: bytes, poster: bytes, width: int, height: int) -> str:
    """A muted, looping, autoplaying ``<video>`` of ``mp4``, ``poster`` shown until it plays."""
    return (f'<video width="{width}" height="{height}" autoplay loop muted playsinline '
            f'controls poster="{data_uri(poster, "image/png")}">'
            f'<source src="{data_uri(mp4, "video/mp4")}" type="video/mp4"></video>')  # fmt: skip


def page_over_image(page: str, png: bytes, width: int, height: int, page_height: int,
                    alt: str) -> str:  # fmt: skip
    """The web ``page`` in an iframe, drawn over the still ``png``.

    Renderers that strip iframes and scripts from HTML outputs (GitHub's notebook view,
    sanitized untrusted outputs) keep the ``<img>``: the output degrades to the picture
    instead of to nothing.
    """
    frame = (f'<iframe srcdoc="{html.escape(page, quote=True)}" width="{width}" '
             f'height="{page_height}" style="position:absolute;left:0;top:0;border:0" '
             'sandbox="allow-scripts" loading="lazy" title="luciole scene"></iframe>')  # fmt: skip
    still = image_tag(png, width, height, alt)
    return (f'<div class="luciole-view" style="position:relative;width:{width}px;'
            f'height:{page_height}px">{still}{frame}</div>')  # fmt: skip


def mp4_bytes(scene, camera, width: int, height: int, *, duration: float, fps: float,
              start: float, samples: int, colorspace: str,
              tone_mapping: str | None = None) -> bytes:  # fmt: skip
    """The animation from ``start`` for ``duration`` seconds as H.264 MP4 bytes (crf 23)."""
    from luciole.io.export import export_video

    with tempfile.TemporaryDirectory(prefix="luciole-show-") as folder:
        path = Path(folder) / "view.mp4"
        export_video(scene, camera, path, fps=fps, duration=duration, start=start,
                     width=width, height=height, samples=samples, colorspace=colorspace,
                     tone_mapping=tone_mapping, writer_options={"crf": 23})  # fmt: skip
        return path.read_bytes()
