"""Two processes storing the same registry cache entry while a third reads it.

Each writer stores a result whose rows name the writer and whose array is filled with the
writer's number: a reader must only ever see nothing or one writer's whole entry (the
rows and the arrays of the same writer), never an exception or a torn file.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np

from uavtraj.reproduce import _cache

WRITER = textwrap.dedent("""
    import sys
    import numpy as np
    from uavtraj.reproduce._cache import _store
    from uavtraj.reproduce._result import Result
    w = int(sys.argv[1])
    for i in range(60):
        _store(Result("fig-5.1", "race", [{"writer": w, "i": i}], profile="quick",
                      data={"a": np.full(40_000, float(w)), "b": np.arange(50) * w}))
""")


def test_two_writers_and_a_reader_on_one_key(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    env = dict(os.environ, UAVTRAJ_CACHE=str(tmp_path))
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, str(w)], env=env, stderr=subprocess.PIPE, text=True)
             for w in (1, 2)]
    seen = {1: 0, 2: 0}
    while any(p.poll() is None for p in procs):
        r = _cache._load_cached("fig-5.1", "quick")
        if r is None:
            continue
        w = r.rows[0]["writer"]
        assert np.all(r.data["a"] == w) and np.array_equal(r.data["b"], np.arange(50) * w)
        seen[w] += 1
    for p in procs:
        assert p.wait() == 0, p.stderr.read()
    final = _cache._load_cached("fig-5.1", "quick")
    assert final is not None and np.all(final.data["a"] == final.rows[0]["writer"])
    assert sum(seen.values()) > 0
    js, npz = _cache._cache_paths("fig-5.1", "quick")
    assert sorted(p.name for p in js.parent.iterdir()) == sorted([js.name, npz.name])  # no temporary left


def test_a_torn_or_foreign_entry_is_a_miss(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    _cache._store(_cache.Result("fig-5.1", "x", [{"v": 1}], profile="quick", data={"a": np.arange(3.0)}))
    js, npz = _cache._cache_paths("fig-5.1", "quick")
    good = npz.read_bytes()
    npz.write_bytes(good[: len(good) // 2])                     # torn .npz (BadZipFile)
    assert _cache._load_cached("fig-5.1", "quick") is None
    npz.write_bytes(good)
    assert _cache._load_cached("fig-5.1", "quick").rows == [{"v": 1}]
    js.write_text(js.read_text()[:-20])                          # torn .json
    assert _cache._load_cached("fig-5.1", "quick") is None
