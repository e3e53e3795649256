"""The hydraulic studies of thesis chapter 5, each returning data (never printing).

- :func:`valve_response` (fig. 5.3), :func:`end_stop_response` (figs. 5.7-5.8),
- :func:`bulk_modulus_bode` (fig. 5.9), :func:`linearisation_check` (figs. 5.11-5.14),
- :func:`real_valve_comparison` (5.5.1-5.5.2, figs. 5.17, 5.19-5.20),
- :func:`force_loop` (5.6, figs. 5.23-5.27), :func:`flow_demand` (5.5.3, fig. 5.21),
- :func:`convergence` (the integrator's step-size check), and :func:`run_all`.

One-cylinder set-up throughout (5.3.5): the cylinder carries a quarter of the suspended
mass against its weight, starting at rest at mid-stroke. A sine force reference
F_e + F0 sin(wt) switched on at once would push the free mass away at the mean velocity
F0/(m w), so the closed-loop runs ramp the amplitude in over two periods
(:func:`sine_reference`); gains are fitted over the last full period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control
import numpy as np
from scipy.integrate import solve_ivp

from activecab.control.force import (ImcDesign, bandwidth_hz, closed_loop, design_imc,
                                     filter_bandwidth_hz, new_controller_state,
                                     run_force_loops)
from activecab.hydraulics.linear import linearize, quarter_load
from activecab.hydraulics.real_valve import real_valve_cd, rated_flow, real_flow
from activecab.hydraulics.simplified import Simp, simplified_rhs
from activecab.hydraulics.single import (Load, Log, One, load_array, new_work, rest_state,
                                         simulate_open_loop)
from activecab.hydraulics.valve import valve_tf
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.params.schema import ParameterSet

__all__ = ["LPM", "Series", "ValveResponse", "EndStopResponse", "BodeComparison",
           "StepComparison", "LinearisationCheck", "RealValveComparison", "Tracking",
           "ForceLoop", "FlowRow", "Convergence", "HydraulicsReport", "valve_response",
           "end_stop_response", "bulk_modulus_bode", "linearisation_check",
           "real_valve_comparison", "force_loop", "flow_demand", "convergence", "run_all",
           "sine_reference", "run_closed_loop"]

LPM = 60000.0  # (l/min) per (m^3/s), for printing only

DT_DEFAULT = 1.0e-4      # integration step (s), see convergence()
# the ROS2 Jacobian is refreshed once per controller sample (every n_sub steps)


@dataclass
class Series:
    """A time series: time (s) and named columns (SI)."""

    t: np.ndarray
    data: dict[str, np.ndarray]


@dataclass
class ValveResponse:
    freq_hz: np.ndarray
    mag_db: dict[str, np.ndarray]
    phase_deg: dict[str, np.ndarray]
    corner_hz: dict[str, float]


@dataclass
class EndStopResponse:
    run: Series
    t_reverse: float            # time the command reverses (s)
    max_overshoot_m: float      # largest excursion beyond [0, stroke] (m)
    v_at_stop_max: float        # largest |v| while resting at a stop (m/s)
    leave_delay_s: float        # time from the command reversal to leaving the stop (s)


@dataclass
class BodeComparison:
    freq_hz: np.ndarray
    mag_db: dict[str, np.ndarray]
    phase_deg: dict[str, np.ndarray]
    resonance_hz: dict[str, float]


@dataclass
class StepComparison:
    step_v: float
    t: np.ndarray
    p_l_simplified: np.ndarray
    p_l_linear: np.ndarray
    v_simplified: np.ndarray
    v_linear: np.ndarray
    error_p_l: float            # max |linear - simplified| / max |simplified deviation|
    error_v: float


@dataclass
class LinearisationCheck:
    point: dict
    coefficients: dict
    small: StepComparison
    large: StepComparison
    fd_max_rel_error: float     # analytic vs finite-difference Jacobian


@dataclass
class RealValveComparison:
    cd: float
    rated_flow_lpm: float
    opening_m: np.ndarray
    flow_lpm: np.ndarray        # one landing at the rated drop, fig. 5.17
    ideal: Series
    real: Series
    max_diff: dict[str, float]  # per column, max |real - ideal|


@dataclass
class Tracking:
    freq_hz: float
    amplitude_n: float
    gain: float
    phase_deg: float
    max_abs_voltage_v: float
    run: Series


@dataclass
class ForceLoop:
    lam: float
    order: int
    ts: float
    bandwidth_hz: float             # sampled linear loop with the valve
    bandwidth_model_hz: float       # sampled loop, plant = process model
    filter_bandwidth_hz: float      # Gf alone
    stable: bool
    max_pole_radius: float
    tracking: list[Tracking]
    gain_at_bandwidth_nonlinear: float  # nonlinear model's gain at bandwidth_hz (~0.707)
    bode_freq_hz: np.ndarray
    bode_mag_db: np.ndarray
    bode_phase_deg: np.ndarray


@dataclass
class FlowRow:
    freq_hz: float
    peak_extend_lpm: float
    peak_retract_lpm: float
    kinematic_extend_lpm: float     # A_A F0 / |d + j m w|: flow if tracked perfectly
    hit_end_stop: bool
    saturated_fraction: float       # fraction of samples with |U| = U_max


@dataclass
class Convergence:
    dt: float
    dt_ref: float
    max_force_diff_rel: float       # max |F(dt) - F(dt_ref)| / F0
    max_x_diff_m: float


@dataclass
class HydraulicsReport:
    params: str
    base: str
    model: str
    mass_kg: float
    valve: ValveResponse
    end_stop: EndStopResponse
    bulk: BodeComparison
    linearisation: LinearisationCheck
    real_valve: RealValveComparison
    force_loop: ForceLoop
    force_loop_thesis: ForceLoop
    flow_demand: list[FlowRow]
    flow_total_peak_lpm: float
    pump_lpm: tuple[float, float]
    convergence: Convergence
    notes: list[str] = field(default_factory=list)


def _bode(sys, f):
    resp = np.squeeze(sys(2j * math.pi * f))
    return 20 * np.log10(np.abs(resp)), np.unwrap(np.angle(resp)) * 180 / math.pi


def valve_response(params: ParameterSet) -> ValveResponse:
    """Unit-gain frequency responses of the first- and second-order spool models (fig. 5.3)."""
    f = np.geomspace(1.0, 500.0, 400)
    mag, ph, corner = {}, {}, {}
    for order in (1, 2):
        g = valve_tf(params, order=order, unit_gain=True)
        mag[f"order{order}"], ph[f"order{order}"] = _bode(g, f)
        corner[f"order{order}"] = bandwidth_hz(g)
    return ValveResponse(freq_hz=f, mag_db=mag, phase_deg=ph, corner_hz=corner)


def _arrays(params, law=0):
    return cylinder_array(params), hydraulics_array(params, law)


def _open_loop(params, y, u_seq, dt=DT_DEFAULT, law=0, mass=None):
    m, f_e = quarter_load(params) if mass is None else (mass, mass * params.environment.g)
    c, h = _arrays(params, law)
    ts = params.control.inner_ts
    n_sub = max(1, round(ts / dt))
    log = np.zeros((u_seq.size, Log.SIZE))
    simulate_open_loop(y, np.ascontiguousarray(u_seq, float), n_sub, ts / n_sub, c, h,
                       load_array(m, f_e), new_work(), log, n_sub)
    t = np.arange(u_seq.size) * ts
    return Series(t=t, data={k.name.lower(): log[:, k].copy() for k in Log if k is not Log.SIZE})


def end_stop_response(params: ParameterSet, u_step: float = 3.0, t_reverse: float = 0.8,
                      t_end: float = 1.6) -> EndStopResponse:
    """Open-loop step into the upper end stop, then reversed (figs. 5.7-5.8).

    The command ``u_step`` (V) drives the piston from mid-stroke into the stop; at
    ``t_reverse`` it is reversed. The piston must stop at the stroke with zero velocity,
    and leave it as soon as the pressures reverse the net force (no wind-up).

    Parameters
    ----------
    params : ParameterSet
    u_step : float
        Command (V).
    t_reverse : float
        Time of the reversal (s).
    t_end : float
        Duration (s).
    """
    ts = params.control.inner_ts
    n = int(round(t_end / ts))
    t = np.arange(n) * ts
    u = np.where(t < t_reverse, u_step, -u_step)
    m = quarter_load(params)[0]
    run = _open_loop(params, rest_state(params, m), u)
    x, v = run.data["x"], run.data["v"]
    stroke = params.geometry.stroke
    over = float(max(np.max(x - stroke), np.max(-x), 0.0))
    at_stop = (x >= stroke - 1e-12) | (x <= 1e-12)
    v_stop = float(np.max(np.abs(v[at_stop]))) if at_stop.any() else 0.0
    after = np.nonzero((t >= t_reverse) & (x < stroke - 1e-9))[0]
    delay = float(t[after[0]] - t_reverse) if after.size else float("inf")
    return EndStopResponse(run=run, t_reverse=t_reverse, max_overshoot_m=over,
                           v_at_stop_max=v_stop, leave_delay_s=delay)


def bulk_modulus_bode(params: ParameterSet, betas=(1.0e9, 1.0e12)) -> BodeComparison:
    """Bode plots of the linearised plant U -> F for two bulk moduli (fig. 5.9).

    Parameters
    ----------
    params : ParameterSet
    betas : sequence of float
        Bulk moduli (Pa).
    """
    f = np.geomspace(0.1, 2000.0, 600)
    mag, ph, res = {}, {}, {}
    for beta in betas:
        lin = linearize(params, beta=beta)
        key = f"beta={beta:.0e}"
        mag[key], ph[key] = _bode(lin.tf, f)
        res[key] = lin.hydraulic_frequency_hz
    return BodeComparison(freq_hz=f, mag_db=mag, phase_deg=ph, resonance_hz=res)


def _step_compare(params, lin, step_v, t_end):
    c, h = _arrays(params)
    op = lin.point
    load = load_array(op.mass, op.f_ext)
    y0 = np.array([op.x, 0.0, op.p_l])
    u = op.u + step_v

    def f(_t, y):
        out = np.zeros(Simp.SIZE)
        simplified_rhs(y, u, c, h, load, out)
        return out

    t = np.linspace(0.0, t_end, 1001)
    sol = solve_ivp(f, (0.0, t_end), y0, method="LSODA", t_eval=t, rtol=1e-9,
                    atol=[1e-12, 1e-12, 1e-3], max_step=1e-3)
    resp = control.forced_response(lin.ss_full, T=t, U=np.full_like(t, step_v))
    v_lin, pl_lin = resp.outputs[0], resp.outputs[1] + op.p_l
    v_s, pl_s = sol.y[Simp.V], sol.y[Simp.P_L]
    e_p = float(np.max(np.abs(pl_lin - pl_s)) / max(np.max(np.abs(pl_s - op.p_l)), 1e-30))
    e_v = float(np.max(np.abs(v_lin - v_s)) / max(np.max(np.abs(v_s)), 1e-30))
    return StepComparison(step_v=step_v, t=t, p_l_simplified=pl_s, p_l_linear=pl_lin,
                          v_simplified=v_s, v_linear=v_lin, error_p_l=e_p, error_v=e_v)


def linearisation_check(params: ParameterSet, small: float = 0.001, large: float = 0.5,
                        t_end: float = 0.5) -> LinearisationCheck:
    """Steps of the simplified vs the linearised model (figs. 5.11-5.14).

    5.4.5's text gives 0.5 V for the large step (and "500 times larger"), its figure
    captions 0.05 V; we use 0.5 V. Errors are the largest deviation of the linear response
    from the simplified one relative to the simplified response's largest deviation from
    the operating point.

    Parameters
    ----------
    params : ParameterSet
    small, large : float
        Step sizes (V).
    t_end : float
        Duration (s).
    """
    from activecab.hydraulics.linear import finite_difference_jacobian

    lin = linearize(params)
    a_fd, b_fd = finite_difference_jacobian(params, lin.point)
    scale = np.abs(np.hstack([lin.A, lin.B])) + 1e-300
    fd_err = float(np.max(np.abs(np.hstack([a_fd, b_fd]) - np.hstack([lin.A, lin.B]))
                          / scale))
    op = lin.point
    return LinearisationCheck(
        point={"x_m": op.x, "u_v": op.u, "p_l_pa": op.p_l, "mass_kg": op.mass,
               "f_ext_n": op.f_ext},
        coefficients={k: float(v) for k, v in lin.coefficients.items()},
        small=_step_compare(params, lin, small, t_end),
        large=_step_compare(params, lin, large, t_end), fd_max_rel_error=fd_err)


def real_valve_comparison(params: ParameterSet, amplitude_v: float = 1.0,
                          freq_hz: float = 1.0, t_end: float = 2.0) -> RealValveComparison:
    """The 5.5.1 valve: calibration (fig. 5.17) and the open-loop comparison of 5.5.2.

    Both models start at rest at mid-stroke carrying the quarter mass and see the same
    sine command.

    Parameters
    ----------
    params : ParameterSet
    amplitude_v : float
        Sine command amplitude (V).
    freq_hz : float
        Its frequency (Hz).
    t_end : float
        Duration (s).
    """
    hy = params.hydraulics
    _, h_real = _arrays(params, law=1)
    opening = np.linspace(0.0, hy.x_v_max, 41)
    flow = np.array([real_flow(xv, hy.real_valve_dp_rated, h_real) for xv in opening]) * LPM
    ts = params.control.inner_ts
    t = np.arange(int(round(t_end / ts))) * ts
    u = amplitude_v * np.sin(2 * math.pi * freq_hz * t)
    m = quarter_load(params)[0]
    ideal = _open_loop(params, rest_state(params, m), u, law=0)
    real = _open_loop(params, rest_state(params, m), u, law=1)
    diff = {k: float(np.max(np.abs(real.data[k] - ideal.data[k])))
            for k in ("x", "v", "pa", "pb", "force")}
    return RealValveComparison(cd=real_valve_cd(params), rated_flow_lpm=rated_flow(params) * LPM,
                               opening_m=opening * hy.real_valve_x_max / hy.x_v_max,
                               flow_lpm=flow, ideal=ideal, real=real, max_diff=diff)


def sine_reference(f_e: float, f0: float, freq_hz: float, t: np.ndarray,
                   ramp_periods: float) -> np.ndarray:
    """F_e + F0 w(t) sin(2 pi f t) with the raised-cosine ramp w over ``ramp_periods``.

    A sine force on a free mass from rest would push it off at the mean velocity
    F0 / (m w); the slow ramp leaves a residual of order (w T_ramp)^-2 of that, so the
    mass oscillates about its start instead of drifting into a stop.

    Parameters
    ----------
    f_e : float
        Static force (N).
    f0 : float
        Amplitude (N).
    freq_hz : float
        Frequency (Hz).
    t : ndarray
        Sample times (s).
    ramp_periods : float
        Length of the ramp in periods.
    """
    t_r = ramp_periods / freq_hz
    env = np.where(t < t_r, 0.5 * (1 - np.cos(math.pi * np.clip(t / max(t_r, 1e-12), 0, 1))),
                   1.0)
    return f_e + f0 * env * np.sin(2 * math.pi * freq_hz * t)


def run_closed_loop(params: ParameterSet, design: ImcDesign, f0: float, freq_hz: float,
                    periods: float, mass: float | None = None, dt: float = DT_DEFAULT,
                    law: int = 0, ramp_periods: float = 2.0) -> Series:
    """One cylinder under the force loop tracking F_e + F0 sin(2 pi f t).

    Starts at rest at mid-stroke carrying the mass (:func:`rest_state`), the amplitude
    ramped in over ``ramp_periods`` (:func:`sine_reference`), then ``periods`` full
    periods.

    Parameters
    ----------
    params : ParameterSet
    design : ImcDesign
    f0 : float
        Force amplitude (N).
    freq_hz : float
        Frequency (Hz).
    periods : float
        Full-amplitude periods after the ramp.
    mass : float, optional
        Carried mass (kg); default a quarter of the suspended mass.
    dt : float
        Integration step (s).
    law : int
        Flow law (0 orifice law, 1 the 5.5.1 valve).
    ramp_periods : float
        Ramp length in periods.
    """
    m = quarter_load(params)[0] if mass is None else mass
    f_e = m * params.environment.g
    c, h = _arrays(params, law)
    ts = design.ts
    n = int(round((periods + ramp_periods) / freq_hz / ts))
    t = np.arange(n) * ts
    ref = sine_reference(f_e, f0, freq_hz, t, ramp_periods).reshape(n, 1)
    y = rest_state(params, m).reshape(1, One.SIZE)
    cs = new_controller_state(design, 1)
    n_sub = max(1, round(ts / dt))
    log = np.zeros((n, 1, Log.SIZE))
    run_force_loops(y, design.packed, cs, ref, n_sub, ts / n_sub, c, h,
                    load_array(m, f_e).reshape(1, Load.SIZE), new_work()[None],
                    log, n_sub)
    data = {k.name.lower(): log[:, 0, k].copy() for k in Log if k is not Log.SIZE}
    data["ref"] = ref[:, 0]
    return Series(t=t, data=data)


def _fit(t, y, w):
    """Complex amplitude of the sine at w in y (least squares with a constant)."""
    a = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    s, co, _ = np.linalg.lstsq(a, y, rcond=None)[0]
    return complex(s, co)


def _tracking(params, design, f0, freq_hz, periods=2.0, dt=DT_DEFAULT) -> Tracking:
    run = run_closed_loop(params, design, f0, freq_hz, periods, dt=dt)
    w = 2 * math.pi * freq_hz
    n_last = int(round(1.0 / freq_hz / design.ts))
    t, f, r = run.t[-n_last:], run.data["force"][-n_last:], run.data["ref"][-n_last:]
    g = _fit(t, f, w) / _fit(t, r, w)
    return Tracking(freq_hz=freq_hz, amplitude_n=f0, gain=abs(g),
                    phase_deg=math.degrees(np.angle(g)),
                    max_abs_voltage_v=float(np.max(np.abs(run.data["u"]))), run=run)


def force_loop(params: ParameterSet, lam: float | None = None,
               freqs_hz=(1.0, 2.0), amplitude: float | None = None) -> ForceLoop:
    """Design the IMC loop with ``lam`` (default :func:`activecab.control.force.default_lambda`), measure its
    bandwidth and its tracking on the nonlinear one-cylinder model (figs. 5.23-5.27).

    The bandwidth is that of the sampled linear loop with the valve
    (:func:`~activecab.control.force.closed_loop`); ``gain_at_bandwidth_nonlinear`` checks
    it on the nonlinear model with a sine of a quarter of the tracking amplitude.

    Parameters
    ----------
    params : ParameterSet
    lam : float, optional
        Filter time constant (s).
    freqs_hz : sequence of float
        Tracking test frequencies (Hz).
    amplitude : float, optional
        Force amplitude (N); default ``control.tracking_amplitude``.
    """
    design = design_imc(params, lam=lam)
    amp = params.control.tracking_amplitude if amplitude is None else amplitude
    t_cl = closed_loop(design, params, with_valve=True)
    t_model = closed_loop(design, params, with_valve=False)
    poles = t_cl.poles()
    bw = bandwidth_hz(t_cl)
    # cross-check on the nonlinear model: a small sine at the linear loop's bandwidth
    check = _tracking(params, design, 0.25 * amp, bw, periods=4.0)
    f = np.geomspace(0.1, 0.999 / (2 * design.ts), 400)
    resp = np.squeeze(t_cl(np.exp(2j * math.pi * f * design.ts)))
    return ForceLoop(
        lam=design.lam, order=design.order, ts=design.ts, bandwidth_hz=bw,
        bandwidth_model_hz=bandwidth_hz(t_model),
        filter_bandwidth_hz=filter_bandwidth_hz(design.lam, design.order),
        stable=bool(np.all(np.abs(poles) < 1.0)), max_pole_radius=float(np.max(np.abs(poles))),
        tracking=[_tracking(params, design, amp, fr) for fr in freqs_hz],
        gain_at_bandwidth_nonlinear=check.gain,
        bode_freq_hz=f, bode_mag_db=20 * np.log10(np.abs(resp)),
        bode_phase_deg=np.unwrap(np.angle(resp)) * 180 / math.pi)


def flow_demand(params: ParameterSet, freqs_hz=(0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5,
                                                  5.0), periods: float = 1.0,
                lam: float | None = None) -> list[FlowRow]:
    """Peak supply flow of one cylinder under the force loop, F0 = ``control.flow_study_force``
    sine references (5.5.3, fig. 5.21).

    Extension flow is the flow P->A, retraction flow P->B (what the pump supplies), the
    peak over the ``periods`` full-amplitude periods after a one-period ramp (the thesis
    reads one cycle). ``hit_end_stop`` flags the frequencies where the stroke, not the
    valve or the loop, ended the motion.

    Parameters
    ----------
    params : ParameterSet
    freqs_hz : sequence of float
        Reference frequencies (Hz).
    periods : float
        Full-amplitude periods simulated.
    lam : float, optional
        Filter time constant (s).
    """
    design = design_imc(params, lam=lam)
    f0 = params.control.flow_study_force
    m = quarter_load(params)[0]
    hy = params.hydraulics
    rows = []
    for fr in freqs_hz:
        run = run_closed_loop(params, design, f0, fr, periods, ramp_periods=1.0)
        full = run.t >= 1.0 / fr
        run = Series(t=run.t[full], data={k: v[full] for k, v in run.data.items()})
        x = run.data["x"]
        hit = bool(np.any(x <= 1e-9) or np.any(x >= params.geometry.stroke - 1e-9))
        sat = float(np.mean(np.abs(run.data["u"]) >= hy.U_max * (1 - 1e-9)))
        kin = hy.A_A * f0 / abs(hy.viscous_friction + 1j * m * 2 * math.pi * fr)
        rows.append(FlowRow(freq_hz=fr, peak_extend_lpm=float(run.data["qpa_max"].max() * LPM),
                            peak_retract_lpm=float(run.data["qpb_max"].max() * LPM),
                            kinematic_extend_lpm=kin * LPM, hit_end_stop=hit,
                            saturated_fraction=sat))
    return rows


def convergence(params: ParameterSet, dt: float = DT_DEFAULT, refine: int = 4,
                freq_hz: float = 2.0, periods: float = 1.0) -> Convergence:
    """The closed-loop force response at step ``dt`` against ``dt / refine``.

    Parameters
    ----------
    params : ParameterSet
    dt : float
        Step under test (s).
    refine : int
        Refinement factor of the reference step.
    freq_hz : float
        Reference frequency (Hz).
    periods : float
        Full-amplitude periods.
    """
    design = design_imc(params)
    f0 = params.control.tracking_amplitude
    a = run_closed_loop(params, design, f0, freq_hz, periods, dt=dt)
    b = run_closed_loop(params, design, f0, freq_hz, periods, dt=dt / refine)
    return Convergence(dt=dt, dt_ref=dt / refine,
                       max_force_diff_rel=float(np.max(np.abs(a.data["force"] - b.data["force"]))
                                                / f0),
                       max_x_diff_m=float(np.max(np.abs(a.data["x"] - b.data["x"]))))


def run_all(params: ParameterSet) -> HydraulicsReport:
    """All the chapter-5 studies for one parameter set."""
    flows = flow_demand(params)
    notes = [
        "valve time constant 1/(2 pi 70 Hz) = 2.27 ms (5.2.2 prints 3.18 ms = 1/(2 pi 50 Hz))",
        "leakage laminar C_L (P_A - P_B) (5.3-5.4 print square roots, 5.31 C_L P_L)",
        "orifice square root regularised below p_transition (SimHydraulics law)",
        f"chamber volumes case {params.hydraulics.volume_case} (5.3); thesis adopts case II",
        "one-cylinder load: a quarter of the suspended mass against its weight (5.3.5)",
    ]
    m = quarter_load(params)[0]
    return HydraulicsReport(
        params=params.name, base=params.base,
        model="one cylinder + quarter mass, 4/3 zero-lapped valve (5.2-5.8), "
              "ROS2 integrator, IMC force loop at 500 Hz (5.6)",
        mass_kg=m, valve=valve_response(params), end_stop=end_stop_response(params),
        bulk=bulk_modulus_bode(params), linearisation=linearisation_check(params),
        real_valve=real_valve_comparison(params), force_loop=force_loop(params),
        force_loop_thesis=force_loop(params, lam=params.control.imc_lambda),
        flow_demand=flows,
        flow_total_peak_lpm=4.0 * max(r.peak_extend_lpm for r in flows),
        pump_lpm=(params.hydraulics.pump_flow_min * LPM, params.hydraulics.pump_flow_max * LPM),
        convergence=convergence(params), notes=notes)
