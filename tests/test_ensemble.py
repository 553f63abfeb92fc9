"""Ensembles of irregular-sea realisations (issue 12): independent recorded seeds from
SeedSequence(entropy=case key, spawn_key=(condition key, realisation)) (the direct-assessment
scheme), results along a realisation dimension, each realisation identical to a plain run with
its recorded seed."""

import numpy as np
import pytest
from conftest import CASES

from seakeep.case import apply_overrides, load_case, read_case_data
from seakeep.ensemble import realisation_tasks, run_ensemble
from seakeep.schema import CaseError
from seakeep.simulation import simulate
from seakeep.waves.seeding import case_key, integer_seed

T08 = CASES / "safedor" / "T08.toml"


def _data(overrides=()):
    return apply_overrides(read_case_data(T08), [("run.duration", 10.0), *overrides])


def test_seeds_are_recorded_distinct_and_reproducible(tmp_path):
    a = realisation_tasks(_data(), T08, 5, tmp_path)
    b = realisation_tasks(_data(), T08, 5, tmp_path)
    seeds = [t["labels"]["seed"] for t in a]
    assert seeds == [t["labels"]["seed"] for t in b] and len(set(seeds)) == 5
    # the direct-assessment keying: entropy = case key, spawn key = (condition key, index)
    case = load_case(T08, [("run.duration", 10.0)])
    for i, t in enumerate(a):
        ss = np.random.SeedSequence(entropy=case_key(case),
                                    spawn_key=(t["labels"]["spawn_key"][0], i))
        assert integer_seed(ss) == t["labels"]["seed"]
        assert t["overrides"] == [("waves.seed", t["labels"]["seed"])]
    # another condition (heading) gives other seas
    c = realisation_tasks(_data([("condition.heading", 170.0)]), T08, 1, tmp_path)
    assert c[0]["labels"]["seed"] != seeds[0]


@pytest.mark.slow
def test_ensemble_realisation_equals_plain_run_with_its_seed():
    ds = run_ensemble(_data(), T08, 2, workers=0)
    assert ds.sizes["realisation"] == 2 and list(ds.status.values) == ["completed"] * 2
    assert ds["realisation"].attrs["long_name"] and "seed_entropy" in ds.attrs
    m = ds["motion"].values
    assert not np.allclose(m[0], m[1])  # different seas
    seed = int(ds["seed"].values[1])
    out = simulate(load_case(T08, [("run.duration", 10.0), ("waves.seed", seed)]))
    np.testing.assert_array_equal(m[1], out.motion)


def test_regular_sea_is_refused_with_the_field():
    with pytest.raises(CaseError, match="waves.kind"):
        realisation_tasks(apply_overrides(read_case_data(CASES / "safedor" / "T04.toml"), []),
                          CASES / "safedor" / "T04.toml", 2, CASES)


@pytest.mark.slow
def test_cli_realisations(tmp_path):
    import json

    import xarray as xr
    from typer.testing import CliRunner

    from seakeep.cli import app

    out = tmp_path / "ens.nc"
    res = CliRunner().invoke(app, ["run", str(T08), "--realisations", "2", "--workers", "0",
                                   "--duration", "5", "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.output)
    with xr.open_dataset(out) as ds:
        assert ds.sizes["realisation"] == 2
        assert [int(s) for s in ds.seed.values] == summary["seeds"]
        assert "[waves]" in ds.attrs["case_toml"] and "case_toml_note" in ds.attrs
    # summary and plot read an ensemble file: one summary per realisation, with its seed;
    # the max roll of each is its own (the summary refines the sampled peak by a parabola:
    # at least the largest sample, within 1 % of it at this step)
    res = CliRunner().invoke(app, ["summary", str(out), "--json"])
    assert res.exit_code == 0, res.output
    rows = json.loads(res.output)
    assert [r["seed"] for r in rows] == summary["seeds"]
    with xr.open_dataset(out) as ds:
        for i, r in enumerate(rows):
            roll = np.degrees(np.abs(ds["roll"].isel(realisation=i).values)).max()
            assert roll <= r["max_roll_deg"] <= 1.01 * roll
    pytest.importorskip("matplotlib")
    res = CliRunner().invoke(app, ["plot", str(out), "-o", str(tmp_path / "e.png")])
    assert res.exit_code == 0 and (tmp_path / "e.png").stat().st_size > 0, res.output
    res = CliRunner().invoke(app, ["run", str(T08), "--workers", "2"])
    assert res.exit_code != 0 and "--realisations" in res.output
