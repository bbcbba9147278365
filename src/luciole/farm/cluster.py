"""Getting a Dask client: one given, a running scheduler's address, or a LocalCluster.

Dask is the optional extra ``luciole[farm]``; :func:`require_dask` says how to install it.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator

from luciole.errors import FarmError, ValidationError

INSTALL_HINT = "pip install 'luciole[farm]'"
#: How long to wait for a first worker on a scheduler given by address.
WORKER_TIMEOUT = 120.0


def require_dask(what: str = "the render farm"):
    """Import ``distributed``, or raise :class:`FarmError` saying how to install it."""
    try:
        import distributed
    except ModuleNotFoundError as exc:
        if exc.name not in (None, "dask", "distributed") and not str(exc.name).startswith(
            ("dask.", "distributed.")
        ):
            raise FarmError(f"{what}: Dask could not be imported: {exc}") from None
        raise FarmError(
            f"{what} runs on Dask, which is not installed: {INSTALL_HINT} "
            "(the 'farm' extra: dask[distributed])"
        ) from None
    except ImportError as exc:  # installed, but broken: say why, not "install it"
        raise FarmError(f"{what}: Dask could not be imported: {exc}") from None
    return distributed


@contextlib.contextmanager
def farm_client(client=None, workers: int | None = None, scheduler: str | None = None
                ) -> Iterator:  # fmt: skip
    """The client to render with, for the ``with`` block; None when everything is serial.

    Parameters
    ----------
    client : distributed.Client, optional
        Used as it is (not closed).
    workers : int, optional
        Start a ``LocalCluster`` of that many worker processes (spawned, one thread each,
        each with its own headless OpenGL context), closed after the block.
    scheduler : str, optional
        The address of a running Dask scheduler (``tcp://host:8786``); waits up to
        :data:`WORKER_TIMEOUT` seconds for a first worker.
    """
    given = [name for name, v in (("client", client), ("workers", workers),
                                  ("scheduler", scheduler)) if v is not None]  # fmt: skip
    if len(given) > 1:
        raise ValidationError(f"give one of client, workers and scheduler, not {given}")
    if client is not None:
        yield client
        return
    if workers is None and scheduler is None:
        yield None
        return
    distributed = require_dask("--workers" if workers is not None else "--scheduler")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValidationError(f"workers: expected a number of processes >= 1, got {workers!r}")
        with _local_cluster(distributed, workers) as cluster, distributed.Client(cluster) as local:
            yield local
        return
    try:
        remote = distributed.Client(scheduler, timeout="30s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise FarmError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    with remote:
        try:
            remote.wait_for_workers(1, timeout=WORKER_TIMEOUT)
        except TimeoutError:
            raise FarmError(
                f"no worker joined the Dask scheduler at {scheduler} within "
                f"{WORKER_TIMEOUT:g} s; start workers with: dask worker {scheduler} "
                "--nthreads 1"
            ) from None
        yield remote


def _local_cluster(distributed, workers: int):
    """A LocalCluster of ``workers`` spawned processes; one interrupted while it starts
    (Ctrl-C) is closed here, not left half started for Dask's exit hook to trip over."""
    from distributed.deploy.spec import SpecCluster

    registry = getattr(SpecCluster, "_instances", None)
    before = set(registry) if registry is not None else set()
    try:
        return distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,  # spawned processes: an EGL context must not cross a fork
            dashboard_address=":0",  # any free port: never a clash with another cluster
            silence_logs=logging.ERROR,
        )
    except BaseException:
        for cluster in set(registry or ()) - before:
            with contextlib.suppress(Exception):
                cluster.close(timeout=5)
            registry.discard(cluster)
        # The nannies' start tasks it cut short are collected later, and asyncio would log
        # each one's traceback ("Task exception was never retrieved") under our message.
        logging.getLogger("asyncio").setLevel(logging.CRITICAL)
        raise


def worker_count(client) -> int:
    """Workers connected now (at least 1, so that sizes computed from it stay defined)."""
    try:
        return max(1, len(client.scheduler_info(n_workers=-1)["workers"]))
    except TypeError:  # distributed before n_workers=
        return max(1, len(client.scheduler_info()["workers"]))
