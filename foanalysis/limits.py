"""Cost estimates and budgets: every input that sizes work is checked before the work starts.

A request whose estimated memory or time exceeds the budget is refused with one
:class:`~foanalysis.errors.ParameterError` that names the parameter, the value, what it would
cost and the limit that applies, instead of exhausting memory or running for hours.  Where a
bounded method exists it is chosen instead (the GL short-memory window for long runs, see
:func:`gl_window`).

Budgets (defaults; the environment variables ``FOANALYSIS_MAX_MEMORY_MB`` and
``FOANALYSIS_MAX_SECONDS`` raise or lower them):

* memory: 1024 MiB of arrays for one request;
* time: 600 s estimated for one request.

The time constants below were measured on the development machine (2 shared cores); they are
estimates of the order of magnitude, used only to refuse requests that are far beyond the
budget, never to promise a run time.
"""
import math
import os

from .errors import ParameterError

__all__ = ["max_memory_bytes", "max_seconds", "check_cost", "describe_bytes", "describe_seconds",
           "check_simulation", "gl_window", "SIM_SECONDS_PER_STEP", "SIM_SECONDS_PER_RUN_STEP",
           "GL_AUTO_WINDOW", "MAX_GRID_POINTS", "MAX_PLOT_POINTS", "check_plot_points",
           "MAX_REGION_PLOT_POINTS"]

# Contact simulator: one Python step of the time loop, plus a share per batch member (measured
# 0.44 ms per sample for one run and 0.8 ms for six runs).
SIM_SECONDS_PER_STEP = 3.5e-4
SIM_SECONDS_PER_RUN_STEP = 8e-5
# Bytes per sample and run: four traces (force, sigma, position, command), the GL history and
# weights, metrics temporaries.
SIM_BYTES_PER_RUN_STEP = 8 * 10
# A full-memory GL filter costs O(k) at step k; beyond this many samples the simulator uses a
# short-memory window of this length instead (Podlubny's short-memory principle) and says so.
GL_AUTO_WINDOW = 50_000
# Seconds per multiply-add in the GL history sums (numpy einsum over the batch).
_GL_SECONDS_PER_TERM = 2e-9
# Frequency grids (bode): points of one grid (~450 MiB of responses), and of a drawn figure
# (matplotlib keeps several copies of every line: ~300 MiB at 1e5 points).
MAX_GRID_POINTS = 1_000_000
MAX_PLOT_POINTS = 100_000
# Stability regions: points per axis with the figure (measured: 1000 x 1000 draws in 670 MiB,
# 2000 x 2000 needs 2.5 GiB; without the figure 2000 x 2000 takes 540 MiB).
MAX_REGION_PLOT_POINTS = 1000


def max_memory_bytes():
    """Memory budget of one request in bytes (``FOANALYSIS_MAX_MEMORY_MB``, default 1024)."""
    return _env_float("FOANALYSIS_MAX_MEMORY_MB", 1024.0) * 2**20


def max_seconds():
    """Time budget of one request in seconds (``FOANALYSIS_MAX_SECONDS``, default 600)."""
    return _env_float("FOANALYSIS_MAX_SECONDS", 600.0)


