"""Built sections of the full report, cached between runs, so that a rerun of unchanged code takes seconds.

A section's markdown, numbers and claims are a deterministic function of the code (the report is
reproduced byte for byte) and of the libraries it runs on.  The cache key is a hash of every file of
the installed ``foanalysis`` package, of the versions of Python and of the numerical libraries, of
the section's name and of :data:`foanalysis.report.study_cache.CACHE_VERSION`: any change of the code
builds the section again.  An entry is ``<cache>/sections/<name>-<key>/`` holding the pickled
:class:`~foanalysis.report.section.Section` and the figure files the section wrote.

Only the full report uses it (``--quick`` and the tests build every section); the cache folder is the
report's study cache (:func:`foanalysis.report.study_cache.cache_dir`, ``--cache DIR``).
"""
import hashlib
import os
import pickle
import shutil
import sys

__all__ = ["code_key", "cached_section"]

_LIBS = ("numpy", "scipy", "sympy", "mpmath", "control", "matplotlib", "mujoco", "xarray", "zarr", "dask")
_KEY = {}


def code_key():
    """Hash of the package's files and of the versions of Python and the numerical libraries (hex, 16)."""
    if "key" in _KEY:
        return _KEY["key"]
    from importlib import metadata

    from .study_cache import CACHE_VERSION

    h = hashlib.sha256(f"{sys.version}|{CACHE_VERSION}".encode())
    for lib in _LIBS:
        try:
            h.update(f"{lib}={metadata.version(lib)}".encode())
        except metadata.PackageNotFoundError:
            h.update(f"{lib}=none".encode())
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for base, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for f in sorted(files):
            if f.endswith((".pyc", ".pyo")):
                continue
            path = os.path.join(base, f)
            h.update(os.path.relpath(path, root).encode())
            with open(path, "rb") as fh:
                h.update(hashlib.sha256(fh.read()).digest())
    _KEY["key"] = h.hexdigest()[:16]
    return _KEY["key"]


class _Recording:
    """A ReportContext that remembers the figure files it wrote."""

    def __init__(self, ctx):
        self._ctx, self.written = ctx, []

    def __getattr__(self, name):
        return getattr(self._ctx, name)

    def figure(self, fig, name, svg=False):
        rel = self._ctx.figure(fig, name, svg=svg)
        self.written += [f for f in (rel, rel[:-4] + ".svg") if os.path.isfile(os.path.join(self._ctx.folder, f))]
        return rel


def cached_section(name, ctx, build):
    """``build(ctx)``, or the cached result of the same code: the section as it was built, its figure
    files copied into ``ctx.folder``; a fresh build is stored for the next run.

    Parameters
    ----------
    name, build : str, callable
        The section's module name and its ``build(ctx)``.
    ctx : ReportContext
        The full report's context (``ctx.quick`` False).

    Returns
    -------
    Section
    """
    from .study_cache import cache_dir

    entry = os.path.join(cache_dir(), "sections", f"{name}-{code_key()}")
    done = os.path.join(entry, "section.pickle")
    if os.path.isfile(done):
        with open(done, "rb") as fh:
            section, files = pickle.load(fh)
        for rel in files:
            os.makedirs(os.path.dirname(os.path.join(ctx.folder, rel)), exist_ok=True)
            shutil.copyfile(os.path.join(entry, rel), os.path.join(ctx.folder, rel))
        ctx.progress("  read from the section cache (the same code built it before)")
        return section
    rec = _Recording(ctx)
    section = build(rec)
    tmp = f"{entry}.{os.getpid()}.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    for rel in rec.written:
        os.makedirs(os.path.dirname(os.path.join(tmp, rel)), exist_ok=True)
        shutil.copyfile(os.path.join(ctx.folder, rel), os.path.join(tmp, rel))
    os.makedirs(tmp, exist_ok=True)
    with open(os.path.join(tmp, "section.pickle"), "wb") as fh:
        pickle.dump((section, rec.written), fh)
    shutil.rmtree(entry, ignore_errors=True)
    os.makedirs(os.path.dirname(entry), exist_ok=True)
    os.replace(tmp, entry)
    return section
