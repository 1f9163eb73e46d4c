"""Reading YAML (scenario, rule and sweep files): fast, and its errors in one line."""

from collections.abc import Callable, Hashable
from typing import Any, cast

import yaml
from yaml.events import (
    DocumentEndEvent,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
)
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

# PyYAML's C parser (libyaml) reads a 100,000-module scenario about five times faster than
# the pure-Python one; both build the same Python objects with the same SafeConstructor.
_FAST = getattr(yaml, "CSafeLoader", None) if getattr(yaml, "__with_libyaml__", False) else None


def safe_load(text: str) -> Any:
    """yaml.safe_load(text), through the C parser where PyYAML has it.

    When the C parser refuses the text, the pure-Python parser reads it again: what it
    says (the data, or its error with its line, column and reason) is the answer, so a bad
    file is explained exactly as without libyaml and a file libyaml alone refuses (an
    unknown %directive) still loads.  The error path pays the slow parser up to the error.
    """
    if _FAST is not None:
        try:
            return _streamed(text)
        except _Unusual:
            pass
        except yaml.YAMLError:
            return yaml.safe_load(text)
        try:
            return yaml.load(text, Loader=_FAST)
        except yaml.YAMLError:
            pass
    return yaml.safe_load(text)


class _Unusual(Exception):
    """Something _streamed leaves to PyYAML's own loader: an anchor or alias, a merge key,
    a tag other than the core schema's scalars, lists and maps, an unhashable key, a
    second document."""


_STR, _SEQ, _MAP = (f"tag:yaml.org,2002:{t}" for t in ("str", "seq", "map"))


def _streamed(text: str) -> Any:
    """yaml.load(text, CSafeLoader)'s data, built from libyaml's parse events one at a time.

    The loader builds the whole document's node tree first (a node and two marks for each
    scalar), then the data from it: at 100,000 modules about 40 MB of nodes, freed once the
    data is built but not given back to the system, where most of it stays unused (about
    17 MB of a run's peak resident size).  Here each event is turned into its value at
    once and dropped.  The values are the loader's own: each scalar's tag is resolved by
    the same resolver and built by the same SafeConstructor function; what that path does
    not cover raises _Unusual, and the caller loads the text with PyYAML's loader."""
    loader: Any = cast(Any, _FAST)(text)
    try:
        if loader.yaml_path_resolvers:  # pragma: no cover - none in the safe loader
            raise _Unusual
        get = loader.get_event
        get()  # the stream's start
        if isinstance(get(), StreamEndEvent):  # no document (its start was just read)
            return None
        data = _value(loader, get(), get)
        if not isinstance(get(), DocumentEndEvent) or not isinstance(get(), StreamEndEvent):
            raise _Unusual  # a second document: the loader's own error
        return data
    except RecursionError:
        raise _Unusual from None
    finally:
        loader.dispose()


def _value(loader: Any, event: Any, get: Callable[[], Any]) -> Any:
    """The value of the node that starts with event (its events read up to its end)."""
    if getattr(event, "anchor", None) is not None:
        raise _Unusual
    tag = event.tag
    if isinstance(event, ScalarEvent):
        if tag is None or tag == "!":
            tag = loader.resolve(ScalarNode, event.value, event.implicit)
        if tag == _STR:
            return event.value
        build = loader.yaml_constructors.get(tag)
        if build is None or tag in (_SEQ, _MAP):
            raise _Unusual
        start: Any = event.start_mark  # (libyaml's own Mark class)
        end: Any = event.end_mark
        node = ScalarNode(tag, event.value, start, end, event.style)
        return build(loader, node)
    if isinstance(event, SequenceStartEvent):
        if tag is None or tag == "!":
            tag = loader.resolve(SequenceNode, None, event.implicit)
        if tag != _SEQ:
            raise _Unusual
        out: list[Any] = []
        event = get()
        while not isinstance(event, SequenceEndEvent):
            out.append(_value(loader, event, get))
            event = get()
        return out
    if isinstance(event, MappingStartEvent):
        if tag is None or tag == "!":
            tag = loader.resolve(MappingNode, None, event.implicit)
        if tag != _MAP:
            raise _Unusual
        got: dict[Any, Any] = {}
        event = get()
        while not isinstance(event, MappingEndEvent):
            if isinstance(event, ScalarEvent) and event.tag is None and event.value == "<<":
                raise _Unusual  # perhaps a merge key (resolved below if not)
            key = _value(loader, event, get)
            if not isinstance(key, Hashable):
                raise _Unusual
            got[key] = _value(loader, get(), get)
            event = get()
        return got
    raise _Unusual  # an alias


def yaml_problem(e: Exception) -> str:
    """A YAML error in one line: where it is and what is wrong."""
    mark = getattr(e, "problem_mark", None)
    what = getattr(e, "problem", None) or str(e).splitlines()[0]
    return (
        f"not valid YAML at line {mark.line + 1}, column {mark.column + 1}: {what}"
        if mark
        else (f"not valid YAML: {what}")
    )
