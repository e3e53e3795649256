"""The results of chapter 6 for one run: comfort, band r.m.s., strokes, flows, power.

:func:`summarize` turns a run's :class:`~activecab.simulation.results.TimeSeries` into the
nested dictionary ``summary.json`` holds per controller (``comfort.aw_z``,
``band_rms.z_1_3hz``, ``stroke.max_abs_mm``, ``flow.mean_total_lpm`` ...). Ride comfort
is evaluated at the operator's seat (:func:`activecab.comfort.evaluate`): the seat point's
acceleration as an accelerometer fixed to the cabin measures it, from the upper frame's
heave, roll and pitch about O, including gravity's component along the tilted axes.
"""

from __future__ import annotations

import numpy as np

from activecab.comfort import evaluate
from activecab.comfort.evaluate import ComfortResult
from activecab.mechanics.kinematics import euler_accelerations
from activecab.params.schema import ParameterSet
from activecab.simulation.results import TimeSeries
from activecab.simulation.units import summary_units

__all__ = ["upper_motion", "lower_motion", "lower_accelerations", "base_horizontal",
           "comfort_of", "summarize",
           "run_warnings", "summary_units", "LPM"]

LPM = 60000.0  # (l/min) per (m^3/s)


def upper_motion(ts: TimeSeries) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Earth-frame heave, roll, pitch of the upper frame and their first two derivatives.

    The accelerations map the logged body rates' derivatives (``v_bz_dot``, ``r_dot``,
    ``p_dot``: the logged trajectory's own, second order, :mod:`activecab.simulation.
    logged`) through the time derivative of eq. 3.9.

    Parameters
    ----------
    ts : TimeSeries
        A run of :mod:`activecab.simulation.cascade`.

    Returns
    -------
    position, velocity, acceleration : ndarray, shape (N, 3)
    """
    phi, theta = ts["phi"], ts["theta"]
    v, r, p = ts["v_bz"], ts["r"], ts["p"]
    c_phi = np.cos(phi)
    vel = np.column_stack([v * c_phi * np.cos(theta), r + np.sin(phi) * np.tan(theta) * p,
                           c_phi * p])
    acc = np.column_stack(euler_accelerations(phi, theta, v, r, p, ts["v_bz_dot"],
                                              ts["r_dot"], ts["p_dot"]))
    return np.column_stack([ts["z_e"], phi, theta]), vel, acc


def lower_motion(ts: TimeSeries) -> tuple[np.ndarray, np.ndarray]:
    """Lower-frame heave, roll, pitch and their rates, (N, 3) each.

    Parameters
    ----------
    ts : TimeSeries
    """
    return (np.column_stack([ts["z_l"], ts["phi_l"], ts["theta_l"]]),
            np.column_stack([ts["z_l_dot"], ts["phi_l_dot"], ts["theta_l_dot"]]))


def lower_accelerations(ts: TimeSeries) -> np.ndarray:
    """Lower-frame heave, roll and pitch accelerations (N, 3), the angular ones
    differentiated from the logged rates.

    Parameters
    ----------
    ts : TimeSeries
    """
    return np.column_stack([ts["z_l_ddot"], np.gradient(ts["phi_l_dot"], ts.t),
                            np.gradient(ts["theta_l_dot"], ts.t)])


def base_horizontal(ts: TimeSeries) -> np.ndarray | None:
    """The lower frame's horizontal acceleration at the mount (a_x, a_y), (N, 2), the seat
    comfort's share of the base's translation; ``None`` for records without it.

    Parameters
    ----------
    ts : TimeSeries
    """
    if "x_l_ddot" not in ts.series:
        return None
    return np.column_stack([ts["x_l_ddot"], ts["y_l_ddot"]])


def comfort_of(ts: TimeSeries, params: ParameterSet) -> ComfortResult:
    """ISO 2631-1 / 2002/44/EC metrics at the seat of one run.

    Parameters
    ----------
    ts : TimeSeries
    params : ParameterSet
        Supplies the seat point, gravity and the daily exposure.
    """
    pos, vel, acc = upper_motion(ts)
    return evaluate(ts.t, pos, vel, acc, params, base=base_horizontal(ts))


SATURATION_WARNING = 0.01  # fraction of the time with a valve saturated worth a warning


def run_warnings(summary: dict, controller: str) -> list[str]:
    """What makes a run's numbers those of hardware beyond its capacity, in words.

    The cylinders striking their end stops (the comfort values then include the impacts)
    and the valves saturated more than 1 % of the time (the force loops could not deliver
    their references).

    Parameters
    ----------
    summary : dict
        The run's summary so far (``stroke`` and, for ``active``, ``force``).
    controller : str
    """
    out = []
    st = summary["stroke"]
    if not st["within_limit"]:
        out.append(f"{controller}: the cylinders struck their end stops (max |stroke| "
                   f"{max(st['max_abs_mm']):.0f} mm of {st['limit_mm']:.0f}); the comfort "
                   "values include the impacts")
    sat = summary.get("force", {}).get("valve_saturated_fraction", 0.0)
    if sat > SATURATION_WARNING:
        out.append(f"{controller}: a valve was saturated {100 * sat:.0f} % of the time; the "
                   "force loops could not deliver their references (valves, flow or "
                   "excitation beyond the design)")
    return out


def _nested(flat: dict) -> dict:
    out: dict = {}
    for key, value in flat.items():
        head, _, tail = key.partition(".")
        out.setdefault(head, {})[tail] = value
    return out


def summarize(ts: TimeSeries, params: ParameterSet, controller: str,
              comfort: ComfortResult | None = None) -> dict:
    """The chapter 6 numbers of one run, nested as in ``summary.json``.

    Parameters
    ----------
    ts : TimeSeries
    params : ParameterSet
    controller : str
        ``active``, ``passive`` or ``locked`` (flows and forces only for ``active``).
    comfort : ComfortResult, optional
        :func:`comfort_of` the run, if already computed.
    """
    comfort = comfort_of(ts, params) if comfort is None else comfort
    out = _nested(comfort.summary())
    mid = 0.5 * params.geometry.stroke
    stroke = np.abs(ts["x_cyl"] - mid)
    out["stroke"] = {"max_abs_mm": (stroke.max(axis=0) * 1e3).tolist(),
                     "rms_mm": (np.sqrt(np.mean((ts["x_cyl"] - mid) ** 2, axis=0))
                                * 1e3).tolist(),
                     "limit_mm": mid * 1e3,
                     "within_limit": bool(stroke.max() < mid)}
    q = ts["q_supply"]
    total = q.sum(axis=1)
    out["flow"] = {"mean_total_lpm": float(total.mean() * LPM),
                   "peak_total_lpm": float(total.max() * LPM),
                   "mean_lpm": (q.mean(axis=0) * LPM).tolist(),
                   "peak_lpm": (q.max(axis=0) * LPM).tolist(),
                   "pump_lpm": [params.hydraulics.pump_flow_min * LPM,
                                params.hydraulics.pump_flow_max * LPM],
                   "above_pump_fraction": float(np.mean(total > params.hydraulics.pump_flow_min))}
    p_s = params.hydraulics.P_s
    out["power"] = {"mean_supply_kw": float(p_s * total.mean() / 1e3),
                    "peak_supply_kw": float(p_s * total.max() / 1e3)}
    if controller == "active":
        err = ts["force"] - ts["force_ref"]
        out["force"] = {"rms_tracking_error_n": np.sqrt(np.mean(err**2, axis=0)).tolist(),
                        "peak_n": np.abs(ts["force"]).max(axis=0).tolist(),
                        "valve_saturated_fraction": float(np.mean(
                            np.abs(ts["u_valve"]) >= 0.999 * params.hydraulics.U_max))}
    out["warnings"] = run_warnings(out, controller)
    pos, _, _ = upper_motion(ts)
    low, _ = lower_motion(ts)
    out["motion"] = {"rms_upper": {"heave_mm": float(pos[:, 0].std() * 1e3),
                                   "roll_deg": float(np.degrees(pos[:, 1].std())),
                                   "pitch_deg": float(np.degrees(pos[:, 2].std()))},
                     "rms_lower": {"heave_mm": float(low[:, 0].std() * 1e3),
                                   "roll_deg": float(np.degrees(low[:, 1].std())),
                                   "pitch_deg": float(np.degrees(low[:, 2].std()))}}
    return out
