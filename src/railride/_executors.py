"""Where the chunks of a sweep or an optimization run: here, local processes, or a dask cluster.

:func:`executor` builds what the library's ``executor=`` parameters take:
``None`` (serial, in this process), a :class:`concurrent.futures.ProcessPoolExecutor`,
or the :class:`concurrent.futures.Executor` of a ``dask.distributed`` client
connected to a running scheduler. The command line's ``--workers N`` and
``--scheduler ADDRESS`` (parsed in :mod:`railride.cli._common`) end here.
The chunks are the same in every case, so the results are identical to the
serial run.

Every worker runs its BLAS with one thread (:func:`one_blas_thread`): the
chunks are many small batched solves, and a multi-threaded BLAS in each of
two processes on two cores makes them fight for the cores (5-7 times slower
than serial). The process that enters :func:`executor` runs one BLAS thread
too, for the block (:func:`_one_blas_thread_here`), serial runs included: a
multi-threaded BLAS rounds some products differently (the last digit or two
of a 201 x 201 track sweep), and one thread is no slower for these sizes, so
the numbers do not depend on ``--workers``.

Imports nothing of the numerical stack, and at first only what ``--help``
needs (:func:`scheduler_address`, the type of ``--scheduler``): pickle,
concurrent.futures, socket and threading when a run uses them; dask only for
a scheduler.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import re

from ._errors import ParameterError

__all__ = ["executor", "CallerRuns", "CHUNKS_AHEAD_MIN", "usable_cpus", "executor_workers", "one_blas_thread",
           "SCHEDULER_TIMEOUT_S", "BLAS_THREAD_VARIABLES", "scheduler_address", "map_chunks", "in_other_processes"]

#: How long to wait for a dask scheduler to answer. [s]
SCHEDULER_TIMEOUT_S = 10.0

#: The environment variables that set the thread count of the BLAS / OpenMP
#: libraries a worker loads after :func:`one_blas_thread` ran.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                         "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")

_LIMITED_PID = None          # the process in which one_blas_thread() last ran


def one_blas_thread() -> None:
    """Run this process's BLAS and OpenMP libraries with one thread each, from now on.

    Called in every worker process before its first chunk: the libraries
    already loaded (numpy's and scipy's OpenBLAS, by a forked worker) are
    limited with :func:`threadpoolctl.threadpool_limits`, and the
    environment variables of :data:`BLAS_THREAD_VARIABLES` are set to 1 for
    the libraries the worker loads later. Once per process (a second call
    returns at once). The process that runs :func:`executor` is limited
    for its block only (:func:`_one_blas_thread_here`).
    """
    global _LIMITED_PID
    if _LIMITED_PID == os.getpid():
        return
    for name in BLAS_THREAD_VARIABLES:
        os.environ[name] = "1"
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)
    _LIMITED_PID = os.getpid()


@contextlib.contextmanager
def _one_blas_thread_here():
    """This process's BLAS and OpenMP libraries with one thread each while the block runs.

    The libraries already loaded are limited with
    :func:`threadpoolctl.threadpool_limits` and restored afterwards; the
    environment variables of :data:`BLAS_THREAD_VARIABLES` are 1 during the
    block (for a library loaded in it, e.g. scipy's OpenBLAS at its first
    import, which then keeps one thread) and restored afterwards.
    """
    saved = {name: os.environ.get(name) for name in BLAS_THREAD_VARIABLES}
    for name in BLAS_THREAD_VARIABLES:
        os.environ[name] = "1"
    try:
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1):
            yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _in_one_blas_thread(fn, /, *args, **kwargs):
    """Top-level (picklable) task wrapper: ``fn(*args, **kwargs)`` after :func:`one_blas_thread`."""
    one_blas_thread()
    return fn(*args, **kwargs)


def _one_blas_thread_executor(inner, workers: int):
    """An executor whose tasks run after :func:`one_blas_thread` in the worker (for dask workers)."""
    from concurrent.futures import Executor

    class _OneBlasThread(Executor):
        _railride_processes = True          # dask workers are processes (in_other_processes)

        def __init__(self, inner, workers: int):
            self._inner, self.workers = inner, workers

        def submit(self, fn, /, *args, **kwargs):
            return self._inner.submit(_in_one_blas_thread, fn, *args, **kwargs)

        def shutdown(self, wait=True, **kwargs):
            return self._inner.shutdown(wait=wait, **kwargs)

    return _OneBlasThread(inner, workers)


#: Objects the chunks of :func:`map_chunks` were sent with, in a worker: (token, thread) -> object
#: (the last few; a long-lived dask worker keeps no more).
_SHARED: dict = {}
_SHARED_KEEP = 16
_TOKENS = itertools.count()


def _shared_call(token, payload, method, chunk):
    """Top-level (picklable) task of :func:`map_chunks`: ``obj.method(chunk)``, the object unpickled once
    per worker process and thread (its caches stay warm from one chunk to the next, as in the serial
    run; threads do not share one copy, as the serial run's object is not shared either)."""
    import threading

    key = (token, threading.get_ident())
    obj = _SHARED.get(key)
    if obj is None:
        import pickle

        obj = _keep(key, pickle.loads(payload))
    return getattr(obj, method)(chunk)


def _keep(key, obj):
    """``obj`` kept in :data:`_SHARED` under ``key`` (the oldest dropped beyond :data:`_SHARED_KEEP`)."""
    while len(_SHARED) >= _SHARED_KEEP:
        _SHARED.pop(next(iter(_SHARED)), None)
    _SHARED[key] = obj
    return obj


def map_chunks(executor, obj, method: str, chunks, progress=None, sizes=None, warm=None) -> list:
    """``[obj.method(c) for c in chunks]``, the chunks run on ``executor``.

    One task per chunk, submitted in order: the workers take the next
    chunk as they finish one, so a worker held up (e.g. by a chunk that
    needs a slower fallback, or by an import only it needs) takes fewer
    chunks, and the tail is one chunk long (with a :class:`CallerRuns`,
    :meth:`~CallerRuns.submit_chunk`: a worker's next chunk is sent while
    it runs one, until few are left; a worker held up that long can leave
    one more for the end). ``obj`` is pickled once; each
    worker process (each thread of a threaded worker) unpickles it once, at
    its first chunk, and keeps it for the rest, so that what ``obj`` caches on its first chunk (as the
    serial loop's object does) is computed once per worker, not per
    chunk. The chunks are those of the serial loop, so the results are
    the same.

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Where the chunks run.
    obj : object
        A picklable object with the method.
    method : str
        The name of the method applied to each chunk.
    chunks : sequence
        The chunks, in order.
    progress : callable, optional
        Called with ``sizes[i]`` (default 1) as chunk ``i`` is collected, in order.
    sizes : sequence of int, optional
        What each chunk counts for ``progress``.
    warm : object, optional
        With a :class:`CallerRuns`: an argument of ``method`` (e.g. one
        design of the first chunk) run here before ``obj`` is pickled, its
        result dropped, so that the workers receive what ``obj`` caches and
        the modules it imports without waiting for a whole chunk here.
        Default: the first chunk itself is run here first (its result kept).

    Returns
    -------
    list
        The results, in the order of ``chunks``.
    """
    import pickle

    token = f"{os.getpid()}-{next(_TOKENS)}-{id(obj)}"
    out = []
    if isinstance(executor, CallerRuns) and chunks:
        # the first chunk (or ``warm``) here, before obj is pickled: the workers receive what it caches
        # (and a pool forked now has the modules it imported); the chunks run here use obj itself
        import threading

        if warm is None:
            out.append(getattr(obj, method)(chunks[0]))
            if progress is not None:
                progress(1 if sizes is None else sizes[0])
        else:
            getattr(obj, method)(warm)
        _keep((token, threading.get_ident()), obj)
    payload = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    submit = executor.submit_chunk if isinstance(executor, CallerRuns) else executor.submit
    futures = [submit(_shared_call, token, payload, method, c) for c in chunks[len(out):]]
    try:
        for i, fut in enumerate(futures, len(out)):
            out.append(fut.result())
            if progress is not None:
                progress(1 if sizes is None else sizes[i])
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    return out


def in_other_processes(executor) -> bool:
    """Whether ``executor`` runs its tasks in processes of their own (not threads of this one).

    True for a :class:`~concurrent.futures.ProcessPoolExecutor` and for the
    dask executor of :func:`executor`; False for ``None``, a thread pool
    or an executor of unknown kind. Work that is not thread-safe (drawing
    matplotlib figures) goes only to an executor of processes.

    Parameters
    ----------
    executor : concurrent.futures.Executor or None

    Returns
    -------
    bool
    """
    if executor is None:
        return False
    if getattr(executor, "_railride_processes", False):
        return True
    from concurrent.futures import ProcessPoolExecutor

    return isinstance(executor, ProcessPoolExecutor)


def executor_workers(executor) -> int:
    """How many tasks ``executor`` runs at once, to size its chunks (at least 1).

    Parameters
    ----------
    executor : concurrent.futures.Executor or None
        ``None`` (serial): 1. An executor of :func:`executor` knows its
        workers; another :class:`~concurrent.futures.ProcessPoolExecutor` or
        :class:`~concurrent.futures.ThreadPoolExecutor` gives its
        ``max_workers``; any other executor counts as :func:`usable_cpus`.

    Returns
    -------
    int
    """
    if executor is None:
        return 1
    n = getattr(executor, "workers", None) or getattr(executor, "_max_workers", None) or usable_cpus()
    return max(int(n), 1)


def usable_cpus() -> int:
    """The number of CPUs this process may run on (at least 1)."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):  # not on Linux
        return max(os.cpu_count() or 1, 1)


def _check_workers(workers) -> int:
    limit = usable_cpus()
    if isinstance(workers, bool) or not isinstance(workers, int):
        raise ParameterError(f"workers: expected an integer number of processes, got {workers!r}")
    if workers < 1:
        raise ParameterError(f"workers: expected 1 to {limit} processes, got {workers}")
    if workers > limit:
        raise ParameterError(f"workers: expected 1 to {limit} processes (the CPUs this process may use), "
                             f"got {workers}; for more, run a dask cluster and give --scheduler")
    return workers


@contextlib.contextmanager
def executor(workers: int | None = None, scheduler: str | None = None, timeout_s: float | None = None):
    """Yield the executor of a run: ``None`` (serial), local processes or a dask scheduler.

    Parameters
    ----------
    workers : int, optional
        Number of local processes, 1 to :func:`usable_cpus`. 1 (or ``None``)
        runs serially in this process; 2 or more start a
        :class:`~concurrent.futures.ProcessPoolExecutor` that is shut down
        when the block ends.
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler, e.g.
        ``tcp://10.0.0.5:8786``. The client is closed when the block ends
        (the cluster keeps running). Not together with ``workers``.
    timeout_s : float, optional
        How long to wait for the scheduler to answer (default
        :data:`SCHEDULER_TIMEOUT_S`). [s]

    Yields
    ------
    concurrent.futures.Executor or None
        What the library's ``executor=`` parameters take.

    Raises
    ------
    ParameterError
        ``workers`` below 1 or above the usable CPUs, both arguments given,
        dask.distributed not installed, or no scheduler answering at
        ``scheduler`` within ``timeout_s``.

    Notes
    -----
    The workers of both kinds run with one BLAS thread
    (:func:`one_blas_thread`): the pool's processes from their initializer,
    the dask workers before their first task of this run (and from then on;
    an in-process cluster, ``processes=False``, is this process). This
    process runs one BLAS thread while the block runs, serial or not
    (:func:`_one_blas_thread_here`), so that the numbers are the same
    whatever the executor.
    """
    if workers is not None and scheduler is not None:
        raise ParameterError(f"workers, scheduler: expected one of them, got workers {workers} and "
                             f"scheduler {scheduler!r}")
    if scheduler is not None:
        with _dask_executor(str(scheduler), SCHEDULER_TIMEOUT_S if timeout_s is None else timeout_s) as ex, \
                _one_blas_thread_here():
            yield ex
        return
    if workers is None or _check_workers(workers) == 1:
        with _one_blas_thread_here():
            yield None
        return
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers - 1, initializer=_worker_start, mp_context=_start_context()) as pool, \
            _one_blas_thread_here():
        yield CallerRuns(pool, workers)


#: :meth:`CallerRuns.submit_chunk`: a chunk may wait in the pool behind a running one while more
#: than this many times ``workers`` tasks wait.
CHUNKS_AHEAD_MIN = 2


class CallerRuns:
    """``workers`` processes: this one and a pool of ``workers - 1``; this one runs tasks while it waits.

    The tasks wait in one queue, in the order they were submitted. The pool
    is given one task per worker process at a time (the oldest, as a
    worker finishes one); when this process asks for a result that is not
    ready, it runs a task here instead of waiting: that task itself if
    nobody has started it, else a task submitted with :meth:`submit_here`,
    else the newest of the queue (so that the last tasks, often the
    largest, are not left to one process at the end). So this
    process, otherwise idle while the workers compute, is one of the
    workers; the work is shared as it finishes, however long each task is;
    and a task that needs a library only this process has imported
    (python-control, for the controller designs) can be kept here; a
    worker that has nothing to do takes a task of :meth:`submit_idle` (an
    import later tasks need), if one is left; the chunks of a batched
    evaluation (:meth:`submit_chunk`) may also wait in the pool, up to one
    per worker, behind the ones they run, while many are left. The
    tasks are the same functions of the same arguments wherever they run,
    so the numbers are the same.

    Submit and wait from one thread. The futures it returns have
    ``result()``, ``done()`` and ``cancel()``.

    Parameters
    ----------
    pool : concurrent.futures.Executor
        The other processes (``workers - 1`` of them).
    workers : int
        All the processes that compute, this one included (what
        :func:`executor_workers` reports).
    """

    _railride_processes = True          # the pool's tasks run in processes (in_other_processes)

    def __init__(self, pool, workers: int):
        import collections
        import threading

        self._pool, self.workers = pool, workers
        self._lock = threading.RLock()  # the pool's result thread hands on the next task
        self._queue = collections.deque()   # tasks not yet started, for the pool or here
        self._here: list = []           # tasks for this process only, not yet run
        self._idle: list = []           # (fn, args, kwargs) for a pool worker that finds no task waiting
        self._in_pool = 0

    def submit(self, fn, /, *args, **kwargs):
        """A task for the pool or for this process, whichever is free first."""
        task = _Task(self, fn, args, kwargs)
        with self._lock:
            self._queue.append(task)
            self._feed()
        return task

    def submit_chunk(self, fn, /, *args, **kwargs):
        """A task like :meth:`submit`'s, one of many of about the same length (the chunks of :func:`map_chunks`).

        The pool may be given such a task while each of its workers has one
        already (up to ``workers - 1`` more in all, in the pool's shared
        queue), as long as more than :data:`CHUNKS_AHEAD_MIN` times
        ``workers`` tasks wait: it waits there, sent, so that a worker
        starts its next chunk as it ends one instead of waiting for this
        process's threads to hand it over (they need the GIL, which this
        process's own chunk holds; ~2 ms a chunk). Near the end (fewer
        waiting) the pool gets one task per worker again, so that a task
        this process could take is not left queued behind a running one;
        only a worker held up for longer than this process takes for the
        waiting tasks (e.g. by a chunk with a slow fallback) leaves its
        queued chunk for the end, at most one chunk more in the tail.

        Meant for chunks in flight on their own (:func:`map_chunks`): every
        task waiting counts, so a chunk could also be sent ahead behind a
        long task of :meth:`submit` in the pool.
        """
        task = _Task(self, fn, args, kwargs, chunk=True)
        with self._lock:
            self._queue.append(task)
            self._feed()
        return task

    def submit_here(self, fn, /, *args, **kwargs):
        """A task for this process only, run when this process first waits (or asks for its result)."""
        task = _Task(self, fn, args, kwargs)
        self._here.append(task)
        return task

    def submit_idle(self, fn, /, *args, **kwargs) -> None:
        """A task for each pool worker, run when it has no task and finds none waiting, e.g. an import.

        For work that later tasks would otherwise do first (importing what
        the tasks import), in what would be idle time. One copy per pool process (a
        copy goes to whichever worker is free, so with more than one a
        worker may take two and another none: the work must be harmless to
        repeat, as an import is); each at once if a worker is free and the
        queue empty, else when a worker finishes a task and finds the queue
        empty. Never run here; a copy not started before the block of
        :func:`executor` ends is dropped; no result (an error in it is
        ignored: the later tasks do the same work themselves).
        """
        with self._lock:
            self._idle.extend([(fn, args, kwargs)] * (self.workers - 1))
            self._feed_idle()

    def _to_pool(self, fn, args, kwargs):
        """``fn(*args, **kwargs)`` submitted to the pool and counted (under the lock); None if it shuts down."""
        try:
            future = self._pool.submit(fn, *args, **kwargs)
        except RuntimeError:            # the pool is shutting down (the block ended, or an error ended the run)
            return None
        self._in_pool += 1
        future.add_done_callback(self._pool_done)
        return future

    def _feed(self) -> None:
        """Give the pool the next tasks while it has a worker without one (under the lock); a chunk
        also while each has one and many wait (:meth:`submit_chunk`)."""
        slots = self.workers - 1
        while self._queue:
            if self._in_pool >= slots and not (self._queue[0]._chunk and self._in_pool < 2 * slots
                                               and len(self._queue) > CHUNKS_AHEAD_MIN * self.workers):
                return
            task = self._queue.popleft()
            future = self._to_pool(*task._call)
            if future is None:
                self._queue.appendleft(task)
                return
            task._future = future

    def _feed_idle(self) -> None:
        """Give the free pool workers the oldest idle-time tasks if no task waits (under the lock)."""
        while self._idle and not self._queue and self._in_pool < self.workers - 1:
            if self._to_pool(*self._idle.pop(0)) is None:    # shutting down: dropped
                return

    def _pool_done(self, _future) -> None:
        with self._lock:
            self._in_pool -= 1
            self._feed()
            self._feed_idle()

    def _take(self, task) -> bool:
        """Take ``task`` out of the queue to run it here: True if nobody has started it."""
        with self._lock:
            try:
                self._queue.remove(task)
            except ValueError:
                return False
            return True

    def _help(self) -> bool:
        """Run one task here: a here-only one, else the newest of the queue; False if there is none."""
        if self._here:
            self._here.pop(0)._run_here()
            return True
        with self._lock:                # the newest: the pool works from the oldest, so the two meet last
            task = self._queue.pop() if self._queue else None
        if task is None:
            return False
        task._run_here()
        return True


class _Task:
    """A task of :class:`CallerRuns`: queued, in the pool (``_future``), or run here (``_here``)."""

    def __init__(self, owner, fn, args, kwargs, chunk=False):
        self._owner, self._call = owner, (fn, args, kwargs)
        self._chunk = chunk             # one of many of about the same length (CallerRuns.submit_chunk)
        self._future = None             # the pool's future once the pool has the task
        self._here = None               # (value, exception) once run here
        self._cancelled = False

    def _run_here(self):
        fn, args, kwargs = self._call
        try:
            self._here = (fn(*args, **kwargs), None)
        except Exception as exc:        # noqa: BLE001 - raised again by result(), as a future does
            self._here = (None, exc)
        self._call = None

    def done(self) -> bool:
        if self._here is not None or self._cancelled:
            return True
        return self._future is not None and self._future.done()

    def cancel(self) -> bool:
        if self._cancelled:
            return True
        if self._here is not None:
            return False
        if self._future is None:
            if self in self._owner._here:
                self._owner._here.remove(self)
            elif not self._owner._take(self):
                return self._future is not None and self._future.cancel()
            self._cancelled = True
            return True
        return self._future.cancel()

    def result(self, timeout=None):
        from concurrent.futures import CancelledError

        while self._here is None:
            if self._cancelled:
                raise CancelledError()
            if self._future is None:
                if self in self._owner._here:           # a task for this process: now
                    self._owner._here.remove(self)
                    self._run_here()
                elif self._owner._take(self):            # not started anywhere: here
                    self._run_here()
                continue                                 # (else the pool took it meanwhile)
            if self._future.done() or not self._owner._help():   # else another task meanwhile
                return self._future.result(timeout)
        value, exc = self._here
        if exc is not None:
            raise exc
        return value


def _start_context():
    """The multiprocessing context of the pool: ``fork`` on Linux, else the platform's default.

    A forked worker starts in milliseconds with every module the parent
    imported (numpy, scipy, railride), where a spawned one imports them
    again (about half a second each); the pool's processes are forked at
    its first task, by then the parent holds no lock of its own threads.
    macOS (where fork is unsafe with system frameworks) and Windows keep
    their default.
    """
    import multiprocessing
    import sys

    if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    return None


def _worker_start() -> None:
    """Worker initializer: one BLAS thread, and Ctrl-C ignored (it reaches the whole process group;
    the parent alone handles it, in one line)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    one_blas_thread()


