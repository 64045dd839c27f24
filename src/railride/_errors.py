"""Exception types of railride.

Every exception subclasses a builtin (mostly :class:`ValueError`) so that
``except ValueError`` keeps working, and carries a message that names the
field, the value received and what was expected. The command-line interface
turns any :class:`RailrideError` into one line on stderr and exit status 2.
"""

__all__ = [
    "RailrideError",
    "ParameterError",
    "ModelError",
    "ImproperOutputError",
    "SignalError",
    "WeightingError",
    "TrackError",
    "OptimizationError",
    "ControllerError",
    "ArgumentTypeError",
    "ResultKeyError",
    "ReportError",
]


class RailrideError(Exception):
    """Base class of every error railride raises on purpose."""


class ParameterError(RailrideError, ValueError):
    """A vehicle parameter, weight or option has an invalid value."""


class ModelError(RailrideError, ValueError):
    """A model was asked for an input, output or form it does not have."""


class ImproperOutputError(ModelError):
    """An output is improper (non-causal) in the requested input form."""


class SignalError(RailrideError, ValueError):
    """A sampled signal or measurement file is unusable as given."""


class WeightingError(RailrideError, ValueError):
    """An unknown weighting or a weighting used outside its valid range."""


class TrackError(RailrideError, ValueError):
    """An unknown or malformed track spectrum, or an invalid speed."""


class OptimizationError(RailrideError, ValueError):
    """Invalid bounds, objective or constraint for an optimization."""


class ControllerError(RailrideError, ValueError):
    """An invalid active-suspension layout, weight or synthesis problem."""


class ArgumentTypeError(ParameterError, TypeError):
    """An argument of the wrong kind of object (also a :class:`TypeError`)."""


class ResultKeyError(RailrideError, KeyError):
    """A result was asked for a design, output or case it does not hold (also a :class:`KeyError`)."""

    def __str__(self):                  # the message itself, not KeyError's quoted repr
        return str(self.args[0]) if self.args else ""


class ReportError(RailrideError, RuntimeError):
    """A report could not be typeset (also a :class:`RuntimeError`): the Typst compiler refused its source."""
