# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The Dask cluster a run uses: an existing scheduler, or a local one on 127.0.0.1.

Without a scheduler address, :func:`connect` starts a ``LocalCluster`` of worker
processes (one per core by default, one thread each) that listens on 127.0.0.1 only,
dashboard included. With one, it connects to that scheduler, through Dask's TLS
settings when they are given; a scheduler that does not answer within the timeout is a
:class:`FarmInputError`, not a hang.
"""

import contextlib
import os
import pathlib
import uuid
from dataclasses import dataclass

from .errors import FarmInputError

LOOPBACK = "127.0.0.1"
CONNECT_TIMEOUT = 10.0
SPAWN_ENVIRONMENT = "distributed.nanny.pre-spawn-environ"


def _spawn_environment() -> dict:
    """The environment a local worker process starts with: Dask's, without its
    ``MALLOC_TRIM_THRESHOLD_``, which returns every large array of a chunk to the system
    and faults it in again (the ray and frame workers allocate many)."""
    import dask

    environment = dict(dask.config.get(SPAWN_ENVIRONMENT, default={}) or {})
    environment.pop("MALLOC_TRIM_THRESHOLD_", None)
    return environment


@dataclass(frozen=True)
class TLSFiles:
    """Dask's TLS settings for a remote scheduler (``tls://`` addresses)."""

    ca_file: str
    cert: str
    key: str | None = None

    def security(self):
        from distributed.security import Security

        for what, path in (
            ("CA file", self.ca_file),
            ("certificate", self.cert),
            ("key", self.key),
        ):
            if path is not None and not pathlib.Path(path).is_file():
                raise FarmInputError(f"TLS {what} {path}: no such file")
        return Security(
            tls_ca_file=self.ca_file,
            tls_client_cert=self.cert,
            tls_client_key=self.key,
            require_encryption=True,
        )


@contextlib.contextmanager
def connect(
    scheduler: str | None = None,
    workers: int | None = None,
    threads_per_worker: int = 1,
    tls: TLSFiles | None = None,
    timeout: float = CONNECT_TIMEOUT,
):
    """A ``distributed.Client``: to ``scheduler`` (``tcp://HOST:PORT`` or ``tls://``), or
    to a new local cluster of ``workers`` processes (default one per core) on 127.0.0.1,
    closed on exit."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler is None:
        count = (
            workers if workers is not None else max(1, (os.cpu_count() or 1) // threads_per_worker)
        )
        if count < 1:
            raise FarmInputError(f"--workers must be at least 1, not {count}")
        with (
            dask.config.set({SPAWN_ENVIRONMENT: _spawn_environment()}),
            LocalCluster(
                n_workers=count,
                threads_per_worker=threads_per_worker,
                processes=True,
                host=LOOPBACK,
                dashboard_address=f"{LOOPBACK}:0",
                scheduler_port=0,
            ) as cluster,
            Client(cluster) as client,
        ):
            yield client
        return
    security = tls.security() if tls is not None else None
    if security is None and scheduler.startswith("tls://"):
        raise FarmInputError(
            f"scheduler {scheduler}: a tls:// address needs --tls-ca-file and --tls-cert"
        )
    try:
        client = Client(scheduler, security=security, timeout=timeout)
    except (OSError, TimeoutError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise FarmInputError(
            f"scheduler {scheduler} did not answer within {timeout:g} s ({reason})"
        ) from None
    except ValueError as error:
        raise FarmInputError(f"scheduler {scheduler}: {error}") from None
    with client:
        yield client


def dashboard(client) -> str | None:
    """The dashboard's address, where the scheduler serves one."""
    try:
        link = client.dashboard_link
    except (KeyError, AttributeError):
        return None
    return link or None


def retried_tasks(client, prefix: str) -> int:
    """How many times the tasks of the key prefix ``prefix`` (a run's own, see
    :func:`run_prefix`) were rerun after their worker was lost: the scheduler counts them
    as *suspicious* per prefix, and keeps the count after the tasks are forgotten."""

    def count(dask_scheduler, prefix):
        task_prefix = dask_scheduler.task_prefixes.get(prefix)
        return task_prefix.suspicious if task_prefix is not None else 0

    return int(client.run_on_scheduler(count, prefix=prefix))


def run_prefix(kind: str) -> str:
    """A key prefix of one run's tasks (``cg_farm_frames_1a2b3c4d``), for keys
    ``PREFIX-N-...``: Dask groups tasks by their key up to the first ``-`` word that is a
    number or hex (``dask.utils.key_split``), so no word of the prefix may be one."""
    return f"cg_farm_{kind}_{uuid.uuid4().hex[:8]}"
