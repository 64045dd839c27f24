"""Atomic file output: stage every output beside its target, then rename them all.

:func:`atomic_outputs` is the one mechanism. Before any work it refuses
duplicate targets, targets that are directories and directories that do not
exist or cannot be written (it creates the temporary files there, which is
the real test of writability); the caller writes each output to its
temporary; only when the whole block succeeded are the temporaries renamed
onto the targets, one after the other. A failure inside the block — an
exception, or a signal the command line turns into one (see
:func:`install_signal_cleanup`) — leaves every target as it was and no
temporary behind. A new file gets the ordinary permissions (0666 less the
umask), not the 0600 of :func:`tempfile.mkstemp`; a file that is replaced keeps
its permission bits (a read-only 0444 target stays read-only).

Signals and the commit (the rule): the renames are the point of no return.
SIGINT, SIGTERM and SIGHUP are held back (blocked) while they run, so the
targets are either all as they were or all new. A signal that arrives before
the commit leaves every target unchanged; one that arrives during or after it
interrupts nothing that was written: the command line exits 130 (128 + the
signal number) and names the outputs that were written in full
(:data:`COMMITTED`). An error while writing a temporary (a full disk, a
file-size limit) is reported with the target's name, never the temporary's.

:func:`atomic_path` is the one-output form.
"""

from __future__ import annotations

import errno
import os
import signal
import stat
import threading
from contextlib import contextmanager
from pathlib import Path

from ._errors import ParameterError

__all__ = ["atomic_path", "atomic_outputs", "install_signal_cleanup", "Terminated", "COMMITTED"]

#: Temporaries of every atomic block now open (removed by the signal handlers).
_LIVE: set = set()

#: Targets committed (renamed into place) so far in this process, in order.
COMMITTED: list = []

_HELD = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


class Terminated(BaseException):
    """Raised by the handlers of :func:`install_signal_cleanup` on SIGTERM / SIGHUP."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _remove_live() -> None:
    for tmp in list(_LIVE):
        try:
            os.unlink(tmp)
        except OSError:
            pass
        _LIVE.discard(tmp)


def _handler(signum, frame):
    _remove_live()
    raise Terminated(signum)


def install_signal_cleanup() -> None:
    """Turn SIGTERM and SIGHUP into :class:`Terminated` (SIGINT already raises KeyboardInterrupt).

    The exception unwinds every open :func:`atomic_outputs` block, which
    removes its temporaries; the handler also removes them first, in case the
    program is stopped before unwinding completes. Call it once, from the main
    thread (the command line does).
    """
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None:
            signal.signal(sig, _handler)


_WRITE_ERRNOS = {errno.ENOSPC, errno.EFBIG, getattr(errno, "EDQUOT", errno.ENOSPC)}


def _defer(signum, frame) -> None:
    _DEFERRED.append(signum)


#: Signals that arrived while a commit held them (delivered again after it).
_DEFERRED: list = []


def _hold_signals():
    """Hold SIGINT/SIGTERM/SIGHUP back during a commit (None outside the main thread).

    Two layers, because a process-directed signal may be taken by any thread
    (a process pool's management thread, tqdm's monitor, dask's): the main
    thread blocks the signals (``pthread_sigmask``), and their Python-level
    handlers, which always run in the main thread whichever thread took the
    signal, only record them until :func:`_release_signals`.
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    handlers = {}
    for sig in _HELD:
        try:
            handlers[sig] = signal.signal(sig, _defer)
        except (ValueError, OSError, TypeError):      # not settable here: left as it is
            pass
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD) if hasattr(signal, "pthread_sigmask") else None
    return mask, handlers


def _release_signals(old) -> None:
    """Undo :func:`_hold_signals`; a signal held back is delivered now, to its own handler."""
    if old is None:
        return
    mask, handlers = old
    if mask is not None:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)     # a pending one reaches _defer
    for sig, handler in handlers.items():
        signal.signal(sig, handler if handler is not None else signal.SIG_DFL)
    if _DEFERRED:
        sig = _DEFERRED[0]
        _DEFERRED.clear()
        signal.raise_signal(sig)


