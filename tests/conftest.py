"""Shared fixtures: an isolated result cache, a headless backend, deterministic hypothesis."""

from __future__ import annotations

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# Deterministic property tests (CI reruns see the same examples); no deadline on a shared machine.
settings.register_profile("uavtraj", derandomize=True, deadline=None, max_examples=150,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "uavtraj"))


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    """Keep the reproduction cache of the test run out of the user's cache.

    ``UAVTRAJ_TEST_CACHE`` names the directory to use instead of a fresh temporary one:
    ``make test`` shares it with its quick book build, so a target the tests computed is not
    computed again for the book (entries are keyed by the code they depend on).
    """
    old = os.environ.get("UAVTRAJ_CACHE")
    os.environ["UAVTRAJ_CACHE"] = os.environ.get("UAVTRAJ_TEST_CACHE") or str(tmp_path_factory.mktemp("uavtraj-cache"))
    yield
    if old is None:
        os.environ.pop("UAVTRAJ_CACHE", None)
    else:
        os.environ["UAVTRAJ_CACHE"] = old


@pytest.fixture
def rng():
    """A seeded generator for tests that need random data."""
    import numpy as np

    return np.random.default_rng(20261213)
