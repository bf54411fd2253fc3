"""Malformed scenario files: ``load_scenario`` raises ScenarioError (never another exception) or returns a valid Scenario.

Four kinds of damage, each on real scenarios the project writes (a random comparison
scenario, the quick chapter-7 mission with its ``meta.coop``, the moving/shrinking threats
of 5.7, a table-5.2 mission with targets and ``meta.order``, and a geodetic scenario with
an ``[origin]`` and points by latitude/longitude), as TOML and as JSON:
random bytes, a valid file cut short, one field replaced by a value of the wrong kind,
and an extra key.  A wrong kind outside ``meta.coop`` (which the mission reader checks)
must be an error, and so must an unknown key.  The CLI turns every such error into
exit status 2 and one line on stderr.
"""

from __future__ import annotations

import json
import math
from dataclasses import fields
from functools import lru_cache
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uavtraj.cli import main
from uavtraj.errors import ScenarioError
from uavtraj.scenario import META_KEYS, Area, Scenario, Threat, Vehicle, load_scenario, random_scenario

FUZZ = settings(derandomize=True, max_examples=80, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
SUFFIXES = (".toml", ".json")
#: Values of the wrong kind (or out of range) put in place of a field.
WRONG = ("27", "", True, False, [1.0], [], {"a": 1.0}, math.nan, math.inf, -math.inf, 1e300, -1e300, 10**30, None)


#: A scenario with an origin and points given by latitude/longitude (and one in km).
GEODETIC = {"format": "uavtraj-scenario/1", "origin": {"lat": -33.9, "lon": 151.2, "alt": 50.0},
            "area": {"xmin": -100.0, "xmax": 100.0, "ymin": -100.0, "ymax": 100.0, "zmin": 0.0, "zmax": 20.0},
            "threats": [{"lat": -33.7, "lon": 151.4, "alt": 550.0, "range": 7.0, "kind": "short"},
                        {"position": [10.0, -20.0, 0.0], "range": 5.0, "kind": "short"}],
            "vehicles": [{"start": {"lat": -34.2, "lon": 150.9, "alt": 2050.0}, "goal": [50.0, 50.0, 2.0],
                          "targets": [{"lat": -33.9, "lon": 151.3}, [0.0, 10.0, 1.0]]}]}
N_BASES = 5


@lru_cache(maxsize=1)
def bases() -> tuple[dict, ...]:
    from uavtraj.coop.mission import default_mission
    from uavtraj.probabilistic.scenarios import dynamic_5_7_scenario, table_5_2_scenario

    scs = (random_scenario("comparison", 3), default_mission("quick"), dynamic_5_7_scenario(), table_5_2_scenario(2))
    return tuple(sc.to_dict() for sc in scs) + (GEODETIC,)


def _dump(d, suffix: str) -> str:
    return tomli_w.dumps(d) if suffix == ".toml" else json.dumps(d, indent=1)


def _write(tmp: Path, name: str, data: bytes | str) -> Path:
    p = tmp / name
    if isinstance(data, bytes):
        p.write_bytes(data)
    else:
        p.write_text(data, encoding="utf-8")
    return p


def _load(path: Path) -> Scenario | ScenarioError:
    """Load; any exception but ScenarioError fails the test.  A success must be a valid, round-tripping Scenario."""
    try:
        sc = load_scenario(path)
    except ScenarioError as e:
        assert str(e) and "\n" not in str(e), repr(str(e))
        return e
    assert isinstance(sc, Scenario)
    sc.validate()
    assert Scenario.from_dict(sc.to_dict()) == sc
    return sc


def _paths(node, prefix=()):
    """Every place in a nested dict/list: key paths to tables, lists and leaves."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


def _get(d, path):
    for k in path:
        d = d[k]
    return d


def _kind(v) -> str:
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, (int, float)):
        return "number" if math.isfinite(v) and abs(v) <= 1e6 else "bad number"
    return {str: "string", list: "list", dict: "table", type(None): "null"}[type(v)]


def _checked_by_the_loader(path) -> bool:
    """Outside ``meta.coop`` and the free entries of ``meta.order``, the loader checks every value itself."""
    return not (path[:1] == ("meta",) and len(path) > 2)


def _copy(d):
    return json.loads(json.dumps(d))


@FUZZ
@given(data=st.binary(max_size=300), suffix=st.sampled_from(SUFFIXES))
def test_random_bytes(tmp_path_factory, data, suffix):
    _load(_write(tmp_path_factory.mktemp("bytes"), "s" + suffix, data))


@FUZZ
@given(base=st.integers(0, N_BASES - 1), suffix=st.sampled_from(SUFFIXES), cut=st.floats(0.0, 1.0))
def test_truncated_files(tmp_path_factory, base, suffix, cut):
    text = _dump(bases()[base], suffix)
    k = int(cut * len(text))
    out = _load(_write(tmp_path_factory.mktemp("cut"), "s" + suffix, text[:k]))
    if k == 0:
        assert isinstance(out, ScenarioError) and ("empty" in str(out) or "syntax" in str(out)), out


@FUZZ
@given(base=st.integers(0, N_BASES - 1), suffix=st.sampled_from(SUFFIXES), pick=st.integers(0, 10**6),
       wrong=st.sampled_from(WRONG))
def test_a_field_of_the_wrong_kind(tmp_path_factory, base, suffix, pick, wrong):
    d = _copy(bases()[base])
    paths = list(_paths(d))
    path = paths[pick % len(paths)]
    old = _get(d, path)
    if wrong is None and suffix == ".toml":
        wrong = "null"  # TOML has no null
    _get(d, path[:-1])[path[-1]] = wrong
    out = _load(_write(tmp_path_factory.mktemp("kind"), "s" + suffix, _dump(d, suffix)))
    seed_digits = path == ("seed",) and wrong == 10**30  # a seed is any non-negative integer
    if _checked_by_the_loader(path) and not seed_digits and (_kind(wrong) != _kind(old) or _kind(wrong) == "bad number"):
        assert isinstance(out, ScenarioError), (path, old, wrong)
        assert out.field is not None


def _allowed_keys(path) -> set[str] | None:
    """The keys a table at ``path`` may hold (None: not checked by the loader)."""
    if path == ():
        return {"format", "name", "seed", "origin", "area", "threats", "vehicles", "meta"}
    if path == ("area",):
        return {f.name for f in fields(Area)}
    if len(path) == 2 and path[0] == "threats":  # lat/lon/alt in place of position, not the remembered form
        return {f.name for f in fields(Threat)} - {"geo"} | {"lat", "lon", "alt"}
    if len(path) == 2 and path[0] == "vehicles":
        return {f.name for f in fields(Vehicle)} - {"start_geo", "goal_geo", "targets_geo"}
    if path == ("meta",):
        return set(META_KEYS)
    if path == ("origin",) or (len(path) == 3 and path[0] == "vehicles" and path[2] in ("start", "goal")) or \
            (len(path) == 4 and path[0] == "vehicles" and path[2] == "targets"):
        return {"lat", "lon", "alt"}  # a geodetic point
    return None


@FUZZ
@given(base=st.integers(0, N_BASES - 1), suffix=st.sampled_from(SUFFIXES), pick=st.integers(0, 10**6),
       key=st.text(min_size=1, max_size=8), value=st.sampled_from((1.0, "x", [1.0], {"a": 1.0})))
def test_an_extra_key(tmp_path_factory, base, suffix, pick, key, value):
    d = _copy(bases()[base])
    tables = [()] + [p for p in _paths(d) if isinstance(_get(d, p), dict)]
    where = tables[pick % len(tables)]
    table = _get(d, where)
    table[key] = value
    out = _load(_write(tmp_path_factory.mktemp("key"), "s" + suffix, _dump(d, suffix)))
    allowed = _allowed_keys(where)
    if allowed is not None and key not in allowed:
        assert isinstance(out, ScenarioError) and "unknown key" in str(out), (where, key)


def test_every_base_loads_as_toml_and_json(tmp_path):
    for i, d in enumerate(bases()):
        for suffix in SUFFIXES:
            sc = _load(_write(tmp_path, f"b{i}{suffix}", _dump(d, suffix)))
            assert isinstance(sc, Scenario) and sc.to_dict() == d


# -- the CLI: exit status 2 and one line on stderr -------------------------------------------------------
def _malformed(tmp: Path) -> dict[str, Path]:
    d = bases()[0]
    toml = _dump(d, ".toml")
    files = {
        "binary": _write(tmp, "binary.toml", bytes(range(256))),
        "latin-1": _write(tmp, "latin1.toml", toml.replace('name = "comparison-3"', 'name = "caf\u00e9"')
                          .encode("latin-1")),
        "utf-16": _write(tmp, "utf16.json", _dump(d, ".json").encode("utf-16")),
        "empty": _write(tmp, "empty.toml", ""),
        "empty-json": _write(tmp, "empty.json", "{}"),
        "truncated": _write(tmp, "cut.json", _dump(d, ".json")[:200]),
        "string-range": _write(tmp, "str.toml", toml.replace("range = 27.0", 'range = "27"', 1)
                               .replace("range = 7.0", 'range = "7"', 1)),
        "bool-range": _write(tmp, "bool.toml", toml.replace("range = 27.0", "range = true", 1)
                             .replace("range = 7.0", "range = true", 1)),
        "unknown-meta": _write(tmp, "meta.toml", toml.replace("[meta]", '[meta]\ncolour = "red"')),
        "top-level list": _write(tmp, "list.json", "[1, 2]"),
        "huge area": _write(tmp, "area.toml", "[area]\nxmax = 1e300\n"),
        "duplicate key": _write(tmp, "dup.json", '{"area": {"xmax": 10, "xmax": 20}}'),
    }
    (tmp / "dir.toml").mkdir()
    files["directory"] = tmp / "dir.toml"
    return files


def test_cli_validate_bad_files(tmp_path, capsys):
    for label, path in _malformed(tmp_path).items():
        capsys.readouterr()
        rc = main(["scenario", "validate", str(path)])
        out, err = capsys.readouterr()
        assert rc == 2, (label, rc, out, err)
        assert len(err.splitlines()) == 1 and err.endswith("\n"), (label, err)
        assert "Traceback" not in err, label


def test_specific_messages(tmp_path):
    files = _malformed(tmp_path)
    expect = {"binary": "not UTF-8", "latin-1": "not UTF-8", "utf-16": "not UTF-8", "empty": "empty scenario",
              "string-range": "threats[0].range: must be a number", "bool-range": "boolean",
              "unknown-meta": "unknown key 'colour'", "huge area": "area.xmax", "directory": "cannot read",
              "duplicate key": "duplicate key 'xmax'"}
    for label, needle in expect.items():
        with pytest.raises(ScenarioError) as e:
            load_scenario(files[label])
        assert needle in str(e.value), (label, str(e.value))
        if label in ("binary", "latin-1", "utf-16", "empty", "directory", "duplicate key"):
            assert e.value.field == str(files[label])  # the file is named


@FUZZ
@given(base=st.integers(0, N_BASES - 1), pick=st.integers(0, 10**6), wrong=st.sampled_from(WRONG[:-1]))
def test_cli_on_wrong_kinds(tmp_path_factory, capsys, base, pick, wrong):
    d = _copy(bases()[base])
    paths = list(_paths(d))
    path = paths[pick % len(paths)]
    _get(d, path[:-1])[path[-1]] = wrong
    p = _write(tmp_path_factory.mktemp("cli"), "s.json", _dump(d, ".json"))
    capsys.readouterr()
    rc = main(["scenario", "validate", str(p)])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    if rc == 2:
        assert len(err.splitlines()) == 1, err
    else:
        assert rc == 0 and "valid" in out and not err, (rc, out, err)