def _check_targets(targets) -> list[tuple[Path, str, str | None]]:
    out, seen = [], {}
    for item in targets:
        path, label, suffix = (tuple(item) + (None, None))[:3] if isinstance(item, (tuple, list)) else (item, None, None)
        path = Path(path)
        label = label or "file"
        parent = path.parent if str(path.parent) else Path(".")
        if not parent.is_dir():
            raise ParameterError(f"{label} {str(path)!r}: directory {str(parent)!r} does not exist")
        if path.is_dir():
            raise ParameterError(f"{label} {str(path)!r}: is a directory; expected a file name")
        try:
            mode = os.stat(path).st_mode
        except OSError:
            mode = None
        if mode is not None and not stat.S_ISREG(mode):   # renaming over /dev/null would replace the device
            kind = "a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "a device" if stat.S_ISCHR(mode) or \
                stat.S_ISBLK(mode) else "not a regular file"
            raise ParameterError(f"{label} {str(path)!r}: is {kind}; expected a regular file or a new name")
        key = os.path.normcase(os.path.realpath(path))
        if key in seen:
            raise ParameterError(f"{label} {str(path)!r}: the same file as {seen[key]}; "
                                 f"expected a separate file for each output")
        seen[key] = f"{label} {str(path)!r}"
        out.append((path, label, suffix))
    return out


@contextmanager
def atomic_outputs(targets):
    """Stage several outputs and commit them together, or not at all.

    Parameters
    ----------
    targets : iterable
        Each item is a path, or a tuple ``(path, label)`` or ``(path, label,
        suffix)``: ``label`` names the option or field in messages (default
        ``"file"``), ``suffix`` is that of the temporary file (default the
        target's, so that format detection by suffix still works).

    Yields
    ------
    list of Path
        One temporary path per target, in order, already created (empty).

    Raises
    ------
    ParameterError
        Before the block: a missing directory, a directory, FIFO or device
        as target, or two targets that are the same file.
    OSError
        A directory that cannot be written (named by the target's path).
    """
    import tempfile                      # here: tempfile (with shutil) is ~15 ms of every --help

    checked = _check_targets(targets)
    tmps: list[Path] = []
    try:
        for path, _label, suffix in checked:
            parent = path.parent if str(path.parent) else Path(".")
            try:
                fd, tmp = tempfile.mkstemp(dir=parent, prefix=f".{path.stem}.",
                                           suffix=path.suffix if suffix is None else suffix)
            except OSError as exc:
                raise OSError(exc.errno, f"cannot write in directory {str(parent)!r} "
                                         f"({exc.strerror})", str(path)) from None
            os.close(fd)
            tmps.append(Path(tmp))
            _LIVE.add(tmp)
        try:
            yield list(tmps)
        except OSError as exc:          # a full disk or a file-size limit: name the target, not the temporary
            names = {str(t): str(p) for (p, _, _), t in zip(checked, tmps)}
            fname = getattr(exc, "filename", None)
            target = names.get(str(fname)) if fname is not None else \
                ", ".join(str(p) for p, _, _ in checked) if exc.errno in _WRITE_ERRNOS else None
            if target is None:
                raise
            raise OSError(exc.errno, exc.strerror or str(exc), target) from None
        umask_mode = 0o666 & ~_umask()
        for (path, label, _), tmp in zip(checked, tmps):
            if not tmp.exists():
                raise ParameterError(f"{label} {str(path)!r}: the output was not written")
            try:
                mode = stat.S_IMODE(os.stat(path).st_mode)      # a replaced file keeps its mode
            except OSError:
                mode = umask_mode
            os.chmod(tmp, mode)
        held = _hold_signals()
        try:
            for (path, _label, _), tmp in zip(checked, tmps):
                try:
                    os.replace(tmp, path)
                except OSError as exc:
                    raise OSError(exc.errno, exc.strerror, str(path)) from None
                _LIVE.discard(str(tmp))
                COMMITTED.append(str(path))
        finally:
            _release_signals(held)      # a signal held back is delivered now, after the commit
    finally:
        for tmp in tmps:
            _LIVE.discard(str(tmp))
            try:
                if tmp.exists():
                    tmp.unlink()
            except OSError:
                pass


@contextmanager
def atomic_path(path, label: str = "file", suffix: str | None = None):
    """Yield a temporary path; on success move it to ``path``.

    Parameters
    ----------
    path : str or Path
        Target file.
    label : str
        Name of the option or field, for the error message.
    suffix : str, optional
        Suffix of the temporary file (default that of ``path``, so that
        format detection by suffix still works).
    """
    with atomic_outputs([(path, label, suffix)]) as (tmp,):
        yield tmp
