"""Report sections built in worker processes that die with their parent.

Plain ``subprocess`` children (``python -m foanalysis.report.workers NAME FOLDER QUICK RESULT``)
rather than a ``multiprocessing`` pool: no semaphores (so no "leaked semaphore" warnings when
the parent is killed), and each child asks the kernel to kill it when its parent dies
(``PR_SET_PDEATHSIG``, Linux), so a SIGKILLed ``foanalysis report`` leaves no orphan working on.
Children ignore SIGINT: Ctrl-C reaches the whole process group, and the parent alone reports it
(one line) and kills them.  A section's result comes back as a pickle file in the temporary
folder.
"""
import os
import pickle
import signal
import subprocess
import sys
import time

__all__ = ["build_sections_in_workers"]

_RESULT_DIR = ".sections"


def die_with_parent():
    """preexec_fn of the children: SIGKILL when the parent dies (kept across exec)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # not Linux: the parent still kills them on every exit path
        pass


def package_root():
    """The folder that holds the ``foanalysis`` package (the children's working folder and PYTHONPATH)."""
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def build_sections_in_workers(names, folder, quick, jobs):
    """Build the sections ``names`` with at most ``jobs`` children; return them in ``names`` order.

    Raises RuntimeError if a child fails (its traceback is on stderr).  Every child is killed
    and reaped on every way out (an exception, Ctrl-C, SIGTERM).

    Parameters
    ----------
    names : sequence of str
        Section module names (``frequency_section``, ...).
    folder : str
        The temporary report folder.
    quick : bool
        Coarse grids and shorter runs.
    jobs : int
        Child processes at most.
    """
    results = os.path.join(folder, _RESULT_DIR)
    os.makedirs(results, exist_ok=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root(), env.get("PYTHONPATH")) if p)
    # slowest first (the studies over the unknowns when not cached, simulation, quadruped), so the workers
    # finish together
    slowest = ("unknowns_section", "simulation_section", "quadruped_section")
    pending = sorted(names, key=lambda n: slowest.index(n) if n in slowest else len(slowest))
    running = {}
    try:
        while pending or running:
            while pending and len(running) < jobs:
                name = pending.pop(0)
                cmd = [sys.executable, "-m", "foanalysis.report.workers", name, folder, "1" if quick else "0",
                       os.path.join(results, f"{name}.pickle")]
                # cwd = the package's root: `python -m` looks in the cwd first, so the child runs this code
                running[name] = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL, cwd=package_root(),
                                                 preexec_fn=die_with_parent)
            for name, proc in list(running.items()):
                code = proc.poll()
                if code is None:
                    continue
                del running[name]
                if code != 0:
                    raise RuntimeError(f"report section {name} failed in its worker process (exit code {code}); "
                                       "its traceback is above")
            time.sleep(0.05)
        built = []
        for name in names:
            with open(os.path.join(results, f"{name}.pickle"), "rb") as fh:
                built.append(pickle.load(fh))
        return built
    finally:
        for proc in running.values():
            proc.kill()
        for proc in running.values():
            proc.wait()
        import shutil

        shutil.rmtree(results, ignore_errors=True)


def _main(argv):
    import warnings

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent reports Ctrl-C and kills us
    warnings.filterwarnings("ignore", category=RuntimeWarning)  # as in the CLI: numpy internals
    name, folder, quick, result = argv
    from .section import build_section

    section = build_section(name, folder, quick == "1")
    tmp = result + ".part"
    with open(tmp, "wb") as fh:
        pickle.dump(section, fh)
    os.replace(tmp, result)


if __name__ == "__main__":
    _main(sys.argv[1:])
