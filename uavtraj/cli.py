"""The ``uavtraj`` command.

Exit status, the same for every subcommand:

* 0 -- the plan meets its goal (a planner reached its goal; ``scenario validate``: the file
  is valid; ``reproduce``, ``study``: every result was computed, whatever it says);
* 1 -- it ran and no plan meets the goal (infeasible, not reached, a limit hit);
* 2 -- bad input or usage: one line on stderr naming the file, field or option, never a
  traceback; no output file is created or changed;
* 130 -- interrupted (SIGINT or SIGTERM); what had finished is saved.

Every numeric option has a documented range (shown by ``--help``), checked before any
work is done.  Every file written goes through a temporary file and :func:`os.replace`,
so a failed write leaves the old file as it was.

Examples
--------
::

    uavtraj scenario random --kind comparison --seed 23 -o s23.toml
    uavtraj scenario validate s23.toml
    uavtraj risk-map s23.toml -o s23.png
    uavtraj reproduce --list
    uavtraj reproduce fig-5.1 --json
    uavtraj probabilistic s23.toml --threshold 0.01 --json
    uavtraj ocp two-radar --start 0,0 --goal 20,0 --radar 5,5 --radar 15,-5
    uavtraj coop --example mission.toml && uavtraj coop mission.toml
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
from pathlib import Path
from typing import Any, Callable, Sequence

from ._atomic import atomic_savefig, atomic_write, check_destination, probe
from .errors import Interrupted, ScenarioError, UavtrajError

__all__ = ["main", "build_parser", "EXIT_OK", "EXIT_NOT_MET", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]

#: Exit status: the plan meets its goal.
EXIT_OK = 0
#: Exit status: it ran and no plan meets the goal (infeasible, not reached, a limit hit).
EXIT_NOT_MET = 1
#: Exit status: bad input or usage.
EXIT_BAD_INPUT = 2
#: Exit status: interrupted by SIGINT or SIGTERM.
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad usage in one line (exit 2) instead of usage + error."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: {message} (see --help)")


class _UsageError(Exception):
    pass


# -- commands ---------------------------------------------------------------------------------
def _cmd_scenario_validate(args: argparse.Namespace) -> int:
    from .scenario import load_scenario

    sc = load_scenario(args.file)
    nv = len(sc.vehicles)
    print(f"{args.file}: valid ({len(sc.threats)} threats, {nv} vehicle{'s' if nv != 1 else ''}, "
          f"area {sc.area.width:g} x {sc.area.height:g} km)")
    return 0


def _cmd_scenario_random(args: argparse.Namespace) -> int:
    from .scenario import random_scenario, save_scenario

    path = _writable(args.output, (".toml", ".json"))
    sc = random_scenario(args.kind, args.seed)
    save_scenario(sc, path)
    print(f"wrote {path} ({len(sc.threats)} threats, seed {args.seed})")
    return 0


def _cmd_risk_map(args: argparse.Namespace) -> int:
    from .plotting import risk_map
    from .scenario import load_scenario

    path = _writable(args.output, (".png", ".pdf", ".svg"))
    sc = load_scenario(args.scenario)
    fig, _ = risk_map(sc, t=args.time, altitude=args.altitude, resolution=args.resolution)
    atomic_savefig(fig, path, dpi=args.dpi)
    print(f"wrote {path}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from . import reproduce

    if args.list:
        for t in reproduce.targets():
            print(f"{t.id:<14} {t.title}  [book: {t.page}]")
        return 0
    if not args.target:
        raise _UsageError("uavtraj reproduce: give a TARGET or --list (see --help)")
    out = _output_dir(args.out) if args.out else None
    res = reproduce.run(args.target, args.profile, force=args.force)
    js = res.to_json()
    if out is not None:
        atomic_write(out / f"{res.target}.json", json.dumps(js, indent=2) + "\n")
        for name, fig in res.figures():
            atomic_savefig(fig, out / f"{name}.png", dpi=110)
    if args.json:
        print(json.dumps(js, indent=2))
    else:
        _print_result(js)
    return 0


def _cmd_study(args: argparse.Namespace) -> int:
    from .study import METHODS, run_study
    from .study.runner import _method

    if args.methods == "all":
        _method("M5")  # registers the planners
        methods = [k for k in ("M1", "M2", "M3", "M4", "M5") if k in METHODS]
    else:
        methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    if args.workers is not None and args.dask:
        raise _UsageError("uavtraj study: --workers and --dask exclude each other (see --help)")
    recs = run_study(args.scenarios, methods, seed=args.seed, out=args.out, workers=args.workers, dask=args.dask,
                     force=args.force, profile=args.profile)
    print(f"{len(recs)} records in {Path(args.out) / 'records.jsonl'}")
    for m in methods:
        rs = [r for r in recs if r["method"] == m]
        ok = sum(bool(r["success"]) for r in rs)
        pk = max((r["peak_waypoint_time"] or 0.0 for r in rs), default=0.0)
        print(f"  {m}: success {ok}/{len(rs)}, peak waypoint time {pk:.3g} s")
    return 0


def _print_result(js: dict) -> None:
    print(f"{js['target']}: {js['title']}")
    print(f"status: {js['status']}")
    if js.get("cause"):
        print(f"cause: {js['cause']}")
    rows = js["rows"]
    if rows:
        cols: list[str] = []
        for r in rows:
            cols += [k for k in r if k not in cols]

        def fmt(v: object) -> str:
            return f"{v:.6g}" if isinstance(v, float) else ("-" if v is None else str(v))

        cells = [[fmt(r.get(c)) for c in cols] for r in rows]
        widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
        print("  ".join(c.rjust(w) for c, w in zip(cols, widths)))
        for row in cells:
            print("  ".join(v.rjust(w) for v, w in zip(row, widths)))
    for n in js["notes"]:
        print(f"note: {n}")


def _output_dir(path: str) -> Path:
    """Create directory ``path`` (and parents) for output files; ScenarioError when it cannot be."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise ScenarioError("not a directory", str(out))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(f"cannot create output directory: {e.strerror}", str(out)) from None
    return out


