"""Studies of the report, cached between runs: a rerun resumes (or just reads) the stored results.

The cache folder is ``$FOANALYSIS_REPORT_CACHE`` (``foanalysis report --cache DIR`` sets it), else
``~/.cache/foanalysis/report-studies``.  Each study lives in ``<name>-<fingerprint>-v<CACHE_VERSION>``:
the study engine's fingerprint covers the description (analysis, options, grid), and
:data:`CACHE_VERSION` is bumped whenever a model behind an analysis changes its numbers.  A study is
computed under an exclusive lock (``<folder>.lock``), so report sections running in parallel that
need the same study compute it once.
"""
import os

__all__ = ["CACHE_VERSION", "NotCached", "cache_dir", "cached_study", "is_cached", "study_records"]

CACHE_VERSION = 1


class NotCached(LookupError):
    """A study asked for with ``run=False`` is not (completely) in the cache."""


def cache_dir():
    """The report's study cache folder (created)."""
    d = os.environ.get("FOANALYSIS_REPORT_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "foanalysis",
                                                                   "report-studies")
    os.makedirs(d, exist_ok=True)
    return d


def _folder(desc):
    import importlib

    from ..studies import Study

    importlib.import_module("foanalysis.paper.studies")  # registers the paper's analyses
    study = Study.from_dict(desc)
    return study, os.path.join(cache_dir(), f"{desc.get('name', 'study')}-{study.fingerprint()}-v{CACHE_VERSION}")


def is_cached(desc):
    """True when the study ``desc`` is complete in the cache (its results can be read without computing).

    Parameters
    ----------
    desc : dict
        A study description (:class:`foanalysis.studies.Study`).
    """
    return os.path.isfile(_folder(desc)[1] + ".json")


def cached_study(desc, run=True):
    """Run (or resume, or only read) the study ``desc`` in the cache; return its results dataset.

    Parameters
    ----------
    desc : dict
        A study description (:class:`foanalysis.studies.Study`).
    run : bool
        Compute what is missing (default); with False only a complete cached study is read.

    Returns
    -------
    xarray.Dataset
        :func:`foanalysis.studies.open_results` of the completed study, loaded into memory, the
        store's bookkeeping dimensions dropped.

    Raises
    ------
    NotCached
        ``run`` is False and the study is not complete in the cache.
    """
    import json

    import xarray as xr

    study, folder = _folder(desc)
    # the completed study's results as plain JSON beside its store: reading 48 outputs back through zarr and
    # dask takes seconds a study, this takes milliseconds (written only once the store is complete)
    flat = folder + ".json"
    if os.path.isfile(flat):
        with open(flat) as fh:
            return xr.Dataset.from_dict(json.load(fh))
    if run:  # two sections of one report may ask for the same study at once: the second waits, then reads
        import fcntl

        with open(folder + ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                return _read_or_run(study, folder, flat, run)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)
    return _read_or_run(study, folder, flat, run)


def _read_or_run(study, folder, flat, run):
    import json

    import xarray as xr

    from ..studies import open_results, run_study, summarize

    if os.path.isfile(flat):  # completed by another process while this one waited
        with open(flat) as fh:
            return xr.Dataset.from_dict(json.load(fh))
    if not run:
        try:
            s = summarize(folder)
        except Exception as exc:  # not there, or not readable: either way not cached
            raise NotCached(folder) from exc
        if s["completed"] != s["points"]:
            raise NotCached(folder)
    else:
        run_study(study, folder, scheduler="serial", progress=False)
    ds = open_results(folder).load()
    grid = set(ds.attrs.get("dims") or [])
    ds = ds.drop_dims([d for d in ds.dims if d not in grid])  # the store's bookkeeping (chunk flags)
    tmp = f"{flat}.{os.getpid()}.tmp"
    with open(tmp, "w") as fh:
        json.dump(ds.to_dict(data="list"), fh)
    os.replace(tmp, flat)
    return ds


def study_records(ds):
    """Every point of a grid study as a dict (coordinates and outputs), once each (the store's
    bookkeeping dimensions, e.g. ``chunk``, dropped).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`cached_study`).
    """
    grid = set(ds.attrs.get("dims") or [])
    ds = ds.drop_dims([d for d in ds.dims if d not in grid])
    return ds.to_dataframe().reset_index().to_dict("records")
