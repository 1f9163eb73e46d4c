"""Scenario files: schema and validation, the run, the result file, the expect checks."""

from .errors import ScenarioError
from .load import load_scenario
from .run import Result, run_scenario

__all__ = ["Result", "ScenarioError", "load_scenario", "run_scenario"]
