"""``activecab model``: the linear plant per axis and the linearisation check."""

from __future__ import annotations

from activecab.cli._common import add_json_option, add_params_options, dumps, params_from
from activecab.names import AXES


def register(sub) -> None:
    parser = sub.add_parser("model", help="print the linear plant per axis (3.31, 4.12-4.15)")
    add_params_options(parser)
    add_json_option(parser, "the model's numbers as JSON")
    parser.set_defaults(run=_run)


def model_summary(params) -> dict:
    """The plants of every kind per axis, their poles, and the linearisation check."""
    import numpy as np

    from activecab.mechanics.linear import axis_plant, linearisation_error

    def entry(G):
        return {"num": np.asarray(G.num[0][0], float), "den": np.asarray(G.den[0][0], float),
                "poles": [{"re": complex(s).real, "im": complex(s).imag} for s in G.poles()]}

    out: dict = {"params": params.name, "base": params.base,
                 "units": {"heave": "m per N", "roll": "rad per N m", "pitch": "rad per N m"},
                 "model": "3-DOF upper frame linearised at rest (eqs. 3.31, 4.12-4.15)"}
    out.update({axis: entry(axis_plant(params, axis, "design")) for axis in AXES})
    out["with_bushings"] = {axis: entry(axis_plant(params, axis, "with_bushings"))
                            for axis in AXES}
    out["open_loop"] = {axis: entry(axis_plant(params, axis, "open_loop")) for axis in AXES}
    out["linearisation_max_abs_error"] = linearisation_error(params)
    return out


def _fmt_poly(c) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in c) + "]"


def _run(args) -> int:
    params = params_from(args)
    summary = model_summary(params)
    if args.json:
        print(dumps(summary))
        return 0
    print(f"linear plant of parameter set {params.name!r} (base {params.base}); "
          "num/den highest power first, SI units")
    for kind, label in (("design", "design model (4.12-4.15)"),
                        ("with_bushings", "with bushings (3.31)"),
                        ("open_loop", "open loop: exact linearisation incl. gravity")):
        print(f"\n{label}")
        for axis in AXES:
            e = summary[axis] if kind == "design" else summary[kind][axis]
            poles = ", ".join(f"{p['re']:.4g}{p['im']:+.4g}j" for p in e["poles"])
            print(f"  {axis:<6} num {_fmt_poly(e['num'])}  den {_fmt_poly(e['den'])}  "
                  f"poles {poles}")
    print(f"\nlinearisation check: max |analytic - finite difference| = "
          f"{summary['linearisation_max_abs_error']:.3g}")
    return 0
