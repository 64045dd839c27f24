"""Plain data for result objects' ``to_dict()``: JSON-ready, strict.

The lowest layer: imports only numpy. Every result's ``to_dict()`` passes
its dict through :func:`plain`, so that ``json.dumps(result.to_dict(),
allow_nan=False)`` works without a custom encoder: numpy arrays and scalars
become lists and Python numbers, tuples become lists, a non-finite float
becomes None (strict JSON has no NaN or infinity) and a complex number
becomes ``{"real": ..., "imag": ...}``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plain"]

#: Python scalars that are already JSON types (a float only if finite).
_SCALARS = frozenset({float, int, str, bool, type(None)})


def plain(obj):
    """A JSON-ready copy of ``obj`` (dicts, lists, numbers, strings, None).

    Parameters
    ----------
    obj : object
        A dict, list, tuple, numpy array or scalar, number, string or None;
        any other object is returned as it is.

    Returns
    -------
    object
        The same data in JSON types: dict keys as strings, arrays and tuples
        as lists, non-finite floats as None, complex numbers as
        ``{"real", "imag"}``.

    Examples
    --------
    >>> plain({"f": np.array([1.0, np.inf]), "n": np.int64(3)})
    {'f': [1.0, None], 'n': 3}
    """
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if type(obj) is list and all(type(v) in _SCALARS for v in obj):   # fast path: a row of plain scalars
        return [None if type(v) is float and not math.isfinite(v) else v for v in obj]
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "biu":                 # tolist() gives Python bools and ints
            return obj.tolist()
        if obj.dtype.kind == "f":                   # Python floats, non-finite ones None
            finite = np.isfinite(obj)
            if finite.all():
                return obj.tolist()
            values = obj.astype(object)
            values[~finite] = None
            return values.tolist()
        return plain(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (complex, np.complexfloating)):
        return {"real": plain(float(obj.real)), "imag": plain(float(obj.imag))}
    return obj
