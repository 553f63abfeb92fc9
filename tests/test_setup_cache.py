"""Set-up caches (issue 12): the sectional kernels and the solved loading are computed once
for cases that share a hull, in memory and on disk (the per-user cache folder, moved by
SEAKEEP_CACHE, off with SEAKEEP_CACHE=off, bounded by SEAKEEP_CACHE_SIZE); a cached result is
identical to a fresh computation (they are deterministic functions of the keyed content)."""

import numpy as np
import pytest
from conftest import CASES

from seakeep import context
from seakeep.case import load_case
from seakeep.hydro import radiation


def test_condition_cached_on_disk_equals_fresh(tmp_path, monkeypatch):
    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    case = load_case(CASES / "safedor" / "T04.toml")
    fresh = context._solve_condition(case)
    context._CONDITIONS.clear()
    first = context.condition_of(case)  # computed, written to disk
    context._CONDITIONS.clear()
    hits = context._CONDITIONS.hits
    again = context.condition_of(case)  # read back from disk
    assert context._CONDITIONS.hits == hits + 1
    assert list((tmp_path / "condition").glob("*.pkl"))
    for c in (first, again):
        np.testing.assert_array_equal(c.mesh.vertices, fresh.mesh.vertices)
        assert c.equilibrium == fresh.equilibrium and c.mass == fresh.mass
    # another loading of the same hull is another entry
    other = load_case(CASES / "safedor" / "T04.toml", [("loading.gm", 2.0)])
    assert context.condition_of(other).vcg != again.vcg


def test_condition_cache_keyed_by_layout(tmp_path, monkeypatch):
    """A disk entry written by a version whose Condition or HullMesh had other attributes (a
    mesh pickled without the compiled kernel's vertex groups) is not read: the attribute names
    are part of the key, so the loading is solved again and the mesh has every attribute."""
    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    case = load_case(CASES / "safedor" / "T04.toml")
    context._CONDITIONS.clear()
    monkeypatch.setattr(context, "_CONDITION_LAYOUT", [["mass"], ["vertices", "triangles"]])
    context.condition_of(case)  # as an older version would have written it
    monkeypatch.undo()
    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    context._CONDITIONS.clear()
    hits = context._CONDITIONS.hits
    cond = context.condition_of(case)
    assert context._CONDITIONS.hits == hits  # a miss: solved again
    assert len(list((tmp_path / "condition").glob("*.pkl"))) == 2
    assert cond.mesh.packed_group_start[-1] == len(cond.mesh.vertices)


def test_section_kernels_cached_equal_fresh():
    ctx = context.prepare(load_case(CASES / "safedor" / "T04.toml"), coefficients=True)
    sec = ctx.coefficients().sectional
    lags = 0.05 * np.arange(201)
    radiation.KERNEL_CACHE.clear()
    a = radiation.SectionKernels(sec, lags)
    hits = radiation.KERNEL_CACHE.hits
    b = radiation.SectionKernels(sec, lags)
    assert radiation.KERNEL_CACHE.hits == hits + 1
    fresh = radiation.retardation_kernel(sec["omega"].values,
                                         sec["b33"].transpose("x", "omega").values, 0.0, lags)
    np.testing.assert_array_equal(b.k["33"], fresh)
    np.testing.assert_array_equal(a.g["44"], b.g["44"])
    c = radiation.SectionKernels(sec, 0.05 * np.arange(101))  # another lag grid: recomputed
    assert c.k["33"].shape[1] == 101 and radiation.KERNEL_CACHE.hits == hits + 1


# ------------------------------------------------------------------ the disk cache itself


def test_cache_folder_default_moved_and_off(monkeypatch, tmp_path):
    """Per user by default (XDG base directory spec: $XDG_CACHE_HOME, else ~/.cache), moved by
    SEAKEEP_CACHE=<folder>, off for off/0/none/false/no (any case)."""
    from seakeep.cache import cache_root

    monkeypatch.delenv("SEAKEEP_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_root() == tmp_path / "xdg" / "seakeep"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_root() == tmp_path / "home" / ".cache" / "seakeep"
    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path / "mine"))
    assert cache_root() == tmp_path / "mine"
    for off in ("off", "0", "none", "False", "NO", " off "):
        monkeypatch.setenv("SEAKEEP_CACHE", off)
        assert cache_root() is None, off


