"""``activecab hydraulics --json --out``: keys, figures, provenance."""

import json

from activecab.cli import main


def test_json_keys_and_figures(tmp_path, capsys):
    assert main(["hydraulics", "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("force_loop", "force_loop_thesis"):
        fl = data[key]
        assert {"lambda_s", "bandwidth_hz", "tracking"} <= fl.keys()
        assert [t["freq_hz"] for t in fl["tracking"]] == [1.0, 2.0]
        for t in fl["tracking"]:
            assert {"freq_hz", "gain", "phase_deg", "max_abs_voltage_v"} <= t.keys()
    assert data["force_loop_thesis"]["lambda_s"] == 0.012
    rows = data["flow_demand"]
    assert rows[0]["freq_hz"] == 0.5 and rows[-1]["freq_hz"] == 5.0
    assert {"freq_hz", "peak_extend_lpm", "peak_retract_lpm"} <= rows[0].keys()
    assert data["linearisation"]["step_error_small"] < 0.01
    assert data["params"] == "cabin" and data["model"]
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(pngs) == len(data["figures"]) >= 10
    assert not list(tmp_path.glob(".*"))   # no temporary left behind


def test_unwritable_out_is_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["hydraulics", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("activecab: error: --out") and len(err.strip().splitlines()) == 1


def test_text_output_has_units_and_sensible_digits(capsys):
    assert main(["hydraulics"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if "valve corner" in x)
    assert "{" not in line and "order1" not in line
    assert "first-order" in line and "second-order" in line and line.endswith(" Hz")
    import re
    assert all(len(n.partition(".")[2]) <= 1 for n in re.findall(r"\d+\.\d+", line))


def _significant(number: str) -> int:
    """Significant digits of a printed number (``0.0178`` 3, ``1012.9`` 5, ``2.0e-10`` 2)."""
    mantissa = number.lower().partition("e")[0].lstrip("+-")
    digits = mantissa.replace(".", "").lstrip("0")
    if "." not in mantissa:
        digits = digits.rstrip("0") or "0"  # 600 or 220 are whole numbers, not 3 digits
    return len(digits)


def test_no_printed_number_has_more_than_four_significant_digits(capsys):
    import re
    assert main(["hydraulics"]) == 0
    out = capsys.readouterr().out
    numbers = re.findall(r"(?<![\w.])[-+]?\d+\.\d+(?:e[-+]?\d+)?|(?<![\w.])\d+e[-+]?\d+", out)
    assert len(numbers) > 30  # the check sees the lines' numbers
    too_long = [n for n in numbers if _significant(n) > 4]
    assert not too_long, too_long
    assert _significant("1012.9") == 5 and _significant("0.0178") == 3
    assert "FD error" not in out and "relative error" in out
