"""Read a sweep file, check it whole, and expand it into jobs.

Everything that can be known before a job runs is checked here, so that a bad sweep is
refused (one SweepError: the file, the key path, the reason) before anything runs or is
written: the schema, the base scenario, every key of the grid and of the cases against it,
an empty grid, two keys that overlap, two jobs that would be the same, a rule file that
cannot be read.  What only a run can tell (a value the scenario refuses, a run that fails)
fails that job alone.

A job is a plain dict that a worker anywhere can run: its params, the whole scenario and
the text of its rule file, so that a Ray worker on another machine needs none of our files.
"""

import copy
import hashlib
import itertools
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from .. import __version__
from ..rules.yaml_errors import safe_load, yaml_problem
from . import keys
from .errors import SweepError
from .schema import CASE, Params, Spec, SweepFile

Case = tuple[str | int | None, dict[str, tuple[keys.Tokens, Any]]]  # (label, {key: ...})


class Sweep:
    """A checked sweep: its name, grid keys and jobs (in the file's order)."""

    def __init__(
        self,
        where: str,
        name: str,
        grid_keys: list[str],
        case_keys: list[str],
        jobs: list[Spec],
        video: str | None,
    ) -> None:
        self.where = where
        self.name = name
        self.grid_keys = grid_keys  # in the file's order
        self.case_keys = case_keys  # keys the cases set, `case` first if named
        self.jobs = jobs
        self.video = video

    @property
    def param_keys(self) -> list[str]:
        return self.case_keys + [k for k in self.grid_keys if k not in self.case_keys]


def params_key(params: Any) -> str:
    """A job's identity: its params as canonical JSON."""
    return json.dumps(params, sort_keys=True, separators=(",", ":"))


def _read_yaml(where: str, key: str, path: Path, what: str) -> Any:
    shown = "" if str(path) == where else f"{path}: "
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise SweepError(where, key, f"cannot read {what} {path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise SweepError(
            where, key, f"{shown}not UTF-8 text (byte {e.start}: {e.reason})"
        ) from None
    try:
        return safe_load(text)
    except yaml.YAMLError as e:
        raise SweepError(where, key, shown + yaml_problem(e)) from None
    except (RecursionError, ValueError, OverflowError) as e:  # absurd nesting, bad scalars
        raise SweepError(
            where, key, f"{shown}not a readable YAML file ({type(e).__name__})"
        ) from None


def _schema(where: str, data: dict[str, Any]) -> SweepFile:
    try:
        return SweepFile.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        loc = [p for p in err["loc"] if p not in ("str", "dict[str,any]")]
        raise SweepError(where, keys.show(loc), err["msg"].removeprefix("Value error, ")) from None


def _base(where: str, folder: Path, scenario: str | dict[str, Any]) -> tuple[dict[str, Any], Path]:
    """(base scenario data, the folder its relative paths are taken from)."""
    if isinstance(scenario, dict):
        return scenario, folder
    path = folder / scenario
    data = _read_yaml(where, "scenario", path, "the base scenario")
    if not isinstance(data, dict):
        raise SweepError(where, "scenario", f"{path} is not a scenario (a mapping)")
    return data, path.parent


def _checked(
    where: str, base: dict[str, Any], prefix: str, mapping: Iterable[str]
) -> dict[str, keys.Tokens]:
    """{key: tokens} for one mapping of dotted keys (the grid, or one case)."""
    out: dict[str, keys.Tokens] = {}
    for key in mapping:
        try:
            tokens = keys.check(base, key)
        except keys.KeyProblem as e:
            raise SweepError(where, f"{prefix}.{key}", str(e)) from None
        for other, seen in out.items():
            if keys.overlaps(tokens, seen):
                raise SweepError(where, f"{prefix}.{key}", f"overlaps {other}: give one of the two")
        out[key] = tokens
    return out


def _cases(
    where: str, base: dict[str, Any], model: SweepFile, grid: dict[str, keys.Tokens]
) -> list[Case]:
    """[(label or None, {key: (tokens, value)})] of the cases, checked."""
    out: list[Case] = []
    labels: set[str | int | None] = set()
    for i, case in enumerate(model.cases):
        label = case.get(CASE)
        if label is not None and not isinstance(label, str | int):
            raise SweepError(where, f"cases[{i}].{CASE}", "a case's name is a text")
        if label is not None and label in labels:
            raise SweepError(where, f"cases[{i}].{CASE}", f"two cases are named {label!r}")
        labels.add(label)
        given = {k: v for k, v in case.items() if k != CASE}
        tokens = _checked(where, base, f"cases[{i}]", given)
        for key, t in tokens.items():
            for gkey, g in grid.items():
                if keys.overlaps(t, g):
                    raise SweepError(where, f"cases[{i}].{key}", f"overlaps grid key {gkey}")
        out.append((label, {k: (tokens[k], given[k]) for k in given}))
    return out


