"""Benchmark: reading and checking a big scenario file (issue: performance, part 3).

For a random tree of N modules written out as an explicit scenario (every module and link,
bench/scale.py's files): CPU seconds to parse it with PyYAML's pure-Python SafeLoader (what
conro used before), with its C parser (CSafeLoader, what it uses now where PyYAML has
libyaml), and as .json with the json module; then what `load_scenario` costs in all, for
the .yaml and the .json file, and of that the validation: the pydantic models and the
configuration check (every link against the rules: `configuration()`).

    python bench/loading.py                  # 10,000 and 100,000 modules
    python bench/loading.py --sizes 20000
    python bench/loading.py --million        # and 1,000,000 (the pure parser: minutes)
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scale import write_scenario  # noqa: E402


def cpu(f, *a):
    t0 = time.process_time()
    out = f(*a)
    return time.process_time() - t0, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10000, 100000])
    ap.add_argument("--million", action="store_true", help="also 1,000,000 modules")
    ap.add_argument("--no-pure", action="store_true", help="skip the pure-Python parser")
    args = ap.parse_args()
    from conro.model import configuration
    from conro.scenario import load_scenario
    from conro.scenario.schema import Robot, Scenario

    print(f"CPU seconds; load average {os.getloadavg()[0]:.2f} (2 cores)")
    head = (
        f"{'modules':>9} {'MB yaml':>7} {'pure yaml':>9} {'C yaml':>7} {'json':>6} "
        f"{'load .yaml':>10} {'load .json':>10} {'pydantic':>8} {'configuration':>13}"
    )
    print(head)
    print("-" * len(head))
    for n in args.sizes + ([1000000] if args.million else []):
        with tempfile.TemporaryDirectory(prefix="conro-loading-") as tmp:
            ypath = write_scenario(tmp, n, 2.0, 10.0, "yaml")
            jpath = write_scenario(tmp, n, 2.0, 10.0, "json")
            text, jtext = ypath.read_text(), jpath.read_text()
            pure = float("nan")
            if not args.no_pure:
                pure, _ = cpu(yaml.load, text, yaml.SafeLoader)
            fast, _ = cpu(yaml.load, text, yaml.CSafeLoader)
            js, data = cpu(json.loads, jtext)
            load_y, _ = cpu(load_scenario, str(ypath))
            load_j, _ = cpu(load_scenario, str(jpath))

            def models(d=data):
                Robot.model_validate(d["robot"])
                return Scenario.model_validate(d)

            pyd, model = cpu(models)
            conf, _ = cpu(configuration, model.robot.model_dump())
            print(
                f"{n:>9,} {len(text.encode()) / 1e6:>7.1f} {pure:>9.2f} {fast:>7.2f} "
                f"{js:>6.2f} {load_y:>10.2f} {load_j:>10.2f} {pyd:>8.2f} {conf:>13.2f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
