"""paper/index.py: the equation index is generated from the docstring tags, is committed up to date,
points at code that exists and carries the tag, and covers every item the paper prints."""
import importlib
import re

import pytest

from foanalysis.paper import index as ix


@pytest.fixture(scope="module")
def collected():
    return ix.collect()


def _resolve(dotted):
    """The object named ``package.module.Qual.name``: the longest importable module prefix, then attributes."""
    parts = dotted.split(".")
    for k in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for p in parts[k:]:
            obj = getattr(obj, p)
        return obj
    raise ImportError(dotted)


def test_committed_index_is_what_the_script_generates_now(collected):
    with open(ix.default_path()) as fh:
        committed = fh.read()
    assert committed == ix.render(collected), "docs/equations.md is stale: run python -m foanalysis.paper.index"
    assert ix.main(["--check"]) == 0


def test_every_entry_of_the_committed_file_is_an_object_carrying_that_tag():
    with open(ix.default_path()) as fh:
        rows = [ln for ln in fh if ln.startswith("| eq.") or ln.startswith("| Fig.") or ln.startswith("| Table")]
    assert rows
    for row in rows:
        item, cell = [c.strip() for c in row.strip().strip("|").split("|")]
        for name in re.findall(r"`([^`]+)`", cell):
            obj = _resolve(name)
            tags = [t for line in (obj.__doc__ or "").splitlines()
                    if line.strip().startswith("Paper:") for t in ix.parse_tag(line.split(":", 1)[1])]
            assert item in tags, f"{name} is listed for {item} but its docstring does not tag it"


def test_every_item_the_paper_prints_is_indexed_or_declared_not_implemented(collected):
    # eq. (1)-(23), Figures 1-11 and TABLE 1 of the manuscript
    assert ix.PAPER_ITEMS == tuple([f"eq. {i}" for i in range(1, 24)] + [f"Fig. {i}" for i in range(1, 12)]
                                   + ["Table 1"])
    for item in ix.PAPER_ITEMS:
        assert (item in collected) != (item in ix.NOT_IMPLEMENTED), item
    assert all(len(reason) > 20 for reason in ix.NOT_IMPLEMENTED.values())
    assert "Not covered yet" not in ix.render(collected)


@pytest.mark.parametrize("text, items", [
    ("eq. 10", ["eq. 10"]),
    ("eq. 10, 11", ["eq. 10", "eq. 11"]),
    ("eq. 17-19, Fig. 7, Table 1", ["eq. 17", "eq. 18", "eq. 19", "Fig. 7", "Table 1"]),
])
def test_parse_tag(text, items):
    assert ix.parse_tag(text) == items


@pytest.mark.parametrize("text", ["Eq 10", "10", "Figure 7", "eq. 10; Fig. 7", "eq. x"])
def test_parse_tag_refuses_what_it_cannot_read(text):
    with pytest.raises(ValueError, match="paper tag item must be 'eq. N', 'Fig. N' or 'Table N'"):
        ix.parse_tag(text)


def test_a_tag_for_an_item_the_paper_does_not_print_fails_collection(monkeypatch):
    from foanalysis.paper import impedance

    monkeypatch.setattr(impedance.fo_impedance, "__doc__", impedance.fo_impedance.__doc__ + "\n    Paper: eq. 24\n")
    with pytest.raises(ValueError, match=r"foanalysis.paper.impedance.fo_impedance: the paper prints no eq. 24"):
        ix.collect()


def test_a_removed_tag_makes_the_committed_index_stale(monkeypatch, collected):
    from foanalysis.paper.simulation import fuzzy

    doc = fuzzy.memberships.__doc__
    monkeypatch.setattr(fuzzy.memberships, "__doc__", doc.replace("Paper: Fig. 4", ""))
    now = ix.collect()
    assert "Fig. 4" not in now and "Fig. 4" in collected
    assert "Not covered yet: Fig. 4." in ix.render(now)


def test_main_writes_the_file(tmp_path, capsys):
    out = tmp_path / "eq.md"
    assert ix.main(["--out", str(out)]) == 0
    assert out.read_text() == ix.render(ix.collect())
    out.write_text("old\n")
    assert ix.main(["--out", str(out), "--check"]) == 1
    assert "stale" in capsys.readouterr().err
