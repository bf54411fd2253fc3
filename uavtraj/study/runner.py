"""Run the five-planner comparison of thesis 6.6: resumable, parallel, on Dask when asked.

Records are appended to ``OUT/records.jsonl`` as they complete, one JSON object per
(method, scenario), each carrying the hash of its inputs and the package version.  A
repeated command recomputes nothing (records whose input hash matches are kept), an
interrupted study resumes where it stopped (at most the records in flight are lost),
and ``force=True`` recomputes everything.  Each record depends only on its (method,
scenario, profile): the same seed gives the same results on any number of workers
(compute *times* vary, of course).

SIGINT or SIGTERM stops a study cleanly: the records finished by then are saved, the
rest is cancelled, and :class:`~uavtraj.errors.Interrupted` says how many were kept.  A
record is appended whole or not at all (a failed write truncates the file back), and
``OUT/.lock`` keeps a second study out of the same directory while one runs.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import threading
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

import numpy as np

from .._atomic import jsonable
from .._pool import LocalPool
from .._progress import progress
from ..errors import Interrupted, ScenarioError
from ..scenario import Scenario, random_scenario
from .metrics import Plan, evaluate

try:
    import fcntl
except ImportError:  # not POSIX
    fcntl = None  # type: ignore[assignment]

__all__ = ["Method", "METHODS", "register_method", "StudyTask", "run_task", "run_study", "load_records",
           "scan_records", "scenario_seed", "RECORD_FIELDS"]

#: Keys every record carries (besides method-specific ``extra``).
RECORD_FIELDS = ("method", "scenario", "seed", "profile", "success", "status", "reason", "peak_waypoint_time",
                 "total_compute_time", "peak_risk", "average_risk", "length", "flight_time", "peak_risk_floored",
                 "average_risk_floored", "n_waypoints", "inputs_hash", "version")


@dataclass(frozen=True)
class Method:
    """A planner of the study.

    Attributes
    ----------
    key : str
        ``"M1"`` ... ``"M5"`` (thesis 6.6.3) or another short name.
    name : str
    plan : callable
        ``plan(scenario, profile) -> Plan``; it must not raise for a hard scenario (a
        failure is a Plan with a status), but if it does, the study records the failure.
    config : dict
        JSON-able parameters (part of the input hash).
    """

    key: str
    name: str
    plan: Callable[[Scenario, str], Plan]
    config: dict[str, Any]
    code: tuple[str, ...] = ()

    def fingerprint(self) -> str:
        """Hash of the code the method's records depend on (its planner package, the study's
        scoring, the risk model): a changed planner recomputes its own records only."""
        return _code_fingerprint(("uavtraj.study.metrics", "uavtraj.study.methods", *self.code))


METHODS: dict[str, Method] = {}


def register_method(key: str, name: str, config: dict[str, Any] | None = None, code: Sequence[str] = ()):
    """Decorator adding ``plan(scenario, profile) -> Plan`` to :data:`METHODS`.

    ``code`` names the modules or packages of the planner (e.g. ``"uavtraj.graph"``):
    their code, and what it imports, is part of every record's input hash.
    """

    def deco(fn: Callable[[Scenario, str], Plan]):
        METHODS[key] = Method(key, name, fn, dict(config or {}), tuple(code))
        return fn

    return deco


def _code_fingerprint(modules: Sequence[str]) -> str:
    from ..reproduce._cache import _dependencies, _module_file

    files: set[str] = set()
    for mod in modules:
        root = _module_file(mod)
        if root is None:
            raise ValueError(f"no such module {mod!r}")
        names = [mod]
        if root.name == "__init__.py":  # a package: every module in it
            names += [f"{mod}.{p.stem}" for p in root.parent.glob("*.py") if p.stem != "__init__"]
        for n in names:
            files.update(_dependencies(n))
    h = hashlib.sha256()
    for m in sorted(files):
        h.update(m.encode())
        h.update(_module_file(m).read_bytes())
    return h.hexdigest()[:16]


def scenario_seed(seed: int, index: int) -> int:
    """Seed of scenario ``index`` of a study seeded ``seed`` (independent of the study size)."""
    return seed * 100_000 + index


@dataclass(frozen=True)
class StudyTask:
    """One (method, scenario) computation: picklable, self-contained."""

    method: str
    index: int
    seed: int
    profile: str

    def scenario(self) -> Scenario:
        return random_scenario("comparison", scenario_seed(self.seed, self.index))

    def inputs_hash(self) -> str:
        from .. import __version__

        m = _method(self.method)
        blob = json.dumps({"method": m.key, "config": m.config, "profile": self.profile, "code": m.fingerprint(),
                           "scenario": self.scenario().to_dict(), "version": __version__}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _method(key: str) -> Method:
    from . import methods  # noqa: F401  (registers the planners)

    try:
        return METHODS[key]
    except KeyError:
        raise ScenarioError(f"unknown method {key!r}; choose from {', '.join(sorted(METHODS))}", "methods") from None


_WARM: set[str] = set()


def _warm_up(m: Method, sc: Scenario, profile: str) -> None:
    """Run a method once per process before it is timed, so one-time costs (imports, first
    calls, caches) do not land in the first waypoint's compute time."""
    if m.key in _WARM:
        return
    _WARM.add(m.key)
    try:
        m.plan(sc, profile)
    except Exception:  # the measured run reports it
        pass


