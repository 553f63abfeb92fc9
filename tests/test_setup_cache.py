"""Set-up caches (issue 12): the sectional kernels and the solved loading are computed once
for cases that share a hull, in memory and, with SEAKEEP_CACHE, on disk; a cached result is
identical to a fresh computation (they are deterministic functions of the keyed content)."""

import numpy as np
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
