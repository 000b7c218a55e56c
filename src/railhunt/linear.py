"""Linear stability: static equilibrium, Jacobian A(V), biorthonormal eigenpairs, hunting speed.

Kim & Seok (2010), Eqs. (4)-(8): the perturbation about the equilibrium obeys
dx/dt = A x + f(x); its right eigenvectors ``phi`` and the adjoint (left)
eigenvectors ``chi`` are scaled so that ``chi^T phi = I`` and
``chi^T A phi = diag(lambda)``.

The hunting (linear critical) speed is where the tracked critical eigenvalue
pair crosses the imaginary axis, found by root finding on its real part, not by
a grid maximum. Modes are tracked across speed by eigenvector overlap.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from scipy.optimize import brentq, linear_sum_assignment

from . import dofs
from .params import kmh_to_ms, ms_to_kmh


class ConvergenceError(RuntimeError):
    """A Newton iteration, root finding or mode tracking that failed; the message says where."""


# --------------------------------------------------------------------------- equilibrium
def static_guess(p) -> np.ndarray:
    """Vertical static deflections from the load path: wheel-rail, primary, secondary springs.

    A starting point for Newton that has every wheel loaded (the saturation factor
    divides by the normal force, which vanishes at x = 0).
    """
    from .params import P_INDEX

    g = lambda n: p[P_INDEX[n]]  # noqa: E731
    grav = g("g")
    load_ws = (g("m_c") / 4 + g("m_t") / 2 + g("m_w")) * grav  # per wheelset
    d_rail = load_ws / (2 * g("K_rz"))
    d_prim = (g("m_c") / 2 + g("m_t")) * grav / (4 * g("K_pz")) if g("K_pz") > 0 else 0.0
    d_sec = g("m_c") * grav / (4 * g("K_sz")) if g("K_sz") > 0 else 0.0
    x = np.zeros(dofs.N_STATES)
    for ws in dofs.WHEELSETS:
        x[dofs.q_index(f"z_{ws}")] = -d_rail
    for b in dofs.BOGIES:
        x[dofs.q_index(f"z_{b}")] = -d_rail - d_prim
    x[dofs.q_index("z_c")] = -d_rail - d_prim - d_sec
    return x


def equilibrium(model, p, V: float, c=None, tol: float = 1e-12, max_iter: int = 20, x0=None) -> np.ndarray:
    """Static equilibrium x_eq with F(x_eq; p, V) = 0 (Newton-Raphson).

    Gravity makes the vertical states non-zero; on tangent track the lateral
    states stay zero by symmetry. ``tol`` applies to ``max |F|`` scaled by the
    gravity acceleration (so it is dimensionless).
    """
    c = model.coefficients(p) if c is None else c
    x = static_guess(p) if x0 is None else np.array(x0, dtype=float)
    scale = 9.81
    res = np.inf
    for _ in range(max_iter):
        F = model.f(x, p, V, c)
        res = np.max(np.abs(F)) / scale
        if not np.isfinite(res):
            break
        if res < tol:
            return x
        A = model.J(x, p, V, c)
        try:
            x = x - np.linalg.solve(A, F)
        except np.linalg.LinAlgError as e:
            raise ConvergenceError(f"equilibrium at V = {ms_to_kmh(V):.2f} km/h: singular Jacobian ({e})") from None
    raise ConvergenceError(
        f"equilibrium at V = {ms_to_kmh(V):.2f} km/h did not converge in {max_iter} Newton steps "
        f"(residual max|F|/g = {res:.3e}, tolerance {tol:.1e})"
    )


def jacobian(model, p, V: float, c=None, x_eq=None, **kw) -> tuple[np.ndarray, np.ndarray]:
    """Jacobian A(V) at the static equilibrium and the equilibrium itself."""
    c = model.coefficients(p) if c is None else c
    x_eq = equilibrium(model, p, V, c, **kw) if x_eq is None else x_eq
    return model.J(x_eq, p, V, c), x_eq


# --------------------------------------------------------------------------- eigenpairs
@dataclass
class Eigen:
    """Eigenvalues ``lam`` with right vectors ``phi`` (columns) and adjoint vectors ``chi`` (columns).

    Biorthonormal: ``chi.T @ phi = I`` and ``chi.T @ A @ phi = diag(lam)`` (Eqs. 7, 8).
    """

    lam: np.ndarray
    phi: np.ndarray
    chi: np.ndarray

    def residual_biorthonormality(self, A: np.ndarray | None = None) -> float:
        n = self.lam.size
        r = np.abs(self.chi.T @ self.phi - np.eye(n)).max()
        if A is not None:
            r = max(r, np.abs(self.chi.T @ A @ self.phi - np.diag(self.lam)).max() / max(1.0, np.abs(self.lam).max()))
        return float(r)


def eigen(A: np.ndarray, cluster_tol: float = 1e-6) -> Eigen:
    """All eigenpairs of A, biorthonormalised.

    Left eigenvectors from LAPACK satisfy ``vl^H A = lam vl^H``, so ``chi = conj(vl)``
    satisfies ``chi^T A = lam chi^T``; each ``chi_j`` is scaled so ``chi_j^T phi_j = 1``.
    Distinct eigenvalues make ``chi_i^T phi_j = 0`` for ``i != j`` automatically; clusters of
    eigenvalues equal to ``cluster_tol`` (relative) are biorthonormalised as blocks. Each right vector is
    first scaled to unit length with its largest component real.
    """
    lam, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    order = np.lexsort((-lam.imag, -lam.real))
    lam, vl, vr = lam[order], vl[:, order], vr[:, order]
    k = np.argmax(np.abs(vr), axis=0)
    vr = vr * (np.abs(vr[k, np.arange(vr.shape[1])]) / vr[k, np.arange(vr.shape[1])])
    vr /= np.linalg.norm(vr, axis=0)
    chi = np.conj(vl)
    # (nearly) repeated eigenvalues - the four wheelsets have identical contact modes - leave the
    # solver's vectors non-biorthogonal inside their eigenspace: biorthonormalise each cluster as a block
    done = np.zeros(lam.size, dtype=bool)
    for i in range(lam.size):
        if done[i]:
            continue
        cl = np.where(~done & (np.abs(lam - lam[i]) <= cluster_tol * max(1.0, abs(lam[i]))))[0]
        B = chi[:, cl].T @ vr[:, cl]
        if np.linalg.cond(B) > 1e12:
            raise ConvergenceError(
                f"eigen: defective or nearly defective eigenvalue {lam[i]:.6g}; cannot biorthonormalise"
            )
        chi[:, cl] = chi[:, cl] @ np.linalg.inv(B).T
        done[cl] = True
    return Eigen(lam, vr, chi)


def fix_phase(phi: np.ndarray, chi: np.ndarray, index: int = dofs.Y_W11) -> tuple[np.ndarray, np.ndarray]:
    """Scale a right/left pair so that ``phi[index] = 1`` (keeping ``chi^T phi = 1``).

    Fixing a component removes the eigensolver's arbitrary, speed-dependent phase,
    which would corrupt anything continued in speed.
    """
    s = phi[index]
    if abs(s) < 1e-14 * np.abs(phi).max():
        raise ConvergenceError(f"fix_phase: the mode has no {dofs.STATE_NAMES[index]} component")
    return phi / s, chi * s


def lateral_fraction(phi: np.ndarray) -> np.ndarray:
    """Fraction of each mode's displacement norm in lateral coordinates (y, psi, phi)."""
    m = dofs.lateral_mask()[: dofs.N_DOF]
    q = np.abs(np.atleast_2d(phi.T).T[: dofs.N_DOF]) ** 2
    return q[m].sum(axis=0) / q.sum(axis=0)


