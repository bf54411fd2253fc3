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

Each subcommand is a module of this package with an ``add_parser(sub)`` function
(:mod:`~uavtraj.cli.scenario`, :mod:`~uavtraj.cli.risk_map`, :mod:`~uavtraj.cli.reproduce`,
:mod:`~uavtraj.cli.study`, :mod:`~uavtraj.cli.voronoi`, :mod:`~uavtraj.cli.probabilistic`,
:mod:`~uavtraj.cli.ocp`, :mod:`~uavtraj.cli.coop`, :mod:`~uavtraj.cli.milp`,
:mod:`~uavtraj.cli.export`); what they share
(:class:`Num`, the output-path checks) is in :mod:`uavtraj.cli._args`.  The planner packages
never import this package.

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
    uavtraj export plan.json --format qgc-plan --origin 52.62,-1.12,120 --altitude 150 -o plan.plan
"""

from __future__ import annotations

import argparse
import signal
import sys
from typing import Any, Callable, Sequence

from ..errors import Interrupted, UavtrajError
from . import coop, export, milp, ocp, probabilistic, reproduce, risk_map, scenario, study, voronoi
from ._args import SEED, Num, Parser, UsageError

__all__ = ["main", "build_parser", "Num", "SEED", "EXIT_OK", "EXIT_NOT_MET", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]

#: Exit status: the plan meets its goal.
EXIT_OK = 0
#: Exit status: it ran and no plan meets the goal (infeasible, not reached, a limit hit).
EXIT_NOT_MET = 1
#: Exit status: bad input or usage.
EXIT_BAD_INPUT = 2
#: Exit status: interrupted by SIGINT or SIGTERM.
EXIT_INTERRUPTED = 130

#: The subcommands, in the order of ``uavtraj --help``.
_COMMANDS = (scenario, risk_map, reproduce, study, voronoi, probabilistic, ocp, coop, milp, export)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``uavtraj``: one subcommand per module of :data:`_COMMANDS`."""
    from .. import __version__

    p = Parser(prog="uavtraj", description="Safe trajectory planning for UAVs (thesis reproduction).")
    p.add_argument("--version", action="version", version=f"uavtraj {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for command in _COMMANDS:
        command.add_parser(sub)
    _document_ranges(p)
    return p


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
        from .._env import check

        parser = build_parser()
        args = parser.parse_args(argv)
        check()
        func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
        if func is None:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        return func(args)
    except UsageError as e:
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
