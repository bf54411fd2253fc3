"""A tqdm bar that stays silent when not on a TTY or when ``UAVTRAJ_QUIET=1``."""

from __future__ import annotations

import sys
from contextlib import contextmanager

from .._env import quiet


@contextmanager
def bar(total: int, desc: str, enabled: bool | None = None):
    """``with bar(n, "label") as b: b.update(1)``."""
    if enabled is None:
        enabled = sys.stderr.isatty() and not quiet()
    from tqdm import tqdm

    with tqdm(total=total, desc=desc, disable=not enabled, leave=False) as b:
        yield b
