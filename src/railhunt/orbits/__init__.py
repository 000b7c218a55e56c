"""Exact periodic orbits of the full 62-state model: shooting, Floquet multipliers, continuation in speed.

Kim & Seok (2010) validate their asymptotic (multiple-scales) hunting branches with a
few simulations; this package computes the limit cycles of the full nonlinear model
(Eq. 9) directly:

* :mod:`.integrator` / ``_kernels``: compiled RK4 of the state with its variational
  equations (monodromy matrix, d/dT, d/dV) over one period, sparse ``J Phi``, steps
  split at the kinks of the flange dead band (A.15);
* :mod:`.shooting`: the bordered Newton system (periodicity, phase condition, one
  constraint row), Floquet multipliers with the trivial one removed;
* :mod:`.branch`: pseudo-arclength continuation in (x0, T, V) through folds, with
  fold / branch-point / period-doubling / torus / grazing detection;
* :mod:`.start`: starting cycles at the Hopf point and from simulation;
* :mod:`.run`: the pipeline stage (orbits.csv, orbits.json, orbits.npz);
* :mod:`.bautin`: the Bautin normal form, a test problem with an exact fold of cycles.
"""

#: the package's public names and the submodule of each, imported on first use: reading an orbits table
#: (:mod:`.table`) then does not load the compiled integrator (numba), which costs a figure job seconds
_EXPORTS = {
    "branch": ("OrbitBranch", "OrbitPoint", "OrbitSettings", "detect", "follow", "make_point"),
    "shooting": ("Cycle", "Floquet", "ShootingError", "correct", "evaluate", "floquet", "residual"),
    "start": ("NoCycle", "SimulatedCycle", "hopf_start", "shoot_at_speed", "simulate_cycle"),
    "system": ("OrbitSystem", "vehicle_system"),
}
__all__ = sorted(name for names in _EXPORTS.values() for name in names)


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    # plain imports, so that the import closure of a rule's code inputs (railhunt.codeinputs) sees them
    from . import branch, shooting, start, system

    modules = {"branch": branch, "shooting": shooting, "start": start, "system": system}
    return next(getattr(modules[m], name) for m, names in _EXPORTS.items() if name in names)
