"""Other Python renderers timed on luciole's scenes: pygfx and pyrender (the ``bench`` extra).

    from peers import available_peers, open_peer, time_peer

Each peer rebuilds the same scene from what luciole draws (``items``: ``(Geometry, 4x4
world matrix, PhongMaterial)`` triples, ``lights``: luciole light objects, ``camera``: a
luciole camera) and times what luciole's benchmark times: render plus read-back to an
(H, W, 3) uint8 NumPy array, row 0 at the top, every frame. The interface:

    class PeerRenderer(Protocol):
        name: str
        def __init__(self, width: int, height: int): ...
        def set_scene(self, items, lights, camera, background=0.8) -> None: ...  # once
        def render(self) -> np.ndarray: ...
        def release(self) -> None: ...

:func:`open_peer` runs a peer in its own process (``peer_worker.py``) by default: pyrender
makes its own EGL context current, which would otherwise take over the thread's GL state
from luciole's moderngl context, and a separate process keeps each library's threads,
caches and driver state away from the others. The worker times the frames itself, so the
pipe costs nothing inside a timed frame.

What differs (the rows time the same work; the images do not match):

- shading: luciole is classic Phong; pygfx 0.17 ``MeshPhongMaterial`` is Blinn-Phong
  (energy-normalized, Schlick Fresnel; exponent 4 s); pyrender 0.1.45 has only PBR
  metallic-roughness (dielectric F0 = 0.04, no specular colour; roughness fitted from s).
- light colours: both peers have one colour per light for diffuse and specular (Ld); the
  lights' ambient colours become one scene-wide ambient term on Kd.
- falloff: luciole ``1 / (c + l*d + q*d^2)``; pygfx ``1 / d^decay`` (decay 0, 1 or 2 from
  luciole's leading term) with ``distance`` (= range) as a smooth window to 0; pyrender
  always ``1 / d^2`` and stores ``range`` without using it. Intensities are matched to
  luciole's attenuation at the scene's centre, and multiplied by pi for the peers' Lambert
  ``albedo / pi``, so the pictures look alike.
- spot cone: luciole linear in cosine; pygfx smoothstep; pyrender a squared linear ramp.
- output: luciole linear (no gamma); pygfx sRGB-encoded; pyrender gamma 1/2.2.
- anti-aliasing: luciole none by default; pygfx none here (``pixel_scale=1``,
  ``ppaa="none"``; its defaults supersample 2x2 and filter); pyrender always renders into
  a 4x multisampled framebuffer, and also reads back and linearizes depth every frame.
- light counts: luciole any. pyrender shades each mesh with at most 4 lights of each kind
  (the nearest, re-sorted every frame when there are more). pygfx keeps each kind in one
  64 KiB uniform buffer (at most 117 point, 240 spot, 256 directional lights) and
  allocates shadow maps for every light even with shadows off (a 1024^2 x 6 cube, 24 MiB,
  per point light; 4 MiB per spot light) in one texture: on lavapipe that texture is
  capped at 2 GiB, so 85 point lights is the most it renders. A case past a cap fails
  with that reason instead of a time.
"""

from __future__ import annotations

import ctypes.util
import glob
import importlib.util
import os
import pickle
import subprocess
import sys
import tempfile
import time
from importlib.metadata import version
from pathlib import Path
from typing import Protocol

import numpy as np
from peer_scene import PeerScene, describe_scene

HERE = Path(__file__).resolve().parent
WORKER = HERE / "peer_worker.py"
INSTALL_EXTRA = "pip install -e '.[bench]' (the Makefile's .venv has it)"


class PeerRenderer(Protocol):
    name: str

    def __init__(self, width: int, height: int): ...

    def set_scene(self, items, lights, camera, background=0.8) -> None: ...

    def render(self) -> np.ndarray: ...

    def release(self) -> None: ...


class PeerUnavailableError(RuntimeError):
    """A peer cannot run here; the message says why in one line (what to install)."""


def _missing(*modules: str) -> list[str]:
    return [m for m in modules if importlib.util.find_spec(m) is None]


def _vulkan_driver() -> str | None:
    """Why wgpu will find no Vulkan driver, or None if a loader and an ICD are present."""
    if ctypes.util.find_library("vulkan") is None:
        return "no Vulkan loader: apt-get install libvulkan1 mesa-vulkan-drivers"
    listed = os.environ.get("VK_DRIVER_FILES") or os.environ.get("VK_ICD_FILENAMES")
    if listed:
        found = [f for f in listed.split(os.pathsep) if os.path.exists(f)]
    else:
        dirs = ["/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d"]
        found = [f for d in dirs for f in glob.glob(os.path.join(d, "*.json"))]
    if not found:
        return "no Vulkan driver: apt-get install mesa-vulkan-drivers (Mesa's lavapipe)"
    return None


