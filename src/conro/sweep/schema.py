"""The sweep file's schema (SPEC section 13), as pydantic models.

```yaml
name: caterpillar-speed            # optional: the file's name without .yaml
scenario: ../scenarios/x.yaml      # the base scenario: a path relative to this file, or inline
grid:                              # every combination is one job
  robot: [snake:2, snake:4]
  seed: [1, 2, 3]
  link.loss: [0.0, 0.3]            # dotted keys reach into the scenario (keys.py)
cases:                             # optional: combinations that are not a full grid;
  - {case: default}                # each case is combined with every grid combination,
  - {case: tuned, rules: tuned.yaml}   # `case:` names it in plots and tables
video: mp4                         # optional: render every job to DIR/videos/ (physics)
```
"""

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

CASE = "case"  # the one key of a case that is not a scenario key: the case's name

# The plain JSON-like dicts that travel between the driver, the engines and the workers
# (load.py, job.py, run.py): a job's params {key: value}, a job (its spec), a results
# line, and what a worker sends back for a job (its line, wall time, worker, video bytes).
Params = dict[str, Any]
Spec = dict[str, Any]
Line = dict[str, Any]
JobResult = dict[str, Any]


class SweepFile(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)

    name: str | None = Field(default=None, min_length=1)
    scenario: str | dict[str, Any]
    grid: dict[str, list[Any]] = {}
    cases: list[dict[str, Any]] = []
    video: Literal["mp4", "gif"] | None = None
