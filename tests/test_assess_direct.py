"""Direct assessment (issue 13): exact Poisson interval, seeds, reproducibility across
executors. References: chi-square table values (Garwood 1936 interval); independence by the
sample correlation of two wave records."""

import math

import numpy as np
import pytest
from conftest import CASES

from seakeep.assess.direct import (
    SeaCondition,
    count_upcrossings,
    direct_assessment,
    poisson_interval,
    realisations_needed,
)
from seakeep.case import load_case

COND = SeaCondition(speed=2.572, heading=math.pi, hs=5.0, tz=10.0)


def test_poisson_interval_against_chi2_table():
    """95 % exact interval per unit exposure: 0 events -> [0, 3.689]; 5 -> [1.623, 11.668];
    10 in 2 h -> [2.398, 9.195] / h (chi2 quantiles: chi2(.975; 2) = 7.378, chi2(.025; 10) =
    3.247, chi2(.975; 12) = 23.337, chi2(.025; 20) = 9.591, chi2(.975; 22) = 36.781)."""
    assert poisson_interval(0, 1.0) == pytest.approx((0.0, 3.689), abs=1e-3)
    assert poisson_interval(5, 1.0) == pytest.approx((1.6235, 11.668), abs=1e-3)
    assert poisson_interval(10, 2.0) == pytest.approx((9.591 / 4, 36.781 / 4), abs=1e-3)


def test_realisations_needed_reaches_the_width():
    out = realisations_needed(rate=2.0, duration_h=0.5, relative_width=1.0)
    n = out["events_needed"]
    lo, hi = poisson_interval(n, n / 2.0)
    assert (hi - lo) / 2.0 <= 1.0
    lo1, hi1 = poisson_interval(n - 1, (n - 1) / 2.0)
    assert (hi1 - lo1) / 2.0 > 1.0
    assert out["realisations"] == math.ceil(out["exposure_h"] / 0.5)


def test_upcrossings_count_both_sides():
    t = np.linspace(0, 10, 10001)
    assert count_upcrossings(np.sin(2 * np.pi * t), 0.5) == 20


@pytest.fixture(scope="module")
def s175():
    return load_case(CASES / "s175.toml")


@pytest.mark.slow  # a process pool: a few seconds
def test_seeds_independent_and_reproducible_serial_and_pool(s175):
    """Realisation i gives the same sea serially and in a process pool; two realisations'
    3-hour elevation records are uncorrelated (|r| < 0.1, about 3 standard errors for ~1000
    independent wave periods)."""
    kw = dict(n_components=100, waves_only=True)
    with pytest.warns(UserWarning, match="repeats every"):  # 3 h > 2 pi / d_omega
        serial = direct_assessment(s175, COND, 2, 3 * 3600.0, record_elevation=True, **kw)
    pool = direct_assessment(s175, COND, 2, 60.0, executor="processes", **kw)
    for run in (pool,):
        for a, b in zip(serial["records"], run["records"], strict=True):
            assert (a["spawn_key"], a["wave_phase_first"]) == (b["spawn_key"], b["wave_phase_first"])
    e0, e1 = (r["elevation"] for r in serial["records"])
    assert abs(np.corrcoef(e0, e1)[0, 1]) < 0.1
    assert serial["records"][0]["wave_phase_first"] != serial["records"][1]["wave_phase_first"]
    assert serial["notes"]


@pytest.mark.slow
def test_seeds_reproducible_on_dask(s175):
    """The same seas on a Dask LocalCluster (worker processes) as serially."""
    pytest.importorskip("distributed")
    kw = dict(n_components=100, waves_only=True)
    serial = direct_assessment(s175, COND, 2, 60.0, **kw)
    dask = direct_assessment(s175, COND, 2, 60.0, executor="dask", workers=1, **kw)
    for a, b in zip(serial["records"], dask["records"], strict=True):
        assert (a["spawn_key"], a["wave_phase_first"]) == (b["spawn_key"], b["wave_phase_first"])


@pytest.mark.slow  # subprocesses / a process pool: a few seconds
def test_short_direct_run_same_serial_and_pool(s175):
    """Two 40 s realisations (fk, linear damping): identical results in and out of process."""
    a = direct_assessment(s175, COND, 2, 40.0, n_components=30, discard=10.0)
    b = direct_assessment(s175, COND, 2, 40.0, n_components=30, discard=10.0,
                          executor="processes")
    assert [r["max_roll_deg"] for r in a["records"]] == [r["max_roll_deg"] for r in b["records"]]
    assert a["exposure_h"] == pytest.approx(2 * 30.0 / 3600)
    assert a["ci_high_per_h"] == pytest.approx(3.689 / a["exposure_h"], rel=1e-3)


def test_failure_angle_is_the_least_of_the_three_of_circular_3_2_1_1(s175):
    """MSC.1/Circ.1627 3.2.1.1: the failure roll angle is 40 deg, the angle of vanishing
    stability in calm water or the angle of submergence of unprotected openings, whichever is
    less; 3.2.1.2: lateral acceleration 9.81 m/s^2 (both paragraphs read in the Circular)."""
    from seakeep.assess.criteria import Criteria, paragraph
    from seakeep.assess.direct import failure_angle
    from seakeep.assess.ship import case_with

    crit = Criteria()
    assert math.degrees(crit.direct_roll_limit) == pytest.approx(40.0, abs=1e-12)
    assert crit.lateral_acceleration_limit == 9.81
    assert paragraph("direct.roll_limit") == "MSC.1/Circ.1627 3.2.1.1"
    assert paragraph("direct.acceleration") == "MSC.1/Circ.1627 3.2.1.2"
    free = failure_angle(s175, crit)
    assert free["vanishing_stability"] > free["limit"]          # S-175 at GM 1 m: AVS > 40 deg
    assert math.degrees(free["limit"]) == pytest.approx(40.0, abs=1e-12)
    flooded = failure_angle(case_with(s175, [("assessment.flooding_angle", 30.0)]), crit)
    assert math.degrees(flooded["limit"]) == pytest.approx(30.0, abs=1e-12)
    low_cap = failure_angle(s175, crit.with_overrides({"direct_roll_limit": 1.0}))
    assert math.degrees(low_cap["limit"]) == pytest.approx(1.0, abs=1e-12)
