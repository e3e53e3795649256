"""The main job from a script: the three variants on one scenario, their numbers and files.

    python examples/simulate.py [OUT] [--no-report]     # default OUT: out/example

What ``activecab simulate --params examples/params_template.toml --scenario
examples/scenario.toml --out OUT`` does, from Python: the locked, passive and active
suspension on the same synthetic forest track, the comfort table with units, a look at the
time series through xarray and pandas, and the output folder (summary.json, the NetCDF time
series, flows.parquet and report.html). ``ACTIVECAB_EXAMPLE_DURATION`` sets the simulated
seconds (default 20; the tests run it short).
"""

import os
import sys
from pathlib import Path

import activecab

HERE = Path(__file__).resolve().parent
DURATION = float(os.environ.get("ACTIVECAB_EXAMPLE_DURATION", "20"))
ARGS = [a for a in sys.argv[1:] if a != "--no-report"]
OUT = Path(ARGS[0]) if ARGS else Path("out/example")
REPORT = "--no-report" not in sys.argv

params = activecab.load_params(HERE / "params_template.toml")  # the defaults, named
result = activecab.simulate(params, scenario=HERE / "scenario.toml", duration=DURATION,
                            progress=True)
print(result)
print(result.table().to_string(float_format=lambda v: f"{v:.4g}"))

active = result["active"]
print(f"\nseat a_w,z: {active.summary['comfort']['aw_z']:.3f} {active.units['comfort.aw_z']}"
      f" ({active.summary['comfort']['a8_verdict']})")
ds = active.to_xarray()  # time x cylinder, units as attributes
stroke_mm = 1e3 * abs(ds["x_cyl"] - 0.5 * params.geometry.stroke).max("time")
for corner, value in zip(ds["corner"].values, stroke_mm.values):
    print(f"max |stroke| {corner}: {value:.1f} mm")
df = active.to_pandas()  # one column per series and cylinder
print(f"peak supply flow of cylinder 1: {df['q_supply_1'].max() * 6e4:.1f} l/min "
      f"(series in {df.attrs['units']['q_supply_1']})")

result.save(OUT, report=REPORT)
print(f"wrote {OUT}/summary.json, locked.nc, passive.nc, active.nc, flows.parquet"
      + (", report.html" if REPORT else ""))
