"""``activecab params show|check``: print or validate a parameter set."""

from __future__ import annotations

from activecab.cli._common import add_json_option, add_params_options, dumps, params_from


def register(sub) -> None:
    parser = sub.add_parser("params", help="show or check a parameter set")
    verbs = parser.add_subparsers(dest="verb", required=True, parser_class=type(parser))
    show = verbs.add_parser("show", help="print every value with its unit, tag and source")
    add_params_options(show)
    add_json_option(show, "every value as JSON")
    show.set_defaults(run=_show)
    check = verbs.add_parser("check", help="validate a TOML parameter file: every check "
                             "any command runs on it (fields, plausibility, cross-field, "
                             "sample times, design targets)")
    check.add_argument("file", help="the TOML file")
    check.set_defaults(run=_check)


def _show(args) -> int:
    from activecab.params import describe

    params = params_from(args)
    rows = describe(params)
    if args.json:
        print(dumps({"name": params.name, "base": params.base,
                     "parameters": {r.key: {"value": r.value, "unit": r.unit, "tag": r.tag,
                                            "source": r.source,
                                            "plausible": None if r.plausible is None else
                                            {"low": r.plausible[0], "high": r.plausible[1],
                                             "reason": r.plausible[2]}}
                                    for r in rows}}))
        return 0
    print(f"parameter set {params.name!r} (base: {params.base})")
    width = max(len(r.key) for r in rows)
    print(f"{'key':<{width}}  {'value':>12}  {'unit':<16} {'tag':<9} source "
          "[plausible range: reason]")
    for r in rows:
        value = f"{r.value:.6g}" if isinstance(r.value, float) else str(r.value)
        bound = ("" if r.plausible is None else
                 f" [plausible {r.plausible[0]:g} to {r.plausible[1]:g}: {r.plausible[2]}]")
        print(f"{r.key:<{width}}  {value:>12}  {r.unit:<16} {r.tag:<9} {r.source}{bound}")
    return 0


def _check(args) -> int:
    from activecab.params import describe, load
    from activecab.studies.checks import check_params

    params = check_params(load(args.file), args.file)
    n = sum(1 for r in describe(params) if r.tag == "user")
    print(f"{args.file}: ok ({n} value{'s' if n != 1 else ''} overridden on base "
          f"{params.base!r})")
    return 0