def mac(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between columns of u and columns of v (0..1)."""
    nu = np.linalg.norm(u, axis=0)
    nv = np.linalg.norm(v, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.abs(u.conj().T @ v) / np.outer(nu, nv)


# --------------------------------------------------------------------------- root locus
@dataclass
class RootLocus:
    """Eigenvalues over a speed grid, tracked: column ``j`` of ``lam`` is one mode branch.

    Only modes with ``Im(lambda) >= 0`` are kept (their conjugates are implied).
    ``phi`` holds the tracked right eigenvectors (n_speeds x 62 x n_modes).
    """

    v_kmh: np.ndarray
    lam: np.ndarray
    phi: np.ndarray
    x_eq: np.ndarray
    lateral: np.ndarray = field(default=None)


def _upper(e: Eigen):
    """Eigenpairs with Im(lambda) >= 0 (real ones and one member of each conjugate pair)."""
    keep = e.lam.imag >= 0
    return e.lam[keep], e.phi[:, keep], e.chi[:, keep]


def root_locus(model, p, v_kmh, c=None, eq_kw=None, min_freq_hz: float = 0.05) -> RootLocus:
    """Oscillatory eigenvalues of A(V) over ``v_kmh``, each branch tracked by eigenvector overlap.

    Only modes with frequency above ``min_freq_hz`` are tracked. Consecutive speeds
    are matched by the assignment that maximises the MAC of the eigenvectors (a
    small eigenvalue-distance term breaks ties); a mode without a match starts a
    new branch, a branch without one ends. Absent entries are NaN.
    """
    eq_kw = eq_kw or {}
    c = model.coefficients(p) if c is None else c
    v_kmh = np.asarray(v_kmh, dtype=float)
    if v_kmh.ndim != 1 or v_kmh.size < 2 or np.any(v_kmh <= 0) or np.any(np.diff(v_kmh) <= 0):
        raise ValueError(f"root_locus: speeds must be positive and increasing, got {v_kmh!r}")
    wmin = 2 * np.pi * min_freq_hz
    steps = []  # per speed: (lam, phi) of oscillatory modes, columns in branch order
    branch_of = []  # per speed: branch id of each column
    xeqs = []
    x_eq = None
    nb = 0
    for k, v in enumerate(v_kmh):
        A, x_eq = jacobian(model, p, kmh_to_ms(v), c, x0=x_eq, **eq_kw)
        lam, phi, _ = _upper(eigen(A))
        sel = lam.imag > wmin
        lam, phi = lam[sel], phi[:, sel]
        ids = np.full(lam.size, -1)
        if k > 0 and lam.size and steps[-1][0].size:
            lp, pp = steps[-1]
            cost = -mac(pp, phi) + 1e-3 * np.abs(lp[:, None] - lam[None, :]) / (1.0 + np.abs(lp[:, None]))
            r, col = linear_sum_assignment(cost)
            for a, b in zip(r, col):
                if -cost[a, b] > 0.5:
                    ids[b] = branch_of[-1][a]
        for b in np.where(ids < 0)[0]:
            ids[b] = nb
            nb += 1
        steps.append((lam, phi))
        branch_of.append(ids)
        xeqs.append(x_eq)
    lam_t = np.full((v_kmh.size, nb), np.nan + 1j * np.nan)
    phi_t = np.full((v_kmh.size, dofs.N_STATES, nb), np.nan + 1j * np.nan)
    for k, ((lam, phi), ids) in enumerate(zip(steps, branch_of)):
        lam_t[k, ids] = lam
        phi_t[k][:, ids] = phi
    rl = RootLocus(v_kmh, lam_t, phi_t, np.array(xeqs))
    lat = np.full((v_kmh.size, nb), np.nan)
    for k in range(v_kmh.size):
        ok = ~np.isnan(lam_t[k].real)
        lat[k, ok] = lateral_fraction(phi_t[k][:, ok])
    rl.lateral = lat
    return rl


# --------------------------------------------------------------------------- hunting speed
@dataclass
class HopfResult:
    """The linear critical (hunting) speed and the principal eigenpairs there."""

    v_cr_kmh: float
    omega: float
    lam1: complex
    lam3: complex
    kappa: complex
    phi: np.ndarray  # 62 x 4: phi_1, phi_2 = conj, phi_3, phi_4 = conj (Eq. 6)
    chi: np.ndarray  # 62 x 4, biorthonormal to phi
    x_eq: np.ndarray
    branch: int
    shadow_branch: int
    lam_all: np.ndarray

    @property
    def f_hopf_hz(self) -> float:
        return self.omega / (2 * np.pi)


def _pick(e: Eigen, phi_ref: np.ndarray, lam_ref: complex):
    """The eigenpair of ``e`` (Im >= 0) that best matches a reference mode."""
    lam, phi, chi = _upper(e)
    score = mac(phi_ref[:, None], phi)[0] - 1e-3 * np.abs(lam - lam_ref) / (1.0 + abs(lam_ref))
    j = int(np.argmax(score))
    return lam[j], phi[:, j], chi[:, j], j


def hunting_speed(model, p, rl: RootLocus, c=None, tol_kmh: float = 0.01, eq_kw=None, min_freq_hz: float = 0.05):
    """Lowest speed where a tracked oscillatory branch crosses to Re(lambda) > 0.

    Root finding (Brent) on the real part of the tracked eigenvalue, to ``tol_kmh``.
    Raises :class:`ConvergenceError` if no branch crosses within the grid.
    """
    eq_kw = eq_kw or {}
    c = model.coefficients(p) if c is None else c
    re = rl.lam.real
    crossings = []  # (k, j): branch j crosses between grid speeds k and k + 1
    for j in range(rl.lam.shape[1]):
        for k in range(rl.v_kmh.size - 1):
            if re[k, j] < 0 <= re[k + 1, j]:  # NaN (absent) compares False
                crossings.append((k, j))
                break
    if not crossings:
        if np.nanmax(re[0]) > 0:
            raise ConvergenceError(
                f"hunting_speed: an oscillatory eigenvalue is already unstable at the grid's first speed "
                f"{rl.v_kmh[0]:.1f} km/h (Re = {np.nanmax(re[0]):.3e} 1/s); lower the grid start"
            )
        raise ConvergenceError(
            f"hunting_speed: no oscillatory eigenvalue crosses Re = 0 between {rl.v_kmh[0]:.1f} and "
            f"{rl.v_kmh[-1]:.1f} km/h (largest real part {np.nanmax(re):.3e} 1/s); widen the speed grid"
        )
    # several branches may cross in the first interval(s): refine each, keep the lowest root
    kmin = min(k for k, _ in crossings)
    roots = []
    for k, j in crossings:
        if k > kmin + 1:
            continue
        ref_phi, ref_lam = rl.phi[k, :, j], rl.lam[k, j]

        def tracked(v_kmh, k=k, ref_phi=ref_phi, ref_lam=ref_lam):
            A, x_eq = jacobian(model, p, kmh_to_ms(v_kmh), c, x0=rl.x_eq[k], **eq_kw)
            e = eigen(A)
            return _pick(e, ref_phi, ref_lam) + (e, x_eq)

        lo, hi = rl.v_kmh[k], rl.v_kmh[k + 1]
        if not (tracked(lo)[0].real < 0 <= tracked(hi)[0].real):
            raise ConvergenceError(
                f"hunting_speed: eigenvalue tracking of branch {j} is ambiguous between {lo:.2f} and {hi:.2f} km/h "
                "(the re-picked mode does not change sign); refine the root-locus grid"
            )
        roots.append((brentq(lambda v: tracked(v)[0].real, lo, hi, xtol=tol_kmh / 4, rtol=1e-12), k, j, tracked))
    v_cr, k, j, tracked = min(roots, key=lambda r: r[0])
    ref_phi = rl.phi[k, :, j]
    lam1, phi1, chi1, _, e, x_eq = tracked(v_cr)
    if np.max(mac(ref_phi[:, None], phi1[:, None])) < 0.9:
        raise ConvergenceError(f"hunting_speed: lost track of the critical mode near {v_cr:.2f} km/h (MAC < 0.9)")
    # the shadow pair: the nearest other eigenvalue in the upper half plane among lateral modes
    lam_u, phi_u, chi_u = _upper(e)
    i1 = int(np.argmin(np.abs(lam_u - lam1)))
    lat = lateral_fraction(phi_u)
    cand = [i for i in range(lam_u.size) if i != i1 and lam_u[i].imag > 2 * np.pi * min_freq_hz and lat[i] > 0.5]
    if not cand:
        raise ConvergenceError(f"hunting_speed: no shadow pair found at {v_cr:.2f} km/h")
    i3 = min(cand, key=lambda i: abs(lam_u[i] - lam1))
    lam3, phi3, chi3 = lam_u[i3], phi_u[:, i3], chi_u[:, i3]
    phi1, chi1 = fix_phase(phi1, chi1)
    phi3, chi3 = fix_phase(phi3, chi3)
    phi4 = np.stack([phi1, phi1.conj(), phi3, phi3.conj()], axis=1)
    chi4 = np.stack([chi1, chi1.conj(), chi3, chi3.conj()], axis=1)
    omega = float(lam1.imag)
    kappa = lam3 / lam1 - 1.0
    # the shadow branch index on the root-locus grid, for plotting
    ok = ~np.isnan(rl.lam[k].real)
    score = np.where(ok, np.nan_to_num(mac(phi3[:, None], np.nan_to_num(rl.phi[k]))[0]), -np.inf)
    score[j] = -np.inf
    sb = int(np.argmax(score))
    return HopfResult(
        v_cr_kmh=float(v_cr), omega=omega, lam1=complex(lam1), lam3=complex(lam3), kappa=complex(kappa),
        phi=phi4, chi=chi4, x_eq=x_eq, branch=j, shadow_branch=sb, lam_all=e.lam,
    )


def run_linear(model, p, grid_kmh, settings: dict) -> dict:
    """The whole linear stage for one parameter vector: summary (JSON), root locus and modes (NPZ).

    ``settings`` is the config's ``linear`` section (``tol_kmh``, ``equilibrium_tol``,
    ``equilibrium_max_iter``).
    """
    eq_kw = {"tol": settings.get("equilibrium_tol", 1e-12), "max_iter": settings.get("equilibrium_max_iter", 20)}
    c = model.coefficients(p)
    rl = root_locus(model, p, grid_kmh, c=c, eq_kw=eq_kw)
    hopf = hunting_speed(model, p, rl, c=c, tol_kmh=settings.get("tol_kmh", 0.01), eq_kw=eq_kw)
    # every eigenvalue (not only the oscillatory, tracked ones) is stable on the grid below v_cr
    below = [v for v in grid_kmh if v < hopf.v_cr_kmh]
    worst = -np.inf
    for v in below[:: max(1, len(below) // 10)]:
        A, _ = jacobian(model, p, kmh_to_ms(v), c, x0=hopf.x_eq, **eq_kw)
        worst = max(worst, float(np.linalg.eigvals(A).real.max()))
    summary = linear_summary(hopf)
    summary["max_real_below_v_cr"] = worst
    summary["stable_below_v_cr"] = bool(worst < 0)
    A_cr, _ = jacobian(model, p, kmh_to_ms(hopf.v_cr_kmh), c, x_eq=hopf.x_eq)
    e = Eigen(np.array([hopf.lam1, hopf.lam1.conjugate(), hopf.lam3, hopf.lam3.conjugate()]), hopf.phi, hopf.chi)
    summary["biorthonormality_residual"] = e.residual_biorthonormality(A_cr)
    summary["equilibrium"] = {n: float(hopf.x_eq[dofs.q_index(n)]) for n in ("z_c", "z_t1", "z_t2", "z_w11", "z_w22")}
    rootlocus = {
        "v_kmh": rl.v_kmh,
        "lam": rl.lam,
        "lateral_fraction": rl.lateral,
        "critical_branch": hopf.branch,
        "shadow_branch": hopf.shadow_branch,
    }
    modes = {
        "v_cr_kmh": hopf.v_cr_kmh,
        "lam": e.lam,
        "phi": hopf.phi,
        "chi": hopf.chi,
        "x_eq": hopf.x_eq,
        "A": A_cr,
        "lam_all": hopf.lam_all,
    }
    return {"summary": summary, "rootlocus": rootlocus, "modes": modes, "hopf": hopf, "root_locus": rl}


def linear_summary(hopf: HopfResult) -> dict:
    """The JSON fields of the linear stage."""
    return {
        "v_cr_kmh": hopf.v_cr_kmh,
        "v_cr_ms": float(kmh_to_ms(hopf.v_cr_kmh)),
        "f_hopf_hz": hopf.f_hopf_hz,
        "omega_rad_s": hopf.omega,
        "critical_pair": [hopf.lam1.real, hopf.lam1.imag],
        "shadow_pair": [hopf.lam3.real, hopf.lam3.imag],
        "shadow_f_hz": hopf.lam3.imag / (2 * np.pi),
        "kappa": [hopf.kappa.real, hopf.kappa.imag],
        "stable_below_v_cr": None,
    }
