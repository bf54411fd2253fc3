"""The comparison study under stress: signals, failed writes, bad record lines, a second
study on the same directory, bad Dask addresses."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from uavtraj.cli import main
from uavtraj.errors import Interrupted, ScenarioError
from uavtraj.study import load_records, run_study
from uavtraj.study import runner
from uavtraj.study.runner import METHODS, register_method, scan_records

fcntl = pytest.importorskip("fcntl")

ENV = {**os.environ, "UAVTRAJ_QUIET": "1"}

#: Cheap planners on two worker processes: a few seconds of work, each record a fraction
#: of a second, so a signal after the first record finds tasks running and waiting.
STUDY = ["--scenarios", "6", "--methods", "M3,M5", "--profile", "quick", "--workers", "2"]
TOTAL = 12

MESSAGE = re.compile(r"interrupted: (\d+) of (\d+) records saved; rerun the same command to resume")

main_thread_only = pytest.mark.skipif(threading.current_thread() is not threading.main_thread(),
                                      reason="signal handlers can only be installed from the main thread")


def _default_signals() -> None:  # pragma: no cover - runs in the child
    """A child whose SIGINT is the default, whatever this test process inherited: a shell starts
    background jobs with SIGINT ignored, and a study keeps an ignored signal ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


@pytest.fixture(autouse=True)
def _sigint_raises():
    """In this process too: SIGINT raises KeyboardInterrupt during each test (see above)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def study_cmd(out: Path) -> list[str]:
    return [sys.executable, "-m", "uavtraj", "study", *STUDY, "--out", str(out)]


def lines_of(path: Path) -> list[bytes]:
    return path.read_bytes().splitlines() if path.exists() else []


def live_members(pgid: int) -> list[int]:
    """Processes of group ``pgid`` that are still running (zombies waiting for init are not)."""
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            stat = Path(f"/proc/{d}/stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()  # state, ppid, pgrp, ...
        if int(fields[2]) == pgid and fields[0] != "Z":
            pids.append(int(d))
    return pids


# -- interrupts -----------------------------------------------------------------------------
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to see the worker processes")
@pytest.mark.parametrize("signum,group", [(signal.SIGINT, False), (signal.SIGINT, True), (signal.SIGTERM, True)],
                         ids=["SIGINT-main", "SIGINT-group", "SIGTERM-group"])
def test_an_interrupted_study_saves_what_finished_exits_130_and_resumes(tmp_path, signum, group):
    out = tmp_path / "st"
    path = out / "records.jsonl"
    runner._method("M5")  # registers the planners here, for the second study below
    proc = subprocess.Popen(study_cmd(out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV,
                            preexec_fn=_default_signals,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 300  # only against a hang: the study writes its first record in seconds
        while not lines_of(path) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, proc.communicate()
        # while it runs, the directory is its own
        with pytest.raises(ScenarioError, match=f"in use by process {proc.pid}"):
            run_study(6, ["M3", "M5"], profile="quick", out=out, workers=1, quiet=True)
        seen = len(lines_of(path))
        (os.killpg if group else os.kill)(proc.pid, signum)
        _, err = proc.communicate(timeout=10)  # the issue: an interrupted study exits within 10 s
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    err = err.decode()
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    msg = err.strip().splitlines()
    assert len(msg) == 1 and msg[0].startswith("interrupted:"), err
    m = MESSAGE.fullmatch(msg[0])
    assert m, msg[0]
    saved, total = int(m[1]), int(m[2])
    recs = [json.loads(line) for line in lines_of(path)]  # no torn line
    assert total == TOTAL and len(recs) == saved and seen <= saved < total
    # no worker is left behind
    deadline = time.monotonic() + 10
    while live_members(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert live_members(proc.pid) == []

    rerun = subprocess.run(study_cmd(out), capture_output=True, env=ENV, preexec_fn=_default_signals, timeout=300)
    assert rerun.returncode == 0, rerun.stderr.decode()
    keys = [(r["method"], r["scenario"]) for r in map(json.loads, lines_of(path))]
    assert len(keys) == len(set(keys)) == TOTAL  # the saved ones kept, nothing twice
    assert [json.loads(x) for x in lines_of(path)[:saved]] == recs


def test_long_tasks_in_flight_are_ended_not_awaited(tmp_path):
    """M4 takes many seconds a scenario: once the M3 records are in, the workers are busy with
    it, and the interrupted study must end them rather than wait for them."""
    out = tmp_path / "long"
    path = out / "records.jsonl"
    cmd = [sys.executable, "-m", "uavtraj", "study", "--scenarios", "2", "--methods", "M3,M4", "--profile", "quick",
           "--workers", "2", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV, preexec_fn=_default_signals,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 300  # only against a hang
        while len(lines_of(path)) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130 and err.decode().strip() == (
        "interrupted: 2 of 4 records saved; rerun the same command to resume")
    assert [json.loads(x)["method"] for x in lines_of(path)] == ["M3", "M3"]


def test_worker_processes_leave_sigint_to_the_main_process_and_stop_keeps_their_results():
    from concurrent.futures import wait

    from uavtraj._pool import LocalPool

    pool = LocalPool([runner.StudyTask("line", i, 0, "quick") for i in range(2)], 1, runner.run_task)
    pool.start()
    try:
        assert pool.ex.submit(signal.getsignal, signal.SIGINT).result() == signal.SIG_IGN
        assert pool.ex.submit(signal.getsignal, signal.SIGTERM).result() == signal.SIG_DFL
        if hasattr(signal, "pthread_sigmask"):  # started with both blocked, then unblocked
            blocked = pool.ex.submit(signal.pthread_sigmask, signal.SIG_BLOCK, []).result()
            assert not {signal.SIGINT, signal.SIGTERM} & set(blocked)
        wait(pool.futs)
        procs = list(pool.ex._processes.values())
        assert sorted(r["scenario"] for r in pool.stop()) == [0, 1]  # finished, not yet taken: kept
        assert not any(p.is_alive() for p in procs)
    finally:
        pool.close()


@main_thread_only
def test_records_finished_while_the_signal_came_are_saved(tmp_path, monkeypatch):
    class Backend(runner._Runner):
        def __iter__(self):
            yield runner.run_task(self.tasks[0])
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(30)  # ended by the handler

        def stop(self):
            return [runner.run_task(self.tasks[1])]  # finished meanwhile

    monkeypatch.setattr(runner, "_runner", lambda tasks, workers, dask: Backend(tasks))
    with pytest.raises(Interrupted) as ei:
        run_study(3, ["line"], out=tmp_path, workers=2, quiet=True)
    assert (ei.value.saved, ei.value.total) == (2, 3)
    assert [r["scenario"] for r in load_records(tmp_path)] == [0, 1]


@main_thread_only
def test_a_signal_stops_a_study_in_this_process_and_the_handlers_come_back(tmp_path):
    """workers=1: the planner itself is interrupted; the finished records stay."""
    @register_method("self-interrupt", "sends itself SIGTERM")
    def self_interrupt(scenario, profile):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(30)  # the handler ends the sleep: a study that did not stop would save this record

    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    try:
        with pytest.raises(Interrupted) as ei:
            run_study(3, ["line", "self-interrupt"], out=tmp_path, workers=1, quiet=True)
    finally:
        METHODS.pop("self-interrupt")
    assert (ei.value.saved, ei.value.total) == (3, 6)
    assert str(ei.value) == "interrupted: 3 of 6 records saved; rerun the same command to resume"
    assert [r["method"] for r in load_records(tmp_path)] == ["line"] * 3
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before
    fd = os.open(tmp_path / ".lock", os.O_RDWR)  # released
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    finally:
        os.close(fd)


@main_thread_only
def test_a_signal_during_a_write_waits_for_the_whole_line(tmp_path, monkeypatch):
    real = runner._write_all

    def interrupted_write(fd, data):
        real(fd, data[: len(data) // 2])
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # a signal handler that raised would cut the line here
        real(fd, data[len(data) // 2:])

    monkeypatch.setattr(runner, "_write_all", interrupted_write)
    with pytest.raises(Interrupted) as ei:
        run_study(3, ["line"], out=tmp_path, workers=1, quiet=True)
    lines = lines_of(tmp_path / "records.jsonl")
    assert ei.value.saved == len(lines) == 1
    assert json.loads(lines[0])["scenario"] == 0


# -- the records file -----------------------------------------------------------------------
@pytest.mark.skipif(sys.platform == "win32", reason="RLIMIT_FSIZE is POSIX")
def test_a_failed_append_leaves_the_records_byte_for_byte(tmp_path):
    import resource

    run_study(2, ["line"], out=tmp_path, workers=1, quiet=True)
    path = tmp_path / "records.jsonl"
    before = path.read_bytes()
    limit = len(before) + 50  # the next record starts to fit, then the file hits `ulimit -f`

    def ulimit_f():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    r = subprocess.run([sys.executable, "-m", "uavtraj", "study", "--scenarios", "4", "--methods", "line",
                        "--workers", "1", "--out", str(tmp_path)], capture_output=True, env=ENV,
                       preexec_fn=ulimit_f, timeout=300)
    err = r.stderr.decode().strip().splitlines()
    assert r.returncode == 2 and len(err) == 1, r.stderr.decode()
    assert "records.jsonl" in err[0] and "cannot append" in err[0]
    assert path.read_bytes() == before
    assert len(run_study(4, ["line"], out=tmp_path, workers=1, quiet=True)) == 4  # and it resumes


def test_a_failed_write_in_this_process_is_truncated_back(tmp_path, monkeypatch):
    import errno

    run_study(1, ["line"], out=tmp_path, workers=1, quiet=True)
    path = tmp_path / "records.jsonl"
    before = path.read_bytes()
    real = runner._write_all

    def disk_full(fd, data):
        real(fd, data[:10])
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(runner, "_write_all", disk_full)
    with pytest.raises(ScenarioError, match="No space left on device") as ei:
        run_study(3, ["line"], out=tmp_path, workers=1, quiet=True)
    assert ei.value.field == str(path)
    assert path.read_bytes() == before


def test_lines_that_are_not_records_are_skipped(tmp_path, monkeypatch):
    good = run_study(2, ["line"], out=tmp_path, workers=1, quiet=True)
    path = tmp_path / "records.jsonl"
    bad = [b"null", b"[1,2,3]", b"42", b'"a string"', b"\xff\xfe{\"method\": \"line\"}", b'{"a": 1}',
           b'{"method": "line"}', b'{"scenario": 0}', b'{"method": 7, "scenario": 0}',
           b'{"method": "line", "scenario": true}', b'{"method": "line", "scenario": [0]}', b"[" * 100_000,
           b"NaN", b'{"method": "line", "scen']
    text = path.read_bytes().splitlines()
    path.write_bytes(b"\n".join([text[0], *bad, text[1], b"", *bad[:3]]))  # no newline at the end either
    recs, skipped = scan_records(tmp_path)
    assert recs == [json.loads(x) for x in text] and skipped == len(bad) + 3
    assert load_records(tmp_path) == recs
    calls = []
    real = runner.run_task
    monkeypatch.setattr(runner, "run_task", lambda t: calls.append(t.index) or real(t))
    again = run_study(3, ["line"], out=tmp_path, workers=1, quiet=True)  # resumes over the junk
    assert [r["scenario"] for r in again] == [0, 1, 2] and again[:2] == good
    assert calls == [2] and json.loads(lines_of(path)[-1])["scenario"] == 2


# -- the lock -------------------------------------------------------------------------------
def test_a_second_study_on_the_same_directory_is_refused(tmp_path, capsys):
    lock = tmp_path / ".lock"
    fd = os.open(lock, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.write(fd, b"4242\n")
        with pytest.raises(ScenarioError, match="in use by process 4242") as ei:
            run_study(1, ["line"], out=tmp_path, workers=1, quiet=True)
        assert ei.value.field == str(tmp_path)
        assert main(["study", "--scenarios", "1", "--methods", "line", "--workers", "1", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "in use by process 4242" in err[0]
    finally:
        os.close(fd)
    assert not (tmp_path / "records.jsonl").exists()

    seen = []

    @register_method("peek-lock", "reads the lock file")
    def peek(scenario, profile):
        seen.append(lock.read_text())
        return METHODS["line"].plan(scenario, profile)

    try:  # the lock file left with "4242" in it blocks nothing; while a study runs it holds its PID
        assert len(run_study(1, ["peek-lock"], out=tmp_path, workers=1, quiet=True)) == 1
    finally:
        METHODS.pop("peek-lock")
    assert set(seen) == {f"{os.getpid()}\n"}
    fd = os.open(lock, os.O_RDWR)
    try:  # released at the end
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    finally:
        os.close(fd)


# -- parameters -----------------------------------------------------------------------------
@pytest.mark.parametrize("address", ["notaurl", "tcp://127.0.0.1", "foo://127.0.0.1:8786", "tcp://127.0.0.1:99999",
                                     "tcp://:8786", "tcp://127.0.0.1:port"])
def test_a_malformed_dask_address_is_refused_before_anything_runs(tmp_path, address):
    pytest.importorskip("distributed")
    with pytest.raises(ScenarioError, match="--dask") as ei:
        run_study(1, ["line"], out=tmp_path / "o", dask=address, quiet=True)
    assert address in str(ei.value) and "SCHEME://HOST:PORT" in str(ei.value)
    assert not (tmp_path / "o").exists()


def test_an_unreachable_dask_scheduler_is_a_scenario_error(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(runner, "_DASK_TIMEOUT_LOCAL", 1)  # nothing listens on port 1: no need to wait long
    with pytest.raises(ScenarioError, match=r"--dask: .*tcp://127\.0\.0\.1:1\b"):
        run_study(1, ["line"], out=tmp_path, dask="tcp://127.0.0.1:1", quiet=True)
    assert main(["study", "--scenarios", "1", "--methods", "line", "--dask", "notaurl", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dask" in err[0] and "notaurl" in err[0]


@pytest.mark.parametrize("workers", [0, -2, 1.5, "2", True])
def test_workers_must_be_a_positive_integer(tmp_path, workers):
    with pytest.raises(ScenarioError, match="--workers"):
        run_study(1, ["line"], out=tmp_path, workers=workers, quiet=True)


# -- forced runs, compaction, waiting for the lock --------------------------------------------
@main_thread_only
def test_an_interrupted_forced_study_loses_no_old_record(tmp_path):
    """``force`` recomputes, but an old record stays in the file until its new one is written;
    the file ends with one record per (method, scenario, seed, profile)."""
    first = run_study(3, ["line"], out=tmp_path, workers=1, quiet=True)
    old = {r["scenario"]: r for r in first}
    calls = []

    @register_method("line-then-stop", "the line planner; SIGINT at its second call")
    def line_then_stop(scenario, profile):
        calls.append(1)
        if len(calls) == 3:  # the warm-up call, then scenario 0, then scenario 1 is interrupted
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(30)
        return METHODS["line"].plan(scenario, profile)

    try:
        run_study(3, ["line"], out=tmp_path, workers=1, quiet=True)  # nothing to do: all cached
        with pytest.raises(Interrupted, match="rerun without force"):
            run_study(3, ["line-then-stop", "line"], out=tmp_path, workers=1, quiet=True, force=True)
    finally:
        METHODS.pop("line-then-stop")
    recs = load_records(tmp_path)
    keys = [(r["method"], r["scenario"]) for r in recs]
    assert len(keys) == len(set(keys))  # compacted
    assert {k for k in keys if k[0] == "line"} == {("line", 0), ("line", 1), ("line", 2)}
    assert ("line-then-stop", 0) in keys and ("line-then-stop", 1) not in keys
    for r in recs:  # the recomputed line records carry the same results as the old ones
        if r["method"] == "line":
            assert r["length"] == old[r["scenario"]]["length"]


def test_compaction_keeps_other_profiles_and_drops_superseded_records(tmp_path):
    path = tmp_path / "records.jsonl"
    rec = {"method": "M1", "scenario": 0, "seed": 0, "profile": "quick", "length": 1.0}
    lines = [rec, {**rec, "profile": "full"}, {**rec, "length": 2.0}, None]
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    runner._compact(path)
    got = [json.loads(x) for x in path.read_text().splitlines()]
    assert got == [{**rec, "profile": "full"}, {**rec, "length": 2.0}]


def test_wait_blocks_until_the_other_study_ends(tmp_path):
    lock = tmp_path / ".lock"
    fd = os.open(lock, os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    released = []

    def release():
        time.sleep(0.5)
        released.append(time.monotonic())
        fcntl.flock(fd, fcntl.LOCK_UN)

    t = threading.Thread(target=release)
    t.start()
    try:
        recs = run_study(1, ["line"], out=tmp_path, workers=1, quiet=True, wait=True)
        done = time.monotonic()
    finally:
        t.join()
        os.close(fd)
    assert len(recs) == 1 and released and done >= released[0]
