"""WAMIT numeric output files: ``.1`` (added mass, damping), ``.3`` / ``.3fk`` / ``.3sc``
(excitation), ``.hst`` (hydrostatic stiffness); the ``wamit`` coefficient provider.

Conventions converted from (WAMIT User Manual, chapter 4 "Output files"; ``docs/formats/
wamit.md``):

=================  ==========================================================================
time               ``Re(X e^{+i w t})``: the same as seakeep's, no conjugation
phase reference    the incident-wave elevation at the origin of the global frame; phases in
                   degrees (the Re/Im columns are used; the Mod/Pha columns must agree)
directions         BETA in degrees, the direction the waves travel to, from +x: seakeep's
                   heading (180 = head seas)
frequency column   the period PER in s (``frequency_column = "omega"`` for IPEROUT = 2);
                   PER < 0 is the zero-frequency limit, PER = 0 the infinite-frequency limit
units              non-dimensional with the length ULEN (``ulen``), rho and g of the case:
                   ``A = Abar rho L^k``, ``B = Bbar rho w L^k`` (k = 3, 4, 5 for
                   translation-translation, mixed, rotation-rotation), ``X = Xbar rho g L^m``
                   (m = 2 forces, 3 moments, per metre of wave amplitude), ``C = Cbar rho g
                   L^k`` (k = 2, 3, 4)
modes              I, J = 1..6: surge, sway, heave, roll, pitch, yaw about the body origin;
                   ``A[I, J]`` the force in mode I due to motion in mode J
=================  ==========================================================================

Files written by Capytaine's exporter ``capytaine.io.wamit`` (version 3.0) differ from the
manual in two places; ``convention = "capytaine"`` reads them: the ``.1`` file has the
radiating mode in the first index column and the influenced mode in the second (the transpose
of the manual's ``A[I, J]``), and ``.hst`` is normalised by ``rho g L^k`` with the added-mass
exponents k = 3, 4, 5 instead of 2, 3, 4 (no difference with its default ULEN = 1).

Coefficients missing from a file are zero (WAMIT omits those that vanish by symmetry); a last
period with fewer entries than the others is reported as a truncated file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..constants import RHO, G
from ..schema import CaseError, Option, one_of, positive
from .rigid_body import MODES, FileCoefficientProvider, RigidBodyTable

__all__ = ["read_wamit", "read_wamit_1", "read_wamit_3", "read_wamit_hst", "WamitProvider"]

_EXT = (".1", ".3", ".3fk", ".3sc", ".hst", ".2", ".out", ".frc", ".pot", ".gdf")
CONVENTIONS = ("wamit", "capytaine")


def _rot(i: int) -> int:
    return 1 if i >= 4 else 0


def _rows(path: Path, n_fields: tuple[int, ...], what: str) -> list[tuple[int, list[float]]]:
    """Numeric rows (line number, values) of a WAMIT file; every bad line is an error."""
    try:
        text = path.read_text()
    except OSError as exc:
        raise CaseError(f"cannot read the WAMIT {what} file ({exc.strerror})",
                        file=str(path)) from None
    rows = []
    for no, line in enumerate(text.splitlines(), start=1):
        parts = line.split()
        if not parts:
            continue
        try:
            vals = [float(p.replace("D", "E").replace("d", "e")) for p in parts]
        except ValueError:
            raise CaseError(f"line {no}: not a row of numbers: {line.strip()[:60]!r}",
                            file=str(path)) from None
        if len(vals) not in n_fields:
            raise CaseError(f"line {no}: {len(vals)} numbers, a {what} line has "
                            f"{' or '.join(map(str, n_fields))} (truncated file?)",
                            file=str(path))
        if not all(map(math.isfinite, vals)):
            raise CaseError(f"line {no}: non-finite value", file=str(path))
        rows.append((no, vals))
    if not rows:
        raise CaseError(f"empty WAMIT {what} file", file=str(path))
    return rows


def _mode(v: float, path: Path, no: int) -> int:
    i = int(round(v))
    if i != v or not 1 <= i <= 6:
        raise CaseError(f"line {no}: mode index {v:g} is not one of 1..6 (a single rigid body "
                        "only)", file=str(path))
    return i


def _omega_of(first: float, column: str) -> float:
    """rad/s from the first column: 0 for the zero-frequency limit (PER < 0), inf for the
    infinite-frequency one (PER = 0)."""
    if column == "omega":
        return first
    if first < 0:
        return 0.0
    if first == 0:
        return math.inf
    return 2 * math.pi / first


def _check_complete(blocks: dict, order: list, path: Path, what: str):
    """A last block (in file order) with fewer entries than the others means truncation."""
    if len(order) < 2:
        return
    sizes = {k: len(v) for k, v in blocks.items()}
    last = order[-1]
    if sizes[last] < max(sizes.values()):
        raise CaseError(f"the last {what} has {sizes[last]} entries, the others up to "
                        f"{max(sizes.values())}: truncated file?", file=str(path))


def read_wamit_1(path, ulen: float = 1.0, rho: float = RHO, convention: str = "wamit",
                 frequency_column: str = "period"):
    """Added mass and damping of a ``.1`` file, SI.

    Returns ``(modes, omega, A, B, A_inf, A_zero)``: modes present (tuple of names), finite
    frequencies (increasing), ``A, B`` (n, m, m), the limits (m, m) or None.
    """
    path = Path(path)
    rows = _rows(path, (4, 5), ".1")
    swap = convention == "capytaine"
    blocks: dict[float, dict] = {}
    order: list[float] = []
    used = set()
    for no, v in rows:
        i, j = _mode(v[1], path, no), _mode(v[2], path, no)
        if swap:
            i, j = j, i
        w = _omega_of(v[0], frequency_column)
        finite = math.isfinite(w) and w > 0
        if finite and len(v) != 5:
            raise CaseError(f"line {no}: a finite period needs Abar and Bbar (5 numbers)",
                            file=str(path))
        if w not in blocks:
            blocks[w] = {}
            order.append(w)
        k = 3 + _rot(i) + _rot(j)
        scale = rho * ulen**k
        a = v[3] * scale
        b = v[4] * scale * w if finite else 0.0
        blocks[w][(i, j)] = (a, b)
        used.update((i, j))
    _check_complete({w: b for w, b in blocks.items() if math.isfinite(w) and w > 0},
                    [w for w in order if math.isfinite(w) and w > 0], path, "period")
    present = sorted(used)
    modes = tuple(MODES[i - 1] for i in present)
    pos = {i: n for n, i in enumerate(present)}
    m = len(present)

    def matrices(block):
        A, B = np.zeros((m, m)), np.zeros((m, m))
        for (i, j), (a, b) in block.items():
            A[pos[i], pos[j]], B[pos[i], pos[j]] = a, b
        return A, B

    finite_w = sorted(w for w in blocks if math.isfinite(w) and w > 0)
    if len(finite_w) < 2:
        raise CaseError("fewer than two finite periods in the .1 file", file=str(path))
    A = np.array([matrices(blocks[w])[0] for w in finite_w])
    B = np.array([matrices(blocks[w])[1] for w in finite_w])
    A_inf = matrices(blocks[math.inf])[0] if math.inf in blocks else None
    A_zero = matrices(blocks[0.0])[0] if 0.0 in blocks else None
    return modes, np.array(finite_w), A, B, A_inf, A_zero


def read_wamit_3(path, ulen: float = 1.0, rho: float = RHO, g: float = G,
                 frequency_column: str = "period"):
    """Excitation of a ``.3`` / ``.3fk`` / ``.3sc`` file per metre of wave amplitude, SI.

    Returns ``(modes, omega, headings, F)``: F (n_omega, n_heading, m) complex, seakeep's
    (and WAMIT's) ``e^{+i w t}`` convention, phase at the origin; headings in rad.
    """
    path = Path(path)
    rows = _rows(path, (7,), "excitation")
    data: dict[tuple[float, float], dict] = {}
    order = []
    used = set()
    for no, v in rows:
        w = _omega_of(v[0], frequency_column)
        if not (math.isfinite(w) and w > 0):
            continue  # the limits carry no excitation
        i = _mode(v[2], path, no)
        mod, pha, re, im = v[3:7]
        # the phase column is in degrees: it must agree with Re/Im (4-digit file precision)
        if abs(mod) > 0 and abs(abs(complex(re, im)) - mod) > 2e-3 * mod + 1e-12:
            raise CaseError(f"line {no}: Mod = {mod:g} but |Re + i Im| = {abs(complex(re, im)):g}",
                            file=str(path))
        if mod > 1e-6 * max(1.0, mod) and abs(
                complex(re, im) - mod * np.exp(1j * math.radians(pha))) > 5e-3 * mod:
            raise CaseError(f"line {no}: phase {pha:g} does not match Re/Im as degrees "
                            "(WAMIT phases are in degrees)", file=str(path))
        key = (w, round(v[1], 9))
        if key not in data:
            data[key] = {}
            order.append(key)
        scale = rho * g * ulen ** (2 + _rot(i))
        data[key][i] = complex(re, im) * scale
        used.add(i)
    if not data:
        raise CaseError("no finite-period excitation lines", file=str(path))
    _check_complete(data, order, path, "period/heading block")
    present = sorted(used)
    omegas = sorted({k[0] for k in data})
    betas = sorted({k[1] for k in data})
    F = np.zeros((len(omegas), len(betas), len(present)), dtype=complex)
    for (w, b), d in data.items():
        for i, val in d.items():
            F[omegas.index(w), betas.index(b), present.index(i)] = val
    missing = [(w, b) for w in omegas for b in betas if (w, b) not in data]
    if missing:
        w, b = missing[0]
        raise CaseError(f"no data for omega {w:.6g} rad/s at heading {b:g} deg: the "
                        "frequencies and headings must form a full grid", file=str(path))
    if len(omegas) < 2:
        raise CaseError("fewer than two finite periods in the excitation file", file=str(path))
    return (tuple(MODES[i - 1] for i in present), np.array(omegas), np.radians(betas), F)


def read_wamit_hst(path, ulen: float = 1.0, rho: float = RHO, g: float = G,
                   convention: str = "wamit"):
    """Hydrostatic stiffness (6, 6), SI, of a ``.hst`` file."""
    path = Path(path)
    rows = _rows(path, (3,), ".hst")
    C = np.zeros((6, 6))
    base = 3 if convention == "capytaine" else 2
    for no, v in rows:
        i, j = _mode(v[0], path, no), _mode(v[1], path, no)
        C[i - 1, j - 1] = v[2] * rho * g * ulen ** (base + _rot(i) + _rot(j))
    return C


def stem_of(path) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() in _EXT else p


def read_wamit(path, ulen: float = 1.0, rho: float = RHO, g: float = G,
               convention: str = "wamit", frequency_column: str = "period",
               excitation: str = "auto") -> RigidBodyTable:
    """A WAMIT result set ``stem.1`` (+ ``.3``, ``.3fk``, ``.3sc``, ``.hst`` when present).

    ``path``: the stem or any of its files. ``excitation``: ``"auto"`` (every excitation file
    found), ``"3"``, ``"3fk+3sc"`` or ``"none"``.
    """
    if convention not in CONVENTIONS:
        raise CaseError(f"convention must be one of {', '.join(CONVENTIONS)}",
                        key="coefficients.convention")
    stem = stem_of(path)
    f1 = stem.with_name(stem.name + ".1")
    if not f1.is_file():
        raise CaseError("WAMIT .1 file not found", file=str(f1))
    modes, w, A, B, A_inf, A_zero = read_wamit_1(f1, ulen, rho, convention, frequency_column)
    want = {"auto": ("3", "3fk", "3sc"), "3": ("3",), "3fk+3sc": ("3fk", "3sc"),
            "none": ()}[excitation]
    parts, grid = {}, None
    names = {"3": "total", "3fk": "froude_krylov", "3sc": "diffraction"}
    for ext in want:
        f = stem.with_name(f"{stem.name}.{ext}")
        if not f.is_file():
            if excitation != "auto":
                raise CaseError(f"WAMIT .{ext} file not found", file=str(f))
            continue
        m3, we, betas, F = read_wamit_3(f, ulen, rho, g, frequency_column)
        if grid is None:
            grid = (m3, we, betas, f)
        elif (m3 != grid[0] or we.shape != grid[1].shape or not np.allclose(we, grid[1])
              or not np.allclose(betas, grid[2])):
            raise CaseError(f"frequencies, headings or modes differ from those of {grid[3].name}",
                            file=str(f))
        parts[names[ext]] = F
    exc_kw = {}
    if parts:
        m3 = grid[0]
        # excitation modes onto the radiation modes (absent ones are zero)
        idx = [m3.index(m) if m in m3 else None for m in modes]
        ext_parts = {}
        for p, F in parts.items():
            G = np.zeros(F.shape[:2] + (len(modes),), dtype=complex)
            for n, i in enumerate(idx):
                if i is not None:
                    G[..., n] = F[..., i]
            ext_parts[p] = G
        exc_kw = dict(exc_omega=grid[1], headings=grid[2], excitation=ext_parts)
    fh = stem.with_name(stem.name + ".hst")
    C = None
    if fh.is_file():
        C6 = read_wamit_hst(fh, ulen, rho, g, convention)
        idx = [MODES.index(m) for m in modes]
        C = C6[np.ix_(idx, idx)]
    return RigidBodyTable(source=str(f1), modes=modes, omega=w, added_mass=A, damping=B,
                          added_mass_inf=A_inf, added_mass_zero=A_zero, restoring=C,
                          **exc_kw)


class WamitProvider(FileCoefficientProvider):
    name = "wamit"
    description = "global coefficients and excitation read from WAMIT .1/.3/.3fk/.3sc files"
    extra_options = {
        "ulen": Option(float, 1.0, "WAMIT's length scale ULEN of the non-dimensional files",
                       "m", positive),
        "convention": Option(str, "wamit", "'wamit' (the manual) or 'capytaine' (files of "
                                           "capytaine.io.wamit: .1 indices swapped)", "",
                             one_of(*CONVENTIONS)),
        "frequency_column": Option(str, "period", "first column: 'period' (s) or 'omega' "
                                                  "(rad/s, IPEROUT = 2)", "",
                                   one_of("period", "omega")),
        "excitation": Option(str, "auto", "excitation files: auto, 3, 3fk+3sc or none", "",
                             one_of("auto", "3", "3fk+3sc", "none")),
    }

    def files(self, path):
        stem = stem_of(path)
        return [stem.with_name(f"{stem.name}{e}") for e in (".1", ".3", ".3fk", ".3sc", ".hst")]

    def read(self, path, opts, env):
        return read_wamit(path, opts["ulen"], env.rho, env.g, opts["convention"],
                          opts["frequency_column"], opts["excitation"])
