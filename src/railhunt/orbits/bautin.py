"""The Bautin (generalised Hopf) normal form: a periodic-orbit problem with exact answers.

In Cartesian form, with ``r^2 = x^2 + y^2`` and parameter ``mu`` (passed as ``V``),

    dx/dt = x g - omega y,    dy/dt = omega x + y g,    g = mu + beta r^2 - r^4,

with ``c = (beta, omega)``. Its cycles are circles of radius r with
``mu = -beta r^2 + r^4`` and period ``2 pi / omega``; for ``beta > 0`` the Hopf point
``mu = 0`` is subcritical and the branch folds at ``mu = -beta^2 / 4``,
``r^2 = beta / 2`` (the fold of cycles a shooting continuation must reproduce). The
non-trivial Floquet multiplier is ``exp(2 r^2 (beta - 2 r^2) T)`` (from the radial
equation ``dr/dt = r g``), 1 at the fold.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def rhs(x, c, V, out):
    """Right-hand side of the Bautin normal form (V = mu)."""
    beta, omega = c[0], c[1]
    r2 = x[0] * x[0] + x[1] * x[1]
    g = V + beta * r2 - r2 * r2
    out[0] = x[0] * g - omega * x[1]
    out[1] = omega * x[0] + x[1] * g


@njit(cache=True)
def jac(x, c, V, out):
    """Jacobian of :func:`rhs`."""
    beta, omega = c[0], c[1]
    r2 = x[0] * x[0] + x[1] * x[1]
    g = V + beta * r2 - r2 * r2
    dg = beta - 2.0 * r2  # dg/d(r^2)
    out[0, 0] = g + 2.0 * x[0] * x[0] * dg
    out[0, 1] = 2.0 * x[0] * x[1] * dg - omega
    out[1, 0] = omega + 2.0 * x[1] * x[0] * dg
    out[1, 1] = g + 2.0 * x[1] * x[1] * dg


def exact_mu(r: float, beta: float) -> float:
    """Parameter of the cycle of radius r."""
    return -beta * r**2 + r**4


def exact_multiplier(r: float, beta: float, omega: float) -> float:
    """Non-trivial Floquet multiplier of the cycle of radius r."""
    return float(np.exp(2 * r**2 * (beta - 2 * r**2) * 2 * np.pi / omega))


def system(beta: float = 1.0, omega: float = 1.0, steps: int = 200):
    """The Bautin problem as an :class:`~railhunt.orbits.system.OrbitSystem` (phase condition y = 0, x > 0)."""
    from .integrator import sparsity_pattern
    from .system import OrbitSystem

    c = np.array([beta, omega], dtype=float)
    rowptr, col = sparsity_pattern(jac, c, 0.0, np.zeros(2), np.ones(2), n_samples=4)
    return OrbitSystem(
        rhs=rhs, jac=jac, c=c, n=2, phase_index=1, phase_sign_index=0, amp_index=0,
        x_scale=np.ones(2), T_scale=1.0, V_scale=1.0, dt_max=2 * np.pi / omega / steps, dV=1e-4,
        reference=lambda V: np.zeros(2), rowptr=rowptr, col=col, label="bautin",
    )
