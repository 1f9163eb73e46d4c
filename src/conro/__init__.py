"""conro: the FEATURE controller for CONRO self-reconfigurable robots.

The public names are loaded lazily (PEP 562) so that `import conro.core` pulls in the
controller alone: it must stay importable without the model, simulator or CLI (and
their dependencies), e.g. on a module's microcontroller.
"""

from typing import Any

__version__ = "0.1.0"  # the one source of the version (pyproject.toml reads it)

_LAZY = {
    "configuration": "conro.model",
    "Configuration": "conro.model",
    "ConfigurationError": "conro.model",
    "run_scenario": "conro.scenario",
    "ScenarioError": "conro.scenario",
    "Result": "conro.scenario",
}

# The modules the optional compiled build compiles with Cython (setup.py's MODULES, which
# tests/test_compiled_build.py holds to this list).
COMPILABLE = (
    "conro.core.controller",
    "conro.core.probing",
    "conro.core.link",
    "conro.core.wire",
    "conro.core.negotiation",
    "conro.core.messages",
    "conro.core.registry",
    "conro.core.ports",
    "conro.core.params",
    "conro.core.rng",
    "conro.core.rules",
    "conro.core.shape",
    "conro.core.joints",
    "conro.core.behaviour",
    "conro.sim.engine",
    "conro.sim.world",
    "conro.sim.observer",
    "conro.sim.pieces",
    "conro.sim.kinematic",
)

__all__ = ["__version__", "compiled", *_LAZY]


def compiled() -> list[str]:
    """The modules of COMPILABLE that import compiled here (extension modules built by
    setup.py), in its order: [] on the pure-Python path.  Nothing is imported but the
    modules' packages."""
    from importlib.util import find_spec

    out = []
    for name in COMPILABLE:
        spec = find_spec(name)
        origin = spec.origin if spec is not None else None
        if origin is not None and not origin.endswith(".py"):
            out.append(name)
    return out


def build() -> str:
    """Which build is in use, in words (`conro --version` says it)."""
    n = len(compiled())
    if n == 0:
        return "pure Python"
    return f"compiled ({n} of {len(COMPILABLE)} modules)"


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'conro' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
