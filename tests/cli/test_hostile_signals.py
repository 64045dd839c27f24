"""Interrupts, full disks and read-only targets around the atomic outputs.

The rule (railride._atomic): the renames that commit the outputs are the
point of no return. A signal before them leaves every target as it was; one
during or after them is held back until the commit is complete, and the
command line then exits 130 (128 + n for SIGTERM / SIGHUP) with one line that
names the outputs written in full.
"""

import errno
import importlib.util
import os
import resource
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from railride._atomic import atomic_outputs, atomic_path
from railride.cli import main

SRC = str(Path(__file__).resolve().parents[2] / "src")


def test_sigint_during_the_commit_is_held_until_every_output_is_renamed(tmp_path, capsys, monkeypatch):
    import railride._atomic as atomic

    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    csv.write_text("old")
    png.write_text("old")
    real_replace = os.replace
    calls = []

    def replace_then_interrupt(src, dst):
        if Path(dst) in (csv, png):                 # the commit's renames (not a writer's own)
            calls.append(dst)
            if len(calls) == 1:
                os.kill(os.getpid(), signal.SIGINT)  # arrives between the two renames
                # blocked here, it waits pending, or another thread (the test runner's) takes it and
                # this thread's handler records it: wait for either, so that it is not handled
                # only after the command returned
                deadline = time.monotonic() + 10
                while not (atomic._DEFERRED or signal.SIGINT in signal.sigpending()) \
                        and time.monotonic() < deadline:
                    time.sleep(0.001)
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "replace", replace_then_interrupt)
    rc = main(["simulate", "--duration", "1", "--csv", str(csv), "--out", str(png)])
    err = capsys.readouterr().err
    assert rc == 130, err
    assert len(calls) == 2                          # both renames ran: the targets are never half new
    assert err.count("\n") == 1 and "interrupted after writing" in err and "(complete)" in err
    assert str(csv) in err and str(png) in err
    assert csv.read_text().startswith("t") and png.read_bytes()[:4] == b"\x89PNG"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.png"]


def test_sigint_taken_by_another_thread_is_held_too(tmp_path, capsys, monkeypatch):
    # a process-directed SIGINT may be taken by any thread (a process pool's management thread):
    # sent here to a helper thread that does not block it, it is still held until both renames ran
    import threading

    import railride._atomic as atomic

    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    real_replace = os.replace
    calls = []
    stop = threading.Event()
    helper = threading.Thread(target=stop.wait, daemon=True)
    helper.start()

    def replace_then_interrupt(src, dst):
        if Path(dst) in (csv, png):
            calls.append(dst)
            if len(calls) == 1:
                signal.pthread_kill(helper.ident, signal.SIGINT)    # the helper takes it, not main
                # until the helper has taken it (on a loaded machine it may run later than this
                # commit, and the interrupt would reach the test runner, not railride): the handler
                # runs in the main thread and, during the commit, only records it
                deadline = time.monotonic() + 10
                while not atomic._DEFERRED and time.monotonic() < deadline:
                    time.sleep(0.001)
                assert atomic._DEFERRED == [signal.SIGINT]
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "replace", replace_then_interrupt)
    try:
        rc = main(["simulate", "--duration", "1", "--csv", str(csv), "--out", str(png)])
    finally:
        stop.set()
    err = capsys.readouterr().err
    assert rc == 130, err
    assert len(calls) == 2 and "interrupted after writing" in err
    assert csv.read_text().startswith("t") and png.read_bytes()[:4] == b"\x89PNG"


def test_interrupt_before_the_commit_names_nothing(tmp_path, capsys, monkeypatch):
    import railride._atomic as atomic

    target = tmp_path / "v.toml"
    target.write_text("old")

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "chmod", interrupted)      # after the work, before any rename
    rc = main(["model", "--out", str(target)])
    err = capsys.readouterr().err
    assert rc == 130 and err.strip() == "railride model: interrupted"
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["v.toml"]


def test_read_only_target_keeps_its_mode(tmp_path):
    target = tmp_path / "r.txt"
    target.write_text("old")
    target.chmod(0o444)
    with atomic_path(target) as tmp:
        tmp.write_text("new")
    assert target.read_text() == "new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o444
    fresh = tmp_path / "n.txt"
    with atomic_path(fresh) as tmp:
        tmp.write_text("x")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o666 & ~mask


