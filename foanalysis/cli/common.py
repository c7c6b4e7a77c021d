"""Helpers shared by the CLI jobs: JSON output, stderr messages, list parsing, shared options."""
import json
import sys

from ..jsonable import to_jsonable  # re-exported: it lived here first

__all__ = ["emit_json", "info", "save_figure", "parse_float_list", "add_impedance_options", "to_jsonable", "check_output_path",
           "check_output_folder", "add_deprecated_alias", "deprecation_note"]


def emit_json(obj):
    """Print ``obj`` as the one JSON document on stdout.

    Parameters
    ----------
    obj : object
        Anything :func:`to_jsonable` takes.
    """
    json.dump(to_jsonable(obj), sys.stdout, allow_nan=False)
    sys.stdout.write("\n")


def save_figure(fig, path):
    """Write ``fig`` to ``path`` (checked before the work by :func:`check_output_path`); one line on failure.

    The suffix was checked by :func:`check_output_path`, so matplotlib's ValueError for an unknown
    format cannot arise; only the file system can still fail (a full disk, a folder removed since).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str
        A ``.png``, ``.svg`` or ``.pdf`` file.
    """
    from ..errors import ParameterError

    try:
        fig.savefig(path)
    except OSError as exc:
        raise ParameterError(f"out must be a writable .png/.svg/.pdf path, got {path!r} ({exc})") from None
    info(f"wrote {path}")


def info(msg):
    """Print a progress/table line on stderr (stdout is reserved for --json).

    Parameters
    ----------
    msg : str
        One line.
    """
    sys.stderr.write(f"{msg}\n")


def parse_float_list(name, text):
    """Parse ``"1.1,1.3"`` into floats; raise ParseError naming ``name`` on failure.

    Parameters
    ----------
    name : str
        The option's name, for the message.
    text : str
        Comma-separated numbers.
    """
    from ..errors import ParseError, check_real

    items = [t for t in str(text).replace(" ", "").split(",") if t]
    if not items:
        raise ParseError(f"{name} must be a comma-separated list of numbers, got {text!r}")
    out = []
    for t in items:
        try:
            v = float(t)
        except ValueError:
            raise ParseError(f"{name} must be a comma-separated list of numbers, got {t!r} in {text!r}") from None
        out.append(check_real(name, v))
    return out


def deprecation_note(old, new):
    """One line on stderr for a deprecated spelling the CLI still accepts (the run goes on).

    Parameters
    ----------
    old, new : str
        The deprecated and the current spelling (flags, values).
    """
    sys.stderr.write(f"warning: {old} is deprecated, use {new}\n")


def add_deprecated_alias(parser, old, new, dest, **kwargs):
    """Add the flag ``old`` as a hidden alias of ``new`` (same ``dest``): it works and notes its deprecation.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    old, new : str
        The deprecated and the current flag.
    dest : str
        The namespace attribute both flags set.
    **kwargs
        Passed to ``add_argument`` (``type``, ``nargs``; a ``default`` is dropped, the new flag holds it).
    """
    import argparse

    class _Alias(argparse.Action):
        def __call__(self, parser_, namespace, values, option_string=None):
            deprecation_note(option_string, new)
            setattr(namespace, self.dest, values)

    kwargs.pop("default", None)  # the new flag holds the default; the alias must not overwrite it
    parser.add_argument(old, dest=dest, action=_Alias, help=argparse.SUPPRESS, default=argparse.SUPPRESS, **kwargs)


def add_impedance_options(parser, defaults=None):
    """Add --m-d, --b-d options (paper Sec. 4.1 defaults, from foanalysis.paper.params).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    defaults : dict, optional
        Not used (the paper's values in foanalysis.paper.params are the defaults); kept for callers.
    """
    from ..paper.params import PAPER_DEFAULT as P

    parser.add_argument("--m-d", type=float, default=P.m_d, help=f"desired mass m_d (default {P.m_d:g})")
    parser.add_argument("--b-d", type=float, default=P.b_d, help=f"desired damping b_d in N s/m (default {P.b_d:g})")


def check_output_path(name, path, suffixes):
    """Raise ParameterError unless ``path`` ends in one of ``suffixes`` and its folder exists and is
    writable (checked before any work, so an error stays one line and costs nothing).

    Parameters
    ----------
    name : str
        The option's name, for the message.
    path : str
        The file.
    suffixes : sequence of str
        Accepted endings (lower case, e.g. ``(".png", ".svg")``; empty: any).
    """
    import os

    from ..errors import ParameterError

    if suffixes and not str(path).lower().endswith(tuple(suffixes)):
        listed = ", ".join(suffixes[:-1]) + f" or {suffixes[-1]}" if len(suffixes) > 1 else suffixes[0]
        raise ParameterError(f"{name} must end in {listed}, got {path!r}")
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ParameterError(f"{name} must be a file path, got the folder {path!r}")
    if not os.path.isdir(folder) or not _can_write_in(folder):
        raise ParameterError(f"{name} must be in an existing writable folder, got {path!r}")
    return path


def _can_write_in(folder):
    """True if a file can be created in ``folder`` (tried: permission bits say nothing to root)."""
    import tempfile

    try:
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def check_output_folder(name, path):
    """Raise ParameterError unless ``path`` is a writable folder or can be created as one.

    Parameters
    ----------
    name : str
        The option's name, for the message.
    path : str
        The folder.
    """
    import os

    from ..errors import ParameterError

    if os.path.exists(path) and not os.path.isdir(path):
        raise ParameterError(f"{name} must be a folder, got the existing file {path!r}")
    try:
        os.makedirs(path, exist_ok=True)  # it is written to anyway; an empty folder costs nothing
    except OSError as exc:
        raise ParameterError(f"{name} must be a folder that can be created, got {path!r} ({exc.strerror})") from None
    if not _can_write_in(path):
        raise ParameterError(f"{name} must be a writable folder, got {path!r}")
    return path
