"""The render farm with real worker processes (a Dask LocalCluster of two spawned processes,
each with its own headless context): the files equal a serial run's, a worker killed with
SIGKILL mid-run loses no frame, failures name the frame, the worker and the path."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli, write_scene
from luciole.farm import FarmStats, export_video
from luciole.io.images import read_png
from luciole.io.scene_file import load_scene

distributed = pytest.importorskip("distributed", reason="the farm extra: pip install luciole[farm]")

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXERCISE5 = EXAMPLES / "exercise5.toml"
SIZE = ("--size", "64x36", "--fps", "3")  # exercise 5's 4 s loop: 12 frames, MSAA 4 from the file

# A camera whose cubic fov track overshoots 180 degrees between t = 1 and 2: those frames fail.
OVERSHOOT = """
[scene]
duration = 3.0
[render]
size = "32x24"
[camera]
position = [0, 0, 4]
[[node]]
type = "mesh"
geometry = { primitive = "sphere", radius = 1 }
material = "pearl"
[[node]]
type = "point"
position = [2, 1, 3]
[[animation]]
target = "camera"
property = "fov"
times = [0.0, 1.0, 2.0, 3.0]
values = [10.0, 170.0, 170.0, 10.0]
interpolation = "cubic"
"""


@pytest.fixture(scope="module")
def client():
    """Two worker processes (spawned, one thread each), shared by this module's tests."""
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=50)  # fmt: skip
    client = distributed.Client(cluster)
    try:
        yield client
    finally:
        client.close()
        # Dask gives each worker process 5 s to exit (Nanny.close); on a loaded 2-core machine
        # one can take longer after the tests passed. It is a daemon process of this one and
        # ends with it.
        with contextlib.suppress(TimeoutError):
            cluster.close()


def _video(*args):
    result = run_cli(CliRunner(), "video", *args)
    return result.exit_code, flat(result.output)


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _serial_frames(tmp_path, *options) -> Path:
    code, out = _video(EXERCISE5, "-o", f"{tmp_path}/serial/", *SIZE, *options, "-q")
    assert code == 0, out
    return tmp_path / "serial"


def test_workers_2_writes_the_serial_png_sequence_and_mp4(tmp_path, client):
    outputs = ("--outputs", "depth,id")
    serial = _serial_frames(tmp_path, *outputs)
    code, out = _video(EXERCISE5, "-o", f"{tmp_path}/farm/", *SIZE, *outputs, "--workers", 2)
    assert code == 0, out
    assert "wrote" in out and "12 frames" in out
    assert len(_files(serial)) == 37  # 12 frames, their depth and id files, the manifest
    assert _files(tmp_path / "farm") == _files(serial)  # bit for bit, manifest included

    # MP4 and GIF get the frames in order: x264 is deterministic for the same frames in the
    # same order, and so is the GIF writer, so the files match too.
    from luciole.io.export import export_video as export_serially

    options = {"fps": 3, "width": 64, "height": 36}
    loaded = load_scene(EXERCISE5)
    for name in ("ex5.mp4", "ex5.gif"):
        export_video(EXERCISE5, tmp_path / "farm" / name, client=client, **options)
        export_serially(loaded.scene, loaded.camera, tmp_path / "serial" / name,
                        samples=loaded.samples, **options)  # fmt: skip
        assert (tmp_path / "farm" / name).read_bytes() == (tmp_path / "serial" / name).read_bytes()


def test_scheduler_address_renders_on_that_cluster(tmp_path, client):
    """``--scheduler ADDRESS``: the CLI connects to a running cluster (this module's)."""
    serial = _serial_frames(tmp_path)

    def rendered_on_workers() -> int:
        info = client.run(lambda: __import__("luciole.farm.worker").farm.worker.cache_info())
        return sum(i["frames"] for i in info.values())

    before = rendered_on_workers()
    address = client.scheduler.address
    code, out = _video(EXERCISE5, "-o", f"{tmp_path}/remote/", *SIZE, "--scheduler", address)
    assert code == 0, out
    assert rendered_on_workers() - before == 12  # the workers rendered them, not this process
    assert _files(tmp_path / "remote") == _files(serial)


def test_a_farm_run_resumes_a_serial_folder(tmp_path, client):
    serial = _serial_frames(tmp_path)
    expected = _files(serial)
    for k in (0, 5, 11):
        (serial / f"frame_{k:05d}.png").unlink()
    stats = FarmStats()
    result = export_video(EXERCISE5, f"{serial}/", client=client, fps=3, width=64, height=36,
                          stats=stats)  # fmt: skip
    assert (result.rendered, result.skipped) == (3, 9)
    assert stats.frames == 3
    assert _files(serial) == expected


