"""Every public function and method documents every parameter (numpydoc), python-control style."""

import importlib
import inspect
import pkgutil

import pytest

import dlfkit

numpydoc = pytest.importorskip("numpydoc.docscrape")

# Every module of the package, found by walking it (so a new module is covered too).
MODULES = sorted(m.name.removeprefix("dlfkit.") for m in
                 pkgutil.walk_packages(dlfkit.__path__, prefix="dlfkit.")
                 if not m.name.rsplit(".", 1)[-1].startswith("_"))


def _public_callables():
    for name in MODULES:
        mod = importlib.import_module(f"dlfkit.{name}")
        for attr in getattr(mod, "__all__", []):
            obj = getattr(mod, attr)
            if getattr(obj, "__module__", None) != mod.__name__:
                continue                       # re-exported from elsewhere
            if inspect.isfunction(obj):
                yield f"{name}.{attr}", obj
            elif inspect.isclass(obj):
                yield f"{name}.{attr}", obj
                for mname, meth in vars(obj).items():
                    if mname.startswith("_"):
                        continue
                    if isinstance(meth, (classmethod, staticmethod)):
                        meth = meth.__func__
                    if inspect.isfunction(meth):
                        yield f"{name}.{attr}.{mname}", meth


CALLABLES = list(_public_callables())


@pytest.mark.parametrize("qualname, obj", CALLABLES, ids=[q for q, _ in CALLABLES])
def test_every_parameter_is_documented(qualname, obj):
    doc = inspect.getdoc(obj)
    assert doc, f"{qualname} has no docstring"
    if inspect.isclass(obj):
        if not obj.__doc__ or "Parameters" not in obj.__doc__:
            return                        # result classes document attributes instead
        params = [p for p in inspect.signature(obj).parameters if not p.startswith("_")]
    else:
        params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
    documented = set()
    for entry in numpydoc.NumpyDocString(doc)["Parameters"]:
        for n in entry.name.replace("*", "").split(","):
            documented.add(n.strip())
    missing = [p for p in params if p not in documented]
    assert not missing, f"{qualname}: undocumented parameters {missing}"
