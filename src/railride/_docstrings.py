"""Numpydoc entries written once and substituted into docstrings at import.

In the spirit of scipy's ``doccer`` and matplotlib's ``_docstring.interpd``:
a module that documents the same parameter in several functions defines the
entry once in a :class:`Snippets` table and writes ``%(name)s`` on a line of
its own where the entry belongs. Decorating the function (or method) with the
table replaces each such line by the entry, indented like the placeholder, so
``help()``, Sphinx and ``__doc__`` see the full numpydoc text. Only whole-line
placeholders are replaced; any other ``%`` (``[%]`` units) is left alone. An
unknown name raises :class:`KeyError` at import, so a typo cannot ship.
"""

from __future__ import annotations

import inspect
import re

__all__ = ["Snippets"]

_PLACEHOLDER = re.compile(r"^([ \t]*)%\((\w+)\)s[ \t]*$", re.MULTILINE)


class Snippets:
    """A table of named docstring entries and the decorator that fills them in.

    Parameters
    ----------
    **entries : str
        Name -> entry text (one or more numpydoc lines; the common leading
        white space is removed, the placeholder's indentation is applied).
    """

    def __init__(self, **entries: str):
        self._entries = {name: inspect.cleandoc(text) for name, text in entries.items()}

    def fill(self, doc: str | None) -> str | None:
        """``doc`` with every whole-line ``%(name)s`` replaced by its entry (``None`` stays ``None``).

        Parameters
        ----------
        doc : str or None
            A docstring (``None`` under ``python -OO``).

        Returns
        -------
        str or None
        """
        if doc is None:
            return None

        def entry(match: re.Match) -> str:
            indent, name = match.groups()
            return "\n".join(indent + line if line else line for line in self._entries[name].splitlines())

        return _PLACEHOLDER.sub(entry, doc)

    def __call__(self, obj):
        """Decorator: fill ``obj.__doc__`` in place and return ``obj``."""
        obj.__doc__ = self.fill(obj.__doc__)
        return obj
