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

from .branch import OrbitBranch, OrbitPoint, Settings, detect, follow, make_point  # noqa: F401
from .shooting import Cycle, Floquet, ShootingError, correct, evaluate, floquet, residual  # noqa: F401
from .start import NoCycle, SimulatedCycle, hopf_start, shoot_at_speed, simulate_cycle  # noqa: F401
from .system import OrbitSystem, vehicle_system  # noqa: F401