def peer_class(name: str) -> type:
    """The in-process class of peer ``name`` (its library is imported when one is made)."""
    if name == "pygfx":
        from peer_pygfx import PygfxPeer

        return PygfxPeer
    if name == "pyrender":
        from peer_pyrender import PyrenderPeer

        return PyrenderPeer
    raise KeyError(f"unknown peer {name!r}; known: {', '.join(PEERS)}")


def peer_info(name: str) -> dict[str, str]:
    """The peer's library version and, for pygfx, the wgpu adapter (imports the library)."""
    info = {"library": f"{name} {version(name)}"}
    if name == "pygfx":
        from peer_pygfx import vulkan_adapter

        info["device"] = vulkan_adapter() or "no Vulkan adapter"
    return info


def _pygfx_reason() -> str | None:
    missing = _missing("pygfx", "rendercanvas", "wgpu")
    if missing:
        return f"pygfx: {', '.join(missing)} not installed: {INSTALL_EXTRA}"
    vulkan = _vulkan_driver()
    return f"pygfx: {vulkan}" if vulkan else None


def _pyrender_reason() -> str | None:
    missing = _missing("pyrender", "OpenGL")
    if missing:
        return f"pyrender: {', '.join(missing)} not installed: {INSTALL_EXTRA}"
    if ctypes.util.find_library("EGL") is None:
        return "pyrender: no EGL library: apt-get install libegl1 libgl1-mesa-dri"
    return None


PEERS = {"pygfx": _pygfx_reason, "pyrender": _pyrender_reason}


def available_peers() -> dict[str, type | str]:
    """Each peer's name -> its class, or a one-line reason it cannot run (what to install).

    Cheap and free of side effects: looks for the packages and system libraries without
    importing them. A failure past these checks surfaces when the peer starts, as
    :class:`PeerUnavailableError`.
    """
    result: dict[str, type | str] = {}
    for name, reason in PEERS.items():
        why = reason()
        result[name] = why if why else peer_class(name)
    return result


