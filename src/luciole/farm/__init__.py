"""The render farm: frames of animations and batches of images on Dask worker processes.

``luciole video SCENE -o OUT --workers N`` (a ``LocalCluster`` of N processes) or
``--scheduler ADDRESS`` (a running Dask cluster) write exactly the files a serial run writes;
:func:`render_batch` renders :class:`RenderJob` items (data sets, parameter sweeps with
property ``overrides``). Dask is the optional extra ``luciole[farm]``; importing this
package does not import it. How to run a cluster, and what a large job costs:
``docs/farm.md``.

Modules: :mod:`~luciole.farm.jobs` (RenderJob), :mod:`~luciole.farm.overrides` (the property
path syntax), :mod:`~luciole.farm.scenes` (how scenes reach the workers),
:mod:`~luciole.farm.worker` (what runs in a worker: the scene and renderer cache),
:mod:`~luciole.farm.schedule` (chunk sizes, tasks in flight), :mod:`~luciole.farm.engine`
(frames in, images out), :mod:`~luciole.farm.video` and :mod:`~luciole.farm.batch`.
"""

from luciole.farm.batch import render_batch
from luciole.farm.engine import FarmStats
from luciole.farm.jobs import RenderJob
from luciole.farm.video import export_video

__all__ = ["FarmStats", "RenderJob", "export_video", "render_batch"]
