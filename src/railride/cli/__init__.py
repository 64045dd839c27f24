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
    return _build_parser()


def _build_parser(only: str | None = None, *, every: bool = True) -> argparse.ArgumentParser:
    """The parser; unless ``every``, only the subcommand ``only`` gets its options (the others their name and help).

    What a run needs: ``railride sweep ...`` parses with the options of
    ``sweep`` alone, and ``railride --help``, a misspelt command or none
    list every command as the full parser does, without building the
    options of any (~10 ms of every start).
    """
    parser = _Parser(prog="railride", description="Railway ride comfort toolbox (9-DOF half-vehicle).")
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"railride {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    target = sub if every else _OneCommand(sub, only)
    # the cmd_*.py files themselves (pkgutil.iter_modules would import inspect: ~15 ms of --help)
    names = sorted(f[:-3] for f in os.listdir(os.path.dirname(__file__)) if f.startswith("cmd_") and f.endswith(".py"))
    for name in names:
        importlib.import_module(f"{__name__}.{name}").register(target)
    return parser


def _command_word(argv) -> str | None:
    """The subcommand a command line names: its first word that is no option (railride's own take no value)."""
    words = sys.argv[1:] if argv is None else argv
    return next((w for w in words if not str(w).startswith("-")), None)


class _OneCommand:
    """The subparsers of :func:`_build_parser` as a ``register`` function sees them: one command built whole.

    ``add_parser(name, ...)`` adds the subcommand (its name and help are
    listed by ``--help`` and an unknown command's message); only for
    ``only`` does it return the subparser itself, for the others an object
    that takes every call and builds nothing.
    """

    def __init__(self, sub, only):
        self._sub, self._only = sub, only

    def add_parser(self, name, **kwargs):
        p = self._sub.add_parser(name, **kwargs)
        return p if name == self._only else _Unbuilt()


class _Unbuilt:
    """The options of a subcommand that is not run: every call (add_argument, groups, set_defaults) ignored."""

    def __getattr__(self, name):
        return self._ignore

    def _ignore(self, *args, **kwargs):
        return self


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
    library checks its results instead. Every other ``UserWarning``
    (railride's own, matplotlib's) is printed as one line, ``railride
    COMMAND: warning: MESSAGE``, once (:func:`._common.warning_line`); other
    warnings (deprecations) as Python prints them. Call inside
    :func:`warnings.catch_warnings`.
    """
    import warnings

    warnings.simplefilter("ignore", RuntimeWarning)
    warnings.filterwarnings("ignore", category=UserWarning, module=_NUMERICAL_PACKAGES)
    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, UserWarning):
            from ._common import current_command, warning_line

            warning_line(current_command(), message)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show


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
            import gc                   # during interpreter shutdown must not print a traceback
            import signal

            for name in ("SIGINT", "SIGTERM", "SIGHUP"):
                if hasattr(signal, name):
                    signal.signal(getattr(signal, name), signal.SIG_IGN)
            # the process ends now: the full collections of interpreter shutdown (each ~20 ms over the
            # ~40,000 objects of numpy and scipy, 50-80 ms in all) would only free what the exit frees
            gc.freeze()


#: glibc's mallopt parameters (malloc.h) and the values the console script sets
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024
_TRIM_THRESHOLD_BYTES = 1024 * 1024 * 1024


def _keep_freed_memory() -> bool:
    """Let glibc's allocator keep the memory this process frees, for its next arrays.

    A batched evaluation allocates its arrays afresh for every chunk (a few
    MB each). By default glibc serves such blocks with ``mmap`` and
    returns them to the system when they are freed, so every chunk faults
    its memory in again: ~54,000 page faults and ~0.15 s of system time in
    a serial 201 x 201 track sweep, ~107,000 with ``--workers 2``. With
    the mmap threshold at 32 MiB and the trim threshold at 1 GiB (the
    ``mallopt`` parameters ``M_MMAP_THRESHOLD`` and ``M_TRIM_THRESHOLD``,
    also settable as ``MALLOC_MMAP_THRESHOLD_`` / ``MALLOC_TRIM_THRESHOLD_``)
    the heap keeps them: a fourth of the faults, 5-10 % of a sweep's time
    (``docs/scaling.md``). The process holds its peak heap until it ends,
    which for a command is a moment later; blocks of 32 MiB and more are
    still returned. The forked workers of ``--workers`` inherit it. The
    console script calls it for its own process; the library never does.
    The numbers do not change (the allocator decides where arrays live,
    not what is computed).

    Returns
    -------
    bool
        Whether the thresholds were set: False where the C library is not
        glibc (musl, macOS, Windows), where nothing is changed.
    """
    try:
        if not os.confstr("CS_GNU_LIBC_VERSION").startswith("glibc"):
            return False
        import ctypes                   # loaded by numpy already

        mallopt = ctypes.CDLL(None).mallopt
    except (AttributeError, OSError, TypeError, ValueError):
        return False
    mmap_set = mallopt(_M_MMAP_THRESHOLD, _MMAP_THRESHOLD_BYTES)      # 1 on success
    trim_set = mallopt(_M_TRIM_THRESHOLD, _TRIM_THRESHOLD_BYTES)
    return bool(mmap_set and trim_set)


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
    from ._common import forget_warnings

    forget_warnings()                   # and the warning lines it printed: each run prints its own once
    command, flags = None, {}
    try:
        install_signal_cleanup()
        try:
            import warnings

            parser = _build_parser(_command_word(argv), every=False)
            args = parser.parse_args(argv)  # --help and bad options exit here, before the numerical stack loads
            command = args.command
            if "matplotlib" in sys.modules:
                sys.modules["matplotlib"].use("Agg")  # the command line draws to files only
            else:  # the same, without importing matplotlib for the commands that draw nothing
                os.environ["MPLBACKEND"] = "Agg"
            flags = _flag_names(parser, command)
            import numpy as np

            if argv is None:            # the console script's own process
                _keep_freed_memory()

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
