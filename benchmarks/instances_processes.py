"""bench_instances.py's rows with each renderer in a process of its own, taking turns.

The issue asks for renderers in processes of their own, alternating in one run: neither
inherits the other's GL context, caches or heap, and machine noise still hits both alike
(blocks of frames alternate). Each frame is timed three ways: ``frame`` (wall: update,
render, read-back), ``cpu`` (the calling thread's CPU time, which on llvmpipe includes its
vertex stage) and ``py`` (the calling thread's CPU time before any draw: luciole's setters
and frame planning, ``renderer.frame_state``, which the render then reuses; the baseline's
NumPy update and buffer write).
"""

from __future__ import annotations

import multiprocessing
import time

import numpy as np


def _worker(conn, count: int, kind: str, instanced: bool, side: str) -> None:
    import bench_instances as bi

    import luciole as lc
    from luciole.gl.context import create_context

    ctx = create_context()
    if side == "luciole":
        renderer = lc.Renderer(bi.WIDTH, bi.HEIGHT, ctx=ctx)
        case = bi.Case(count, kind, instanced)

        def frame():
            cpu = time.thread_time()
            case.update()
            renderer.frame_state(case.scene, case.camera)  # the plan render() then reuses
            python = time.thread_time() - cpu
            return python, renderer.render(case.scene, case.camera)

    elif side == "pygfx":
        case = bi.Case(count, kind, True)
        frame = _pygfx_frame(case, kind)
    else:
        case = bi.Case(count, kind, True)  # the same boxes, lights and camera
        baseline = bi.BaselineCase(ctx, case)

        def frame():
            cpu = time.thread_time()
            if kind == "moving":
                baseline.t += 0.1
                baseline.boxes.move(bi.heights(case.base, baseline.t))
            python = time.thread_time() - cpu
            return python, baseline.boxes.render(baseline.view_projection, baseline.eye)

    start = time.perf_counter()
    frame()
    conn.send((case.build_s if side == "luciole" else 0.0, time.perf_counter() - start))
    while True:
        message = conn.recv()
        if message == "stop":
            break
        if message == "image":
            conn.send(frame()[1])
        elif message == "translation":
            conn.send(bi.translation_cost(case) if side == "luciole" and not instanced else None)
        else:
            times = []
            for _ in range(int(message)):
                wall, cpu = time.perf_counter(), time.thread_time()
                python, _ = frame()
                cpu = time.thread_time() - cpu
                times.append(((time.perf_counter() - wall) * 1e3, cpu * 1e3, python * 1e3))
            conn.send(times)


def _pygfx_frame(case, kind: str):
    """pygfx's ``InstancedMesh`` of the case's boxes (one material: pygfx 0.17 has no
    per-instance colour), matrices written into its instance buffer, the whole buffer
    marked for upload when they move; the peer's lights and camera (``peer_pygfx.py``)."""
    import bench_instances as bi
    from peer_pygfx import PygfxPeer

    peer = PygfxPeer(bi.WIDTH, bi.HEIGHT)
    material = case.node.material
    peer.set_scene([(case.box, np.eye(4), material)], case.lights, case.camera, 0.8)
    gfx = peer._gfx
    single = next(c for c in peer._scene.children if isinstance(c, gfx.Mesh))
    boxes = gfx.InstancedMesh(single.geometry, single.material, case.count)
    matrices = boxes.instance_buffer.data["matrix"]  # each stored transposed (column-major)
    matrices[:, 3, :3] = case.base
    boxes.instance_buffer.update_full()
    peer._scene.remove(single)
    peer._scene.add(boxes)
    state = {"t": 0.0}

    def frame():
        cpu = time.thread_time()
        if kind == "moving":
            state["t"] += 0.1
            matrices[:, 3, :3] = bi.heights(case.base, state["t"])
            boxes.instance_buffer.update_full()
        python = time.thread_time() - cpu
        return python, peer.render()

    return frame


def run_row(count: int, kind: str, instanced: bool, budget_s: float, rounds: int,
            pygfx: bool = False) -> str:  # fmt: skip
    """One row of bench_instances.py, each renderer in its own process (and pygfx's
    InstancedMesh in a third, with ``pygfx``, for the InstancedMesh rows it can draw)."""
    spawn = multiprocessing.get_context("spawn")
    sides = {}
    names = ["luciole", "baseline"]
    # pygfx gives every instance an object id, at most 2**20 in a process
    if pygfx and instanced and kind != "own colours" and count <= 500_000:
        names.append("pygfx")
    for side in names:  # built one after the other, not competing
        parent, child = spawn.Pipe()
        process = spawn.Process(target=_worker, args=(child, count, kind, instanced, side))
        process.start()
        sides[side] = (parent, process, parent.recv())
    try:
        probe = 0.0
        for parent, _, _ in sides.values():
            parent.send(1)
            probe += parent.recv()[0][0] / 1000.0
        block = max(2, min(20, round(budget_s * len(sides) / probe)))
        times = {side: [] for side in sides}
        for _ in range(rounds):
            for side, (parent, _, _) in sides.items():
                parent.send(block)
                times[side] += parent.recv()
        medians = {side: np.median(np.array(t), axis=0) for side, t in times.items()}
        diff = ""
        if kind != "moving":
            images = []
            for side in ("luciole", "baseline"):
                sides[side][0].send("image")
                images.append(sides[side][0].recv().astype(int))
            diff = str(int(np.abs(images[0] - images[1]).max()))
        sides["luciole"][0].send("translation")
        cost = sides["luciole"][0].recv()
    finally:
        for parent, process, _ in sides.values():
            parent.send("stop")
            process.join(timeout=60)
    (ow, oc, op), (bw, bc, bp) = medians["luciole"], medians["baseline"]
    build_s, first_s = sides["luciole"][2]
    name = f"{count:,} {'InstancedMesh' if instanced else 'lc.Mesh'}, {kind}"
    line = (f"{name:<42}{ow:>9.1f}{oc:>8.1f}{op:>7.1f}{bw:>9.1f}{bc:>8.1f}{bp:>7.1f}"
            f"{ow / bw:>7.2f}{build_s:>8.2f}{first_s:>8.2f}{diff:>6}")  # fmt: skip
    if "pygfx" in medians:
        pw, pc, pp = medians["pygfx"]
        line += f"   pygfx {pw:.1f} ms (cpu {pc:.1f}, py {pp:.1f}), {pw / bw:.2f}x base"
    if cost is not None:
        line += f"   translation = {cost:.1f} us"
    return line


def header() -> str:
    return (f"{'scene':<42}{'frame':>9}{'cpu':>8}{'py':>7}{'base':>9}{'cpu':>8}{'py':>7}"
            f"{'ratio':>7}{'build s':>8}{'first s':>8}{'diff':>6}")  # fmt: skip