def _writable(path: str, suffixes: tuple[str, ...]) -> Path:
    """Output file ``path``, checked before any work: its suffix, its directory, and that it is not a
    device, a directory or a FIFO (:func:`uavtraj._atomic.check_destination`)."""
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise ScenarioError(f"unsupported file type {p.suffix or '(none)'!r}; use one of {', '.join(suffixes)}", path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.exists():
        raise ScenarioError("directory does not exist", str(parent))
    if not parent.is_dir():
        raise ScenarioError("not a directory", str(parent))
    check_destination(p)
    probe(p)
    return p


# -- parser -----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``uavtraj`` (subcommands scenario, risk-map, reproduce)."""
    from . import __version__

    p = _Parser(prog="uavtraj", description="Safe trajectory planning for UAVs (thesis reproduction).")
    p.add_argument("--version", action="version", version=f"uavtraj {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    sc = sub.add_parser("scenario", help="validate or generate scenario files")
    scs = sc.add_subparsers(dest="scenario_command", metavar="ACTION", parser_class=_Parser)
    v = scs.add_parser("validate", help="check a .toml/.json scenario and name the first bad field")
    v.add_argument("file")
    v.set_defaults(func=_cmd_scenario_validate)
    r = scs.add_parser("random", help="write a seeded random scenario (thesis 6.6.1 or 4.12)")
    r.add_argument("--kind", choices=["comparison", "dynamic"], default="comparison",
                   help="comparison: 6.6.1 (7 or 27 km SAMs); dynamic: 4.12 (7 or 25 km)")
    r.add_argument("--seed", type=SEED, required=True)
    r.add_argument("-o", "--output", required=True, help="output file, .toml or .json")
    r.set_defaults(func=_cmd_scenario_random)

    rm = sub.add_parser("risk-map", help="draw the overall risk (eq. 5.2.7) of a scenario to an image")
    rm.add_argument("scenario")
    rm.add_argument("-o", "--output", required=True, help="output image (.png, .pdf, .svg)")
    rm.add_argument("--time", type=Num(float, 0, 1e7, unit="[s]"), default=0.0,
                    help="time [s] for time-varying threats")
    rm.add_argument("--altitude", type=Num(float, 0, 100, unit="[km]"), default=None,
                    help="altitude [km]; default: the first UAV's")
    rm.add_argument("--resolution", type=Num(int, 2, 2000), default=200,
                    help="grid cells along the longer side")
    rm.add_argument("--dpi", type=Num(int, 20, 1200), default=120, help="dots per inch of a .png")
    rm.set_defaults(func=_cmd_risk_map)

    rp = sub.add_parser("reproduce", help="recompute a thesis table or figure (see --list)")
    rp.add_argument("target", nargs="?", help="target id, e.g. fig-5.1")
    rp.add_argument("--list", action="store_true", help="list the registered targets")
    rp.add_argument("--json", action="store_true", help="print the result as JSON")
    rp.add_argument("--out", metavar="DIR", help="also write DIR/TARGET.json and the figures as PNG")
    rp.add_argument("--profile", choices=["quick", "full"], default=None,
                    help="fidelity (default: $UAVTRAJ_PROFILE or full)")
    rp.add_argument("--force", action="store_true", help="recompute even if cached")
    rp.set_defaults(func=_cmd_reproduce)

    st = sub.add_parser("study", help="run the five-planner comparison of thesis 6.6 (resumable)")
    st.add_argument("--scenarios", type=Num(int, 0, STUDY_MAX_SCENARIOS), default=100,
                    help="number of seeded 6.6.1 scenarios")
    st.add_argument("--methods", default="all", help="'all' or a comma list of M1..M5, line")
    st.add_argument("--seed", type=Num(int, 0, 10**9), default=0, help="study seed")
    st.add_argument("--out", default="results", help="directory of records.jsonl")
    st.add_argument("--workers", type=Num(int, 1, 256), default=None, help="local processes (default: all CPUs)")
    st.add_argument("--dask", metavar="ADDRESS", default=None, help="run on a Dask scheduler, e.g. tcp://HOST:8786")
    st.add_argument("--profile", choices=["quick", "full"], default="full")
    st.add_argument("--force", action="store_true", help="recompute existing records")
    st.set_defaults(func=_cmd_study)
    from .coop.cli import add_parser as _add_coop
    from .graph._cli import add_parser as _add_graph
    from .milp.cli import add_parser as _add_milp
    from .ocp._cli import add_ocp_parser
    from .probabilistic.cli import add_parser as _add_probabilistic

    _add_graph(sub)
    _add_probabilistic(sub)
    add_ocp_parser(sub)
    _add_coop(sub)
    _add_milp(sub)
    _document_ranges(p)
    return p


#: Scenarios of one study: ``scenario_seed`` keeps them independent of the study size below 100 000.
STUDY_MAX_SCENARIOS = 100_000


class Num:
    """argparse ``type=`` of a numeric option with its range, checked before any work is done.

    Parameters
    ----------
    kind : {int, float}
    lo, hi : float
        The range; ``None`` for no bound on that side (the limits of a size option are
        never ``None``).  ``float`` values must be finite.
    lo_open, hi_open : bool
        Exclude the end points.
    unit : str
        Shown in ``--help`` and in the message, e.g. ``"[km]"``.

    >>> Num(int, 1, 200)("12"), Num(float, 0, 1, lo_open=True).describe()
    (12, 'a number in (0, 1]')
    """

    def __init__(self, kind: type, lo: float | None, hi: float | None, *, lo_open: bool = False,
                 hi_open: bool = False, unit: str = ""):
        if kind not in (int, float):
            raise TypeError(f"kind must be int or float, got {kind!r}")
        self.kind, self.lo, self.hi, self.lo_open, self.hi_open, self.unit = kind, lo, hi, lo_open, hi_open, unit
        self.__name__ = "integer" if kind is int else "number"

    def describe(self) -> str:
        """The range in words and interval notation, e.g. ``"an integer in [1, 200]"``."""
        what = "an integer" if self.kind is int else "a number"
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        rng = f"{'(' if self.lo_open or self.lo is None else '['}{lo}, {hi}{')' if self.hi_open or self.hi is None else ']'}"
        return f"{what} in {rng}" + (f" {self.unit}" if self.unit else "")

    def contains(self, v: float) -> bool:
        """Whether ``v`` lies in the range."""
        if not math.isfinite(v):
            return False
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        return not (self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)))

    def __call__(self, text: str) -> int | float:
        try:
            v: int | float = int(text) if self.kind is int else float(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"expected {self.describe()}, got {text!r}") from None
        if not self.contains(v):
            raise argparse.ArgumentTypeError(f"expected {self.describe()}, got {text!r}")
        return v

    def __repr__(self) -> str:
        return f"Num({self.describe()})"


