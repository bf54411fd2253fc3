r"""Mirror symmetry of a trajectory MILP: a reflection that maps the model onto itself.

:func:`mirror` compares every row, column bound, cost coefficient and disjunction of the
model with its mirror image; the disjunctive branch and bound then bounds one coordinate
at one step to its side of the axis, which leaves the optimal cost unchanged.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import scipy.sparse as sp

__all__ = ["mirror"]


def mirror(problem, rtol: float | None = None) -> tuple[int, float] | None:
    r"""A reflection that maps the model onto itself, as ``(axis, c)``, or None.

    ``axis`` 1: :math:`y \to 2c - y,\ v_y \to -v_y,\ u_y \to -u_y` for every vehicle and
    step (axis 0: the same in x), with ``c`` the first vehicle's initial coordinate.  It is
    a symmetry when, on the data of the model that is solved (``problem.base.build()`` and
    the disjunctions),

    * every column it negates costs nothing (the cost and its offset are unchanged),
    * it maps every column's bounds onto the same column's bounds,
    * it maps the rows one-to-one onto the rows (coefficients and both bounds; a row and
      its negation with the bounds swapped are one constraint), and
    * it maps the groups of every disjunction one-to-one onto the groups of the same
      family, the alternatives of a group one-to-one onto the alternatives of its image.

    Rows are matched by sorting canonical records, and each matched pair is compared in
    every coefficient and bound, so a reported symmetry is a bijection of the model's data
    within the tolerance below, never a hash.  Soft disjunctions are not handled (None).

    Two numbers match when they are equal (infinities included) or differ by at most
    ``rtol * m``, ``m`` the magnitude of the operands of the mirrored number (for a row
    bound :math:`l - a\cdot t`: :math:`|l| + \sum_j |a_j t_j|`; for a coefficient: the
    row's largest; for a column bound :math:`t - u`: :math:`|t| + |u|`).  Every number of
    the model is computed in double precision from the scenario's data by products and
    sums, the longest the cumulative sums over the ``N`` steps of the reachable-state
    bounds, so a number and its mirror image computed along the mirrored path differ by
    at most about :math:`(N + 4)\,\varepsilon\, m` each (:math:`\varepsilon = 2^{-52}`).  The
    default :math:`r_{tol} = 16 (N + 4)\varepsilon` (5.6e-13 at ``N = 155``: 2e-8 m on
    Example 1's coordinates of 4e4 m) covers these rounding differences of both numbers
    with a margin of 8, and is far below any difference a model means (a box moved by a
    micrometre) and below HiGHS' primal feasibility tolerance (1e-7 on rows and bounds),
    so the plans the cut excludes have mirror images that HiGHS cannot tell from feasible.

    Then for any optimum :math:`z^*` its mirror image is an optimum too, and one of the two
    has :math:`y_{p,i} \le c` at any chosen vehicle ``p`` and step ``i``: adding that
    single bound changes the feasible set but not the optimal cost, and every lower bound
    proved with it is a lower bound of the problem without it.

    Parameters
    ----------
    problem : TrajectoryProblem
    rtol : float, optional
        Relative tolerance (default :math:`16 (N + 4)\varepsilon`).

    Returns
    -------
    (int, float) or None
        The axis (0: x, 1: y) and the coordinate of the mirror line [m].
    """
    if any(d.m_slot is not None for d in problem.disjunctions):
        return None
    if rtol is None:
        rtol = 16.0 * (problem.N + 4) * float(np.finfo(float).eps)
    lay = problem.layout
    built: list = []

    def model():                       # the rows, built once and only when the columns match
        if not built:
            built.append(problem.base.build())
        return built[0]

    b = problem.base
    columns = SimpleNamespace(c=b.cost, lb=b.lb, ub=b.ub)
    n = b.n
    for axis in (1, 0):
        c = float(problem.s0[0, axis])
        sign = np.ones(n)
        shift = np.zeros(n)
        sign[lay.s[..., axis].ravel()] = -1.0
        sign[lay.s[..., 2 + axis].ravel()] = -1.0
        sign[lay.u[..., axis].ravel()] = -1.0
        shift[lay.s[..., axis].ravel()] = 2.0 * c
        if _is_symmetry(columns, model, problem.disjunctions, sign, shift, rtol):
            return axis, c
    return None


def _fin(a: np.ndarray) -> np.ndarray:
    """``|a|`` with infinities as 0 (a magnitude for a tolerance; infinities must match exactly)."""
    a = np.abs(np.asarray(a, dtype=float))
    return np.where(np.isfinite(a), a, 0.0)


def _close(a: np.ndarray, b: np.ndarray, atol: np.ndarray) -> bool:
    """All equal (infinities of one sign included) or finite and within ``atol``."""
    with np.errstate(invalid="ignore"):
        ok = (a == b) | (np.isfinite(a) & np.isfinite(b) & (np.abs(a - b) <= atol))
    return bool(np.all(ok))


def _quantise(v: np.ndarray, h: float) -> np.ndarray:
    """Sort keys: ``v`` on a grid of ``h`` (infinities as +-1e300).  Only orders the records: every
    matched pair is compared with the tolerance afterwards, so a value on a grid boundary can
    only make a true symmetry go unnoticed, never make a false one pass."""
    with np.errstate(invalid="ignore", over="ignore"):
        q = np.round(np.asarray(v, dtype=float) / h)
    return np.where(np.isfinite(v), q, np.sign(v) * 1e300)


def _row_records(A: sp.csr_matrix, lo, hi, mlo, mhi, hv: float, hb: float) -> dict:
    """Rows by number of entries: (sort keys, cols, vals, lo, hi, magnitudes of lo and hi, largest |coefficient|).

    A row and its negation with swapped bounds are one constraint: the first coefficient of
    largest magnitude (within 1e-6) is made positive."""
    nnz = np.diff(A.indptr)
    out = {}
    for L in np.unique(nnz):
        L = int(L)
        r = np.flatnonzero(nnz == L)
        idx = A.indptr[r][:, None] + np.arange(L)
        cols = A.indices[idx].astype(np.int64)
        vals = A.data[idx].astype(float)
        if L:
            amax = np.max(np.abs(vals), axis=1)
            lead = np.argmax(np.abs(vals) >= (1.0 - 1e-6) * amax[:, None], axis=1)
            s = np.where(vals[np.arange(r.size), lead] < 0, -1.0, 1.0)
        else:
            amax, s = np.zeros(r.size), np.ones(r.size)
        vals = vals * s[:, None]
        pos = s > 0
        l2, h2 = np.where(pos, lo[r], -hi[r]), np.where(pos, hi[r], -lo[r])
        ml, mh = np.where(pos, mlo[r], mhi[r]), np.where(pos, mhi[r], mlo[r])
        key = np.column_stack([cols.astype(float), _quantise(vals, hv), _quantise(l2, hb), _quantise(h2, hb)])
        o = np.lexsort(key.T[::-1])
        out[L] = tuple(a[o] for a in (cols, vals, l2, h2, ml, mh, amax))
    return out


def _group_records(cols, vals, rhs, mrhs, hv: float, hb: float) -> tuple:
    """Groups of one disjunction as canonical records: entries of an alternative by column,
    alternatives of a group and then the groups sorted by their keys."""
    G, K, L = cols.shape
    o = np.argsort(cols, axis=2, kind="stable")
    cols = np.take_along_axis(cols, o, axis=2)
    vals = np.take_along_axis(vals, o, axis=2)
    amax = np.max(np.abs(vals), axis=2) if L else np.zeros((G, K))
    key = np.concatenate([cols.astype(float), _quantise(vals, hv), _quantise(rhs, hb)[..., None]], axis=2)
    flat = key.reshape(G * K, -1)
    gid = np.repeat(np.arange(G), K)
    alt = np.lexsort(tuple(flat.T[::-1]) + (gid,)).reshape(G, K) - (np.arange(G) * K)[:, None]
    take = (lambda a: np.take_along_axis(a, alt.reshape((G, K) + (1,) * (a.ndim - 2)), axis=1))
    cols, vals, rhs, mrhs, amax, key = (take(a) for a in (cols, vals, rhs, mrhs, amax, key))
    grp = np.lexsort(key.reshape(G, -1).T[::-1])
    return tuple(a[grp] for a in (cols, vals, rhs, mrhs, amax))


def _is_symmetry(base, model, fams, sign, shift, rtol: float) -> bool:
    """Whether ``z -> sign * z + shift`` maps the base model and the (hard) disjunctions onto themselves.

    ``base`` holds the columns' ``c``, ``lb`` and ``ub``; ``model()`` returns the built model
    (its rows), asked for only once the columns match.  See :func:`mirror` for what is
    compared and the tolerance ``rtol``."""
    flip = sign < 0
    if np.any(base.c[flip] != 0.0):          # then c.(S z + t) = c.z: cost and offset unchanged
        return False
    # column bounds: z_j in [l, u] -> z'_j in [t - u, t - l]
    lb2 = np.where(flip, shift - base.ub, base.lb)
    ub2 = np.where(flip, shift - base.lb, base.ub)
    if not (_close(lb2, base.lb, rtol * (_fin(shift) + _fin(base.ub)))
            and _close(ub2, base.ub, rtol * (_fin(shift) + _fin(base.lb)))):
        return False
    # rows: l <= a.z <= u  ->  l - a.t <= (a S).z' <= u - a.t
    base = model()
    A = base.A.tocsr()
    A.sort_indices()
    As = A.copy()
    As.data = As.data * sign[As.indices]
    at = A @ shift
    mt = abs(A) @ _fin(shift)
    finite_b = np.concatenate([base.rl[np.isfinite(base.rl)], base.ru[np.isfinite(base.ru)], [1.0]])
    hb = 1e-9 * float(np.max(np.abs(finite_b)))
    hv = 1e-9 * max(1.0, float(np.max(np.abs(A.data), initial=0.0)))
    r1 = _row_records(A, base.rl, base.ru, _fin(base.rl), _fin(base.ru), hv, hb)
    r2 = _row_records(As, base.rl - at, base.ru - at, _fin(base.rl) + mt, _fin(base.ru) + mt, hv, hb)
    if r1.keys() != r2.keys():
        return False
    for L in r1:
        c1, v1, l1, h1, ml1, mh1, a1 = r1[L]
        c2, v2, l2, h2, ml2, mh2, a2 = r2[L]
        if c1.shape != c2.shape or not np.array_equal(c1, c2):
            return False
        if not (_close(v1, v2, rtol * np.maximum(a1, a2)[:, None]) and _close(l1, l2, rtol * np.maximum(ml1, ml2))
                and _close(h1, h2, rtol * np.maximum(mh1, mh2))):
            return False
    # disjunctions: a.z <= beta  ->  (a S).z' <= beta - a.t
    for d in fams:
        G, K, L = d.cols.shape
        if not G:
            continue
        vals = np.asarray(d.vals, dtype=float)
        rhs = np.asarray(d.rhs, dtype=float)
        vt = vals * shift[d.cols]
        hb_d = 1e-9 * max(1.0, float(np.max(_fin(rhs))))
        hv_d = 1e-9 * max(1.0, float(np.max(np.abs(vals), initial=0.0)))
        g1 = _group_records(d.cols, vals, rhs, _fin(rhs), hv_d, hb_d)
        g2 = _group_records(d.cols, vals * sign[d.cols], rhs - vt.sum(axis=-1), _fin(rhs) + np.abs(vt).sum(axis=-1),
                            hv_d, hb_d)
        if not np.array_equal(g1[0], g2[0]):
            return False
        if not (_close(g1[1], g2[1], rtol * np.maximum(g1[4], g2[4])[..., None])
                and _close(g1[2], g2[2], rtol * np.maximum(g1[3], g2[3]))):
            return False
    return True

