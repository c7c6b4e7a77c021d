"""Study results on disk: one xarray dataset in a zarr store, written chunk by chunk.

Layout of ``DIR``::

    DIR/study.zarr      the dataset: one float64 variable per output, dims = the study's dims,
                        zarr chunks = the study's chunks (so one finished chunk is one write that
                        touches no other chunk); coordinates = the grid values and ``sample``
                        (with the sampled values as coordinates along it); ``chunk_done`` (dim
                        ``chunk``, one zarr chunk per element) marks the chunks written; the
                        attributes record the description (JSON), its fingerprint, the package
                        version, the seed, the chunk shape.
    DIR/study.json      the same record, for a reader without zarr
    DIR/failed.json     chunks that failed after their retries, with the error (absent if none)

Why xarray + zarr: labelled N-D arrays with coordinates (``ds.sel(alpha=1.3)``) are what a user
slices, zarr's chunks map one-to-one onto the study's chunks (a resumable, append-as-you-go write
with no rewrite of finished data, unlike one HDF5/netCDF file that a crash can leave unreadable),
and ``xarray.open_zarr`` reads it lazily with dask.  Only the client writes (the workers return
arrays), so a remote cluster needs no shared file system.
"""
import json
import os

import numpy as np

from ..errors import ParameterError

__all__ = ["STORE_NAME", "create_store", "read_record", "write_chunk", "done_chunks", "open_results",
           "write_failed", "read_failed"]

STORE_NAME = "study.zarr"


def _path(folder):
    return os.path.join(folder, STORE_NAME)


def read_record(folder):
    """The record of an existing study folder (dict) or None when there is none.

    Parameters
    ----------
    folder : str
        A folder that may hold a study.
    """
    p = os.path.join(folder, "study.json")
    if not os.path.exists(p) or not os.path.exists(_path(folder)):
        return None
    with open(p) as f:
        return json.load(f)


def create_store(folder, study, cshape, n_chunks, record):
    """Write the skeleton (coordinates, empty chunked outputs, attributes); no output data.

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
    import dask.array as da
    import xarray as xr

    os.makedirs(folder, exist_ok=True)
    coords = {n: (n, np.asarray(v, dtype=float)) for n, v in study.grid.items()}
    if study.sample:
        coords["sample"] = ("sample", np.arange(study.samples))
        for n, v in study.sample_values().items():
            coords[n] = ("sample", v)
    shape = study.shape
    data = {o: (study.dims, da.full(shape, np.nan, chunks=cshape or (), dtype=float)) for o in study.outputs}
    data["chunk_done"] = (("chunk",), da.zeros(n_chunks, dtype=np.int8, chunks=1))
    attrs = {"study_description": json.dumps(record["description"], sort_keys=True),
             **{k: v for k, v in record.items() if k != "description"}}
    attrs["chunk_shape"] = list(cshape)
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    enc = {o: {"chunks": cshape or None} for o in study.outputs}
    enc["chunk_done"] = {"chunks": (1,)}
    ds.to_zarr(_path(folder), mode="w", compute=False, encoding=enc, consolidated=False)
    with open(os.path.join(folder, "study.json"), "w") as f:
        json.dump({**record, "chunk_shape": list(cshape), "n_chunks": n_chunks}, f, indent=1, sort_keys=True)


class Writer:
    """Writes finished chunks into an existing store (zarr directly: no metadata rewrite)."""

    def __init__(self, folder):
        import zarr

        self.group = zarr.open_group(_path(folder), mode="r+")

    def write(self, cid, block, results, outputs):
        for o in outputs:
            shape = tuple(s.stop - s.start for s in block)
            self.group[o][block] = np.asarray(results[o], dtype=float).reshape(shape)
        # marked only after the data: an interrupted write is recomputed, never half-trusted
        self.group["chunk_done"][cid] = 1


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
    """Boolean array: which chunks are written.

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    """
    import zarr

    return np.asarray(zarr.open_group(_path(folder), mode="r")["chunk_done"][:]) == 1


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
    """
    import xarray as xr

    if read_record(folder) is None:
        raise ParameterError(f"--out/DIR must be a folder written by 'foanalysis study run', got {folder!r} "
                             f"(no {STORE_NAME} and study.json there)")
    return xr.open_zarr(_path(folder), consolidated=False)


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
    with open(p) as f:
        return {int(k): v for k, v in json.load(f).items()}