def run_task(task: StudyTask) -> dict[str, Any]:
    """Plan, fly and score one (method, scenario); never raises for a planner failure."""
    from .. import __version__

    m = _method(task.method)
    sc = task.scenario()
    _warm_up(m, sc, task.profile)
    rec: dict[str, Any] = {"method": m.key, "scenario": task.index, "seed": scenario_seed(task.seed, task.index),
                           "profile": task.profile}
    t0 = time.perf_counter()
    try:
        plan = m.plan(sc, task.profile)
        met = evaluate(plan, sc)
        rec.update(met.to_dict())
        rec.update({"status": plan.status, "reason": plan.message, "n_waypoints": int(len(plan.waypoints)),
                    "extra": jsonable(plan.extra),
                    "path": np.round(np.asarray(plan.waypoints)[:, :2], 4).tolist()})
    except Exception as e:  # a planner that raises is a failure of that planner, not of the study
        rec.update({"success": False, "status": "error", "reason": f"{type(e).__name__}: {e}",
                    "traceback": traceback.format_exc(limit=5), "peak_waypoint_time": time.perf_counter() - t0,
                    "total_compute_time": time.perf_counter() - t0, "peak_risk": None, "average_risk": None,
                    "length": None, "flight_time": None, "peak_risk_floored": None,
                    "average_risk_floored": None, "n_waypoints": 0})
    rec["wall_time"] = time.perf_counter() - t0
    rec["inputs_hash"] = task.inputs_hash()
    rec["version"] = __version__
    return rec


def _is_record(r: Any) -> bool:
    return (isinstance(r, dict) and isinstance(r.get("method"), str) and isinstance(r.get("scenario"), int)
            and not isinstance(r.get("scenario"), bool))


