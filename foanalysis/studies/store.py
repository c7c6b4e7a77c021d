"""Study results on disk: one xarray dataset in a zarr store, written chunk by chunk.

Layout of ``DIR``::

    DIR/study.zarr      the dataset: one float64 variable per output, dims = the study's dims,
                        zarr chunks = the study's chunks (so one finished chunk is one write that
                        touches no other chunk); coordinates = the grid values and ``sample``
                        (with the sampled values as coordinates along it); ``chunk_done`` (dim
                        ``chunk``, one zarr chunk per element) marks the chunks written; the
                        attributes record the description (JSON), its fingerprint, the package
                        version, the seed, the chunk shape.
    DIR/study.json      the same record, for a reader without zarr; written last, atomically, so a
                        folder without it is half-created (rebuilt by the next run)
    DIR/failed.json     chunks that failed after their retries, with the error (absent if none)

Why xarray + zarr: labelled N-D arrays with coordinates (``ds.sel(alpha=1.3)``) are what a user
slices, zarr's chunks map one-to-one onto the study's chunks (a resumable, append-as-you-go write
with no rewrite of finished data, unlike one HDF5/netCDF file that a crash can leave unreadable),
and ``xarray.open_zarr`` reads it lazily with dask.  Only the client writes (the workers return
arrays), so a remote cluster needs no shared file system.
"""
import json
import os
import shutil

import numpy as np

from ..errors import ParameterError
from .folder import (PARTIAL_SUFFIX, RECORD_NAME, STORE_NAME, StudyError, check_readable, damaged_error,
                     folder_state, read_record, recover_record, remove_partial, store_path, write_record)

__all__ = ["STORE_NAME", "RECORD_NAME", "StudyError", "create_store", "read_record", "folder_state",
           "recover_record", "write_record", "remove_partial", "check_readable", "write_chunk", "done_chunks",
           "check_chunks", "read_coords", "open_results", "write_failed", "read_failed"]

def _nan_fill_attr():
    # xarray's encoding of a float64 NaN _FillValue in a zarr v3 attribute: base64 of its bytes
    import base64

    return base64.b64encode(np.array(np.nan, dtype="<f8").tobytes()).decode()


def create_store(folder, study, cshape, n_chunks, record):
    """Write the skeleton (coordinates, empty chunked outputs, attributes); no output data.

    The layout is the one ``xarray.Dataset.to_zarr(..., compute=False)`` writes for the dataset
    (a test compares every node's metadata with xarray's own), written with zarr alone: a serial
    study then imports neither xarray nor dask.array, about half a second each of a small
    study's wall time.  The store is written under a temporary name and renamed into place,
    then the record is written (atomically) last: a folder with ``study.json`` is complete, and
    a creation killed half-way leaves a folder that :func:`folder_state` calls ``"partial"``
    (rebuilt by the next run).

    Parameters
    ----------
    folder : str
        The study folder (created).
    study : Study
        The study.
    cshape : tuple of int
        Chunk shape.
    n_chunks : int
        Number of chunks.
    record : dict
        The ``study.json`` record.
    """
    import zarr

    os.makedirs(folder, exist_ok=True)
    tmp = store_path(folder) + PARTIAL_SUFFIX
    if os.path.exists(tmp):
        shutil.rmtree(tmp)
    attrs = {"study_description": json.dumps(record["description"], sort_keys=True),
             **{k: v for k, v in record.items() if k != "description"}}
    attrs["chunk_shape"] = list(cshape)
    g = zarr.open_group(tmp, mode="w", zarr_format=3, attributes=attrs)
    nan = {"_FillValue": _nan_fill_attr()}

    def array(name, dims, shape, chunks, dtype, fill, attributes, values=None):
        a = g.create_array(name, shape=shape, chunks=chunks, dtype=dtype, fill_value=fill,
                           dimension_names=dims, attributes=attributes)
        if values is not None:
            a[...] = values

    for n, v in study.grid.items():
        v = np.asarray(v, dtype=float)
        array(n, (n,), v.shape, v.shape, "float64", np.nan, nan, v)
    sampled = {}
    if study.sample:
        array("sample", ("sample",), (study.samples,), (study.samples,), "int64", 0, {},
              np.arange(study.samples))
        sampled = study.sample_values()
        for n, v in sampled.items():
            array(n, ("sample",), v.shape, v.shape, "float64", np.nan, nan, np.asarray(v, dtype=float))
    out_attrs = {**nan, **({"coordinates": " ".join(sorted(sampled))} if sampled else {})}
    for o in study.outputs:
        array(o, study.dims, study.shape, cshape, "float64", np.nan, out_attrs)
    array("chunk_done", ("chunk",), (n_chunks,), (1,), "int8", 0, {})
    if os.path.exists(store_path(folder)):
        shutil.rmtree(store_path(folder))
    os.replace(tmp, store_path(folder))
    write_record(folder, {**record, "chunk_shape": list(cshape), "n_chunks": n_chunks})


