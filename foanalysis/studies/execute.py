"""Running a study: chunks, the estimate checked before work starts, Dask, retries, resume.

* **Chunks** are hyper-rectangles of the study's index space (trailing dimensions whole first), so
  each is one zarr chunk and one batched kernel call of ``chunk_points`` points at most.
* **Estimate** (:func:`estimate`): time from the analysis' cost model over the workers, memory of
  one chunk per worker and of the results; a study above ``max_hours`` or the free memory is
  refused with the estimate before anything is computed or written.
* **Schedulers**: ``None``/``"auto"`` (the default) computes serially when the estimated work is
  below :data:`SERIAL_BREAK_EVEN_S` (a cluster's start-up would cost more than it saves) and
  starts a local cluster above; ``"local"`` starts a ``distributed.LocalCluster`` (one
  single-threaded worker process per core, no setup); ``"serial"`` computes in this process
  without Dask (the reference of the identity tests); any other string is the address of a
  running ``dask.distributed`` scheduler; or pass ``client=`` (a ``distributed.Client``).
* **Resume**: a folder that already holds the same study (same fingerprint) computes only the
  chunks not done (marked done *and* with every output's data there and readable: a chunk whose
  file was deleted or damaged is computed again); a different study there is refused; a folder
  whose creation was stopped half-way is created again, a lost or damaged ``study.json`` is
  rebuilt from the store's attributes.
* **Failures**: a chunk that raises is re-run up to ``retries`` times, then recorded in
  ``DIR/failed.json`` and in the returned :class:`RunResult` (never dropped silently); the other
  chunks go on.
"""
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from . import store
from .analyses import get_analysis
from .cluster import (SERIAL_BREAK_EVEN_S, WORKER_MALLOC_TRIM, choose_scheduler, close_quietly, connect,
                      local_cluster, worker_count)
from .spec import Study, load_study, memory_limit
from .store import StudyError

__all__ = ["StudyError", "RunResult", "plan_chunks", "estimate", "run_study", "compute_chunk", "local_cluster",
           "WORKER_MALLOC_TRIM", "SERIAL_BREAK_EVEN_S", "MAX_CHUNKS", "choose_scheduler"]


@dataclass
class RunResult:
    """What one ``run_study`` call did.

    Attributes
    ----------
    folder : str
        The study folder.
    points : int
        Points of the whole study.
    chunks : int
        Chunks of the whole study.
    chunk_shape : tuple of int
        Shape of a (full) chunk.
    computed : list of int
        Chunk ids computed by this call.
    skipped : int
        Chunks already done (resume).
    failed : dict
        ``{chunk id: error text}``.
    retried : int
        Chunk re-runs after a failure.
    estimate : dict
        The time and memory estimate checked before the start.
    seconds : float
        Wall time of this call.
    scheduler : str
        Where the chunks ran.
    """

    folder: str
    points: int
    chunks: int
    chunk_shape: tuple
    computed: list = field(default_factory=list)   # chunk ids computed by this call
    skipped: int = 0                                # chunks already done (resume)
    failed: dict = field(default_factory=dict)      # chunk id -> error text
    retried: int = 0
    estimate: dict = field(default_factory=dict)
    seconds: float = 0.0
    scheduler: str = ""

    @property
    def complete(self):
        return not self.failed and self.skipped + len(self.computed) == self.chunks


