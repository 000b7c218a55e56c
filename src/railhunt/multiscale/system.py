"""The reduced modal system of principal modes, Kim & Seok (2010) Eqs. (4)-(14).

A system dx/dt = A x + f(x) (x the perturbation from the equilibrium, Eq. 4) is
reduced to P pairs of principal modes (Eq. 6): x = sum_p xi_p phi_p with columns
ordered phi_1, conj(phi_1), phi_3, conj(phi_3), ..., biorthonormal adjoint vectors
chi (chi^T phi = I, Eq. 7), so that (Eq. 9)

    d xi_p/dt = lambda_p xi_p + f'_p,   f'_p = chi_p^T f(sum_q xi_q phi_q)   (Eq. 11).

With lambda'_p = b_p i omega (b = +1, -1, +1, -1, ...) this is rewritten (Eq. 12)

    d xi_p/dt - lambda'_p xi_p = F_p,   F_p = f'_p + lambda^kappa_p xi_p   (Eq. 14),

lambda^kappa_p = lambda_p - lambda'_p. At the Hopf point (Re lambda_1 = 0,
omega = Im lambda_1) this is the paper's lambda^kappa = (0, 0, i omega kappa,
-i omega kappa*), kappa = lambda_3/lambda_1 - 1 (Eqs. 13, 14). Away from it the
real parts and the frequency offsets of the principal pairs are forcing terms.

The nonlinearity f = f_s + sum_j b_j g_j(c_j . x + s0_j) is split into a smooth
part f_s (evaluated on the phase grid and transformed by FFT) and dead-band springs
g_j (the flange, Eq. A.15), treated exactly (:mod:`.fourier`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from collections.abc import Callable

import numpy as np

from . import fourier, kernels


def _project(F: np.ndarray, chiT: np.ndarray) -> np.ndarray:
    """chi_p^T f for rows f of F: (N, n) -> (N, P). Not BLAS: these products are tiny and a
    multithreaded BLAS on a busy machine costs milliseconds per call."""
    if F.dtype == np.float64 and chiT.dtype == np.complex128 and F.ndim == 2:
        return kernels.project(F, chiT)
    return np.einsum("nk,pk->np", F, chiT)


@dataclass(frozen=True)
class DeadBand:
    """A dead-band spring contributing ``b * K (s - delta sign s) 1{|s| > delta}`` to f.

    ``s = c . x + s0``: ``c`` selects the argument from the perturbation x (n,),
    ``s0`` is its equilibrium value, ``b`` the force influence vector (n,).
    ``width`` > 0 replaces the kink by its Gaussian convolution of that standard
    deviation in the derivative terms of the expansion, Eqs. (19b)-(19c) (a
    regularisation, see docs/multiscale.md); 0 keeps the exact, distributional
    treatment. The force itself (F^(1) and the reduced system 9) is always exact.
    """

    c: np.ndarray
    s0: float
    b: np.ndarray
    K: float
    delta: float
    name: str = ""
    width: float = 0.0


@dataclass
class ModalSystem:
    """Principal modes and forcing of the reduced system (Eqs. 9-14).

    Parameters
    ----------
    lam : (2P,) complex
        Principal eigenvalues lambda_1, conj, lambda_3, conj, ...
    phi, chi : (n, 2P) complex
        Right and adjoint eigenvectors in the same order, ``chi.T @ phi = I``.
    omega : float
        The frequency of lambda'_p = +/- i omega (Eq. 13).
    f_smooth : callable ``(X (N, n) real) -> (N, n)``
        The smooth part of f(x) at N perturbation states (rows).
    jac_smooth : callable ``(X) -> (N, n, n)``, optional
        Its Jacobian; default central differences of ``f_smooth``.
    deadbands : tuple of DeadBand
        The non-smooth part of f.
    fd_step : float
        Relative step of the fourth-order central second difference of f_s (order 3, Eq. 19c).
    jvp_step : float
        Relative step of the central first difference (Jacobian-vector products)
        when ``jac_smooth`` is not given.
    differences : object, optional
        ``differences.first(X, Y, h)`` and ``differences.second(X, Y, h)``: the central first difference and the
        fourth-order second difference (divided by h^2) of ``f_smooth`` along the rows of Y, computed by the
        caller (the vehicle's: on the rows where f_s is not constant); default: differences of ``f_smooth``.
    """

    lam: np.ndarray
    phi: np.ndarray
    chi: np.ndarray
    omega: float
    f_smooth: Callable[[np.ndarray], np.ndarray]
    jac_smooth: Callable[[np.ndarray], np.ndarray] | None = None
    deadbands: tuple = ()
    fd_step: float = 1e-2
    jvp_step: float = 1e-4
    differences: object | None = None
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        self.lam = np.asarray(self.lam, dtype=complex)
        self.phi = np.asarray(self.phi, dtype=complex)
        self.chi = np.asarray(self.chi, dtype=complex)
        n2 = self.lam.size
        if n2 % 2 or self.phi.shape[1] != n2 or self.chi.shape != self.phi.shape:
            raise ValueError(f"modal system: lam {self.lam.shape}, phi {self.phi.shape}, chi {self.chi.shape} "
                             "inconsistent")
        # all pairs at once: a system is built at every new speed of a continuation
        lam_off = np.abs(self.lam[1::2] - np.conj(self.lam[0::2])) > 1e-9 * np.abs(self.lam[0::2])
        phi_off = np.abs(self.phi[:, 1::2] - np.conj(self.phi[:, 0::2])).max(axis=0) > 1e-9 * np.abs(
            self.phi[:, 0::2]).max(axis=0)
        if np.any(lam_off | phi_off):
            j = 2 * int(np.flatnonzero(lam_off | phi_off)[0])
            raise ValueError(f"modal system: mode {j + 1} is not the conjugate of mode {j}")
        r = np.abs(self.chi.T @ self.phi - np.eye(n2)).max()
        if r > 1e-6:
            raise ValueError(f"modal system: chi^T phi deviates from I by {r:.2e} (Eq. 7)")
        self.b = np.array([1, -1] * (n2 // 2))  # (np.tile is slow for its size: a system is built per speed)
        # the b = +1 member of each pair carries the modulation equations (Sec. 4, p = 1, 3)
        self.sel = np.arange(0, n2, 2)
        self.chi_sel_T = self.chi[:, self.sel].T.copy()
        self.lam_kappa = self.lam - 1j * self.omega * self.b
        self._db_proj = [self.chi_sel_T @ np.asarray(db.b, dtype=float) for db in self.deadbands]
        self._db_phi = [np.asarray(db.c, dtype=float) @ self.phi[:, self.sel] for db in self.deadbands]

    # ------------------------------------------------------------------ sizes
    @property
    def n_pairs(self) -> int:
        return self.lam.size // 2

    @property
    def n_states(self) -> int:
        return self.phi.shape[0]

    @property
    def kappa(self) -> np.ndarray:
        """kappa_n = lambda_(2n+1)/lambda_1 - 1 for each pair (Eq. 14; kappa_0 = 0 at the Hopf point)."""
        return self.lam[self.sel] / self.lam[0] - 1.0

    # ------------------------------------------------------------------ modal <-> physical
    def full_modes(self, xi_sel: np.ndarray) -> np.ndarray:
        """All 2P modal coordinates from the b = +1 members (conjugates), along axis 0."""
        out = np.empty((2 * xi_sel.shape[0],) + xi_sel.shape[1:], dtype=complex)
        out[0::2] = xi_sel
        out[1::2] = np.conj(xi_sel)
        return out

    def physical(self, xi_sel: np.ndarray) -> np.ndarray:
        """x = sum_p xi_p phi_p = 2 Re(sum_n xi_n phi_n) for xi_sel (P, N) -> (N, n) real (Eq. 6)."""
        return 2.0 * np.real(np.einsum("kp,pn->nk", self.phi[:, self.sel], xi_sel))

    # ------------------------------------------------------------------ smooth part
    def forcing_smooth(self, X: np.ndarray, fX: np.ndarray | None = None) -> np.ndarray:
        """chi_p^T f_s(x) for the b = +1 modes at rows of X: (N, P) complex (Eq. 11); ``fX``: f_s(X) if at hand."""
        return _project(np.asarray(self.f_smooth(X) if fX is None else fX), self.chi_sel_T)

    def modal_jacobian(self, X: np.ndarray) -> np.ndarray:
        """chi_p^T (d f_s/dx)(x) phi_r for b = +1 modes p and all modes r: (N, P, 2P)."""
        if self.jac_smooth is not None:
            J = np.asarray(self.jac_smooth(X))
            return np.einsum("pk,nkl,lr->npr", self.chi_sel_T, J, self.phi, optimize=True)
        out = np.empty((X.shape[0], self.n_pairs, 2 * self.n_pairs), dtype=complex)
        for _j, q in enumerate(self.sel):
            re = self.jvp(X, np.broadcast_to(np.real(self.phi[:, q]), X.shape))
            im = self.jvp(X, np.broadcast_to(np.imag(self.phi[:, q]), X.shape))
            out[:, :, q] = re + 1j * im
            out[:, :, q + 1] = re - 1j * im
        return out

    def jvp(self, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """chi_p^T (d f_s/dx)(x) y at rows of X along rows of Y: (N, P) (Eqs. 19b, 19c).

        With ``jac_smooth`` the exact Jacobian; otherwise a central difference with
        h = jvp_step * max(max|x|, max|y|) / max|y| (truncation O(h^2) where f_s is C^2, exact for the
        quadratic terms; with heuristic creep f_s is only C^1 where a wheel's creep force F* vanishes, through
        |F*| in the saturation, docs/multiscale.md section 3).
        """
        if self.jac_smooth is not None:
            J = np.asarray(self.jac_smooth(X))
            return np.einsum("nkl,nl->nk", J, Y) @ self.chi_sel_T.T
        ys = np.abs(Y).max()
        if ys == 0:
            return np.zeros((X.shape[0], self.n_pairs), dtype=complex)
        h = self.jvp_step * max(np.abs(X).max(), ys) / ys
        if self.differences is not None:
            return _project(self.differences.first(X, Y, h), self.chi_sel_T)
        d = np.asarray(self.f_smooth(X + h * Y)) - np.asarray(self.f_smooth(X - h * Y))
        return _project(d / (2 * h), self.chi_sel_T)

    def second_difference(self, X: np.ndarray, Y: np.ndarray, fX: np.ndarray | None = None) -> np.ndarray:
        """chi_p^T D^2 f_s(x)[y, y] at rows of X along rows of Y: (N, P) (Eq. 19c).

        Fourth-order central second difference
        (-f(x + 2hy) + 16 f(x + hy) - 30 f(x) + 16 f(x - hy) - f(x - 2hy)) / (12 h^2) with
        h = fd_step * max|x| / max|y| (truncation O(h^4), exact for polynomials of degree 5).
        The three-point difference it replaces needed h ~ 1e-3 to keep its O(h^2) truncation small,
        and there its rounding error, eps |f_s| / h^2, was the order-3 residual's noise floor: f_s is
        the difference of large forces (the wheel loads) that nearly cancel. With the O(h^4) stencil
        h = 1e-2 keeps the truncation at the same size and divides the rounding by about 25
        (docs/multiscale.md, section 9). ``fX``: f_s(X) if at hand (the expansion has it from F^(1)); ``differences``,
        where given, computes the stencil itself.
        """
        ys = np.abs(Y).max()
        if ys == 0:
            return np.zeros((X.shape[0], self.n_pairs), dtype=complex)
        h = self.fd_step * max(np.abs(X).max(), ys) / ys
        if self.differences is not None:
            return _project(self.differences.second(X, Y, h), self.chi_sel_T)
        f0 = np.asarray(self.f_smooth(X)) if fX is None else fX
        # the four shifted states in one batch of the smooth right-hand side
        f = np.asarray(self.f_smooth(np.concatenate([X + h * Y, X - h * Y, X + 2 * h * Y, X - 2 * h * Y])))
        f1, fm1, f2, fm2 = np.split(f, 4)
        d = (16.0 * (f1 + fm1) - (f2 + fm2) - 30.0 * f0) / 12.0
        return _project(d / h**2, self.chi_sel_T)

    # ------------------------------------------------------------------ full f and the reduced ODE (9)
    def f(self, X: np.ndarray) -> np.ndarray:
        """f(x) = f_s(x) + sum_j b_j g_j(c_j . x + s0_j) at rows of X."""
        out = np.array(self.f_smooth(X), dtype=float)
        for db in self.deadbands:
            s = X @ np.asarray(db.c, dtype=float) + db.s0
            out += np.outer(fourier.dead_band_values(s, db.K, db.delta), db.b)
        return out

    def reduced_rhs(self, xi_sel: np.ndarray) -> np.ndarray:
        """d xi_n/dt = lambda_n xi_n + chi_n^T f(x) for b = +1 modes (Eq. 9); xi_sel (P,) or (P, N)."""
        xs = np.atleast_2d(np.asarray(xi_sel, dtype=complex).T).T
        X = self.physical(xs.reshape(self.n_pairs, -1))
        out = self.lam[self.sel][:, None] * xs.reshape(self.n_pairs, -1) + (self.f(X) @ self.chi_sel_T.T).T
        return out.reshape(np.shape(xi_sel))

    # ------------------------------------------------------------------ dead bands on the phase grid
    def deadband_arguments(self, A: np.ndarray):
        """For each dead band, (s0, Y) with s(theta) = s0 + Re(Y e^{i theta}) at order 0.

        xi^(0)_n = A_n e^{i theta} (Eq. 20) gives c . x = 2 Re(sum_n (c . phi_n) A_n e^{i theta}).
        """
        return [(db.s0, 2.0 * complex(cp @ A)) for db, cp in zip(self.deadbands, self._db_phi)]
