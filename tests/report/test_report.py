"""`foanalysis report --quick` into a temporary folder: links, numbers.json claims, atomic replacement."""
import json
import os
import re

import pytest

from foanalysis.cli import main
from foanalysis.report import build_report
from foanalysis.report import build as build_mod


@pytest.fixture
def quick_report(quick_build):
    """The folder of the session's quick report (tests/report/conftest.py)."""
    return quick_build.folder


def test_every_relative_link_resolves(quick_report):
    text = (quick_report / "index.md").read_text()
    for rel in re.findall(r"\]\(((?!#|https?:)[^)]+)\)", text):
        assert (quick_report / rel).is_file(), rel


def test_every_linked_figure_exists(quick_report):
    text = (quick_report / "index.md").read_text()
    links = re.findall(r"!\[([^\]]*)\]\(([^)]+)\)", text)
    assert links, "the report links no figure"
    for caption, rel in links:
        assert caption.strip(), f"figure {rel} has no caption"
        assert (quick_report / rel).is_file() and (quick_report / rel).stat().st_size > 1000, rel


def test_numbers_json_holds_claims_table(quick_report):
    numbers = json.loads((quick_report / "numbers.json").read_text())
    claims = numbers["claims"]
    assert len(claims) >= 5
    from foanalysis.paper.claims import HOLDS, KINDS, VERDICTS

    for c in claims:
        assert set(c) >= {"claim", "paper", "ours", "holds", "verdict", "reason", "kind", "source", "condition"}
        assert c["verdict"] in VERDICTS and c["kind"] in KINDS and c["reason"]
        assert c["holds"] is HOLDS[c["verdict"]]
        if c["verdict"] != "inconclusive":  # only an inconclusive verdict carries a condition
            assert c["condition"] is None
    assert any(c["kind"] == "toolkit" for c in claims) and any(c["kind"] == "paper" for c in claims)
    text = (quick_report / "index.md").read_text()
    claims_part = text.split('<a id="claims"></a>')[1].split('<a id="regenerate"></a>')[0]
    # The claims tables in index.md have one row per claim, numbered as in numbers.json.
    rows = [line for line in claims_part.splitlines() if re.match(r"^\| \d+ \|", line)]
    assert len(rows) == len(claims)
    assert sorted(int(r.split("|")[1]) for r in rows) == list(range(1, len(claims) + 1))
    # the counts in the header are those of the table
    for kind, label in (("paper", "Claims of the paper"), ("toolkit", "Checks of the toolkit's own models")):
        n = sum(c["kind"] == kind for c in claims)
        m = re.search(re.escape(label) + r": (\d+); holds: (\d+); partly: (\d+); does not hold: (\d+); "
                      r"inconclusive: (\d+)", text)
        assert m and int(m.group(1)) == n
        assert [int(m.group(i)) for i in range(2, 6)] == [sum(c["kind"] == kind and c["verdict"] == v for c in claims)
                                                          for v in VERDICTS]


def test_report_cites_the_paper_not_a_path(quick_report):
    text = (quick_report / "index.md").read_text()
    assert "Enhancing Robotic Interaction: A Fractional-Order Impedance Control Strategy" in text
    assert "../shared" not in text and "/work/" not in text


def test_no_float_noise_in_the_text(quick_report):
    text = (quick_report / "index.md").read_text()
    # 0.9500000000000001, 0.30000000000000004: a number rounded to its meaning has no such tail
    assert not re.search(r"\d\.\d*(0000000|9999999)\d", text)


def test_report_numbers_agree_with_the_library(quick_report):
    from foanalysis.paper.comparison import compare_bode
    from foanalysis.report.frequency_section import BAND, ERROR_BAND

    numbers = json.loads((quick_report / "numbers.json").read_text())
    stated = numbers["sections"]["frequency"]["default_alpha_1.3"]["max_error"]["beta_mapped"]["mag_db"]
    import numpy as np

    comp = compare_bode(omega=np.logspace(np.log10(ERROR_BAND[0]), np.log10(ERROR_BAND[1]), 2000), band=BAND)
    # a finer grid can only find an equal or slightly larger maximum
    assert comp.max_error()["beta_mapped"]["mag_db"] == pytest.approx(stated, rel=0.05)


def _fake_section(key, fail=False):
    """A section module that builds instantly (or fails): atomic replacement does not need real ones."""
    import types

    from foanalysis.report.section import Section

    def build(ctx):
        if fail:
            raise RuntimeError("section failed")
        return Section(key=key, title=key, markdown=f"body of {key}\n")

    return types.SimpleNamespace(TITLE=key, build=build)


