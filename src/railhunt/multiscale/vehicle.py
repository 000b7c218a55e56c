"""The vehicle's reduced modal system at a running speed V (Eqs. 4-14 for the 31-DOF model).

* The principal modes (the critical pair and its shadow) are the eigenpairs of
  A(V) at the running speed, tracked continuously in V from the Hopf modes of the
  linear stage by eigenvector overlap (MAC) and normalised by fixing their y_w11
  entry to 1 (the fixed normalisation removes the
  eigensolver's speed-dependent phase). lambda'_p = +/- i omega(V) with
  omega(V) = Im lambda_1(V); the real parts and the offset lambda_3 - i omega go
  into the forcing (F_p = f'_p + (lambda_p - lambda'_p) xi_p), which at the Hopf
  speed is the paper's lambda^kappa (Eq. 14).
* f(x) = F(x_eq + x) - A x (Eq. 4). The smooth part is the compiled right-hand
  side with the flange stiffness K_ry set to 0, evaluated by its wheelset forces
  alone (:class:`SmoothPart`: the rest of F is affine); each wheelset's flange (Eq. A.15)
  is a :class:`~.system.DeadBand` on y_wij whose influence vector is measured
  from the compiled model (it must be state-independent, which is checked).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from .. import dofs, linear
from ..model.bound import bind
from ..params import P_INDEX, kmh_to_ms
from .system import DeadBand, ModalSystem


# --------------------------------------------------------------------------- numba kernels
#: the template :func:`model_kernels` reads as source (a code input of every rule that uses this module)
__code_files__ = ("_model_kernels.py",)


def model_kernels(model):
    """The compiled batch loops (:mod:`._model_kernels`: ``batch_smooth`` and its differences,
    ``batch_modal_jac``) of ``model``'s right-hand side, wheelset forces and Jacobian, cached on disk
    (:func:`railhunt.model.bound.bind`): the first call of each on a machine compiles it (about 1 s), later
    processes load it. Two processes that compile it at once both write the cache, each file by an atomic rename
    (numba), so the cost is the compile, not a broken cache."""
    return bind(Path(__file__).parent / "_model_kernels.py", model.rhs, model.jac, "modal-kernels",
                "railhunt_modal_kernels")


# --------------------------------------------------------------------------- modes in speed
@dataclass
class Modes:
    """Principal eigenpairs at one speed (columns phi_1, conj, phi_3, conj; y_w11 entries 1)."""

    v_kmh: float
    lam: np.ndarray
    phi: np.ndarray
    chi: np.ndarray
    x_eq: np.ndarray
    A: np.ndarray
    mac: float  # smallest MAC against the reference it was picked by

    @property
    def omega(self) -> float:
        return float(self.lam[0].imag)


def _pick_pair(e: linear.Eigen, refs: np.ndarray) -> tuple[list[int], float]:
    """Indices (into e) of the modes that best match the reference columns (distinct), and min MAC."""
    up = np.where(e.lam.imag > 0)[0]
    mac = linear.mac(refs, e.phi[:, up])
    r, col = linear_sum_assignment(-mac)
    order = np.argsort(r)
    return [int(up[col[i]]) for i in order], float(mac[r, col].min())


def modes_at(model, p, v_kmh: float, refs: np.ndarray, c=None, x0=None, eq_kw=None) -> Modes:
    """Eigen-decomposition of A(V) and the principal pairs matching ``refs`` (62 x 2: phi_1, phi_3)."""
    c = model.coefficients(p) if c is None else c
    A, x_eq = linear.jacobian(model, p, kmh_to_ms(v_kmh), c, x0=x0, **(eq_kw or {}))
    e = linear.eigen(A)
    (i1, i3), mac = _pick_pair(e, refs)
    ph1, ch1 = linear.fix_phase(e.phi[:, i1], e.chi[:, i1])
    ph3, ch3 = linear.fix_phase(e.phi[:, i3], e.chi[:, i3])
    lam = np.array([e.lam[i1], np.conj(e.lam[i1]), e.lam[i3], np.conj(e.lam[i3])])
    phi = np.stack([ph1, ph1.conj(), ph3, ph3.conj()], axis=1)
    chi = np.stack([ch1, ch1.conj(), ch3, ch3.conj()], axis=1)
    return Modes(float(v_kmh), lam, phi, chi, x_eq, A, mac)


def track_modes(model, p, v_hopf_kmh: float, phi_hopf: np.ndarray, v_kmh: np.ndarray, max_step_kmh: float = 2.0,
                eq_kw=None) -> list[Modes]:
    """Principal pairs on the increasing speed grid ``v_kmh``, tracked from the Hopf modes.

    Starting at the Hopf speed with its modes (``phi_hopf`` 62 x 4 from the linear
    stage), the speed is stepped outward (steps <= ``max_step_kmh``) and each step
    picks the eigenpairs with the largest MAC against the previous step's.
    """
    v_kmh = np.asarray(v_kmh, dtype=float)
    if v_kmh.ndim != 1 or np.any(np.diff(v_kmh) <= 0):
        raise ValueError("track_modes: speeds must be increasing")
    c = model.coefficients(p)
    out: dict[int, Modes] = {}
    start = Modes(v_hopf_kmh, None, phi_hopf, None, None, None, 1.0)
    for side in (np.where(v_kmh >= v_hopf_kmh)[0], np.where(v_kmh < v_hopf_kmh)[0][::-1]):
        prev, x_eq = start, None
        for i in side:
            v = v_kmh[i]
            nsub = max(1, int(np.ceil(abs(v - prev.v_kmh) / max_step_kmh)))
            for vs in np.linspace(prev.v_kmh, v, nsub + 1)[1:]:
                md = modes_at(model, p, vs, prev.phi[:, [0, 2]], c=c, x0=x_eq, eq_kw=eq_kw)
                if md.mac < 0.8:
                    raise linear.ConvergenceError(
                        f"track_modes: principal modes lost between {prev.v_kmh:.2f} and {vs:.2f} km/h "
                        f"(MAC {md.mac:.3f}); reduce max_step_kmh"
                    )
                prev, x_eq = md, md.x_eq
            out[i] = prev
    return [out[i] for i in range(v_kmh.size)]


class ModeTracker:
    """Principal modes at any speed, picked against the nearest tracked reference (cached)."""

    def __init__(self, model, p, v_ref_kmh: np.ndarray, phi_ref: np.ndarray, eq_kw=None, cache_size: int = 4096):
        self.model, self.p = model, p
        self.c = model.coefficients(p)
        self.v_ref = np.asarray(v_ref_kmh, dtype=float)
        self.phi_ref = np.asarray(phi_ref)
        self.eq_kw = eq_kw or {}
        self._cache: dict[float, Modes] = {}
        self.cache_size = cache_size
        self._x_eq = None

    def __call__(self, v_kmh: float) -> Modes:
        key = round(float(v_kmh), 9)
        md = self._cache.get(key)
        if md is None:
            if not (self.v_ref[0] - 1e-9 <= key <= self.v_ref[-1] + 1e-9):
                raise ValueError(f"speed {key:.3f} km/h outside the tracked range "
                                 f"{self.v_ref[0]:.1f}-{self.v_ref[-1]:.1f} km/h")
            i = int(np.argmin(np.abs(self.v_ref - key)))
            md = modes_at(self.model, self.p, key, self.phi_ref[i][:, [0, 2]], c=self.c, x0=self._x_eq,
                          eq_kw=self.eq_kw)
            if md.mac < 0.8:
                raise linear.ConvergenceError(f"principal modes at {key:.3f} km/h do not match the reference at "
                                              f"{self.v_ref[i]:.2f} km/h (MAC {md.mac:.3f})")
            self._x_eq = md.x_eq
            if len(self._cache) >= self.cache_size:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = md
        return md


class ModeInterpolator:
    """Principal modes at any speed by cubic interpolation of tracked eigenpairs (fast path).

    lambda, phi and chi (each normalised by y_w11 = 1 at every grid speed, so they are
    smooth in V) are interpolated with cubic splines; the equilibrium and A(V) are
    computed exactly at the requested speed. The interpolation error is measured
    against exact decompositions by :meth:`check` (reported by the branches stage).
    """

    def __init__(self, model, p, modes: list[Modes], eq_kw=None):
        from scipy.interpolate import CubicSpline

        self.model, self.p = model, np.asarray(p, dtype=float)
        self.c = model.coefficients(self.p)
        self.eq_kw = eq_kw or {}
        self.v = np.array([md.v_kmh for md in modes])
        if self.v.size < 4 or np.any(np.diff(self.v) <= 0):
            raise ValueError("ModeInterpolator: need >= 4 increasing speeds")
        self._lam = CubicSpline(self.v, np.array([md.lam for md in modes]), axis=0)
        self._phi = CubicSpline(self.v, np.array([md.phi for md in modes]), axis=0)
        self._chi = CubicSpline(self.v, np.array([md.chi for md in modes]), axis=0)
        self.x_ref = modes[int(np.argmin(np.abs(self.v - np.median(self.v))))].x_eq
        self.mac_min = float(min(md.mac for md in modes))

    def __call__(self, v_kmh: float) -> Modes:
        v = float(v_kmh)
        if not (self.v[0] - 1e-9 <= v <= self.v[-1] + 1e-9):
            raise ValueError(f"speed {v:.3f} km/h outside the tracked range {self.v[0]:.1f}-{self.v[-1]:.1f} km/h")
        A, x_eq = linear.jacobian(self.model, self.p, kmh_to_ms(v), self.c, x0=self.x_ref, **self.eq_kw)
        lam = self._lam(v)
        phi = self._phi(v)
        chi = self._chi(v)
        # keep the exact conjugate structure of the pairs
        lam[1::2], phi[:, 1::2], chi[:, 1::2] = np.conj(lam[0::2]), np.conj(phi[:, 0::2]), np.conj(chi[:, 0::2])
        return Modes(v, lam, phi, chi, x_eq, A, 1.0)

    def check(self, v_kmh: np.ndarray) -> dict:
        """Largest deviation of interpolated from exact eigenpairs at the given speeds."""
        tr = ModeTracker(self.model, self.p, self.v, np.array([self._phi(v) for v in self.v]), self.eq_kw)
        dl = dp = db = 0.0
        for v in np.asarray(v_kmh, dtype=float):
            ex, ip = tr(v), self(v)
            dl = max(dl, float(np.abs(ex.lam - ip.lam).max()))
            dp = max(dp, float(np.abs(ex.phi - ip.phi).max() / np.abs(ex.phi).max()))
            db = max(db, float(np.abs(ip.chi.T @ ip.A @ ip.phi - np.diag(ip.lam)).max() / np.abs(ip.lam).max()))
        return {"max_abs_dlam": dl, "max_rel_dphi": dp, "max_rel_biorth_A": db}


# --------------------------------------------------------------------------- flange as dead bands
def flange_deadbands(model, p, x_eq: np.ndarray, V: float, c=None, c0=None) -> tuple[DeadBand, ...]:
    """The four flange dead bands (Eq. A.15): argument y_wij, influence measured from the model.

    The influence vector is (F(x; p) - F(x; p with K_ry = 0)) / F_t at a state with the
    wheelset in flange contact; it is checked to be the same at two contact depths (the
    flange force enters the equations linearly with a constant vector).
    """
    c = model.coefficients(p) if c is None else c
    p0 = np.array(p, dtype=float)
    p0[P_INDEX["K_ry"]] = 0.0
    c0 = model.coefficients(p0) if c0 is None else c0
    K, delta = float(p[P_INDEX["K_ry"]]), float(p[P_INDEX["delta"]])
    out = []
    for ws in dofs.WHEELSETS:
        iy = dofs.q_index(f"y_{ws}")
        bs = []
        for depth in (0.5 * delta, 1.5 * delta):
            x = x_eq.copy()
            x[iy] = delta + depth
            bs.append((model.f(x, p, V, c) - model.f(x, p0, V, c0)) / (K * depth))
        if np.abs(bs[0] - bs[1]).max() > 1e-8 * np.abs(bs[0]).max():
            raise RuntimeError(f"flange force of {ws} does not enter the model linearly with a constant vector")
        cvec = np.zeros(dofs.N_STATES)
        cvec[iy] = 1.0
        out.append(DeadBand(cvec, float(x_eq[iy]), bs[0], K, delta, name=f"flange_{ws}"))
    return tuple(out)


def _modal_coords(sysm: ModalSystem, Y: np.ndarray) -> np.ndarray:
    """Modal coordinates chi^T y of physical rows Y (N, n) -> (2P, N)."""
    return sysm.chi.T @ Y.T


#: per wheelset, the indices of its coordinates in q, and the positions of their inertias in the coefficient
#: vector c (which starts with the parameters): the layout of the generated right-hand side
_WHEELSET_Q = np.array([[dofs.q_index(f"{k}_{ws}") for k in dofs.WHEELSET_COORDS] for ws in dofs.WHEELSETS],
                       dtype=np.int64)
_WHEELSET_INERTIA = np.array([[P_INDEX[dofs.inertia_name(f"{k}_{ws}")] for k in dofs.WHEELSET_COORDS]
                              for ws in dofs.WHEELSETS], dtype=np.int64)


class SmoothPart:
    """f_s(x) = F(x_eq + x) - A x of the vehicle at one speed, evaluated by its wheelset terms
    (:mod:`._model_kernels`), with its central differences along a direction (:class:`.system.ModalSystem`'s
    ``differences``)."""

    def __init__(self, kern, module, x_eq: np.ndarray, c0: np.ndarray, V: float):
        self.kern, self.c0, self.V = kern, c0, float(V)
        nq = dofs.N_DOF
        self.s_eq = np.concatenate([x_eq[_WHEELSET_Q], x_eq[nq + _WHEELSET_Q]], axis=1)
        self.w_eq = np.empty((len(dofs.WHEELSETS), 4))
        self.g_eq = np.empty((len(dofs.WHEELSETS), 4, 8))
        for w, s in enumerate(self.s_eq):
            module.wheelset_forces(s.copy(), c0, self.V, self.w_eq[w])
            module.wheelset_jacobian(s.copy(), c0, self.V, self.g_eq[w])
        self.f_eq = np.empty(dofs.N_STATES)
        module.rhs(np.ascontiguousarray(x_eq, dtype=np.float64), c0, self.V, self.f_eq)

    def __call__(self, X: np.ndarray) -> np.ndarray:
        X = np.ascontiguousarray(X, dtype=np.float64)
        out = np.empty_like(X)
        self.kern.batch_smooth(X, self.f_eq, _WHEELSET_Q, _WHEELSET_INERTIA, self.s_eq, self.w_eq, self.g_eq,
                               self.c0, self.V, out)
        return out

    def first(self, X: np.ndarray, Y: np.ndarray, h: float) -> np.ndarray:
        """(f_s(X + h Y) - f_s(X - h Y)) / (2 h), row by row."""
        X, Y = np.ascontiguousarray(X, dtype=np.float64), np.ascontiguousarray(Y, dtype=np.float64)
        out = np.empty_like(X)
        self.kern.batch_smooth_first(X, Y, float(h), _WHEELSET_Q, _WHEELSET_INERTIA, self.s_eq, self.g_eq, self.c0,
                                     self.V, out)
        return out

    def second(self, X: np.ndarray, Y: np.ndarray, h: float) -> np.ndarray:
        """The fourth-order central second difference of f_s along Y with step h, divided by h^2, row by row."""
        X, Y = np.ascontiguousarray(X, dtype=np.float64), np.ascontiguousarray(Y, dtype=np.float64)
        out = np.empty_like(X)
        self.kern.batch_smooth_second(X, Y, float(h), _WHEELSET_Q, _WHEELSET_INERTIA, self.s_eq, self.c0, self.V,
                                      out)
        return out


class VehicleSystems:
    """Factory of :class:`ModalSystem` objects of the vehicle at any speed (cached per speed).

    ``modes`` is a callable ``v_kmh -> Modes`` (:class:`ModeTracker`, exact, or
    :class:`ModeInterpolator`, fast).
    """

    def __init__(self, model, p, modes, fd_step: float = ModalSystem.fd_step, jvp_step: float = ModalSystem.jvp_step,
                 exact_jacobian: bool = False, flange_width: float = 0.0):
        self.model, self.p, self.modes = model, np.asarray(p, dtype=float), modes
        self.c = model.coefficients(self.p)
        p0 = self.p.copy()
        p0[P_INDEX["K_ry"]] = 0.0
        self.c0 = model.coefficients(p0)
        self.fd_step, self.jvp_step, self.exact_jacobian = fd_step, jvp_step, exact_jacobian
        self.flange_width = float(flange_width)
        self._cache: dict[float, ModalSystem] = {}
        self._db = None
        self._kernels = None

    def __call__(self, v_kmh: float) -> ModalSystem:
        key = round(float(v_kmh), 9)
        s = self._cache.get(key)
        if s is None:
            s = self.build(key)
            if len(self._cache) >= 4096:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = s
        return s

    def kernels(self):
        """The model's batch loops (:func:`model_kernels`; looked up once: the lookup hashes paths, and a branch
        job builds a system at every new speed)."""
        if self._kernels is None:
            self._kernels = model_kernels(self.model)
        return self._kernels

    def build(self, v_kmh: float) -> ModalSystem:
        md = self.modes(v_kmh)
        V = float(kmh_to_ms(v_kmh))
        kern, c0 = self.kernels(), self.c0
        x_eq, A = md.x_eq.copy(), md.A
        f_smooth = SmoothPart(kern, self.model.module, x_eq, c0, V)
        if self._db is None:  # influence vectors are state- and speed-independent (checked once)
            self._db = flange_deadbands(self.model, self.p, x_eq, V, c=self.c, c0=self.c0)
        dbs = tuple(DeadBand(d.c, float(d.c @ x_eq), d.b, d.K, d.delta, d.name, self.flange_width) for d in self._db)
        sysm = ModalSystem(md.lam, md.phi, md.chi, md.omega, f_smooth, deadbands=dbs, fd_step=self.fd_step,
                           jvp_step=self.jvp_step, differences=f_smooth,
                           info={"v_kmh": v_kmh, "x_eq": x_eq, "mac": md.mac})
        if self.exact_jacobian:
            # the compiled Jacobian (one-sided at kinks; the flange is not in c0)
            chiT = md.chi[:, 0::2].T.copy()
            phi = md.phi.copy()
            base = chiT @ A @ phi

            def modal_jac(X):
                X = np.ascontiguousarray(X, dtype=np.float64)
                out = np.empty((X.shape[0], chiT.shape[0], phi.shape[1]), dtype=np.complex128)
                kern.batch_modal_jac(X, x_eq, c0, V, chiT, phi, base, out)
                return out

            sysm.modal_jacobian = modal_jac
            sysm.jvp = lambda X, Y: np.einsum("npr,rn->np", modal_jac(X), _modal_coords(sysm, Y))
        return sysm
