"""Where a study's chunks run: the local Dask cluster a study starts (its workers' environment
and signals), a remote scheduler, and the default's choice between serial and a local cluster
(:data:`SERIAL_BREAK_EVEN_S`).  :func:`~foanalysis.studies.execute.run_study` uses these.
"""
import contextlib
import os

from .analyses import get_analysis
from .store import StudyError

__all__ = ["WORKER_MALLOC_TRIM", "SERIAL_BREAK_EVEN_S", "local_cluster", "connect", "close_quietly", "worker_count",
           "choose_scheduler"]


#: Environment of the worker processes of :func:`local_cluster`: Dask's default, less
#: ``MALLOC_TRIM_THRESHOLD_``.  Dask sets it to 65536 so that a long-lived worker returns freed
#: memory to the OS; setting it at all also switches off glibc's adaptive mmap threshold, so
#: every array above 128 kB is a fresh mmap whose pages fault in again.  Measured here
#: (``benchmarks/bench_studies.py``, worker rows; contact chunks of 256 runs of 4 s): 23 400
#: minor page faults per chunk in a worker with it, 7 200 without (9 100 in a fresh plain process,
#: a handful once it is warm).
#: The time this costs (a few % of a 0.7 s chunk) is below what this shared VM resolves: paired
#: per-chunk ratios ranged 0.87-1.0 with it and 0.90-1.03 without over five runs.
WORKER_MALLOC_TRIM = None


#: Estimated serial seconds below which the default scheduler (``"auto"``) computes in this
#: process instead of starting a local cluster: the cluster's start-up ``S`` (worker processes,
#: the analysis' imports in each, the close) costs more than the second core saves.  With 2
#: workers the cluster wins when ``t_serial / 2 + S < t_serial``, i.e. ``t_serial > 2 S``.
#: ``benchmarks/bench_studies.py`` (break-even rows, 2 shared cores) measured ``S`` = 1.6-2.3 s
#: at a load average near 2 and 4.5-6.0 s at 7-8, so ``2 S`` = 3-12 s; 8 s bounds the loss of
#: the wrong choice at about 2 s either way (``T/2 - S_min`` idle, ``S_max - T/2`` loaded).  At
#: the margins analysis' 30 ms per point that is ~270 points; the 96-point margins study of
#: issue 28 (3 s of compute) runs serially.
SERIAL_BREAK_EVEN_S = 8.0


@contextlib.contextmanager
def _sigint_deferred():
    """A Ctrl-C while Dask closes is held, then raised (a close cut half-way prints tracebacks)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    hit = []
    previous = signal.signal(signal.SIGINT, lambda *a: hit.append(1))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if hit:
        raise KeyboardInterrupt


@contextlib.contextmanager
def _sigint_ignored_by_children():
    """Worker processes spawned meanwhile start with SIGINT ignored.

    A Ctrl-C in a terminal goes to the whole process group: worker processes that take it die
    with a KeyboardInterrupt traceback each, while this process closes them anyway.  An ignored
    signal is the one disposition a child keeps through ``exec`` (Python then installs no
    KeyboardInterrupt handler), and dispositions are per process, so the Dask threads that spawn
    the workers see it (a blocked mask does not reach them: Dask's IO-loop threads run with an
    empty one).  The price: a Ctrl-C during the start (about a second) is ignored too.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def local_cluster(n_workers=None):
    """The ``distributed.LocalCluster`` a study starts: one single-threaded worker process per
    core (``n_workers``), its dashboard (if bokeh is installed) on a free port, worker processes
    without ``MALLOC_TRIM_THRESHOLD_`` (see :data:`WORKER_MALLOC_TRIM`) and deaf to SIGINT (a
    Ctrl-C stops this process, which closes them: one line, no worker traceback).

    Parameters
    ----------
    n_workers : int, optional
        Worker processes (default: the cores of this machine).

    Returns
    -------
    distributed.LocalCluster
        Started; the caller closes it.

    Raises
    ------
    StudyError
        The cluster could not start (e.g. a script without an ``if __name__ == "__main__":`` guard).
    """
    try:
        import dask
        from distributed import LocalCluster
    except ImportError as exc:  # pragma: no cover - a dependency
        raise StudyError(f"dask.distributed is not installed ({exc}); use scheduler='serial'") from None
    import logging

    n = n_workers or os.cpu_count() or 1
    key = "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_"
    # A nanny writes its pre-spawn environment into *this* process' os.environ before it spawns
    # (distributed/nanny.py), so after any default Dask cluster the variable would be inherited
    # from here; it is taken out while our workers spawn and put back afterwards.
    inherited = os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    try:
        # the nanny reads its pre-spawn environment when it is created; a worker it restarts later
        # spawns from this process' os.environ as it is then (with the variable, if it was here)
        with dask.config.set({key: WORKER_MALLOC_TRIM}), _sigint_ignored_by_children():
            return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                silence_logs=logging.ERROR)
    except Exception as exc:  # noqa: BLE001 - one line instead of the nanny's traceback
        raise StudyError(f"could not start a local Dask cluster ({type(exc).__name__}: {exc}); worker processes "
                         "re-import the main script, so call run_study under `if __name__ == \"__main__\":`, "
                         "or use scheduler='serial'") from None
    finally:
        if inherited is not None:
            os.environ["MALLOC_TRIM_THRESHOLD_"] = inherited


