"""The examples run, and the README's Python blocks run as pasted.

Every ``examples/*.py`` runs as a script and ``examples/notebook.ipynb`` through nbclient,
with ``ACTIVECAB_EXAMPLE_DURATION`` short; every ```python block of README.md runs in a
fresh namespace with its ``duration=`` arguments shortened to the same. The parameter
template lists every key of ``activecab params show --json`` and is the one its script
writes; the sweep file is the README's.
"""

import importlib.util
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from activecab.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
README = ROOT / "README.md"
SHORT = "3"  # simulated seconds (the comfort metrics need at least 2)
SCRIPTS = sorted(p.name for p in EXAMPLES.glob("*.py"))


def _env() -> dict:
    env = dict(os.environ, ACTIVECAB_EXAMPLE_DURATION=SHORT, MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT / "src"), *filter(None, [env.get("PYTHONPATH")])])
    return env


def _template_module():
    spec = importlib.util.spec_from_file_location("make_params_template",
                                                  EXAMPLES / "make_params_template.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _template_keys(text: str) -> list[str]:
    keys, section = [], None
    for line in text.splitlines():
        if m := re.match(r"^\[(\w+)\]$", line):
            section = m.group(1)
        elif m := re.match(r"^# (\w+) = ", line) or re.match(r"^#   (\w+): unset", line):
            keys.append(f"{section}.{m.group(1)}")
        elif m := re.match(r"^#\s+(suspended\.\w+) = ", line):
            keys.append(m.group(1))
    return keys


def test_the_parameter_template_lists_every_key_with_its_unit(capsys):
    text = (EXAMPLES / "params_template.toml").read_text(encoding="utf-8")
    assert main(["params", "show", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)["parameters"]
    listed = _template_keys(text)
    assert sorted(listed) == sorted(shown), (
        f"missing from the template: {sorted(set(shown) - set(listed))}; "
        "run python examples/make_params_template.py")
    for key, row in shown.items():
        section, _, name = key.partition(".")
        if section != "suspended" and row["unit"]:
            assert re.search(rf"^#( {name} = |   {name}: unset).*# {re.escape(row['unit'])} ",
                             text, re.M), key
    assert text == _template_module().template(), "run python examples/make_params_template.py"


def test_the_parameter_template_uncommented_is_the_defaults(tmp_path):
    import activecab
    from activecab.params import default, describe

    text = (EXAMPLES / "params_template.toml").read_text(encoding="utf-8")
    assert activecab.load_params(EXAMPLES / "params_template.toml").name == "my forwarder"
    (tmp_path / "all.toml").write_text(re.sub(r"^# (\w+ = )", r"\1", text, flags=re.M))
    every = activecab.load_params(tmp_path / "all.toml")
    values = {r.key: r.value for r in describe(every)}
    assert values == {r.key: r.value for r in describe(default("cabin"))}


def test_the_tuned_lqg_file_runs_as_its_header_says(tmp_path):
    """``activecab simulate --params examples/lqg_tuned.toml --law lqg`` (short)."""
    import activecab
    from activecab.params import default

    text = (EXAMPLES / "lqg_tuned.toml").read_text(encoding="utf-8")
    assert "activecab simulate --params examples/lqg_tuned.toml --law lqg" in text
    tuned = activecab.load_params(EXAMPLES / "lqg_tuned.toml")
    assert tuned.control.inner_bandwidth_hz > default("cabin").control.inner_bandwidth_hz
    out = tmp_path / "out"
    assert main(["simulate", "--params", str(EXAMPLES / "lqg_tuned.toml"), "--law", "lqg",
                 "--duration", SHORT, "--no-report", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["law"]["name"] == "lqg" and summary["params"]["name"] == "cabin-lqg-tuned"


def test_the_scenario_and_sweep_files_load():
    from activecab.simulation.scenario import load_scenario
    from activecab.sweep.spec import load_spec

    sc = load_scenario(str(EXAMPLES / "scenario.toml"))
    assert (sc.name, sc.duration, sc.speed, sc.seed) == ("scenario", 30.0, 0.8, 3)
    spec = load_spec(EXAMPLES / "sweep.toml")
    assert spec.sweep.samples == 40 and "cabin.mass" in spec.parameters
    sweep = (EXAMPLES / "sweep.toml").read_text(encoding="utf-8")
    assert f"```toml\n{sweep}```" in README.read_text(encoding="utf-8"), \
        "examples/sweep.toml is no longer the README's sweep file"


@pytest.mark.parametrize("script", SCRIPTS)
def test_example_script_runs(script, tmp_path):
    args = [str(tmp_path / ("out.toml" if script == "make_params_template.py" else "out"))]
    if script == "simulate.py":
        args.append("--no-report")  # test_api checks the report; this keeps the suite fast
    proc = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=tmp_path,
                          env=_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    if script == "simulate.py":
        assert {"summary.json", "active.nc", "flows.parquet"} <= {
            p.name for p in (tmp_path / "out").iterdir()}
        assert "a_w,z" in proc.stdout and "max |stroke| FL" in proc.stdout
    if script == "centring_law.py":
        assert "centring_law:CentringPD" in proc.stdout
    if script == "make_params_template.py":
        assert (tmp_path / "out.toml").read_text() == (EXAMPLES / "params_template.toml"
                                                       ).read_text()


def test_the_notebook_runs(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed "
                                   "(pip install -e '.[test]')")
    nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed "
                                   "(pip install -e '.[test]')")
    for key, value in _env().items():
        monkeypatch.setenv(key, value)  # the kernel inherits the environment
    monkeypatch.delenv("MPLBACKEND")  # the kernel's inline backend, so figures are output
    nb = nbformat.read(EXAMPLES / "notebook.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 2
    text = "".join(o.get("data", {}).get("text/plain", "") for o in outputs)
    assert "centring PD" in text and "cabin.mass" in text


def _readme_blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"),
                      re.S | re.M)


@pytest.mark.parametrize("index", range(len(_readme_blocks())))
def test_readme_python_block_runs(index, tmp_path, monkeypatch):
    block = re.sub(r"duration=\d+(\.\d*)?", f"duration={SHORT}.0", _readme_blocks()[index])
    monkeypatch.chdir(tmp_path)
    exec(compile(block, f"README.md python block {index + 1}", "exec"),
         {"__name__": "__readme__"})
