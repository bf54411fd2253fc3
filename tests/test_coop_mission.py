"""A cooperative mission stored in a Scenario: schema, round trips, field-naming errors."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from uavtraj.coop.mission import default_mission, mission_from_scenario, mission_to_scenario
from uavtraj.coop.simulation import check_initial_separation
from uavtraj.errors import ScenarioError
from uavtraj.scenario import Scenario, load_scenario, save_scenario


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_default_mission_has_the_issue_s_shape(profile):
    sc = default_mission(profile)
    spec = mission_from_scenario(sc)
    roles = [v.role for v in sc.vehicles]
    assert roles.count("recognition") == 2 and roles.count("attack") == 2
    popups = [th for th in sc.threats if th.active_from > 0]
    if profile == "full":
        assert len(spec.targets) == 6 and len(sc.threats) == 8 and len(popups) == 2
    assert len(popups) >= 1 and 0 < sum(t.present for t in spec.targets) < len(spec.targets)
    check_initial_separation(spec)
    # targets clear of every threat's range, so each can be served from outside the zones
    for t in spec.targets:
        for th in sc.threats:
            assert np.hypot(t.position[0] - th.position[0], t.position[1] - th.position[1]) > th.range


def test_default_mission_is_seeded():
    assert default_mission("full", seed=3) == default_mission("full", seed=3)
    assert default_mission("full", seed=3) != default_mission("full", seed=4)


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_round_trip_through_files(tmp_path, suffix):
    spec = mission_from_scenario(default_mission("quick"))
    spec = spec.with_events(losses=[("UAV2", 300.0)], comm_skips=[("*", 10.0, 20.0)])
    path = save_scenario(mission_to_scenario(spec), tmp_path / f"m{suffix}")
    back = mission_from_scenario(load_scenario(path))
    assert back == spec
    assert back.losses == (("UAV2", 300.0),) and back.comm_skips == (("*", 10.0, 20.0),)


def _with(meta_edit, vehicles_edit=None) -> Scenario:
    d = copy.deepcopy(default_mission("quick").to_dict())
    meta_edit(d["meta"]["coop"])
    if vehicles_edit:
        vehicles_edit(d["vehicles"])
    return Scenario.from_dict(d)


@pytest.mark.parametrize("edit, field", [
    (lambda m: m.pop("targets"), "meta.coop.targets"),
    (lambda m: m["targets"][1].update(position=[500.0, 1.0]), "meta.coop.targets[1].position"),
    (lambda m: m["targets"][0].update(present="yes"), "meta.coop.targets[0].present"),
    (lambda m: m["targets"][0].update(colour="red"), "meta.coop.targets[0]"),
    (lambda m: m.update(thresholds={"p_tar": 0.2}), "meta.coop.thresholds.p_tar"),
    (lambda m: m.update(classes={"attack": {"expertise": [0.6, 0.95, 0.9, 0.5]}}), "classes"),
    (lambda m: m.update(classes={"attack": {"munitions": 1.5}}), "meta.coop.classes.attack.munitions"),
    (lambda m: m.update(trajectory={"dt": -1.0}), "meta.coop.trajectory.dt"),
    (lambda m: m.update(trajectory={"horizon": 2.5}), "meta.coop.trajectory.horizon"),
    (lambda m: m.update(trajectory={"warp": 9}), "meta.coop.trajectory"),
    (lambda m: m.update(sensors={"search": {"p_detect": 0.005}}), "meta.coop.sensors.search.p_detect"),
    # a value that is no number: named once, not under its table twice
    (lambda m: m.update(sensors={"search": {"p_detect": "high"}}), "meta.coop.sensors.search.p_detect"),
    (lambda m: m.update(thresholds={"p_tar": "x"}), "meta.coop.thresholds.p_tar"),
    (lambda m: m.update(trajectory={"min_speed": "fast"}), "meta.coop.trajectory.min_speed"),
    (lambda m: m.update(losses=[{"uav": "UAV9", "time": 3.0}]), "meta.coop.losses[0]"),
    (lambda m: m.update(comm_skips=[{"uav": "*", "from": 30.0, "to": 20.0}]), "meta.coop.comm_skips[0].to"),
    (lambda m: m.update(unknown_threats=[17]), "meta.coop.unknown_threats"),
    (lambda m: m.update(seed=-1), "meta.coop.seed"),
    (lambda m: m.update(format="other/2"), "meta.coop.format"),
    (lambda m: m.update(path={"k": 2.0}), "meta.coop.path.k"),
])
def test_bad_mission_names_the_field(edit, field):
    with pytest.raises(ScenarioError) as e:
        mission_from_scenario(_with(edit))
    assert e.value.field == field, str(e.value)


def test_bad_vehicles_and_missing_mission():
    with pytest.raises(ScenarioError) as e:
        mission_from_scenario(_with(lambda m: None, lambda vs: vs[2].update(role="bomber")))
    assert e.value.field == "vehicles[2].role"
    with pytest.raises(ScenarioError) as e:
        mission_from_scenario(_with(lambda m: None, lambda vs: vs[1].update(name="UAV1")))
    assert e.value.field == "vehicles[1].name"
    with pytest.raises(ScenarioError) as e:
        mission_from_scenario(Scenario())
    assert e.value.field == "meta.coop"


def test_uavs_starting_in_each_other_s_loiter_squares_are_refused():
    sc = _with(lambda m: None, lambda vs: vs[1].update(start=[vs[0]["start"][0] + 5.0, vs[0]["start"][1], 2.0]))
    with pytest.raises(ScenarioError) as e:
        check_initial_separation(mission_from_scenario(sc))
    assert e.value.field == "vehicles[1].start"
