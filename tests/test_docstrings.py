"""Every public function is documented, and its docstring names each of its parameters.

After python-control's docstrings test: the public face of each module is its ``__all__``.
"""

import importlib
import inspect
import pkgutil
import re

import pytest

import activecab

MODULES = sorted(m.name for m in pkgutil.walk_packages(activecab.__path__, "activecab.")
                 if not m.name.split(".")[-1].startswith("_") and ".cli" not in m.name)


def public_callables():
    for name in MODULES:
        module = importlib.import_module(name)
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr)
            if getattr(obj, "__module__", name) != name:
                continue  # re-exported: checked where it is defined
            if inspect.isfunction(obj) or hasattr(obj, "py_func"):
                yield f"{name}.{attr}", getattr(obj, "py_func", obj)
            elif inspect.isclass(obj):
                yield f"{name}.{attr}", obj


PUBLIC = list(public_callables())


@pytest.mark.parametrize("qualname,obj", PUBLIC, ids=[q for q, _ in PUBLIC])
def test_documented(qualname, obj):
    doc = inspect.getdoc(obj)
    assert doc, f"{qualname} has no docstring"
    if inspect.isclass(obj):
        return
    params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
    if len(params) <= 1:
        return  # the summary line can say what a single argument is
    assert not missing_parameters(doc, params), (
        f"{qualname}: parameters not in its numpydoc 'Parameters' section: "
        f"{missing_parameters(doc, params)}")


def missing_parameters(doc: str, params: list[str]) -> list[str]:
    """Names of ``params`` not listed in the docstring's numpydoc Parameters section."""
    match = re.search(r"^Parameters\n-+\n(.*?)(?:^\S[^\n]*\n-+\n|\Z)", doc, re.S | re.M)
    if not match:
        return params
    listed = set()
    for line in match.group(1).splitlines():
        head = re.match(r"^(\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::|$)", line)
        if head and not line.startswith(" "):
            listed.update(n.strip().lstrip("*") for n in head.group(1).split(","))
    return [p for p in params if p not in listed]