def connect(scheduler, timeout, n_workers=None):
    """A (client, owned cluster or None, label) for a scheduler argument.

    Parameters
    ----------
    scheduler : str
        ``"local"`` (a :func:`local_cluster` of ``n_workers``) or a scheduler address.
    timeout : float
        Seconds to wait for a remote scheduler.
    n_workers : int, optional
        Worker processes of a local cluster (default: the cores).

    Raises
    ------
    StudyError
        Dask missing, the cluster not starting, the scheduler unreachable.
    """
    try:
        from distributed import Client
    except ImportError as exc:  # pragma: no cover - a dependency
        raise StudyError(f"dask.distributed is not installed ({exc}); use scheduler='serial'") from None

    if scheduler == "local":
        n = n_workers or os.cpu_count() or 1
        cluster = local_cluster(n)
        with _sigint_deferred():
            client = Client(cluster)
        return client, cluster, f"local ({n} worker processes)"
    try:
        client = Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise StudyError(f"scheduler {scheduler!r} is unreachable: {msg}") from None
    return client, None, f"distributed ({scheduler})"


def close_quietly(client, owned):
    """Close a client (and the cluster this call started) without letting a Ctrl-C cut it.

    Parameters
    ----------
    client : distributed.Client
        The client.
    owned : distributed.LocalCluster or None
        The cluster started for this run (its workers' logs are silenced first).
    """
    import logging

    with _sigint_deferred():
        # a worker closed with a task in flight logs its cancellation; nothing to tell the user
        quiet = [logging.getLogger(n) for n in ("distributed", "tornado", "asyncio")]
        levels = [q.level for q in quiet]
        for q in quiet:
            q.setLevel(logging.CRITICAL)
        try:
            if owned is not None:
                # workers of our own cluster log their heartbeats failing while the scheduler
                # goes first: nothing the user can act on
                with contextlib.suppress(Exception):
                    client.run(_silence_logs)
            client.close()
            if owned is not None:
                owned.close()
        finally:
            for q, lv in zip(quiet, levels):
                q.setLevel(lv)


def _silence_logs():
    import logging

    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


def worker_count(client):
    """Threads of the scheduler's workers (1 when it cannot say).

    Parameters
    ----------
    client : distributed.Client
        A connected client.
    """
    try:
        return max(1, sum(client.nthreads().values()))
    except Exception:  # pragma: no cover
        return 1


def choose_scheduler(study, chunks, chunk_points, workers=None):
    """``"serial"`` or ``"local"`` for the default scheduler (``"auto"``).

    Serial when the estimated serial time of the chunks to compute is under
    :data:`SERIAL_BREAK_EVEN_S`, when this machine has one core, or when ``workers`` is 1; a
    local cluster otherwise (``workers`` above 1 asks for one).

    Parameters
    ----------
    study : Study
        The study.
    chunks : int
        Chunks to compute.
    chunk_points : int
        Points per chunk.
    workers : int, optional
        Worker processes asked for.
    """
    if workers is not None:
        return "serial" if workers == 1 else "local"
    if (os.cpu_count() or 1) < 2:
        return "serial"
    per_point, per_chunk, _ = get_analysis(study.analysis).cost(study.options)
    serial_s = min(study.points, chunks * chunk_points) * per_point + chunks * per_chunk
    return "serial" if serial_s < SERIAL_BREAK_EVEN_S else "local"
