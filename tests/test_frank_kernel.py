"""The compiled Frank close-fit kernel (seakeep.hydro.frank_kernel) against the numpy/scipy
reference path it replaces (docs/theory.md §4.1): the scaled exponential integral
``exp(s) E1(s)`` element by element, and the sectional coefficients, energy check and Haskind
potentials of whole sections."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.special import expi

from seakeep.hydro.frank import frank_coefficients
from seakeep.hydro.frank_kernel import scaled_e1_array
from seakeep.hydro.section_geometry import lewis_contour
from seakeep.hydro.sectional import _scaled_e1

ROOT = Path(__file__).resolve().parents[1]
G = 9.81


def compiled_e1(s):
    s = np.ascontiguousarray(s, dtype=complex).ravel()
    out = np.empty_like(s)
    scaled_e1_array(s, out)
    return out


def left_half_plane():
    """|s| from 1e-8 to 1e3 (log-spaced), arguments from pi/2 to pi and -pi/2 to -pi, and the
    negative real axis with +0 and -0 imaginary parts (both sides of the cut of E1)."""
    r = np.geomspace(1e-8, 1e3, 221)
    th = np.linspace(0.5 * np.pi, np.pi, 91)[:-1]
    s = (r[:, None] * np.exp(1j * th[None, :])).ravel()
    axis = np.concatenate([-r + 0j, -r - 0j])
    axis.imag = np.concatenate([np.zeros_like(r), -np.zeros_like(r)])
    return np.concatenate([s, np.conj(s), axis, 1j * r, -1j * r])


def test_scaled_e1_agrees_with_scipy_over_the_left_half_plane():
    """The compiled exp(s) E1(s) (series / continued fraction / asymptotic series) against the
    reference ``_scaled_e1`` (scipy's exp1 for |s| <= 100, asymptotic series beyond) on 40,000
    points of the closed left half plane: <= 1e-13 relative. (Both are ~1e-15 against 40-digit
    values; scipy's own worst, 1.6e-14, is near |s| = 5 on the imaginary axis, where its
    power series cancels.)"""
    s = left_half_plane()
    ref = _scaled_e1(s)
    got = compiled_e1(s)
    rel = np.abs(got - ref) / np.abs(ref)
    assert np.all(np.isfinite(got))
    assert rel.max() <= 1e-13, s[np.argmax(rel)]
    # the region the Frank set-up uses (|s| < 20) is far better than the bound
    assert rel[np.abs(s) < 20].max() < 3e-14


def test_scaled_e1_branch_cut_follows_the_sign_of_zero():
    """On the negative real axis exp(s) E1(s) = exp(-x) (-Ei(x) -+ i pi) for s = -x +- 0i
    (principal branch, the side picked by the sign of the zero imaginary part, as for scipy).
    Ei from scipy's real ``expi`` (an independent implementation)."""
    x = np.geomspace(1e-6, 300.0, 200)
    up = np.empty(x.size, complex)
    up.real, up.imag = -x, 0.0
    down = np.empty(x.size, complex)
    down.real, down.imag = -x, -0.0
    for s, side in ((up, -1.0), (down, 1.0)):
        got = compiled_e1(s)
        exact = np.exp(-x) * (-expi(x) + side * 1j * np.pi)
        assert np.max(np.abs(got - exact) / np.abs(exact)) < 1e-14
        # the side is visible wherever pi exp(-x) is resolved against |Ei(x)| exp(-x) ~ 1/x
        # (beyond |s| = 50 the asymptotic series drops it, as the reference does beyond 100)
        assert np.all(np.sign(got.imag[x < 30]) == side)
    # and continuity onto the axis from either side
    eps = 1e-14
    near = compiled_e1(-x[:50] + 1j * eps * x[:50])
    assert np.max(np.abs(near - compiled_e1(up[:50])) / np.abs(near)) < 1e-12


_POTENTIALS = ("phi2", "phi3", "phi4", "C2", "C3", "C4")


def _quantities(ds, sols):
    """Every compared quantity, per station, as (nx, ...) arrays; coefficients over omega."""
    q = {v: ds[v].values for v in ds.data_vars if v != "status"}
    for key in _POTENTIALS:
        q[key] = [None if s is None else s[key] for s in sols]
    return q


def _relative(a, b):
    """Largest |a - b| relative to the largest |b| over omega (per station, per panel set)."""
    if isinstance(b, list):
        return max(_relative(x, y) for x, y in zip(a, b, strict=True) if y is not None)
    scale = np.abs(b).max(axis=-1, keepdims=True) if b.ndim == 2 else np.abs(b)
    return float(np.max(np.abs(a - b) / np.maximum(scale, 1e-300)))


def _compare(x, contours, omega, **kw):
    """frank_coefficients (with the Haskind potentials) on both paths: per quantity the
    difference relative to its largest magnitude over omega, and the reference path's own
    round-off, estimated as its change when g (so every K = omega^2/g) moves by 1e-13 of
    itself: enough to change the rounding of every intermediate result (a change of a few ulp
    leaves most of them, and so the error, as they were), while the true solution moves by
    ~1e-13, below the 1e-12 floor of the comparison."""
    runs = {k: frank_coefficients(x, contours, omega, potentials=True, kernel=k, **kw)
            for k in ("numba", "numpy")}
    nudged = frank_coefficients(x, contours, omega, g=G * (1.0 + 1e-13), potentials=True,
                                kernel="numpy", **kw)
    fast, ref, nud = (_quantities(*r) for r in (runs["numba"], runs["numpy"], nudged))
    diff = {k: _relative(fast[k], ref[k]) for k in ref}
    noise = {k: _relative(nud[k], ref[k]) for k in ref}
    return diff, noise, runs["numba"][0], runs["numpy"][0]


def _within_round_off(diff, noise, factor=5.0, floor=1e-12):
    """The quantities whose difference exceeds both ``floor`` and ``factor`` times the
    reference path's own round-off."""
    return {k: (diff[k], noise[k]) for k in diff if diff[k] > max(floor, factor * noise[k])}


@pytest.fixture(scope="module")
def container_sections():
    """Two stations of the container hull of cases/container-a1.toml as the frank provider
    gives them: midship (station 20) and the flared bow (station 35)."""
    from seakeep.case import load_case
    from seakeep.hydro.providers import _frank_ready

    hull = load_case(ROOT / "cases" / "container-a1.toml").hull
    beam, t, area = hull.section_at_draught(8.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c = _frank_ready(hull, 8.5, hull.x, beam, t, area)
    return [c[20], c[35]]


def _sections(container_sections):
    box = (np.array([0.0, 5.0, 5.0]), np.array([-4.0, -4.0, 0.0]))
    y, z = lewis_contour([16.0], [6.0], [0.85 * 16.0 * 6.0], n=33)
    return {"box": [box], "lewis": [(y[0], z[0])], "container": container_sections}


@pytest.mark.parametrize("name", ["box", "lewis", "container"])
def test_frank_compiled_matches_the_reference(name, container_sections):
    """A box (B 10 m, T 4 m), a Lewis form (B 16 m, T 6 m, sigma 0.85) and two container
    stations, 0.6-3 rad/s, with the lid and with plain Frank: a, b and a_inf of the compiled
    path within 1e-12 of the numpy path (relative to each quantity's largest magnitude over
    omega), the same energy-check verdict and irregular frequencies. With the lid, the
    Haskind panel potentials and the far-field amplitudes C (of the energy check) within 1e-12
    (measured:
    <= 1.2e-12 for C), or where the reference itself is
    not that exact, within 5 times its own round-off (its change when g moves by 1e-13):
    for the small box the antisymmetric (roll) system amplifies the O(1e-16/K^2) round-off of
    the numpy path's mean potentials to ~1e-10 at 0.6 rad/s (the compiled path avoids that
    cancellation, see the low-frequency test)."""
    contours = _sections(container_sections)[name]
    omega = np.linspace(0.6, 3.0, 25)
    x = np.arange(len(contours), dtype=float)
    for irregular in ("lid", "none"):
        diff, noise, fast, ref = _compare(x, contours, omega, irregular=irregular)
        coeff = {k: v for k, v in diff.items() if k not in _POTENTIALS}
        assert max(coeff.values()) <= 1e-12, (irregular, coeff)
        if irregular == "lid":
            # (plain Frank has near-singular systems close to its irregular frequencies,
            # where any two round-off patterns give different source strengths)
            assert not _within_round_off(diff, noise), (irregular, diff, noise)
        assert fast.attrs["energy_check"].split("(")[0] == ref.attrs["energy_check"].split("(")[0]
        assert fast.attrs["irregular_frequencies"] == ref.attrs["irregular_frequencies"]


def test_frank_low_frequencies_differ_only_by_the_reference_round_off(container_sections):
    """Down to the provider's lowest frequency (pi/200 rad/s, K = 2.5e-5 1/m) the numpy path
    loses accuracy: its mean potentials are differences of O(1/K) node values (G1 = (i/K) F1 +
    u ln u - u) that cancel to O(1), ~1e-16/K^2 relative (1e-6 at K = 2.5e-5 against 50-digit
    arithmetic); the compiled path differences the O(s^2) remainders instead
    (frank_kernel._node_entry) and stays at ~1e-14. So below ~0.6 rad/s the two differ by
    more than 1e-12, and every difference is within 5 times the reference's own round-off."""
    omega = np.pi / 200.0 * np.array([1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0])
    diff, noise, _, _ = _compare([0.0, 1.0], container_sections, omega)
    assert not _within_round_off(diff, noise), (diff, noise)
    assert max(diff.values()) < 1e-4
