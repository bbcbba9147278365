"""The self-contained HTML page: the scene data, the programs and the runtime in one file.

Nothing is loaded at view time: the JSON data (meshes and textures as compressed base64),
the GLSL ES programs and the runtime scripts (``runtime/*.js``, luciole's own, no library)
are all inside the page.
"""

from __future__ import annotations

import html
import json
from importlib import resources

#: Runtime scripts, in the order they are concatenated (each uses the ones before).
RUNTIME_FILES = ("math.js", "animation.js", "scene.js", "shadow_fitting.js",
                 "shadow_resolution.js", "caster_shapes.js", "shadow_coverage.js", "shadows.js",
                 "gl.js", "screen_outlines.js", "points.js", "page.js")  # fmt: skip

_STYLE = """
body { margin: 0; padding: 12px; font: 14px system-ui, sans-serif; background: #f4f4f4;
       color: #222; }
#luciole { display: block; touch-action: none; cursor: grab; }
.luciole-bar { display: flex; gap: 8px; align-items: center; margin-top: 6px; }
.luciole-bar input[type=range] { flex: 1; }
.luciole-warnings { color: #8a4b00; margin: 8px 0 0; padding-left: 18px; }
#luciole-error { color: #b00020; white-space: pre-wrap; }
"""


def runtime_script() -> str:
    """The runtime's JavaScript, concatenated."""
    folder = resources.files("luciole.web") / "runtime"
    return "\n".join((folder / name).read_text(encoding="utf-8") for name in RUNTIME_FILES)


def _json_for_script(data: dict) -> str:
    # "</" would end the <script> element early; JSON allows "<\/".
    return json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def build_page(data: dict, title: str) -> str:
    """The page's HTML for the data of :func:`luciole.web.scene_data.export_scene` (with
    ``programs`` added)."""
    width, height = data["size"]
    animated = data["animation_end"] > 0
    bar = ""
    if animated:
        bar = (
            '<div class="luciole-bar" style="width:{w}px">'
            '<button id="luciole-play" type="button">Pause</button>'
            '<input id="luciole-time" type="range" min="0" max="{end}" step="0.001" value="0">'
            '<span id="luciole-time-label">0.00 s</span></div>'
        ).format(w=width, end=data["animation_end"])
    warnings = ""
    if data["warnings"]:
        items = "".join(f"<li>{html.escape(w)}</li>" for w in data["warnings"])
        warnings = (
            f'<ul class="luciole-warnings" title="what this page does not draw yet">{items}</ul>'
        )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="luciole">
<title>{html.escape(title)}</title>
<style>{_STYLE}</style>
</head>
<body>
<canvas id="luciole" width="{width}" height="{height}"
        style="width:{width}px;height:{height}px"></canvas>
{bar}
<p id="luciole-error" hidden></p>
{warnings}
<script type="application/json" id="luciole-data">{_json_for_script(data)}</script>
<script>
{runtime_script()}
</script>
</body>
</html>
"""
