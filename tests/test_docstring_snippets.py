"""The docstring snippet mechanism (``railride._docstrings``) and its use.

Expected texts are written out by hand here, not produced by the code.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest

import railride
from railride._docstrings import Snippets


def test_fill_indents_each_line_like_the_placeholder():
    doc = Snippets(x="""
        x : float
            A length. [m]
        """)

    @doc
    def f(x):
        """Do.

        Parameters
        ----------
        %(x)s
        y : float
            Reduction. [%]
        """

    assert f.__doc__ == ("Do.\n\n        Parameters\n        ----------\n        x : float\n"
                         "            A length. [m]\n        y : float\n            Reduction. [%]\n        ")


def test_only_whole_line_placeholders_are_replaced():
    doc = Snippets(x="x : int")
    assert doc.fill("a %(x)s b\n    %(x)s\n") == "a %(x)s b\n    x : int\n"


def test_unknown_name_fails_at_decoration():
    with pytest.raises(KeyError):
        Snippets(x="x : int").fill("    %(y)s\n")


def test_no_docstring_stays_none():
    assert Snippets(x="x : int").fill(None) is None


def _modules():
    yield railride
    for info in pkgutil.walk_packages(railride.__path__, "railride."):
        if info.name.startswith("railride._compat"):
            continue
        yield importlib.import_module(info.name)


def test_no_placeholder_is_left_in_any_docstring():
    """A module that writes ``%(name)s`` but forgets the decorator would ship the placeholder."""
    left = []
    for module in _modules():
        for name, obj in vars(module).items():
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            objs = [obj]
            if inspect.isclass(obj):
                objs += [v for v in vars(obj).values() if callable(v) or isinstance(v, property)]
            for o in objs:
                target = o.fget if isinstance(o, property) else o
                lines = (getattr(target, "__doc__", None) or "").splitlines()
                if any(re.fullmatch(r"\s*%\(\w+\)s\s*", line) for line in lines):
                    left.append(f"{module.__name__}.{name}")
    assert left == []
