"""BEMIO HDF5 files (the hydrodynamic database WEC-Sim and HydroChrono read); the ``bemio``
coefficient provider. Needs h5py (``pip install seakeep[bemio]``).

Conventions converted from (``docs/formats/bemio.md``):

=================  ==========================================================================
time               ``Re(X e^{+i w t})`` (BEMIO keeps WAMIT's), as seakeep
phase reference    the incident-wave elevation at the global origin
directions         ``/simulation_parameters/wave_dir`` in degrees, the direction the waves
                   travel to (WAMIT's BETA): seakeep's heading
units              normalised: ``added_mass = A / rho``, ``radiation_damping = B / (rho w)``,
                   ``excitation = X / (rho g)``, ``linear_restoring_stiffness = C / (rho g)``;
                   rho and g from ``/simulation_parameters`` (checked against the case)
frequencies        ``/simulation_parameters/w`` in rad/s; ``added_mass/inf_freq`` the limit
modes              rows/columns 1..6 of ``/body1`` (surge ... yaw); moments about
                   ``/body1/properties/cg`` (WEC-Sim's reading) unless ``rotation_center``
                   is given; ``A[i, j]`` the force in mode i due to motion j
array order        files written by MATLAB show h5py the dimensions reversed (frequency
                   first); both orders are accepted, the frequency axis found by its length
=================  ==========================================================================
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..constants import RHO, G
from ..schema import CaseError, Option
from .rigid_body import MODES, FileCoefficientProvider, RigidBodyTable

__all__ = ["read_bemio", "write_bemio", "BemioProvider"]


def _h5py(src):
    try:
        import h5py
    except ImportError:
        raise CaseError("reading BEMIO HDF5 files needs h5py (pip install 'seakeep[bemio]')",
                        file=src) from None
    return h5py


def _get(f, key, src):
    if key not in f:
        raise CaseError(f"no dataset {key!r} in the BEMIO file", file=src, key=key)
    return np.asarray(f[key][()])


def _scalar(v):
    v = np.asarray(v)
    if v.dtype.kind in "SUO":
        s = v.reshape(-1)[0]
        s = s.decode() if isinstance(s, bytes) else str(s)
        return math.inf if s.strip().lower().startswith("inf") else float(s)
    return float(v.reshape(-1)[0])


def _python_order(a, nw, key, src):
    """The array in the order a Python writer uses (modes..., frequency last). MATLAB's
    files show h5py every dimension reversed (frequency first): undone by a full transpose."""
    if a.shape[-1] == nw and a.shape[0] != nw:
        return a, False
    if a.shape[0] == nw:
        return a.T, True
    raise CaseError(f"shape {a.shape} has no axis of the {nw} frequencies", file=src, key=key)


def read_bemio(path, body: int = 1) -> RigidBodyTable:
    """Body ``body`` of a BEMIO HDF5 file as a :class:`RigidBodyTable`."""
    src = str(path)
    if not Path(src).is_file():
        raise CaseError("BEMIO file not found", file=src)
    h5py = _h5py(src)
    try:
        f = h5py.File(src, "r")
    except OSError as exc:
        raise CaseError(f"not an HDF5 file ({exc})", file=src) from None
    with f:
        sp = "simulation_parameters"
        w = np.asarray(_get(f, f"{sp}/w", src), float).reshape(-1)
        rho = _scalar(_get(f, f"{sp}/rho", src))
        g = _scalar(_get(f, f"{sp}/g", src)) if f"{sp}/g" in f else G
        depth = _scalar(_get(f, f"{sp}/water_depth", src)) if f"{sp}/water_depth" in f else None
        dirs = np.radians(np.asarray(_get(f, f"{sp}/wave_dir", src), float).reshape(-1))
        b = f"body{body}"
        hc = f"{b}/hydro_coeffs"
        nw = w.size
        i0 = 0
        if f"{b}/properties/dof_start" in f:  # multi-body files: this body's rows
            i0 = int(_scalar(f[f"{b}/properties/dof_start"][()])) - 1

        def mat(key):
            a, matlab = _python_order(np.asarray(_get(f, key, src), float), nw, key, src)
            return np.moveaxis(a, -1, 0), matlab  # (nw, rows, cols)

        A, matlab = mat(f"{hc}/added_mass/all")
        B, _ = mat(f"{hc}/radiation_damping/all")
        if A.shape[1] < 6 or A.shape[2] < i0 + 6:
            raise CaseError(f"added_mass/all has shape {A.shape}: not 6 modes per body",
                            file=src, key=f"{hc}/added_mass/all")
        rows = slice(0, 6) if A.shape[1] == 6 else slice(i0, i0 + 6)
        cols = slice(i0, i0 + 6)
        A, B = A[:, rows, cols] * rho, B[:, rows, cols] * rho * w[:, None, None]
        A_inf = None
        key = f"{hc}/added_mass/inf_freq"
        if key in f:
            ai = np.asarray(f[key][()], float)
            ai = ai.T if matlab else ai
            A_inf = ai[rows, cols] * rho
        parts = {}
        for part, sub in (("total", "excitation"), ("froude_krylov", "excitation/froude-krylov"),
                          ("diffraction", "excitation/scattering")):
            kr, ki = f"{hc}/{sub}/re", f"{hc}/{sub}/im"
            if kr in f and ki in f:
                re = _python_order(np.asarray(f[kr][()], float), nw, kr, src)[0]
                im = _python_order(np.asarray(f[ki][()], float), nw, ki, src)[0]
                X = (re + 1j * im) * rho * g  # (modes, dirs, nw)
                if X.ndim == 2:
                    X = X[:, None, :]
                X = X[: 6] if X.shape[0] == 6 else X[i0:i0 + 6]
                parts[part] = np.transpose(X, (2, 1, 0))
        rc = np.zeros(3)
        if f"{b}/properties/cg" in f:
            rc = np.asarray(f[f"{b}/properties/cg"][()], float).reshape(-1)[:3]
        C = None
        key = f"{hc}/linear_restoring_stiffness"
        if key in f:
            C = np.asarray(f[key][()], float)
            C = (C.T if matlab else C)[:6, :6] * rho * g
    order = np.argsort(w)
    exc = {}
    if parts:
        exc = dict(exc_omega=w[order], headings=dirs,
                   excitation={p: X[order] for p, X in parts.items()})
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise CaseError("non-finite added mass or damping", file=src, key=f"{hc}/added_mass/all")
    return RigidBodyTable(source=src, modes=MODES, omega=w[order], added_mass=A[order],
                          damping=B[order], added_mass_inf=A_inf, rotation_center=rc,
                          rho=rho, g=g, depth=depth, restoring=C, **exc)


def write_bemio(path, table: RigidBodyTable, matlab_order: bool = True):
    """Write a 6-mode :class:`RigidBodyTable` as a one-body BEMIO HDF5 file (normalised;
    ``matlab_order``: frequency axis first as h5py sees MATLAB's files), atomically."""
    h5py = _h5py(str(path))
    if table.modes != MODES:
        raise ValueError("write_bemio needs all six modes")
    rho, g = table.rho or RHO, table.g or G
    w = table.omega

    def order(a):  # (nw, 6, 6) -> Python order (6, 6, nw), or MATLAB's seen by h5py (reversed)
        p = a.transpose(1, 2, 0)
        return p.T if matlab_order else p

    def order2(a):
        return a.T if matlab_order else a

    from .atomic import atomic_path

    with atomic_path(path, suffix=".h5") as tmp, h5py.File(tmp, "w") as f:
        sp = f.create_group("simulation_parameters")
        sp["w"], sp["T"], sp["rho"], sp["g"] = w, 2 * np.pi / w, rho, g
        sp["water_depth"] = "infinite" if table.depth in (None, math.inf) else table.depth
        heads = table.headings if table.headings is not None else np.array([np.pi])
        sp["wave_dir"] = np.degrees(heads)
        b = f.create_group("body1")
        b["properties/cg"] = table.rotation_center
        b["properties/name"] = "body"
        hc = b.create_group("hydro_coeffs")
        hc["added_mass/all"] = order(table.added_mass / rho)
        hc["radiation_damping/all"] = order(table.damping / (rho * w[:, None, None]))
        if table.added_mass_inf is not None:
            hc["added_mass/inf_freq"] = order2(table.added_mass_inf / rho)
        for part, sub in (("total", "excitation"), ("froude_krylov", "excitation/froude-krylov"),
                          ("diffraction", "excitation/scattering")):
            if part in table.excitation:
                X = table.excitation[part] / (rho * g)  # (nw, dirs, modes)
                X = X if matlab_order else np.transpose(X, (2, 1, 0))  # Python: (modes, dirs, nw)
                hc[f"{sub}/re"], hc[f"{sub}/im"] = X.real, X.imag
        if table.restoring is not None:
            hc["linear_restoring_stiffness"] = order2(table.restoring / (rho * g))


class BemioProvider(FileCoefficientProvider):
    name = "bemio"
    description = "global coefficients and excitation read from a BEMIO HDF5 file (WEC-Sim)"
    extra_options = {
        "body": Option(int, 1, "body number in the file", "-",
                       lambda v: None if v >= 1 else "must be at least 1"),
    }

    def read(self, path, opts, env):
        return read_bemio(path, opts["body"])
