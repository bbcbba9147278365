"""A scene as one self-contained web page: WebGL2 running luciole's own shader chunks.

>>> import luciole as lc
>>> lc.export_html(scene, camera, "page.html", size=(640, 360))  # doctest: +SKIP

See :func:`export_html`; the page's runtime is in ``luciole/web/runtime`` (plain JavaScript,
no library), its programs are the desktop ones translated by :mod:`luciole.web.glsl_es`.
"""

from luciole.web.export import export_html

__all__ = ["export_html"]
