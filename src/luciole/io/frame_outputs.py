"""Writing a frame's data outputs beside it: ``NAME_depth.npy``, ``NAME_normal.npy``,
``NAME_id.png`` (and ``NAME_position.npy``).

=================== ========================================================================
file                content
=================== ========================================================================
``NAME_depth.npy``  (H, W) float32, distance along the view axis in scene units; ``inf``
                    where no surface is
``NAME_normal.npy`` (H, W, 3) float32 world-space unit normals; ``0, 0, 0`` on the background
``NAME_id.png``     16-bit greyscale PNG of ``mesh.object_id``; 0 on the background. Ids
                    above 65535 do not fit: writing one is an :class:`ExportError` naming
                    the meshes (set smaller ``object_id`` values)
``NAME_position.npy`` (H, W, 3) float32 world-space positions; ``nan`` on the background
=================== ========================================================================

Row 0 is the top, as in the frame. Each file is written atomically (a temporary file beside
it, then a rename), like the PNG frames: a reader never sees half a file.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from luciole.errors import ExportError
from luciole.io.images import encode_png16, remove_stale_temporaries, write_bytes_atomic
from luciole.render.surface_outputs import check_outputs

#: the largest id a 16-bit id PNG holds
MAX_PNG_ID = 65535
#: file suffix of each data output
SUFFIXES = {
    "depth": "_depth.npy",
    "normal": "_normal.npy",
    "id": "_id.png",
    "position": "_position.npy",
    "instance": "_instance.npy",
}


def data_names(outputs) -> tuple[str, ...]:
    """The names among ``outputs`` written as files (all but ``color``, the frame itself)."""
    return tuple(name for name in check_outputs(outputs) if name != "color")


def output_path(frame_path, name: str) -> Path:
    """Where output ``name`` of the frame at ``frame_path`` goes: ``shot.png`` ->
    ``shot_depth.npy``."""
    frame_path = Path(frame_path)
    return frame_path.with_name(frame_path.stem + SUFFIXES[name])


def check_ids_fit(scene) -> None:
    """Refuse, before rendering, a scene whose meshes have ids a 16-bit id PNG cannot hold."""
    too_big = [mesh for mesh in scene.traverse() if getattr(mesh, "object_id", 0) > MAX_PNG_ID]
    if too_big:
        raise ExportError(_too_big_message(too_big))


def _too_big_message(meshes) -> str:
    names = ", ".join(f"{m.name or 'unnamed mesh'} ({m.object_id})" for m in meshes[:5])
    more = f" and {len(meshes) - 5} more" if len(meshes) > 5 else ""
    return (
        f"id output: the 16-bit id PNG holds ids up to {MAX_PNG_ID}, and {names}{more} "
        f"{'has' if len(meshes) == 1 else 'have'} larger object_id values; set object_id "
        f"values of at most {MAX_PNG_ID}, or render outputs=('id',) from Python for uint32 ids"
    )


def write_frame_outputs(frame_path, outputs: dict, *, compress_level: int = 1) -> list[Path]:
    """Write the data outputs in ``outputs`` (name -> array, as :meth:`Renderer.render`
    returns, or the file's bytes already made by :func:`encode_output`; ``color`` is
    skipped) beside ``frame_path``; returns the files written.

    Raises
    ------
    ExportError
        If a file cannot be written (the message names it), or an id is above 65535.
    """
    written = []
    for name, array in outputs.items():
        if name == "color":
            continue
        path = output_path(frame_path, name)
        data = array if isinstance(array, bytes) else encode_output(name, array, compress_level)
        write_bytes_atomic(path, data)
        written.append(path)
    return written


def encode_output(name: str, array: np.ndarray, compress_level: int = 1) -> bytes:
    """The file contents of output ``name``: a 16-bit PNG for ``id``, NumPy ``.npy`` else."""
    if name == "id":
        largest = int(array.max(initial=0))
        if largest > MAX_PNG_ID:
            raise ExportError(
                f"id output: id {largest} does not fit a 16-bit id PNG (at most {MAX_PNG_ID}); "
                f"set object_id values of at most {MAX_PNG_ID}"
            )
        return encode_png16(array.astype(np.uint16), compress_level)
    buffer = io.BytesIO()
    np.save(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def outputs_complete(frame_path, names) -> bool:
    """Whether every output file of ``names`` exists beside ``frame_path`` (each was written
    atomically, so one that exists is whole)."""
    return all(output_path(frame_path, name).is_file() for name in names)


class FrameOutputFiles:
    """The data output files of an animation's frames, named from a printf ``pattern`` such
    as ``frames/frame_%05d.png``: frame 12's depth is ``frames/frame_00012_depth.npy``.

    For a PNG sequence the pattern is the frames' own (the files lie beside each frame); for
    an MP4 or GIF ``NAME.mp4`` it is ``NAME_outputs/frame_%05d.png``
    (:meth:`for_video`).
    """

    def __init__(self, pattern, names, *, compress_level: int = 1):
        self.pattern = Path(pattern)
        self.names = tuple(names)
        self.compress_level = compress_level

    @classmethod
    def for_video(cls, video_path, names, **kwargs) -> FrameOutputFiles:
        video_path = Path(video_path)
        folder = video_path.with_name(video_path.stem + "_outputs")
        return cls(folder / "frame_%05d.png", names, **kwargs)

    def frame_path(self, index: int) -> Path:
        """The (colour) frame name the files of frame ``index`` are named after."""
        return self.pattern.with_name(self.pattern.name % index)

    def prepare(self) -> None:
        """Create the folder of the files; delete temporaries an interrupted run left."""
        try:
            self.pattern.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ExportError(
                f"cannot create the folder {self.pattern.parent}: {exc.strerror or exc}"
            ) from exc
        stem = re.sub(r"%0?\d*d", "*", self.pattern.stem)
        remove_stale_temporaries(self.pattern.parent, f"{stem}_*")

    def write(self, index: int, outputs: dict) -> list[Path]:
        """Write frame ``index``'s data outputs (see :func:`write_frame_outputs`)."""
        return write_frame_outputs(self.frame_path(index), outputs,
                                   compress_level=self.compress_level)  # fmt: skip

    def complete(self, index: int) -> bool:
        """Whether frame ``index`` has all its output files."""
        return outputs_complete(self.frame_path(index), self.names)
