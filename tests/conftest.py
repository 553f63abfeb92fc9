import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"

# The set-up disk cache (seakeep.cache) is on by default in the user's home; a test session
# never writes there. Every test, and every CLI subprocess a test starts (it inherits the
# environment), shares one temporary folder: a hull's set-up is computed once per session.
_SESSION_CACHE = tempfile.mkdtemp(prefix="seakeep-test-cache-")
os.environ["SEAKEEP_CACHE"] = _SESSION_CACHE


def pytest_unconfigure(config):
    shutil.rmtree(_SESSION_CACHE, ignore_errors=True)


@pytest.fixture
def box_case():
    from seakeep.case import load_case

    return load_case(CASES / "box-ship.toml")


def make_box_hull(length=40.0, breadth=8.0, depth=4.0, n=3):
    """A box built directly from half offsets (independent of the hull readers)."""
    from seakeep.hull.model import Hull

    x = np.linspace(0, length, n)
    return Hull.from_half_offsets("box", x, [np.array([0, depth])] * n,
                                  [np.array([breadth / 2] * 2)] * n, lpp=length, depth=depth)


@pytest.fixture
def box_hull():
    return make_box_hull()
