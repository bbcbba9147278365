"""Exporting an animation on a Dask cluster: the files a serial export writes, rendered by
worker processes (``luciole video SCENE -o OUT --workers N`` or ``--scheduler ADDRESS``).

Frame ``k`` is rendered at ``start + k / fps`` by a worker exactly as the serial export
renders it, and for a PNG sequence encoded there by the same encoder (luciole's own PNG
writer on zlib, at the same level), so the files are bit-identical to the serial ones (on
workers with the same zlib) and the client only writes bytes; MP4 and GIF frames are
fed to the same writers in frame order as they arrive (at most a few tasks per worker in
flight, their frames waiting on the workers), with the same progress calls, PNG manifest
and resume (:func:`luciole.io.export.export_frames`). A serial and a farm run of the same
export resume each other's PNG folders.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable

from luciole.farm.bakes import baked_file_source
from luciole.farm.cluster import farm_client
from luciole.farm.engine import FarmStats, Work, rendered
from luciole.farm.jobs import FrameItem, RenderSettings
from luciole.farm.scenes import file_sha256, pickled
from luciole.io.export import (
    ExportResult,
    FrameTimes,
    check_finite,
    check_positive,
    default_duration,
    export_frames,
    export_settings,
    frame_count,
)
from luciole.io.frame_outputs import check_ids_fit, data_names
from luciole.io.video import PngSequenceWriter, parse_output


def export_video(
    scene,
    output,
    *,
    camera=None,
    client=None,
    workers: int | None = None,
    scheduler: str | None = None,
    fps: float = 30.0,
    duration: float | None = None,
    start: float = 0.0,
    width: int | None = None,
    height: int | None = None,
    samples: int | None = None,
    colorspace: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    overwrite: bool = False,
    fingerprint: str | None = None,
    writer_options: dict | None = None,
    stats: FarmStats | None = None,
    loaded=None,
    outputs=None,
    device: int | None = None,
) -> ExportResult:
    """Render the animation of ``scene`` at ``start + k / fps`` on a cluster, write ``output``.

    Parameters
    ----------
    scene : str, path or Scene
        A scene file (every worker reads it at that path: see :mod:`luciole.farm.scenes`),
        or a Scene object (sent pickled; ``camera`` then defaults to its camera).
    output : str or Path
        As for :func:`luciole.io.export.export_video`: ``NAME.mp4``, ``NAME.gif``, ``DIR/``
        or ``DIR/NAME_%05d.png``.
    client, workers, scheduler
        Where to render (one of them; none: serially here): a ``distributed.Client``, a
        number of local worker processes, or a scheduler address (``tcp://host:8786``).
    fps, duration, start, progress, overwrite, writer_options
        As for :func:`luciole.io.export.export_video`.
    width, height, samples, colorspace : optional
        Default the scene file's (640 x 480, 0, "linear" for a Scene object).
    fingerprint : str, optional
        Of the scene, for the PNG manifest; default the SHA-256 of the scene file, as
        ``luciole video`` records it.
    stats : FarmStats, optional
        Filled with what the run measured (tasks, overhead, frame time, chunk size).
    loaded : LoadedScene, optional
        The scene file ``scene`` already loaded here (``luciole video`` has it).
    outputs : names, optional
        Data outputs written beside each frame, as for
        :func:`luciole.io.export.export_video` (``frame_00012_depth.npy``...).
    device : int, optional
        The EGL device of every worker; default each worker's own
        (:func:`luciole.farm.worker.default_device`: ``--workers`` spreads them
        round-robin over the GPUs).

    Raises
    ------
    FarmError
        When a frame fails on a worker (naming the frame, the worker and its message; the
        frames written before it stay, and running the export again resumes a PNG
        sequence), or the cluster cannot be reached.
    """
    from luciole.scene import Scene

    is_file = not isinstance(scene, Scene)
    if is_file:
        from luciole.io.scene_file import load_scene

        if loaded is None:  # here too: the defaults, and the file's errors before any cluster
            loaded = load_scene(scene)
        fingerprint = fingerprint if fingerprint is not None else file_sha256(scene)
    width = width or (loaded.width if loaded else 640)
    height = height or (loaded.height if loaded else 480)
    samples = samples if samples is not None else (loaded.samples if loaded else 0)
    colorspace = colorspace or (loaded.colorspace if loaded else "linear")
    scene_object = loaded.scene if loaded else scene
    fps = check_positive(fps, "fps")
    if duration is None:
        duration = default_duration(scene_object)
    duration = check_positive(duration, "duration")
    times = FrameTimes(frame_count(fps, duration), fps, check_finite(start, "start"))
    spec = parse_output(output)
    settings = export_settings(width, height, samples, colorspace, fps, times[0], fingerprint)
    names = data_names(outputs) if outputs is not None else ()
    if "id" in names:
        check_ids_fit(scene_object)
    render_settings = RenderSettings(width, height, samples, colorspace,
                                     ("color", *names) if names else None, device)  # fmt: skip

    with farm_client(client, workers, scheduler) as farm:
        if farm is None:
            from luciole.io.export import export_video as export_serially

            return export_serially(
                scene_object, loaded.camera if loaded else camera, spec.path, fps=fps,
                duration=duration, start=start, width=width, height=height, samples=samples,
                colorspace=colorspace, progress=progress, overwrite=overwrite,
                fingerprint=fingerprint, writer_options=writer_options, outputs=outputs,
                device=device,
            )  # fmt: skip
        if is_file:  # its dynamic systems baked here once, for every worker
            source, data = baked_file_source(scene, fingerprint, times[len(times) - 1],
                                             loaded.scene)  # fmt: skip
        else:
            source, data = pickled(scene, camera)

        def frames(todo, in_order: bool, count: int):
            settings = render_settings
            if not in_order:  # a PNG sequence: the workers encode the files
                level = (writer_options or {}).get("compress_level", DEFAULT_PNG_LEVEL)
                settings = dataclasses.replace(settings, png_level=level)
            works = (
                Work(source, settings, FrameItem(k, _label(k, times[k]), times[k]), data)
                for k in todo
            )
            for item, image in rendered(farm, works, in_order=in_order, total=count,
                                        stats=stats):  # fmt: skip
                if names:
                    yield item.index, image["color"], {name: image[name] for name in names}
                else:
                    yield item.index, image

        return export_frames(spec.path, frames, len(times), settings, overwrite=overwrite,
                             progress=progress, writer_options=writer_options,
                             outputs=names)  # fmt: skip


#: PngSequenceWriter's default zlib level, which the workers encode with when none is given.
DEFAULT_PNG_LEVEL = inspect.signature(PngSequenceWriter).parameters["compress_level"].default


def _label(k: int, time: float) -> str:
    return f"frame {k} (t = {time:g} s)"
