"""Cold start: ``foanalysis --help`` in a fresh process against ``python -c "import control"``.

Both run as subprocesses of the same interpreter (``sys.executable``), interleaved, median of
several runs.  ``foanalysis --help`` is the installed console script next to the interpreter
when it exists (what a user types; a version-manager shim in front of it is bypassed, since it
would add its own start-up to one side only), else ``python -m foanalysis --help``.  The floor
``python -c pass`` is timed too and given in the note.  Target: ours at most half of the
``import control`` time (ratio >= 2).  No accuracy columns: ``--help`` must print the job list,
checked on each run.
"""
import os
import subprocess
import sys
import sysconfig

from _timing import make_row, side_by_side

__all__ = ["run"]


def _help_command():
    script = os.path.join(sysconfig.get_path("scripts"), "foanalysis")
    if os.path.isfile(script) and os.access(script, os.X_OK):
        return [script, "--help"], "foanalysis --help"
    return [sys.executable, "-m", "foanalysis", "--help"], "python -m foanalysis --help"


def _runner(cmd, expect=None):
    env = dict(os.environ, MPLBACKEND="Agg")

    def call():
        out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True)
        if expect is not None and expect not in out.stdout + out.stderr:
            raise AssertionError(f"{cmd!r} did not print {expect!r}")
        return out

    return call


def run(quick=False):
    cmd, label = _help_command()
    med, _ = side_by_side(
        {"ours": _runner(cmd, expect="stability"),
         "control": _runner([sys.executable, "-c", "import control"]),
         "floor": _runner([sys.executable, "-c", "pass"])},
        repeats=3 if quick else 7,
        warmup=not quick,  # a warm-up here only fills the OS file cache; --quick skips it
    )
    note = (f"subprocess wall time incl. interpreter start; python -c pass = {med['floor']:.3f} s; "
            f"without that floor: ours {med['ours'] - med['floor']:.3f} s, "
            f"import control {med['control'] - med['floor']:.3f} s")
    return [make_row("CLI cold start", "1 process", label, 'python -c "import control"', med["ours"], med["control"],
                     None, None, "", target=2.0, note=note)]


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))
