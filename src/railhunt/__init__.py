"""railhunt: nonlinear hunting stability of a 31-DOF dual-bogie railway vehicle.

Reproduces and extends Kim & Seok (2010), J. Sound Vib. 329:4017-4039.
"""

__version__ = "0.1.0"
