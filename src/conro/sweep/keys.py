"""Dotted keys: `link.loss`, `physics.servo_speed`, `events[0].task.module`.

A key is checked against the scenario schema and the base scenario at once, so that a
sweep that could not mean what it says is refused before any job runs: an unknown key
(`link.lossy`), or one that reaches nothing in the base (`events[5]` of a base with two
events, `robot.modules` of a robot given as a shape).  Whether a *value* is good is the
job's business: a bad value fails its job only, as `conro run` would.

Missing mappings are made on the way only where the schema has them by default (`link`
when the base has no `link:`); `physics: true` becomes a table of overrides when a key
reaches into it.
"""

import re
import types
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel

from ..physics.model import DEFAULTS as PHYSICS_DEFAULTS
from ..scenario.schema import Scenario

Token = str | int  # a mapping's key or a list's index
Tokens = list[Token]

# Mappings whose keys the schema leaves open (dict[str, ...]): the keys they accept.
_OPEN: dict[tuple[Token, ...], tuple[str, ...]] = {("physics",): tuple(sorted(PHYSICS_DEFAULTS))}

_KEY = re.compile(r"[A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[[0-9]+\])*")
_TOKEN = re.compile(r"([A-Za-z_]\w*)|\[([0-9]+)\]")


class KeyProblem(ValueError):
    """A key that is malformed, unknown, or reaches nothing (the message says which)."""


def parse(key: object) -> Tokens:
    """'events[0].task.module' -> ['events', 0, 'task', 'module']."""
    if not isinstance(key, str) or not _KEY.fullmatch(key):
        raise KeyProblem(f"{key!r} is not a key (write e.g. link.loss or events[0].at)")
    return [name or int(i) for name, i in _TOKEN.findall(key)]


def show(tokens: Sequence[Token]) -> str:
    out = ""
    for t in tokens:
        out += f"[{t}]" if isinstance(t, int) else (f".{t}" if out else t)
    return out


def _options(tp: Any) -> list[Any]:
    """The alternatives of an annotation: X | Y | None -> [X, Y, NoneType]."""
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        return [a for arg in typing.get_args(tp) for a in _options(arg)]
    return [tp]


def _model(tp: Any) -> type[BaseModel] | None:
    return next((t for t in _options(tp) if isinstance(t, type) and issubclass(t, BaseModel)), None)


def _item(tp: Any) -> Any:
    """The item type of a list annotation among the alternatives, or None."""
    for t in _options(tp):
        if typing.get_origin(t) is list:
            return typing.get_args(t)[0]
    return None


def _describe(value: object) -> str:
    return f"{value!r}" if isinstance(value, str | bool | int | float) else type(value).__name__


def _walk(data: dict[str, Any], tokens: Tokens, create: bool) -> tuple[Any, Token]:
    """The container that holds the last token, and that token.

    With create=True, `data` is changed on the way (missing default mappings made, physics
    true turned into {}); with create=False it is only looked at.  Reasons name the part
    of the key that fails; the caller names the key.
    """
    tp: Any = Scenario  # the annotation of what `node` is, in the schema
    node: Any = data
    here: Tokens = []
    for depth, token in enumerate(tokens):
        last = depth == len(tokens) - 1
        where = show(here)
        if isinstance(token, int):
            item = _item(tp)
            if item is None:
                raise KeyProblem(f"{where} is not a list")
            if not isinstance(node, list):
                raise KeyProblem(f"{where} is {_describe(node)} in the base scenario, not a list")
            if token >= len(node):
                raise KeyProblem(
                    f"the base scenario has {len(node)} {where}, "
                    f"so {where}[{token}] reaches nothing"
                )
            if last:
                return node, token
            tp, node = item, node[token]
            here.append(token)
            continue
        if tuple(here) in _OPEN:  # physics: a table of overrides
            known = _OPEN[tuple(here)]
            if token not in known:
                raise KeyProblem(f"unknown key {token!r} in {where} (known: {', '.join(known)})")
            if not last:
                raise KeyProblem(f"{where}.{token} is a number, not a mapping")
            return node, token
        model = _model(tp)
        if model is None:
            raise KeyProblem(f"{where} is not a mapping")
        if not isinstance(node, dict):  # e.g. robot given as a shape, not {modules, links}
            raise KeyProblem(f"{where} is {_describe(node)} in the base scenario, not a mapping")
        fields = model.model_fields
        if token not in fields:
            listed = ", ".join(fields)
            scope = f"in {where}" if where else "in a scenario"
            raise KeyProblem(f"unknown key {token!r} {scope} (known: {listed})")
        if last:
            return node, token
        here.append(token)
        path = show(here)
        child, child_tp = node.get(token), fields[token].annotation
        if tuple(here) in _OPEN:
            if child is True:
                child = {}
            elif not isinstance(child, dict):
                raise KeyProblem(f"the base scenario runs no physics (set {path}: true in it)")
        elif _model(child_tp) is None and _item(child_tp) is None:
            raise KeyProblem(f"{path} is a value, not a mapping or a list")
        elif child is None:
            if not isinstance(fields[token].default, BaseModel):
                raise KeyProblem(f"the base scenario has no {path}")
            child = {}  # e.g. link: every key has a default
        if create:
            node[token] = child
        tp, node = child_tp, child
    raise AssertionError("unreachable")


def check(data: dict[str, Any], key: object) -> Tokens:
    """Parse `key` and check it against the base scenario `data`; returns its tokens."""
    tokens = parse(key)
    _walk(data, tokens, create=False)
    return tokens


def assign(data: dict[str, Any], tokens: Tokens, value: Any) -> None:
    """Set the key in `data` (changed in place)."""
    node, last = _walk(data, tokens, create=True)
    node[last] = value


def overlaps(a: Sequence[Token], b: Sequence[Token]) -> bool:
    """True when one key lies inside the other (link and link.loss)."""
    n = min(len(a), len(b))
    return a[:n] == b[:n]
