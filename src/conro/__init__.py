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

__all__ = ["__version__", *_LAZY]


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