def scan_records(out: str | Path) -> tuple[list[dict[str, Any]], int]:
    """Records of ``OUT/records.jsonl`` and the number of lines skipped as not records.

    A line is a record when it is UTF-8 JSON of an object with a string ``"method"``
    and an integer ``"scenario"``.  Anything else (a torn last line from a kill, ``null``,
    a list, a number, bytes that are not UTF-8) is skipped and counted; blank lines are
    neither.

    Raises
    ------
    ScenarioError
        The file exists but cannot be read.
    """
    path = Path(out) / "records.jsonl"
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return [], 0
    except OSError as e:
        raise ScenarioError(f"cannot read records: {e.strerror}", str(path)) from None
    recs: list[dict[str, Any]] = []
    skipped = 0
    for line in data.split(b"\n"):
        if not line.strip():
            continue
        try:
            r = json.loads(line.decode("utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError):
            r = None
        if _is_record(r):
            recs.append(r)
        else:
            skipped += 1
    return recs, skipped


def load_records(out: str | Path) -> list[dict[str, Any]]:
    """Records of ``OUT/records.jsonl``; lines that are not records are skipped (see :func:`scan_records`)."""
    return scan_records(out)[0]


def run_study(n_scenarios: int = 100, methods: Sequence[str] = ("M1", "M2", "M3", "M4", "M5"), *, seed: int = 0,
              out: str | Path = "results", workers: int | None = None, dask: str | Any | None = None,
              force: bool = False, profile: str = "full", quiet: bool = False,
              wait: bool = False) -> list[dict[str, Any]]:
    """Run (or resume) the study and return every record, sorted by (method, scenario).

    Parameters
    ----------
    n_scenarios : int
        Scenarios 0 .. n-1 of the seeded 6.6.1 generator.
    methods : sequence of str
        Keys of :data:`METHODS`.
    seed : int
        Study seed; scenario ``i`` is ``random_scenario("comparison", scenario_seed(seed, i))``.
    out : path
        Directory of ``records.jsonl``.  It is locked while the study runs.
    workers : int, optional
        Local processes (default: the number of CPUs); 1 runs in this process.
    dask : str or distributed.Client, optional
        Address ``SCHEME://HOST:PORT`` of a Dask scheduler (e.g. ``tcp://10.0.0.5:8786``),
        or a Client: run there instead.
    force : bool
        Recompute records that already exist.  The old records stay in the file until their
        new ones are written, so an interrupted forced study loses nothing.
    profile : {"quick", "full"}
        Fidelity of the planners (horizons, resolutions).
    quiet : bool
        No progress bar.
    wait : bool
        When another study holds ``out``, wait for it to end (and then reuse its records)
        instead of raising.

    Returns
    -------
    list of dict
        One record per (method, scenario).

    Raises
    ------
    ScenarioError
        Bad parameters; ``out`` in use by another study (``"in use by process N"``); the
        Dask scheduler cannot be reached; a record cannot be appended (the file is left as
        it was before that record).
    Interrupted
        SIGINT or SIGTERM arrived (called from the main thread).  Every record finished by
        then is saved, the rest is cancelled and the worker processes are ended; a rerun
        resumes.

    Notes
    -----
    From the main thread, SIGINT and SIGTERM are handled by the study while it runs (the
    previous handlers are restored afterwards; a signal that was ignored stays ignored).  A
    signal that arrives while a record is being written takes effect once the line is
    complete, so ``records.jsonl`` never holds a torn line of this study.  Local worker
    processes ignore SIGINT: a Ctrl-C to the terminal's process group reaches them too.
    """
    if isinstance(n_scenarios, bool) or not isinstance(n_scenarios, (int, np.integer)) or n_scenarios < 0:
        raise ScenarioError(f"must be an integer >= 0, got {n_scenarios!r}", "scenarios")
    if profile not in ("quick", "full"):
        raise ScenarioError(f"must be quick or full, got {profile!r}", "profile")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ScenarioError(f"must be a positive integer, got {workers!r}", "--workers")
    if isinstance(dask, str):
        _dask_address(dask)
    for m in methods:
        _method(m)
    outdir = Path(out)
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(f"cannot create output directory: {e.strerror}", str(outdir)) from None
    tasks = [StudyTask(m, i, seed, profile) for m in methods for i in range(int(n_scenarios))]
    results: dict[tuple[str, int], dict[str, Any]] = {}
    with _locked(outdir, wait=wait), _SignalGuard() as guard:
        try:
            _run(tasks, results, outdir, guard, workers=workers, dask=dask, force=force, quiet=quiet)
        except _Stop:
            pass
        finally:
            _compact(outdir / "records.jsonl")
        if guard.signum is not None:  # also a signal that came after the last record
            how = "rerun without force to resume" if force else "rerun the same command to resume"
            raise Interrupted(f"interrupted: {len(results)} of {len(tasks)} records saved; {how}",
                              len(results), len(tasks))
    return sorted(results.values(), key=lambda r: (r["method"], r["scenario"]))


def _run(tasks: list[StudyTask], results: dict[tuple[str, int], dict[str, Any]], outdir: Path,
         guard: "_SignalGuard", *, workers: int | None, dask: Any, force: bool, quiet: bool) -> None:
    """Keep the matching records of ``outdir`` in ``results``, compute the others and append
    them as they come; on :class:`_Stop` append those finished meanwhile, then re-raise."""
    if not force:
        wanted = {(t.method, t.index): t.inputs_hash() for t in tasks}
        for r in load_records(outdir):
            key = (r["method"], r["scenario"])
            if wanted.get(key) == r.get("inputs_hash"):
                results[key] = r
    todo = [t for t in tasks if (t.method, t.index) not in results]
    bar = progress(len(tasks), "study", False if quiet else None, leave=True, initial=len(tasks) - len(todo),
                   unit="run", smoothing=0.1)
    try:
        with guard.deferred():
            records = _RecordsFile(outdir / "records.jsonl")
        try:
            def write(rec: dict[str, Any]) -> None:
                line = (json.dumps(rec, allow_nan=False) + "\n").encode("utf-8")
                with guard.deferred():  # a signal waits until the line is whole
                    records.append(line)
                    results[(rec["method"], rec["scenario"])] = rec
                    bar.update(1)

            runner = _runner(todo, workers, dask)
            try:
                runner.start()
                for rec in runner:
                    write(rec)
            except _Stop:
                for rec in runner.stop():
                    write(rec)
                raise
            finally:
                runner.close()
        finally:
            records.close()
    finally:
        bar.close()


# -- records file ---------------------------------------------------------------------------
def _compact(path: Path) -> None:
    """Rewrite ``records.jsonl`` with the last record of each (method, scenario, seed, profile), atomically.

    A recomputed record is appended after its old one (so that an interrupted run loses
    nothing); this drops the old ones, and lines that are not records.  A failed rewrite
    leaves the file as it was, which loads to the same records.
    """
    recs, skipped = scan_records(path.parent)
    last: dict[tuple, dict[str, Any]] = {}
    for r in recs:
        key = (r["method"], r["scenario"], str(r.get("seed")), str(r.get("profile")))
        last.pop(key, None)
        last[key] = r
    if len(last) == len(recs) and not skipped:
        return
    from .._atomic import atomic_write

    try:
        atomic_write(path, "".join(json.dumps(r, allow_nan=False) + "\n" for r in last.values()))
    except OSError:
        pass


class _RecordsFile:
    """``records.jsonl`` opened for appending whole lines.

    A study killed mid-write may have left a torn last line: it is ended with a newline so
    that new records start clean (the torn line is skipped when loading).
    """

    def __init__(self, path: Path):
        self.path = path
        flags = os.O_WRONLY | os.O_CREAT | os.O_APPEND
        try:
            self.fd = os.open(path, flags, 0o666)
        except OSError as e:
            raise ScenarioError(f"cannot open records for writing: {e.strerror}", str(path)) from None
        try:
            size = os.fstat(self.fd).st_size
            if size and self._last_byte(size) != b"\n":
                self.append(b"\n")
        except BaseException:
            os.close(self.fd)
            raise

    def _last_byte(self, size: int) -> bytes:
        with open(self.path, "rb") as r:
            r.seek(size - 1)
            return r.read(1)

    def append(self, data: bytes) -> None:
        """Append ``data`` and sync it; on failure truncate back to the size before and raise.

        Raises
        ------
        ScenarioError
            The write or sync failed (a full disk, ``ulimit -f``); the file is as it was.
        """
        size = os.fstat(self.fd).st_size
        try:
            _write_all(self.fd, data)
            os.fsync(self.fd)
        except OSError as e:
            try:
                os.ftruncate(self.fd, size)
            except OSError:
                pass
            raise ScenarioError(f"cannot append a record: {e.strerror or e}; the file is kept as it was",
                                str(self.path)) from e

    def close(self) -> None:
        os.close(self.fd)


def _write_all(fd: int, data: bytes) -> None:
    """``os.write`` until all of ``data`` is written (a write may be short near a size limit)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


# -- the lock on the output directory -------------------------------------------------------
@contextmanager
def _locked(outdir: Path, wait: bool = False) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``OUT/.lock`` (holding the PID) for the block.

    The kernel drops the lock when the holder exits, however it exits: a lock file left by
    a killed study does not block the next one.  With ``wait``, block until the holder ends.

    Raises
    ------
    ScenarioError
        Another process holds the lock (``"in use by process N"``) and not ``wait``.
    """
    if fcntl is None:  # not POSIX: no lock
        yield
        return
    path = outdir / ".lock"
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as e:
        raise ScenarioError(f"cannot create the lock file: {e.strerror}", str(path)) from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            pid = _lock_holder(fd)
            who = f"process {pid}" if pid else "another process"
            raise ScenarioError(f"in use by {who}; wait for that study to end or choose another output directory",
                                str(outdir)) from None
        try:
            try:
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            except OSError:  # the lock holds without the PID
                pass
            yield
        finally:
            try:
                os.ftruncate(fd, 0)
            except OSError:
                pass
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def _lock_holder(fd: int) -> str | None:
    """PID written in a lock file by its holder (who may be a moment from writing it)."""
    for _ in range(20):
        try:
            pid = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
        except OSError:
            break
        if pid.isdigit():
            return pid
        time.sleep(0.01)
    return None


# -- signals --------------------------------------------------------------------------------
class _Stop(BaseException):
    """Raised in the main thread by the study's SIGINT/SIGTERM handler (not an Exception, so
    that a planner's ``except Exception`` does not swallow it)."""


class _SignalGuard:
    """SIGINT and SIGTERM handlers for the duration of a ``with`` block (main thread only).

    The first signal sets :attr:`signum` and raises :class:`_Stop`, unless the code is in
    a :meth:`deferred` block: then it is raised when the block ends.  Later signals are
    noted only, so the cleanup that follows the first one is not cut short (``timeout``
    and a terminal may deliver the same signal twice).
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.signum: int | None = None
        self._depth = 0
        self._pending = False
        self._old: dict[int, Any] = {}

    def __enter__(self) -> "_SignalGuard":
        if threading.current_thread() is threading.main_thread():
            for s in self.SIGNALS:
                old = signal.getsignal(s)
                if old is signal.SIG_IGN or old is None:  # ignored (nohup, `cmd &`) or not ours to replace
                    continue
                self._old[s] = old
                signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc: Any) -> None:
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old.clear()

    def _handle(self, signum: int, frame: Any) -> None:
        if self.signum is not None:
            return
        self.signum = signum
        if self._depth:
            self._pending = True
        else:
            raise _Stop(signum)

    @contextmanager
    def deferred(self) -> Iterator[None]:
        """A block a signal does not cut: a signal that arrives in it takes effect at its end."""
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
        if self._pending and not self._depth:
            self._pending = False
            raise _Stop(self.signum)


# -- executors ------------------------------------------------------------------------------
class _Runner:
    """Where the tasks run (here: in this process).  ``start()``, then iterate over finished
    records; on an interrupt ``stop()`` cancels what is left and returns the records finished
    but not yet taken; ``close()`` always.  :class:`uavtraj._pool.LocalPool` (spawned worker
    processes running :func:`run_task`) follows the same protocol."""

    def __init__(self, tasks: list[StudyTask]):
        self.tasks = tasks

    def start(self) -> None:
        pass

    def __iter__(self) -> Iterator[dict[str, Any]]:
        for t in self.tasks:
            yield run_task(t)

    def stop(self) -> list[dict[str, Any]]:
        return []

    def close(self) -> None:
        pass


class _DaskRunner(_Runner):
    """A Dask cluster, given by the address of its scheduler or by a Client."""

    def __init__(self, tasks: list[StudyTask], dask: Any):
        super().__init__(tasks)
        self.dask = dask
        self.client: Any = None
        self.own = False
        self.futs: list[Any] = []
        self.taken: set[str] = set()

    def start(self) -> None:
        from distributed import Client

        if isinstance(self.dask, Client):
            self.client = self.dask
        else:
            self.client = _connect(self.dask)
            self.own = True
        self.futs = self.client.map(run_task, self.tasks, pure=False)

    def __iter__(self) -> Iterator[dict[str, Any]]:
        from distributed import as_completed as das_completed

        for f in das_completed(self.futs):
            self.taken.add(f.key)
            yield f.result()

    def stop(self) -> list[dict[str, Any]]:
        done = [f for f in self.futs if f.key not in self.taken and f.status == "finished"]
        self._cancel()
        recs = []
        deadline = time.monotonic() + 10.0
        for f in done:
            try:
                recs.append(f.result(timeout=max(0.1, deadline - time.monotonic())))
            except Exception:  # lost with its worker, or the scheduler is gone: recomputed on resume
                pass
        return recs

    def close(self) -> None:
        try:
            if self.client is not None and any(f.status == "pending" for f in self.futs):
                self._cancel()
        finally:
            if self.own and self.client is not None:
                self.client.close()
            self.client = None

    def _cancel(self) -> None:
        rest = [f for f in self.futs if f.status != "finished"]
        if rest and self.client is not None:
            try:
                self.client.cancel(rest)
            except Exception:  # the scheduler is gone: nothing is left to cancel
                pass


def _runner(tasks: list[StudyTask], workers: int | None, dask: Any) -> _Runner | LocalPool:
    if not tasks:
        return _Runner(tasks)
    if dask is not None:
        return _DaskRunner(tasks, dask)
    n = workers or os.cpu_count() or 1
    return LocalPool(tasks, n, run_task) if n > 1 else _Runner(tasks)


#: Seconds to wait for a Dask scheduler on this machine, and elsewhere.
_DASK_TIMEOUT_LOCAL, _DASK_TIMEOUT = 3, 15


def _dask_address(address: str) -> tuple[str, str]:
    """(scheme, host) of a scheduler address, or ScenarioError naming ``--dask``.

    Accepted as distributed does: ``SCHEME://HOST:PORT`` with a scheme distributed knows
    (``tcp``, ``tls``, ``ws``, ``wss``, ``ucx``; ``inproc://...`` without a port), or
    ``HOST:PORT`` for the default scheme (tcp).
    """
    try:
        from distributed.comm.addressing import parse_address, parse_host_port
        from distributed.comm.registry import backends
    except ImportError:
        raise ScenarioError("needs the distributed package: pip install 'uavtraj[dask]'", "--dask") from None
    form = "give SCHEME://HOST:PORT, e.g. tcp://127.0.0.1:8786"
    scheme, loc = parse_address(address.strip())
    if scheme not in backends:
        raise ScenarioError(f"unknown scheme {scheme!r} in {address!r}; {form} (schemes: "
                            f"{', '.join(sorted(backends))})", "--dask")
    if scheme == "inproc":
        if not loc:
            raise ScenarioError(f"{address!r} names no scheduler; {form}", "--dask")
        return scheme, loc
    try:
        host, port = parse_host_port(loc)
    except ValueError:
        raise ScenarioError(f"{address!r} is not a scheduler address; {form}", "--dask") from None
    if not host or not 0 < port < 65536:
        raise ScenarioError(f"{address!r} is not a scheduler address; {form}", "--dask")
    return scheme, host


def _connect(dask: Any) -> Any:
    """A Client of the scheduler at address ``dask`` (or of a cluster object)."""
    from distributed import Client

    timeout = _DASK_TIMEOUT
    if isinstance(dask, str):
        _, host = _dask_address(dask)
        if host in ("localhost", "127.0.0.1", "::1", "[::1]") or host.startswith("127."):
            timeout = _DASK_TIMEOUT_LOCAL
    try:
        return Client(dask, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError, RuntimeError, ImportError) as e:  # CommClosedError is an OSError
        raise ScenarioError(f"no Dask scheduler answers at {dask} ({e}); start one (`dask scheduler`) or check "
                            f"the address", "--dask") from None
