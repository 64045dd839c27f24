"""The ``railride`` command line.

Each subcommand lives in its own module ``railride/cli/cmd_<name>.py`` that
defines ``register(subparsers)``; this module discovers them. The commands
only parse, call the library and present. Every :class:`RailrideError`
becomes one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys

from .._atomic import Terminated, install_signal_cleanup
from .._errors import RailrideError
from .._textio import shorten

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """Every option has one spelling: no prefix of it is accepted (``--freq`` is no ``--frequency``)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):  # one line, exit 2, no usage dump
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with every discovered subcommand.

    Returns
    -------
    argparse.ArgumentParser
        ``railride`` with one subparser per ``cmd_<name>`` module.
    """
    parser = _Parser(prog="railride", description="Railway ride comfort toolbox (9-DOF half-vehicle).")
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"railride {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    # the cmd_*.py files themselves (pkgutil.iter_modules would import inspect: ~15 ms of --help)
    names = sorted(f[:-3] for f in os.listdir(os.path.dirname(__file__)) if f.startswith("cmd_") and f.endswith(".py"))
    for name in names:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def _flag_names(parser, command) -> dict[str, str]:
    """Library-style names -> option string of the subcommand's options (for messages)."""
    sub = next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)
    p = sub.choices.get(command) if sub is not None and command else None
    out = {}
    for a in (p._actions if p is not None else ()):
        if a.option_strings and a.dest != "help":
            # the long spelling (an option has one), else its short one
            flag = next((o for o in a.option_strings if o.startswith("--")), max(a.option_strings, key=len))
            out[a.dest] = flag
            out.setdefault(flag.lstrip("-").replace("-", "_"), flag)
    return out


#: Library parameter names that are no option of the command, in the user's words.
_LIBRARY_WORDS = {
    "speed_kmh": "speed", "fs_hz": "sampling rate", "duration_s": "duration", "frequency_hz": "frequency",
    "f_max_hz": "highest frequency of the integration grid", "ramp_s": "fade-in time",
    "integration_time_s": "integration time", "max_wavelength_m": "longest wavelength",
    "min_wavelength_m": "shortest wavelength", "amplitude_m": "amplitude",
}
#: Messages about the content of a user's file: its keys are not rewritten as options.
_FILE_MESSAGES = ("study file ", "vehicle file ")
_UNIT_SUFFIX = re.compile(r"_(?:kmh|hz|s|m|ms|deg)$")
_IDENT = re.compile(r"(?<![\w.'-])([a-z][a-z0-9]*(?:_[a-z0-9]+)+)(?![\w'-])")


def _user_message(text: str, flags: dict[str, str]) -> str:
    """One line; library field names become the command's options (or plain words)."""
    line = " ".join(str(text).split())

    def repl(m):
        ident = m.group(1)
        bare = _UNIT_SUFFIX.sub("", ident)
        for cand in (ident, bare, bare.replace("_", "") if bare != ident else None):
            if cand and cand in flags and (cand == ident or bare != ident):
                return flags[cand]
        return _LIBRARY_WORDS.get(ident, ident)

    if line.startswith(_FILE_MESSAGES):      # the keys of a file the user wrote keep their names
        return line if len(line) <= 400 else line[:380] + f"... ({len(line)} characters)"
    line = _IDENT.sub(repl, line)
    head = re.match(r"([a-z][a-z0-9]*):", line)       # a one-word leading field (fs, amplitude), which
    if head:                                            # _IDENT leaves alone: the option if there is one
        word = head.group(1)
        flag = next((flags[word + s] for s in ("", "_hz", "_s", "_m", "_kmh") if word + s in flags), None)
        if flag is not None:
            line = flag + line[head.end(1):]
    return line if len(line) <= 400 else line[:380] + f"... ({len(line)} characters)"


