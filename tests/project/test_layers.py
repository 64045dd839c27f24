"""The import-layer rule, checked on the source text of every module.

Layers, lowest first (``docs/architecture.md``)::

    0  railride/_*.py          private core (errors, atomic writes, lazy API, ...)
    1  comfort                 weightings, metrics, indices and their names
    2  plotting                rendering only: draws result objects by what they provide
    3  vehicle
    4  track
    5  analysis
    6  design   active   paper
    7  study
    8  report   cli

A module imports only modules of a lower layer or of its own subpackage, at
module level and inside functions alike: no exception, so the import graph
has no loop. A result object's ``.plot()`` imports ``plotting`` inside the
method, which is a downward import (plotting sits below every layer that
returns results); plotting never imports a result's class, it reads the
attributes the result provides. One documented sideways import is allowed
(:data:`SIDEWAYS`): the ``report`` command of ``cli`` calls ``report``.

No library module imports the package root: not ``import railride``, not
``from railride import x``, not ``from .. import x`` / ``from . import x``
resolving to ``railride`` itself. The root ``__init__`` is a facade for
users; importing it from inside the library hides the real dependency and
makes import cycles. Only ``railride/__init__.py`` itself is exempt.

The check parses each file with :mod:`ast` (nothing is imported), so it
also sees imports in code paths the tests do not run.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "railride"
PACKAGE = "railride"

#: Layer of each subpackage (root ``_*.py`` modules are layer 0).
LAYERS = {
    "comfort": 1,
    "plotting": 2,
    "vehicle": 3,
    "track": 4,
    "analysis": 5,
    "design": 6, "active": 6, "paper": 6,
    "study": 7,
    "report": 8, "cli": 8,
}
#: Layer of the package root ``railride/__init__.py`` (above everything).
ROOT_LAYER = 9
#: (importer, imported) pairs of one layer that are allowed, with the reason.
SIDEWAYS = {
    ("cli", "report"): "the `railride report` command calls the report (the report never calls the CLI)",
}


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC.parent).with_suffix("")
        parts = list(rel.parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        yield ".".join(parts), path, is_package


MODULES = list(_modules())


def _unit(module: str) -> str | None:
    """Layer unit of a dotted module name: subpackage name, '_core' or None (root)."""
    parts = module.split(".")
    if parts[0] != PACKAGE:
        return None
    if len(parts) == 1:
        return PACKAGE
    head = parts[1]
    if head in LAYERS:
        return head
    if head.startswith("_"):
        return "_core"
    return head                      # unknown: reported by test_every_subpackage_has_a_layer


def _layer(unit: str) -> int:
    if unit == "_core":
        return 0
    if unit == PACKAGE:
        return ROOT_LAYER
    return LAYERS.get(unit, -1)


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> list[str]:
    """Absolute names a ``from ... import`` statement brings in."""
    if node.level == 0:
        base = node.module or ""
    else:
        package = module.split(".") if is_package else module.split(".")[:-1]
        keep = len(package) - (node.level - 1)
        base = ".".join(package[:keep] + ([node.module] if node.module else []))
    if node.module is None:
        # ``from .. import x``: x is a submodule or a name of package ``base``
        return [f"{base}.{a.name}" if _is_submodule(f"{base}.{a.name}") else base for a in node.names]
    return [base]


def _is_submodule(name: str) -> bool:
    rel = Path(*name.split(".")[1:])
    return (SRC / rel).is_dir() or (SRC / rel).with_suffix(".py").is_file()


def _imports(module: str, path: Path, is_package: bool):
    """Yield (absolute target, line, inside_function, statement text) for railride imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inside = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                        yield alias.name, child.lineno, in_function, ast.unparse(child)
            elif isinstance(child, ast.ImportFrom):
                for target in _resolve(module, is_package, child):
                    if target == PACKAGE or target.startswith(PACKAGE + "."):
                        yield target, child.lineno, in_function, ast.unparse(child)
            yield from visit(child, inside)

    yield from visit(tree, False)


def _check(module: str, path: Path, is_package: bool) -> list[str]:
    """Messages for every import of ``module`` (source at ``path``) that breaks the rule."""
    own = _unit(module)
    if own == PACKAGE:
        return []                                      # the facade itself
    own_layer = _layer(own)
    out = []
    for target, line, in_function, text in _imports(module, path, is_package):
        where = f"{module} line {line}: {text}"
        unit = _unit(target)
        if unit == PACKAGE:
            out.append(f"{where}  -> imports the package root (import from the defining module instead)")
            continue
        if unit == own:
            continue
        layer = _layer(unit)
        if layer < own_layer or (own, unit) in SIDEWAYS:
            continue
        how = "inside a function" if in_function else "at module level"
        out.append(f"{where}  -> {own} (layer {own_layer}) imports {unit} (layer {layer}) {how}")
    return out