def _counting_cache(name="t", maxsize=4):
    from seakeep.cache import BoundedCache, content_key

    calls = []

    def get(cache, k):
        return cache.get(content_key(k), lambda: calls.append(k) or np.full(1000, float(k)))

    return BoundedCache(name, maxsize=maxsize), get, calls


def test_cache_off_keeps_memory_only(monkeypatch, tmp_path):
    monkeypatch.setenv("SEAKEEP_CACHE", "off")
    monkeypatch.chdir(tmp_path)
    cache, get, calls = _counting_cache()
    get(cache, 1)
    get(cache, 1)
    assert calls == [1] and cache.hits == 1
    assert list(tmp_path.iterdir()) == []  # no folder named "off" either


def test_unwritable_cache_warns_once_and_computes(monkeypatch, tmp_path):
    """A cache folder that cannot be created or written (here: below a regular file, which
    even root cannot write into) never fails: one warning naming the folder, the result."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setenv("SEAKEEP_CACHE", str(blocker / "cache"))
    cache, get, calls = _counting_cache("unwritable-test")
    with pytest.warns(RuntimeWarning, match=r"cannot write there.*in memory only") as rec:
        a = get(cache, 2)
        b = get(cache, 3)
    assert len(rec) == 1 and str(blocker / "cache") in str(rec[0].message)
    assert a[0] == 2.0 and b[0] == 3.0 and calls == [2, 3]
    assert get(cache, 2) is a  # kept in memory


def test_disk_cache_is_bounded_least_recently_used_first(monkeypatch, tmp_path):
    """SEAKEEP_CACHE_SIZE bounds the folder; the entry read last survives an eviction."""
    import os
    import time

    from seakeep.cache import cache_entries, cache_limit

    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    monkeypatch.setenv("SEAKEEP_CACHE_SIZE", "20kB")  # room for two 8 kB entries
    assert cache_limit() == 20_000
    cache, get, calls = _counting_cache(maxsize=1)
    get(cache, 1)
    get(cache, 2)
    old = time.time() - 100
    for path, _, _ in cache_entries():
        os.utime(path, (old, old))
    get(cache, 1)  # from disk (memory holds one entry): now the most recent
    get(cache, 3)  # a third entry: 2, the least recently used, goes
    assert calls == [1, 2, 3]
    assert sum(e[1] for e in cache_entries()) <= 20_000 and len(cache_entries()) == 2
    get(cache, 1)
    assert calls == [1, 2, 3]
    get(cache, 2)
    assert calls == [1, 2, 3, 2]
    for text, n in (("500MB", 500_000_000), ("2GiB", 2 << 30), ("12345", 12345)):
        monkeypatch.setenv("SEAKEEP_CACHE_SIZE", text)
        assert cache_limit() == n
    monkeypatch.setenv("SEAKEEP_CACHE_SIZE", "lots")
    with pytest.warns(RuntimeWarning, match="SEAKEEP_CACHE_SIZE"):
        assert cache_limit() == 1 << 30


def test_disk_entry_names_carry_the_code_tag(monkeypatch, tmp_path):
    """An entry computed by other seakeep code is never read: the name has a digest of the
    installed source, so the entry of a different tag is a miss."""
    from seakeep import cache as cache_mod

    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    cache, get, calls = _counting_cache()
    get(cache, 5)
    (entry,) = (tmp_path / "t").glob("*.pkl")
    assert entry.stem.endswith("-" + cache_mod.code_tag())
    monkeypatch.setattr(cache_mod, "_CODE_TAG", ["another-version"])
    cache.clear()
    get(cache, 5)
    assert calls == [5, 5]


def test_cache_command_info_and_clear(monkeypatch, tmp_path):
    import json

    from typer.testing import CliRunner

    from seakeep.cli import app

    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    cache, get, _ = _counting_cache("condition")
    get(cache, 1)
    (tmp_path / "keep.txt").write_text("not a cache entry")
    res = CliRunner().invoke(app, ["cache", "--json"])
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["folder"] == str(tmp_path) and info["entries"] == 1
    assert info["kinds"]["condition"]["bytes"] > 8000
    res = CliRunner().invoke(app, ["cache", "clear"])
    assert res.exit_code == 0 and "removed 1 entries" in res.stdout, res.output
    assert not list(tmp_path.glob("*/*.pkl")) and (tmp_path / "keep.txt").exists()
    monkeypatch.setenv("SEAKEEP_CACHE", "off")
    res = CliRunner().invoke(app, ["cache", "info"])
    assert res.exit_code == 0 and "off" in res.stdout
