"""``render_batch``: many single frames (data sets, sweeps) on a Dask cluster or serially."""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from pathlib import Path

from luciole.errors import ValidationError
from luciole.farm.bakes import baked_file_source
from luciole.farm.cluster import farm_client
from luciole.farm.engine import FarmStats, Work, rendered
from luciole.farm.jobs import FrameItem, RenderJob, RenderSettings
from luciole.farm.scenes import file_sha256, file_source, node_path, object_source, pickled


def render_batch(jobs: Iterable[RenderJob], *, client=None, workers: int | None = None,
                 out=None, stats: FarmStats | None = None):  # fmt: skip
    """Render every :class:`RenderJob` of ``jobs``, on a Dask cluster or in this process.

    Parameters
    ----------
    jobs : iterable of RenderJob
        Read lazily, as workers become free (a generator of a million jobs is fine).
    client : distributed.Client, optional
        Render on its cluster (``distributed.Client("tcp://host:8786")``).
    workers : int, optional
        Start a ``LocalCluster`` of that many worker processes for the batch. With neither,
        the jobs render one after the other in this process, with the same results.
    out : str or Path, optional
        Write the images instead of yielding them: a pattern with one frame-number
        placeholder (``renders/img_%05d.png``, the job's number in ``jobs``) or a folder
        (``renders/`` -> ``renders/frame_00000.png``...), created if needed. A job with
        data ``outputs`` also gets ``img_00012_depth.npy``, ``img_00012_normal.npy``,
        ``img_00012_id.png``... beside its image (:mod:`luciole.io.frame_outputs`).
    stats : FarmStats, optional
        Filled with what the run measured (tasks, overhead, frame time, chunk size).

    Returns
    -------
    iterator of (RenderJob, ndarray or dict)
        Without ``out``: each job with its (H, W, 3) uint8 image (or, for a job with
        ``outputs``, the dict of arrays), as frames finish (not in job order). The cluster
        of ``workers`` lives while the iterator does.
    list of Path
        With ``out``: the image of each job, in job order (all rendered before returning;
        for a job whose ``outputs`` lack ``"color"``, the name its data files are named
        after).

    Raises
    ------
    FarmError
        For the first job that fails, naming the job, the worker and the worker's message (a
        scene file a worker cannot read, a property path naming no node...).
    ValidationError
        When an item of ``jobs`` is not a RenderJob, a Scene cannot be pickled for the
        workers (naming the object), or ``out`` is not a PNG pattern or folder.

    Notes
    -----
    Worker processes are spawned: a script that calls this with ``workers`` or a local
    cluster needs the usual ``if __name__ == "__main__":`` guard.
    """
    if out is None:
        return ((job, image) for _, job, image in _indexed(jobs, client, workers, stats))
    from luciole.io.frame_outputs import write_frame_outputs
    from luciole.io.images import write_png_atomic

    pattern = _pattern(out)
    written: dict[int, Path] = {}
    for index, _job, image in _indexed(jobs, client, workers, stats):
        path = pattern.parent / (pattern.name % index)
        if isinstance(image, dict):
            write_frame_outputs(path, image)  # the data files; "color" is the image below
            image = image.get("color")
        if image is not None:
            write_png_atomic(path, image, compress_level=1)
        written[index] = path
    return [written[k] for k in sorted(written)]


def _pattern(out) -> Path:
    from luciole.io.video import parse_output

    spec = parse_output(out)
    if spec.kind != "png":
        raise ValidationError(
            f"out {os.fspath(out)!r}: render_batch writes PNG images: give a folder (renders/) "
            "or a pattern such as renders/img_%05d.png (luciole video writes MP4 and GIF)"
        )
    try:
        spec.path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        from luciole.errors import ExportError

        raise ExportError(f"cannot create the folder {spec.path.parent}: {exc.strerror}") from exc
    return spec.path


def _indexed(jobs, client, workers, stats) -> Iterator:
    """``(index, job, image)`` as frames finish."""
    with farm_client(client, workers) as farm:
        waiting: dict[int, RenderJob] = {}  # jobs given out, not yet yielded
        works = _works(jobs, farm is not None, waiting)
        for item, image in rendered(farm, works, in_order=False, stats=stats):
            yield item.index, waiting.pop(item.index), image


def _works(jobs, distributed: bool, waiting: dict) -> Iterator[Work]:
    """The Work of each job; each scene file's hash and each Scene's pickle made once."""
    files: dict[str, object] = {}
    scenes: dict[int, tuple] = {}  # id(Scene) -> (Scene kept alive, source, data)
    if isinstance(jobs, RenderJob):
        raise ValidationError("jobs: expected an iterable of RenderJob, got one RenderJob")
    # how far to bake each scene file's dynamic systems: the last time its jobs ask for
    # (a list says it in advance; for an iterator, the first job's time, and the workers
    # simulate on from the bake's end)
    until: dict[str, float] = {}
    if isinstance(jobs, (list, tuple)):
        for job in jobs:
            if isinstance(job, RenderJob) and isinstance(job.scene, str):
                until[job.scene] = max(until.get(job.scene, 0.0), job.time or 0.0)
    for index, job in enumerate(jobs):
        if not isinstance(job, RenderJob):
            raise ValidationError(f"jobs[{index}]: expected a RenderJob, got {type(job).__name__}")
        camera = job.camera
        if isinstance(job.scene, str):
            if job.scene not in files:
                sha256 = file_sha256(job.scene)
                files[job.scene] = (
                    baked_file_source(job.scene, sha256, job.time or 0.0)
                    if distributed
                    else (file_source(job.scene, sha256), None)
                )
            source, data = files[job.scene]
        else:
            if id(job.scene) not in scenes:
                made = pickled(job.scene) if distributed else (object_source(job.scene), job.scene)
                scenes[id(job.scene)] = (job.scene, *made)
            _, source, data = scenes[id(job.scene)]
            inside = node_path(job.scene, camera) if distributed and camera is not None else None
            camera = inside if inside is not None else camera
        width, height = job.size or (None, None)
        settings = RenderSettings(width, height, job.samples, job.colorspace, job.outputs,
                                  job.device)  # fmt: skip
        waiting[index] = job
        yield Work(source, settings, FrameItem(index, _label(index, job), job.time, camera,
                                               job.overrides), data)  # fmt: skip


def _label(index: int, job: RenderJob) -> str:
    parts = [f"{job.name!r}"] if job.name else []
    if job.time is not None:
        parts.append(f"t = {job.time:g} s")
    return f"job {index}" + (f" ({', '.join(parts)})" if parts else "")