#: A scheduler address: optional protocol, host name / IPv4 / [IPv6], optional port.
_ADDRESS = re.compile(r"(?:(?P<proto>tcp|tls|ws|wss)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+)"
                      r"(?::(?P<port>\d{1,5}))?")


def _parse_address(address: str) -> tuple[str, int]:
    """(host, port) of a scheduler address, refused at once when malformed."""
    m = _ADDRESS.fullmatch(address.strip())
    port = int(m.group("port")) if m and m.group("port") else 8786
    if m is None or not 0 < port < 65536 or m.group("host").strip(".-") == "":
        raise ParameterError(f"scheduler {address!r}: expected an address such as tcp://HOST:8786 "
                             f"(protocol tcp, tls, ws or wss; a port 1-65535)")
    return m.group("host").strip("[]"), port


@contextlib.contextmanager
def _dask_executor(address: str, timeout_s: float):
    if not address.strip():
        raise ParameterError("scheduler: expected a dask scheduler address such as tcp://HOST:8786, got ''")
    host, port = _parse_address(address)
    import socket
    import threading

    try:
        from distributed import Client
    except ImportError:
        raise ParameterError(f"scheduler {address!r}: needs dask.distributed, which is not installed "
                             "(pip install 'dask[distributed]')") from None

    def unanswered(why):
        return ParameterError(f"scheduler {address!r}: no dask scheduler answered within {timeout_s:g} s ({why})")

    try:                                  # nothing listening: refused at once, not after dask's retries
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as exc:
        raise unanswered(exc.strerror or type(exc).__name__) from None
    # a server that accepts TCP but never speaks dask: the handshake is bounded by a thread join
    result: dict = {}

    def connect():
        try:
            result["client"] = Client(address, timeout=f"{float(timeout_s)}s", set_as_default=False)
        except BaseException as exc:      # noqa: BLE001 - reported by the waiting thread
            result["error"] = exc

    t = threading.Thread(target=connect, name="railride-dask-connect", daemon=True)
    t.start()
    t.join(timeout_s + 2.0)
    if t.is_alive() or "error" in result:
        exc = result.get("error")
        if isinstance(exc, (ValueError, TypeError)):
            raise ParameterError(f"scheduler {address!r}: expected an address such as tcp://HOST:8786 "
                                 f"({exc})") from None
        raise unanswered("no answer" if exc is None else type(exc).__name__) from None
    client = result["client"]
    try:
        try:
            info = client.scheduler_info()
            n = sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values())
        except Exception:  # noqa: BLE001 - only sizes the chunks
            n = 0
        yield _one_blas_thread_executor(client.get_executor(), n or usable_cpus())
    finally:
        client.close()


def scheduler_address(text: str) -> str:
    """``text`` if it is a well-formed scheduler address, else ``argparse.ArgumentTypeError``.

    The argparse ``type`` of ``--scheduler``: a malformed address is refused
    while the command line is parsed, at once (before dask is imported).

    Parameters
    ----------
    text : str
        ``[tcp|tls|ws|wss://]HOST[:PORT]``.

    Returns
    -------
    str
        ``text``.
    """
    import argparse

    try:
        _parse_address(text)
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc).replace("scheduler ", "", 1)) from None
    return text