def test_failure_midway_leaves_previous_report_intact(tmp_path, monkeypatch):
    out = tmp_path / "reports"
    fakes = {"first_section": _fake_section("first"), "second_section": _fake_section("second"),
             "failing_section": _fake_section("failing", fail=True)}
    real_import = __import__("importlib").import_module

    def fake_import(name, *a, **k):
        short = name.rsplit(".", 1)[-1]
        return fakes[short] if short in fakes else real_import(name, *a, **k)

    monkeypatch.setattr("importlib.import_module", fake_import)
    # a previous report (the only kind of folder a report replaces)
    build_report(str(out), quick=True, progress=lambda m: None, sections=["first_section"])
    before = (out / "index.md").read_bytes()
    assert b"body of first" in before
    with pytest.raises(RuntimeError, match="section failed"):
        build_report(str(out), quick=True, progress=lambda m: None,
                     sections=["second_section", "failing_section"])
    assert (out / "index.md").read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["reports"]  # no temporary folder left behind
    # and a complete build does replace it
    build_report(str(out), quick=True, progress=lambda m: None, sections=["second_section"])
    assert b"body of second" in (out / "index.md").read_bytes()
    assert sorted(os.listdir(tmp_path)) == ["reports"]


def test_worker_built_sections_equal_the_in_process_build(tmp_path, quick_build):
    """The CLI builds sections in two worker processes; their figures and numbers are byte for byte
    those of the session's in-process build (deterministic, and independent of where they ran)."""
    out = tmp_path / "r"
    code = main(["report", "--quick", "--out", str(out), "--only", "derivation,stability"])
    assert code == 0
    figures = sorted(os.listdir(out / "figures"))
    assert figures  # the stability section draws its regions
    for f in figures:
        assert (out / "figures" / f).read_bytes() == (quick_build.folder / "figures" / f).read_bytes(), f
    numbers = json.loads((out / "numbers.json").read_text())
    assert set(numbers["sections"]) == {"derivation", "stability"}
    in_process = json.loads((quick_build.folder / "numbers.json").read_text())
    for key, value in numbers["sections"].items():
        assert value == in_process["sections"][key], key


def test_report_bad_section_is_one_line_error(capsys, tmp_path):
    code = main(["report", "--out", str(tmp_path / "r"), "--only", "nope"])
    err = capsys.readouterr().err
    assert code == 2 and "only must name sections" in err and len(err.strip().splitlines()) == 1
    assert build_mod.SECTIONS[0] == "frequency_section"


def test_unwritable_destination_is_one_line_error(capsys):
    code = main(["report", "--quick", "--out", "/proc/no-such-dir/reports"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("foanalysis report: error:") and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("make", ["folder_with_user_files", "file"])
def test_destination_with_user_data_is_refused_and_untouched(tmp_path, make):
    out = tmp_path / "dest"
    if make == "file":
        out.write_text("user data")
    else:
        out.mkdir()
        (out / "keep.txt").write_text("user data")
    from foanalysis.errors import ParameterError

    with pytest.raises(ParameterError, match="out must be"):
        build_report(str(out), quick=True, progress=lambda m: None, sections=["frequency_section"])
    kept = out if make == "file" else out / "keep.txt"
    assert kept.read_text() == "user data"
    assert sorted(os.listdir(tmp_path)) == ["dest"]


def test_quick_reaches_the_full_reports_verdicts_or_marks_them(quick_report):
    """Issue 27 item 7: --quick gives the committed (full) report's verdicts, or says it cannot reach one."""
    from foanalysis.paper.claims import QUICK_UNREACHED

    quick = json.loads((quick_report / "numbers.json").read_text())
    full_path = os.path.join(os.path.dirname(__file__), "..", "..", "reports", "numbers.json")
    with open(full_path) as fh:
        full = {c["key"]: c for c in json.load(fh)["claims"]}
    q = {c["key"]: c for c in quick["claims"]}
    assert set(q) == set(full)  # the same claims
    text = (quick_report / "index.md").read_text()
    marked = 0
    for key, c in q.items():
        if c.get("judged_over_unknowns") is False or key in QUICK_UNREACHED:
            marked += 1
            assert "not judged over the unknowns" in c["reason"] or "quick mode cannot reach" in c["reason"], key
            continue
        assert c["verdict"] == full[key]["verdict"], (key, c["verdict"], full[key]["verdict"])
    assert text.count("(quick: not judged over the unknowns)") + text.count("(quick cannot reach") >= marked
