"""pygfx's shadows timed on luciole's shadow-benchmark scenes, in the same run.

    from peer_shadows import time_pygfx_shadows
    rows = time_pygfx_shadows(scene, camera, 1280, 720, poses=orbit, frames=5, rounds=3)

The scene is luciole's own (its lights' ``cast_shadow`` and its meshes' ``cast_shadow`` /
``receive_shadow`` carry over, see ``peer_pygfx.py``), described once and loaded into one
pygfx worker process twice: with every light's shadow off, and as given. Blocks of frames
alternate between the two so that both see the same machine load. What is timed is what
luciole's rows time, render plus read-back to a NumPy array:

- ``"unshadowed"``: the static view, shadows off;
- ``"shadowed"``: the static view with pygfx's shadow maps;
- ``"shadowed, camera moving"``: one frame from each camera world matrix of ``poses``.

pygfx redraws every shadow map every frame (no caching), so its static, camera-moving and
everything-moving frames do the same shadow work; the camera-moving row is there to time
exactly what luciole's cached row times. pygfx's maps are 1024 x 1024 whatever luciole's
``Shadow.map_size`` (a cube of six for a point light).
"""

from __future__ import annotations

import copy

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
    scene, camera, width: int, height: int, *, poses=(), frames: int = 5, rounds: int = 3,
    handle=None,
) -> dict[str, list[float]] | str:  # fmt: skip
    """Milliseconds per frame of pygfx on ``scene`` without and with its shadows (and with
    the camera moving through ``poses``, when given), or a one-line reason it cannot run.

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
    times: dict[str, list[float]] = {"unshadowed": [], "shadowed": []}
    if poses:
        times["shadowed, camera moving"] = []
    try:
        for _ in range(rounds):
            handle.load(unshadowed)
            handle.render()  # not timed: the upload of a freshly loaded scene
            times["unshadowed"] += handle.time_frames(frames)
            handle.load(shadowed)
            handle.render()
            times["shadowed"] += handle.time_frames(frames)
            if poses:
                times["shadowed, camera moving"] += handle.time_poses(list(poses))
    except PeerUnavailableError as reason:
        return str(reason)
    finally:
        if owned:
            handle.release()
    return times
