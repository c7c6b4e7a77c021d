"""A study description: a TOML file (or the same dict in Python), validated once, here.

Format (every key but ``analysis`` is optional)::

    name = "fo-aic-robustness"          # free text
    analysis = "contact"                # stability | contact | margins | system | quadruped
    outputs = ["overshoot_N", "stable"] # default: the analysis' default outputs
    seed = 2026                         # seed of the sampled parameters (default 0)
    samples = 32                        # Monte-Carlo sample count (needs [sample])
    chunk_points = 256                  # points per chunk (default: chosen from the cost model)
    retries = 2                         # re-runs of a failing chunk before it is reported
    max_hours = 2.0                     # refuse when the time estimate exceeds it (default 24)
    max_memory_gb = 4.0                 # refuse above it (default: what the machine has free)

    [fixed]                             # parameters and options held constant
    controller = "fo-aic"
    t_end = 4.0

    [grid]                              # swept parameters, one dimension each, in this order
    alpha = { linspace = [1.1, 1.9, 5] }     # start, stop, count (numpy.linspace)
    k_e = { logspace = [2e3, 5e4, 4] }       # start, stop, count, log-spaced *values* (geomspace)
    sigma = [0.01, 0.05, 0.1]                # a list (or { values = [...] })

    [sample]                            # sampled parameters, one "sample" dimension together
    m = { dist = "uniform", low = 0.64, high = 0.96 }
    F_c = { dist = "normal", mean = 3.0, std = 0.3, low = 0.0 }   # low/high truncate
    c_v = { dist = "loguniform", low = 0.5, high = 2.0 }

The dataset's dimensions are the grid parameters in file order, then ``sample`` when there are
sampled parameters: every grid point meets the same sample (design x uncertainty).  The sample is
drawn once from ``numpy.random.default_rng(seed)`` in the order of ``[sample]``, so it does not
depend on the chunking or the scheduler.
"""
import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, ParseError, check_int, check_pair, check_real
from .analyses import get_analysis

__all__ = ["Study", "load_study", "GRID_KINDS", "DISTRIBUTIONS", "MAX_POINTS", "memory_limit"]

GRID_KINDS = ("linspace", "logspace", "values")
DISTRIBUTIONS = ("uniform", "normal", "loguniform")
_TOP = ("name", "analysis", "outputs", "seed", "samples", "chunk_points", "retries", "max_hours",
        "max_memory_gb", "fixed", "grid", "sample")
MAX_POINTS = 10**9  # beyond this the coordinates alone stop being small
# Bytes per coordinate value while the grid and the sample are built: the float64 value and the
# temporaries of a draw (a truncated normal's uniform draw, ppf and its intermediates).
_COORD_BYTES = 32


def memory_limit(max_memory_gb=None):
    """Bytes a study may use: ``max_memory_gb``, else 80 % of the memory free now (None if unknown).

    Parameters
    ----------
    max_memory_gb : float, optional
        The study's own limit.
    """
    if max_memory_gb is not None:
        return max_memory_gb * 1e9
    try:
        import psutil

        return 0.8 * psutil.virtual_memory().available
    except Exception:  # pragma: no cover - psutil ships with distributed
        return None


def _spec_count(spec):
    """The number of values a grid entry will have, read from the entry without building it
    (None when the entry is malformed: :func:`_grid_values` then says why)."""
    if isinstance(spec, (list, tuple)):
        return len(spec)
    if isinstance(spec, dict) and len(spec) == 1:
        kind, args = next(iter(spec.items()))
        if kind == "values" and isinstance(args, (list, tuple)):
            return len(args)
        if kind in ("linspace", "logspace") and isinstance(args, (list, tuple)) and len(args) == 3:
            n = args[2]
            if isinstance(n, int) and not isinstance(n, bool) and n >= 1:
                return n
    return None


