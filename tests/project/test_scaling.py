"""``--workers N`` and ``--scheduler ADDRESS``: the same numbers as serial, clear errors otherwise.

The sweeps are split into chunks that run wherever the executor puts them;
every chunk is computed by the same code, so the JSON of a parallel or dask
run must equal the serial JSON exactly (not approximately). The grids are
large enough for several chunks (the residue engine takes 1024 designs per
chunk), and the dask run records its task stream to show that the chunks
did run on the cluster.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
import sys

import numpy as np
import pytest

from railride import _executors
from railride._errors import ParameterError
from railride.cli import main

# 33 x 33 = 1089 track designs: two residue chunks (1024 + 65)
TRACK_SWEEP = ["sweep", "--case", "track", "--primary", "0:3:33", "--secondary", "0:3:33", "--json"]


def _json(capsys, argv, rc=0):
    assert main(argv) == rc
    out, err = capsys.readouterr()
    assert err == ""
    return json.loads(out)


def _fail(capsys, argv):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    return err


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_workers_equal_serial_exactly(capsys):
    # before the cluster fixture starts its threads: the pool forks this process
    serial = _json(capsys, TRACK_SWEEP)
    assert _json(capsys, TRACK_SWEEP + ["--workers", "2"]) == serial


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_pool_workers_run_one_blas_thread():
    # before the cluster fixture starts its threads, like the test above
    with _executors.executor(workers=2) as ex:
        seen = [f.result() for f in [ex.submit(_blas_threads) for _ in range(4)]]
    assert seen[0][0] != os.getpid()            # the first went to the pool's worker at once
    # the worker and this process (which runs tasks while it waits) alike
    assert all(threads == [1] and env == "1" for _, threads, env in seen), seen


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    # the scheduler's HTTP server listens even without a dashboard, and dashboard_address=None means
    # its default port 8787 (two clusters at once: 'Port 8787 is already in use'); ':0', a free one
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=":0") as c:
        yield c


def test_scheduler_equals_serial_exactly(capsys, cluster):
    import distributed

    serial = _json(capsys, TRACK_SWEEP)
    assert serial["evaluations"] == 33 * 33
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    with distributed.Client(cluster.scheduler_address) as watcher, \
            distributed.get_task_stream(client=watcher) as stream:
        on_dask = _json(capsys, TRACK_SWEEP + ["--scheduler", cluster.scheduler_address])
    assert len(stream.data) >= 2              # the chunks ran on the cluster
    assert on_dask == serial


@pytest.mark.parametrize("command", [["sweep"], ["optimize"]])
def test_no_dask_alias_of_scheduler(capsys, command):
    # railride has no release and keeps no aliases: --scheduler is the one spelling
    with pytest.raises(SystemExit) as exc:
        main(command + ["--dask", "tcp://127.0.0.1:8786"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --dask" in capsys.readouterr().err


def test_one_worker_is_serial():
    with _executors.executor(workers=1) as ex:
        assert ex is None
    with _executors.executor() as ex:
        assert ex is None


def test_optimize_on_the_cluster_equals_serial(capsys, cluster):
    argv = ["optimize", "--popsize", "5", "--maxiter", "8", "--grid", "9", "--json"]
    assert _json(capsys, argv + ["--scheduler", cluster.scheduler_address]) == _json(capsys, argv)


@pytest.mark.parametrize("n", ["0", "-3"])
def test_workers_below_one(capsys, n):
    err = _fail(capsys, ["sweep", "--primary", "0:3:3", "--secondary", "0:3:3", "--workers", n])
    assert f"got {n}" in err and "workers" in err


def test_workers_more_than_the_cpus(capsys):
    n = _executors.usable_cpus() + 1
    err = _fail(capsys, ["optimize", "--workers", str(n)])
    assert f"got {n}" in err and f"1 to {n - 1}" in err


def test_workers_and_scheduler_exclusive(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"])
    assert exc.value.code == 2
    assert "not allowed with" in capsys.readouterr().err


def test_unreachable_scheduler_names_the_address(capsys, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(_executors, "SCHEDULER_TIMEOUT_S", 1.0)
    # a port nothing listens on: the connection is refused until the timeout
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    err = _fail(capsys, ["sweep", "--primary", "0:3:3", "--secondary", "0:3:3", "--scheduler", address])
    assert address in err and "no dask scheduler answered within 1 s" in err


def test_report_refuses_bad_workers_before_any_work(capsys, tmp_path):
    out = tmp_path / "r.pdf"
    _fail(capsys, ["report", "--out", str(out), "--sections", "model", "--workers", "0"])
    assert not out.exists()


def test_dask_not_installed(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)    # import distributed -> ImportError
    with pytest.raises(ParameterError, match=r"scheduler 'tcp://h:8786': needs dask.distributed"):
        with _executors.executor(scheduler="tcp://h:8786"):
            pass


def test_both_given_to_the_library():
    with pytest.raises(ParameterError, match="expected one of them"):
        with _executors.executor(workers=2, scheduler="tcp://h:8786"):
            pass


def test_workers_must_be_an_integer():
    with pytest.raises(ParameterError, match="integer"):
        with _executors.executor(workers=2.0):
            pass


class _Recording:
    """A thread-pool executor that counts what it was given (the numbers must not change)."""

    workers = 2                                # what executor_workers() reads to size the tasks

    def __init__(self):
        from concurrent.futures import ThreadPoolExecutor

        self.pool, self.submitted = ThreadPoolExecutor(2), 0

    def submit(self, fn, *args, **kwargs):
        self.submitted += 1
        return self.pool.submit(fn, *args, **kwargs)

    def map(self, fn, *iterables, **kwargs):
        self.submitted += 1
        return self.pool.map(fn, *iterables, **kwargs)


def _pdf_text(path):
    from pypdf import PdfReader

    # the title page's generation time differs between runs
    return [line for p in PdfReader(str(path)).pages for line in p.extract_text().splitlines()
            if "UTC by railride" not in line]


@pytest.mark.slow
def test_report_optimization_through_an_executor_equals_serial(tmp_path):
    from railride.report.study_report import build_study_report

    import railride as rr

    study = rr.Study.quick()
    serial, pooled = tmp_path / "s.pdf", tmp_path / "p.pdf"
    build_study_report(study, serial, sections=["optimization"])
    ex = _Recording()
    build_study_report(study, pooled, sections=["optimization"], executor=ex)
    assert ex.submitted >= 1                   # the grid check went through the executor
    text = _pdf_text(pooled)
    assert text == _pdf_text(serial)
    assert any("optimum" in line for line in text)


# ------------------------------------------------------------ one BLAS thread per worker
def _blas_threads():
    """(pid, the thread counts of the BLAS libraries loaded here, OPENBLAS_NUM_THREADS)."""
    import numpy  # noqa: F401 - the BLAS is loaded
    from threadpoolctl import threadpool_info

    return (os.getpid(), sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}),
            os.environ.get("OPENBLAS_NUM_THREADS"))


def test_serial_block_runs_one_blas_thread_then_restores():
    # in a fresh process with two BLAS threads: one thread inside the serial block, two again after it
    code = ("import os, threadpoolctl, numpy; from railride import _executors\n"
            "def seen(): return (sorted({i['num_threads'] for i in threadpoolctl.threadpool_info()"
            " if i['user_api'] == 'blas'}), os.environ.get('OPENBLAS_NUM_THREADS'))\n"
            "with _executors.executor(workers=1) as ex:\n    assert ex is None\n    inside = seen()\n"
            "print(*inside, *seen())")
    env = {k: v for k, v in os.environ.items() if k not in _executors.BLAS_THREAD_VARIABLES}
    env["OPENBLAS_NUM_THREADS"] = "2"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["[1]", "1", "[2]", "2"]


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_workers_equal_serial_exactly_with_the_blas_default():
    # a user's shell sets no BLAS thread count (make test sets one, which would hide this): a serial run in a
    # multi-threaded BLAS rounded the 33 x 33 sweep's last digits differently from the one-thread workers
    env = {k: v for k, v in os.environ.items() if k not in _executors.BLAS_THREAD_VARIABLES}
    env["OPENBLAS_NUM_THREADS"] = "2"
    run = [sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main(sys.argv[1:]))"]
    serial, pooled = (subprocess.run(run + TRACK_SWEEP + extra, env=env, capture_output=True, check=True).stdout
                      for extra in ([], ["--workers", "2"]))
    assert json.loads(serial)["rms"] and serial == pooled


def test_dask_workers_run_one_blas_thread(cluster):
    with _executors.executor(scheduler=cluster.scheduler_address) as ex:
        assert _executors.executor_workers(ex) == 2          # the cluster's threads: 1 worker x 2
        _, threads, env = ex.submit(_blas_threads).result()
    assert threads == [1] and env == "1"


def test_parallel_tasks_are_the_serial_chunks():
    # 10 chunks of 7 designs: one task each, progress in order, and the numbers exactly the
    # serial ones (the same chunks)
    from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
    from railride.analysis.batched.evaluator import ResponseEvaluator
    from railride.analysis.cases import TrackCase

    am = AffineHalfVehicle()
    w = np.random.default_rng(3).uniform(0.0, 3.0, size=(70, 2))
    theta = stage_coefficients(am.base, w[:, 0], w[:, 1])
    ev = ResponseEvaluator([("theta_c_ddot", None)], TrackCase("erri-low", 120.0), am, method="residue")
    done = []
    serial = ev.rms(theta, chunk_size=7)
    ex = _Recording()
    pooled = ev.rms(theta, executor=ex, chunk_size=7, progress=done.append)
    assert ex.submitted == 10 and done == [7] * 10
    assert np.array_equal(pooled, serial)


class _Counted:
    """Counts how often it is unpickled (a worker must do it once per run, not per chunk)."""

    loads = 0

    def __setstate__(self, state):
        type(self).loads += 1
        self.__dict__.update(state)

    def where(self, chunk):
        return os.getpid(), id(self), [2 * x for x in chunk]


def test_map_chunks_unpickles_the_object_once_per_process():
    from concurrent.futures import ThreadPoolExecutor

    obj = _Counted()
    obj.tag = "t"
    _Counted.loads = 0
    with ThreadPoolExecutor(1) as ex:              # one worker thread: one copy for all the chunks
        out = _executors.map_chunks(ex, obj, "where", [[1], [2, 3], [4]] * 5)
    assert [r[2] for r in out] == [[2], [4, 6], [8]] * 5
    assert _Counted.loads == 1 and len({r[1] for r in out}) == 1 and out[0][1] != id(obj)
    _Counted.loads = 0
    with ThreadPoolExecutor(2) as ex:              # threads do not share a copy: at most one each
        out = _executors.map_chunks(ex, obj, "where", [[1], [2, 3], [4]] * 5)
    assert [r[2] for r in out] == [[2], [4, 6], [8]] * 5
    assert 1 <= _Counted.loads <= 2 and len({r[1] for r in out}) == _Counted.loads


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_map_chunks_in_a_pool_one_copy_per_worker():
    sizes, done, obj = [1, 2, 1, 3] * 4, [], _Counted()
    with _executors.executor(workers=2) as ex:
        out = _executors.map_chunks(ex, obj, "where", [[i] * n for i, n in enumerate(sizes)],
                                    progress=done.append, sizes=sizes)
    assert [r[2] for r in out] == [[2 * i] * n for i, n in enumerate(sizes)]     # in order
    assert done == sizes
    copies = {}
    for pid, obj_id, _ in out:
        copies.setdefault(pid, set()).add(obj_id)
    assert all(len(v) == 1 for v in copies.values())
    assert copies[os.getpid()] == {id(obj)}     # this process ran the first chunk (at least) on obj itself
    assert len(copies) == 2                     # and the worker the others it took, on its one copy


class _Warmed:
    """Caches on its first call (as the evaluator's block parts): did the copy that ran a chunk have it?"""

    def __init__(self):
        self.cache, self.calls = None, []

    def where(self, chunk):
        had = self.cache is not None
        self.cache = "computed"
        self.calls.append(list(chunk))
        return os.getpid(), had, [2 * x for x in chunk]


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_map_chunks_warm_runs_here_first_and_is_dropped():
    chunks = [[i, i + 1] for i in range(0, 24, 2)]
    obj = _Warmed()
    with _executors.executor(workers=2) as ex:
        out = _executors.map_chunks(ex, obj, "where", chunks, warm=[99])
    assert [r[2] for r in out] == [[2 * x for x in c] for c in chunks]     # warm's result is not among them
    assert obj.calls[0] == [99]                                 # run here, before anything else
    assert all(had for _, had, _ in out)                        # every copy was pickled after it: warm
    assert len({pid for pid, _, _ in out}) == 2                 # and the pool took chunks (the first may go there)


def _slow_pid(x, delay=0.02):
    import time

    time.sleep(delay)
    if x == "boom":
        raise ValueError("boom")
    return os.getpid(), x


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_caller_runs_shares_the_tasks_with_its_pool():
    with _executors.executor(workers=2) as ex:
        assert isinstance(ex, _executors.CallerRuns) and _executors.executor_workers(ex) == 2
        tasks = [ex.submit(_slow_pid, i) for i in range(40)]
        here = ex.submit_here(_slow_pid, "here")
        out = [t.result() for t in tasks]
        assert [x for _, x in out] == list(range(40))                  # every result, in order
        pids = {pid for pid, _ in out}
        assert pids == {os.getpid(), pids.difference({os.getpid()}).pop()}  # this process and one worker
        assert here.done() and here.result() == (os.getpid(), "here")  # run here, while it waited
        with pytest.raises(ValueError, match="boom"):                  # raised where it is asked for
            ex.submit(_slow_pid, "boom").result()
        with pytest.raises(ValueError, match="boom"):
            ex.submit_here(_slow_pid, "boom").result()


def _mark_idle(path):
    with open(path, "a") as f:
        f.write(f"{os.getpid()}\n")


def _wait_for_lines(path, n, timeout_s=10.0):
    import time

    deadline = time.monotonic() + timeout_s
    while (not path.exists() or len(path.read_text().split()) < n) and time.monotonic() < deadline:
        time.sleep(0.01)
    return path.read_text().split() if path.exists() else []


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_caller_runs_idle_task_goes_to_a_worker_with_nothing_to_do(tmp_path):
    marks = tmp_path / "idle.txt"
    with _executors.executor(workers=2) as ex:
        ex.submit_idle(_mark_idle, marks)           # the worker is free and nothing waits: at once
        worker = _wait_for_lines(marks, 1)
        assert len(worker) == 1 and worker[0] != str(os.getpid())
        busy = ex.submit(_slow_pid, 0, 0.3)         # the pool's (no result asked: this process takes none)
        ex.submit_idle(_mark_idle, marks)           # waits for a worker without a task ...
        assert _wait_for_lines(marks, 2) == worker * 2   # ... the worker, once its task ended
        assert busy.done() and busy.result() == (int(worker[0]), 0)


def _append(path, label, delay=0.0):
    import time

    time.sleep(delay)
    with open(path, "a") as f:
        f.write(f"{label}\n")
    return label


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_caller_runs_idle_task_never_goes_before_a_waiting_task(tmp_path):
    log = tmp_path / "order.txt"
    with _executors.executor(workers=2) as ex:
        first = ex.submit(_append, log, "first", 0.3)   # the worker's
        second = ex.submit(_append, log, "second")      # waits in the queue (no result asked: not taken here)
        ex.submit_idle(_append, log, "idle")
        assert _wait_for_lines(log, 3) == ["first", "second", "idle"]
        assert first.result() == "first" and second.result() == "second"


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_caller_runs_drops_an_idle_task_not_started_when_the_block_ends(tmp_path):
    log = tmp_path / "order.txt"
    with _executors.executor(workers=2) as ex:
        ex.submit(_append, log, "busy", 1.0)            # the worker's until after the block's end
        ex.submit_idle(_append, log, "idle")
    assert log.read_text().split() == ["busy"]          # the pool finished its task; the idle one never ran


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_caller_runs_cancels_a_queued_task():
    from concurrent.futures import CancelledError

    with _executors.executor(workers=2) as ex:
        first = ex.submit(_slow_pid, 0, 0.5)        # the worker's, at once
        queued = ex.submit(_slow_pid, 1)
        assert not first.cancel()                   # started
        assert queued.cancel() and queued.done() and queued.cancel()
        with pytest.raises(CancelledError):
            queued.result()
        assert first.result()[1] == 0


def _wait_then(event, x):
    event.wait(10.0)
    return x


@pytest.mark.parametrize("pool_workers, n_tasks, chunks, in_pool", [
    (1, 10, True, 2),   # many chunks waiting: the worker's next one is sent while it runs one
    (1, 10, False, 1),  # other tasks: one per worker (this process may still take the rest)
    (1, 5, True, 1),    # few chunks (4 waiting, not more than 2 x 2 processes): one per worker
    (1, 6, True, 2),    # 5 waiting after the first: one more goes ahead
    (2, 20, True, 4),   # two pool workers: one ahead for each
    (2, 9, True, 3),    # 7 waiting (more than 2 x 3) when the ninth comes: one goes ahead
    (2, 8, True, 2),    # 6 waiting, not more: none
])
def test_caller_runs_sends_a_chunk_ahead_only_while_many_wait(pool_workers, n_tasks, chunks, in_pool):
    import threading
    from concurrent.futures import ThreadPoolExecutor

    assert _executors.CHUNKS_AHEAD_MIN == 2          # the cases above count with it
    release = threading.Event()
    with ThreadPoolExecutor(max_workers=pool_workers) as pool:     # the pool's workers: threads here
        ex = _executors.CallerRuns(pool, pool_workers + 1)
        submit = ex.submit_chunk if chunks else ex.submit
        tasks = [submit(_wait_then, release, i) for i in range(n_tasks)]
        try:
            assert ex._in_pool == in_pool               # the first ones block, so nothing came back yet
        finally:
            release.set()
        assert [t.result() for t in tasks] == list(range(n_tasks))   # every result, in order


@pytest.mark.parametrize("n_tasks, in_pool", [
    (7, 2),     # the first ends with 5 waiting (more than 2 x 2): the next but one goes ahead too
    (6, 1),     # the first ends with 4 waiting: the pool keeps the one it has
])
def test_caller_runs_refills_the_pool_ahead_only_while_many_wait(n_tasks, in_pool):
    import threading
    from concurrent.futures import ThreadPoolExecutor

    gates = [threading.Event() for _ in range(n_tasks)]
    with ThreadPoolExecutor(max_workers=1) as pool:
        ex = _executors.CallerRuns(pool, 2)
        tasks = [ex.submit_chunk(_wait_then, gates[i], i) for i in range(n_tasks)]
        try:
            assert ex._in_pool == 2 and tasks[1]._future is not None      # the first, and one ahead
            refilled = threading.Event()                # runs after CallerRuns' own callback, in order
            tasks[0]._future.add_done_callback(lambda _: refilled.set())
            gates[0].set()                              # the first ends; its callback refills the pool
            assert refilled.wait(10.0)
            assert ex._in_pool == in_pool
            assert (tasks[2]._future is not None) == (in_pool == 2)
        finally:
            for g in gates:
                g.set()
        assert [t.result() for t in tasks] == list(range(n_tasks))


def test_figures_drawn_only_on_executors_of_processes():
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    assert not _executors.in_other_processes(None)
    with ThreadPoolExecutor(1) as t:
        assert not _executors.in_other_processes(t)
    assert not _executors.in_other_processes(_Recording())
    with ProcessPoolExecutor(1) as p:
        assert _executors.in_other_processes(p)


@pytest.mark.parametrize("workers, expected", [(None, 1), ("pool3", 3), ("recording", 2), ("other", "cpus")])
def test_executor_workers(workers, expected):
    from concurrent.futures import Executor, ThreadPoolExecutor

    ex = {None: None, "recording": _Recording(), "other": Executor()}.get(workers)
    if workers == "pool3":
        ex = ThreadPoolExecutor(3)
    assert _executors.executor_workers(ex) == (_executors.usable_cpus() if expected == "cpus" else expected)


@pytest.mark.slow
def test_study_through_an_executor_equals_serial():
    # the active designs and the ride over speed go to the executor: one task each; the numbers
    # are those of the serial run, exactly
    import railride as rr
    from railride.study.spec import ActiveSpec

    designs = (rr.Design("as given"), rr.Design("soft", {"secondary": 0.5}))
    s = rr.Study("exec", rr.VehicleParameters(), "Table 2", designs, rr.Case(points=("z_front_ddot",), speeds_kmh=(120.0,)),
                 active=ActiveSpec(layouts=("secondary-vertical",), controllers=("skyhook",)))
    parts = ("speed", "active")
    serial = rr.evaluate_study(s, parts=parts).to_dict()
    ex = _Recording()
    pooled = rr.evaluate_study(s, parts=parts, executor=ex).to_dict()
    # 2 designs x (front floor, centre floor, pitch) speed sweeps + the passive and the skyhook design
    # (no spectra: neither "psd" nor "resonances" asked for)
    assert ex.submitted == 6 + 2
    assert pooled == serial
    assert pooled["active"][0]["controller"] == "skyhook" and pooled["speed_sweeps"]


# ------------------------------------------------------------------- lazy imports
@pytest.mark.parametrize("argv", [["modes", "--json"], ["weighting", "sperling-vertical"],
                                  ["sweep", "--case", "track", "--primary", "0:3:3", "--secondary", "0:3:3", "--json"]])
def test_commands_that_need_no_control_do_not_import_it(argv):
    # a fresh process (this one has imported everything): python-control, scipy.signal (most of
    # control's import time) and matplotlib stay out of sys.modules
    code = ("import sys; from railride.cli import main\n"
            f"rc = main({argv!r})\n"
            "print(rc, *sorted(m for m in ('control', 'scipy.signal', 'matplotlib') if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1] == "0"


def test_loading_a_study_with_active_layouts_imports_no_control():
    # the layouts and controllers are checked by name (railride.active.names): the processes a report
    # forks for its tasks inherit only what the study needs; python-control comes with the controller designs
    code = ("import sys; from railride.study.spec import load_study\n"
            "s = load_study(sys.argv[1]); assert s.active is not None\n"
            "print(*sorted(m for m in ('control', 'scipy.signal', 'matplotlib') if m in sys.modules))")
    study = Path(__file__).resolve().parents[2] / "benchmarks" / "studies" / "five-designs.toml"
    proc = subprocess.run([sys.executable, "-c", code, str(study)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""


def test_emit_json_with_a_value_encoded_beforehand_writes_the_same_bytes(capsys):
    from railride.cli._common import emit_json, json_text

    study = {"x": [1.5, float("nan"), np.float64(2.0)], "s": "a \"quoted\" \u00e9", "n": {"k": (1, 2)}}
    obj = {"path": "r.pdf", "study": study, "pages": 3, "provenance": {"v": 1}}
    emit_json(obj)
    plain = capsys.readouterr().out
    assert json.loads(plain)["study"] == {"x": [1.5, None, 2.0], "s": 'a "quoted" \u00e9', "n": {"k": [1, 2]}}
    emit_json(obj, {"study": (study, json_text(study))})
    assert capsys.readouterr().out == plain
    emit_json({**obj, "study": {"other": 1}}, {"study": (study, json_text(study))})   # not that value: not used
    assert json.loads(capsys.readouterr().out)["study"] == {"other": 1}


@pytest.mark.skipif(_executors.usable_cpus() < 2, reason="--workers 2 needs two CPUs")
def test_json_aside_encodes_in_the_pool_and_writes_the_same_bytes(capsys):
    from railride.cli._common import emit_json, json_aside

    grid = np.random.default_rng(5).uniform(0.0, 2.0, size=(30, 40))
    grid[3, 4] = np.inf                                          # non-finite: null, as emit_json writes it
    obj = {"rms": grid.tolist(), "index": (2 * grid).tolist(), "out": None, "provenance": {"v": 1}}
    emit_json(obj)
    plain = capsys.readouterr().out
    assert json_aside(None, obj, ["index"]) == {}                # serial: nothing aside
    with _executors.executor(workers=2) as ex:
        aside = json_aside(ex, obj, ["index", "missing"])
        assert list(aside) == ["index"] and aside["index"][0] is obj["index"]
        emit_json(obj, aside)
    assert capsys.readouterr().out == plain


_FAULTS = ("import resource, sys, numpy as np\n"
           "from railride.cli import _keep_freed_memory\n"
           "applied = _keep_freed_memory() if sys.argv[1] == '1' else None\n"
           "x = np.ones(1)\n"
           "before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt\n"
           "for _ in range(50):                     # as a chunk: several arrays of a few MB, then all freed\n"
           "    x = [np.ones(4_000_000 // 8) for _ in range(5)]\n"
           "    del x\n"
           "print(applied, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)\n")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's allocator")
def test_keep_freed_memory_stops_the_page_faults_of_repeated_arrays():
    # counts, not times: by default the freed top of the heap beyond twice the (dynamic) mmap
    # threshold goes back to the system, so every round faults its ~5,000 pages in again; kept: once
    def faults(flag):
        proc = subprocess.run([sys.executable, "-c", _FAULTS, flag], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        applied, count = proc.stdout.split()
        return applied, int(count)

    default, kept = faults("0"), faults("1")
    try:
        glibc = os.confstr("CS_GNU_LIBC_VERSION").startswith("glibc")
    except (ValueError, OSError):
        glibc = False
    if not glibc:
        assert kept[0] == "False"
        return
    assert kept[0] == "True"
    assert default[1] > 50_000 and kept[1] < default[1] / 20, (default, kept)


def test_keep_freed_memory_leaves_another_c_library_alone(monkeypatch):
    from railride import cli

    monkeypatch.setattr(cli.os, "confstr", lambda name: "musl 1.2")
    assert cli._keep_freed_memory() is False


# ------------------------------------------------------------- repeated work in a study
@pytest.mark.slow
def test_comfort_values_on_the_speed_curve_equal_ride_metric():
    # 120 km/h is on the ride-over-speed grid (40 + 20 k): the comfort values there come from the
    # curves; each must equal ride_metric computed on its own, exactly (the same integral)
    import railride as rr
    from railride.analysis.random_response import ride_metric

    case = rr.Case(points=("z_front_ddot",), weightings=("sperling-vertical",), speeds_kmh=(120.0, 130.0))
    s = rr.Study("reuse", rr.VehicleParameters(), "Table 2", (rr.Design("as given"),), case)
    r = rr.evaluate_study(s, parts=("speed",))
    assert 120.0 in r.speed_sweeps[("as given", "z_front_ddot", "sperling-vertical")].speed_kmh
    m = rr.HalfVehicle(rr.VehicleParameters())
    # 2 speeds x (front floor Sperling, pitch unweighted, pitch We); 130 km/h is off the grid
    assert len(r.comfort) == 6
    for v in r.comfort:
        assert v.rms == ride_metric(m, v.output, v.track, v.speed_kmh, weighting=v.weighting).rms


@pytest.mark.slow
def test_budget_search_returns_its_last_design_without_solving_it_again(monkeypatch):
    # one design per force evaluation: the design returned is one the search already made
    from railride.active import tuning
    from railride.active.plants import actuated_plant
    from railride.vehicle.model import HalfVehicle

    made, evaluated = [], []
    design, evaluate = tuning.skyhook_design, tuning.evaluate_controller
    monkeypatch.setattr(tuning, "skyhook_design", lambda plant, c: made.append(c) or design(plant, c))
    monkeypatch.setattr(tuning, "evaluate_controller",
                        lambda d, *a, **k: evaluated.append(d) or evaluate(d, *a, **k))
    plant = actuated_plant(HalfVehicle(), "secondary-vertical")
    result = tuning.design_controller(plant, "skyhook", "erri-low", 120.0, 3000.0)
    assert len(made) == len(evaluated) == len(set(made)) >= 3
    assert any(result is d for d in evaluated)
