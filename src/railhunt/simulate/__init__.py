"""Direct integration of the full nonlinear model: RK4 and adaptive solvers, limit cycles, spectra, speed ramps."""

from .cycles import Cycles, find_cycles, upward_crossings  # noqa: F401
from .integrate import SimulationError, Trajectory, adaptive, rk4, y_limit_m  # noqa: F401
from .limitcycle import (CycleLost, CycleResult, Settings, integration_section, perturbed_state,  # noqa: F401
                         run_to_cycle, start_on_cycle)
from .spectrum import Spectrum, spectrum_db  # noqa: F401
