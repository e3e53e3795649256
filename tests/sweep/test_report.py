"""The sweep's report from synthetic rows: display units, seeds as categories, the Pareto
front over designs with the seeds aggregated, the directive's verdicts."""

import re

import numpy as np
import pytest

from activecab.sweep.labels import design_key, input_label, is_categorical, output_label
from activecab.sweep.report import designs, write_sweep_report
from sweep.sweep_rows import OUTPUTS
from sweep.sweep_rows import rows as _rows
from sweep.sweep_rows import spec as _spec


def test_labels_in_display_units_and_seeds_as_categories():
    assert input_label("hydraulics.P_s") == ("hydraulics.P_s (bar)", "bar", 1e-5)
    assert input_label("cabin.mass").text == "cabin.mass (kg)"
    assert output_label("active.stroke.max_abs_mm[1]").unit == "mm"
    assert output_label("active.flow.peak_total_lpm").unit == "l/min"
    assert is_categorical("scenario.seed", [0, 1, 2])
    assert not is_categorical("cabin.mass", [1500.0, 1900.0])
    assert is_categorical("control.law", ["thesis", "lqg"])
    a = {"cabin.mass": 1500.0, "scenario.seed": 0}
    assert design_key(a) == design_key(dict(a, **{"scenario.seed": 2}))


def test_designs_aggregate_the_seeds():
    cols = ("active.comfort.a8", "active.stroke.max_abs_mm", "active.flow.peak_total_lpm")
    groups = designs(_rows(), cols)
    assert len(groups) == 4 and all(len(g["points"]) == 3 for g in groups)
    g = groups[0]
    assert g["mean"][0] == pytest.approx(np.mean([r["outputs"][cols[0]] for r in g["rows"]]))
    assert g["low"][0] < g["mean"][0] < g["high"][0]


def test_report_has_units_categories_designs_and_verdicts(tmp_path):
    html = write_sweep_report(tmp_path / "r.html", _spec(), _rows()).read_text()
    assert "hydraulics.P_s (bar)" in html
    assert "mean over its 3 seeds" in html
    table = html[html.index("Pareto designs"):]
    rows = re.findall(r"<tr><td>([^<]*)</td>", table)
    assert rows and all(r.count(",") == 2 for r in rows)  # three seeds' points per design
    assert "scenario.seed" not in table.split("</thead>")[0]  # a seed is no design input
    assert "150" in table and "15000000" not in table        # bar, not Pa
    assert "directive, active (worst seed)" in table and "above action" in table
    assert "class='wide'" in html                             # tables scroll, not overflow


def test_a8_without_the_daily_vdv_says_so(tmp_path):
    outputs = [o for o in OUTPUTS if "vdv" not in o]
    html = write_sweep_report(tmp_path / "r.html", _spec(outputs), _rows()).read_text()
    assert "not among the outputs" in html and "worse of the two" in html