def test_full_disk_names_the_target_not_the_temporary(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old")
    with pytest.raises(OSError) as info:
        with atomic_outputs([(target, "--csv")]) as (tmp,):
            raise OSError(errno.ENOSPC, "No space left on device", str(tmp))
    assert info.value.filename == str(target) and info.value.errno == errno.ENOSPC
    with pytest.raises(OSError) as info:                      # no file name at all (a library's own write)
        with atomic_outputs([(target, "--csv")]):
            raise OSError(errno.EFBIG, "File too large")
    assert info.value.filename == str(target)
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def _limit_file_size():
    resource.setrlimit(resource.RLIMIT_FSIZE, (200_000, 200_000))


@pytest.mark.slow                                  # a fresh interpreter's imports: 2.5-4.5 s measured
@pytest.mark.skipif(not hasattr(resource, "RLIMIT_FSIZE"), reason="needs RLIMIT_FSIZE")
def test_file_size_limit_is_one_line_naming_the_output(tmp_path):
    out = tmp_path / "s.csv"
    out.write_text("old")
    env = {**os.environ, "PYTHONPATH": SRC, "OPENBLAS_NUM_THREADS": "1"}
    p = subprocess.run([sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main())",
                        # 5 s of output is 1 MB, five times the 200 kB limit (60 s took 3-5 s of simulation)
                        "simulate", "--duration", "5", "--csv", str(out)], env=env, cwd=tmp_path,
                       capture_output=True, text=True, preexec_fn=_limit_file_size, timeout=600)
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, p.stderr
    assert str(out) in p.stderr and "File too large" in p.stderr and "/." not in p.stderr
    assert out.read_text() == "old" and [q.name for q in tmp_path.iterdir()] == ["s.csv"]


def _children(pid):
    try:
        return Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    except OSError:
        return []


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc to see the worker processes")
def test_ctrl_c_with_worker_processes_is_one_line(tmp_path):
    """Ctrl-C reaches the whole process group: the workers stay silent, the parent prints one line."""
    out = tmp_path / "w.png"
    out.write_text("old")
    env = {**os.environ, "PYTHONPATH": SRC, "OPENBLAS_NUM_THREADS": "1"}
    p = subprocess.Popen([sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main())",
                          "sweep", "--primary", "0:3:400", "--secondary", "0:3:400", "--case", "track",
                          "--workers", "2", "--out", str(out)], env=env, cwd=tmp_path, start_new_session=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    # --workers 2: this process and one forked worker compute the chunks
    while time.time() < deadline and len(_children(p.pid)) < 1 and p.poll() is None:
        time.sleep(0.05)
    assert len(_children(p.pid)) >= 1, "the worker never started"
    time.sleep(0.5)
    os.killpg(p.pid, signal.SIGINT)                 # what the terminal does on Ctrl-C
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert err.strip().splitlines()[-1].startswith("railride sweep: interrupted") and "Traceback" not in err, err
    assert out.read_text() == "old" and [q.name for q in tmp_path.iterdir()] == ["w.png"]


def test_malformed_scheduler_address_is_refused_while_parsing(capsys):
    for address in ("tcp://", "tcp://host:99999", "http://host:8786", "a b", "tcp://h:1:2"):
        rc = None
        try:
            rc = main(["sweep", "--primary", "0:1:2", "--secondary", "0:1:2", "--scheduler", address])
        except SystemExit as exc:       # argparse: before the numerical stack is imported
            rc = exc.code
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and "argument --scheduler:" in err, (address, err)
        assert "expected an address such as tcp://HOST:8786" in err


def _silent_server():
    """A TCP server that accepts connections and never says a word (not a dask scheduler)."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    held = []

    def accept():
        while True:
            try:
                held.append(srv.accept()[0])
            except OSError:
                return

    threading.Thread(target=accept, daemon=True).start()
    return srv, held


@pytest.mark.slow                                  # waits 1 s + the 2 s join margin by design, and imports dask
@pytest.mark.skipif(importlib.util.find_spec("distributed") is None, reason="needs dask.distributed")
def test_scheduler_wait_is_bounded():
    import socket

    from railride._errors import ParameterError
    from railride._executors import executor

    srv, held = _silent_server()
    port = srv.getsockname()[1]
    try:
        t0 = time.monotonic()
        with pytest.raises(ParameterError, match="no dask scheduler answered within 1 s"):
            with executor(scheduler=f"tcp://127.0.0.1:{port}", timeout_s=1.0):
                pass
        assert time.monotonic() - t0 < 15.0      # the wait (1 s) + the join margin (2 s) + dask's start
    finally:
        srv.close()
        for c in held:
            c.close()
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    free_port = closed.getsockname()[1]
    closed.close()                               # nothing listens there now
    t0 = time.monotonic()
    with pytest.raises(ParameterError, match="no dask scheduler answered"):
        with executor(scheduler=f"tcp://127.0.0.1:{free_port}", timeout_s=5.0):
            pass
    assert time.monotonic() - t0 < 5.0           # refused by the TCP probe, not after dask's retries
