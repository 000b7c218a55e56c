"""The vehicle model: symbolic derivation, code generation, compiled loading."""

__all__ = ["CompiledModel", "load"]


def __getattr__(name: str):
    # imported on first use: ``railhunt.model.options`` (read while Snakemake builds the DAG) then does not load
    # sympy and numba; a plain import, so that the closure of a rule's code inputs sees it
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from . import compiled

    return getattr(compiled, name)