def _violations():
    return [msg for module, path, is_package in MODULES for msg in _check(module, path, is_package)]


def test_every_subpackage_has_a_layer():
    subpackages = {p.parent.name for p in SRC.glob("*/__init__.py")}
    assert subpackages - set(LAYERS) == set(), "add each new subpackage to LAYERS (and to docs/architecture.md)"
    assert set(LAYERS) - subpackages == set(), "LAYERS names a subpackage that no longer exists"


def test_no_module_imports_a_higher_layer_or_the_root():
    bad = _violations()
    assert not bad, "import-layer rule broken (see tests/project/test_layers.py docstring):\n" + "\n".join(bad)


# ----------------------------------------------------------------- the checker itself
# Synthetic modules on disk, so the checker is shown to fail where it must.

@pytest.mark.parametrize("module, source, expected", [
    ("railride.vehicle.model", "from ..analysis.batched import X\n", "imports analysis (layer 5) at module level"),
    ("railride.vehicle.model", "def f():\n    from ..design import sweeps\n", "imports design (layer 6) inside a function"),
    ("railride.analysis.random_response", "from .. import __version__\n", "imports the package root"),
    ("railride.analysis.random_response", "import railride\n", "imports the package root"),
    ("railride._atomic", "from . import TABLE2\n", "imports the package root"),
    ("railride.comfort.metrics", "from ..track.spectra import x\n", "imports track (layer 4) at module level"),
    # function level: the old ``.plot()`` loops, and imports nested deeper
    ("railride.plotting.design_plots", "def plot_sweep_map(r):\n    from ..design.sweeps import SweepResult\n",
     "imports design (layer 6) inside a function"),
    ("railride.plotting.response_plots", "class A:\n    def m(self):\n        if True:\n"
     "            import railride.analysis.random_response\n", "imports analysis (layer 5) inside a function"),
    ("railride.plotting.reproduction_plots", "def f():\n    g = lambda: __import__('x')\n"
     "    from ..paper.reproduction import Reproduction\n", "imports paper (layer 6) inside a function"),
    ("railride.comfort.record", "async def f():\n    from ..plotting import response_plots\n",
     "imports plotting (layer 2) inside a function"),
    ("railride.track.spectra", "from ..analysis import batched\n", "imports analysis (layer 5) at module level"),
    ("railride.study.spec", "def f():\n    from ..report.study_report import x\n",
     "imports report (layer 8) inside a function"),
])
def test_checker_flags(module, source, expected, tmp_path):
    path = tmp_path / "m.py"
    path.write_text(source)
    found = _check(module, path, False)
    assert len(found) == 1 and expected in found[0], found


@pytest.mark.parametrize("module, source", [
    ("railride.analysis.random_response", "from ..vehicle.model import HalfVehicle\nfrom .._errors import ModelError\n"),
    ("railride.analysis.random_response", "class R:\n    def plot(self):\n        from ..plotting.response_plots import plot_psd\n"),
    ("railride.vehicle.model", "class F:\n    def plot(self):\n        from ..plotting import response_plots\n"),
    ("railride.track.spectra", "from ..vehicle.parameters import VehicleParameters\n"),
    ("railride.plotting.response_plots", "def f():\n    from ..comfort.naming import index_label\n"),
    ("railride.cli.cmd_x", "from ..report.study_report import x\nfrom .._version import __version__\n"),
    ("railride.vehicle.model", "from .modes import modal_analysis\nimport numpy\n"),
])
def test_checker_allows(module, source, tmp_path):
    path = tmp_path / "m.py"
    path.write_text(source)
    assert _check(module, path, False) == []


# ----------------------------------------------------------------- analyses/: the public library only
ANALYSES = SRC.parents[1] / "analyses"


def _private_imports(path: Path) -> list[str]:
    """Imports of a private railride module (a dotted part starting with ``_``) in a script."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                 [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
        for name in names:
            parts = name.split(".")
            if parts[0] == PACKAGE and any(p.startswith("_") for p in parts[1:]):
                out.append(f"{path.name} line {node.lineno}: {ast.unparse(node)}")
    return out


def test_analyses_use_only_the_public_library():
    assert len(list(ANALYSES.glob("*.py"))) >= 5
    bad = [m for path in sorted(ANALYSES.glob("*.py")) for m in _private_imports(path)]
    assert not bad, "analyses/ imports private railride modules:\n" + "\n".join(bad)


@pytest.mark.parametrize("source, n", [
    ("from railride.cli._common import Progress\n", 1),
    ("def f():\n    import railride._executors\n", 1),
    ("from railride import Progress\nfrom railride.design.pareto import pareto_front\nimport railride.cli\n", 0),
])
def test_private_import_check(source, n, tmp_path):
    path = tmp_path / "script.py"
    path.write_text(source)
    assert len(_private_imports(path)) == n
