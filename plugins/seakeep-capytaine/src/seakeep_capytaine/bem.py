"""Capytaine runs for one hull: radiation, infinite frequency, diffraction; a disk cache.

Conventions (the translation between Capytaine's and seakeep's, derived once)
---------------------------------------------------------------------------
*Time.* Capytaine writes ``x(t) = Re(X e^{-i w t})``, seakeep ``x(t) = Re(X e^{+i w t})``:
a complex amplitude of one is the complex conjugate of the other. Added mass and damping are
real and need no translation; excitation forces are conjugated.

*Waves.* Capytaine's incident potential ``phi = -i g/w f(z) exp(i k (x cos b + y sin b))``
is a wave travelling in the direction ``b`` of the body frame with elevation
``cos(k (x cos b + y sin b) - w t)``. seakeep's heading mu puts the elevation
``cos(w t - k x cos mu - k y sin mu)`` at the body point (x, y) (see
:mod:`seakeep.hydro.excitation`): the same wave for ``b = mu``. Head seas mu = pi travel
towards -x (from the bow), beam seas mu = pi/2 towards +y (from starboard). The body frame is
the equilibrium frame of :mod:`seakeep_capytaine.mesh` (origin at the CG in x and y), so phases
are relative to the elevation above the CG, as seakeep's.

*Degrees of freedom.* Heave along +z, roll about +x (starboard down), pitch about +y (bow
down), rotation centre at the CG: the same as seakeep's.

*Forward speed* (an approximation, documented in ``docs/validation-capytaine.md``): the BEM
is solved at zero speed. Radiation coefficients are evaluated at the encounter frequency and
the Salvesen-Tuck-Faltinsen speed terms are added to them
(:class:`seakeep.hydro.global_coefficients.GlobalCoefficients`). Diffraction is the
"encounter-frequency mapping": the body boundary condition is the incident-wave velocity of
the real wave (frequency w, wave number k), the scattered potential is solved with the Green
function of the encounter frequency ``|w_e|`` and the pressure is ``i w_e rho phi``; the STF
speed term of the pitch moment, ``-U/(i w_e) F3``, is added by the coefficient class.

Cache
-----
Every result is stored in ``cache_dir`` as an ``.npz`` file named by a SHA-256 of the mesh
(vertices, panels, lid, CG), the environment (rho, g, depth), the frequencies (and heading and
speed for diffraction) and the Capytaine version, so a second run of the same case does not
call the BEM again. Delete the folder to clear it.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import math
import os
from pathlib import Path

import numpy as np

from seakeep.waves.dispersion import wave_number

from .mesh import HalfHullMesh, to_capytaine

__all__ = ["BEMRunner", "default_cache_dir"]

DOF_NAMES = ("Heave", "Roll", "Pitch")
_FORMAT = 2  # bump when the content of a cache file changes


def default_cache_dir() -> Path | None:
    """``capytaine/`` in seakeep's cache folder (:func:`seakeep.cache.cache_root`:
    ``$SEAKEEP_CACHE``, else ``$XDG_CACHE_HOME/seakeep``, else ``~/.cache/seakeep``); None
    (no disk cache) with ``SEAKEEP_CACHE=off``."""
    from seakeep.cache import cache_root

    root = cache_root()
    return None if root is None else root / "capytaine"


@contextlib.contextmanager
def _quiet():
    """Capytaine warns about mesh resolution for every short wave; the provider reports its
    own checks instead."""
    log = logging.getLogger("capytaine")
    old = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(old)


class BEMRunner:
    """Capytaine problems of one meshed hull in one environment, with a disk cache.

    Parameters
    ----------
    mesh : HalfHullMesh
        the wetted port half and lid (:func:`seakeep_capytaine.mesh.build_half_mesh`).
    env : seakeep.environment.Environment
    cache_dir : path or None
        None disables the cache.
    lid : bool
        irregular-frequency removal with the waterplane lid.
    """

    def __init__(self, mesh: HalfHullMesh, env, cache_dir=None, lid: bool = True):
        self.mesh = mesh
        self.env = env
        self.lid = bool(lid)
        self.cache_dir = None if cache_dir is None else Path(cache_dir)
        self._body = None
        self._solver = None
        self.n_solved = 0  # BEM problems actually solved (not from the cache)

    # ------------------------------------------------------------------ infrastructure

    @property
    def body(self):
        if self._body is None:
            self._body = to_capytaine(self.mesh, lid=self.lid)
        return self._body

    @property
    def solver(self):
        if self._solver is None:
            import capytaine as cpt

            self._solver = cpt.BEMSolver()
        return self._solver

    def _key(self, kind: str, *arrays) -> str:
        import capytaine as cpt

        h = hashlib.sha256()
        h.update(f"{kind}|{_FORMAT}|{cpt.__version__}|{self.mesh.digest()}|lid={self.lid}|"
                 f"{self.env.rho!r}|{self.env.g!r}|{self.env.depth!r}".encode())
        for a in arrays:
            h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
        return h.hexdigest()

    def _load(self, kind, key):
        if self.cache_dir is None:
            return None
        f = self.cache_dir / f"{kind}-{key[:32]}.npz"
        if not f.exists():
            return None
        try:
            with np.load(f) as z:
                return {k: z[k] for k in z.files}
        except (OSError, ValueError):  # a broken cache file is recomputed, never trusted
            return None

    def _store(self, kind, key, **arrays):
        if self.cache_dir is None:
            return
        self.cache_dir.mkdir(parents=True, exist_ok=True)
        f = self.cache_dir / f"{kind}-{key[:32]}.npz"
        tmp = f.with_suffix(f".tmp{os.getpid()}.npz")
        np.savez(tmp, **arrays)
        os.replace(tmp, f)  # atomic: a concurrent run never reads half a file

    def _common(self):
        depth = self.env.depth
        return dict(rho=self.env.rho, g=self.env.g,
                    water_depth=np.inf if math.isinf(depth) else float(depth))

    def _solve(self, problems):
        with _quiet():
            res = self.solver.solve_all(problems, progress_bar=False, _check_wavelength=False)
        self.n_solved += len(problems)
        return res

    # ------------------------------------------------------------------ radiation

    def radiation(self, omega) -> tuple[np.ndarray, np.ndarray]:
        """Zero-speed added mass and damping ``(n, 3, 3)`` (heave, roll, pitch about the CG) at
        the frequencies ``omega`` (rad/s, > 0). ``A[:, i, j]`` is the force in i due to an
        acceleration in j."""
        import capytaine as cpt

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        key = self._key("radiation", w)
        hit = self._load("radiation", key)
        if hit is not None:
            return hit["added_mass"], hit["damping"]
        body = self.body
        pbs = [cpt.RadiationProblem(body=body, omega=float(om), radiating_dof=d, **self._common())
               for om in w for d in DOF_NAMES]
        res = self._solve(pbs)
        A = np.zeros((w.size, 3, 3))
        B = np.zeros((w.size, 3, 3))
        for r in res:
            i = int(np.flatnonzero(np.isclose(w, r.omega, rtol=1e-12, atol=0))[0])
            j = DOF_NAMES.index(r.radiating_dof)
            for k, d in enumerate(DOF_NAMES):
                A[i, k, j] = r.added_mass[d]
                B[i, k, j] = r.radiation_damping[d]
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            raise RuntimeError("Capytaine returned non-finite radiation coefficients")
        self._store("radiation", key, omega=w, added_mass=A, damping=B)
        return A, B

    def infinite_frequency(self) -> np.ndarray:
        """Added mass at infinite frequency (Capytaine's ``omega = inf`` problem, where the free
        surface condition is ``phi = 0``), (3, 3)."""
        import capytaine as cpt

        key = self._key("inf")
        hit = self._load("inf", key)
        if hit is not None:
            return hit["added_mass_inf"]
        pbs = [cpt.RadiationProblem(body=self.body, omega=np.inf, radiating_dof=d,
                                    **self._common()) for d in DOF_NAMES]
        res = self._solve(pbs)
        A = np.zeros((3, 3))
        for r in res:
            j = DOF_NAMES.index(r.radiating_dof)
            for k, d in enumerate(DOF_NAMES):
                A[k, j] = r.added_mass[d]
        self._store("inf", key, added_mass_inf=A)
        return A

    # ------------------------------------------------------------------ excitation

    def froude_krylov(self, omega, heading: float) -> np.ndarray:
        """Froude-Krylov force per unit wave amplitude, seakeep convention, (n, 3) complex:
        ``F_j = -int p_I n_j dS`` of the incident pressure
        ``p_I = rho g f(z) exp(-i k (x cos mu + y sin mu))`` with the generalised normals
        (heave n_z; roll and pitch ((r - r_G) x n)_x, _y), integrated over every panel of the
        whole hull with 3 x 3 Gauss points on its bilinear map (a triangle is a quad with a
        collapsed edge). Not Capytaine's centroid rule: at high frequency the Froude-Krylov and
        diffraction parts of the roll moment nearly cancel, so their sum is sensitive to it."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        k = wave_number(w, self.env.depth, self.env.g)
        pts, wts, nA = self._quadrature()
        E = np.exp(-1j * np.multiply.outer(k, pts[:, 0] * math.cos(heading)
                                           + pts[:, 1] * math.sin(heading)))
        p = self.env.rho * self.env.g * self._f(k[:, None], pts[None, :, 2]) * E  # (n_w, n_q)
        r = pts - np.array([0.0, 0.0, self.mesh.z_cg])
        rxn = np.cross(r, nA)
        nj = np.stack([nA[:, 2], rxn[:, 0], rxn[:, 1]])  # (3, n_q), times the area weight
        return -(p * wts) @ nj.T

    def _quadrature(self):
        """Gauss points (n_q, 3), weights (n_q,) and unit-area normal vectors (n_q, 3, out of
        the hull) on the bilinear maps of all hull panels, both halves."""
        if getattr(self, "_quad", None) is None:
            g, gw = np.polynomial.legendre.leggauss(3)
            u = (g + 1) / 2
            uw = gw / 2
            U, V = np.meshgrid(u, u, indexing="ij")
            W = np.outer(uw, uw).ravel()
            U, V = U.ravel(), V.ravel()
            m = self.mesh
            halves = [m.vertices[m.faces]]
            mirror = m.vertices[m.faces][:, ::-1] * np.array([1.0, -1.0, 1.0])
            halves.append(mirror)  # reversed order keeps the normals out of the hull
            P = np.concatenate(halves)  # (n_f, 4, 3)
            N = np.stack([(1 - U) * (1 - V), U * (1 - V), U * V, (1 - U) * V], axis=-1)
            dNu = np.stack([-(1 - V), (1 - V), V, -V], axis=-1)
            dNv = np.stack([-(1 - U), -U, U, (1 - U)], axis=-1)
            X = np.einsum("qc,fcd->fqd", N, P)
            Xu = np.einsum("qc,fcd->fqd", dNu, P)
            Xv = np.einsum("qc,fcd->fqd", dNv, P)
            J = np.cross(Xu, Xv)  # area vector per unit (u, v), out of the hull
            dA = np.linalg.norm(J, axis=-1)
            n = J / np.where(dA > 0, dA, 1.0)[..., None]
            self._quad = (X.reshape(-1, 3), (dA * W).reshape(-1), n.reshape(-1, 3))
        return self._quad

    def _f(self, k, z):
        depth = self.env.depth
        if math.isinf(depth):
            return np.exp(k * z)
        return np.cosh(k * (z + depth)) / np.cosh(k * depth)

    def _fs(self, k, z):
        depth = self.env.depth
        if math.isinf(depth):
            return np.exp(k * z)
        return np.sinh(k * (z + depth)) / np.cosh(k * depth)

    def _dof_normals(self) -> np.ndarray:
        """``-(dof . n) dS`` per panel for heave, roll, pitch, (3, n_faces)."""
        if getattr(self, "_nj", None) is None:
            body = self.body
            out = []
            for d in DOF_NAMES:
                motion = body.dofs[d].evaluate_motion(body.mesh)
                out.append(-np.sum(motion * body.mesh.faces_normals, axis=1) * body.mesh.faces_areas)
            self._nj = np.array(out)
        return self._nj

    def diffraction(self, omega, heading: float, speed: float = 0.0) -> np.ndarray:
        """Diffraction force per unit wave amplitude, seakeep convention, (n, 3) complex.

        Zero speed: Capytaine's diffraction problem (its incident wave with ``b = mu``),
        conjugated. With speed: the encounter-frequency mapping of the module docstring
        (without the STF pitch term, which the coefficient class adds).
        """
        import capytaine as cpt

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        U = float(speed)
        key = self._key("diffraction", w, [heading, U])
        hit = self._load("diffraction", key)
        if hit is not None:
            return hit["diffraction"]
        k = wave_number(w, self.env.depth, self.env.g)
        we = w - k * U * math.cos(heading)
        if np.any(np.abs(we) < 1e-9):
            raise ValueError("zero encounter frequency: the diffraction force is undefined there")
        body = self.body
        pbs = []
        for om, kk, wee in zip(w, k, we, strict=True):
            if U == 0.0:
                pbs.append(cpt.DiffractionProblem(body=body, omega=float(om), wave_direction=heading,
                                                  **self._common()))
                continue
            pb = cpt.DiffractionProblem(body=body, omega=float(abs(wee)), wave_direction=heading,
                                        **self._common())
            pb.boundary_condition = self._incident_bc(om, kk, heading, wee)
            pbs.append(pb)
        res = self._solve(pbs)
        F = np.zeros((w.size, 3), dtype=complex)
        for i, r in enumerate(res):
            fc = np.array([r.forces[d] for d in DOF_NAMES])
            # seakeep's amplitude is the conjugate of Capytaine's; for w_e < 0 the problem was
            # posed for the conjugate signal (see _incident_bc), which undoes it
            F[i] = np.conj(fc) if (U == 0.0 or we[i] > 0) else fc
        self._store("diffraction", key, diffraction=F)
        return F

    def _incident_bc(self, omega, k, heading, we):
        """Capytaine's boundary condition ``-v_I . n`` on the hull (zero on the lid) for the
        incident velocity of the wave (omega, k), posed at the frequency ``|w_e|``.

        seakeep's incident velocity ``v e^{i w_e t}`` is, for ``w_e > 0``, Capytaine's
        ``conj(v) e^{-i |w_e| t}``; for ``w_e < 0`` it is ``v e^{-i |w_e| t}``."""
        body = self.body
        c = body.mesh.faces_centers
        E = np.exp(-1j * k * (c[:, 0] * math.cos(heading) + c[:, 1] * math.sin(heading)))
        gk = self.env.g * k / omega
        f, fs = self._f(k, c[:, 2]), self._fs(k, c[:, 2])
        v = gk * E[:, None] * np.column_stack([math.cos(heading) * f, math.sin(heading) * f,
                                               1j * fs])
        if we > 0:
            v = np.conj(v)
        bc = np.zeros(body.mesh_including_lid.nb_faces, dtype=complex)
        bc[body.hull_mask] = -np.sum(v * body.mesh.faces_normals, axis=1)
        return bc
