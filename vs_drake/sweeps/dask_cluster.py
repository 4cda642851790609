"""Runs a sweep's points on a Dask distributed cluster (``dask.distributed.Client``).

The tasks are the same as on a local pool: :func:`~vs_drake.sweeps.run_point.run_point`
(sent by reference, so every worker needs the same vs_drake installed) applied to a
scenario's JSON text; each worker builds its own diagrams. A worker that dies is
replaced by the cluster and its run given to another; a run that has killed
``distributed.scheduler.allowed-failures`` workers (Dask's ``KilledWorker``) becomes an
error row. Any other failure of the cluster stops the sweep (the rows so far stay).
"""

from __future__ import annotations

import hashlib
import socket
from collections.abc import Iterable, Iterator

from vs_drake.sweeps.plan import SweepPoint
from vs_drake.sweeps.run_point import failed_run, run_point

__all__ = ["DaskCluster", "ClusterError", "CONNECT_TIMEOUT_S"]

CONNECT_TIMEOUT_S = 10.0


class ClusterError(RuntimeError):
    """The cluster cannot run the sweep: unreachable, or its workers lack vs_drake."""


class DaskCluster:
    """``with DaskCluster("tcp://host:8786") as cluster: for point, figures in cluster.run(...)``"""

    def __init__(self, address: str, *, connect_timeout_s: float | None = None):
        self.address = address
        self._connect_timeout_s = connect_timeout_s
        self._client = None
        self._futures: list = []
        self._versions: dict[str, str] = {}

    def describe(self) -> str:
        count = len(self._versions)
        return f"the Dask cluster at {self.address} ({count} worker{'s' if count != 1 else ''})"

    def __enter__(self) -> DaskCluster:
        from distributed import Client

        timeout = self._connect_timeout_s or CONNECT_TIMEOUT_S
        try:
            _reach(self.address, timeout)
        except (OSError, ValueError) as error:
            raise ClusterError(f"--scheduler {self.address}: cannot connect ({error})") from None
        try:
            self._client = Client(self.address, timeout=timeout, set_as_default=False)
        except Exception as error:  # e.g. tls:// without Dask's TLS configuration
            raise ClusterError(
                f"--scheduler {self.address}: cannot connect ({type(error).__name__}: {error})"
            ) from None
        try:
            self._versions = self._client.run(_worker_vs_drake_version)
        except Exception as error:
            self._client.close()
            raise ClusterError(
                f"--scheduler {self.address}: the workers cannot run vs_drake"
                f" ({type(error).__name__}: {error})"
            ) from None
        return self

    def __exit__(self, error_type, error, traceback) -> None:
        client, self._client = self._client, None
        if client is None:
            return
        if error_type is not None and self._futures:
            client.cancel(self._futures)
        self._futures = []
        client.close()

    def worker_versions(self) -> dict[str, str]:
        """vs_drake.__version__ on each worker (address -> version), as found on connecting."""
        return dict(self._versions)

    def run(self, points: Iterable[SweepPoint]) -> Iterator[tuple[SweepPoint, dict]]:
        """Yields (point, figures) as runs finish, in any order."""
        from distributed import KilledWorker, as_completed

        by_key = {_task_key(point): point for point in points}
        self._futures = self._client.map(
            run_point, [p.task_json for p in by_key.values()], key=list(by_key), pure=False
        )
        for future in as_completed(self._futures, loop=self._client.loop):
            point = by_key[future.key]
            if future.status == "finished":
                figures = future.result()
            else:  # run_point raises nothing: this is the cluster's doing
                error = future.exception() if future.status == "error" else None
                if not isinstance(error, KilledWorker):
                    raise ClusterError(
                        f"the cluster failed running {point.describe()}: {future.status}"
                        + (f", {type(error).__name__}: {error}" if error is not None else "")
                    )
                figures = failed_run(f"the run killed its Dask workers ({error})")
            future.release()
            yield point, figures
        self._futures = []


def _reach(address: str, timeout_s: float) -> None:
    """Opens and closes a TCP connection to a tcp:// scheduler, so that a wrong address
    fails here, before a Client is made (a half-made Client complains again at exit)."""
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import get_backend

    if not address.strip():
        raise ValueError("expected an address such as tcp://HOST:8786")
    scheme, location = parse_address(address)
    get_backend(scheme)  # ValueError for a scheme Dask does not know
    if scheme != "tcp":
        return
    host, port = parse_host_port(location)
    socket.create_connection((host, port), timeout=timeout_s).close()


def _task_key(point: SweepPoint) -> str:
    """A name for the task on the dashboard, unique to the run."""
    digest = hashlib.sha256("\n".join(point.key).encode()).hexdigest()[:16]
    return f"vs_drake-run-{digest}"


def _worker_vs_drake_version() -> str:
    import vs_drake

    return vs_drake.__version__