def test_render_batch_sweep_of_12_light_colours_equals_12_renders(client):
    colours = [(1.0, k / 11, 1.0 - k / 11) for k in range(12)]
    jobs = [lc.RenderJob(EXERCISE5, time=0.5, size=(48, 32), samples=0,
                         overrides={"node[white].diffuse": c}) for c in colours]  # fmt: skip
    before = client.run(lambda: __import__("luciole.farm.worker").farm.worker.cache_info())
    stats = FarmStats()
    results = dict(lc.render_batch(jobs, client=client, stats=stats))
    assert len(results) == 12 and stats.frames == 12
    loaded = load_scene(EXERCISE5)
    white = loaded.scene.find("white")
    for job, colour in zip(jobs, colours, strict=True):
        white.diffuse = colour
        expected = lc.render(loaded.scene, loaded.camera, 48, 32, time=0.5)
        np.testing.assert_array_equal(results[job], expected)
    assert len({r.tobytes() for r in results.values()}) == 12
    # One load per worker and scene, not one per frame (the module's other tests loaded it
    # already on some workers: at most one new load each).
    after = client.run(lambda: __import__("luciole.farm.worker").farm.worker.cache_info())
    for address, info in after.items():
        assert info["loads"] - before.get(address, {"loads": 0})["loads"] <= 1


def test_render_batch_outputs_and_devices(client):
    """RenderJob(outputs=...) gives the dict lc.render gives; LocalCluster workers 0 and 1
    take the GPUs round-robin (none here: both on device 0, llvmpipe)."""
    from luciole.farm.worker import default_device
    from luciole.gl.devices import gpu_devices

    job = lc.RenderJob(EXERCISE5, time=1.0, size=(40, 24), outputs=("color", "depth", "id"))
    ((_, result),) = lc.render_batch([job], client=client)
    loaded = load_scene(EXERCISE5)
    expected = lc.render(loaded.scene, loaded.camera, 40, 24, time=1.0, samples=loaded.samples,
                         outputs=("color", "depth", "id"))  # fmt: skip
    assert list(result) == ["color", "depth", "id"]
    for name in expected:
        np.testing.assert_array_equal(result[name], expected[name])
    names = client.run(lambda dask_worker: dask_worker.name)
    devices = client.run(default_device)
    gpus = gpu_devices() or [0]
    assert devices == {a: gpus[names[a] % len(gpus)] for a in names}


def test_a_scene_path_a_worker_cannot_read_names_the_job_and_path(tmp_path, client):
    missing = tmp_path / "elsewhere" / "scene.toml"
    jobs = [lc.RenderJob(missing, time=0.25 * k) for k in range(3)]
    with pytest.raises(lc.FarmError) as error:
        list(lc.render_batch(jobs, client=client))
    message = str(error.value)
    assert "job 0 (t = 0 s)" in message or "job 1 (t = 0.25 s)" in message, message
    assert "failed on worker tcp://127.0.0.1:" in message
    assert f"{missing}: scene file not found" in message


def test_a_failing_frame_names_the_frame_and_keeps_the_frames_before_it(tmp_path, client):
    scene = write_scene(tmp_path, "overshoot.toml", OVERSHOOT)
    out = tmp_path / "frames"
    with pytest.raises(lc.FarmError) as error:
        export_video(scene, out / "frame_%05d.png", client=client, fps=4)
    message = str(error.value)
    assert "frame 5 (t = 1.25 s) failed on worker tcp://" in message, message
    assert "fov: expected degrees in (0, 180)" in message and "overshoot.toml" in message
    written = sorted(p.name for p in out.glob("frame_*.png"))
    assert {f"frame_{k:05d}.png" for k in range(5)} <= set(written)
    assert "frame_00005.png" not in written
    loaded = load_scene(scene)
    expected = loaded.render(time=0.75)
    np.testing.assert_array_equal(read_png(out / "frame_00003.png"), expected)


def test_without_dask_the_options_say_which_extra(monkeypatch, tmp_path):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra were missing
    code, out = _video(EXERCISE5, "-o", f"{tmp_path}/x/", *SIZE, "--workers", 2)
    assert code == 1 and "pip install 'luciole[farm]'" in out and "--workers" in out
    with pytest.raises(lc.FarmError, match=r"pip install 'luciole\[farm\]'"):
        list(lc.render_batch([lc.RenderJob(EXERCISE5)], workers=2))
    code, out = _video(EXERCISE5, "-o", f"{tmp_path}/x/", "--workers", 2, "--scheduler", "x")
    assert code == 2 and "not both" in out


def test_a_worker_killed_mid_run_loses_no_frame(tmp_path, client):
    """SIGKILL one worker process once frames are arriving: its tasks go to the other worker
    (and to the one its nanny restarts), and the sequence equals the serial one."""
    serial = _serial_frames(tmp_path)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = []

    def progress(done, total):
        if done >= 2 and not killed:
            os.kill(victim, signal.SIGKILL)
            killed.append(done)

    out = tmp_path / "farm"
    shutil.rmtree(out, ignore_errors=True)
    result = export_video(EXERCISE5, f"{out}/", client=client, fps=3, width=64, height=36,
                          progress=progress)  # fmt: skip
    assert killed and killed[0] < 12  # killed while frames were still to come
    assert result.rendered == 12
    assert victim not in client.run(os.getpid).values()  # that process is gone
    assert _files(out) == _files(serial)


def test_a_scene_file_with_dynamics_is_baked_once_and_shipped(tmp_path, client):
    from test_farm_bakes import scene_file

    path = scene_file(tmp_path)
    jobs = [lc.RenderJob(path, time=t, size=(40, 30), samples=0) for t in (0.4, 1.1, 1.7)]
    results = dict(lc.render_batch(jobs, client=client))
    loaded = load_scene(path)
    for job in jobs:
        expected = lc.render(loaded.scene, loaded.camera, 40, 30, time=job.time)
        np.testing.assert_array_equal(results[job], expected)
