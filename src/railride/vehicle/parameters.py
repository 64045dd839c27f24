"""Vehicle parameters of the 9-DOF half-vehicle (the paper's Table 2).

:class:`VehicleParameters` is an immutable dataclass whose field names are the
paper's symbols. Values are SI: kg, kg m^2, m, N/m, N s/m. ``l_c`` and ``l_b``
are *half* distances (Table 2 lists 2 l_c = 17.5 m and 2 l_b = 2.5 m).
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from numbers import Real
from pathlib import Path

from .._errors import ParameterError
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy and scipy load with the first car body, not with the parameters (CLI --help)
    from .car_body import CarBody
    from .networks import Networks

__all__ = ["VehicleParameters", "TABLE2", "PARAMETER_INFO", "WEIGHT_NAMES", "PARAMETER_SETS",
           "PARAMETER_SET_SOURCES", "DEFAULT_PARAMETER_SET", "parameter_set"]

#: Description, unit and validity class of every parameter, from Table 2 of
#: the paper ("Improvement of railway ride index through pitch motion with
#: consideration of longitudinal dampers"). ``kind`` is ``"positive"`` for
#: masses, inertias and lengths (must be > 0) and ``"nonnegative"`` for
#: stiffnesses, dampings and heights (must be >= 0).
PARAMETER_INFO: dict[str, tuple[str, str, str]] = {
    "m_c": ("car body mass", "kg", "positive"),
    "I_c": ("car body pitch inertia", "kg m^2", "positive"),
    "l_c": ("half distance between bogie pivots", "m", "positive"),
    "m_b": ("bogie mass", "kg", "positive"),
    "I_b": ("bogie pitch inertia", "kg m^2", "positive"),
    "l_b": ("half wheelbase of a bogie", "m", "positive"),
    "k_1z": ("primary vertical stiffness per wheel", "N/m", "nonnegative"),
    "c_1z": ("primary vertical damping per wheel", "N s/m", "nonnegative"),
    "k_1x": ("primary longitudinal stiffness per wheel", "N/m", "nonnegative"),
    "c_1x": ("primary longitudinal damping per wheel", "N s/m", "nonnegative"),
    "k_2z": ("secondary vertical stiffness per bogie", "N/m", "nonnegative"),
    "c_2z": ("secondary vertical damping per bogie", "N s/m", "nonnegative"),
    "k_2x": ("secondary longitudinal stiffness per bogie", "N/m", "nonnegative"),
    "c_2x": ("secondary longitudinal damping per bogie", "N s/m", "nonnegative"),
    "h_2c": ("height of the secondary longitudinal link below the body centre", "m", "nonnegative"),
    "h_2b": ("height of the secondary longitudinal link above the bogie centre", "m", "nonnegative"),
    "h_1b": ("depth of the primary longitudinal link (axle) below the bogie centre", "m", "nonnegative"),
}

#: Table 2 of the paper, in SI units, with l_c and l_b halved.
TABLE2: dict[str, float] = {
    "m_c": 40000.0,
    "I_c": 2080000.0,
    "l_c": 17.5 / 2,
    "m_b": 3040.0,
    "I_b": 3930.0,
    "l_b": 2.5 / 2,
    "k_1z": 530000.0,
    "c_1z": 90200.0,
    "k_1x": 340000.0,
    "c_1x": 10000.0,
    "k_2z": 1180000.0,
    "c_2z": 39200.0,
    "k_2x": 1000000.0,
    "c_2x": 100000.0,
    "h_2c": 0.8,
    "h_2b": 0.5,
    "h_1b": 0.22,
}

#: The cited source's reading of Table 2: Wu & Yang (2003)'s Shinkansen car,
#: with the vertical stages the other way round and a 41,750 kg body. Only the
#: three changed quantities differ from :data:`TABLE2`; the longitudinal
#: elements and the heights are the paper's own (the source has none).
_CITED_SOURCE: dict[str, float] = {
    **TABLE2,
    "m_c": 41750.0,
    "k_1z": 1180000.0,
    "c_1z": 39200.0,
    "k_2z": 530000.0,
    "c_2z": 90200.0,
}

#: Named vehicle parameter sets (SI units, ``l_c`` and ``l_b`` halved).
#:
#: ``"table2"``
#:     Table 2 of the paper exactly as printed (the default).
#: ``"cited-source"``
#:     The reading of Table 2's source [27] found in public railway-dynamics
#:     code: Wu, Y.-S. and Yang, Y.-B. (2003), "Steady-state response and
#:     riding comfort of trains moving over a series of simply supported
#:     bridges", *Engineering Structures* 25(2), 251-265,
#:     doi:10.1016/S0141-0296(02)00147-5, as quoted for the "Shinkansen S300"
#:     in DanielCanteroNTNU/TTB-2D ``TrainProp_ShinkansenS300.m``: car body
#:     41,750 kg (Table 2: 40,000 kg); primary vertical 1,180 kN/m and
#:     39.2 kN s/m per wheel, secondary vertical 530 kN/m and 90.2 kN s/m per
#:     bogie (Table 2 prints the two vertical stages the other way round).
#:     I_c, m_b, I_b, 2 l_c, 2 l_b agree with Table 2; the source's wheel
#:     mass (1,780 kg) has no place in this model (wheels are displacement
#:     inputs), and its longitudinal elements and heights are not given
#:     there, so Table 2's are kept.
PARAMETER_SETS: dict[str, dict[str, float]] = {
    "table2": dict(TABLE2),
    "cited-source": _CITED_SOURCE,
}

#: Short citation of each named parameter set.
PARAMETER_SET_SOURCES: dict[str, str] = {
    "table2": "Table 2 of the paper, as printed",
    "cited-source": "Wu & Yang (2003), Eng. Struct. 25(2) 251-265, Shinkansen data as quoted in "
                    "DanielCanteroNTNU/TTB-2D TrainProp_ShinkansenS300.m: m_c 41,750 kg; primary vertical "
                    "1.18 MN/m, 39.2 kN s/m per wheel; secondary vertical 0.53 MN/m, 90.2 kN s/m per bogie; "
                    "the rest as Table 2",
}

#: Name of the parameter set used when none is given.
DEFAULT_PARAMETER_SET = "table2"


def parameter_set(name: str) -> dict[str, float]:
    """Return a copy of the named parameter set (SI units).

    Parameters
    ----------
    name : str
        A key of :data:`PARAMETER_SETS` (``"table2"`` or ``"cited-source"``).

    Returns
    -------
    dict
        Symbol -> value. [kg, kg m^2, m, N/m, N s/m]

    Raises
    ------
    ParameterError
        If ``name`` is not a known parameter set.
    """
    if not isinstance(name, str) or name not in PARAMETER_SETS:
        raise ParameterError(
            f"parameter_set: expected one of {', '.join(PARAMETER_SETS)}, got {name!r}"
        )
    return dict(PARAMETER_SETS[name])


#: Names of the longitudinal "weights" accepted by :meth:`VehicleParameters.scaled`.
WEIGHT_NAMES = ("primary", "secondary", "k_1x", "c_1x", "k_2x", "c_2x")


#: Largest accepted vehicle TOML file. [bytes]
MAX_VEHICLE_FILE_BYTES = 1 << 20


def _short_number(value) -> str:
    text = repr(value) if not isinstance(value, int) or value.bit_length() < 300 else f"an integer of {len(str(abs(value)))} digits"
    return text if len(text) <= 40 else text[:40] + "..."


def _check_number(field: str, value, kind: str) -> float:
    """Validate one parameter value and return it as float."""
    if getattr(value, "ndim", None) == 0 and hasattr(value, "item"):
        value = value.item()             # a numpy scalar or 0-d array is its plain number
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ParameterError(
            f"{field}: expected a real number, got {_short_number(value)} ({type(value).__name__})"
        )
    try:
        value = float(value)
    except OverflowError:
        raise ParameterError(f"{field}: {_short_number(value)} is beyond the range of a float; "
                             f"expected a finite number") from None
    if not math.isfinite(value):
        raise ParameterError(f"{field}: expected a finite number, got {value!r}")
    if kind == "positive" and not value > 0:
        raise ParameterError(f"{field}: expected a value > 0, got {value!r}")
    if kind == "nonnegative" and value < 0:
        raise ParameterError(f"{field}: expected a value >= 0, got {value!r}")
    return value


def check_weight(name: str, value) -> float:
    """Validate a longitudinal weight (finite, >= 0) and return it as float."""
    return _check_number(f"weight {name}", value, "nonnegative")


@dataclass(frozen=True)
class VehicleParameters:
    """Parameters of the 9-DOF half-vehicle; defaults are Table 2.

    Parameters
    ----------
    m_c : float
        Car body mass. [kg]
    I_c : float
        Car body pitch moment of inertia. [kg m^2]
    l_c : float
        Half distance between the bogie pivots (Table 2: 2 l_c = 17.5 m). [m]
    m_b : float
        Mass of one bogie. [kg]
    I_b : float
        Pitch moment of inertia of one bogie. [kg m^2]
    l_b : float
        Half wheelbase of a bogie (Table 2: 2 l_b = 2.5 m). [m]
    k_1z, c_1z : float
        Primary vertical stiffness [N/m] and damping [N s/m], per wheel.
    k_1x, c_1x : float
        Primary longitudinal stiffness [N/m] and damping [N s/m], per wheel.
    k_2z, c_2z : float
        Secondary vertical stiffness [N/m] and damping [N s/m], per bogie.
    k_2x, c_2x : float
        Secondary longitudinal stiffness [N/m] and damping [N s/m], per bogie.
    h_2c : float
        Vertical distance from the body centre to the secondary
        longitudinal link. [m]
    h_2b : float
        Vertical distance from the bogie centre to the secondary
        longitudinal link. [m]
    h_1b : float
        Vertical distance from the bogie centre to the primary
        longitudinal link. [m]
    car_body : CarBody, optional
        Vertical bending modes of the car body (see
        :mod:`railride.vehicle.car_body`); ``None`` (default): rigid body.
    networks : Networks, optional
        Force laws of the element groups (see :mod:`railride.vehicle.networks`);
        ``None`` (default): every element a spring and a damper in parallel.
    name : str
        The vehicle's name (title page, tables); ``""``: none. Not compared.
    description : str
        One paragraph about the vehicle; ``""``: none. Not compared.
    defaulted : frozenset of str
        Parameters that came silently from Table 2 because the vehicle file
        (:meth:`from_dict`, :meth:`from_toml`) did not give them; a
        parameter set by :meth:`replace` leaves the set. Not compared.

    Notes
    -----
    "Per wheel" and "per bogie" in the pitch-plane model: the model has one
    side of the vehicle folded onto the plane, so ``k_1z``, ``c_1z``,
    ``k_1x``, ``c_1x`` are the elements between one wheelset and its bogie
    frame in this plane (the two axle boxes of a wheelset together), one
    per wheel position 1-4; ``k_2z``, ``c_2z``, ``k_2x``, ``c_2x`` are the
    elements between one bogie and the car body (both sides together), one
    per bogie.

    Raises
    ------
    ParameterError
        If a value is not a finite real number, a mass, inertia or length is
        not positive, or a stiffness, damping or height is negative.

    Examples
    --------
    >>> p = VehicleParameters()
    >>> p.l_c, p.k_2x
    (8.75, 1000000.0)
    >>> p.scaled(primary=1.2).c_1x
    12000.0
    """

    m_c: float = TABLE2["m_c"]
    I_c: float = TABLE2["I_c"]
    l_c: float = TABLE2["l_c"]
    m_b: float = TABLE2["m_b"]
    I_b: float = TABLE2["I_b"]
    l_b: float = TABLE2["l_b"]
    k_1z: float = TABLE2["k_1z"]
    c_1z: float = TABLE2["c_1z"]
    k_1x: float = TABLE2["k_1x"]
    c_1x: float = TABLE2["c_1x"]
    k_2z: float = TABLE2["k_2z"]
    c_2z: float = TABLE2["c_2z"]
    k_2x: float = TABLE2["k_2x"]
    c_2x: float = TABLE2["c_2x"]
    h_2c: float = TABLE2["h_2c"]
    h_2b: float = TABLE2["h_2b"]
    h_1b: float = TABLE2["h_1b"]
    car_body: CarBody | None = None
    networks: Networks | None = None
    name: str = dataclasses.field(default="", compare=False)
    description: str = dataclasses.field(default="", compare=False)
    defaulted: frozenset = dataclasses.field(default=frozenset(), compare=False, repr=False)

    def __post_init__(self):
        for name, (_, _, kind) in PARAMETER_INFO.items():
            object.__setattr__(self, name, _check_number(name, getattr(self, name), kind))
        _check_car_body(self)
        _check_networks(self)
        _check_texts(self)

    # ------------------------------------------------------------------ weights
    def scaled(self, primary=1.0, secondary=1.0, k_1x=1.0, c_1x=1.0, k_2x=1.0, c_2x=1.0):
        """Return a copy with the longitudinal elements multiplied by weights.

        These are the paper's "weights" (Table 5). ``primary`` multiplies
        k_1x and c_1x, ``secondary`` multiplies k_2x and c_2x, and each named
        factor multiplies its own coefficient on top.

        Parameters
        ----------
        primary, secondary : float
            Stage weights, >= 0. [-]
        k_1x, c_1x, k_2x, c_2x : float
            Per-coefficient weights, >= 0. [-]

        Returns
        -------
        VehicleParameters
        """
        w = {n: check_weight(n, v) for n, v in zip(
            WEIGHT_NAMES, (primary, secondary, k_1x, c_1x, k_2x, c_2x))}
        return dataclasses.replace(
            self,
            k_1x=self.k_1x * w["primary"] * w["k_1x"],
            c_1x=self.c_1x * w["primary"] * w["c_1x"],
            k_2x=self.k_2x * w["secondary"] * w["k_2x"],
            c_2x=self.c_2x * w["secondary"] * w["c_2x"],
        )

    def replace(self, **changes) -> "VehicleParameters":
        """Return a copy with some fields changed (validated).

        Parameters
        ----------
        **changes : float
            Field name -> new value, in the field's SI unit (see
            :data:`PARAMETER_INFO`), or ``car_body`` (a :class:`CarBody` or
            None), or ``networks`` (a :class:`~railride.vehicle.networks.Networks`,
            a dict of group -> expression, or None); an unknown name is a
            :class:`~railride.ParameterError`.

        Returns
        -------
        VehicleParameters
            The new, validated parameter set.
        """
        unknown = sorted(set(changes) - set(PARAMETER_INFO) - {"car_body", "networks", "name", "description"})
        if unknown:
            raise ParameterError(
                f"{unknown[0]}: unknown parameter; expected one of {', '.join(PARAMETER_INFO)}"
            )
        return dataclasses.replace(self, **changes, defaulted=self.defaulted - set(changes))

    # --------------------------------------------------------------- conversion
    def to_dict(self) -> dict:
        """Return the parameters as a plain dict: floats (SI units), then ``car_body`` and ``networks``.

        ``car_body`` is None for a rigid body, else
        :meth:`CarBody.to_dict <railride.vehicle.car_body.CarBody.to_dict>`;
        ``networks`` is None when every element is a spring and a damper in
        parallel, else the changed groups (group -> expression, see
        :mod:`railride.vehicle.networks`); :meth:`from_dict` reads the dict
        back to an equal object.
        """
        out = {name: getattr(self, name) for name in PARAMETER_INFO}
        out["car_body"] = None if self.car_body is None else self.car_body.to_dict()
        out["networks"] = None if self.networks is None else self.networks.changed()
        return out

    @classmethod
    def from_dict(cls, data: dict, source: str = "parameters") -> "VehicleParameters":
        """Build from a mapping; unknown keys are an error, missing keys take Table 2.

        Parameters
        ----------
        data : dict
            Field name -> value (SI units); ``car_body`` (optional): None or
            the dict of :meth:`to_dict`; ``networks`` (optional): None or a
            dict of group -> expression.
        source : str
            Name used in error messages (e.g. the file name).

        Notes
        -----
        ``name`` and ``description`` (texts) may sit beside the parameters;
        the parameters not given are recorded in :attr:`defaulted`.
        """
        if not isinstance(data, dict):
            raise ParameterError(f"{source}: expected a table of parameters, got {type(data).__name__}")
        if isinstance(data.get("car_body"), dict):
            from .car_body import CarBody

            data = {**data, "car_body": CarBody.from_dict(data["car_body"], f"{source}: car_body")}
        unknown = [k for k in data if k not in PARAMETER_INFO and k not in _TEXT_KEYS and k not in ("car_body", "networks")]
        if unknown:
            raise ParameterError(
                f"{source}: unknown key {unknown[0]!r}; expected keys among {', '.join(PARAMETER_INFO)}, "
                f"{', '.join(_TEXT_KEYS)}"
            )
        data = {**data, "defaulted": frozenset(PARAMETER_INFO) - set(data)}
        if source == "parameters":
            return cls(**data)
        try:
            return cls(**data)
        except ParameterError as exc:
            raise ParameterError(f"{source}: {exc}") from None

    @classmethod
    def from_parameter_set(cls, name: str = DEFAULT_PARAMETER_SET) -> "VehicleParameters":
        """Build from a named parameter set of :data:`PARAMETER_SETS`.

        Parameters
        ----------
        name : str
            ``"table2"`` (the paper's Table 2 as printed, the default) or
            ``"cited-source"`` (Table 2's source as quoted in public code:
            vertical stages swapped, car body 41,750 kg).

        Raises
        ------
        ParameterError
            If ``name`` is not a known parameter set.

        Examples
        --------
        >>> VehicleParameters.from_parameter_set("cited-source").k_1z
        1180000.0
        """
        return cls(**parameter_set(name))

    @classmethod
    def from_toml(cls, path) -> "VehicleParameters":
        """Load a vehicle from a TOML file of ``symbol = value`` lines (SI units).

        Keys may sit at the top level or in a ``[vehicle]`` table. Keys that
        are absent take their Table 2 value; unknown keys are an error. An
        optional ``[car_body]`` table gives the bending modes (see
        :meth:`CarBody.from_table`; ``mode_shapes`` relative to the file).

        Parameters
        ----------
        path : str or pathlib.Path
            The TOML file.

        Returns
        -------
        VehicleParameters
        """
        import tomllib                  # here: ~6 ms that a run of the default vehicle does not need

        from .._textio import read_text

        if path is None or not isinstance(path, (str, os.PathLike)):
            raise ParameterError(f"vehicle file: expected a path to a TOML file, got {path!r}")
        path = Path(path)
        text = read_text(path, f"vehicle file {str(path)!r}", ParameterError, MAX_VEHICLE_FILE_BYTES)
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError(f"vehicle file {str(path)!r}: not valid TOML ({' '.join(str(exc).split())[:200]})") from None
        except RecursionError:
            raise ParameterError(f"vehicle file {str(path)!r}: not valid TOML (arrays or tables nested too "
                                 f"deeply)") from None
        where = f"vehicle file {str(path)!r}"
        try:
            body = _car_body_from_toml(data, path)
            networks = _networks_from_toml(data, path)
            texts = {k: data.pop(k) for k in _TEXT_KEYS if k in data} if isinstance(data.get("vehicle"), dict) else {}
            if set(data) == {"vehicle"} and isinstance(data["vehicle"], dict):
                twice = sorted(set(texts) & set(data["vehicle"]))
                if twice:
                    raise ParameterError(f"vehicle file {str(path)!r}: {twice[0]} given twice (top level and "
                                         f"[vehicle]); expected one")
                data = {**data["vehicle"], **texts}
            elif texts:
                data = {**data, **texts}
            params = cls.from_dict(data, source=where)
            if networks is not None:
                params = params.replace(networks=networks)
            return params if body is None else params.replace(car_body=body)
        except ParameterError as exc:       # every message names the file
            if str(exc).startswith(where):
                raise
            raise type(exc)(f"{where}: {exc}") from None

    def to_toml(self, path=None) -> str:
        """Return the TOML text; if ``path`` is given, write it atomically too.

        Parameters
        ----------
        path : str or pathlib.Path, optional
            File to write (replaced whole, never left half-written).

        Returns
        -------
        str
            TOML text that :meth:`from_toml` reads back to an equal object.
        """
        lines = ["# railride vehicle parameters, SI units (l_c, l_b are half distances)"]
        lines += [f"{k} = {_toml_string(getattr(self, k))}" for k in _TEXT_KEYS if getattr(self, k)]
        lines.append("[vehicle]")
        for name, (desc, unit, _) in PARAMETER_INFO.items():
            lines.append(f"{name} = {getattr(self, name)!r}  # {desc} [{unit}]")
        if self.car_body is not None:
            lines += [""] + self.car_body.to_toml_lines()
        if self.networks is not None and self.networks.changed():
            lines += ["", "[networks]"] + [f"{g} = {e!r}" for g, e in self.networks.changed().items()]
        text = "\n".join(lines) + "\n"
        if path is not None:
            from .._atomic import atomic_path

            with atomic_path(path, "vehicle file") as tmp:
                tmp.write_text(text, encoding="utf-8")
        return text


# ------------------------------------------------------ name and description
#: Text keys a vehicle file may carry beside the parameters.
_TEXT_KEYS = ("name", "description")

#: Longest accepted name / description. [characters]
_TEXT_LIMITS = {"name": 200, "description": 4000}


def _check_texts(p: VehicleParameters) -> None:
    for key, limit in _TEXT_LIMITS.items():
        v = getattr(p, key)
        if not isinstance(v, str):
            raise ParameterError(f"{key}: expected a text, got {type(v).__name__}")
        if len(v) > limit:
            raise ParameterError(f"{key}: expected at most {limit} characters, got {len(v)}")
        if any(ord(c) < 32 and c not in "\n\t" for c in v):
            raise ParameterError(f"{key}: expected printable text, got a control character")
    if not isinstance(p.defaulted, frozenset) or not p.defaulted <= set(PARAMETER_INFO):
        raise ParameterError(f"defaulted: expected a frozenset of parameter names, got {p.defaulted!r:.80}")


def _toml_string(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)      # a JSON string is a TOML basic string


# ------------------------------------------------------ flexible car body
def _check_car_body(p: VehicleParameters) -> None:
    """Refuse a car_body that is not a CarBody or does not reach the pivots."""
    if p.car_body is None:
        return
    from .car_body import CarBody

    if not isinstance(p.car_body, CarBody):
        raise ParameterError(f"car_body: expected a CarBody or None, got {type(p.car_body).__name__}")
    p.car_body.check_vehicle(p.m_c, p.I_c, p.l_c)


def _check_networks(p: VehicleParameters) -> None:
    """Accept a Networks or a dict of group -> expression; an all-default set is stored as None."""
    if p.networks is None:
        return
    from .networks import Networks

    nets = p.networks if isinstance(p.networks, Networks) else Networks(p.networks)
    object.__setattr__(p, "networks", None if nets.is_default else nets)


def _networks_from_toml(data: dict, path: Path):
    """Pop a ``[networks]`` table off the TOML data (top level or in [vehicle])."""
    from .networks import Networks

    for table in (data, data.get("vehicle") if isinstance(data.get("vehicle"), dict) else {}):
        if "networks" in table:
            try:
                return Networks(table.pop("networks"))
            except ParameterError as exc:
                raise ParameterError(f"vehicle file {str(path)!r}: [networks]: {exc}") from None
    return None


def _car_body_from_toml(data: dict, path: Path) -> CarBody | None:
    """Pop a ``[car_body]`` table off the TOML data (top level or in [vehicle])."""
    from .car_body import CarBody

    for table in (data, data.get("vehicle") if isinstance(data.get("vehicle"), dict) else {}):
        if "car_body" in table:
            return CarBody.from_table(table.pop("car_body"), base_dir=path.parent,
                                      source=f"vehicle file {str(path)!r}: [car_body]")
    return None
