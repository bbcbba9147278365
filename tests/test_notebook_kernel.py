"""lc.show in a real Jupyter kernel (nbclient + ipykernel): the saved outputs hold the HTML
view and the PNG fallback, and a video cell holds the looping MP4."""

from __future__ import annotations

import base64
import sys

import pytest

nbformat = pytest.importorskip(
    "nbformat", reason="the notebook extra: pip install 'luciole[notebook]'"
)
nbclient = pytest.importorskip(
    "nbclient", reason="the notebook extra: pip install 'luciole[notebook]'"
)
pytest.importorskip("ipykernel", reason="the notebook extra: pip install 'luciole[notebook]'")

CELLS = [
    """import luciole as lc
scene = lc.Scene(duration=1.0)
scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.RUBY))
lamp = scene.add(lc.PointLight(position=(2, 2, 3)))
lamp.add_keyframe(0.5, translation=(-2, 2, 3))""",
    "lc.show(scene, size=(96, 64))",
    "lc.show(scene, size=(96, 64), duration=0.5, fps=4)",
]


def run_notebook(cells: list[str]):
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    # The kernel is this interpreter (the venv's), whatever kernels Jupyter has registered.
    notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                       "language": "python"}  # fmt: skip
    client = nbclient.NotebookClient(notebook, timeout=120, kernel_name="python3")
    client.km = client.create_kernel_manager()
    client.km.kernel_cmd = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    client.execute()
    nbformat.validate(notebook)
    return notebook


def test_show_outputs_in_a_real_kernel():
    notebook = run_notebook(CELLS)
    (view,) = notebook.cells[1].outputs
    assert view.output_type == "execute_result"
    assert {"image/png", "text/plain"} <= view.data.keys()
    import luciole as lc

    if hasattr(lc, "export_html"):  # the page over the still; before it, the still alone
        assert "<iframe srcdoc=" in view.data["text/html"]
    else:
        assert "text/html" not in view.data
    assert base64.b64decode(view.data["image/png"])[:8] == b"\x89PNG\r\n\x1a\n"
    assert view.data["text/plain"].startswith("<luciole ")
    (video,) = notebook.cells[2].outputs
    assert (
        "<video " in video.data["text/html"] and "data:video/mp4;base64," in video.data["text/html"]
    )
    assert base64.b64decode(video.data["image/png"])[:4] == b"\x89PNG"