# ------------------------------------------------------------------ chunks
def plan_chunks(shape, target):
    """Chunk shape for ``shape`` with at most ``target`` points: trailing dims whole first.

    Parameters
    ----------
    shape : tuple of int
        The study's shape.
    target : int
        Points per chunk at most.
    """
    target = max(1, int(target))
    cs = [1] * len(shape)
    prod = 1
    for i in range(len(shape) - 1, -1, -1):
        if prod * shape[i] <= target:
            cs[i] = shape[i]
            prod *= shape[i]
        else:
            cs[i] = max(1, target // prod)
            break
    return tuple(cs)


def chunk_blocks(shape, cshape):
    """Index blocks (tuples of slices) of every chunk, in C order of the chunk grid."""
    grid = [math.ceil(n / c) for n, c in zip(shape, cshape)]
    blocks = []
    for idx in np.ndindex(*grid) if grid else [()]:
        blocks.append(tuple(slice(i * c, min((i + 1) * c, n)) for i, c, n in zip(idx, cshape, shape)))
    return blocks


def default_chunk_points(study, workers):
    an = get_analysis(study.analysis)
    per_point, per_chunk, bytes_pp = an.cost(study.options)
    # enough points to amortise the kernel's fixed cost, not more than 256 MB of working set,
    # and at least 4 chunks per worker when the study is big enough for it
    cap = max(1, int(256e6 // bytes_pp))
    spread = max(1, math.ceil(study.points / (4 * workers)))
    return max(1, min(an.chunk_points, cap, max(spread, min(an.chunk_points, 64))))


def estimate(study, workers, chunk_points):
    """Time (s) and memory (bytes) estimates of a study, from the analysis' cost model.

    Parameters
    ----------
    study : Study
        The study.
    workers : int
        Workers the time is divided over.
    chunk_points : int
        Points per chunk.
    """
    an = get_analysis(study.analysis)
    per_point, per_chunk, bytes_pp = an.cost(study.options)
    n_chunks = math.ceil(study.points / chunk_points)
    serial = study.points * per_point + n_chunks * per_chunk
    return {
        "points": study.points,
        "chunks": n_chunks,
        "workers": workers,
        "seconds": serial / max(1, min(workers, n_chunks)),
        "chunk_bytes": chunk_points * bytes_pp,
        "memory_bytes": min(workers, n_chunks) * chunk_points * bytes_pp,
        "result_bytes": 8 * (study.points * len(study.outputs) + study.samples * len(study.sample)),
    }


#: Chunks of one study at most: each is a file per output and a mark (a million chunks of a
#: four-output study is five million files) and one entry of the chunk plan in memory.
MAX_CHUNKS = 10**6


def _check_estimate(study, est):
    if est["chunks"] > MAX_CHUNKS:
        raise StudyError(f"the study has {est['chunks']:.3g} chunks of {math.ceil(est['points'] / est['chunks'])} "
                         f"point(s); at most {MAX_CHUNKS:.0e} are supported (a file per output each): raise "
                         "chunk_points")
    hours = est["seconds"] / 3600.0
    if hours > study.max_hours:
        raise StudyError(f"the study is estimated at {hours:.3g} h on {est['workers']} worker(s) "
                         f"({est['points']} points, {est['chunks']} chunks); max_hours is {study.max_hours:g}: "
                         "use fewer points, more workers or raise max_hours")
    need = max(est["memory_bytes"], est["result_bytes"])
    limit = memory_limit(study.max_memory_gb)
    if limit is not None and need > limit:
        raise StudyError(f"the study needs an estimated {need / 1e9:.3g} GB (chunks in flight "
                         f"{est['memory_bytes'] / 1e9:.3g} GB, results {est['result_bytes'] / 1e9:.3g} GB); "
                         f"{limit / 1e9:.3g} GB is available: use fewer points or smaller chunks (chunk_points)")


# ------------------------------------------------------------------ compute
def compute_chunk(analysis, options, columns, outputs):
    """One chunk: one call of the analysis' batched kernel; returns ``{output: ndarray}``.

    A module-level function so that dask workers import it by name.

    Parameters
    ----------
    analysis : str
        The analysis' name.
    options : dict
        Its options.
    columns : dict
        ``{parameter: ndarray (B,)}`` of the chunk's points.
    outputs : sequence of str
        The outputs kept.
    """
    import warnings

    an = get_analysis(analysis)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = an.compute(options, columns, list(outputs)) if an.takes_outputs else an.compute(options, columns)
    n = next(iter(columns.values())).size
    out = {}
    for o in outputs:
        v = np.asarray(res[o], dtype=float)
        if v.shape != (n,):
            raise ParameterError(f"analysis {analysis} returned shape {v.shape} for {o}, expected ({n},)")
        out[o] = v
    return out


class _Progress:
    """A progress bar on stderr (a line every 10 % when stderr is not a terminal)."""

    def __init__(self, total, done, enabled, stream=None):
        self.total, self.done, self.enabled = total, done, enabled
        self.stream = stream or sys.stderr
        self.t0 = time.monotonic()
        self.start_done = done
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.last_decile = -1
        self.show()

    def step(self, n=1):
        self.done += n
        self.show()

    def show(self):
        if not self.enabled or self.total == 0:
            return
        frac = self.done / self.total
        el = time.monotonic() - self.t0
        rate = (self.done - self.start_done) / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        bar = "#" * int(30 * frac) + "." * (30 - int(30 * frac))
        line = (f"study [{bar}] {self.done}/{self.total} chunks {100 * frac:5.1f}%  "
                f"{el:6.1f} s" + (f"  eta {eta:6.1f} s" if math.isfinite(eta) else ""))
        if self.tty:
            self.stream.write("\r" + line + ("\n" if self.done >= self.total else ""))
            self.stream.flush()
        else:
            dec = int(10 * frac)
            if dec != self.last_decile:
                self.last_decile = dec
                self.stream.write(line + "\n")
                self.stream.flush()

    def close(self):
        if self.enabled and self.tty and self.done < self.total:
            self.stream.write("\n")


def _check_run_args(scheduler, stop_after, workers, timeout):
    if stop_after is not None and (isinstance(stop_after, bool) or not isinstance(stop_after, (int, np.integer))
                                   and not (isinstance(stop_after, float) and stop_after.is_integer())
                                   or stop_after < 0):
        raise ParameterError(f"stop_after must be an integer in [0, inf), got {stop_after!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ParameterError(f"workers must be an integer in [1, inf), got {workers!r}")
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float, np.floating, np.integer)) \
            or not (math.isfinite(timeout) and timeout > 0):
        raise ParameterError(f"timeout must be a number of seconds in (0, inf), got {timeout!r}")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ParameterError(f"scheduler must be 'auto', 'local', 'serial' or a scheduler address, got {scheduler!r}")


def _existing(out, study):
    """The record of ``out`` for ``study`` (None for a new folder), after the checks that the
    folder holds this study; repairs what a killed run or a lost record left (said on stderr)."""
    state = store.folder_state(out)
    if state == "foreign":
        raise StudyError(f"{out} exists and is not a study folder; use an empty or new --out")
    if state == "new":
        return None
    if state == "study":
        try:
            existing = store.read_record(out)
        except StudyError as exc:
            # the store's attributes repeat the record: a damaged study.json is rebuilt from them
            existing = store.recover_record(out)
            if existing is None:
                raise StudyError(f"{str(exc).split(';')[0]}, and study.zarr cannot rebuild it; use another "
                                 "--out") from None
            if existing.get("fingerprint") == study.fingerprint():
                store.write_record(out, existing)
                sys.stderr.write(f"study: {str(exc).split(';')[0]}; rebuilt it from study.zarr\n")
    else:  # "partial": a creation stopped half-way, or a record deleted by hand
        existing = store.recover_record(out) if os.path.isdir(os.path.join(out, store.STORE_NAME)) else None
        if existing is None:  # a skeleton without its attributes holds no results yet
            sys.stderr.write(f"study: {out} was left half-created by a stopped run; creating it again\n")
            store.remove_partial(out)
            return None
        if existing.get("fingerprint") == study.fingerprint():
            store.write_record(out, existing)
            sys.stderr.write(f"study: {os.path.join(out, store.RECORD_NAME)} was missing; rebuilt it from "
                             "study.zarr\n")
    if existing.get("fingerprint") != study.fingerprint():
        raise StudyError(f"{out} holds a different study ({existing.get('description', {}).get('name', '')!r}, "
                         f"fingerprint {existing.get('fingerprint')}); use another --out")
    # the fingerprint hashes the description with sorted keys: the order of [grid] (the dims)
    # and of [sample] (which draw goes to which parameter) is checked against the record
    for key, mine in (("dims", list(study.dims)), ("shape", list(study.shape)),
                      ("sample_order", list(study.sample))):
        if key in existing and existing[key] != mine:
            raise StudyError(f"{out} holds this study with {key} {existing[key]}, not {mine} (the order of "
                             "[grid] or [sample] differs); use another --out or the stored order")
    return existing


def run_study(study, out, scheduler=None, client=None, progress=True, stop_after=None, workers=None,
              timeout=10.0, version=None):
    """Run (or resume) a study into the folder ``out``.

    Parameters
    ----------
    study : Study, dict or str
        A :class:`Study`, its description dict, or the path of a TOML file.
    out : str
        Study folder (:mod:`.store`); created, or resumed when it holds the same study.
    scheduler : None, "auto", "local", "serial" or str
        See the module docstring; ignored when ``client`` is given.  ``None`` is ``"auto"``:
        serial below :data:`SERIAL_BREAK_EVEN_S` of estimated work, a local cluster above.
    client : distributed.Client, optional
    progress : bool
        Progress bar on stderr.
    stop_after : int, optional
        Compute at most this many chunks in this call (the rest on a later call).
    workers : int, optional
        Workers assumed by the estimate and, for a local cluster this call starts, its worker
        processes (default: those of the scheduler; 1 for "serial"; the cores for a local cluster).
    timeout : float
        Seconds to wait for a remote scheduler, in (0, inf).
    version : str, optional
        Package version written into the record (default: ``foanalysis.__version__``).

    Returns
    -------
    RunResult

    Raises
    ------
    StudyError
        Unreachable scheduler, estimate above ``max_hours`` or the free memory, ``out`` holding a
        different study or something else, a damaged store.
    ParameterError, ParseError
        Bad description or argument.
    """
    t0 = time.monotonic()
    _check_run_args(scheduler, stop_after, workers, timeout)
    if isinstance(study, str):
        study = load_study(study)
    elif isinstance(study, dict):
        study = Study.from_dict(study)
    if version is None:
        from .. import __version__ as version
    scheduler = "auto" if scheduler is None else scheduler.strip()

    existing = _existing(out, study)
    owned = None
    label = "serial"
    if client is None and scheduler not in ("serial", "local", "auto"):
        # a remote scheduler is contacted first: the estimate needs its worker count; a local
        # cluster is started only after the estimate passed
        client, owned, label = connect(scheduler, timeout)
    elif client is not None:
        label = "distributed (client)"
    try:
        serial = client is None and scheduler == "serial"
        n_workers = workers or (worker_count(client) if client is not None
                                else (1 if serial else (os.cpu_count() or 1)))
        if existing is not None:
            cshape = tuple(existing["chunk_shape"])
            chunk_points = int(np.prod(cshape)) if cshape else 1
        else:
            chunk_points = study.chunk_points or default_chunk_points(study, n_workers)
            cshape = plan_chunks(study.shape, chunk_points)
            chunk_points = int(np.prod(cshape)) if cshape else 1
        todo_estimate = None
        if client is None and scheduler == "auto":
            # the chunks this call would compute decide (a resume has fewer left)
            todo_estimate = math.ceil(study.points / chunk_points)
        blocks = None
        if existing is not None:
            blocks = chunk_blocks(study.shape, cshape)
            done, problems, _ = store.check_chunks(out, study.outputs, existing, values=False)
            if problems:
                first = min(problems)
                sys.stderr.write(f"study: {len(problems)} chunk(s) marked done have missing or damaged data "
                                 f"(chunk {first}: {problems[first]}); computing them again\n")
                store.Writer(out).unmark(problems)
            todo_estimate = len(blocks) - int(done.sum())
        if todo_estimate is not None and client is None and scheduler == "auto":
            left = todo_estimate if stop_after is None else min(todo_estimate, int(stop_after))
            scheduler = choose_scheduler(study, left, chunk_points, workers)
            if scheduler == "serial":
                serial, n_workers = True, 1
        est = estimate(study, n_workers, chunk_points)
        _check_estimate(study, est)
        if blocks is None:
            blocks = chunk_blocks(study.shape, cshape)
        if existing is None:
            record = {"description": study.describe(), "fingerprint": study.fingerprint(),
                      "foanalysis_version": version, "seed": study.seed, "analysis": study.analysis,
                      "dims": list(study.dims), "shape": list(study.shape), "sample_order": list(study.sample)}
            store.create_store(out, study, cshape, len(blocks), record)
            done = np.zeros(len(blocks), bool)
        todo = [i for i in range(len(blocks)) if not done[i]]
        if stop_after is not None:
            todo = todo[:int(stop_after)]
        result = RunResult(out, study.points, len(blocks), cshape, skipped=int(done.sum()), estimate=est)
        if todo and client is None and not serial:
            client, owned, label = connect(scheduler, timeout, n_workers)
        result.scheduler = label
        bar = _Progress(len(blocks), int(done.sum()), progress)
        writer = store.Writer(out)
        failed_before = store.read_failed(out)
        if client is None:
            _run_serial(study, blocks, todo, writer, result, bar)
        else:
            _run_dask(client, study, blocks, todo, writer, result, bar, n_workers)
        bar.close()
        failed_before = {k: v for k, v in failed_before.items() if k not in result.computed}
        store.write_failed(out, {**failed_before, **result.failed})
        result.failed = {**failed_before, **result.failed}
    finally:
        if owned is not None:
            close_quietly(client, owned)
        elif client is not None and label.startswith("distributed (") and label != "distributed (client)":
            close_quietly(client, None)
    result.seconds = time.monotonic() - t0
    return result


def _error_text(exc):
    return f"{type(exc).__name__}: {' '.join(str(exc).split())[:300]}"


def _run_serial(study, blocks, todo, writer, result, bar):
    """Compute the chunks in this process, one after the other.

    A chunk's write (zarr encoding and file I/O, which release the GIL) runs on one background
    thread while the next chunk computes, as a Dask client writes while its workers compute; at
    most one write is in flight, and it is finished before this returns or re-raises.  An
    interrupted run keeps every chunk whose write had started; the chunk being computed when the
    interrupt came is not marked done and is computed again by the rerun.
    """
    from concurrent.futures import ThreadPoolExecutor

    an_opts = study.options
    in_flight = []  # [(cid, future)] of the one pending write

    def finish_write():
        while in_flight:
            cid, fut = in_flight.pop()
            fut.result()
            result.computed.append(cid)
            bar.step()

    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="foanalysis-study-write") as pool:
        try:
            for cid in todo:
                cols = study.columns(blocks[cid])
                for attempt in range(study.retries + 1):
                    try:
                        res = compute_chunk(study.analysis, an_opts, cols, study.outputs)
                    except Exception as exc:  # a failing chunk is retried, then reported
                        if attempt < study.retries:
                            result.retried += 1
                            sys.stderr.write(f"study: chunk {cid} failed ({_error_text(exc)}); "
                                             f"retry {attempt + 1}/{study.retries}\n")
                            continue
                        result.failed[cid] = _error_text(exc)
                        sys.stderr.write(f"study: chunk {cid} failed after {study.retries} retries: "
                                         f"{_error_text(exc)}\n")
                        break
                    finish_write()
                    in_flight.append((cid, pool.submit(writer.write, cid, blocks[cid], res, study.outputs)))
                    break
        except BaseException:
            # the first error (an interrupt, a failed write) is the one raised; a write that fails
            # on the way out is reported, not raised in its place
            try:
                finish_write()
            except Exception as exc:  # noqa: BLE001 - reported; the original error goes on
                sys.stderr.write(f"study: the last chunk's write failed too: {_error_text(exc)}\n")
            raise
        finish_write()


def _run_dask(client, study, blocks, todo, writer, result, bar, n_workers):
    from distributed import as_completed

    window = max(2, 2 * n_workers)
    pending = list(todo)[::-1]
    attempts = {}
    meta = {}
    ac = as_completed()
    token = os.urandom(4).hex()  # two runs of one study on one cluster never share a task key

    def submit(cid):
        cols = study.columns(blocks[cid])
        a = attempts.get(cid, 0)
        fut = client.submit(compute_chunk, study.analysis, study.options, cols, study.outputs,
                            key=f"foanalysis-study-{study.fingerprint()}-{token}-{cid}-{a}", pure=False, retries=0)
        meta[fut.key] = cid
        ac.add(fut)

    for _ in range(min(window, len(pending))):
        submit(pending.pop())
    for fut in ac:
        cid = meta.pop(fut.key)
        try:
            res = fut.result()  # raises the chunk's error, or CancelledError for a lost task
            exc = None
        except Exception as e:  # noqa: BLE001 - every failure of a chunk is retried, then reported
            exc = e
        if exc is not None:
            a = attempts.get(cid, 0)
            if a < study.retries:
                attempts[cid] = a + 1
                result.retried += 1
                sys.stderr.write(f"study: chunk {cid} failed ({_error_text(exc)}); retry {a + 1}/{study.retries}\n")
                submit(cid)
                continue
            result.failed[cid] = _error_text(exc)
            sys.stderr.write(f"study: chunk {cid} failed after {study.retries} retries: {_error_text(exc)}\n")
        else:
            writer.write(cid, blocks[cid], res, study.outputs)
            result.computed.append(cid)
            bar.step()
        fut.release()
        if pending:
            submit(pending.pop())