def _check_sizes(grid_in, samples, n_sampled, max_memory_gb):
    """Refuse a study whose size (from the description's counts alone) is beyond the point cap or
    whose coordinates would not fit in memory, before any array is built."""
    counts = {n: _spec_count(spec) for n, spec in grid_in.items()}
    sizes = [c for c in counts.values() if c is not None] + ([samples] if n_sampled else [])
    points = math.prod(sizes)  # Python integers: no overflow
    if points > MAX_POINTS:
        dims = " x ".join([f"{n}={c}" for n, c in counts.items() if c is not None]
                          + ([f"samples={samples}"] if n_sampled else []))
        raise ParameterError(f"the study has {points:.3g} points ({dims}); at most {MAX_POINTS:.0e} are supported")
    need = _COORD_BYTES * (sum(c for c in counts.values() if c is not None) + samples * n_sampled)
    limit = memory_limit(max_memory_gb)
    if limit is not None and need > limit:
        raise ParameterError(f"the study's coordinates need about {need / 1e9:.3g} GB to build "
                             f"({samples} samples of {n_sampled} parameter(s), grids of "
                             f"{sum(c for c in counts.values() if c is not None)} values); {limit / 1e9:.3g} GB is "
                             "available: use fewer samples or grid values")


def _grid_values(name, spec):
    where = f"grid {name}"
    if isinstance(spec, (list, tuple)):
        spec = {"values": list(spec)}
    if not isinstance(spec, dict) or len(spec) != 1 or next(iter(spec)) not in GRID_KINDS:
        raise ParameterError(f"{where} must be a list or one of {{{', '.join(k + ' = [...]' for k in GRID_KINDS)}}}, "
                             f"got {spec!r}")
    kind, args = next(iter(spec.items()))
    if kind == "values":
        if not isinstance(args, (list, tuple)) or not args:
            raise ParameterError(f"{where}: values must be a non-empty list, got {args!r}")
        vals = np.array([check_real(where, a) for a in args])
        if np.unique(vals).size != vals.size:
            raise ParameterError(f"{where}: values must be distinct, got {list(args)!r}")
        return kind, vals
    if not isinstance(args, (list, tuple)) or len(args) != 3:
        raise ParameterError(f"{where}: {kind} must be [start, stop, count], got {args!r}")
    a, b = check_real(where, args[0]), check_real(where, args[1])
    n = check_int(f"{where}: {kind} count", args[2], lo=1)
    if n > 1 and a == b:
        raise ParameterError(f"{where}: {kind} range is empty (start = stop = {a:g}) with count {n}")
    if kind == "logspace":
        if not (a > 0 and b > 0):
            raise ParameterError(f"{where}: logspace start and stop must be in (0, inf), got [{a:g}, {b:g}]")
        return kind, np.geomspace(a, b, n)
    return kind, np.linspace(a, b, n)


def _dist(name, spec):
    where = f"sample {name}"
    if not isinstance(spec, dict) or "dist" not in spec:
        raise ParameterError(f"{where} must be {{ dist = \"{'|'.join(DISTRIBUTIONS)}\", ... }}, got {spec!r}")
    d = spec["dist"]
    keys = {"uniform": ("low", "high"), "loguniform": ("low", "high"), "normal": ("mean", "std")}
    if d not in keys:
        raise ParameterError(f"{where}: dist must be one of {', '.join(DISTRIBUTIONS)}, got {d!r}")
    allowed = set(keys[d]) | {"dist"} | ({"low", "high"} if d == "normal" else set())
    extra = sorted(set(spec) - allowed)
    if extra:
        raise ParameterError(f"{where}: {d} takes {', '.join(sorted(allowed - {'dist'}))}, got {extra[0]!r}")
    for k in keys[d]:
        if k not in spec:
            raise ParameterError(f"{where}: {d} needs {k}")
    out = {"dist": d, **{k: check_real(f"{where}: {k}", v) for k, v in spec.items() if k != "dist"}}
    if d in ("uniform", "loguniform"):
        check_pair(where, (out["low"], out["high"]), ordered=True,
                   message="{name}: the range is empty: low must be < high, got [{lo:g}, {hi:g}]")
    if d == "loguniform" and not out["low"] > 0:
        raise ParameterError(f"{where}: loguniform low must be in (0, inf), got {out['low']:g}")
    if d == "normal":
        if not out["std"] > 0:
            raise ParameterError(f"{where}: std must be in (0, inf), got {out['std']:g}")
        lo, hi = out.get("low", -math.inf), out.get("high", math.inf)
        if not lo < hi:
            raise ParameterError(f"{where}: the truncation range is empty: low must be < high, got [{lo:g}, {hi:g}]")
    return out


