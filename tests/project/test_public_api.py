"""The public API: what ``railride`` and its subpackages export, and how.

* every name in ``railride.__all__`` (and each subpackage's ``__all__``) resolves;
* each subpackage's ``_EXPORTS`` equals its public modules' ``__all__``, and
  every ``__all__`` name exists in its module; the root's ``_EXPORTS`` takes
  each name from the module that defines it;
* no public function or class has the name of a submodule of the same
  package (the name would hide the module, as ``control.rlocus`` does);
* one ``ride_index`` in the whole package;
* ``import railride`` and ``import railride.cli`` stay light (no
  python-control, scipy, matplotlib or cvxpy).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest

import railride

SRC = Path(railride.__file__).resolve().parent
SUBPACKAGES = sorted(m.name for m in pkgutil.iter_modules(railride.__path__) if m.ispkg)
LAZY_SUBPACKAGES = [name for name in SUBPACKAGES if name != "cli"]   # cli is the command line, not an API
HEAVY = ("control", "scipy", "matplotlib", "cvxpy")


def _submodules(package) -> set[str]:
    return {m.name for m in pkgutil.iter_modules(package.__path__)}


def test_subpackages_are_the_layers():
    assert SUBPACKAGES == sorted(["active", "analysis", "cli", "comfort", "design", "paper",
                                  "plotting", "report", "study", "track", "vehicle"])


def test_every_root_name_resolves():
    missing = [name for name in railride.__all__ if not hasattr(railride, name)]
    assert missing == []
    assert len(railride.__all__) == len(set(railride.__all__))
    assert "__version__" in railride.__all__


def test_root_exports_come_from_the_defining_module():
    for module_name, names in railride._EXPORTS.items():
        module = importlib.import_module(f"railride.{module_name}")
        not_public = sorted(set(names) - set(module.__all__))
        assert not_public == [], f"railride._EXPORTS[{module_name!r}] lists names not in its __all__"
        for name in names:
            assert getattr(railride, name) is getattr(module, name)


@pytest.mark.parametrize("subpackage", LAZY_SUBPACKAGES)
def test_subpackage_exports_equal_module_all(subpackage):
    package = importlib.import_module(f"railride.{subpackage}")
    exports = package._EXPORTS
    public_modules = {m for m in _submodules(package) if not m.startswith("_")}
    assert set(exports) == public_modules, f"railride.{subpackage}._EXPORTS must list every public module"
    for module_name, names in exports.items():
        module = importlib.import_module(f"railride.{subpackage}.{module_name}")
        assert sorted(names) == sorted(module.__all__), f"railride.{subpackage}.{module_name}"
        absent = [n for n in module.__all__ if not hasattr(module, n)]
        assert absent == [], f"railride.{subpackage}.{module_name}.__all__ names that do not exist"
    assert sorted(package.__all__) == sorted(n for names in exports.values() for n in names)
    for name in package.__all__:
        assert hasattr(package, name), f"railride.{subpackage}.{name}"


def test_every_module_all_names_exist():
    """Also the private root modules and the CLI modules that define ``__all__``."""
    for info in pkgutil.walk_packages(railride.__path__, "railride."):
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", []):
            assert hasattr(module, name), f"{info.name}.__all__ lists {name!r}, which it does not define"


def _shadowing(package) -> list[str]:
    submodules = _submodules(package)
    bad = []
    for name in getattr(package, "__all__", []):
        value = getattr(package, name)
        if (inspect.isfunction(value) or inspect.isclass(value)) and name in submodules:
            bad.append(f"{package.__name__}.{name}")
    return bad


@pytest.mark.parametrize("subpackage", [None, *SUBPACKAGES])
def test_no_public_name_hides_a_module(subpackage):
    package = railride if subpackage is None else importlib.import_module(f"railride.{subpackage}")
    assert _shadowing(package) == []


def test_shadowing_check_can_fail():
    fake = type(sys)("railride_fake")
    fake.__path__ = [str(SRC)]                      # its submodules are railride's
    fake.__all__ = ["vehicle", "TABLE2"]
    fake.vehicle = lambda: None                     # a function named like the subpackage
    fake.TABLE2 = railride.TABLE2
    assert _shadowing(fake) == ["railride_fake.vehicle"]


def test_one_ride_index():
    defined = []
    for path in SRC.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name == "ride_index":
                defined.append(str(path.relative_to(SRC)))
    assert defined == ["comfort/indices.py"]
    assert railride.ride_index is railride.comfort.ride_index


@pytest.mark.parametrize("statement", ["import railride", "import railride.cli",
                                       "import railride; dir(railride); railride.__version__"])
def test_import_is_light(statement):
    code = f"{statement}\nimport sys\nprint(','.join(m for m in {HEAVY!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"{statement!r} imported {out.stdout.strip()}"


def test_import_light_check_can_fail():
    # a module that imports python-control (and scipy) at its top
    code = (f"import railride.active.lqr\nimport sys\n"
            f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "control" in out.stdout and "scipy" in out.stdout


_DOTTED = re.compile(r"(?<![\w/])railride(?:\.[A-Za-z_]\w*)+")


def _resolves(name: str) -> bool:
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for p in parts[i:]:
                obj = getattr(obj, p)
        except AttributeError:
            return False
        return True
    return False


def test_resolve_check_can_fail():
    assert _resolves("railride.comfort.metrics.rms") and _resolves("railride.weighting")
    assert not _resolves("railride.metrics") and not _resolves("railride.ride.integration_grid")


def test_docs_name_real_paths():
    """Every dotted ``railride.x.y`` in the docs and the README is a module or a name that exists."""
    root = SRC.parents[1]
    dead = []
    for path in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            dead += [f"{path.name}:{n}: {m.group(0)}" for m in _DOTTED.finditer(line)
                     if not _resolves(m.group(0).rstrip("."))]
    assert dead == []
