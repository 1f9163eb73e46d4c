"""`conro schema`: the JSON schema of scenario files."""

import argparse
import json

from conro.scenario.schema import Scenario


def run(args: argparse.Namespace) -> int:
    print(json.dumps(Scenario.model_json_schema(), indent=2))
    return 0
