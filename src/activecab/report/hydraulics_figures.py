"""Figures of the chapter-5 hydraulic studies, each stamped with its provenance.

Made from a :class:`~activecab.studies.hydraulics.HydraulicsReport`; every figure file goes
through :func:`activecab.files.atomic_path`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # figures are files; never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from activecab import __version__  # noqa: E402
from activecab.outputs import atomic_path  # noqa: E402
from activecab.studies.hydraulics import HydraulicsReport  # noqa: E402

__all__ = ["hydraulics_figures"]


def _stamp(fig, rep: HydraulicsReport, excitation: str, model: str) -> None:
    fig.text(0.01, 0.005, f"params: {rep.params} (base {rep.base}) | excitation: "
             f"{excitation} | model: {model} | activecab {__version__}", fontsize=6.5,
             color="0.35", ha="left", va="bottom", wrap=True)


def _save(fig, path: Path) -> Path:
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)
    return path


def _bode(freq_hz, mag_db, phase_deg, labels, mag_label, title):
    """A two-panel Bode plot of several curves keyed alike in the three mappings."""
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for k in mag_db:
        a.semilogx(freq_hz, mag_db[k], label=labels[k])
        b.semilogx(freq_hz, phase_deg[k])
    a.set_ylabel(mag_label)
    b.set_ylabel("phase (deg)")
    b.set_xlabel("frequency (Hz)")
    a.legend(fontsize=8)
    a.set_title(title)
    return fig


def _valve(rep, out):
    v = rep.valve
    fig = _bode(v.freq_hz, v.mag_db, v.phase_deg,
                {k: f"{k} (-3 dB at {v.corner_hz[k]:.1f} Hz)" for k in v.mag_db},
                "magnitude (dB)", "valve spool model, unit gain (cf. fig. 5.3)")
    _stamp(fig, rep, "frequency response", "eq. 5.6, 70 Hz, zeta = 1")
    return _save(fig, out / "valve_bode.png")


def _end_stop(rep, out):
    e = rep.end_stop
    d = e.run.data
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    a.plot(e.run.t, d["x"] * 1e3)
    a.axvline(e.t_reverse, color="0.6", ls=":")
    a.set_ylabel("position (mm)")
    b.plot(e.run.t, d["v"])
    b.set_ylabel("velocity (m/s)")
    b.set_xlabel("time (s)")
    a.set_title(f"open-loop step into the end stop and back (cf. figs. 5.7-5.8)\n"
                f"overshoot {e.max_overshoot_m:.1e} m, |v| at stop <= {e.v_at_stop_max:.1e} "
                f"m/s, leaves {e.leave_delay_s * 1e3:.0f} ms after reversal", fontsize=9)
    _stamp(fig, rep, "valve command +/-3 V step", "one cylinder + quarter mass (5.3.5)")
    return _save(fig, out / "end_stop.png")


def _bulk(rep, out):
    g = rep.bulk
    fig = _bode(g.freq_hz, g.mag_db, g.phase_deg,
                {k: f"{k} Pa (oil column {g.resonance_hz[k]:.0f} Hz)" for k in g.mag_db},
                "|F/U| (dB re 1 N/V)", "linearised plant for two bulk moduli (cf. fig. 5.9)")
    _stamp(fig, rep, "frequency response", "linearised model 5.37 at the quarter load")
    return _save(fig, out / "bulk_modulus_bode.png")


def _steps(rep, out):
    paths = []
    for name, s in (("small", rep.linearisation.small), ("large", rep.linearisation.large)):
        fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
        a.plot(s.t, s.p_l_simplified / 1e5, label="simplified (5.31)")
        a.plot(s.t, s.p_l_linear / 1e5, "--", label="linearised (5.37)")
        a.set_ylabel("load pressure (bar)")
        a.legend(fontsize=8)
        b.plot(s.t, s.v_simplified * 1e3)
        b.plot(s.t, s.v_linear * 1e3, "--")
        b.set_ylabel("velocity (mm/s)")
        b.set_xlabel("time (s)")
        a.set_title(f"step of {s.step_v:g} V: relative error P_L {s.error_p_l:.2%}, "
                    f"v {s.error_v:.2%} (cf. figs. 5.11-5.14)", fontsize=9)
        _stamp(fig, rep, f"step {s.step_v:g} V", "simplified vs linearised")
        paths.append(_save(fig, out / f"linearisation_step_{name}.png"))
    return paths


def _real_valve(rep, out):
    r = rep.real_valve
    fig, a = plt.subplots(figsize=(6, 4))
    a.plot(r.opening_m * 1e3, r.flow_lpm)
    a.set_xlabel("valve opening (mm)")
    a.set_ylabel("flow per landing (l/min)")
    a.set_title(f"near-to-reality valve at 35 bar per landing (cf. fig. 5.17)\n"
                f"C_d = {r.cd:.4f}, rated {r.rated_flow_lpm:.1f} l/min", fontsize=9)
    _stamp(fig, rep, "static flow", "5.5.1 valve, area proportional to opening")
    p1 = _save(fig, out / "real_valve_flow.png")
    fig, ax = plt.subplots(3, 1, figsize=(6, 7), sharex=True)
    for s, lab, ls in ((r.ideal, "orifice law 5.2-5.4", "-"), (r.real, "5.5.1 valve", "--")):
        ax[0].plot(s.t, s.data["pa"] / 1e5, ls, label=f"P_A {lab}")
        ax[0].plot(s.t, s.data["pb"] / 1e5, ls, label=f"P_B {lab}")
        ax[1].plot(s.t, s.data["v"], ls, label=lab)
        ax[2].plot(s.t, s.data["x"] * 1e3, ls, label=lab)
    ax[0].set_ylabel("pressure (bar)")
    ax[1].set_ylabel("velocity (m/s)")
    ax[2].set_ylabel("position (mm)")
    ax[2].set_xlabel("time (s)")
    ax[0].legend(fontsize=7, ncol=2)
    ax[1].legend(fontsize=7)
    ax[0].set_title("open loop, one cylinder (cf. figs. 5.19-5.20)", fontsize=9)
    _stamp(fig, rep, "valve command 1 V sine at 1 Hz", "one cylinder + quarter mass")
    return [p1, _save(fig, out / "real_valve_open_loop.png")]


def _force_bode(rep, out):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for fl, lab in ((rep.force_loop, "default"), (rep.force_loop_thesis, "thesis")):
        a.semilogx(fl.bode_freq_hz, fl.bode_mag_db,
                   label=f"{lab}: lambda {fl.lam * 1e3:.2f} ms, -3 dB at "
                         f"{fl.bandwidth_hz:.1f} Hz")
        b.semilogx(fl.bode_freq_hz, fl.bode_phase_deg)
    a.axhline(-3, color="0.6", ls=":")
    a.set_ylabel("|F/F_ref| (dB)")
    b.set_ylabel("phase (deg)")
    b.set_xlabel("frequency (Hz)")
    a.set_ylim(-40, 5)
    a.legend(fontsize=8)
    a.set_title("closed force loop, sampled at 500 Hz, with the valve (cf. fig. 5.23)",
                fontsize=9)
    _stamp(fig, rep, "frequency response", "IMC on linearised plant + 70 Hz valve, ZOH")
    return _save(fig, out / "force_loop_bode.png")


def _tracking(rep, out):
    paths = []
    for i, tr in enumerate(rep.force_loop.tracking):
        th = rep.force_loop_thesis.tracking[i]
        fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
        d = tr.run.data
        a.plot(tr.run.t, d["ref"] / 1e3, color="0.6", lw=2, label="reference")
        a.plot(tr.run.t, d["force"] / 1e3, label=f"default (gain {tr.gain:.3f}, "
                                                   f"{tr.phase_deg:.1f} deg)")
        a.plot(th.run.t, th.run.data["force"] / 1e3, "--",
               label=f"thesis lambda (gain {th.gain:.3f}, {th.phase_deg:.1f} deg)")
        a.set_ylabel("force (kN)")
        a.legend(fontsize=7)
        b.plot(tr.run.t, d["u"], label="default")
        b.plot(th.run.t, th.run.data["u"], "--", label="thesis lambda")
        b.set_ylabel("valve command (V)")
        b.set_xlabel("time (s)")
        a.set_title(f"force tracking at {tr.freq_hz:g} Hz on the nonlinear model "
                    f"(cf. figs. 5.24-5.27)", fontsize=9)
        _stamp(fig, rep, f"F_e + {tr.amplitude_n:g} N sine at {tr.freq_hz:g} Hz",
               "one cylinder + quarter mass, IMC 500 Hz")
        paths.append(_save(fig, out / f"tracking_{tr.freq_hz:g}hz.png"))
    return paths


def _flow(rep, out):
    f = np.array([r.freq_hz for r in rep.flow_demand])
    fig, a = plt.subplots(figsize=(6, 4))
    a.plot(f, [r.peak_extend_lpm for r in rep.flow_demand], "o-", label="extension (P->A)")
    a.plot(f, [r.peak_retract_lpm for r in rep.flow_demand], "s-", label="retraction (P->B)")
    a.plot(f, [r.kinematic_extend_lpm for r in rep.flow_demand], ":", color="0.5",
           label="A_A v if tracked perfectly")
    a.axhline(rep.pump_lpm[0] / 4, color="C3", ls="--", lw=0.8,
              label=f"pump {rep.pump_lpm[0]:.0f} l/min / 4")
    a.set_xlabel("frequency (Hz)")
    a.set_ylabel("peak flow per cylinder (l/min)")
    a.legend(fontsize=8)
    a.set_title("flow demand, closed-loop force control at 7500 N (cf. fig. 5.21)",
                fontsize=9)
    _stamp(fig, rep, "F_e + 7500 N sine, one period", "one cylinder + quarter mass, IMC")
    return _save(fig, out / "flow_demand.png")


def hydraulics_figures(rep: HydraulicsReport, out: str | Path) -> list[Path]:
    """Write every chapter-5 figure of ``rep`` as PNG into ``out``; returns the paths.

    Parameters
    ----------
    rep : HydraulicsReport
    out : str or Path
        Destination folder.
    """
    out = Path(out)
    paths = [_valve(rep, out), _end_stop(rep, out), _bulk(rep, out)]
    paths += _steps(rep, out)
    paths += _real_valve(rep, out)
    paths += [_force_bode(rep, out)]
    paths += _tracking(rep, out)
    paths += [_flow(rep, out)]
    return paths
