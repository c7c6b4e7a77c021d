"""The equation index: each of the paper's equations, figures and tables -> the code that implements or checks it.

A function, class or method names what it implements with a docstring line such as
``Paper: eq. 10, eq. 11`` or ``Paper: Fig. 7, Table 1`` (items separated by commas; a range
``eq. 17-20`` stands for each number in it).  :func:`collect` reads those tags from every module of
the package, :func:`render` writes the table, and ::

    python -m foanalysis.paper.index            # writes docs/equations.md
    python -m foanalysis.paper.index --check    # exit 1 if docs/equations.md is stale

regenerates ``docs/equations.md``.  :data:`PAPER_ITEMS` lists what the paper prints (eq. 1-23,
Fig. 1-11, Table 1); an item no code implements is listed in :data:`NOT_IMPLEMENTED` with the
reason, so the test suite can check that nothing is forgotten.
"""
import argparse
import importlib
import inspect
import os
import pkgutil
import re
import sys

__all__ = ["PAPER_ITEMS", "NOT_IMPLEMENTED", "parse_tag", "collect", "render", "default_path", "main"]

# Everything the paper prints a number for (read from the manuscript): eq. (1)-(23), Figures 1-11, TABLE 1.
PAPER_ITEMS = tuple([f"eq. {i}" for i in range(1, 24)] + [f"Fig. {i}" for i in range(1, 12)] + ["Table 1"])

# Items that no code implements on purpose, and why.
NOT_IMPLEMENTED = {
    "Fig. 1": "a schematic of position-based impedance control (robot, sensor, environment); it has no "
              "numbers to compute or check",
}

_TAG_LINE = re.compile(r"^\s*Paper:\s*(.+?)\s*$", re.M)
_ITEM = re.compile(r"(?:(eq\.|Fig\.|Table)\s*)?(\d+)(?:\s*-\s*(\d+))?")


def parse_tag(text):
    """The paper items of one tag's text, e.g. ``"eq. 10, eq. 17-19, Fig. 7"``.

    Parameters
    ----------
    text : str
        What follows ``Paper:`` on the docstring line.  A bare number takes the kind of the item
        before it (``"eq. 10, 11"``).

    Returns
    -------
    list of str
        Normalised items (``"eq. 10"``, ``"Fig. 7"``, ``"Table 1"``), in the order given.

    Raises
    ------
    ValueError
        On an item that is not ``eq. N``, ``Fig. N`` or ``Table N`` (or a bare number after one).

    Examples
    --------
    >>> parse_tag("eq. 17-19, Fig. 7")
    ['eq. 17', 'eq. 18', 'eq. 19', 'Fig. 7']
    """
    items, kind = [], None
    for part in text.split(","):
        m = _ITEM.fullmatch(part.strip())
        if m is None or (m.group(1) is None and kind is None):
            raise ValueError(f"paper tag item must be 'eq. N', 'Fig. N' or 'Table N', got {part.strip()!r} in {text!r}")
        kind = m.group(1) or kind
        lo = int(m.group(2))
        hi = int(m.group(3) or lo)
        items.extend(f"{kind} {n}" for n in range(lo, hi + 1))
    return items


def _sort_key(item):
    kind, number = item.split(" ")
    return ({"eq.": 0, "Fig.": 1, "Table": 2}[kind], int(number))


def _tagged(module):
    """``(qualified name, docstring)`` of the module's own functions, classes and their methods."""
    out = []
    for name, obj in vars(module).items():
        if not (inspect.isfunction(obj) or inspect.isclass(obj)) or obj.__module__ != module.__name__:
            continue
        out.append((f"{module.__name__}.{obj.__qualname__}", inspect.getdoc(obj)))
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if inspect.isfunction(member):
                    out.append((f"{module.__name__}.{member.__qualname__}", inspect.getdoc(member)))
    return out


def collect(package="foanalysis"):
    """Read every ``Paper:`` tag of the package.

    Parameters
    ----------
    package : str
        The package whose modules are walked (all of them, imported).

    Returns
    -------
    dict
        ``{item: sorted list of "module.qualname"}``, items in the paper's order (equations, figures,
        tables).

    Raises
    ------
    ValueError
        On a malformed tag (:func:`parse_tag`) or an item the paper does not print.
    """
    pkg = importlib.import_module(package)
    names = [package] + sorted(m.name for m in pkgutil.walk_packages(pkg.__path__, f"{package}."))
    index = {}
    for modname in names:
        for qualname, doc in _tagged(importlib.import_module(modname)):
            for tag in _TAG_LINE.findall(doc or ""):
                for item in parse_tag(tag):
                    if item not in PAPER_ITEMS:
                        raise ValueError(f"{qualname}: the paper prints no {item} (tag {tag!r})")
                    index.setdefault(item, set()).add(qualname)
    return {item: sorted(index[item]) for item in sorted(index, key=_sort_key)}


def render(index):
    """``docs/equations.md`` for an index from :func:`collect`.

    Parameters
    ----------
    index : dict
        ``{item: list of "module.qualname"}``.

    Returns
    -------
    str
        Markdown: one row per paper item, then the items deliberately not implemented.
    """
    lines = ["# Where each equation, figure and table of the paper lives in the code", "",
             "Generated by `python -m foanalysis.paper.index` from the `Paper:` tags of the docstrings; "
             "do not edit by hand. Numbers are the paper's.", "",
             "| paper | implemented or checked by |", "|---|---|"]
    for item in sorted(set(index) | set(NOT_IMPLEMENTED), key=_sort_key):
        if item in index:
            cell = ", ".join(f"`{name}`" for name in index[item])
        else:
            cell = f"not implemented: {NOT_IMPLEMENTED[item]}"
        lines.append(f"| {item} | {cell} |")
    missing = [i for i in PAPER_ITEMS if i not in index and i not in NOT_IMPLEMENTED]
    if missing:
        lines += ["", "Not covered yet: " + ", ".join(missing) + "."]
    return "\n".join(lines) + "\n"


def default_path():
    """``docs/equations.md`` of the source tree this package sits in.

    Returns
    -------
    str
    """
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.path.join(root, "docs", "equations.md")


def main(argv=None):
    """Write (or ``--check``) the equation index.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``sys.argv[1:]`` when omitted): ``--out PATH``, ``--check``.

    Returns
    -------
    int
        0 on success; 1 when ``--check`` finds the file stale.
    """
    parser = argparse.ArgumentParser(prog="python -m foanalysis.paper.index", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=default_path(), help="file to write (default: docs/equations.md)")
    parser.add_argument("--check", action="store_true", help="only compare; exit 1 if the file differs")
    args = parser.parse_args(argv)
    text = render(collect())
    if args.check:
        try:
            with open(args.out) as fh:
                same = fh.read() == text
        except OSError:
            same = False
        sys.stderr.write(f"{args.out} is {'up to date' if same else 'stale: run python -m foanalysis.paper.index'}\n")
        return 0 if same else 1
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as fh:
        fh.write(text)
    sys.stderr.write(f"wrote {args.out}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