def _create_store_xarray(folder, study, cshape, n_chunks, record):
    """The skeleton as xarray writes it (the oracle of :func:`create_store`'s layout; tests only)."""
    import dask.array as da
    import xarray as xr

    coords = {n: (n, np.asarray(v, dtype=float)) for n, v in study.grid.items()}
    if study.sample:
        coords["sample"] = ("sample", np.arange(study.samples))
        for n, v in study.sample_values().items():
            coords[n] = ("sample", v)
    data = {o: (study.dims, da.full(study.shape, np.nan, chunks=cshape or (), dtype=float)) for o in study.outputs}
    data["chunk_done"] = (("chunk",), da.zeros(n_chunks, dtype=np.int8, chunks=1))
    attrs = {"study_description": json.dumps(record["description"], sort_keys=True),
             **{k: v for k, v in record.items() if k != "description"}}
    attrs["chunk_shape"] = list(cshape)
    enc = {o: {"chunks": cshape or None} for o in study.outputs}
    enc["chunk_done"] = {"chunks": (1,)}
    xr.Dataset(data, coords=coords, attrs=attrs).to_zarr(store_path(folder), mode="w", compute=False, encoding=enc,
                                                         consolidated=False)


def _open(folder, mode="r"):
    import zarr

    try:
        return zarr.open_group(store_path(folder), mode=mode)
    except Exception as exc:  # noqa: BLE001 - one line naming the file instead of zarr's traceback
        raise damaged_error(store_path(folder), f"{type(exc).__name__}: {' '.join(str(exc).split())[:120]}") from None


def _array(group, folder, name):
    try:
        return group[name]
    except Exception as exc:  # noqa: BLE001
        raise damaged_error(os.path.join(store_path(folder), name, "zarr.json"),
                       f"{type(exc).__name__}: {' '.join(str(exc).split())[:120]}") from None


class Writer:
    """Writes finished chunks into an existing store (zarr directly: no metadata rewrite).

    Every chunk file is written whole, even when all its values are NaN (zarr would otherwise
    skip it, or delete the previous one, and a missing file could not be told from lost data),
    each through zarr's own temporary-file-and-rename; the chunk's mark in ``chunk_done`` is
    written only after all its outputs, so a chunk marked done always has its data on disk.
    """

    def __init__(self, folder):
        self.group = _open(folder, "r+")
        self.arrays = {}

    def _get(self, name):
        a = self.arrays.get(name)
        if a is None:
            a = self.arrays[name] = self.group[name].with_config({"write_empty_chunks": True})
        return a

    def write(self, cid, block, results, outputs):
        shape = tuple(s.stop - s.start for s in block)
        for o in outputs:
            self._get(o)[block] = np.asarray(results[o], dtype=float).reshape(shape)
        # marked only after the data: an interrupted write is recomputed, never half-trusted
        self._get("chunk_done")[cid] = 1

    def unmark(self, cids):
        """Clear the done marks of ``cids`` (their data are missing or damaged).

        Parameters
        ----------
        cids : iterable of int
            Chunk ids.
        """
        for cid in cids:
            self._get("chunk_done")[int(cid)] = 0


def write_chunk(folder, cid, block, results, outputs):
    """Write one chunk's outputs, then mark it done (:class:`Writer`).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    cid : int
        Chunk id.
    block : tuple of slice
        Its index block.
    results : dict
        ``{output: values}`` of the chunk.
    outputs : sequence of str
        The outputs written.
    """
    Writer(folder).write(cid, block, results, outputs)


def done_chunks(folder):
    """Boolean array: which chunks are marked written (the marks alone; :func:`check_chunks`
    checks them against the data).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    """
    g = _open(folder)
    try:
        return np.asarray(_array(g, folder, "chunk_done")[:]) == 1
    except StudyError:
        raise
    except Exception as exc:  # noqa: BLE001
        raise damaged_error(os.path.join(store_path(folder), "chunk_done"),
                       f"{type(exc).__name__}: {' '.join(str(exc).split())[:120]}") from None


def _chunk_files(folder, name):
    """Relative keys of the chunk files present for array ``name`` (one directory walk)."""
    root = os.path.join(store_path(folder), name)
    keys = set()
    for d, _, files in os.walk(root):
        rel = os.path.relpath(d, root)
        for f in files:
            if f != "zarr.json" and not f.endswith(PARTIAL_SUFFIX) and not f.startswith("."):
                keys.add(f if rel == "." else f"{rel}/{f}".replace(os.sep, "/"))
    return keys


