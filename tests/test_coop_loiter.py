"""Loiter circles, their squares, the conflict radius and the type-1 square (thesis 7.3-7.4)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from uavtraj.coop.loiter import (
    arc_margin,
    conflict_radius,
    conflict_radius_printed,
    loiter_box,
    loiter_centre,
    loiter_coefficient,
    loiter_points,
    loiter_state,
    type1_half_side,
)
from uavtraj.errors import ScenarioError

vel = st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)).filter(lambda v: np.hypot(*v) > 0.05)
pos = st.tuples(st.floats(-100, 100), st.floats(-100, 100))


def _rotate(v, th):
    """Independent rotation (7.4.1): R(theta) v."""
    c, s = np.cos(th), np.sin(th)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


@given(pos, vel, st.floats(0.0, 2 * np.pi), st.sampled_from(["right", "left"]))
def test_circle_points_are_the_rotation_of_7_4_1(p, v, th, side):
    c = 30.0
    ctr = loiter_centre(p, v, c, side)
    expected = ctr + _rotate(np.asarray(p) - ctr, th)
    got = loiter_points(p, v, c, [th], side)[0]
    assert np.allclose(got, expected, atol=1e-9)
    # radius v_max/F_c * |v_T| (the constant coefficient), tangent to v_T at p_T
    assert np.isclose(np.hypot(*(got - ctr)), c * np.hypot(*v), rtol=1e-9)
    assert np.isclose(np.dot(np.asarray(p) - ctr, v), 0.0, atol=1e-9)


@given(pos, vel)
def test_right_circle_lies_right_of_the_velocity(p, v):
    for side, sign in (("right", -1.0), ("left", 1.0)):
        d = loiter_centre(p, v, 30.0, side) - np.asarray(p)
        cross = v[0] * d[1] - v[1] * d[0]  # > 0: the centre is on the left of v
        assert np.sign(cross) == sign


def test_loiter_state_flies_the_circle_at_constant_speed_and_closes():
    p, v, c = np.array([5.0, -3.0]), np.array([0.2, 0.1]), 30.0
    for side, turn in (("right", -1.0), ("left", 1.0)):
        ctr = loiter_centre(p, v, c, side)
        tau = np.linspace(0.0, 2 * np.pi * c, 50)
        P, V = loiter_state(p, v, c, side, tau)
        assert np.allclose(np.linalg.norm(P - ctr, axis=1), c * np.hypot(*v))
        assert np.allclose(np.linalg.norm(V, axis=1), np.hypot(*v))
        r = P - ctr
        assert np.all(np.sign(r[:, 0] * V[:, 1] - r[:, 1] * V[:, 0]) == turn)  # clockwise = right turn
        assert np.allclose(P[-1], p, atol=1e-9) and np.allclose(V[-1], v, atol=1e-12)
        # centripetal acceleration |v|^2 / R = |v| / c <= v_max / c = F_c
        assert np.hypot(*v) / c <= 0.3 / c


@given(pos, vel, st.sampled_from(["right", "left"]))
def test_box_is_tight_around_the_circle(p, v, side):
    P = loiter_points(p, v, 30.0, np.linspace(0, 2 * np.pi, 721), side)
    b = loiter_box(p, v, 30.0, side)
    tol = 30.0 * np.hypot(*v) * (1 - np.cos(np.pi / 720)) + 1e-9
    e = 1e-9
    assert b[0] - e <= P[:, 0].min() <= b[0] + tol and b[1] - tol <= P[:, 0].max() <= b[1] + e
    assert b[2] - e <= P[:, 1].min() <= b[2] + tol and b[3] - tol <= P[:, 1].max() <= b[3] + e


@pytest.mark.parametrize("n", [3, 6, 12, 24])
def test_arc_margin_by_brute_force(n):
    R = 7.0
    S = R * np.column_stack([np.cos(2 * np.pi * np.arange(n) / n), np.sin(2 * np.pi * np.arange(n) / n)])
    th = np.linspace(0, 2 * np.pi, 20001)
    P = R * np.column_stack([np.cos(th), np.sin(th)])
    worst = np.max(np.min(np.linalg.norm(P[:, None] - S[None], axis=-1), axis=1))
    assert np.isclose(worst, float(arc_margin(R, n)), rtol=1e-6)


def test_conflict_radius_contains_the_reach_and_the_printed_one_does_not():
    # reach of a straight run of length D ending in a tangent loiter circle of radius r
    D, r = 4.04, 1.63
    reach = np.sqrt(D**2 + r**2) + r
    assert conflict_radius(1, 1.0, D, r) >= reach
    assert conflict_radius_printed(1, 1.0, D, r) < reach  # the 7.3 erratum
    th = np.linspace(0, 2 * np.pi, 3601)
    far = np.max(np.hypot(D + r * np.sin(th), r - r * np.cos(th)))  # circle of the run ending at (D, 0)
    assert far <= conflict_radius(1, 1.0, D, r) + 1e-12


def test_invalid_parameters():
    with pytest.raises(ScenarioError):
        loiter_coefficient(0.0, 10.0)
    with pytest.raises(ScenarioError):
        loiter_points([0, 0], [1, 0], 1.0, [0.0], "up")
    with pytest.raises(ScenarioError):
        arc_margin(1.0, 2)


def _min_continuous_distance(P, Q, n=50):
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    best = np.inf
    for k in range(len(P) - 1):
        a = P[k] + s * (P[k + 1] - P[k])
        b = Q[k] + s * (Q[k + 1] - Q[k])
        best = min(best, float(np.min(np.linalg.norm(a - b, axis=1))))
    return best


steps = st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)), min_size=4, max_size=4)


@given(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), steps, steps)
def test_type1_square_keeps_d_safe_between_samples(q0, sp, sq):
    """Max-norm separation d_s/2 at the samples keeps d_safe at every instant (7.4.1)."""
    v, dt, d = 0.3, 5.0, 1.0
    h = type1_half_side(v, dt, d)
    scale = v * dt / np.sqrt(2.0)  # steps of at most v dt
    P = np.cumsum(np.vstack([[0.0, 0.0], scale * np.asarray(sp)]), axis=0)
    Q = np.cumsum(np.vstack([q0, scale * np.asarray(sq)]), axis=0)
    assume(np.all(np.max(np.abs(P - Q), axis=1) >= h))
    assert _min_continuous_distance(P, Q) >= d - 1e-9


def test_a_square_of_half_side_d_safe_is_not_enough():
    """The v dt margin is needed: two UAVs crossing between samples (so the test above can fail)."""
    v, dt, d = 0.3, 5.0, 1.0
    P = np.array([[-0.75, 0.0], [0.75, 0.0]])
    Q = np.array([[0.75, 0.0], [-0.75, 0.0]])  # head-on, swapping places within one step
    assert np.all(np.max(np.abs(P - Q), axis=1) >= d)
    assert _min_continuous_distance(P, Q) < d
    assert np.any(np.max(np.abs(P - Q), axis=1) < type1_half_side(v, dt, d))
