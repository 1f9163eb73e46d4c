"""Decision-rule files: YAML, validated, compiled into the core's RuleTable.

from conro.rules import load_rules
table = load_rules()                    # the default rules (package data)
table = load_rules("my-gaits.yaml")     # the defaults extended by a user file
"""

from .load import RulesError, default_rules, load_rules

__all__ = ["RulesError", "default_rules", "load_rules"]