def check_chunks(folder, outputs, record=None, values=True):
    """The done marks checked against the data.

    A chunk marked done counts only when every output's chunk file is there and decodes; the
    others are returned as problems (a deleted file would otherwise read as NaN, a truncated one
    raise in the middle of a read).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    outputs : sequence of str
        The outputs checked.
    record : dict, optional
        The folder's record (default: read it).
    values : bool
        Return the outputs' values too (NaN in the chunks that are not done); without, every
        output is still decoded, one at a time.

    Returns
    -------
    done : ndarray of bool
        The chunks marked done whose data are all there.
    problems : dict
        ``{chunk id: what is wrong}`` of the chunks marked done whose data are not.
    arrays : dict
        ``{output: ndarray}`` (empty without ``values``).
    """
    from .execute import chunk_blocks

    rec = record or read_record(folder)
    shape, cshape = tuple(rec["shape"]), tuple(rec["chunk_shape"])
    marked = done_chunks(folder)
    blocks = chunk_blocks(shape, cshape)
    grid = tuple(-(-n // c) for n, c in zip(shape, cshape))
    g = _open(folder)
    problems, arrays = {}, {}
    for o in outputs:
        arr = _array(g, folder, o)
        present = _chunk_files(folder, o)
        for cid in np.flatnonzero(marked):
            key = arr.metadata.encode_chunk_key(np.unravel_index(cid, grid) if grid else ())
            if key not in present:
                problems.setdefault(int(cid), f"{os.path.join(STORE_NAME, o, key)} is missing")
        try:  # one read of the whole array; chunk by chunk only to find a damaged one
            out = np.asarray(arr[...], dtype=float)
        except Exception:  # noqa: BLE001 - zarr/numcodecs raise several kinds on a damaged chunk
            out = np.full(shape, np.nan)
            for cid in np.flatnonzero(marked):
                try:
                    out[blocks[cid]] = arr[blocks[cid]]
                except Exception as exc:  # noqa: BLE001
                    key = arr.metadata.encode_chunk_key(np.unravel_index(cid, grid) if grid else ())
                    problems.setdefault(int(cid), f"{os.path.join(STORE_NAME, o, key)} is damaged "
                                        f"({type(exc).__name__}: {' '.join(str(exc).split())[:80]})")
        if values:  # else one output in memory at a time: the check only decodes
            arrays[o] = out
        del out
    done = marked.copy()
    done[list(problems)] = False
    for cid in problems:  # what a missing file reads as (NaN) is not a result either
        for o in arrays:
            arrays[o][blocks[cid]] = np.nan
    return done, problems, arrays


def read_coords(folder, names):
    """``{name: float ndarray}``: coordinate arrays of the store, read with zarr (no xarray).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    names : sequence of str
        Grid parameters and sampled parameters.
    """
    g = _open(folder)
    out = {}
    for n in names:
        try:
            out[n] = np.asarray(_array(g, folder, n)[...], dtype=float)
        except StudyError:
            raise
        except Exception as exc:  # noqa: BLE001
            raise damaged_error(os.path.join(store_path(folder), n), f"{type(exc).__name__}: "
                           f"{' '.join(str(exc).split())[:120]}") from None
    return out


def open_results(folder):
    """The study's dataset (lazy, dask-backed), with coordinates and attributes.

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.

    Raises
    ------
    ParameterError
        ``folder`` holds no study.
    StudyError
        ``folder`` is a half-created or damaged study folder.
    """
    import xarray as xr

    if check_readable(folder) is None:
        raise ParameterError(f"--out/DIR must be a folder written by 'foanalysis study run', got {folder!r} "
                             f"(no {STORE_NAME} and {RECORD_NAME} there)")
    try:
        return xr.open_zarr(store_path(folder), consolidated=False)
    except Exception as exc:  # noqa: BLE001 - one line naming the store instead of a traceback
        raise damaged_error(store_path(folder), f"{type(exc).__name__}: {' '.join(str(exc).split())[:120]}") from None


def write_failed(folder, failed):
    """Record the failed chunks in ``failed.json`` (removed when none failed).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    failed : dict
        ``{chunk id: error text}``.
    """
    p = os.path.join(folder, "failed.json")
    if failed:
        with open(p, "w") as f:
            json.dump({str(k): v for k, v in sorted(failed.items())}, f, indent=1)
    elif os.path.exists(p):
        os.remove(p)


def read_failed(folder):
    """``{chunk id: error text}`` of the chunks that failed (empty when none).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    """
    p = os.path.join(folder, "failed.json")
    if not os.path.exists(p):
        return {}
    try:
        with open(p, encoding="utf-8") as f:
            return {int(k): v for k, v in json.load(f).items()}
    except (ValueError, UnicodeDecodeError, AttributeError) as exc:
        raise damaged_error(p, f"not a record of failed chunks: {' '.join(str(exc).split())[:120]}") from None