#: Packages whose UserWarnings (scipy's IntegrationWarning and OptimizeWarning, python-control's and
#: cvxpy's solver notes) the command line does not print.
_NUMERICAL_PACKAGES = r"(scipy|control|cvxpy)(\.|$)"


def _filter_numerical_warnings() -> None:
    """Silence the numerical warnings of a command, by category; every other warning is printed.

    Floating-point and linear-algebra warnings (``RuntimeWarning``: numpy's
    overflow and invalid-value warnings, scipy's ``LinAlgWarning``, numpy's
    ``ComplexWarning``) and the ``UserWarning`` warnings raised inside scipy,
    python-control and cvxpy never reach the terminal as extra lines: the
    library checks its results instead. Every other warning (railride's
    own, matplotlib's, deprecations) is printed as Python prints it. Call
    inside :func:`warnings.catch_warnings`.
    """
    import warnings

    warnings.simplefilter("ignore", RuntimeWarning)
    warnings.filterwarnings("ignore", category=UserWarning, module=_NUMERICAL_PACKAGES)


def main(argv=None) -> int:
    """Entry point of the ``railride`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 on success, 2 for a bad input or a file error (one
        line on stderr), 130 when interrupted (128 + the signal number for
        SIGTERM / SIGHUP). An interrupt before the outputs are committed
        leaves every target file as it was; one after the commit names the
        outputs, which are complete (see :mod:`railride._atomic`).
    """
    try:
        return _main(argv)
    finally:
        if argv is None:                # the console script: nothing is left to interrupt, and a signal
            import signal               # during interpreter shutdown must not print a traceback

            for name in ("SIGINT", "SIGTERM", "SIGHUP"):
                if hasattr(signal, name):
                    signal.signal(getattr(signal, name), signal.SIG_IGN)


def _stopped(command, what: str) -> str:
    from .._atomic import COMMITTED

    head = f"railride{' ' + command if command else ''}: {what}"
    if not COMMITTED:
        return head
    names = ", ".join(shorten(p, 120) for p in dict.fromkeys(COMMITTED))
    return f"{head} after writing {names} (complete)"


def _main(argv) -> int:
    from .._atomic import COMMITTED

    COMMITTED.clear()                   # what this run commits (main may run several times in a process)
    command, flags = None, {}
    try:
        install_signal_cleanup()
        try:
            import warnings

            parser = build_parser()
            args = parser.parse_args(argv)  # --help and bad options exit here, before the numerical stack loads
            command = args.command
            if "matplotlib" in sys.modules:
                sys.modules["matplotlib"].use("Agg")  # the command line draws to files only
            else:  # the same, without importing matplotlib for the commands that draw nothing
                os.environ["MPLBACKEND"] = "Agg"
            flags = _flag_names(parser, command)
            import numpy as np

            with warnings.catch_warnings(), np.errstate(all="ignore"):
                _filter_numerical_warnings()
                from ._common import set_current_args

                set_current_args(args)  # emit_json states the provenance of these options
                rc = args.func(args)
        except RailrideError as exc:
            print(f"railride {command}: error: {_user_message(exc, flags)}", file=sys.stderr)
            return 2
        except OSError as exc:
            fname = getattr(exc, "filename", None)
            name = "" if not fname else f" {shorten(fname, 120)}"
            print(f"railride {command}: error: file{name}: {_user_message(exc.strerror or exc, {})}",
                  file=sys.stderr)
            return 2
        except (MemoryError, OverflowError, ZeroDivisionError, FloatingPointError) as exc:
            print(f"railride {command}: error: numbers out of range ({type(exc).__name__}: "
                  f"{_user_message(exc, {})})", file=sys.stderr)
            return 2
        return 0 if rc is None else int(rc)
    except KeyboardInterrupt:
        print(_stopped(command, "interrupted"), file=sys.stderr)
        return 130
    except Terminated as exc:
        print(_stopped(command, f"terminated by signal {exc.signum}"), file=sys.stderr)
        return 128 + exc.signum
