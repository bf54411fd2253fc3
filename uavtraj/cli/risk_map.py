"""``uavtraj risk-map``: draw the overall risk (eq. 5.2.7) of a scenario file to an image.

::

    uavtraj risk-map s23.toml -o s23.png --time 100 --resolution 400
"""

from __future__ import annotations

import argparse
from typing import Any

from ._args import Num, writable

__all__ = ["add_parser"]


def _run(args: argparse.Namespace) -> int:
    from .._atomic import atomic_savefig
    from ..plotting import risk_map
    from ..scenario import load_scenario

    path = writable(args.output, (".png", ".pdf", ".svg"))
    sc = load_scenario(args.scenario)
    fig, _ = risk_map(sc, t=args.time, altitude=args.altitude, resolution=args.resolution)
    atomic_savefig(fig, path, dpi=args.dpi)
    print(f"wrote {path}")
    return 0


def add_parser(sub: Any) -> None:
    """Add ``risk-map`` to the subparsers ``sub`` of ``uavtraj``."""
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
    rm.set_defaults(func=_run)
