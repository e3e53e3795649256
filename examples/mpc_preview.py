"""MPC with and without terrain preview, beside the thesis' law and LQG, on one drive.

The MPC (:mod:`activecab.control.mpc`) is a Python outer-loop controller: it runs in the
simulation through the :class:`activecab.OuterController` protocol, solving its QP (DAQP)
at every outer sample; its forces act from the next sample on. The previews
(:mod:`activecab.control.preview`) give it the lower frame's motion over its horizon: the
drive itself (perfect), or a look-ahead sensor 3 m ahead with 0.1 s latency and noise::

    python examples/mpc_preview.py            # forest track, 1 m/s, 60 s
    ACTIVECAB_EXAMPLE_SPEED=2 python examples/mpc_preview.py

Last, the MPC with perfect preview on ``examples/lqg_tuned.toml`` (its 40 Hz force loops,
which keep the transmissibility below 1 up to 10 Hz) with the force loops scheduled on the
chamber volumes (``control.force_loop_schedule``, :mod:`activecab.control.volume_schedule`)
and the Kalman estimator: the configuration that runs 2 m/s without a strike.
"""

import os
from pathlib import Path

import activecab
from activecab import excitation
from activecab.control.mpc import MpcController
from activecab.control.preview import PerfectPreview, SensorPreview
from activecab.params import from_mapping
from activecab.simulation.cascade import Settings

duration = float(os.environ.get("ACTIVECAB_EXAMPLE_DURATION", "60"))
speed = float(os.environ.get("ACTIVECAB_EXAMPLE_SPEED", "1.0"))
p = activecab.load_params("cabin")
motion = excitation.build(p, duration=duration, speed=speed, seed=0)
laws = {
    "thesis": "thesis",
    "lqg": "lqg",
    "mpc, no preview": MpcController(p),
    "mpc, perfect preview": MpcController(p, PerfectPreview(motion)),
    "mpc, sensor preview": MpcController(p, SensorPreview(motion, speed=speed)),
}
print(f"{motion.label}, {duration:g} s; A(8) and daily VDV at the seat with their verdicts")
for label, law in laws.items():
    r = activecab.simulate(p, excitation=motion, seed=0, variants=["active"], law=law)
    c = r["active"].summary["comfort"]
    extra = ""
    if isinstance(law, MpcController):
        rep = r.summary["law"]["report"]
        extra = (f", solve p99 {rep['solve_p99_ms']:.2f} ms, {rep['fallbacks']} fallbacks, "
                 f"max slack {rep['max_slack_mm']:.1f} mm")
    print(f"{label:<22} A(8) {c['a8']:.3f} m/s^2 ({c['a8_verdict']}), daily VDV "
          f"{c['vdv_day']:.2f} m/s^1.75 ({c['vdv_verdict']}), max stroke "
          f"{max(r['active'].summary['stroke']['max_abs_mm']):.0f} mm{extra}")

tuned = activecab.load_params(Path(__file__).with_name("lqg_tuned.toml"))
data = tuned.model_dump()
scheduled = from_mapping({**data, "name": f"{tuned.name}-scheduled",
                          "control": {**data["control"], "force_loop_schedule": True}})
law = MpcController(scheduled, PerfectPreview(motion))
r = activecab.simulate(scheduled, excitation=motion, seed=0, variants=["active"], law=law,
                       settings=Settings(estimator="kalman"))
c = r["active"].summary["comfort"]
print(f"{'mpc, perfect, tuned':<22} A(8) {c['a8']:.3f} m/s^2 ({c['a8_verdict']}), daily VDV "
      f"{c['vdv_day']:.2f} m/s^1.75 ({c['vdv_verdict']}), max stroke "
      f"{max(r['active'].summary['stroke']['max_abs_mm']):.0f} mm ({scheduled.name}, "
      "scheduled force loops, Kalman estimator)")
