"""Synthetic rows of a sweep (no cluster), for the report's tests: P_s and mass on a
grid, three terrain seeds each."""

from activecab.sweep.spec import parse_spec

OUTPUTS = ["active.comfort.a8", "active.comfort.vdv_day", "active.stroke.max_abs_mm",
           "active.flow.peak_total_lpm"]


def spec(outputs=OUTPUTS):
    return parse_spec({"sweep": {"controllers": ["active"], "outputs": outputs},
                       "parameters": {"hydraulics.P_s": [150e5, 210e5],
                                      "cabin.mass": [1500.0, 1900.0],
                                      "scenario.seed": [0, 1, 2]}}, "s.toml")


def rows():
    rows, i = [], 0
    for ps in (150e5, 210e5):
        for mass in (1500.0, 1900.0):
            for seed in (0, 1, 2):
                a8 = 0.3 + 1e-8 * (ps - 150e5) * (1 if mass > 1600 else -1) + 0.05 * seed
                rows.append({"index": i, "error": None,
                             "inputs": {"hydraulics.P_s": ps, "cabin.mass": mass,
                                        "scenario.seed": seed},
                             "outputs": {"active.comfort.a8": a8,
                                         "active.comfort.vdv_day": 8.0 + seed,
                                         "active.stroke.max_abs_mm": 50.0 + 0.01 * mass,
                                         "active.flow.peak_total_lpm": 100.0 + ps / 1e6}})
                i += 1
    return rows
