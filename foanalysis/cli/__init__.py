"""Command-line interface: ``foanalysis <job> ...``.

Each job lives in its own module of this package with two functions,
``register(subparsers)`` (adds its parser, sets ``func``) and the runner it sets.
Heavy libraries are imported inside the runners so that ``foanalysis --help`` starts
fast.  Errors of ours become one line on stderr and exit code 2.
"""
import argparse
import importlib
import sys
import warnings

__all__ = ["main", "build_parser"]

# Order = order in --help.
_JOBS = ["report", "bode", "margins", "nyquist", "derive", "stability", "simulate", "step", "simulate_loop", "tune", "identify", "approximate", "discretise",
         "quadruped", "study"]


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2 (no usage block)."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser():
    parser = _Parser(
        prog="foanalysis",
        description="Fractional-order impedance control analysis (exact FO responses, "
        "symbolic stability derivation, exact stability, contact simulation, reports).",
    )
    sub = parser.add_subparsers(dest="job", metavar="JOB", parser_class=_Parser)
    for name in _JOBS:
        module = importlib.import_module(f"foanalysis.cli.{name}")
        module.register(sub)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    sys.stderr.write(f"warning: {message}\n")


def _reopen_closed_streams():
    """A stdout/stderr closed by the caller (``>&-``) is None here: write to os.devnull instead."""
    import os

    for name in ("stdout", "stderr"):
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, "w", encoding="utf-8"))


class Terminated(KeyboardInterrupt):
    """Raised by the SIGTERM handler, so that cleanup (``finally``) runs as for Ctrl-C."""


def _on_sigterm(signum, frame):
    raise Terminated()


def _install_sigterm():
    """SIGTERM raises :class:`Terminated` (cleanup runs); returns the handler to restore, or None."""
    import signal

    try:
        previous = signal.getsignal(signal.SIGTERM)
        if previous in (signal.SIG_DFL, None):
            signal.signal(signal.SIGTERM, _on_sigterm)
            return previous
    except ValueError:  # not the main thread (main() called from a thread): leave it alone
        pass
    return None


def _restore_sigterm(previous):
    import signal

    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous)
        except ValueError:  # pragma: no cover
            pass


def _stdout_gone():
    """After a BrokenPipeError: point stdout at os.devnull so the final flush stays quiet."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _internal_error(job):
    import traceback

    traceback.print_exc()
    sys.stderr.write(f"foanalysis {job}: internal error (a bug, not your input): please report it with "
                     "the command line and the traceback above\n")
    return 1


# options whose value may start with "-" and hold a comma or an "@" ("--saturation -1,1"): argparse takes
# "-1,1" for an option (only plain negative numbers pass), so the value is joined to its option
_NEGATIVE_LIST_OPTIONS = ("--saturation", "--input-disturbance", "--output-disturbance")


def _join_negative_values(argv):
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        if a in _NEGATIVE_LIST_OPTIONS and i + 1 < len(argv) and argv[i + 1][:2] not in ("--",) \
                and argv[i + 1].startswith("-") and len(argv[i + 1]) > 1 and (argv[i + 1][1].isdigit() or argv[i + 1][1] == "."):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv=None):
    """Entry point of the ``foanalysis`` console script; returns the exit code.

    Exit codes: 0 success, 2 a user error (one line on stderr: ours, with the parameter, the value
    and the allowed range), 130 interrupted (Ctrl-C, one line "interrupted"; 143 for SIGTERM),
    1 an internal error (its traceback and a line asking to report it).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).
    """
    _reopen_closed_streams()
    previous = _install_sigterm()
    try:
        with warnings.catch_warnings():  # restored on return (main() may run inside a test or a program)
            warnings.showwarning = _one_line_warning
            # numpy's floating-point RuntimeWarnings are internal: results are checked for
            # finiteness where they matter and reported in our words.
            warnings.filterwarnings("ignore", category=RuntimeWarning)
            return _run(argv)
    except KeyboardInterrupt as exc:  # also while parsing or importing
        sys.stderr.write("interrupted\n")
        return 143 if isinstance(exc, Terminated) else 130
    finally:
        _restore_sigterm(previous)


def _run(argv):
    from ..errors import FOAnalysisError

    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    if getattr(args, "func", None) is None:
        parser.print_help(sys.stderr)
        return 2
    job = getattr(args, "job", None) or "foanalysis"
    try:
        code = args.func(args)
        sys.stdout.flush()
    except FOAnalysisError as exc:
        # Our own errors carry the parameter, value and range; keep them to one line.
        msg = " ".join(str(exc).split()) or type(exc).__name__
        sys.stderr.write(f"foanalysis {job}: error: {msg}\n")
        return 2
    except BrokenPipeError:
        _stdout_gone()  # the reader (| head) left: what it did not read is not an error
        return 0
    except KeyboardInterrupt:
        raise
    except OSError as exc:
        if exc.filename is None:
            return _internal_error(job)
        # Files the user named (an output path that cannot be written, a missing folder).
        sys.stderr.write(f"foanalysis {job}: error: {exc.strerror or exc}: {exc.filename}\n")
        return 2
    except Exception:
        return _internal_error(job)
    return 0 if code is None else int(code)
