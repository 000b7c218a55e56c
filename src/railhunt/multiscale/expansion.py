"""Numerical evaluation of the multiple-scales expansion to third order (Eqs. 20-36).

For the slow amplitudes A_n = (a_n/2) e^{i theta_n} (Eq. 21b) of the b = +1 member
of each principal pair, :meth:`Expansion.terms` evaluates, on a uniform phase grid,

* xi^(0)_n = A_n e^{i theta} (Eq. 20) and the Fourier coefficients
  Phi_n^(m) of F^(1) (Eq. 23),
* xi^(1) from the harmonics X_1(m) (Eq. 26), zeta_n^(m) of F^(2) (Eq. 28),
* xi^(2) from X_2(m) (Eq. 30, needs D_1 Phi^(m)), eta_n^(1) of F^(3) (Eq. 32),

following the symbolic plan of :mod:`.symbolic` (which terms make F^(n), which
placeholders each X_n and D_n A take). The secular amplitudes S_k = D_k A (Eqs.
24, 29, 31, with C_p^(n) = 0) give the modulation equations (34a)-(34f); the
k-th approximation sums the first k of them with epsilon = 1 (Eqs. 36b, 36c) and
reconstructs xi = sum_{j<k} xi^(j) (Eq. 36a).

Ingredients of F^(n) (Eq. 19) on the grid:
* F_p(xi^(0)) - the smooth part by FFT, each dead band exactly;
* D F[xi^(j)] - the modal Jacobian chi^T J_f(x0) phi times xi^(j) plus
  lambda^kappa xi^(j); for a dead band the contact window times the band-limited
  c . x^(j), integrated exactly;
* (1/2) D^2 F[xi^(1), xi^(1)] - a central second difference of the smooth part;
  for a dead band the exact crossing sum (1/2) K sum_c y1(theta_c)^2 / |s'(theta_c)|
  of its second derivative K [delta(s - delta) + delta(s + delta)].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import fourier, symbolic
from .system import ModalSystem


@dataclass
class Terms:
    """One evaluation of the expansion at amplitudes A (b = +1 modes).

    ``S[k-1]`` (P,) is D_k A (k = 1..order); ``X[j]`` (P, N) the harmonics of
    xi^(j) (FFT order) and ``xi[j]`` (P, N) its values on the phase grid,
    j = 0..order-1; ``placeholders`` the Fourier arrays P_j (Phi, zeta, eta) and D_k P_j.
    """

    A: np.ndarray
    order: int
    S: np.ndarray
    X: list
    xi: list
    placeholders: dict = field(default_factory=dict)
    contacts: list = field(default_factory=list)


class Expansion:
    """The method of multiple scales for a :class:`ModalSystem`, orders 1-3.

    Parameters
    ----------
    system : ModalSystem
    order : int
        Highest order evaluated (1, 2 or 3).
    n_phase : int
        Points of the uniform phase grid (even; 64-256 for the vehicle).
    """

    def __init__(self, system: ModalSystem, order: int, n_phase: int = 128):
        self.sys = system
        self.order = int(order)
        self.plan = symbolic.plan(self.order)
        self.n = int(n_phase)
        self.m = fourier.harmonics(self.n)
        self.theta = fourier.phase_grid(self.n)
        self.E = np.exp(1j * self.theta)

    # ------------------------------------------------------------------ building blocks
    def _signal(self, cphi: np.ndarray, Xsel: np.ndarray) -> np.ndarray:
        """Harmonics of c . x for x = 2 Re(sum_n phi_n xi_n): sum_n (c.phi_n) X_n(k) + conj of k -> -k."""
        s = cphi @ Xsel
        return s + np.conj(s[(-np.arange(self.n)) % self.n])

    def _jac_product(self, x0: np.ndarray, X: np.ndarray, xi: np.ndarray, contacts) -> np.ndarray:
        """Fourier coefficients of D F(xi^(0))[xi] (the b = +1 rows), xi given by X / xi (P, N).

        D F[xi] = chi^T J_f(x0) x + lambda^kappa xi with x = phi xi (Eqs. 14, 19b);
        for each dead band the contact window times c . x, integrated exactly.
        """
        g = self.sys.jvp(x0, self.sys.physical(xi)).T + self.sys.lam_kappa[self.sys.sel][:, None] * xi
        out = fourier.coefficients(g)
        for db, proj, cphi, win in zip(self.sys.deadbands, self.sys._db_proj, self.sys._db_phi, contacts):
            if not win.empty:
                out += np.outer(proj, db.K * win.apply(self._signal(cphi, X)))
        return out

    def _second(self, x0: np.ndarray, X1: np.ndarray, x1: np.ndarray, contacts) -> np.ndarray:
        """Fourier coefficients of D^2 F(xi^(0))[xi^(1), xi^(1)] (without the 1/2)."""
        out = fourier.coefficients(self.sys.second_difference(x0, x1).T)
        for db, proj, cphi, win in zip(self.sys.deadbands, self.sys._db_proj, self.sys._db_phi, contacts):
            cr = win.geo.crossings
            if cr:
                c = self._signal(cphi, X1)
                th = np.array([t for t, _ in cr])
                vals = np.real(np.exp(1j * np.outer(th, self.m)) @ c)  # y1 at the crossings
                out += np.outer(proj, fourier.crossing_sum(db.K * vals**2, cr, self.n))
        return out

    def _harmonic(self, n: int, store: dict) -> np.ndarray:
        """X_n(m) from the plan (Eqs. 26, 30) with C_p^(n) = 0 at m = b = 1 and Nyquist dropped."""
        args = []
        for nd in self.plan.X_needs[n]:
            key = ("P", nd[1]) if nd[0] == "P" else ("DP", nd[1], nd[2])
            args.append(store[key])
        with np.errstate(divide="ignore", invalid="ignore"):
            X = np.asarray(self.plan.X[n](self.m[None, :], 1, self.sys.omega, *args), dtype=complex)
        X = np.broadcast_to(X, (self.sys.n_pairs, self.n)).copy()
        X[:, 1] = 0.0  # resonant harmonic: C_p^(n) = 0
        X[:, self.n // 2] = 0.0
        return X

    # ------------------------------------------------------------------ the expansion
    def terms(self, A, order: int | None = None) -> Terms:
        """Evaluate the expansion to ``order`` (default: the instance's) at amplitudes A (P,) complex."""
        order = self.order if order is None else int(order)
        if not 1 <= order <= self.order:
            raise ValueError(f"order {order} outside 1..{self.order}")
        sysm, n, P = self.sys, self.n, self.sys.n_pairs
        A = np.asarray(A, dtype=complex).reshape(P)
        lamk = sysm.lam_kappa[sysm.sel][:, None]
        xi0 = A[:, None] * self.E[None, :]
        X0 = np.zeros((P, n), dtype=complex)
        X0[:, 1] = A
        x0 = sysm.physical(xi0)
        args_db = sysm.deadband_arguments(A)
        contacts = [fourier.Window(fourier.contact(s0, Y, db.delta), n) for db, (s0, Y) in zip(sysm.deadbands, args_db)]
        store: dict = {}
        X, xi = [X0], [xi0]
        S = np.zeros((order, P), dtype=complex)
        x1 = None
        for k in range(1, order + 1):
            Pk = np.zeros((P, n), dtype=complex)
            for coef, dorder, js in self.plan.forcing[k - 1]:
                c = complex(coef)
                if dorder == 0:  # F^(1) = F(xi^(0)) (Eq. 19a)
                    g = sysm.forcing_smooth(x0).T + lamk * xi0
                    term = fourier.coefficients(g)
                    for db, proj, (s0, Y), win in zip(sysm.deadbands, sysm._db_proj, args_db, contacts):
                        if not win.empty:
                            term += np.outer(proj, fourier.dead_band_force(s0, Y, db.K, db.delta, n, win))
                elif dorder == 1:  # D F[xi^(j)] (Eqs. 19b, 19c)
                    j = js[0]
                    term = self._jac_product(x0, X[j], xi[j], contacts)
                elif dorder == 2 and js == (1, 1):  # D^2 F[xi^(1), xi^(1)] (Eq. 19c)
                    if x1 is None:
                        x1 = sysm.physical(xi[1])
                    term = self._second(x0, X[1], x1, contacts)
                else:  # pragma: no cover - order > 3
                    raise NotImplementedError(f"forcing term D^{dorder}F{js} (order > 3)")
                Pk += c * term
            store[("P", k)] = Pk
            # secular amplitude D_k A (Eqs. 24, 29, 31): P_k at m = b = 1
            sargs = [store[("P", nd[1])][:, 1] for nd in self.plan.S_needs[k]]
            S[k - 1] = self.plan.S[k](*sargs)
            if k < order:
                # slow derivatives D_j P_1 needed by X_k: D_j F^(1) = D F[D_j xi^(0)], D_j xi^(0) = (D_j A) e^{i theta}
                for nd in self.plan.X_needs[k]:
                    if nd[0] == "DP" and ("DP", nd[1], nd[2]) not in store:
                        if nd[1] != 1:  # pragma: no cover
                            raise NotImplementedError(f"D_{nd[2]} P_{nd[1]} (order > 3)")
                        XD = np.zeros((P, n), dtype=complex)
                        XD[:, 1] = S[nd[2] - 1]
                        store[("DP", 1, nd[2])] = self._jac_product(x0, XD, XD[:, 1:2] * self.E[None, :], contacts)
                Xk = self._harmonic(k, store)
                X.append(Xk)
                xi.append(fourier.synthesize(Xk))
        return Terms(A, order, S, X, xi, store, contacts)

    # ------------------------------------------------------------------ modulation equations
    def rates_by_order(self, a, theta, order: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """D_k a_n and D_k theta_n (Eqs. 34a-34f), arrays (order, P)."""
        a = np.asarray(a, dtype=float)
        theta = np.asarray(theta, dtype=float)
        t = self.terms(a / 2 * np.exp(1j * theta), order)
        Da = np.real(self.plan.Da(a[None, :], theta[None, :], t.S))
        Dth = np.real(self.plan.Dtheta(a[None, :], theta[None, :], t.S))
        return Da, Dth

    def rates(self, a, theta, order: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """da_n/dt and dtheta_n/dt of the k-th approximation (Eqs. 36b, 36c, epsilon = 1)."""
        Da, Dth = self.rates_by_order(a, theta, order)
        return Da.sum(axis=0), Dth.sum(axis=0)

    # ------------------------------------------------------------------ reconstruction
    def modal_series(self, t: Terms, order: int | None = None) -> np.ndarray:
        """xi_n(theta) of the k-th approximation, sum_{j<k} xi^(j) (Eq. 36a; b = +1 modes, (P, N))."""
        k = t.order if order is None else int(order)
        return sum(t.xi[j] for j in range(k))

    def harmonics_of(self, t: Terms, order: int | None = None) -> np.ndarray:
        """Harmonic coefficients (P, N) of the k-th approximation's xi (Eq. 36a)."""
        k = t.order if order is None else int(order)
        return sum(t.X[j] for j in range(k))

    def component(self, t: Terms, index: int, order: int | None = None, refine: int = 4) -> np.ndarray:
        """Perturbation x_index(theta) of the k-th approximation on a ``refine``-times finer grid."""
        Xs = self.harmonics_of(t, order)
        c = self._signal(self.sys.phi[index, self.sys.sel], Xs)
        nf = refine * self.n
        cf = np.zeros(nf, dtype=complex)
        h = self.m
        cf[h % nf] = c
        return np.real(fourier.synthesize(cf))

    def order_sizes(self, t: Terms) -> dict:
        """Sizes of the successive orders: |D_k A| / |A| (1/s) and max|xi^(j)| / max|xi^(0)|."""
        nA = np.linalg.norm(t.A)
        rate = [float(np.linalg.norm(t.S[k]) / nA) if nA > 0 else float("nan") for k in range(t.order)]
        x0 = np.abs(t.xi[0]).max()
        recon = [float(np.abs(t.xi[j]).max() / x0) if x0 > 0 else float("nan") for j in range(1, len(t.xi))]
        return {"rate": rate, "recon": recon}
