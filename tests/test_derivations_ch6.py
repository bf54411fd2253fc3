"""The backward dynamic programme of 6.3.2 (derivations/ch6_search.py), tied to uavtraj.graph.search."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest

import derivations
from derivations import ch6_search as c6
from uavtraj.graph import backward_dp, printed_dp, printed_dp_counterexample

pytestmark = pytest.mark.xdist_group("derivations")


def test_the_verdict_is_an_erratum_found_on_the_five_node_graph():
    (v,) = c6.check()
    assert v.equation == "6.3.2 (backward DP)" and v.status == "erratum"
    assert "node s gets 11, its least cost is 4" in v.detail
    assert f"all {c6.N_RANDOM + 1} graphs" in v.detail


def test_it_reaches_the_errata_page():
    md = derivations.errata_markdown(c6.check(), "erratum")
    assert md.count("```{container} uavtraj-erratum erratum") == 1 and "6.3.2 (backward DP)" in md


def test_labels_on_the_five_node_graph_by_hand():
    # t - a costs 10, t - b - c - a costs 3, s hangs off a (cost 1); nodes t, a, b, s, c = 0..4
    G, s, t = printed_dp_counterexample()
    assert c6.printed_labels(G, t) == {0: 0, 1: 3.0, 2: 1.0, 3: 11.0, 4: 2.0}   # s keeps a's first label + 1
    assert c6.corrected_labels(G, t) == {0: 0, 1: 3.0, 2: 1.0, 3: 4.0, 4: 2.0}


def test_on_a_tree_the_printed_programme_is_right():
    # one path to the target: every label is final when its node is first reached
    G = nx.Graph()
    for u, v, c in [(0, 1, 5), (1, 2, 2), (1, 3, 7), (3, 4, 1)]:
        G.add_edge(u, v, cost=c)
    assert c6.printed_labels(G, 0) == {0: 0, 1: 5, 2: 7, 3: 12, 4: 13}


def test_a_node_not_connected_keeps_an_infinite_label():
    G = nx.Graph()
    G.add_edge(0, 1, cost=2)
    G.add_node(2)
    assert c6.corrected_labels(G, 0) == {0: 0, 1: 2, 2: math.inf}
    assert c6.printed_labels(G, 0)[2] == math.inf


@pytest.mark.parametrize("k", range(c6.N_RANDOM + 1))
def test_the_library_runs_the_same_programmes(k):
    """uavtraj.graph.printed_dp replays the printed programme and backward_dp is the corrected one."""
    G, t = c6.graphs()[k]
    lib_printed, _ = printed_dp(G, t)
    assert lib_printed == pytest.approx(c6.printed_labels(G, t))
    dist, _ = backward_dp(G, t)
    mine = c6.corrected_labels(G, t)
    np.testing.assert_array_equal(dist, [mine[v] for v in G])


def test_some_random_graph_defeats_the_printed_programme():
    wrong = 0
    for G, t in c6.graphs()[1:]:
        true = nx.single_source_dijkstra_path_length(G, t, weight="cost")
        labels = c6.printed_labels(G, t)
        assert all(labels[v] >= true[v] for v in G)           # a label is always the cost of some path
        wrong += any(labels[v] != true[v] for v in G)
    assert 0 < wrong < c6.N_RANDOM
