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
  for a dead band the exact crossing sum (1/2) K sum_c +/- y1(theta_c)^2 / |s'(theta_c)|
  of its second derivative K [delta(s - delta) - delta(s + delta)].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import fourier, kernels, symbolic
from .system import ModalSystem


_FORCING: dict = {}


def _numeric_forcing(order: int):
    """The plan's forcing terms with float coefficients (cached: sympy numbers are slow to convert)."""
    f = _FORCING.get(order)
    if f is None:
        f = [[(complex(c), k, js) for c, k, js in terms] for terms in symbolic.plan(order).forcing]
        _FORCING[order] = f
    return f


class DeadBandTerms:
    """Fourier coefficients of a dead band's parts of F^(1), D F[.] and D^2 F[., .] at one order-0 state.

    F^(1) is always exact: the force on the contact window integrated in closed form
    (the describing function and its harmonics). The derivative terms of Eqs.
    (19b)-(19c) are exact (``width == 0``: the window, and the crossing sums
    K [sum_{s=+delta} - sum_{s=-delta}] y(theta_c)^2 / |s'(theta_c)| of the
    distributional second derivative) or regularised (``width > 0``: g_w' and g_w''
    of the Gaussian-convolved dead band on a fine phase grid; :func:`smoothed_terms`
    supplies the coefficients ``G1`` of g_w' on that grid and the argument ``sf`` there,
    from which g_w'' is computed on first use: only the third order needs it).
    """

    def __init__(self, db, s0: float, Y: complex, n: int, fine: int, sf=None, G1s=None, g_row=-1, win=None,
                 derivatives: bool = True):
        self.db, self.s0, self.Y, self.n = db, s0, Y, n
        self.smooth = db.width > 0
        self.m = fourier.harmonics(n)
        self.win = fourier.Window(fourier.contact(s0, Y, db.delta), n) if win is None else win
        self.active = not self.win.empty
        self._T1 = None
        if self.smooth:
            self.active_d = G1s is not None
            # G1 is row g_row of the stack G1s (one per dead band and batch), which the batched products read
            self._G1s, self._g_row = G1s, g_row
            self._G1 = None if G1s is None else G1s[g_row]
            self._sf, self._g2 = sf, None
            self.nf = len(sf) if sf is not None else fine
        else:
            self.active_d = self.active and derivatives

    @property
    def T1(self) -> np.ndarray:
        """The product matrix of g'(s(theta)) on the N harmonics (built on first use)."""
        if self._T1 is None and self.active_d:
            if self.smooth:
                self._T1 = self._G1[_fine_grid(self.nf, self.n)[1]]
                self._T1[self.n // 2, :] = 0.0
            else:
                self._T1 = self.db.K * self.win.T
        return self._T1

    @property
    def g2(self) -> np.ndarray:
        """g_w''(s(theta)) on the fine grid."""
        if self._g2 is None:
            self._g2 = fourier.smoothed_curvature(self._sf, self.db.K, self.db.delta, self.db.width)
        return self._g2

    def _fine(self, c: np.ndarray) -> np.ndarray:
        cf = np.zeros(self.nf, dtype=complex)
        cf[self.m % self.nf] = c
        return np.real(fourier.synthesize(cf))

    def _coarse(self, gf: np.ndarray) -> np.ndarray:
        out = fourier.coefficients(gf)[self.m % self.nf]
        out[self.n // 2] = 0.0
        return out

    def force(self) -> np.ndarray:
        """Coefficients of g(s(theta)) (Eq. A.15 under the order-0 motion), exact."""
        if not self.active:
            return np.zeros(self.n, dtype=complex)
        return fourier.dead_band_force(self.s0, self.Y, self.db.K, self.db.delta, self.n, self.win)

    def jvp(self, c: np.ndarray) -> np.ndarray:
        """Coefficients of g'(s(theta)) y(theta) for y = sum_k c_k e^{ik theta} (band-limited product)."""
        if not self.active_d:
            return np.zeros(self.n, dtype=complex)
        if self.smooth:  # T1 c without building T1
            return kernels.toeplitz_apply(self._G1, _fine_grid(self.nf, self.n)[1], c, self.n // 2)
        return np.einsum("mk,k->m", self.T1, c)  # no BLAS: tiny products, no thread contention

    def second(self, c: np.ndarray) -> np.ndarray:
        """Coefficients of g''(s(theta)) y(theta)^2 (the 1/2 of Eq. 19c not included)."""
        if not self.active_d:
            return np.zeros(self.n, dtype=complex)
        if self.smooth:
            return self._coarse(self.g2 * self._fine(c) ** 2)
        cr = self.win.geo.crossings
        if not cr:
            return np.zeros(self.n, dtype=complex)
        th = np.array([x[0] for x in cr])
        sign = np.array([x[2] for x in cr])
        y = np.real(np.exp(1j * np.outer(th, self.m)) @ c)  # y at the crossings
        return fourier.crossing_sum(self.db.K * sign * y**2, cr, self.n)


def _smoothed_seconds(ts, C: np.ndarray) -> np.ndarray:
    """:meth:`DeadBandTerms.second` of smoothed dead bands ``ts`` on one fine grid for the signals C (rows), in
    one transform each way."""
    t0 = ts[0]
    nf, n, m = t0.nf, t0.n, t0.m
    cf = np.zeros((len(ts), nf), dtype=complex)
    cf[:, m % nf] = C
    y = np.real(fourier.synthesize(cf))
    todo = [t for t in ts if t._g2 is None]
    if todo:  # g_w'' of the stack in one pass (elementwise: the same values as one by one)
        db = t0.db
        for t, g in zip(todo, fourier.smoothed_curvature(np.array([t._sf for t in todo]), db.K, db.delta, db.width)):
            t._g2 = g
    g2 = np.array([t.g2 for t in ts])
    out = fourier.coefficients(g2 * y ** 2)[:, m % nf]
    out[:, n // 2] = 0.0
    return out


_FINE_GRIDS: dict = {}


def _fine_grid(nf: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """e^{i theta} on the nf-point grid and the index of the N-harmonic product matrix into the
    nf-point coefficients (cached per grid: they are rebuilt at every evaluation otherwise)."""
    g = _FINE_GRIDS.get((nf, n))
    if g is None:
        E = np.exp(1j * fourier.phase_grid(nf))
        d = np.arange(-(n - 1), n)
        g = (E, (d % nf)[fourier.toeplitz_index(n)])
        _FINE_GRIDS[(nf, n)] = g
    return g


def smoothed_terms(db, s0: float, Ys: np.ndarray, n: int, fine: int):
    """Regularised derivative terms of one dead band for several order-0 amplitudes Ys (M,).

    Returns, per amplitude, (sf, G1s, row): sf = s(theta) on the fine grid (for g_w'') and the stack G1s of the
    Fourier coefficients of g_w'(s(theta)), whose row ``row`` is this amplitude's; or (None, None, -1) where s
    stays more than 8 widths inside the clearance (the terms vanish to rounding there).
    """
    out = [(None, None, -1)] * len(Ys)
    near = np.flatnonzero(abs(s0) + np.abs(Ys) > db.delta - 8.0 * db.width)
    if near.size == 0:
        return out
    # resolve the steepest smoothed crossing with >= 1.5 points per standard deviation in phase
    # (the trapezoid rule on a periodic Gaussian is then exact to ~exp(-2 pi^2 1.5^2) ~ 1e-19);
    # ``fine`` is the upper limit
    slope = np.sqrt(np.maximum(np.abs(Ys[near]) ** 2 - (db.delta - abs(s0)) ** 2, 0.0)).max()
    need = 1.5 * 2 * np.pi * max(slope, db.width) / db.width
    nf = int(min(max(2 ** int(np.ceil(np.log2(need))), 2 * n, 256), max(int(fine), 2 * n)))
    E, _ = _fine_grid(nf, n)
    sf = s0 + np.real(Ys[near, None] * E[None, :])
    G1 = fourier.coefficients(fourier.smoothed_slope(sf, db.K, db.delta, db.width))
    for j, i in enumerate(near):
        out[i] = (sf[j], G1, j)
    return out


def _in_contact(dbt, d: int, flag: str):
    """The batch members b whose terms dbt[b][d] of dead band d have ``flag`` set ("active": the exact window,
    "active_d": the derivative terms), as an index array, and those terms."""
    bs = [b for b in range(len(dbt)) if getattr(dbt[b][d], flag)]
    return np.array(bs, dtype=np.int64), [dbt[b][d] for b in bs]


def _add_outer(out: np.ndarray, bs: np.ndarray, proj: np.ndarray, V: np.ndarray) -> None:
    """out[b] += np.outer(proj, V[r]) for each b = bs[r] (distinct), in one broadcast product."""
    out[bs] += proj[None, :, None] * V[:, None, :]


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
    fine : int
        Largest phase grid for smoothed dead bands (``DeadBand.width > 0``); the grid
        used resolves the steepest smoothed crossing (see :func:`smoothed_terms`).
    """

    def __init__(self, system: ModalSystem, order: int, n_phase: int = 128, fine: int = 4096):
        self.fine = int(fine)
        self.sys = system
        self.order = int(order)
        self.plan = symbolic.plan(self.order)
        self._forcing = _numeric_forcing(self.order)
        # whether an evaluation to order k needs the derivative terms D F, D^2 F: its forcing F^(1..k) has them,
        # or the slow derivatives D_j P_1 of X_1..X_(k-1) (each a D F)
        self._derivatives = {k: any(dorder > 0 for terms in self._forcing[:k] for _, dorder, _ in terms)
                             or any(nd[0] == "DP" for j in range(1, k) for nd in self.plan.X_needs[j])
                             for k in range(1, self.order + 1)}
        self.n = int(n_phase)
        self.m = fourier.harmonics(self.n)
        self.theta = fourier.phase_grid(self.n)
        self.E = np.exp(1j * self.theta)
        self._neg = (-np.arange(self.n)) % self.n
        self._phi_sel = system.phi[:, system.sel]
        self._lamk = system.lam_kappa[system.sel][None, :, None]

    # ------------------------------------------------------------------ building blocks
    def _signal(self, cphi: np.ndarray, Xsel: np.ndarray) -> np.ndarray:
        """Harmonics of c . x for x = 2 Re(sum_n phi_n xi_n): sum_n (c.phi_n) X_n(k) + conj of k -> -k."""
        s = np.einsum("p,pn->n", cphi, Xsel)
        return s + np.conj(s[self._neg])

    def _physical(self, xi: np.ndarray) -> np.ndarray:
        """Rows (B*N, n) of the physical perturbation of modal series xi (B, P, N)."""
        return kernels.physical(self._phi_sel, np.asarray(xi, dtype=complex))

    def _jac_product(self, x0: np.ndarray, X: np.ndarray, xi: np.ndarray, dbt) -> np.ndarray:
        """Fourier coefficients of D F(xi^(0))[xi] (the b = +1 rows), xi given by X / xi (B, P, N).

        D F[xi] = chi^T J_f(x0) x + lambda^kappa xi with x = phi xi (Eqs. 14, 19b);
        each dead band adds g'(s) c . x (:class:`DeadBandTerms`).
        """
        B = xi.shape[0]
        g = self.sys.jvp(x0, self._physical(xi)).reshape(B, self.n, -1).transpose(0, 2, 1) + self._lamk * xi
        out = fourier.coefficients(g)
        for d, (proj, cphi) in enumerate(zip(self.sys._db_proj, self.sys._db_phi)):
            bs, ts = _in_contact(dbt, d, "active_d")
            if not ts:
                continue
            if ts[0].smooth:  # the batch's rows in one call
                v = kernels.deadband_jvps(ts[0]._G1s, np.array([t._g_row for t in ts]), X, bs, cphi, self._neg)
            else:
                v = np.array([t.jvp(c) for t, c in zip(ts, kernels.signals(X, bs, cphi, self._neg))])
            _add_outer(out, bs, proj, v)
        return out

    def _add_deadband_forces(self, term: np.ndarray, dbt) -> None:
        """Add each dead band's exact part of F^(1), chi^T b g(s(theta)) (:meth:`DeadBandTerms.force`), to
        ``term`` (B, P, N): one compiled call per dead band for the batch members in contact; each term[b] gets
        its dead bands in order, as one by one."""
        for d, proj in enumerate(self.sys._db_proj):
            bs, ts = _in_contact(dbt, d, "active")
            if not ts:
                continue
            C = np.empty((len(ts), 3), dtype=complex)  # harmonics 0, 1, -1 of each s(theta), as sinusoid_coefficients
            C[:, 0] = [t.s0 for t in ts]
            C[:, 1] = [t.Y / 2 for t in ts]
            C[:, 2] = [np.conj(t.Y) / 2 for t in ts]
            db = ts[0].db
            f = kernels.deadband_forces(np.array([t.win.w for t in ts]), np.array([t.win.signed for t in ts]),
                                        C, float(db.delta), float(db.K))
            _add_outer(term, bs, proj, f)

    def _second(self, x0: np.ndarray, X1: np.ndarray, x1: np.ndarray, dbt, fx0=None) -> np.ndarray:
        """Fourier coefficients of D^2 F(xi^(0))[xi^(1), xi^(1)] (without the 1/2), (B, P, N); ``fx0``: f_s(x0)."""
        B = X1.shape[0]
        d2 = self.sys.second_difference(x0, x1, fx0)
        out = fourier.coefficients(d2.reshape(B, self.n, -1).transpose(0, 2, 1))
        for d, bs, v in self._deadband_seconds(X1, dbt):  # each out[b] gets its dead bands in order
            _add_outer(out, bs, self.sys._db_proj[d], v)
        return out

    def _deadband_seconds(self, X1: np.ndarray, dbt) -> list:
        """[(d, bs, V)]: rows V[r] of the coefficients of g_d''(s) y_d^2 for the batch members bs in contact with
        dead band d; the smoothed ones share its fine grid and are transformed together (row by row the same
        transforms)."""
        out = []
        for d, cphi in enumerate(self.sys._db_phi):
            bs, ts = _in_contact(dbt, d, "active_d")
            if not ts:
                continue
            C = kernels.signals(X1, bs, cphi, self._neg)
            out.append((d, bs, _smoothed_seconds(ts, C) if ts[0].smooth else np.array([t.second(c) for t, c in
                                                                                         zip(ts, C)])))
        return out

    def _harmonic(self, n: int, store: dict) -> np.ndarray:
        """X_n(m) from the plan (Eqs. 26, 30) with C_p^(n) = 0 at m = b = 1 and Nyquist dropped."""
        args = []
        for nd in self.plan.X_needs[n]:
            key = ("P", nd[1]) if nd[0] == "P" else ("DP", nd[1], nd[2])
            args.append(store[key])
        with np.errstate(divide="ignore", invalid="ignore"):
            X = np.asarray(self.plan.X[n](self.m, 1, self.sys.omega, *args), dtype=complex)
        X = np.array(np.broadcast_to(X, args[0].shape), dtype=complex)
        X[..., 1] = 0.0  # resonant harmonic: C_p^(n) = 0
        X[..., self.n // 2] = 0.0
        return X

    # ------------------------------------------------------------------ the expansion
    def _evaluate(self, Ab: np.ndarray, order: int) -> dict:
        """The expansion at a batch of amplitude sets Ab (B, P): S (B, order, P), X, xi, store, contacts."""
        sysm, n, P = self.sys, self.n, self.sys.n_pairs
        B = Ab.shape[0]
        xi0 = Ab[:, :, None] * self.E[None, None, :]
        X0 = np.zeros((B, P, n), dtype=complex)
        X0[:, :, 1] = Ab
        x0 = self._physical(xi0)
        contacts = self._deadband_terms(Ab, self._derivatives[order])
        store: dict = {}
        X, xi = [X0], [xi0]
        S = np.zeros((B, order, P), dtype=complex)
        x1 = fx0 = None  # fx0: f_s(x0), evaluated for F^(1) and reused by D^2 F
        for k in range(1, order + 1):
            Pk = np.zeros((B, P, n), dtype=complex)
            for c, dorder, js in self._forcing[k - 1]:
                if dorder == 0:  # F^(1) = F(xi^(0)) (Eq. 19a)
                    fx0 = np.asarray(sysm.f_smooth(x0))
                    g = sysm.forcing_smooth(x0, fx0).reshape(B, n, P).transpose(0, 2, 1) + self._lamk * xi0
                    term = fourier.coefficients(g)
                    self._add_deadband_forces(term, contacts)
                elif dorder == 1:  # D F[xi^(j)] (Eqs. 19b, 19c)
                    j = js[0]
                    term = self._jac_product(x0, X[j], xi[j], contacts)
                elif dorder == 2 and js == (1, 1):  # D^2 F[xi^(1), xi^(1)] (Eq. 19c)
                    if x1 is None:
                        x1 = self._physical(xi[1])
                    term = self._second(x0, X[1], x1, contacts, fx0)
                else:  # pragma: no cover - order > 3
                    raise NotImplementedError(f"forcing term D^{dorder}F{js} (order > 3)")
                Pk += c * term
            store[("P", k)] = Pk
            # secular amplitude D_k A (Eqs. 24, 29, 31): P_k at m = b = 1
            sargs = [store[("P", nd[1])][..., 1] for nd in self.plan.S_needs[k]]
            S[:, k - 1] = self.plan.S[k](*sargs)
            if k < order:
                # slow derivatives D_j P_1 needed by X_k: D_j F^(1) = D F[D_j xi^(0)], D_j xi^(0) = (D_j A) e^{i theta}
                for nd in self.plan.X_needs[k]:
                    if nd[0] == "DP" and ("DP", nd[1], nd[2]) not in store:
                        if nd[1] != 1:  # pragma: no cover
                            raise NotImplementedError(f"D_{nd[2]} P_{nd[1]} (order > 3)")
                        XD = np.zeros((B, P, n), dtype=complex)
                        XD[:, :, 1] = S[:, nd[2] - 1]
                        store[("DP", 1, nd[2])] = self._jac_product(x0, XD, XD[:, :, 1:2] * self.E, contacts)
                Xk = self._harmonic(k, store)
                X.append(Xk)
                xi.append(fourier.synthesize(Xk))
        return dict(S=S, X=X, xi=xi, store=store, contacts=contacts)

    def _deadband_terms(self, Ab: np.ndarray, derivatives: bool = True) -> list:
        """DeadBandTerms per amplitude set and dead band (the smoothed ones vectorised over the batch); without
        ``derivatives`` only their forces (an evaluation whose forcing has no D F: the first order)."""
        sysm, n = self.sys, self.n
        B = Ab.shape[0]
        args = [sysm.deadband_arguments(a) for a in Ab]
        out = [[None] * len(sysm.deadbands) for _ in range(B)]
        for d, db in enumerate(sysm.deadbands):
            s0 = args[0][d][0]
            Ys = np.array([args[b][d][1] for b in range(B)])
            smooth = db.width > 0 and derivatives
            sm = smoothed_terms(db, s0, Ys, n, self.fine) if smooth else [(None, None, -1)] * B
            for b, win in enumerate(fourier.Window.batch(s0, Ys, db.delta, n)):
                out[b][d] = DeadBandTerms(db, s0, args[b][d][1], n, self.fine, *sm[b], win=win,
                                          derivatives=derivatives)
        return out

    def terms(self, A, order: int | None = None) -> Terms:
        """Evaluate the expansion to ``order`` (default: the instance's) at amplitudes A (P,) complex."""
        order = self.order if order is None else int(order)
        if not 1 <= order <= self.order:
            raise ValueError(f"order {order} outside 1..{self.order}")
        A = np.asarray(A, dtype=complex).reshape(1, self.sys.n_pairs)
        r = self._evaluate(A, order)
        return Terms(A[0], order, r["S"][0], [x[0] for x in r["X"]], [x[0] for x in r["xi"]],
                     {k: v[0] for k, v in r["store"].items()}, r["contacts"][0])

    def secular(self, Ab, order: int | None = None) -> np.ndarray:
        """D_k A for a batch of amplitude sets Ab (B, P): (B, order, P) (one vectorised evaluation)."""
        order = self.order if order is None else int(order)
        if not 1 <= order <= self.order:
            raise ValueError(f"order {order} outside 1..{self.order}")
        Ab = np.asarray(Ab, dtype=complex).reshape(-1, self.sys.n_pairs)
        return self._evaluate(Ab, order)["S"]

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
