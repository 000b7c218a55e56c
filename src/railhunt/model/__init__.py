"""The vehicle model: symbolic derivation, code generation, compiled loading."""

from .compiled import CompiledModel, load  # noqa: F401
