"""Issue 28, "Smaller": ``bode SYSTEM`` with a bad ``--order`` or ``--band`` exits 2 in one line, as the
paper mode does (it used to exit 0 with a note and no approximation)."""
import pytest

SYSTEM = "1/(s^0.5+1)"


@pytest.mark.parametrize("extra,match", [
    (["--order", "0"], r"order must be an integer in \[1, (50|200)\], got 0"),
    (["--order", "51"], r"order must be an integer in \[1, 50\], got 51"),
    (["--band", "1", "1"], r"band \(wb, wh\) must have wb < wh, got wb=1 >= wh=1"),
    (["--band", "1,1"], r"band \(wb, wh\) must have wb < wh, got wb=1 >= wh=1"),
    (["--band", "10", "1"], r"band \(wb, wh\) must have wb < wh, got wb=10 >= wh=1"),
    (["--band", "0", "1"], r"wb must be in \(0, inf\), got 0"),
    (["--band", "-1", "1"], r"wb must be in \(0, inf\), got -1"),
    (["--band", "1", "-5"], r"wh must be in \(0, inf\), got -5"),
    (["--band", "1,10,100"], r"band must be two numbers WB WH \(or WB,WH\).*'1,10,100'"),
])
@pytest.mark.parametrize("system", [[SYSTEM], []], ids=["system", "paper"])
def test_bad_band_or_order_is_one_line_exit_2(run_cli, extra, match, system):
    if not system and extra[0] == "--order" and extra[1] == "51":
        pytest.skip("the paper mode takes N up to 200")
    code, out, err = run_cli(["bode", *system, *extra, "--no-plot"])
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    import re

    assert re.search(match, lines[0]), lines[0]


def test_band_as_one_comma_pair_is_the_same_band(run_cli):
    import json

    a = run_cli(["bode", SYSTEM, "--band", "0.01,100", "--order", "3", "--points", "20", "--no-plot", "--json"])
    b = run_cli(["bode", SYSTEM, "--band", "0.01", "100", "--order", "3", "--points", "20", "--no-plot", "--json"])
    assert a[0] == b[0] == 0
    doc = json.loads(a[1])
    assert doc == json.loads(b[1])
    assert doc["approximations"]["oustaloup"]["band"] == [0.01, 100.0]
    assert doc["approximations"]["oustaloup"]["order"] == 3
