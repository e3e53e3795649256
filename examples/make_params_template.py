"""Write ``params_template.toml``: every key of the parameter set with its unit and default.

The template is made from the schema (:mod:`activecab.params.schema`, the one source of
truth), so that it lists every key ``activecab params show --json`` does::

    python examples/make_params_template.py                 # rewrites examples/params_template.toml
    python examples/make_params_template.py OUT.toml        # or writes elsewhere

``tests/test_examples.py`` checks that the committed template is the one this script writes.
"""

import math
import sys
from pathlib import Path

from activecab.params import ParameterSet, default, describe

HEADER = """\
# activecab parameter file: every key of the parameter set, with its unit, tag and default.
#
# Uncomment (remove the leading '# ') and change the values that differ on your machine;
# every other key keeps the default of `base`. Units are SI (rad, Pa, m^3/s) unless the
# unit column says otherwise. Tags: given (printed in the thesis), derived (computed from
# printed values), estimate (not in the thesis). Then:
#
#   activecab params check my.toml          # validate
#   activecab params show --params my.toml  # every value, yours tagged 'user'
#   activecab simulate --params my.toml     # or activecab.simulate("my.toml") in Python
#
# Written by examples/make_params_template.py from the schema; do not edit by hand.

base = "cabin"            # or "frame" (the upper frame without the cabin: drop [cabin])
name = "my forwarder"     # default: the file name
"""


def toml_value(v) -> str:
    """A default as TOML text."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'


def template() -> str:
    """The template's text."""
    params = default("cabin")
    lines = [HEADER.rstrip("\n")]
    section = None
    derived = []
    for row in describe(params):
        head, _, key = row.key.partition(".")
        if head not in ParameterSet.model_fields:  # suspended.*: derived, not settable
            derived.append(row)
            continue
        if head != section:
            section = head
            doc = type(getattr(params, head)).__doc__.strip().splitlines()[0]
            lines.append(f"\n# {doc}\n[{head}]")
        # an unset value (derived unless set) has no TOML form: shown, not uncommentable
        setting = (f"# {key} = {toml_value(row.value)}" if row.value is not None
                   else f"#   {key}: unset")
        lines.append(f"{setting:<44} # {row.unit or '-'} ({row.tag}) {row.source}".rstrip())
    lines.append("\n# Derived from the values above (shown by `params show`, not settable):")
    for row in derived:
        lines.append(f"#   {row.key} = {row.value:.6g} {row.unit} ({row.source})")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name(
        "params_template.toml")
    out.write_text(template(), encoding="utf-8")
    print(f"wrote {out}")
