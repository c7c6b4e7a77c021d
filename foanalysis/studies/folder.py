"""A study folder as a whole: what it holds (new, a study, half-created, someone else's), its
record ``study.json`` (read, written atomically, rebuilt from the store's attributes) and the
errors that name what is wrong with it.  :mod:`.store` writes and reads the data.
"""
import json
import os
import shutil

from ..errors import FOAnalysisError

__all__ = ["STORE_NAME", "RECORD_NAME", "PARTIAL_SUFFIX", "StudyError", "store_path", "damaged_error",
           "folder_state", "read_record", "recover_record",
           "write_record", "remove_partial", "check_readable"]

STORE_NAME = "study.zarr"
RECORD_NAME = "study.json"
#: What a study folder may hold besides the user's own figures: a name outside these (and the
#: ``.partial`` names of a creation in progress) makes the folder "not a study folder".
_OURS = (STORE_NAME, RECORD_NAME, "failed.json", "figures")
PARTIAL_SUFFIX = ".partial"


class StudyError(FOAnalysisError):
    """A study cannot run or be read: scheduler unreachable, estimate over the limits, folder
    holds another study, a damaged or half-created folder."""


def store_path(folder):
    """The path of the zarr store in a study folder.

    Parameters
    ----------
    folder : str
        A study folder.
    """
    return os.path.join(folder, STORE_NAME)


def folder_state(folder):
    """What ``folder`` holds: ``"new"`` (absent or empty), ``"study"`` (a record and a store),
    ``"partial"`` (only what a creation killed half-way leaves: a store without its record, or
    ``.partial`` names) or ``"foreign"`` (anything else).

    Parameters
    ----------
    folder : str
        A folder that may hold a study.
    """
    if not os.path.isdir(folder):
        return "new"
    names = set(os.listdir(folder))
    if not names:
        return "new"
    if STORE_NAME in names and RECORD_NAME in names:
        return "study"
    ours = {n for n in names if n in _OURS or (n.endswith(PARTIAL_SUFFIX) and n[:-len(PARTIAL_SUFFIX)] in _OURS)}
    if ours == names and (names - {"failed.json", "figures"}):
        return "partial"
    return "foreign"


def damaged_error(path, what):
    """The one-line :class:`StudyError` for a damaged file of a study folder.

    Parameters
    ----------
    path : str
        The damaged file.
    what : str
        What is wrong with it.
    """
    return StudyError(f"{path} is damaged ({what}); rerun 'foanalysis study run FILE --out DIR' with the study's "
                      "file to rebuild it")


def read_record(folder):
    """The record of an existing study folder (dict) or None when there is none.

    Parameters
    ----------
    folder : str
        A folder that may hold a study.

    Raises
    ------
    StudyError
        ``study.json`` is there but is not a record (not JSON, truncated, keys missing).
    """
    p = os.path.join(folder, RECORD_NAME)
    if not os.path.exists(p) or not os.path.exists(store_path(folder)):
        return None
    try:
        with open(p, encoding="utf-8") as f:
            rec = json.load(f)
    except (ValueError, UnicodeDecodeError) as exc:  # JSONDecodeError is a ValueError
        raise damaged_error(p, f"not JSON: {' '.join(str(exc).split())[:120]}") from None
    missing = [k for k in ("description", "fingerprint", "analysis", "dims", "shape", "chunk_shape")
               if not isinstance(rec, dict) or k not in rec]
    if missing:
        raise damaged_error(p, f"no {missing[0]!r} in the record")
    return rec


def recover_record(folder):
    """The record rebuilt from the store's attributes (which repeat it), or None when the store
    has none (a skeleton whose creation was killed).

    Parameters
    ----------
    folder : str
        A folder holding ``study.zarr``.
    """
    import zarr

    try:
        g = zarr.open_group(store_path(folder), mode="r")
        attrs = dict(g.attrs)
        n_chunks = int(g["chunk_done"].shape[0])
        rec = {k: v for k, v in attrs.items() if k != "study_description"}
        rec["description"] = json.loads(attrs["study_description"])
    except Exception:  # noqa: BLE001 - any unreadable piece means: nothing to recover
        return None
    if not all(k in rec for k in ("fingerprint", "analysis", "dims", "shape", "chunk_shape")):
        return None
    rec["n_chunks"] = n_chunks
    return rec


def write_record(folder, record):
    """Write ``study.json`` atomically (a temporary name, flushed, then renamed into place).

    Parameters
    ----------
    folder : str
        The study folder.
    record : dict
        The record.
    """
    p = os.path.join(folder, RECORD_NAME)
    tmp = p + PARTIAL_SUFFIX
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(record, f, indent=1, sort_keys=True)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, p)


def remove_partial(folder):
    """Remove what a killed creation left in ``folder`` (only names this module writes; call it
    only when :func:`folder_state` says ``"partial"``).

    Parameters
    ----------
    folder : str
        A half-created study folder.
    """
    for name in os.listdir(folder):
        if name in (STORE_NAME, RECORD_NAME, "failed.json") or name.endswith(PARTIAL_SUFFIX):
            p = os.path.join(folder, name)
            if os.path.isdir(p):
                shutil.rmtree(p)
            else:
                os.remove(p)


def check_readable(folder):
    """The record of a folder to read (None when it holds no study at all).

    Parameters
    ----------
    folder : str
        A folder that may hold a study.

    Raises
    ------
    StudyError
        A half-created folder (a run killed while creating it) or a damaged record.
    """
    if folder_state(folder) == "partial":
        raise StudyError(f"{folder} is a half-created study folder (the run that created it was stopped before it "
                         "finished); rerun 'foanalysis study run FILE --out DIR' to rebuild it")
    return read_record(folder)
