"""Scenes in Jupyter notebooks: :func:`show` and the :class:`SceneView` it returns.

Why an iframe of the exported page rather than a widget (anywidget, jupyter_rfb): the page
is the same self-contained file ``lc.export_html`` writes, so it runs wherever HTML outputs
run scripts (JupyterLab, Notebook 7, VS Code, Colab, nbviewer, the docs site), keeps working
in a saved notebook with no kernel, and needs no front-end extension; a widget draws only
while its kernel runs. Its PNG fallback covers the renderers that run no scripts.
"""

from luciole.notebook.view import SceneView, show

__all__ = ["SceneView", "show"]
