"""Every registry target's status (quick profile) is pinned: a change of status is a decision, not a drift.

The statuses are facts of the computation (no target depends on a wall clock; see
``tests/test_determinism.py``), so a test that fails here means a result changed kind:
update the pin together with the book page that explains the new status.  The targets are
computed once into the shared test cache, which the quick book build then reads.
"""

from __future__ import annotations

import pytest

from uavtraj import reproduce

#: Status of every target in the quick profile (``uavtraj reproduce ID --profile quick --json``).
QUICK_STATUS = {
    "table-3.2": "improved", "fig-3.3": "illustrative", "table-3.3": "improved", "fig-3.4": "illustrative",
    "table-3.4": "improved", "fig-3.5": "illustrative", "fig-3.10": "improved", "fig-3.11": "illustrative",
    "fig-3.12": "improved", "fig-3.13": "improved", "fig-3.14": "improved", "fig-3.15": "illustrative",
    "fig-3.16": "improved", "fig-3.17": "illustrative", "fig-3.18": "improved", "fig-3.19": "illustrative",
    "fig-3.20": "improved", "fig-3.21": "illustrative", "ex-4.9": "approximate", "ex-4.11": "erratum",
    "ex-4.12": "approximate", "fig-5.1": "illustrative", "fig-5.2": "illustrative", "table-5.2": "differs",
    "fig-5.3": "illustrative", "fig-5.6": "approximate", "fig-5.7": "approximate", "fig-5.8": "approximate",
    "fig-5.9": "differs", "fig-5.10": "differs", "fig-5.11": "differs", "fig-5.12": "differs",
    "fig-5.13": "approximate", "fig-5.14": "differs", "fig-5.15": "illustrative", "fig-5.20": "approximate",
    "fig-5.21": "illustrative", "fig-5.22": "illustrative", "fig-5.23": "illustrative", "fig-5.24": "illustrative",
    "fig-5.25": "illustrative", "fig-5.26": "illustrative", "fig-5.27": "illustrative", "fig-5.28": "illustrative",
    "fig-5.29": "illustrative", "fig-5.30": "illustrative", "fig-6.1": "illustrative", "table-6.1": "differs",
    "fig-6.2": "illustrative", "table-6.2": "differs", "fig-6.3": "illustrative", "eq-6.3.1": "reproduced",
    "fig-6.4": "illustrative", "fig-6.5": "illustrative", "fig-6.6": "illustrative", "fig-6.7": "illustrative",
    "fig-6.9": "illustrative", "fig-6.11": "illustrative", "fig-6.12": "illustrative", "fig-6.13": "illustrative",
    "fig-6.14": "illustrative", "fig-6.15": "illustrative", "fig-6.16": "illustrative", "fig-6.17": "illustrative",
    "fig-6.18": "illustrative", "fig-6.19": "differs", "fig-6.20": "differs", "fig-6.21": "illustrative",
    "fig-6.22": "approximate", "ch7-mission": "new", "ch7-robustness": "new", "lclr-demo": "new",
}


def test_every_target_is_pinned():
    assert set(QUICK_STATUS) == {t.id for t in reproduce.targets()}
    assert set(QUICK_STATUS.values()) <= set(reproduce.STATUSES)


@pytest.mark.slow
@pytest.mark.parametrize("target", sorted(QUICK_STATUS))
def test_target_status_is_the_pinned_one(target):
    res = reproduce.run(target, "quick")
    assert res.status == QUICK_STATUS[target], (res.status, res.cause)
    assert (res.status == "reproduced") == (res.cause == "")


@pytest.mark.slow
@pytest.mark.parametrize("target", sorted(t for t in QUICK_STATUS
                                          if t in reproduce.FACTS or t in reproduce.TARGET_FACTS))
def test_a_target_with_facts_has_the_status_of_its_rule(target):
    """A target named after a thesis item (or declared in TARGET_FACTS) sets its status by the rule."""
    res = reproduce.run(target, "quick")
    v = reproduce.facts_of(target).verdict(res)
    assert res.status == v.status, (res.status, res.cause, v)