class _Rules:
    """Rule files read once each; a job carries the text, not the path."""

    def __init__(self, where: str) -> None:
        self.where = where
        self.texts: dict[Path, str] = {}

    def get(self, key: str, folder: Path, value: object) -> dict[str, str] | None:
        if not isinstance(value, str):
            return None  # not a path: the job's scenario check refuses it
        path = Path(value) if Path(value).is_absolute() else Path(os.path.normpath(folder / value))
        if path not in self.texts:
            try:
                self.texts[path] = path.read_text(encoding="utf-8")
            except OSError as e:
                raise SweepError(
                    self.where, key, f"cannot read the rule file {path}: {e.strerror}"
                ) from None
            except UnicodeDecodeError as e:
                raise SweepError(
                    self.where, key, f"the rule file {path} is not UTF-8 text (byte {e.start})"
                ) from None
        return {"file": str(path), "text": self.texts[path]}


def _fingerprint(scenario: dict[str, Any], rules: str | None) -> str:
    """Same scenario and rule text under the same conro: the same job (results reused)."""
    blob = json.dumps([__version__, scenario, rules], sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def load_sweep(path: str | os.PathLike[str]) -> Sweep:
    """A checked Sweep from a sweep file; SweepError if anything is wrong with it."""
    path = Path(path)
    where = str(path)
    data = _read_yaml(where, "", path, "the sweep file")
    if not isinstance(data, dict):
        raise SweepError(where, "", "a sweep file is a mapping (name:, scenario:, grid:, ...)")
    model = _schema(where, data)
    folder = path.parent
    base, base_folder = _base(where, folder, model.scenario)
    for key, values in model.grid.items():
        if not values:
            raise SweepError(where, f"grid.{key}", "no values (an empty list)")
        shown = [params_key(v) for v in values]
        for v, text in zip(values, shown, strict=True):
            if shown.count(text) > 1:
                raise SweepError(where, f"grid.{key}", f"the value {v!r} is given twice")
    if not model.grid and not model.cases:
        raise SweepError(where, "grid", "an empty grid: give at least one key and its values")
    grid = _checked(where, base, "grid", model.grid)
    cases = _cases(where, base, model, grid) or [(None, {})]
    rules = _Rules(where)
    jobs: list[Spec] = []
    seen: dict[str, int] = {}
    for c, (label, given) in enumerate(cases):
        for combo in itertools.product(*model.grid.values()):
            params: Params = {} if label is None else {CASE: label}
            params.update({k: v for k, (_, v) in given.items()})
            params.update(zip(model.grid, combo, strict=True))
            identity = params_key(params)
            if identity in seen:
                raise SweepError(
                    where, f"cases[{c}]", f"gives the same job as cases[{seen[identity]}]"
                )
            seen[identity] = c
            tokens = {k: t for k, (t, _) in given.items()} | grid
            job = _job(base, params, tokens, model.video)
            # Rules set by the sweep are relative to it; those of a base file, to that file.
            if "rules" in params:
                key = "grid.rules" if "rules" in grid else f"cases[{c}].rules"
                job["rules"] = rules.get(key, folder, job["scenario"]["rules"])
            elif job["scenario"].get("rules") is not None:
                job["rules"] = rules.get("scenario.rules", base_folder, job["scenario"]["rules"])
            job["index"] = len(jobs)
            job["job"] = _fingerprint(job["scenario"], job["rules"] and job["rules"]["text"])
            jobs.append(job)
    case_keys = ([CASE] if any(label is not None for label, _ in cases) else []) + list(
        dict.fromkeys(k for _, given in cases for k in given)
    )
    return Sweep(where, model.name or path.stem, list(model.grid), case_keys, jobs, model.video)


def _job(
    base: dict[str, Any], params: Params, tokens: dict[str, keys.Tokens], video: str | None
) -> Spec:
    """One job: its params and its whole scenario (the base with the params set)."""
    scenario = copy.deepcopy(base)
    for key, value in params.items():
        if key != CASE:
            keys.assign(scenario, tokens[key], value)
    return {"params": params, "scenario": scenario, "rules": None, "video": video}
