"""pygfx's shadows timed on luciole's shadow-benchmark scenes, in the same run.

    from peer_shadows import pygfx_shadow_row, time_pygfx_shadows
    times = time_pygfx_shadows(scene, camera, 1280, 720, poses=camera_poses(camera, 30))
    row = pygfx_shadow_row(name, kind, scene, camera, light, 1280, 720, budget_s, rounds)

The scene is luciole's own (its lights' ``cast_shadow`` and its meshes' ``cast_shadow`` /
``receive_shadow`` carry over, see ``peer_pygfx.py``), described once and loaded into one
pygfx worker process twice: with every light's shadow off (``"no shadow"``), and as given
(``"shadowed"``). Blocks of frames alternate between the two so that both see the same
machine load. What is timed is what luciole's rows time, render plus read-back to a NumPy
array; with ``poses`` the camera moves to the next world matrix before each frame, inside
the timed frame, as luciole's benchmark orbits its camera.

pygfx redraws every shadow map every frame (it has no caching), so its shadowed frame does
the work of luciole's "first frame" and "all moving" columns whatever moves; it is printed
under "cached" (the scene static, the camera moving), which is what it times. pygfx's maps
are 1024 x 1024 whatever luciole's ``Shadow.map_size`` (a cube of six for a point light).
"""

from __future__ import annotations

import copy
import statistics

from peer_scene import describe_frame
from peers import PeerUnavailableError, available_peers, open_peer


def camera_poses(camera, count: int, step_degrees: float = 0.5) -> list:
    """World matrices of ``camera`` turned about the world's vertical axis through its target
    by ``step_degrees`` per frame (a slow orbit, as a viewer's camera moves)."""
    import numpy as np

    pose = np.linalg.inv(camera.view_matrix)
    poses = []
    for k in range(count):
        angle = np.radians(step_degrees * k)
        c, s = np.cos(angle), np.sin(angle)
        turn = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
        poses.append(turn @ pose)
    return poses


def time_pygfx_shadows(
    scene, camera, width: int, height: int, *, poses=None, frames: int = 3, rounds: int = 3,
    handle=None,
) -> dict[str, list[float]] | str:  # fmt: skip
    """Milliseconds per frame of pygfx on ``scene`` with its shadows off (``"no shadow"``) and
    as given (``"shadowed"``), the camera taking the next of ``poses`` (cycled) before every
    frame when given, or a one-line reason it cannot run.

    ``handle``: a pygfx peer already open (:func:`peers.open_peer`) to use and leave open;
    by default one is started and released.
    """
    shadowed = describe_frame(scene, camera, width, height)
    if not shadowed.shadows:
        return "pygfx: the scene has no shadow-casting light"
    unshadowed = copy.deepcopy(shadowed)
    for light in unshadowed.lights:
        light.cast_shadow = False
    owned = handle is None
    if owned:
        peer = available_peers()["pygfx"]
        if isinstance(peer, str):
            return peer
        try:
            handle = open_peer("pygfx", unshadowed)
        except PeerUnavailableError as reason:
            return str(reason)
    poses = list(poses or [])
    times: dict[str, list[float]] = {"no shadow": [], "shadowed": []}
    try:
        for block in range(rounds):
            for name, described in (("no shadow", unshadowed), ("shadowed", shadowed)):
                handle.load(described)
                handle.render()  # not timed: the upload of a freshly loaded scene
                if poses:
                    start = block * frames
                    chosen = [poses[(start + k) % len(poses)] for k in range(frames)]
                    times[name] += handle.time_poses(chosen)
                else:
                    times[name] += handle.time_frames(frames)
    except PeerUnavailableError as reason:
        return str(reason)
    finally:
        if owned:
            handle.release()
    return times


def pygfx_shadow_row(scene_name, light_kind, scene, camera, light, width, height, budget_s, rounds):
    """A row of ``benchmarks/bench_shadows.py``: ``("pygfx", {"no shadow": ms, "cached":
    ms})``, medians with only ``light`` casting shadows and the camera orbiting, or the
    one-line reason pygfx cannot run. ``budget_s`` sizes the blocks (pygfx frames of the
    2 M-triangle scene take about a second on llvmpipe's cores: 2 or 3 per block)."""
    others = [(other, other.cast_shadow) for other in scene.lights()]
    for other, _ in others:
        other.cast_shadow = other is light
    try:
        frames = 2 if budget_s < 0.5 else 3
        times = time_pygfx_shadows(scene, camera, width, height, rounds=rounds, frames=frames,
                                   poses=camera_poses(camera, frames * rounds))  # fmt: skip
    finally:
        for other, cast in others:
            other.cast_shadow = cast
    if isinstance(times, str):
        return times
    return "pygfx", {
        "no shadow": statistics.median(times["no shadow"]),
        "cached": statistics.median(times["shadowed"]),
    }
