"""Progress bars: a tqdm bar on a terminal, silent when not on one or when ``UAVTRAJ_QUIET=1``.

Every long loop of the package draws its bar through :func:`progress`; whether a bar is
wanted by default is :func:`show_progress` (the variable itself is read by
:func:`uavtraj._env.quiet`).

>>> with progress(3, "demo", enabled=False) as bar:
...     for _ in range(3):
...         bar.update(1)
>>> list(progress(range(3), "demo", enabled=False))
[0, 1, 2]
"""

from __future__ import annotations

import numbers
import sys
from typing import Any, Iterable

from ._env import quiet

__all__ = ["progress", "show_progress"]


def show_progress() -> bool:
    """Whether a progress bar is drawn by default: stderr is a terminal and ``UAVTRAJ_QUIET`` is not ``1``.

    Raises
    ------
    ScenarioError
        ``UAVTRAJ_QUIET`` is neither ``0`` nor ``1``.
    """
    return not quiet() and sys.stderr.isatty()


def progress(items: int | Iterable[Any], desc: str, enabled: bool | None = None, *, leave: bool = False,
             **options: Any) -> Any:
    """A tqdm bar over ``items`` (an iterable) or of ``items`` steps (an integer), or a silent one.

    Parameters
    ----------
    items : int or iterable
        The number of steps (``bar.update(1)`` per step) or the iterable to wrap.
    desc : str
        Label in front of the bar.
    enabled : bool, optional
        Draw the bar; default :func:`show_progress`.
    leave : bool
        Keep the finished bar on the terminal.
    **options
        Further keywords of :class:`tqdm.tqdm` (``unit``, ``initial``, ``smoothing``, ...).

    Returns
    -------
    tqdm.tqdm
        A bar, also a context manager; when not ``enabled``, one that draws nothing.
    """
    from tqdm import tqdm

    if enabled is None:
        enabled = show_progress()
    if isinstance(items, numbers.Integral):
        return tqdm(total=int(items), desc=desc, disable=not enabled, leave=leave, **options)
    return tqdm(items, desc=desc, disable=not enabled, leave=leave, **options)
