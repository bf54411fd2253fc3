"""Run the five-planner comparison of thesis 6.6: resumable, parallel, on Dask when asked.

Records are appended to ``OUT/records.jsonl`` as they complete, one JSON object per
(method, scenario), each carrying the hash of its inputs and the package version.  A
repeated command recomputes nothing (records whose input hash matches are kept), an
interrupted study resumes where it stopped (at most the records in flight are lost),
and ``force=True`` recomputes everything.  Each record depends only on its (method,
scenario, profile): the same seed gives the same results on any number of workers
(compute *times* vary, of course).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from ..errors import ScenarioError
from ..scenario import Scenario, random_scenario
from .metrics import Plan, evaluate

__all__ = ["Method", "METHODS", "register_method", "StudyTask", "run_task", "run_study", "load_records",
           "scenario_seed", "RECORD_FIELDS"]

#: Keys every record carries (besides method-specific ``extra``).
RECORD_FIELDS = ("method", "scenario", "seed", "profile", "success", "status", "reason", "peak_waypoint_time",
                 "total_compute_time", "peak_risk", "average_risk", "length", "flight_time", "n_waypoints",
                 "inputs_hash", "version")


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
    from ..reproduce._registry import _dependencies, _module_file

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
                    "extra": _jsonable(plan.extra),
                    "path": np.round(np.asarray(plan.waypoints)[:, :2], 4).tolist()})
    except Exception as e:  # a planner that raises is a failure of that planner, not of the study
        rec.update({"success": False, "status": "error", "reason": f"{type(e).__name__}: {e}",
                    "traceback": traceback.format_exc(limit=5), "peak_waypoint_time": time.perf_counter() - t0,
                    "total_compute_time": time.perf_counter() - t0, "peak_risk": None, "average_risk": None,
                    "length": None, "flight_time": None, "n_waypoints": 0})
    rec["wall_time"] = time.perf_counter() - t0
    rec["inputs_hash"] = task.inputs_hash()
    rec["version"] = __version__
    return rec


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating, float)):
        return float(v) if np.isfinite(v) else None
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def load_records(out: str | Path) -> list[dict[str, Any]]:
    """Records of ``OUT/records.jsonl`` (a torn last line, from a kill, is ignored)."""
    path = Path(out) / "records.jsonl"
    recs = []
    if not path.exists():
        return recs
    for line in path.read_text().splitlines():
        try:
            recs.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return recs


def _progress(total: int, initial: int, quiet: bool):
    from tqdm import tqdm

    disable = quiet or os.environ.get("UAVTRAJ_QUIET") == "1" or not os.isatty(2)
    return tqdm(total=total, initial=initial, unit="run", desc="study", disable=disable, smoothing=0.1)


def run_study(n_scenarios: int = 100, methods: Sequence[str] = ("M1", "M2", "M3", "M4", "M5"), *, seed: int = 0,
              out: str | Path = "results", workers: int | None = None, dask: str | Any | None = None,
              force: bool = False, profile: str = "full", quiet: bool = False) -> list[dict[str, Any]]:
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
        Directory of ``records.jsonl``.
    workers : int, optional
        Local processes (default: the number of CPUs); 1 runs in this process.
    dask : str or distributed.Client, optional
        Address ``tcp://HOST:PORT`` of a Dask scheduler (or a Client): run there instead.
    force : bool
        Recompute records that already exist.
    profile : {"quick", "full"}
        Fidelity of the planners (horizons, resolutions).
    """
    if n_scenarios < 0:
        raise ScenarioError(f"must be >= 0, got {n_scenarios}", "scenarios")
    if profile not in ("quick", "full"):
        raise ScenarioError(f"must be quick or full, got {profile!r}", "profile")
    for m in methods:
        _method(m)
    outdir = Path(out)
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(f"cannot create output directory: {e.strerror}", str(outdir)) from None
    path = outdir / "records.jsonl"
    tasks = [StudyTask(m, i, seed, profile) for m in methods for i in range(n_scenarios)]
    done: dict[tuple[str, int], dict[str, Any]] = {}
    if not force:
        wanted = {(t.method, t.index): t.inputs_hash() for t in tasks}
        for r in load_records(outdir):
            key = (r.get("method"), r.get("scenario"))
            if wanted.get(key) == r.get("inputs_hash"):
                done[key] = r
    todo = [t for t in tasks if (t.method, t.index) not in done]
    results = dict(done)
    bar = _progress(len(tasks), len(tasks) - len(todo), quiet)
    mode = "w" if force else "a"
    with open(path, mode, encoding="utf-8") as fh:
        _repair_tail(path, fh)

        def write(rec: dict[str, Any]) -> None:
            fh.write(json.dumps(rec, allow_nan=False) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
            results[(rec["method"], rec["scenario"])] = rec
            bar.update(1)

        try:
            for rec in _execute(todo, workers, dask):
                write(rec)
        finally:
            bar.close()
    return sorted(results.values(), key=lambda r: (r["method"], r["scenario"]))


def _repair_tail(path: Path, fh) -> None:
    """A study killed mid-write may leave a torn last line: end it so new records start clean."""
    if path.exists() and path.stat().st_size:
        with open(path, "rb") as r:
            r.seek(-1, os.SEEK_END)
            if r.read(1) != b"\n":
                fh.write("\n")


def _execute(tasks: list[StudyTask], workers: int | None, dask: Any) -> Iterable[dict[str, Any]]:
    if not tasks:
        return
    if dask is not None:
        yield from _execute_dask(tasks, dask)
        return
    n = workers or os.cpu_count() or 1
    if n <= 1:
        for t in tasks:
            yield run_task(t)
        return
    import multiprocessing as mp

    with ProcessPoolExecutor(max_workers=n, mp_context=mp.get_context("spawn")) as ex:
        futs = [ex.submit(run_task, t) for t in tasks]
        try:
            for f in as_completed(futs):
                yield f.result()
        except BaseException:
            for f in futs:
                f.cancel()
            raise


def _execute_dask(tasks: list[StudyTask], dask: Any) -> Iterable[dict[str, Any]]:
    from distributed import Client, as_completed as das_completed

    client = dask if isinstance(dask, Client) else Client(dask, timeout="20s")
    try:
        futs = client.map(run_task, tasks, pure=False)
        try:
            for f in das_completed(futs):
                yield f.result()
        except BaseException:
            client.cancel(futs)
            raise
    finally:
        if client is not dask:
            client.close()
