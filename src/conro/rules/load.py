"""Load rule files and compile them for the controllers.

A user file extends the defaults: its gaits, behaviours and shape rules are added, and its
rules are tried before the default ones.  Every error names the file, the place in it and
the reason, as one RulesError (a ValueError).
"""

import functools
import os
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..core.joints import deg_to_step
from ..core.rules import ANY, RuleTable
from ..core.shape import GAIT_NAMES, ROLE_NAMES
from ..core.tasks import TASK_NAMES
from .schema import RuleFile
from .yaml_errors import safe_load, yaml_problem

SIDES = ("left", "right")
_DEFAULT = "rules.yaml"


class RulesError(ValueError):
    pass


def _parse(text: str, where: str) -> RuleFile:
    try:
        data = safe_load(text)
    except yaml.YAMLError as e:
        raise RulesError(f"{where}: {yaml_problem(e)}") from None
    except (RecursionError, ValueError, OverflowError) as e:  # absurd nesting, bad scalars
        raise RulesError(f"{where}: not a readable YAML file ({type(e).__name__})") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise RulesError(f"{where}: a rule file is a mapping with gaits, behaviours, rules")
    try:
        return RuleFile.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        path = ".".join(str(p) for p in err["loc"])
        raise RulesError(f"{where}: {path}: {err['msg']}") from None


def _read(path: str | os.PathLike[str]) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise RulesError(f"{path}: cannot read the rule file: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise RulesError(f"{path}: not UTF-8 text (byte {e.start}: {e.reason})") from None


def _compile(files: list[tuple[str, RuleFile]]) -> RuleTable:
    """files: (where, RuleFile) with the user's first.  Returns a RuleTable."""
    gaits = list(GAIT_NAMES)
    for _, f in reversed(files):
        for g in f.gaits:
            if g not in gaits:
                gaits.append(g)
    behaviours: list[tuple[str, float, tuple[int, ...], tuple[int, ...]]] = []
    names: dict[str, int] = {}
    for _, f in reversed(files):  # a user behaviour replaces a default of that name
        for name, b in f.behaviours.items():
            entry = (
                name,
                b.period,
                tuple(deg_to_step(x) for x in b.pitch),
                tuple(deg_to_step(x) for x in b.yaw),
            )
            if name in names:
                behaviours[names[name]] = entry
            else:
                names[name] = len(behaviours)
                behaviours.append(entry)

    def code(table: list[str] | tuple[str, ...], value: str, what: str, where: str) -> int:
        if value == "any":
            return ANY
        if value not in table:
            raise RulesError(f"{where}: unknown {what} {value!r}")
        return table.index(value)

    rules: list[tuple[Any, ...]] = []
    shapes: list[tuple[int, ...]] = []
    for where, f in files:
        for i, r in enumerate(f.rules):
            at = f"{where}: rules[{i}]"
            if r.behaviour not in names:
                raise RulesError(f"{at}: unknown behaviour {r.behaviour!r}")
            seg = r.seg
            if isinstance(seg, list) and len(seg) != 2:
                raise RulesError(f"{at}: seg is a number or [lowest, highest]")
            lo, hi = (0, 65535) if seg is None else (seg, seg) if isinstance(seg, int) else seg
            k = r.phase
            rules.append(
                (
                    code(TASK_NAMES, r.task, "task", at),
                    code(gaits, r.gait, "gait", at),
                    code(ROLE_NAMES, r.role, "role", at),
                    code(SIDES, r.side, "side", at),
                    lo,
                    hi,
                    names[r.behaviour],
                    (k.base, k.axial, k.index, k.side, k.seg, k.fraction),
                )
            )
        for i, s in enumerate(f.shapes):
            at = f"{where}: shapes[{i}]"
            shapes.append(
                tuple(ANY if v is None else v for v in (s.modules, s.links, s.lateral, s.spines))
                + (code(gaits, s.gait, "gait", at),)
            )
    return RuleTable(gaits, behaviours, rules, shapes)


@functools.lru_cache(maxsize=1)
def _default_file() -> RuleFile:
    text = resources.files("conro.data").joinpath(_DEFAULT).read_text(encoding="utf-8")
    return _parse(text, f"conro/data/{_DEFAULT}")


@functools.lru_cache(maxsize=1)
def default_rules() -> RuleTable:
    """The default decision rules, compiled (one shared, immutable table)."""
    return _compile([("conro/data/" + _DEFAULT, _default_file())])


def load_rules(path: str | os.PathLike[str] | None = None, text: str | None = None) -> RuleTable:
    """The defaults extended by a user rule file (a path, or its text)."""
    files = [("conro/data/" + _DEFAULT, _default_file())]
    if path is not None or text is not None:
        where = str(path) if path is not None else "<rules>"
        if text is None:
            assert path is not None  # one of the two is given
            text = _read(path)
        user = _parse(text, where)
        files.insert(0, (where, user))
    return _compile(files)