class PeerProcess:
    """A peer running in ``peer_worker.py``: the :class:`PeerRenderer` interface, plus
    :meth:`time_frames`, timed inside the worker.

    ``python`` is the interpreter to run it with (default: this one), e.g. another venv's.
    Raises :class:`PeerUnavailableError` with the worker's one-line reason if the peer cannot
    start or cannot take a scene.
    """

    def __init__(self, name: str, width: int, height: int, *, python: str | None = None):
        self.name, self.width, self.height = name, width, height
        env = dict(os.environ)
        self._runtime_dir = None
        if not env.get("XDG_RUNTIME_DIR"):  # else Mesa's Vulkan WSI complains on stderr
            self._runtime_dir = tempfile.TemporaryDirectory(prefix="luciole-peer-")
            env["XDG_RUNTIME_DIR"] = self._runtime_dir.name
        self._log = tempfile.TemporaryFile(mode="w+b")  # noqa: SIM115 (closed in release)
        self._process = subprocess.Popen(
            [python or sys.executable, str(WORKER), name, str(width), str(height)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self._log,
            env=env,
            cwd=HERE,
        )
        self.info = self._receive()  # library version and device, from the worker

    def _receive(self):
        try:
            status, value = pickle.load(self._process.stdout)
        except (EOFError, pickle.UnpicklingError):
            self._process.wait(timeout=30)
            self._log.seek(0)
            tail = self._log.read().decode(errors="replace").strip().splitlines()
            last = tail[-1] if tail else "no output"
            self._close_files()
            raise PeerUnavailableError(
                f"{self.name}: worker exited ({self._process.returncode}): {last}"
            ) from None
        if status == "error":
            self.release()
            raise PeerUnavailableError(f"{self.name}: {value}")
        return value

    def _call(self, command: str, argument=None):
        if self._process.poll() is not None:
            raise PeerUnavailableError(f"{self.name}: worker is not running")
        pickle.dump((command, argument), self._process.stdin, protocol=pickle.HIGHEST_PROTOCOL)
        self._process.stdin.flush()
        return self._receive()

    def set_scene(self, items, lights, camera, background=0.8) -> None:
        self.load(describe_scene(items, lights, camera, self.width, self.height, background))

    def load(self, scene: PeerScene) -> None:
        self._call("load", scene)

    def render(self) -> np.ndarray:
        return self._call("render")

    def time_frames(self, frames: int) -> list[float]:
        """Milliseconds of each of ``frames`` frames (render + read-back), in the worker."""
        return self._call("time", int(frames))

    def time_poses(self, poses) -> list[float]:
        """Milliseconds of one frame from each camera world matrix of ``poses``."""
        return self._call("poses", [np.asarray(p, np.float64) for p in poses])

    def release(self) -> None:
        if self._process.poll() is None:
            try:
                pickle.dump(("close", None), self._process.stdin)
                self._process.stdin.close()
                self._process.wait(timeout=30)
            except (BrokenPipeError, OSError, subprocess.TimeoutExpired):
                self._process.kill()
                self._process.wait()
        self._close_files()

    def _close_files(self) -> None:
        for stream in (self._process.stdin, self._process.stdout, self._log):
            if stream is not None and not stream.closed:
                stream.close()
        if self._runtime_dir is not None:
            self._runtime_dir.cleanup()
            self._runtime_dir = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.release()


class InProcessPeer:
    """A peer in this process, behind the same interface as :class:`PeerProcess`."""

    def __init__(self, name: str, width: int, height: int):
        self.name, self.width, self.height = name, width, height
        try:
            self._peer = peer_class(name)(width, height)
        except Exception as error:  # the library's own failure, in one line
            raise PeerUnavailableError(f"{name}: {one_line(error)}") from error
        self.info = peer_info(name)

    def set_scene(self, items, lights, camera, background=0.8) -> None:
        self._peer.set_scene(items, lights, camera, background)

    def load(self, scene: PeerScene) -> None:
        self._peer.load(scene)

    def render(self) -> np.ndarray:
        return self._peer.render()

    def time_frames(self, frames: int) -> list[float]:
        return time_frames(self._peer.render, frames)

    def time_poses(self, poses) -> list[float]:
        return time_poses(self._peer, poses)

    def release(self) -> None:
        self._peer.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def one_line(error: BaseException | None) -> str:
    """``Type: message`` on one line (wgpu's errors span several: "Caused by: ...")."""
    if error is None:
        return "no error reported"
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    return f"{type(error).__name__}: {' '.join(lines)[:400] or '(no message)'}"


def time_frames(render, frames: int) -> list[float]:
    """Milliseconds of each of ``frames`` calls of ``render``."""
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        render()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def time_poses(peer, poses) -> list[float]:
    """Milliseconds of one frame from each camera world matrix in ``poses`` (the move is
    inside the timed frame, as in luciole's own camera-moving rows)."""
    if not hasattr(peer, "set_camera_pose"):
        raise PeerUnavailableError(f"{peer.name}: cannot move its camera")
    times = []
    for pose in poses:
        start = time.perf_counter()
        peer.set_camera_pose(pose)
        peer.render()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def open_peer(peer, scene: PeerScene, *, isolate: bool = True, python: str | None = None):
    """Start ``peer`` (a name or a peer class), load ``scene`` and render one warm-up frame.

    Returns a :class:`PeerProcess` (``isolate``, default) or an :class:`InProcessPeer`;
    use :meth:`time_frames` on it for blocks of frames, and :meth:`release` at the end.
    Raises :class:`PeerUnavailableError` with a one-line reason when the peer cannot run.
    """
    name = peer if isinstance(peer, str) else peer.name
    width, height = scene.size
    reason = PEERS[name]()
    if reason and python is None:
        raise PeerUnavailableError(reason)
    handle = (
        PeerProcess(name, width, height, python=python)
        if isolate
        else InProcessPeer(name, width, height)
    )
    try:
        handle.load(scene)
        handle.render()  # compile, upload
    except PeerUnavailableError:
        handle.release()
        raise
    except Exception as error:
        handle.release()
        raise PeerUnavailableError(f"{name}: {one_line(error)}") from error
    return handle


def time_peer(
    peer, items, lights, camera, width: int, height: int, frames: int, *, isolate: bool = True
) -> list[float]:
    """Milliseconds per frame of ``peer`` (a name or class) on luciole's scene, after a
    warm-up frame: start, load, time ``frames`` frames, release. Raises
    :class:`PeerUnavailableError` (one-line reason) when the peer cannot run."""
    scene = describe_scene(items, lights, camera, width, height)
    handle = open_peer(peer, scene, isolate=isolate)
    try:
        return handle.time_frames(frames)
    finally:
        handle.release()