def _draw(rng, dist, n):
    d = dist["dist"]
    if d == "uniform":
        return rng.uniform(dist["low"], dist["high"], n)
    if d == "loguniform":
        return np.exp(rng.uniform(math.log(dist["low"]), math.log(dist["high"]), n))
    lo, hi = dist.get("low", -math.inf), dist.get("high", math.inf)
    if math.isinf(lo) and math.isinf(hi):
        return rng.normal(dist["mean"], dist["std"], n)
    from scipy.stats import truncnorm

    a, b = (lo - dist["mean"]) / dist["std"], (hi - dist["mean"]) / dist["std"]
    return truncnorm.ppf(rng.uniform(0.0, 1.0, n), a, b, loc=dist["mean"], scale=dist["std"])


@dataclass
class Study:
    """A validated study (module docstring); build with :meth:`from_dict` or :func:`load_study`.

    Attributes
    ----------
    analysis : str
        The analysis' name.
    name : str
        The study's name.
    fixed : dict
        Numeric parameters held constant.
    options : dict
        Analysis options (strings, ``t_end``, ...).
    grid : dict
        ``{name: ndarray}``: the swept values, one dimension each, in file order.
    grid_spec : dict
        ``{name: spec}``: the grid as written.
    sample : dict
        ``{name: distribution}``: the sampled parameters.
    samples : int
        Monte-Carlo sample count.
    seed : int
        Seed of the sampled parameters.
    outputs : tuple of str
        Outputs kept.
    chunk_points : int or None
        Points per chunk (None: chosen from the cost model).
    retries : int
        Re-runs of a failing chunk before it is reported.
    max_hours : float
        Refuse when the time estimate exceeds it.
    max_memory_gb : float or None
        Refuse above it (None: what the machine has free).
    """

    analysis: str
    name: str = ""
    fixed: dict = field(default_factory=dict)      # numeric parameters held constant
    options: dict = field(default_factory=dict)    # analysis options (strings, t_end, ...)
    grid: dict = field(default_factory=dict)       # name -> ndarray of values
    grid_spec: dict = field(default_factory=dict)  # name -> the spec as written
    sample: dict = field(default_factory=dict)     # name -> distribution dict
    samples: int = 0
    seed: int = 0
    outputs: tuple = ()
    chunk_points: object = None
    retries: int = 2
    max_hours: float = 24.0
    max_memory_gb: object = None

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_dict(cls, d):
        """Validate a description (the TOML document as a dict).

        Parameters
        ----------
        d : dict
            The study description (the TOML document).
        """
        if not isinstance(d, dict):
            raise ParseError(f"a study description must be a table, got {type(d).__name__}")
        unknown = [k for k in d if k not in _TOP]
        if unknown:
            raise ParseError(f"unknown key {unknown[0]!r} in the study description; keys: {', '.join(_TOP)}")
        if "analysis" not in d:
            raise ParseError("the study description needs analysis = \"stability\" | \"contact\" | \"margins\" | "
                             "\"system\" | \"quadruped\"")
        an = get_analysis(d["analysis"])
        for table in ("fixed", "grid", "sample"):
            if not isinstance(d.get(table, {}), dict):
                raise ParseError(f"[{table}] must be a table, got {d[table]!r}")
        fixed_in, grid_in, sample_in = d.get("fixed", {}), d.get("grid", {}), d.get("sample", {})
        # options first: an analysis' parameters may depend on them (the system analysis' placeholders)
        options = {k: v[0] for k, v in an.options.items()}
        options.update({n: an.check_option(n, v) for n, v in fixed_in.items() if n in an.options})
        an = an.for_options(options)
        known = ", ".join(list(an.params) + list(an.options))
        seen = {}
        for table, names in (("fixed", fixed_in), ("grid", grid_in), ("sample", sample_in)):
            for n in names:
                if n not in an.params and not (table == "fixed" and n in an.options):
                    what = "parameter or option" if table == "fixed" else "parameter"
                    hint = " (top-level keys go before the first [table] of the file)" if n in _TOP else ""
                    raise ParameterError(f"{n} is not a {what} of the {an.name} analysis; known: {known}{hint}")
                if n in seen:
                    raise ParameterError(f"{n} is both in [{seen[n]}] and [{table}]; give it once")
                seen[n] = table
        fixed = {n: float(an.params[n].check(check_real(f"fixed {n}", v), f"fixed {n}"))
                 for n, v in fixed_in.items() if n not in an.options}
        unset = [n for n, p in an.params.items() if p.default != p.default and n not in seen]  # NaN: no default
        if unset:
            raise ParameterError(f"{unset[0]} has no default in the {an.name} analysis: give it in [fixed], [grid] "
                                 "or [sample]")
        samples = d.get("samples", 0)
        if sample_in:
            samples = check_int("samples", samples, lo=1)
        elif samples:
            raise ParameterError(f"samples = {samples!r} needs sampled parameters in [sample]")
        max_gb = None if d.get("max_memory_gb") is None else check_real("max_memory_gb", d["max_memory_gb"])
        if max_gb is not None and not max_gb > 0:
            raise ParameterError(f"max_memory_gb must be in (0, inf), got {max_gb:g}")
        _check_sizes(grid_in, samples, len(sample_in), max_gb)
        grid, grid_spec = {}, {}
        for n, spec in grid_in.items():
            kind, vals = _grid_values(n, spec)
            grid[n] = an.params[n].check(vals, f"grid {n}")
            grid_spec[n] = spec if isinstance(spec, dict) else {"values": list(spec)}
        sample = {n: _dist(n, spec) for n, spec in sample_in.items()}
        outputs = d.get("outputs", list(an.default_outputs or an.outputs))
        if isinstance(outputs, str):
            outputs = [outputs]
        if not isinstance(outputs, (list, tuple)) or not outputs:
            raise ParameterError(f"outputs must be a non-empty list of {', '.join(an.outputs)}, got {outputs!r}")
        for o in outputs:
            if o not in an.outputs:
                raise ParameterError(f"{o!r} is not an output of the {an.name} analysis; outputs: {', '.join(an.outputs)}")
        chunk = d.get("chunk_points")
        st = cls(
            analysis=an.name, name=str(d.get("name", "")), fixed=fixed, options=options, grid=grid,
            grid_spec=grid_spec, sample=sample, samples=samples,
            seed=check_int("seed", d.get("seed", 0), lo=0), outputs=tuple(dict.fromkeys(outputs)),
            chunk_points=None if chunk is None else check_int("chunk_points", chunk, lo=1),
            retries=check_int("retries", d.get("retries", 2), lo=0),
            max_hours=check_real("max_hours", d.get("max_hours", 24.0)),
            max_memory_gb=max_gb,
        )
        if st.max_hours <= 0:
            raise ParameterError(f"max_hours must be in (0, inf), got {st.max_hours:g}")
        if st.points > MAX_POINTS:
            raise ParameterError(f"the study has {st.points:.3g} points; at most {MAX_POINTS:.0e} are supported")
        drawn = st.sample_values()  # draws once: the sampled values must lie in the parameters' ranges
        if an.check_values is not None:
            an.check_values(options, {n: np.atleast_1d(grid[n] if n in grid else drawn[n] if n in drawn
                                                       else fixed.get(n, p.default))
                                      for n, p in an.params.items()})
        return st

    # ------------------------------------------------------------------ shape
    @property
    def analysis_spec(self):
        """The :class:`~foanalysis.studies.analyses.Analysis` for this study's options (its parameters)."""
        return get_analysis(self.analysis).for_options(self.options)

    @property
    def dims(self):
        return tuple(self.grid) + (("sample",) if self.sample else ())

    @property
    def shape(self):
        return tuple(v.size for v in self.grid.values()) + ((self.samples,) if self.sample else ())

    @property
    def points(self):
        return int(np.prod(self.shape, dtype=np.int64)) if self.shape else 1

    def sample_values(self):
        """``{name: ndarray (samples,)}``, drawn from the seed in the order of ``[sample]``."""
        cache = getattr(self, "_sample_cache", None)
        if cache is not None:
            return cache
        an = self.analysis_spec
        rng = np.random.default_rng(self.seed)
        out = {}
        for n, dist in self.sample.items():
            out[n] = an.params[n].check(_draw(rng, dist, self.samples), f"sample {n}: {dist['dist']} draw; "
                                        "truncate it with low/high")
        self._sample_cache = out
        return out

    def columns(self, block):
        """Parameter columns (1-D, C order of the block) for the index block ``block`` (tuple of slices).

        Parameters
        ----------
        block : tuple of slice
            An index block of the study's shape.
        """
        an = self.analysis_spec
        shape = tuple(s.stop - s.start for s in block)
        n = int(np.prod(shape, dtype=np.int64)) if shape else 1
        axes = {d: i for i, d in enumerate(self.dims)}
        cols = {}
        samp = self.sample_values()
        for name, p in an.params.items():
            if name in self.grid:
                i = axes[name]
                v = self.grid[name][block[i]]
            elif name in samp:
                i = axes["sample"]
                v = samp[name][block[i]]
            else:
                cols[name] = np.full(n, self.fixed.get(name, p.default))
                continue
            view = [1] * len(shape)
            view[i] = v.size
            cols[name] = np.broadcast_to(v.reshape(view), shape).ravel().copy()
        return cols

    # ------------------------------------------------------------------ identity
    def describe(self):
        """The description as plain JSON data (what the store records and compares on resume)."""
        return {
            "name": self.name, "analysis": self.analysis, "outputs": list(self.outputs), "seed": self.seed,
            "samples": self.samples, "chunk_points": self.chunk_points, "retries": self.retries,
            "max_hours": self.max_hours, "max_memory_gb": self.max_memory_gb,
            "fixed": {**self.options, **self.fixed},
            "grid": {k: v for k, v in self.grid_spec.items()},
            "sample": {k: dict(v) for k, v in self.sample.items()},
        }

    def fingerprint(self):
        """Hash of what determines the numbers (not the chunking, which changes none of them, nor
        retries or limits); a resumed study keeps the chunk shape it was started with."""
        d = self.describe()
        for k in ("retries", "max_hours", "max_memory_gb", "name", "chunk_points"):
            d.pop(k)
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def load_study(path):
    """Read and validate a study TOML file.

    Parameters
    ----------
    path : str
        A ``.toml`` study description.

    Raises
    ------
    ParseError
        The file is not valid TOML (with tomllib's line and column).
    ParameterError
        An unknown analysis, parameter, option, output or distribution, an empty range, a value
        outside a parameter's range.
    OSError
        The file cannot be read.
    """
    import tomllib

    with open(path, "rb") as f:
        try:
            d = tomllib.load(f)
        except tomllib.TOMLDecodeError as exc:
            raise ParseError(f"{path} is not valid TOML: {exc}") from None
    return Study.from_dict(d)
