"""`conro schema`: the JSON schema of scenario files."""

import json

from conro.scenario.schema import Scenario


def run(args):
    print(json.dumps(Scenario.model_json_schema(), indent=2))
    return 0
