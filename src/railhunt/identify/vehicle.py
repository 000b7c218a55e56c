"""The identification problem of the vehicle: linear critical speeds of named cases as functions of the cube.

:class:`SpeedTargets` evaluates, at a unit point of a :class:`~.space.FitSpace`, the critical speed of every
target (a case and creep law) with :func:`.speeds.critical_speed`, warm-started from the last evaluation, and
returns the misses in km/h: the residual the fit drives to zero.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .. import params
from .space import FitSpace
from .speeds import Abscissa, NoCrossing, SpeedWindow, critical_speed


@dataclass(frozen=True)
class Target:
    case: str
    creep: str
    v_kmh: float

    @property
    def label(self) -> str:
        return f"{self.case}/{self.creep}"


def case_vector(parameters: Mapping, cases: Mapping, case: str) -> np.ndarray:
    return params.vector(params.resolve(parameters, cases[case]))


class SpeedTargets:
    """Residual ``r(u) = v_cr(u) - v_target`` (km/h) of each target.

    Parameters
    ----------
    models : mapping
        Creep law -> compiled model.
    parameters, cases : mapping
        The config's ``parameters`` and ``cases`` sections (the free keys are overwritten at each point).
    space : FitSpace
    targets : list of Target
    window : SpeedWindow
    """

    def __init__(self, models: Mapping, parameters: Mapping, cases: Mapping, space: FitSpace,
                 targets: list[Target], window: SpeedWindow):
        self.models, self.parameters, self.cases = models, parameters, cases
        self.space, self.targets, self.window = space, list(targets), window
        self._last: dict[str, float] = {}
        self.evaluations = 0
        self.goal = np.array([t.v_kmh for t in self.targets])
        self._base = {t.label: params.resolve(parameters, cases[t.case]) for t in self.targets}
        self._derived = [k for k, e in parameters.items() if isinstance(e, Mapping) and e.get("value") == "derived"]

    def vectors(self, u) -> dict[str, np.ndarray]:
        """Parameter vector of each target's case at unit point ``u`` (derived values recomputed)."""
        free = self.space.values(u)
        out = {}
        for label, base in self._base.items():
            d = {**base, **free}
            d.update({k: v for k, v in params.derived_values(d).items() if k in self._derived})
            out[label] = params.vector(d)
        return out

    def speeds(self, u) -> np.ndarray:
        """Critical speed (km/h) of every target at ``u``."""
        self.evaluations += 1
        out = []
        for t, p in zip(self.targets, self.vectors(u).values()):
            try:
                v = critical_speed(self.models[t.creep], p, self.window, guess_kmh=self._last.get(t.label))
            except NoCrossing as e:
                # outside the window: the window's edge, so the fit sees which way to go
                v = self.window.v_min_kmh if e.unstable_at_start else self.window.v_max_kmh
            self._last[t.label] = v
            out.append(v)
        return np.array(out)

    def __call__(self, u) -> np.ndarray:
        """The misses of the current goal (the targets' speeds, or a step of a homotopy towards them)."""
        return self.speeds(u) - self.goal

    def jacobian(self, u, h: float = 1e-6) -> np.ndarray:
        """d v_cr / d u of every target (km/h per unit coordinate), by eigenvalue perturbation.

        At the root V* the critical eigenvalue lambda has Re = 0; with right and adjoint vectors phi, chi
        (chi^T phi = 1), d lambda = chi^T dA phi, so dV*/du_i = -Re(dlambda/du_i) / Re(dlambda/dV). dA/du_i is
        a forward difference of A(V*) over the parameter (the equilibrium re-solved), dA/dV a central one over
        the speed: matrix differences of smooth functions, no root finding.
        """
        u = np.asarray(u, dtype=float)
        v = self.speeds(u)
        J = np.empty((len(self.targets), u.size))
        base = self.vectors(u)
        for k, (t, v_k) in enumerate(zip(self.targets, v)):
            model = self.models[t.creep]
            s = Abscissa(model, base[t.label], self.window.min_freq_hz)
            lam, phi, chi = s.critical_pair(v_k)
            dv = 1e-3 * v_k
            dlam_dv = chi @ ((s.lateral(v_k + dv) - s.lateral(v_k - dv)) / (2 * dv)) @ phi
            A0 = s.lateral(v_k)
            for i in range(u.size):
                du = u.copy()
                step = h if du[i] + h <= 1.0 else -h
                du[i] += step
                si = Abscissa(model, self.vectors(du)[t.label], self.window.min_freq_hz, check=False)
                dlam = chi @ ((si.lateral(v_k) - A0) / step) @ phi
                J[k, i] = -dlam.real / dlam_dv.real
        return J
