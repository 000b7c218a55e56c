"""Method of multiple scales to third order for a system of principal modes (Kim & Seok 2010, Secs. 3-5).

Modules: :mod:`.symbolic` (sympy derivation of Eqs. 18-36), :mod:`.fourier` (phase grid, FFT, exact dead-band
coefficients), :mod:`.system` (the reduced modal system, Eqs. 4-14), :mod:`.expansion` (orders 1-3 evaluated
numerically), :mod:`.steady` (steady states, Eqs. 38-40, stability, App. B), :mod:`.integrate` (RK4 of the
modulation equations and of the reduced system 9), :mod:`.vehicle` (the 31-DOF vehicle at a running speed).
"""

from .expansion import Expansion, Terms
from .system import DeadBand, ModalSystem

__all__ = ["Expansion", "Terms", "DeadBand", "ModalSystem"]
