"""Direct integration of the full nonlinear model: RK4 and adaptive solvers, limit cycles, spectra, speed ramps."""

#: the package's public names and the submodule of each, imported on first use: the workflow's rule files read
#: :mod:`.section` while Snakemake builds the DAG, which then does not load numba
_EXPORTS = {
    "cycles": ("Cycles", "find_cycles", "upward_crossings"),
    "integrate": ("SimulationError", "Trajectory", "adaptive", "rk4", "y_limit_m"),
    "limitcycle": ("CycleLost", "CycleResult", "CycleSettings", "perturbed_state", "run_to_cycle", "start_on_cycle"),
    "section": ("integration_section",),
    "spectrum": ("Spectrum", "spectrum_db"),
}
__all__ = sorted(name for names in _EXPORTS.values() for name in names)


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    # plain imports, so that the import closure of a rule's code inputs (railhunt.codeinputs) sees them
    from . import cycles, integrate, limitcycle, section, spectrum

    modules = {"cycles": cycles, "integrate": integrate, "limitcycle": limitcycle, "section": section,
               "spectrum": spectrum}
    return next(getattr(modules[m], name) for m, names in _EXPORTS.items() if name in names)
