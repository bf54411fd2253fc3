"""Comparing our values with printed ones: agreement to the printed precision."""

from __future__ import annotations

__all__ = ["decimals_of", "same_to_printed"]


def _last_place(printed: str) -> int:
    """Power of ten of the last printed digit (``"0.2731"`` -> -4, ``"1.1899e+013"`` -> 9)."""
    mant, _, exp = printed.strip().lower().partition("e")
    dec = len(mant.split(".")[1]) if "." in mant else 0
    return (int(exp) if exp else 0) - dec


def decimals_of(printed: str) -> int:
    """Number of decimals of a printed number (``"0.2731"`` -> 4, ``"1.2e-3"`` -> 4, ``"5e2"`` -> 0)."""
    return max(0, -_last_place(printed))


def same_to_printed(ours: float, printed: str) -> bool:
    """Whether ``ours`` rounds to the printed value at the printed precision.

    >>> same_to_printed(0.273149, "0.2731"), same_to_printed(0.27316, "0.2731")
    (True, False)
    """
    p = float(printed)
    # half a unit in the last printed place, plus floating-point slack
    return abs(ours - p) <= 0.5 * 10.0 ** _last_place(printed) * (1 + 1e-9) + 1e-15 * abs(p)