#: Seeds of the random generators (numpy's default_rng takes any non-negative integer).
SEED = Num(int, 0, 2**32 - 1)


def _document_ranges(parser: argparse.ArgumentParser) -> None:
    """Append each numeric option's range to its ``--help`` text (recursively over subcommands)."""
    for act in parser._actions:
        if isinstance(act.type, Num) and "range:" not in (act.help or ""):
            act.help = f"{act.help + '; ' if act.help else ''}range: {act.type.describe()}".replace("%", "%%")
        if isinstance(act, argparse._SubParsersAction):
            for sp in act.choices.values():
                _document_ranges(sp)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _os_message(e: OSError) -> str:
    where = e.filename if e.filename is not None else None
    what = e.strerror or str(e)
    return f"{where}: {what}" if where is not None else what


def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (see the module text: 0, 1, 2 or 130).

    Bad input -- a usage error, a :class:`~uavtraj.errors.UavtrajError`, an ``OSError`` of a
    file, a file that is not UTF-8 -- is one line on stderr and status 2.  Anything else is a
    bug and stays a traceback.
    """
    old_term = None
    try:
        old_term = signal.signal(signal.SIGTERM, _raise_interrupt)
    except ValueError:  # not the main thread: leave SIGTERM alone
        pass
    try:
        from ._env import check

        parser = build_parser()
        args = parser.parse_args(argv)
        check()
        func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
        if func is None:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        return func(args)
    except _UsageError as e:
        print(_one_line(e), file=sys.stderr)
        return EXIT_BAD_INPUT
    except Interrupted as e:
        print(_one_line(e), file=sys.stderr)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        print("uavtraj: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except UavtrajError as e:
        print(f"uavtraj: error: {_one_line(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # `uavtraj ... --json | head`: the reader left; not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except OSError as e:  # a file that cannot be read or written
        print(f"uavtraj: error: {_one_line(_os_message(e))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except UnicodeError as e:
        print(f"uavtraj: error: not UTF-8 text: {_one_line(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    finally:
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