def _env_float(name, default):
    text = os.environ.get(name)
    if text is None:
        return default
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(f"{name} must be a positive number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(f"{name} must be a positive number, got {text!r}")
    return value


def describe_bytes(n):
    """``1.5 GiB``, ``300 MiB``, ``12 KiB``.

    Parameters
    ----------
    n : float
        A number of bytes.
    """
    n = float(n)
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def describe_seconds(s):
    """``40 s``, ``12 min``, ``28 h``, ``3.2e+04 days``.

    Parameters
    ----------
    s : float
        A duration in seconds.
    """
    s = float(s)
    if s < 120:
        return f"{s:.2g} s"
    if s < 7200:
        return f"{s / 60:.3g} min"
    if s < 86400 * 3:
        return f"{s / 3600:.3g} h"
    return f"{s / 86400:.3g} days"


def check_cost(what, nbytes=0.0, seconds=0.0, hint=""):
    """Raise :class:`ParameterError` if ``nbytes`` or ``seconds`` exceed the budgets.

    Parameters
    ----------
    what : str
        The parameter(s) and value(s) that size the work, e.g. ``"t_end = 1e+06 s at T = 0.004 s
        (2.5e+08 samples)"``.
    nbytes, seconds : float
        Estimated memory and time.
    hint : str
        What to change (appended).
    """
    mem, sec = max_memory_bytes(), max_seconds()
    if nbytes > mem or seconds > sec:
        need = " and ".join(x for x in (f"~{describe_bytes(nbytes)}" if nbytes else "",
                                         f"~{describe_seconds(seconds)}" if seconds else "") if x)
        raise ParameterError(
            f"{what} would need {need} (limits {describe_bytes(mem)} of memory, {describe_seconds(sec)}; "
            f"FOANALYSIS_MAX_MEMORY_MB, FOANALYSIS_MAX_SECONDS){'; ' + hint if hint else ''}")


def gl_window(n_steps, memory):
    """Short-memory window for a GL filter over ``n_steps`` samples: ``memory`` as given, or
    :data:`GL_AUTO_WINDOW` for a full-memory request longer than that (else None = full).

    Parameters
    ----------
    n_steps : int
        Samples to be simulated.
    memory : int or None
        The requested window (None: full memory).
    """
    if memory is None and n_steps > GL_AUTO_WINDOW:
        return GL_AUTO_WINDOW
    return memory


def check_simulation(n_steps, runs, dt, t_end, gl_runs=0, memory=None, label=None):
    """Refuse a contact simulation whose traces or time loop exceed the budgets.

    ``n_steps = t_end / dt`` samples, ``runs`` batch members of which ``gl_runs`` use the GL
    filter with window ``memory`` (None = full); ``label`` names what sizes the work in the
    message (default: t_end, dt and the number of runs).

    Parameters
    ----------
    n_steps : int
        Samples per run, ``t_end / dt``.
    runs : int
        Batch members.
    dt, t_end : float
        Sample period and final time, s (for the message).
    gl_runs : int
        Batch members that use the GL filter.
    memory : int, optional
        Their short-memory window in samples (None: full memory).
    label : str, optional
        What sizes the work, for the message (default: t_end, dt and the runs).
    """
    samples = float(n_steps) + 1.0
    window = samples if memory is None else min(samples, float(memory))
    nbytes = SIM_BYTES_PER_RUN_STEP * samples * runs
    seconds = samples * (SIM_SECONDS_PER_STEP + SIM_SECONDS_PER_RUN_STEP * runs)
    # GL history sums: sum over k of min(k, window) terms per GL run
    seconds += _GL_SECONDS_PER_TERM * gl_runs * window * (samples - window / 2.0)
    nbytes += 8.0 * gl_runs * window
    check_cost(label or f"t_end = {t_end:g} s at dt = {dt:g} s ({samples:.3g} samples) for {runs} run(s)", nbytes, seconds,
               hint="shorten t_end, lengthen dt or run fewer values")


def check_plot_points(name, points, limit=MAX_PLOT_POINTS, bytes_per_point=3000.0, without=MAX_GRID_POINTS):
    """Refuse a figure of more than ``limit`` points (per line, or per axis of a region) before any
    work; ``bytes_per_point`` estimates the figure's memory, ``without`` the limit with --no-plot.

    Parameters
    ----------
    name : str
        What is counted (for the message).
    points : int
        Points per line, or per axis of a region.
    limit : int
        Largest number allowed with the figure.
    bytes_per_point : float
        Estimated figure memory per point.
    without : int
        The limit without the figure (``--no-plot``), named in the message.
    """
    if points > limit:
        raise ParameterError(
            f"{name} must be at most {limit} with the figure, got {points} (the figure would need "
            f"~{describe_bytes(bytes_per_point * points)}); use --no-plot for up to {without} points")
    return points
